use super::write::table;
use super::*;
use crate::checks::{Field, Flow};
use crate::probes::WaveSpec;

fn bed(label: &str, x: &[f64], u: &[f64], v: &[f64]) -> BedLine {
    BedLine {
        label: label.into(),
        z: 0.07,
        x: x.to_vec(),
        flow: Flow {
            u: u.to_vec(),
            v: v.to_vec(),
            p: vec![0.0; x.len()],
        },
    }
}

fn run(label: &str, d: Result<ReportJson, MissingReport>) -> Run {
    Run {
        label: label.into(),
        dir: None,
        report: PathBuf::from(format!("{label}/report.json")),
        data: d,
        info: None,
    }
}

fn report(beds: Vec<BedLine>) -> ReportJson {
    ReportJson {
        case: "flume".into(),
        time: 16.8,
        dp: 0.04,
        wave: Some(WaveSpec {
            height: 0.2,
            period: 1.31,
        }),
        settings: Some(serde_json::from_str(r#"{"min_spacing": 0.0, "vel_scale": 0.1}"#).unwrap()),
        surface: Some(vec![(1.0, 0.1), (2.0, -0.1)]),
        sph_lines: Some(Field {
            crests: vec![Profile {
                label: "crest1".into(),
                x: 2.4,
                z: vec![0.1, 0.5, 1.0],
                flow: Flow {
                    u: vec![0.3, 0.4, 0.6],
                    ..Default::default()
                },
                ..Default::default()
            }],
            beds,
            ..Default::default()
        }),
        ..Default::default()
    }
}

#[test]
fn normalised_crest_to_trough_coordinate() {
    assert_eq!(
        normalised(&[2.0, 2.5, 3.0, 3.5]),
        [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]
    );
    // crests apart, the same shape: the same coordinates
    let a = normalised(&[2.38, 2.78, 3.18]);
    let b = normalised(&[2.50, 2.90, 3.30]);
    for (p, q) in a.iter().zip(&b) {
        assert!((p - q).abs() < 1e-12);
    }
    assert!(normalised(&[]).is_empty());
    assert!(normalised(&[1.0])[0].is_nan());
}

#[test]
fn known_bed_fractions_and_rms_come_out_in_the_table() {
    let x = [0.0, 0.1, 0.2, 0.3, 0.4];
    // u decreasing at every step; v = 0.01 everywhere: RMS / 0.1 = 0.1
    let a = bed(
        "crest1-trough1",
        &x,
        &[0.5, 0.3, 0.1, -0.1, -0.3],
        &[0.01; 5],
    );
    // one rise in four steps: 0.75; v alternating +-0.02: 0.2
    let b = bed(
        "crest1-trough2",
        &x,
        &[0.5, 0.3, 0.35, 0.0, -0.2],
        &[0.02, -0.02, 0.02, -0.02, 0.02],
    );
    let c = compare(
        &[
            run("dp 0.03", Ok(report(vec![a]))),
            run("dp 0.04", Ok(report(vec![b]))),
        ],
        &Reference::default(),
    );
    assert_eq!(c.rows.len(), 2);
    let (r0, r1) = (&c.rows[0], &c.rows[1]);
    assert_eq!(r0.bed_u_fraction, Some(1.0));
    assert!((r0.bed_v_rms.unwrap() - 0.1).abs() < 1e-12);
    assert_eq!(r1.bed_u_fraction, Some(0.75));
    assert!((r1.bed_v_rms.unwrap() - 0.2).abs() < 1e-12);
    assert_eq!(r1.bed_line.as_deref(), Some("crest1-trough2"));
    assert_eq!(r1.bed_from.as_deref(), Some("samples"));
    let t = table(&c);
    for want in [
        "| dp 0.03 | dp 0.04 |",
        "| 1.0000 (crest1-trough1) | 0.7500 (crest1-trough2) |",
        "| bed line: RMS(w) / ((H/2) omega) | 0.1000 | 0.2000 |",
    ] {
        assert!(t.contains(want), "{want}: {t}");
    }
    // the curves are on the crest-to-trough coordinate
    assert_eq!(c.curves[1].bed_u[2], (0.5, 0.35));
    assert!(c.notes.is_empty(), "{:?}", c.notes);
}

#[test]
fn phase_averaged_bed_numbers_are_read_from_the_report() {
    let text = r#"{"case": "flume", "time": 17.0,
            "phase_average": {"x": 5.0, "frames": 76, "checks": [
              {"id": "crest_u_depth", "pass": true, "items": [{"label": "crest (phase-averaged)", "value": 1.0}]},
              {"id": "bed_u_monotonic", "pass": false, "items": [{"label": "crest-trough (phase-averaged)", "value": 0.875}]},
              {"id": "v_zero_bed", "pass": true, "items": [{"label": "crest-trough (phase-averaged)", "value": 0.0123}]}]}}"#;
    let with = ReportJson::parse(text).unwrap();
    let without = ReportJson::parse(r#"{"case": "flume", "time": 17.0}"#).unwrap();
    let c = compare(
        &[run("mdbc", Ok(with)), run("old", Ok(without))],
        &Reference::default(),
    );
    let (r0, r1) = (&c.rows[0], &c.rows[1]);
    assert_eq!(r0.pa_bed_u_fraction, Some(0.875));
    assert_eq!(r0.pa_bed_v_rms, Some(0.0123));
    assert_eq!(r0.pa_x, Some(5.0));
    assert_eq!((r1.pa_bed_u_fraction, r1.pa_bed_v_rms), (None, None));
    let t = table(&c);
    assert!(
        t.contains(
            "| phase-averaged bed u, crest to trough: fraction decreasing | 0.8750 (x = 5 m) | – |"
        ),
        "{t}"
    );
    assert!(
        t.contains("| phase-averaged bed line: RMS(w) / ((H/2) omega) | 0.0123 | – |"),
        "{t}"
    );
}

#[test]
fn a_missing_run_is_listed_as_missing() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = CompareSpec {
        dir: Some("out/flume_dp002".into()),
        report: None,
        label: "dp 0.02".into(),
    };
    let r = load(&spec, tmp.path(), "cases/lines.yaml");
    let m = r.data.as_ref().unwrap_err().to_string();
    assert!(
            m.starts_with("no case directory out/flume_dp002: make it with `gencase CASE.yaml --dp DP --out out/flume_dp002`"),
            "{m}"
        );
    assert!(
        m.contains("`post cases/lines.yaml --case out/flume_dp002`"),
        "{m}"
    );
    // a case directory without a report: how to write one
    std::fs::create_dir_all(tmp.path().join("out/flume_dp002")).unwrap();
    let r2 = load(&spec, tmp.path(), "cases/lines.yaml");
    let m2 = r2.data.as_ref().unwrap_err().to_string();
    assert!(
        m2.contains("no report") && m2.contains("post/report/report.json"),
        "{m2}"
    );
    let c = compare(
        &[run("dp 0.03", Ok(report(vec![]))), r],
        &Reference::default(),
    );
    assert_eq!(c.rows.len(), 2);
    assert!(!c.rows[1].found);
    assert_eq!(c.curves.len(), 1);
    assert!(c
        .notes
        .iter()
        .any(|n| n.starts_with("`dp 0.02` is missing")));
    let (md, files) = write(
        tmp.path(),
        &c,
        false,
        "5. Runs compared",
        &crate::csv_out::CsvStyle::default(),
    )
    .unwrap();
    assert!(md.contains("1 of 2 runs found"), "{md}");
    assert!(
        md.contains("- `dp 0.02`: missing: no case directory"),
        "{md}"
    );
    assert!(!md.contains("| dp 0.02 |"), "{md}");
    let csv = std::fs::read_to_string(&files[0]).unwrap();
    assert_eq!(csv.lines().count(), 3);
    assert!(
        csv.lines().nth(2).unwrap().starts_with("dp 0.02,false,"),
        "{csv}"
    );
    // the same table with `;`, a decimal comma and a dry text: parsed back by the csv crate
    let style = crate::csv_out::CsvStyle {
        separator: b';',
        decimal_comma: true,
        dry: "NA".into(),
        ..Default::default()
    };
    let (_, files) = write(tmp.path(), &c, false, "5. Runs compared", &style).unwrap();
    let mut rd = csv::ReaderBuilder::new()
        .delimiter(b';')
        .from_path(&files[0])
        .unwrap();
    let width = rd.headers().unwrap().len();
    assert!(width > 5);
    let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 2);
    let first: Vec<&str> = rows[0].iter().collect();
    assert_eq!(first.len(), width);
    assert!(first.iter().all(|c| !c.is_empty()), "{first:?}");
    assert!(first.contains(&"NA"), "{first:?}");
    assert!(first.iter().any(|c| c.contains(',')), "{first:?}");
    assert!(first
        .iter()
        .all(|c| !(c.contains('.') && c.parse::<f64>().is_ok())));
}

#[test]
fn old_reports_are_read_tolerantly() {
    // no surface, no bed line samples, NaNs as null, unknown keys: the bed numbers from
    // the checks, the rest skipped and said so
    let json = r#"{"case": "flume", "time": 16.8, "dp": 0.04, "mean_spacing": null,
            "wave": {"height": 0.2, "period": 1.31}, "something_new": [1, 2],
            "extrema": [{"label": "trough1", "crest": false, "x": 0.81, "eta": -0.1},
                        {"label": "crest1", "crest": true, "x": 2.38, "eta": 0.09}],
            "gauges": [{"x": 1.0, "height": 0.199, "waves": 8}, {"x": 2.0, "height": null}],
            "generation": 0.81,
            "checks": [
              {"id": "bed_u_monotonic", "pass": true, "items": [{"label": "crest1-trough2", "value": 1.0}]},
              {"id": "v_zero_bed", "pass": true, "items": [{"label": "crest1-trough2", "value": 0.008}]},
              {"id": "p_min_surface", "pass": false, "items": []}]}"#;
    let d = ReportJson::parse(json).unwrap();
    assert!(d.mean_spacing.is_nan() && d.surface.is_none() && d.sph_lines.is_none());
    let c = compare(&[run("old", Ok(d))], &Reference::default());
    let r = &c.rows[0];
    assert_eq!(
        (r.crests.clone(), r.troughs.clone()),
        (vec![2.38], vec![0.81])
    );
    // the gauge with no H (no steady window) is left out
    assert_eq!(
        (c.gauge_x.clone(), r.heights.clone()),
        (vec![1.0], vec![Some(0.199)])
    );
    assert_eq!((r.checks_passed, r.checks_applicable), (Some(2), Some(2)));
    assert_eq!(r.bed_u_fraction, Some(1.0));
    assert_eq!(r.bed_v_rms, Some(0.008));
    assert_eq!(r.bed_from.as_deref(), Some("checks"));
    assert_eq!(r.mean_spacing, None);
    assert!(
        c.notes[0].contains("lacks the sampled surface, the bed line's and the profiles' samples")
            && c.notes[0].contains("taken from its checks"),
        "{:?}",
        c.notes
    );
    assert!(ReportJson::parse("[1, 2]").is_err());
}

#[test]
fn case_info_from_a_resolved_case() {
    let yaml = "dp: 0.03\nconstants:\n  alpha: 0.01\n  density_diffusion: fourtakas\n  delta: 0.1\n  boundary: mdbc\n  slip: no_slip\n  a_new_key: 3\ncounts: {fluid: 28000, fixed: 10, moving: 2, total: 28012}\n";
    let v: serde_norway::Value = serde_norway::from_str(yaml).unwrap();
    let i = CaseInfo::from_case(&serde_json::to_value(v).unwrap());
    assert_eq!(i.dp, Some(0.03));
    assert_eq!(i.fluid, Some(28000));
    assert_eq!(
        i.settings(),
        "mdbc (slip no_slip); diffusion fourtakas (delta 0.1); alpha 0.01"
    );
    let i = CaseInfo::from_case(
        &serde_json::json!({"constants": {"boundary": "dbc", "density_diffusion": "none", "delta": 0.1}}),
    );
    assert_eq!(i.settings(), "dbc; diffusion none");
    assert_eq!(CaseInfo::default().settings(), "");
}
