//! Active absorption at a piston (AWAS-type, docs/physics.md §8.8), on the host in f64: the
//! paddle's velocity is the law's plus a correction made from the free-surface elevation
//! measured in front of its face,
//!
//! `u_c = sqrt(g/d) (eta_target - eta_measured) - x_c / T_drift`,
//!
//! linear long-wave theory's velocity of the wave the paddle did not mean to see (a reflected
//! wave travelling towards it), with the correction's own displacement x_c pulled back to 0
//! over `T_drift` so the paddle cannot creep away. The elevation is measured `offset` in front
//! of the face and applied when the wave reaches the face (`Absorption::delay`), optionally
//! low-pass filtered, and x_c is kept within `max_stroke` either way. Both backends are handed
//! the corrected displacement and velocity: nothing of this runs on the GPU.

use crate::motion::PaddleState;
use flume_core::interp::{InterpSettings, Sampler};
use flume_core::paddle::{Absorption, TargetWave};
use flume_core::resolve::ResolvedCase;
use std::collections::VecDeque;

/// The correction's velocity from a measured elevation error `error = eta_target -
/// eta_measured` \[m\]: `gain error - x_c / drift` (gain sqrt(g/d) [1/s]).
pub fn correction_velocity(gain: f64, error: f64, x_c: f64, drift: f64) -> f64 {
    gain * error - x_c / drift
}

/// One step of a first-order low-pass filter of time constant `tau` over `dt` (tau 0: the
/// input itself).
pub fn low_pass(filtered: f64, input: f64, dt: f64, tau: f64) -> f64 {
    if tau <= 0.0 {
        return input;
    }
    filtered + (input - filtered) * (1.0 - (-dt / tau).exp())
}

/// The rate that keeps `x + rate dt` within `[-max, max]`: `rate` itself, or the rate that
/// reaches the bound in `dt`.
pub fn bounded_rate(x: f64, rate: f64, dt: f64, max: f64) -> f64 {
    let end = (x + rate * dt).clamp(-max, max);
    (end - x) / dt
}

/// The state of the absorbing paddle.
#[derive(Debug, Clone)]
pub struct ActiveAbsorption {
    cfg: Absorption,
    target: TargetWave,
    gain: f64,
    /// x of the paddle's face at rest [m].
    x0: f64,
    /// Surface search range in z for the measurement.
    z_range: (f64, f64),
    still_water: f64,
    /// Next measurement time [s].
    next: f64,
    /// Time of the last measurement [s].
    last: Option<f64>,
    /// The filtered error [m].
    error: f64,
    /// Errors waiting for their time: (time it acts, error).
    queue: VecDeque<(f64, f64)>,
    /// The error acting now [m].
    acting: f64,
    /// The correction's displacement [m].
    x_c: f64,
    /// The correction's velocity in the current step [m/s].
    u_c: f64,
    /// The last measurement: (time, measured eta, target eta), for the record.
    pub last_sample: Option<(f64, Option<f64>, f64)>,
}

impl ActiveAbsorption {
    /// The absorbing paddle of `case`, if its paddle has `absorption` (gravity `g`).
    pub fn from_case(case: &ResolvedCase, g: f64) -> Option<Self> {
        let p = case.paddle.as_ref()?;
        let cfg = p.absorption?;
        let target = TargetWave::new(&p.law, p.depth, g)?;
        let swl = case.still_water_level.unwrap_or(p.depth);
        Some(Self {
            cfg,
            target,
            gain: (g / p.depth).sqrt(),
            x0: p.x0,
            z_range: (swl - p.depth, swl + 2.0 * p.depth),
            still_water: swl,
            next: 0.0,
            last: None,
            error: 0.0,
            queue: VecDeque::new(),
            acting: 0.0,
            x_c: 0.0,
            u_c: 0.0,
            last_sample: None,
        })
    }

    /// The correction's displacement now [m].
    pub fn displacement(&self) -> f64 {
        self.x_c
    }

    /// Adds the correction to the law's kinematics for the step from `t` over `dt` (`state`
    /// from [`crate::motion::Paddle::step`]) and fixes the correction's rate for that step.
    pub fn apply(&mut self, t: f64, dt: f64, state: &mut PaddleState) {
        while let Some(&(at, e)) = self.queue.front() {
            if at > t + 1e-12 {
                break;
            }
            self.acting = e;
            self.queue.pop_front();
        }
        let u = correction_velocity(self.gain, self.acting, self.x_c, self.cfg.drift);
        self.u_c = bounded_rate(self.x_c, u, dt, self.cfg.max_stroke);
        state.half.displacement += self.x_c + 0.5 * dt * self.u_c;
        state.half.velocity += self.u_c;
        state.full.displacement += self.x_c + dt * self.u_c;
        state.full.velocity += self.u_c;
    }

    /// Moves the correction on by the step `dt` just taken.
    pub fn advance(&mut self, dt: f64) {
        self.x_c += self.u_c * dt;
    }

    /// True when a measurement is due at `t`.
    pub fn due(&self, t: f64) -> bool {
        t >= self.next
    }

    /// The measuring point's x at time `t` for a paddle displaced by `law_displacement` (the
    /// law's, the correction added here) [m].
    pub fn gauge_x(&self, law_displacement: f64) -> f64 {
        self.x0 + law_displacement + self.x_c + self.cfg.offset
    }

    /// Measures the elevation at time `t` from the fluid particles (positions `pos`,
    /// velocities, densities, pressures; mass, h, dp and the interpolation settings of the
    /// case) with the paddle displaced by the law's `law_displacement`, and queues the error.
    #[allow(clippy::too_many_arguments)]
    pub fn measure(
        &mut self,
        t: f64,
        law_displacement: f64,
        pos: &[[f64; 2]],
        rho: &[f32],
        mass: f64,
        h: f64,
        dp: f64,
        interp: InterpSettings,
    ) {
        let xg = self.gauge_x(law_displacement);
        // only the particles near the measuring point
        let (mut p, mut r) = (Vec::new(), Vec::new());
        for (x, d) in pos.iter().zip(rho) {
            if (x[0] - xg).abs() <= 2.0 * h {
                p.push(*x);
                r.push(*d);
            }
        }
        let zeros = vec![[0.0f32; 2]; p.len()];
        let press = vec![0.0f32; p.len()];
        let sampler = Sampler::new(&p, &zeros, &r, &press, mass, h, dp, interp);
        let measured = sampler
            .elevation(xg, self.z_range.0, self.z_range.1)
            .map(|z| z - self.still_water);
        // the target at the measuring point, in the frame of the paddle at rest
        let target = self.target.eta(xg - self.x0, t);
        // no surface found (a splash, a dry point): the error holds
        let raw = measured.map_or(self.error, |m| target - m);
        let dt = self.last.map_or(0.0, |l| t - l);
        self.error = if self.last.is_none() {
            raw
        } else {
            low_pass(self.error, raw, dt, self.cfg.filter)
        };
        self.last = Some(t);
        self.queue.push_back((t + self.cfg.delay(), self.error));
        self.next = ((t / self.cfg.interval).floor() + 1.0) * self.cfg.interval;
        self.last_sample = Some((t, measured, target));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_correction_cancels_a_reflected_long_wave() {
        // a reflected long wave of elevation eta_r travels towards the paddle with velocity
        // -sqrt(g/d) eta_r: the correction is that velocity
        let (g, d): (f64, f64) = (9.81, 0.4);
        let gain = (g / d).sqrt();
        let eta_r = 0.01;
        let u = correction_velocity(gain, -eta_r, 0.0, 10.0);
        assert!((u + eta_r * (g / d).sqrt()).abs() < 1e-15);
        // the drift term pulls a displaced correction back
        assert!(correction_velocity(gain, 0.0, 0.1, 10.0) < 0.0);
        assert!((correction_velocity(gain, 0.0, 0.1, 10.0) + 0.01).abs() < 1e-15);
    }

    #[test]
    fn the_filter_and_the_bound() {
        // tau 0: no filter; otherwise the step response of a first-order filter
        assert_eq!(low_pass(0.0, 1.0, 0.1, 0.0), 1.0);
        let mut y = 0.0;
        for _ in 0..10 {
            y = low_pass(y, 1.0, 0.1, 1.0);
        }
        assert!((y - (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{y}");
        // the bound: a rate that would pass it stops at it
        assert_eq!(bounded_rate(0.0, 1.0, 0.1, 1.0), 1.0);
        assert!((bounded_rate(0.95, 1.0, 0.1, 1.0) - 0.5).abs() < 1e-12);
        assert!((bounded_rate(-0.95, -1.0, 0.1, 1.0) + 0.5).abs() < 1e-12);
    }

    #[test]
    fn the_delay_is_the_travel_time_less_the_measurements_own() {
        let a = Absorption {
            offset: 0.2,
            interval: 0.02,
            filter: 0.01,
            drift: 5.0,
            max_stroke: 0.3,
            celerity: 2.0,
        };
        assert!((a.delay() - (0.1 - 0.01 - 0.01)).abs() < 1e-15);
        let near = Absorption { offset: 0.01, ..a };
        assert_eq!(near.delay(), 0.0);
    }
}
