//! Every shipped case run briefly (a coarse dp, a short tmax: seconds each) and `post` on it
//! with that case's shipped probes file, as a user would after `gencase --tmax 2`: post must
//! succeed without overrides, write no NaN or inf in any CSV, report.md or report.json, and
//! (for the flume) warn once for each report section a short run cannot support.

use crate::harness::{repo, run, run_ok, succeeded};
use std::path::{Path, PathBuf};
use std::process::Output;

/// Runs `cases/<case>.yaml` at `dp` to `tmax` in a fresh directory, then `post` with
/// `cases/<lines>`; returns (temporary directory, case directory, post's output).
fn run_shipped(
    case: &str,
    lines: &str,
    dp: &str,
    tmax: &str,
) -> (tempfile::TempDir, PathBuf, Output) {
    run_shipped_with(case, lines, dp, tmax, &[])
}

/// As [`run_shipped`], with more of gencase's arguments (`--set KEY=VALUE`).
fn run_shipped_with(
    case: &str,
    lines: &str,
    dp: &str,
    tmax: &str,
    more: &[&str],
) -> (tempfile::TempDir, PathBuf, Output) {
    let tmp = tempfile::tempdir().unwrap();
    let cases = repo().join("cases");
    let case_file = cases.join(format!("{case}.yaml"));
    let lines_file = cases.join(lines);
    assert!(
        lines_file.is_file(),
        "{} is not shipped",
        lines_file.display()
    );
    let mut args = vec![
        case_file.to_str().unwrap(),
        "--dp",
        dp,
        "--tmax",
        tmax,
        "--out",
        case,
        "-q",
    ];
    args.extend_from_slice(more);
    run_ok("gencase", &args, tmp.path());
    run_ok("solver", &[case], tmp.path());
    let dir = tmp.path().join(case);
    let out = run(
        "post",
        &[
            lines_file.to_str().unwrap(),
            "--case",
            dir.to_str().unwrap(),
        ],
        tmp.path(),
    );
    (tmp, dir, out)
}

/// Every file under `dir` (recursively).
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The words `NaN`, `nan`, `inf` (any case) in `text`, as a number or cell would hold them.
fn non_finite_words(text: &str) -> Vec<String> {
    text.split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| {
            let w = w.to_ascii_lowercase();
            w == "nan" || w == "inf" || w == "infinity"
        })
        .map(str::to_string)
        .collect()
}

/// Asserts post succeeded, wrote `expected` (relative to `<case>/post`), and wrote no NaN or
/// inf in any CSV, Markdown or JSON file; returns post's stderr.
fn check_post(dir: &Path, out: &Output, expected: &[&str]) -> String {
    succeeded(out, "post");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let post = dir.join("post");
    for f in expected {
        assert!(
            post.join(f).is_file(),
            "{f} not written under {}",
            post.display()
        );
    }
    let mut checked = 0;
    for f in files_under(&post) {
        let ext = f.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !["csv", "md", "json"].contains(&ext) {
            continue;
        }
        let text = std::fs::read_to_string(&f).unwrap();
        let bad = non_finite_words(&text);
        assert!(
            bad.is_empty(),
            "{} holds {bad:?}:\n{}",
            f.display(),
            text.lines()
                .filter(|l| !non_finite_words(l).is_empty())
                .take(5)
                .collect::<Vec<_>>()
                .join("\n")
        );
        checked += 1;
    }
    assert!(
        checked >= expected.len() / 2,
        "only {checked} files checked"
    );
    stderr
}

#[test]
fn the_flume_runs_briefly_and_its_probes_file_fits_without_overrides() {
    let (_tmp, dir, out) = run_shipped("flume", "lines.yaml", "0.1", "2");
    let stderr = check_post(
        &dir,
        &out,
        &[
            "gauges.csv",
            "surface.csv",
            "crest1_vertical.csv",
            "bed_crest1_trough1.csv",
            "summary.txt",
            "report/report.md",
            "report/report.json",
        ],
    );
    // a 2 s run cannot support the steady sections: each skipped with one warning
    for section in ["phase_average", "gauges", "reflection"] {
        let want = format!("post: warning: report: {section} skipped: ");
        assert_eq!(
            stderr.matches(&want).count(),
            1,
            "one warning for {section}:\n{stderr}"
        );
    }
    // the waves' window [8, end] is empty on a 2 s run: no waves file, one warning
    assert_eq!(
        stderr.matches("post: warning: waves skipped: ").count(),
        1,
        "{stderr}"
    );
    assert!(!dir.join("post/waves_gauges.csv").exists());
    // ... and said so in the report
    let md = std::fs::read_to_string(dir.join("post/report/report.md")).unwrap();
    assert!(md.contains("Skipped sections"), "{md}");
    assert!(md.contains("**phase_average** skipped"), "{md}");
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("post/report/report.json")).unwrap(),
    )
    .unwrap();
    let sections: Vec<&str> = json["skipped"]
        .as_array()
        .expect("report.json lists the skipped sections")
        .iter()
        .filter_map(|s| s["section"].as_str())
        .collect();
    for s in ["phase_average", "gauges", "reflection"] {
        assert!(sections.contains(&s), "{sections:?}");
    }
    // the relative times resolved against this run's end, printed in the summary
    let summary = std::fs::read_to_string(dir.join("post/summary.txt")).unwrap();
    assert!(
        summary.contains("report.time = end - 0.22 -> frame t = 1.8"),
        "{summary}"
    );
    assert!(summary.contains("crests[0].time = end - 0.22"), "{summary}");
    let t = json["time"].as_f64().unwrap();
    assert!((t - 1.8).abs() < 0.01, "report at t = {t} s");
}

#[test]
fn the_dam_break_runs_briefly_and_post_reads_its_probes_file() {
    let (_tmp, dir, out) = run_shipped("dam_break", "dam_break_lines.yaml", "0.01", "0.15");
    check_post(
        &dir,
        &out,
        &[
            "surge.csv",
            "gauges.csv",
            "column_vertical.csv",
            "far_wall.csv",
            "summary.txt",
        ],
    );
    // the column is there: the gauge at x = 0.05 m has water at the first frame
    let gauges = std::fs::read_to_string(dir.join("post/gauges.csv")).unwrap();
    let first = gauges
        .lines()
        .find(|l| l.starts_with(|c: char| c.is_ascii_digit()))
        .expect("a data row");
    let cells: Vec<&str> = first.split(',').collect();
    assert!(
        cells.len() >= 2 && !cells[1].is_empty(),
        "no water at the column at t = 0: {first}"
    );
}

#[test]
fn the_still_tank_runs_briefly_and_post_reads_its_probes_file() {
    let (_tmp, dir, out) = run_shipped("still_tank", "still_tank_lines.yaml", "0.05", "0.5");
    let stderr = check_post(
        &dir,
        &out,
        &["hydrostatic.csv", "gauges.csv", "points.csv", "summary.txt"],
    );
    assert!(!stderr.contains("error"), "{stderr}");
}

#[test]
fn the_irregular_sea_runs_briefly_and_post_reads_its_probes_file() {
    // dp 0.03: the coarsest the resolution rule allows for Hs = 0.1 m (3 dp)
    let (_tmp, dir, out) = run_shipped("irregular", "irregular_lines.yaml", "0.03", "0.1");
    let stderr = check_post(&dir, &out, &["gauges.csv", "surface.csv", "summary.txt"]);
    assert!(dir.join("paddle_signal.csv").is_file());
    // the waves' window [8, end] is empty on a short run: skipped, warned once
    assert_eq!(
        stderr.matches("post: warning: waves skipped: ").count(),
        1,
        "{stderr}"
    );
}

#[test]
fn the_solitary_wave_runs_briefly_and_post_reads_its_probes_file() {
    // The shipped wave (H = 3 dp at dp 0.003 m) at dp 0.01 m needs H >= 3 dp: 0.03 m. In
    // 0.3 s its front has not reached the beach, so the run-up section reads still water on
    // the slope: R = 0 within a dp (docs/physics.md §9.10).
    let dp = 0.01;
    let (_tmp, dir, out) = run_shipped_with(
        "solitary",
        "solitary_lines.yaml",
        "0.01",
        "0.3",
        &["--set", "flume.paddle.wave.height=0.03"],
    );
    let stderr = check_post(
        &dir,
        &out,
        &[
            "gauges.csv",
            "surface.csv",
            "mid_vertical.csv",
            "runup.csv",
            "summary.txt",
        ],
    );
    assert!(!stderr.contains("error"), "{stderr}");
    let signal = std::fs::read_to_string(dir.join("paddle_signal.csv")).unwrap();
    assert!(
        signal.starts_with("time [s],displacement [m]\n"),
        "{signal}"
    );
    let runup = std::fs::read_to_string(dir.join("post").join("runup.csv")).unwrap();
    let mut lines = runup.lines();
    assert_eq!(
        lines.next(),
        Some("time [s],shoreline x [m],run-up R above still water [m]"),
        "{runup}"
    );
    let mut rows = 0;
    for l in lines {
        let cells: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
        // the still shoreline: z = 0.15 m on the 1:10 slope from x = 0.45 m, at x = 1.95 m
        assert!(
            cells[2].abs() <= dp,
            "R {} m at t = {} s",
            cells[2],
            cells[0]
        );
        assert!((cells[1] - 1.95).abs() <= dp / 0.1, "x {} m", cells[1]);
        rows += 1;
    }
    assert!(rows >= 6, "{runup}");
    let summary = std::fs::read_to_string(dir.join("post").join("summary.txt")).unwrap();
    for want in [
        "maximum run-up R = ",
        "Synolakis (1987), non-breaking solitary wave: R/d = 2.831",
        "H = 0.03 m (the paddle's solitary wave)",
        "0.818 (cot beta)^(-10/9) = 0.06333",
        "above it: the wave breaks",
    ] {
        assert!(summary.contains(want), "{want}: {summary}");
    }
}

#[test]
fn the_flap_runs_briefly_and_post_reads_its_probes_file() {
    let (_tmp, dir, out) = run_shipped("flap", "flap_lines.yaml", "0.05", "1");
    let stderr = check_post(
        &dir,
        &out,
        &[
            "gauges.csv",
            "surface.csv",
            "vertical_1m.csv",
            "summary.txt",
        ],
    );
    // the steady window lies beyond a 1 s run: skipped, warned once
    assert_eq!(
        stderr.matches("post: warning: waves skipped: ").count(),
        1,
        "{stderr}"
    );
}

#[test]
fn the_focused_group_runs_briefly_and_post_reads_its_probes_file() {
    let (_tmp, dir, out) = run_shipped("focused", "focused_lines.yaml", "0.03", "0.3");
    let stderr = check_post(
        &dir,
        &out,
        &[
            "gauges.csv",
            "surface.csv",
            "focus_vertical.csv",
            "summary.txt",
        ],
    );
    assert!(!stderr.contains("error"), "{stderr}");
    assert!(dir.join("paddle_signal.csv").is_file());
}

#[test]
fn the_absorbing_paddle_runs_briefly_and_post_reads_its_probes_file() {
    let (_tmp, dir, out) = run_shipped("absorption", "absorption_lines.yaml", "0.025", "0.3");
    let stderr = check_post(&dir, &out, &["gauges.csv", "surface.csv", "summary.txt"]);
    assert!(!stderr.contains("error"), "{stderr}");
    let case = std::fs::read_to_string(dir.join("case.yaml")).unwrap();
    assert!(case.contains("absorption:"), "{case}");
}
