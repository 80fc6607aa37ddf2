//! The comparison of runs over report.json fixtures on disk: a current report with its
//! sampled lines and case.yaml, an older report without them (read from an explicit report
//! directory), and a run that does not exist yet. The table's numbers are read back from
//! compare.csv.

use post::compare::{self, CompareSpec, Reference};
use std::path::Path;

/// A report as this version writes it: surface, bed line and crest profile included. The bed
/// line's u falls at every step but one of four (fraction 0.75), its v is 0.01 or -0.01
/// (RMS 0.01, over the scale 0.05: 0.2).
const NEW: &str = r#"{
  "case": "flume", "label": "dp 0.03", "time": 16.8, "dp": 0.03,
  "wave": {"height": 0.2, "period": 1.31},
  "exact_crest": 0.1124, "exact_trough": -0.0876, "exact_length": 2.769,
  "extrema": [
    {"label": "crest1", "crest": true, "x": 2.5, "eta": 0.1},
    {"label": "trough1", "crest": false, "x": 3.9, "eta": -0.09},
    {"label": "crest2", "crest": true, "x": 5.27, "eta": 0.1}],
  "mean_spacing": 2.77,
  "gauges": [{"x": 1.0, "height": 0.195}, {"x": 2.0, "height": 0.18}],
  "generation": 0.9,
  "checks": [
    {"id": "bed_u_monotonic", "pass": false, "items": [{"label": "crest1-trough1", "value": 0.75}]},
    {"id": "v_zero_bed", "pass": true, "items": [{"label": "crest1-trough1", "value": 0.2}]},
    {"id": "p_depth", "pass": true, "items": [{"label": "crest1", "value": 1.0}]},
    {"id": "p_min_surface", "pass": false, "items": []}],
  "settings": {"min_spacing": 0.0, "vel_scale": 0.05},
  "run_info": {"dp": 0.03, "fluid": 1, "boundary": "dbc"},
  "surface": [[1.0, 0.05], [2.0, null], [3.0, -0.08]],
  "sph_lines": {
    "crests": [{"label": "crest1", "x": 2.5, "z": [0.1, 0.7, 1.4], "u": [0.3, 0.4, null],
                "v": [0, 0, 0], "p": [1, 1, 1], "surface": 1.5}],
    "troughs": [],
    "beds": [{"label": "crest1-trough1", "z": 0.05, "x": [2.5, 2.85, 3.2, 3.55, 3.9],
              "u": [0.4, 0.2, 0.25, -0.1, -0.3], "v": [0.01, -0.01, 0.01, -0.01, 0.01],
              "p": [0, 0, 0, 0, 0]}]}
}"#;

/// A report from an older post: no surface, lines or run info; NaNs as null.
const OLD: &str = r#"{
  "case": "flume", "time": 16.7, "dp": 0.04,
  "wave": {"height": 0.2, "period": 1.31},
  "extrema": [{"label": "trough1", "crest": false, "x": 0.81, "eta": -0.1},
              {"label": "crest1", "crest": true, "x": 2.38, "eta": 0.09}],
  "mean_spacing": null,
  "gauges": [{"x": 1.0, "height": 0.199}, {"x": 3.0, "height": 0.167}],
  "generation": 0.81,
  "checks": [
    {"id": "bed_u_monotonic", "pass": true, "items": [{"label": "crest1-trough2", "value": 1.0}]},
    {"id": "v_zero_bed", "pass": true, "items": [{"label": "crest1-trough2", "value": 0.008}]},
    {"id": "trough_u_depth", "pass": false, "items": [{"label": "trough1", "value": 0.8}]}],
  "settings": {"min_spacing": 0.1358, "vel_scale": 0.4796}
}"#;

const CASE_YAML: &str = "format: openflume-resolved-case\nversion: 1\ndp: 0.03\nconstants:\n  alpha: 0.01\n  density_diffusion: none\n  delta: 0.1\n  boundary: dbc\n  slip: wall\ncounts:\n  fluid: 28000\n  fixed: 3800\n  moving: 260\n  total: 32060\n";

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

#[test]
fn compare_reads_reports_on_disk_and_tabulates_them() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    write(&d.join("out/dp003/case.yaml"), CASE_YAML);
    write(&d.join("out/dp003/post/report/report.json"), NEW);
    write(&d.join("old_post/report/report.json"), OLD);
    let specs = [
        CompareSpec {
            dir: Some("out/dp003".into()),
            report: None,
            label: "dp 0.03".into(),
        },
        CompareSpec {
            dir: None,
            report: Some("old_post/report".into()),
            label: "dp 0.04".into(),
        },
        CompareSpec {
            dir: Some("out/dp002".into()),
            report: None,
            label: "dp 0.02".into(),
        },
    ];
    let runs: Vec<compare::Run> = specs
        .iter()
        .map(|s| compare::load(s, d, "cases/lines.yaml"))
        .collect();
    assert!(runs[0].data.is_ok() && runs[1].data.is_ok());
    // case.yaml beats the report's run_info; without a directory, nothing is known
    let info = runs[0].info.as_ref().unwrap();
    assert_eq!((info.fluid, info.total), (Some(28000), Some(32060)));
    assert!(runs[1].info.is_none());
    let reference = Reference {
        crest: 0.1124,
        trough: -0.0876,
        height: 0.2,
        ..Default::default()
    };
    let c = compare::compare(&runs, &reference);
    let out = d.join("report");
    let (md, files) = compare::write(
        &out,
        &c,
        true,
        "5. Runs compared",
        &post::csv_out::CsvStyle::default(),
    )
    .unwrap();

    // the table, read back from compare.csv
    let csv = files.iter().find(|f| f.ends_with("compare.csv")).unwrap();
    let mut rd = csv::Reader::from_path(csv).unwrap();
    let header: Vec<String> = rd.headers().unwrap().iter().map(str::to_string).collect();
    let rows: Vec<Vec<String>> = rd
        .records()
        .map(|r| r.unwrap().iter().map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 3);
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column `{name}` in {header:?}"))
    };
    let cell = |r: usize, name: &str| rows[r][col(name)].clone();
    let num = |r: usize, name: &str| cell(r, name).parse::<f64>().unwrap();
    // every gauge of every run: 1, 2 and 3 m
    assert_eq!(
        [col("H x=1 [m]"), col("H x=2 [m]"), col("H x=3 [m]")],
        [12, 13, 14]
    );
    // the current report: its own samples
    assert_eq!(cell(0, "found"), "true");
    assert_eq!(cell(0, "fluid particles"), "28000");
    assert_eq!(cell(0, "settings"), "dbc; diffusion none; alpha 0.01");
    assert_eq!(cell(0, "crests x [m]"), "2.5 5.27");
    assert_eq!(cell(0, "troughs x [m]"), "3.9");
    assert_eq!(num(0, "H x=2 [m]"), 0.18);
    assert_eq!(cell(0, "H x=3 [m]"), "");
    assert_eq!(
        (cell(0, "checks passed"), cell(0, "checks applicable")),
        ("2".into(), "3".into())
    );
    assert_eq!(num(0, "bed u fraction decreasing [-]"), 0.75);
    assert!((num(0, "bed RMS w / ((H/2) omega) [-]") - 0.2).abs() < 1e-6);
    assert_eq!(cell(0, "bed numbers from"), "samples");
    // the older report: the bed numbers from its checks, dp from the report itself
    assert_eq!(cell(1, "dp [m]"), "0.04");
    assert_eq!(cell(1, "time [s]"), "16.7");
    assert_eq!(cell(1, "mean spacing [m]"), "");
    assert_eq!(num(1, "generation H / H_target [-]"), 0.81);
    assert_eq!(num(1, "H x=3 [m]"), 0.167);
    assert_eq!(cell(1, "H x=2 [m]"), "");
    assert_eq!(num(1, "bed u fraction decreasing [-]"), 1.0);
    assert_eq!(num(1, "bed RMS w / ((H/2) omega) [-]"), 0.008);
    assert_eq!(cell(1, "bed numbers from"), "checks");
    assert_eq!(
        (cell(1, "checks passed"), cell(1, "checks applicable")),
        ("2".into(), "3".into())
    );
    // the missing run: listed, with how to make it
    assert_eq!(cell(2, "found"), "false");
    assert!(cell(2, "missing").contains("gencase"), "{:?}", rows[2]);

    // the markdown: the found runs as columns, the missing one as a line, the old one's gaps
    for want in [
        "| | dp 0.03 | dp 0.04 |",
        "| Constantin's checks passed | 2/3 | 2/3 |",
        "- `dp 0.02`: missing: no case directory",
    ] {
        assert!(md.contains(want), "{want}: {md}");
    }
    assert!(md.contains("`dp 0.04`: its report") && md.contains("lacks the sampled surface"));
    // the plots: the old run has no surface, bed line or profile, but has gauges
    for stem in [
        "compare_surface",
        "compare_height",
        "compare_bed_u",
        "compare_bed_v",
        "compare_crest_u",
    ] {
        assert!(out.join(format!("plots/{stem}.png")).is_file(), "{stem}");
        assert!(md.contains(&format!("(plots/{stem}.png)")), "{stem}");
        let svg = std::fs::read_to_string(out.join(format!("plots/{stem}.svg"))).unwrap();
        assert!(svg.contains("dp 0.03"), "{stem}");
        assert_eq!(svg.contains("dp 0.04"), stem == "compare_height", "{stem}");
    }
}
