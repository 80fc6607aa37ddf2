//! Fickian particle shifting (docs/physics.md §5.3): after the corrector, each fluid particle
//! moves a little down the gradient of the particle concentration, which keeps the particles
//! evenly spread where the flow would bunch them into lines or open voids (the disorder that
//! makes a low-dissipation scheme noisy and unstable).
//!
//! - the shift: `dr_a = -A h |v_a| dt grad C_a`, `grad C_a = sum_b V_b grad_a W_ab` over fluid
//!   and boundary neighbours (Lind et al. 2012, with the diffusion coefficient A h |v| dt of
//!   Skillen et al. 2013), from the sums of the corrector's interaction pass
//!   ([`super::interaction::ShiftSums`]) and the particle's new velocity;
//! - at the free surface, where the position divergence `div r_a = -sum_b V_b r_ab . grad W`
//!   falls below `shifting_surface` (1.5 by default; 2 inside the fluid in 2-D), only the
//!   component along the surface is kept (normal n = grad C / |grad C|), so that surface
//!   particles are not pushed out of the fluid;
//! - a shift that would leave the domain is not applied.
//!
//! The arithmetic is f32, as in `shaders/shift.wgsl`, and added to the f64 position.

pub mod gpu;

#[cfg(test)]
mod gpu_tests;

use super::integration::ALIVE;
use super::interaction::ShiftSums;
use super::Particle;
use crate::step::{Consts, SimParams};
use flume_core::particles::Kind;
use rayon::prelude::*;

/// The shift of one fluid particle with shifting sums `sums` and speed `speed` over a step
/// `dt`, for coefficient `a` (A h folded in: `a = A h`) and free-surface threshold `surface`.
#[inline]
pub fn displacement(sums: ShiftSums, speed: f32, dt: f32, a: f32, surface: f32) -> [f32; 2] {
    let [gx, gz, div] = sums;
    let d = a * speed * dt;
    let (mut sx, mut sz) = (-d * gx, -d * gz);
    if div < surface {
        let g2 = gx * gx + gz * gz;
        if g2 > 0.0 {
            let along = (sx * gx + sz * gz) / g2;
            sx -= along * gx;
            sz -= along * gz;
        }
    }
    [sx, sz]
}

/// Shifts the fluid particles of `parts` (sorted order, as `sums`) after the corrector of a step
/// `dt`.
pub fn shift(parts: &mut [Particle], sums: &[ShiftSums], k: &Consts, p: &SimParams, dt: f64) {
    let d = p.domain;
    let dt = dt as f32;
    parts
        .par_iter_mut()
        .zip(sums.par_iter())
        .with_min_len(2048)
        .for_each(|(q, &s)| {
            if q.kind != Kind::Fluid || q.removed != ALIVE {
                return;
            }
            let speed = (q.vel[0] * q.vel[0] + q.vel[1] * q.vel[1]).sqrt();
            let [sx, sz] = displacement(s, speed, dt, k.shift_a, k.shift_surface);
            let to = [q.pos[0] + sx as f64, q.pos[1] + sz as f64];
            let inside =
                to[0] >= d.min[0] && to[0] <= d.max[0] && to[1] >= d.min[1] && to[1] <= d.max[1];
            if inside {
                q.pos = to;
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Inside the fluid the shift is down the concentration gradient, of size A h |v| dt |grad C|.
    #[test]
    fn inside_the_fluid_the_shift_runs_down_the_gradient() {
        let s = displacement([3.0, -4.0, 2.0], 0.5, 1e-3, 0.1, 1.5);
        assert!((s[0] + 0.1 * 0.5 * 1e-3 * 3.0).abs() < 1e-9, "{s:?}");
        assert!((s[1] - 0.1 * 0.5 * 1e-3 * 4.0).abs() < 1e-9, "{s:?}");
    }

    /// At the free surface the component along grad C (the surface normal) is removed: what is
    /// left is perpendicular to it, and a shift straight along the normal vanishes.
    #[test]
    fn at_the_free_surface_only_the_tangential_part_is_kept() {
        let s = displacement([3.0, -4.0, 1.2], 0.5, 1e-3, 0.1, 1.5);
        assert!((s[0] * 3.0 - s[1] * 4.0).abs() < 1e-12, "{s:?}");
        assert!(s[0].abs() < 1e-9 && s[1].abs() < 1e-9, "{s:?}");
        // a particle at rest does not move
        assert_eq!(
            displacement([3.0, -4.0, 2.0], 0.0, 1e-3, 0.1, 1.5),
            [0.0, 0.0]
        );
    }
}
