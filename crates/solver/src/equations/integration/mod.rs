//! The symplectic predictor/corrector (docs/physics.md §5.1), dynamic boundary conditions
//! (§6.1) and the removal of fluid particles that leave the domain or the density bounds.
//!
//! - predictor: `v½ = vⁿ + dt/2 aⁿ`, `r½ = rⁿ + dt/2 vⁿ`, `rho½ = rhoⁿ + dt/2 (drho/dt)ⁿ`;
//! - corrector: `vⁿ⁺¹ = vⁿ + dt a½`, `rⁿ⁺¹ = rⁿ + dt (vⁿ + vⁿ⁺¹)/2`,
//!   `rhoⁿ⁺¹ = rhoⁿ (2 - eps)/(2 + eps)`, `eps = -(drho/dt)½ dt / rho½`.
//!
//! Boundary particles (DBC) follow continuity only: their density is integrated the same way
//! and clamped to `rho >= rho0`; fixed ones stay put, moving ones are placed at
//! `rest + x_paddle(t)` with velocity `x_paddle'(t)` from the host's exact law, or for a flap
//! rotated rigidly about its hinge by theta(t) with velocity `theta' x r` ([`paddle_place`]).
//!
//! Precision: positions and densities are f64 (positions: an f32 step at x = 28 m is
//! 1.9e-6 m, more than a slow particle moves in a step; density: an f32 step near 1000 kg/m^3 is
//! 6.1e-5, comparable to its change per step), velocities f32.

pub mod gpu;

#[cfg(test)]
mod gpu_tests;

use super::Particle;
use crate::motion::PaddleKinematics;
use flume_core::case::BoxSpec;
use flume_core::particles::Kind;
use num_traits::Float;
use rayon::prelude::*;

/// Not removed.
pub const ALIVE: u8 = 0;
/// Removed: left the domain.
pub const OUT_OF_DOMAIN: u8 = 1;
/// Removed: density out of bounds.
pub const BAD_DENSITY: u8 = 2;

/// The predictor's position `r + dt/2 v`, generic so that a test can show what f32 does.
#[inline(always)]
pub fn half_position<T: Float>(x: T, v: f32, dt: f64) -> T {
    x + T::from(0.5 * dt * v as f64).unwrap()
}

/// The corrector's position `r_pre + dt (v_pre + v_new)/2`, generic as [`half_position`].
#[inline(always)]
pub fn corrector_position<T: Float>(x_pre: T, v_pre: f32, v_new: f32, dt: f64) -> T {
    x_pre + T::from(0.5 * dt * (v_pre as f64 + v_new as f64)).unwrap()
}

/// The corrector's density `rho_pre (2 - eps)/(2 + eps)`, `eps = -drho dt / rho_half`.
#[inline(always)]
pub fn corrector_density(rho_pre: f64, rho_half: f64, drho: f32, dt: f64) -> f64 {
    let eps = -(drho as f64) * dt / rho_half;
    rho_pre * (2.0 - eps) / (2.0 + eps)
}

/// Constants of one update.
#[derive(Debug, Clone, Copy)]
pub struct Update {
    /// The step [s].
    pub dt: f64,
    /// Gravity magnitude [m/s^2] (acting in -z).
    pub g: f64,
    /// rho0, the boundary density floor.
    pub rho0: f64,
    /// The paddle at the stage's time.
    pub paddle: PaddleKinematics,
    /// A flap's hinge [x, z] (none: a piston).
    pub hinge: Option<[f64; 2]>,
}

impl Update {
    /// The update of a stage of step `dt` of the case `p` with the paddle at the stage's time.
    pub fn of(p: &crate::step::params::SimParams, dt: f64, paddle: PaddleKinematics) -> Self {
        Self {
            dt,
            g: p.g,
            rho0: p.rho0,
            paddle,
            hinge: p.flap_hinge,
        }
    }
}

/// Where a moving particle at rest position `rest` is, and how fast it moves, for the paddle
/// `k` (docs/physics.md §8.2, §8.6.2): a piston translates it, `rest + (X, 0)` with velocity
/// `(X', 0)`; a flap hinged at `hinge` rotates it by theta (the top towards +x),
/// `r' = R(theta) (rest - hinge)`, `pos = hinge + r'`, velocity `theta' (r'_z, -r'_x)`.
#[inline]
pub fn paddle_place(
    rest: [f64; 2],
    k: &PaddleKinematics,
    hinge: Option<[f64; 2]>,
) -> ([f64; 2], [f32; 2]) {
    match hinge {
        None => (
            [rest[0] + k.displacement, rest[1]],
            [k.velocity as f32, 0.0],
        ),
        Some(o) => {
            let (r, w) = flap_offset(rest, o, k.displacement);
            (
                [o[0] + r[0], o[1] + r[1]],
                [(k.velocity * w[0]) as f32, (k.velocity * w[1]) as f32],
            )
        }
    }
}

/// The flap's rotated offset `r' = R(theta) (rest - hinge)` and `(r'_z, -r'_x)`, the velocity
/// per unit angular velocity.
#[inline]
pub fn flap_offset(rest: [f64; 2], hinge: [f64; 2], theta: f64) -> ([f64; 2], [f64; 2]) {
    let (s, c) = theta.sin_cos();
    let (rx, rz) = (rest[0] - hinge[0], rest[1] - hinge[1]);
    let r = [rx * c + rz * s, -rx * s + rz * c];
    (r, [r[1], -r[0]])
}

/// A moving particle's acceleration for the paddle `k` (mDBC's clone form): `(X'', 0)` for a
/// piston; for a flap `theta'' (r'_z, -r'_x) - theta'^2 r'`.
#[inline]
pub fn paddle_acceleration(
    rest: [f64; 2],
    k: &PaddleKinematics,
    hinge: Option<[f64; 2]>,
) -> [f64; 2] {
    match hinge {
        None => [k.acceleration, 0.0],
        Some(o) => {
            let (r, w) = flap_offset(rest, o, k.displacement);
            let w2 = k.velocity * k.velocity;
            [
                k.acceleration * w[0] - w2 * r[0],
                k.acceleration * w[1] - w2 * r[1],
            ]
        }
    }
}

/// The predictor: from the state at tⁿ (saved into the `_pre` fields) to t^(n+1/2).
pub fn predictor(parts: &mut [Particle], ace: &[[f32; 2]], drho: &[f32], u: &Update) {
    let h = 0.5 * u.dt;
    parts
        .par_iter_mut()
        .zip(ace.par_iter().zip(drho.par_iter()))
        .with_min_len(1024)
        .for_each(|(p, (a, &dr))| {
            p.pos_pre = p.pos;
            p.vel_pre = p.vel;
            p.rho_pre = p.rho;
            p.rho = p.rho_pre + h * dr as f64;
            match p.kind {
                Kind::Fluid => {
                    p.pos = [
                        half_position(p.pos_pre[0], p.vel_pre[0], u.dt),
                        half_position(p.pos_pre[1], p.vel_pre[1], u.dt),
                    ];
                    p.vel = [
                        (p.vel_pre[0] as f64 + h * a[0] as f64) as f32,
                        (p.vel_pre[1] as f64 + h * (a[1] as f64 - u.g)) as f32,
                    ];
                }
                Kind::Fixed => p.rho = p.rho.max(u.rho0),
                Kind::Moving => {
                    p.rho = p.rho.max(u.rho0);
                    (p.pos, p.vel) = paddle_place(p.rest, &u.paddle, u.hinge);
                }
            }
        });
}

/// The corrector: from tⁿ (the `_pre` fields) with the rates at t^(n+1/2) to t^(n+1). Fluid
/// particles that leave `domain` or `[rho_min, rho_max]` (NaN included) are marked removed;
/// returns how many.
pub fn corrector(
    parts: &mut [Particle],
    ace: &[[f32; 2]],
    drho: &[f32],
    u: &Update,
    domain: &BoxSpec,
    rho_bounds: (f64, f64),
) -> usize {
    let dt = u.dt;
    parts
        .par_iter_mut()
        .zip(ace.par_iter().zip(drho.par_iter()))
        .with_min_len(1024)
        .map(|(p, (a, &dr))| {
            let rho = corrector_density(p.rho_pre, p.rho, dr, dt);
            match p.kind {
                Kind::Fluid => {
                    let v = [
                        (p.vel_pre[0] as f64 + dt * a[0] as f64) as f32,
                        (p.vel_pre[1] as f64 + dt * (a[1] as f64 - u.g)) as f32,
                    ];
                    p.pos = [
                        corrector_position(p.pos_pre[0], p.vel_pre[0], v[0], dt),
                        corrector_position(p.pos_pre[1], p.vel_pre[1], v[1], dt),
                    ];
                    p.vel = v;
                    p.rho = rho;
                    let inside = p.pos[0] >= domain.min[0]
                        && p.pos[0] <= domain.max[0]
                        && p.pos[1] >= domain.min[1]
                        && p.pos[1] <= domain.max[1];
                    let dens_ok = rho >= rho_bounds.0 && rho <= rho_bounds.1;
                    p.removed = if !inside {
                        OUT_OF_DOMAIN
                    } else if !dens_ok {
                        BAD_DENSITY
                    } else {
                        ALIVE
                    };
                    (p.removed != ALIVE) as usize
                }
                Kind::Fixed => {
                    p.rho = rho.max(u.rho0);
                    0
                }
                Kind::Moving => {
                    p.rho = rho.max(u.rho0);
                    (p.pos, p.vel) = paddle_place(p.rest, &u.paddle, u.hinge);
                    0
                }
            }
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The precision test: 0.01 m/s for 10,000 steps of dt = 9.16e-5 s from x = 27 m.
    #[test]
    fn f64_positions_follow_slow_drift_f32_do_not() {
        let (v, dt, n) = (0.01_f32, 9.16e-5, 10_000);
        let mut x64 = 27.0_f64;
        let mut x32 = 27.0_f32;
        for _ in 0..n {
            // predictor then corrector, as a step does (the corrector restarts from x_pre)
            let _half = half_position(x64, v, dt);
            x64 = corrector_position(x64, v, v, dt);
            let _half = half_position(x32, v, dt);
            x32 = corrector_position(x32, v, v, dt);
        }
        let exact = 27.0 + v as f64 * dt * n as f64;
        assert!(
            (x64 - exact).abs() <= 1e-6 * exact,
            "f64 drift error {}",
            x64 - exact
        );
        // f32: each step's 9.16e-7 m is below half an ulp of 27 (9.5e-7): it never moves.
        assert_eq!(x32, 27.0_f32, "f32 position moved to {x32}");
        assert!((x32 as f64 - exact).abs() > 9e-3);
    }

    #[test]
    fn corrector_density_is_the_exponential_update_to_second_order() {
        // drho/dt = -k rho has the exact solution rho exp(-k dt); the update is its (1,1) Pade.
        let (rho, k, dt) = (1000.0, 50.0, 1e-3);
        let r = corrector_density(rho, rho, (-k * rho) as f32, dt);
        let exact = rho * (-k * dt).exp();
        let x: f64 = k * dt;
        // the (1,1) Pade approximant of exp(-x) errs by x^3/12
        assert!((r - exact).abs() < 0.1 * x.powi(3) * rho, "{r} vs {exact}");
        assert!(
            (rho * (1.0 - x) - exact).abs() > 0.4 * x * x * rho,
            "Euler would be first order"
        );
    }
}
