//! The loads pass on the GPU against its CPU form: the force and moment sums on two bodies of
//! the jittered tank (the bed's top layer; the side walls' inner layers, fixed and moving
//! particles alike) at the uploaded state and after one step, with mDBC and DBC.

use super::{Load, LoadBody};
use crate::cpu::CpuBackend;
use crate::gpu::tests::{gpu_or_skip, jittered_tank};
use crate::gpu::GpuBackend;
use crate::motion::{PaddleKinematics, PaddleState};
use crate::step::backend::Backend;
use flume_core::particles::Kind;

/// Each backend's loads at the start and after one step.
fn loads(b: &mut dyn Backend, bodies: &[LoadBody]) -> [Vec<Load>; 2] {
    let start = b.body_loads(bodies);
    let st = b.step(2e-4, &PaddleState::default());
    assert!(!st.blow_up);
    [start, b.body_loads(bodies)]
}

#[test]
fn loads_match_cpu() {
    let Some(gpu) = gpu_or_skip("loads_match_cpu") else {
        return;
    };
    let (nfx, nfz) = (40, 20);
    let (set, p) = jittered_tank(0.01, nfx, nfz, 5);
    let nf = (nfx * nfz) as u32;
    let nbed = set
        .kind
        .iter()
        .skip(nf as usize)
        .take_while(|k| **k == Kind::Fixed)
        .count() as u32;
    let bodies = [
        LoadBody {
            first_id: nf,
            count: nbed,
            about: [0.2, 0.0],
        },
        LoadBody {
            first_id: nf + nbed,
            count: 2 * (nfz as u32 + 5),
            about: [0.3, 0.1],
        },
    ];
    let paddle = PaddleKinematics::default();
    let mut cpu = CpuBackend::new(&set, p, paddle).unwrap();
    let mut gpu = GpuBackend::with_gpu(gpu, &set, p, paddle).unwrap();
    let (c, g) = (loads(&mut cpu, &bodies), loads(&mut gpu, &bodies));
    let mut worst = 0.0f64;
    for (cs, gs) in c.iter().zip(&g) {
        for (k, (a, b)) in cs.iter().zip(gs).enumerate() {
            let scale = a.fx.abs().max(a.fz.abs());
            assert!(scale > 1.0, "body {k}: no load {a:?}");
            for (x, y, what) in [(a.fx, b.fx, "Fx"), (a.fz, b.fz, "Fz"), (a.m, b.m, "M")] {
                let e = (x - y).abs() / scale;
                worst = worst.max(e);
                assert!(
                    e < 1e-4,
                    "body {k} {what}: GPU {y} vs CPU {x} (scale {scale})"
                );
            }
        }
    }
    println!("loads: CPU {:?}, worst |GPU - CPU| / |F| {worst:.2e}", c[1]);
}
