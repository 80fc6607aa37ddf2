//! solver end to end: the real gencase and solver binaries on small cases in temporary
//! directories, outputs read back with flume_core's VTK reader and a CSV reader, compared with
//! physics (hydrostatics, Martin & Moyce's dam break, the paddle law, a wave's period, height and
//! length).

use crate::harness::{run, run_ok, vtk_summary};
use flume_core::interp::Sampler;
use flume_core::layout::CaseDir;
use flume_core::particles::Kind;
use flume_core::resolve::ResolvedCase;
use flume_core::vtk::{read_frame, read_series, Frame};
use std::collections::HashMap;
use std::path::Path;

/// The crest-to-trough heights of the waves between consecutive zero up-crossings of the
/// series `g` of (time, elevation) samples.
pub(crate) fn wave_heights(g: &[(f64, f64)]) -> Vec<f64> {
    let ups: Vec<usize> = (1..g.len())
        .filter(|&k| g[k - 1].1 < 0.0 && g[k].1 >= 0.0)
        .collect();
    ups.windows(2)
        .map(|w| {
            let seg = &g[w[0]..w[1]];
            seg.iter().map(|r| r.1).fold(f64::MIN, f64::max)
                - seg.iter().map(|r| r.1).fold(f64::MAX, f64::min)
        })
        .collect()
}

/// gencase (quiet) on the case file `file` into `cwd/<name>`, then the solver on the CPU
/// backend (quiet): the case directory.
pub(crate) fn solve_file_on_cpu(cwd: &Path, file: &Path, name: &str) -> CaseDir {
    let out = cwd.join(name);
    let o = out.to_str().unwrap();
    run_ok("gencase", &[file.to_str().unwrap(), "--out", o, "-q"], cwd);
    run_ok("solver", &[o, "--quiet", "--device", "cpu"], cwd);
    CaseDir::new(out)
}

/// The solver on `dir` on `device`, quiet, asserting success: its wall-clock time [s].
pub(crate) fn solve_quiet(dir: &CaseDir, device: &str, cwd: &Path) -> f64 {
    let t0 = std::time::Instant::now();
    let d = dir.root.to_str().unwrap();
    run_ok("solver", &[d, "--quiet", "--device", device], cwd);
    t0.elapsed().as_secs_f64()
}

/// Writes `yaml` as `<name>.yaml` in `cwd`, runs gencase on it and returns the case directory.
pub(crate) fn generate(cwd: &Path, name: &str, yaml: &str) -> CaseDir {
    let file = cwd.join(format!("{name}.yaml"));
    std::fs::write(&file, yaml).unwrap();
    let out = cwd.join("out").join(name);
    run_ok(
        "gencase",
        &[file.to_str().unwrap(), "--out", out.to_str().unwrap()],
        cwd,
    );
    CaseDir::new(out)
}

/// [`generate`], then the solver with the case's settings: the case directory, the resolved
/// case and the solver's stdout.
fn generate_and_solve(cwd: &Path, name: &str, yaml: &str) -> (CaseDir, ResolvedCase, String) {
    let dir = generate(cwd, name, yaml);
    let rc = ResolvedCase::load(&dir.case_file()).unwrap();
    let out = run_ok("solver", &[dir.root.to_str().unwrap()], cwd);
    (dir, rc, out)
}

/// A gauge CSV: header and rows (empty cells as NaN).
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| {
            rec.unwrap()
                .iter()
                .map(|s| {
                    if s.is_empty() {
                        f64::NAN
                    } else {
                        s.parse().unwrap()
                    }
                })
                .collect()
        })
        .collect();
    (header, rows)
}

/// Every frame of the series with its time.
pub(crate) fn frames(dir: &CaseDir) -> Vec<(f64, Frame)> {
    read_series(&dir.series())
        .unwrap()
        .into_iter()
        .map(|e| (e.time, read_frame(&dir.frames_dir().join(&e.name)).unwrap()))
        .collect()
}

pub(crate) fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// The fluid particles of a frame and the pressure, for a Sampler.
struct Fluid {
    pos: Vec<[f64; 2]>,
    vel: Vec<[f32; 2]>,
    rho: Vec<f32>,
    press: Vec<f32>,
}

fn fluid_of(f: &Frame) -> Fluid {
    let p = &f.particles;
    let press = f.press.as_ref().expect("frames hold Press");
    let idx: Vec<usize> = (0..p.len()).filter(|&i| p.kind[i] == Kind::Fluid).collect();
    Fluid {
        pos: idx.iter().map(|&i| p.pos[i]).collect(),
        vel: idx.iter().map(|&i| p.vel[i]).collect(),
        rho: idx.iter().map(|&i| p.rho[i]).collect(),
        press: idx.iter().map(|&i| press[i]).collect(),
    }
}

const STILL_TANK: &str = "
name: tank
dp: 0.02
constants: {cfl: 0.2}
run: {tmax: 2.0, tout: 0.25}
gauges:
  interval: 0.01
  elevation: [0.2, 0.5, 0.8]
  points: [[0.5, 0.0339], [0.5, 0.2], [0.5, 0.4]]
geometry:
  fluid:
    - box: {min: [0.0, 0.0], max: [1.0, 0.5]}
  walls:
    - polyline: [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]
";

/// Still water, 0.5 m deep in a 1 m tank, dp 0.02 (coefsound 10, no density diffusion, the
/// paper's settings), 2 s. Hydrostatic pressure at three depths, averaged over t in [1, 2] s
/// (the DBC tank rings acoustically at about 10 % without density diffusion), matches
/// rho0 g (mean surface - z) within 4 %; velocities stay small (RMS below 0.025 m/s, max below
/// 0.1 m/s, against sqrt(g d) = 2.2 m/s);
/// no particle is lost; the surface stays within dp/4 of 0.5 m at every gauge and time.
#[test]
fn still_tank_is_hydrostatic() {
    let tmp = tempfile::tempdir().unwrap();
    let (dir, rc, out) = generate_and_solve(tmp.path(), "tank", STILL_TANK);
    assert!(out.contains("particle-steps/s"), "no summary line: {out}");

    // No particle lost, all frames there, the run log complete.
    let fr = frames(&dir);
    assert_eq!(fr.len(), 9, "frames at 0, 0.25, ..., 2 s");
    for (k, (t, f)) in fr.iter().enumerate() {
        assert!((t - 0.25 * k as f64).abs() < 1e-3, "frame {k} at t = {t}");
        assert_eq!(f.time.map(|x| (x - t).abs() < 1e-8), Some(true));
        assert_eq!(f.particles.len(), rc.counts.total);
        assert_eq!(f.particles.count(Kind::Fluid), rc.counts.fluid);
    }
    let (h, log) = read_csv(&dir.run_log());
    assert_eq!(h[0], "time [s]");
    assert_eq!(log.len(), 9);
    assert!(log
        .iter()
        .all(|r| r[3] as usize == rc.counts.fluid && r[4] == 0.0));
    let (_, removed) = read_csv(&dir.removed_log());
    assert!(removed.is_empty());

    // Small velocities at the end: RMS below 0.025 m/s, max below 0.1 m/s (sqrt(g d) = 2.2 m/s;
    // what moves is the tank's acoustic ringing, undamped without density diffusion).
    let last = &fr.last().unwrap().1.particles;
    let speeds: Vec<f64> = (0..last.len())
        .filter(|&i| last.kind[i] == Kind::Fluid)
        .map(|i| (last.vel[i][0] as f64).hypot(last.vel[i][1] as f64))
        .collect();
    let vmax = speeds.iter().cloned().fold(0.0, f64::max);
    let vrms = (speeds.iter().map(|v| v * v).sum::<f64>() / speeds.len() as f64).sqrt();
    eprintln!("still tank: |v| at t = 2 s: max {vmax:.4} m/s, rms {vrms:.4} m/s");
    assert!(
        vmax < 0.1 && vrms < 0.025,
        "max |v| {vmax} m/s, rms {vrms} m/s"
    );

    // A flat surface that stays put.
    let (eh, elev) = read_csv(&dir.gauges_dir().join("elevation.csv"));
    assert_eq!(eh.len(), 4);
    assert!(
        elev.len() >= 199 && elev.len() <= 202,
        "{} elevation samples",
        elev.len()
    );
    let mut surf = Vec::new();
    for r in &elev {
        for &z in &r[1..] {
            assert!(
                (z - 0.5).abs() < 0.25 * rc.dp,
                "surface at {z} m (t = {})",
                r[0]
            );
            surf.push(z);
        }
    }
    let surface = mean(&surf);

    // Gauges sample at the first step after each multiple of the interval.
    for (k, r) in elev.iter().enumerate() {
        let due = 0.01 * k as f64;
        assert!(
            r[0] >= due - 1e-9 && r[0] < due + 2.0 * rc.derived.dt_initial,
            "sample {k} at t = {}",
            r[0]
        );
    }

    // Hydrostatic pressure, time-averaged over the second second.
    let (ph, pts) = read_csv(&dir.gauges_dir().join("points.csv"));
    assert_eq!(ph.len(), 10);
    assert_eq!(ph[3], "p at (x=0.5 z=0.0339) m [Pa]");
    for (k, z) in [(3usize, 0.0339), (6, 0.2), (9, 0.4)] {
        let p: Vec<f64> = pts.iter().filter(|r| r[0] >= 1.0).map(|r| r[k]).collect();
        let pm = mean(&p);
        let expect = rc.constants.rho0 * rc.constants.g * (surface - z);
        let err = pm / expect - 1.0;
        eprintln!(
            "still tank: p at z = {z}: {pm:.1} Pa vs rho0 g depth {expect:.1} Pa ({:+.2} %)",
            100.0 * err
        );
        assert!(err.abs() < 0.04, "pressure at z = {z}: {pm} vs {expect}");
    }
    // The frames are read by the real VTK library too.
    if let Some((n, arrays)) = vtk_summary(&dir.frame(8)) {
        assert_eq!(n, rc.counts.total);
        for a in ["Vel", "Rhop", "Press", "Type", "Idp"] {
            assert!(arrays.iter().any(|s| s == a), "{a} missing from {arrays:?}");
        }
    }
}

/// Martin & Moyce (1952), square column (n^2 = 1): the surge front Z = x/a against
/// T = t sqrt(g/a), (T, Z) rows from `tests/fixtures/martin_moyce_1952.csv`.
pub(crate) fn martin_moyce() -> Vec<(f64, f64)> {
    parse_table(include_str!("../fixtures/martin_moyce_1952.csv"))
}

/// The rows of a two-column CSV table (comment lines `#` and the header skipped).
pub(crate) fn parse_table(text: &str) -> Vec<(f64, f64)> {
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let (a, b) = l.split_once(',').expect("two columns");
            (a.trim().parse().unwrap(), b.trim().parse().unwrap())
        })
        .collect()
}

/// Linear interpolation in a sorted table.
/// The dam break's front (the largest x of a fluid particle plus dp/2) against Martin & Moyce
/// for T = t sqrt(g/a) in [1.3, 3.0]: asserts at least 15 frames there and the worst relative
/// error of Z = x/a within 15 %, printing each under `label`.
pub(crate) fn assert_front_follows_martin_moyce(
    dir: &CaseDir,
    rc: &ResolvedCase,
    a: f64,
    label: &str,
) {
    let g = rc.constants.g;
    let (mut worst, mut n): (f64, usize) = (0.0, 0);
    let mm = martin_moyce();
    for (t, f) in frames(dir) {
        let p = &f.particles;
        let front = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid)
            .map(|i| p.pos[i][0])
            .fold(f64::MIN, f64::max)
            + rc.dp / 2.0;
        let tt = t * (g / a).sqrt();
        if (1.3..=3.0).contains(&tt) {
            let (z, zx) = (front / a, interp(&mm, tt));
            let err = z / zx - 1.0;
            eprintln!(
                "{label}: T = {tt:.3}: Z = {z:.3}, Martin & Moyce {zx:.3} ({:+.1} %)",
                100.0 * err
            );
            worst = if err.abs() > worst.abs() { err } else { worst };
            n += 1;
        }
    }
    assert!(n >= 15, "{n} frames in T in [1.3, 3.0]");
    eprintln!("{label}: worst front error {:+.1} %", 100.0 * worst);
    assert!(worst.abs() < 0.15, "front off by {:.1} %", 100.0 * worst);
}

pub(crate) fn interp(table: &[(f64, f64)], x: f64) -> f64 {
    let k = table
        .windows(2)
        .position(|w| x >= w[0].0 && x <= w[1].0)
        .expect("inside the table");
    let ((x0, y0), (x1, y1)) = (table[k], table[k + 1]);
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// Dam break of a square column a = 0.1 m (dp = a/40, coefsound 20, CFL 0.2, no diffusion)
/// against Martin & Moyce (1952). The experiment's early points carry the gate's release delay
/// and WCSPH fronts run a little ahead of the experiment, so the front (the largest x of a fluid
/// particle plus dp/2, in frames every 0.01 s) is compared for T in [1.3, 3.0], where Z must be
/// within 15 % of the experiment's.
#[test]
fn dam_break_front_follows_martin_moyce() {
    dam_break_follows_martin_moyce("dam", "", &[], "dam break");
}

/// The dam break of a square column a = 0.1 m in a tank 0.8 m long (dp = a/40, coefsound 20,
/// CFL 0.2, frames every 0.01 s to 0.32 s) as case `name` with `constants` added to the
/// `constants:` mapping (e.g. `", boundary: mdbc"`), run by the solver with `solver_args`;
/// its front against Martin & Moyce ([`assert_front_follows_martin_moyce`], under `label`).
pub(crate) fn dam_break_follows_martin_moyce(
    name: &str,
    constants: &str,
    solver_args: &[&str],
    label: &str,
) {
    let tmp = tempfile::tempdir().unwrap();
    let yaml = crate::cases::dam_break(name, 0.0025, constants, "run: {tmax: 0.32, tout: 0.01}\n");
    let dir = generate(tmp.path(), name, &yaml);
    let rc = ResolvedCase::load(&dir.case_file()).unwrap();
    let mut args = vec![dir.root.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(solver_args);
    run_ok("solver", &args, tmp.path());
    assert_front_follows_martin_moyce(&dir, &rc, 0.1, label);
}

const REDUCED_FLUME: &str = "
name: reduced
dp: 0.04
constants: {cfl: 0.2}
run: {tmax: 8, tout: 0.25}
gauges: {interval: 0.01, elevation: [2.7, 4.0]}
flume:
  depth: 1.4
  flat_length: 6
  beach: {slope: 0.3333, length: 5}
  paddle:
    height: 2.0
    wave: {height: 0.2, period: 1.31, order: 2, phase: 0, ramp_periods: 1}
";

/// The paddle's particles sit at rest + x_paddle(t) at every output time (docs/physics.md §8.2,
/// the ramp included: the first frames fall inside the 1.31 s ramp), to f32 rounding of the
/// frame's points (1e-6 m), and move with x_paddle'(t).
#[test]
fn paddle_follows_the_law() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = generate(tmp.path(), "reduced", REDUCED_FLUME);
    let rc = ResolvedCase::load(&dir.case_file()).unwrap();
    let flume_core::paddle::PaddleLaw::Regular(law) =
        rc.paddle.expect("the flume has a paddle").law
    else {
        panic!("a regular wave keeps Madsen's law")
    };
    run_ok(
        "solver",
        &[
            dir.root.to_str().unwrap(),
            "--tmax",
            "1.6",
            "--tout",
            "0.2",
            "--quiet",
        ],
        tmp.path(),
    );
    let init = read_frame(&dir.initial_particles()).unwrap().particles;
    let rest: HashMap<u32, [f64; 2]> = (0..init.len())
        .filter(|&i| init.kind[i] == Kind::Moving)
        .map(|i| (init.id[i], init.pos[i]))
        .collect();
    assert_eq!(rest.len(), rc.counts.moving);
    let fr = frames(&dir);
    assert_eq!(fr.len(), 9);
    let mut worst: f64 = 0.0;
    for (t, f) in &fr {
        let p = &f.particles;
        let mut n = 0;
        for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Moving) {
            let r = rest[&p.id[i]];
            let x = r[0] + law.position(*t);
            worst = worst
                .max((p.pos[i][0] - x).abs())
                .max((p.pos[i][1] - r[1]).abs());
            assert!(
                (p.vel[i][0] as f64 - law.velocity(*t)).abs() < 1e-6,
                "paddle velocity at t = {t}"
            );
            assert_eq!(p.vel[i][1], 0.0);
            n += 1;
        }
        assert_eq!(n, rc.counts.moving);
    }
    // the ramp is on: the displacement at 0.4 s is well below the full amplitude
    assert!(law.position(0.4).abs() < 0.5 * law.max_excursion());
    eprintln!("paddle: worst position error {worst:.2e} m");
    assert!(worst < 1e-6, "paddle particles off the law by {worst} m");
}

/// Zero up-crossings of `eta(t)` (linearly interpolated) with t in [t0, t1].
fn up_crossings(rows: &[(f64, f64)], t0: f64, t1: f64) -> Vec<f64> {
    rows.windows(2)
        .filter(|w| w[0].0 >= t0 && w[1].0 <= t1 && w[0].1 < 0.0 && w[1].1 >= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1))
        .collect()
}

/// The reduced flume (dp 0.04, 6 m flat bed, 1:3 beach, CFL 0.2, 8 s, about
/// 2e8 particle-steps). At the gauge a wavelength (2.7 m) from the paddle, over t in [4, 8] s
/// (after the wave front and the ramp): the mean zero-up-crossing period is within 2 % of
/// T = 1.31 s and the mean crest-to-trough height within 25 % of H = 0.2 m. In each frame of
/// the last 1.5 s (t = 6.5 ... 8 s), the surface along the flat bed (and the beach's toe, to
/// x = 6.6 m) has at least two crests, spaced within 10 % of the nonlinear wavelength 2.77 m.
#[test]
fn reduced_flume_makes_the_wave() {
    let tmp = tempfile::tempdir().unwrap();
    let (dir, rc, out) = generate_and_solve(tmp.path(), "reduced", REDUCED_FLUME);
    eprintln!("{}", out.trim());
    let (h, elev) = read_csv(&dir.gauges_dir().join("elevation.csv"));
    assert_eq!(h[1], "eta at x=2.7 m [m]");
    let g1: Vec<(f64, f64)> = elev
        .iter()
        .map(|r| (r[0], r[1]))
        .filter(|r| r.1.is_finite())
        .collect();
    assert!(g1.len() > 700, "{} samples", g1.len());
    let (t0, t1) = (4.0, 8.0);
    let ups = up_crossings(&g1, t0, t1);
    assert!(ups.len() >= 3, "up-crossings {ups:?}");
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    // wave heights between consecutive up-crossings
    let heights: Vec<f64> = ups
        .windows(2)
        .map(|w| {
            let seg: Vec<f64> = g1
                .iter()
                .filter(|r| r.0 >= w[0] && r.0 < w[1])
                .map(|r| r.1)
                .collect();
            seg.iter().cloned().fold(f64::MIN, f64::max)
                - seg.iter().cloned().fold(f64::MAX, f64::min)
        })
        .collect();
    let height = mean(&heights);
    let wave = rc.paddle.unwrap();
    eprintln!(
        "flume: gauge x = 2.7 m: period {period:.4} s ({:+.2} %), height {height:.4} m ({:+.1} %), heights {heights:?}",
        100.0 * (period / wave.period - 1.0),
        100.0 * (height / wave.wave_height - 1.0)
    );
    assert!((period / wave.period - 1.0).abs() < 0.02, "period {period}");
    assert!(
        (height / wave.wave_height - 1.0).abs() < 0.25,
        "height {height}"
    );

    // Crests along the flat bed (x up to 6.6 m: the flat bed and the beach's toe) in the frames
    // of the last 1.5 s.
    let fr = frames(&dir);
    assert!(fr.last().unwrap().0 >= 8.0);
    let d = wave.depth;
    let dx = rc.dp / 2.0;
    let xs: Vec<f64> = (0..)
        .map(|k| 0.2 + k as f64 * dx)
        .take_while(|&x| x <= 6.6)
        .collect();
    let w = (0.6 / dx) as usize;
    for (t, f) in fr.iter().filter(|(t, _)| *t >= 6.49) {
        let fl = fluid_of(f);
        let s = Sampler::new(
            &fl.pos,
            &fl.vel,
            &fl.rho,
            &fl.press,
            rc.derived.mass,
            rc.derived.h,
            rc.dp,
            rc.gauges.interp,
        );
        let eta: Vec<f64> = xs
            .iter()
            .map(|&x| s.elevation(x, 0.5, 2.5).map(|z| z - d).unwrap_or(f64::NAN))
            .collect();
        // crests: maxima of eta over a window of +-0.6 m, above +0.03 m, not at the ends
        let mut crests = Vec::new();
        for k in 1..xs.len() - 1 {
            let m = eta[k.saturating_sub(w)..=(k + w).min(xs.len() - 1)]
                .iter()
                .cloned()
                .fold(f64::MIN, f64::max);
            if eta[k] == m && eta[k] > 0.03 {
                crests.push(xs[k]);
            }
        }
        eprintln!("flume: crests at t = {t:.3} s: {crests:.2?}");
        assert!(crests.len() >= 2, "t = {t}: crests {crests:?}");
        for c in crests.windows(2) {
            let sp = c[1] - c[0];
            assert!(
                (sp / 2.77 - 1.0).abs() < 0.10,
                "t = {t}: crest spacing {sp} m in {crests:?}"
            );
        }
    }
    report_on_the_reduced_flume(tmp.path(), &dir);
}

/// The probes of the whole-chain check: gauges along the reduced flume's bed and the report at
/// the last frame.
const REDUCED_LINES: &str = "
probes:
  - name: gauges
    kind: elevation
    x_range: [1, 5]
    spacing: 1
report:
  time: 8.0
  x_range: [0.3, 5.9]
  gauges: gauges
  reflection_x: 6
";

/// The whole chain on the reduced flume (gencase, solver, post with the report): the report's
/// numbers are computed from the run, not just written: crests and troughs found on the bed,
/// alternating, spaced within 10 % of the exact wavelength, a fitted phase, wave heights at the gauges within 25 %
/// of H, and every one of Constantin's checks evaluated with a finite figure and a verdict.
fn report_on_the_reduced_flume(tmp: &Path, dir: &CaseDir) {
    std::fs::write(tmp.join("lines.yaml"), REDUCED_LINES).unwrap();
    let out = run_ok(
        "post",
        &["lines.yaml", "--case", dir.root.to_str().unwrap()],
        tmp,
    );
    eprintln!("{}", out.trim());
    let path = dir.post_dir().join("report/report.json");
    let r: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let l = f(&r["exact_length"]);
    assert!(l > 2.76 && l < 2.82, "exact wavelength {l}");
    let extrema = r["extrema"].as_array().unwrap();
    // two wavelengths of bed: at least three crests and troughs, alternating
    assert!(extrema.len() >= 3, "crests and troughs: {extrema:?}");
    assert!(
        extrema.windows(2).all(|p| p[0]["crest"] != p[1]["crest"]),
        "{extrema:?}"
    );
    let sp = f(&r["mean_spacing"]);
    assert!((sp / l - 1.0).abs() < 0.10, "crest spacing {sp} vs L {l}");
    assert!(f(&r["phase"]["x0"]).is_finite(), "phase {}", r["phase"]);
    let heights: Vec<f64> = r["gauges"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| f(&g["height"]))
        .filter(|h| h.is_finite())
        .collect();
    assert!(!heights.is_empty(), "no gauge height in {}", r["gauges"]);
    for h in &heights {
        assert!((h / 0.2 - 1.0).abs() < 0.25, "gauge height {h}");
    }
    let checks = r["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 10);
    for c in checks {
        assert!(c["pass"].is_boolean(), "check {} has no verdict", c["id"]);
        let items = c["items"].as_array().unwrap();
        assert!(!items.is_empty(), "check {} has no items", c["id"]);
        assert!(
            items.iter().any(|i| f(&i["value"]).is_finite()),
            "check {}: no figure: {c}",
            c["id"]
        );
    }
    assert!(dir.post_dir().join("report/report.md").is_file());
}

/// Bad input: one clear message and a non-zero exit, no panic.
#[test]
fn solver_errors_are_clear() {
    let tmp = tempfile::tempdir().unwrap();
    let cwd = tmp.path();
    let check = |args: &[&str], needle: &str| {
        let o = run("solver", args, cwd);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} succeeded");
        assert!(
            err.contains(needle),
            "{args:?}: expected `{needle}` in: {err}"
        );
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    };
    check(&[], "gencase");
    check(&["nowhere"], "not a directory");
    std::fs::create_dir(cwd.join("empty")).unwrap();
    check(&["empty"], "holds no case.yaml");
    let dir = generate(cwd, "tank", STILL_TANK);
    let d = dir.root.to_str().unwrap();
    check(&[d, "--tmax=-1"], "--tmax");
    check(&[d, "--threads", "0"], "--threads");
    // a truncated initial.vtk
    let bytes = std::fs::read(dir.initial_particles()).unwrap();
    std::fs::write(dir.initial_particles(), &bytes[..bytes.len() / 2]).unwrap();
    check(&[d], "initial.vtk");
    // a broken case.yaml
    std::fs::write(dir.case_file(), "format: nope\n").unwrap();
    check(&[d], "case.yaml");
    // with no argument the last case gencase wrote is used; auto says it picks the CPU
    let dir = generate(cwd, "tank2", STILL_TANK);
    let o = run("solver", &["--tmax", "0.01", "--tout", "0.005"], cwd);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("using the CPU backend"));
    assert_eq!(read_series(&dir.series()).unwrap().len(), 3);
    assert!(dir.gauges_dir().join("elevation.csv").is_file());
    assert!(!dir.gauges_dir().join("elevation.csv.partial").exists());
}
