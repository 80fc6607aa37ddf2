//! The GPU backend end to end: the real solver with `--device gpu` against `--device cpu` on
//! the same small case. CI has no GPU: these run on lavapipe (Mesa's CPU Vulkan driver, which
//! the test command installs) and fail there (CI=true) if no adapter is found; elsewhere they
//! skip with a message.

use crate::harness::{run, run_ok};
use flume_core::layout::CaseDir;
use flume_core::vtk::{read_frame, read_series};
use std::collections::HashMap;
use std::path::Path;

/// Whether a GPU adapter (any, lavapipe included) exists; panics in CI without one.
pub(crate) fn adapter_or_skip(test: &str) -> bool {
    match solver::device::probe_adapter() {
        Ok(a) => {
            eprintln!("{test}: adapter {a}");
            true
        }
        Err(e) if std::env::var("CI").as_deref() == Ok("true") => {
            panic!("{test}: CI=true but no GPU adapter (is mesa-vulkan-drivers installed?): {e}")
        }
        Err(e) => {
            eprintln!("{test}: skipped, no GPU adapter: {e}");
            false
        }
    }
}

/// A temporary directory for the GPU test `test`, or `None` where it skips without an adapter
/// ([`adapter_or_skip`]).
pub(crate) fn gpu_dir_or_skip(test: &str) -> Option<tempfile::TempDir> {
    adapter_or_skip(test).then(|| tempfile::tempdir().unwrap())
}

const TANK: &str = "
name: gputank
dp: 0.025
constants: {cfl: 0.2, coefsound: 20}
run: {tmax: 0.1, tout: 0.05}
gauges:
  interval: 0.01
  elevation: [0.3]
  points: [[0.3, 0.05], [0.3, 0.2]]
geometry:
  fluid:
    - box: {min: [0.0, 0.0], max: [0.4, 0.3]}
    - box: {min: [0.4, 0.0], max: [0.6, 0.15]}
  walls:
    - polyline: [[0.0, 0.5], [0.0, 0.0], [1.0, 0.0], [1.0, 0.5]]
";

fn generate(cwd: &Path, name: &str) -> CaseDir {
    std::fs::write(
        cwd.join(format!("{name}.yaml")),
        TANK.replace("gputank", name),
    )
    .unwrap();
    let out = cwd.join(name);
    run_ok(
        "gencase",
        &[&format!("{name}.yaml"), "--out", out.to_str().unwrap()],
        cwd,
    );
    CaseDir::new(out)
}

/// A column collapsing into a tank (not at rest: every term of the interaction is exercised)
/// for 0.1 s: the last frame on the GPU matches the CPU's particle by particle (by id) within
/// 1e-5 m in position, 1e-3 m/s in velocity and 0.1 % of rho0 g H in pressure; both keep
/// every particle. float32 arithmetic on both sides; the tolerances allow the accumulated
/// rounding differences of a few hundred steps of a flow that is not chaotic this early.
#[test]
fn gpu_matches_cpu_on_a_collapsing_column() {
    let Some(tmp) = gpu_dir_or_skip("gpu_matches_cpu_on_a_collapsing_column") else {
        return;
    };
    let cpu = generate(tmp.path(), "cpu");
    let gpu = generate(tmp.path(), "gpu");
    run_ok(
        "solver",
        &[cpu.root.to_str().unwrap(), "--device", "cpu", "--quiet"],
        tmp.path(),
    );
    let o = run(
        "solver",
        &[gpu.root.to_str().unwrap(), "--device", "gpu"],
        tmp.path(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "gpu run failed: {err}");
    assert!(
        err.contains("GPU backend on"),
        "the adapter is not named: {err}"
    );
    let last = |d: &CaseDir| {
        let s = read_series(&d.series()).unwrap();
        let e = s.last().unwrap().clone();
        (e.time, read_frame(&d.frames_dir().join(e.name)).unwrap())
    };
    let (tc, fc) = last(&cpu);
    let (tg, fg) = last(&gpu);
    assert!((tc - tg).abs() < 1e-3, "frame times {tc} vs {tg}");
    assert_eq!(
        fc.particles.len(),
        fg.particles.len(),
        "particle counts differ"
    );
    let by_id: HashMap<u32, usize> = fg
        .particles
        .id
        .iter()
        .enumerate()
        .map(|(i, &id)| (id, i))
        .collect();
    let (pc, pg) = (fc.press.unwrap(), fg.press.unwrap());
    let p_scale = 1000.0 * 9.81 * 0.3;
    let (mut dx, mut dv, mut dp) = (0.0f64, 0.0f64, 0.0f64);
    for (i, id) in fc.particles.id.iter().enumerate() {
        let j = by_id[id];
        let (a, b) = (fc.particles.pos[i], fg.particles.pos[j]);
        dx = dx.max((a[0] - b[0]).hypot(a[1] - b[1]));
        let (va, vb) = (fc.particles.vel[i], fg.particles.vel[j]);
        dv = dv.max(((va[0] - vb[0]) as f64).hypot((va[1] - vb[1]) as f64));
        dp = dp.max(((pc[i] - pg[j]) as f64).abs() / p_scale);
    }
    eprintln!("GPU vs CPU at t = {tc}: max |dx| {dx:.2e} m, max |dv| {dv:.2e} m/s, max |dp| {dp:.2e} of rho0 g H");
    assert!(
        dx < 1e-5 && dv < 1e-3 && dp < 1e-3,
        "dx {dx} dv {dv} dp {dp}"
    );
}

/// The benchmark refuses to report a GPU figure on a CPU implementation unless asked, and
/// then labels it; `--bench-phases` times the sort, interaction and integration apart.
#[test]
fn gpu_benchmark_refuses_cpu_adapters() {
    let Some(tmp) = gpu_dir_or_skip("gpu_benchmark_refuses_cpu_adapters") else {
        return;
    };
    let a = solver::device::probe_adapter().unwrap();
    let d = generate(tmp.path(), "bench");
    let dir = d.root.to_str().unwrap();
    let o = run("solver", &[dir, "--device", "gpu", "--bench=5"], tmp.path());
    if a.is_cpu {
        assert!(!o.status.success());
        assert!(
            String::from_utf8_lossy(&o.stderr).contains("refusing"),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        let allowed = |extra: &[&str]| {
            let base = [
                dir,
                "--device",
                "gpu",
                "--bench=5",
                "--bench-allow-cpu-adapter",
            ];
            run_ok("solver", &[&base[..], extra].concat(), tmp.path())
        };
        let out = allowed(&[]);
        for want in [
            "not a GPU figure",
            "particle-steps",
            // one wait per step: the phases are not told apart; --bench-phases times them
            "neighbour lists 0.000 s (0 %)",
        ] {
            assert!(out.contains(want), "{want}: {out}");
        }
        let phased = allowed(&["--bench-phases"]);
        assert!(
            phased.contains("neighbour lists") && !phased.contains("neighbour lists 0.000 s"),
            "{phased}"
        );
    } else {
        assert!(o.status.success());
    }
}

/// On a headless machine without `XDG_RUNTIME_DIR` (CI, ssh) the adapter probe of
/// `--device auto` says nothing that reads like an error: Mesa's Wayland probe used to print
/// "error: XDG_RUNTIME_DIR is invalid or not set" twice. With an adapter present (lavapipe
/// in CI) the probe runs; stderr holds only the solver's own lines.
#[test]
fn the_adapter_probe_is_quiet_without_a_runtime_dir() {
    let Some(tmp) = gpu_dir_or_skip("the_adapter_probe_is_quiet_without_a_runtime_dir") else {
        return;
    };
    let dir = generate(tmp.path(), "quiet");
    let out = std::process::Command::new(crate::harness::bin("solver"))
        .args([dir.root.to_str().unwrap(), "--bench=1", "--device", "auto"])
        .current_dir(tmp.path())
        .env_remove("XDG_RUNTIME_DIR")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("device auto"), "{err}");
    assert!(!err.contains("XDG_RUNTIME_DIR"), "{err}");
    for line in err.lines() {
        assert!(
            line.starts_with("solver:") || line.starts_with("bench:"),
            "a line not from the solver: {line}"
        );
    }
}
