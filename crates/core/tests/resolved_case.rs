//! The resolved case (`case.yaml`) is validated whoever reads it: a hand-edited file with
//! impossible values is refused with its line and field, and mangled text is an error, never a
//! panic. The fixtures are gencase's output for cases/still_tank.yaml and cases/flume.yaml.

use flume_core::resolve::ResolvedCase;
use proptest::prelude::*;
use std::path::Path;

mod common;
use common::splice_line;

const TANK: &str = include_str!("../../../tests/fixtures/resolved_still_tank.yaml");
const FLUME: &str = include_str!("../../../tests/fixtures/resolved_flume.yaml");

fn load(text: &str) -> Result<ResolvedCase, flume_core::CaseError> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("case.yaml");
    std::fs::write(&p, text).unwrap();
    ResolvedCase::load(&p).map_err(|mut e| {
        e.file = "case.yaml".into();
        e
    })
}

/// `text` with the first line that starts (after indentation) with `from` replaced by `to`.
fn edit(text: &str, from: &str, to: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            if !done && l.trim_start().starts_with(from) {
                done = true;
                let indent = &l[..l.len() - l.trim_start().len()];
                format!("{indent}{to}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

fn line_of(text: &str, start: &str) -> usize {
    text.lines()
        .position(|l| l.trim_start().starts_with(start))
        .unwrap()
        + 1
}

#[track_caller]
fn refused(text: &str, field: &str, line: Option<usize>, words: &str) {
    let e = load(text).expect_err("the edited case.yaml must be refused");
    assert_eq!(e.field, field, "{e}");
    assert_eq!(e.line, line, "{e}");
    assert!(e.message.contains(words), "no '{words}' in {e}");
    let shown = e.to_string();
    assert!(shown.starts_with("case.yaml:"), "{shown}");
}

#[test]
fn gencase_output_is_valid() {
    let rc = load(TANK).unwrap();
    assert_eq!(rc.counts.total, 1796);
    rc.check_particle_count(1796, Path::new("initial.vtk"))
        .unwrap();
    let e = rc
        .check_particle_count(1795, Path::new("initial.vtk"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("initial.vtk: holds 1795 particles") && e.contains("1796"),
        "{e}"
    );
    let flume = load(FLUME).unwrap();
    assert!(flume.paddle.is_some());
    let beach = flume.beach.expect("the flume's beach");
    assert_eq!(
        (beach.toe, beach.slope, beach.length),
        ([11.0, 0.0], 0.1, 17.0)
    );
    // a case.yaml written before the beach was recorded still reads, without one
    assert_eq!(load(TANK).unwrap().beach, None);
    let l = |s| Some(line_of(FLUME, s));
    refused(
        &edit(FLUME, "slope: 0.1", "slope: -0.1"),
        "beach.slope",
        l("slope:"),
        "positive",
    );
}

#[test]
fn hand_edited_values_are_refused_with_line_and_field() {
    let t = TANK;
    let l = |s| Some(line_of(t, s));
    for (from, to, field, line, want) in [
        ("dp:", "dp: -0.02", "dp", "dp:", "positive"),
        ("dp:", "dp: .nan", "dp", "dp:", "positive"),
        // dp alone changed: h and the mass belong to another spacing
        ("dp:", "dp: 0.01", "derived.h", "h:", "does not match"),
        ("h:", "h: .inf", "derived.h", "h:", "positive"),
        ("c0:", "c0: 0", "derived.c0", "c0:", "positive"),
        ("b:", "b: 1.0", "derived.b", "b:", "does not match"),
        ("mass:", "mass: -0.4", "derived.mass", "mass:", "positive"),
        (
            "dt_initial:",
            "dt_initial: .nan",
            "derived.dt_initial",
            "dt_initial:",
            "positive",
        ),
        ("tout:", "tout: 0", "run.tout", "tout:", "positive"),
        ("tmax:", "tmax: -1", "run.tmax", "tmax:", "positive"),
        ("hdp:", "hdp: .nan", "constants.hdp", "hdp:", "positive"),
        (
            "total:",
            "total: 1797",
            "counts.total",
            "total:",
            "fluid + fixed",
        ),
        (
            "fluid: 1250",
            "fluid: 18446744073709551615",
            "counts.total",
            "total:",
            "fluid + fixed",
        ),
        ("name:", "name: ../../x", "name", "name:", "one folder name"),
        (
            "particles:",
            "particles: ../../elsewhere.vtk",
            "particles",
            "particles:",
            "inside the case directory",
        ),
        // a domain that is not a box: its max x below its min
        ("- 1.1378822509939086", "- -1.0", "domain", "domain:", "box"),
        // gauges outside the domain or at NaN
        (
            "- 0.5",
            "- 7.5",
            "gauges.elevation",
            "elevation:",
            "outside the domain",
        ),
        ("- 0.4", "- .nan", "gauges.points", "points:", "finite"),
        (
            "- 0.4",
            "- 9.0",
            "gauges.points",
            "points:",
            "outside the domain",
        ),
        (
            "interval:",
            "interval: 0",
            "gauges.interval",
            "interval:",
            "positive",
        ),
    ] {
        refused(&edit(t, from, to), field, l(line), want);
    }
    refused(
        &edit(&edit(t, "fluid: 1250", "fluid: 0"), "total:", "total: 546"),
        "counts.fluid",
        l("fluid: 1250"),
        "no fluid",
    );
    // the paddle's law
    let f = FLUME;
    refused(
        &edit(f, "stroke:", "stroke: .nan"),
        "paddle.law.stroke",
        Some(line_of(f, "stroke:")),
        "finite",
    );
    refused(
        &edit(f, "period:", "period: 0"),
        "paddle.period",
        Some(line_of(f, "period:")),
        "positive",
    );
}

/// Every number of the fixture, as (line index, text before the number).
fn number_lines(text: &str) -> Vec<(usize, String)> {
    text.lines()
        .enumerate()
        .filter_map(|(i, l)| {
            let (head, v) = l.rsplit_once(' ')?;
            v.parse::<f64>().ok().map(|_| (i, head.to_string()))
        })
        .collect()
}

fn parse_validate(text: &str) {
    let p = Path::new("case.yaml");
    if let Ok(rc) = flume_core::case::parse_yaml::<ResolvedCase>(p, text) {
        let _ = rc.validate(p, text);
        let _ = rc.check_particle_count(usize::MAX, p);
    }
}

const EDGES: [&str; 14] = [
    "0",
    "-0",
    "-1",
    ".nan",
    ".inf",
    "-.inf",
    "5e-324",
    "1e300",
    "-1e300",
    "1e-300",
    "18446744073709551615",
    "4000000000",
    "1e999",
    "0x10",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn edge_numbers_in_any_field_never_panic(pick in 0usize..1000, edge in 0usize..EDGES.len(), which in any::<bool>()) {
        let base = if which { TANK } else { FLUME };
        let nums = number_lines(base);
        let (i, head) = &nums[pick % nums.len()];
        let mut lines: Vec<String> = base.lines().map(String::from).collect();
        lines[*i] = format!("{head} {}", EDGES[edge]);
        let text = lines.join("\n");
        parse_validate(&text);
        // a non-finite value that validates would be a hole
        let p = Path::new("case.yaml");
        if let Ok(rc) = flume_core::case::parse_yaml::<ResolvedCase>(p, &text) {
            if rc.validate(p, &text).is_ok() {
                prop_assert!(
                    !matches!(EDGES[edge], ".nan" | ".inf" | "-.inf" | "1e999"),
                    "accepted {} at line {}: {}", EDGES[edge], i + 1, lines[*i]
                );
            }
        }
    }

    #[test]
    fn cut_and_spliced_lines_never_panic(line in 0usize..100, cut in 0usize..60, insert in "[ -~]{0,16}") {
        parse_validate(&splice_line(TANK, line, cut, &insert));
    }
}
