//! Host-side wave generation for a numerical flume (docs/physics.md §8.6): sea-state spectra
//! and their discretisation ([`spectrum`]), first-order wavemaker transfer functions
//! ([`transfer`]), the irregular paddle signal and its CSV text ([`irregular`]), Goring's
//! solitary-wave piston trajectory ([`solitary`]), a NewWave-type focused group
//! ([`focused`]) and the irregular signal's second-order subharmonic correction
//! ([`subharmonic`]).
//!
//! Plain f64 numerics, not yet wired into the case file, gencase or the solver. Conventions as
//! in [`crate::waves`]: x along the flume from the paddle's face at rest, z up, SI units.

pub mod focused;
pub mod irregular;
pub mod solitary;
pub mod spectrum;
pub mod subharmonic;
pub mod transfer;

pub use focused::FocusedGroup;
pub use irregular::{signal_csv, PaddleSignal};
pub use solitary::GoringPaddle;
pub use spectrum::{discretise, random_phases, Component, Jonswap, Spacing};
pub use transfer::Wavemaker;

/// A bad argument to one of the wave-generation functions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WaveGenError {
    /// A parameter that must be finite and strictly positive is not.
    #[error("{name} must be finite and > 0, got {value}")]
    NotPositive {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A parameter outside its admissible range.
    #[error("{name} = {value} is out of range: {reason}")]
    OutOfRange {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is not admissible.
        reason: &'static str,
    },
    /// Some other inconsistent input.
    #[error("{0}")]
    Invalid(String),
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, WaveGenError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(WaveGenError::NotPositive { name, value })
    }
}

/// Checks that `value` is finite and >= 0.
pub(crate) fn non_negative(name: &'static str, value: f64) -> Result<f64, WaveGenError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(WaveGenError::OutOfRange {
            name,
            value,
            reason: "must be finite and >= 0",
        })
    }
}

/// The ramp of [`crate::waves::PistonLaw`], `f(s) = 1 - (1 - s)^3 (1 + 3 s)` with
/// `s = t / ramp_time` (docs/physics.md §8.2): 0 for t <= 0, 1 for t >= ramp_time, zero slope
/// at both ends. Returns `(f, df/dt)`; a `ramp_time` <= 0 means no ramp (f = 1
/// for all t).
pub fn ramp(t: f64, ramp_time: f64) -> (f64, f64) {
    if ramp_time <= 0.0 || t >= ramp_time {
        return (1.0, 0.0);
    }
    if t <= 0.0 {
        return (0.0, 0.0);
    }
    let s = t / ramp_time;
    let f = 1.0 - (1.0 - s).powi(3) * (1.0 + 3.0 * s);
    let df = 12.0 * s * (1.0 - s).powi(2) / ramp_time;
    (f, df)
}

/// Simpson's rule for `f` over [a, b] with `n` (even) intervals (the wave-generation tests'
/// quadrature over the depth).
#[cfg(test)]
pub(crate) fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let mut sum = f(a) + f(b);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(a + i as f64 * h);
    }
    sum * h / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::PistonLaw;

    #[test]
    fn ramp_is_piston_laws() {
        // PistonLaw with zero stroke phase: position = f(t) S0/2 sin(omega t)
        let p = PistonLaw::madsen(0.2, 1.31, 1.4, 9.81, 1, 0.0, 2.0);
        for i in 1..60 {
            let t = i as f64 * 0.05;
            let plain = 0.5 * p.stroke * (p.omega * t).sin();
            if plain.abs() > 1e-3 {
                let f = p.position(t) / plain;
                assert!((f - ramp(t, p.ramp_time).0).abs() < 1e-12, "t {t}");
            }
        }
        assert_eq!(ramp(-1.0, 2.0), (0.0, 0.0));
        assert_eq!(ramp(3.0, 2.0), (1.0, 0.0));
        assert_eq!(ramp(0.5, 0.0), (1.0, 0.0));
    }

    #[test]
    fn checks() {
        assert!(positive("x", 1.0).is_ok());
        assert!(positive("x", 0.0).is_err());
        assert!(positive("x", f64::NAN).is_err());
        assert!(non_negative("x", 0.0).is_ok());
        assert!(non_negative("x", -1.0).is_err());
    }
}
