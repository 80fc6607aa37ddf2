//! The wavemakers through gencase: the case file's keys to the resolved motion, the files in
//! the case directory and the errors (docs/physics.md §8.6).

use crate::{generate, write_case, Generated};
use flume_core::case::{parse_yaml, CaseError, CaseFile};
use flume_core::layout::CaseDir;
use flume_core::paddle::{Drive, MotionSource, PaddleKind, PaddleLaw};
use flume_core::resolve::ResolvedCase;
use std::f64::consts::PI;
use std::path::Path;

fn gen_at(file: &Path, text: &str) -> Result<Generated, CaseError> {
    let case: CaseFile = parse_yaml(file, text)?;
    case.validate(file, text)?;
    generate(&case, file, text)
}

fn gen(text: &str) -> Result<Generated, CaseError> {
    gen_at(Path::new("case.yaml"), text)
}

/// A flume like the paper's, shortened, with `paddle` as its paddle block (indented 4).
fn flume(dp: f64, paddle: &str) -> String {
    format!(
        "name: t\ndp: {dp}\nrun: {{tmax: 1.0}}\nflume:\n  depth: 1.4\n  flat_length: 11.0\n  beach: {{slope: 0.1, length: 17.0}}\n  paddle:\n    height: 2.0\n{paddle}"
    )
}

/// The error gencase gives for [`flume`] at spacing `dp` with `paddle`.
fn refused(dp: f64, paddle: &str) -> CaseError {
    gen(&flume(dp, paddle)).unwrap_err()
}

/// Asserts that the error `e` names line `line` and field `field`.
#[track_caller]
fn assert_at(e: &CaseError, line: usize, field: &str) {
    assert_eq!((e.line, e.field.as_str()), (Some(line), field), "{e}");
}

/// Writes the case directory and loads its resolved case back, as the solver would.
fn written(g: &Generated) -> (tempfile::TempDir, ResolvedCase, Drive) {
    let tmp = tempfile::tempdir().unwrap();
    let dir = CaseDir::new(tmp.path().join("case"));
    write_case(g, &dir).unwrap();
    let rc = ResolvedCase::load(&dir.case_file()).unwrap();
    let drive = Drive::new(&rc.paddle.as_ref().unwrap().law, &dir.root).unwrap();
    (tmp, rc, drive)
}

/// The irregular sea through gencase's resolved motion, as the solver evaluates it: the
/// paddle's displacement sampled over two repeat periods of its steady part, its Fourier
/// amplitudes through the piston's transfer function, give back the target Hm0 within 3 % and
/// Tp within 2 %.
#[test]
fn irregular_paddle_reproduces_the_target_hm0_and_tp() {
    let (hs, tp, n) = (0.1, 1.3, 64);
    // the band [0.5, 2.5]/Tp in 64 components: df = 2 / (64 Tp), repeat 1/df = 41.6 s
    let repeat = n as f64 * tp / 2.0;
    let ramp = 2.6;
    let duration = 2.0 * repeat + 2.0 * ramp;
    let g = gen(&flume(
        0.03,
        &format!("    wave: {{kind: irregular, hs: {hs}, tp: {tp}, components: {n}, seed: 3, duration: {duration}, ramp: {ramp}}}\n"),
    ))
    .unwrap();
    let (_tmp, rc, drive) = written(&g);
    let p = rc.paddle.as_ref().unwrap();
    assert_eq!(p.source, MotionSource::Irregular);
    assert!(p.regular_wave().is_none());
    let signal = std::fs::read_to_string(_tmp.path().join("case/paddle_signal.csv")).unwrap();
    assert!(signal.starts_with("time [s],displacement [m]\n"));
    // sample the steady part: two repeat periods after the start ramp
    let dt = 0.02;
    let m = (2.0 * repeat / dt).round() as usize;
    let xs: Vec<f64> = (0..m)
        .map(|i| drive.position(ramp + i as f64 * dt))
        .collect();
    let window = m as f64 * dt;
    let d = 1.4;
    let (mut m0, mut best) = (0.0, (0.0, 0.0));
    // bins k / window up to 3 / Tp
    for k in 1..(3.0 / tp * window) as usize {
        let f = k as f64 / window;
        let (mut re, mut im) = (0.0, 0.0);
        for (i, x) in xs.iter().enumerate() {
            let th = 2.0 * PI * f * (ramp + i as f64 * dt);
            re += x * th.cos();
            im += x * th.sin();
        }
        let amp = 2.0 * (re * re + im * im).sqrt() / m as f64;
        let kw = flume_core::waves::wavenumber(2.0 * PI * f, d, 9.81);
        let a = amp * flume_core::wavegen::transfer::piston(kw * d);
        m0 += 0.5 * a * a;
        if a > best.1 {
            best = (f, a);
        }
    }
    let hm0 = 4.0 * f64::sqrt(m0);
    let tp_found = 1.0 / best.0;
    eprintln!(
        "irregular through gencase: Hm0 {hm0:.5} m ({:+.2} %), Tp {tp_found:.4} s ({:+.2} %)",
        100.0 * (hm0 / hs - 1.0),
        100.0 * (tp_found / tp - 1.0)
    );
    assert!((hm0 / hs - 1.0).abs() < 0.03, "Hm0 {hm0}");
    assert!((tp_found / tp - 1.0).abs() < 0.02, "Tp {tp_found}");
}

/// A motion file: gencase copies its samples into the case directory, the solver's law
/// follows the sampled smooth function within the interpolation error at the mid-points, in
/// value and in derivative, and the ramp is applied.
#[test]
fn a_motion_file_is_followed_within_interpolation_error() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, period, dt) = (0.05, 1.3, 0.01);
    let w = 2.0 * PI / period;
    let f = |t: f64| a * (w * t).sin() * (1.0 - (-t).exp());
    let df = |t: f64| a * (w * (w * t).cos() * (1.0 - (-t).exp()) + (w * t).sin() * (-t).exp());
    let mut csv = String::from("time [s],displacement [m]\n");
    for i in 0..=1000 {
        let t = i as f64 * dt;
        csv.push_str(&format!("{t:.6},{:.12}\n", f(t)));
    }
    std::fs::write(tmp.path().join("motion.csv"), csv).unwrap();
    let case_file = tmp.path().join("case.yaml");
    let text = flume(
        0.05,
        "    motion: file\n    file: motion.csv\n    ramp: 1.0\n",
    );
    let g = gen_at(&case_file, &text).unwrap();
    let (_t, rc, drive) = written(&g);
    let p = rc.paddle.as_ref().unwrap();
    assert_eq!(p.source, MotionSource::File);
    let (mut ev, mut ed) = (0.0f64, 0.0f64);
    for i in 0..1000 {
        let t = (i as f64 + 0.5) * dt;
        let (r, dr) = flume_core::wavegen::ramp(t, 1.0);
        ev = ev.max((drive.position(t) - r * f(t)).abs());
        ed = ed.max((drive.velocity(t) - (dr * f(t) + r * df(t))).abs());
    }
    eprintln!(
        "motion file at dt = {dt} s: value error {:.2e} of the amplitude, velocity error {:.2e} of a omega",
        ev / a,
        ed / (a * w)
    );
    assert!(ev < 1e-3 * a, "value error {ev:e}");
    assert!(ed < 0.02 * a * w, "velocity error {ed:e}");
    // at rest before the first sample's ramp, and held after the last
    assert_eq!(drive.position(0.0), 0.0);
    assert!((drive.position(20.0) - f(10.0)).abs() < 1e-9);
}

/// Bad motion files: errors name the file, the line and the column.
#[test]
fn bad_motion_files_name_file_line_and_field() {
    let tmp = tempfile::tempdir().unwrap();
    let case_file = tmp.path().join("case.yaml");
    let try_file = |csv: &str| {
        std::fs::write(tmp.path().join("m.csv"), csv).unwrap();
        gen_at(
            &case_file,
            &flume(0.05, "    motion: file\n    file: m.csv\n"),
        )
        .unwrap_err()
    };
    let e = try_file("time [s],displacement [m]\n0,0\n0.1,0.01\n0.1,0.02\n0.3,0\n");
    assert!(e.file.ends_with("m.csv"), "{e}");
    assert_at(&e, 4, "time [s]");
    let e = try_file("time [s],displacement [m]\n0,0\n0.1,nan\n0.2,0\n");
    assert_eq!((e.line, e.column), (Some(3), Some(2)), "{e}");
    let e = try_file("time [s],displacement [m]\n0,0\n");
    assert!(e.message.contains("at least 3"), "{e}");
    // a stroke that reaches the beach at x = 11 m: the line of the farthest row
    let e = try_file("time [s],displacement [m]\n0,0\n1,0.5\n2,12\n3,0\n");
    assert!(e.file.ends_with("m.csv"), "{e}");
    assert_at(&e, 4, "displacement [m]");
    assert!(e.message.contains("reaches the beach"), "{e}");
    // one that leaves the tank behind a given back_length
    std::fs::write(tmp.path().join("m.csv"), "t,x\n0,0\n1,-0.4\n2,0.1\n").unwrap();
    let e = gen_at(
        &case_file,
        &flume(0.05, "    motion: file\n    file: m.csv\n")
            .replace("flume:\n", "flume:\n  back_length: 0.3\n"),
    )
    .unwrap_err();
    assert_at(&e, 3, "x");
    assert!(e.message.contains("leaves the tank"), "{e}");
    // a missing file: the file named
    let e = gen_at(
        &case_file,
        &flume(0.05, "    motion: file\n    file: none.csv\n"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("none.csv"), "{e}");
}

/// The case file's new keys: what each kind needs and refuses, and the resolution rule.
#[test]
fn wave_keys_are_checked_by_kind() {
    // (dp, the paddle block, the field the error names, words of its message; None: either)
    for (dp, paddle, field, words) in [
        (
            0.03,
            "    wave: {kind: irregular, hs: 0.1, tp: 1.3}\n",
            None,
            Some("needs `duration:`"),
        ),
        (
            0.03,
            "    wave: {kind: irregular, hs: 0.1, tp: 1.3, duration: 30, period: 1}\n",
            Some("flume.paddle.wave.period"),
            Some("regular waves only"),
        ),
        (
            0.03,
            "    wave: {kind: solitary, height: 1.2}\n",
            Some("flume.paddle.wave.height"),
            Some("0.78"),
        ),
        // the resolution rule: Hs under 3 dp, a wavelength at Tp under 20 dp
        (
            0.04,
            "    wave: {kind: irregular, hs: 0.1, tp: 1.3, duration: 30}\n",
            Some("flume.paddle.wave.hs"),
            Some("3 dp"),
        ),
        (
            0.03,
            "    wave: {kind: irregular, hs: 0.2, tp: 0.6, duration: 30}\n",
            Some("flume.paddle.wave.tp"),
            Some("20 dp"),
        ),
        (
            0.03,
            "    wave: {kind: focused, amplitude: 0.05, tp: 1.3, focus_x: 5}\n",
            None,
            Some("needs `focus_t:`"),
        ),
        (
            0.05,
            "    kind: flap\n    wave: {height: 0.1, period: 1.3}\n",
            Some("flume.paddle.kind"),
            None,
        ),
        (
            0.05,
            "    kind: flap\n    hinge: 1.5\n    wave: {height: 0.1, period: 1.3}\n",
            Some("flume.paddle.hinge"),
            None,
        ),
        (
            0.05,
            "    kind: flap\n    hinge: 0.2\n    wave: {kind: solitary, height: 0.1}\n",
            Some("flume.paddle.wave.kind"),
            None,
        ),
        (
            0.05,
            "    hinge: 0.2\n    wave: {height: 0.1, period: 1.3}\n",
            Some("flume.paddle.hinge"),
            None,
        ),
        (
            0.05,
            "    motion: file\n",
            Some("flume.paddle.motion"),
            None,
        ),
    ] {
        let e = refused(dp, paddle);
        if let Some(field) = field {
            assert_eq!(e.field, field, "{paddle}: {e}");
        }
        if let Some(words) = words {
            assert!(e.message.contains(words), "{paddle}: {e}");
        }
    }
}

/// The flap: the plate below a hinge above the bed is fixed, the rest moves; the law is the
/// first-order Biesel angle, whose top excursion the stroke check uses.
#[test]
fn flap_geometry_and_law() {
    let g = gen(&flume(
        0.05,
        "    kind: flap\n    hinge: 0.3\n    wave: {height: 0.1, period: 1.3}\n",
    ))
    .unwrap();
    let rc = &g.resolved;
    let p = rc.paddle.as_ref().unwrap();
    assert_eq!(p.kind, PaddleKind::Flap);
    assert_eq!(p.hinge_point(), Some([0.0, 0.3]));
    let PaddleLaw::Components(c) = &p.law else {
        panic!("a flap's regular wave is one component")
    };
    assert_eq!(c.lever, Some(1.4 - 0.3));
    let wave = flume_core::waves::LinearWave::new(1.3, 1.4, 9.81);
    let tf = flume_core::wavegen::transfer::flap(wave.k, 1.4, 0.3);
    assert!((c.components[0].amplitude - 0.05 / tf).abs() < 1e-12);
    let ps = &g.particles;
    let mut moving_low = f64::INFINITY;
    let mut fixed_in_plate = 0;
    for i in 0..ps.len() {
        let [x, z] = ps.pos[i];
        if x < 0.0 && x > -0.2 && z > 0.0 {
            match ps.kind[i] {
                flume_core::Kind::Moving => moving_low = moving_low.min(z),
                flume_core::Kind::Fixed if z < 0.3 => fixed_in_plate += 1,
                _ => {}
            }
        }
    }
    assert!(
        moving_low > 0.3,
        "nothing below the hinge moves: {moving_low}"
    );
    assert!(
        fixed_in_plate > 0,
        "the plate below the hinge is a fixed wall"
    );
    // order 2: the second harmonic of docs/physics.md §8.6.2 (Wavemaker::second_order_amplitude)
    // as a second component at 2 omega, sin(2 theta); with mDBC the flap is accepted
    let g = gen(&flume(
        0.05,
        "    kind: flap\n    hinge: 0.3\n    wave: {height: 0.1, period: 1.3, order: 2}\n",
    )
    .replace("run:", "constants: {boundary: mdbc}\nrun:"))
    .unwrap();
    let p = g.resolved.paddle.as_ref().unwrap();
    let PaddleLaw::Components(c2) = &p.law else {
        panic!("a flap's regular wave is a component law")
    };
    assert_eq!(c2.components.len(), 2);
    assert_eq!(c2.components[0], c.components[0]);
    let e2 = flume_core::wavegen::Wavemaker::Flap { hinge_height: 0.3 }
        .second_order_amplitude(wave.k, 1.4, 0.1);
    let s2 = c2.components[1];
    assert!(
        e2 != 0.0 && (s2.amplitude - e2).abs() < 1e-15,
        "{s2:?} vs {e2}"
    );
    assert!((s2.omega - 2.0 * wave.omega).abs() < 1e-12);
    assert!((s2.phase + 0.5 * PI).abs() < 1e-12);
    // a hinge below the bed: all of the plate moves
    let g = gen(&flume(
        0.05,
        "    kind: flap\n    hinge: -0.5\n    wave: {height: 0.1, period: 1.3}\n",
    ))
    .unwrap();
    assert!(g.resolved.counts.moving > 0);
    // the stroke check at the flap's top: a huge wave's angle reaches the beach
    let e = gen(&flume(
        0.05,
        "    kind: flap\n    hinge: 0.0\n    wave: {height: 0.9, period: 12}\n",
    )
    .replace("flat_length: 11.0", "flat_length: 1.5"))
    .unwrap_err();
    assert!(e.message.contains("reaches the beach"), "{e}");
}

/// A focused group through gencase's resolved components: the linear far field of the paddle
/// components (each through the piston's transfer function, as the solver's law drives them)
/// reaches the crest amplitude A at the focus, and the written signal is the law's.
#[test]
fn focused_group_focuses_through_the_resolved_law() {
    let (a, tp, xf, tf) = (0.05, 1.3, 6.0, 20.0);
    let g = gen(&flume(
        0.03,
        &format!(
            "    wave: {{kind: focused, amplitude: {a}, tp: {tp}, focus_x: {xf}, focus_t: {tf}}}\n"
        ),
    ))
    .unwrap();
    let (tmp, rc, drive) = written(&g);
    let p = rc.paddle.as_ref().unwrap();
    assert_eq!(p.source, MotionSource::Focused);
    let PaddleLaw::Components(c) = &p.law else {
        panic!("a focused group is a component sum")
    };
    assert_eq!(c.duration, Some(2.0 * tf));
    let d = 1.4;
    let eta = |x: f64, t: f64| -> f64 {
        c.components
            .iter()
            .map(|s| {
                let k = flume_core::waves::wavenumber(s.omega, d, 9.81);
                let tf = flume_core::wavegen::transfer::piston(k * d);
                s.amplitude * tf * (s.omega * t + s.phase + 0.5 * PI - k * x).cos()
            })
            .sum()
    };
    let at_focus = eta(xf, tf);
    eprintln!("focused: eta at the focus {at_focus:.5} m (A = {a} m)");
    assert!(
        (at_focus / a - 1.0).abs() < 1e-6,
        "eta at the focus {at_focus}"
    );
    assert!(eta(xf, tf + 5.0 * tp).abs() < 0.3 * a);
    // the written signal is the law, sampled
    let csv = std::fs::read_to_string(tmp.path().join("case/paddle_signal.csv")).unwrap();
    let row: Vec<f64> = csv
        .lines()
        .nth(1 + 1500)
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    assert!((row[1] - drive.position(row[0])).abs() < 1e-8, "{row:?}");
}

#[test]
fn absorption_is_resolved_with_its_defaults_and_refused_where_it_cannot_work() {
    let g = gen(&flume(
        0.05,
        "    wave: {height: 0.2, period: 2.0}\n    absorption: {filter: 0.05}\n",
    ))
    .unwrap();
    let (_tmp, rc, _) = written(&g);
    let p = rc.paddle.as_ref().unwrap();
    let a = p.absorption.expect("resolved absorption");
    assert_eq!(a.offset, 0.7);
    assert!((a.interval - 2.0 / 50.0).abs() < 1e-12);
    assert_eq!(a.filter, 0.05);
    assert!((a.drift - 10.0).abs() < 1e-12);
    // the travel of the law itself, and the linear celerity at its period
    let travel = p.law.range(None)[1] - p.law.range(None)[0];
    assert!((a.max_stroke - travel).abs() < 1e-12);
    assert!((a.celerity - p.wavelength / 2.0).abs() < 1e-12);
    // without the key: none
    let g = gen(&flume(0.05, "    wave: {height: 0.2, period: 2.0}\n")).unwrap();
    assert!(g.resolved.paddle.as_ref().unwrap().absorption.is_none());

    let err = |paddle: &str| refused(0.05, paddle);
    let e = err("    kind: flap\n    hinge: 0.2\n    wave: {height: 0.1, period: 1.3}\n    absorption: {}\n");
    assert_eq!(e.field, "flume.paddle.absorption");
    assert!(e.message.contains("piston only"), "{e}");
    let e = err("    wave: {height: 0.2, period: 2.0}\n    absorption: {offset: -1}\n");
    assert_eq!(e.field, "flume.paddle.absorption.offset");
    let e = err("    wave: {height: 0.2, period: 2.0}\n    absorption: {offset: 20}\n");
    assert_eq!(e.field, "flume.paddle.absorption.offset");
    let e = err("    wave: {height: 0.2, period: 2.0}\n    absorption: {delay: 1}\n");
    assert!(e.message.contains("delay"), "{e}");
}

/// The columns of a `paddle_signal.csv` text.
fn signal_rows(text: &str) -> Vec<(f64, f64)> {
    text.lines()
        .skip(1)
        .map(|l| {
            let (a, b) = l.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect()
}

/// `second_order: true` (docs/physics.md §8.6.8): the written `paddle_signal.csv` differs from
/// the first-order one by the difference-frequency terms only. Over a common period on the
/// plateau (20 s), the DFT of the difference at each difference frequency (multiples of
/// df = 0.1 Hz, several pairs in each) equals the sum over its pairs of E e^{i phase}, E
/// recomputed from the first-order case.yaml's components through
/// `subharmonic::paddle_subharmonic`, within 2e-8 m (the CSV's 9 decimals); at the
/// first-order frequencies the difference is under 2e-8 m; the resolved law's range grows by
/// sum |E|, and the solver's law follows the CSV.
#[test]
fn second_order_adds_the_difference_frequency_terms_to_the_signal() {
    use flume_core::wavegen::irregular::PaddleComponent;
    use flume_core::wavegen::subharmonic::paddle_subharmonic;
    use flume_core::wavegen::{transfer, Wavemaker};
    let wave = |extra: &str| {
        format!("    wave: {{kind: irregular, hs: 0.12, tp: 1.3, components: 8, f_min: 0.4, f_max: 1.2, seed: 5, duration: 24, ramp: 2{extra}}}\n")
    };
    let first = gen(&flume(0.03, &wave(""))).unwrap();
    let second = gen(&flume(0.03, &wave(", second_order: true"))).unwrap();
    let (d, g) = (1.4, 9.81);
    let law = |r: &Generated| match &r.resolved.paddle.as_ref().unwrap().law {
        PaddleLaw::Components(c) => c.clone(),
        other => panic!("{other:?}"),
    };
    let (l1, l2) = (law(&first), law(&second));
    assert!(l1.second_order.is_empty());
    assert_eq!(l2.second_order.len(), 8 * 7 / 2);
    assert_eq!(l1.components, l2.components);
    // the expected terms from the first-order components alone
    let comps: Vec<PaddleComponent> = l1
        .components
        .iter()
        .map(|c| {
            let k = flume_core::waves::wavenumber(c.omega, d, g);
            let tf = transfer::piston(k * d);
            PaddleComponent {
                f: c.omega / (2.0 * PI),
                omega: c.omega,
                k,
                wave_amplitude: c.amplitude * tf,
                transfer: tf,
                amplitude: c.amplitude,
                phase: c.phase,
            }
        })
        .collect();
    let mut bins = [(0.0f64, 0.0f64); 8];
    let mut total = 0.0;
    for (i, n) in comps.iter().enumerate() {
        for m in &comps[..i] {
            let (n, m) = if n.omega > m.omega { (n, m) } else { (m, n) };
            let e = paddle_subharmonic(Wavemaker::Piston, (n, m), d, g);
            let ph = n.phase - m.phase - PI / 2.0;
            let bin = ((n.f - m.f) / 0.1).round() as usize;
            bins[bin].0 += e * ph.cos();
            bins[bin].1 += e * ph.sin();
            total += e.abs();
        }
    }
    let s1 = signal_rows(first.paddle_signal.as_deref().unwrap());
    let s2 = signal_rows(second.paddle_signal.as_deref().unwrap());
    assert_eq!(s1.len(), s2.len());
    let window: Vec<(f64, f64)> = s1
        .iter()
        .zip(&s2)
        .filter(|(a, _)| a.0 >= 2.0 - 1e-9 && a.0 < 22.0 - 1e-9)
        .map(|(a, b)| (a.0, b.1 - a.1))
        .collect();
    assert_eq!(window.len(), 2000);
    let dft = |f: f64| {
        let (mut re, mut im) = (0.0, 0.0);
        for &(t, x) in &window {
            re += x * (2.0 * PI * f * t).cos();
            im -= x * (2.0 * PI * f * t).sin();
        }
        let m = window.len() as f64;
        (2.0 * re / m, 2.0 * im / m)
    };
    let mut largest = 0.0f64;
    for (bin, want) in bins.iter().enumerate().skip(1) {
        let got = dft(0.1 * bin as f64);
        let err = (got.0 - want.0).hypot(got.1 - want.1);
        largest = largest.max(want.0.hypot(want.1));
        assert!(err < 2e-8, "df x {bin}: {got:?} vs {want:?}");
    }
    for c in &comps {
        let (re, im) = dft(c.f);
        assert!(re.hypot(im) < 2e-8, "f {}: {re} {im}", c.f);
    }
    eprintln!(
        "second order through gencase: largest difference-frequency amplitude {:.3} mm, sum |E| {:.3} mm",
        1e3 * largest,
        1e3 * total
    );
    assert!(largest > 1e-4, "{largest}");
    let r = |g: &Generated| g.resolved.paddle.as_ref().unwrap().law.range(None);
    assert!((r(&second)[1] - r(&first)[1] - total).abs() < 1e-12);
    // the solver's law is the written signal
    let (_tmp, _rc, drive) = written(&second);
    for &(t, x) in s2.iter().step_by(97) {
        assert!((drive.position(t) - x).abs() < 1e-9, "t {t}");
    }
}

/// `second_order` is refused with its file, line and field for a kind it does not apply to
/// and for more components than its pairs allow; a flap takes it.
#[test]
fn second_order_is_checked_where_it_is_written() {
    let file = Path::new("bad_flume.yaml");
    let e = gen_at(
        file,
        &flume(
            0.03,
            "    wave:\n      kind: regular\n      height: 0.1\n      period: 1.3\n      second_order: true\n",
        ),
    )
    .unwrap_err();
    assert_eq!(e.file, file);
    assert_at(&e, 14, "flume.paddle.wave.second_order");
    assert!(e.message.contains("irregular and focused"), "{e}");
    let e = refused(
        0.03,
        "    wave: {kind: solitary, height: 0.2, second_order: false}\n",
    );
    assert_eq!(e.field, "flume.paddle.wave.second_order", "{e}");
    let e = refused(
        0.03,
        "    wave:\n      kind: irregular\n      hs: 0.1\n      tp: 1.3\n      duration: 30\n      components: 201\n      second_order: true\n",
    );
    assert_at(&e, 15, "flume.paddle.wave.components");
    assert!(e.message.contains("at most 200"), "{e}");
    // the focused default of 64 components is within the limit, a flap too
    let g = gen(&flume(
        0.03,
        "    kind: flap\n    hinge: 0.0\n    wave: {kind: focused, amplitude: 0.08, tp: 1.3, focus_x: 6.0, focus_t: 12.0, second_order: true}\n",
    ))
    .unwrap();
    let PaddleLaw::Components(c) = &g.resolved.paddle.as_ref().unwrap().law else {
        panic!()
    };
    assert_eq!(c.second_order.len(), 64 * 63 / 2);
    assert!(c.lever.is_some());
}
