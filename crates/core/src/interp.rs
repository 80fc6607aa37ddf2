//! MeasureTool-style interpolation (docs/physics.md §9.1-9.2): Shepard-normalised Wendland
//! sums over fluid particles, and the free-surface elevation by the kernel-sum crossing along a
//! vertical.
//!
//! The solver's gauges and `post` both sample through [`Sampler`], so they cannot disagree.

use crate::error::CaseError;
use crate::grid::CellGrid;
use crate::kernel::Wendland;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Which kernel-sum crossing along a vertical is the free surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Crossing {
    /// The first drop below the threshold after being above it, walking up (ignores spray).
    #[default]
    First,
    /// The highest such drop (MeasureTool's rule).
    Highest,
}

/// Thresholds and steps of the interpolation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InterpSettings {
    /// A point whose Shepard sum `sum_b W V_b` is below this has no fluid (written empty).
    pub threshold: f64,
    /// Kernel-sum level that marks the free surface. With 0.5 the crossing lies on the true
    /// surface (top row + dp/2) on a perfect lattice; MeasureTool's 0.4 lies about 0.22 dp above.
    pub surface_threshold: f64,
    /// Vertical step of the elevation search as a fraction of dp (default 0.25; at least
    /// [`MIN_STEP_DP`]).
    pub step_dp: f64,
    /// Which crossing is the surface.
    pub crossing: Crossing,
}

/// The smallest `step_dp`. The search costs one kernel sum per step, (z range) / (step_dp dp)
/// of them per gauge and frame: at the default 0.25 a 2.4 m search at dp 0.02 takes 480 steps,
/// at 1e-3 120 000. A finer step gains nothing: the linear interpolation between steps is
/// already within 0.002 dp of its limit at dp/4 (docs/physics.md §9.2), and f32 frame
/// positions resolve no finer than about 1e-6 m. A step of 1e-12 dp would take 1e14 steps
/// (days per gauge).
pub const MIN_STEP_DP: f64 = 1e-3;

fn d_threshold() -> f64 {
    0.5
}

impl Default for InterpSettings {
    fn default() -> Self {
        Self {
            threshold: d_threshold(),
            surface_threshold: d_threshold(),
            step_dp: 0.25,
            crossing: Crossing::First,
        }
    }
}

impl InterpSettings {
    /// Checks the settings; `prefix` is the dotted field of this section.
    pub fn validate(&self, file: &Path, text: &str, prefix: &str) -> Result<(), CaseError> {
        for (k, v) in crate::named_fields!(self; threshold, surface_threshold, step_dp) {
            if !(v.is_finite() && v > 0.0) {
                return Err(CaseError::at_field(
                    file,
                    text,
                    &format!("{prefix}.{k}"),
                    format!("must be a positive number, got {v}"),
                ));
            }
        }
        if self.step_dp < MIN_STEP_DP {
            return Err(CaseError::at_field(
                file,
                text,
                &format!("{prefix}.step_dp"),
                format!(
                    "{:e} dp is too fine a step: at least {MIN_STEP_DP} (the search takes one kernel sum per step, and below 1e-3 dp the surface it finds no longer changes; the default is 0.25)",
                    self.step_dp
                ),
            ));
        }
        Ok(())
    }
}

/// Interpolated values at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Shepard sum `sum_b W V_b` (about 1 inside the fluid).
    pub kernel_sum: f64,
    /// Velocity [m/s], or None where there is no fluid.
    pub vel: Option<[f64; 2]>,
    /// Pressure [Pa].
    pub press: Option<f64>,
    /// Density [kg/m^3].
    pub rho: Option<f64>,
}

/// Fluid particles of one frame, bucketed for sampling.
pub struct Sampler<'a> {
    pos: &'a [[f64; 2]],
    vel: &'a [[f32; 2]],
    rho: &'a [f32],
    press: &'a [f32],
    mass: f64,
    kernel: Wendland<f64>,
    dp: f64,
    grid: CellGrid,
    /// Settings in use.
    pub settings: InterpSettings,
}

impl<'a> Sampler<'a> {
    /// A sampler over fluid particles only (pass the fluid subset), of mass `mass`, smoothing
    /// length `h` and spacing `dp`.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        pos: &'a [[f64; 2]],
        vel: &'a [[f32; 2]],
        rho: &'a [f32],
        press: &'a [f32],
        mass: f64,
        h: f64,
        dp: f64,
        settings: InterpSettings,
    ) -> Self {
        Self {
            pos,
            vel,
            rho,
            press,
            mass,
            kernel: Wendland::new(h),
            dp,
            grid: CellGrid::new(pos, 2.0 * h),
            settings,
        }
    }

    /// The Shepard sum `sum_b W(x - x_b) V_b` at `x`.
    pub fn kernel_sum(&self, x: [f64; 2]) -> f64 {
        let mut s = 0.0;
        self.grid.for_each_near(x, |b| {
            let r = dist(x, self.pos[b]);
            s += self.kernel.w(r) * self.mass / self.rho[b] as f64;
        });
        s
    }

    /// Shepard-normalised velocity, pressure and density at `x`.
    pub fn sample(&self, x: [f64; 2]) -> Sample {
        self.sample_above(x, self.settings.threshold)
    }

    /// As [`Sampler::sample`], with no fluid only where the Shepard sum is below `threshold`
    /// (a point on a wall sees half the kernel's support in the water: post's face sensors use
    /// half the settings' threshold).
    pub fn sample_above(&self, x: [f64; 2], threshold: f64) -> Sample {
        let (mut s, mut u, mut v, mut p, mut rho) = (0.0, 0.0, 0.0, 0.0, 0.0);
        self.grid.for_each_near(x, |b| {
            let r = dist(x, self.pos[b]);
            let wv = self.kernel.w(r) * self.mass / self.rho[b] as f64;
            if wv > 0.0 {
                s += wv;
                u += wv * self.vel[b][0] as f64;
                v += wv * self.vel[b][1] as f64;
                p += wv * self.press[b] as f64;
                rho += wv * self.rho[b] as f64;
            }
        });
        if s < threshold {
            return Sample {
                kernel_sum: s,
                vel: None,
                press: None,
                rho: None,
            };
        }
        Sample {
            kernel_sum: s,
            vel: Some([u / s, v / s]),
            press: Some(p / s),
            rho: Some(rho / s),
        }
    }

    /// Free-surface elevation at `x`, searching z from `z_from` up to `z_to` with the settings'
    /// step: where the kernel sum drops below `surface_threshold` after being above it, linearly
    /// interpolated between the two points. None when no crossing is found.
    pub fn elevation(&self, x: f64, z_from: f64, z_to: f64) -> Option<f64> {
        let step = self.settings.step_dp * self.dp;
        let thr = self.settings.surface_threshold;
        let steps = ((z_to - z_from) / step).ceil().max(1.0);
        if !steps.is_finite() {
            // a NaN or infinite range or step: nothing to search (and no endless loop)
            return None;
        }
        let n = steps as usize;
        let mut prev: Option<(f64, f64)> = None;
        let mut seen_fluid = false;
        let mut found = None;
        for i in 0..=n {
            let z = z_from + i as f64 * step;
            let s = self.kernel_sum([x, z]);
            if let Some((zp, sp)) = prev {
                if seen_fluid && sp >= thr && s < thr {
                    let zc = zp + (sp - thr) / (sp - s) * (z - zp);
                    found = Some(zc);
                    if self.settings.crossing == Crossing::First {
                        return found;
                    }
                }
            }
            if s >= thr {
                seen_fluid = true;
            }
            prev = Some((z, s));
        }
        found
    }
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Lattice {
        pos: Vec<[f64; 2]>,
        vel: Vec<[f32; 2]>,
        rho: Vec<f32>,
        press: Vec<f32>,
    }

    /// A block of fluid on a lattice, columns x in (0, 1), rows z = dp/2 .. top row.
    fn lattice(dp: f64, rows: usize) -> Lattice {
        let mut l = Lattice {
            pos: vec![],
            vel: vec![],
            rho: vec![],
            press: vec![],
        };
        let cols = (1.0 / dp).round() as usize;
        for j in 0..rows {
            for i in 0..cols {
                let (x, z) = ((i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp);
                l.pos.push([x, z]);
                l.vel.push([(2.0 * x) as f32, 0.5]);
                l.rho.push(1000.0);
                l.press
                    .push((1000.0 * 9.81 * (rows as f64 * dp - z)) as f32);
            }
        }
        l
    }

    impl Lattice {
        /// A sampler over this lattice with water's particle mass for spacing `dp`.
        fn sampler(&self, dp: f64, h: f64, set: InterpSettings) -> Sampler<'_> {
            Sampler::new(
                &self.pos,
                &self.vel,
                &self.rho,
                &self.press,
                1000.0 * dp * dp,
                h,
                dp,
                set,
            )
        }
    }

    #[test]
    fn shepard_reproduces_linear_fields_inside() {
        let dp = 0.02;
        let l = lattice(dp, 30);
        let s = l.sampler(dp, 1.2 * 2f64.sqrt() * dp, InterpSettings::default());
        let smp = s.sample([0.5013, 0.3037]);
        assert!(
            (smp.kernel_sum - 1.0).abs() < 0.01,
            "sum {}",
            smp.kernel_sum
        );
        let v = smp.vel.unwrap();
        assert!((v[0] - 2.0 * 0.5013).abs() < 1e-3 && (v[1] - 0.5).abs() < 1e-6);
        let p = smp.press.unwrap();
        assert!((p - 1000.0 * 9.81 * (0.6 - 0.3037)).abs() < 5.0, "p {p}");
        // Outside the fluid: no values, not zeros.
        let out = s.sample([0.5, 1.0]);
        assert!(out.vel.is_none() && out.press.is_none());
    }

    #[test]
    fn elevation_on_a_lattice() {
        let dp = 0.02;
        let rows = 30; // true surface at 0.6
        let l = lattice(dp, rows);
        let h = 1.2 * 2f64.sqrt() * dp;
        let mut set = InterpSettings::default();
        let s = l.sampler(dp, h, set);
        let eta = s.elevation(0.5, 0.3, 0.8).unwrap();
        assert!((eta - 0.6).abs() < 0.06 * dp, "threshold 0.5: {eta}");
        set.surface_threshold = 0.4;
        let s = l.sampler(dp, h, set);
        let eta4 = s.elevation(0.5, 0.3, 0.8).unwrap();
        assert!(
            (eta4 - 0.6 - 0.22 * dp).abs() < 0.06 * dp,
            "threshold 0.4: {}",
            (eta4 - 0.6) / dp
        );
        // no fluid at all: none
        assert!(s.elevation(3.0, 0.0, 1.0).is_none());
    }

    #[test]
    fn first_crossing_ignores_spray() {
        let dp = 0.02;
        let mut l = lattice(dp, 30);
        // a blob of spray well above the surface
        for j in 0..4 {
            for i in 0..4 {
                l.pos.push([0.45 + i as f64 * dp, 0.9 + j as f64 * dp]);
                l.vel.push([0.0, 0.0]);
                l.rho.push(1000.0);
                l.press.push(0.0);
            }
        }
        let h = 1.2 * 2f64.sqrt() * dp;
        let mut set = InterpSettings::default();
        let s = l.sampler(dp, h, set);
        assert!((s.elevation(0.5, 0.1, 1.2).unwrap() - 0.6).abs() < 0.1 * dp);
        set.crossing = Crossing::Highest;
        let s = l.sampler(dp, h, set);
        assert!(s.elevation(0.5, 0.1, 1.2).unwrap() > 0.9);
    }

    #[test]
    fn settings_bound_the_step_and_a_bad_range_searches_nothing() {
        let file = Path::new("lines.yaml");
        let text = "interp:\n  step_dp: 1e-12\n";
        let set = InterpSettings {
            step_dp: 1e-12,
            ..Default::default()
        };
        let e = set.validate(file, text, "interp").unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.line),
            ("interp.step_dp", Some(2)),
            "{e}"
        );
        assert!(e.message.contains("at least 0.001"), "{e}");
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 5e-324] {
            let s = InterpSettings {
                step_dp: bad,
                ..Default::default()
            };
            assert!(s.validate(file, text, "interp").is_err(), "{bad}");
        }
        InterpSettings {
            step_dp: MIN_STEP_DP,
            ..Default::default()
        }
        .validate(file, text, "interp")
        .unwrap();
        // an infinite or NaN search range ends at once
        let l = lattice(0.02, 5);
        let s = Sampler::new(
            &l.pos,
            &l.vel,
            &l.rho,
            &l.press,
            0.4,
            0.034,
            0.02,
            InterpSettings::default(),
        );
        assert!(s.elevation(0.5, 0.0, f64::INFINITY).is_none());
        assert!(s.elevation(0.5, f64::NAN, 1.0).is_none());
    }
}
