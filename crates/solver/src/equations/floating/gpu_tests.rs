//! Floating bodies on the GPU against the CPU: a box of density 500 dropped into a small tank
//! of still water (its particles moving ones after the walls), the same rigid-body state
//! handed to both backends; the body's force and moment sums at the start, and its motion over
//! 40 steps, agree to f32 tolerance.

use super::RigidBody;
use crate::cpu::CpuBackend;
use crate::gpu::tests::gpu_or_skip;
use crate::gpu::GpuBackend;
use crate::motion::{PaddleKinematics, PaddleState};
use crate::step::backend::{Backend, HostParticles, Selection};
use crate::step::SimParams;
use flume_core::case::BoxSpec;
use flume_core::particles::{Kind, ParticleSet};

/// A tank 0.4 m wide with 0.2 m of water and a 0.1 m square box whose bottom is 0.04 m under
/// the surface (a draft 0.01 m short of its equilibrium), and the box as a rigid body.
pub(crate) fn floating_tank() -> (ParticleSet, SimParams, RigidBody) {
    let dp = 0.01;
    let (nx, nz) = (40i64, 20i64);
    let domain = BoxSpec {
        min: [-0.05, -0.05],
        max: [0.45, 0.45],
    };
    let p = SimParams::for_test(dp, 0.2, 10.0, domain);
    let (lo, hi) = ([0.15, 0.16], [0.25, 0.26]);
    let inside = |x: f64, z: f64| x > lo[0] && x < hi[0] && z > lo[1] && z < hi[1];
    let mut s = ParticleSet::default();
    for j in 0..nz {
        for i in 0..nx {
            let (x, z) = ((i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp);
            if !inside(x, z) {
                let rho = flume_core::eos::hydrostatic_density(z, 0.2, p.rho0, p.g, p.b, p.gamma);
                s.push([x, z], rho as f32, Kind::Fluid);
            }
        }
    }
    for l in 0..3 {
        let d = (l as f64 + 0.5) * dp;
        for i in -3..nx + 3 {
            s.push([(i as f64 + 0.5) * dp, -d], 1000.0, Kind::Fixed);
        }
        for j in 0..nz + 10 {
            let z = (j as f64 + 0.5) * dp;
            s.push([-d, z], 1000.0, Kind::Fixed);
            s.push([nx as f64 * dp + d, z], 1000.0, Kind::Fixed);
        }
    }
    let first = s.len() as u32;
    for j in 0..30 {
        for i in 0..nx {
            let (x, z) = ((i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp);
            if inside(x, z) {
                s.push([x, z], 1000.0, Kind::Moving);
            }
        }
    }
    let count = s.len() as u32 - first;
    let centre = [0.2, 0.21];
    let mass = 500.0 * 0.01;
    let state = super::RigidState {
        pos: centre,
        ..Default::default()
    };
    let body = RigidBody {
        first_id: first,
        count,
        mass,
        inertia: mass * (0.01 + 0.01) / 12.0,
        free: [true; 3],
        centre0: centre,
        state,
        pre: state,
        hold: 0.0,
        clock: 0.0,
    };
    (s, p, body)
}

#[test]
fn floating_body_matches_cpu() {
    let Some(gpu) = gpu_or_skip("floating_body_matches_cpu") else {
        return;
    };
    let (set, p, body) = floating_tank();
    let paddle = PaddleKinematics::default();
    let mut cpu = CpuBackend::new(&set, p, paddle).unwrap();
    let mut gpu = GpuBackend::with_gpu(gpu, &set, p, paddle).unwrap();
    let at = [body.load_body()];
    let mut backends: [&mut dyn Backend; 2] = [&mut cpu, &mut gpu];
    let mut loads = Vec::new();
    for b in backends.iter_mut() {
        b.set_floating(vec![body.clone()]).unwrap();
        loads.push(b.body_loads(&at)[0]);
    }
    let (c, g) = (loads[0], loads[1]);
    let scale = c.fz.abs();
    assert!(scale > 10.0, "no buoyancy: {c:?}");
    let load_err = [(c.fx, g.fx), (c.fz, g.fz), (c.m / 0.05, g.m / 0.05)]
        .iter()
        .map(|(a, b)| (a - b).abs() / scale)
        .fold(0.0f64, f64::max);
    assert!(load_err < 1e-4, "loads: GPU {g:?} vs CPU {c:?}");
    let dt = 2e-4;
    let mut worst = [0.0f64; 2];
    for step in 0..40 {
        for b in backends.iter_mut() {
            assert!(!b.step(dt, &PaddleState::default()).blow_up, "step {step}");
        }
        let (sc, sg) = (
            backends[0].floating()[0].state,
            backends[1].floating()[0].state,
        );
        // positions against dp, velocities against g t
        let t = (step + 1) as f64 * dt;
        let dpos = (sc.pos[0] - sg.pos[0])
            .abs()
            .max((sc.pos[1] - sg.pos[1]).abs())
            .max(0.05 * (sc.angle - sg.angle).abs());
        let dvel = (sc.vel[0] - sg.vel[0])
            .abs()
            .max((sc.vel[1] - sg.vel[1]).abs())
            .max(0.05 * (sc.omega - sg.omega).abs());
        worst[0] = worst[0].max(dpos / p.dp);
        worst[1] = worst[1].max(dvel / (p.g * t));
        assert!(
            dpos < 1e-5 * p.dp && dvel < 1e-3 * p.g * t,
            "step {step}: GPU {sg:?} vs CPU {sc:?}"
        );
    }
    let s = backends[0].floating()[0].state;
    assert!(
        s.vel[1] < -1e-3,
        "the box did not sink towards equilibrium: {s:?}"
    );
    // the body's particles carry its motion on both backends
    for b in backends.iter_mut() {
        let mut h = HostParticles::default();
        b.download(Selection::All, &mut h);
        let st = b.floating()[0].state;
        for i in 0..h.set.len() {
            if body.holds(h.set.id[i]) {
                let r = [h.set.pos[i][0] - st.pos[0], h.set.pos[i][1] - st.pos[1]];
                let want = [st.vel[0] - st.omega * r[1], st.vel[1] + st.omega * r[0]];
                let v = h.set.vel[i];
                let e = (v[0] as f64 - want[0])
                    .abs()
                    .max((v[1] as f64 - want[1]).abs());
                assert!(
                    e < 1e-5 + 1e-4 * st.vel[1].abs(),
                    "{}: particle {} velocity {v:?} vs the body's {want:?}",
                    b.name(),
                    h.set.id[i]
                );
            }
        }
    }
    println!(
        "floating parity: loads |GPU - CPU| / Fz {load_err:.2e}; over 40 steps max |dpos| {:.2e} dp, max |dvel| {:.2e} g t; CPU state {s:?}",
        worst[0], worst[1]
    );
}

/// mDBC's WGSL pass gives moving particles the paddle's wall only: the GPU backend refuses
/// floating bodies under mDBC with a message that names the CPU backend, which moves them.
#[test]
fn the_gpu_refuses_floating_bodies_under_mdbc() {
    let Some(gpu) = gpu_or_skip("the_gpu_refuses_floating_bodies_under_mdbc") else {
        return;
    };
    let (set, mut p, body) = floating_tank();
    p.boundary = flume_core::case::BoundaryCondition::Mdbc;
    let normals = vec![[0.0f32, 0.0]; set.len()];
    let paddle = PaddleKinematics::default();
    let mut g = GpuBackend::with_gpu_normals(gpu, &set, Some(&normals), p, paddle).unwrap();
    let e = g.set_floating(vec![body]).unwrap_err().to_string();
    assert!(
        e.contains("CPU backend only") && e.contains("--device cpu"),
        "{e}"
    );
}
