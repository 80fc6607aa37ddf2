//! The integration passes on the GPU (predictor, corrector, paddle, removal) against their
//! CPU forms.

use crate::cpu::CpuBackend;
use crate::device::layout::{self as types, Particle, Record};
use crate::gpu::tests::{gpu_or_skip, jittered_tank, lcg, read_vec};
use crate::gpu::GpuBackend;
use crate::gpu::STATS_WORDS;
use crate::motion::{PaddleKinematics, PaddleState};
use flume_core::particles::Kind;

/// The corrector on both backends from the same state: the GPU's from buffer B into buffer A,
/// the CPU's on `cp` with `rates` (accelerations, density rates) and `u`; the CPU's removed
/// count.
fn correct_both(
    gpu: &crate::device::Gpu,
    g: &GpuBackend,
    cp: &mut [crate::equations::Particle],
    rates: (&[[f32; 2]], &[f32]),
    u: &crate::equations::integration::Update,
    p: &crate::step::params::SimParams,
) -> usize {
    let n = cp.len();
    let mut enc = g.encoder();
    enc.clear_buffer(&g.bufs.stats, 0, None);
    enc.copy_buffer_to_buffer(&g.bufs.parts[1], 0, &g.bufs.parts[0], 0, n as u64 * 80);
    g.encode_corrector(&mut enc);
    gpu.queue.submit([enc.finish()]);
    super::corrector(cp, rates.0, rates.1, u, &p.domain, (p.rho_min, p.rho_max))
}

/// The predictor, paddle, corrector and removal passes against the CPU's
/// `integrate::predictor` / `corrector` on the same particles and rates (random, not zero):
/// positions within 2e-8 m (f32 offsets: an ulp of a 3 cm offset is 3.7e-9 m), velocities and
/// density deviations within 4 eps of their magnitudes, the same particles removed.
#[test]
fn integrator_matches_cpu() {
    use crate::equations::integration::{predictor, Update, ALIVE};
    let Some(gpu) = gpu_or_skip("integrator_matches_cpu") else {
        return;
    };
    let (mut set, p) = jittered_tank(0.01, 40, 30, 3);
    // a fluid particle about to leave the domain at the top, one leaving at the right
    set.push([0.2, p.domain.max[1] - 1e-4], 1000.0, Kind::Fluid);
    let k = set.len() - 1;
    set.vel[k] = [0.0, 5.0];
    set.push([p.domain.max[0] - 2e-4, 0.1], 1000.0, Kind::Fluid);
    let k = set.len() - 1;
    set.vel[k] = [3.0, 0.0];
    let n = set.len();
    let paddle0 = PaddleKinematics {
        displacement: 0.0031,
        velocity: 0.12,
        acceleration: 0.0,
    };
    let step = PaddleState {
        half: PaddleKinematics {
            displacement: 0.00311,
            velocity: 0.121,
            acceleration: 0.0,
        },
        full: PaddleKinematics {
            displacement: 0.003123,
            velocity: 0.1225,
            acceleration: 0.0,
        },
    };
    let dt = 1.3e-4;
    let mut seed = 9;
    let mut rates = |big: bool| -> (Vec<[f32; 2]>, Vec<f32>, Vec<[f32; 4]>) {
        let mut ace = Vec::new();
        let mut drho = Vec::new();
        for i in 0..n {
            let a = [
                (100.0 * (lcg(&mut seed) - 0.5)) as f32,
                (100.0 * (lcg(&mut seed) - 0.5)) as f32,
            ];
            let mut d = (400.0 * (lcg(&mut seed) - 0.5)) as f32;
            if big && i == 7 {
                d = 3e6; // pushes particle 7's density out of bounds
            }
            ace.push(if set.kind[i] == Kind::Fluid {
                a
            } else {
                [0.0; 2]
            });
            drho.push(d);
        }
        let packed = (0..n)
            .map(|i| [ace[i][0], ace[i][1], drho[i], 0.0])
            .collect();
        (ace, drho, packed)
    };
    let cpu = CpuBackend::new(&set, p, paddle0).unwrap();
    let mut cp = cpu.particles().to_vec();
    let g = GpuBackend::with_gpu(gpu.clone(), &set, p, paddle0).unwrap();
    g.write_step(dt, &step);

    let eps = f32::EPSILON as f64;
    let compare = |gp: &[Particle], cp: &[crate::equations::Particle], what: &str| {
        for (i, (a, b)) in gp.iter().zip(cp).enumerate() {
            assert_eq!(a.tag & types::ID_MASK, b.id);
            let pos = g.grid.to_pos(a.cell, a.off);
            for k in 0..2 {
                assert!(
                    (pos[k] - b.pos[k]).abs() < 2e-8,
                    "{what}: pos of {i}: {pos:?} vs {:?}",
                    b.pos
                );
                let tol = 4.0 * eps * (b.vel_pre[k].abs() as f64 + dt * 60.0) + 1e-12;
                assert!(
                    (a.vel[k] as f64 - b.vel[k] as f64).abs() <= tol,
                    "{what}: vel of {i}: {:?} vs {:?}",
                    a.vel,
                    b.vel
                );
            }
            let d = p.rho0 + a.rho as f64;
            let tol = 4.0 * eps * ((b.rho - p.rho0).abs() + dt * 3e6) + 1e-7;
            assert!(
                (d - b.rho).abs() <= tol,
                "{what}: rho of {i}: {d} vs {}",
                b.rho
            );
        }
    };

    let update = |paddle| Update {
        dt,
        g: p.g,
        rho0: p.rho0,
        paddle,
        hinge: None,
    };
    // predictor (on buffer B) against the CPU's
    let (ace, drho, packed) = rates(false);
    gpu.queue
        .write_buffer(&g.bufs.rates, 0, bytemuck::cast_slice(&packed));
    let mut enc = g.encoder();
    enc.copy_buffer_to_buffer(&g.bufs.parts[0], 0, &g.bufs.parts[1], 0, n as u64 * 80);
    g.encode_predictor(&mut enc);
    gpu.queue.submit([enc.finish()]);
    predictor(&mut cp, &ace, &drho, &update(step.half));
    let gp: Vec<Particle> = read_vec(&gpu, &g.bufs.parts[1], n);
    compare(&gp, &cp, "predictor");

    // corrector and removal (on buffer A)
    let (ace, drho, packed) = rates(true);
    gpu.queue
        .write_buffer(&g.bufs.rates, 0, bytemuck::cast_slice(&packed));
    let removed = correct_both(&gpu, &g, &mut cp, (&ace, &drho), &update(step.full), &p);
    assert_eq!(removed, 3, "the test case removes three particles");
    let gp: Vec<Particle> = read_vec(&gpu, &g.bufs.parts[0], n);
    compare(&gp, &cp, "corrector");
    let stats: Vec<u32> = read_vec(&gpu, &g.bufs.stats, STATS_WORDS);
    assert_eq!(stats[8] as usize, removed);
    for (a, b) in gp.iter().zip(&cp) {
        assert_eq!(
            types::tag_kind(a.tag) == types::REMOVED,
            b.removed != ALIVE,
            "removal of {}",
            b.id
        );
    }
    let recs: Vec<Record> = read_vec(&gpu, &g.bufs.records, removed);
    let mut got: Vec<(u32, u32)> = recs.iter().map(|r| (r.id, r.reason)).collect();
    let mut want: Vec<(u32, u32)> = cp
        .iter()
        .filter(|q| q.removed != ALIVE)
        .map(|q| (q.id, q.removed as u32))
        .collect();
    got.sort();
    want.sort();
    assert_eq!(got, want);
}

/// The paddle pass for a flap (docs/physics.md §8.6.2): the tank's moving wall rotated about a
/// hinge by theta, on the GPU from cell + f32 offset against the CPU's f64 `paddle_place`, at
/// the upload, after the predictor (t + dt/2) and after the corrector (t + dt): positions
/// within 1e-7 m (f32 rounding of a 0.5 m lever), velocities within 1e-6 of their scale.
#[test]
fn flap_paddle_matches_cpu() {
    use crate::equations::integration::{predictor, Update};
    let Some(gpu) = gpu_or_skip("flap_paddle_matches_cpu") else {
        return;
    };
    let (set, mut p) = jittered_tank(0.01, 20, 15, 5);
    p.flap_hinge = Some([0.0, 0.043]);
    let k0 = PaddleKinematics {
        displacement: 0.05,
        velocity: -0.3,
        acceleration: 0.0,
    };
    let step = PaddleState {
        half: PaddleKinematics {
            displacement: 0.0498,
            velocity: -0.31,
            acceleration: 0.0,
        },
        full: PaddleKinematics {
            displacement: 0.0496,
            velocity: -0.32,
            acceleration: 0.0,
        },
    };
    let n = set.len();
    let dt = 1.3e-4;
    let cpu = CpuBackend::new(&set, p, k0).unwrap();
    let mut cp = cpu.particles().to_vec();
    let g = GpuBackend::with_gpu(gpu.clone(), &set, p, k0).unwrap();
    let moving = cp.iter().filter(|q| q.kind == Kind::Moving).count();
    assert!(moving > 30, "the tank has a moving wall");
    let compare = |gp: &[Particle], cp: &[crate::equations::Particle], what: &str| {
        let mut worst = [0.0f64; 2];
        for (a, b) in gp.iter().zip(cp) {
            assert_eq!(a.tag & types::ID_MASK, b.id);
            if b.kind != Kind::Moving {
                continue;
            }
            let pos = g.grid.to_pos(a.cell, a.off);
            for (k, x) in pos.iter().enumerate() {
                worst[0] = worst[0].max((x - b.pos[k]).abs());
                worst[1] = worst[1].max((a.vel[k] - b.vel[k]).abs() as f64);
            }
        }
        assert!(
            worst[0] < 1e-7,
            "{what}: flap position off by {:e} m",
            worst[0]
        );
        assert!(
            worst[1] < 1e-6,
            "{what}: flap velocity off by {:e} m/s",
            worst[1]
        );
    };
    // the rotation moved the wall: its top particles travelled about 0.05 rad x lever
    let top = cp
        .iter()
        .filter(|q| q.kind == Kind::Moving)
        .map(|q| (q.pos[0] - q.rest[0]).abs())
        .fold(0.0, f64::max);
    assert!(top > 0.005, "the flap rotated: {top} m");
    compare(&read_vec(&gpu, &g.bufs.parts[0], n), &cp, "upload");
    g.write_step(dt, &step);
    let zeros = vec![[0.0f32; 4]; n];
    gpu.queue
        .write_buffer(&g.bufs.rates, 0, bytemuck::cast_slice(&zeros));
    let (ace, drho) = (vec![[0.0f32; 2]; n], vec![0.0f32; n]);
    let update = |paddle| Update::of(&p, dt, paddle);
    let mut enc = g.encoder();
    enc.copy_buffer_to_buffer(&g.bufs.parts[0], 0, &g.bufs.parts[1], 0, n as u64 * 80);
    g.encode_predictor(&mut enc);
    gpu.queue.submit([enc.finish()]);
    predictor(&mut cp, &ace, &drho, &update(step.half));
    compare(&read_vec(&gpu, &g.bufs.parts[1], n), &cp, "predictor");
    correct_both(&gpu, &g, &mut cp, (&ace, &drho), &update(step.full), &p);
    compare(&read_vec(&gpu, &g.bufs.parts[0], n), &cp, "corrector");
}
