//! The loads on named bodies (docs/physics.md §6.6): the force and moment that the fluid's
//! pair terms of the momentum equation (§4.1, §4.2) exert on each body's boundary particles,
//! evaluated on the inputs of the last interaction pass (the corrector's, at t + dt/2), so the
//! sums are exactly the reaction to what the fluid felt from the body in that pass.
//!
//! For a boundary particle b of a body and its fluid neighbours a (the interaction's pair term
//! on a, per m_b, being `-T_ab grad_a W_ab` plus, with `laminar_lo_shao`, `+L_ab v_ab`):
//!
//! ```text
//! F_b = -sum_a m_a (dv_a/dt)_b = m^2 sum_a ( T_ab F_ab r_ab - L_ab v_ab )
//! T_ab = (p_a + p_b)/(rho_a rho_b) + Pi_ab,   grad_a W_ab = F_ab r_ab,  r_ab = r_a - r_b
//! ```
//!
//! With the kernel gradient correction (§4.1.1) the pressure part of T_ab acts along
//! (L_a + I)/2 grad_a W_ab (a body's particles keep L = I), as in the interaction.
//!
//! and a body's load is F = sum_b F_b, M = sum_b (x_b - x_p) F_b,z - (z_b - z_p) F_b,x about its
//! moment point p (positive counter-clockwise with x to the right and z up). The pass runs
//! only at gauge times and only over the bodies' particles: without bodies it costs nothing.

pub mod gpu;

#[cfg(test)]
mod gpu_tests;

use super::interaction::Hot;
use super::neighbours::CellList;
pub use crate::step::backend::{Load, LoadBody};
use crate::step::{Consts, LamForm};

/// The body of particle id `id` (its index in `bodies`), if any.
pub fn body_of(bodies: &[LoadBody], id: u32) -> Option<usize> {
    bodies
        .iter()
        .position(|b| id >= b.first_id && id - b.first_id < b.count)
}

/// The force [N/m] on the boundary particle at sorted index `i` from its fluid neighbours, in
/// the f32 arithmetic of the interaction pass (the same terms as `interaction::pairs`, seen
/// from b).
pub fn particle_force(i: usize, cells: &CellList, hot: &Hot, k: &Consts) -> [f32; 2] {
    let key = hot.key[i];
    let c = (key >> 1) as usize;
    let (cx, cz) = (c % cells.nx, c / cells.nx);
    let ob = hot.off[i];
    let vb = hot.vel[i];
    let [rb, irb] = hot.rho[i];
    let pb = hot.press[i];
    let (z0, z1) = (cz.saturating_sub(1), (cz + 1).min(cells.nz - 1));
    let (x0, x1) = (cx.saturating_sub(1), (cx + 1).min(cells.nx - 1));
    let lam_mcg = k.lam != 0.0 && k.lam_form == LamForm::Mcg;
    let lam_ls = k.lam != 0.0 && k.lam_form == LamForm::LoShao;
    let kgc = k.kgc_hi > 0.0;
    let (mut fx, mut fz) = (0.0f32, 0.0f32);
    for z in z0..=z1 {
        let sz = ob[1] - (z as i32 - cz as i32) as f32 * k.cell;
        for a in cells.row_range(z, x0, x1) {
            if hot.key[a] & 1 == 0 {
                continue;
            }
            let ca = (hot.key[a] >> 1) as usize;
            let sx = ob[0] - ((ca % cells.nx) as i32 - cx as i32) as f32 * k.cell;
            // r_b - r_a, as the interaction's walk computes it
            let dx = sx - hot.off[a][0];
            let dz = sz - hot.off[a][1];
            let r2 = dx * dx + dz * dz;
            if r2 >= k.support2 {
                continue;
            }
            let q = r2.sqrt() * k.kernel.inv_h;
            let w = 1.0 - q / 2.0;
            let fac = k.kernel.grad_coef * w * w * w;
            let (rx, rz) = (-dx, -dz); // r_ab = r_a - r_b
            let [ra, ira] = hot.rho[a];
            let dvx = hot.vel[a][0] - vb[0];
            let dvz = hot.vel[a][1] - vb[1];
            let inv_r2e = 1.0 / (r2 + k.eta2);
            let dot = (dvx * rx + dvz * rz) * inv_r2e;
            let mut term = (hot.press[a] + pb) * ira * irb;
            if kgc {
                // the pressure part along (L_a + L_b)/2 grad W, L_b = I (interaction::pairs)
                let la = hot.correction_matrix(a);
                let (sxx, sxz, szz) = (0.5 * (la[0] + 1.0), 0.5 * la[1], 0.5 * (la[2] + 1.0));
                fx += term * (sxx * fac * rx + sxz * fac * rz);
                fz += term * (sxz * fac * rx + szz * fac * rz);
                term = 0.0;
            }
            if dot < 0.0 {
                term -= k.visc * dot / (ra + rb);
            }
            if lam_mcg {
                term -= k.lam * dot / (ra + rb);
            }
            fx += term * fac * rx;
            fz += term * fac * rz;
            if lam_ls {
                let l = k.lam * (fac * r2) * inv_r2e / (ra + rb);
                fx -= l * dvx;
                fz -= l * dvz;
            }
        }
    }
    let m2 = k.mass * k.mass;
    [m2 * fx, m2 * fz]
}

/// The loads on `bodies` from the hot data and cell list of the last pass; `ids` and `pos`
/// are the particles' ids and positions [m] in the same sorted order (the first
/// `hot.key.len()` count).
pub fn body_loads(
    cells: &CellList,
    hot: &Hot,
    k: &Consts,
    ids: impl Fn(usize) -> u32,
    pos: impl Fn(usize) -> [f64; 2],
    bodies: &[LoadBody],
) -> Vec<Load> {
    let mut out = vec![Load::default(); bodies.len()];
    if bodies.is_empty() {
        return out;
    }
    for i in 0..hot.key.len() {
        if hot.key[i] & 1 == 1 {
            continue;
        }
        let Some(b) = body_of(bodies, ids(i)) else {
            continue;
        };
        let f = particle_force(i, cells, hot, k);
        let (fx, fz) = (f[0] as f64, f[1] as f64);
        let p = pos(i);
        let a = bodies[b].about;
        let l = &mut out[b];
        l.fx += fx;
        l.fz += fz;
        l.m += (p[0] - a[0]) * fz - (p[1] - a[1]) * fx;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::CpuBackend;
    use crate::gpu::tests::jittered_tank;
    use crate::step::backend::Backend;
    use flume_core::particles::Kind;

    /// The loads are the reaction to what the fluid felt: with every boundary particle of the
    /// jittered tank in one body, its load equals minus the fluid's total momentum rate
    /// (the fluid-fluid pair forces cancel), within 1e-5 of the body's weight-scale load, plain
    /// and with the kernel gradient correction (whose pressure term the loads must share).
    #[test]
    fn a_body_of_every_wall_carries_the_fluids_momentum_rate() {
        let (nfx, nfz) = (40, 20);
        let (set, p0) = jittered_tank(0.01, nfx, nfz, 5);
        let nf = (nfx * nfz) as u32;
        let all = [LoadBody {
            first_id: nf,
            count: set.len() as u32 - nf,
            about: [0.0, 0.0],
        }];
        for kgc in [None, Some([0.5, 0.75])] {
            let mut p = p0;
            p.kgc = kgc;
            let mut cpu = CpuBackend::new(&set, p, Default::default()).unwrap();
            cpu.compute_rates();
            let (ace, _) = cpu.rates();
            let mut want = [0.0f64; 2];
            for (q, a) in cpu.particles().iter().zip(ace) {
                if q.kind == Kind::Fluid {
                    want[0] -= p.mass * a[0] as f64;
                    want[1] -= p.mass * a[1] as f64;
                }
            }
            let got = cpu.body_loads(&all)[0];
            let scale = want[1].abs();
            println!(
                "{kgc:?}: load ({:.4}, {:.4}) N/m, fluid's -m sum a ({:.4}, {:.4})",
                got.fx, got.fz, want[0], want[1]
            );
            assert!(scale > 10.0, "{want:?}");
            for (g, w) in [(got.fx, want[0]), (got.fz, want[1])] {
                assert!((g - w).abs() < 1e-5 * scale, "{kgc:?}: load {g} vs {w}");
            }
        }
    }
}
