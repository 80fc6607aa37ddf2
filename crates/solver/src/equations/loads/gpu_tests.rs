//! The loads pass on the GPU against its CPU form: the force and moment sums on two bodies of
//! the jittered tank (the bed's top layer; the side walls' inner layers, fixed and moving
//! particles alike) at the uploaded state and after one step, with DBC, with mDBC and with the
//! kernel gradient correction.

use super::{Load, LoadBody};
use crate::cpu::CpuBackend;
use crate::equations::mdbc::gpu_tests::polyline_normals;
use crate::gpu::tests::{gpu_or_skip, jittered_tank};
use crate::gpu::GpuBackend;
use crate::motion::{PaddleKinematics, PaddleState};
use crate::step::backend::Backend;
use flume_core::case::BoundaryCondition;
use flume_core::particles::Kind;

/// Each backend's loads at the start and after one step.
fn loads(b: &mut dyn Backend, bodies: &[LoadBody]) -> [Vec<Load>; 2] {
    let start = b.body_loads(bodies);
    let st = b.step(2e-4, &PaddleState::default());
    assert!(!st.blow_up);
    [start, b.body_loads(bodies)]
}

/// The two bodies of the jittered tank (nfx by nfz fluid particles, ids first): the bed's
/// top layer, and the side walls' inner layers (moving and fixed particles alternate).
fn tank_bodies(set: &flume_core::particles::ParticleSet, nf: u32, nfz: usize) -> [LoadBody; 2] {
    let nbed = set
        .kind
        .iter()
        .skip(nf as usize)
        .take_while(|k| **k == Kind::Fixed)
        .count() as u32;
    [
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
    ]
}

/// Each body's Fx, Fz and M on the GPU within 1e-4 of the CPU's largest force component, at
/// the start and after one step; returns the worst relative difference.
fn compare(cpu: &mut dyn Backend, gpu: &mut dyn Backend, bodies: &[LoadBody]) -> (f64, Vec<Load>) {
    let (c, g) = (loads(cpu, bodies), loads(gpu, bodies));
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
    (worst, c[1].clone())
}

#[test]
fn loads_match_cpu() {
    let Some(gpu) = gpu_or_skip("loads_match_cpu") else {
        return;
    };
    let (nfx, nfz) = (40, 20);
    let (set, p) = jittered_tank(0.01, nfx, nfz, 5);
    let bodies = tank_bodies(&set, (nfx * nfz) as u32, nfz);
    let paddle = PaddleKinematics::default();
    let mut cpu = CpuBackend::new(&set, p, paddle).unwrap();
    let mut gpu = GpuBackend::with_gpu(gpu, &set, p, paddle).unwrap();
    let (worst, c) = compare(&mut cpu, &mut gpu, &bodies);
    println!("loads (DBC): CPU {c:?}, worst |GPU - CPU| / |F| {worst:.2e}");
}

/// The same tank with `boundary: mdbc` (the interface vectors from the tank's polyline, as
/// gencase writes them), so the bodies' pressures are mDBC's ghost-node values: the loads on
/// both backends within 1e-4 of the largest force component, at the start and after a step.
#[test]
fn loads_match_cpu_with_mdbc() {
    let Some(gpu) = gpu_or_skip("loads_match_cpu_with_mdbc") else {
        return;
    };
    let (dp, nfx, nfz) = (0.01, 40, 20);
    let (set, mut p) = jittered_tank(dp, nfx, nfz, 5);
    p.boundary = BoundaryCondition::Mdbc;
    let (w, top) = (nfx as f64 * dp * 1.6, (nfz + 5) as f64 * dp);
    let normals = polyline_normals(&set, &[[0.0, top], [0.0, 0.0], [w, 0.0], [w, top]]);
    let bodies = tank_bodies(&set, (nfx * nfz) as u32, nfz);
    let paddle = PaddleKinematics::default();
    let mut cpu = CpuBackend::with_normals(&set, Some(&normals), p, paddle).unwrap();
    let mut gpu = GpuBackend::with_gpu_normals(gpu, &set, Some(&normals), p, paddle).unwrap();
    let (worst, c) = compare(&mut cpu, &mut gpu, &bodies);
    println!("loads (mDBC): CPU {c:?}, worst |GPU - CPU| / |F| {worst:.2e}");
}

/// The same with the kernel gradient correction: the loads' pressure part along
/// (L_a + I)/2 grad W on both backends, within 1e-4 of the largest force component at the
/// start and 1e-3 after a step (the GPU recomputes the matrices for the corrector, the CPU
/// keeps the predictor's: their loads after the step differ by M's change over half a step,
/// measured 1.9e-4; 1.1e-7 at the start).
#[test]
fn loads_match_cpu_with_kgc() {
    let Some(gpu) = gpu_or_skip("loads_match_cpu_with_kgc") else {
        return;
    };
    let (nfx, nfz) = (40, 20);
    let (set, mut p) = jittered_tank(0.01, nfx, nfz, 5);
    p.kgc = Some([0.5, 0.75]);
    let bodies = tank_bodies(&set, (nfx * nfz) as u32, nfz);
    let paddle = PaddleKinematics::default();
    let mut cpu = CpuBackend::new(&set, p, paddle).unwrap();
    let mut gpu = GpuBackend::with_gpu(gpu, &set, p, paddle).unwrap();
    let (c, g) = (loads(&mut cpu, &bodies), loads(&mut gpu, &bodies));
    for (stage, tol) in [(0, 1e-4), (1, 1e-3)] {
        let mut worst = 0.0f64;
        for (k, (a, b)) in c[stage].iter().zip(&g[stage]).enumerate() {
            let scale = a.fx.abs().max(a.fz.abs());
            assert!(scale > 1.0, "body {k}: no load {a:?}");
            for (x, y, what) in [(a.fx, b.fx, "Fx"), (a.fz, b.fz, "Fz"), (a.m, b.m, "M")] {
                let e = (x - y).abs() / scale;
                worst = worst.max(e);
                assert!(
                    e < tol,
                    "stage {stage}, body {k} {what}: GPU {y} vs CPU {x}"
                );
            }
        }
        println!("loads (kgc), stage {stage}: worst |GPU - CPU| / |F| {worst:.2e}");
    }
}
