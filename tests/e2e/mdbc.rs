//! mDBC end to end (issue 9): the real gencase and solver on a still tank (the gap between the
//! fluid and the bed, DBC against mDBC, and the pressure next to the bed) and Martin & Moyce's
//! dam break with `boundary: mdbc`.

use crate::gpu::gpu_dir_or_skip;
use crate::solver::{frames, generate, mean, solve_quiet};
use flume_core::particles::Kind;
use flume_core::resolve::ResolvedCase;
use std::path::Path;

/// A gauge CSV's rows (empty cells as NaN).
fn read_rows(path: &Path) -> Vec<Vec<f64>> {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    r.records()
        .map(|rec| {
            rec.unwrap()
                .iter()
                .map(|s| s.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect()
}

/// The gap at the bed per frame, (t, gap [dp]): the mean z of the lowest fluid row with x in
/// `xs` minus the bed's interface z = 0; and the most fluid particles lost by any frame.
/// The gaps [dp] by time as `t:gap`, to `td` and `gd` decimals.
fn gap_series(gaps: &[(f64, f64)], td: usize, gd: usize) -> String {
    let pairs: Vec<String> = gaps
        .iter()
        .map(|(t, g)| format!("{t:.td$}:{g:.gd$}"))
        .collect();
    pairs.join(" ")
}

fn bed_gaps(
    dir: &flume_core::layout::CaseDir,
    rc: &ResolvedCase,
    xs: std::ops::RangeInclusive<f64>,
) -> (Vec<(f64, f64)>, usize) {
    let dp = rc.dp;
    let (mut gaps, mut lost) = (Vec::new(), 0);
    for (t, f) in frames(dir) {
        let p = &f.particles;
        let z: Vec<f64> = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid && xs.contains(&p.pos[i][0]))
            .map(|i| p.pos[i][1])
            .collect();
        let zmin = z.iter().cloned().fold(f64::MAX, f64::min);
        let row: Vec<f64> = z.into_iter().filter(|&z| z < zmin + 0.5 * dp).collect();
        gaps.push((t, mean(&row) / dp));
        lost = lost.max(rc.counts.fluid - p.count(Kind::Fluid));
    }
    (gaps, lost)
}

/// The still tank of solver.rs (1 m x 0.5 m of water, dp 0.02, CFL 0.2) with `boundary`, the
/// speed of sound's `coefsound` (c0 = coefsound sqrt(g 0.5 m); the paper's is 10), the fluid's
/// rows placed by `rows` (`lattice`: the default, docs/physics.md §3.3; `hydrostatic`:
/// compressed to equilibrium), to `tmax`, with Fourtakas' density diffusion and a pressure
/// probe at the interface + h (h = 1.2 sqrt(2) dp = 0.0339 m; the bed's interface is z = 0).
/// Without density diffusion the mDBC tank is not steady: the bed's extrapolated densities feed
/// the fluid's undamped density noise back (the deep layers' ghosts lie up to 7 dp away, which
/// amplifies the gradient's noise), and a sloshing mode grows from t = 0.6 s (0.1 m/s and
/// pressure noise of 50 % by t = 2 s); DualSPHysics runs mDBC with density diffusion.
fn tank_yaml_with(boundary: &str, rows: &str, coefsound: f64, tmax: f64) -> String {
    format!(
        "
name: tank_{boundary}
dp: 0.02
constants: {{cfl: 0.2, boundary: {boundary}, density_diffusion: fourtakas, coefsound: {coefsound}}}
run: {{tmax: {tmax}, tout: 0.1}}
gauges:
  interval: 0.01
  elevation: [0.2, 0.5, 0.8]
  points: [[0.5, 0.033941]]
geometry:
  fluid:
    - box: {{min: [0.0, 0.0], max: [1.0, 0.5]}}
      rows: {rows}
  walls:
    - polyline: [[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]]
"
    )
}

/// What a still-tank run gives, averaged over its settled window.
struct Tank {
    /// Gap [dp] per frame time: mean z of the lowest fluid row (x in [0.2, 0.8]) minus the
    /// bed's interface z = 0.
    gaps: Vec<(f64, f64)>,
    /// The gap averaged over the window [dp].
    gap: f64,
    /// The probe's pressure averaged over the window [Pa].
    p_probe: f64,
    /// rho0 g (mean surface - z_probe) [Pa]: the reference (incompressible water).
    p_expect: f64,
    /// The weight of the water above the probe per unit area [Pa]: g (rho0 0.5 m - rho z_probe),
    /// the column's mass per width less the part below the probe at the probe's density (the
    /// hydrostatic pressure of the weakly compressible model fluid).
    p_weight: f64,
    /// Fluid particles lost.
    lost: usize,
}

impl Tank {
    fn err(&self) -> f64 {
        self.p_probe / self.p_expect - 1.0
    }
    fn err_weight(&self) -> f64 {
        self.p_probe / self.p_weight - 1.0
    }
}

/// Runs the tank to `window[1]` and averages over `window`.
fn still_tank(tmp: &Path, boundary: &str, rows: &str, coefsound: f64, window: [f64; 2]) -> Tank {
    let name = format!("tank_{boundary}_{rows}_c{coefsound}");
    let dir = generate(
        tmp,
        &name,
        &tank_yaml_with(boundary, rows, coefsound, window[1]),
    );
    let rc = ResolvedCase::load(&dir.case_file()).unwrap();
    solve_quiet(&dir, "cpu", tmp);
    let inside = |t: f64| t >= window[0] - 1e-9 && t <= window[1] + 1e-9;
    let (gaps, lost) = bed_gaps(&dir, &rc, 0.2..=0.8);
    let elev = read_rows(&dir.gauges_dir().join("elevation.csv"));
    let surf: Vec<f64> = elev
        .iter()
        .filter(|r| inside(r[0]))
        .flat_map(|r| r[1..].iter().copied())
        .filter(|z| z.is_finite())
        .collect();
    let surface = mean(&surf);
    let z_probe = 0.033941;
    let pts = read_rows(&dir.gauges_dir().join("points.csv"));
    // columns: time, u, w, p
    let p: Vec<f64> = pts.iter().filter(|r| inside(r[0])).map(|r| r[3]).collect();
    let g: Vec<f64> = gaps.iter().filter(|g| inside(g.0)).map(|g| g.1).collect();
    let c = &rc.constants;
    let p_probe = mean(&p);
    let rho = flume_core::eos::tait_density(p_probe, c.rho0, rc.derived.b, c.gamma);
    Tank {
        gap: mean(&g),
        gaps,
        p_probe,
        p_expect: c.rho0 * c.g * (surface - z_probe),
        p_weight: c.g * (c.rho0 * 0.5 - rho * z_probe),
        lost,
    }
}

/// Still tank, DBC against mDBC. The gap (mean z of the lowest fluid row minus the bed's
/// interface, docs/physics.md §1.1) starts at 0.5 dp; settled, mDBC's stays in [0.4, 0.6] dp
/// (measured 0.47 dp from hydrostatic rows, whose lowest row starts at 0.495 dp; 0.51 dp from the
/// lattice). DBC's is measured and printed, not asserted: here it does not grow but shrinks,
/// to 0.39 dp (the bed starts at rho0 and the fluid sinks into it until its density balances
/// the column).
///
/// The pressure at the probe at the interface + h against the hydrostatic pressure. The probe
/// reading oscillates by +-1.5 % with a period of about 1.2 s (the lowest row stays within
/// 0.04 dp meanwhile), so the mDBC runs that are asserted average over two periods,
/// t in [1.1, 3.5] s. From hydrostatic rows (`rows: hydrostatic`):
/// - at the paper's coefsound 10, within 1 % of the weight of the water above (measured
///   +0.64 %) and within 1.5 % of the rho0 g (mean surface - z), which leaves out the
///   model fluid's own compression (0.47 % of the depth at this c0; measured +1.04 %);
/// - at DualSPHysics' default coefsound 20, within the 1 % of rho0 g (mean surface -
///   z) (measured +0.31 %).
///
/// From the lattice start (docs/physics.md §3.3: rows dp apart carrying the hydrostatic density)
/// mDBC measures +2.3 % at coefsound 10 over [1, 2] s, asserted within 3 %: the particle volumes
/// m / rho do not tile the lattice, the rows close up, and continuity adds that compression to a
/// density that already held it, so the pressure exceeds the weight of the water above (+2.5 %,
/// printed). DBC from hydrostatic rows, coefsound 10, [1, 2] s: printed (+0.63 %).
#[test]
fn mdbc_closes_the_gap_in_a_still_tank() {
    let tmp = tempfile::tempdir().unwrap();
    let long = [1.1, 3.5];
    let short = [1.0, 2.0];
    let m = still_tank(tmp.path(), "mdbc", "hydrostatic", 10.0, long);
    let s = still_tank(tmp.path(), "mdbc", "hydrostatic", 20.0, long);
    let d = still_tank(tmp.path(), "dbc", "hydrostatic", 10.0, short);
    let l = still_tank(tmp.path(), "mdbc", "lattice", 10.0, short);
    for (name, t) in [
        ("mdbc", &m),
        ("mdbc coefsound 20", &s),
        ("dbc", &d),
        ("mdbc from the lattice start", &l),
    ] {
        eprintln!(
            "still tank {name}: gap [dp] by time: {}",
            gap_series(&t.gaps, 1, 3)
        );
        eprintln!(
            "still tank {name}: settled gap {:.3} dp; p at interface + h {:.1} Pa vs rho0 g (surface - z) {:.1} Pa ({:+.2} %), vs the weight above {:.1} Pa ({:+.2} %); {} lost",
            t.gap,
            t.p_probe,
            t.p_expect,
            100.0 * t.err(),
            t.p_weight,
            100.0 * t.err_weight(),
            t.lost
        );
    }
    let show = |t: &Tank| {
        format!(
            "{:.1} Pa vs {:.1} Pa ({:+.2} %), vs the weight {:.1} Pa ({:+.2} %)",
            t.p_probe,
            t.p_expect,
            100.0 * t.err(),
            t.p_weight,
            100.0 * t.err_weight()
        )
    };
    for (name, t) in [
        ("mdbc", &m),
        ("mdbc coefsound 20", &s),
        ("mdbc from the lattice start", &l),
    ] {
        assert_eq!(t.lost, 0, "{name}: lost particles");
        assert!((0.4..=0.6).contains(&t.gap), "{name}: gap {:.3} dp", t.gap);
    }
    assert!(m.err_weight().abs() < 0.01, "mdbc: {}", show(&m));
    assert!(m.err().abs() < 0.015, "mdbc: {}", show(&m));
    assert!(s.err().abs() < 0.01, "mdbc coefsound 20: {}", show(&s));
    assert!(
        l.err().abs() < 0.03,
        "mdbc from the lattice start: {}",
        show(&l)
    );
    assert!(d.gap.is_finite(), "dbc gap {}", d.gap);
}

/// The dam break of solver.rs (a = 0.1 m, dp = a/40, coefsound 20, CFL 0.2) with mDBC: the
/// front (largest fluid x + dp/2) for T in [1.3, 3.0] within DBC's tolerance, 15 %, of
/// Martin & Moyce.
#[test]
fn mdbc_dam_break_follows_martin_moyce() {
    crate::solver::dam_break_follows_martin_moyce(
        "dam_mdbc",
        ", boundary: mdbc",
        &["--device", "cpu"],
        "mdbc dam break",
    );
}

/// mDBC on the GPU backend end to end (lavapipe in CI, where CI=true fails the test without
/// an adapter; elsewhere it skips without one): the real solver with `--device gpu` on a still
/// tank half as wide as [`tank_yaml_with`]'s (0.5 m x 0.5 m of water, dp 0.02, coefsound 10, CFL
/// 0.2, Fourtakas' diffusion, mDBC), 1 s. No fluid particle is lost, and the gap between the
/// lowest fluid row (x in [0.1, 0.4] m) and the bed's interface, averaged over t in [0.5, 1] s,
/// lies in [0.4, 0.6] dp, the CPU test's bound for mDBC. Measured on lavapipe (lattice start,
/// before the rows started hydrostatic): 0.498 dp (the series stays within 0.486..0.503 dp);
/// the same run with `boundary: dbc` settles at 0.371 dp and fails the bound. The rows start
/// hydrostatic, and a probe at the interface + h, averaged over t in [0.5, 1] s, reads the
/// same on the GPU as on the CPU within 0.1 % (measured 0.001 %) and within 1.5 % of the
/// weight of the water above (measured +0.86 %, gap 0.474 dp; the window is shorter than the
/// reading's slow 1.2 s oscillation, which the CPU test averages out). The solver took 18-33 s
/// on lavapipe on a loaded 2-core machine.
#[test]
fn mdbc_on_the_gpu_closes_the_gap() {
    let Some(tmp) = gpu_dir_or_skip("mdbc_on_the_gpu_closes_the_gap") else {
        return;
    };
    let yaml = "
name: tank_gpu
dp: 0.02
constants: {cfl: 0.2, boundary: mdbc, density_diffusion: fourtakas}
run: {tmax: 1.0, tout: 0.05}
gauges:
  interval: 0.01
  points: [[0.25, 0.033941]]
geometry:
  fluid:
    - box: {min: [0.0, 0.0], max: [0.5, 0.5]}
      rows: hydrostatic
  walls:
    - polyline: [[0.0, 0.8], [0.0, 0.0], [0.5, 0.0], [0.5, 0.8]]
";
    let dir = generate(tmp.path(), "tank_gpu", yaml);
    let cpu = generate(tmp.path(), "tank_cpu", yaml);
    let rc = ResolvedCase::load(&dir.case_file()).unwrap();
    let wall = solve_quiet(&dir, "gpu", tmp.path());
    solve_quiet(&cpu, "cpu", tmp.path());
    // The probe at the interface + h over t in [0.5, 1] s on both backends.
    let probe = |d: &flume_core::layout::CaseDir| {
        let rows = read_rows(&d.gauges_dir().join("points.csv"));
        let p: Vec<f64> = rows.iter().filter(|r| r[0] >= 0.5).map(|r| r[3]).collect();
        mean(&p)
    };
    let (pg, pc) = (probe(&dir), probe(&cpu));
    let c = &rc.constants;
    let rho = flume_core::eos::tait_density(pg, c.rho0, rc.derived.b, c.gamma);
    let weight = c.g * (c.rho0 * 0.5 - rho * 0.033941);
    eprintln!(
        "gpu still tank mdbc: p at interface + h {pg:.1} Pa on the GPU, {pc:.1} Pa on the CPU ({:+.3} %); the weight above {weight:.1} Pa ({:+.2} %)",
        100.0 * (pg / pc - 1.0),
        100.0 * (pg / weight - 1.0)
    );
    assert!(
        (pg / pc - 1.0).abs() < 1e-3,
        "probe pressure GPU {pg:.1} Pa vs CPU {pc:.1} Pa"
    );
    assert!(
        (pg / weight - 1.0).abs() < 0.015,
        "probe pressure on the GPU {pg:.1} Pa vs the weight above {weight:.1} Pa"
    );
    let (gaps, lost) = bed_gaps(&dir, &rc, 0.1..=0.4);
    let settled: Vec<f64> = gaps.iter().filter(|g| g.0 >= 0.5).map(|g| g.1).collect();
    let gap = mean(&settled);
    eprintln!(
        "gpu still tank mdbc: gap [dp] by time: {}",
        gap_series(&gaps, 2, 3)
    );
    let n = settled.len();
    eprintln!("gpu still tank mdbc: settled gap {gap:.3} dp over {n} frames, {lost} lost, solver {wall:.1} s");
    assert!(n >= 10, "{n} frames in [0.5, 1] s");
    assert_eq!(lost, 0, "mdbc on the GPU lost particles");
    assert!(
        (0.4..=0.6).contains(&gap),
        "mdbc gap on the GPU {gap:.3} dp"
    );
}

/// The reduced flume of solver.rs (dp 0.04, 6 m flat bed, 1:3 beach) with `boundary: <b>`
/// and `mdbc_form: <form>`, Fourtakas' diffusion, CFL 0.2, to 5.5 s, and a gauge at x = 1 m.
fn paddle_flume(boundary: &str, form: &str) -> String {
    format!(
        "
name: paddle_{boundary}
dp: 0.04
constants: {{cfl: 0.2, boundary: {boundary}, density_diffusion: fourtakas, mdbc_form: {form}}}
run: {{tmax: 5.5, tout: 0.25}}
gauges: {{interval: 0.01, elevation: [1.0]}}
flume:
  depth: 1.4
  flat_length: 6
  beach: {{slope: 0.3333, length: 5}}
  paddle:
    height: 2.0
    wave: {{height: 0.2, period: 1.31, order: 2, phase: 0, ramp_periods: 1}}
"
    )
}

/// What the moving paddle gives with one boundary condition.
struct PaddleRun {
    /// Gap at the paddle's face [dp] per frame: mean x of the fluid column nearest the paddle
    /// (z in [0.2, 1.0] m, below the troughs) minus the face's interface (front particles'
    /// x + dp/2).
    gaps: Vec<(f64, f64)>,
    /// Fluid particles found behind the face's interface (more than 0.1 dp).
    behind: usize,
    /// Fluid particles lost.
    lost: usize,
    /// Mean crest-to-trough height at x = 1 m over t in [3, 5.5] s [m] (waves between zero
    /// up-crossings).
    height: f64,
    /// Worst paddle-particle position error against the law [m].
    law_error: f64,
    /// Steps whose dt was floored at dt_min.
    dt_floored: f64,
    /// Largest boundary density in any frame [kg/m^3].
    rho_b_max: f64,
}

fn run_paddle(tmp: &Path, boundary: &str, form: &str) -> PaddleRun {
    let dir = generate(
        tmp,
        &format!("paddle_{boundary}_{form}"),
        &paddle_flume(boundary, form),
    );
    let rc = ResolvedCase::load(&dir.case_file()).unwrap();
    let flume_core::paddle::PaddleLaw::Regular(law) =
        rc.paddle.as_ref().expect("the flume has a paddle").law
    else {
        panic!("a regular wave keeps Madsen's law")
    };
    solve_quiet(&dir, "cpu", tmp);
    let dp = rc.dp;
    let init = flume_core::vtk::read_frame(&dir.initial_particles())
        .unwrap()
        .particles;
    let face0 = (0..init.len())
        .filter(|&i| init.kind[i] == Kind::Moving)
        .map(|i| init.pos[i][0])
        .fold(f64::MIN, f64::max)
        + 0.5 * dp;
    let rest: std::collections::HashMap<u32, [f64; 2]> = (0..init.len())
        .filter(|&i| init.kind[i] == Kind::Moving)
        .map(|i| (init.id[i], init.pos[i]))
        .collect();
    let (mut gaps, mut behind, mut lost, mut law_error) = (Vec::new(), 0, 0, 0.0f64);
    let mut rho_b_max = 0.0f64;
    for (t, f) in frames(&dir) {
        let p = &f.particles;
        for i in (0..p.len()).filter(|&i| p.kind[i] != Kind::Fluid) {
            rho_b_max = rho_b_max.max(p.rho[i] as f64);
        }
        let face = face0 + law.position(t);
        for i in (0..p.len()).filter(|&i| p.kind[i] == Kind::Moving) {
            let r = rest[&p.id[i]];
            law_error = law_error.max((p.pos[i][0] - r[0] - law.position(t)).abs());
        }
        let xs: Vec<f64> = (0..p.len())
            .filter(|&i| p.kind[i] == Kind::Fluid && (0.2..=1.0).contains(&p.pos[i][1]))
            .map(|i| p.pos[i][0])
            .filter(|&x| x < face + 3.0 * dp)
            .collect();
        behind = behind.max(xs.iter().filter(|&&x| x < face - 0.1 * dp).count());
        let xmin = xs.iter().cloned().fold(f64::MAX, f64::min);
        let col: Vec<f64> = xs.into_iter().filter(|&x| x < xmin + 0.5 * dp).collect();
        gaps.push((t, (mean(&col) - face) / dp));
        lost = lost.max(rc.counts.fluid - p.count(Kind::Fluid));
    }
    let g: Vec<(f64, f64)> = read_rows(&dir.gauges_dir().join("elevation.csv"))
        .into_iter()
        .map(|r| (r[0], r[1]))
        .filter(|r| r.1.is_finite() && (3.0..=5.5).contains(&r.0))
        .collect();
    // crest-to-trough heights between consecutive zero up-crossings
    let heights = crate::solver::wave_heights(&g);
    // run_log.csv: time, dt, steps, fluid, removed, dt_min hits, wall
    let log = read_rows(&dir.root.join("run_log.csv"));
    let dt_floored = log.last().map_or(f64::NAN, |r| r[5]);
    PaddleRun {
        dt_floored,
        rho_b_max,
        gaps,
        behind,
        lost,
        height: if heights.is_empty() {
            f64::NAN
        } else {
            mean(&heights)
        },
        law_error,
    }
}

/// mDBC on a moving boundary: the piston paddle of the reduced flume, in both forms. The
/// paddle's particles follow the law (1e-6 m), their normals move with them (a piston
/// translates them unchanged), and the fluid stays against the moving face: the gap between the
/// face's interface and the nearest fluid column, averaged over the frames, lies in
/// [0.3, 0.75] dp with no frame beyond 1 dp (it starts at 0.5 dp); no fluid particle gets
/// behind the face and none is lost; the wave the paddle makes has its height at x = 1 m over
/// t in [3, 5.5] s within 25 % of H = 0.2 m. Measured (extrapolated form): mean gap 0.49 dp
/// (0.45 to 0.53 dp); the same run with DBC (`run_paddle(dir, "dbc", ..)`, not repeated here
/// to save a minute) 0.42 dp, shrinking to 0.36 dp by t = 4 s as the fluid presses into the
/// DBC paddle.
///
/// The `clone` form (pressure carried along rho0 (g - a_wall) . n, the paddle's acceleration
/// included) meets the same bounds (measured: mean gap 0.484 dp, H 0.2007 m), floors no step's
/// dt and gives no boundary particle more than 1,015 kg/m^3 (the bed's hydrostatic density at
/// its deepest layer is 1,010). This short flume's swash stays tame with either form (the
/// extrapolated one, printed: 0 floors, 1,011.5 kg/m^3); the full flume's, where the
/// extrapolated form reaches 1,145 kg/m^3 and floors dt 195 times by 6 s, is in docs/results/README.md.
#[test]
fn mdbc_on_the_moving_paddle() {
    let tmp = tempfile::tempdir().unwrap();
    let m = run_paddle(tmp.path(), "mdbc", "extrapolated");
    let c = run_paddle(tmp.path(), "mdbc", "clone");
    for (name, r) in [("mdbc", &m), ("mdbc clone", &c)] {
        let g: Vec<f64> = r.gaps.iter().map(|g| g.1).collect();
        eprintln!(
            "paddle {name}: gap [dp] by time: {}",
            gap_series(&r.gaps, 2, 2)
        );
        eprintln!(
            "paddle {name}: mean gap {:.3} dp, max {:.3} dp; {} behind the face, {} lost; H at x = 1 m {:.4} m; law error {:.1e} m; dt floored {} times; boundary density up to {:.1} kg/m^3",
            mean(&g),
            g.iter().cloned().fold(f64::MIN, f64::max),
            r.behind,
            r.lost,
            r.height,
            r.law_error,
            r.dt_floored,
            r.rho_b_max
        );
        let (gm, gx) = (mean(&g), g.iter().cloned().fold(f64::MIN, f64::max));
        assert!(
            (0.3..=0.75).contains(&gm),
            "{name}: mean gap at the paddle {gm:.3} dp"
        );
        assert!(gx <= 1.0, "{name}: gap at the paddle reached {gx:.3} dp");
        assert_eq!(r.behind, 0, "{name}: fluid behind the paddle");
        assert_eq!(r.lost, 0, "{name}: lost particles");
        assert!(
            r.law_error < 1e-6,
            "{name}: paddle off its law by {} m",
            r.law_error
        );
        assert!(
            (r.height / 0.2 - 1.0).abs() < 0.25,
            "{name}: wave height at x = 1 m: {}",
            r.height
        );
    }
    assert_eq!(c.dt_floored, 0.0, "clone form: dt floored");
    assert!(
        c.rho_b_max < 1015.0,
        "clone form: boundary density {}",
        c.rho_b_max
    );
}
