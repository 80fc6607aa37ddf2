use super::*;
use flume_core::streamfn::Current;

fn paper_wave() -> StreamWave {
    StreamWave::solve(1.4, 0.2, 1.31, 9.81, Current::MassTransport, 24).unwrap()
}

#[test]
fn phase_fit_recovers_a_shift_of_the_exact_surface() {
    // The exact surface shifted by 1.234 m, sampled every 2 cm over 0.5 to 10.5 m: the
    // shift back within 1 mm; with 2 mm of alternating noise still within 1 mm.
    let w = paper_wave();
    let l = w.wavelength();
    let xs: Vec<f64> = (0..=500).map(|i| 0.5 + 0.02 * i as f64).collect();
    for shift in [1.234, 0.01, 2.75] {
        let eta: Vec<f64> = xs.iter().map(|&x| w.eta(x - shift)).collect();
        let (x0, rms) = fit_shift(&xs, &eta, l, |x| w.eta(x)).unwrap();
        let err = (x0 - shift).rem_euclid(l).min((shift - x0).rem_euclid(l));
        assert!(err < 1e-3, "shift {shift}: fitted {x0}");
        assert!(rms < 1e-4, "rms {rms}");
    }
    let eta: Vec<f64> = xs
        .iter()
        .enumerate()
        .map(|(i, &x)| w.eta(x - 1.234) + if i % 2 == 0 { 0.002 } else { -0.002 })
        .collect();
    let (x0, _) = fit_shift(&xs, &eta, l, |x| w.eta(x)).unwrap();
    assert!((x0 - 1.234).abs() < 1e-3, "noisy: {x0}");
    assert!(fit_shift(&[1.0, 2.0], &[0.1, 0.2], l, |x| w.eta(x)).is_none());
}

#[test]
fn constantin_holds_for_the_exact_wave() {
    // Sampled as the report samples the paper's flume (dp 0.02: h = 0.0339 m, bed line at
    // interface + h, 40 points): every check passes, and v = 0 holds to 1e-9 on the crest
    // and trough lines (the bed line sits h above the bed, where v is 0.6 % of the scale).
    let w = paper_wave();
    let h = 1.2 * 2f64.sqrt() * 0.02;
    let f = exact_field(&w, h, 40, 40, 1000.0);
    let omega = 2.0 * PI / 1.31;
    let s = Settings {
        min_spacing: 2.0 * h,
        min_fraction: 0.9,
        vel_scale: 0.1 * omega,
        v_tolerance: 0.1,
        p_scale: 1000.0 * 9.81 * 0.2,
        p_surface_tolerance: 0.1,
        support: 2.0 * h,
    };
    let cs = checks::constantin(&f, &s);
    assert_eq!(cs.len(), 10);
    for c in &cs {
        assert!(c.pass, "{}: {:?}", c.id, c.items);
        assert!(!c.items.is_empty());
    }
    let get = |id: &str| cs.iter().find(|c| c.id == id).unwrap();
    assert!(get("v_zero_crest").items[0].value < 1e-9);
    assert!(get("v_zero_trough").items[0].value < 1e-9);
    assert!(get("v_zero_bed").items[0].value < 0.01);
    assert_eq!(get("crest_u_depth").items[0].value, 1.0);
    assert_eq!(get("bed_u_monotonic").items[0].value, 1.0);
    // extrapolated linearly from 2h to 2h + 4h below the surface: within 3 % of rho g H
    // of 0 (the exact p curves there: -24 Pa under the crest, +42 Pa under the trough)
    for i in &get("p_min_surface").items {
        assert!(i.value < 0.03, "{i:?}");
    }
    // a field that breaks the trends fails them: u reversed under the crest
    let mut bad = f.clone();
    bad.crests[0].flow.u.reverse();
    bad.beds[0].flow.p.reverse();
    let cs = checks::constantin(&bad, &s);
    let get = |id: &str| cs.iter().find(|c| c.id == id).unwrap();
    assert!(!get("crest_u_depth").pass && !get("p_horizontal").pass);
}

#[test]
fn steady_window_formula() {
    // x = 5 m in the paper's flume: ramp 1.31 s, c_g 1.038 m/s, beach toe at 11 m
    let w = steady_window(5.0, 0.0, 1.31, 1.038, 1.31, 11.0, 0.0, 17.0);
    assert!((w[0] - (1.31 + 5.0 / 1.038 + 2.62)).abs() < 1e-12);
    assert!((w[1] - 17.0 / 1.038).abs() < 1e-12);
    // clipped to the frames
    let w = steady_window(1.0, 0.0, 0.0, 1.0, 1.0, 30.0, 4.0, 10.0);
    assert_eq!(w, [4.0, 10.0]);
}

#[test]
fn stokes2_velocity_approaches_the_exact_wave_for_small_height() {
    // H = 0.05 m (H/L = 0.019): under the crest and the trough, at the bed and at still
    // water, within 1 % of (H/2) omega (the exact wave's Eulerian convention, as Stokes').
    let w = StreamWave::solve(1.4, 0.05, 1.31, 9.81, Current::Eulerian, 24).unwrap();
    let lin = LinearWave::new(1.31, 1.4, 9.81);
    let scale = 0.025 * lin.omega;
    for (x, th) in [(0.0, 0.0), (0.5 * w.wavelength(), PI)] {
        for z in [0.05, 0.7, 1.4] {
            let (u, _) = w.velocity(x, z);
            let (us, _) = stokes2_velocity(0.05, &lin, th, z);
            assert!((u - us).abs() < 0.01 * scale, "x {x} z {z}: {u} vs {us}");
        }
    }
    // a quarter wavelength on, w is the largest
    let (_, ws) = stokes2_velocity(0.05, &lin, 0.5 * PI, 1.4);
    let (_, we) = w.velocity(0.25 * w.wavelength(), 1.4);
    assert!((ws - we).abs() < 0.02 * scale, "{ws} vs {we}");
}
