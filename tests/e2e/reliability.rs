//! Reliability end to end: checkpoints and `--restart` (bitwise against an uninterrupted run
//! on the CPU backend, with a different thread count), SIGKILL and SIGINT mid-run, a second
//! Ctrl-C, damaged checkpoints and frames, blow-up diagnosis, the resource estimate.

use crate::cases::dam_break;
use crate::harness::{bin, run, run_ok, run_ok_stderr};
use crate::solver::generate;
use flume_core::layout::CaseDir;
use flume_core::vtk::{read_frame, read_series};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The small dam break (400 fluid particles, 3766 steps to 0.3 s) with both kinds of gauges.
fn dam() -> String {
    dam_break("dam", 0.005, "", "run: {tmax: 0.3, tout: 0.02}\ngauges: {interval: 0.01, elevation: [0.05, 0.2], points: [[0.1, 0.02]]}\n")
}

/// The solver on `dir` on the CPU with 2 threads and the `extra` arguments, asserting success;
/// its stderr.
fn solve_on_2_threads(dir: &CaseDir, extra: &[&str], cwd: &Path) -> String {
    let mut args = vec![
        dir.root.to_str().unwrap(),
        "--device",
        "cpu",
        "--threads",
        "2",
    ];
    args.extend_from_slice(extra);
    run_ok_stderr("solver", &args, cwd)
}

/// The uninterrupted reference run of [`dam`] on 2 threads (made once).
fn reference() -> &'static CaseDir {
    static REF: OnceLock<(tempfile::TempDir, CaseDir)> = OnceLock::new();
    &REF.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        let dir = generate(tmp.path(), "ref", &dam());
        solve_on_2_threads(&dir, &["--quiet"], tmp.path());
        (tmp, dir)
    })
    .1
}

fn spawn(dir: &CaseDir, args: &[&str]) -> Child {
    Command::new(bin("solver"))
        .arg(&dir.root)
        .args(["--device", "cpu"])
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("solver")
}

/// Waits until `ready()` or the child exits; panics if it exited first.
fn wait_for(child: &mut Child, ready: impl Fn() -> bool) {
    let t0 = Instant::now();
    while !ready() {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the solver finished before the test could interrupt it"
        );
        assert!(t0.elapsed() < Duration::from_secs(120), "timed out");
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(child.try_wait().unwrap().is_none(), "finished too early");
}

fn signal(child: &Child, sig: &str, times: usize) {
    let pid = child.id().to_string();
    let mut args = vec![sig.to_string()];
    args.extend(std::iter::repeat_n(pid, times));
    let ok = Command::new("kill").args(&args).status().unwrap();
    assert!(ok.success());
}

/// Runs the solver on `dir` on one thread, checkpoints every 0.05 simulated s, and SIGKILLs it
/// once its newest checkpoint satisfies `ready`; returns that checkpoint.
fn kill_after_checkpoint(
    dir: &CaseDir,
    ready: impl Fn(&solver::checkpoint::Checkpoint) -> bool,
) -> solver::checkpoint::Checkpoint {
    let args = ["--threads", "1", "--checkpoint-every", "0.05"];
    let mut child = spawn(dir, &[&args[..], &["--checkpoint-wall", "0"]].concat());
    let ck = dir.checkpoint_dir();
    let newest = || {
        solver::checkpoint::list(&ck)
            .first()
            .and_then(|(_, p)| solver::checkpoint::read(p).ok())
    };
    wait_for(&mut child, || newest().is_some_and(|c| ready(&c)));
    child.kill().unwrap();
    child.wait().unwrap();
    newest().expect("the checkpoint it waited for")
}

/// Every output of `b` equals `a`'s byte for byte (frames, series, gauges, removal log), the
/// run log apart from its wall-time column.
fn assert_same_outputs(a: &CaseDir, b: &CaseDir) {
    let sa = read_series(&a.series()).unwrap();
    let sb = read_series(&b.series()).unwrap();
    assert_eq!(sa.len(), sb.len(), "frame count");
    for i in 0..sa.len() {
        let (fa, fb) = (
            std::fs::read(a.frame(i)).unwrap(),
            std::fs::read(b.frame(i)).unwrap(),
        );
        assert!(fa == fb, "frame {i} differs from the uninterrupted run's");
    }
    assert!(!b.frame(sa.len()).exists(), "a stray frame after the last");
    for f in ["elevation.csv", "points.csv"] {
        let (ga, gb) = (a.gauges_dir().join(f), b.gauges_dir().join(f));
        assert_eq!(
            std::fs::read(&ga).unwrap(),
            std::fs::read(&gb).unwrap(),
            "gauges/{f} differs"
        );
        let mut partial = gb.into_os_string();
        partial.push(".partial");
        assert!(!Path::new(&partial).exists());
    }
    assert_eq!(
        std::fs::read(a.series()).unwrap(),
        std::fs::read(b.series()).unwrap()
    );
    assert_eq!(
        std::fs::read(a.removed_log()).unwrap(),
        std::fs::read(b.removed_log()).unwrap()
    );
    let strip = |p: &Path| -> Vec<String> {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .map(|l| l.rsplit_once(',').map_or(l, |x| x.0).to_string())
            .collect()
    };
    assert_eq!(strip(&a.run_log()), strip(&b.run_log()), "run log");
}

/// SIGKILL mid-run (1 thread, checkpoints every 0.05 simulated s), then `--restart` on 2
/// threads: every output equals the uninterrupted 2-thread run's bitwise. The files the killed
/// run left under final names are whole.
#[test]
fn sigkill_then_restart_equals_the_uninterrupted_run_bitwise() {
    let reference = reference();
    let tmp = tempfile::tempdir().unwrap();
    let dir = generate(tmp.path(), "killed", &dam());
    let c = kill_after_checkpoint(&dir, |c| c.steps > 0);
    // what is there under a final name is whole
    let series = read_series(&dir.series()).unwrap();
    assert!(series.len() < 16, "killed after the end");
    for i in 0..series.len() {
        read_frame(&dir.frame(i)).unwrap();
    }
    assert!(!dir.gauges_dir().join("elevation.csv").exists());
    assert!(c.time > 0.0 && c.time < 0.3);

    let err = solve_on_2_threads(&dir, &["--restart"], tmp.path());
    assert!(err.contains("restarting from"), "{err}");
    assert_same_outputs(reference, &dir);
}

/// SIGINT: the step finishes, a checkpoint is written, the message says how to resume, the
/// status is 130, gauges stay `.partial`; the resumed run equals the uninterrupted one.
#[test]
fn sigint_checkpoints_and_says_how_to_resume() {
    let reference = reference();
    let tmp = tempfile::tempdir().unwrap();
    let dir = generate(tmp.path(), "int", &dam());
    let mut child = spawn(&dir, &["--threads", "2", "--checkpoint-wall", "0"]);
    wait_for(&mut child, || dir.frame(3).exists());
    signal(&child, "-INT", 1);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let line = err
        .lines()
        .find(|l| l.contains("SIGINT"))
        .unwrap_or_else(|| panic!("no SIGINT message: {err}"));
    assert!(
        line.contains("resume with: solver") && line.contains("--restart"),
        "{line}"
    );
    // the checkpoint it names is there and readable, at the time it says
    let path = line
        .split("checkpoint ")
        .nth(1)
        .and_then(|s| s.split(" written").next())
        .unwrap();
    let c = solver::checkpoint::read(Path::new(path)).unwrap();
    assert!(
        line.contains(&format!("t = {:.6} s (step {})", c.time, c.steps)),
        "{line}"
    );
    assert!(dir.gauges_dir().join("elevation.csv.partial").is_file());
    assert!(!dir.gauges_dir().join("elevation.csv").exists());
    run_ok(
        "solver",
        &[
            dir.root.to_str().unwrap(),
            "--device",
            "cpu",
            "--restart",
            "--quiet",
        ],
        tmp.path(),
    );
    assert_same_outputs(reference, &dir);
}

/// A second stop signal while the first is pending exits at once (status 130, no checkpoint
/// message). A bigger case (about 13,000 particles on one thread, several ms a step) so that the
/// second signal arrives before the step has finished. It is SIGTERM after the SIGINT: two
/// SIGINTs sent before the solver is scheduled merge into one pending signal (seen on a loaded
/// single core: the run then stopped gracefully), while two different signals are both
/// delivered, SIGINT first; the handler treats a second SIGINT and a SIGTERM alike.
#[test]
fn a_second_ctrl_c_exits_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let yaml = dam()
        .replace("dp: 0.005", "dp: 0.002")
        .replace("max: [0.1, 0.1]", "max: [0.2, 0.2]");
    let dir = generate(tmp.path(), "twice", &yaml);
    let mut child = spawn(&dir, &["--threads", "1", "--checkpoint-wall", "0"]);
    wait_for(&mut child, || dir.frame(0).exists());
    signal(&child, "-INT", 1);
    signal(&child, "-TERM", 1);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{err}");
    assert!(!err.contains("resume with"), "{err}");
}

/// Damaged checkpoints and frames get one clear message each; a damaged newest checkpoint is
/// skipped for the one before.
#[test]
fn damaged_checkpoints_and_frames_are_refused_clearly() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let dir = generate(cwd, "bad", &dam());
    let d = dir.root.to_str().unwrap();
    run_ok(
        "solver",
        &[
            d,
            "--device",
            "cpu",
            "--quiet",
            "--tmax",
            "0.1",
            "--checkpoint-every",
            "0.04",
        ],
        cwd,
    );
    let ck = solver::checkpoint::list(&dir.checkpoint_dir());
    assert_eq!(ck.len(), 2, "the last two are kept");
    let fails = |args: &[&str], needle: &str| {
        let mut args = args.to_vec();
        args.extend(["--quiet", "--device", "cpu"]);
        let o = run("solver", &args, cwd);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: expected `{needle}` in: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "one message: {err}");
    };
    // a flipped byte in the newest: skipped with a warning, the older one is used
    let mut b = std::fs::read(&ck[0].1).unwrap();
    let n = b.len();
    b[n / 2] ^= 0x40;
    std::fs::write(&ck[0].1, &b).unwrap();
    let err = run_ok_stderr(
        "solver",
        &[
            d,
            "--device",
            "cpu",
            "--restart",
            "--tmax",
            "0.12",
            "--checkpoint-every",
            "0",
        ],
        cwd,
    );
    assert!(
        err.contains("checksum") && err.contains("continuing from"),
        "{err}"
    );
    // now: a truncated one, one of another version, a VTK frame posing as one
    let ck = solver::checkpoint::list(&dir.checkpoint_dir());
    let good = std::fs::read(&ck[0].1).unwrap();
    std::fs::write(&ck[0].1, &good[..good.len() - 100]).unwrap();
    std::fs::remove_file(&ck[1].1).unwrap();
    fails(&[d, "--restart"], "truncated");
    let mut v = good.clone();
    v[8] = 9;
    std::fs::write(&ck[0].1, &v).unwrap();
    fails(&[d, "--restart"], "format version 9");
    std::fs::copy(dir.frame(0), &ck[0].1).unwrap();
    fails(&[d, "--restart"], "not a solver checkpoint");
    // a hostile particle count (2^61) with a valid checksum
    let n = solver::checkpoint::decode(&good)
        .unwrap()
        .state
        .particles
        .len();
    let mut h = good.clone();
    let at = h.len() - n * 54 - 8;
    h[at..at + 8].copy_from_slice(&(1u64 << 61).to_le_bytes());
    let crc = crc32_of(&h[24..]);
    h[20..24].copy_from_slice(&crc.to_le_bytes());
    std::fs::write(&ck[0].1, &h).unwrap();
    fails(&[d, "--restart"], "more than the");
    std::fs::write(&ck[0].1, &good).unwrap();
    // a truncated frame: the reader and post name it, in one message
    let f = dir.frame(1);
    let bytes = std::fs::read(&f).unwrap();
    std::fs::write(&f, &bytes[..bytes.len() / 3]).unwrap();
    let e = read_frame(&f).unwrap_err().to_string();
    assert!(e.contains("part_0001.vtk"), "{e}");
    std::fs::write(
        cwd.join("lines.yaml"),
        format!("case: {d}\nprobes:\n  - {{name: g, kind: elevation, x: [0.05]}}\n"),
    )
    .unwrap();
    let o = run("post", &["lines.yaml"], cwd);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        err.contains("part_0001.vtk") && !err.contains("panicked"),
        "{err}"
    );
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    std::fs::write(&f, &bytes).unwrap();
    // a checkpoint whose frames are gone
    std::fs::remove_file(dir.frame(2)).unwrap();
    fails(&[d, "--restart"], "missing");
}

fn crc32_of(b: &[u8]) -> u32 {
    // the same CRC-32 (IEEE) crc32fast computes, bitwise, so the test needs no dependency
    let mut c = 0xffff_ffffu32;
    for &x in b {
        c ^= x as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                (c >> 1) ^ 0xedb8_8320
            } else {
                c >> 1
            };
        }
    }
    !c
}

/// Blow-ups stop with a diagnosis naming particles, where, when and what, and the last good
/// state as a VTK frame: mass removal (CFL 5) and dt stuck at the floor.
#[test]
fn blow_ups_are_diagnosed_with_the_last_good_state() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let check = |name: &str, yaml: &str, needle: &str| {
        let dir = generate(cwd, name, yaml);
        let o = run(
            "solver",
            &[dir.root.to_str().unwrap(), "--device", "cpu"],
            cwd,
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(
            err.contains("blew up at t = ") && err.contains(needle),
            "{err}"
        );
        assert!(err.contains("  particle "), "no particle named: {err}");
        assert!(err.contains("at the step's start x = "), "{err}");
        let good = dir.root.join("blowup_last_good.vtk");
        assert!(err.contains(good.to_str().unwrap()), "{err}");
        let f = read_frame(&good).unwrap();
        assert!(f.particles.len() > 1000 && f.time.is_some());
        assert!(f
            .particles
            .pos
            .iter()
            .all(|p| p[0].is_finite() && p[1].is_finite()));
        err.into_owned()
    };
    check(
        "cfl5",
        &dam().replace("cfl: 0.2", "cfl: 5"),
        "removed in one step",
    );
    check(
        "floor",
        &dam().replace(
            "run: {tmax: 0.3, tout: 0.02}",
            "run: {tmax: 0.3, tout: 0.02, dt_min_factor: 0.5, blowup_dt_floor_steps: 5}",
        ),
        "at the floor dt_min",
    );
}

/// A fluid particle with a velocity near f32::MAX in the initial state: the forces overflow to
/// infinity and NaN in the first step; the diagnosis names that particle and the quantity, and
/// the last good state (the initial one) is written.
#[test]
fn a_nan_blow_up_names_the_particle() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = generate(tmp.path(), "nan", &dam());
    let mut f = read_frame(&dir.initial_particles()).unwrap();
    let p = &mut f.particles;
    let k = (0..p.len())
        .find(|&i| p.kind[i] == flume_core::particles::Kind::Fluid && p.pos[i][1] > 0.05)
        .unwrap();
    p.vel[k] = [3e38, 0.0];
    let id = p.id[k];
    let press = vec![0.0; p.len()];
    flume_core::vtk::write_frame_with_normals(
        &dir.initial_particles(),
        p,
        &press,
        f.normals.as_deref(),
        0.0,
        &flume_core::vtk::FrameOptions::default(),
    )
    .unwrap();
    let o = run(
        "solver",
        &[dir.root.to_str().unwrap(), "--device", "cpu"],
        tmp.path(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("NaN or infinite"), "{err}");
    assert!(err.contains("not finite"), "{err}");
    assert!(
        err.contains(&format!("particle {id}: ")),
        "particle {id} not named: {err}"
    );
    let good = read_frame(&dir.root.join("blowup_last_good.vtk")).unwrap();
    assert!(good.time.unwrap() < 1e-3, "{:?}", good.time);
}

/// A run whose frames cannot fit the disk is refused before it starts; bad options are named.
#[test]
fn resources_and_options_are_checked_before_running() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = generate(tmp.path(), "big", &dam());
    let d = dir.root.to_str().unwrap();
    let o = run(
        "solver",
        &[d, "--tmax", "1e6", "--tout", "1e-5", "--device", "cpu"],
        tmp.path(),
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("refusing to run") && err.contains("disk") && err.contains("--force"),
        "{err}"
    );
    assert!(!dir.frame(0).exists(), "it started anyway");
    let o = run("solver", &[d, "--checkpoint-wall=-1"], tmp.path());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--checkpoint-wall"));
    let o = run("solver", &[d, "--restart", "--device", "cpu"], tmp.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no checkpoint") && !o.status.success(),
        "{err}"
    );
}

/// The error lines a program printed on stderr (progress and warnings left out).
fn error_lines(err: &str) -> Vec<&str> {
    err.lines().filter(|l| l.contains("error")).collect()
}

/// Flag values at the edges, a restart that would go backwards, an initial.vtk of another
/// case, `--threads` beyond the cores, and the temporary files a killed write left: each is
/// one clear line and a non-zero exit, or a warning and a run, never a panic or a silent exit 0.
#[test]
fn bad_flags_restarts_and_leftovers_are_handled() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = generate(tmp.path(), "edges", &dam());
    let d = dir.root.to_str().unwrap();
    // negative values reach the solver's own check (not clap's "unexpected argument")
    for (flag, value) in [
        ("--tout", "-0.01"),
        ("--tmax", "-1"),
        ("--tmax", "nan"),
        ("--tout", "inf"),
        ("--tout", "0"),
        ("--tmax", "1e300"),
    ] {
        let o = run("solver", &[d, flag, value, "--device", "cpu"], tmp.path());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{flag} {value}: {err}");
        if value != "1e300" {
            assert!(
                err.contains(&format!("{flag} must be a positive number")),
                "{flag} {value}: {err}"
            );
        }
        assert!(
            !err.contains("unexpected argument") && !err.contains("panicked"),
            "{err}"
        );
        assert_eq!(error_lines(&err).len(), 1, "{err}");
    }
    // --threads beyond the machine: capped with a warning on stderr, and the run goes on
    let stale = dir.root.join(".run_log.csv.Ab12Cd.tmp");
    std::fs::write(&stale, "half a row").unwrap();
    let mine = dir.root.join("notes.tmp");
    std::fs::write(&mine, "the user's").unwrap();
    let err = run_ok_stderr(
        "solver",
        &[
            d,
            "--threads",
            "100000",
            "--tmax",
            "0.02",
            "--device",
            "cpu",
        ],
        tmp.path(),
    );
    assert!(
        err.contains("warning: --threads 100000 is more than this machine's"),
        "{err}"
    );
    assert!(!stale.exists(), "the stale temporary file was left");
    assert!(mine.exists(), "a file that is not ours was removed");
    // the text log holds the case line, the warning and the summary
    let log = std::fs::read_to_string(dir.root.join("run.log")).unwrap();
    assert!(
        log.contains("] case dam in ") && log.contains("/edges: 1546 particles"),
        "{log}"
    );
    assert!(log.contains("] warning: --threads 100000"), "{log}");
    assert!(log.contains("] solver: done: "), "{log}");
    // a restart counts only its own steps in the throughput, and appends to the log
    let o = run(
        "solver",
        &[d, "--restart", "--tmax", "0.03", "--device", "cpu"],
        tmp.path(),
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let steps = |text: &str, pat: &str| -> u64 {
        let i = text
            .find(pat)
            .unwrap_or_else(|| panic!("no `{pat}` in {text}"));
        let head = text[..i].trim_end();
        head[head.rfind(' ').map_or(0, |j| j + 1)..]
            .trim_start_matches('(')
            .parse()
            .unwrap()
    };
    let total = steps(&out, " steps (");
    let this_run = steps(&out, " of them in this run)");
    assert!(this_run > 0 && this_run < total, "{out}");
    let log = std::fs::read_to_string(dir.root.join("run.log")).unwrap();
    assert_eq!(log.matches("solver: done: ").count(), 2, "{log}");
    assert!(log.contains("] restarting from "), "{log}");
    // a restart whose tmax lies at or before the checkpoint has nothing to continue
    for tmax in ["0.01", "0.03"] {
        let o = run(
            "solver",
            &[d, "--restart", "--tmax", tmax, "--device", "cpu"],
            tmp.path(),
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "--tmax {tmax}: {err}");
        assert!(
            err.contains(&format!(
                "--tmax = {tmax} s is not after the checkpoint's t = 0.03"
            )),
            "{err}"
        );
    }
    // a new run over the finished one is refused without --force, and the run is kept
    let before = std::fs::read(dir.run_log()).unwrap();
    let o = run("solver", &[d, "--device", "cpu"], tmp.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("already holds a run (frames to t = 0.03")
            && err.contains("--restart --tmax T")
            && err.contains("--force"),
        "{err}"
    );
    assert_eq!(
        std::fs::read(dir.run_log()).unwrap(),
        before,
        "the run log was touched"
    );
    // an initial.vtk that belongs to another case
    let other = generate(
        tmp.path(),
        "other",
        &dam().replace("max: [0.1, 0.1]", "max: [0.05, 0.1]"),
    );
    std::fs::copy(other.initial_particles(), dir.initial_particles()).unwrap();
    let o = run("solver", &[d, "--device", "cpu", "--force"], tmp.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("initial.vtk: holds 1346 particles, the case's counts.total is 1546")
            && err.contains("do not belong together"),
        "{err}"
    );
}

/// The case's `run.csv` style (`;` and a decimal comma, as a German-locale spreadsheet reads
/// CSV) reaches every CSV the solver writes: the gauges, the run log, the removal log.
#[test]
fn the_cases_csv_style_reaches_every_solver_file() {
    let tmp = tempfile::tempdir().unwrap();
    let yaml = dam().replace(
        "run: {tmax: 0.3, tout: 0.02}",
        "run: {tmax: 0.04, tout: 0.02, csv: {separator: ';', decimal_comma: true}}",
    );
    let dir = generate(tmp.path(), "de", &yaml);
    run_ok(
        "solver",
        &[dir.root.to_str().unwrap(), "--device", "cpu", "--quiet"],
        tmp.path(),
    );
    for file in [
        dir.gauges_dir().join("elevation.csv"),
        dir.gauges_dir().join("points.csv"),
        dir.run_log(),
    ] {
        let text = std::fs::read_to_string(&file).unwrap();
        let mut lines = text.lines();
        let header = lines.next().unwrap();
        assert!(
            header.starts_with("time [s];"),
            "{}: {header}",
            file.display()
        );
        assert!(!header.contains(','), "{header}");
        let row = lines.nth(1).unwrap();
        let cells: Vec<&str> = row.split(';').collect();
        assert_eq!(cells.len(), header.split(';').count(), "{row}");
        // the time: digits, one decimal comma, no point
        assert!(
            cells[0].contains(',') && !cells[0].contains('.'),
            "{}: {row}",
            file.display()
        );
        let t: f64 = cells[0].replace(',', ".").parse().unwrap();
        assert!(t > 0.0 && t < 0.05, "{t}");
    }
    let removed = std::fs::read_to_string(dir.removed_log()).unwrap();
    assert!(removed.starts_with("time [s];id;x [m]"), "{removed}");
    // a decimal comma with `,` between the cells cannot be read back: refused
    let bad = dam().replace(
        "run: {tmax: 0.3, tout: 0.02}",
        "run: {tmax: 0.04, csv: {decimal_comma: true}}",
    );
    std::fs::write(tmp.path().join("bad.yaml"), bad).unwrap();
    let o = run("gencase", &["bad.yaml", "--out", "bad"], tmp.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("run.csv.decimal_comma") && err.contains("another separator"),
        "{err}"
    );
}

/// A box of density 500 dropped into a tank (dp 0.01, about 1,300 particles, to 0.3 s), with
/// elevation and point gauges and two overtopping sections: `forces.csv`, `bodies.csv` and
/// `overtopping.csv` beside the usual files.
fn dropped_box() -> String {
    r#"
name: dropped
dp: 0.01
constants: {cfl: 0.2}
run: {tmax: 0.3, tout: 0.02}
gauges:
  interval: 0.01
  elevation: [0.05, 0.5]
  points: [[0.1, 0.02]]
  overtopping: [{x: 0.22, z_min: 0.0}, {x: 0.38, z_min: 0.15}]
geometry:
  fluid:
    - polygon: [[0.0, 0.0], [0.6, 0.0], [0.6, 0.2], [0.0, 0.2]]
  walls:
    - polyline: [[0.0, 0.4], [0.0, 0.0], [0.6, 0.0], [0.6, 0.4]]
  bodies:
    - name: box
      box: {min: [0.25, 0.21], max: [0.35, 0.27]}
      motion: floating
      density: 500
"#
    .into()
}

/// Restart with a floating body and overtopping sections (#17): SIGKILL after a checkpoint at
/// t >= 0.15 s (1 thread; the sections have counted volume by then), `--restart` on 2 threads; every output, `forces.csv`, `bodies.csv` and
/// `overtopping.csv` included, equals the uninterrupted 2-thread run's bitwise. The reference
/// run is not trivial: the box falls (its centre moves by more than 1 cm) and the sections
/// count volume.
#[test]
fn a_run_with_a_floating_body_and_overtopping_restarts_bitwise() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = generate(tmp.path(), "dropped_ref", &dropped_box());
    solve_on_2_threads(&reference, &["--quiet"], tmp.path());
    let dir = generate(tmp.path(), "dropped_killed", &dropped_box());
    // a checkpoint once the box has hit the water and the sections count (t >= 0.15 s)
    let c = kill_after_checkpoint(&dir, |c| c.time >= 0.15);
    assert!(c.time >= 0.15 && c.time < 0.3, "{}", c.time);
    assert!(
        c.structures.sections.iter().any(|s| s.0 != 0.0),
        "nothing counted by the checkpoint: {:?}",
        c.structures
            .sections
            .iter()
            .map(|s| s.0)
            .collect::<Vec<_>>()
    );
    assert_eq!(c.structures.bodies.len(), 1);
    assert_eq!(c.structures.sections.len(), 2);
    let err = solve_on_2_threads(&dir, &["--restart"], tmp.path());
    assert!(err.contains("restarting from"), "{err}");
    assert_same_outputs(&reference, &dir);
    for f in ["forces.csv", "bodies.csv", "overtopping.csv"] {
        let (ga, gb) = (reference.gauges_dir().join(f), dir.gauges_dir().join(f));
        assert!(
            std::fs::read(&ga).unwrap() == std::fs::read(&gb).unwrap(),
            "gauges/{f} differs from the uninterrupted run's"
        );
    }
    let (_, rows) = crate::solver::read_csv(&reference.gauges_dir().join("bodies.csv"));
    let (z0, z1) = (rows[0][2], rows[rows.len() - 1][2]);
    assert!(
        (z0 - z1).abs() > 0.01,
        "the box did not fall: z {z0} to {z1}"
    );
    let (_, rows) = crate::solver::read_csv(&reference.gauges_dir().join("overtopping.csv"));
    let last = &rows[rows.len() - 1];
    assert!(
        last[2] != 0.0 || last[4] != 0.0,
        "no volume counted: {last:?}"
    );
    println!(
        "restart at t = {:.4} s: the box from z {z0:.4} to {z1:.4} m; volumes {:.3e}, {:.3e} m^3/m",
        c.time, last[2], last[4]
    );
}
