//! Tests of the GPU backend: every shader validates (naga, no adapter needed); every pass
//! against its CPU reference on jittered lattices; parity of whole runs with the CPU backend.
//!
//! The tests that need an adapter get one from [`gpu_or_skip`]: with `CI=true` a missing
//! adapter fails the test, elsewhere the test prints why it skips and passes.

use super::*;
use crate::device::layout::ConstsUniform;
use crate::device::{self, Pass};

mod validate {
    //! Each pass's WGSL (common.wgsl + the pass) parses and validates with naga.

    fn check(name: &str, src: &str) {
        let module = naga::front::wgsl::parse_str(src)
            .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{name}: {}", e.emit_to_string(src)));
    }

    /// Every pass's WGSL (and the test probe's) parses and validates.
    #[test]
    fn every_shader_validates() {
        for (name, src) in [
            ("cell_index", super::neighbours::gpu::CELL_INDEX_SOURCE),
            ("scan", super::neighbours::scan::SOURCE),
            ("sort", super::neighbours::gpu::SORT_SOURCE),
            ("interact", crate::equations::interaction::gpu::SOURCE),
            ("kgc", crate::equations::interaction::gpu::KGC_SOURCE),
            ("predictor", super::integration::gpu::PREDICTOR_SOURCE),
            ("corrector", super::integration::gpu::CORRECTOR_SOURCE),
            ("paddle", super::integration::gpu::PADDLE_SOURCE),
            ("remove", super::integration::gpu::REMOVE_SOURCE),
            ("mdbc", super::mdbc::gpu::SOURCE),
            ("shift", crate::equations::shifting::gpu::SOURCE),
            ("damping", crate::equations::damping::gpu::SOURCE),
            ("loads", crate::equations::loads::gpu::SOURCE),
            ("floating", crate::equations::floating::gpu::SOURCE),
            ("eos probe", super::EOS_PROBE),
        ] {
            check(name, src);
        }
    }
}

/// A test shader evaluating common.wgsl's kernel and EOS on an array of inputs.
const EOS_PROBE: &str = concat!(
    include_str!("../../../../shaders/common.wgsl"),
    r#"
@group(0) @binding(1) var<storage, read> input: array<f32>;
@group(0) @binding(2) var<storage, read_write> output: array<vec4<f32>>;
@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let i = id.x;
    if (i >= arrayLength(&input)) { return; }
    let x = input[i];
    output[i] = vec4<f32>(tait_pressure_delta(x), wendland_w(abs(x) * 1e-3), grad_factor(abs(x) * 1e-3), 0.0);
}
"#
);

/// An adapter, or `None` (with a message) where there is none and `CI` is not `true`.
pub(crate) fn gpu_or_skip(test: &str) -> Option<Gpu> {
    match Gpu::new() {
        Ok(g) => Some(g),
        Err(e) => {
            if std::env::var("CI").map(|v| v == "true").unwrap_or(false) {
                panic!("{test}: CI=true but no GPU adapter: {e} (install mesa-vulkan-drivers for lavapipe)");
            }
            eprintln!("{test}: skipped, no GPU adapter: {e}");
            None
        }
    }
}

use crate::cpu::CpuBackend;
pub(crate) use crate::testutil::lcg;
use flume_core::case::BoxSpec;

/// A jittered tank: fluid block (jitter 0.2 dp, velocities up to 0.5 m/s, densities
/// 995..1010) over a 3-layer bed and two 3-layer walls, the left one moving; the bed and walls
/// lie outside the domain, so they exercise the clamping into the edge cells.
pub(crate) fn jittered_tank(
    dp: f64,
    nfx: usize,
    nfz: usize,
    seed: u64,
) -> (ParticleSet, SimParams) {
    let w = nfx as f64 * dp * 1.6;
    let domain = BoxSpec {
        min: [0.0, 0.0],
        max: [w, nfz as f64 * dp * 1.5],
    };
    let p = SimParams::for_test(dp, nfz as f64 * dp, 10.0, domain);
    let mut s = ParticleSet::default();
    let mut seed = seed;
    for j in 0..nfz {
        for i in 0..nfx {
            let x = (i as f64 + 0.5) * dp + 0.4 * dp * (lcg(&mut seed) - 0.5);
            let z = (j as f64 + 0.5) * dp + 0.4 * dp * (lcg(&mut seed) - 0.5);
            s.push([x, z], (995.0 + 15.0 * lcg(&mut seed)) as f32, Kind::Fluid);
            let k = s.len() - 1;
            s.vel[k] = [(lcg(&mut seed) - 0.5) as f32, (lcg(&mut seed) - 0.5) as f32];
        }
    }
    let nbx = (w / dp).round() as i64;
    for l in 0..3 {
        let z = -(l as f64 + 0.5) * dp;
        for i in -3..nbx + 3 {
            s.push(
                [(i as f64 + 0.5) * dp, z],
                1000.0 + lcg(&mut seed) as f32,
                Kind::Fixed,
            );
        }
        for j in 0..nfz + 5 {
            let z = (j as f64 + 0.5) * dp;
            s.push([-(l as f64 + 0.5) * dp, z], 1000.0, Kind::Moving);
            s.push(
                [w + (l as f64 + 0.5) * dp, z],
                1000.0 + lcg(&mut seed) as f32,
                Kind::Fixed,
            );
        }
    }
    (s, p)
}

#[test]
fn adapter_is_described() {
    let Some(gpu) = gpu_or_skip("adapter_is_described") else {
        return;
    };
    let a = &gpu.adapter;
    assert!(!a.name.is_empty());
    let text = a.to_string();
    assert!(text.contains(&a.backend), "{text}");
    println!("adapter: {text}");
    assert_eq!(probe_adapter().unwrap(), *a);
}

/// common.wgsl's EOS and kernel against flume_core's: the pressure within 4 f32 eps of the f64
/// value (relative), the kernel within 1e-5 (as flume_core's own f32/f64 test).
#[test]
fn common_wgsl_matches_core_eos_and_kernel() {
    let Some(gpu) = gpu_or_skip("common_wgsl_matches_core_eos_and_kernel") else {
        return;
    };
    let p = unit_box_params();
    let grid = Grid::new(&p);
    let consts = gpu.uniform("consts", &ConstsUniform::new(&p, &grid));
    let mut seed = 5;
    let input: Vec<f32> = (0..4096)
        .map(|i| {
            if i < 8 {
                [0.0, 1e-6, -1e-6, 5.0, -5.0, 20.0, 0.5, 67.0][i]
            } else {
                (40.0 * (lcg(&mut seed) - 0.4)) as f32
            }
        })
        .collect();
    let inb = gpu.storage_init("in", &input);
    let out = gpu.storage("out", input.len() as u64 * 16);
    let pass = Pass::new(
        &gpu,
        "eos probe",
        EOS_PROBE,
        "main",
        &device::slots::<3>(1, 1),
    );
    let bg = pass.bind(&gpu, "eos probe", &[&consts, &inb, &out]);
    let mut enc = gpu.device.create_command_encoder(&Default::default());
    {
        let mut cp = enc.begin_compute_pass(&Default::default());
        pass.dispatch(&gpu, &mut cp, &bg, input.len() as u32);
    }
    gpu.queue.submit([enc.finish()]);
    let bytes = gpu.read_buffer(&out, 0, input.len() as u64 * 16).unwrap();
    let k = flume_core::kernel::Wendland::new(p.h);
    let mut worst = 0.0f64;
    for (i, c) in bytes.chunks_exact(16).enumerate() {
        let v: [f32; 4] = bytemuck::pod_read_unaligned(c);
        let d = input[i] as f64;
        let exact = tait_pressure(p.rho0 + d, p.rho0, p.b, p.gamma);
        let err = (v[0] as f64 - exact).abs();
        worst = worst.max(err / exact.abs().max(1e-30));
        assert!(
            err <= 4.0 * f32::EPSILON as f64 * exact.abs() + 1e-30,
            "d {d}: {} vs {exact}",
            v[0]
        );
        let r = d.abs() * 1e-3;
        // relative 1e-5, or 1e-6 of the value at r = 0 near the edge (as flume_core's f32 test)
        assert!(
            (v[1] as f64 - k.w(r)).abs() <= 1e-5 * k.w(r) + 1e-6 * k.alpha_d,
            "w({r})"
        );
        assert!(
            (v[2] as f64 - k.grad_factor(r)).abs()
                <= 1e-5 * k.grad_factor(r).abs() + 1e-6 * k.grad_coef.abs(),
            "F({r})"
        );
    }
    println!(
        "EOS worst relative error {worst:.2e} ({:.2} eps)",
        worst / f32::EPSILON as f64
    );
}

/// One value per particle id (`None` but for fluid particles), from a download of `b`'s
/// particles: `f(set, i)` of the downloaded particle `i`.
pub(crate) fn fluid_by_id<T: Clone>(
    b: &mut dyn crate::step::backend::Backend,
    n: usize,
    f: impl Fn(&ParticleSet, usize) -> T,
) -> Vec<Option<T>> {
    let mut host = crate::step::backend::HostParticles::default();
    b.download(crate::step::backend::Selection::All, &mut host);
    let mut at = vec![None; n];
    for i in 0..host.set.len() {
        if host.set.kind[i] == Kind::Fluid {
            at[host.set.id[i] as usize] = Some(f(&host.set, i));
        }
    }
    at
}

pub(crate) fn read_vec<T: bytemuck::Pod>(gpu: &Gpu, b: &wgpu::Buffer, n: usize) -> Vec<T> {
    let size = std::mem::size_of::<T>();
    gpu.read_buffer(b, 0, (n * size) as u64)
        .unwrap()
        .chunks_exact(size)
        .map(bytemuck::pod_read_unaligned)
        .collect()
}

/// Test constants for dp 0.02 on a 1.4 m depth at coefsound 10, in the unit box.
pub(crate) fn unit_box_params() -> SimParams {
    let domain = BoxSpec {
        min: [0.0, 0.0],
        max: [1.0, 1.0],
    };
    SimParams::for_test(0.02, 1.4, 10.0, domain)
}

/// A dam break: a `w` x `hgt` column at hydrostatic density in the left of a `tank_w` x
/// `tank_h` tank with 3-layer walls (bed, left and right), spacing `dp`, coefsound 20.
pub(crate) fn dam_break(
    dp: f64,
    w: f64,
    hgt: f64,
    tank_w: f64,
    tank_h: f64,
) -> (ParticleSet, SimParams) {
    let domain = BoxSpec {
        min: [-4.0 * dp, -4.0 * dp],
        max: [tank_w + 4.0 * dp, tank_h],
    };
    let p = SimParams::for_test(dp, hgt, 20.0, domain);
    let mut s = ParticleSet::default();
    let (nx, nz) = ((w / dp).round() as i64, (hgt / dp).round() as i64);
    for j in 0..nz {
        for i in 0..nx {
            let z = (j as f64 + 0.5) * dp;
            let rho = flume_core::eos::hydrostatic_density(z, hgt, p.rho0, p.g, p.b, p.gamma);
            s.push([(i as f64 + 0.5) * dp, z], rho as f32, Kind::Fluid);
        }
    }
    let ntx = (tank_w / dp).round() as i64;
    let ntz = (tank_h / dp).round() as i64;
    for l in 0..3 {
        let o = (l as f64 + 0.5) * dp;
        for i in -3..ntx + 3 {
            s.push([(i as f64 + 0.5) * dp, -o], 1000.0, Kind::Fixed);
        }
        for j in 0..ntz {
            let z = (j as f64 + 0.5) * dp;
            s.push([-o, z], 1000.0, Kind::Fixed);
            s.push([tank_w + o, z], 1000.0, Kind::Fixed);
        }
    }
    (s, p)
}

/// What [`side_by_side`] leaves: the worst relative dt difference over the steps, the final
/// states of both backends and, per particle id, its slot in the GPU's (sorted) state.
pub(crate) struct SideBySide {
    pub worst_dt: f64,
    pub steps: usize,
    /// Simulated time the CPU backend reached [s].
    pub time: f64,
    pub elapsed: std::time::Duration,
    pub cpu: HostParticles,
    pub gpu: HostParticles,
    pub at: Vec<usize>,
}

impl SideBySide {
    /// Each particle's index in the CPU's final state with its slot in the GPU's (by id),
    /// checking that both give it the same kind.
    pub fn matched(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.cpu.set.len()).map(|c| {
            let s = self.at[self.cpu.set.id[c] as usize];
            assert_eq!(self.gpu.set.kind[s], self.cpu.set.kind[c]);
            (c, s)
        })
    }
}

/// Each id's slot in `ids` (`usize::MAX` for ids below `n` it does not hold).
pub(crate) fn slots_by_id(ids: &[u32], n: usize) -> Vec<usize> {
    let mut at = vec![usize::MAX; n];
    for (s, &id) in ids.iter().enumerate() {
        at[id as usize] = s;
    }
    at
}

/// Runs `steps` steps on the CPU and the GPU backend side by side, each choosing its own dt
/// from its own reductions, without a paddle; panics on a blow-up.
pub(crate) fn side_by_side(
    cpu: &mut CpuBackend,
    g: &mut GpuBackend,
    p: &SimParams,
    n_ids: usize,
    steps: usize,
) -> SideBySide {
    use crate::timestep::TimeStep;
    let (mut tc, mut tg) = (TimeStep::for_run(p), TimeStep::for_run(p));
    let (mut worst_dt, mut time) = (0.0f64, 0.0f64);
    let t0 = Instant::now();
    for _ in 0..steps {
        let (dc, dg) = (tc.dt, tg.dt);
        time += dc;
        worst_dt = worst_dt.max((dg / dc - 1.0).abs());
        let sc = cpu.step(dc, &PaddleState::default());
        let sg = g.step(dg, &PaddleState::default());
        assert!(!sg.blow_up && !sc.blow_up);
        tc.update(&sc);
        tg.update(&sg);
    }
    let elapsed = t0.elapsed();
    let (mut hc, mut hg) = (HostParticles::default(), HostParticles::default());
    cpu.download(Selection::All, &mut hc);
    g.download(Selection::All, &mut hg);
    assert_eq!(hg.set.len(), hc.set.len());
    let at = slots_by_id(&hg.set.id, n_ids);
    SideBySide {
        worst_dt,
        steps,
        time,
        elapsed,
        cpu: hc,
        gpu: hg,
        at,
    }
}

/// Parity: a small dam break (0.2 m column, dp 0.01, 400 fluid particles) for 400 steps on
/// both backends, each choosing its own dt: every dt within 1e-4 relative of the CPU's, and at
/// the end every particle (by id) within 1e-6 m, 1e-4 m/s and 1e-3 kg/m^3 of the CPU's
/// (measured on lavapipe: 6.6e-8 for dt, 5.0e-8 m, 1.9e-6 m/s, 6.1e-5 kg/m^3, one f32 ulp of
/// the downloaded density).
#[test]
fn parity_with_cpu_dam_break() {
    let Some(gpu) = gpu_or_skip("parity_with_cpu_dam_break") else {
        return;
    };
    let (set, p) = dam_break(0.01, 0.2, 0.2, 0.6, 0.4);
    let mut cpu = CpuBackend::new(&set, p, Default::default()).unwrap();
    let mut g = GpuBackend::with_gpu(gpu, &set, p, Default::default()).unwrap();
    let run = side_by_side(&mut cpu, &mut g, &p, set.len(), 400);
    let (hc, hg) = (&run.cpu, &run.gpu);
    let (mut dx, mut dv, mut dr, mut vmax) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (c, s) in run.matched() {
        for k in 0..2 {
            dx = dx.max((hg.set.pos[s][k] - hc.set.pos[c][k]).abs());
            dv = dv.max((hg.set.vel[s][k] - hc.set.vel[c][k]).abs() as f64);
            vmax = vmax.max(hc.set.vel[c][k].abs() as f64);
        }
        dr = dr.max((hg.set.rho[s] - hc.set.rho[c]).abs() as f64);
    }
    let (steps, worst_dt) = (run.steps, run.worst_dt);
    println!(
        "parity after {steps} steps (t = {:.4} s, max |v| {vmax:.3} m/s): worst dt ratio {worst_dt:.2e}, |dx| {dx:.2e} m, |dv| {dv:.2e} m/s, |drho| {dr:.2e} kg/m^3 ({:.1} s for both)",
        run.time,
        run.elapsed.as_secs_f64()
    );
    assert!(vmax > 0.3, "the column must be collapsing: {vmax}");
    assert!(worst_dt < 1e-4, "dt differs by {worst_dt:e}");
    assert!(
        dx < 1e-6 && dv < 1e-4 && dr < 1e-3,
        "dx {dx:e} dv {dv:e} drho {dr:e}"
    );
}

/// The throughput on this adapter (`cargo test -p solver --release gpu_throughput -- --ignored
/// --nocapture`): dam breaks of growing size, particle-steps/s with the per-step read of the
/// maxima (the production path) and without it (constant dt, one wait at the end): the
/// difference is the read's cost. On a CPU adapter (lavapipe) these are not GPU figures.
#[test]
#[ignore]
fn gpu_throughput() {
    let Some(gpu) = gpu_or_skip("gpu_throughput") else {
        return;
    };
    println!("adapter: {}", gpu.adapter);
    for &(dp, w) in &[(0.01, 0.4), (0.005, 0.4), (0.0025, 0.4)] {
        let (set, p) = dam_break(dp, w, w, 2.0 * w, 1.5 * w);
        let n = set.len() as f64;
        let mut g = GpuBackend::with_gpu(gpu.clone(), &set, p, Default::default()).unwrap();
        g.set_phase_timing(false);
        let steps = 200;
        let dt = p.dt_initial;
        g.step(dt, &PaddleState::default()); // warm-up
        let t0 = Instant::now();
        for _ in 0..steps {
            g.step(dt, &PaddleState::default());
        }
        let synced = t0.elapsed().as_secs_f64();
        let unsynced = g.bench_unsynced(dt, steps).unwrap().as_secs_f64();
        g.set_phase_timing(true);
        let before = g.phase_times();
        for _ in 0..20 {
            g.step(dt, &PaddleState::default());
        }
        let ph = g.phase_times();
        let f = |a: Duration, b: Duration| 1e3 * (a - b).as_secs_f64() / 20.0;
        println!(
            "{} particles: {:.3e} particle-steps/s with the per-step read ({:.3} ms/step), {:.3e} without ({:.3} ms/step): the read costs {:.3} ms/step; phases per step: neighbours {:.2} ms, interaction {:.2} ms, integration {:.2} ms",
            n,
            n * steps as f64 / synced,
            1e3 * synced / steps as f64,
            n * (steps + 1) as f64 / unsynced,
            1e3 * unsynced / (steps + 1) as f64,
            1e3 * (synced / steps as f64 - unsynced / (steps + 1) as f64),
            f(ph.neighbours, before.neighbours),
            f(ph.interaction, before.interaction),
            f(ph.integration, before.integration),
        );
    }
}

/// Runs `g` with its own dt (TimeStep) to time `tmax`, calling `at(t, g)` after every step.
fn run_to<B: Backend + ?Sized>(
    g: &mut B,
    p: &SimParams,
    tmax: f64,
    mut at: impl FnMut(f64, &mut B),
) -> u64 {
    use crate::timestep::TimeStep;
    let mut ts = TimeStep::for_run(p);
    let (mut t, mut steps) = (0.0, 0);
    while t < tmax {
        let dt = ts.dt;
        let st = g.step(dt, &PaddleState::default());
        assert!(!st.blow_up, "blow-up at t = {t}");
        assert_eq!(st.removed, 0, "particle lost at t = {t}");
        t += dt;
        steps += 1;
        ts.update(&st);
        at(t, g);
    }
    assert_eq!(ts.floored, 0, "dt hit the floor");
    steps
}

/// Still tank on the GPU (0.3 m deep, 0.4 m wide, dp 0.02, coefsound 20, 0.4 s) and the same
/// on the CPU backend: no particle lost, |v| below 0.05 m/s (3 % of sqrt(g d)) at the end, and
/// the pressure of the interior particles over rho0 g (d - z), averaged over t in [0.2, 0.4] s
/// at three depths, within 0.5 % of the CPU backend's ratio and within 12 % of 1 (this early
/// the DBC tank still rings acoustically by about 10 %; the CPU's end-to-end test averages over
/// [1, 2] s for its 4 %).
#[test]
fn still_tank_is_hydrostatic_on_gpu() {
    let Some(gpu) = gpu_or_skip("still_tank_is_hydrostatic_on_gpu") else {
        return;
    };
    let d = 0.3;
    let (set, p) = dam_break(0.02, 0.4, d, 0.4, 0.5);
    let zs = [0.05, 0.15, 0.25];
    let measure = |b: &mut dyn Backend| -> ([f64; 3], f64) {
        let mut host = HostParticles::default();
        let mut sums = [(0.0f64, 0usize); 3];
        let mut next = 0.2;
        run_to(b, &p, 0.4, |t, b| {
            if t >= next {
                next += 0.01;
                b.download(Selection::Fluid, &mut host);
                for (k, &z) in zs.iter().enumerate() {
                    for i in 0..host.set.len() {
                        let q = host.set.pos[i];
                        if (q[1] - z).abs() < 0.011 && (q[0] - 0.2).abs() < 0.1 {
                            sums[k].0 += host.press[i] as f64 / (p.rho0 * p.g * (d - z));
                            sums[k].1 += 1;
                        }
                    }
                }
            }
        });
        b.download(Selection::Fluid, &mut host);
        assert_eq!(host.set.len(), set.count(Kind::Fluid));
        let vmax = host
            .set
            .vel
            .iter()
            .map(|v| (v[0] as f64).hypot(v[1] as f64))
            .fold(0.0, f64::max);
        assert!(sums.iter().all(|s| s.1 > 50));
        (std::array::from_fn(|k| sums[k].0 / sums[k].1 as f64), vmax)
    };
    let mut g = GpuBackend::with_gpu(gpu, &set, p, Default::default()).unwrap();
    g.set_phase_timing(false);
    let (rg, vg) = measure(&mut g);
    let (rc, vc) = measure(&mut CpuBackend::new(&set, p, Default::default()).unwrap());
    println!("still tank: max |v| GPU {vg:.4}, CPU {vc:.4} m/s");
    assert!(vg < 0.05, "max |v| {vg}");
    for k in 0..3 {
        println!(
            "still tank: p / (rho0 g (d - z)) at z = {}: GPU {:.4}, CPU {:.4}",
            zs[k], rg[k], rc[k]
        );
        assert!(
            (rg[k] - rc[k]).abs() < 0.005 && (rg[k] - 1.0).abs() < 0.12,
            "z {}: GPU {} CPU {}",
            zs[k],
            rg[k],
            rc[k]
        );
    }
}

/// Dam break on the GPU: a square column a = 0.1 m (dp a/20, coefsound 20, CFL 0.2) against
/// Martin & Moyce (1952), front (largest fluid x + dp/2) every 0.01 s within 15 % for
/// T = t sqrt(g/a) in [1.3, 3.0] (the CPU end-to-end test's criterion, at a coarser dp).
#[test]
fn dam_break_front_on_gpu() {
    let Some(gpu) = gpu_or_skip("dam_break_front_on_gpu") else {
        return;
    };
    // Martin & Moyce's (T, Z) rows, the end-to-end tests' fixture
    let mm: Vec<(f64, f64)> = include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/fixtures/martin_moyce_1952.csv"
    ))
    .lines()
    .filter(|l| !l.starts_with('#'))
    .skip(1)
    .filter_map(|l| l.split_once(','))
    .map(|(t, z)| (t.parse().unwrap(), z.parse().unwrap()))
    .collect();
    let a = 0.1;
    let (set, p) = dam_break(a / 20.0, a, a, 0.8, 0.3);
    let mut g = GpuBackend::with_gpu(gpu, &set, p, Default::default()).unwrap();
    g.set_phase_timing(false);
    let mut host = HostParticles::default();
    let (mut next, mut worst, mut n) = (0.12, 0.0f64, 0);
    run_to(&mut g, &p, 0.30, |t, g| {
        if t >= next {
            next += 0.01;
            g.download(Selection::Fluid, &mut host);
            let front = host.set.pos.iter().map(|q| q[0]).fold(f64::MIN, f64::max) + p.dp / 2.0;
            let tt = t * (p.g / a).sqrt();
            if !(1.3..=3.0).contains(&tt) {
                return;
            }
            let k = mm
                .windows(2)
                .position(|w| tt >= w[0].0 && tt <= w[1].0)
                .unwrap_or(mm.len() - 2);
            let ((x0, y0), (x1, y1)) = (mm[k], mm[k + 1]);
            let zx = y0 + (y1 - y0) * (tt - x0) / (x1 - x0);
            let err = front / a / zx - 1.0;
            println!(
                "GPU dam break: T = {tt:.3}: Z = {:.3}, Martin & Moyce {zx:.3} ({:+.1} %)",
                front / a,
                100.0 * err
            );
            if err.abs() > worst.abs() {
                worst = err;
            }
            n += 1;
        }
    });
    assert!(n >= 15, "{n} samples");
    assert!(worst.abs() < 0.15, "front off by {:.1} %", 100.0 * worst);
}
