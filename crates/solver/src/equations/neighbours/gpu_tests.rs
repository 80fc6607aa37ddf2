//! The neighbour search on the GPU against its CPU form: the prefix sum and the cell sort.

use crate::device::layout::Particle;
use crate::device::layout::{self as types, ConstsUniform};
use crate::equations::neighbours;
use crate::gpu::tests::{gpu_or_skip, jittered_tank, lcg, read_vec};
use crate::gpu::GpuBackend;
use crate::motion::{PaddleKinematics, PaddleState};
use crate::step::Grid;
use flume_core::eos::tait_pressure;
use flume_core::particles::Kind;

/// The prefix scan is exact for lengths around the block size and its powers.
#[test]
fn prefix_scan_matches_cpu() {
    let Some(gpu) = gpu_or_skip("prefix_scan_matches_cpu") else {
        return;
    };
    let p = crate::gpu::tests::unit_box_params();
    let consts = gpu.uniform("consts", &ConstsUniform::new(&p, &Grid::new(&p)));
    let mut seed = 11;
    for &n in &[1usize, 7, 255, 256, 257, 4097, 65_536, 65_537, 200_003] {
        let input: Vec<u32> = (0..n).map(|_| (lcg(&mut seed) * 9.0) as u32).collect();
        let inb = gpu.storage_init("in", &input);
        let out = gpu.storage("out", n as u64 * 4);
        let scan = neighbours::scan::Scan::new(&gpu, &consts, &inb, &out, n as u32);
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        {
            let mut cp = enc.begin_compute_pass(&Default::default());
            scan.encode(&gpu, &mut cp);
        }
        gpu.queue.submit([enc.finish()]);
        let got: Vec<u32> =
            bytemuck::cast_slice(&gpu.read_buffer(&out, 0, n as u64 * 4).unwrap()).to_vec();
        let mut acc = 0u32;
        for i in 0..n {
            assert_eq!(got[i], acc, "n {n}, index {i}");
            acc += input[i];
        }
    }
}

/// The cell sort against the CPU's CellList: the same particles (by id) in every bucket, the
/// same bucket table, and the interaction inputs (cell offset, velocity, density, pressure) as
/// the CPU computes them from f64 positions (offset within 1e-7 m, pressure within 4 eps).
#[test]
fn cell_sort_matches_cpu() {
    let Some(gpu) = gpu_or_skip("cell_sort_matches_cpu") else {
        return;
    };
    let (mut set, p) = jittered_tank(0.01, 50, 30, 1);
    // some fluid already outside (removed at upload and dropped by the sort)
    set.push([-0.2, 0.1], 1000.0, Kind::Fluid);
    set.push([0.2, 0.1], 1400.0, Kind::Fluid);
    let n = set.len();
    let paddle = PaddleKinematics {
        displacement: 0.013,
        velocity: 0.1,
        acceleration: 0.0,
    };
    let g = GpuBackend::with_gpu(gpu.clone(), &set, p, paddle).unwrap();
    assert_eq!(g.alive as usize, n - 2);
    g.write_step(0.0, &PaddleState::default());
    let mut enc = g.encoder();
    g.encode_sort(&mut enc, 0);
    gpu.queue.submit([enc.finish()]);
    let nb = 2 * g.grid.ncell() + 2;
    let starts: Vec<u32> = read_vec(&gpu, &g.bufs.starts, nb);
    let parts: Vec<Particle> = read_vec(&gpu, &g.bufs.parts[1], n);
    let skey: Vec<u32> = read_vec(&gpu, &g.bufs.skey, n);
    let hot0: Vec<[f32; 4]> = read_vec(&gpu, &g.bufs.hot0, n);
    let hot1: Vec<[f32; 2]> = read_vec(&gpu, &g.bufs.hot1, n);

    let mut cpu = crate::equations::neighbours::CellList::new(&p.domain, 2.0 * p.h);
    let mut pos = set.pos.clone();
    for (i, q) in pos.iter_mut().enumerate() {
        if set.kind[i] == Kind::Moving {
            q[0] += paddle.displacement;
        }
    }
    let removed = |i: usize| i >= n - 2;
    let kept = cpu.sort(n, |i| (pos[i], set.kind[i] == Kind::Fluid, removed(i)));
    assert_eq!(kept, n - 2);
    let perm = cpu.perm();
    for c in 0..g.grid.ncell() {
        for (k, r) in [(2 * c, cpu.boundary(c)), (2 * c + 1, cpu.fluid(c))] {
            assert_eq!(starts[k] as usize, r.start, "bucket {k}");
            assert_eq!(starts[k + 1] as usize, r.end, "bucket {k}");
            let mut want: Vec<u32> = r.clone().map(|s| set.id[perm[s] as usize]).collect();
            let mut got: Vec<u32> = r.clone().map(|s| parts[s].tag & types::ID_MASK).collect();
            want.sort();
            got.sort();
            assert_eq!(got, want, "bucket {k}");
            for s in r {
                assert_eq!(skey[s] as usize, k);
                let id = (parts[s].tag & types::ID_MASK) as usize;
                let (cx, cz) = (c % g.grid.nx, c / g.grid.nx);
                let o = cpu.cell_origin(cx, cz);
                let want = [pos[id][0] - o[0], pos[id][1] - o[1]];
                assert!(
                    (hot0[s][0] as f64 - want[0]).abs() < 1e-7
                        && (hot0[s][1] as f64 - want[1]).abs() < 1e-7,
                    "offset of {id}: {:?} vs {want:?}",
                    hot0[s]
                );
                let rho = set.rho[id] as f64;
                assert_eq!(hot1[s][0], rho as f32);
                let pr = tait_pressure(rho, p.rho0, p.b, p.gamma);
                assert!(
                    (hot1[s][1] as f64 - pr).abs() <= 4.0 * f32::EPSILON as f64 * pr.abs() + 1e-3,
                    "pressure of {id}"
                );
                if set.kind[id] == Kind::Moving {
                    assert_eq!(hot0[s][2], 0.1);
                } else {
                    assert_eq!([hot0[s][2], hot0[s][3]], set.vel[id]);
                }
            }
        }
    }
    assert_eq!(
        starts[nb - 2] as usize,
        n - 2,
        "removed bucket starts after the kept ones"
    );
    assert_eq!(starts[nb - 1] as usize, n);
}
