//! `gencase`: fills a case's geometry with particles and writes the case directory.
//!
//! [`generate`] turns a validated [`CaseFile`] into particles and a [`ResolvedCase`] without
//! touching the disk; [`write_case`] writes them; [`run`] is the program.

pub mod bodies;
pub mod estimate;
pub mod fill;
pub mod flume;
pub mod geometry;
pub mod primitives;
pub mod runtime;
#[cfg(test)]
mod users_folder;
pub mod wavemaker;
#[cfg(test)]
mod wavemaker_tests;

use anyhow::Context;
use estimate::Estimate;
use flume_core::case::{BoxSpec, CaseError, CaseFile, MAX_LAYERS};
use flume_core::layout::CaseDir;
use flume_core::manifest::{Manifest, ROOT_ENTRY};
use flume_core::particles::{Kind, ParticleSet};
use flume_core::resolve::{
    Counts, Derived, Estimates, ResolvedBeach, ResolvedCase, CONVENTIONS, RESOLVED_FORMAT,
    RESOLVED_VERSION,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Command-line overrides of the case file (gencase's options; each field's doc comment is
/// its `--help` text).
#[derive(Debug, Clone, Default, clap::Args)]
pub struct Overrides {
    /// Override the particle spacing dp [m] (a positive number).
    #[arg(long, allow_negative_numbers = true)]
    pub dp: Option<f64>,
    /// Override the output (case) directory.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Override the simulated time run.tmax [s] (a positive number).
    #[arg(long, allow_negative_numbers = true)]
    pub tmax: Option<f64>,
    /// Override any key of the case file: `--set constants.density_diffusion=fourtakas`
    /// (dotted key, YAML value; repeatable). For variants without copying the file. Errors
    /// about a key set this way name the --set.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
    /// Generate even when the memory estimate exceeds the available memory (MemAvailable);
    /// the hard bounds (2^31 particles, 1e7 spacings along an axis) still apply.
    #[arg(long)]
    pub force: bool,
}

/// What the generation may use: the memory available, and whether to go beyond it.
#[derive(Debug, Clone, Copy, Default)]
pub struct Limits {
    /// Bytes of memory available (None: unknown, not checked).
    pub available: Option<u64>,
    /// Generate even when the estimate exceeds `available`.
    pub force: bool,
}

impl Limits {
    /// The machine's available memory (`MemAvailable`), with `force`.
    pub fn from_system(force: bool) -> Self {
        Self {
            available: estimate::available_memory(),
            force,
        }
    }
}

/// Applies `--set key=value` overrides to a parsed case ([`flume_core::sets`], as post's): the
/// value is YAML (`0.2`, `fourtakas`, `[1.0, 2.0]`); keys are dotted paths into the case file
/// (a number indexes a list), created where missing.
pub fn apply_sets(case: &CaseFile, sets: &[String]) -> anyhow::Result<CaseFile> {
    use flume_core::sets;
    if sets.is_empty() {
        return Ok(case.clone());
    }
    let mut root = serde_norway::to_value(case)?;
    for s in sets {
        let set = sets::parse(s)?;
        sets::apply(&mut root, &set)?;
    }
    serde_norway::from_value(root).map_err(|e| {
        let mut msg = e.to_string();
        if let Some(i) = msg.rfind(" at line ") {
            msg.truncate(i);
        }
        anyhow::anyhow!("--set {}: {msg}", sets.join(" --set "))
    })
}

/// A generated case: particles, resolved case, warnings.
#[derive(Debug, Clone)]
pub struct Generated {
    /// The resolved case (what `case.yaml` holds).
    pub resolved: ResolvedCase,
    /// The particles (what `initial.vtk` holds).
    pub particles: ParticleSet,
    /// Boundary normals (vector to the wall's interface; zero for fluid), for mDBC.
    pub normals: Vec<[f32; 2]>,
    /// Warnings for the user.
    pub warnings: Vec<String>,
    /// Seconds spent filling.
    pub fill_seconds: f64,
    /// The estimate made before filling.
    pub estimate: Estimate,
    /// The memory available when it was made [bytes], if known.
    pub available: Option<u64>,
    /// The paddle's signal, written to the case directory as [`wavemaker::SIGNAL_FILE`].
    pub paddle_signal: Option<String>,
}

/// Boundary layers for full kernel support: ceil(2h / dp) (saturating: an absurd h/dp gives
/// `u32::MAX`, which [`generate`] refuses).
pub fn default_layers(h: f64, dp: f64) -> u32 {
    ((2.0 * h / dp) - 1e-9).ceil() as u32
}

/// Generates the case in memory, with the machine's available memory as the limit. `text` is
/// the case file's text, for locating errors.
pub fn generate(case: &CaseFile, file: &Path, text: &str) -> Result<Generated, CaseError> {
    generate_with(case, file, text, Limits::from_system(false))
}

/// Generates the case in memory. Before any particle is placed, the particle count and memory
/// are estimated from the geometry ([`Estimate`]): beyond the hard bounds the case is refused,
/// beyond `limits.available` unless `limits.force`.
pub fn generate_with(
    case: &CaseFile,
    file: &Path,
    text: &str,
    limits: Limits,
) -> Result<Generated, CaseError> {
    let c = &case.constants;
    let coefh = c.resolved_coefh();
    let dp = case.dp;
    let h = flume_core::kernel::smoothing_length(coefh, dp);
    let start = Instant::now();
    check_layers(case, h, file, text)?;
    let (mut scene, hswl_geom, paddle, extent, mut warnings, still) =
        compile_scene(case, h, file, text)?;
    let (paddle, paddle_signal, reach) = match paddle {
        Some((p, s, r)) => (Some(p), s, r),
        None => (None, None, 0.0),
    };
    bodies::add(case, &mut scene, file, text)?;
    warnings.extend(bodies::floating_warnings(case));
    let hswl = c.hswl.unwrap_or(hswl_geom);
    let mut constants = c.clone();
    constants.coefh = Some(coefh);
    constants.hdp = Some(h / dp);
    constants.hswl = Some(hswl);
    let mut scratch = case.clone();
    scratch.constants = constants.clone();
    let derived = Derived::compute(&scratch, coefh, hswl);
    let law = fill::DensityLaw {
        rho0: c.rho0,
        g: c.g,
        b: derived.b,
        gamma: c.gamma,
    };
    let est = Estimate::of(&scene);
    let too_big = |why: String, hint: &str| {
        CaseError::at_field(
            file,
            text,
            "dp",
            format!(
                "refusing to generate at dp = {} m: {why}: {hint}",
                flume_core::case::show(dp)
            ),
        )
    };
    if let Some(why) = est.hard_limit() {
        return Err(too_big(why, "use a larger dp"));
    }
    if let Some(why) = est.memory_limit(limits.available) {
        if !limits.force {
            return Err(too_big(why, "use a larger dp (--force generates anyway)"));
        }
        warnings.push(format!("{why}; generating anyway (--force)"));
    }
    let filled = fill::fill(&scene, law);
    let water = law.still_water(scene.still_surface());
    let fill_seconds = start.elapsed().as_secs_f64();

    let particles = &filled.particles;
    let counts = Counts {
        fluid: particles.count(Kind::Fluid),
        fixed: particles.count(Kind::Fixed),
        moving: particles.count(Kind::Moving),
        total: particles.len(),
    };
    if counts.fluid == 0 {
        return Err(CaseError::at_field(
            file,
            text,
            if case.flume.is_some() {
                "flume"
            } else {
                "geometry.fluid"
            },
            format!("the geometry holds no fluid particle at dp = {dp} m"),
        ));
    }
    if counts.fixed + counts.moving == 0 {
        warnings.push("the case has no boundary particles: the fluid falls freely".into());
    }
    // A body must lie in the domain given (checked before the particles are, for the clearer
    // message), or in the flume; in a `geometry:` case without a domain it may close the tank
    // itself (the default domain holds it).
    let resolve_bodies = |within: &BoxSpec, what: &str| {
        bodies::resolve(case, &filled, &water, dp, (within, what), file, text)
    };
    let in_domain = case
        .domain
        .map(|d| resolve_bodies(&d, "the domain"))
        .transpose()?;
    let domain = match case.domain {
        Some(d) => {
            check_domain_holds(particles, &d, reach, file, text)?;
            d
        }
        None => default_domain(particles, extent, h),
    };
    let bodies = match (in_domain, extent) {
        (Some(b), _) => b,
        (None, Some((lo, hi))) => resolve_bodies(&BoxSpec { min: lo, max: hi }, "the flume")?,
        (None, None) => resolve_bodies(&domain, "the domain")?,
    };
    case.gauges.check_in_domain(file, text, &domain)?;
    if let Some(z) = &case.damping {
        match extent {
            Some((_, hi)) if case.flume.is_some() => {
                z.check_within(file, text, 0.0, hi[0], "the flume")?
            }
            _ => z.check_within(file, text, domain.min[0], domain.max[0], "the domain")?,
        }
    }
    let resolved = ResolvedCase {
        format: RESOLVED_FORMAT.into(),
        version: RESOLVED_VERSION,
        name: case.name.clone(),
        source: file.to_path_buf(),
        dp,
        constants,
        derived,
        run: case.run.clone(),
        gauges: case.gauges.clone(),
        domain,
        paddle,
        still_water_level: still,
        damping: case.damping,
        bodies,
        beach: case.flume.as_ref().and_then(ResolvedBeach::of_flume),
        counts,
        estimates: Estimates::compute(counts.total, &case.run),
        particles: CaseDir::initial_particles_rel().to_path_buf(),
        conventions: CONVENTIONS.into(),
    };
    // The check the solver makes when it reads case.yaml, here against the source file.
    resolved.validate(file, text)?;
    Ok(Generated {
        resolved,
        particles: filled.particles,
        normals: filled.normals,
        warnings,
        fill_seconds,
        estimate: est,
        available: limits.available,
        paddle_signal,
    })
}

/// Refuses an h/dp whose default boundary layers (ceil(2h/dp)) exceed [`MAX_LAYERS`] where a
/// wall uses the default.
fn check_layers(case: &CaseFile, h: f64, file: &Path, text: &str) -> Result<(), CaseError> {
    let (c, dp) = (&case.constants, case.dp);
    let uses_default_layers = match (&case.flume, &case.geometry) {
        (Some(f), _) => f.layers.is_none(),
        (_, Some(g)) => g
            .walls
            .iter()
            .any(|w| w.polyline.is_some() && w.layers.is_none()),
        _ => false,
    };
    if uses_default_layers && default_layers(h, dp) > MAX_LAYERS {
        let field = if c.hdp.is_some() {
            "constants.hdp"
        } else {
            "constants.coefh"
        };
        return Err(CaseError::at_field(
            file,
            text,
            field,
            format!(
                "h/dp = {:.4} asks for {} boundary layers (ceil(2h/dp)), more than {MAX_LAYERS}: use a smaller h/dp, or give the walls' `layers`",
                h / dp,
                estimate::count(2.0 * h / dp)
            ),
        ));
    }
    Ok(())
}

/// What compiling the geometry gives: the scene, the still-water depth the geometry implies,
/// the paddle, the moving parts' extent, warnings and the still-water level (flumes).
type Compiled = (
    fill::Scene,
    f64,
    Option<(flume_core::resolve::PaddleMotion, Option<String>, f64)>,
    Option<([f64; 2], [f64; 2])>,
    Vec<String>,
    Option<f64>,
);

/// Compiles the case's `flume:` or `geometry:` into a scene to fill at spacing dp.
fn compile_scene(case: &CaseFile, h: f64, file: &Path, text: &str) -> Result<Compiled, CaseError> {
    let (c, dp) = (&case.constants, case.dp);
    Ok(if let Some(f) = &case.flume {
        let layers = f.layers.unwrap_or_else(|| default_layers(h, dp));
        let fl = flume::compile(f, dp, layers, c.g, h, file, text)?;
        (
            fl.scene,
            f.depth,
            Some((fl.paddle, fl.signal, fl.reach)),
            Some(fl.extent),
            fl.warnings,
            Some(f.depth),
        )
    } else {
        let g = case
            .geometry
            .as_ref()
            .expect("validated: flume or geometry");
        let (scene, hswl) = primitives::compile(g, dp, default_layers(h, dp), file, text)?;
        (scene, hswl, None, None, Vec::new(), None)
    })
}

/// The default domain: the particles' extent and the moving boundaries' whole path, plus a
/// margin (a kernel support and more above, for splashes).
fn default_domain(p: &ParticleSet, extent: Option<([f64; 2], [f64; 2])>, h: f64) -> BoxSpec {
    let (mut lo, mut hi) = geometry::bounds(&p.pos);
    if let Some((elo, ehi)) = extent {
        for k in 0..2 {
            lo[k] = lo[k].min(elo[k]);
            hi[k] = hi[k].max(ehi[k]);
        }
    }
    let size = [hi[0] - lo[0], hi[1] - lo[1]];
    let m = 2.0 * h;
    BoxSpec {
        min: [lo[0] - m, lo[1] - m],
        max: [hi[0] + m, hi[1] + m.max(0.5 * size[1])],
    }
}

fn check_domain_holds(
    p: &ParticleSet,
    d: &BoxSpec,
    reach: f64,
    file: &Path,
    text: &str,
) -> Result<(), CaseError> {
    let e = reach;
    for (i, q) in p.pos.iter().enumerate() {
        let reach = if p.kind[i] == Kind::Moving { e } else { 0.0 };
        if q[0] - reach < d.min[0] || q[0] + reach > d.max[0] || q[1] < d.min[1] || q[1] > d.max[1]
        {
            return Err(CaseError::at_field(
                file,
                text,
                "domain",
                format!(
                    "particle {i} at ({:.4}, {:.4}) m (or its path) lies outside the domain",
                    q[0], q[1]
                ),
            ));
        }
    }
    Ok(())
}

/// What gencase found at the output directory before writing anything.
#[derive(Debug, Clone, PartialEq)]
pub enum DirState {
    /// Nothing there: gencase creates the directory (and records it as its own).
    Missing,
    /// An empty directory: written into, nothing to remove.
    Empty,
    /// A case directory with a manifest: the entries it lists are an earlier run's.
    Ours(Manifest),
    /// A case directory of an older gencase (a resolved `case.yaml`, no manifest): written
    /// into, nothing removed.
    OldCase,
}

/// Looks at the output directory, touching nothing, and refuses one that is not ours: a file,
/// or a non-empty directory with neither a manifest nor a gencase `case.yaml`.
pub fn inspect_dir(dir: &CaseDir) -> anyhow::Result<DirState> {
    let root = &dir.root;
    let meta = match std::fs::metadata(root) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(DirState::Missing),
        Err(e) => return Err(e).with_context(|| format!("cannot read {}", root.display())),
    };
    if !meta.is_dir() {
        anyhow::bail!(
            "the output directory {} exists and is not a directory: choose another `output` (or --out)",
            root.display()
        );
    }
    if let Some(m) = Manifest::load(root)
        .with_context(|| format!("cannot read {}", Manifest::path(root).display()))?
    {
        return Ok(DirState::Ours(m));
    }
    let mut entries =
        std::fs::read_dir(root).with_context(|| format!("cannot read {}", root.display()))?;
    if entries.next().is_none() {
        return Ok(DirState::Empty);
    }
    let old_case = std::fs::read_to_string(dir.case_file())
        .map(|t| {
            t.lines()
                .any(|l| l.trim() == format!("format: {RESOLVED_FORMAT}"))
        })
        .unwrap_or(false);
    if old_case {
        return Ok(DirState::OldCase);
    }
    anyhow::bail!(
        "the output directory {} is not empty and is not a case directory gencase wrote (it has no {}): gencase writes only into its own folders; choose another `output` (or --out), or empty it",
        root.display(),
        flume_core::manifest::MANIFEST_FILE
    )
}

/// What [`write_case`] did besides writing the case.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Written {
    /// The earlier run's entries it removed (those the manifest listed).
    pub removed: Vec<PathBuf>,
    /// Warnings (an older case directory left as it was).
    pub warnings: Vec<String>,
}

/// Writes the case directory: `initial.vtk`, then `case.yaml` (last, so a case.yaml always
/// has its particles), recording both (and the directory, when it creates it) in the
/// directory's manifest. Of an earlier run only what the manifest lists is removed; a
/// directory that is not ours is refused before anything is written ([`inspect_dir`]).
pub fn write_case(g: &Generated, dir: &CaseDir) -> anyhow::Result<Written> {
    let state = inspect_dir(dir)?;
    let root = &dir.root;
    let mut written = Written::default();
    let mut manifest = Manifest::default();
    match state {
        DirState::Missing => {
            std::fs::create_dir_all(root)
                .with_context(|| format!("cannot create the case directory {}", root.display()))?;
            manifest.insert(ROOT_ENTRY, true)?;
        }
        DirState::Empty => {}
        DirState::OldCase => written.warnings.push(format!(
            "{} holds a case of an older gencase (no {}): the new case is written into it and nothing is removed; delete the earlier run's frames/, gauges/, checkpoints/, post/ and run_log.csv yourself if they are stale",
            root.display(),
            flume_core::manifest::MANIFEST_FILE
        )),
        DirState::Ours(m) => {
            manifest = m;
            let keep = [dir.case_file(), dir.initial_particles()];
            for e in manifest.entries() {
                let p = root.join(&e.rel);
                if keep.contains(&p) {
                    continue;
                }
                if flume_core::manifest::remove_entry(root, &e)
                    .with_context(|| format!("cannot remove {}", p.display()))?
                {
                    written.removed.push(p);
                }
                if let Some(rel) = e.rel.to_str() {
                    manifest.forget(rel);
                }
            }
        }
    }
    flume_core::fsio::remove_stale_tmp(root)
        .with_context(|| format!("cannot remove stale temporary files in {}", root.display()))?;
    manifest.insert("case.yaml", false)?;
    manifest.insert("initial.vtk", false)?;
    if g.paddle_signal.is_some() {
        manifest.insert(wavemaker::SIGNAL_FILE, false)?;
    }
    manifest
        .save(root)
        .with_context(|| format!("cannot write {}", Manifest::path(root).display()))?;
    let rc = &g.resolved;
    let press: Vec<f32> = g
        .particles
        .rho
        .iter()
        .map(|&r| {
            flume_core::eos::tait_pressure(
                r as f64,
                rc.constants.rho0,
                rc.derived.b,
                rc.constants.gamma,
            ) as f32
        })
        .collect();
    flume_core::vtk::write_frame_with_normals(
        &dir.initial_particles(),
        &g.particles,
        &press,
        Some(&g.normals),
        0.0,
        &flume_core::vtk::FrameOptions::default(),
    )?;
    if let Some(signal) = &g.paddle_signal {
        let path = root.join(wavemaker::SIGNAL_FILE);
        flume_core::fsio::write_string_atomic(&path, signal)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    rc.save(&dir.case_file())
        .with_context(|| format!("cannot write {}", dir.case_file().display()))?;
    Ok(written)
}

/// The summary's paddle line.
fn paddle_line(p: &flume_core::resolve::PaddleMotion) -> String {
    use flume_core::paddle::PaddleLaw;
    let kind = match p.kind {
        flume_core::paddle::PaddleKind::Piston => "piston".to_string(),
        flume_core::paddle::PaddleKind::Flap => {
            format!("flap hinged at z = {} m", p.hinge.unwrap_or(0.0))
        }
    };
    match &p.law {
        PaddleLaw::Regular(l) => format!(
            "  paddle: stroke S0 = {:.5} m, e2 = {:.6} m, wavelength {:.3} m (linear), ramp {:.2} s\n",
            l.stroke, l.e2, p.wavelength, l.ramp_time
        ),
        PaddleLaw::Components(c) => format!(
            "  paddle ({kind}): {} component(s), |X| <= {:.4} m at the still-water level, H {} m, T(p) {} s, linear L {:.3} m, ramp {:.2} s{}\n",
            c.components.len(),
            c.bound(),
            p.wave_height,
            p.period,
            p.wavelength,
            c.ramp_time,
            if c.duration.is_some() { format!(", signal in {}", wavemaker::SIGNAL_FILE) } else { String::new() }
        ),
        PaddleLaw::Solitary(s) => format!(
            "  paddle ({kind}): solitary wave H = {} m on d = {} m (Goring), moving from t = {} s for {:.3} s, signal in {}\n",
            s.height, s.depth, s.start, p.period, wavemaker::SIGNAL_FILE
        ),
        PaddleLaw::File(f) => format!(
            "  paddle ({kind}): motion file copied to {}, ramp {} s\n",
            f.file.display(),
            f.ramp_time
        ),
    }
}

/// A short summary of the generated case for the terminal.
pub fn summary(g: &Generated, dir: &CaseDir) -> String {
    let rc = &g.resolved;
    let d = &rc.derived;
    let c = &rc.counts;
    let mut s = String::new();
    s += &format!("case `{}` -> {}\n", rc.name, dir.root.display());
    s += &format!(
        "  particles: {} ({} fluid, {} fixed, {} moving), filled in {:.3} s\n",
        c.total, c.fluid, c.fixed, c.moving, g.fill_seconds
    );
    s += &format!("  dp = {} m, h = {:.5} m (h/dp = {:.3}), c0 = {:.2} m/s, B = {:.4e} Pa, mass = {:.4} kg/m\n", rc.dp, d.h, d.hdp, d.c0, d.b, d.mass);
    s += &format!(
        "  dt estimate = {:.3e} s (CFL {}), about {} steps to tmax = {} s\n",
        d.dt_initial, rc.constants.cfl, d.steps_estimate, rc.run.tmax
    );
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    s += &format!("  {}\n", runtime::summary_line(rc, threads));
    if let Some(p) = &rc.paddle {
        s += &paddle_line(p);
    }
    s += &format!(
        "  domain: x [{:.3}, {:.3}] m, z [{:.3}, {:.3}] m\n",
        rc.domain.min[0], rc.domain.max[0], rc.domain.min[1], rc.domain.max[1]
    );
    s += &bodies::summary(&rc.bodies);
    let e = &rc.estimates;
    s += &format!(
        "  memory about {:.0} MB; {} frames of {:.1} MB ({:.0} MB of disk)\n",
        e.memory_mb, e.frames, e.frame_mb, e.disk_mb
    );
    let avail = g
        .available
        .map(|a| format!(", {} available", estimate::bytes(a as f64)))
        .unwrap_or_default();
    s += &format!(
        "  estimated before filling: about {} particles, {} of memory to generate{avail}\n",
        estimate::count(g.estimate.particles),
        estimate::bytes(g.estimate.bytes)
    );
    if !g.warnings.is_empty() {
        s += &format!("  {} warning(s), on stderr\n", g.warnings.len());
    }
    s
}

/// The program: read, override, validate, estimate, generate, write, record as the last case.
/// Warnings go to stderr (`gencase: warning: ...`), also with `quiet`; the summary to stdout.
pub fn run(case_path: &Path, ov: &Overrides, quiet: bool) -> anyhow::Result<()> {
    let (mut case, text) = flume_core::case::read_yaml::<CaseFile>(case_path)?;
    // Overrides change the case, not the file: errors about them name the flag.
    check_overrides(ov)?;
    if let Some(dp) = ov.dp {
        case.dp = dp;
    }
    if let Some(out) = &ov.out {
        case.output = Some(out.clone());
    }
    if let Some(t) = ov.tmax {
        case.run.tmax = t;
    }
    let mut case = apply_sets(&case, &ov.set)?;
    let set_constants: Vec<String> = ov
        .set
        .iter()
        .filter_map(|s| s.strip_prefix("constants.")?.split('=').next())
        .map(String::from)
        .collect();
    case.constants.apply_preset(&text, &set_constants);
    let blame = |e: CaseError| blame_overrides(e, ov);
    case.validate(case_path, &text).map_err(blame)?;
    let g = generate_with(&case, case_path, &text, Limits::from_system(ov.force)).map_err(blame)?;
    let dir = CaseDir::new(case.output_dir());
    let written = write_case(&g, &dir)?;
    let cwd = std::env::current_dir().context("cannot read the current directory")?;
    dir.record_last(&cwd).with_context(|| {
        format!(
            "cannot record the case in {}",
            flume_core::layout::LAST_CASE_FILE
        )
    })?;
    for w in g.warnings.iter().chain(&written.warnings) {
        eprintln!("gencase: warning: {w}");
    }
    if !quiet {
        let mut text = summary(&g, &dir);
        for r in &written.removed {
            text += &format!("  removed the earlier run's {}\n", r.display());
        }
        text += &format!(
            "  wrote {} and {}\n",
            dir.case_file().display(),
            dir.initial_particles().display()
        );
        // A closed pipe (`gencase ... | head`) is not an error: the case is written.
        use std::io::Write;
        let _ = std::io::stdout().write_all(text.as_bytes());
    }
    Ok(())
}

/// Checks the command-line values themselves, naming the flag: `--dp: must be a positive
/// number, got 0`.
pub fn check_overrides(ov: &Overrides) -> anyhow::Result<()> {
    for (flag, v) in [("--dp", ov.dp), ("--tmax", ov.tmax)] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                anyhow::bail!(
                    "{flag}: must be a positive number, got {}",
                    flume_core::case::show(v)
                );
            }
        }
    }
    if let Some(out) = &ov.out {
        if let Some(m) = flume_core::case::output_problem(out) {
            anyhow::bail!("--out: {m}");
        }
    }
    Ok(())
}

/// Blames an error about a field that a flag set on the flag instead of the file's line:
/// `--dp 1e-7: refusing to generate ...`, `--set run.tout=0: field `run.tout`: ...`.
pub fn blame_overrides(e: CaseError, ov: &Overrides) -> anyhow::Error {
    let related = |key: &str| {
        e.field == key
            || e.field.starts_with(&format!("{key}."))
            || key.starts_with(&format!("{}.", e.field))
    };
    // The last --set of a key wins, as when they are applied.
    for s in ov.set.iter().rev() {
        if let Some((key, _)) = s.split_once('=') {
            if related(key.trim()) {
                let s = flume_core::message::elide(s, flume_core::message::MAX_QUOTED_CHARS);
                return anyhow::anyhow!("--set {s}: field `{}`: {}", e.field, e.message);
            }
        }
    }
    let flags = [
        (
            "dp",
            ov.dp.map(|v| format!("--dp {}", flume_core::case::show(v))),
        ),
        (
            "run.tmax",
            ov.tmax
                .map(|v| format!("--tmax {}", flume_core::case::show(v))),
        ),
        (
            "output",
            ov.out.as_ref().map(|v| format!("--out {}", v.display())),
        ),
    ];
    for (key, flag) in flags {
        if let Some(flag) = flag {
            if related(key) {
                return anyhow::anyhow!("{flag}: {}", e.message);
            }
        }
    }
    e.into()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::users_folder::{assert_users_files_kept, users_folder};
    use flume_core::case::parse_yaml;

    const FLUME: &str = include_str!("../../../cases/flume.yaml");

    fn gen(text: &str) -> Result<Generated, CaseError> {
        let p = Path::new("case.yaml");
        let case: CaseFile = parse_yaml(p, text)?;
        case.validate(p, text)?;
        generate(&case, p, text)
    }

    /// The x of the generated particles whose kind `keep` accepts.
    fn xs<'a>(
        g: &'a Generated,
        keep: impl Fn(Kind) -> bool + 'a,
    ) -> impl Iterator<Item = f64> + 'a {
        let ps = &g.particles;
        ps.pos
            .iter()
            .zip(&ps.kind)
            .filter(move |(_, k)| keep(**k))
            .map(|(p, _)| p[0])
    }

    #[test]
    fn resolved_constants_of_the_paper_flume() {
        let g = gen(FLUME).unwrap();
        let d = g.resolved.derived;
        assert!((d.c0 - 37.06).abs() < 0.005, "c0 {}", d.c0);
        assert!((d.h - 0.0339).abs() < 5e-5, "h {}", d.h);
        assert!((d.mass - 0.4).abs() < 1e-12);
        assert!((d.dt_initial - 9.16e-5).abs() < 1e-7);
        assert_eq!(default_layers(d.h, 0.02), 4);
        let p = g.resolved.paddle.unwrap();
        let flume_core::paddle::PaddleLaw::Regular(law) = p.law else {
            panic!("a regular wave keeps Madsen's law")
        };
        assert!((law.stroke - 0.10210).abs() < 1e-5);
    }

    #[test]
    fn flume_fluid_count_matches_area() {
        let g = gen(FLUME).unwrap();
        // water: 11 m x 1.4 m over the flat bed plus the triangle over the beach up to the
        // shoreline at x = 25 m
        let area = 11.0 * 1.4 + 0.5 * 14.0 * 1.4;
        let n = area / (0.02 * 0.02);
        let perimeter_rows = (11.0 + 14.07 + 1.4) / 0.02; // one row along the perimeter
        let fluid = g.resolved.counts.fluid as f64;
        assert!((fluid - n).abs() < perimeter_rows, "fluid {fluid} vs {n}");
        // every fluid particle is in the water, on the fluid side of the bed and beach
        for (i, p) in g.particles.pos.iter().enumerate() {
            if g.particles.kind[i] == Kind::Fluid {
                assert!(p[0] > 0.0 && p[1] > 0.0 && p[1] < 1.4);
                assert!(p[0] < 11.0 || p[1] > 0.1 * (p[0] - 11.0));
            }
        }
    }

    #[test]
    fn flume_normals_for_mdbc() {
        let g = gen(FLUME).unwrap();
        let p = &g.particles;
        let s = (1.0f64 + 0.01).sqrt();
        for i in 0..p.len() {
            let (x, n) = (p.pos[i], g.normals[i]);
            match p.kind[i] {
                Kind::Moving => assert!((n[0] as f64 + x[0]).abs() < 1e-6 && n[1] == 0.0),
                Kind::Fixed if x[0] > 12.0 && x[0] < 27.0 => {
                    // under the 1:10 beach: along its unit normal (-0.1, 1)/s, by the distance
                    let d = (0.1 * (x[0] - 11.0) - x[1]) / s;
                    assert!(
                        (n[0] as f64 + 0.1 * d / s).abs() < 1e-5
                            && (n[1] as f64 - d / s).abs() < 1e-5,
                        "{x:?} {n:?}"
                    );
                }
                Kind::Fixed if x[0] > 0.5 && x[0] < 10.5 => {
                    assert!((n[1] as f64 + x[1]).abs() < 1e-6 && n[0].abs() < 1e-6)
                }
                Kind::Fluid => assert_eq!(n, [0.0, 0.0]),
                _ => {}
            }
        }
    }

    #[test]
    fn domain_holds_the_paddles_whole_path() {
        let g = gen(FLUME).unwrap();
        let rc = &g.resolved;
        let flume_core::paddle::PaddleLaw::Regular(law) = rc.paddle.as_ref().unwrap().law else {
            panic!("regular")
        };
        let e = law.max_excursion();
        for (i, p) in g.particles.pos.iter().enumerate() {
            if g.particles.kind[i] == Kind::Moving {
                assert!(
                    p[0] - e > rc.domain.min[0] + rc.derived.h,
                    "back stroke leaves the domain"
                );
                assert!(p[0] + e < rc.domain.max[0]);
            }
        }
        // and the bed runs under the paddle's whole back stroke
        let bed_start = xs(&g, |k| k == Kind::Fixed).fold(f64::INFINITY, f64::min);
        assert!(bed_start < -(e + 4.0 * 0.02));
    }

    fn err_of(text: &str) -> CaseError {
        gen(text).expect_err("the case must be rejected")
    }

    #[test]
    fn physically_impossible_flumes_are_rejected_with_their_field() {
        let e = err_of(&FLUME.replace("depth: 1.4", "depth: 2.5"));
        assert_eq!(e.field, "flume.depth");
        assert_eq!(
            e.line,
            Some(
                FLUME
                    .lines()
                    .position(|l| l.contains("depth: 1.4"))
                    .map(|i| i + 1)
                    .unwrap()
            )
        );
        for (from, to, field, want) in [
            (
                "beach: {slope: 0.1, length: 17.0}",
                "beach: {slope: 0.1, length: 17.0}\n  length: 20.0",
                Some("flume.beach.length"),
                "longer than the flume",
            ),
            (
                "flat_length: 11.0",
                "flat_length: 0.03",
                None,
                "reaches the beach",
            ),
            (
                "flat_length: 11.0",
                "flat_length: 11.0\n  back_length: 0.05",
                Some("flume.back_length"),
                "leaves the tank",
            ),
        ] {
            let e = err_of(&FLUME.replace(from, to));
            if let Some(field) = field {
                assert_eq!(e.field, field);
            }
            assert!(e.message.contains(want), "{e}");
        }
        let e = err_of(&FLUME.replace("dp: 0.02", "dp: 0"));
        assert_eq!((e.field.as_str(), e.line), ("dp", Some(5)));
    }

    /// The shipped damping case resolves its zone into case.yaml; a zone past the end wall, or
    /// outside a box case's domain, is refused at `damping.x`.
    #[test]
    fn damping_zones_inside_the_flume_only() {
        const DAMPING: &str = include_str!("../../../cases/damping.yaml");
        let coarse = DAMPING.replace("dp: 0.02", "dp: 0.05");
        let g = gen(&coarse).unwrap();
        let z = g.resolved.damping.expect("the zone is resolved");
        assert_eq!(z.x, [2.6, 4.6]);
        let e = err_of(&coarse.replace("x: [2.6, 4.6]", "x: [2.6, 5.6]"));
        assert_eq!(e.field, "damping.x");
        assert!(e.message.contains("not inside the flume"), "{e}");
        let e = err_of(&coarse.replace("x: [2.6, 4.6]", "x: [2.6, 2.6]"));
        assert!(e.message.contains("two different"), "{e}");
        let boxed = "name: t\ndp: 0.05\ngeometry:\n  fluid:\n    - box: {min: [0, 0], max: [1, 0.5]}\n  walls:\n    - polyline: [[0, 0.8], [0, 0], [1, 0], [1, 0.8]]\ndamping: {x: [0.5, 3.0]}\n";
        let e = err_of(boxed);
        assert!(e.message.contains("not inside the domain"), "{e}");
    }

    #[test]
    fn water_above_the_walls_is_rejected() {
        let text = "name: t\ndp: 0.02\ngeometry:\n  fluid:\n    - box: {min: [0, 0], max: [1, 0.9]}\n  walls:\n    - polyline: [[0, 0.8], [0, 0], [1, 0], [1, 0.8]]\n";
        let e = err_of(text);
        assert_eq!(e.field, "geometry.fluid");
        assert!(e.message.contains("above the walls"), "{e}");
    }

    #[test]
    fn warnings_for_coarse_and_short_flumes() {
        let g = gen(&FLUME
            .replace("dp: 0.02", "dp: 0.04")
            .replace("flat_length: 11.0", "flat_length: 4.0"))
        .unwrap();
        let all = g.warnings.join("\n");
        assert!(all.contains("H/dp = 5.0"), "{all}");
        assert!(all.contains("shorter than two wavelengths"), "{all}");
        assert!(gen(FLUME).unwrap().warnings.is_empty());
    }

    #[test]
    fn set_overrides_any_key() {
        let case: CaseFile = parse_yaml(Path::new("c.yaml"), FLUME).unwrap();
        let sets = vec![
            "constants.density_diffusion=fourtakas".to_string(),
            "run.tmax=10".into(),
            "gauges.points=[[1.0, 0.5]]".into(),
        ];
        let c = apply_sets(&case, &sets).unwrap();
        assert_eq!(
            c.constants.density_diffusion,
            flume_core::case::DensityDiffusion::Fourtakas
        );
        assert_eq!(c.run.tmax, 10.0);
        assert_eq!(c.gauges.points, vec![[1.0, 0.5]]);
        let e = apply_sets(&case, &["constants.coefsund=20".into()])
            .unwrap_err()
            .to_string();
        assert!(e.contains("--set") && e.contains("coefsund"), "{e}");
        let e = apply_sets(&case, &["dp".into()]).unwrap_err().to_string();
        assert!(e.contains("KEY=VALUE"), "{e}");
    }

    #[test]
    fn underwater_beach_gets_an_end_wall() {
        let g = gen(&FLUME.replace("length: 17.0", "length: 5.0")).unwrap();
        assert!(g.warnings.iter().any(|w| w.contains("end wall")));
        let xmax = xs(&g, |_| true).fold(f64::NEG_INFINITY, f64::max);
        assert!(xmax > 16.0 && xmax < 16.1, "end wall at {xmax}");
        let fmax = xs(&g, |k| k == Kind::Fluid).fold(f64::NEG_INFINITY, f64::max);
        assert!(fmax < 16.0);
    }
    const TANK: &str = "name: t\ndp: 0.02\ngeometry:\n  fluid:\n    - box: {min: [0, 0], max: [1, 0.5]}\n  walls:\n    - polyline: [[0, 0.8], [0, 0], [1, 0], [1, 0.8]]\n";

    #[test]
    fn absurd_spacings_are_refused_before_filling() {
        for (dp, words) in [
            ("1e-6", "particles"),
            ("1e-300", "particle spacings"),
            ("5e-324", "particle spacings"),
        ] {
            let t = std::time::Instant::now();
            let e = err_of(&FLUME.replace("dp: 0.02", &format!("dp: {dp}")));
            assert_eq!((e.field.as_str(), e.line), ("dp", Some(5)), "{e}");
            assert!(e.message.contains("larger dp"), "{e}");
            assert!(t.elapsed().as_secs_f64() < 5.0, "took {:?}", t.elapsed());
            let e = err_of(&TANK.replace("dp: 0.02", &format!("dp: {dp}")));
            assert_eq!(e.field, "dp", "{e}");
            assert!(e.message.contains(words), "{e}");
        }
        // beyond the available memory: refused unless forced (a 1 m x 0.5 m tank at dp 0.5 mm
        // is 2 million particles, about 0.8 GB)
        let text = TANK.replace("dp: 0.02", "dp: 0.0005");
        let p = Path::new("case.yaml");
        let case: CaseFile = parse_yaml(p, &text).unwrap();
        let small = Limits {
            available: Some(100 << 20),
            force: false,
        };
        let e = generate_with(&case, p, &text, small).unwrap_err();
        assert!(
            e.message.contains("105 MB are available") && e.message.contains("--force"),
            "{e}"
        );
        let text = TANK.replace("dp: 0.02", "dp: 0.01");
        let case: CaseFile = parse_yaml(p, &text).unwrap();
        let tiny = Limits {
            available: Some(1 << 20),
            force: true,
        };
        let g = generate_with(&case, p, &text, tiny).unwrap();
        assert!(g.warnings.iter().any(|w| w.contains("--force")));
        // and the estimate is close to the count
        let n = g.resolved.counts.total as f64;
        assert!(
            g.estimate.particles >= n && g.estimate.particles < 1.2 * n,
            "{} vs {n}",
            g.estimate.particles
        );
    }

    #[test]
    fn layers_are_bounded() {
        let e = err_of(&FLUME.replace(
            "flat_length: 11.0",
            "flat_length: 11.0\n  layers: 4000000000",
        ));
        assert_eq!(e.field, "flume.layers");
        assert!(e.message.contains("at most 100"), "{e}");
        let e = err_of(&TANK.replace("0.8]]", "0.8]]\n      layers: 101"));
        assert_eq!(
            (e.field.as_str(), e.line),
            ("geometry.walls.layers", Some(8))
        );
        // a default of ceil(2h/dp) layers from an absurd h/dp
        let e = err_of(&format!("{TANK}constants: {{hdp: 1e9}}\n"));
        assert_eq!(e.field, "constants.hdp");
        assert!(e.message.contains("boundary layers"), "{e}");
    }

    #[test]
    fn gauges_outside_the_domain_or_at_nan_are_rejected() {
        let e = err_of(&format!(
            "{TANK}gauges: {{points: [[0.5, 0.2], [5.0, 0.2]]}}\n"
        ));
        assert_eq!(
            (e.field.as_str(), e.line),
            ("gauges.points", Some(8)),
            "{e}"
        );
        assert!(
            e.message.contains("gauge 2") && e.message.contains("outside the domain"),
            "{e}"
        );
        let e = err_of(&format!("{TANK}gauges: {{elevation: [.nan]}}\n"));
        assert_eq!(e.field, "gauges.elevation", "{e}");
        assert!(e.message.contains("finite"), "{e}");
        let e = err_of(&format!("{TANK}gauges:\n  elevation: [-3]\n"));
        assert_eq!(
            (e.field.as_str(), e.line),
            ("gauges.elevation", Some(9)),
            "{e}"
        );
        // an explicit domain too
        let e = err_of(&format!(
            "{TANK}domain: {{min: [-0.2, -0.2], max: [1.2, 1.0]}}\ngauges: {{points: [[0.5, 1.1]]}}\n"
        ));
        assert_eq!(e.field, "gauges.points", "{e}");
        assert!(gen(&format!(
            "{TANK}gauges: {{points: [[0.5, 0.2]], elevation: [0.5]}}\n"
        ))
        .is_ok());
    }

    #[test]
    fn water_outside_the_tank_is_rejected() {
        for fluid in [
            "[[-0.5, 0], [1, 0.5]]",
            "[[0, 0], [1.5, 0.5]]",
            "[[0, -0.3], [1, 0.5]]",
        ] {
            let (lo, hi) = fluid[1..fluid.len() - 1].split_once("], [").unwrap();
            let text = TANK.replace(
                "min: [0, 0], max: [1, 0.5]",
                &format!("min: {lo}], max: [{hi}"),
            );
            let e = err_of(&text);
            assert_eq!(
                (e.field.as_str(), e.line),
                ("geometry.fluid", Some(4)),
                "{e}"
            );
            assert!(e.message.contains("outside the walls"), "{e}");
        }
    }

    #[test]
    fn overrides_are_blamed_on_their_flag() {
        let ov = Overrides {
            dp: Some(0.0),
            ..Default::default()
        };
        assert_eq!(
            check_overrides(&ov).unwrap_err().to_string(),
            "--dp: must be a positive number, got 0"
        );
        let ov = Overrides {
            tmax: Some(f64::NAN),
            ..Default::default()
        };
        assert!(check_overrides(&ov)
            .unwrap_err()
            .to_string()
            .starts_with("--tmax: "));
        let ov = Overrides {
            out: Some(PathBuf::new()),
            ..Default::default()
        };
        assert!(check_overrides(&ov)
            .unwrap_err()
            .to_string()
            .starts_with("--out: "));
        // a --set value refused by validation names the --set, not the file's line
        let p = Path::new("case.yaml");
        let case: CaseFile = parse_yaml(p, FLUME).unwrap();
        let ov = Overrides {
            set: vec!["run.tout=0".into()],
            ..Default::default()
        };
        let c = apply_sets(&case, &ov.set).unwrap();
        let e = c.validate(p, FLUME).unwrap_err();
        assert_eq!(
            blame_overrides(e, &ov).to_string(),
            "--set run.tout=0: field `run.tout`: must be a positive number, got 0"
        );
        // --dp blamed for the estimate's refusal
        let ov = Overrides {
            dp: Some(1e-7),
            ..Default::default()
        };
        let mut c = case.clone();
        c.dp = 1e-7;
        let e = generate(&c, p, FLUME).unwrap_err();
        let m = blame_overrides(e, &ov).to_string();
        assert!(m.starts_with("--dp 1e-7: refusing to generate"), "{m}");
        // an error about another field keeps the file's line
        let e = CaseError::at_field(p, FLUME, "flume.depth", "x");
        assert!(blame_overrides(e, &ov)
            .to_string()
            .starts_with("case.yaml:"));
    }

    fn write_tank(dir: &Path) -> anyhow::Result<Written> {
        let g = gen(TANK).unwrap();
        write_case(&g, &CaseDir::new(dir))
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_users_directory_is_never_written_into_or_deleted() {
        let t = tempfile::tempdir().unwrap();
        let d = t.path().join("data");
        users_folder(&d);
        let before = names(&d);
        let e = write_tank(&d).unwrap_err().to_string();
        assert!(
            e.contains("not a case directory") && e.contains("data") && e.contains("--out"),
            "{e}"
        );
        assert_eq!(names(&d), before);
        // even with a case.yaml that is not gencase's
        std::fs::write(d.join("case.yaml"), "my: notes\n").unwrap();
        assert!(write_tank(&d).is_err());
        assert!(d.join("frames/mine.txt").is_file());
        // a file where the directory should be
        std::fs::write(t.path().join("file"), "x").unwrap();
        let e = write_tank(&t.path().join("file")).unwrap_err().to_string();
        assert!(e.contains("not a directory"), "{e}");
    }

    #[test]
    fn an_old_case_directory_is_written_into_and_nothing_removed() {
        let t = tempfile::tempdir().unwrap();
        let d = t.path().join("old");
        write_tank(&d).unwrap();
        std::fs::remove_file(Manifest::path(&d)).unwrap();
        users_folder(&d);
        let w = write_tank(&d).unwrap();
        assert!(w.removed.is_empty());
        assert!(w.warnings[0].contains("older gencase"), "{:?}", w.warnings);
        assert_users_files_kept(&d);
        // from now on it has a manifest listing only gencase's files
        let m = Manifest::load(&d).unwrap().unwrap();
        assert!(m.contains("case.yaml") && !m.contains("frames") && !m.created_root());
        assert!(write_tank(&d).unwrap().removed.is_empty());
        assert!(d.join("frames/mine.txt").is_file());
    }

    #[test]
    fn a_rerun_removes_the_earlier_runs_outputs_and_only_those() {
        let t = tempfile::tempdir().unwrap();
        let d = t.path().join("c");
        let w = write_tank(&d).unwrap();
        assert!(w.removed.is_empty() && w.warnings.is_empty());
        // what the solver and post record
        for dir in ["frames", "gauges", "checkpoints", "post"] {
            std::fs::create_dir_all(d.join(dir).join("sub")).unwrap();
            std::fs::write(d.join(dir).join("sub/x"), "x").unwrap();
            Manifest::record_dir(&d, dir).unwrap();
        }
        for f in ["run_log.csv", "removed.csv"] {
            std::fs::write(d.join(f), "x").unwrap();
            Manifest::record(&d, f).unwrap();
        }
        // and what the user added
        std::fs::write(d.join("notes.txt"), "mine").unwrap();
        std::fs::create_dir(d.join("analysis")).unwrap();
        // a stale temporary of a killed write
        std::fs::write(d.join(".case.yaml.AbC123.tmp"), "x").unwrap();
        let w = write_tank(&d).unwrap();
        let mut removed: Vec<String> = w
            .removed
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        removed.sort();
        assert_eq!(
            removed,
            [
                "checkpoints",
                "frames",
                "gauges",
                "post",
                "removed.csv",
                "run_log.csv"
            ]
        );
        assert_eq!(
            names(&d),
            [
                ".openflume-manifest",
                "analysis",
                "case.yaml",
                "initial.vtk",
                "notes.txt"
            ]
        );
        let m = Manifest::load(&d).unwrap().unwrap();
        assert!(m.created_root() && m.contains("case.yaml") && !m.contains("frames"));
        // the written case is the one the solver reads
        let rc = ResolvedCase::load(&CaseDir::new(&d).case_file()).unwrap();
        assert_eq!(rc.counts.total, gen(TANK).unwrap().resolved.counts.total);
    }

    #[test]
    fn an_empty_directory_is_written_into_but_not_claimed() {
        let t = tempfile::tempdir().unwrap();
        write_tank(t.path()).unwrap();
        let m = Manifest::load(t.path()).unwrap().unwrap();
        assert!(!m.created_root() && m.contains("initial.vtk"));
    }
}
