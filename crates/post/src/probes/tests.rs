use super::*;
use flume_core::case::CaseError;
use std::path::Path;

fn parse(text: &str) -> Result<LinesFile, CaseError> {
    let file = Path::new("lines.yaml");
    let lf: LinesFile = flume_core::case::parse_yaml(file, text)?;
    validate(&lf, &Source { file, text })?;
    Ok(lf)
}

/// The case the probe sets are checked against: dp 0.02, depth 1.4, domain (-0.5, -0.5) to
/// (12, 2).
fn flume_case() -> flume_core::ResolvedCase {
    crate::testutil::case_in(0.02, 1.4, [-0.5, -0.5], [12.0, 2.0])
}

fn expand_all(text: &str) -> Result<Vec<ProbeSet>, CaseError> {
    let lf = parse(text)?;
    let case = flume_case();
    let src = Source {
        file: Path::new("lines.yaml"),
        text,
    };
    expand_sets(&lf, &case, &src)
}

/// Every probe set of `lf` expanded against `case` (the file's text in `src`).
fn expand_sets(
    lf: &LinesFile,
    case: &flume_core::ResolvedCase,
    src: &Source<'_>,
) -> Result<Vec<ProbeSet>, CaseError> {
    lf.probes
        .iter()
        .enumerate()
        .map(|(i, p)| expand(p, i, case, &lf.interp, src))
        .collect()
}

/// A probes file of one elevation gauge, the base the error tests add their keys to.
const ONE_GAUGE: &str = "probes:\n  - {name: g, kind: elevation, x: [1.0]}\n";

#[test]
fn unknown_keys_name_line_field_and_the_nearest_key() {
    let e = parse("probes:\n  - name: a\n    kind: points\n    pionts: [[1, 1]]\n").unwrap_err();
    assert_eq!(e.line, Some(4), "{e}");
    let m = e.to_string();
    assert!(m.starts_with("lines.yaml:4"), "{m}");
    assert!(m.contains("did you mean `points`?"), "{m}");
    let e = parse("tims: {from: 1}\nprobes: []\n").unwrap_err();
    assert_eq!(e.line, Some(1));
    assert!(e.to_string().contains("did you mean `times`?"), "{e}");
    // a bad kind names the valid ones
    let e = parse("probes:\n  - name: a\n    kind: pointz\n").unwrap_err();
    assert_eq!(e.line, Some(3), "{e}");
    assert!(e.message.contains("points"), "{e}");
    // a wrong type
    let e = parse("probes:\n  - name: a\n    kind: line\n    count: many\n").unwrap_err();
    assert_eq!(e.line, Some(4), "{e}");
    assert!(parse("").unwrap_err().message.contains("empty"));
}

#[test]
fn semantic_errors_point_at_their_own_probe_set() {
    let text = "probes:\n  - {name: a, kind: elevation, x: [1, 2]}\n  - name: b\n    kind: line\n    start: [1, 0.5]\n    end: [30, 0.5]\n    count: 5\n";
    let e = expand_all(text).unwrap_err();
    assert_eq!(e.line, Some(6), "{e}");
    assert_eq!(e.field, "probes[1].end");
    assert!(e.message.contains("outside the case's domain"), "{e}");
    let e = expand_all(
        "probes:\n  - name: a\n    kind: line\n    start: [1, 0.5]\n    end: [3, 0.5]\n",
    )
    .unwrap_err();
    assert!(e.message.contains("`count` or `spacing`"), "{e}");
    let e =
        expand_all("probes:\n  - name: a\n    kind: points\n    points: [[1, 1]]\n    count: 3\n")
            .unwrap_err();
    assert_eq!(e.line, Some(5));
    assert!(e.message.contains("does not apply to a points set"), "{e}");
    let e =
        expand_all("probes:\n  - {name: a, kind: points, points: [[1, 1]], variables: [eta]}\n")
            .unwrap_err();
    assert!(e.message.contains("elevation sets"), "{e}");
    let e = parse("probes:\n  - {name: a, kind: points, points: [[1, 1]]}\n  - {name: a, kind: points, points: [[1, 1]]}\n").unwrap_err();
    assert_eq!(e.line, Some(3));
    let e = parse("probes:\n  - {name: a, kind: points, points: [[1, 1]]}\nwaves: {probes: a}\n")
        .unwrap_err();
    assert!(e.message.contains("needs an elevation set"), "{e}");
    let e = parse(
        "times: {from: 3, list: [1]}\nprobes:\n  - {name: a, kind: points, points: [[1, 1]]}\n",
    )
    .unwrap_err();
    assert_eq!(e.line, Some(1));
    let e =
        parse("csv: {separator: '|'}\nprobes:\n  - {name: a, kind: points, points: [[1, 1]]}\n")
            .unwrap_err();
    assert!(e.message.contains("`,`, `;` or tab"));
}

#[test]
fn expansion_of_each_kind() {
    let text = "probes:
  - {name: g, kind: elevation, x_range: [1, 10], spacing: 1}
  - {name: v, kind: vertical, x: [2.56], z_range: [0.1, 1.5], count: 15}
  - {name: b, kind: bed, x_range: [2.56, 3.84], spacing: 0.04}
  - {name: l, kind: line, start: [1, 0.2], end: [1, 1.2], spacing: 0.1}
  - {name: m, kind: grid, min: [1, 0.1], max: [2, 0.5], counts: [11, 5]}
";
    let sets = expand_all(text).unwrap();
    assert_eq!(sets[0].points.len(), 10);
    assert_eq!(sets[0].points[9].label, "x=10.000");
    assert_eq!(sets[0].vars, vec![Variable::Elevation]);
    assert_eq!(sets[1].points.len(), 15);
    assert!((sets[1].points[14].z - 1.5).abs() < 1e-12 && sets[1].points[0].label == "z=0.100");
    assert_eq!(
        sets[1].vars,
        vec![Variable::U, Variable::V, Variable::Pressure]
    );
    let h = 1.2 * 2f64.sqrt() * 0.02;
    assert_eq!(sets[2].points.len(), 33);
    assert!(sets[2].points.iter().all(|p| (p.z - h).abs() < 1e-12));
    assert!(sets[2].note.contains("interface"));
    assert_eq!(sets[3].points.len(), 11);
    assert!((sets[3].points[10].z - 1.2).abs() < 1e-12);
    assert_eq!(sets[4].points.len(), 55);
}

#[test]
fn the_sample_lines_file_fits_the_papers_flume() {
    let text = include_str!("../../../../cases/lines.yaml");
    let lf = parse(text).unwrap();
    let mut case = crate::testutil::case_in(0.02, 1.4, [-0.6, -0.2], [28.2, 2.4]);
    case.still_water_level = Some(1.4);
    let src = Source {
        file: Path::new("cases/lines.yaml"),
        text,
    };
    let sets = expand_sets(&lf, &case, &src).unwrap();
    assert_eq!(sets[0].points.len(), 10);
    assert_eq!(sets[1].points.len(), 501);
    assert_eq!(sets[2].points.len(), 81);
    assert_eq!(sets[3].points.len(), 65);
    assert!((sets[3].points[0].z - case.derived.h).abs() < 1e-12);
    // relative to the run's end: 16.78 s of the paper's 17 s run, 1.78 s of a 2 s run
    assert_eq!(lf.crests[0].time, TimeRef::FromEnd(0.22));
    assert!((lf.crests[0].time.resolve(17.0) - 16.78).abs() < 1e-12);
    assert!((lf.crests[0].time.resolve(2.0) - 1.78).abs() < 1e-12);
    assert_eq!(
        lf.waves.as_ref().and_then(|w| w.window),
        Some(WindowSpec::Range([TimeRef::At(8.0), TimeRef::FromEnd(0.0)]))
    );
    assert_eq!(
        lf.waves
            .as_ref()
            .and_then(|w| w.window)
            .unwrap()
            .range(17.0),
        Some([8.0, 17.0])
    );
    // the report section: the paper's snapshot, its Table 1, gauges that exist
    validate(&lf, &src).unwrap();
    let r = lf.report.as_ref().expect("a report section");
    assert_eq!(r.time, TimeRef::FromEnd(0.22));
    assert_eq!(r.paper.as_ref().unwrap().crests, [2.56, 5.18, 7.98]);
    assert_eq!(r.paper.as_ref().unwrap().troughs, [3.84, 6.64, 9.30]);
    let g = sets
        .iter()
        .find(|s| Some(&s.name) == r.gauges.as_ref())
        .unwrap();
    assert_eq!(g.kind, ProbeKind::Elevation);
    assert_eq!(r.reflection_x, Some(11.0));
    assert_eq!(r.phase_average.as_ref().map(|p| p.x), Some(5.0));
}

/// `text` refused at `field`, on line `line` (on some line where `None`), the message
/// containing `want`.
fn refused(text: &str, field: &str, line: Option<usize>, want: &str) {
    let e = parse(text).unwrap_err();
    assert_eq!(e.field, field, "{e}");
    match line {
        Some(line) => assert_eq!(e.line, Some(line), "{e}"),
        None => assert!(e.line.is_some(), "{e}"),
    }
    assert!(e.message.contains(want), "{text}: {e}");
}

#[test]
fn report_section_errors_name_their_field() {
    let base = ONE_GAUGE;
    for (extra, line, field) in [
        ("report: {time: 1, x_range: [3, 1]}\n", 3, "report.x_range"),
        (
            "report:\n  time: 1\n  x_range: [0, 1]\n  spacing_h: 1\n",
            6,
            "report.spacing_h",
        ),
        (
            "report:\n  time: 1\n  x_range: [0, 1]\n  modes: 2\n",
            6,
            "report.modes",
        ),
    ] {
        refused(&format!("{base}{extra}"), field, Some(line), "");
    }
    let e = parse(&format!(
        "{base}report: {{time: 1, x_range: [0, 1], tme: 2}}\n"
    ))
    .unwrap_err();
    assert!(e.to_string().contains("tme"), "{e}");
}

#[test]
fn hostile_sizes_are_refused_from_the_estimate_before_building() {
    // (probe set, field, what the message says): each would ask for terabytes if built
    let cases = [
            (
                "{name: a, kind: line, start: [1, 0.5], end: [3, 0.5], count: 1000000000000}",
                "count",
                "would have 1000000000000 points",
            ),
            (
                "{name: a, kind: line, start: [1, 0.5], end: [3, 0.5], count: 18446744073709551615}",
                "count",
                "would have 1.845e19 points",
            ),
            (
                "{name: a, kind: line, start: [1, 0.5], end: [3, 0.5], spacing: 5e-324}",
                "spacing",
                "would have infinitely many points",
            ),
            (
                "{name: a, kind: vertical, x: [1, 2], count: 1000000000000}",
                "count",
                "would have 2000000000000 points",
            ),
            (
                "{name: a, kind: vertical, x: [1, 2, 3], z_range: [0, 1.5], spacing: 1e-6}",
                "spacing",
                "would have 4500003 points",
            ),
            (
                "{name: a, kind: elevation, x_range: [1, 10], spacing: 1e-300}",
                "spacing",
                "would have 9e300 points",
            ),
            (
                "{name: a, kind: elevation, x_range: [1, 10], count: 1000000000000}",
                "count",
                "1000000000000 points",
            ),
            (
                "{name: a, kind: bed, x_range: [1, 10], spacing: 1e-9}",
                "spacing",
                "would have 9000000001 points",
            ),
            (
                "{name: a, kind: grid, min: [1, 0.1], max: [4, 1.5], counts: [1000000000000, 1000000000000]}",
                "counts",
                "would have 1e24 points",
            ),
            (
                "{name: a, kind: grid, min: [1, 0.1], max: [4, 1.5], spacing: 0.0001}",
                "spacing",
                "would have 420044001 points",
            ),
        ];
    for (set, key, want) in cases {
        let text = format!("probes:\n  - {set}\n");
        let t0 = std::time::Instant::now();
        let e = expand_all(&text).unwrap_err();
        assert!(t0.elapsed().as_secs_f64() < 5.0, "{set}: slow");
        assert_eq!(e.field, format!("probes[0].{key}"), "{e}");
        assert_eq!(e.line, Some(2), "{e}");
        assert!(e.message.contains(want), "{set}: {e}");
        assert!(
            e.message.contains("more than the 2 000 000 a set may hold"),
            "{e}"
        );
    }
    // spacings that are not lengths
    for sp in ["0", "-1", ".nan", ".inf", "-.inf"] {
        let text = format!("probes:\n  - {{name: a, kind: bed, x_range: [1, 2], spacing: {sp}}}\n");
        let e = expand_all(&text).unwrap_err();
        assert_eq!(e.field, "probes[0].spacing", "{e}");
        assert!(e.message.contains("must be a positive length"), "{e}");
    }
    // a spacing longer than the range: one point, as before
    let sets =
        expand_all("probes:\n  - {name: a, kind: bed, x_range: [1, 2], spacing: 1e300}\n").unwrap();
    assert_eq!(sets[0].points.len(), 1);
    // an elevation search to z = 1e300: refused, not searched for ever
    let e = expand_all("probes:\n  - {name: a, kind: elevation, x: [1], z_range: [0, 1e300]}\n")
        .unwrap_err();
    assert_eq!(e.field, "probes[0].z_range", "{e}");
    assert!(e.message.contains("would take 2e302 steps a gauge"), "{e}");
    // the estimate is the count spaced() builds
    for (a, b, c, sp) in [
        (0.0, 1.0, None, Some(0.1)),
        (0.0, 1.0, None, Some(0.3)),
        (2.0, 1.0, Some(7), None),
    ] {
        assert_eq!(spaced_len(a, b, c, sp), spaced(a, b, c, sp).len() as f64);
    }
    assert!(spaced(0.0, 1.0, None, Some(5e-324)).is_empty());
    assert!(spaced(0.0, 1.0, Some(usize::MAX), None).is_empty());
}

#[test]
fn crest_and_report_sizes_are_capped() {
    let base = ONE_GAUGE;
    for (extra, field, want) in [
        (
            "crests:\n  - {time: 1, x_range: [1, 2], profile_count: 1000000000000}\n",
            "crests[0].profile_count",
            "1000000000000 points on a profile is too many (at most 10000",
        ),
        (
            "crests:\n  - {time: 1, x_range: [1, 2], bed_count: 18446744073709551615}\n",
            "crests[0].bed_count",
            "too many",
        ),
        (
            "crests:\n  - {time: 1, x_range: [1, 2], spacing: 5e-324}\n",
            "crests[0].spacing",
            "would have infinitely many points",
        ),
        (
            "crests:\n  - {time: 1, x_range: [1, 2], spacing: .inf}\n",
            "crests[0].spacing",
            "must be a positive length",
        ),
        (
            "crests:\n  - {time: .nan, x_range: [1, 2]}\n",
            "crests[0].time",
            "NaN is not a time",
        ),
        (
            "report: {time: 1, x_range: [1, 2], spacing: 1e-300}\n",
            "report.spacing",
            "would have 1.000e300 points",
        ),
        (
            "report: {time: 1, x_range: [1, 2], profile_count: 1000000000000}\n",
            "report.profile_count",
            "too many",
        ),
        (
            "report: {time: 1, x_range: [1, 2], phase_average: {x: 5, count: 1000000000000}}\n",
            "report.phase_average.count",
            "too many",
        ),
        (
            "report: {time: .inf, x_range: [1, 2]}\n",
            "report.time",
            "inf is not a time",
        ),
    ] {
        refused(&format!("{base}{extra}"), field, None, want);
    }
    // against the case: a crest search along 1e300 m at spacing dp
    let text = format!("{base}crests:\n  - {{time: 1, x_range: [0, 1e300]}}\n");
    let lf = parse(&text).unwrap();
    let case = flume_case();
    let src = Source {
        file: Path::new("lines.yaml"),
        text: &text,
    };
    let e = check_sizes(&lf, &case, &src).unwrap_err();
    assert_eq!(e.field, "crests[0].x_range", "{e}");
    assert!(e.message.contains("would have 5e301 points"), "{e}");
    let ok = format!("{base}crests:\n  - {{time: 1, x_range: [0, 10]}}\n");
    check_sizes(&parse(&ok).unwrap(), &case, &src).unwrap();
}

#[test]
fn empty_and_non_finite_times_are_refused_where_they_are_written() {
    // (the key under `times`, its value, what the message says)
    for (key, value, want) in [
        ("list", "[]", "an empty list selects no output time"),
        ("nearest", "[]", "an empty list"),
        ("list", "[1, .nan]", "item 1 is NaN, not a time"),
        ("nearest", "[.inf]", "item 0 is inf, not a time"),
        ("from", ".nan", "NaN is not a time"),
        ("to", "-.inf", "-inf is not a time"),
    ] {
        let text = format!("times: {{{key}: {value}}}\n{ONE_GAUGE}");
        refused(&text, &format!("times.{key}"), Some(1), want);
    }
}

#[test]
fn times_relative_to_the_end_and_steady_windows_parse_and_resolve() {
    for (text, want) in [
        ("16.78", TimeRef::At(16.78)),
        ("3", TimeRef::At(3.0)),
        ("end", TimeRef::FromEnd(0.0)),
        ("end - 0.22", TimeRef::FromEnd(0.22)),
        ("end-9", TimeRef::FromEnd(9.0)),
        ("  end -  1e-1 ", TimeRef::FromEnd(0.1)),
    ] {
        assert_eq!(TimeRef::parse(text), Ok(want), "{text}");
    }
    assert_eq!(TimeRef::FromEnd(0.22).resolve(17.0), 17.0 - 0.22);
    assert_eq!(TimeRef::At(3.0).resolve(17.0), 3.0);
    assert_eq!(TimeRef::FromEnd(0.22).describe(), "end - 0.22");
    assert_eq!(TimeRef::FromEnd(0.0).describe(), "end");
    for bad in [
        "soon",
        "end + 1",
        "end - -1",
        "end * 2",
        "start",
        "end - .inf",
    ] {
        assert!(TimeRef::parse(bad).is_err(), "{bad}");
    }
    assert!(TimeRef::parse("end + 1")
        .unwrap_err()
        .to_string()
        .contains("after the run's end"));
    // in the file: numbers, `end - X` and `steady`, with the error at the field's line
    let text = "probes:
  - {name: g, kind: elevation, x: [1.0]}
waves: {probes: g, window: steady}
crests:
  - {time: end - 0.5, x_range: [0.5, 2]}
  - {time: 4, x_range: [0.5, 2]}
report:
  time: end
  x_range: [0.5, 2]
  window: [2, end - 1]
  phase_average: {x: 1, window: steady}
";
    let lf = parse(text).unwrap();
    assert_eq!(lf.waves.unwrap().window, Some(WindowSpec::Steady));
    assert_eq!(lf.crests[0].time, TimeRef::FromEnd(0.5));
    assert_eq!(lf.crests[1].time, 4.0);
    let r = lf.report.unwrap();
    assert_eq!(r.time, TimeRef::FromEnd(0.0));
    assert_eq!(r.window.unwrap().range(10.0), Some([2.0, 9.0]));
    assert_eq!(r.window.unwrap().describe(), "[2, end - 1]");
    assert_eq!(r.phase_average.unwrap().window, Some(WindowSpec::Steady));
    assert_eq!(WindowSpec::Steady.range(10.0), None);
    let base = ONE_GAUGE;
    for (extra, line, field, want) in [
        (
            "crests:\n  - {time: later, x_range: [1, 2]}\n",
            4,
            "crests[0].time",
            "`end - SECONDS`",
        ),
        (
            "waves:\n  probes: g\n  window: stedy\n",
            5,
            "waves.window",
            "expected `steady`",
        ),
        (
            "waves:\n  probes: g\n  window: [end, end - 2]\n",
            5,
            "waves.window",
            "t_to > t_from",
        ),
        (
            "waves:\n  probes: g\n  window: [3, 1]\n",
            5,
            "waves.window",
            "t_to > t_from",
        ),
        (
            "report:\n  time: end + 2\n  x_range: [1, 2]\n",
            4,
            "report.time",
            "after the run's end",
        ),
        (
            "waves:\n  probes: g\n  reflection: {x: [1, 1, 2]}\n",
            5,
            "waves.reflection.x",
            "three different",
        ),
        (
            "waves:\n  probes: g\n  reflection:\n    x: [1, 1.2, 2]\n    band: [1, 0.5]\n",
            7,
            "waves.reflection.band",
            "0 < f_lo < f_hi",
        ),
    ] {
        refused(&format!("{base}{extra}"), field, Some(line), want);
    }
}

#[test]
fn the_shipped_probes_files_parse() {
    for text in [
        include_str!("../../../../cases/dam_break_lines.yaml"),
        include_str!("../../../../cases/still_tank_lines.yaml"),
    ] {
        let lf = parse(text).unwrap();
        assert!(!lf.probes.is_empty());
        assert!(lf.report.is_none(), "no paddle in these cases: no report");
    }
}

#[test]
fn spacing_includes_the_end_when_it_divides() {
    assert_eq!(spaced(0.0, 1.0, None, Some(0.1)).len(), 11);
    assert_eq!(spaced(0.0, 1.0, None, Some(0.3)).len(), 4);
    assert_eq!(spaced(0.0, 1.0, Some(3), None), vec![0.0, 0.5, 1.0]);
}

const SET_LINES: &str = "probes:\n  - {name: g, kind: elevation, x: [1]}\ncrests:\n  - {time: 16.78, x_range: [0.5, 10.5]}\nreport:\n  time: 16.78\n  x_range: [0.5, 10.5]\n";

/// The probes file `text` with the overrides `sets`.
fn lines_with(text: &str, sets: &[&str]) -> Result<LinesFile, CaseError> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    flume_core::sets::parse_with(Path::new("lines.yaml"), text, &sets)
}

#[test]
fn set_overrides_keys_of_the_probes_file() {
    let lf = lines_with(
        SET_LINES,
        &[
            "report.time=10",
            "crests.0.time=10",
            "plots=false",
            "times.every=2",
        ],
    )
    .unwrap();
    assert_eq!(lf.report.as_ref().unwrap().time, 10.0);
    assert_eq!(lf.crests[0].time, 10.0);
    assert!(!lf.plots);
    assert_eq!(lf.times.every, Some(2));
    // without overrides, the file as it is
    assert_eq!(lines_with(SET_LINES, &[]).unwrap().crests[0].time, 16.78);
}

#[test]
fn set_errors_name_the_key_like_the_files_own() {
    // an unknown key: the nearest valid one, the override named, no line of the file
    let e = lines_with(SET_LINES, &["report.tme=2"]).unwrap_err();
    assert_eq!(e.field, "report.tme", "{e}");
    assert_eq!(e.line, None);
    let m = e.to_string();
    assert!(m.contains("unknown key `tme`; did you mean `time`?"), "{m}");
    assert!(m.contains("(from --set report.tme=2)"), "{m}");
    // a value of the wrong type
    let m = lines_with(SET_LINES, &["crests.0.time=soon"])
        .unwrap_err()
        .to_string();
    assert!(
        m.contains("crests[0].time") && m.contains("--set crests.0.time=soon"),
        "{m}"
    );
    // the file's own typo keeps its line, whatever the overrides
    let bad = SET_LINES.replace("  time: 16.78\n", "  tim: 16.78\n");
    let e = lines_with(&bad, &["crests.0.time=10"]).unwrap_err();
    assert_eq!((e.field.as_str(), e.line), ("report.tim", Some(6)), "{e}");
    // a malformed override
    let m = lines_with(SET_LINES, &["report.time"])
        .unwrap_err()
        .to_string();
    assert!(m.contains("KEY=VALUE"), "{m}");
}

/// Face sets and body-relative points: positions from the body's centre, the normal out of
/// the body, and errors that name the key (an unknown body with the case's bodies listed, a
/// face through the centre, of zero length, without a count, recording other than `p`).
#[test]
fn face_sets_and_points_relative_to_a_body() {
    let text = "probes:\n  - {name: f, kind: face, body: cais, start: [-0.5, -1.0], end: [-0.5, 0.6], count: 16}\n  - {name: q, kind: points, body: cais, points: [[-0.6, 0.0]]}\n";
    let lf = parse(text).unwrap();
    let mut case = flume_case();
    // as case.yaml records it (the fields a later case.yaml adds default)
    let body: flume_core::resolve::ResolvedBody = serde_norway::from_str(
        "{name: cais, first_id: 1, count: 10, area: 2.0, centre: [8.5, 1.0], moment_about: [8.0, 0.0]}",
    )
    .unwrap();
    case.bodies.push(body);
    let src = Source {
        file: Path::new("lines.yaml"),
        text,
    };
    let f = face_geometry(&lf.probes[0], 0, &case, &src).unwrap();
    assert_eq!(f.start, [8.0, 0.0]);
    assert_eq!(f.end, [8.0, 1.6]);
    assert_eq!(f.normal, [-1.0, 0.0]);
    assert!((f.ds - 0.1).abs() < 1e-12 && f.count == 16);
    let sets = expand_sets(&lf, &case, &src).unwrap();
    assert_eq!(sets[0].vars, [Variable::Pressure]);
    assert_eq!(sets[0].points.len(), 16);
    // one h (0.024 m) out of the face by default
    assert!((sets[0].points[0].z - 0.05).abs() < 1e-12);
    assert!((sets[0].points[0].x - (8.0 - case.derived.h)).abs() < 1e-12);
    assert_eq!(sets[0].points[0].label, "z=0.050");
    assert!((sets[1].points[0].x - 7.9).abs() < 1e-12 && sets[1].points[0].z == 1.0);
    let err = |t: &str| -> CaseError {
        let lf = parse(t).unwrap();
        let src = Source {
            file: Path::new("lines.yaml"),
            text: t,
        };
        expand(&lf.probes[0], 0, &case, &lf.interp, &src).unwrap_err()
    };
    let e = err("probes:\n  - name: f\n    kind: face\n    body: wall\n    start: [0, 0]\n    end: [0, 1]\n    count: 2\n");
    assert_eq!(
        (e.line, e.field.as_str()),
        (Some(4), "probes[0].body"),
        "{e}"
    );
    assert!(e.message.contains("its bodies are cais"), "{e}");
    let e = err(
        "probes:\n  - {name: f, kind: face, body: cais, start: [0, -1], end: [0, 1], count: 2}\n",
    );
    assert!(
        e.message.contains("passes through the body's centre"),
        "{e}"
    );
    let e = err("probes:\n  - {name: f, kind: face, body: cais, start: [0.5, 1], end: [0.5, 1], count: 2}\n");
    assert!(e.message.contains("zero length"), "{e}");
    let e = err("probes:\n  - {name: f, kind: face, body: cais, start: [0.5, 1], end: [0.5, 0]}\n");
    assert!(e.message.contains("`count` or `spacing`"), "{e}");
    let e = err("probes:\n  - {name: f, kind: face, body: cais, start: [0.5, 1], end: [0.5, 0], count: 3, variables: [u]}\n");
    assert_eq!(e.field, "probes[0].variables", "{e}");
    let e = err("probes:\n  - {name: f, kind: line, body: cais, start: [0.5, 1], end: [0.5, 0], count: 3}\n");
    assert!(
        e.message.contains("`body` does not apply to a line set"),
        "{e}"
    );
    // the loads section's own checks
    let e = parse("probes: []\nloads:\n  smooth: -1\n").unwrap_err();
    assert_eq!((e.line, e.field.as_str()), (Some(3), "loads.smooth"), "{e}");
    let e = parse("probes: []\nloads: {window: steady}\n").unwrap_err();
    assert_eq!(e.field, "loads.window", "{e}");
    assert!(parse("loads: {window: [end - 2, end], smooth: 0.05}\n").is_ok());
}
