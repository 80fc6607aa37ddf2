//! Floating rigid bodies in the x-z plane (docs/physics.md §6.7): the fluid's force and moment
//! on a body's boundary particles (the loads pass's sums, §6.6) plus its weight drive its
//! surge, heave and pitch, integrated with the fluid's symplectic predictor/corrector (§5.1),
//! and its particles are moved rigidly with it.
//!
//! - predictor (rates at tⁿ): `V½ = Vⁿ + dt/2 A(Fⁿ)`, `X½ = Xⁿ + dt/2 Vⁿ` (and the same for the
//!   angle theta with omega, `alpha = M/I`);
//! - corrector (rates at t^(n+1/2)): `Vⁿ⁺¹ = Vⁿ + dt A(F½)`, `Xⁿ⁺¹ = Xⁿ + dt (Vⁿ + Vⁿ⁺¹)/2`;
//! - `A = (Fx/m, Fz/m - g, M_c/I)`, each held at zero for a degree of freedom not in `dofs`,
//!   and all three for the steps that start before the body's `hold` time (it starts at rest,
//!   so it stays where it is until then); `M_c` is the moment about the body's current centre.
//!
//! A particle at rest position `r0` (its position at t = 0) is placed at
//! `X + R(theta) (r0 - X0)` with velocity `V + omega x r`, `omega x r = omega (-r_z, r_x)` for a
//! counter-clockwise theta ([`place`]). The state is kept in f64 on the host by both backends;
//! [`RigidBody::predictor`] and [`RigidBody::corrector`] are the one place the equations live.

pub mod gpu;

#[cfg(test)]
mod gpu_tests;

use super::Particle;
use crate::step::backend::{Load, LoadBody};
pub use crate::step::backend::{RigidBody, RigidState};
use flume_core::case::Dof;
use flume_core::particles::Kind;
use flume_core::resolve::ResolvedBody;
use rayon::prelude::*;

impl RigidBody {
    /// The floating body of `b` at rest at its centre (None for a fixed body).
    pub fn from_resolved(b: &ResolvedBody) -> Option<Self> {
        let r = b.floating.as_ref()?;
        let state = RigidState {
            pos: r.centre,
            ..RigidState::default()
        };
        Some(Self {
            first_id: b.first_id,
            count: b.count,
            mass: r.mass,
            inertia: r.inertia,
            free: [Dof::Surge, Dof::Heave, Dof::Pitch].map(|d| r.dofs.contains(&d)),
            centre0: r.centre,
            state,
            pre: state,
            hold: r.hold,
            clock: 0.0,
        })
    }

    /// The body as the loads pass sees it: its moment taken about its current centre.
    pub fn load_body(&self) -> LoadBody {
        LoadBody {
            first_id: self.first_id,
            count: self.count,
            about: self.state.pos,
        }
    }

    /// Whether particle id `id` belongs to the body.
    #[inline]
    pub fn holds(&self, id: u32) -> bool {
        id >= self.first_id && id - self.first_id < self.count
    }

    /// Whether the body is still held in place (the step starts before its `hold` time).
    #[inline]
    pub fn held(&self) -> bool {
        self.clock < self.hold
    }

    /// The accelerations (du/dt, dw/dt, domega/dt) under the fluid's `load` (moment about the
    /// current centre) and gravity `g` (acting in -z), zero for a locked degree of freedom
    /// and for all three while the body is held.
    pub fn acceleration(&self, load: &Load, g: f64) -> [f64; 3] {
        if self.held() {
            return [0.0; 3];
        }
        let a = [
            load.fx / self.mass,
            load.fz / self.mass - g,
            load.m / self.inertia,
        ];
        [0, 1, 2].map(|k| if self.free[k] { a[k] } else { 0.0 })
    }

    /// The predictor: saves the state at tⁿ and advances to t^(n+1/2) with the rates at tⁿ.
    pub fn predictor(&mut self, load: &Load, g: f64, dt: f64) {
        let a = self.acceleration(load, g);
        let s = self.state;
        self.pre = s;
        let h = 0.5 * dt;
        self.state = RigidState {
            pos: [s.pos[0] + h * s.vel[0], s.pos[1] + h * s.vel[1]],
            angle: s.angle + h * s.omega,
            vel: [s.vel[0] + h * a[0], s.vel[1] + h * a[1]],
            omega: s.omega + h * a[2],
        };
    }

    /// The corrector: from the state at tⁿ with the rates at t^(n+1/2) to t^(n+1).
    pub fn corrector(&mut self, load: &Load, g: f64, dt: f64) {
        let a = self.acceleration(load, g);
        let p = self.pre;
        let vel = [p.vel[0] + dt * a[0], p.vel[1] + dt * a[1]];
        let omega = p.omega + dt * a[2];
        self.state = RigidState {
            pos: [
                p.pos[0] + 0.5 * dt * (p.vel[0] + vel[0]),
                p.pos[1] + 0.5 * dt * (p.vel[1] + vel[1]),
            ],
            angle: p.angle + 0.5 * dt * (p.omega + omega),
            vel,
            omega,
        };
        self.clock += dt;
    }
}

/// The bodies of a case that float, in the case's order.
pub fn floating_bodies(bodies: &[ResolvedBody]) -> Vec<RigidBody> {
    bodies.iter().filter_map(RigidBody::from_resolved).collect()
}

/// Where a particle of body `b` at rest position `rest` is and how fast it moves:
/// `X + R(theta) (rest - X0)`, velocity `V + omega (-r_z, r_x)`.
#[inline]
pub fn place(b: &RigidBody, rest: [f64; 2]) -> ([f64; 2], [f32; 2]) {
    let s = &b.state;
    let (sn, cs) = s.angle.sin_cos();
    let (dx, dz) = (rest[0] - b.centre0[0], rest[1] - b.centre0[1]);
    let r = [cs * dx - sn * dz, sn * dx + cs * dz];
    (
        [s.pos[0] + r[0], s.pos[1] + r[1]],
        [
            (s.vel[0] - s.omega * r[1]) as f32,
            (s.vel[1] + s.omega * r[0]) as f32,
        ],
    )
}

/// The CPU form of the placement pass: every moving particle of a floating body is put where
/// [`place`] says (after the integrator, which placed it as a paddle particle).
pub fn place_particles(parts: &mut [Particle], bodies: &[RigidBody]) {
    if bodies.is_empty() {
        return;
    }
    parts
        .par_iter_mut()
        .with_min_len(2048)
        .filter(|p| p.kind == Kind::Moving)
        .for_each(|p| {
            if let Some(b) = bodies.iter().find(|b| b.holds(p.id)) {
                (p.pos, p.vel) = place(b, p.rest);
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn body(free: [bool; 3]) -> RigidBody {
        let s = RigidState {
            pos: [1.0, 0.5],
            ..Default::default()
        };
        RigidBody {
            first_id: 0,
            count: 1,
            mass: 2.0,
            inertia: 0.5,
            free,
            centre0: [1.0, 0.5],
            state: s,
            pre: s,
            hold: 0.0,
            clock: 0.0,
        }
    }

    /// Runs `steps` steps of `dt`, the load a function of the state (as the fluid's would be).
    fn run(b: &mut RigidBody, steps: usize, dt: f64, g: f64, load: impl Fn(&RigidState) -> Load) {
        for _ in 0..steps {
            let l = load(&b.state);
            b.predictor(&l, g, dt);
            let l = load(&b.state);
            b.corrector(&l, g, dt);
        }
    }

    /// A constant force and a constant moment: the scheme is exact for constant acceleration,
    /// `x = x0 + v0 t + a t^2 / 2`, `theta = alpha t^2 / 2` (to 1e-12).
    #[test]
    fn constant_force_and_moment_give_uniform_acceleration() {
        let mut b = body([true; 3]);
        b.state.vel = [0.3, 1.0];
        let load = Load {
            fx: 1.0,
            fz: 4.0,
            m: 0.25,
        };
        let (g, dt, n) = (9.81, 1e-3, 1000);
        run(&mut b, n, dt, g, |_| load);
        let t = dt * n as f64;
        let ax = 0.5;
        let az = 2.0 - g;
        let alpha = 0.5;
        let s = b.state;
        assert!(
            (s.pos[0] - (1.0 + 0.3 * t + 0.5 * ax * t * t)).abs() < 1e-12,
            "{s:?}"
        );
        assert!(
            (s.pos[1] - (0.5 + t + 0.5 * az * t * t)).abs() < 1e-12,
            "{s:?}"
        );
        assert!((s.vel[1] - (1.0 + az * t)).abs() < 1e-12, "{s:?}");
        assert!((s.angle - 0.5 * alpha * t * t).abs() < 1e-12, "{s:?}");
        assert!((s.omega - alpha * t).abs() < 1e-12, "{s:?}");
        // free fall without the fluid: z = z0 - g t^2 / 2
        let mut f = body([true; 3]);
        run(&mut f, n, dt, g, |_| Load::default());
        assert!((f.state.pos[1] - (0.5 - 0.5 * g * t * t)).abs() < 1e-12);
    }

    /// A body held for 0.1 s does not move under a load for the steps that start before then,
    /// and from the step that starts at 0.1 s on it accelerates as a free one does.
    #[test]
    fn a_held_body_waits_then_moves() {
        let (g, dt) = (9.81, 1e-3);
        let load = Load {
            fx: 1.0,
            fz: 0.0,
            m: 0.5,
        };
        let mut b = body([true; 3]);
        b.hold = 0.1;
        let start = b.state;
        run(&mut b, 100, dt, g, |_| load);
        assert_eq!(b.state, start, "moved while held");
        assert!((b.clock - 0.1).abs() < 1e-12 && !b.held());
        let mut free = body([true; 3]);
        run(&mut b, 200, dt, g, |_| load);
        run(&mut free, 200, dt, g, |_| load);
        let (s, f) = (b.state, free.state);
        assert!((s.pos[1] - f.pos[1]).abs() < 1e-12 && (s.vel[0] - f.vel[0]).abs() < 1e-12);
        assert!(s.pos[1] < start.pos[1] && s.angle > 0.0, "{s:?}");
    }

    /// A linear spring on heave (Fz = m g - k (z - z0)): the motion is z0 + A cos(w t) to
    /// second order in dt (the error after 10 periods is below 1e-3 A at w dt = 0.01, and four
    /// times smaller at half the step), and the energy does not drift.
    #[test]
    fn heave_spring_oscillates_at_its_natural_frequency() {
        let (m, k, g, amp): (f64, f64, f64, f64) = (2.0, 200.0, 9.81, 0.01);
        let w = (k / m).sqrt();
        let z0 = 0.5;
        let err = |dt: f64| {
            let mut b = body([false, true, false]);
            b.state.pos[1] = z0 + amp;
            let n = (10.0 * 2.0 * std::f64::consts::PI / w / dt).round() as usize;
            let mut emax: f64 = 0.0;
            for i in 0..n {
                run(&mut b, 1, dt, g, |s| Load {
                    fx: 5.0,
                    fz: m * g - k * (s.pos[1] - z0),
                    m: 1.0,
                });
                let t = (i + 1) as f64 * dt;
                emax = emax.max((b.state.pos[1] - z0 - amp * (w * t).cos()).abs());
            }
            // locked surge and pitch do not move
            assert_eq!((b.state.pos[0], b.state.angle), (1.0, 0.0));
            let s = b.state;
            let energy = 0.5 * m * s.vel[1].powi(2) + 0.5 * k * (s.pos[1] - z0).powi(2);
            let e0 = 0.5 * k * amp * amp;
            assert!((energy / e0 - 1.0).abs() < 1e-3, "energy {energy} vs {e0}");
            emax
        };
        let (e1, e2) = (err(0.01 / w), err(0.005 / w));
        assert!(e1 < 1e-3 * amp, "{e1}");
        assert!((e1 / e2 - 4.0).abs() < 0.5, "not second order: {e1} / {e2}");
    }

    /// Placement: a quarter turn about the centre moves a particle right of the centre to
    /// above it, and its velocity is V + omega x r.
    #[test]
    fn particles_move_rigidly() {
        let mut b = body([true; 3]);
        b.state = RigidState {
            pos: [2.0, 1.0],
            angle: std::f64::consts::FRAC_PI_2,
            vel: [0.1, -0.2],
            omega: 2.0,
        };
        let (p, v) = place(&b, [1.5, 0.5]); // 0.5 m right of the initial centre
        assert!(
            (p[0] - 2.0).abs() < 1e-12 && (p[1] - 1.5).abs() < 1e-12,
            "{p:?}"
        );
        // r = (0, 0.5): omega x r = 2 (-0.5, 0)
        assert!(
            (v[0] - (0.1 - 1.0)).abs() < 1e-6 && (v[1] + 0.2).abs() < 1e-6,
            "{v:?}"
        );
    }
}
