//! First-order wavemaker transfer functions (Biesel & Suquet 1951; Dean & Dalrymple 1991
//! §6.2; Hughes 1993 §2.2): the ratio of the progressive wave's height H to the paddle's
//! stroke S at the still-water level, for a piston and for a flap (docs/physics.md §8.6.2).

use super::{positive, WaveGenError};

/// Biesel's general first-order result for a paddle whose displacement amplitude at height
/// z (up from the still-water level) is `(S/2) shape(z)`, `shape(0) = 1`:
///
/// `H/S = 4 sinh(kd) k ∫_{-d}^{0} shape(z) cosh(k (d + z)) dz / (sinh(2kd) + 2kd)`
///
/// (the evanescent modes take the rest of the paddle's flux and decay away from it).
/// [`piston`] and [`flap`] are its closed forms. Here the integral is done by Simpson's rule
/// with `n` (made even) intervals; exposed for checks.
pub fn biesel_numeric(k: f64, d: f64, shape: impl Fn(f64) -> f64, n: usize) -> f64 {
    let n = n.max(2).div_ceil(2) * 2;
    let h = d / n as f64;
    let g = |z: f64| shape(z) * (k * (d + z)).cosh();
    let mut sum = g(-d) + g(0.0);
    for i in 1..n {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * g(-d + i as f64 * h);
    }
    let integral = sum * h / 3.0;
    let kd = k * d;
    4.0 * kd.sinh() * k * integral / ((2.0 * kd).sinh() + 2.0 * kd)
}

/// Piston: `H/S = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd)` (Biesel & Suquet 1951; Dean &
/// Dalrymple 1991 eq. 6.20), identical to Madsen's `m1 = 2 sinh^2 kd / (sinh kd cosh kd + kd)`
/// of [`crate::waves::piston_transfer`]. Limits: kd (shallow water), 2 (deep water).
pub fn piston(kd: f64) -> f64 {
    2.0 * ((2.0 * kd).cosh() - 1.0) / ((2.0 * kd).sinh() + 2.0 * kd)
}

/// Flap rotating about a hinge at height `l` above the bed (`l` < 0: below the bed, as for a
/// flap whose pivot lies in a pit), depth `d`, `l < d`; the flap's displacement is linear in
/// z, zero at the hinge and `S/2` at the still-water level, and (for l > 0) the wall below
/// the hinge is fixed. From [`biesel_numeric`] with that shape:
///
/// `H/S = 4 sinh(kd) [ k(d - l) sinh(kd) - cosh(kd) + cosh(u0) - (u0 - kl) sinh(u0) ]
///        / ( k(d - l) (sinh 2kd + 2kd) )`,  `u0 = max(kl, 0)`,
///
/// i.e. `cosh(kl)` in the bracket for a hinge above the bed and `1 + kl sinh 0 = 1` for one
/// at or below it. With l = 0 this is the bottom-hinged flap of Dean & Dalrymple (1991,
/// eq. 6.22), `H/S = 4 (sinh kd / kd) (kd sinh kd - cosh kd + 1) / (sinh 2kd + 2kd)`, with
/// limits kd/2 (shallow) and 2 (1 - 1/kd) -> 2 (deep); as l -> -inf it tends to the piston.
pub fn flap(k: f64, d: f64, l: f64) -> f64 {
    let kd = k * d;
    let kl = k * l;
    let u0 = kl.max(0.0);
    let lever = k * (d - l);
    let bracket = lever * kd.sinh() - kd.cosh() + u0.cosh() - (u0 - kl) * u0.sinh();
    4.0 * kd.sinh() * bracket / (lever * ((2.0 * kd).sinh() + 2.0 * kd))
}

/// The kind of wavemaker.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Wavemaker {
    /// A piston: uniform horizontal displacement over the depth.
    Piston,
    /// A flap hinged at `hinge_height` \[m\] above the bed (negative: below the bed).
    Flap {
        /// Hinge height above the bed \[m\], below the still-water level.
        hinge_height: f64,
    },
}

impl Wavemaker {
    /// Checks the wavemaker against the depth: a flap's hinge must lie below the still-water
    /// level (`hinge_height < depth`) and be finite; the depth must be positive.
    pub fn validate(&self, depth: f64) -> Result<(), WaveGenError> {
        positive("depth", depth)?;
        if let Wavemaker::Flap { hinge_height } = *self {
            if !hinge_height.is_finite() || hinge_height >= depth {
                return Err(WaveGenError::OutOfRange {
                    name: "flap hinge height",
                    value: hinge_height,
                    reason: "the hinge must lie below the still-water level (height < depth)",
                });
            }
        }
        Ok(())
    }

    /// H/S for wavenumber `k` on depth `d` ([`piston`], [`flap`]); S is the stroke at the
    /// still-water level. Preconditions as in [`Wavemaker::validate`].
    pub fn height_over_stroke(&self, k: f64, d: f64) -> f64 {
        match *self {
            Wavemaker::Piston => piston(k * d),
            Wavemaker::Flap { hinge_height } => flap(k, d, hinge_height),
        }
    }

    /// The depth integral of the paddle's displacement shape, `D = ∫_{-d}^{0} shape(z) dz`
    /// \[m\] (the shape is 1 at the still-water level): `d` for a piston; for a flap hinged at
    /// `l` (shape `(d + z - l) / (d - l)` above the hinge, 0 below it) `(d - l) / 2` with the
    /// hinge at or above the bed and `(d^2 / 2 - l d) / (d - l)` below it (-> d as l -> -inf).
    /// The paddle's volume flux is `D X'` for a displacement X at the still-water level.
    pub fn flux_depth(&self, d: f64) -> f64 {
        match *self {
            Wavemaker::Piston => d,
            Wavemaker::Flap { hinge_height: l } if l >= 0.0 => 0.5 * (d - l),
            Wavemaker::Flap { hinge_height: l } => (0.5 * d * d - l * d) / (d - l),
        }
    }

    /// The second-order correction of a regular wave of height `height` (docs/physics.md
    /// §8.6.2): the amplitude e2 \[m\] at the still-water level of the paddle's second
    /// harmonic, `X = (S/2) sin(theta) + e2 sin(2 theta)`, `theta = omega t + phase`,
    /// `S = H / (H/S)`, that cancels the free second harmonic in the sense of Madsen (1971):
    /// the second-harmonic volume flux through the paddle's mean plane, from the paddle's
    /// second harmonic (`D X2'`, [`Wavemaker::flux_depth`]) and from its first-order motion
    /// through the first-order progressive wave (the boundary condition's Taylor terms, whose
    /// depth integral is `X1 eta1_t` for any paddle shape), equals that of the Stokes
    /// second-order bound wave, `(3/16) H^2 omega cosh kd / sinh^3 kd`:
    ///
    /// `e2 = H^2 / (32 D) (3 cosh kd / sinh^3 kd - 2 / (H/S))`.
    ///
    /// For a piston (D = d) this is Madsen's law ([`crate::waves::PistonLaw::madsen`]); a
    /// flap's tends to it as its hinge goes to -inf. Like Madsen's it leaves out the
    /// first-order evanescent modes' second-order forcing and weighs the flux uniformly over
    /// the depth instead of by the free second harmonic's profile (exact in shallow water).
    /// Preconditions as in [`Wavemaker::validate`], k > 0.
    pub fn second_order_amplitude(&self, k: f64, d: f64, height: f64) -> f64 {
        let kd = k * d;
        let bound = 3.0 * kd.cosh() / kd.sinh().powi(3);
        height * height / (32.0 * self.flux_depth(d))
            * (bound - 2.0 / self.height_over_stroke(k, d))
    }

    /// The paddle output for a displacement `x` at the still-water level: `x` itself for a
    /// piston \[m\], the flap angle `atan(x / (d - l))` for a flap \[rad\] (positive towards +x).
    pub fn output(&self, x: f64, d: f64) -> f64 {
        match *self {
            Wavemaker::Piston => x,
            Wavemaker::Flap { hinge_height } => (x / (d - hinge_height)).atan(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::{piston_transfer, LinearWave, PistonLaw};

    use crate::wavegen::simpson;

    /// The second-order correction: the piston's is Madsen's (`PistonLaw::madsen`'s e2), a
    /// flap's tends to it as the hinge goes to -inf (within 1e-5 at l = -1e6 d), and in
    /// shallow water a bottom-hinged flap's is twice the piston's (within 2 (kd)^2 at
    /// kd = 0.02).
    #[test]
    fn second_order_reduces_to_madsen() {
        let (h, d, g) = (0.1, 0.6, 9.81);
        for period in [1.0, 1.2, 2.0, 4.0] {
            let w = LinearWave::new(period, d, g);
            let madsen = PistonLaw::madsen(h, period, d, g, 2, 0.0, 1.0).e2;
            let piston = Wavemaker::Piston.second_order_amplitude(w.k, d, h);
            assert!(
                (piston - madsen).abs() < 1e-14,
                "T {period}: {piston} vs {madsen}"
            );
            let far = Wavemaker::Flap {
                hinge_height: -1e6 * d,
            };
            let e = far.second_order_amplitude(w.k, d, h);
            assert!(
                (e / madsen - 1.0).abs() < 1e-5,
                "T {period}: {e} vs {madsen}"
            );
        }
        // shallow water: both carry the bound wave's flux, 3 H^2 omega / (16 kd^3) to leading
        // order, and a bottom-hinged flap moves half a piston's water (D = d/2): twice the e2
        let kd: f64 = 0.02;
        let k = kd / d;
        let ratio = Wavemaker::Flap { hinge_height: 0.0 }.second_order_amplitude(k, d, h)
            / Wavemaker::Piston.second_order_amplitude(k, d, h);
        assert!((ratio / 2.0 - 1.0).abs() < 2.0 * kd * kd, "{ratio}");
        // flux depth: the shape's integral
        for l in [-0.9, -0.1, 0.0, 0.2, 0.5] {
            let shape = |z: f64| ((d + z - l) / (d - l)).max(0.0);
            let lo = l.max(0.0) - d;
            let want = simpson(shape, lo, 0.0, 200);
            let got = Wavemaker::Flap { hinge_height: l }.flux_depth(d);
            assert!((got - want).abs() < 1e-12, "l {l}: {got} vs {want}");
        }
    }

    /// The flux balance behind [`Wavemaker::second_order_amplitude`], by quadrature over the
    /// depth for flaps hinged below, at and above the bed: the paddle boundary condition's
    /// second-order Taylor terms `-X1 shape phi1_xx + X1 shape_z phi1_z` of the progressive
    /// first-order wave integrate to `X1 eta1_t` (the identity the formula rests on), and with
    /// e2 the second-harmonic flux `D X2' + (X1 eta1_t)` at 2 omega equals the Stokes bound
    /// wave's `∫ phi2_x dz` at the paddle (phi2 = (3/32) H^2 omega cosh 2k(d + z) / sinh^4 kd
    /// sin 2(kx - omega t)), to 1e-9 relative.
    #[test]
    fn second_order_balances_the_bound_waves_flux() {
        let (h, d, g) = (0.08, 0.5, 9.81);
        for period in [0.9, 1.5, 3.0] {
            let w = LinearWave::new(period, d, g);
            let (k, om, kd) = (w.k, w.omega, w.k * d);
            // phi1 = A cosh(k s) sin(k x - omega t), s = d + z, eta1 = (H/2) cos(k x - omega t)
            let a = h * om / (2.0 * k * kd.sinh());
            for l in [-0.4, 0.0, 0.2] {
                let wm = Wavemaker::Flap { hinge_height: l };
                let lever = d - l;
                let s0 = l.max(0.0);
                // coefficients of (S/2) sin^2(omega t), X1 = (S/2) sin(omega t), at x = 0:
                // phi1_xx = k^2 A cosh(k s) sin(omega t), phi1_z = -k A sinh(k s) sin(omega t)
                let taylor = -simpson(
                    |s| {
                        (s - l) / lever * k * k * a * (k * s).cosh()
                            + k * a * (k * s).sinh() / lever
                    },
                    s0,
                    d,
                    2000,
                );
                // X1 eta1_t = -(S/2) (H/2) omega sin^2
                assert!(
                    (taylor / (-0.5 * h * om) - 1.0).abs() < 1e-9,
                    "T {period}, l {l}: {taylor}"
                );
                // the cos(2 omega t) part: sin^2 = (1 - cos 2 omega t) / 2
                let stroke = h / wm.height_over_stroke(k, d);
                let from_taylor = -0.5 * stroke * 0.5 * taylor;
                let e2 = wm.second_order_amplitude(k, d, h);
                let paddle = 2.0 * om * e2 * wm.flux_depth(d) + from_taylor;
                let bound = simpson(
                    |s| {
                        3.0 / 32.0 * h * h * om * 2.0 * k * (2.0 * k * s).cosh() / kd.sinh().powi(4)
                    },
                    0.0,
                    d,
                    2000,
                );
                assert!(
                    (paddle / bound - 1.0).abs() < 1e-9,
                    "T {period}, l {l}: {paddle} vs {bound}"
                );
            }
        }
    }

    #[test]
    fn piston_limits_and_madsen() {
        // shallow water: H/S -> kd
        for &kd in &[1e-3, 1e-2] {
            assert!(
                (piston(kd) / kd - 1.0).abs() < 1e-4 * (1.0 + 1e4 * kd * kd),
                "kd {kd}"
            );
        }
        // deep water: H/S -> 2
        assert!((piston(10.0) - 2.0).abs() < 1e-6);
        assert!(piston(3.0) < 2.0 && piston(3.0) > 1.9);
        // monotonic in kd
        let mut prev = 0.0;
        for i in 1..400 {
            let v = piston(i as f64 * 0.02);
            assert!(v > prev);
            prev = v;
        }
        // identical to Madsen's m1 of waves.rs
        for i in 1..100 {
            let kd = i as f64 * 0.05;
            assert!((piston(kd) - piston_transfer(kd)).abs() < 1e-13, "kd {kd}");
        }
        // the paper's wave: H 0.2 m, T 1.31 s, d 1.4 m -> first-order stroke S0 = 0.10210 m
        let w = LinearWave::new(1.31, 1.4, 9.81);
        let s = 0.2 / Wavemaker::Piston.height_over_stroke(w.k, 1.4);
        assert!((s - 0.10210).abs() < 1e-5, "S {s}");
        for order in [1, 2] {
            let p = PistonLaw::madsen(0.2, 1.31, 1.4, 9.81, order, 0.0, 1.0);
            assert!(
                (s - p.stroke).abs() < 1e-12,
                "order {order}: {s} vs {}",
                p.stroke
            );
        }
    }

    #[test]
    fn flap_limits() {
        let d = 1.0;
        // bottom hinge, shallow: kd/2; deep: 2 (1 - 1/kd)
        let kd = 1e-3;
        assert!((flap(kd / d, d, 0.0) / (kd / 2.0) - 1.0).abs() < 1e-5);
        for &kd in &[15.0, 20.0] {
            let v = flap(kd / d, d, 0.0);
            assert!((v - 2.0 * (1.0 - 1.0 / kd)).abs() < 1e-5, "kd {kd}: {v}");
        }
        // Dean & Dalrymple's bottom-hinged closed form at kd = 1
        let kd: f64 = 1.0;
        let dd = 4.0 * (kd.sinh() / kd) * (kd * kd.sinh() - kd.cosh() + 1.0)
            / ((2.0 * kd).sinh() + 2.0 * kd);
        assert!((flap(1.0, 1.0, 0.0) - dd).abs() < 1e-14);
        assert!((dd - 0.52808).abs() < 1e-5, "{dd}"); // evaluated by hand
                                                      // the flap makes less wave than the piston for the same stroke at the surface
        for i in 1..50 {
            let kd = i as f64 * 0.1;
            assert!(flap(kd, 1.0, 0.0) < piston(kd));
        }
        // a hinge far below the bed tends to the piston
        let far = flap(1.0, 1.0, -1e4);
        assert!((far - piston(1.0)).abs() < 1e-3, "{far} vs {}", piston(1.0));
    }

    #[test]
    fn flap_closed_form_matches_biesel_integral() {
        let d = 0.7;
        for &k in &[0.5, 2.0, 6.0] {
            for &l in &[-0.5, -0.1, 0.0, 0.2, 0.5] {
                let shape = |z: f64| ((z + d - l) / (d - l)).max(0.0);
                let num = biesel_numeric(k, d, shape, 20_000);
                let closed = flap(k, d, l);
                assert!(
                    (num - closed).abs() < 1e-8,
                    "k {k} l {l}: {num} vs {closed}"
                );
            }
            let num = biesel_numeric(k, d, |_| 1.0, 2000);
            assert!((num - piston(k * d)).abs() < 1e-10);
        }
    }

    #[test]
    fn wavemaker_checks_and_output() {
        assert!(Wavemaker::Piston.validate(0.7).is_ok());
        assert!(Wavemaker::Piston.validate(0.0).is_err());
        assert!(Wavemaker::Flap { hinge_height: -0.2 }.validate(0.7).is_ok());
        assert!(Wavemaker::Flap { hinge_height: 0.7 }.validate(0.7).is_err());
        assert!(Wavemaker::Flap {
            hinge_height: f64::NAN
        }
        .validate(0.7)
        .is_err());
        let f = Wavemaker::Flap { hinge_height: 0.2 };
        assert!((f.output(0.05, 0.7) - (0.1f64).atan()).abs() < 1e-15);
        assert_eq!(Wavemaker::Piston.output(0.05, 0.7), 0.05);
    }
}
