//! Active absorption at the piston end to end (docs/physics.md §8.8): a solitary wave made by
//! Goring's piston runs to an end wall, comes back reflected, and meets the absorbing paddle.
//! A paddle that only follows its law sends it out again nearly whole (measured: the
//! re-reflected crest 0.92 of the reflected one at x = 1.5 m, docs/results/README.md); the
//! absorbing paddle takes it out.

use crate::cases::walled_flume;
use crate::harness::assert_near;
use crate::solver::read_csv;
use flume_core::layout::CaseDir;

/// The highest elevation (time, value) of gauge column `c` over t in `window`.
fn crest_in(rows: &[Vec<f64>], c: usize, window: [f64; 2]) -> (f64, f64) {
    rows.iter()
        .filter(|r| (window[0]..=window[1]).contains(&r[0]) && r[c].is_finite())
        .map(|r| (r[0], r[c]))
        .fold((f64::NAN, f64::MIN), |b, p| if p.1 > b.1 { p } else { b })
}

/// H/d = 0.2 (H = 0.06 m on d = 0.3 m, dp = 0.02 m), the end wall 4 m from the paddle, a gauge
/// at x = 1.5 m: the wave passes it going out (about 2.4 s), comes back from the wall (about
/// 5.1 s) and, where the paddle reflects it, goes out again (about 6.4 s). With absorption the
/// third crest is below a tenth of the second (the paddle's reflection coefficient Kr < 0.1),
/// while the first keeps the target height within 10 % (the absorbing paddle still makes its
/// wave) and the second is at least 80 % of it (the wall did reflect it).
#[test]
fn the_absorbing_paddle_takes_out_the_reflected_wave() {
    let tmp = tempfile::tempdir().unwrap();
    let (d, h, xg): (f64, f64, f64) = (0.3, 0.06, 1.5);
    let file = tmp.path().join("awas.yaml");
    let settings = format!("constants: {{cfl: 0.2, alpha: 0.01}}\nrun: {{tmax: 8.2, tout: 2.0}}\ngauges: {{interval: 0.01, elevation: [{xg}]}}\n");
    let wave = format!("{{kind: solitary, height: {h}}}");
    let yaml = walled_flume("awas", &settings, d, 4.0, &wave) + "    absorption: {}\n";
    std::fs::write(&file, yaml).unwrap();
    let out = crate::solver::solve_file_on_cpu(tmp.path(), &file, "awas").root;
    let (_, rows) = read_csv(&CaseDir::new(&out).gauges_dir().join("elevation.csv"));
    let c = (9.81 * (d + h)).sqrt();
    // the crest's times at the gauge: out, back from the wall, out again
    let (t1, e1) = crest_in(&rows, 1, [0.0, 3.5]);
    let t2 = t1 + 2.0 * (4.0 - xg) / c;
    let (t2m, e2) = crest_in(&rows, 1, [t2 - 0.6, t2 + 0.6]);
    let t3 = t2m + 2.0 * xg / c;
    let (_, e3) = crest_in(&rows, 1, [t3 - 0.6, t3 + 0.6]);
    let kr = e3 / e2;
    println!(
        "active absorption, solitary H/d 0.2 at x = {xg} m: out {e1:.4} m at {t1:.2} s, back from the wall {e2:.4} m at {t2m:.2} s, re-reflected {e3:.4} m near {t3:.2} s: Kr {kr:.3}"
    );
    assert_near("outgoing crest [m] vs H", e1, h, 0.1);
    assert!(e2 > 0.8 * h, "the wall's reflection {e2} m, H {h} m");
    assert!(kr < 0.1, "the absorbing paddle reflects Kr = {kr:.3}");
}
