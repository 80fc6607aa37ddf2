//! Modified dynamic boundary conditions (mDBC; English et al., "Modified dynamic boundary
//! conditions (mDBC) for general-purpose smoothed particle hydrodynamics", Comp. Part. Mech.
//! 2022): a boundary particle's density comes from its ghost node, mirrored across the wall's
//! interface, by first-order corrected SPH interpolation over fluid neighbours, extrapolated
//! back to the particle.
//!
//! With `n` the vector from boundary particle a to its interface (gencase's `Normal`), the ghost
//! node is `g = r_a + 2 n`. A first-order Taylor expansion `rho_b = rho_g + grad rho_g . (r_b - r_g)`
//! weighted by `V_b W_gb` and by `V_b grad W_gb` and summed over fluid b gives, in 2-D, the 3 x 3
//! system
//!
//! ```text
//! | sum V W         sum V dx W         sum V dz W       | | rho_g    |   | sum m W      |
//! | sum V dWx       sum V dx dWx       sum V dz dWx     | | drho/dx  | = | sum m dWx    |
//! | sum V dWz       sum V dx dWz       sum V dz dWz     | | drho/dz  |   | sum m dWz    |
//! ```
//!
//! (dx, dz = r_b - r_g, dW = grad_g W_gb). Then `rho_a = rho_g + grad rho_g . (r_a - r_g)`. Where
//! the system is ill-conditioned (|det| < 1e-3, as DualSPHysics) the Shepard value
//! `sum m W / sum V W` is used, and rho0 with no fluid neighbour at all.

pub mod gpu;

#[cfg(test)]
pub(crate) mod gpu_tests;

use flume_core::kernel::Wendland;
use nalgebra::{Matrix3, Vector3};

pub use flume_core::case::Slip as SlipMode;

/// A fluid neighbour of a ghost node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour {
    /// Position [m].
    pub pos: [f64; 2],
    /// Density [kg/m^3].
    pub rho: f64,
    /// Velocity [m/s].
    pub vel: [f64; 2],
}

/// What the ghost node gives a boundary particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GhostValue {
    /// Density extrapolated to the boundary particle [kg/m^3].
    pub rho: f64,
    /// Shepard-interpolated fluid velocity at the ghost node (None without fluid) [m/s].
    pub vel: Option<[f64; 2]>,
    /// How it was obtained.
    pub method: Method,
}

/// How a ghost value was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// First-order corrected interpolation, extrapolated.
    Corrected,
    /// Shepard interpolation (ill-conditioned system).
    Shepard,
    /// No fluid neighbour: rho0.
    Reference,
}

/// Determinant threshold below which the corrected system is ill-conditioned.
pub const DET_MIN: f64 = 1e-3;

/// Whether a boundary particle with interface vector `normal` lies at least the kernel's
/// support 2h behind its interface: then no fluid comes within 2h of it (the fluid lies beyond
/// the interface; DualSPHysics computes no normal there either), and the pass gives it what a
/// particle without fluid gets, rho0 and the wall's velocity, without searching its ghost's
/// neighbours (the bed's fourth layer at h = 1.7 dp: a quarter of the pass).
pub fn beyond_support(normal: [f64; 2], h: f64) -> bool {
    normal[0] * normal[0] + normal[1] * normal[1] >= 4.0 * h * h
}

/// The ghost node of a boundary particle at `pos` with interface vector `normal`.
pub fn ghost_node(pos: [f64; 2], normal: [f64; 2]) -> [f64; 2] {
    [pos[0] + 2.0 * normal[0], pos[1] + 2.0 * normal[1]]
}

/// The corrected system's sums over the fluid neighbours of the ghost node `g`, and their
/// Shepard velocity.
struct Sums {
    a: Matrix3<f64>,
    rhs: Vector3<f64>,
    vel: [f64; 2],
}

/// What a boundary particle gets without fluid at its ghost: rho0, no ghost velocity.
fn no_fluid(rho0: f64) -> GhostValue {
    GhostValue {
        rho: rho0,
        vel: None,
        method: Method::Reference,
    }
}

/// The sums, None without fluid neighbours (zero kernel sum).
fn ghost_sums(
    g: [f64; 2],
    neighbours: impl IntoIterator<Item = Neighbour>,
    kernel: &Wendland<f64>,
    mass: f64,
) -> Option<Sums> {
    let mut a = Matrix3::<f64>::zeros();
    let mut rhs = Vector3::<f64>::zeros();
    let mut vel = [0.0; 2];
    for nb in neighbours {
        let d = [nb.pos[0] - g[0], nb.pos[1] - g[1]];
        let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
        let w = kernel.w(r);
        if w <= 0.0 {
            continue;
        }
        // grad_g W_gb = F(r) (r_g - r_b) = -F d
        let f = kernel.grad_factor(r);
        let dw = [-f * d[0], -f * d[1]];
        let v = mass / nb.rho;
        let row = [w, dw[0], dw[1]];
        for (i, ri) in row.iter().enumerate() {
            a[(i, 0)] += v * ri;
            a[(i, 1)] += v * d[0] * ri;
            a[(i, 2)] += v * d[1] * ri;
            rhs[i] += mass * ri;
        }
        vel[0] += v * w * nb.vel[0];
        vel[1] += v * w * nb.vel[1];
    }
    let shepard = a[(0, 0)];
    (shepard > 0.0).then(|| Sums {
        a,
        rhs,
        vel: [vel[0] / shepard, vel[1] / shepard],
    })
}

/// What the ghost-node interpolation needs beside a particle's geometry and neighbours.
#[derive(Debug, Clone, Copy)]
pub struct GhostModel<'k> {
    /// The interpolation: `extrapolated` or `clone` (docs/physics.md §6.3).
    pub form: flume_core::case::MdbcForm,
    /// The kernel.
    pub kernel: &'k Wendland<f64>,
    /// The fluid particles' mass [kg/m].
    pub mass: f64,
    /// The equation of state (rho0 for a particle without fluid; the clone form's pressure).
    pub eos: Tait,
    /// The particle spacing [m] (the clone form's condition number is scaled by dp^2).
    pub dp: f64,
}

impl<'k> GhostModel<'k> {
    /// The run's model: its form, mass, equation of state and spacing, with `kernel`.
    pub fn of(p: &crate::step::params::SimParams, kernel: &'k Wendland<f64>) -> Self {
        GhostModel {
            form: p.mdbc_form,
            kernel,
            mass: p.mass,
            eos: Tait {
                rho0: p.rho0,
                b: p.b,
                gamma: p.gamma,
            },
            dp: p.dp,
        }
    }
}

/// Density and ghost velocity for a boundary particle at `pos` with interface vector
/// `normal`, from the fluid `neighbours` of its ghost node (any superset of those within 2h),
/// by `m.form`: the `extrapolated` or the `clone` form (whose `body` is g - a_wall; the
/// extrapolated form ignores it); rho0 and no ghost velocity without fluid at the ghost.
pub fn ghost_value(
    m: &GhostModel,
    pos: [f64; 2],
    normal: [f64; 2],
    neighbours: impl IntoIterator<Item = Neighbour>,
    body: [f64; 2],
) -> GhostValue {
    use flume_core::case::MdbcForm;
    let g = ghost_node(pos, normal);
    let Some(sums) = ghost_sums(g, neighbours, m.kernel, m.mass) else {
        return no_fluid(m.eos.rho0);
    };
    match m.form {
        MdbcForm::Extrapolated => extrapolate([pos[0] - g[0], pos[1] - g[1]], sums),
        MdbcForm::Clone => clone_pressure(m, normal, sums, body),
    }
}

/// mDBC's `extrapolated` form: the ghost node's density by the corrected interpolation
/// extrapolated back to the particle, `back` = r_a - r_g from the ghost, along its gradient
/// (Shepard's where |det| < [`DET_MIN`] or the solve fails).
fn extrapolate(back: [f64; 2], Sums { a, rhs, vel }: Sums) -> GhostValue {
    let shepard = a[(0, 0)];
    let vel = Some(vel);
    if a.determinant().abs() >= DET_MIN {
        if let Some(x) = a.lu().solve(&rhs) {
            let rho = x[0] + x[1] * back[0] + x[2] * back[1];
            if rho.is_finite() {
                return GhostValue {
                    rho,
                    vel,
                    method: Method::Corrected,
                };
            }
        }
    }
    GhostValue {
        rho: rhs[0] / shepard,
        vel,
        method: Method::Shepard,
    }
}

/// Kernel sum at the ghost below which the `clone` form takes Shepard's density (at least
/// rho0), as DualSPHysics 5.4.
pub const CLONE_SUM_MIN: f64 = 0.1;
/// Largest scaled condition number dp^2 |A|_inf |A^-1|_inf of the corrected system for which
/// the `clone` form takes its density (as DualSPHysics 5.4).
pub const CLONE_COND_MAX: f64 = 50.0;

/// The Tait law's constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tait {
    /// rho0 [kg/m^3].
    pub rho0: f64,
    /// B [Pa].
    pub b: f64,
    /// gamma.
    pub gamma: f64,
}

/// mDBC's `clone` form (`constants.mdbc_form: clone`): the ghost node's density by the
/// corrected interpolation (only its value, where the system is well conditioned: kernel sum
/// at least [`CLONE_SUM_MIN`], |det| >= [`DET_MIN`], scaled condition number at most
/// [`CLONE_COND_MAX`]; else Shepard's, at least rho0 where the kernel sum is small), and the
/// particle's pressure that of the ghost carried along the wall's momentum gradient:
/// `p_a = p_g + rho0 (body . n_hat) ((r_a - r_g) . n_hat)`, `body` = g - a_wall (the vector
/// acceleration of gravity less the wall's), density from the Tait law. `m.dp` scales the
/// condition number.
fn clone_pressure(m: &GhostModel, normal: [f64; 2], sums: Sums, body: [f64; 2]) -> GhostValue {
    let (eos, dp) = (m.eos, m.dp);
    let Sums { a, rhs, vel } = sums;
    let shepard = a[(0, 0)];
    let vel = Some(vel);
    let shep = rhs[0] / shepard;
    let inf = |m: &Matrix3<f64>| {
        (0..3)
            .map(|i| (0..3).map(|j| m[(i, j)].abs()).sum::<f64>())
            .fold(0.0, f64::max)
    };
    let corrected = (shepard >= CLONE_SUM_MIN && a.determinant().abs() >= DET_MIN)
        .then(|| a.try_inverse())
        .flatten()
        .filter(|ai| dp * dp * inf(&a) * inf(ai) <= CLONE_COND_MAX)
        .map(|ai| (ai * rhs)[0])
        .filter(|r| r.is_finite());
    let (rho_g, method) = match corrected {
        Some(r) => (r, Method::Corrected),
        None if shepard < CLONE_SUM_MIN => (shep.max(eos.rho0), Method::Shepard),
        None => (shep, Method::Shepard),
    };
    let len = (normal[0] * normal[0] + normal[1] * normal[1]).sqrt();
    let carried = if len > 0.0 {
        let nh = [normal[0] / len, normal[1] / len];
        // (r_a - r_g) . n_hat = -2 |n|
        eos.rho0 * (body[0] * nh[0] + body[1] * nh[1]) * (-2.0 * len)
    } else {
        0.0
    };
    let p = flume_core::eos::tait_pressure(rho_g, eos.rho0, eos.b, eos.gamma) + carried;
    let rho = if p > -eos.b {
        flume_core::eos::tait_density(p, eos.rho0, eos.b, eos.gamma)
    } else {
        eos.rho0
    };
    GhostValue { rho, vel, method }
}

/// The boundary particle's velocity for `mode`, from the wall's velocity, the ghost's fluid
/// velocity (None: no fluid, the wall's velocity) and the interface vector `normal`.
pub fn slip_velocity(
    mode: SlipMode,
    wall: [f64; 2],
    ghost: Option<[f64; 2]>,
    normal: [f64; 2],
) -> [f64; 2] {
    let Some(vg) = ghost else { return wall };
    match mode {
        SlipMode::Wall => wall,
        SlipMode::NoSlip => [2.0 * wall[0] - vg[0], 2.0 * wall[1] - vg[1]],
        SlipMode::FreeSlip => {
            let len = (normal[0] * normal[0] + normal[1] * normal[1]).sqrt();
            if len == 0.0 {
                return wall;
            }
            let nh = [normal[0] / len, normal[1] / len];
            let vn_g = vg[0] * nh[0] + vg[1] * nh[1];
            let vn_w = wall[0] * nh[0] + wall[1] * nh[1];
            // keep the tangential part, mirror the normal part about the wall's
            let vn = 2.0 * vn_w - vn_g;
            [vg[0] + (vn - vn_g) * nh[0], vg[1] + (vn - vn_g) * nh[1]]
        }
    }
}

/// A moving boundary particle's interface vector and wall motion for mDBC (docs/physics.md
/// §8.6.2): for a piston (`hinge` none) its rest normal, the paddle's velocity `(X', 0)` and
/// acceleration `(X'', 0)`; for a flap hinged at `hinge` the rest normal rotated with the flap,
/// `n' = R(theta) n`, and the flap's rigid velocity `theta' (r'_z, -r'_x)` and acceleration
/// `theta'' (r'_z, -r'_x) - theta'^2 r'` at the particle (`r' = R(theta) (rest - hinge)`, the
/// rotation of [`crate::equations::integration::paddle_place`]). Returns
/// `(normal, velocity, acceleration)`.
pub fn paddle_wall(
    rest: [f64; 2],
    normal: [f64; 2],
    k: &crate::motion::PaddleKinematics,
    hinge: Option<[f64; 2]>,
) -> ([f64; 2], [f64; 2], [f64; 2]) {
    use crate::equations::integration::{flap_offset, paddle_acceleration};
    match hinge {
        None => (normal, [k.velocity, 0.0], [k.acceleration, 0.0]),
        Some(o) => {
            let (s, c) = k.displacement.sin_cos();
            let n = [
                normal[0] * c + normal[1] * s,
                -normal[0] * s + normal[1] * c,
            ];
            let (_, w) = flap_offset(rest, o, k.displacement);
            let v = [k.velocity * w[0], k.velocity * w[1]];
            (n, v, paddle_acceleration(rest, k, hinge))
        }
    }
}

/// A floating body's boundary particle's interface vector and wall motion for mDBC
/// (CPU backend only, docs/physics.md §6.7): the rest normal `normal` rotated with the body,
/// `n' = R(theta) n` (counter-clockwise theta, the rotation of
/// [`crate::equations::floating::place`]), the body's rigid velocity at the particle,
/// `V + omega (-r_z, r_x)` with `r = R(theta) (rest - X0)`, and as wall acceleration (the
/// `clone` form's) only the centripetal part `-omega^2 r`: the body's linear and angular
/// accelerations are not kept in its state and are taken as zero. Returns
/// `(normal, velocity, acceleration)`.
pub fn body_wall(
    b: &crate::equations::floating::RigidBody,
    rest: [f64; 2],
    normal: [f64; 2],
) -> ([f64; 2], [f64; 2], [f64; 2]) {
    let s = &b.state;
    let (sn, cs) = s.angle.sin_cos();
    let rot = |v: [f64; 2]| [cs * v[0] - sn * v[1], sn * v[0] + cs * v[1]];
    let r = rot([rest[0] - b.centre0[0], rest[1] - b.centre0[1]]);
    let n = rot(normal);
    let v = [s.vel[0] - s.omega * r[1], s.vel[1] + s.omega * r[0]];
    let w2 = s.omega * s.omega;
    (n, v, [-w2 * r[0], -w2 * r[1]])
}

/// The CPU backend's mDBC pass, run before each interaction pass: for every boundary particle
/// of `parts` (sorted order, the same as `hot`'s), its ghost node's fluid neighbours are found
/// through the cell list around the ghost's own cell (the ghost lies up to twice the particle's
/// depth, 7 dp for the deepest of 4 layers, from the particle: beyond the particle's stencil),
/// the density is extrapolated ([`extrapolate`], in f64 in the frame of the ghost's cell, so it
/// is as exact at x = 28 m as at 0) and the velocity set by `slip` ([`slip_velocity`], wall
/// velocity 0 for fixed particles, the paddle's for moving ones, a flap's normals rotated with
/// it, [`paddle_wall`]; with `mdbc_form: clone` the density from [`clone_pressure`], the
/// wall's acceleration the paddle's at the particle; a floating body's particles, those of
/// `floating`, get their body's wall, [`body_wall`]). Writes the density into
/// `parts` and `mrho`, the velocity into `parts`, and refreshes the boundary entries of `hot`
/// (density, inverse, pressure, velocity). `normals` is indexed by particle id. Reads only
/// fluid entries of `hot` and writes only boundary ones, so the result does not depend on the
/// order. No allocation.
#[allow(clippy::too_many_arguments)]
pub(crate) fn cpu_pass(
    cells: &crate::equations::neighbours::CellList,
    hot: &mut crate::equations::interaction::Hot,
    parts: &mut [crate::equations::Particle],
    mrho: &mut [f64],
    normals: &[[f32; 2]],
    p: &crate::step::params::SimParams,
    kernel: &Wendland<f64>,
    paddle: crate::motion::PaddleKinematics,
    floating: &[crate::equations::floating::RigidBody],
) {
    use flume_core::particles::Kind;
    let model = GhostModel::of(p, kernel);
    use rayon::prelude::*;
    let n = parts.len();
    {
        let hot = &*hot;
        parts
            .par_iter_mut()
            .zip(mrho[..n].par_iter_mut())
            .with_min_len(512)
            .for_each(|(q, m)| {
                if q.kind == Kind::Fluid {
                    return;
                }
                let nv = normals[q.id as usize];
                let nv = [nv[0] as f64, nv[1] as f64];
                let floater = if q.kind == Kind::Moving {
                    floating.iter().find(|b| b.holds(q.id))
                } else {
                    None
                };
                let (nv, wall, wall_acc) = if let Some(b) = floater {
                    body_wall(b, q.rest, nv)
                } else if q.kind == Kind::Moving {
                    paddle_wall(q.rest, nv, &paddle, p.flap_hinge)
                } else {
                    (nv, [0.0, 0.0], [0.0, 0.0])
                };
                if beyond_support(nv, p.h) {
                    q.rho = p.rho0;
                    q.vel = [wall[0] as f32, wall[1] as f32];
                    *m = p.rho0;
                    return;
                }
                let g = ghost_node(q.pos, nv);
                let (gx, gz) = cells.coords(g);
                let o = cells.cell_origin(gx, gz);
                let z0 = gz.saturating_sub(1);
                let z1 = (gz + 1).min(cells.nz - 1);
                let x0 = gx.saturating_sub(1);
                let x1 = (gx + 1).min(cells.nx - 1);
                let cell = cells.cell;
                let rel = [q.pos[0] - o[0], q.pos[1] - o[1]];
                let gr = [rel[0] + 2.0 * nv[0], rel[1] + 2.0 * nv[1]];
                let support2 = p.support * p.support;
                let nbrs = (z0..=z1)
                    .flat_map(move |z| (x0..=x1).map(move |x| (x, z)))
                    .flat_map(move |(x, z)| {
                        let shift = [(x as f64 - gx as f64) * cell, (z as f64 - gz as f64) * cell];
                        cells.fluid(z * cells.nx + x).filter_map(move |b| {
                            let off = hot.off[b];
                            let pos = [off[0] as f64 + shift[0], off[1] as f64 + shift[1]];
                            let d = [pos[0] - gr[0], pos[1] - gr[1]];
                            if d[0] * d[0] + d[1] * d[1] >= support2 {
                                return None;
                            }
                            let v = hot.vel[b];
                            Some(Neighbour {
                                pos,
                                rho: hot.rho[b][0] as f64,
                                vel: [v[0] as f64, v[1] as f64],
                            })
                        })
                    });
                let body = [-wall_acc[0], -p.g - wall_acc[1]];
                let gv = ghost_value(&model, rel, nv, nbrs, body);
                let v = slip_velocity(p.slip, wall, gv.vel, nv);
                // Clamped to rho0 as DBC's: where the ghost's support is cut by a free surface
                // (walls at the waterline, a thin surge over the bed) the extrapolated density
                // falls below rho0, and the tensile pressure then pulls fluid into the wall
                // (unclamped, the still tank lost 7 particles through its side walls at the
                // waterline in 2 s and the dam break's surge tip was sucked into the bed).
                let rho = gv.rho.max(p.rho0);
                q.rho = rho;
                q.vel = [v[0] as f32, v[1] as f32];
                *m = rho;
            });
    }
    let parts = &*parts;
    hot.vel
        .par_iter_mut()
        .zip(hot.rho.par_iter_mut())
        .zip(hot.press.par_iter_mut())
        .zip(parts.par_iter())
        .with_min_len(2048)
        .for_each(|(((vel, rho), press), q)| {
            if q.kind != Kind::Fluid {
                *vel = q.vel;
                *rho = [q.rho as f32, (1.0 / q.rho) as f32];
                *press = flume_core::eos::tait_pressure(q.rho, p.rho0, p.b, p.gamma) as f32;
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Fluid on a lattice over z > 0 up to `top`, x in (0, 1), density linear in z.
    fn lattice(dp: f64, top: f64, rho: impl Fn(f64) -> f64) -> Vec<Neighbour> {
        let mut v = Vec::new();
        let (nx, nz) = ((1.0 / dp) as usize, (top / dp).round() as usize);
        for j in 0..nz {
            for i in 0..nx {
                let p = [(i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp];
                v.push(Neighbour {
                    pos: p,
                    rho: rho(p[1]),
                    vel: [0.3, 0.0],
                });
            }
        }
        v
    }

    /// The clone form over a hydrostatic column (dp/dz = -rho g, the Tait law) on a jittered
    /// lattice: every layer within 2h of the bed, and a side wall at the waterline whose
    /// support the surface cuts, get the column's density at their depth (the ghost's value is
    /// the corrected interpolation's, exact for the column to its curvature, within 0.5 Pa; the
    /// carried pressure uses rho0 where the column has rho, 0.7 % more at the bed: within 1 %
    /// of rho0 g times the distance carried, 2 |n|). A wall accelerating at a into the
    /// fluid gets rho0 a 2|n| more pressure than a still one.
    #[test]
    fn clone_form_carries_the_hydrostatic_pressure() {
        let dp = 0.02;
        let k = Wendland::new(1.2 * 2f64.sqrt() * dp);
        let (rho0, gamma, g) = (1000.0, 7.0, 9.81);
        let b = rho0 * 37.06f64.powi(2) / gamma;
        let eos = Tait { rho0, b, gamma };
        let e = 1.0 - 1.0 / gamma;
        let p_at = |z: f64| b * ((1.0 + e * rho0 * g * (1.0 - z) / b).powf(1.0 / e) - 1.0);
        let rho_at = |z: f64| flume_core::eos::tait_density(p_at(z), rho0, b, gamma);
        let mut fluid = lattice(dp, 1.0, rho_at);
        for (i, f) in fluid.iter_mut().enumerate() {
            let j = ((i * 7919) % 101) as f64 / 101.0 - 0.5;
            f.pos[0] += 0.2 * dp * j;
            f.pos[1] = (f.pos[1] + 0.15 * dp * (0.5 - j.abs())).max(0.3 * dp);
            f.rho = rho_at(f.pos[1]);
        }
        let p_of = |gv: GhostValue| flume_core::eos::tait_pressure(gv.rho, rho0, b, gamma);
        let model = GhostModel {
            form: flume_core::case::MdbcForm::Clone,
            kernel: &k,
            mass: rho0 * dp * dp,
            eos,
            dp,
        };
        let at = |pos: [f64; 2], normal: [f64; 2], body: [f64; 2]| {
            ghost_value(&model, pos, normal, fluid.iter().copied(), body)
        };
        for (pos, normal) in [
            ([0.5, -0.5 * dp], [0.0, 0.5 * dp]),
            ([0.5, -1.5 * dp], [0.0, 1.5 * dp]),
            ([0.5, -2.5 * dp], [0.0, 2.5 * dp]),
            ([1.0 + 0.5 * dp, 0.99], [-0.5 * dp, 0.0]),
        ] {
            let gv = at(pos, normal, [0.0, -g]);
            assert_eq!(gv.method, Method::Corrected, "at {pos:?}");
            let want = p_at(pos[1]);
            let carry = 2.0 * normal[0].hypot(normal[1]);
            assert!(
                (p_of(gv) - want).abs() < 0.01 * rho0 * g * carry + 0.5,
                "at {pos:?}: {} vs {want}",
                p_of(gv)
            );
        }
        // a wall on the left (interface at x = 0) accelerating at 2 m/s^2 into the fluid
        let (pos, normal) = ([-0.5 * dp, 0.5], [0.5 * dp, 0.0]);
        let still = at(pos, normal, [0.0, -g]);
        let pushed = at(pos, normal, [-2.0, -g]);
        let extra = p_of(pushed) - p_of(still);
        assert!(
            (extra - rho0 * 2.0 * dp).abs() < 1e-6 * rho0 * 2.0 * dp,
            "{extra}"
        );
    }

    /// The extrapolated form's model for water of rho0 1000 at spacing `dp`.
    fn extrapolated_model(k: &Wendland<f64>, dp: f64) -> GhostModel<'_> {
        GhostModel {
            form: flume_core::case::MdbcForm::Extrapolated,
            kernel: k,
            mass: 1000.0 * dp * dp,
            eos: Tait {
                rho0: 1000.0,
                b: 1000.0 * 37.06f64.powi(2) / 7.0,
                gamma: 7.0,
            },
            dp,
        }
    }

    #[test]
    fn linear_density_is_extrapolated_exactly() {
        let dp = 0.02;
        let k = Wendland::new(1.2 * 2f64.sqrt() * dp);
        let field = |z: f64| 1000.0 + 9.81 * 1000.0 / (37.06f64 * 37.06) * (1.0 - z) * 1.0;
        let fluid = lattice(dp, 1.0, field);
        let m = extrapolated_model(&k, dp);
        for layer in 0..4 {
            let z = -(layer as f64 + 0.5) * dp;
            let g = ghost_value(&m, [0.5, z], [0.0, -z], fluid.iter().copied(), [0.0; 2]);
            assert_eq!(g.method, Method::Corrected);
            // first-order consistency: the linear field at the particle, to 1e-6 relative
            assert!(
                (g.rho - field(z)).abs() < 1e-6 * 1000.0,
                "layer {layer}: {} vs {}",
                g.rho,
                field(z)
            );
            assert!((g.vel.unwrap()[0] - 0.3).abs() < 1e-9);
        }
        // near the free surface, where the support is truncated, still exact for a linear field
        let wall = [1.0 + 0.5 * dp, 0.99];
        let g = ghost_value(&m, wall, [-0.5 * dp, 0.0], fluid.iter().copied(), [0.0; 2]);
        assert!((g.rho - field(0.99)).abs() < 1e-6 * 1000.0, "{}", g.rho);
    }

    #[test]
    fn falls_back_to_shepard_and_rho0() {
        let dp = 0.02;
        let k = Wendland::new(1.2 * 2f64.sqrt() * dp);
        let one = [Neighbour {
            pos: [0.5, 0.02],
            rho: 1010.0,
            vel: [0.0, 0.0],
        }];
        let m = extrapolated_model(&k, dp);
        let g = ghost_value(&m, [0.5, -0.01], [0.0, 0.01], one, [0.0; 2]);
        assert_eq!(g.method, Method::Shepard);
        assert!((g.rho - 1010.0).abs() < 1e-9);
        let m = GhostModel { mass: 0.4, ..m };
        let g = ghost_value(&m, [0.5, -0.01], [0.0, 0.01], [], [0.0; 2]);
        assert_eq!((g.rho, g.method), (1000.0, Method::Reference));
    }

    /// A hydrostatic block (30 x 30 particles, dp 0.01) on a bed of 4 layers of `bed` boundary
    /// particles, fluid velocity `vel`, with mDBC in slip mode `slip`; returns the backend after
    /// one pass of rates, and the parameters.
    fn block_on_bed(
        bed: flume_core::particles::Kind,
        slip: SlipMode,
        vel: [f32; 2],
        paddle_vel: f64,
    ) -> (crate::cpu::CpuBackend, crate::step::params::SimParams) {
        use flume_core::case::{BoundaryCondition, BoxSpec};
        use flume_core::particles::ParticleSet;
        let (dp, n) = (0.01, 30);
        let depth = n as f64 * dp;
        let domain = BoxSpec {
            min: [-0.1, -0.1],
            max: [depth + 0.1, depth + 0.1],
        };
        let mut p = crate::step::params::SimParams::for_test(dp, depth, 10.0, domain);
        p.boundary = BoundaryCondition::Mdbc;
        p.slip = slip;
        let mut s = ParticleSet::default();
        crate::testutil::push_hydrostatic_block(&mut s, &p, n, dp);
        s.vel.iter_mut().for_each(|v| *v = vel);
        let mut normals = vec![[0.0f32; 2]; s.len()];
        for j in 0..4 {
            for i in 0..n {
                let z = -(j as f64 + 0.5) * dp;
                s.push([(i as f64 + 0.5) * dp, z], 1000.0, bed);
                normals.push([0.0, -z as f32]);
            }
        }
        // without normals, mDBC is refused
        assert!(matches!(
            crate::cpu::CpuBackend::new(&s, p, Default::default()),
            Err(crate::cpu::CpuError::NoNormals)
        ));
        let paddle = crate::motion::PaddleKinematics {
            displacement: 0.0,
            velocity: paddle_vel,
            acceleration: 0.0,
        };
        let mut b = crate::cpu::CpuBackend::with_normals(&s, Some(&normals), p, paddle).unwrap();
        b.compute_rates();
        (b, p)
    }

    /// The wiring: over a still hydrostatic block, every bed particle within 2h of the
    /// interface has the Tait hydrostatic density continued to its depth (the column's curvature over the 7 dp from
    /// the deepest particle to its ghost, and f32 densities, bound the error by about 0.02
    /// kg/m^3, 0.2 % of the bed's excess density of 10 kg/m^3: tolerance 0.03 kg/m^3), the
    /// deeper fourth layer rho0, and the fixed bed's velocity is zero.
    #[test]
    fn still_block_bed_gets_the_hydrostatic_density() {
        use flume_core::particles::Kind;
        let (b, p) = block_on_bed(Kind::Fixed, SlipMode::Wall, [0.0; 2], 0.0);
        let depth = 0.3;
        let mut worst: f64 = 0.0;
        let (mut count, mut deep) = (0, 0);
        for q in b.particles().iter().filter(|q| q.kind == Kind::Fixed) {
            // the fourth layer lies 3.5 dp behind the interface, beyond 2h = 3.39 dp: rho0
            let want = if beyond_support([0.0, -q.pos[1]], p.h) {
                deep += 1;
                p.rho0
            } else {
                flume_core::eos::hydrostatic_density(q.pos[1], depth, p.rho0, p.g, p.b, p.gamma)
            };
            worst = worst.max((q.rho - want).abs());
            assert_eq!(q.vel, [0.0; 2]);
            count += 1;
        }
        eprintln!("mdbc still block: worst bed density error {worst:.2e} kg/m^3");
        assert_eq!((count, deep), (120, 30));
        assert!(worst < 0.03, "bed density off by {worst} kg/m^3");
    }

    /// Slip modes through the backend: a block moving at u = 0.3 m/s over a paddle-like moving
    /// bed at 0.1 m/s: wall mode gives the bed 0.1, no-slip 2 (0.1) - 0.3 = -0.1, free slip the
    /// fluid's tangential 0.3 (the normal part is zero on both sides).
    #[test]
    fn slip_modes_through_the_backend() {
        use flume_core::particles::Kind;
        for (mode, want) in [
            (SlipMode::Wall, 0.1f32),
            (SlipMode::NoSlip, -0.1),
            (SlipMode::FreeSlip, 0.3),
        ] {
            let (b, p) = block_on_bed(Kind::Moving, mode, [0.3, 0.0], 0.1);
            for q in b.particles().iter().filter(|q| q.kind == Kind::Moving) {
                // beyond the support (the fourth layer): the wall's own velocity
                let want = if beyond_support([0.0, -q.pos[1]], p.h) {
                    0.1
                } else {
                    want
                };
                assert!(
                    (q.vel[0] - want).abs() < 1e-5 && q.vel[1].abs() < 1e-5,
                    "{mode:?}: bed velocity {:?}, want {want}",
                    q.vel
                );
            }
        }
    }

    /// A flap's particle keeps its interface on the flap's face: a particle o behind the face
    /// of a flap hinged at its foot (interface vector (o, 0) at rest) turned by theta has its
    /// interface point on the turned face, its wall velocity normal to r' with speed
    /// theta' |r'| and, with no angular acceleration, a centripetal acceleration theta'^2 |r'|
    /// towards the hinge; a piston's normals and motion are its own.
    #[test]
    fn paddle_wall_turns_with_the_flap() {
        use crate::equations::integration::paddle_place;
        use crate::motion::PaddleKinematics;
        let hinge = [0.3, 0.1];
        let k = PaddleKinematics {
            displacement: 0.15,
            velocity: 0.7,
            acceleration: 0.0,
        };
        for (o, z) in [(0.005, 0.2), (0.025, 0.45), (0.015, 0.11)] {
            let rest = [hinge[0] - o, z];
            let (n, v, a) = paddle_wall(rest, [o, 0.0], &k, Some(hinge));
            let (pos, pv) = paddle_place(rest, &k, Some(hinge));
            let face = [pos[0] + n[0] - hinge[0], pos[1] + n[1] - hinge[1]];
            // the turned face's direction (sin theta, cos theta): cross product zero
            let (s, c) = k.displacement.sin_cos();
            assert!((face[0] * c - face[1] * s).abs() < 1e-15, "{face:?}");
            assert!((n[0].hypot(n[1]) - o).abs() < 1e-15);
            let r = [pos[0] - hinge[0], pos[1] - hinge[1]];
            let rr = r[0].hypot(r[1]);
            assert!((v[0] * r[0] + v[1] * r[1]).abs() < 1e-14);
            assert!((v[0].hypot(v[1]) - k.velocity * rr).abs() < 1e-14);
            assert!((v[0] - pv[0] as f64).abs() < 1e-7 && (v[1] - pv[1] as f64).abs() < 1e-7);
            let w2 = k.velocity * k.velocity;
            assert!((a[0] + w2 * r[0]).abs() < 1e-14 && (a[1] + w2 * r[1]).abs() < 1e-14);
        }
        let piston = PaddleKinematics {
            displacement: 0.01,
            velocity: 0.2,
            acceleration: 1.5,
        };
        assert_eq!(
            paddle_wall([0.0, 0.3], [0.01, 0.0], &piston, None),
            ([0.01, 0.0], [0.2, 0.0], [1.5, 0.0])
        );
    }

    /// A floating body's particle keeps its interface on the body's turned outline: a particle
    /// o below the bottom face of a box (interface vector (0, -o) at rest) of a body turned by
    /// theta has its interface point on the turned face (the face's point rotated about the
    /// centre), its wall velocity is the one [`crate::equations::floating::place`] gives the
    /// particle, and its wall acceleration the centripetal -omega^2 r.
    #[test]
    fn body_wall_turns_with_the_body() {
        use crate::equations::floating::{place, RigidBody, RigidState};
        let c0 = [0.3, 0.1];
        let s = RigidState {
            pos: [0.31, 0.095],
            angle: 0.2,
            vel: [0.05, -0.02],
            omega: 0.7,
        };
        let b = RigidBody {
            first_id: 0,
            count: 1,
            mass: 10.0,
            inertia: 0.02,
            free: [true; 3],
            centre0: c0,
            state: s,
            pre: s,
            hold: 0.0,
            clock: 0.0,
        };
        let (sn, cs) = s.angle.sin_cos();
        for (x, o) in [(0.255, 0.005), (0.3, 0.015), (0.345, 0.025)] {
            let rest = [x, 0.05 + o];
            let (n, v, a) = body_wall(&b, rest, [0.0, -o]);
            let (pos, pv) = place(&b, rest);
            // the rest interface point (x, 0.05), placed with the body
            let (face, _) = place(&b, [x, 0.05]);
            let at = [pos[0] + n[0], pos[1] + n[1]];
            assert!((at[0] - face[0]).abs() < 1e-15 && (at[1] - face[1]).abs() < 1e-15);
            // still normal to the turned face (direction (cos, sin))
            assert!((n[0] * cs + n[1] * sn).abs() < 1e-15 && (n[0].hypot(n[1]) - o).abs() < 1e-15);
            assert!((v[0] - pv[0] as f64).abs() < 1e-7 && (v[1] - pv[1] as f64).abs() < 1e-7);
            let r = [pos[0] - s.pos[0], pos[1] - s.pos[1]];
            let w2 = s.omega * s.omega;
            assert!((a[0] + w2 * r[0]).abs() < 1e-14 && (a[1] + w2 * r[1]).abs() < 1e-14);
        }
    }

    #[test]
    fn slip_modes() {
        let n = [0.0, 0.01]; // wall below, fluid above
        let vg = Some([0.4, 0.1]);
        assert_eq!(slip_velocity(SlipMode::Wall, [0.0, 0.0], vg, n), [0.0, 0.0]);
        assert_eq!(
            slip_velocity(SlipMode::NoSlip, [0.0, 0.0], vg, n),
            [-0.4, -0.1]
        );
        let fs = slip_velocity(SlipMode::FreeSlip, [0.0, 0.0], vg, n);
        assert!((fs[0] - 0.4).abs() < 1e-12 && (fs[1] + 0.1).abs() < 1e-12);
        assert_eq!(
            slip_velocity(SlipMode::NoSlip, [0.2, 0.0], None, n),
            [0.2, 0.0]
        );
    }
}
