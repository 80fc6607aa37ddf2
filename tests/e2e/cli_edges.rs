//! Property tests of the three command lines: flags and overrides with numbers at the edges
//! (0, negative, NaN, inf, denormals, 1e300, huge counts) on a small case. Whatever the values,
//! each program ends within seconds with exit 0, or with exit 1 and one `error:` line on
//! stderr; never a panic, a backtrace, a hang or another exit status.

use crate::cases::dam_break;
use crate::harness::{bin, copy_dir, run_ok};
use flume_core::layout::CaseDir;
use proptest::prelude::*;
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The small dam break (400 fluid particles), a few steps per millisecond of simulated time.
fn dam() -> String {
    dam_break("dam", 0.005, "", "run: {tmax: 0.002, tout: 0.001}\ngauges: {interval: 0.001, elevation: [0.05], points: [[0.1, 0.02]]}\n")
}

/// A probes file for [`dam`].
const LINES: &str = "
times: {from: 0}
probes:
  - {name: g, kind: elevation, x: [0.05]}
  - {name: l, kind: line, start: [0.01, 0.02], end: [0.09, 0.02], count: 5, variables: [u, pressure]}
";

/// Numbers at the edges, as a user might type them.
const EDGES: &[&str] = &[
    "0",
    "-0",
    "-1",
    "-0.01",
    "nan",
    "NaN",
    "inf",
    "-inf",
    "5e-324",
    "1e-300",
    "1e300",
    "1e12",
    "18446744073709551615",
    "18446744073709551616",
    "4000000000",
    "0.001",
    "0,02",
    "abc",
    "",
];

/// One case made and run once, shared by the properties (each case copies it).
fn template() -> &'static Path {
    static DIR: OnceLock<(tempfile::TempDir, std::path::PathBuf)> = OnceLock::new();
    &DIR.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        std::fs::write(tmp.path().join("dam.yaml"), dam()).unwrap();
        std::fs::write(tmp.path().join("lines.yaml"), LINES).unwrap();
        let out = tmp.path().join("dam");
        run_ok(
            "gencase",
            &["dam.yaml", "--out", out.to_str().unwrap(), "--quiet"],
            tmp.path(),
        );
        run_ok(
            "solver",
            &[out.to_str().unwrap(), "--device", "cpu", "--quiet"],
            tmp.path(),
        );
        // a case not run yet, for the solver's properties (no --force needed, so the resource
        // estimate stays in force)
        run_ok(
            "gencase",
            &[
                "dam.yaml",
                "--out",
                tmp.path().join("fresh").to_str().unwrap(),
                "--quiet",
            ],
            tmp.path(),
        );
        let root = tmp.path().to_path_buf();
        (tmp, root)
    })
    .1
}

/// Copies the template into a new temporary directory.
fn copy_template() -> tempfile::TempDir {
    let tmp = tempfile::tempdir().unwrap();
    copy_dir(template(), tmp.path());
    tmp
}

/// Runs `name args` in `cwd` with a deadline and checks the outcome's shape.
fn check_run(name: &str, args: &[String], cwd: &Path, limit: Duration) -> Result<(), String> {
    let mut child = Command::new(bin(name))
        .args(args)
        .current_dir(cwd)
        .env("NO_COLOR", "1")
        .env("RUST_BACKTRACE", "1")
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start {name}: {e}"))?;
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return Err(format!("{name} {args:?} ran longer than {limit:?}"));
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut err = String::new();
    use std::io::Read;
    if let Some(mut s) = child.stderr.take() {
        let _ = s.read_to_string(&mut err);
    }
    let bad = |why: &str| Err(format!("{name} {args:?}: {why} ({status:?}):\n{err}"));
    if err.contains("panicked") || err.contains("stack backtrace") || err.contains("RUST_BACKTRACE")
    {
        return bad("panicked");
    }
    match status.code() {
        Some(0) => Ok(()),
        // clap's own usage errors exit 2 with its `error:` line
        Some(1) | Some(2) => {
            let errors = err.lines().filter(|l| l.contains("error:")).count();
            if errors != 1 {
                return bad("not exactly one error line");
            }
            if err.contains("Some(") || err.contains("Os {") || err.contains("kind: ") {
                return bad("Rust debug text in the message");
            }
            if err.lines().any(|l| l.chars().count() > 1000) {
                return bad("a message line over 1000 characters");
            }
            Ok(())
        }
        _ => bad("an exit status other than 0, 1 or 2"),
    }
}

fn edge() -> impl Strategy<Value = String> {
    prop::sample::select(EDGES).prop_map(str::to_string)
}

/// Case-file keys gencase's `--set` reaches, with numeric values.
const GENCASE_KEYS: &[&str] = &[
    "dp",
    "constants.cfl",
    "constants.coefsound",
    "constants.hdp",
    "run.tout",
    "run.tmax",
    "geometry.walls.0.layers",
    "gauges.interval",
];

/// Probes-file keys post's `--set` reaches, with numeric values.
const POST_KEYS: &[&str] = &[
    "probes.1.count",
    "probes.1.spacing",
    "probes.0.x.0",
    "interp.step_dp",
    "interp.threshold",
    "times.from",
    "times.every",
];

proptest! {
    // A fixed seed: CI sees the same 64 cases every run (each starts a process); explore more
    // by changing the seed locally (three random-seed runs of 64 cases each passed).
    #![proptest_config(ProptestConfig {
        cases: 64,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x0f10_e5ed),
        ..ProptestConfig::default()
    })]

    #[test]
    fn gencase_flags_at_the_edges(dp in edge(), tmax in edge(), key in prop::sample::select(GENCASE_KEYS), value in edge()) {
        let tmp = copy_template();
        let out = tmp.path().join("g");
        let args: Vec<String> = vec![
            "dam.yaml".into(), "--quiet".into(), "--out".into(), out.display().to_string(),
            format!("--dp={dp}"), format!("--tmax={tmax}"), "--set".into(), format!("{key}={value}"),
        ];
        check_run("gencase", &args, tmp.path(), Duration::from_secs(20)).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn solver_flags_at_the_edges(tmax in edge(), tout in edge(), threads in edge(), wall in edge()) {
        let tmp = copy_template();
        let dir = CaseDir::new(tmp.path().join("fresh"));
        // keep a valid run short: a tmax the edges make long is refused by the estimate
        let tmax = if tmax.parse::<f64>().is_ok_and(|t| t > 0.004 && t < 1e6) { "0.004".to_string() } else { tmax };
        let args: Vec<String> = vec![
            dir.root.display().to_string(), "--device".into(), "cpu".into(), "--quiet".into(),
            format!("--tmax={tmax}"), format!("--tout={tout}"), format!("--threads={threads}"),
            format!("--checkpoint-wall={wall}"),
        ];
        check_run("solver", &args, tmp.path(), Duration::from_secs(30)).map_err(TestCaseError::fail)?;
    }

    #[test]
    fn post_overrides_at_the_edges(key in prop::sample::select(POST_KEYS), value in edge(), key2 in prop::sample::select(POST_KEYS), value2 in edge()) {
        let tmp = copy_template();
        let args: Vec<String> = vec![
            "lines.yaml".into(), "--quiet".into(), "--no-plots".into(), "--case".into(), "dam".into(),
            "--set".into(), format!("{key}={value}"), "--set".into(), format!("{key2}={value2}"),
        ];
        check_run("post", &args, tmp.path(), Duration::from_secs(20)).map_err(TestCaseError::fail)?;
    }
}
