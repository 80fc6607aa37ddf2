//! The viscosity terms end to end: a standing wave in a closed basin (`cases/standing_wave.yaml`,
//! the first mode of a basin 1 m long and 0.5 m deep) decays as linear theory says a viscosity
//! nu damps it, exp(-2 nu k^2 t), and oscillates with the linear period (docs/physics.md §4.2.1);
//! and the dam break keeps its front with the laminar viscosity.

use crate::harness::{assert_near, run_ok};
use flume_core::layout::CaseDir;
use std::path::Path;

/// The basin's length, depth and the wave's wavenumber (the first mode: half a wavelength).
const LENGTH: f64 = 1.0;
const DEPTH: f64 = 0.5;
const K: f64 = std::f64::consts::PI / LENGTH;
const G: f64 = 9.81;

/// The linear standing wave's angular frequency, sqrt(g k tanh(k d)).
fn omega_linear() -> f64 {
    (G * K * (K * DEPTH).tanh()).sqrt()
}

/// The kinematic viscosity that gives the wave Reynolds number sqrt(g lambda^3) / nu = `re`.
fn nu_for_reynolds(re: f64) -> f64 {
    let lambda = 2.0 * LENGTH;
    (G * lambda.powi(3)).sqrt() / re
}

/// Runs the shipped basin with `sets` and returns (t, eta(0.1) - eta(0.9)), twice the
/// amplitude at the gauges in the antisymmetric first mode.
fn basin(tmp: &Path, name: &str, sets: &[String]) -> Vec<(f64, f64)> {
    let case = crate::harness::repo().join("cases/standing_wave.yaml");
    let out = tmp.join(name);
    let mut args = vec![
        case.to_str().unwrap().to_string(),
        "--out".into(),
        out.to_str().unwrap().into(),
    ];
    for s in sets {
        args.push("--set".into());
        args.push(s.clone());
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    run_ok("gencase", &args, tmp);
    run_ok(
        "solver",
        &[out.to_str().unwrap(), "--quiet", "--device", "cpu"],
        tmp,
    );
    let path = CaseDir::new(out).gauges_dir().join("elevation.csv");
    let mut r = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    r.records()
        .map(|rec| {
            let rec = rec.unwrap();
            let v = |i: usize| rec[i].parse::<f64>().unwrap_or(f64::NAN);
            (v(0), v(1) - v(2))
        })
        .filter(|s| s.1.is_finite())
        .collect()
}

/// The least-squares fit of s(t) = exp(-gamma t) (A cos(w t) + B sin(w t)) + C to `samples`:
/// (gamma, w, rms residual). A, B and C are linear given (gamma, w); those two are found by a
/// grid search refined three times around the best point.
fn fit_damped(samples: &[(f64, f64)], w0: f64) -> (f64, f64, f64) {
    let sse = |gamma: f64, w: f64| {
        // normal equations of the three basis functions
        let mut m = [[0.0f64; 4]; 3];
        for &(t, s) in samples {
            let e = (-gamma * t).exp();
            let f = [e * (w * t).cos(), e * (w * t).sin(), 1.0];
            for i in 0..3 {
                for j in 0..3 {
                    m[i][j] += f[i] * f[j];
                }
                m[i][3] += f[i] * s;
            }
        }
        let c = solve3(m);
        samples
            .iter()
            .map(|&(t, s)| {
                let e = (-gamma * t).exp();
                let r = s - (e * (c[0] * (w * t).cos() + c[1] * (w * t).sin()) + c[2]);
                r * r
            })
            .sum::<f64>()
    };
    let (mut g, mut w) = (0.5, w0);
    let (mut dg, mut dw) = (0.05, 0.01 * w0);
    for _ in 0..4 {
        let mut best = (f64::INFINITY, g, w);
        for i in -10..=10 {
            for j in -20..=20 {
                let (gi, wj) = (g + i as f64 * dg, w + j as f64 * dw);
                let e = sse(gi, wj);
                if e < best.0 {
                    best = (e, gi, wj);
                }
            }
        }
        (g, w) = (best.1, best.2);
        dg /= 10.0;
        dw /= 10.0;
    }
    (g, w, (sse(g, w) / samples.len() as f64).sqrt())
}

/// Gaussian elimination with partial pivoting of a 3 x 3 system given as its augmented matrix.
fn solve3(mut m: [[f64; 4]; 3]) -> [f64; 3] {
    for c in 0..3 {
        let p = (c..3)
            .max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))
            .unwrap();
        m.swap(c, p);
        let pivot = m[c];
        for row in m.iter_mut().skip(c + 1) {
            let f = row[c] / pivot[c];
            for (x, p) in row.iter_mut().zip(pivot).skip(c) {
                *x -= f * p;
            }
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let s: f64 = (r + 1..3).map(|k| m[r][k] * x[k]).sum();
        x[r] = (m[r][3] - s) / m[r][r];
    }
    x
}

/// The fit recovers a known damped signal (so the physics tests below test the solver, not
/// the fit).
#[test]
fn damped_fit_recovers_a_known_signal() {
    let w0 = omega_linear();
    let s: Vec<(f64, f64)> = (0..400)
        .map(|i| {
            let t = 0.5 + i as f64 * 0.01;
            let noise = 0.002 * ((i * 7919 % 113) as f64 / 113.0 - 0.5);
            (
                t,
                0.04 * (-0.175 * t).exp() * (1.02 * w0 * t + 0.3).cos() + 0.001 + noise,
            )
        })
        .collect();
    let (g, w, rms) = fit_damped(&s, w0);
    assert!((g - 0.175).abs() < 0.005, "gamma {g}");
    assert_near("omega", w, 1.02 * w0, 1e-3);
    assert!(rms < 0.002, "rms {rms}");
}

/// With a laminar viscosity for a wave Reynolds number sqrt(g lambda^3) / nu of 1,000 and no
/// artificial viscosity, the basin's first mode decays at 2 nu k^2 within 20 % (the walls are
/// mDBC with free slip, so their boundary layers add little), and its period is linear theory's
/// within 1 % (fitted over the first 4 s after the first half period).
#[test]
fn laminar_standing_wave_decays_at_two_nu_k_squared() {
    let tmp = tempfile::tempdir().unwrap();
    let nu = nu_for_reynolds(1000.0);
    let rows = basin(tmp.path(), "laminar", &[format!("constants.nu={nu}")]);
    let w0 = omega_linear();
    let t0 = std::f64::consts::PI / w0;
    let fit: Vec<(f64, f64)> = rows.into_iter().filter(|r| r.0 >= t0).collect();
    assert!(fit.len() > 300, "{} samples", fit.len());
    let (gamma, w, rms) = fit_damped(&fit, w0);
    let want = 2.0 * nu * K * K;
    println!("standing wave, nu {nu:.3e}: rms residual of the fit {rms:.4} m");
    assert_near(
        "standing wave: damping rate [1/s] vs 2 nu k^2",
        gamma,
        want,
        0.2,
    );
    assert_near("standing wave: omega [1/s] vs linear", w, w0, 0.01);
}

/// The kernel gradient correction (docs/physics.md §4.1.1) on the basin without any viscosity
/// (alpha 0, no laminar term): the first mode's numerical damping rate falls below half the
/// uncorrected scheme's (measured 0.0350 /s plain, 0.0108 corrected with the default blend
/// [0.5, 0.75]) and its period comes within 1 % of linear theory, the bound (+0.8 %
/// plain, +0.46 % corrected; +0.17 % with the blend [0.8, 0.95], which the flume's wave does
/// not favour).
#[test]
fn the_gradient_correction_halves_the_inviscid_damping() {
    let tmp = tempfile::tempdir().unwrap();
    let inviscid = [
        "constants.viscosity=artificial".to_string(),
        "constants.alpha=0".into(),
    ];
    let mut corrected = inviscid.to_vec();
    corrected.push("constants.gradient_correction=kgc".into());
    let w0 = omega_linear();
    let t0 = std::f64::consts::PI / w0;
    let fit = |name: &str, sets: &[String]| {
        let rows: Vec<(f64, f64)> = basin(tmp.path(), name, sets)
            .into_iter()
            .filter(|r| r.0 >= t0)
            .collect();
        let (gamma, w, rms) = fit_damped(&rows, w0);
        println!("standing wave {name}: gamma {gamma:.4} 1/s, omega {w:.4} (linear {w0:.4}), rms {rms:.4} m");
        (gamma, w)
    };
    let (g_plain, _) = fit("plain", &inviscid);
    let (g_kgc, w_kgc) = fit("kgc", &corrected);
    assert!(
        g_kgc < 0.5 * g_plain,
        "corrected damping {g_kgc:.4} /s, plain {g_plain:.4} /s: want less than half"
    );
    assert_near(
        "corrected standing wave: omega [1/s] vs linear",
        w_kgc,
        w0,
        0.01,
    );
}

/// The laminar viscosity keeps the dam break right: with water's nu, no artificial viscosity
/// and Fourtakas diffusion, the surge front (as in `dam_break_front_follows_martin_moyce`) stays
/// within 15 % of Martin & Moyce (1952) for T in [1.3, 3.0]. (Fickian shifting on top runs the
/// front 16.9 % ahead: docs/results/README.md.)
#[test]
fn dam_break_with_laminar_viscosity_follows_martin_moyce() {
    crate::solver::dam_break_follows_martin_moyce(
        "dam_laminar",
        ", viscosity: laminar, nu: 1.0e-6, alpha: 0.0, density_diffusion: fourtakas",
        &["--device", "cpu"],
        "dam break, laminar",
    );
}
