//! Structures and loads end to end (#17): the force of still water on a body that is a tank's
//! end wall, and the overtopping count of a dam break over a low weir.

use crate::harness::run_ok;
use crate::solver::{generate, read_csv};
use flume_core::particles::Kind;
use flume_core::vtk::{read_frame, read_series};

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
    let yaml = r#"
name: wall_force
dp: 0.01
constants: {cfl: 0.2}
run: {tmax: 2.0, tout: 1.0}
gauges:
  interval: 0.01
  moments: [{body: end_wall, about: [0.5, 0.0]}]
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
    let dir = generate(tmp.path(), "wall_force", yaml);
    let case = std::fs::read_to_string(dir.case_file()).unwrap();
    assert!(
        case.contains("name: end_wall") && case.contains("count: 460"),
        "{case}"
    );
    run_ok(
        "solver",
        &[dir.root.to_str().unwrap(), "--quiet", "--device", "cpu"],
        tmp.path(),
    );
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
    println!(
        "wall force: Fx {fx:.3} N/m vs {fx0:.3} ({:+.2} %), M {m:.4} vs {m0:.4} ({:+.2} %)",
        100.0 * (fx / fx0 - 1.0),
        100.0 * (m / m0 - 1.0)
    );
    assert!((fx / fx0 - 1.0).abs() < 0.02, "Fx {fx} vs {fx0}");
    assert!((m / m0 - 1.0).abs() < 0.03, "M {m} vs {m0}");
}

/// A 0.3 m dam break over a 0.1 m weir at x = 0.5-0.55 m into a closed basin: the section at
/// the weir's middle above its crest counts (signed, m / rho each) what ends up behind it, the
/// fluid's volume beyond x = 0.525 m in the last frame, within 2 %; the discharge integrates to
/// the cumulative volume (to the CSV's 8 decimals).
#[test]
fn overtopping_counts_what_lands_behind_the_weir() {
    let tmp = tempfile::tempdir().unwrap();
    let yaml = r#"
name: weir
dp: 0.01
constants: {cfl: 0.2}
run: {tmax: 1.2, tout: 0.6}
gauges:
  interval: 0.005
  overtopping: [{x: 0.525, z_min: 0.1}]
geometry:
  fluid:
    - box: {min: [0.0, 0.0], max: [0.3, 0.3]}
  walls:
    - polyline: [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]
    - box: {min: [0.5, 0.0], max: [0.55, 0.1]}
"#;
    let dir = generate(tmp.path(), "weir", yaml);
    run_ok(
        "solver",
        &[dir.root.to_str().unwrap(), "--quiet", "--device", "cpu"],
        tmp.path(),
    );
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
    assert!(
        (counted / behind - 1.0).abs() < 0.02,
        "{counted} vs {behind}"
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
