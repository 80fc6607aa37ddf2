//! Second-order subharmonic (difference-frequency) wave generation (docs/physics.md §8.6.8):
//! the bound long wave that two first-order components carry (Longuet-Higgins & Stewart 1962;
//! Sharma & Dean 1981; Schäffer 1996), and the paddle's subharmonic displacement that supplies
//! its volume flux so that, in the flux measure of Madsen (1971) that
//! [`Wavemaker::second_order_amplitude`] uses, no spurious free long wave is radiated.
//!
//! Conventions as in [`super::irregular`]: a component j has paddle displacement
//! `A_j cos(theta_j)`, `theta_j = omega_j t + phi_j`, and far-field elevation
//! `a_j cos(theta_j + pi/2 - k_j x)`; A_j = a_j / TF_j, TF the wavemaker's H/S.

use std::f64::consts::FRAC_PI_2;

use super::irregular::PaddleComponent;
use super::transfer::Wavemaker;
use super::WaveGenError;
use crate::waves::wavenumber;

/// The most components a signal may have for its subharmonic correction: it adds one term per
/// pair, N (N - 1) / 2 of them, each written to `case.yaml` and summed at every half step.
pub const MAX_SECOND_ORDER_COMPONENTS: usize = 200;

/// The difference-frequency bound wave of a pair of first-order components, per unit product
/// of their amplitudes a_n a_m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundLongWave {
    /// Its angular frequency omega_n - omega_m [rad/s] (negative if omega_n < omega_m).
    pub omega: f64,
    /// Its wavenumber k_n - k_m [1/m] (not the free wavenumber at `omega`).
    pub k: f64,
    /// The elevation transfer G: `eta2 = G a_n a_m cos(psi_n - psi_m)` [1/m], where the
    /// first-order elevation is `sum_j a_j cos(psi_j)`, `psi_j = k_j x - omega_j t - alpha_j`.
    pub elevation: f64,
    /// The potential amplitude B: `phi2 = B a_n a_m cosh(k (z + d)) / cosh(k d) sin(psi_n -
    /// psi_m)` [1/s].
    pub potential: f64,
    /// Its volume flux over the depth, `∫_{-d}^{0} phi2_x dz = Q a_n a_m cos(psi_n - psi_m)`,
    /// `Q = B tanh(k d)` [1/s].
    pub flux: f64,
}

/// The bound long wave of components (omega_n, k_n) and (omega_m, k_m) (each k from the
/// linear dispersion relation) on depth `d` under gravity `g`, from the second-order free-
/// surface conditions at z = 0 (docs/physics.md §8.6.8). With `T_j = tanh(k_j d)`,
/// `b_j = g / omega_j`, `w = omega_n - omega_m`, `q = k_n - k_m`:
///
/// `R = b_n b_m [ -k_n k_m (1 + T_n T_m) w + (omega_n k_m^2 / cosh^2(k_m d)
///      - omega_m k_n^2 / cosh^2(k_n d)) / 2 ]`,
/// `B = R / (g q tanh(q d) - w^2)`,
/// `G = [ w B - b_n b_m k_n k_m (1 + T_n T_m) / 2 + (omega_n^2 + omega_m^2) / 2 ] / g`.
///
/// G and Q are symmetric in n and m; for omega_n -> omega_m, G tends to Longuet-Higgins &
/// Stewart's set-down [`set_down`]. Preconditions: positive, distinct frequencies, d, g > 0.
pub fn bound_long_wave(
    omega_n: f64,
    k_n: f64,
    omega_m: f64,
    k_m: f64,
    d: f64,
    g: f64,
) -> BoundLongWave {
    let (tn, tm) = ((k_n * d).tanh(), (k_m * d).tanh());
    let bb = g * g / (omega_n * omega_m);
    let (w, q) = (omega_n - omega_m, k_n - k_m);
    let sech2 = |k: f64| 1.0 / (k * d).cosh().powi(2);
    let r = bb
        * (-k_n * k_m * (1.0 + tn * tm) * w
            + 0.5 * (omega_n * k_m * k_m * sech2(k_m) - omega_m * k_n * k_n * sech2(k_n)));
    let b = r / (g * q * (q * d).tanh() - w * w);
    let elevation = (w * b - 0.5 * bb * k_n * k_m * (1.0 + tn * tm)
        + 0.5 * (omega_n * omega_n + omega_m * omega_m))
        / g;
    BoundLongWave {
        omega: w,
        k: q,
        elevation,
        potential: b,
        flux: b * (q * d).tanh(),
    }
}

/// Longuet-Higgins & Stewart's (1962) set-down under a slowly modulated wave group, as the
/// coefficient of the pair product: `eta2 = -S_xx / (rho (g d - c_g^2))` with the oscillating
/// part of the radiation stress `S_xx = rho g a_n a_m (2 c_g / c - 1/2) cos(psi_n - psi_m)`,
/// so `G = -g (2 c_g / c - 1/2) / (g d - c_g^2)` [1/m] at wavenumber `k`.
pub fn set_down(k: f64, d: f64, g: f64) -> f64 {
    let kd = k * d;
    let c = (g * kd.tanh() / k).sqrt();
    let n = 0.5 * (1.0 + 2.0 * kd / (2.0 * kd).sinh());
    let cg = n * c;
    -g * (2.0 * n - 0.5) / (g * d - cg * cg)
}

/// The paddle-side flux terms of a pair (n, m) at the difference frequency: the coefficient P
/// of `cos(theta_n - theta_m)` in `X1 eta1_t`, the first-order paddle's second-order flux
/// through its mean plane, and the bound wave there; None for equal frequencies (no
/// difference-frequency wave).
fn pair_terms(
    n: &PaddleComponent,
    m: &PaddleComponent,
    d: f64,
    g: f64,
) -> Option<(BoundLongWave, f64, f64)> {
    if n.omega == m.omega {
        return None;
    }
    let bound = bound_long_wave(n.omega, n.k, m.omega, m.k, d, g);
    let aa = n.wave_amplitude * m.wave_amplitude;
    // X1 = sum A_j cos(theta_j), eta1_t = -sum a_j omega_j cos(theta_j) at x = 0
    let taylor = -0.5 * aa * (m.omega / n.transfer + n.omega / m.transfer);
    Some((bound, aa, taylor))
}

/// The paddle's subharmonic displacement at the still-water level for the pair (n, m) of a
/// signal's components: `X2 = E sin(theta_n - theta_m)`, with E \[m\] chosen so that the
/// paddle's difference-frequency volume flux, `D X2' + X1 eta1_t` (D the
/// [`Wavemaker::flux_depth`], X1 eta1_t the depth integral of the first-order motion's Taylor
/// terms, as for the superharmonic), equals the bound wave's ([`BoundLongWave::flux`]):
///
/// `E = a_n a_m [ Q + (omega_m / TF_n + omega_n / TF_m) / 2 ] / (D (omega_n - omega_m))`.
///
/// Antisymmetric in n and m (as sin(theta_n - theta_m) is), so the product is the same either
/// way; 0 for equal frequencies. `depth` and `g` as the components were made with.
pub fn paddle_subharmonic(
    wm: Wavemaker,
    (n, m): (&PaddleComponent, &PaddleComponent),
    depth: f64,
    g: f64,
) -> f64 {
    let Some((bound, aa, taylor)) = pair_terms(n, m, depth, g) else {
        return 0.0;
    };
    (bound.flux * aa - taylor) / (wm.flux_depth(depth) * bound.omega)
}

/// The free long wave the pair (n, m) radiates when the paddle moves its first-order signal
/// plus `X2 = e sin(theta_n - theta_m)`: the free flux `D X2' + X1 eta1_t` less the bound
/// wave's, over the free long wave's celerity `c = omega / kappa` at `|omega_n - omega_m|`
/// (its flux per unit elevation amplitude), the coefficient of `cos(theta_n - theta_m)` in its
/// elevation at the paddle \[m\]. Zero for `e` = [`paddle_subharmonic`]; `e = 0` gives the
/// spurious long wave of the uncorrected first-order signal. In the same flux measure, so
/// with the same approximations (docs/physics.md §8.6.8).
pub fn free_long_wave(
    wm: Wavemaker,
    (n, m): (&PaddleComponent, &PaddleComponent),
    depth: f64,
    g: f64,
    e: f64,
) -> f64 {
    let Some((bound, aa, taylor)) = pair_terms(n, m, depth, g) else {
        return 0.0;
    };
    let paddle = wm.flux_depth(depth) * bound.omega * e + taylor;
    let w = bound.omega.abs();
    let celerity = w / wavenumber(w, depth, g);
    (paddle - bound.flux * aa) / celerity
}

/// One term of a signal's subharmonic correction, in the signal's form: displacement
/// `amplitude cos(omega t + phase)` at the still-water level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SubharmonicTerm {
    /// The pair's higher-frequency component's index.
    pub n: usize,
    /// The lower-frequency one's.
    pub m: usize,
    /// omega_n - omega_m > 0 [rad/s].
    pub omega: f64,
    /// E of [`paddle_subharmonic`] \[m\] (of either sign).
    pub amplitude: f64,
    /// phi_n - phi_m - pi/2 \[rad\] (E sin(theta_n - theta_m) = E cos(theta_n - theta_m - pi/2)).
    pub phase: f64,
}

/// The subharmonic correction of `components` (a signal's, made with `wm` on `depth` under
/// `g`): one [`SubharmonicTerm`] for each pair of distinct frequencies.
///
/// Errors: more than [`MAX_SECOND_ORDER_COMPONENTS`] components.
pub fn subharmonics(
    components: &[PaddleComponent],
    wm: Wavemaker,
    depth: f64,
    g: f64,
) -> Result<Vec<SubharmonicTerm>, WaveGenError> {
    let len = components.len();
    if len > MAX_SECOND_ORDER_COMPONENTS {
        return Err(WaveGenError::Invalid(format!(
            "the second-order correction adds a term per pair of components: at most {MAX_SECOND_ORDER_COMPONENTS} components, got {len}"
        )));
    }
    Ok(difference_pairs(|i| components[i].omega, len)
        .map(|(n, m)| {
            let (cn, cm) = (&components[n], &components[m]);
            SubharmonicTerm {
                n,
                m,
                omega: cn.omega - cm.omega,
                amplitude: paddle_subharmonic(wm, (cn, cm), depth, g),
                phase: cn.phase - cm.phase - FRAC_PI_2,
            }
        })
        .collect())
}

/// Every pair (n, m) of `len` components with distinct frequencies, `omega(n) > omega(m)`,
/// once each (the pairs whose difference frequency a second-order term has).
pub fn difference_pairs(
    omega: impl Fn(usize) -> f64,
    len: usize,
) -> impl Iterator<Item = (usize, usize)> {
    (0..len)
        .flat_map(|i| (0..i).map(move |j| (i, j)))
        .filter_map(move |(i, j)| match omega(i).partial_cmp(&omega(j)) {
            Some(std::cmp::Ordering::Greater) => Some((i, j)),
            Some(std::cmp::Ordering::Less) => Some((j, i)),
            _ => None,
        })
}

#[cfg(test)]
#[path = "subharmonic_tests.rs"]
mod tests;
