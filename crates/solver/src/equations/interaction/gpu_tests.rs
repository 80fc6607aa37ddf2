//! The interaction pass on the GPU against its CPU form, for every density-diffusion variant
//! and the laminar viscosity.

use crate::cpu::CpuBackend;
use crate::gpu::tests::{gpu_or_skip, jittered_tank};
use crate::gpu::GpuBackend;
use crate::motion::PaddleKinematics;
use crate::step::backend::{Backend, HostParticles, Selection};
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
        let paddle = PaddleKinematics {
            displacement: 0.004,
            velocity: -0.2,
            acceleration: 0.0,
        };
        let mut cpu = CpuBackend::new(&set, p, paddle).unwrap();
        let cs = cpu.compute_rates();
        let mut g = GpuBackend::with_gpu(gpu.clone(), &set, p, paddle).unwrap();
        let gs = g.compute_rates().unwrap();
        let rates = g.rates().unwrap();
        let mut host = HostParticles::default();
        g.download(Selection::All, &mut host);
        assert_eq!(host.set.len(), set.len());
        let (ace, drho) = cpu.rates();
        let bounds = abs_sums(&cpu, &p);
        let mut at = vec![usize::MAX; set.len()];
        for (s, &id) in host.set.id.iter().enumerate() {
            at[id as usize] = s;
        }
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
