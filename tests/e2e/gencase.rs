//! gencase end to end: every file in cases/ generates, and the real VTK library reads it.

use crate::harness::{repo, run, run_ok, vtk_summary};
use flume_core::layout::CaseDir;
use flume_core::resolve::ResolvedCase;

#[test]
fn every_case_file_generates_and_vtk_reads_it() {
    let tmp = tempfile::tempdir().unwrap();
    let mut n = 0;
    for entry in std::fs::read_dir(repo().join("cases")).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        // only case files (lines.yaml and other post files are not cases)
        if path.extension().and_then(|e| e.to_str()) != Some("yaml")
            || !text.lines().any(|l| l.starts_with("dp:"))
        {
            continue;
        }
        n += 1;
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        let out = tmp.path().join(&stem);
        let stdout = run_ok(
            "gencase",
            &[path.to_str().unwrap(), "--out", out.to_str().unwrap()],
            tmp.path(),
        );
        assert!(
            stdout.contains("particles:"),
            "no summary for {stem}: {stdout}"
        );
        let dir = CaseDir::new(&out);
        let rc = ResolvedCase::load(&dir.case_file()).unwrap();
        assert!(rc.counts.fluid > 0);
        assert_eq!(
            rc.counts.total,
            rc.counts.fluid + rc.counts.fixed + rc.counts.moving
        );
        if let Some((points, arrays)) = vtk_summary(&dir.initial_particles()) {
            assert_eq!(points, rc.counts.total, "{stem}: VTK point count");
            for a in ["Vel", "Rhop", "Press", "Type", "Idp"] {
                assert!(
                    arrays.iter().any(|x| x == a),
                    "{stem}: array {a} missing from {arrays:?}"
                );
            }
        }
        // our own reader agrees, and the last-case record names this directory
        let f = flume_core::vtk::read_frame(&dir.initial_particles()).unwrap();
        assert_eq!(f.particles.count(flume_core::Kind::Fluid), rc.counts.fluid);
        assert_eq!(
            CaseDir::find_last(tmp.path()).unwrap().root,
            std::path::absolute(&out).unwrap()
        );
    }
    assert!(
        n >= 3,
        "expected the flume, still tank and dam break cases, found {n}"
    );
}

#[test]
fn flume_case_matches_the_paper() {
    let tmp = tempfile::tempdir().unwrap();
    let case = repo().join("cases/flume.yaml");
    run_ok(
        "gencase",
        &[case.to_str().unwrap(), "--out", "f"],
        tmp.path(),
    );
    let rc = ResolvedCase::load(&tmp.path().join("f/case.yaml")).unwrap();
    assert!((rc.derived.c0 - 37.06).abs() < 0.005);
    assert!((rc.derived.h - 0.0339).abs() < 5e-5);
    // the paper's dp 0.02 flume has about 63 k fluid particles
    assert!(
        (rc.counts.fluid as f64 - 63_000.0).abs() < 1_000.0,
        "{}",
        rc.counts.fluid
    );
    // --dp overrides
    run_ok(
        "gencase",
        &[case.to_str().unwrap(), "--out", "g", "--dp", "0.04"],
        tmp.path(),
    );
    let rc4 = ResolvedCase::load(&tmp.path().join("g/case.yaml")).unwrap();
    assert_eq!(rc4.dp, 0.04);
    let ratio = rc.counts.fluid as f64 / rc4.counts.fluid as f64;
    assert!(
        (ratio - 4.0).abs() < 0.1,
        "halving dp quadruples the fluid: {ratio}"
    );
}

/// Runs gencase on `text` and expects a clean rejection: exit 1, one message naming the file,
/// the line and the field, no panic, nothing written.
fn rejects(text: &str, line: Option<usize>, field: &str, words: &str) {
    let tmp = tempfile::tempdir().unwrap();
    let case = tmp.path().join("bad.yaml");
    std::fs::write(&case, text).unwrap();
    let out = run("gencase", &["bad.yaml", "--out", "o"], tmp.path());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "exit code for {field}: {err}");
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "panic: {err}"
    );
    let loc = match line {
        Some(l) => format!("bad.yaml:{l}"),
        None => "bad.yaml".into(),
    };
    assert!(err.contains(&loc), "no location {loc} in: {err}");
    assert!(err.contains(field), "no field {field} in: {err}");
    assert!(err.contains(words), "no '{words}' in: {err}");
    assert_eq!(err.trim().lines().count(), 1, "one message: {err}");
    assert!(
        !tmp.path().join("o").exists(),
        "something was written for a rejected case"
    );
}

const OK: &str = "name: t\ndp: 0.02\nflume:\n  depth: 1.4\n  flat_length: 11\n  beach: {slope: 0.1, length: 17}\n  paddle:\n    height: 2.0\n    wave: {height: 0.2, period: 1.31}\n";

#[test]
fn bad_input_gives_one_clear_message() {
    rejects("name: t\ndp: [0.02\n", Some(2), "", "");
    rejects(
        &format!("{OK}constants:\n  coefsund: 20\n"),
        Some(11),
        "constants.coefsund",
        "did you mean `coefsound`",
    );
    rejects(
        &OK.replace("dp: 0.02", "dp: fine"),
        Some(2),
        "dp",
        "invalid type",
    );
    rejects(&OK.replace("dp: 0.02", "dp: -1"), Some(2), "dp", "positive");
    rejects(
        &OK.replace("depth: 1.4", "depth: 2.4"),
        Some(4),
        "flume.depth",
        "above the paddle",
    );
    rejects(
        &OK.replace("length: 17}", "length: 17}\n  length: 25"),
        Some(6),
        "flume.beach.length",
        "longer than the flume",
    );
    rejects(
        &OK.replace("flat_length: 11", "flat_length: 0.04"),
        Some(9),
        "flume.paddle.wave.height",
        "reaches the beach",
    );
    // a missing file
    let tmp = tempfile::tempdir().unwrap();
    refused_with(&["nope.yaml"], tmp.path(), &["nope.yaml", "cannot read"]);
}

#[test]
fn help_explains_the_flags() {
    let tmp = tempfile::tempdir().unwrap();
    let help = run_ok("gencase", &["--help"], tmp.path());
    for w in [
        "--dp",
        "--out",
        "--tmax",
        "case.yaml",
        "last-case",
        "--force",
        "manifest",
        "stderr",
    ] {
        assert!(help.contains(w), "--help lacks {w}:\n{help}");
    }
}

/// Runs gencase in `cwd` and expects exit 1 with one error line holding every one of `words`.
fn refused_with(args: &[&str], cwd: &std::path::Path, words: &[&str]) -> String {
    let out = run("gencase", args, cwd);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "panic: {err}");
    assert_eq!(err.trim().lines().count(), 1, "one message: {err}");
    for w in words {
        assert!(err.contains(w), "{args:?}: no '{w}' in: {err}");
    }
    err
}

/// Every entry under `dir`, recursively, relative to it, sorted.
fn tree(dir: &std::path::Path) -> Vec<String> {
    let mut v = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            v.push(p.strip_prefix(dir).unwrap().display().to_string());
            if p.is_dir() {
                stack.push(p);
            }
        }
    }
    v.sort();
    v
}

#[test]
fn names_that_are_paths_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let work = tmp.path().join("work");
    std::fs::create_dir(&work).unwrap();
    for name in ["/", "..", "../../x", "a/b", "'..\\\\x'"] {
        std::fs::write(
            work.join("c.yaml"),
            OK.replace("name: t", &format!("name: {name}")),
        )
        .unwrap();
        refused_with(&["c.yaml"], &work, &["c.yaml:1", "field `name`"]);
    }
    // nothing was written, here or above
    assert_eq!(tree(tmp.path()), ["work", "work/c.yaml"]);
}

#[path = "../../crates/gencase/src/users_folder.rs"]
mod users_folder;
use users_folder::{assert_users_files_kept, users_folder};

#[test]
fn a_users_directory_survives_every_path() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let case = repo().join("cases/still_tank.yaml");
    let case = case.to_str().unwrap();
    let data = cwd.join("data");
    users_folder(&data);
    let before = tree(&data);
    // as --out, as `output:`, and as out/<name>
    refused_with(
        &[case, "--out", "data"],
        cwd,
        &["data", "not a case directory", "--out"],
    );
    let text = std::fs::read_to_string(case).unwrap();
    std::fs::write(cwd.join("o.yaml"), format!("{text}output: data\n")).unwrap();
    refused_with(&["o.yaml"], cwd, &["data", "not a case directory"]);
    users_folder(&cwd.join("out/mine"));
    std::fs::write(
        cwd.join("n.yaml"),
        text.replace("name: still_tank", "name: mine"),
    )
    .unwrap();
    refused_with(&["n.yaml"], cwd, &["out/mine", "not a case directory"]);
    assert_eq!(tree(&data), before);
    assert_eq!(tree(&cwd.join("out/mine")), before);
    // a user's folder holding a case.yaml of an older gencase: written into, nothing deleted
    run_ok("gencase", &[case, "--out", "old"], cwd);
    std::fs::remove_file(cwd.join("old/.openflume-manifest")).unwrap();
    users_folder(&cwd.join("old"));
    let out = run("gencase", &[case, "--out", "old", "--quiet"], cwd);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("gencase: warning:") && err.contains("nothing is removed"),
        "{err}"
    );
    assert_users_files_kept(&cwd.join("old"));
}

#[test]
fn a_rerun_clears_the_earlier_run() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let text = std::fs::read_to_string(repo().join("cases/still_tank.yaml"))
        .unwrap()
        .replace(
            "run: {tmax: 2.0, tout: 0.1}",
            "run: {tmax: 0.004, tout: 0.002}",
        );
    std::fs::write(cwd.join("s.yaml"), text).unwrap();
    run_ok("gencase", &["s.yaml", "--out", "c"], cwd);
    run_ok("solver", &["c"], cwd);
    let c = cwd.join("c");
    let manifest = std::fs::read_to_string(c.join(".openflume-manifest")).unwrap();
    for e in [
        "./",
        "case.yaml",
        "initial.vtk",
        "frames/",
        "gauges/",
        "run_log.csv",
    ] {
        assert!(manifest.lines().any(|l| l == e), "{e} not in:\n{manifest}");
    }
    std::fs::write(c.join("notes.txt"), "mine").unwrap();
    let out = run_ok("gencase", &["s.yaml", "--out", "c"], cwd);
    assert!(out.contains("removed the earlier run's"), "{out}");
    assert!(!c.join("frames").exists() && !c.join("gauges").exists());
    assert!(!c.join("run_log.csv").exists());
    assert!(c.join("notes.txt").is_file() && c.join("case.yaml").is_file());
}

#[test]
fn overrides_are_blamed_on_their_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    std::fs::write(cwd.join("c.yaml"), OK).unwrap();
    for (flag, value, want) in [
        ("--dp", "0", "--dp: must be a positive number, got 0"),
        // a negative value reaches the check (not clap's "unexpected argument")
        ("--dp", "-0.01", "--dp: must be a positive number"),
        ("--tmax", "-1", "--tmax: must be a positive number"),
        ("--dp", "NaN", "--dp: must be a positive number"),
    ] {
        refused_with(&["c.yaml", flag, value], cwd, &[want]);
    }
    let e = refused_with(
        &["c.yaml", "--set", "run.tout=0"],
        cwd,
        &["--set run.tout=0", "run.tout", "positive"],
    );
    assert!(!e.contains("c.yaml:"), "{e}");
    let e = refused_with(
        &["c.yaml", "--dp", "1e-7"],
        cwd,
        &["--dp 1e-7", "larger dp"],
    );
    assert!(!e.contains("c.yaml:"), "{e}");
    assert_eq!(tree(cwd), ["c.yaml"]);
}

#[test]
fn absurd_sizes_are_refused_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    for (edit, line, words) in [
        (OK.replace("dp: 0.02", "dp: 1e-6"), 2, "larger dp"),
        (OK.replace("dp: 0.02", "dp: 0.00005"), 2, "particles"),
        (OK.replace("dp: 0.02", "dp: 1e-300"), 2, "particle spacings"),
        (format!("{OK}  layers: 4000000000\n"), 10, "at most 100"),
    ] {
        std::fs::write(cwd.join("c.yaml"), edit).unwrap();
        let t = std::time::Instant::now();
        refused_with(&["c.yaml"], cwd, &[&format!("c.yaml:{line}"), words]);
        assert!(t.elapsed().as_secs() < 30, "took {:?}", t.elapsed());
    }
    assert_eq!(tree(cwd), ["c.yaml"]);
}

#[test]
fn gauges_outside_the_domain_and_water_outside_the_tank_are_refused() {
    rejects(
        &format!("{OK}gauges: {{points: [[50.0, 0.5]]}}\n"),
        Some(10),
        "gauges.points",
        "outside the domain",
    );
    rejects(
        &format!("{OK}gauges: {{elevation: [.nan]}}\n"),
        Some(10),
        "gauges.elevation",
        "finite",
    );
    rejects(
        "name: t\ndp: 0.02\ngeometry:\n  fluid:\n    - box: {min: [-0.5, 0], max: [1, 0.5]}\n  walls:\n    - polyline: [[0, 0.8], [0, 0], [1, 0], [1, 0.8]]\n",
        Some(4),
        "geometry.fluid",
        "outside the walls",
    );
}

#[test]
fn warnings_go_to_stderr_also_with_quiet() {
    let tmp = tempfile::tempdir().unwrap();
    let case = repo().join("cases/flume.yaml");
    let out = run(
        "gencase",
        &[
            case.to_str().unwrap(),
            "--dp",
            "0.04",
            "--out",
            "f",
            "--quiet",
        ],
        tmp.path(),
    );
    assert!(out.status.success());
    assert!(out.stdout.is_empty());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("gencase: warning: H/dp = 5.0"), "{err}");
    // without --quiet the summary (stdout) prints the estimate, not the warnings
    let stdout = run_ok(
        "gencase",
        &[case.to_str().unwrap(), "--dp", "0.04", "--out", "f"],
        tmp.path(),
    );
    assert!(stdout.contains("estimated before filling"), "{stdout}");
    assert!(!stdout.contains("warning: H/dp"), "{stdout}");
}
