//! An irregular sea end to end (docs/physics.md §8.6.3, §9.4): a JONSWAP signal from the piston
//! in a small flume that ends in a damping zone, the gauge's spectrum from `post` against the
//! paddle's target wave at the same gauge (its linear elevation over the same window, through
//! the same Welch analysis: post's `target Hm0`).

use crate::cases::walled_flume;
use crate::harness::{assert_near, run_ok};

/// Hs = 0.075 m, Tp = 1.2 s, gamma 3.3 on d = 0.3 m (kd = 1.0 at the peak), dp = 0.02 m (Hs =
/// 3.75 dp), Fourtakas density diffusion; the flume 3.5 m long with a damping zone over its
/// last 1.5 m; a gauge at x = 1.2 m, analysed over t = 4-12 s (after the ramp and the peak's
/// travel): the measured Hm0 within 10 % of the target's, and the peak period within 15 % (the
/// spectrum's resolution over a 3.2 s segment is 0.3 Hz, a third of the peak frequency).
/// Measured: Hm0 -9.1 % (without diffusion -11.4 %; at dp 0.025 -13.4 %): the flume's
/// generation shortfall at coarse dp (docs/results/README.md), not the signal, which reproduces
/// the target within 1 % (core's host test).
#[test]
fn an_irregular_sea_has_the_target_hm0_at_a_gauge() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("sea.yaml");
    let yaml = walled_flume(
        "sea",
        "constants: {cfl: 0.2, alpha: 0.01, density_diffusion: fourtakas}\nrun: {tmax: 12.0, tout: 0.05}\n",
        0.3,
        3.5,
        "{kind: irregular, hs: 0.075, tp: 1.2, gamma: 3.3, components: 100, seed: 3, duration: 60.0}",
    ) + "damping: {x: [2.0, 3.5], strength: 10.0}\n";
    std::fs::write(&file, yaml).unwrap();
    let lines = tmp.path().join("lines.yaml");
    std::fs::write(
        &lines,
        "
probes:
  - name: gauge
    kind: elevation
    x: [1.2]
waves:
  probes: gauge
  window: [4, end]
  crossing: down
",
    )
    .unwrap();
    let out = crate::solver::solve_file_on_cpu(tmp.path(), &file, "sea").root;
    let o = out.to_str().unwrap();
    run_ok(
        "post",
        &[lines.to_str().unwrap(), "--case", o, "--no-plots"],
        tmp.path(),
    );
    let path = out.join("post/waves_spectra.csv");
    let mut r = csv::Reader::from_path(&path).unwrap();
    let h: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let row: Vec<String> = r
        .records()
        .next()
        .expect("a row for the gauge")
        .unwrap()
        .iter()
        .map(String::from)
        .collect();
    let col = |name: &str| -> f64 {
        let k = h
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name} in {h:?}"));
        row[k]
            .parse()
            .unwrap_or_else(|_| panic!("{name}: {}", row[k]))
    };
    let (hm0, tp) = (col("Hm0 [m]"), col("Tp [s]"));
    let (target_hm0, target_tp) = (col("target Hm0 [m]"), col("target Tp [s]"));
    assert_near(
        "irregular sea at x = 1.2 m, 4-12 s: Hm0 [m] vs the target's",
        hm0,
        target_hm0,
        0.1,
    );
    assert_near("irregular sea: Tp [s] vs the target's", tp, target_tp, 0.15);
}
