//! The resolved case: every default filled in and the derived constants (h, c0, B, mass, dt),
//! as gencase writes it to `case.yaml` in the case directory and the solver reads it.

use crate::case::{BoxSpec, CaseError, CaseFile, Constants, GaugeSpec, RunSettings};
use crate::paddle::{MotionSource, PaddleKind, PaddleLaw};
use crate::waves::LinearWave;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Format tag of `case.yaml`.
pub const RESOLVED_FORMAT: &str = "openflume-resolved-case";
/// Version of `case.yaml`'s layout; readers reject other versions.
pub const RESOLVED_VERSION: u32 = 2;

/// The most particles a case may have: ids are 32-bit, and a count above 2^31 is a mistake
/// (a dp far too small for the geometry), not a simulation this toolkit can run.
pub const MAX_PARTICLES: usize = 1 << 31;

/// Constants derived from the case (docs/physics.md §2, §3 and §5.2).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Derived {
    /// Smoothing length h [m].
    pub h: f64,
    /// h / dp.
    pub hdp: f64,
    /// Kernel support 2h [m] (also the cell size of the neighbour search).
    pub support: f64,
    /// Numerical speed of sound c0 [m/s].
    pub c0: f64,
    /// Tait stiffness B [Pa].
    pub b: f64,
    /// Particle mass rho0 dp^2 [kg/m] (per unit width in 2-D).
    pub mass: f64,
    /// First time step CFL h / c0 [s].
    pub dt_initial: f64,
    /// Time-step floor dt_min_factor h / c0 [s].
    pub dt_min: f64,
    /// Estimated number of steps to tmax at dt_initial.
    pub steps_estimate: u64,
}

impl Derived {
    /// eta^2 = 0.01 h^2 [m^2] (see [`crate::kernel::eta2`]).
    pub fn eta2(&self) -> f64 {
        crate::kernel::eta2(self.h)
    }

    /// Derives the constants for `case` with still-water depth `hswl` and resolved `coefh`.
    pub fn compute(case: &CaseFile, coefh: f64, hswl: f64) -> Self {
        let c = &case.constants;
        let h = crate::kernel::smoothing_length(coefh, case.dp);
        let c0 = crate::eos::sound_speed(c.coefsound, c.g, hswl);
        let b = crate::eos::tait_b(c0, c.rho0, c.gamma);
        let dt_initial = c.cfl * h / c0;
        Self {
            h,
            hdp: h / case.dp,
            support: crate::kernel::support(h),
            c0,
            b,
            mass: c.rho0 * case.dp * case.dp,
            dt_initial,
            dt_min: case.run.dt_min_factor * h / c0,
            steps_estimate: (case.run.tmax / dt_initial).ceil() as u64,
        }
    }
}

/// The moving paddle: its rest position, its kind and its law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaddleMotion {
    /// x of the paddle's face at rest [m].
    pub x0: f64,
    /// Piston (the default, left out) or flap.
    #[serde(default, skip_serializing_if = "PaddleKind::is_piston")]
    pub kind: PaddleKind,
    /// A flap's hinge height above the bed [m]; it lies on the paddle's face (x = x0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hinge: Option<f64>,
    /// What the motion was made from (default regular, left out).
    #[serde(default, skip_serializing_if = "MotionSource::is_regular")]
    pub source: MotionSource,
    /// The law of the displacement [m] (piston) or the angle [rad] (flap).
    pub law: PaddleLaw,
    /// Target wave height H [m] (irregular: Hs; focused: twice the crest amplitude;
    /// solitary: H; file: 0).
    pub wave_height: f64,
    /// Wave period T [s] (irregular, focused: Tp; solitary: the paddle's motion time; file:
    /// the file's duration).
    pub period: f64,
    /// Still-water depth d [m].
    pub depth: f64,
    /// Linear wavelength at the period [m].
    pub wavelength: f64,
    /// Linear wavenumber at the period [1/m].
    pub k: f64,
    /// Active absorption at the piston (none: the paddle follows its law).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub absorption: Option<crate::paddle::Absorption>,
}

impl PaddleMotion {
    /// The linear wave this paddle makes (of its period).
    pub fn linear_wave(&self, g: f64) -> LinearWave {
        LinearWave::new(self.period, self.depth, g)
    }

    /// The target height and period of a regular wave; none for the other sources, whose
    /// height and period are no target for post's regular-wave analyses.
    pub fn regular_wave(&self) -> Option<(f64, f64)> {
        self.source
            .is_regular()
            .then_some((self.wave_height, self.period))
    }

    /// The flap's hinge point [x, z] (none for a piston).
    pub fn hinge_point(&self) -> Option<[f64; 2]> {
        match self.kind {
            PaddleKind::Piston => None,
            PaddleKind::Flap => self.hinge.map(|z| [self.x0, z]),
        }
    }
}

/// Particle counts by kind.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Counts {
    /// Fluid particles.
    pub fluid: usize,
    /// Fixed boundary particles.
    pub fixed: usize,
    /// Moving boundary particles.
    pub moving: usize,
    /// All particles.
    pub total: usize,
}

/// A named body as gencase filled it: its particles are the fixed boundary particles with ids
/// `first_id .. first_id + count` (docs/case_format.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResolvedBody {
    /// Its name.
    pub name: String,
    /// The first particle id.
    pub first_id: u32,
    /// Its particle count.
    pub count: u32,
    /// The outline's area [m^2 per metre width].
    pub area: f64,
    /// The outline's centroid [x, z] [m].
    pub centre: [f64; 2],
    /// The point the moment is taken about [x, z] [m] (the centre unless `gauges.moments`
    /// names another).
    pub moment_about: [f64; 2],
    /// A floating body's rigid-body constants (absent for a fixed body; its particles are then
    /// moving boundary particles after the fixed ones).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floating: Option<crate::case::RigidSpec>,
}

/// Resource estimates for the run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Estimates {
    /// Solver memory [MB].
    pub memory_mb: f64,
    /// One VTK frame [MB].
    pub frame_mb: f64,
    /// Number of frames to tmax.
    pub frames: u64,
    /// Disk for all frames [MB].
    pub disk_mb: f64,
}

impl Estimates {
    /// Estimates from the particle count and the run settings.
    pub fn compute(total: usize, run: &RunSettings) -> Self {
        let n = total as f64;
        // Solver state: f64 positions, f32 velocity/density, twice for the symplectic half
        // step, rates, cell index and sort buffers: about 120 bytes a particle.
        let memory_mb = n * 120.0 / 1e6;
        let per_particle = 12.0 + 8.0 + 8.0 + 12.0 + 4.0 + 4.0 + 1.0 + 4.0;
        let frame_mb = n * per_particle / 1e6;
        // saturates (as u64 does) rather than overflow for an absurd tmax / tout
        let frames = ((run.tmax / run.tout).floor() as u64).saturating_add(1);
        Self {
            memory_mb,
            frame_mb,
            frames,
            disk_mb: frame_mb * frames as f64,
        }
    }
}

/// The flume's plane beach in `case.yaml`: its surface (the bed's interface, z = 0 on the flat
/// bed) rises from the toe at `slope` over `length` (docs/physics.md §9.10).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResolvedBeach {
    /// The toe `[x, z]` [m]: where the beach's surface leaves the flat bed.
    pub toe: [f64; 2],
    /// Slope rise/run (0.1 for 1:10).
    pub slope: f64,
    /// Horizontal length [m]; past it the bed continues level at the beach's top.
    pub length: f64,
}

impl ResolvedBeach {
    /// The beach of a `flume:` section (None without a beach: length 0).
    pub fn of_flume(f: &crate::case::FlumeSpec) -> Option<Self> {
        (f.beach.length > 0.0).then_some(Self {
            toe: [f.flat_length, 0.0],
            slope: f.beach.slope,
            length: f.beach.length,
        })
    }
}

/// A case with every default filled in, plus what gencase derived.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ResolvedCase {
    /// Always [`RESOLVED_FORMAT`].
    pub format: String,
    /// Always [`RESOLVED_VERSION`].
    pub version: u32,
    /// Case name.
    pub name: String,
    /// The case file this came from.
    pub source: PathBuf,
    /// Particle spacing [m].
    pub dp: f64,
    /// Constants with coefh, hdp and hswl filled in.
    pub constants: Constants,
    /// Derived constants.
    pub derived: Derived,
    /// Run settings.
    pub run: RunSettings,
    /// In-solver gauges.
    pub gauges: GaugeSpec,
    /// Simulation domain; fluid particles leaving it are removed.
    pub domain: BoxSpec,
    /// The moving paddle, if any.
    pub paddle: Option<PaddleMotion>,
    /// Still-water level for elevation gauges and theory (the flume's depth) [m].
    pub still_water_level: Option<f64>,
    /// The passive damping zone, if any (absent from the file when there is none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping: Option<crate::case::DampingZone>,
    /// The named bodies and their particles (absent from the file when there are none).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<ResolvedBody>,
    /// The flume's plane beach, where gencase built one (absent for a free geometry and from
    /// older files): what post's run-up measure takes its slope from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beach: Option<ResolvedBeach>,
    /// Particle counts.
    pub counts: Counts,
    /// Resource estimates.
    pub estimates: Estimates,
    /// The initial particles, relative to the case directory.
    pub particles: PathBuf,
    /// Conventions of coordinates and units, for readers of the file.
    pub conventions: String,
}

/// The conventions every output states.
pub const CONVENTIONS: &str = "2-D in the x-z plane (VTK points are (x, 0, z)); x = 0 at the paddle's face at rest, z = 0 on the flat bed's surface, still water at z = depth; a wall's interface lies dp/2 beyond its outermost particle layer; SI units (m, s, kg/m^3, Pa; mass per unit width kg/m)";

impl ResolvedCase {
    /// Reads `case.yaml` from a case directory, checking its format and version.
    pub fn load(path: &Path) -> Result<Self, CaseError> {
        let (rc, text): (ResolvedCase, String) =
            crate::case::read_yaml(path).map_err(|mut e| {
                e.message = format!("{} (is this a case.yaml written by gencase?)", e.message);
                e
            })?;
        let err = |field: &str, msg: String| Err(CaseError::at_field(path, &text, field, msg));
        if rc.format != RESOLVED_FORMAT {
            return err(
                "format",
                format!("expected `{RESOLVED_FORMAT}`, got `{}`", rc.format),
            );
        }
        if rc.version != RESOLVED_VERSION {
            return err(
                "version",
                format!("this program reads version {RESOLVED_VERSION}, the file is version {}: run gencase again", rc.version),
            );
        }
        rc.validate(path, &text)?;
        Ok(rc)
    }

    /// Checks every value of a resolved case (as read from `path`, whose text `text` locates
    /// the fields): the case file's own checks (the name, dp, constants, run settings and
    /// gauges, through the same functions [`CaseFile::validate`] uses), plus what gencase
    /// derived: finite positive h, hdp, c0, B, mass and time steps that agree with dp and the
    /// constants, counts that add up, a domain that is a box holding every gauge, a finite
    /// paddle law, and the particles' file inside the case directory. gencase calls it before
    /// saving, [`ResolvedCase::load`] after reading, so a hand-edited `case.yaml` is refused
    /// with its line and field.
    pub fn validate(&self, path: &Path, text: &str) -> Result<(), CaseError> {
        use crate::case::{check_box, check_name, check_non_negative, check_positive};
        let err = |field: &str, msg: String| Err(CaseError::at_field(path, text, field, msg));
        let positive = |field: &str, v: f64| check_positive(path, text, field, v);
        check_name(path, text, &self.name)?;
        positive("dp", self.dp)?;
        let c = &self.constants;
        c.validate(path, text)?;
        for (field, v) in crate::named_fields!("constants.", c; coefh, hdp, hswl) {
            if v.is_none() {
                return err(
                    field,
                    "missing: gencase fills it in; run gencase again".into(),
                );
            }
        }
        self.run.validate(path, text, c.rho0)?;
        self.gauges.validate(path, text)?;
        self.check_derived(path, text)?;
        check_box(path, text, "domain", 0, &self.domain)?;
        self.gauges.check_in_domain(path, text, &self.domain)?;
        if let Some(p) = &self.paddle {
            p.validate(path, text)?;
        }
        if let Some(z) = self.still_water_level {
            if !z.is_finite() {
                return err(
                    "still_water_level",
                    format!("must be a finite number, got {z}"),
                );
            }
        }
        let e = &self.estimates;
        for (field, v) in crate::named_fields!("estimates.", e; memory_mb, frame_mb, disk_mb) {
            check_non_negative(path, text, field, v)?;
        }
        self.counts.validate(path, text)?;
        self.check_bodies(path, text)?;
        if let Some(b) = &self.beach {
            if !(b.toe.iter().all(|v| v.is_finite()) && b.length.is_finite() && b.length > 0.0) {
                return err(
                    "beach",
                    "expected a finite toe [x, z] and a length > 0".into(),
                );
            }
            positive("beach.slope", b.slope)?;
        }
        let inside = !self.particles.as_os_str().is_empty()
            && self
                .particles
                .components()
                .all(|c| matches!(c, std::path::Component::Normal(_)));
        if !inside {
            return err(
                "particles",
                format!(
                    "`{}` must be a file name inside the case directory (initial.vtk)",
                    self.particles.display()
                ),
            );
        }
        Ok(())
    }

    /// The bodies' particle ranges lie among the fixed particles, one after another without
    /// overlap, and every moment point names a body.
    fn check_bodies(&self, path: &Path, text: &str) -> Result<(), CaseError> {
        // fixed bodies among the fixed particles, floating ones among the moving particles
        // (after the paddle's), each kind's ranges one after another without overlap
        let (fixed, moving) = (self.counts.fixed as u64, self.counts.moving as u64);
        let (mut end_fixed, mut end_moving) = (0u64, fixed);
        for (i, b) in self.bodies.iter().enumerate() {
            let first = b.first_id as u64;
            let last = first + b.count as u64;
            let (end, top, what) = match &b.floating {
                None => (&mut end_fixed, fixed, "fixed"),
                Some(_) => (&mut end_moving, fixed + moving, "moving"),
            };
            let rigid_ok = match &b.floating {
                None => true,
                Some(r) => {
                    r.mass.is_finite()
                        && r.mass > 0.0
                        && r.inertia.is_finite()
                        && r.inertia > 0.0
                        && r.centre.iter().all(|v| v.is_finite())
                        && !r.dofs.is_empty()
                }
            };
            let ok = b.count > 0
                && first >= *end
                && last <= top
                && b.area.is_finite()
                && b.area >= 0.0
                && rigid_ok
                && b.centre
                    .iter()
                    .chain(&b.moment_about)
                    .all(|v| v.is_finite());
            if !ok {
                return Err(CaseError::at_field(
                    path,
                    text,
                    "bodies",
                    format!(
                        "body {} (`{}`): ids {first}..{last} are not a range of the {what} particles after the previous such body's, or its numbers are not finite and positive: run gencase again",
                        i + 1,
                        b.name,
                    ),
                ));
            }
            *end = last;
        }
        let names: Vec<&str> = self.bodies.iter().map(|b| b.name.as_str()).collect();
        crate::case::check_moments(path, text, &self.gauges.moments, &names)
    }

    /// The derived constants are positive and agree with dp and the constants.
    fn check_derived(&self, path: &Path, text: &str) -> Result<(), CaseError> {
        let err = |field: &str, msg: String| Err(CaseError::at_field(path, text, field, msg));
        let positive = |field: &str, v: f64| crate::case::check_positive(path, text, field, v);
        let c = &self.constants;
        let d = &self.derived;
        let named =
            crate::named_fields!("derived.", d; h, hdp, support, c0, b, mass, dt_initial, dt_min);
        for (field, v) in named {
            positive(field, v)?;
        }
        // What follows from dp and the constants must agree with them (a hand edit of dp alone
        // leaves h and the mass of another spacing).
        let agree = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(b.abs());
        let coefh = c.coefh.unwrap_or(f64::NAN);
        for (field, have, want, what) in [
            (
                "derived.h",
                d.h,
                crate::kernel::smoothing_length(coefh, self.dp),
                "coefh sqrt(2) dp",
            ),
            ("derived.hdp", d.hdp, d.h / self.dp, "h / dp"),
            ("derived.support", d.support, 2.0 * d.h, "2 h"),
            (
                "derived.mass",
                d.mass,
                c.rho0 * self.dp * self.dp,
                "rho0 dp^2",
            ),
            (
                "derived.c0",
                d.c0,
                crate::eos::sound_speed(c.coefsound, c.g, c.hswl.unwrap_or(f64::NAN)),
                "coefsound sqrt(g hswl)",
            ),
            (
                "derived.b",
                d.b,
                crate::eos::tait_b(d.c0, c.rho0, c.gamma),
                "c0^2 rho0 / gamma",
            ),
            (
                "derived.dt_initial",
                d.dt_initial,
                c.cfl * d.h / d.c0,
                "cfl h / c0",
            ),
        ] {
            if !agree(have, want) {
                return err(
                    field,
                    format!("{have} does not match {what} = {want}: edit the source case and run gencase again instead of editing case.yaml"),
                );
            }
        }
        Ok(())
    }

    /// Checks that the initial particles file (`path`, for the message) holds `n` particles,
    /// as `counts.total` says.
    pub fn check_particle_count(&self, n: usize, path: &Path) -> Result<(), CaseError> {
        if n != self.counts.total {
            return Err(CaseError::whole_file(
                path,
                format!(
                    "holds {n} particles, the case's counts.total is {}: the files do not belong together; run gencase again",
                    self.counts.total
                ),
            ));
        }
        Ok(())
    }

    /// Writes `case.yaml` atomically.
    pub fn save(&self, path: &Path) -> std::io::Result<()> {
        let mut text = String::from("# Resolved case written by gencase: every default filled in, and the derived constants.\n# The solver reads this file; edit the source case and run gencase again instead of editing it.\n");
        text.push_str(&serde_norway::to_string(self).map_err(std::io::Error::other)?);
        crate::fsio::write_string_atomic(path, &text)
    }

    /// The absolute path of the initial particles, given the case directory.
    pub fn particles_path(&self, case_dir: &Path) -> PathBuf {
        case_dir.join(&self.particles)
    }
}

impl PaddleMotion {
    /// The paddle's law and wave are finite, its lengths and period positive.
    fn validate(&self, path: &Path, text: &str) -> Result<(), CaseError> {
        use crate::case::{check_non_negative, check_positive};
        let err = |field: &str, msg: String| Err(CaseError::at_field(path, text, field, msg));
        let positive = |field: &str, v: f64| check_positive(path, text, field, v);
        let p = self;
        if !p.x0.is_finite() {
            return err(
                "paddle.x0",
                format!("must be a finite number, got {}", p.x0),
            );
        }
        if let Err((f, msg)) = p.law.check() {
            return err(&format!("paddle.law.{f}"), msg);
        }
        match (p.kind, p.hinge) {
            (PaddleKind::Flap, None) => {
                return err("paddle.hinge", "a flap needs its hinge".into())
            }
            (PaddleKind::Flap, Some(l)) if !(l.is_finite() && l < p.depth) => {
                return err(
                    "paddle.hinge",
                    format!(
                        "{l} must be a finite height below the still water ({} m)",
                        p.depth
                    ),
                )
            }
            (PaddleKind::Piston, Some(_)) => {
                return err("paddle.hinge", "a piston has no hinge".into())
            }
            _ => {}
        }
        check_non_negative(path, text, "paddle.wave_height", p.wave_height)?;
        for (field, v) in crate::named_fields!("paddle.", p; period, depth, wavelength, k) {
            positive(field, v)?;
        }
        if let Some(a) = &p.absorption {
            if let Err((f, msg)) = a.check() {
                return err(&format!("paddle.absorption.{f}"), msg);
            }
            if p.kind == PaddleKind::Flap || matches!(p.law, PaddleLaw::File(_)) {
                return err(
                    "paddle.absorption",
                    "active absorption needs a piston driven by a generated wave".into(),
                );
            }
        }
        Ok(())
    }
}

impl Counts {
    /// The counts add up, include fluid and stay within [`MAX_PARTICLES`].
    fn validate(&self, path: &Path, text: &str) -> Result<(), CaseError> {
        let err = |field: &str, msg: String| Err(CaseError::at_field(path, text, field, msg));
        let n = self;
        let sum = n
            .fluid
            .checked_add(n.fixed)
            .and_then(|s| s.checked_add(n.moving));
        if sum != Some(n.total) {
            return err(
                "counts.total",
                format!(
                    "{} is not fluid + fixed + moving = {} + {} + {}",
                    n.total, n.fluid, n.fixed, n.moving
                ),
            );
        }
        if n.fluid == 0 {
            return err("counts.fluid", "the case has no fluid particle".into());
        }
        if n.total > MAX_PARTICLES {
            return err(
                "counts.total",
                format!(
                    "{} particles: at most {MAX_PARTICLES} are supported",
                    n.total
                ),
            );
        }
        Ok(())
    }
}
