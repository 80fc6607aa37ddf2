//! The wavemakers end to end (docs/physics.md §8.6): small CPU runs of a solitary wave made by
//! Goring's piston and of a flap's regular wave, measured at the solver's own gauges.

use crate::cases::walled_flume;
use crate::harness::{assert_near, run_ok};
use crate::solver::generate;
use flume_core::layout::CaseDir;
use std::path::Path;

/// The gauges' columns: time, then one elevation per gauge (NaN where empty).
fn gauge_columns(dir: &CaseDir) -> Vec<Vec<f64>> {
    let path = dir.gauges_dir().join("elevation.csv");
    let mut r = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let rows: Vec<Vec<f64>> = r
        .records()
        .map(|rec| {
            rec.unwrap()
                .iter()
                .map(|s| s.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    let n = rows.first().map_or(0, |r| r.len());
    (0..n)
        .map(|c| rows.iter().map(|r| r[c]).collect())
        .collect()
}

/// The crest of a series: (time, elevation) from the parabola through the highest sample and
/// its neighbours.
fn crest(t: &[f64], eta: &[f64]) -> (f64, f64) {
    let mut k = 0;
    for i in 0..eta.len() {
        if eta[i].is_finite() && (!eta[k].is_finite() || eta[i] > eta[k]) {
            k = i;
        }
    }
    assert!(
        k > 0 && k + 1 < eta.len(),
        "the crest is at the series' end"
    );
    let (a, b, c) = (eta[k - 1], eta[k], eta[k + 1]);
    let den = a - 2.0 * b + c;
    let s = if den.abs() > 0.0 {
        0.5 * (a - c) / den
    } else {
        0.0
    };
    let dt = t[k + 1] - t[k];
    (t[k] + s * dt, b - 0.25 * (a - c) * s)
}

/// A solitary wave of H/d = 0.2 (H = 0.06 m on d = 0.3 m, dp = 0.02 m: H = 3 dp, 15 particles
/// over the depth) made by Goring's piston, measured at gauges 3 and 7 depths from the paddle
/// (4 depths of travel between them): its crest height within 5 % of H at both, and its
/// celerity between them (distance over the crests' times) within 5 % of sqrt(g (d + H)). The
/// end wall at 3.5 m lies far enough ahead that its reflection (the mirror image of the wave's
/// front 2.8 m ahead of the crest, H sech^2(3.6)) adds 0.3 % of H at the second gauge when the
/// crest passes it, at about 2.7 s; the run stops at 2.9 s.
#[test]
fn a_solitary_wave_keeps_its_height_and_celerity() {
    let tmp = tempfile::tempdir().unwrap();
    let (d, h) = (0.3, 0.06);
    let (x1, x2) = (3.0 * d, 7.0 * d);
    let dir = generate(
        tmp.path(),
        "solitary",
        &walled_flume(
            "solitary",
            &format!("constants: {{cfl: 0.2, alpha: 0.01, density_diffusion: fourtakas}}\nrun: {{tmax: 2.9, tout: 1.0}}\ngauges: {{interval: 0.005, elevation: [{x1}, {x2}]}}\n"),
            d,
            3.5,
            &format!("{{kind: solitary, height: {h}}}"),
        ),
    );
    run_ok("solver", &[dir.root.to_str().unwrap(), "-q"], tmp.path());
    let cols = gauge_columns(&dir);
    let (t1, e1) = crest(&cols[0], &cols[1]);
    let (t2, e2) = crest(&cols[0], &cols[2]);
    let c = (x2 - x1) / (t2 - t1);
    let c_th = (9.81 * (d + h)).sqrt();
    for (x, e) in [(x1, e1), (x2, e2)] {
        assert_near(
            &format!("solitary H/d = 0.2: crest [m] at x = {x} m vs H"),
            e,
            h,
            0.05,
        );
    }
    assert_near("solitary: celerity [m/s] vs sqrt(g (d + H))", c, c_th, 0.05);
}

/// The mean crest-to-trough height (waves between zero up-crossings) of gauge column `c` over
/// t in `window`, and the heights.
fn mean_height(cols: &[Vec<f64>], c: usize, window: [f64; 2]) -> (f64, Vec<f64>) {
    let g: Vec<(f64, f64)> = cols[0]
        .iter()
        .zip(&cols[c])
        .map(|(&t, &e)| (t, e))
        .filter(|r| r.1.is_finite() && (window[0]..=window[1]).contains(&r.0))
        .collect();
    let heights = crate::solver::wave_heights(&g);
    assert!(!heights.is_empty(), "no whole wave in {window:?}");
    (heights.iter().sum::<f64>() / heights.len() as f64, heights)
}

/// The regular wave of the flap tests (H = 0.1 m, T = 1.2 s on d = 0.6 m, kd = 1.78, L = 2.1 m)
/// in a 4 m flume with a 1:3 beach, dp = 0.03 m (3.3 dp over the height, 70 over the
/// wavelength: the resolution rule's 3 and 20), to t = `TMAX`, gauges at x = 0.5, 0.7, 0.9,
/// 1.1 and 1.5 m (columns 1 to 5); the
/// paddle given by `paddle` (its `kind` and `hinge` lines), `constants` added to the constants'
/// flow map. Returns the case's gauge columns.
fn regular_wave(tmp: &Path, name: &str, paddle: &str, constants: &str, order: u8) -> Vec<Vec<f64>> {
    let dir = generate(
        tmp,
        name,
        &format!(
            "
name: {name}
dp: 0.03
constants: {{cfl: 0.2, density_diffusion: fourtakas{constants}}}
run: {{tmax: {TMAX}, tout: 1.0}}
gauges: {{interval: 0.01, elevation: [0.5, 0.7, 0.9, 1.1, 1.5]}}
flume:
  depth: 0.6
  flat_length: 4
  beach: {{slope: 0.3333, length: 2.4}}
  paddle:
    height: 1.0
{paddle}    wave: {{height: {H}, period: {T}, order: {order}, ramp_periods: 1}}
"
        ),
    );
    run_ok("solver", &[dir.root.to_str().unwrap(), "-q"], tmp);
    gauge_columns(&dir)
}

/// The regular wave's height [m], period [s] and run length [s]; the heights are measured over
/// [`WINDOW`] (the wave front passes x = 1.5 m, 1.5 s of travel at c_g = 1.0 m/s, within the
/// one-period ramp; the beach's reflection is back there after 6 s).
const H: f64 = 0.1;
const T: f64 = 1.2;
const TMAX: f64 = 5.0;
const WINDOW: [f64; 2] = [2.5, 5.0];

const FLAP: &str = "    kind: flap\n    hinge: 0.0\n";

/// The first-order regular wave of a flap hinged at the bed (Biesel's transfer function) and of
/// a piston (Madsen's law at order 1) under the same settings ([`regular_wave`]): the flap's
/// height at x = 1.5 m over t in [`WINDOW`] within 5 % of the piston's (their transfer
/// functions differ by a factor 1.7 here, H/S 0.94 against 1.57, so a wrong one shows), and
/// within 5 % of the target height (the tolerance). Measured (docs/results/README.md):
/// flap 0.0984 m (-1.6 %), piston 0.0979 m (-2.1 %) at dp = 0.03 m over 2.5-5 s.
#[test]
fn a_flap_makes_its_first_order_wave() {
    let tmp = tempfile::tempdir().unwrap();
    let (flap, fh) = mean_height(&regular_wave(tmp.path(), "flap", FLAP, "", 1), 5, WINDOW);
    let (piston, ph) = mean_height(&regular_wave(tmp.path(), "piston", "", "", 1), 5, WINDOW);
    eprintln!(
        "flap: heights at x = 1.5 m {fh:.4?}; piston {piston:.4} m ({:+.1} % of {H} m) {ph:.4?}",
        100.0 * (piston / H - 1.0)
    );
    assert_near("flap's mean height [m] vs the piston's", flap, piston, 0.05);
    assert_near("flap's mean height [m] vs the target", flap, H, 0.05);
}

/// The same flap with `boundary: mdbc` (docs/physics.md §6.5.1: its normals and wall
/// velocities turn with it): its height at x = 1.5 m within 5 % of the target (measured
/// 0.1017 m, +1.7 %).
#[test]
fn a_flap_with_mdbc_makes_its_wave() {
    let tmp = tempfile::tempdir().unwrap();
    let cols = regular_wave(tmp.path(), "flap_mdbc", FLAP, ", boundary: mdbc", 1);
    let (flap, fh) = mean_height(&cols, 5, WINDOW);
    eprintln!("flap with mdbc: heights at x = 1.5 m {fh:.4?}");
    assert_near(
        "flap with mdbc: mean height [m] vs the target",
        flap,
        H,
        0.05,
    );
}

/// The amplitudes of the first and second harmonics of `period` in gauge column `c` over the
/// last two periods of the run (uniform samples over whole periods: the Fourier projections
/// are exact), the mean taken out.
fn harmonics(cols: &[Vec<f64>], c: usize, period: f64) -> [f64; 2] {
    let t0 = TMAX - 2.0 * period;
    let g: Vec<(f64, f64)> = cols[0]
        .iter()
        .zip(&cols[c])
        .map(|(&t, &e)| (t, e))
        .filter(|r| r.1.is_finite() && r.0 >= t0 - 1e-9 && r.0 < TMAX - 1e-9)
        .collect();
    assert!(g.len() > 100, "{} samples", g.len());
    let n = g.len() as f64;
    let mean = g.iter().map(|r| r.1).sum::<f64>() / n;
    let om = 2.0 * std::f64::consts::PI / period;
    [1.0, 2.0].map(|h| {
        let (a, b) = g.iter().fold((0.0, 0.0), |(a, b), &(t, e)| {
            let th = h * om * t;
            (a + (e - mean) * th.cos(), b + (e - mean) * th.sin())
        });
        2.0 / n * a.hypot(b)
    })
}

/// Second order for the flap (docs/physics.md §8.6.2): the same flap at order 1 and at order 2.
/// Without the paddle's second harmonic a free second harmonic leaves the paddle beside the
/// bound one and beats with it along the flume (beat length 2 pi / (k(2 omega) - 2k) = 1.2 m);
/// it travels at its group velocity, about 0.5 m/s, so it shows at the gauges near the paddle
/// (x = 0.5 to 1.1 m) within the run. There the second harmonic's amplitude over the last two
/// periods must lie closer to the Stokes bound wave's, pi H^2 / (8 L) cosh kd (2 + cosh 2kd) /
/// sinh^3 kd = 4.63 mm, at order 2: the RMS deviation over the four gauges under 0.75 of order
/// 1's (measured 0.96 mm against 1.76 mm at dp = 0.03 m), the first harmonic within 3 % of order 1's.
#[test]
fn a_second_order_flap_cancels_the_free_second_harmonic() {
    let tmp = tempfile::tempdir().unwrap();
    let wave = flume_core::waves::LinearWave::new(T, 0.6, 9.81);
    let kd = wave.kd();
    let bound =
        std::f64::consts::PI * H * H / (8.0 * wave.length) * kd.cosh() * (2.0 + (2.0 * kd).cosh())
            / kd.sinh().powi(3);
    let measure = |order: u8| {
        let cols = regular_wave(tmp.path(), &format!("flap{order}"), FLAP, "", order);
        let amps: Vec<[f64; 2]> = (1..=4).map(|c| harmonics(&cols, c, T)).collect();
        let rms = (amps.iter().map(|a| (a[1] - bound).powi(2)).sum::<f64>() / 4.0).sqrt();
        (amps, rms)
    };
    let (a1, rms1) = measure(1);
    let (a2, rms2) = measure(2);
    let mm = |a: &[[f64; 2]]| {
        a.iter()
            .map(|a| format!("{:.2}/{:.2}", 1e3 * a[0], 1e3 * a[1]))
            .collect::<Vec<_>>()
            .join(" ")
    };
    eprintln!(
        "flap harmonics [mm] at x = 0.5, 0.7, 0.9, 1.1 m (first/second): order 1 {}, order 2 {}; bound second harmonic {:.2} mm; RMS deviation order 1 {:.2} mm, order 2 {:.2} mm",
        mm(&a1),
        mm(&a2),
        1e3 * bound,
        1e3 * rms1,
        1e3 * rms2
    );
    assert!(rms2 < 0.75 * rms1, "order 2 {rms2} m, order 1 {rms1} m");
    for (p, q) in a1.iter().zip(&a2) {
        assert_near("first harmonic [m] at order 2 vs order 1", q[0], p[0], 0.03);
    }
}
