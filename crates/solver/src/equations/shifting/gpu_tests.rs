//! The shifting pass on the GPU against its CPU form: the shift of one step (the step with
//! shifting minus the same step without) on a jittered tank with a free surface.

use crate::cpu::CpuBackend;
use crate::gpu::tests::{fluid_by_id, gpu_or_skip, jittered_tank};
use crate::gpu::GpuBackend;
use crate::motion::{PaddleKinematics, PaddleState};
use crate::step::backend::Backend;
use crate::step::SimParams;
use flume_core::case::Shifting;
use flume_core::particles::ParticleSet;

/// Each backend's shift of one step: positions with shifting minus positions without.
fn shifts(set: &ParticleSet, p: SimParams, gpu: Option<&crate::device::Gpu>) -> Vec<[f64; 2]> {
    let paddle = PaddleKinematics::default();
    let dt = 2e-4;
    let run = |shifting: Shifting| {
        let mut q = p;
        q.shifting = shifting;
        let mut b: Box<dyn Backend> = match gpu {
            Some(g) => Box::new(GpuBackend::with_gpu(g.clone(), set, q, paddle).unwrap()),
            None => Box::new(CpuBackend::new(set, q, paddle).unwrap()),
        };
        let st = b.step(dt, &PaddleState::default());
        assert!(!st.blow_up && st.removed == 0);
        fluid_by_id(b.as_mut(), set.len(), |s, i| s.pos[i])
    };
    let (with, without) = (run(Shifting::Fickian), run(Shifting::None));
    with.iter()
        .zip(&without)
        .filter_map(|(a, b)| Some((a.as_ref()?, b.as_ref()?)))
        .map(|(a, b)| [a[0] - b[0], a[1] - b[1]])
        .collect()
}

/// The GPU's shift of every fluid particle within 2e-3 of the largest shift plus 3e-8 m (the
/// f32 offsets' rounding, twice) of the CPU's; the shifts are not all zero, and some particles
/// are at the free surface (the tank's top rows), so both branches run.
#[test]
fn shifting_matches_cpu() {
    let Some(gpu) = gpu_or_skip("shifting_matches_cpu") else {
        return;
    };
    let (set, mut p) = jittered_tank(0.01, 40, 30, 5);
    // a coefficient large enough that the shift stands well above the offsets' rounding
    p.shifting_coef = 50.0;
    let cpu = shifts(&set, p, None);
    let gpu = shifts(&set, p, Some(&gpu));
    assert_eq!(cpu.len(), gpu.len());
    let largest = cpu.iter().map(|s| s[0].hypot(s[1])).fold(0.0f64, f64::max);
    assert!(largest > 1e-6, "largest shift {largest} m");
    let mut worst = 0.0f64;
    for (c, g) in cpu.iter().zip(&gpu) {
        for k in 0..2 {
            let e = (c[k] - g[k]).abs();
            worst = worst.max(e);
            assert!(e <= 2e-3 * largest + 3e-8, "shift {g:?} vs CPU {c:?}");
        }
    }
    println!("shifting: largest shift {largest:.3e} m, worst |GPU - CPU| {worst:.3e} m");
}
