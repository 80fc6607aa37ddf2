//! The `damping:` section: a passive absorption zone (docs/physics.md §8.7), where the fluid's
//! velocity is relaxed towards zero, more strongly the deeper into the zone, so that a flume
//! can end in a wall or a flat bed instead of a beach.

use super::checks::{check_positive, show};
use crate::error::CaseError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// A damping zone across the whole depth between two abscissae.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DampingZone {
    /// `[start, end]` [m]: the damping is zero at `start` and full at `end` and beyond (away
    /// from `start`); `end < start` makes a zone that deepens towards -x.
    pub x: [f64; 2],
    /// The relaxation rate at full strength, sigma_max [1/s]: the velocity decays as
    /// `exp(-sigma_max w dt)` per step, w rising from 0 to 1 across the zone.
    #[serde(default = "d_strength")]
    pub strength: f64,
}

fn d_strength() -> f64 {
    DEFAULT_STRENGTH
}

/// The default relaxation rate sigma_max [1/s]: about twice the angular frequency of the
/// flume waves the zone is meant for (T 1-3 s), with a zone one to two wavelengths long.
pub const DEFAULT_STRENGTH: f64 = 10.0;

impl DampingZone {
    /// The zone's weight at abscissa `x`: 0 before `start`, `s^2` inside with
    /// `s = (x - start) / (end - start)` (zero slope where the zone begins, so that its edge
    /// reflects little), 1 past `end`.
    pub fn weight(&self, x: f64) -> f64 {
        weight((x - self.x[0]) / (self.x[1] - self.x[0]))
    }

    /// Checks the zone's numbers (the error names `damping.x` or `damping.strength`).
    pub fn validate(&self, file: &Path, text: &str) -> Result<(), CaseError> {
        let [a, b] = self.x;
        if !(a.is_finite() && b.is_finite()) || a == b {
            return Err(CaseError::at_field(
                file,
                text,
                "damping.x",
                format!(
                    "must be two different finite abscissae [start, end], got [{}, {}]",
                    show(a),
                    show(b)
                ),
            ));
        }
        check_positive(file, text, "damping.strength", self.strength)
    }

    /// Checks that the zone lies within `[x_min, x_max]` (the flume or the domain), naming
    /// `what` in the message.
    pub fn check_within(
        &self,
        file: &Path,
        text: &str,
        x_min: f64,
        x_max: f64,
        what: &str,
    ) -> Result<(), CaseError> {
        let (lo, hi) = (self.x[0].min(self.x[1]), self.x[0].max(self.x[1]));
        let tol = 1e-9 * (1.0 + x_max.abs().max(x_min.abs()));
        if lo < x_min - tol || hi > x_max + tol {
            return Err(CaseError::at_field(
                file,
                text,
                "damping.x",
                format!(
                    "the damping zone [{}, {}] m is not inside {what}, x in [{}, {}] m",
                    show(self.x[0]),
                    show(self.x[1]),
                    show(x_min),
                    show(x_max)
                ),
            ));
        }
        Ok(())
    }
}

/// The zone's profile over the normalised depth `s`: 0 for s <= 0, s^2 on (0, 1), 1 for
/// s >= 1 (NaN gives 0).
pub fn weight(s: f64) -> f64 {
    if s >= 1.0 {
        1.0
    } else if s > 0.0 {
        s * s
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_weight_rises_from_the_start_to_the_end() {
        let z = DampingZone {
            x: [4.0, 6.0],
            strength: 10.0,
        };
        assert_eq!(z.weight(3.0), 0.0);
        assert_eq!(z.weight(4.0), 0.0);
        assert!((z.weight(5.0) - 0.25).abs() < 1e-15);
        assert_eq!(z.weight(6.0), 1.0);
        assert_eq!(z.weight(9.0), 1.0);
        // a zone facing -x
        let r = DampingZone {
            x: [2.0, 0.0],
            strength: 10.0,
        };
        assert_eq!(r.weight(3.0), 0.0);
        assert!((r.weight(1.0) - 0.25).abs() < 1e-15);
        assert_eq!(r.weight(-1.0), 1.0);
        assert_eq!(weight(f64::NAN), 0.0);
    }

    #[test]
    fn bad_zones_name_their_field() {
        let text = "damping:\n  x: [4.0, 4.0]\n  strength: -1\n";
        let f = Path::new("case.yaml");
        let z = DampingZone {
            x: [4.0, 4.0],
            strength: 10.0,
        };
        let e = z.validate(f, text).unwrap_err().to_string();
        assert!(e.contains("damping.x") && e.contains("case.yaml:2:"), "{e}");
        let z = DampingZone {
            x: [4.0, 6.0],
            strength: -1.0,
        };
        let e = z.validate(f, text).unwrap_err().to_string();
        assert!(
            e.contains("damping.strength") && e.contains("case.yaml:3:"),
            "{e}"
        );
        let z = DampingZone {
            x: [4.0, 16.0],
            strength: 1.0,
        };
        let e = z
            .check_within(f, text, 0.0, 12.0, "the flume")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not inside the flume"), "{e}");
        assert!(z.check_within(f, text, 0.0, 16.0, "the flume").is_ok());
    }
}
