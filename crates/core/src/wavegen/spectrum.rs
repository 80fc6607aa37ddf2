//! Sea-state variance spectra (Pierson-Moskowitz, JONSWAP) and their discretisation into
//! N linear components with seeded random phases (docs/physics.md §8.6.1).

use std::f64::consts::PI;

use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

use super::{positive, WaveGenError};

/// Pierson-Moskowitz spectrum in its Hs-Tp form (as in DNV-RP-C205 §3.5.5 and Goda 2000):
///
/// `S(f) = (5/16) Hs^2 fp^4 f^-5 exp(-5/4 (fp/f)^4)`, `fp = 1/Tp`,
///
/// whose zeroth moment is exactly Hs^2/16 (substitute u = f^-4). Variance density in m^2/Hz;
/// 0 for f <= 0.
pub fn pierson_moskowitz(hs: f64, tp: f64, f: f64) -> f64 {
    if f <= 0.0 {
        return 0.0;
    }
    let fp = 1.0 / tp;
    let nu = fp / f;
    5.0 / 16.0 * hs * hs * fp.powi(4) * f.powi(-5) * (-1.25 * nu.powi(4)).exp()
}

/// JONSWAP peak-shape width: 0.07 below the peak, 0.09 above (Hasselmann et al. 1973).
pub fn jonswap_sigma(f: f64, fp: f64) -> f64 {
    if f <= fp {
        0.07
    } else {
        0.09
    }
}

/// The approximate JONSWAP normalising factor of DNV-RP-C205 (eq. 3.5.5.2),
/// `A_gamma = 1 - 0.287 ln(gamma)`, for comparison only: [`Jonswap`] normalises numerically.
pub fn dnv_normalising_factor(gamma: f64) -> f64 {
    1.0 - 0.287 * gamma.ln()
}

/// A JONSWAP spectrum (Hasselmann et al. 1973) in the Hs-Tp form
///
/// `S(f) = C(gamma) S_PM(f) gamma^r`,  `r = exp(-(f - fp)^2 / (2 sigma^2 fp^2))`,
///
/// with sigma 0.07 / 0.09 ([`jonswap_sigma`]) and the normalising factor C(gamma) computed
/// numerically so that `4 sqrt(m0) = Hs` exactly (to about 1e-10), rather than with the
/// approximate DNV factor `1 - 0.287 ln gamma` or Goda's fit. Since S_PM integrates to
/// Hs^2/16 exactly, `1/C = 1 + 5 ∫ nu^-5 exp(-5/4 nu^-4) (gamma^r - 1) dnu` (nu = f/fp),
/// evaluated by Simpson's rule over nu in [0.3, 3], outside which gamma^r - 1 < 1e-30.
/// gamma = 1 gives the Pierson-Moskowitz spectrum with C = 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jonswap {
    /// Significant wave height Hs = Hm0 \[m\].
    pub hs: f64,
    /// Peak period Tp \[s\].
    pub tp: f64,
    /// Peak-enhancement factor gamma (1 = Pierson-Moskowitz).
    pub gamma: f64,
    /// The normalising factor C(gamma).
    pub norm: f64,
}

impl Jonswap {
    /// The JONSWAP spectrum for `hs` > 0, `tp` > 0 and `1 <= gamma <= 20`.
    pub fn new(hs: f64, tp: f64, gamma: f64) -> Result<Self, WaveGenError> {
        positive("Hs", hs)?;
        positive("Tp", tp)?;
        if !(gamma.is_finite() && (1.0..=20.0).contains(&gamma)) {
            return Err(WaveGenError::OutOfRange {
                name: "gamma",
                value: gamma,
                reason: "the JONSWAP peak factor must lie in [1, 20]",
            });
        }
        let norm = if gamma == 1.0 {
            1.0
        } else {
            let n = 4000;
            let (a, b) = (0.3, 3.0);
            let h = (b - a) / n as f64;
            let g = |nu: f64| {
                let sigma = if nu <= 1.0 { 0.07 } else { 0.09 };
                let r = (-(nu - 1.0).powi(2) / (2.0 * sigma * sigma)).exp();
                nu.powi(-5) * (-1.25 * nu.powi(-4)).exp() * (gamma.powf(r) - 1.0)
            };
            let mut sum = g(a) + g(b);
            for i in 1..n {
                let w = if i % 2 == 1 { 4.0 } else { 2.0 };
                sum += w * g(a + i as f64 * h);
            }
            1.0 / (1.0 + 5.0 * sum * h / 3.0)
        };
        Ok(Self {
            hs,
            tp,
            gamma,
            norm,
        })
    }

    /// The Pierson-Moskowitz spectrum, JONSWAP with gamma = 1.
    pub fn pierson_moskowitz(hs: f64, tp: f64) -> Result<Self, WaveGenError> {
        Self::new(hs, tp, 1.0)
    }

    /// Peak frequency fp = 1/Tp \[Hz\].
    pub fn peak_frequency(&self) -> f64 {
        1.0 / self.tp
    }

    /// Variance density S(f) [m^2/Hz]; 0 for f <= 0.
    pub fn density(&self, f: f64) -> f64 {
        if f <= 0.0 {
            return 0.0;
        }
        let fp = self.peak_frequency();
        let sigma = jonswap_sigma(f, fp);
        let r = (-(f - fp).powi(2) / (2.0 * sigma * sigma * fp * fp)).exp();
        self.norm * pierson_moskowitz(self.hs, self.tp, f) * self.gamma.powf(r)
    }

    /// The zeroth moment m0 = Hs^2 / 16 [m^2] (exact by construction).
    pub fn m0(&self) -> f64 {
        self.hs * self.hs / 16.0
    }
}

/// How the frequency range is cut into components.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spacing {
    /// N bands of equal width df = (f_max - f_min)/N, each component at its band's centre,
    /// amplitude `a_i = sqrt(2 S(f_i) df)`. The signal repeats after 1/df.
    EqualFrequency,
    /// N bands of equal variance (the cumulative variance over [f_min, f_max] cut into N equal
    /// parts), each component at its band's variance median, amplitude `a_i = sqrt(2 m0_band)`
    /// (= sqrt(2 S df_i) integrated over the band); the frequencies are incommensurate, so the
    /// signal does not repeat.
    EqualEnergy,
}

/// One linear wave component of a discretised spectrum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Component {
    /// Frequency f_i \[Hz\].
    pub f: f64,
    /// Band width df_i \[Hz\].
    pub df: f64,
    /// Surface-elevation amplitude a_i \[m\].
    pub amplitude: f64,
    /// Phase phi_i in [0, 2 pi) \[rad\].
    pub phase: f64,
}

/// `n` phases uniform in [0, 2 pi), reproducible from `seed`: the PCG-XSL-RR 128/64 generator
/// (`rand_pcg::Pcg64`, O'Neill 2014) seeded by `SeedableRng::seed_from_u64`, one f64 per
/// phase from `rand`'s standard [0, 1) distribution. The same seed gives the same phases on
/// every platform and `rand_pcg` version 0.10.x.
pub fn random_phases(n: usize, seed: u64) -> Vec<f64> {
    let mut rng = Pcg64::seed_from_u64(seed);
    (0..n).map(|_| 2.0 * PI * rng.random::<f64>()).collect()
}

/// Discretises `spectrum` over `[f_min, f_max]` into `n` components with the given
/// [`Spacing`] and random phases from `seed` ([`random_phases`]).
///
/// Errors: `0 < f_min < f_max` finite and `n >= 1` are required.
pub fn discretise(
    spectrum: &Jonswap,
    f_min: f64,
    f_max: f64,
    n: usize,
    spacing: Spacing,
    seed: u64,
) -> Result<Vec<Component>, WaveGenError> {
    positive("f_min", f_min)?;
    positive("f_max", f_max)?;
    if f_max <= f_min {
        return Err(WaveGenError::Invalid(format!(
            "the frequency range needs f_min < f_max, got [{f_min}, {f_max}]"
        )));
    }
    if n == 0 {
        return Err(WaveGenError::Invalid(
            "a spectrum needs at least one component".into(),
        ));
    }
    let phases = random_phases(n, seed);
    match spacing {
        Spacing::EqualFrequency => {
            let df = (f_max - f_min) / n as f64;
            Ok(phases
                .into_iter()
                .enumerate()
                .map(|(i, phase)| {
                    let f = f_min + (i as f64 + 0.5) * df;
                    Component {
                        f,
                        df,
                        amplitude: (2.0 * spectrum.density(f) * df).sqrt(),
                        phase,
                    }
                })
                .collect())
        }
        Spacing::EqualEnergy => {
            // cumulative variance on a fine grid (trapezoid), inverted by linear interpolation
            let m = 200 * n.max(50);
            let h = (f_max - f_min) / m as f64;
            let mut cum = Vec::with_capacity(m + 1);
            cum.push(0.0);
            let mut prev = spectrum.density(f_min);
            for j in 1..=m {
                let s = spectrum.density(f_min + j as f64 * h);
                cum.push(cum[j - 1] + 0.5 * (prev + s) * h);
                prev = s;
            }
            let total = cum[m];
            if total <= 0.0 {
                return Err(WaveGenError::Invalid(format!(
                    "the spectrum has no variance in [{f_min}, {f_max}] Hz"
                )));
            }
            let invert = |target: f64| -> f64 {
                let j = cum.partition_point(|&c| c < target).clamp(1, m);
                let (c0, c1) = (cum[j - 1], cum[j]);
                let w = if c1 > c0 {
                    (target - c0) / (c1 - c0)
                } else {
                    0.5
                };
                f_min + (j as f64 - 1.0 + w) * h
            };
            let band = total / n as f64;
            let amplitude = (2.0 * band).sqrt();
            Ok(phases
                .into_iter()
                .enumerate()
                .map(|(i, phase)| {
                    let lo = if i == 0 {
                        f_min
                    } else {
                        invert(i as f64 * band)
                    };
                    let hi = if i + 1 == n {
                        f_max
                    } else {
                        invert((i + 1) as f64 * band)
                    };
                    Component {
                        f: invert((i as f64 + 0.5) * band),
                        df: hi - lo,
                        amplitude,
                        phase,
                    }
                })
                .collect())
        }
    }
}

/// Hm0 = 4 sqrt(sum a_i^2 / 2) of a set of components \[m\].
pub fn hm0(components: &[Component]) -> f64 {
    4.0 * (components
        .iter()
        .map(|c| 0.5 * c.amplitude * c.amplitude)
        .sum::<f64>())
    .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// m0 by the trapezoid rule on a log grid over [fp/20, 50 fp] plus the analytic f^-5 tail:
    /// independent of the Simpson normalisation in `Jonswap::new`.
    fn m0_by_quadrature(s: &Jonswap) -> f64 {
        let fp = s.peak_frequency();
        let (a, b) = ((fp / 20.0).ln(), (50.0 * fp).ln());
        let n = 200_000;
        let h = (b - a) / n as f64;
        let mut sum = 0.0;
        for i in 0..=n {
            let f = (a + i as f64 * h).exp();
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            sum += w * s.density(f) * f; // df = f dln f
        }
        let tail = s.norm * 5.0 / 64.0 * s.hs * s.hs * (fp / (50.0 * fp)).powi(4);
        sum * h + tail
    }

    #[test]
    fn normalisation_gives_hs() {
        for &gamma in &[1.0, 3.3, 7.0] {
            let s = Jonswap::new(0.1, 1.5, gamma).unwrap();
            let hm0 = 4.0 * m0_by_quadrature(&s).sqrt();
            assert!((hm0 - 0.1).abs() / 0.1 < 0.01, "gamma {gamma}: Hm0 {hm0}");
            // in fact far better than 1 %
            assert!((hm0 - 0.1).abs() / 0.1 < 1e-5, "gamma {gamma}: Hm0 {hm0}");
        }
        // gamma 1 is Pierson-Moskowitz
        let s = Jonswap::pierson_moskowitz(2.0, 8.0).unwrap();
        for &f in &[0.05, 0.125, 0.3] {
            assert_eq!(s.density(f), pierson_moskowitz(2.0, 8.0, f));
        }
        // the numerical factor is near the DNV approximation (which is good to a few %)
        let c = Jonswap::new(1.0, 10.0, 3.3).unwrap().norm;
        let dnv = dnv_normalising_factor(3.3);
        assert!((c - dnv).abs() / dnv < 0.03, "C {c} vs DNV {dnv}");
        // the peak is at fp
        let s = Jonswap::new(0.1, 1.5, 3.3).unwrap();
        let fp = s.peak_frequency();
        assert!(s.density(fp) > s.density(fp * 0.99));
        assert!(s.density(fp) > s.density(fp * 1.01));
    }

    #[test]
    fn bad_spectra() {
        assert!(Jonswap::new(0.0, 1.5, 3.3).is_err());
        assert!(Jonswap::new(0.1, -1.5, 3.3).is_err());
        assert!(Jonswap::new(0.1, 1.5, 0.5).is_err());
        assert!(Jonswap::new(0.1, 1.5, f64::NAN).is_err());
        let s = Jonswap::new(0.1, 1.5, 3.3).unwrap();
        assert!(discretise(&s, 0.0, 2.0, 10, Spacing::EqualFrequency, 1).is_err());
        assert!(discretise(&s, 2.0, 1.0, 10, Spacing::EqualFrequency, 1).is_err());
        assert!(discretise(&s, 0.3, 2.0, 0, Spacing::EqualEnergy, 1).is_err());
    }

    #[test]
    fn seeds_reproduce() {
        let a = random_phases(200, 42);
        let b = random_phases(200, 42);
        let c = random_phases(200, 43);
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!(a.iter().zip(&c).filter(|(x, y)| x == y).count() == 0);
        assert!(a.iter().all(|&p| (0.0..2.0 * PI).contains(&p)));
        // roughly uniform: the mean phase near pi
        let mean = a.iter().sum::<f64>() / a.len() as f64;
        assert!((mean - PI).abs() < 0.5, "mean {mean}");
        // the components carry them
        let s = Jonswap::new(0.1, 1.5, 3.3).unwrap();
        let k1 = discretise(&s, 0.3, 2.3, 200, Spacing::EqualFrequency, 42).unwrap();
        let k2 = discretise(&s, 0.3, 2.3, 200, Spacing::EqualFrequency, 42).unwrap();
        let k3 = discretise(&s, 0.3, 2.3, 200, Spacing::EqualFrequency, 7).unwrap();
        assert_eq!(k1, k2);
        assert_ne!(k1, k3);
        assert!(k1.iter().zip(&a).all(|(k, &p)| k.phase == p));
    }

    #[test]
    fn equal_frequency_components() {
        let s = Jonswap::new(0.1, 1.5, 3.3).unwrap();
        let k = discretise(&s, 0.3, 2.3, 200, Spacing::EqualFrequency, 1).unwrap();
        assert_eq!(k.len(), 200);
        assert!((k[0].f - 0.305).abs() < 1e-12);
        assert!((k[199].f - 2.295).abs() < 1e-12);
        for c in &k {
            assert!((c.df - 0.01).abs() < 1e-12);
            let a = (2.0 * s.density(c.f) * c.df).sqrt();
            assert!((c.amplitude - a).abs() < 1e-15);
        }
        // nearly all the variance lies in [0.3, 2.3] Hz
        let h = hm0(&k);
        assert!((h - 0.1).abs() / 0.1 < 0.01, "Hm0 {h}");
    }

    #[test]
    fn equal_energy_components() {
        let s = Jonswap::new(0.1, 1.5, 3.3).unwrap();
        let k = discretise(&s, 0.3, 2.3, 100, Spacing::EqualEnergy, 5).unwrap();
        assert_eq!(k.len(), 100);
        assert!(k.windows(2).all(|w| w[1].f > w[0].f));
        assert!(k.iter().all(|c| c.f > 0.3 && c.f < 2.3 && c.df > 0.0));
        let width: f64 = k.iter().map(|c| c.df).sum();
        assert!((width - 2.0).abs() < 1e-9, "bands cover the range: {width}");
        // equal variance, and a_i^2/2 close to S(f_i) df_i where the bands are narrow
        let a0 = k[0].amplitude;
        assert!(k.iter().all(|c| c.amplitude == a0));
        let mid = &k[50];
        let local = s.density(mid.f) * mid.df;
        assert!((0.5 * a0 * a0 - local).abs() / local < 0.02);
        // bands are narrowest near the peak
        let narrowest = k
            .iter()
            .min_by(|a, b| a.df.partial_cmp(&b.df).unwrap())
            .unwrap();
        assert!(
            (narrowest.f - s.peak_frequency()).abs() < 0.05,
            "{narrowest:?}"
        );
        let h = hm0(&k);
        assert!((h - 0.1).abs() / 0.1 < 0.01, "Hm0 {h}");
    }
}
