//! post e2e tests: the real `post` binary on synthetic frames in a temp dir, its CSV read back
//! with the csv crate and checked against the analytic fields the frames were built from.
//!
//! The frames are written here by hand as legacy binary VTK (big-endian POLYDATA, the layout
//! the solver writes), and case.yaml as JSON (YAML's subset), so these tests depend only on
//! the files' formats, not on the other programs.

use crate::harness::{assert_contains, python_on, read_csv, run, run_ok};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const DP: f64 = 0.02;
const DEPTH: f64 = 0.5;
const AMP: f64 = 0.03; // wave amplitude [m]
const PERIOD: f64 = 1.0; // [s]
const LENGTH: f64 = 1.0; // [m]
const X_END: f64 = 4.0;

fn eta(x: f64, t: f64) -> f64 {
    AMP * (2.0 * PI * (x / LENGTH - t / PERIOD)).cos()
}
fn u_of(x: f64, z: f64) -> f64 {
    0.1 + 0.2 * z + 0.01 * x
}
fn v_of(x: f64, z: f64) -> f64 {
    0.05 * x - 0.03 * z
}
fn p_of(x: f64, z: f64) -> f64 {
    1000.0 * 9.81 * (DEPTH - z) + 50.0 * x
}

struct P {
    x: f64,
    z: f64,
    u: f32,
    v: f32,
    rho: f32,
    p: f32,
    kind: u8,
}

/// Every point array a frame may hold.
const ALL_ARRAYS: [&str; 4] = ["Vel", "Rhop", "Press", "Type"];

/// Legacy binary VTK, big-endian, as the solver writes (points as (x, 0, z) doubles), with only
/// the point `arrays` (of [`ALL_ARRAYS`]), as a run with `run.output_arrays` writes.
fn write_vtk_with(path: &Path, t: f64, ps: &[P], arrays: &[&str]) {
    let n = ps.len();
    let mut b: Vec<u8> = Vec::new();
    b.extend_from_slice(format!("# vtk DataFile Version 4.2\nopenflume particles t={t:.9}\nBINARY\nDATASET POLYDATA\nPOINTS {n} double\n").as_bytes());
    for p in ps {
        for c in [p.x, 0.0, p.z] {
            b.extend_from_slice(&c.to_be_bytes());
        }
    }
    b.extend_from_slice(format!("\nVERTICES {n} {}\n", 2 * n).as_bytes());
    for i in 0..n as i32 {
        b.extend_from_slice(&1i32.to_be_bytes());
        b.extend_from_slice(&i.to_be_bytes());
    }
    b.extend_from_slice(format!("\nPOINT_DATA {n}\n").as_bytes());
    if arrays.contains(&"Vel") {
        b.extend_from_slice(b"VECTORS Vel float\n");
        for p in ps {
            for c in [p.u, 0.0, p.v] {
                b.extend_from_slice(&c.to_be_bytes());
            }
        }
        b.push(b'\n');
    }
    for (name, f) in [("Rhop", 0usize), ("Press", 1)] {
        if !arrays.contains(&name) {
            continue;
        }
        b.extend_from_slice(format!("SCALARS {name} float 1\nLOOKUP_TABLE default\n").as_bytes());
        for p in ps {
            b.extend_from_slice(&(if f == 0 { p.rho } else { p.p }).to_be_bytes());
        }
        b.push(b'\n');
    }
    if arrays.contains(&"Type") {
        b.extend_from_slice(b"SCALARS Type unsigned_char 1\nLOOKUP_TABLE default\n");
        b.extend(ps.iter().map(|p| p.kind));
        b.push(b'\n');
    }
    std::fs::write(path, b).unwrap();
}

/// case.yaml for a flat tank of still-water depth DEPTH, spacing DP, coefh 1.2.
fn write_case_yaml(dir: &Path) {
    let h = 1.2 * 2f64.sqrt() * DP;
    let c0 = 10.0 * (9.81 * DEPTH).sqrt();
    let case = serde_json::json!({
        "format": "openflume-resolved-case",
        "version": flume_core::resolve::RESOLVED_VERSION,
        "name": "synthetic-wave",
        "source": "synthetic.yaml",
        "dp": DP,
        "constants": {"coefh": 1.2, "hdp": h / DP, "hswl": DEPTH},
        "derived": {
            "h": h, "hdp": h / DP, "support": 2.0 * h, "c0": c0, "b": c0 * c0 * 1000.0 / 7.0,
            "mass": 1000.0 * DP * DP, "dt_initial": 0.1 * h / c0, "dt_min": 0.05 * h / c0, "steps_estimate": 1000
        },
        "run": {},
        "gauges": {},
        "domain": {"min": [-0.2, -0.2], "max": [X_END + 0.2, 1.2]},
        "still_water_level": DEPTH,
        "counts": {"fluid": 1, "fixed": 0, "moving": 0, "total": 1},
        "estimates": {"memory_mb": 0.0, "frame_mb": 0.0, "frames": 0, "disk_mb": 0.0},
        "particles": "initial.vtk",
        "conventions": "synthetic"
    });
    std::fs::write(
        dir.join("case.yaml"),
        serde_json::to_string_pretty(&case).unwrap(),
    )
    .unwrap();
}

/// A case directory with frames every 0.05 s from 0 to 3 s: a lattice column every dp whose
/// rows hang from the surface eta(x, t) (so the column's surface, top row + dp/2, is exactly
/// on it), over three rows of bed particles, with linear u, v, p fields.
fn synthetic_case(root: &Path) -> PathBuf {
    synthetic_case_with(root, 60, &ALL_ARRAYS)
}

/// [`synthetic_case`] with frames 0 to `last` only, holding only the point `arrays`.
fn synthetic_case_with(root: &Path, last: usize, arrays: &[&str]) -> PathBuf {
    let times = (0..=last).map(|k| k as f64 * 0.05);
    frames_case(root, times, arrays, |t, x, ps| {
        let top = DEPTH + eta(x, t);
        let mut z = top - 0.5 * DP;
        while z > 0.25 * DP {
            ps.push(P {
                x,
                z,
                u: u_of(x, z) as f32,
                v: v_of(x, z) as f32,
                rho: 1000.0,
                p: p_of(x, z) as f32,
                kind: 0,
            });
            z -= DP;
        }
    })
}

/// A case directory `root/case` with frames at `times` holding the point `arrays`: in each, a
/// column every DP along the flume of three bed particles and the fluid ones `fluid(t, x, ps)`
/// pushes.
fn frames_case(
    root: &Path,
    times: impl IntoIterator<Item = f64>,
    arrays: &[&str],
    mut fluid: impl FnMut(f64, f64, &mut Vec<P>),
) -> PathBuf {
    let case = root.join("case");
    std::fs::create_dir_all(case.join("frames")).unwrap();
    write_case_yaml(&case);
    let mut series = Vec::new();
    for (k, t) in times.into_iter().enumerate() {
        let mut ps = Vec::new();
        let cols = (X_END / DP).round() as usize;
        for i in 0..cols {
            let x = (i as f64 + 0.5) * DP;
            for j in 0..3 {
                ps.push(P {
                    x,
                    z: -(j as f64 + 0.5) * DP,
                    u: 0.0,
                    v: 0.0,
                    rho: 1000.0,
                    p: 0.0,
                    kind: 1,
                });
            }
            fluid(t, x, &mut ps);
        }
        let name = format!("part_{k:04}.vtk");
        write_vtk_with(&case.join("frames").join(&name), t, &ps, arrays);
        series.push(serde_json::json!({"name": name, "time": t}));
    }
    let idx = serde_json::json!({"file-series-version": "1.0", "files": series});
    std::fs::write(case.join("frames/parts.vtk.series"), idx.to_string()).unwrap();
    case
}

const LINES: &str = "case: case
probes:
  - {name: gauges, kind: elevation, x: [1.0, 1.5, 2.0, 2.25]}
  - {name: pts, kind: points, points: [[2.0, 0.2], [1.37, 0.31], [2.0, 0.9]], variables: [u, v, pressure, density]}
  - {name: col, kind: vertical, x: [3.0], z_range: [0.1, 0.7], count: 7}
waves: {probes: gauges, window: [1.0, 3.0]}
crests:
  - {time: 1.0, x_range: [0.3, 3.7]}
";

fn num(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: `{s}`"))
}

#[test]
fn post_probes_a_synthetic_wave_into_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let case = synthetic_case(tmp.path());
    std::fs::write(tmp.path().join("lines.yaml"), LINES).unwrap();
    let out = run_ok("post", &["lines.yaml"], tmp.path());
    assert!(out.contains("waves by zero down-crossing"), "{out}");
    let post = case.join("post");

    // Elevation gauges: one row per frame, one column per gauge, against the analytic surface.
    let (h, rows) = read_csv(&post.join("gauges.csv"), b',');
    assert_eq!(
        h,
        [
            "time [s]",
            "eta at x=1 m [m]",
            "eta at x=1.5 m [m]",
            "eta at x=2 m [m]",
            "eta at x=2.25 m [m]"
        ]
    );
    assert_eq!(rows.len(), 61);
    let xs = [1.0, 1.5, 2.0, 2.25];
    let mut worst: f64 = 0.0;
    for r in &rows {
        let t = num(&r[0]);
        for (k, x) in xs.iter().enumerate() {
            worst = worst.max((num(&r[k + 1]) - eta(*x, t)).abs());
        }
    }
    // The columns' surfaces lie exactly on eta; the kernel-sum crossing (threshold 0.5) finds
    // it within 0.15 dp despite the slope (a k dp = 0.19 dp between neighbouring columns).
    assert!(worst < 0.15 * DP, "worst elevation error {} dp", worst / DP);
    let (h, pts) = read_csv(&post.join("gauges_points.csv"), b',');
    assert_eq!(h, ["point", "label", "x [m]", "z_from [m]", "z_to [m]"]);
    assert_eq!(pts.len(), 4);
    assert_eq!(num(&pts[3][2]), 2.25);

    // Points: u, v, p, density against the linear fields; a point above the water is empty.
    let (h, rows) = read_csv(&post.join("pts.csv"), b',');
    assert_eq!(h.len(), 1 + 3 * 4);
    // the solver's vocabulary and header style, the point's coordinates in the header
    assert_eq!(h[1], "u at (x=2 z=0.2) m [m/s]");
    assert_eq!(h[2], "w at (x=2 z=0.2) m [m/s]");
    assert_eq!(h[3], "p at (x=2 z=0.2) m [Pa]");
    assert_eq!(h[4], "density at (x=2 z=0.2) m [kg/m^3]");
    assert_eq!(h[5], "u at (x=1.37 z=0.31) m [m/s]");
    let pts = [[2.0, 0.2], [1.37, 0.31]];
    for r in &rows {
        for (i, q) in pts.iter().enumerate() {
            let (u, v, p, rho) = (
                num(&r[1 + 4 * i]),
                num(&r[2 + 4 * i]),
                num(&r[3 + 4 * i]),
                num(&r[4 + 4 * i]),
            );
            // columns shifted against each other by the surface: the lattice is not regular,
            // so Shepard interpolation of a linear field is exact only to about 1e-2 dp |grad f|
            assert!(
                (u - u_of(q[0], q[1])).abs() < 1e-2 * DP * 0.2,
                "u {u} at {q:?}"
            );
            assert!(
                (v - v_of(q[0], q[1])).abs() < 1e-2 * DP * 0.06,
                "v {v} at {q:?}"
            );
            assert!(
                (p - p_of(q[0], q[1])).abs() < 1e-2 * DP * 9810.0,
                "p {p} at {q:?}"
            );
            assert_eq!(rho, 1000.0);
        }
        // (2.0, 0.9) is 0.37 m above the surface: no fluid, so empty cells, never 0
        assert!(
            r[9..13].iter().all(|c| c.is_empty()),
            "above the water: {:?}",
            &r[9..13]
        );
    }

    // The vertical line: points in the water have values, those above it are empty.
    let (h, rows) = read_csv(&post.join("col.csv"), b',');
    assert_eq!(h[1], "u at (x=3 z=0.1) m [m/s]");
    assert_eq!(h.len(), 1 + 7 * 3);
    for r in &rows {
        let t = num(&r[0]);
        for j in 0..7 {
            let z = 0.1 + 0.1 * j as f64;
            let cell = &r[1 + 3 * j];
            let surface = DEPTH + eta(3.0, t);
            if z < surface - 2.0 * DP {
                assert!(
                    (num(cell) - u_of(3.0, z)).abs() < 1e-3,
                    "u at z {z}, t {t}: {cell}"
                );
            } else if z > surface + 2.0 * DP {
                assert!(
                    cell.is_empty(),
                    "z {z} above the surface {surface} at t {t}: `{cell}`"
                );
            }
        }
    }

    // Wave analysis: H = 2 a and T by zero down-crossing.
    let (h, rows) = read_csv(&post.join("waves_gauges.csv"), b',');
    assert_eq!(
        &h[..5],
        ["x [m]", "samples", "mean level [m]", "waves", "H [m]"]
    );
    assert_eq!(rows.len(), 4);
    for r in &rows {
        assert!(num(&r[3]) >= 1.0, "waves {r:?}");
        let (hh, tt) = (num(&r[4]), num(&r[7]));
        assert!((hh - 2.0 * AMP).abs() < 0.05 * 2.0 * AMP, "H {hh}");
        assert!((tt - PERIOD).abs() < 0.01 * PERIOD, "T {tt}");
        assert!(num(&r[2]).abs() < 0.1 * AMP, "mean level {}", r[2]);
    }

    // Crests and troughs at t = 1 s: crests at x = n L, troughs at (n + 1/2) L.
    let (_, rows) = read_csv(&post.join("crests_t1.000.csv"), b',');
    let crests: Vec<f64> = rows
        .iter()
        .filter(|r| r[1] == "crest")
        .map(|r| num(&r[2]))
        .collect();
    let troughs: Vec<f64> = rows
        .iter()
        .filter(|r| r[1] == "trough")
        .map(|r| num(&r[2]))
        .collect();
    assert_eq!(crests.len(), 3, "{rows:?}");
    assert_eq!(troughs.len(), 4, "{rows:?}");
    for (n, x) in crests.iter().enumerate() {
        assert!(
            (x - (n + 1) as f64 * LENGTH).abs() < 2.0 * DP,
            "crest {n} at {x}"
        );
    }
    let (h, prof) = read_csv(&post.join("profiles_t1.000.csv"), b',');
    assert_eq!(h[3], "z/(d+eta) [-]");
    assert_eq!(prof.len(), 7 * 40);
    let (_, bed) = read_csv(&post.join("bed_t1.000.csv"), b',');
    assert_eq!(
        bed.len(),
        3 * 40,
        "a bed line from each crest to the next trough"
    );
    let bed_z = 1.2 * 2f64.sqrt() * DP;
    assert!(bed.iter().all(|r| (num(&r[2]) - bed_z).abs() < 1e-6));

    // The rest of the output exists: probe VTK series, plots, ParaView script, summary.
    for f in [
        "vtk/gauges.vtk.series",
        "vtk/pts_0060.vtk",
        "plots/gauges_eta.png",
        "plots/gauges_eta.svg",
        "plots/col_u.png",
        "plots/waves_gauges_height.png",
        "plots/profiles_t1.000_u.png",
        "open_run.py",
        "summary.txt",
    ] {
        assert!(post.join(f).is_file(), "{f} missing");
    }
    let series = std::fs::read_to_string(post.join("vtk/gauges.vtk.series")).unwrap();
    assert!(series.contains("gauges_0060.vtk"));
    if let Some((n, arrays)) = crate::harness::vtk_summary(&post.join("vtk/pts_0010.vtk")) {
        assert_eq!(n, 3);
        assert!(
            arrays.contains(&"Vel".to_string()) && arrays.contains(&"p".to_string()),
            "{arrays:?}"
        );
    }
}

/// A probes file of two gauges (x = 1 and 2.25 m) whose waves are analysed over `window`, then
/// the `extra` lines.
fn two_gauges_with_waves(window: &str, extra: &str) -> String {
    format!("case: case\nprobes:\n  - {{name: gauges, kind: elevation, x: [1.0, 2.25]}}\nwaves: {{probes: gauges, window: {window}}}\n{extra}")
}

#[test]
fn post_writes_the_spectra_of_the_wave_gauges() {
    // 10 s of the regular wave (a = 0.03 m, T = 1 s) at frames every 0.05 s: 4 segments of 4 s,
    // the wave on a bin. Hm0 = 2 sqrt(2) a within 5 %, Tp = T within 2 %, H1/3 = Hmax = 2 a and
    // Tz = T as the zero crossing gives them; the short default window elsewhere is skipped.
    let tmp = tempfile::tempdir().unwrap();
    let case = synthetic_case_with(tmp.path(), 200, &ALL_ARRAYS);
    let lines = two_gauges_with_waves("[0.0, 10.0]", "");
    std::fs::write(tmp.path().join("lines.yaml"), lines).unwrap();
    run_ok("post", &["lines.yaml", "--decimal-comma"], tmp.path());
    let post = case.join("post");
    let summary = std::fs::read_to_string(post.join("summary.txt")).unwrap();
    assert!(!summary.contains("no spectrum"), "{summary}");
    assert!(summary.contains("wave spectra (Welch"), "{summary}");
    let (h, rows) = read_csv(&post.join("waves_spectra.csv"), b';');
    let col = |name: &str| {
        h.iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("{name}: {h:?}"))
    };
    let n = |s: &str| num(&s.replace(',', "."));
    assert_eq!(rows.len(), 2);
    let hm0 = 2.0 * 2f64.sqrt() * AMP;
    for (r, x) in rows.iter().zip([1.0, 2.25]) {
        assert_eq!(n(&r[col("x [m]")]), x);
        assert_eq!(r[col("segments")], "4");
        let v = n(&r[col("Hm0 [m]")]);
        assert!((v / hm0 - 1.0).abs() < 0.05, "Hm0 {v} vs {hm0}");
        let v = n(&r[col("Tp [s]")]);
        assert!((v / PERIOD - 1.0).abs() < 0.02, "Tp {v}");
        for c in ["Tm01 [s]", "Tm02 [s]", "Tz [s]"] {
            let v = n(&r[col(c)]);
            assert!((v / PERIOD - 1.0).abs() < 0.03, "{c} {v}");
        }
        for c in ["H1/3 [m]", "Hmax [m]", "Hrms [m]"] {
            let v = n(&r[col(c)]);
            assert!((v / (2.0 * AMP) - 1.0).abs() < 0.05, "{c} {v}");
        }
        assert!(n(&r[col("waves")]) >= 9.0);
    }
    let (h, rows) = read_csv(&post.join("waves_spectrum.csv"), b';');
    assert_eq!(h[0], "f at x=1 m [Hz]");
    assert_eq!(h[3], "S at x=2.25 m [m^2/Hz]");
    assert_eq!(rows.len(), 41, "bins 0 to 10 Hz every 0.25 Hz");
    assert!(post.join("plots/waves_spectrum.png").is_file());

    // the first test's window of 2 s: no spectrum, one warning, no file
    let short = two_gauges_with_waves("[1.0, 3.0]", "output: short\n");
    std::fs::write(tmp.path().join("short.yaml"), short).unwrap();
    let out = run("post", &["short.yaml"], tmp.path());
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    let warned: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("post: warning: waves: 2 of 2 gauges get no spectrum"))
        .collect();
    assert_eq!(warned.len(), 1, "{err}");
    assert!(!tmp.path().join("short/waves_spectra.csv").exists());
    assert!(tmp.path().join("short/waves_gauges.csv").is_file());
}

#[test]
fn post_plots_every_gauge_with_rounded_times_and_the_solvers_gauges() {
    let tmp = tempfile::tempdir().unwrap();
    let case = synthetic_case_with(tmp.path(), 20, &ALL_ARRAYS);
    // the solver's own gauges, every 0.005 s, in its header style
    std::fs::create_dir_all(case.join("gauges")).unwrap();
    let mut g = String::from("time [s],eta at x=1 m [m],eta at x=2 m [m]\n");
    for i in 0..=200 {
        let t = i as f64 * 0.005;
        g.push_str(&format!("{t:.6},{:.6},{:.6}\n", eta(1.0, t), eta(2.0, t)));
    }
    std::fs::write(case.join("gauges/elevation.csv"), g).unwrap();
    // twelve gauges: more than the palette's ten colours
    let lines = "case: case\nprobes:\n  - {name: g12, kind: elevation, x: [0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0]}\n  - {name: col, kind: vertical, x: [3.0], z_range: [0.1, 0.7], count: 7}\n";
    std::fs::write(tmp.path().join("lines.yaml"), lines).unwrap();
    run_ok("post", &["lines.yaml"], tmp.path());
    let plots = case.join("post/plots");
    let svg = std::fs::read_to_string(plots.join("g12_eta.svg")).unwrap();
    for x in [
        "0.25", "0.5", "0.75", "1", "1.25", "1.5", "1.75", "2", "2.25", "2.5", "2.75", "3",
    ] {
        assert!(
            svg.contains(&format!("\nx={x} m\n")),
            "gauge x={x} missing from the legend"
        );
    }
    assert!(svg.contains("panel 2 of 2: curves 11 to 12 of 12"));
    // times in legends rounded to the frames' 0.05 s: three decimals, never more
    let col = std::fs::read_to_string(plots.join("col_u.svg")).unwrap();
    let times: Vec<&str> = col
        .lines()
        .filter(|l| l.starts_with("t = ") && l.ends_with(" s"))
        .collect();
    assert!(!times.is_empty(), "no time in the legend");
    for t in &times {
        let num = &t[4..t.len() - 2];
        assert_eq!(num.split('.').nth(1).map(str::len), Some(3), "{t}");
    }
    // the solver's gauges plotted beside
    let sg = std::fs::read_to_string(plots.join("gauges_solver_eta.svg")).unwrap();
    assert!(sg.contains("\nx=1 m\n") && sg.contains("\nx=2 m\n"));
    assert!(plots.join("gauges_solver_eta.png").is_file());
}

#[test]
fn post_long_format_with_semicolons() {
    let tmp = tempfile::tempdir().unwrap();
    synthetic_case(tmp.path());
    let lines = "case: case\ntimes: {list: [0.5, 1.0]}\nprobes:\n  - {name: pts, kind: points, points: [[2.0, 0.2], [2.0, 0.9]], variables: [u, pressure]}\n";
    std::fs::write(tmp.path().join("lines.yaml"), lines).unwrap();
    run_ok(
        "post",
        &[
            "lines.yaml",
            "--long",
            "--separator",
            ";",
            "--no-plots",
            "--out",
            "out",
        ],
        tmp.path(),
    );
    let (h, rows) = read_csv(&tmp.path().join("out/pts.csv"), b';');
    assert_eq!(
        h,
        ["time [s]", "point", "x [m]", "z [m]", "u [m/s]", "p [Pa]"]
    );
    assert_eq!(rows.len(), 2 * 2);
    assert_eq!(rows[0][0], "0.5");
    assert_eq!(rows[3][0], "1");
    assert!((num(&rows[0][4]) - u_of(2.0, 0.2)).abs() < 1e-3);
    assert!(
        rows[1][4].is_empty() && rows[1][5].is_empty(),
        "{:?}",
        rows[1]
    );
    assert!(
        !tmp.path().join("out/plots").exists(),
        "--no-plots still drew plots"
    );
}

/// Runs post expecting failure; returns stderr, and checks nothing was written under `post`.
fn fails(dir: &Path, lines: &str, args: &[&str]) -> String {
    std::fs::write(dir.join("lines.yaml"), lines).unwrap();
    let mut a = vec!["lines.yaml"];
    a.extend_from_slice(args);
    let out = run("post", &a, dir);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !out.status.success(),
        "post succeeded on bad input:\n{lines}"
    );
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(
        err.trim().lines().count(),
        1,
        "one clear message, got:\n{err}"
    );
    assert!(
        !dir.join("case/post").exists(),
        "output written despite the error: {err}"
    );
    err
}

/// [`fails`] without extra arguments, the message containing each of `wants`.
fn fails_with(dir: &Path, lines: &str, wants: &[&str]) {
    let e = fails(dir, lines, &[]);
    assert!(wants.iter().all(|w| e.contains(w)), "{e}");
}

#[test]
fn post_rejects_bad_input_with_one_clear_message() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    let case = synthetic_case(d);
    let ok_probe = "probes:\n  - {name: g, kind: elevation, x: [1.0]}\n";

    for (lines, wants) in [
        (
            format!("case: nowhere\n{ok_probe}"),
            &["lines.yaml:1", "nowhere", "does not exist"][..],
        ),
        (
            "case: case\nprobes:\n  - name: g\n    kind: elevation\n    xx: [1.0]\n".into(),
            &["lines.yaml:5", "did you mean `x`?"],
        ),
        (
            format!("case: case\ntimes: {{list: [99]}}\n{ok_probe}"),
            &["lines.yaml:2", "t = 99 s is not an output time"],
        ),
        (
            "case: case\nprobes:\n  - name: g\n    kind: points\n    points: [[50, 0.2]]\n".into(),
            &["lines.yaml:5", "outside the case's domain"],
        ),
        ("case: case\nprobes: [\n".into(), &["lines.yaml:"]),
    ] {
        fails_with(d, &lines, wants);
    }

    // a corrupt frame: the error names it, and nothing is written
    let f = case.join("frames/part_0030.vtk");
    let bytes = std::fs::read(&f).unwrap();
    std::fs::write(&f, &bytes[..bytes.len() / 3]).unwrap();
    fails_with(d, &format!("case: case\n{ok_probe}"), &["part_0030.vtk"]);

    // no frames at all
    std::fs::remove_dir_all(case.join("frames")).unwrap();
    fails_with(
        d,
        &format!("case: case\n{ok_probe}"),
        &["no output frames", "solver"],
    );

    // no case given and none recorded by gencase
    fails_with(d, ok_probe, &["gencase"]);
}

#[test]
fn post_refuses_sizes_times_and_missing_arrays_before_writing() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    synthetic_case_with(d, 4, &ALL_ARRAYS);
    let probe = "probes:\n  - {name: g, kind: elevation, x: [1.0]}\n";
    // counts and spacings estimated before anything is built: refused at once
    for (set, field, want) in [
        (
            "{name: l, kind: line, start: [1, 0.2], end: [3, 0.2], count: 1000000000000}",
            "probes[0].count",
            "would have 1000000000000 points, more than the 2 000 000 a set may hold",
        ),
        (
            "{name: b, kind: bed, x_range: [1, 3], spacing: 5e-324}",
            "probes[0].spacing",
            "would have infinitely many points",
        ),
        (
            "{name: g, kind: grid, min: [1, 0.1], max: [3, 0.5], counts: [18446744073709551615, 2]}",
            "probes[0].counts",
            "would have 3.689e19 points",
        ),
    ] {
        let t0 = std::time::Instant::now();
        let e = fails(d, &format!("case: case\nprobes:\n  - {set}\n"), &[]);
        assert!(t0.elapsed().as_secs() < 60, "slow refusal of {set}");
        assert!(
            e.contains(&format!("lines.yaml:3: field `{field}`")) && e.contains(want),
            "{e}"
        );
    }
    fails_with(
        d,
        &format!(
            "case: case\n{probe}crests:\n  - {{time: 0.1, x_range: [0.3, 3.7], profile_count: 1000000000000}}\n"
        ),
        &["lines.yaml:5: field `crests[0].profile_count`", "too many"],
    );
    fails_with(
        d,
        &format!("case: case\ninterp: {{step_dp: 1e-12}}\n{probe}"),
        &["lines.yaml:2: field `interp.step_dp`", "at least 0.001"],
    );
    // empty and non-finite times: a located message, not a panic after header-only files
    for (times, field, want) in [
        (
            "{list: []}",
            "times.list",
            "an empty list selects no output time",
        ),
        (
            "{nearest: []}",
            "times.nearest",
            "an empty list selects no output time",
        ),
        ("{list: [.nan]}", "times.list", "item 0 is NaN, not a time"),
        (
            "{nearest: [.inf]}",
            "times.nearest",
            "item 0 is inf, not a time",
        ),
    ] {
        fails_with(
            d,
            &format!("case: case\ntimes: {times}\n{probe}"),
            &[&format!("lines.yaml:2: field `{field}`"), want],
        );
    }
    fails_with(
        d,
        &format!("case: case\n{probe}crests:\n  - {{time: .nan, x_range: [0.3, 3.7]}}\n"),
        &["field `crests[0].time`: NaN is not a time"],
    );
    // a long value is not echoed back whole
    let long = format!("{}!", "x".repeat(100_000));
    let e = fails(
        d,
        &format!("case: case\n{probe}"),
        &["--set", &format!("probes.0.name={long}")],
    );
    assert!(e.len() < 1000 && e.contains("xxxx…"), "{} bytes", e.len());

    // frames written without Vel (run.output_arrays: [Rhop, Press, Type]): u and v refused,
    // never read as 0; the elevation (which needs no velocity) still works
    std::fs::remove_dir_all(d.join("case")).unwrap();
    synthetic_case_with(d, 4, &["Rhop", "Press", "Type"]);
    fails_with(
        d,
        "case: case\nprobes:\n  - {name: pts, kind: points, points: [[2.0, 0.2]], variables: [u, pressure]}\n",
        &[
            "part_0000.vtk: the frame has no `Vel` array, needed for u and v of probe set `pts`",
            "rerun the solver with `Vel` in run.output_arrays",
        ],
    );
    std::fs::write(d.join("lines.yaml"), format!("case: case\n{probe}")).unwrap();
    run_ok("post", &["lines.yaml", "--quiet", "--no-plots"], d);
    let (_, rows) = read_csv(&d.join("case/post/g.csv"), b',');
    assert!(
        !rows.is_empty() && rows.iter().all(|r| !r[1].is_empty()),
        "{rows:?}"
    );
    // without Type (walls would count as fluid) or Rhop (the volumes m/rho): refused
    for (arrays, missing) in [
        (&["Vel", "Rhop", "Press"][..], "`Type`"),
        (&["Vel", "Type"][..], "`Rhop`"),
    ] {
        std::fs::remove_dir_all(d.join("case")).unwrap();
        synthetic_case_with(d, 2, arrays);
        fails_with(
            d,
            &format!("case: case\n{probe}"),
            &[
                &format!("the frame has no {missing} array"),
                "run.output_arrays",
            ],
        );
    }
}

#[test]
fn post_removes_stale_temporaries_and_reports_io_errors_once() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    synthetic_case_with(d, 4, &ALL_ARRAYS);
    let post = d.join("case/post");
    std::fs::create_dir_all(post.join("plots")).unwrap();
    std::fs::create_dir_all(post.join("report")).unwrap();
    let stale = [
        post.join(".summary.txt.a1b2c3.tmp"),
        post.join("plots/.g_eta.tmp.png"),
        post.join("report/.report.md.x9.tmp"),
    ];
    for f in &stale {
        std::fs::write(f, "half a file").unwrap();
    }
    std::fs::write(post.join(".keep"), "mine").unwrap();
    std::fs::write(
        d.join("lines.yaml"),
        "case: case\nprobes:\n  - {name: g, kind: elevation, x: [1.0]}\n",
    )
    .unwrap();
    run_ok("post", &["lines.yaml", "--quiet"], d);
    for f in &stale {
        assert!(!f.exists(), "{} left behind", f.display());
    }
    assert!(post.join(".keep").exists() && post.join("summary.txt").is_file());
    // an output directory that cannot be made: one line, the cause said once
    std::fs::write(d.join("blocker"), "a file").unwrap();
    let out = run("post", &["lines.yaml", "--out", "blocker/out"], d);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(err.contains("blocker/out"), "{err}");
    assert_eq!(
        err.matches("(os error").count(),
        1,
        "the cause repeated: {err}"
    );
    assert!(
        !err.contains("Os {") && !err.contains("kind:"),
        "debug text: {err}"
    );
}

// ---------------------------------------------------------------------------------------------
// The report on the exact nonlinear wave: frames sampled from the stream-function solution.

use flume_core::streamfn::{Current, StreamWave};

const R_H: f64 = 0.06; // wave height [m] (H/L about 0.06)
const R_T: f64 = 0.8; // period [s]
const R_TA: f64 = 2.0; // analysis time [s]
const R_XC: f64 = 0.7; // a crest's position at the analysis time [m]

fn exact_wave() -> StreamWave {
    StreamWave::solve(DEPTH, R_H, R_T, 9.81, Current::MassTransport, 24).unwrap()
}

/// Frames every 0.04 s from 0 to 4 s of the exact steady wave moving at c along +x, with a
/// crest at R_XC at t = R_TA: lattice columns every dp, each with rows spaced evenly (within
/// 2 % of dp) from the bed to the exact surface (bottom row half a spacing above the bed, top
/// row half a spacing below the surface), each fluid particle carrying the exact u, v and p,
/// over three rows of bed particles.
fn exact_wave_case(root: &Path, w: &StreamWave) -> PathBuf {
    let c = w.celerity;
    let times = (0..=100).map(|k| k as f64 * 0.04);
    frames_case(root, times, &ALL_ARRAYS, |t, x, ps| {
        let xp = x - R_XC - c * (t - R_TA);
        let top = w.surface(xp);
        let rows = (top / DP).round() as usize;
        let dz = top / rows as f64;
        for j in 0..rows {
            let z = (j as f64 + 0.5) * dz;
            let (u, v) = w.velocity(xp, z);
            let p = w.pressure(xp, z, 1000.0);
            ps.push(P {
                x,
                z,
                u: u as f32,
                v: v as f32,
                rho: 1000.0,
                p: p as f32,
                kind: 0,
            });
        }
    })
}

const REPORT_LINES: &str = "case: case
probes:
  - {name: gauges, kind: elevation, x: [0.6, 0.9, 1.2, 1.5, 2.0, 2.5]}
report:
  time: 2.0
  x_range: [0.3, 3.7]
  gauges: gauges
  wave: {height: 0.06, period: 0.8}
  window: [0.2, 3.9]
  paper: {crests: [0.7, 1.7], troughs: [1.2]}
  phase_average: {x: 1.5}
";

/// Reads a CSV with the real Python csv module: (header, rows, columns of each row).
fn python_csv(path: &Path) -> (Vec<String>, usize, Vec<usize>) {
    let script = "import csv, sys, json\nrows = list(csv.reader(open(sys.argv[1], newline='')))\nprint(json.dumps([rows[0], len(rows) - 1, [len(r) for r in rows[1:]]]))\n";
    let out = python_on(script, path, "python csv");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let header = v[0]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s.as_str().unwrap().to_string())
        .collect();
    let cols = v[2]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_u64().unwrap() as usize)
        .collect();
    (header, v[1].as_u64().unwrap() as usize, cols)
}

#[test]
fn post_report_on_the_exact_nonlinear_wave() {
    let tmp = tempfile::tempdir().unwrap();
    let w = exact_wave();
    let l = w.wavelength();
    let case = exact_wave_case(tmp.path(), &w);
    std::fs::write(tmp.path().join("lines.yaml"), REPORT_LINES).unwrap();
    let out = run_ok("post", &["lines.yaml"], tmp.path());
    assert!(
        out.contains("Constantin's checks pass 10/10 on SPH, 10/10 on the exact wave"),
        "{out}"
    );
    let dir = case.join("post/report");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("report.json")).unwrap()).unwrap();
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"));

    // The program's own exact wave is the one the frames were built from.
    assert!(
        (f(&r["exact_length"]) - l).abs() < 1e-9,
        "L {}",
        r["exact_length"]
    );
    assert!((f(&r["time"]) - R_TA).abs() < 1e-9);

    // Crests at R_XC + n L and troughs half a wavelength on, each within 0.5 dp (the surface
    // found by the kernel sum, the extremum by a parabola through samples every dp).
    let ex = r["extrema"].as_array().unwrap();
    let crests: Vec<f64> = ex
        .iter()
        .filter(|e| e["crest"] == true)
        .map(|e| f(&e["x"]))
        .collect();
    let troughs: Vec<f64> = ex
        .iter()
        .filter(|e| e["crest"] == false)
        .map(|e| f(&e["x"]))
        .collect();
    assert!(crests.len() >= 3 && troughs.len() >= 3, "{ex:?}");
    let off = |x: f64, x0: f64| {
        let d = (x - x0).rem_euclid(l);
        d.min(l - d)
    };
    for x in &crests {
        assert!(off(*x, R_XC) < 0.5 * DP, "crest at {x}");
    }
    for x in &troughs {
        assert!(off(*x, R_XC + 0.5 * l) < 0.5 * DP, "trough at {x}");
    }
    assert!(
        (f(&ex[0]["paper_x"]) - 0.7).abs() < 1e-12,
        "the paper's column: {:?}",
        ex[0]
    );
    // The spacings match the exact wavelength within 1 %.
    assert!(
        (f(&r["mean_spacing"]) / l - 1.0).abs() < 0.01,
        "spacing {}",
        r["mean_spacing"]
    );

    // The fitted phase recovers the crest: x0 = R_XC (mod L) within 2 mm; the residual is the
    // elevation finder's (under 0.1 dp), and the exact wave fits better than Stokes-2.
    let ph = &r["phase"];
    assert!(off(f(&ph["x0"]), R_XC) < 2e-3, "x0 {}", ph["x0"]);
    assert!(f(&ph["rms"]) < 0.1 * DP, "rms {}", ph["rms"]);
    assert!(f(&ph["rms"]) < f(&ph["stokes_rms"]), "{ph}");

    // Gauges: H within 3 % and T within 1 % at each; no reflection (Kr < 0.05).
    let g = r["gauges"].as_array().unwrap();
    assert_eq!(g.len(), 6);
    for row in g {
        assert!(row["waves"].as_u64().unwrap() >= 3, "{row}");
        assert!((f(&row["height"]) / R_H - 1.0).abs() < 0.03, "{row}");
        assert!((f(&row["period"]) / R_T - 1.0).abs() < 0.01, "{row}");
    }
    assert!(!r["reflection"].as_array().unwrap().is_empty());
    assert!(f(&r["kr"]) < 0.05, "Kr {}", r["kr"]);
    // the generation check (gauges one to two wavelengths from x = 0) reads H
    assert!(
        (f(&r["generation"]) - 1.0).abs() < 0.03,
        "{}",
        r["generation"]
    );

    // Every one of Constantin's checks is evaluated and passes, on the interpolated exact
    // field and on the exact wave itself, each item with a finite measured value.
    for key in ["checks", "checks_exact"] {
        let cs = r[key].as_array().unwrap();
        assert_eq!(cs.len(), 10, "{key}");
        for c in cs {
            let items = c["items"].as_array().unwrap();
            assert!(!items.is_empty(), "{key} {}: no items", c["id"]);
            assert!(
                items
                    .iter()
                    .all(|i| i["value"].as_f64().is_some_and(f64::is_finite)),
                "{key} {c}"
            );
            assert_eq!(c["pass"], true, "{key} {}: {c}", c["id"]);
        }
    }
    let crest_u = r["checks"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["id"] == "crest_u_depth")
        .unwrap();
    assert_eq!(crest_u["items"].as_array().unwrap().len(), crests.len());
    // Profiles against the exact wave it was sampled from: u within 2 % of (H/2) omega
    // (RMS over each profile; the Shepard sums near the surface average the rows below).
    let scale = 0.5 * R_H * 2.0 * PI / R_T;
    for p in r["profiles"].as_array().unwrap() {
        assert!(f(&p["u_rms_nominal"]) < 0.02 * scale, "{p}");
    }

    // Phase-averaged profiles at x = 1.5 m over the 93 frames of the window: the crest and
    // the trough of the fitted elevation give H within 3 %, the profiles match the exact wave
    // within 2 % of (H/2) omega, the bed line from the crest's phase to the trough's spans
    // half a wavelength and follows the exact bed u within 2 % of (H/2) omega, and the eight
    // checks that apply to the phase-averaged lines (all but the two needing the surface or
    // the whole field) pass.
    let pa = &r["phase_average"];
    assert!(matches!(pa["frames"].as_u64(), Some(92..=93)), "{pa}");
    assert!((f(&pa["local_height"]) / R_H - 1.0).abs() < 0.03, "{pa}");
    for row in pa["rows"].as_array().unwrap() {
        assert!(f(&row["u_rms_nominal"]) < 0.02 * scale, "{row}");
    }
    let bed = &pa["bed"];
    let col = |k: &str| -> Vec<f64> { bed[k].as_array().unwrap().iter().map(f).collect() };
    let (bx, bu, bv) = (col("x"), col("u"), col("v"));
    let wave = exact_wave();
    // from the crest at x = 1.5 m back to the trough behind it
    let span = bx[0] - bx[bx.len() - 1];
    assert!(
        (span / (0.5 * wave.wavelength()) - 1.0).abs() < 0.03,
        "bed span {span}"
    );
    let z = f(&bed["z"]);
    let rms = |d: Vec<f64>| (d.iter().map(|d| d * d).sum::<f64>() / d.len() as f64).sqrt();
    let du = rms((0..bx.len())
        .map(|i| bu[i] - wave.velocity(bx[i] - bx[0], z).0)
        .collect());
    let dv = rms((0..bx.len())
        .map(|i| bv[i] - wave.velocity(bx[i] - bx[0], z).1)
        .collect());
    assert!(
        du < 0.02 * scale,
        "phase-averaged bed u off the exact by {du} m/s"
    );
    // v is odd about the crest: on the wrong side of it the sign would flip (RMS of v itself,
    // 0.0032 m/s here, would come out twice)
    assert!(
        dv < 0.004 * scale,
        "phase-averaged bed v off the exact by {dv} m/s"
    );
    let pc = pa["checks"].as_array().unwrap();
    assert_eq!(pc.len(), 8, "{pc:?}");
    assert!(pc.iter().all(|c| c["pass"] == true), "{pc:?}");

    // The markdown links its figures, which exist.
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    let sections = [
        "## 1. Surface elevation",
        "Fitted phase",
        "## 4. Constantin",
        "| `bed_u_monotonic` |",
        "plots/surface.png",
        "plots/check_p_depth.png",
        "## 3b. Phase-averaged profiles",
        "plots/phase_average_u.png",
        "plots/phase_average_bed_u.png",
    ];
    assert_contains("report.md", &md, &sections);
    assert!(
        !md.contains("FAIL"),
        "a check failed on the exact wave:\n{md}"
    );
    for line in md.lines().filter(|l| l.starts_with("![")) {
        let file = line.split("](").nth(1).unwrap().trim_end_matches(')');
        assert!(dir.join(file).is_file(), "{file} linked but missing");
    }

    // The CSVs, read by Python's csv module: headers, row and column counts.
    let (h, n, cols) = python_csv(&dir.join("checks.csv"));
    assert_eq!(
        h.join(","),
        "check,data,item,value,slope,slope s.e.,pass,detail"
    );
    assert!(
        n >= 20 && cols.iter().all(|c| *c == 8),
        "{n} rows, {cols:?}"
    );
    let (h, n, cols) = python_csv(&case.join("post/gauges.csv"));
    assert_eq!(h.len(), 7);
    assert_eq!(h[0], "time [s]");
    assert_eq!(h[1], "eta at x=0.6 m [m]");
    assert_eq!(n, 101);
    assert!(cols.iter().all(|c| *c == 7));
    let (h, n, _) = python_csv(&dir.join("gauges.csv"));
    assert_eq!(h[0], "x [m]");
    assert_eq!(n, 6);

    // Every CSV post writes, the report's included, in one style: a tab, a decimal comma and
    // a dry text, read back by the csv crate.
    run_ok(
        "post",
        &[
            "lines.yaml",
            "--out",
            "tabbed",
            "--separator",
            "tab",
            "--decimal-comma",
            "--dry",
            "nan",
            "--no-plots",
        ],
        tmp.path(),
    );
    let mut csvs = Vec::new();
    let mut stack = vec![tmp.path().join("tabbed")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "csv") {
                csvs.push(p);
            }
        }
    }
    let names: Vec<String> = csvs
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for want in ["checks.csv", "extrema.csv", "gauges.csv"] {
        assert!(
            names.iter().filter(|n| *n == want).count() >= 1,
            "{want} missing: {names:?}"
        );
    }
    let mut commas = 0;
    for p in &csvs {
        let (h, rows) = read_csv(p, b'\t');
        assert!(h.len() >= 2, "{}: one column: {h:?}", p.display());
        for r in &rows {
            assert_eq!(r.len(), h.len(), "{}: {r:?}", p.display());
            for c in r {
                assert!(!c.is_empty(), "{}: an empty cell, not `nan`", p.display());
                assert!(
                    !(c.contains('.') && c.parse::<f64>().is_ok()),
                    "{}: `{c}` with a decimal point",
                    p.display()
                );
                if c.contains(',') && c.replace(',', ".").parse::<f64>().is_ok() {
                    commas += 1;
                }
            }
        }
    }
    assert!(commas > 100, "{commas} numbers with a decimal comma");
    let (h, rows) = read_csv(&tmp.path().join("tabbed/report/gauges.csv"), b'\t');
    assert_eq!(h[0], "x [m]");
    assert_eq!(rows[0][0], "0,6");
    // `,` with a decimal comma is refused, with what to give instead
    let o = run(
        "post",
        &[
            "lines.yaml",
            "--out",
            "x",
            "--separator",
            ",",
            "--decimal-comma",
        ],
        tmp.path(),
    );
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.contains("--decimal-comma") && e.contains("--separator ';'"),
        "{e}"
    );
}

#[test]
fn post_report_rejects_a_bad_section() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    synthetic_case(d);
    let base = "case: case\nprobes:\n  - {name: g, kind: elevation, x: [1.0]}\n  - {name: p, kind: points, points: [[1, 0.2]]}\n";
    for (report, wants) in [
        // no paddle in the case and no wave given
        ("{time: 1, x_range: [0.5, 3]}", &["report.wave"][..]),
        // gauges naming a set that is not an elevation set
        (
            "{time: 1, x_range: [0.5, 3], gauges: p, wave: {height: 0.06, period: 1}}",
            &["lines.yaml:5", "report.gauges", "not an elevation set"],
        ),
        (
            "{time: 1, x_range: [0.5, 30], wave: {height: 0.06, period: 1}}",
            &["report.x_range", "outside the case's domain"],
        ),
    ] {
        fails_with(d, &format!("{base}report: {report}\n"), wants);
    }
    // a phase-average window holding too few frames (frames every 0.05 s): not an error
    // (a short run's file stays usable) but the section skipped with one warning, and said so
    // in report.json
    std::fs::write(
        d.join("lines.yaml"),
        format!("{base}report:\n  time: 1\n  x_range: [0.5, 3]\n  wave: {{height: 0.06, period: 1}}\n  phase_average: {{x: 2, window: [0.99, 1.21]}}\n"),
    )
    .unwrap();
    let out = run("post", &["lines.yaml", "--no-plots"], d);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{err}");
    let warned: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("post: warning: report: phase_average skipped: "))
        .collect();
    assert_eq!(warned.len(), 1, "{err}");
    assert!(warned[0].contains("holds 5 output frame(s)"), "{err}");
    let json = std::fs::read_to_string(d.join("case/post/report/report.json")).unwrap();
    assert!(json.contains("\"section\": \"phase_average\""), "{json}");
    assert!(json.contains("\"phase_average\": null"), "{json}");
}

#[test]
fn post_compares_runs_and_takes_set_overrides() {
    // Two reports of the exact wave, at 1.6 s and 2.0 s, the first into the case's own
    // post/report, the second (another label, --out elsewhere) comparing with it and with a
    // run that does not exist. The overrides go through --set only.
    let tmp = tempfile::tempdir().unwrap();
    let w = exact_wave();
    exact_wave_case(tmp.path(), &w);
    std::fs::write(tmp.path().join("lines.yaml"), REPORT_LINES).unwrap();
    run_ok(
        "post",
        &["lines.yaml", "--no-plots", "--set", "report.time=1.6"],
        tmp.path(),
    );
    run_ok(
        "post",
        &[
            "lines.yaml",
            "--out",
            "second",
            "--set",
            "report.label=at 2 s",
            "--set",
            "report.compare=[{dir: case, label: at 1.6 s}, {dir: out/none, label: not run}]",
        ],
        tmp.path(),
    );
    let read = |p: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(tmp.path().join(p)).unwrap()).unwrap()
    };
    let first = read("case/post/report/report.json");
    let second = read("second/report/report.json");
    // the report now holds what a comparison needs
    assert!(first["surface"].as_array().unwrap().len() > 100);
    assert!(!first["sph_lines"]["beds"].as_array().unwrap().is_empty());
    assert_eq!(first["label"], "case");
    let rows = second["comparison"]["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 3);
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"));
    assert_eq!(rows[0]["label"], "at 2 s");
    assert!((f(&rows[0]["time"]) - 2.0).abs() < 1e-9, "{}", rows[0]);
    assert!((f(&rows[1]["time"]) - 1.6).abs() < 1e-9, "{}", rows[1]);
    // each row's numbers are its own report's: crests, checks and the bed line's
    for (row, rep) in [(&rows[0], &second), (&rows[1], &first)] {
        let crests: Vec<f64> = rep["extrema"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["crest"] == true)
            .map(|e| f(&e["x"]))
            .collect();
        let got: Vec<f64> = row["crests"].as_array().unwrap().iter().map(f).collect();
        assert_eq!(got, crests);
        let check = |id: &str| {
            rep["checks"]
                .as_array()
                .unwrap()
                .iter()
                .find(|c| c["id"] == id)
                .unwrap()["items"][0]["value"]
                .clone()
        };
        assert!((f(&row["bed_u_fraction"]) - f(&check("bed_u_monotonic"))).abs() < 1e-12);
        assert!((f(&row["bed_v_rms"]) - f(&check("v_zero_bed"))).abs() < 1e-12);
        assert_eq!(row["bed_from"], "samples");
        assert_eq!(row["checks_passed"], 10, "{row}");
        assert_eq!(row["checks_applicable"], 10, "{row}");
    }
    // the crest moves at the celerity between the two times: 0.4 c
    let dx = f(&rows[0]["crests"][0]) - f(&rows[1]["crests"][0]);
    let l = w.wavelength();
    let shift = (dx - 0.4 * w.celerity).rem_euclid(l);
    assert!(shift.min(l - shift) < DP, "crest moved {dx} m");
    assert_eq!(rows[2]["found"], false);
    let md = std::fs::read_to_string(tmp.path().join("second/report/report.md")).unwrap();
    for want in [
        "## 5. Runs compared",
        "| | at 2 s | at 1.6 s |",
        "- `not run`: missing: no case directory out/none",
    ] {
        assert!(md.contains(want), "{want}: {md}");
    }
    for stem in [
        "compare_surface",
        "compare_height",
        "compare_bed_u",
        "compare_crest_u",
    ] {
        assert!(md.contains(&format!("(plots/{stem}.png)")), "{stem}");
        assert!(tmp
            .path()
            .join(format!("second/report/plots/{stem}.png"))
            .is_file());
    }
    let (h, n, _) = python_csv(&tmp.path().join("second/report/compare.csv"));
    assert_eq!((h[0].as_str(), n), ("label", 3));

    // an unknown key through --set: named, with the nearest, and nothing written
    let out = run(
        "post",
        &["lines.yaml", "--out", "third", "--set", "report.tme=2"],
        tmp.path(),
    );
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("field `report.tme`")
            && e.contains("did you mean `time`?")
            && e.contains("--set report.tme=2"),
        "{e}"
    );
    assert!(!tmp.path().join("third").exists());
}
