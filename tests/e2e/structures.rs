//! Structures and loads end to end (#17): the force of still water on a body that is a tank's
//! end wall, and the overtopping count of a dam break over a low weir.

use crate::harness::{assert_near, run_ok};
use crate::solver::{generate, read_csv, solve_quiet};
use flume_core::particles::Kind;
use flume_core::vtk::{read_frame, read_series};

/// The head of a small case at dp 0.01 and CFL 0.2: its name, the run to `tmax` with frames
/// every `tout` and gauges every `interval` [s]; the gauges' lists and the geometry follow.
fn small_case(name: &str, tmax: f64, tout: f64, interval: f64) -> String {
    format!(
        "\nname: {name}\ndp: 0.01\nconstants: {{cfl: 0.2}}\nrun: {{tmax: {tmax}, tout: {tout}}}\ngauges:\n  interval: {interval}\n"
    )
}

/// Still water 0.2 m deep against a body that closes the tank on the right (its box reaches
/// below the bed, so it carries the whole corner: the bed polyline ends at its face). DBC (the
/// default: the pair forces balance the water's weight either way, and DBC is the cheaper), rows
/// compressed to hydrostatic equilibrium so the run starts settled. Over 1.5-2 s the mean
/// horizontal force is rho g d^2 / 2 = 196.2 N/m within 2 % (measured: -0.1 %), and the moment
/// about the bed under the face is -rho g d^3 / 6 within 3 %. Without the body's part below the
/// bed (the bed carrying the corner) it measured 3.6 % low.
#[test]
fn still_water_pushes_on_a_wall_body_with_rho_g_d2_over_2() {
    let tmp = tempfile::tempdir().unwrap();
    let yaml = small_case("wall_force", 2.0, 1.0, 0.01)
        + r#"  moments: [{body: end_wall, about: [0.5, 0.0]}]
geometry:
  fluid:
    - box: {min: [0.0, 0.0], max: [0.5, 0.2]}
      rows: hydrostatic
  walls:
    - polyline: [[0.0, 0.4], [0.0, 0.0], [0.5, 0.0]]
  bodies:
    - name: end_wall
      box: {min: [0.5, -0.06], max: [0.6, 0.4]}
"#;
    let dir = generate(tmp.path(), "wall_force", &yaml);
    let case = std::fs::read_to_string(dir.case_file()).unwrap();
    assert!(
        case.contains("name: end_wall") && case.contains("count: 460"),
        "{case}"
    );
    solve_quiet(&dir, "cpu", tmp.path());
    let (h, rows) = read_csv(&dir.gauges_dir().join("forces.csv"));
    assert_eq!(
        h,
        [
            "time [s]",
            "Fx end_wall [N/m]",
            "Fz end_wall [N/m]",
            "M end_wall about (x=0.5 z=0) m [N m/m]"
        ]
    );
    let window: Vec<&Vec<f64>> = rows.iter().filter(|r| r[0] >= 1.5).collect();
    let mean = |k: usize| window.iter().map(|r| r[k]).sum::<f64>() / window.len() as f64;
    let (rho, g, d) = (1000.0, 9.81, 0.2);
    let (fx, m) = (mean(1), mean(3));
    let (fx0, m0) = (rho * g * d * d / 2.0, -rho * g * d * d * d / 6.0);
    assert_near("wall force: Fx [N/m] vs rho g d^2 / 2", fx, fx0, 0.02);
    assert_near("wall force: M [N m/m] vs -rho g d^3 / 6", m, m0, 0.03);
}

/// A 0.3 m dam break over a 0.1 m weir at x = 0.5-0.55 m into a closed basin: the section at
/// the weir's middle above its crest counts (signed, m / rho each) what ends up behind it, the
/// fluid's volume beyond x = 0.525 m in the last frame, within 2 %; the discharge integrates to
/// the cumulative volume (to the CSV's 8 decimals).
#[test]
fn overtopping_counts_what_lands_behind_the_weir() {
    let tmp = tempfile::tempdir().unwrap();
    let yaml = small_case("weir", 1.2, 0.6, 0.005)
        + r#"  overtopping: [{x: 0.525, z_min: 0.1}]
geometry:
  fluid:
    - box: {min: [0.0, 0.0], max: [0.3, 0.3]}
  walls:
    - polyline: [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]
    - box: {min: [0.5, 0.0], max: [0.55, 0.1]}
"#;
    let dir = generate(tmp.path(), "weir", &yaml);
    solve_quiet(&dir, "cpu", tmp.path());
    let (h, rows) = read_csv(&dir.gauges_dir().join("overtopping.csv"));
    assert_eq!(
        h,
        [
            "time [s]",
            "q at x=0.525 m above z=0.1 m [m^2/s]",
            "V at x=0.525 m above z=0.1 m [m^3/m]"
        ]
    );
    assert!(rows[0][1].is_nan() && rows[0][2] == 0.0);
    let counted = rows.last().unwrap()[2];
    let integral: f64 = rows.windows(2).map(|w| w[1][1] * (w[1][0] - w[0][0])).sum();
    assert!(
        (integral - counted).abs() < 1e-5 * counted.abs(),
        "{integral} vs {counted}"
    );
    let series = read_series(&dir.series()).unwrap();
    let last = series.last().unwrap();
    let frame = read_frame(&dir.frames_dir().join(&last.name)).unwrap();
    let s = &frame.particles;
    let mass = 1000.0 * 0.01 * 0.01;
    let behind: f64 = (0..s.len())
        .filter(|&i| s.kind[i] == Kind::Fluid && s.pos[i][0] >= 0.525)
        .map(|i| mass / s.rho[i] as f64)
        .sum();
    println!(
        "overtopping: counted {counted:.6} m^3/m, behind the section at {} s {behind:.6} ({:+.2} %)",
        last.time,
        100.0 * (counted / behind - 1.0)
    );
    assert!(behind > 0.01, "little water went over: {behind}");
    assert_near(
        "counted [m^3/m] vs behind the section",
        counted,
        behind,
        0.02,
    );
}

/// The shipped structure cases generate: the caisson with its body and moment point, the dike
/// with its overtopping section.
#[test]
fn the_caisson_and_overtopping_cases_generate() {
    let tmp = tempfile::tempdir().unwrap();
    for (case, expect) in [
        ("caisson", ["name: caisson", "moment_about:"]),
        ("overtopping", ["overtopping:", "z_min: 0.6667"]),
    ] {
        let out = tmp.path().join(case);
        let file = crate::harness::repo().join(format!("cases/{case}.yaml"));
        let stdout = run_ok(
            "gencase",
            &[file.to_str().unwrap(), "--out", out.to_str().unwrap()],
            tmp.path(),
        );
        let text = std::fs::read_to_string(out.join("case.yaml")).unwrap();
        for e in expect {
            assert!(text.contains(e), "{case}: no `{e}` in case.yaml");
        }
        if case == "caisson" {
            assert!(
                stdout.contains("body `caisson`: 5000 particles"),
                "{stdout}"
            );
        }
    }
}

/// loads.csv (post's load analysis): the value of `statistic` (a row's label starts with it)
/// in the column headed `column`.
fn loads_stat(path: &std::path::Path, column: &str, statistic: &str) -> f64 {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let k = header
        .iter()
        .position(|h| h == column)
        .unwrap_or_else(|| panic!("no column `{column}` in {header:?}"));
    for rec in r.records() {
        let rec = rec.unwrap();
        if rec[0].starts_with(statistic) {
            return rec[k].parse().unwrap_or(f64::NAN);
        }
    }
    panic!("no row `{statistic}` in {}", path.display())
}

/// Regular waves (T = 1.2 s on d = 0.2 m, kd = 0.825) from a piston against a vertical wall
/// (a body on the bed) three quarters of a wavelength away, so the paddle stands at a node of
/// the standing wave the wall reflects: dp = 0.01 m, 20 particles over the depth. Over the
/// last three periods:
/// - the wave force's amplitude from the loads pass (post's loads.csv, half the mean
///   peak-to-trough range, after a 0.1 s moving average) within 15 % of Sainflou's estimate
///   for the incident height measured at the wall (half the standing wave's mean range at a
///   gauge 3.5 dp off the face, corrected to the face by 1 / cos(k 3.5 dp));
/// - the pressure sensors on the wall's face (a face set, 60 sensors on z = 0 to 0.3 m, one h
///   out of the face) integrated by post: their mean force and amplitude within 5 % of the
///   loads pass's.
///
/// The paddle's nominal height is 0.05 m; the standing wave it builds is smaller (H_i about
/// 0.018 m at the wall): twice the height (H_i 0.056 m, 2 H_i / d = 0.56) made the clapotis
/// steep and irregular and the force amplitude half Sainflou's.
#[test]
fn regular_waves_load_a_wall_as_sainflou_says() {
    let tmp = tempfile::tempdir().unwrap();
    let (d, period, hp, dp) = (0.2, 1.2, 0.05, 0.01);
    let k = flume_core::waves::wavenumber(2.0 * std::f64::consts::PI / period, d, 9.81);
    let l = 2.0 * std::f64::consts::PI / k;
    let xw = (0.75 * l / dp).round() * dp;
    let yaml = format!(
        "
name: wall_waves
dp: {dp}
constants: {{cfl: 0.2, density_diffusion: fourtakas}}
run: {{tmax: 7.2, tout: 0.02}}
gauges: {{interval: 0.01, elevation: [{xg}]}}
flume:
  depth: {d}
  flat_length: {xe}
  beach: {{slope: 0.1, length: 0}}
  paddle:
    height: 0.4
    wave: {{height: {hp}, period: {period}, order: 1, ramp_periods: 2}}
  bodies:
    - name: wall
      box: {{min: [{xw}, 0.0], max: [{xe}, 0.4]}}
",
        xg = xw - 0.035,
        xe = xw + 0.1,
    );
    let dir = generate(tmp.path(), "wall_waves", &yaml);
    let solve_s = solve_quiet(&dir, "cpu", tmp.path());
    let case = flume_core::ResolvedCase::load(&dir.case_file()).unwrap();
    let h = case.derived.h;
    let lines = tmp.path().join("wall_lines.yaml");
    std::fs::write(
        &lines,
        "
case: out/wall_waves
plots: false
paraview: false
probes:
  - {name: wall_p, kind: face, body: wall, start: [-0.05, -0.2], end: [-0.05, 0.1], count: 60}
loads: {window: [end - 3.6, end], smooth: 0.1}
",
    )
    .unwrap();
    run_ok("post", &["wall_lines.yaml"], tmp.path());
    let loads = dir.root.join("post/loads.csv");
    let stat = |col: &str, s: &str| loads_stat(&loads, col, s);
    let (amp, mean) = (
        stat("Fx wall [N/m]", "amplitude"),
        stat("Fx wall [N/m]", "mean"),
    );
    let (famp, fmean) = (
        stat("Fx face wall_p [N/m]", "amplitude"),
        stat("Fx face wall_p [N/m]", "mean"),
    );
    // the incident height: half the standing wave's range at the gauge, moved to the face
    let (_, rows) = read_csv(&dir.gauges_dir().join("elevation.csv"));
    let eta = post::loads::Signal {
        body: "gauge".into(),
        component: "eta".into(),
        unit: "m".into(),
        times: rows.iter().map(|r| r[0]).collect(),
        values: rows.iter().map(|r| r[1]).collect(),
    };
    let end = rows.last().unwrap()[0];
    let e = post::loads::analyse(eta, Some([end - 3.6, end]), 0.0);
    let hi = e.stats.amplitude / (k * (xw - (xw - 0.035))).cos();
    let s = post::loads::Sainflou::new(hi, period, d, 1000.0, 9.81);
    println!(
        "wall waves (dp {dp}, h {h:.4}, wall at {xw} m, {:.0} s solver): H_i at the wall {hi:.4} m ({} waves, mean level {:+.4} m); \
         Fx amplitude {amp:.2} N/m vs Sainflou {:.2} ({:+.1} %; crest {:.2}, trough {:.2}; linear {:.2}, {:+.1} %); \
         face integral: mean {fmean:.2} vs loads {mean:.2} ({:+.2} %), amplitude {famp:.2} vs {amp:.2} ({:+.2} %)",
        solve_s,
        e.stats.waves,
        e.stats.mean,
        s.amplitude(),
        100.0 * (amp / s.amplitude() - 1.0),
        s.crest,
        s.trough,
        s.linear,
        100.0 * (amp / s.linear - 1.0),
        100.0 * (fmean / mean - 1.0),
        100.0 * (famp / amp - 1.0),
    );
    assert!(e.stats.waves >= 2, "the standing wave: {:?}", e.stats);
    assert_near("Fx amplitude [N/m] vs Sainflou", amp, s.amplitude(), 0.15);
    assert_near("face integral's mean vs the loads'", fmean, mean, 0.05);
    assert_near("face integral's amplitude vs the loads'", famp, amp, 0.05);
}
