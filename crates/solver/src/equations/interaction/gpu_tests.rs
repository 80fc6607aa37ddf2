//! The interaction pass on the GPU against its CPU form, for every density-diffusion variant,
//! the laminar viscosity and the kernel gradient correction.

use crate::cpu::CpuBackend;
use crate::gpu::tests::{gpu_or_skip, jittered_tank};
use crate::gpu::GpuBackend;
use crate::motion::PaddleKinematics;
use crate::step::backend::{Backend, HostParticles, Selection, StageStats};
use crate::step::SimParams;
use flume_core::case::{DensityDiffusion, Viscosity};
use flume_core::eos::tait_pressure;
use flume_core::particles::Kind;

/// Per particle, the error scales of the acceleration and of the density rate, in f64 from the
/// CPU backend's state: sum_b |term_ab| (1 + 3 (2h) / (2h - r_ab)), the second part being the
/// kernel's sensitivity to the f32 rounding of positions (about eps 2h) near its edge, where
/// F = c (1 - q/2)^3 changes by 3 dr / (2h - r) relative.
fn abs_sums(cpu: &CpuBackend, p: &SimParams) -> Vec<(f64, f64)> {
    let parts = cpu.particles();
    let k = flume_core::kernel::Wendland::new(p.h);
    let press = |r: f64| tait_pressure(r, p.rho0, p.b, p.gamma);
    parts
        .iter()
        .map(|a| {
            let (mut sa, mut sr) = (0.0, 0.0);
            for b in parts {
                let (dx, dz) = (a.pos[0] - b.pos[0], a.pos[1] - b.pos[1]);
                let r2 = dx * dx + dz * dz;
                if r2 >= 4.0 * p.h * p.h {
                    continue;
                }
                let fluid_b = b.kind == Kind::Fluid;
                if a.kind != Kind::Fluid && !fluid_b {
                    continue;
                }
                // f32 positions are off by ~eps 2h; near the support's edge F = c (1 - q/2)^3
                // amplifies that by 3 / (2h - r) relative
                let r = r2.sqrt();
                let f = k.grad_factor(r).abs() * r * (1.0 + 3.0 * 2.0 * p.h / (2.0 * p.h - r));
                let dv = ((a.vel[0] - b.vel[0]) as f64).hypot((a.vel[1] - b.vel[1]) as f64);
                let term = (press(a.rho) + press(b.rho)).abs() / (a.rho * b.rho)
                    + (2.0 * p.alpha * p.c0 * p.h + 16.0 * p.laminar_nu()) * dv * r2.sqrt()
                        / (r2 + p.eta2)
                        / (a.rho + b.rho);
                sa += p.mass * term * f;
                sr += p.mass * a.rho / b.rho * dv * f;
                if fluid_b && p.diffusion != DensityDiffusion::None {
                    let dd = ((a.rho - b.rho).abs() + 2.0) * f * r2.sqrt() / (r2 + p.eta2);
                    sr += 2.0 * p.h * p.delta * p.c0 * p.mass * dd / b.rho.min(1.0);
                }
            }
            (sa, sr)
        })
        .collect()
}

/// The paddle of these tests: displaced and moving, so that its particles' velocity counts.
const PADDLE: PaddleKinematics = PaddleKinematics {
    displacement: 0.004,
    velocity: -0.2,
    acceleration: 0.0,
};

/// One pass on `set` with `p` on both backends.
struct Both {
    /// The GPU's rates, in its (sorted) order.
    rates: Vec<([f32; 2], f32)>,
    /// The GPU's slot of each particle id.
    at: Vec<usize>,
    /// The GPU's and the CPU's stage maxima.
    gs: StageStats,
    cs: StageStats,
    /// The CPU backend after its pass.
    cpu: CpuBackend,
}

fn both_rates(
    gpu: &crate::gpu::Gpu,
    set: &flume_core::particles::ParticleSet,
    p: SimParams,
) -> Both {
    let mut cpu = CpuBackend::new(set, p, PADDLE).unwrap();
    let cs = cpu.compute_rates();
    let mut g = GpuBackend::with_gpu(gpu.clone(), set, p, PADDLE).unwrap();
    let gs = g.compute_rates().unwrap();
    let rates = g.rates().unwrap();
    let mut host = HostParticles::default();
    g.download(Selection::All, &mut host);
    assert_eq!(host.set.len(), set.len());
    let at = crate::gpu::tests::slots_by_id(&host.set.id, set.len());
    Both {
        rates,
        at,
        gs,
        cs,
        cpu,
    }
}

/// The kernel gradient correction (docs/physics.md §4.1.1) on the GPU against the CPU: the
/// accelerations particle by particle within 16 eps sum_b |term_ab| (the bound of
/// [`interaction_matches_cpu`], doubled for L's entries, up to about 2, and the matrices' own
/// rounding), on a jittered tank where the correction moves them by far more than that (the
/// plain pass differs from the corrected one by more than 50 times the bound somewhere).
#[test]
fn kgc_interaction_matches_cpu() {
    let Some(gpu) = gpu_or_skip("kgc_interaction_matches_cpu") else {
        return;
    };
    let (set, mut p) = jittered_tank(0.01, 40, 30, 2);
    let (tol, eps) = (16.0, f32::EPSILON as f64);
    p.diffusion = DensityDiffusion::Fourtakas;
    p.alpha = 0.01;
    let mut plain = CpuBackend::new(&set, p, PADDLE).unwrap();
    plain.compute_rates();
    p.kgc = Some([0.5, 0.75]);
    let both = both_rates(&gpu, &set, p);
    let (rates, at, cpu) = (&both.rates, &both.at, &both.cpu);
    let bounds = abs_sums(cpu, &p);
    let (ace, drho) = cpu.rates();
    let (plain_ace, _) = plain.rates();
    let (mut worst, mut moved) = (0.0f64, 0.0f64);
    for (c, q) in cpu.particles().iter().enumerate() {
        let (ga, gr) = rates[at[q.id as usize]];
        let bound = eps * bounds[c].0;
        for k in 0..2 {
            let e = (ga[k] as f64 - ace[c][k] as f64).abs();
            worst = worst.max(e / bound);
            assert!(
                e <= tol * bound + 1e-30,
                "a[{k}] of {}: GPU {} vs CPU {} (bound {})",
                q.id,
                ga[k],
                ace[c][k],
                tol * bound
            );
        }
        // the particles were sorted alike (same state, same cell list)
        let pq = plain.particles()[c];
        assert_eq!(pq.id, q.id);
        let d = (0..2).map(|k| (plain_ace[c][k] - ace[c][k]).abs() as f64);
        moved = moved.max(d.fold(0.0, f64::max) / bound);
        let er = (gr as f64 - drho[c] as f64).abs();
        assert!(er <= 8.0 * eps * bounds[c].1 + 1e-30, "drho of {}", q.id);
    }
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-12);
    let (gs, cs) = (both.gs, both.cs);
    assert!(rel(gs.ace_max, cs.ace_max) < 1e-5, "{gs:?} vs {cs:?}");
    println!("kgc: worst |GPU-CPU| / (eps sum|term|) {worst:.2}; the correction moves a by up to {moved:.0} of it");
    assert!(
        moved > 50.0 * tol,
        "the correction changes the rates by only {moved:.1} eps sum|term|"
    );
}

/// The interaction pass against the CPU's, particle by particle (matched by id), for each
/// density diffusion term: |GPU - CPU| <= K eps sum_b |term_ab| (1 + 3 (2h)/(2h - r_ab)) with
/// K = 8 (the summation order differs inside a cell, f32 pressures and offsets differ by an
/// ulp; see [`abs_sums`]), and the maxima within 1e-5 relative.
#[test]
fn interaction_matches_cpu() {
    let Some(gpu) = gpu_or_skip("interaction_matches_cpu") else {
        return;
    };
    const K: f64 = 8.0;
    let eps = f32::EPSILON as f64;
    for (diffusion, viscosity) in [
        (DensityDiffusion::None, Viscosity::Artificial),
        (DensityDiffusion::Molteni, Viscosity::Artificial),
        (DensityDiffusion::Fourtakas, Viscosity::Artificial),
        (DensityDiffusion::FourtakasFull, Viscosity::Artificial),
        (DensityDiffusion::Fourtakas, Viscosity::Laminar),
        (DensityDiffusion::None, Viscosity::LaminarLoShao),
    ] {
        let (set, mut p) = jittered_tank(0.01, 40, 30, 2);
        p.diffusion = diffusion;
        p.alpha = 0.1;
        p.viscosity = viscosity;
        // strong enough to be seen beside the pressure term
        p.nu = 0.01;
        let Both {
            rates,
            at,
            gs,
            cs,
            cpu,
        } = both_rates(&gpu, &set, p);
        let (ace, drho) = cpu.rates();
        let bounds = abs_sums(&cpu, &p);
        let (mut worst_a, mut worst_r) = (0.0f64, 0.0f64);
        for (c, q) in cpu.particles().iter().enumerate() {
            let s = at[q.id as usize];
            let (ga, gr) = rates[s];
            let (ba, br) = bounds[c];
            // the GPU's value against the CPU's within K eps `bound`; the worst ratio in `worst`
            let within = |what: &str, got: f32, want: f32, bound: f64, worst: &mut f64| {
                let e = (got as f64 - want as f64).abs();
                *worst = worst.max(e / (eps * bound));
                assert!(
                    e <= K * eps * bound + 1e-30,
                    "{diffusion:?} {viscosity:?}: {what} of {}: {got} vs {want} (bound {})",
                    q.id,
                    K * eps * bound
                );
            };
            for k in 0..2 {
                within(&format!("a[{k}]"), ga[k], ace[c][k], ba, &mut worst_a);
            }
            within("drho", gr, drho[c], br, &mut worst_r);
        }
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1e-12);
        assert!(rel(gs.ace_max, cs.ace_max) < 1e-5, "{gs:?} vs {cs:?}");
        assert!(rel(gs.vel_max, cs.vel_max) < 1e-6, "{gs:?} vs {cs:?}");
        assert!(rel(gs.visc_max, cs.visc_max) < 1e-5, "{gs:?} vs {cs:?}");
        println!("{diffusion:?}: worst |GPU-CPU| / (eps sum|term|): acceleration {worst_a:.2}, density rate {worst_r:.2}");
    }
}

/// The correction over a run: the small dam break of `parity_with_cpu_dam_break` (400 steps)
/// with `gradient_correction: kgc` on both backends. The CPU keeps the step's first matrices
/// for its corrector, the GPU computes them afresh for each half step (it sorts in between),
/// so the two differ by M's change over half a step: every dt within 1e-4 relative and every
/// particle within 2e-5 m and 2e-3 m/s of the CPU's at the end, while the correction itself
/// moves particles by more than 4e-4 m (against a plain CPU run). Measured on lavapipe: 5.5e-6,
/// 1.9e-6 m, 2.0e-4 m/s; the correction 8.4e-4 m.
#[test]
fn kgc_run_matches_cpu() {
    let Some(gpu) = gpu_or_skip("kgc_run_matches_cpu") else {
        return;
    };
    let (set, mut p) = crate::gpu::tests::dam_break(0.01, 0.2, 0.2, 0.6, 0.4);
    let mut plain = CpuBackend::new(&set, p, Default::default()).unwrap();
    p.kgc = Some([0.5, 0.75]);
    let mut cpu = CpuBackend::new(&set, p, Default::default()).unwrap();
    let mut g = GpuBackend::with_gpu(gpu, &set, p, Default::default()).unwrap();
    let run = crate::gpu::tests::side_by_side(&mut cpu, &mut g, &p, set.len(), 400);
    let (hc, hg) = (&run.cpu, &run.gpu);
    let (mut dx, mut dv) = (0.0f64, 0.0f64);
    for (c, s) in run.matched() {
        for k in 0..2 {
            dx = dx.max((hg.set.pos[s][k] - hc.set.pos[c][k]).abs());
            dv = dv.max((hg.set.vel[s][k] - hc.set.vel[c][k]).abs() as f64);
        }
    }
    // the plain scheme over the same steps (its own dt)
    let mut t = 0.0;
    while t < run.time {
        let dt = (run.time / run.steps as f64).min(run.time - t);
        plain.step(dt, &crate::motion::PaddleState::default());
        t += dt;
    }
    let mut hp = HostParticles::default();
    plain.download(Selection::All, &mut hp);
    let mut by_id = vec![usize::MAX; set.len()];
    for (c, &id) in hc.set.id.iter().enumerate() {
        by_id[id as usize] = c;
    }
    let mut moved = 0.0f64;
    for (q, &id) in hp.set.id.iter().enumerate() {
        let c = by_id[id as usize];
        for k in 0..2 {
            moved = moved.max((hp.set.pos[q][k] - hc.set.pos[c][k]).abs());
        }
    }
    let (steps, worst_dt) = (run.steps, run.worst_dt);
    println!(
        "kgc parity after {steps} steps (t = {:.4} s): worst dt ratio {worst_dt:.2e}, |dx| {dx:.2e} m, |dv| {dv:.2e} m/s; the correction moves particles by up to {moved:.2e} m",
        run.time
    );
    assert!(worst_dt < 1e-4, "dt differs by {worst_dt:e}");
    assert!(dx < 2e-5 && dv < 2e-3, "dx {dx:e} dv {dv:e}");
    assert!(
        moved > 4e-4,
        "the correction moves the particles by only {moved:e} m"
    );
}
