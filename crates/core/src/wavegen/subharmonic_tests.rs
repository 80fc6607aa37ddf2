use super::*;
use crate::wavegen::{Component, PaddleSignal};
use crate::waves::LinearWave;
use std::f64::consts::PI;

const G: f64 = 9.81;

/// The bichromatic pair of the tests: d = 0.5 m, f = 0.65 and 0.55 Hz, a = 0.03 m each.
fn pair(wm: Wavemaker) -> (PaddleSignal, f64) {
    let d = 0.5;
    let c = [
        Component {
            f: 0.65,
            df: 0.1,
            amplitude: 0.03,
            phase: 0.4,
        },
        Component {
            f: 0.55,
            df: 0.1,
            amplitude: 0.03,
            phase: 1.9,
        },
    ];
    (PaddleSignal::new(&c, wm, d, G, 100.0, 5.0).unwrap(), d)
}

/// Complex amplitude `(2/M) sum x_n exp(-i omega t_n)` of samples over a whole number of
/// periods of every frequency in them.
fn dft(t: &[f64], x: &[f64], omega: f64) -> (f64, f64) {
    let m = t.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (&t, &x) in t.iter().zip(x) {
        re += x * (omega * t).cos();
        im -= x * (omega * t).sin();
    }
    (2.0 * re / m, 2.0 * im / m)
}

use crate::wavegen::simpson;

/// (a) G tends to Longuet-Higgins & Stewart's set-down `-g (2 c_g/c - 1/2) / (g d - c_g^2)` as
/// omega_n -> omega_m (relative error under 3 delta for omega_n = (1 + delta) omega_m, and
/// shrinking with delta), is symmetric in the pair (G and Q to 1e-12 relative; omega and k
/// change sign), negative (a set-down) over shallow to deep water, and tends to
/// `-3 / (2 k^2 d^3)` in shallow water (within (kd)^2 relative).
#[test]
fn bound_wave_tends_to_the_set_down_and_is_symmetric() {
    for d in [0.3, 0.5, 2.0] {
        for f in [0.2, 0.4, 0.7, 1.2] {
            let w = LinearWave::new(1.0 / f, d, G);
            let lh = set_down(w.k, d, G);
            let mut prev = f64::INFINITY;
            for delta in [1e-3, 1e-4, 1e-5] {
                let om = w.omega * (1.0 + delta);
                let kn = wavenumber(om, d, G);
                let b = bound_long_wave(om, kn, w.omega, w.k, d, G);
                let err = (b.elevation / lh - 1.0).abs();
                assert!(err < 3.0 * delta, "d {d} f {f} delta {delta}: {err}");
                assert!(err < prev, "d {d} f {f}: not converging");
                prev = err;
            }
            assert!(lh < 0.0);
            // symmetry, for a pair far apart
            let om = 1.6 * w.omega;
            let kn = wavenumber(om, d, G);
            let a = bound_long_wave(om, kn, w.omega, w.k, d, G);
            let b = bound_long_wave(w.omega, w.k, om, kn, d, G);
            assert!((a.elevation / b.elevation - 1.0).abs() < 1e-12);
            assert!((a.flux / b.flux - 1.0).abs() < 1e-12);
            assert!(a.omega == -b.omega && a.k == -b.k && a.omega > 0.0);
            assert!(a.elevation < 0.0, "d {d} f {f}: {}", a.elevation);
        }
    }
    for kd in [0.05f64, 0.02] {
        let d = 1.0f64;
        let k = kd / d;
        let want = -1.5 / (k * k * d.powi(3));
        let got = set_down(k, d, G);
        assert!(
            (got / want - 1.0).abs() < kd * kd,
            "kd {kd}: {got} vs {want}"
        );
    }
}

/// (a) The bound wave satisfies the second-order free-surface conditions at z = 0, checked
/// independently of the pair algebra: the forcing `-(u1^2 + w1^2)_t + phi1_t (phi1_tt +
/// g phi1_z)_z / g` and the elevation `-(phi2_t + (u1^2 + w1^2)/2 + eta1 phi1_tz) / g` are
/// evaluated from the two-component first-order potential in time at x = 0 over their common
/// period (20 s) and their difference-frequency parts taken by a DFT; they match
/// `(g q tanh(qd) - w^2) B a_n a_m sin(psi_n - psi_m)` and `G a_n a_m cos(psi_n - psi_m)` to
/// 1e-9 relative.
#[test]
fn bound_wave_satisfies_the_free_surface_conditions() {
    let d = 0.5;
    // psi_j = k_j x - omega_j t - alpha_j; phi1 = sum b_j C_j(z) sin psi_j, b_j = g a_j / omega_j
    let comps = [(0.65, 0.03, 0.7), (0.55, 0.02, -1.1)];
    let waves: Vec<(f64, f64, f64, f64)> = comps
        .iter()
        .map(|&(f, a, al)| {
            let om = 2.0 * PI * f;
            (om, wavenumber(om, d, G), a, al)
        })
        .collect();
    let (n, m) = (waves[0], waves[1]);
    let b = bound_long_wave(n.0, n.1, m.0, m.1, d, G);
    let aa = n.2 * m.2;
    let period = 20.0;
    let samples = 2000;
    let (mut ts, mut forcing, mut lhs, mut eta2, mut want) =
        (vec![], vec![], vec![], vec![], vec![]);
    for i in 0..samples {
        let t = period * i as f64 / samples as f64;
        // at x = 0, z = 0: per component the phase psi = -omega t - alpha, and
        // phi = b sin psi, phi_x = b k cos psi, phi_z = b k T sin psi, phi_t = -b omega cos psi
        let (mut u, mut w, mut ut, mut wt, mut pt) = (0.0, 0.0, 0.0, 0.0, 0.0);
        let (mut ptz, mut lin_z, mut eta1) = (0.0, 0.0, 0.0);
        for &(om, k, a, al) in &waves {
            let psi = -om * t - al;
            let bj = G * a / om;
            let tn = (k * d).tanh();
            u += bj * k * psi.cos();
            w += bj * k * tn * psi.sin();
            ut += bj * k * om * psi.sin();
            wt -= bj * k * tn * om * psi.cos();
            pt -= bj * om * psi.cos();
            ptz -= bj * k * tn * om * psi.cos();
            // (phi_tt + g phi_z)_z = b (-omega^2 k T + g k^2) sin psi
            lin_z += bj * (-om * om * k * tn + G * k * k) * psi.sin();
            eta1 += a * psi.cos();
        }
        let q2t = 2.0 * (u * ut + w * wt);
        forcing.push(-q2t + pt * lin_z / G);
        let psi = -b.omega * t - (n.3 - m.3);
        let qd = b.k * d;
        lhs.push((G * b.k * qd.tanh() - b.omega * b.omega) * b.potential * aa * psi.sin());
        let phi2_t = -b.omega * b.potential * aa * psi.cos();
        eta2.push(-(phi2_t + 0.5 * (u * u + w * w) + eta1 * ptz) / G);
        want.push(b.elevation * aa * psi.cos());
        ts.push(t);
    }
    for (got, exp) in [(&forcing, &lhs), (&eta2, &want)] {
        let (gr, gi) = dft(&ts, got, b.omega);
        let (er, ei) = dft(&ts, exp, b.omega);
        let scale = (er * er + ei * ei).sqrt();
        assert!(scale > 0.0);
        let err = ((gr - er).powi(2) + (gi - ei).powi(2)).sqrt() / scale;
        assert!(err < 1e-9, "{err}: ({gr}, {gi}) vs ({er}, {ei})");
    }
}

/// (b) The bichromatic pair (d = 0.5 m, f = 0.55 and 0.65 Hz, a = 0.03 m), piston and a
/// bottom-hinged flap: the flux balance behind E by quadrature over the depth in time at the
/// paddle (x = 0), the difference-frequency part of the paddle's flux `D X2' + ∫ Taylor terms
/// dz` (the Taylor terms `-X1 s phi1_xx + X1 s_z phi1_z` of the progressive first-order
/// wave) against that of the bound wave's `∫ phi2_x dz`, to 1e-8 relative; the free long
/// wave is then zero. The piston's numbers, from an independent double-precision evaluation
/// of the same formulas: E = -21.0632 mm, G a^2 = -3.7325 mm, Q a^2 = -10.2383 cm^2/s, and the
/// uncorrected signal's spurious free long wave 2.9979 mm (each to 1e-4 mm or better).
#[test]
fn the_correction_balances_the_bound_waves_flux() {
    for wm in [Wavemaker::Piston, Wavemaker::Flap { hinge_height: 0.0 }] {
        let (sig, d) = pair(wm);
        let sig = sig.with_second_order(G).unwrap();
        assert_eq!(sig.second_order.len(), 1);
        let term = sig.second_order[0];
        let (cn, cm) = (&sig.components[term.n], &sig.components[term.m]);
        assert!(cn.omega > cm.omega);
        let e = term.amplitude;
        assert_eq!(e, paddle_subharmonic(wm, (cn, cm), d, G));
        assert_eq!(-e, paddle_subharmonic(wm, (cm, cn), d, G));
        let b = bound_long_wave(cn.omega, cn.k, cm.omega, cm.k, d, G);
        let aa = cn.wave_amplitude * cm.wave_amplitude;
        let lower = match wm {
            Wavemaker::Flap { hinge_height } => hinge_height.max(0.0),
            Wavemaker::Piston => -1e9,
        };
        // s(z) as a function of s = d + z (height above the bed) and its slope
        let shape = |s: f64| match wm {
            Wavemaker::Piston => 1.0,
            Wavemaker::Flap { hinge_height: l } => ((s - l) / (d - l)).max(0.0),
        };
        let slope = match wm {
            Wavemaker::Piston => 0.0,
            Wavemaker::Flap { hinge_height: l } => 1.0 / (d - l),
        };
        let s0 = lower.max(0.0);
        let period = 20.0;
        let samples = 400;
        let (mut ts, mut paddle, mut bound) = (vec![], vec![], vec![]);
        for i in 0..samples {
            let t = period * i as f64 / samples as f64;
            let x1: f64 = sig
                .components
                .iter()
                .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
                .sum();
            let th = cn.omega * t + cn.phase - (cm.omega * t + cm.phase);
            let x2_t = e * term.omega * th.cos();
            // phi1 at x = 0: eta = a cos(theta + pi/2 - kx) = a cos(psi), psi = kx - theta - pi/2
            let taylor = simpson(
                |s| {
                    let (mut pxx, mut pz) = (0.0, 0.0);
                    for c in &sig.components {
                        let psi = -(c.omega * t + c.phase) - FRAC_PI_2;
                        let bj = G * c.wave_amplitude / c.omega / (c.k * d).cosh();
                        pxx -= bj * c.k * c.k * (c.k * s).cosh() * psi.sin();
                        pz += bj * c.k * (c.k * s).sinh() * psi.sin();
                    }
                    -x1 * shape(s) * pxx + x1 * slope * pz
                },
                s0,
                d,
                400,
            );
            paddle.push(wm.flux_depth(d) * x2_t + taylor);
            let psi = -th;
            let q = b.potential * aa / (b.k * d).cosh();
            bound.push(simpson(
                |s| q * b.k * (b.k * s).cosh() * psi.cos(),
                0.0,
                d,
                400,
            ));
            ts.push(t);
        }
        let (pr, pi) = dft(&ts, &paddle, term.omega);
        let (br, bi) = dft(&ts, &bound, term.omega);
        let scale = (br * br + bi * bi).sqrt();
        let err = ((pr - br).powi(2) + (pi - bi).powi(2)).sqrt() / scale;
        assert!(err < 1e-8, "{wm:?}: ({pr}, {pi}) vs ({br}, {bi})");
        assert!(free_long_wave(wm, (cn, cm), d, G, e).abs() < 1e-12);
        if wm == Wavemaker::Piston {
            let spurious = free_long_wave(wm, (cn, cm), d, G, 0.0);
            for (got, want, what) in [
                (e, -0.0210632106, "E"),
                (b.elevation * aa, -0.0037325222, "G a^2"),
                (b.flux * aa, -0.0102382796, "Q a^2"),
                (spurious, 0.0029978805, "free"),
            ] {
                assert!((got - want).abs() < 1e-7, "{what}: {got} vs {want}");
            }
        }
    }
}

/// (b) Shallow water: E tends to the long-wave flux balance `d X2' = c eta2b` with the
/// shallow-water bound wave `eta2b = -3 a_n a_m / (2 d^3 k_n k_m) cos(...)` (k_j = omega_j / c,
/// c = sqrt(g d)): `E -> -3 a_n a_m / (2 d^4 k_n k_m (k_n - k_m))`, within (k_n d)^2
/// relative as kd -> 0 (f = 0.065 and 0.055 Hz on d = 5, 2, 1 cm), the error shrinking.
#[test]
fn shallow_water_limit_is_the_long_wave_flux_balance() {
    let mut prev = f64::INFINITY;
    for d in [0.05, 0.02, 0.01] {
        let c = [
            Component {
                f: 0.065,
                df: 0.01,
                amplitude: 1e-4,
                phase: 0.0,
            },
            Component {
                f: 0.055,
                df: 0.01,
                amplitude: 2e-4,
                phase: 0.0,
            },
        ];
        let sig = PaddleSignal::new(&c, Wavemaker::Piston, d, G, 100.0, 5.0).unwrap();
        let (n, m) = (&sig.components[0], &sig.components[1]);
        let e = paddle_subharmonic(Wavemaker::Piston, (n, m), d, G);
        let cel = (G * d).sqrt();
        let (kn, km) = (n.omega / cel, m.omega / cel);
        let want = -1.5 * 2e-8 / (d.powi(4) * kn * km * (kn - km));
        let err = (e / want - 1.0).abs();
        let kd = n.k * d;
        assert!(err < kd * kd, "d {d}: {e} vs {want} ({err}, kd {kd})");
        assert!(err < prev);
        prev = err;
    }
}

/// The terms of a signal: one per pair with the higher frequency first, the phase
/// phi_n - phi_m - pi/2; the sampled signal's difference-frequency content is the term's E
/// (DFT over the common period, to 1e-9 m); too many components are refused.
#[test]
fn subharmonic_terms_of_a_signal() {
    let (sig, _) = pair(Wavemaker::Piston);
    let first = sig.clone();
    let sig = sig.with_second_order(G).unwrap();
    let t = sig.second_order[0];
    assert_eq!((t.n, t.m), (0, 1));
    assert!((t.phase - (0.4 - 1.9 - FRAC_PI_2)).abs() < 1e-15);
    assert!((t.omega - 2.0 * PI * 0.1).abs() < 1e-12);
    assert!((sig.max_excursion() - first.max_excursion() - t.amplitude.abs()).abs() < 1e-15);
    // the plateau 20..40 s: the difference of the two signals is E sin(theta_n - theta_m)
    let ts: Vec<f64> = (0..2000).map(|i| 20.0 + i as f64 * 0.01).collect();
    let diff: Vec<f64> = ts
        .iter()
        .map(|&t| sig.displacement(t) - first.displacement(t))
        .collect();
    let (re, im) = dft(&ts, &diff, t.omega);
    let (er, ei) = (t.amplitude * t.phase.cos(), t.amplitude * t.phase.sin());
    assert!((re - er).abs() < 1e-9 && (im - ei).abs() < 1e-9);
    assert_eq!(sig.eta(1.0, 30.0), first.eta(1.0, 30.0));
    // N (N - 1) / 2 terms; the limit
    let spec = crate::wavegen::Jonswap::new(0.1, 1.5, 3.3).unwrap();
    let comps =
        crate::wavegen::discretise(&spec, 0.3, 2.3, 40, crate::wavegen::Spacing::EqualEnergy, 3)
            .unwrap();
    let s = PaddleSignal::new(&comps, Wavemaker::Piston, 0.7, G, 60.0, 5.0)
        .unwrap()
        .with_second_order(G)
        .unwrap();
    assert_eq!(s.second_order.len(), 40 * 39 / 2);
    assert!(s.second_order.iter().all(|t| t.omega > 0.0));
    let many = crate::wavegen::discretise(
        &spec,
        0.3,
        2.3,
        MAX_SECOND_ORDER_COMPONENTS + 1,
        crate::wavegen::Spacing::EqualFrequency,
        3,
    )
    .unwrap();
    let s = PaddleSignal::new(&many, Wavemaker::Piston, 0.7, G, 60.0, 5.0).unwrap();
    assert!(s.with_second_order(G).is_err());
}

/// The approximation of weighing the flux uniformly over the depth (docs/physics.md §8.6.8,
/// left out (ii)), measured: E from projecting the paddle condition's difference-frequency
/// part `X2_t - X1 phi1_xx - phi2b_x` on the free long wave's profile cosh(kappa (z + d))
/// (by quadrature; what removes the free progressive wave exactly, the first-order evanescent
/// modes still left out) lies within 0.5 % of [`paddle_subharmonic`]'s for pairs between
/// 0.55 and 1.0 Hz on 0.5 and 0.7 m (measured: 0.02 % for the test pair, 0.30 % for 1.0 and
/// 0.7 Hz on 0.7 m).
#[test]
fn uniform_weight_is_close_to_the_projection_on_the_free_long_wave() {
    for (d, fn_, fm) in [
        (0.5, 0.65, 0.55),
        (0.5, 0.9, 0.8),
        (0.7, 1.0, 0.7),
        (0.7, 0.8, 0.75),
    ] {
        let c = [
            Component {
                f: fn_,
                df: 0.05,
                amplitude: 0.03,
                phase: 0.0,
            },
            Component {
                f: fm,
                df: 0.05,
                amplitude: 0.03,
                phase: 0.0,
            },
        ];
        let sig = PaddleSignal::new(&c, Wavemaker::Piston, d, G, 100.0, 5.0).unwrap();
        let (n, m) = (&sig.components[0], &sig.components[1]);
        let e = paddle_subharmonic(Wavemaker::Piston, (n, m), d, G);
        let b = bound_long_wave(n.omega, n.k, m.omega, m.k, d, G);
        let kappa = wavenumber(b.omega, d, G);
        let aa = n.wave_amplitude * m.wave_amplitude;
        // coefficients of cos(theta_n - theta_m) over the height s = d + z above the bed
        let bound = |s: f64| b.potential * aa * b.k * (b.k * s).cosh() / (b.k * d).cosh();
        // -X1 phi1_xx: phi1_xx = (g a_j / omega_j) k_j^2 C_j(s) cos(theta_j) at x = 0
        let c_j = |k: f64, s: f64| (k * s).cosh() / (k * d).cosh();
        let taylor = |s: f64| {
            -0.5 * (n.amplitude * G * m.wave_amplitude / m.omega * m.k * m.k * c_j(m.k, s)
                + m.amplitude * G * n.wave_amplitude / n.omega * n.k * n.k * c_j(n.k, s))
        };
        let w = |s: f64| (kappa * s).cosh();
        let num = simpson(|s| (bound(s) - taylor(s)) * w(s), 0.0, d, 2000);
        let projected = num / (b.omega * simpson(w, 0.0, d, 2000));
        let rel = (projected / e - 1.0).abs();
        eprintln!(
            "d {d} m, f {fn_}/{fm} Hz: E {e:.6e} m, projected {projected:.6e} m ({:.3} %)",
            100.0 * rel
        );
        assert!(rel < 5e-3, "d {d} f {fn_} {fm}: {projected} vs {e} ({rel})");
    }
}
