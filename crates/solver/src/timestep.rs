//! The variable time step (docs/physics.md §5.2), as DualSPHysics chooses it:
//! `dt = CFL min(dt_f, dt_cv)`, `dt_f = sqrt(h / max|a|)` over fluid (acceleration without
//! gravity), `dt_cv = h / (max(c0, 10 v_max) + h max_ab (v_ab . r_ab)/(r^2 + eta^2))`, the last
//! maximum over separating pairs only, and at most `0.125 h^2 / nu` with a laminar viscosity;
//! the next step uses the smaller of the predictor's and the
//! corrector's values, floored at dt_min (with a count of how often the floor bit).

use crate::step::backend::{StageStats, StepStats};
use crate::step::SimParams;

/// What the dt formula needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DtParams {
    /// Smoothing length h [m].
    pub h: f64,
    /// Speed of sound c0 [m/s].
    pub c0: f64,
    /// Courant number.
    pub cfl: f64,
    /// The floor [s].
    pub dt_min: f64,
    /// The laminar term's kinematic viscosity [m^2/s] (0: none), for the viscous limit.
    pub nu: f64,
}

/// dt from one stage's maxima, before the floor.
pub fn stage_dt(s: &StageStats, p: &DtParams) -> f64 {
    if s.ace_max.is_nan() || s.visc_max.is_nan() || s.vel_max.is_nan() {
        return f64::NAN;
    }
    // h / 0 = inf: a particle at rest does not limit dt.
    let dt_f = (p.h / s.ace_max).sqrt();
    let visc = s.visc_max.max(0.0);
    let dt_cv = p.h / (p.c0.max(10.0 * s.vel_max) + p.h * visc);
    let dt = p.cfl * dt_f.min(dt_cv);
    if p.nu > 0.0 {
        // the viscous diffusion limit of an explicit scheme (Morris et al. 1997)
        dt.min(VISCOUS_DT * p.h * p.h / p.nu)
    } else {
        dt
    }
}

/// The factor of the viscous limit dt <= 0.125 h^2 / nu.
pub const VISCOUS_DT: f64 = 0.125;

/// The time-step controller: the current dt and how often the floor bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeStep {
    params: DtParams,
    /// The dt of the next step [s].
    pub dt: f64,
    /// How many times dt was raised to dt_min.
    pub floored: u64,
}

impl TimeStep {
    /// The time step of a run with `p`'s h, c0, CFL number and floor, from `p.dt_initial`.
    pub fn for_run(p: &SimParams) -> Self {
        Self::new(
            DtParams {
                h: p.h,
                c0: p.c0,
                cfl: p.cfl,
                dt_min: p.dt_min,
                nu: p.laminar_nu(),
            },
            p.dt_initial,
        )
    }

    /// Starts with `dt_initial` (CFL h / c0).
    pub fn new(params: DtParams, dt_initial: f64) -> Self {
        Self {
            params,
            dt: dt_initial.max(params.dt_min),
            floored: 0,
        }
    }

    /// Chooses the next step's dt from the step just taken; returns it.
    pub fn update(&mut self, step: &StepStats) -> f64 {
        let (a, b) = (
            stage_dt(&step.predictor, &self.params),
            stage_dt(&step.corrector, &self.params),
        );
        // `f64::min` would drop a NaN; keep it so that it lands on the floor below.
        let dt = if a.is_nan() || b.is_nan() {
            f64::NAN
        } else {
            a.min(b)
        };
        // NaN maxima (a blown-up state) also land on the floor.
        self.dt = if dt >= self.params.dt_min {
            dt
        } else {
            self.floored += 1;
            self.params.dt_min
        };
        self.dt
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> DtParams {
        DtParams {
            h: 0.0339,
            c0: 37.06,
            cfl: 0.2,
            dt_min: 0.05 * 0.0339 / 37.06,
            nu: 0.0,
        }
    }

    /// With a laminar viscosity, dt is at most 0.125 h^2 / nu, and unchanged where that is
    /// larger than the acoustic limit.
    #[test]
    fn viscous_limit_bites_only_for_large_nu() {
        let s = StageStats::default();
        let acoustic = stage_dt(&s, &p());
        let water = DtParams { nu: 1e-6, ..p() };
        assert_eq!(stage_dt(&s, &water), acoustic);
        let syrup = DtParams { nu: 1.0, ..p() };
        assert!((stage_dt(&s, &syrup) - 0.125 * 0.0339 * 0.0339).abs() < 1e-15);
    }

    #[test]
    fn at_rest_dt_is_cfl_h_over_c0() {
        let s = StageStats::default();
        assert!((stage_dt(&s, &p()) - 0.2 * 0.0339 / 37.06).abs() < 1e-15);
    }

    #[test]
    fn each_term_can_limit() {
        let p = p();
        // acceleration: dt_f = sqrt(h/a) = sqrt(0.0339/3390) = 3.162e-3 > dt_cv; a = 1e5 limits.
        let s = StageStats {
            ace_max: 1e5,
            ..Default::default()
        };
        let dt_f: f64 = (0.0339_f64 / 1e5).sqrt();
        assert!((stage_dt(&s, &p) - 0.2 * dt_f).abs() < 1e-15);
        // fast particle: 10 v > c0
        let s = StageStats {
            vel_max: 5.0,
            ..Default::default()
        };
        assert!((stage_dt(&s, &p) - 0.2 * 0.0339 / 50.0).abs() < 1e-15);
        // separating pairs
        let s = StageStats {
            visc_max: 1000.0,
            ..Default::default()
        };
        assert!((stage_dt(&s, &p) - 0.2 * 0.0339 / (37.06 + 33.9)).abs() < 1e-15);
    }

    #[test]
    fn next_dt_is_min_of_both_stages_and_floored() {
        let p = p();
        let mut ts = TimeStep::new(p, 0.2 * p.h / p.c0);
        let st = StepStats {
            predictor: StageStats {
                vel_max: 5.0,
                ..Default::default()
            },
            corrector: StageStats {
                vel_max: 6.0,
                ..Default::default()
            },
            ..Default::default()
        };
        assert!((ts.update(&st) - 0.2 * 0.0339 / 60.0).abs() < 1e-15);
        assert_eq!(ts.floored, 0);
        let st = StepStats {
            predictor: StageStats {
                vel_max: 1e4,
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(ts.update(&st), p.dt_min);
        assert_eq!(ts.floored, 1);
        let st = StepStats {
            predictor: StageStats {
                ace_max: f64::NAN,
                ..Default::default()
            },
            ..Default::default()
        };
        assert_eq!(ts.update(&st), p.dt_min);
        assert_eq!(ts.floored, 2);
    }
}
