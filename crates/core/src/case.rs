//! The case file (YAML) that `gencase` reads: schema, defaults and validation.
//!
//! Every key but the geometry has a default (docs/physics.md §1.3). Unknown keys are errors
//! (`deny_unknown_fields`), reported with the nearest valid key. Errors name the file, the
//! line and the field.

use crate::interp::InterpSettings;
use crate::locate::{key_line, nearest};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};

/// An error in a case (or other YAML input) file: where it is and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct CaseError {
    /// The file the error is in.
    pub file: PathBuf,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
    /// The field's path, dotted (`flume.beach.length`), or empty for the whole file.
    pub field: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        if !self.field.is_empty() {
            write!(f, ": field `{}`", self.field)?;
        }
        // A value quoted from the input is cut short: a 100 MB field is not echoed back.
        write!(f, ": {}", crate::message::elide_quoted(&self.message))
    }
}

impl CaseError {
    /// An error about the field at dotted `field`, located in `text` by key.
    pub fn at_field(file: &Path, text: &str, field: &str, message: impl Into<String>) -> Self {
        let path: Vec<&str> = field.split('.').collect();
        Self {
            file: file.to_path_buf(),
            line: key_line(text, &path),
            column: None,
            field: field.to_string(),
            message: message.into(),
        }
    }

    /// An error about the file as a whole (missing, unreadable).
    pub fn whole_file(file: &Path, message: impl Into<String>) -> Self {
        Self {
            file: file.to_path_buf(),
            line: None,
            column: None,
            field: String::new(),
            message: message.into(),
        }
    }

    /// Converts a serde_norway error into a located error, with a "did you mean" for unknown
    /// fields.
    pub fn from_yaml(file: &Path, err: &serde_norway::Error) -> Self {
        let loc = err.location();
        let mut text = err.to_string();
        // serde_norway appends " at line L column C"; we print the position ourselves.
        if let Some(i) = text.rfind(" at line ") {
            text.truncate(i);
        }
        // Its message starts with the field path ("flume.beach: unknown field ...").
        let (mut field, mut message) = match text.split_once(": ") {
            Some((f, m)) if !f.contains(' ') => (f.to_string(), m.to_string()),
            _ => (String::new(), text.clone()),
        };
        if let Some(rest) = message.strip_prefix("unknown field `") {
            if let Some((bad, expected)) = rest.split_once('`') {
                let cands: Vec<&str> = expected
                    .split('`')
                    .enumerate()
                    .filter(|(i, _)| i % 2 == 1)
                    .map(|(_, s)| s)
                    .collect();
                let bad = bad.to_string();
                field = if field.is_empty() {
                    bad.clone()
                } else {
                    format!("{field}.{bad}")
                };
                message = match nearest(&bad, &cands) {
                    Some(n) => format!(
                        "unknown key `{bad}`; did you mean `{n}`? (valid keys: {})",
                        cands.join(", ")
                    ),
                    None => format!("unknown key `{bad}` (valid keys: {})", cands.join(", ")),
                };
            }
        }
        Self {
            file: file.to_path_buf(),
            line: loc.as_ref().map(|l| l.line()),
            column: loc.as_ref().map(|l| l.column()),
            field,
            message,
        }
    }
}

/// Reads a YAML file into `T`, with located errors. Files larger than
/// [`MAX_INPUT_BYTES`](crate::yaml_input::MAX_INPUT_BYTES) are refused before they are read;
/// a byte order mark is dropped (the returned text is without it, so lines match).
pub fn read_yaml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<(T, String), CaseError> {
    use crate::yaml_input::MAX_INPUT_BYTES;
    use std::io::Read;
    let cannot =
        |e: std::io::Error| CaseError::whole_file(path, format!("cannot read the file: {e}"));
    let file = std::fs::File::open(path).map_err(cannot)?;
    if file.metadata().map_err(cannot)?.is_dir() {
        return Err(CaseError::whole_file(
            path,
            "is a directory, not a YAML file",
        ));
    }
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(CaseError::whole_file(
            path,
            format!(
                "the file is larger than {} MB: not a case or probes file",
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        CaseError::whole_file(
            path,
            format!(
                "the file is not UTF-8 text (byte {} is not valid): save it as UTF-8",
                e.utf8_error().valid_up_to() + 1
            ),
        )
    })?;
    let text = crate::yaml_input::strip_bom(&text).to_string();
    let value = parse_yaml(path, &text)?;
    Ok((value, text))
}

/// Parses YAML `text` (from `path`, for messages) into `T`, with located errors. Refuses input
/// nested deeper than [`MAX_NESTING`](crate::yaml_input::MAX_NESTING) before parsing; adds a
/// hint to a parser message about a tab or a decimal comma; long quoted values are elided.
pub fn parse_yaml<T: serde::de::DeserializeOwned>(path: &Path, text: &str) -> Result<T, CaseError> {
    use crate::yaml_input::{hint, strip_bom, too_deep, MAX_NESTING};
    let text = strip_bom(text);
    if text.trim().is_empty() {
        return Err(CaseError::whole_file(path, "the file is empty"));
    }
    if let Some(line) = too_deep(text) {
        return Err(CaseError {
            line: Some(line),
            ..CaseError::whole_file(
                path,
                format!("nested more than {MAX_NESTING} levels deep: not a case or probes file"),
            )
        });
    }
    serde_norway::from_str(text).map_err(|e| {
        let mut err = CaseError::from_yaml(path, &e);
        let line_text = err.line.and_then(|l| text.lines().nth(l.saturating_sub(1)));
        if let Some(h) = hint(&err.message, line_text) {
            err.message = format!("{} ({h})", err.message);
        }
        err.message = crate::message::elide_quoted(&err.message);
        err
    })
}

/// A case file: what to simulate and how.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    /// Case name (used for the default output directory `out/<name>`).
    pub name: String,
    /// Output directory (the case directory); default `out/<name>`, relative to the current
    /// directory.
    #[serde(default)]
    pub output: Option<PathBuf>,
    /// Particle spacing dp [m].
    pub dp: f64,
    /// Physical and numerical constants.
    #[serde(default)]
    pub constants: Constants,
    /// Run settings: simulated time, output interval, removal bounds.
    #[serde(default)]
    pub run: RunSettings,
    /// In-solver gauges.
    #[serde(default)]
    pub gauges: GaugeSpec,
    /// The high-level wave flume (piston paddle, flat bed, beach).
    #[serde(default)]
    pub flume: Option<FlumeSpec>,
    /// Primitives: fluid boxes and polygons, wall boxes and polylines.
    #[serde(default)]
    pub geometry: Option<Geometry>,
    /// The simulation domain; default: every particle's and every moving boundary's whole path,
    /// plus a margin.
    #[serde(default)]
    pub domain: Option<BoxSpec>,
}

/// Density diffusion term in the continuity equation (docs/physics.md §4.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DensityDiffusion {
    /// No diffusion (the paper's setting).
    #[default]
    None,
    /// Molteni & Colagrossi (2009); none for fluid particles with boundary neighbours.
    Molteni,
    /// Fourtakas et al. (2019); none for fluid particles with boundary neighbours.
    Fourtakas,
    /// Fourtakas et al. (2019), keeping the fluid-fluid part next to walls.
    FourtakasFull,
}

/// Physical and numerical constants, defaults in docs/physics.md §1.3.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constants {
    /// Gravity magnitude [m/s^2], acting in -z.
    #[serde(default = "d_g")]
    pub g: f64,
    /// Reference density [kg/m^3].
    #[serde(default = "d_rho0")]
    pub rho0: f64,
    /// Tait exponent.
    #[serde(default = "d_gamma")]
    pub gamma: f64,
    /// c0 = coefsound sqrt(g hswl).
    #[serde(default = "d_coefsound")]
    pub coefsound: f64,
    /// h = coefh sqrt(2) dp (default 1.2 unless `hdp` is given).
    #[serde(default)]
    pub coefh: Option<f64>,
    /// h = hdp dp (alternative to coefh).
    #[serde(default)]
    pub hdp: Option<f64>,
    /// Courant number.
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    /// Artificial viscosity alpha (fluid-fluid and fluid-boundary pairs).
    #[serde(default = "d_alpha")]
    pub alpha: f64,
    /// Density diffusion: none, molteni, fourtakas, fourtakas_full.
    #[serde(default)]
    pub density_diffusion: DensityDiffusion,
    /// Density diffusion coefficient delta.
    #[serde(default = "d_delta")]
    pub delta: f64,
    /// Still-water depth for c0 [m]; default the flume's depth, or the fluid's height.
    #[serde(default)]
    pub hswl: Option<f64>,
    /// Boundary condition: dynamic (dbc, the paper's) or modified dynamic (mdbc).
    #[serde(default)]
    pub boundary: BoundaryCondition,
    /// mDBC: how boundary particles' velocity is set.
    #[serde(default)]
    pub slip: Slip,
    /// mDBC: how the ghost node's density reaches the boundary particle.
    #[serde(default)]
    pub mdbc_form: MdbcForm,
}

/// The boundary condition (docs/physics.md §6; English et al. 2022 for mDBC).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryCondition {
    /// Dynamic boundary conditions: boundary particles obey continuity, density clamped to rho0.
    #[default]
    Dbc,
    /// Modified DBC: boundary density from a ghost node mirrored across the interface.
    Mdbc,
}

/// How mDBC carries the ghost node's value to the boundary particle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MdbcForm {
    /// English et al. (2022): the ghost's density and its gradient by the corrected
    /// interpolation, extrapolated to the particle along the fitted gradient.
    #[default]
    Extrapolated,
    /// As DualSPHysics 5.4 reformulated it: only the ghost's corrected density (where the
    /// system's scaled condition number is at most 50 and the kernel sum at least 0.1, else
    /// Shepard's), its pressure carried to the particle along the wall's momentum gradient
    /// rho0 (g - a_wall) . n. No fitted gradient is extrapolated, which keeps thin water (the
    /// swash on a beach) from giving the wall runaway densities.
    Clone,
}

/// mDBC slip modes (DualSPHysics' numbering 1, 2, 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Slip {
    /// Boundary velocity = the wall's or paddle's velocity.
    #[default]
    Wall,
    /// No slip: v_b = 2 v_wall - v_ghost.
    NoSlip,
    /// Free slip: the ghost's tangential velocity, the normal component mirrored.
    FreeSlip,
}

fn d_g() -> f64 {
    9.81
}
fn d_rho0() -> f64 {
    1000.0
}
fn d_gamma() -> f64 {
    7.0
}
fn d_coefsound() -> f64 {
    10.0
}
fn d_cfl() -> f64 {
    0.1
}
fn d_alpha() -> f64 {
    0.01
}
fn d_delta() -> f64 {
    0.1
}

impl Default for Constants {
    fn default() -> Self {
        Self {
            g: d_g(),
            rho0: d_rho0(),
            gamma: d_gamma(),
            coefsound: d_coefsound(),
            coefh: None,
            hdp: None,
            cfl: d_cfl(),
            alpha: d_alpha(),
            density_diffusion: DensityDiffusion::None,
            delta: d_delta(),
            hswl: None,
            boundary: BoundaryCondition::Dbc,
            slip: Slip::Wall,
            mdbc_form: MdbcForm::default(),
        }
    }
}

/// Which particle types a frame holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutputTypes {
    /// Fluid and boundary particles.
    All,
    /// Fluid particles only.
    Fluid,
    /// Fluid and moving boundary particles.
    FluidMoving,
}

/// Run settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSettings {
    /// Simulated time to run to [s].
    #[serde(default = "d_tmax")]
    pub tmax: f64,
    /// Interval between VTK frames [s].
    #[serde(default = "d_tout")]
    pub tout: f64,
    /// Fluid particles with density below this are removed [kg/m^3].
    #[serde(default = "d_rho_min")]
    pub rho_min: f64,
    /// Fluid particles with density above this are removed [kg/m^3].
    #[serde(default = "d_rho_max")]
    pub rho_max: f64,
    /// Time-step floor as a fraction of h / c0.
    #[serde(default = "d_dt_min_factor")]
    pub dt_min_factor: f64,
    /// Which particle types the frames hold.
    #[serde(default = "d_output_types")]
    pub output_types: OutputTypes,
    /// Which point arrays the frames hold (of Vel, Rhop, Press, Type, Idp).
    #[serde(default = "d_output_arrays")]
    pub output_arrays: Vec<String>,
    /// Wall-clock interval between checkpoints [s] (0: none by wall clock).
    #[serde(default = "d_checkpoint_wall")]
    pub checkpoint_wall: f64,
    /// Simulated-time interval between checkpoints [s] (0: none by simulated time).
    #[serde(default)]
    pub checkpoint_every: f64,
    /// Blow-up: stop when dt has sat at the floor for this many consecutive steps (0: never).
    #[serde(default = "d_blowup_dt_floor_steps")]
    pub blowup_dt_floor_steps: u64,
    /// Blow-up: stop when one step removes more than this fraction of the fluid (and at least
    /// 10 particles) (0: never).
    #[serde(default = "d_blowup_removed_step")]
    pub blowup_removed_step: f64,
    /// Blow-up: stop when more than this fraction of the initial fluid has been removed
    /// (0: never).
    #[serde(default = "d_blowup_removed_total")]
    pub blowup_removed_total: f64,
    /// How the solver writes its CSV files (separator, decimal comma); left out of `case.yaml`
    /// when it is the default.
    #[serde(
        default,
        skip_serializing_if = "crate::csv_style::CsvSettings::is_default"
    )]
    pub csv: crate::csv_style::CsvSettings,
}

fn d_checkpoint_wall() -> f64 {
    1800.0
}
fn d_blowup_dt_floor_steps() -> u64 {
    200
}
fn d_blowup_removed_step() -> f64 {
    0.01
}
fn d_blowup_removed_total() -> f64 {
    0.5
}

fn d_tmax() -> f64 {
    1.0
}
fn d_tout() -> f64 {
    0.1
}
fn d_rho_min() -> f64 {
    700.0
}
fn d_rho_max() -> f64 {
    1300.0
}
fn d_dt_min_factor() -> f64 {
    0.05
}
fn d_output_types() -> OutputTypes {
    OutputTypes::All
}
/// The point arrays a frame can hold.
pub const FRAME_ARRAYS: [&str; 5] = ["Vel", "Rhop", "Press", "Type", "Idp"];
fn d_output_arrays() -> Vec<String> {
    FRAME_ARRAYS.iter().map(|s| s.to_string()).collect()
}

impl Default for RunSettings {
    fn default() -> Self {
        Self {
            tmax: d_tmax(),
            tout: d_tout(),
            rho_min: d_rho_min(),
            rho_max: d_rho_max(),
            dt_min_factor: d_dt_min_factor(),
            output_types: d_output_types(),
            output_arrays: d_output_arrays(),
            checkpoint_wall: d_checkpoint_wall(),
            checkpoint_every: 0.0,
            blowup_dt_floor_steps: d_blowup_dt_floor_steps(),
            blowup_removed_step: d_blowup_removed_step(),
            blowup_removed_total: d_blowup_removed_total(),
            csv: Default::default(),
        }
    }
}

/// In-solver gauges, sampled at their own interval into CSV.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GaugeSpec {
    /// Sampling interval [s].
    #[serde(default = "d_gauge_interval")]
    pub interval: f64,
    /// Free-surface elevation gauges at these x [m].
    #[serde(default)]
    pub elevation: Vec<f64>,
    /// Velocity and pressure gauges at these points [x, z] [m].
    #[serde(default)]
    pub points: Vec<[f64; 2]>,
    /// Interpolation settings (thresholds, vertical step, crossing rule).
    #[serde(default)]
    pub interp: InterpSettings,
}

fn d_gauge_interval() -> f64 {
    0.005
}

impl Default for GaugeSpec {
    fn default() -> Self {
        Self {
            interval: d_gauge_interval(),
            elevation: Vec::new(),
            points: Vec::new(),
            interp: InterpSettings::default(),
        }
    }
}

/// An axis-aligned box [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Lower-left corner [x, z].
    pub min: [f64; 2],
    /// Upper-right corner [x, z].
    pub max: [f64; 2],
}

/// The high-level flume: a piston paddle at x = 0, a flat bed, a sloping beach.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlumeSpec {
    /// Still-water depth d [m].
    pub depth: f64,
    /// Flat bed length L1 from the paddle's face [m].
    pub flat_length: f64,
    /// The beach after the flat bed.
    pub beach: BeachSpec,
    /// Total flume length L3 from the paddle's face [m]; default flat_length + beach length.
    /// Past the beach's end the bed continues level at the beach's top.
    #[serde(default)]
    pub length: Option<f64>,
    /// The piston paddle.
    pub paddle: PaddleSpec,
    /// Boundary particle layers (default: enough for full kernel support, ceil(2h/dp)).
    #[serde(default)]
    pub layers: Option<u32>,
    /// Bed length behind the paddle's face [m]; default: the paddle's back stroke, its
    /// thickness and a kernel support. A paddle whose stroke leaves it is an error.
    #[serde(default)]
    pub back_length: Option<f64>,
}

/// A plane beach of constant slope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeachSpec {
    /// Slope rise/run (0.1 for 1:10).
    pub slope: f64,
    /// Horizontal length L2 [m].
    pub length: f64,
}

/// The piston paddle and the wave it makes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaddleSpec {
    /// Paddle height above the bed [m].
    pub height: f64,
    /// The regular wave to generate.
    pub wave: WaveSpec,
}

/// A regular wave for the Madsen piston law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaveSpec {
    /// Wave height H [m].
    pub height: f64,
    /// Wave period T [s].
    pub period: f64,
    /// 1 (linear) or 2 (second-order Madsen).
    #[serde(default = "d_order")]
    pub order: u8,
    /// Phase [rad].
    #[serde(default)]
    pub phase: f64,
    /// Ramp duration in periods.
    #[serde(default = "d_ramp")]
    pub ramp_periods: f64,
}

fn d_order() -> u8 {
    2
}
fn d_ramp() -> f64 {
    1.0
}

/// Geometry primitives.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// Fluid regions.
    #[serde(default)]
    pub fluid: Vec<FluidShape>,
    /// Fixed walls.
    #[serde(default)]
    pub walls: Vec<WallShape>,
}

/// A fluid region: exactly one of `box` or `polygon`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidShape {
    /// An axis-aligned box.
    #[serde(default, rename = "box")]
    pub box_: Option<BoxSpec>,
    /// A closed polygon, vertices [x, z].
    #[serde(default)]
    pub polygon: Option<Vec<[f64; 2]>>,
    /// Still surface for the hydrostatic initial density [m]; default the region's top.
    #[serde(default)]
    pub surface: Option<f64>,
    /// Where the rows start: on the lattice (default, docs/physics.md §3.3) or compressed to
    /// hydrostatic equilibrium.
    #[serde(default)]
    pub rows: Rows,
}

/// How a fluid region's rows are placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rows {
    /// dp apart on the lattice, with the hydrostatic density (docs/physics.md §3.3, as
    /// DualSPHysics). The volumes m / rho then fall short of dp^2 with depth, the rows close up as
    /// the run starts, and continuity adds that compression to a density that already held it: the
    /// settled pressure exceeds the weight of the water above (by 2.5 % near the bed of a 0.5 m
    /// still tank at coefsound 10).
    #[default]
    Lattice,
    /// Rows moved down to `dp rho0 / rho` apart (same densities): the column starts in
    /// equilibrium, every row's pressure is the weight of the water above it, and the top lies
    /// `g depth^2 / (2 c0^2)` below the region's surface. Each column's contiguous run of rows
    /// is compressed towards its own lowest row (the bed, a beach's step, an obstacle's top).
    Hydrostatic,
}

/// Which side of a polyline its wall lies on, walking from the first vertex to the last.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Right of the direction of travel.
    #[default]
    Right,
    /// Left of the direction of travel.
    Left,
}

/// A fixed wall: exactly one of `box` (filled) or `polyline` (the wall's interface, with
/// `layers` particle layers on `side`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallShape {
    /// A box filled with boundary particles.
    #[serde(default, rename = "box")]
    pub box_: Option<BoxSpec>,
    /// The wall's interface as a polyline [x, z].
    #[serde(default)]
    pub polyline: Option<Vec<[f64; 2]>>,
    /// Layers behind a polyline (default ceil(2h/dp)).
    #[serde(default)]
    pub layers: Option<u32>,
    /// Side of the polyline the wall lies on.
    #[serde(default)]
    pub side: Side,
}

impl CaseFile {
    /// Reads and validates a case file.
    pub fn load(path: &Path) -> Result<(Self, String), CaseError> {
        let (case, text): (CaseFile, String) = read_yaml(path)?;
        case.validate(path, &text)?;
        Ok((case, text))
    }

    /// The output (case) directory.
    pub fn output_dir(&self) -> PathBuf {
        self.output
            .clone()
            .unwrap_or_else(|| PathBuf::from("out").join(&self.name))
    }

    /// Checks values that parse but make no sense; the first problem is returned.
    pub fn validate(&self, file: &Path, text: &str) -> Result<(), CaseError> {
        let err = |field: &str, msg: String| Err(CaseError::at_field(file, text, field, msg));
        let positive = |field: &str, v: f64| check_positive(file, text, field, v);
        check_name(file, text, &self.name)?;
        if let Some(o) = &self.output {
            check_output(file, text, "output", o)?;
        }
        positive("dp", self.dp)?;
        let c = &self.constants;
        if c.coefh.is_some() && c.hdp.is_some() {
            return err("constants.hdp", "give either coefh or hdp, not both".into());
        }
        c.validate(file, text)?;
        self.run.validate(file, text, c.rho0)?;
        self.gauges.validate(file, text)?;
        match (&self.flume, &self.geometry) {
            (None, None) => {
                return err(
                    "flume",
                    "the case needs a `flume:` or a `geometry:` section".into(),
                )
            }
            (Some(_), Some(_)) => {
                return err(
                    "geometry",
                    "give either `flume:` or `geometry:`, not both".into(),
                )
            }
            _ => {}
        }
        if let Some(f) = &self.flume {
            positive("flume.depth", f.depth)?;
            positive("flume.flat_length", f.flat_length)?;
            positive("flume.beach.slope", f.beach.slope)?;
            if !(f.beach.length.is_finite() && f.beach.length >= 0.0) {
                return err(
                    "flume.beach.length",
                    format!("must be >= 0, got {}", f.beach.length),
                );
            }
            if let Some(l) = f.length {
                positive("flume.length", l)?;
                if f.flat_length + f.beach.length > l * (1.0 + 1e-12) {
                    return err(
                        "flume.beach.length",
                        format!(
                            "the beach ({} m from x = {} m) is longer than the flume (length {l} m)",
                            f.beach.length, f.flat_length
                        ),
                    );
                }
            }
            positive("flume.paddle.height", f.paddle.height)?;
            positive("flume.paddle.wave.height", f.paddle.wave.height)?;
            positive("flume.paddle.wave.period", f.paddle.wave.period)?;
            if !matches!(f.paddle.wave.order, 1 | 2) {
                return err(
                    "flume.paddle.wave.order",
                    format!("must be 1 or 2, got {}", f.paddle.wave.order),
                );
            }
            if !(f.paddle.wave.ramp_periods.is_finite() && f.paddle.wave.ramp_periods >= 0.0) {
                return err("flume.paddle.wave.ramp_periods", "must be >= 0".into());
            }
            if !f.paddle.wave.phase.is_finite() {
                return err("flume.paddle.wave.phase", "must be a finite number".into());
            }
            if f.depth >= f.paddle.height {
                return err(
                    "flume.depth",
                    format!(
                        "the water ({} m) is above the paddle's top ({} m)",
                        f.depth, f.paddle.height
                    ),
                );
            }
            if let Some(l) = f.layers {
                check_layers(file, text, "flume.layers", None, l)?;
            }
            if let Some(b) = f.back_length {
                positive("flume.back_length", b)?;
            }
        }
        if let Some(g) = &self.geometry {
            if g.fluid.is_empty() {
                return err("geometry.fluid", "the case has no fluid region".into());
            }
            for (i, s) in g.fluid.iter().enumerate() {
                match (&s.box_, &s.polygon) {
                    (Some(b), None) => check_box(file, text, "geometry.fluid.box", i, b)?,
                    (None, Some(p)) => {
                        check_polygon(file, text, "geometry.fluid.polygon", i, p, 3)?
                    }
                    _ => {
                        return err(
                            "geometry.fluid",
                            format!(
                                "fluid region {} needs exactly one of `box` or `polygon`",
                                i + 1
                            ),
                        )
                    }
                }
            }
            for (i, s) in g.walls.iter().enumerate() {
                match (&s.box_, &s.polyline) {
                    (Some(b), None) => check_box(file, text, "geometry.walls.box", i, b)?,
                    (None, Some(p)) => {
                        check_polygon(file, text, "geometry.walls.polyline", i, p, 2)?
                    }
                    _ => {
                        return err(
                            "geometry.walls",
                            format!("wall {} needs exactly one of `box` or `polyline`", i + 1),
                        )
                    }
                }
                if let Some(l) = s.layers {
                    check_layers(file, text, "geometry.walls.layers", Some(i), l)?;
                }
            }
        }
        if let Some(d) = &self.domain {
            check_box(file, text, "domain", 0, d)?;
        }
        Ok(())
    }
}

/// The most boundary layers a wall may have. Full kernel support takes ceil(2h/dp) layers (4 at
/// the default h = 1.2 sqrt(2) dp, 7 at h/dp = 3); more than 100 is never needed and only costs
/// particles (a typo such as `layers: 4000000000` would ask for billions).
pub const MAX_LAYERS: u32 = 100;

/// A number for messages: as written for ordinary magnitudes, with an exponent for tiny and
/// huge ones (`1e-300`, not three hundred zeros).
pub fn show(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e15).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Checks that `v` is a finite number > 0 (the error names `field` and its line in `text`).
pub fn check_positive(file: &Path, text: &str, field: &str, v: f64) -> Result<(), CaseError> {
    if !(v.is_finite() && v > 0.0) {
        return Err(CaseError::at_field(
            file,
            text,
            field,
            format!("must be a positive number, got {}", show(v)),
        ));
    }
    Ok(())
}

/// Checks that `v` is a finite number >= 0.
pub fn check_non_negative(file: &Path, text: &str, field: &str, v: f64) -> Result<(), CaseError> {
    if !(v.is_finite() && v >= 0.0) {
        return Err(CaseError::at_field(
            file,
            text,
            field,
            format!("must be >= 0, got {}", show(v)),
        ));
    }
    Ok(())
}

/// Why `name` is not a case name, or None: a case name is one folder name (the default output
/// directory is `out/<name>`), never a path: not empty, not `.` or `..`, without `/`, `\`,
/// NUL or other control characters, at most 255 bytes.
pub fn name_problem(name: &str) -> Option<String> {
    let head: String = name
        .chars()
        .take(crate::message::MAX_QUOTED_CHARS + 1)
        .collect();
    let shown = format!(
        "`{}`",
        crate::message::elide(
            &head.escape_default().to_string(),
            crate::message::MAX_QUOTED_CHARS
        )
    );
    if name.trim().is_empty() {
        Some("must not be empty".into())
    } else if name == "." || name == ".." {
        Some(format!(
            "{shown} is not a case name: the name is one folder name (the output goes to out/<name>); to write elsewhere set `output:` or use --out"
        ))
    } else if name.contains(['/', '\\']) {
        Some(format!(
            "{shown} must be one folder name, without `/` or `\\` (the output goes to out/<name>); to write elsewhere set `output:` or use --out"
        ))
    } else if name.chars().any(char::is_control) {
        Some(format!("{shown} must not contain control characters"))
    } else if name.len() > 255 {
        Some(format!(
            "is {} bytes long: a folder name has at most 255",
            name.len()
        ))
    } else {
        None
    }
}

/// Checks the case name (see [`name_problem`]); the error names the field `name`.
pub fn check_name(file: &Path, text: &str, name: &str) -> Result<(), CaseError> {
    match name_problem(name) {
        Some(m) => Err(CaseError::at_field(file, text, "name", m)),
        None => Ok(()),
    }
}

/// Why `out` cannot be an output directory, or None: not empty, no NUL or control characters.
pub fn output_problem(out: &Path) -> Option<String> {
    let s = out.to_string_lossy();
    if s.trim().is_empty() {
        Some("must not be empty (leave it out for out/<name>)".into())
    } else if s.chars().any(char::is_control) {
        Some("must not contain control characters".into())
    } else {
        None
    }
}

/// Checks an output directory (see [`output_problem`]).
pub fn check_output(file: &Path, text: &str, field: &str, out: &Path) -> Result<(), CaseError> {
    match output_problem(out) {
        Some(m) => Err(CaseError::at_field(file, text, field, m)),
        None => Ok(()),
    }
}

/// Checks a wall's number of boundary layers: 1 to [`MAX_LAYERS`] (`wall`: the wall's 0-based
/// index, for the message).
pub fn check_layers(
    file: &Path,
    text: &str,
    field: &str,
    wall: Option<usize>,
    layers: u32,
) -> Result<(), CaseError> {
    let which = wall
        .map(|i| format!("wall {}: ", i + 1))
        .unwrap_or_default();
    if layers == 0 {
        return Err(CaseError::at_field(
            file,
            text,
            field,
            format!("{which}layers must be at least 1"),
        ));
    }
    if layers > MAX_LAYERS {
        return Err(CaseError::at_field(
            file,
            text,
            field,
            format!(
                "{which}layers must be at most {MAX_LAYERS}, got {layers}: full kernel support takes ceil(2h/dp) layers (4 at the default h)"
            ),
        ));
    }
    Ok(())
}

impl Constants {
    /// Checks the constants' values (the fields' paths start with `constants.`). Whether both
    /// `coefh` and `hdp` are given is not checked here: the resolved case holds both.
    pub fn validate(&self, file: &Path, text: &str) -> Result<(), CaseError> {
        let positive = |field: &str, v: f64| check_positive(file, text, field, v);
        positive("constants.g", self.g)?;
        positive("constants.rho0", self.rho0)?;
        positive("constants.gamma", self.gamma)?;
        positive("constants.coefsound", self.coefsound)?;
        positive("constants.cfl", self.cfl)?;
        if let Some(v) = self.coefh {
            positive("constants.coefh", v)?;
        }
        if let Some(v) = self.hdp {
            positive("constants.hdp", v)?;
        }
        if let Some(v) = self.hswl {
            positive("constants.hswl", v)?;
        }
        check_non_negative(file, text, "constants.alpha", self.alpha)?;
        check_non_negative(file, text, "constants.delta", self.delta)?;
        Ok(())
    }
}

impl RunSettings {
    /// Checks the run settings (paths `run.*`) against the reference density `rho0`.
    pub fn validate(&self, file: &Path, text: &str, rho0: f64) -> Result<(), CaseError> {
        let err = |field: &str, msg: String| Err(CaseError::at_field(file, text, field, msg));
        check_positive(file, text, "run.tmax", self.tmax)?;
        check_positive(file, text, "run.tout", self.tout)?;
        check_positive(file, text, "run.dt_min_factor", self.dt_min_factor)?;
        self.csv.validate(file, text, "run.csv")?;
        for (name, v) in [
            ("run.checkpoint_wall", self.checkpoint_wall),
            ("run.checkpoint_every", self.checkpoint_every),
            ("run.blowup_removed_step", self.blowup_removed_step),
            ("run.blowup_removed_total", self.blowup_removed_total),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return err(name, format!("must be a number >= 0 (0: off), got {v}"));
            }
        }
        if !(self.rho_min.is_finite() && self.rho_max.is_finite()) {
            return err(
                "run.rho_min",
                format!(
                    "rho_min and rho_max must be finite numbers, got {} and {}",
                    self.rho_min, self.rho_max
                ),
            );
        }
        if !(self.rho_min < rho0 && rho0 < self.rho_max) {
            return err(
                "run.rho_min",
                format!(
                    "need rho_min < rho0 < rho_max, got {} < {} < {}",
                    self.rho_min, rho0, self.rho_max
                ),
            );
        }
        for a in &self.output_arrays {
            if !FRAME_ARRAYS.contains(&a.as_str()) {
                let hint = nearest(a, &FRAME_ARRAYS)
                    .map(|n| format!("; did you mean `{n}`?"))
                    .unwrap_or_default();
                return err(
                    "run.output_arrays",
                    format!(
                        "unknown array `{a}`{hint} (valid: {})",
                        FRAME_ARRAYS.join(", ")
                    ),
                );
            }
        }
        Ok(())
    }
}

impl GaugeSpec {
    /// Checks the interval, the interpolation settings and that every gauge position is a
    /// finite number (paths `gauges.*`).
    pub fn validate(&self, file: &Path, text: &str) -> Result<(), CaseError> {
        check_positive(file, text, "gauges.interval", self.interval)?;
        self.interp.validate(file, text, "gauges.interp")?;
        for (i, x) in self.elevation.iter().enumerate() {
            if !x.is_finite() {
                return Err(CaseError::at_field(
                    file,
                    text,
                    "gauges.elevation",
                    format!("gauge {}: x must be a finite number, got {x}", i + 1),
                ));
            }
        }
        for (i, p) in self.points.iter().enumerate() {
            if !finite2(p) {
                return Err(CaseError::at_field(
                    file,
                    text,
                    "gauges.points",
                    format!(
                        "gauge {}: [x, z] must be finite numbers, got [{}, {}]",
                        i + 1,
                        p[0],
                        p[1]
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Checks that every gauge lies in the domain `d` (elevation gauges: their x within the
    /// domain's x range): a gauge outside it has no particle near and would record nothing.
    pub fn check_in_domain(&self, file: &Path, text: &str, d: &BoxSpec) -> Result<(), CaseError> {
        let range = |k: usize| format!("[{}, {}]", d.min[k], d.max[k]);
        for (i, &x) in self.elevation.iter().enumerate() {
            if !(x >= d.min[0] && x <= d.max[0]) {
                return Err(CaseError::at_field(
                    file,
                    text,
                    "gauges.elevation",
                    format!(
                        "gauge {} at x = {x} m is outside the domain (x in {} m): it would record nothing",
                        i + 1,
                        range(0)
                    ),
                ));
            }
        }
        for (i, p) in self.points.iter().enumerate() {
            let inside = (0..2).all(|k| p[k] >= d.min[k] && p[k] <= d.max[k]);
            if !inside {
                return Err(CaseError::at_field(
                    file,
                    text,
                    "gauges.points",
                    format!(
                        "gauge {} at [{}, {}] m is outside the domain (x in {}, z in {} m): it would record nothing",
                        i + 1,
                        p[0],
                        p[1],
                        range(0),
                        range(1)
                    ),
                ));
            }
        }
        Ok(())
    }
}

fn finite2(p: &[f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Checks that `b` is a box: finite corners with min < max in x and z (`i`: the item's
/// 0-based index in its list, for the message).
pub fn check_box(
    file: &Path,
    text: &str,
    field: &str,
    i: usize,
    b: &BoxSpec,
) -> Result<(), CaseError> {
    if !finite2(&b.min) || !finite2(&b.max) || b.max[0] <= b.min[0] || b.max[1] <= b.min[1] {
        return Err(CaseError::at_field(
            file,
            text,
            field,
            format!(
                "item {}: a box needs finite min < max in x and z, got min {:?} max {:?}",
                i + 1,
                b.min,
                b.max
            ),
        ));
    }
    Ok(())
}

fn check_polygon(
    file: &Path,
    text: &str,
    field: &str,
    i: usize,
    p: &[[f64; 2]],
    min: usize,
) -> Result<(), CaseError> {
    if p.len() < min || !p.iter().all(finite2) {
        return Err(CaseError::at_field(
            file,
            text,
            field,
            format!(
                "item {}: needs at least {min} finite vertices [x, z], got {}",
                i + 1,
                p.len()
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<CaseFile, CaseError> {
        let p = Path::new("case.yaml");
        let c: CaseFile = parse_yaml(p, text)?;
        c.validate(p, text)?;
        Ok(c)
    }

    const MIN: &str = "name: t\ndp: 0.02\nflume:\n  depth: 1.4\n  flat_length: 11\n  beach: {slope: 0.1, length: 17}\n  paddle:\n    height: 2.0\n    wave: {height: 0.2, period: 1.31}\n";

    #[test]
    fn minimal_flume_gets_defaults() {
        let c = parse(MIN).unwrap();
        assert_eq!(c.constants, Constants::default());
        assert_eq!(c.constants.cfl, 0.1);
        assert_eq!(c.constants.coefsound, 10.0);
        let f = c.flume.unwrap();
        assert_eq!(f.paddle.wave.order, 2);
        assert_eq!(f.paddle.wave.ramp_periods, 1.0);
        assert!(c.output.is_none());
    }

    #[test]
    fn unknown_key_suggests_nearest() {
        let e = parse(&format!("{MIN}constants:\n  coefsund: 20\n")).unwrap_err();
        assert_eq!(e.line, Some(11));
        assert_eq!(e.field, "constants.coefsund");
        assert!(
            e.message.contains("did you mean `coefsound`"),
            "{}",
            e.message
        );
    }

    #[test]
    fn wrong_type_is_located() {
        let e = parse("name: t\ndp: fine\nflume: {}\n").unwrap_err();
        assert_eq!(e.line, Some(2));
        assert_eq!(e.field, "dp");
        assert!(e.message.contains("invalid type"), "{}", e.message);
    }

    #[test]
    fn syntax_error_is_located() {
        let e = parse("name: t\ndp: [0.02\nflume:\n").unwrap_err();
        assert!(e.line.is_some(), "{e}");
    }

    #[test]
    fn impossible_values() {
        let e = parse(&MIN.replace("dp: 0.02", "dp: -0.02")).unwrap_err();
        assert_eq!((e.field.as_str(), e.line), ("dp", Some(2)));
        let e = parse(&MIN.replace("depth: 1.4", "depth: 2.4")).unwrap_err();
        assert_eq!(e.field, "flume.depth");
        assert!(e.message.contains("above the paddle"), "{}", e.message);
        let e = parse(&MIN.replace("period: 1.31", "period: 0")).unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.line),
            ("flume.paddle.wave.period", Some(9))
        );
        let e = parse("name: t\ndp: 0.02\n").unwrap_err();
        assert!(e.message.contains("flume"), "{e}");
        let e = parse(&format!("{MIN}run:\n  output_arrays: [Vel, Rho]\n")).unwrap_err();
        assert!(e.message.contains("did you mean `Rhop`"), "{e}");
        assert_eq!(e.line, Some(11));
    }

    #[test]
    fn geometry_shapes_need_one_kind() {
        let text = "name: t\ndp: 0.01\ngeometry:\n  fluid:\n    - box: {min: [0, 0], max: [0.5, 0.2]}\n      polygon: [[0,0],[1,0],[1,1]]\n";
        let e = parse(text).unwrap_err();
        assert!(e.message.contains("exactly one"), "{e}");
        let text =
            "name: t\ndp: 0.01\ngeometry:\n  fluid:\n    - box: {min: [0, 0], max: [-0.5, 0.2]}\n";
        let e = parse(text).unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
    }

    #[test]
    fn display_names_file_line_field() {
        let e = parse(&MIN.replace("dp: 0.02", "dp: 0")).unwrap_err();
        assert_eq!(
            e.to_string(),
            "case.yaml:2: field `dp`: must be a positive number, got 0"
        );
    }

    #[test]
    fn the_name_is_one_folder_name() {
        for bad in [
            "/",
            "..",
            ".",
            "../../x",
            "a/b",
            "a\\\\b",
            "\"\"",
            "\"a\\0b\"",
            "\" \"",
        ] {
            let e = parse(&MIN.replace("name: t", &format!("name: {bad}"))).unwrap_err();
            assert_eq!((e.field.as_str(), e.line), ("name", Some(1)), "{bad}: {e}");
        }
        let e = parse(&MIN.replace("name: t", "name: ../../x")).unwrap_err();
        assert!(
            e.message.contains("one folder name") && e.message.contains("--out"),
            "{e}"
        );
        for good in ["flume_dp002", "my case", "a.b", "..x"] {
            parse(&MIN.replace("name: t", &format!("name: {good}"))).unwrap();
        }
        let e = parse(&format!("{MIN}output: \"\"\n")).unwrap_err();
        assert_eq!(e.field, "output", "{e}");
    }

    #[test]
    fn layers_are_bounded_with_the_reason() {
        let e = parse(&format!("{MIN}  layers: 4000000000\n")).unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.line),
            ("flume.layers", Some(10)),
            "{e}"
        );
        assert!(
            e.message.contains("at most 100") && e.message.contains("2h/dp"),
            "{e}"
        );
        parse(&format!("{MIN}  layers: 100\n")).unwrap();
        let e = parse(&format!("{MIN}  layers: 0\n")).unwrap_err();
        assert!(e.message.contains("at least 1"), "{e}");
    }

    #[test]
    fn tiny_and_huge_numbers_are_shown_with_an_exponent() {
        assert_eq!(show(1e-300), "1e-300");
        assert_eq!(show(-2.5e20), "-2.5e20");
        assert_eq!(show(0.02), "0.02");
        assert_eq!(show(0.0), "0");
        assert_eq!(show(f64::NAN), "NaN");
        let e = parse(&MIN.replace("dp: 0.02", "dp: -1e-300")).unwrap_err();
        assert!(e.message.ends_with("got -1e-300"), "{e}");
    }
}
