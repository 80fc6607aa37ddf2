//! A NewWave-type linear focused wave group (Tromans, Anaturk & Hagemeijer 1991;
//! docs/physics.md §8.6.5).

use std::f64::consts::{FRAC_PI_2, PI};

use super::irregular::PaddleSignal;
use super::spectrum::{Component, Jonswap};
use super::transfer::Wavemaker;
use super::{positive, WaveGenError};
use crate::waves::wavenumber;

/// One component of the group.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroupComponent {
    /// Frequency \[Hz\].
    pub f: f64,
    /// Angular frequency [rad/s].
    pub omega: f64,
    /// Wavenumber [1/m].
    pub k: f64,
    /// Amplitude `A S(f_i) df / sigma^2` \[m\].
    pub amplitude: f64,
}

/// NewWave: the expected shape of a linear random sea around a crest of height A, the
/// spectrum's autocorrelation scaled to A,
///
/// `eta(x, t) = (A / sigma^2) sum_i S(f_i) df cos(k_i (x - x_f) - omega_i (t - t_f))`,
///
/// over N equally spaced components (band centres, as [`super::Spacing::EqualFrequency`]),
/// with `sigma^2 = sum_i S(f_i) df`, the discrete m0, so that eta(x_f, t_f) = A exactly
/// (every cosine is 1 there and the weights are positive, so |eta| < A elsewhere within one
/// repeat period 1/df). k_i from the linear dispersion relation on depth d.
#[derive(Clone, Debug, PartialEq)]
pub struct FocusedGroup {
    /// Crest amplitude A at the focus \[m\].
    pub amplitude: f64,
    /// Focus position x_f \[m\] (from the paddle's rest position).
    pub x_focus: f64,
    /// Focus time t_f \[s\].
    pub t_focus: f64,
    /// Still-water depth \[m\].
    pub depth: f64,
    /// Gravity [m/s^2].
    pub g: f64,
    /// Band width df \[Hz\].
    pub df: f64,
    /// The discrete variance sigma^2 [m^2].
    pub sigma2: f64,
    /// The components.
    pub components: Vec<GroupComponent>,
}

impl FocusedGroup {
    /// The group of crest `amplitude` focused at `x_focus`, `t_focus`, from `spectrum` over
    /// `[f_min, f_max]` in `n` components, on `depth` under `g`.
    ///
    /// Errors: non-positive amplitude, depth, g, f_min; f_max <= f_min; n = 0; x_focus or
    /// t_focus not finite; no variance in the range.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        spectrum: &Jonswap,
        f_min: f64,
        f_max: f64,
        n: usize,
        amplitude: f64,
        x_focus: f64,
        t_focus: f64,
        depth: f64,
        g: f64,
    ) -> Result<Self, WaveGenError> {
        positive("crest amplitude", amplitude)?;
        positive("depth", depth)?;
        positive("g", g)?;
        positive("f_min", f_min)?;
        positive("f_max", f_max)?;
        if f_max <= f_min || n == 0 {
            return Err(WaveGenError::Invalid(format!(
                "a focused group needs f_min < f_max and n >= 1, got [{f_min}, {f_max}], n = {n}"
            )));
        }
        if !x_focus.is_finite() || !t_focus.is_finite() {
            return Err(WaveGenError::Invalid(format!(
                "the focus ({x_focus} m, {t_focus} s) is not finite"
            )));
        }
        let df = (f_max - f_min) / n as f64;
        let freqs: Vec<f64> = (0..n).map(|i| f_min + (i as f64 + 0.5) * df).collect();
        let dens: Vec<f64> = freqs.iter().map(|&f| spectrum.density(f)).collect();
        let sigma2: f64 = dens.iter().map(|s| s * df).sum();
        if sigma2 <= 0.0 {
            return Err(WaveGenError::Invalid(format!(
                "the spectrum has no variance in [{f_min}, {f_max}] Hz"
            )));
        }
        let components = freqs
            .iter()
            .zip(&dens)
            .map(|(&f, &s)| {
                let omega = 2.0 * PI * f;
                GroupComponent {
                    f,
                    omega,
                    k: wavenumber(omega, depth, g),
                    amplitude: amplitude * s * df / sigma2,
                }
            })
            .collect();
        Ok(Self {
            amplitude,
            x_focus,
            t_focus,
            depth,
            g,
            df,
            sigma2,
            components,
        })
    }

    /// Surface elevation eta(x, t) \[m\].
    pub fn eta(&self, x: f64, t: f64) -> f64 {
        self.components
            .iter()
            .map(|c| c.amplitude * (c.k * (x - self.x_focus) - c.omega * (t - self.t_focus)).cos())
            .sum()
    }

    /// The group's components as wave components for a paddle, with the phases that make
    /// [`PaddleSignal`]'s far field equal to [`FocusedGroup::eta`]: since a paddle component
    /// `(a / TF) cos(omega t + phi)` radiates `a cos(omega t + phi + pi/2 - k x)`,
    /// `phi_i = k_i x_f - omega_i t_f - pi/2` (wrapped into [0, 2 pi)).
    pub fn wave_components(&self) -> Vec<Component> {
        self.components
            .iter()
            .map(|c| Component {
                f: c.f,
                df: self.df,
                amplitude: c.amplitude,
                phase: (c.k * self.x_focus - c.omega * self.t_focus - FRAC_PI_2)
                    .rem_euclid(2.0 * PI),
            })
            .collect()
    }

    /// The paddle signal that makes the group: each component through the `wavemaker`'s
    /// transfer function ([`PaddleSignal::new`]), over `duration` with `ramp_time` ramps.
    /// Choose t_f well inside the duration (the group's components must be small at the
    /// ramps for the focus to be clean).
    pub fn paddle_signal(
        &self,
        wavemaker: Wavemaker,
        duration: f64,
        ramp_time: f64,
    ) -> Result<PaddleSignal, WaveGenError> {
        PaddleSignal::new(
            &self.wave_components(),
            wavemaker,
            self.depth,
            self.g,
            duration,
            ramp_time,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn group() -> FocusedGroup {
        let s = Jonswap::new(0.1, 1.5, 3.3).unwrap();
        FocusedGroup::new(&s, 0.3, 2.3, 200, 0.08, 10.0, 30.0, 0.7, 9.81).unwrap()
    }

    #[test]
    fn crest_at_the_focus() {
        let g = group();
        let a = g.eta(10.0, 30.0);
        assert!((a - 0.08).abs() / 0.08 < 1e-9, "eta at focus {a}");
        let total: f64 = g.components.iter().map(|c| c.amplitude).sum();
        assert!((total - 0.08).abs() < 1e-15);
        // below A everywhere else in space and time (within the 100 s repeat period)
        let mut highest: f64 = 0.0;
        for i in 0..=80 {
            for j in 0..=300 {
                let x = i as f64 * 0.25; // 0..20 m
                let t = j as f64 * 0.2; // 0..60 s
                if i == 40 && j == 150 {
                    continue; // the focus itself
                }
                let e = g.eta(x, t);
                assert!(e.abs() < 0.08, "x {x} t {t}: {e}");
                highest = highest.max(e.abs());
            }
        }
        // a group, not a wall of crests: the envelope has decayed a few periods away
        assert!(highest > 0.07);
        assert!(g.eta(10.0, 30.0 + 10.0 * 1.5).abs() < 0.3 * 0.08);
        assert!(g.eta(10.0, 30.0 - 10.0 * 1.5).abs() < 0.3 * 0.08);
    }

    #[test]
    fn paddle_signal_focuses() {
        let g = group();
        let sig = g.paddle_signal(Wavemaker::Piston, 60.0, 5.0).unwrap();
        // the signal's linear far field is the group
        for &(x, t) in &[(10.0, 30.0), (5.0, 27.3), (14.0, 33.1), (0.0, 12.0)] {
            assert!((sig.eta(x, t) - g.eta(x, t)).abs() < 1e-12, "x {x} t {t}");
        }
        // the paddle is near rest at the ramps, the group being far from the focus there
        let bound = sig.max_excursion();
        for &t in &[2.0, 4.0, 56.0, 58.0] {
            let plain: f64 = sig
                .components
                .iter()
                .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
                .sum();
            assert!(plain.abs() < 0.1 * bound, "t {t}: {plain} of {bound}");
        }
    }

    #[test]
    fn bad_groups() {
        let s = Jonswap::new(0.1, 1.5, 3.3).unwrap();
        assert!(FocusedGroup::new(&s, 0.3, 2.3, 200, 0.0, 10.0, 30.0, 0.7, 9.81).is_err());
        assert!(FocusedGroup::new(&s, 2.3, 0.3, 200, 0.1, 10.0, 30.0, 0.7, 9.81).is_err());
        assert!(FocusedGroup::new(&s, 0.3, 2.3, 0, 0.1, 10.0, 30.0, 0.7, 9.81).is_err());
        assert!(FocusedGroup::new(&s, 0.3, 2.3, 20, 0.1, f64::NAN, 30.0, 0.7, 9.81).is_err());
    }
}
