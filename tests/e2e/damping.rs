//! The damping zone end to end (`cases/damping.yaml`): regular waves from the piston run into a
//! zone in front of an end wall; the two-gauge split (Goda & Suzuki, post's
//! `reflection::two_gauge`) of the solver's elevation gauges in front of it finds a reflection
//! coefficient below 0.05. Without the zone the wall reflects about half of the wave's height
//! at these gauges (Kr 0.46 over the same window, measured; docs/results/README.md), so the
//! test fails if the zone does not absorb. post's three-gauge split (Mansard & Funke,
//! `waves.reflection` of `cases/damping_lines.yaml`) of the frames agrees.

use crate::harness::{repo, run_ok};
use crate::solver::read_csv;
use flume_core::layout::CaseDir;
use flume_core::waves::LinearWave;

/// The shipped case to 12 s (the zone's and the wall's reflections are back at the gauges from
/// about 7 s), gauges at x = 1.0 and 1.35 m: Kr over 8-12 s below 0.05, and the incident wave
/// at least 70 % of the target's height (the coarse dp = 0.02 m, H/dp = 2.5, loses some).
#[test]
fn the_damping_zone_absorbs_the_waves() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("damping");
    let case = repo().join("cases/damping.yaml");
    let o = out.to_str().unwrap();
    let sets = ["run.tmax=12", "run.tout=0.1"]
        .map(|s| ["--set", s])
        .concat();
    let mut args = vec![case.to_str().unwrap(), "--out", o];
    args.extend(sets);
    run_ok("gencase", &args, tmp.path());
    run_ok("solver", &[o, "--quiet", "--device", "cpu"], tmp.path());
    let (header, rows) = read_csv(&CaseDir::new(&out).gauges_dir().join("elevation.csv"));
    assert!(
        header[1].contains("x=1 m") && header[2].contains("x=1.35 m"),
        "{header:?}"
    );
    let col = |k: usize| rows.iter().map(|r| r[k]).collect::<Vec<f64>>();
    let (t, e1, e2) = (col(0), col(1), col(2));
    let wave = LinearWave::new(1.0, 0.25, 9.81);
    let window = [8.0, 12.0];
    let z1 = post::reflection::first_harmonic(&t, &e1, wave.omega, window).unwrap();
    let z2 = post::reflection::first_harmonic(&t, &e2, wave.omega, window).unwrap();
    let r = post::reflection::two_gauge(1.0, z1, 1.35, z2, wave.k).unwrap();
    println!(
        "damping zone: H_I {:.4} m, Kr {:.3} (gauges 1.0, 1.35 m, 8-12 s)",
        2.0 * r.incident,
        r.kr
    );
    assert!(r.kr < 0.05, "Kr {:.3} with the damping zone", r.kr);
    assert!(
        2.0 * r.incident > 0.7 * 0.05,
        "incident H {}",
        2.0 * r.incident
    );

    // post with the shipped probes file: the three-gauge split of the frames
    // (waves.reflection) agrees that the zone absorbs
    let lines = repo().join("cases/damping_lines.yaml");
    run_ok("post", &[lines.to_str().unwrap(), "--case", o], tmp.path());
    let (h, rows) = read_csv(&out.join("post/waves_reflection.csv"));
    let kr3 = rows[0][h.iter().position(|c| c == "Kr [-]").unwrap()];
    println!("damping zone, post's three-gauge split of the frames: Kr {kr3:.3}");
    assert!(kr3 < 0.05, "three-gauge Kr {kr3}");
}
