//! The probes file (`lines.yaml`): which case, which output times, which probe sets, and what
//! to analyse. Parsed with `deny_unknown_fields` (a typo is an error with the nearest valid key)
//! and validated with errors that name the file, the line and the field.
//!
//! ```yaml
//! case: ../out/flume      # case directory, relative to this file (default: the last gencase wrote)
//! times: {from: 10, to: 17}   # or {list: [16.78]}, {nearest: [16.78]}, {every: 2}; default all
//! interp: {threshold: 0.5, surface_threshold: 0.5, step_dp: 0.25, crossing: first}
//! probes:
//!   - {name: gauges, kind: elevation, x: [1, 2, 3]}
//!   - {name: crest_line, kind: vertical, x: [2.56], spacing: 0.02}
//!   - {name: bed, kind: bed, x_range: [2.56, 3.84], spacing: 0.02}
//!   - {name: section, kind: line, start: [1, 0.5], end: [3, 0.5], count: 21}
//!   - {name: pts, kind: points, points: [[2, 1.0], [4, 1.2]], variables: [u, w, p]}
//!   - {name: field, kind: grid, min: [1, 0.1], max: [4, 1.5], spacing: 0.05}
//! waves: {probes: gauges, window: [end - 7, end]}   # or [10, 17], or `steady` per gauge
//! crests: [{time: end - 0.22, x_range: [0.5, 10.5]}]  # or 16.78, or `end`
//! report: {time: end - 0.22, x_range: [0.5, 10.5], gauges: gauges, reflection_x: 11}
//! ```
//!
//! Times ([`TimeRef`]) and windows ([`WindowSpec`]) can be relative to the run's end (`end`,
//! `end - 0.22`) or, for windows, `steady` (the part of the run where the wave at each gauge
//! is steady), so one file fits a 17 s run and a 2 s test run; post resolves them once against
//! the run's frames and lists the resolved times in summary.txt.

// `!(b > a)` also rejects NaN, on purpose.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::locate::item_key_line;
use flume_core::case::CaseError;
use flume_core::interp::InterpSettings;
use flume_core::ResolvedCase;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The whole probes file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinesFile {
    /// Case directory, relative to the probes file's directory (default: the case gencase
    /// last wrote from the current directory).
    #[serde(default)]
    pub case: Option<PathBuf>,
    /// Output directory, relative to the probes file's directory (default `<case>/post`).
    #[serde(default)]
    pub output: Option<PathBuf>,
    /// Which output times to use (default all).
    #[serde(default)]
    pub times: TimesSpec,
    /// Interpolation settings (docs/physics.md §9.1-9.2).
    #[serde(default)]
    pub interp: InterpSettings,
    /// Include boundary particles in the sums (default false: fluid only, as MeasureTool).
    #[serde(default)]
    pub include_boundary: bool,
    /// CSV layout.
    #[serde(default)]
    pub csv: CsvSpec,
    /// Draw PNG and SVG plots (default true).
    #[serde(default = "yes")]
    pub plots: bool,
    /// Write `open_run.py` for ParaView (default true).
    #[serde(default = "yes")]
    pub paraview: bool,
    /// The probe sets.
    #[serde(default)]
    pub probes: Vec<ProbeSpec>,
    /// Wave height and period by zero crossing at elevation gauges.
    #[serde(default)]
    pub waves: Option<WavesSpec>,
    /// Crests, troughs and the profiles under them at chosen times.
    #[serde(default)]
    pub crests: Vec<CrestSpec>,
    /// The paper-reproduction report ([`crate::report`]).
    #[serde(default)]
    pub report: Option<crate::report::ReportSpec>,
}

fn yes() -> bool {
    true
}

/// Which output times to use. Without keys: every frame.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimesSpec {
    /// First time of a range: seconds, `end` or `end - SECONDS` ([`TimeRef`]).
    #[serde(default)]
    pub from: Option<TimeRef>,
    /// Last time of a range: seconds, `end` or `end - SECONDS`.
    #[serde(default)]
    pub to: Option<TimeRef>,
    /// Every n-th frame of the range.
    #[serde(default)]
    pub every: Option<usize>,
    /// Exactly these output times [s]; a time that is not an output time is an error.
    #[serde(default)]
    pub list: Option<Vec<f64>>,
    /// The output time nearest to each of these [s].
    #[serde(default)]
    pub nearest: Option<Vec<f64>>,
}

/// A time in the probes file: seconds since the run's start (`16.78`), the run's last output
/// time (`end`), or a time before it (`end - 0.22`). Resolved once against the run's frames
/// ([`TimeRef::resolve`]), so one probes file fits a run of any length.
///
/// ```yaml
/// crests: [{time: end - 0.22, x_range: [0.5, 10.5]}]   # 16.78 s of a 17 s run, 1.78 s of a 2 s run
/// report: {time: end}
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeRef {
    /// Seconds since the run's start.
    At(f64),
    /// Seconds before the run's last output time (`end` is `end - 0`).
    FromEnd(f64),
}

impl TimeRef {
    /// The time [s] for a run whose last output time is `end` [s].
    pub fn resolve(self, end: f64) -> f64 {
        match self {
            Self::At(t) => t,
            Self::FromEnd(d) => end - d,
        }
    }
    /// The number in it is finite.
    pub fn is_finite(self) -> bool {
        match self {
            Self::At(t) | Self::FromEnd(t) => t.is_finite(),
        }
    }
    /// As written in the file: `16.78`, `end`, `end - 0.22`.
    pub fn describe(self) -> String {
        match self {
            Self::At(t) => num(t),
            Self::FromEnd(0.0) => "end".into(),
            Self::FromEnd(d) => format!("end - {}", num(d)),
        }
    }
    /// Parses `end`, `end - SECONDS` (spaces optional) or a number.
    pub fn parse(text: &str) -> Result<Self, String> {
        let t = text.trim();
        let bad = || {
            format!("expected a time: seconds (`16.78`), `end` (the run's last output time) or `end - SECONDS` (`end - 0.22`), got `{text}`")
        };
        if let Ok(v) = t.parse::<f64>() {
            return Ok(Self::At(v));
        }
        let Some(rest) = t.strip_prefix("end") else {
            return Err(bad());
        };
        let rest = rest.trim();
        if rest.is_empty() {
            return Ok(Self::FromEnd(0.0));
        }
        if let Some(d) = rest.strip_prefix('+') {
            if d.trim().parse::<f64>().is_ok() {
                return Err(format!(
                    "`{text}` is after the run's end: give `end` or `end - SECONDS`"
                ));
            }
            return Err(bad());
        }
        let Some(d) = rest.strip_prefix('-') else {
            return Err(bad());
        };
        match d.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v >= 0.0 => Ok(Self::FromEnd(v)),
            Ok(v) => Err(format!(
                "`{text}`: the offset before the end must be a finite number of seconds >= 0, got {}",
                num(v)
            )),
            Err(_) => Err(bad()),
        }
    }
}

impl PartialEq<f64> for TimeRef {
    /// An absolute time equal to `t` [s].
    fn eq(&self, t: &f64) -> bool {
        *self == Self::At(*t)
    }
}

impl From<f64> for TimeRef {
    fn from(t: f64) -> Self {
        Self::At(t)
    }
}

impl<'de> Deserialize<'de> for TimeRef {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = TimeRef;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a time: seconds, `end` or `end - SECONDS`")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<TimeRef, E> {
                Ok(TimeRef::At(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<TimeRef, E> {
                Ok(TimeRef::At(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<TimeRef, E> {
                Ok(TimeRef::At(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<TimeRef, E> {
                TimeRef::parse(v).map_err(E::custom)
            }
        }
        d.deserialize_any(V)
    }
}

/// A time window in the probes file: `[FROM, TO]` with each end a [`TimeRef`] (`[8, 17]`,
/// `[end - 9, end]`), or `steady`: at each gauge (or the phase average's x) the part of the
/// run where the wave there is steady, from the paddle's ramp end plus the front's travel
/// time at the linear group velocity (plus two periods to settle) to the run's end or the
/// earliest time the beach's reflection can return, whichever comes first
/// ([`crate::report::steady_window`]).
///
/// ```yaml
/// waves: {probes: gauges, window: steady}
/// report: {phase_average: {x: 5, window: [end - 6, end]}}
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WindowSpec {
    /// From the first time to the second.
    Range([TimeRef; 2]),
    /// The steady part of the run at each position.
    Steady,
}

impl WindowSpec {
    /// `[from, to]` [s] of a range for a run whose last output time is `end`; None for
    /// `steady` (which depends on the position).
    pub fn range(self, end: f64) -> Option<[f64; 2]> {
        match self {
            Self::Range([a, b]) => Some([a.resolve(end), b.resolve(end)]),
            Self::Steady => None,
        }
    }
    /// As written in the file.
    pub fn describe(self) -> String {
        match self {
            Self::Range([a, b]) => format!("[{}, {}]", a.describe(), b.describe()),
            Self::Steady => "steady".into(),
        }
    }
    /// Checks a range's ends: finite, and (when both are of one kind) in order.
    pub fn check(self) -> Result<(), String> {
        let Self::Range([a, b]) = self else {
            return Ok(());
        };
        if !(a.is_finite() && b.is_finite()) {
            return Err(format!("expected finite times, got {}", self.describe()));
        }
        let ordered = match (a, b) {
            (TimeRef::At(x), TimeRef::At(y)) => y > x,
            (TimeRef::FromEnd(x), TimeRef::FromEnd(y)) => y < x,
            _ => true,
        };
        if !ordered {
            return Err(format!(
                "expected [t_from, t_to] with t_to > t_from, got {}",
                self.describe()
            ));
        }
        Ok(())
    }
}

impl From<[f64; 2]> for WindowSpec {
    fn from(w: [f64; 2]) -> Self {
        Self::Range([TimeRef::At(w[0]), TimeRef::At(w[1])])
    }
}

impl<'de> Deserialize<'de> for WindowSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> serde::de::Visitor<'de> for V {
            type Value = WindowSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a window: `steady` or [FROM, TO] (seconds, `end` or `end - SECONDS`)")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<WindowSpec, E> {
                if v.trim() == "steady" {
                    Ok(WindowSpec::Steady)
                } else {
                    Err(E::custom(format!("expected `steady` or [FROM, TO] (seconds, `end` or `end - SECONDS`), got `{v}`")))
                }
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut s: A,
            ) -> Result<WindowSpec, A::Error> {
                use serde::de::Error;
                let msg = "expected two times [FROM, TO]";
                let a: TimeRef = s.next_element()?.ok_or_else(|| A::Error::custom(msg))?;
                let b: TimeRef = s.next_element()?.ok_or_else(|| A::Error::custom(msg))?;
                if s.next_element::<TimeRef>()?.is_some() {
                    return Err(A::Error::custom(msg));
                }
                Ok(WindowSpec::Range([a, b]))
            }
        }
        d.deserialize_any(V)
    }
}

/// CSV layout.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CsvSpec {
    /// Field separator: `,` (default) or `;` (as DualSPHysics writes).
    #[serde(default = "d_sep")]
    pub separator: String,
    /// Long format: one row per time and point (time, point, x, z, variables...).
    #[serde(default)]
    pub long: bool,
}

fn d_sep() -> String {
    ",".into()
}

impl Default for CsvSpec {
    fn default() -> Self {
        Self {
            separator: d_sep(),
            long: false,
        }
    }
}

/// What kind of probe set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProbeKind {
    /// Given points `[x, z]`.
    Points,
    /// A straight line from `start` to `end` with `count` points or a `spacing`.
    Line,
    /// Vertical lines at each `x`, over `z_range` (default from the bed to above the surface).
    Vertical,
    /// Free-surface elevation gauges at each `x` (or along `x_range` with a spacing).
    Elevation,
    /// A line along the flat bed at the bed's interface + `height_h` h, over `x_range`.
    Bed,
    /// A regular grid from `min` to `max` (for ParaView).
    Grid,
}

impl ProbeKind {
    /// The kind's name in the file.
    pub fn name(self) -> &'static str {
        match self {
            Self::Points => "points",
            Self::Line => "line",
            Self::Vertical => "vertical",
            Self::Elevation => "elevation",
            Self::Bed => "bed",
            Self::Grid => "grid",
        }
    }
}

/// A variable a probe set records.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Variable {
    /// Horizontal velocity [m/s].
    U,
    /// Vertical velocity [m/s]: `w` (the old name `v` is still read).
    #[serde(rename = "w", alias = "v")]
    V,
    /// Gauge pressure [Pa]: `p` (the old name `pressure` is still read).
    #[serde(rename = "p", alias = "pressure")]
    Pressure,
    /// Density [kg/m^3].
    #[serde(alias = "rho")]
    Density,
    /// Free-surface elevation above still water [m] (elevation sets only).
    #[serde(alias = "eta")]
    Elevation,
    /// The Shepard sum `sum_b W V_b` (about 1 inside the fluid).
    KernelSum,
}

impl Variable {
    /// Column name.
    pub fn name(self) -> &'static str {
        match self {
            Self::U => "u",
            Self::V => "w",
            Self::Pressure => "p",
            Self::Density => "density",
            Self::Elevation => "eta",
            Self::KernelSum => "kernel_sum",
        }
    }
    /// Unit, as written in headers.
    pub fn unit(self) -> &'static str {
        match self {
            Self::U | Self::V => "m/s",
            Self::Pressure => "Pa",
            Self::Density => "kg/m^3",
            Self::Elevation => "m",
            Self::KernelSum => "-",
        }
    }
    /// `name [unit]`.
    pub fn header(self) -> String {
        format!("{} [{}]", self.name(), self.unit())
    }
}

/// One probe set as written in the file; which keys apply depends on `kind`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeSpec {
    /// Name (file names derive from it): letters, digits, `_` and `-`.
    pub name: String,
    /// What kind of set.
    pub kind: ProbeKind,
    /// Variables to record (default `[eta]` for elevation sets, `[u, w, p]` otherwise; the old names `v` and `pressure` are still read).
    #[serde(default)]
    pub variables: Option<Vec<Variable>>,
    /// Points `[x, z]` [m] (points).
    #[serde(default)]
    pub points: Option<Vec<[f64; 2]>>,
    /// Start `[x, z]` [m] (line).
    #[serde(default)]
    pub start: Option<[f64; 2]>,
    /// End `[x, z]` [m] (line).
    #[serde(default)]
    pub end: Option<[f64; 2]>,
    /// Number of points along a line (at least 2).
    #[serde(default)]
    pub count: Option<usize>,
    /// Distance between points [m] (line, vertical, bed, elevation along `x_range`, grid).
    #[serde(default)]
    pub spacing: Option<f64>,
    /// Positions x [m] (vertical, elevation).
    #[serde(default)]
    pub x: Option<Vec<f64>>,
    /// `[x_from, x_to]` [m] (bed, elevation).
    #[serde(default)]
    pub x_range: Option<[f64; 2]>,
    /// `[z_from, z_to]` [m]: a vertical line's extent, or an elevation gauge's search range
    /// (default from the bed, z = 0, to above the surface).
    #[serde(default)]
    pub z_range: Option<[f64; 2]>,
    /// Height of a bed line above the bed's interface, in units of h (default 1).
    #[serde(default)]
    pub height_h: Option<f64>,
    /// Lower-left corner `[x, z]` [m] (grid).
    #[serde(default)]
    pub min: Option<[f64; 2]>,
    /// Upper-right corner `[x, z]` [m] (grid).
    #[serde(default)]
    pub max: Option<[f64; 2]>,
    /// Points along x and z (grid, instead of a spacing).
    #[serde(default)]
    pub counts: Option<[usize; 2]>,
}

/// Wave height and period by zero crossing at elevation gauges.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WavesSpec {
    /// The elevation set to analyse (default: every elevation set).
    #[serde(default)]
    pub probes: Option<String>,
    /// `[t_from, t_to]` (seconds, `end` or `end - SECONDS`) or `steady` (each gauge's
    /// steady window, [`WindowSpec`]); default all selected times.
    #[serde(default)]
    pub window: Option<WindowSpec>,
    /// `down` (zero down-crossing, default) or `up`.
    #[serde(default)]
    pub crossing: crate::analysis::ZeroCrossing,
}

/// Crests and troughs along the flume at one time, and the profiles under them.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrestSpec {
    /// Time: seconds, `end` or `end - SECONDS` ([`TimeRef`]); the nearest output time is used.
    pub time: TimeRef,
    /// `[x_from, x_to]` [m] along the flat bed to search.
    pub x_range: [f64; 2],
    /// Spacing of the elevation search along x [m] (default dp).
    #[serde(default)]
    pub spacing: Option<f64>,
    /// Points on each vertical profile under a crest or trough (default 40).
    #[serde(default = "d_profile_count")]
    pub profile_count: usize,
    /// Points on each bed line from a crest to the next trough (default 40).
    #[serde(default = "d_profile_count")]
    pub bed_count: usize,
    /// Bed lines' height above the bed's interface in units of h (default 1).
    #[serde(default = "d_one")]
    pub height_h: f64,
}

fn d_profile_count() -> usize {
    40
}
fn d_one() -> f64 {
    1.0
}

/// One probe point.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// Column label (`x=2.560`, `z=0.100`, `p3`).
    pub label: String,
    /// x [m].
    pub x: f64,
    /// z [m]; for elevation gauges the bottom of the search.
    pub z: f64,
}

/// A probe set expanded into points.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeSet {
    /// Name.
    pub name: String,
    /// Kind.
    pub kind: ProbeKind,
    /// Variables, in column order.
    pub vars: Vec<Variable>,
    /// The points.
    pub points: Vec<Probe>,
    /// Top of the elevation search [m] (elevation sets).
    pub z_top: f64,
    /// A note for the output (e.g. where a bed line sits).
    pub note: String,
}

/// Where the probes file is and what it says.
pub struct Source<'a> {
    /// The file.
    pub file: &'a Path,
    /// Its text.
    pub text: &'a str,
}

impl Source<'_> {
    /// An error at `key` of item `index` of the list `list`.
    pub fn item_err(
        &self,
        list: &str,
        index: usize,
        key: Option<&str>,
        msg: impl Into<String>,
    ) -> CaseError {
        let field = match key {
            Some(k) => format!("{list}[{index}].{k}"),
            None => format!("{list}[{index}]"),
        };
        CaseError {
            file: self.file.to_path_buf(),
            line: item_key_line(self.text, list, index, key),
            column: None,
            field,
            message: msg.into(),
        }
    }
    /// An error at the dotted top-level `field`.
    pub fn err(&self, field: &str, msg: impl Into<String>) -> CaseError {
        CaseError::at_field(self.file, self.text, field, msg)
    }
}

/// Reads the probes file, with located errors.
pub fn load(path: &Path) -> Result<(LinesFile, String), CaseError> {
    flume_core::case::read_yaml(path)
}

/// Reads the probes file with `--set KEY=VALUE` overrides applied ([`crate::sets`]).
pub fn load_with(path: &Path, sets: &[String]) -> Result<(LinesFile, String), CaseError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CaseError::whole_file(path, format!("cannot read the file: {e}")))?;
    let lf = crate::sets::parse_with(path, &text, sets)?;
    Ok((lf, text))
}

/// Checks what can be checked without the case.
pub fn validate(lf: &LinesFile, src: &Source) -> Result<(), CaseError> {
    lf.interp.validate(src.file, src.text, "interp")?;
    if let Err(m) = crate::csv_out::parse_separator(&lf.csv.separator) {
        return Err(src.err("csv.separator", m));
    }
    let t = &lf.times;
    if t.list.is_some() as u8
        + t.nearest.is_some() as u8
        + (t.from.is_some() || t.to.is_some()) as u8
        > 1
    {
        return Err(src.err(
            "times",
            "give one of `list`, `nearest`, or a range (`from`/`to`)",
        ));
    }
    let ordered = match (t.from, t.to) {
        (Some(TimeRef::At(a)), Some(TimeRef::At(b))) => !(b < a),
        (Some(TimeRef::FromEnd(a)), Some(TimeRef::FromEnd(b))) => !(b > a),
        _ => true,
    };
    if !ordered {
        return Err(src.err(
            "times.to",
            format!(
                "the range ends ({} s) before it starts ({} s)",
                t.to.map(|v| v.describe()).unwrap_or_default(),
                t.from.map(|v| v.describe()).unwrap_or_default()
            ),
        ));
    }
    if t.every == Some(0) {
        return Err(src.err("times.every", "must be at least 1"));
    }
    for (key, v) in [("from", t.from), ("to", t.to)] {
        if let Some(v) = v {
            if !v.is_finite() {
                return Err(src.err(
                    &format!("times.{key}"),
                    format!("{} is not a time: give a finite time in seconds (or `end`, `end - SECONDS`), or leave `{key}` out for no bound", v.describe()),
                ));
            }
        }
    }
    for (key, list) in [("list", &t.list), ("nearest", &t.nearest)] {
        let Some(list) = list else { continue };
        if list.is_empty() {
            return Err(src.err(
                &format!("times.{key}"),
                "an empty list selects no output time: give at least one time [s], or leave `times` out for every frame",
            ));
        }
        if let Some((i, v)) = list.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(src.err(
                &format!("times.{key}"),
                format!(
                    "item {i} is {}, not a time: give finite times in seconds",
                    num(*v)
                ),
            ));
        }
    }
    if let Some(r) = &lf.report {
        crate::report::validate(r, src)?;
    }
    if lf.probes.is_empty() && lf.crests.is_empty() && lf.report.is_none() {
        return Err(src.err(
            "probes",
            "no probe sets: add at least one under `probes:` (or a `crests:` entry)",
        ));
    }
    for (i, p) in lf.probes.iter().enumerate() {
        if p.name.is_empty()
            || !p
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(src.item_err(
                "probes",
                i,
                Some("name"),
                format!(
                    "`{}` is not a usable file name: use letters, digits, `_` and `-`",
                    p.name
                ),
            ));
        }
        if let Some(j) = lf.probes[..i].iter().position(|q| q.name == p.name) {
            return Err(src.item_err(
                "probes",
                i,
                Some("name"),
                format!("the name `{}` is already used by probe set {j}", p.name),
            ));
        }
    }
    if let Some(w) = &lf.waves {
        if let Some(name) = &w.probes {
            match lf.probes.iter().find(|p| &p.name == name) {
                None => return Err(src.err("waves.probes", format!("no probe set named `{name}`"))),
                Some(p) if p.kind != ProbeKind::Elevation => {
                    return Err(src.err(
                        "waves.probes",
                        format!(
                            "`{name}` is a {} set; wave analysis needs an elevation set",
                            p.kind.name()
                        ),
                    ))
                }
                _ => {}
            }
        } else if !lf.probes.iter().any(|p| p.kind == ProbeKind::Elevation) {
            return Err(src.err(
                "waves",
                "wave analysis needs an elevation probe set (kind: elevation)",
            ));
        }
        if let Some(win) = w.window {
            win.check().map_err(|m| src.err("waves.window", m))?;
        }
    }
    for (i, c) in lf.crests.iter().enumerate() {
        if !c.time.is_finite() {
            return Err(src.item_err(
                "crests",
                i,
                Some("time"),
                format!(
                    "{} is not a time: give a finite time in seconds, `end` or `end - SECONDS`",
                    c.time.describe()
                ),
            ));
        }
        if !(c.x_range[1] > c.x_range[0]) {
            return Err(src.item_err(
                "crests",
                i,
                Some("x_range"),
                "expected [x_from, x_to] with x_to > x_from",
            ));
        }
        if c.profile_count < 2 || c.bed_count < 2 {
            return Err(src.item_err(
                "crests",
                i,
                Some(if c.profile_count < 2 {
                    "profile_count"
                } else {
                    "bed_count"
                }),
                "must be at least 2",
            ));
        }
        for (key, n) in [
            ("profile_count", c.profile_count),
            ("bed_count", c.bed_count),
        ] {
            if n > MAX_PROFILE_POINTS {
                return Err(src.item_err("crests", i, Some(key), profile_count_message(n)));
            }
        }
        if !(c.height_h.is_finite() && c.height_h >= 0.0) {
            return Err(src.item_err(
                "crests",
                i,
                Some("height_h"),
                format!("must be a number >= 0 (in h), got {}", num(c.height_h)),
            ));
        }
        if let Some(s) = c.spacing {
            if !(s.is_finite() && s > 0.0) {
                return Err(src.item_err(
                    "crests",
                    i,
                    Some("spacing"),
                    format!("must be a positive length, got {}", num(s)),
                ));
            }
            let n = spaced_len(c.x_range[0], c.x_range[1], None, Some(s));
            check_count(
                n,
                &format!("the elevation search along x_range (spacing {} m)", num(s)),
            )
            .map_err(|m| src.item_err("crests", i, Some("spacing"), format!("{m}: raise it")))?;
        }
    }
    Ok(())
}

/// Checks, against the case, the sizes that the case's dp decides: the elevation searches
/// along crests' and the report's `x_range` (spacing default dp) and the surface search
/// from the bed to the domain's top in steps of `interp.step_dp` dp. Run before anything is
/// built.
pub fn check_sizes(lf: &LinesFile, case: &ResolvedCase, src: &Source) -> Result<(), CaseError> {
    let dp = case.dp;
    // crests and the report search each position from the bed (z = 0) to the domain's top
    let steps = case.domain.max[1] / (lf.interp.step_dp * dp);
    let searches = !lf.crests.is_empty() || lf.report.is_some();
    if searches && !(steps <= MAX_SEARCH_STEPS) {
        return Err(src.err(
            "interp.step_dp",
            format!(
                "the surface search up to the domain's top in steps of {} dp ({} m) would take {} steps a position, more than {}: raise it",
                lf.interp.step_dp,
                lf.interp.step_dp * dp,
                fmt_count(steps.ceil()),
                fmt_count(MAX_SEARCH_STEPS)
            ),
        ));
    }
    for (i, c) in lf.crests.iter().enumerate() {
        if c.spacing.is_none() {
            let n = spaced_len(c.x_range[0], c.x_range[1], None, Some(dp));
            check_count(
                n,
                &format!("the elevation search along x_range at spacing dp = {dp} m"),
            )
            .map_err(|m| {
                src.item_err(
                    "crests",
                    i,
                    Some("x_range"),
                    format!("{m}: give a `spacing`"),
                )
            })?;
        }
    }
    if let Some(r) = &lf.report {
        let s = r.spacing.unwrap_or(dp);
        let n = spaced_len(r.x_range[0], r.x_range[1], None, Some(s));
        let key = if r.spacing.is_some() {
            "report.spacing"
        } else {
            "report.x_range"
        };
        check_count(
            n,
            &format!(
                "the elevation search along report.x_range (spacing {} m)",
                num(s)
            ),
        )
        .map_err(|m| src.err(key, format!("{m}: give a coarser `spacing`")))?;
    }
    Ok(())
}

/// The most points a probe set (or a crest analysis's profiles, or its bed lines) may hold.
pub const MAX_POINTS: usize = 2_000_000;

/// The most points on one profile under a crest or trough, on one bed line from a crest to
/// the next trough, or on the phase-averaged vertical (`profile_count`, `bed_count`,
/// `phase_average.count`; default 40). A profile spans at most the water depth, a few thousand
/// dp at the finest practical resolution: 10 000 points sample it finer than the kernel can
/// resolve, and the phase average keeps three values per point for every frame of its window.
pub const MAX_PROFILE_POINTS: usize = 10_000;

/// The message for a profile count above [`MAX_PROFILE_POINTS`].
pub fn profile_count_message(n: usize) -> String {
    format!("{n} points on a profile is too many (at most {MAX_PROFILE_POINTS}; the default is 40)")
}

/// The most steps one elevation search may take ((z range) / (step_dp dp)).
pub const MAX_SEARCH_STEPS: f64 = 1e7;

/// How many values [`spaced`] gives for these arguments, computed in f64 without building
/// them: NaN or infinite for a NaN, zero or denormal spacing or an infinite range.
pub fn spaced_len(a: f64, b: f64, count: Option<usize>, spacing: Option<f64>) -> f64 {
    match (count, spacing) {
        (Some(n), _) => n as f64,
        (None, Some(s)) => ((b - a).abs() / s + 1e-6).floor() + 1.0,
        (None, None) => 2.0,
    }
}

/// A number as a message repeats it: as written for ordinary sizes (`0.02`, `16.78`), in
/// exponent form for tiny and huge ones (`5e-324`, `1e300`, not 300 digits), `NaN`, `inf`.
pub fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A count for a message: `1234`, `1e300`, `infinitely many`, `an undefined number of`.
pub fn fmt_count(n: f64) -> String {
    if n.is_nan() {
        "an undefined number of".into()
    } else if n.is_infinite() {
        "infinitely many".into()
    } else if n.abs() < 1e15 {
        format!("{n:.0}")
    } else {
        let s = format!("{n:e}");
        if s.len() > 10 {
            format!("{n:.3e}")
        } else {
            s
        }
    }
}

/// Ok when `n` points (an estimate from [`spaced_len`]) fit [`MAX_POINTS`]; else what is wrong.
pub fn check_count(n: f64, what: &str) -> Result<(), String> {
    if n <= MAX_POINTS as f64 {
        return Ok(());
    }
    Err(format!(
        "{what} would have {} points, more than the {} a set may hold",
        fmt_count(n),
        "2 000 000"
    ))
}

/// Evenly spaced values from `a` to `b`: `count` of them, or as many as fit `spacing`
/// (the last one at `b` when the spacing divides the length to within 1e-6 of a step).
/// Callers check the size with [`spaced_len`] first; beyond [`MAX_POINTS`] (or for a NaN
/// size) this gives no values rather than allocate.
pub fn spaced(a: f64, b: f64, count: Option<usize>, spacing: Option<f64>) -> Vec<f64> {
    let len = spaced_len(a, b, count, spacing);
    if !(len <= MAX_POINTS as f64) {
        return Vec::new();
    }
    let n = len as usize;
    if n <= 1 {
        return vec![a];
    }
    match (count, spacing) {
        (None, Some(s)) => (0..n)
            .map(|i| a + (b - a).signum() * s * i as f64)
            .collect(),
        _ => (0..n)
            .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
            .collect(),
    }
}

/// How to make a set smaller, by the key that sized it.
fn fix_for(key: &str) -> &'static str {
    match key {
        "count" | "counts" => "lower it",
        "spacing" => "raise it (a length in metres)",
        _ => "give a coarser `spacing` or a `count`",
    }
}

/// Expands probe set `index` into points, checking it against the case.
pub fn expand(
    spec: &ProbeSpec,
    index: usize,
    case: &ResolvedCase,
    interp: &InterpSettings,
    src: &Source,
) -> Result<ProbeSet, CaseError> {
    let e = |key: &str, msg: String| src.item_err("probes", index, Some(key), msg);
    let need = |key: &str, v: bool| -> Result<(), CaseError> {
        if v {
            Ok(())
        } else {
            Err(e(key, format!("a {} set needs `{key}`", spec.kind.name())))
        }
    };
    // refuses a set whose size, estimated before anything is built, exceeds MAX_POINTS
    let cap = |key: &str, n: f64, how: String| -> Result<(), CaseError> {
        check_count(n, &format!("the set ({how})"))
            .map_err(|m| e(key, format!("{m}: {}", fix_for(key))))
    };
    let allowed: &[&str] = match spec.kind {
        ProbeKind::Points => &["points"],
        ProbeKind::Line => &["start", "end", "count", "spacing"],
        ProbeKind::Vertical => &["x", "z_range", "count", "spacing"],
        ProbeKind::Elevation => &["x", "x_range", "z_range", "count", "spacing"],
        ProbeKind::Bed => &["x_range", "count", "spacing", "height_h"],
        ProbeKind::Grid => &["min", "max", "spacing", "counts"],
    };
    let given: [(&str, bool); 12] = [
        ("points", spec.points.is_some()),
        ("start", spec.start.is_some()),
        ("end", spec.end.is_some()),
        ("count", spec.count.is_some()),
        ("spacing", spec.spacing.is_some()),
        ("x", spec.x.is_some()),
        ("x_range", spec.x_range.is_some()),
        ("z_range", spec.z_range.is_some()),
        ("height_h", spec.height_h.is_some()),
        ("min", spec.min.is_some()),
        ("max", spec.max.is_some()),
        ("counts", spec.counts.is_some()),
    ];
    for (k, g) in given {
        if g && !allowed.contains(&k) {
            return Err(e(
                k,
                format!(
                    "`{k}` does not apply to a {} set (its keys: {})",
                    spec.kind.name(),
                    allowed.join(", ")
                ),
            ));
        }
    }
    if spec.count.is_some() && spec.spacing.is_some() {
        return Err(e("spacing", "give `count` or `spacing`, not both".into()));
    }
    if let Some(c) = spec.count {
        if c < 1 || (c < 2 && spec.kind == ProbeKind::Line) {
            return Err(e(
                "count",
                format!(
                    "must be at least {}",
                    if spec.kind == ProbeKind::Line { 2 } else { 1 }
                ),
            ));
        }
    }
    if let Some(s) = spec.spacing {
        if !(s.is_finite() && s > 0.0) {
            return Err(e(
                "spacing",
                format!("must be a positive length, got {}", num(s)),
            ));
        }
    }
    let vars = match &spec.variables {
        Some(v) if v.is_empty() => {
            return Err(e("variables", "no variables: give at least one".into()))
        }
        Some(v) => v.clone(),
        None if spec.kind == ProbeKind::Elevation => vec![Variable::Elevation],
        None => vec![Variable::U, Variable::V, Variable::Pressure],
    };
    for (j, v) in vars.iter().enumerate() {
        if (*v == Variable::Elevation) != (spec.kind == ProbeKind::Elevation) {
            let msg = if spec.kind == ProbeKind::Elevation {
                format!("an elevation set records only `eta`, not `{}`", v.name())
            } else {
                format!(
                    "`eta` is recorded by elevation sets (kind: elevation), not by a {} set",
                    spec.kind.name()
                )
            };
            return Err(e("variables", msg));
        }
        if vars[..j].contains(v) {
            return Err(e("variables", format!("`{}` is listed twice", v.name())));
        }
    }
    let dp = case.dp;
    let h = case.derived.h;
    let dom = case.domain;
    let swl = case.still_water_level;
    let wave_h = case.paddle.map_or(0.0, |p| p.wave_height);
    let top = match swl {
        Some(d) => (d + wave_h.max(0.1 * d) + h).min(dom.max[1]),
        None => dom.max[1],
    };
    let inside = |p: [f64; 2]| {
        p[0] >= dom.min[0] && p[0] <= dom.max[0] && p[1] >= dom.min[1] && p[1] <= dom.max[1]
    };
    let domain_txt = format!(
        "x {} to {}, z {} to {} m",
        dom.min[0], dom.max[0], dom.min[1], dom.max[1]
    );
    let mut note = String::new();
    let mut z_top = top;
    let label_x = |x: f64| format!("x={x:.3}");
    let label_z = |z: f64| format!("z={z:.3}");
    let points: Vec<Probe> = match spec.kind {
        ProbeKind::Points => {
            need("points", spec.points.is_some())?;
            let pts = spec.points.as_ref().unwrap();
            if pts.is_empty() {
                return Err(e("points", "no points".into()));
            }
            pts.iter()
                .enumerate()
                .map(|(i, p)| Probe {
                    label: format!("p{i}"),
                    x: p[0],
                    z: p[1],
                })
                .collect()
        }
        ProbeKind::Line => {
            need("start", spec.start.is_some())?;
            need("end", spec.end.is_some())?;
            need("count", spec.count.is_some() || spec.spacing.is_some())
                .map_err(|_| e("count", "a line needs `count` or `spacing`".into()))?;
            let (a, b) = (spec.start.unwrap(), spec.end.unwrap());
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            if len == 0.0 {
                return Err(e("end", "the line has zero length".into()));
            }
            let n = spaced_len(0.0, len, spec.count, spec.spacing);
            match spec.count {
                Some(c) => cap("count", n, format!("count {c}"))?,
                None => cap(
                    "spacing",
                    n,
                    format!(
                        "{} m long, spacing {} m",
                        num(len),
                        num(spec.spacing.unwrap_or(0.0))
                    ),
                )?,
            }
            let s = spaced(0.0, len, spec.count, spec.spacing);
            let horizontal = a[1] == b[1];
            let vertical = a[0] == b[0];
            s.iter()
                .enumerate()
                .map(|(i, &d)| {
                    let (x, z) = (
                        a[0] + (b[0] - a[0]) * d / len,
                        a[1] + (b[1] - a[1]) * d / len,
                    );
                    let label = if horizontal {
                        label_x(x)
                    } else if vertical {
                        label_z(z)
                    } else {
                        format!("p{i}")
                    };
                    Probe { label, x, z }
                })
                .collect()
        }
        ProbeKind::Vertical => {
            need("x", spec.x.is_some())?;
            let xs = spec.x.as_ref().unwrap();
            if xs.is_empty() {
                return Err(e("x", "no positions".into()));
            }
            let [z0, z1] = spec.z_range.unwrap_or([0.0, top]);
            if !(z1 > z0) {
                return Err(e(
                    "z_range",
                    format!(
                        "expected [z_from, z_to] with z_to > z_from, got [{}, {}]",
                        num(z0),
                        num(z1)
                    ),
                ));
            }
            let per = spaced_len(z0, z1, spec.count, spec.spacing.or(Some(dp)));
            let n = per * xs.len() as f64;
            let each = format!("{} per vertical at {} x", fmt_count(per), xs.len());
            match (spec.count, spec.spacing) {
                (Some(_), _) => cap("count", n, each)?,
                (None, Some(_)) => cap("spacing", n, each)?,
                (None, None) => cap("z_range", n, format!("{each}, spacing dp = {dp} m"))?,
            }
            let zs = spaced(z0, z1, spec.count, spec.spacing.or(Some(dp)));
            let multi = xs.len() > 1;
            let mut out = Vec::new();
            for &x in xs {
                for &z in &zs {
                    let label = if multi {
                        format!("x={x:.3},z={z:.3}")
                    } else {
                        label_z(z)
                    };
                    out.push(Probe { label, x, z });
                }
            }
            if z0 < h {
                note = format!("points below the bed's interface + h (z < {h:.4} m) have part of their kernel support in the bed and may read no fluid");
            }
            out
        }
        ProbeKind::Elevation => {
            let xs =
                match (&spec.x, spec.x_range) {
                    (Some(_), Some(_)) => {
                        return Err(e("x_range", "give `x` or `x_range`, not both".into()))
                    }
                    (Some(x), None) => x.clone(),
                    (None, Some([a, b])) => {
                        if !(b > a) {
                            return Err(e(
                                "x_range",
                                format!(
                                    "expected [x_from, x_to] with x_to > x_from, got [{}, {}]",
                                    num(a),
                                    num(b)
                                ),
                            ));
                        }
                        if spec.count.is_none() && spec.spacing.is_none() {
                            return Err(e(
                                "x_range",
                                "an elevation range needs `count` or `spacing`".into(),
                            ));
                        }
                        let n = spaced_len(a, b, spec.count, spec.spacing);
                        match spec.count {
                            Some(c) => cap("count", n, format!("count {c}"))?,
                            None => cap(
                                "spacing",
                                n,
                                format!(
                                    "x_range {} m long, spacing {} m",
                                    num(b - a),
                                    num(spec.spacing.unwrap_or(0.0))
                                ),
                            )?,
                        }
                        spaced(a, b, spec.count, spec.spacing)
                    }
                    (None, None) => return Err(e(
                        "x",
                        "an elevation set needs `x` (a list) or `x_range` with a count or spacing"
                            .into(),
                    )),
                };
            if spec.x.is_some() && (spec.count.is_some() || spec.spacing.is_some()) {
                return Err(e(
                    if spec.count.is_some() {
                        "count"
                    } else {
                        "spacing"
                    },
                    "applies to `x_range`, not to a list of `x`".into(),
                ));
            }
            if xs.is_empty() {
                return Err(e("x", "no positions".into()));
            }
            let [z0, z1] = spec.z_range.unwrap_or([0.0, dom.max[1]]);
            if !(z1 > z0) {
                return Err(e(
                    "z_range",
                    format!(
                        "expected [z_from, z_to] with z_to > z_from, got [{}, {}]",
                        num(z0),
                        num(z1)
                    ),
                ));
            }
            let steps = (z1 - z0) / (interp.step_dp * dp);
            if !(steps <= MAX_SEARCH_STEPS) {
                return Err(e(
                    "z_range",
                    format!(
                        "the surface search from z = {} to {} m in steps of {} dp ({} m) would take {} steps a gauge, more than {}: narrow `z_range` or raise interp.step_dp",
                        num(z0),
                        num(z1),
                        num(interp.step_dp),
                        num(interp.step_dp * dp),
                        fmt_count(steps.ceil()),
                        fmt_count(MAX_SEARCH_STEPS)
                    ),
                ));
            }
            z_top = z1;
            note = format!(
                "eta = z_surface - {}: the surface is where the fluid kernel sum drops below {} walking up from z = {z0} m in steps of {} dp ({} crossing)",
                swl.map_or("0 (no still-water level in the case)".to_string(), |d| format!("{d} m (still water)")),
                interp.surface_threshold,
                interp.step_dp,
                match interp.crossing {
                    flume_core::interp::Crossing::First => "first",
                    flume_core::interp::Crossing::Highest => "highest",
                }
            );
            xs.iter()
                .map(|&x| Probe {
                    label: label_x(x),
                    x,
                    z: z0,
                })
                .collect()
        }
        ProbeKind::Bed => {
            need("x_range", spec.x_range.is_some())?;
            let [a, b] = spec.x_range.unwrap();
            if !(b > a) {
                return Err(e(
                    "x_range",
                    format!(
                        "expected [x_from, x_to] with x_to > x_from, got [{}, {}]",
                        num(a),
                        num(b)
                    ),
                ));
            }
            let hh = spec.height_h.unwrap_or(1.0);
            if !(hh.is_finite() && hh > 0.0) {
                return Err(e("height_h", format!("must be positive, got {}", num(hh))));
            }
            let z = hh * h;
            note = format!("bed line at z = {z:.5} m = the bed's interface (z = 0) + {hh} h, h = {h:.5} m: a probe on the wall itself reads no fluid (docs/physics.md §9.3)");
            let n = spaced_len(a, b, spec.count, spec.spacing.or(Some(dp)));
            match (spec.count, spec.spacing) {
                (Some(c), _) => cap("count", n, format!("count {c}"))?,
                (None, s) => cap(
                    if s.is_some() { "spacing" } else { "x_range" },
                    n,
                    format!(
                        "x_range {} m long, spacing {} m",
                        num(b - a),
                        num(s.unwrap_or(dp))
                    ),
                )?,
            }
            spaced(a, b, spec.count, spec.spacing.or(Some(dp)))
                .into_iter()
                .map(|x| Probe {
                    label: label_x(x),
                    x,
                    z,
                })
                .collect()
        }
        ProbeKind::Grid => {
            need("min", spec.min.is_some())?;
            need("max", spec.max.is_some())?;
            let (lo, hi) = (spec.min.unwrap(), spec.max.unwrap());
            if !(hi[0] > lo[0] && hi[1] > lo[1]) {
                return Err(e(
                    "max",
                    format!(
                        "expected max > min in x and z, got min [{}, {}], max [{}, {}]",
                        num(lo[0]),
                        num(lo[1]),
                        num(hi[0]),
                        num(hi[1])
                    ),
                ));
            }
            let (xs, zs) = match (spec.counts, spec.spacing) {
                (Some(_), Some(_)) => {
                    return Err(e("counts", "give `counts` or `spacing`, not both".into()))
                }
                (Some([nx, nz]), None) => {
                    if nx < 2 || nz < 2 {
                        return Err(e("counts", "at least 2 points each way".into()));
                    }
                    cap(
                        "counts",
                        nx as f64 * nz as f64,
                        format!("counts [{nx}, {nz}]"),
                    )?;
                    (
                        spaced(lo[0], hi[0], Some(nx), None),
                        spaced(lo[1], hi[1], Some(nz), None),
                    )
                }
                (None, Some(s)) => {
                    let nx = spaced_len(lo[0], hi[0], None, Some(s));
                    let nz = spaced_len(lo[1], hi[1], None, Some(s));
                    cap(
                        "spacing",
                        nx * nz,
                        format!(
                            "{} by {} points, spacing {} m",
                            fmt_count(nx),
                            fmt_count(nz),
                            num(s)
                        ),
                    )?;
                    (
                        spaced(lo[0], hi[0], None, Some(s)),
                        spaced(lo[1], hi[1], None, Some(s)),
                    )
                }
                (None, None) => {
                    return Err(e("spacing", "a grid needs `spacing` or `counts`".into()))
                }
            };
            let mut out = Vec::with_capacity(xs.len() * zs.len());
            for &z in &zs {
                for &x in &xs {
                    out.push(Probe {
                        label: format!("p{}", out.len()),
                        x,
                        z,
                    });
                }
            }
            out
        }
    };
    if points.len() > MAX_POINTS {
        // the points list itself (kind: points), which the file holds
        return Err(e(
            "points",
            format!(
                "{} points is too many (at most 2 000 000 a set)",
                points.len()
            ),
        ));
    }
    for p in &points {
        if !(p.x.is_finite() && p.z.is_finite() && inside([p.x, p.z])) {
            let key = match spec.kind {
                ProbeKind::Points => "points",
                ProbeKind::Line => "end",
                ProbeKind::Vertical => {
                    if inside([p.x, dom.min[1]]) {
                        "z_range"
                    } else {
                        "x"
                    }
                }
                ProbeKind::Elevation => {
                    if spec.x.is_some() {
                        "x"
                    } else {
                        "x_range"
                    }
                }
                ProbeKind::Bed => "x_range",
                ProbeKind::Grid => "max",
            };
            return Err(e(
                key,
                format!(
                    "probe point ({}, {}) is outside the case's domain ({domain_txt})",
                    num(p.x),
                    num(p.z)
                ),
            ));
        }
    }
    Ok(ProbeSet {
        name: spec.name.clone(),
        kind: spec.kind,
        vars,
        points,
        z_top,
        note,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use flume_core::case::BoxSpec;

    fn parse(text: &str) -> Result<LinesFile, CaseError> {
        let file = Path::new("lines.yaml");
        let lf: LinesFile = flume_core::case::parse_yaml(file, text)?;
        validate(&lf, &Source { file, text })?;
        Ok(lf)
    }

    fn expand_all(text: &str) -> Result<Vec<ProbeSet>, CaseError> {
        let lf = parse(text)?;
        let case = crate::testutil::case(
            0.02,
            1.4,
            BoxSpec {
                min: [-0.5, -0.5],
                max: [12.0, 2.0],
            },
        );
        let src = Source {
            file: Path::new("lines.yaml"),
            text,
        };
        lf.probes
            .iter()
            .enumerate()
            .map(|(i, p)| expand(p, i, &case, &lf.interp, &src))
            .collect()
    }

    #[test]
    fn unknown_keys_name_line_field_and_the_nearest_key() {
        let e =
            parse("probes:\n  - name: a\n    kind: points\n    pionts: [[1, 1]]\n").unwrap_err();
        assert_eq!(e.line, Some(4), "{e}");
        let m = e.to_string();
        assert!(m.starts_with("lines.yaml:4"), "{m}");
        assert!(m.contains("did you mean `points`?"), "{m}");
        let e = parse("tims: {from: 1}\nprobes: []\n").unwrap_err();
        assert_eq!(e.line, Some(1));
        assert!(e.to_string().contains("did you mean `times`?"), "{e}");
        // a bad kind names the valid ones
        let e = parse("probes:\n  - name: a\n    kind: pointz\n").unwrap_err();
        assert_eq!(e.line, Some(3), "{e}");
        assert!(e.message.contains("points"), "{e}");
        // a wrong type
        let e = parse("probes:\n  - name: a\n    kind: line\n    count: many\n").unwrap_err();
        assert_eq!(e.line, Some(4), "{e}");
        assert!(parse("").unwrap_err().message.contains("empty"));
    }

    #[test]
    fn semantic_errors_point_at_their_own_probe_set() {
        let text = "probes:\n  - {name: a, kind: elevation, x: [1, 2]}\n  - name: b\n    kind: line\n    start: [1, 0.5]\n    end: [30, 0.5]\n    count: 5\n";
        let e = expand_all(text).unwrap_err();
        assert_eq!(e.line, Some(6), "{e}");
        assert_eq!(e.field, "probes[1].end");
        assert!(e.message.contains("outside the case's domain"), "{e}");
        let e = expand_all(
            "probes:\n  - name: a\n    kind: line\n    start: [1, 0.5]\n    end: [3, 0.5]\n",
        )
        .unwrap_err();
        assert!(e.message.contains("`count` or `spacing`"), "{e}");
        let e = expand_all(
            "probes:\n  - name: a\n    kind: points\n    points: [[1, 1]]\n    count: 3\n",
        )
        .unwrap_err();
        assert_eq!(e.line, Some(5));
        assert!(e.message.contains("does not apply to a points set"), "{e}");
        let e = expand_all(
            "probes:\n  - {name: a, kind: points, points: [[1, 1]], variables: [eta]}\n",
        )
        .unwrap_err();
        assert!(e.message.contains("elevation sets"), "{e}");
        let e = parse("probes:\n  - {name: a, kind: points, points: [[1, 1]]}\n  - {name: a, kind: points, points: [[1, 1]]}\n").unwrap_err();
        assert_eq!(e.line, Some(3));
        let e =
            parse("probes:\n  - {name: a, kind: points, points: [[1, 1]]}\nwaves: {probes: a}\n")
                .unwrap_err();
        assert!(e.message.contains("needs an elevation set"), "{e}");
        let e = parse(
            "times: {from: 3, list: [1]}\nprobes:\n  - {name: a, kind: points, points: [[1, 1]]}\n",
        )
        .unwrap_err();
        assert_eq!(e.line, Some(1));
        let e = parse(
            "csv: {separator: '|'}\nprobes:\n  - {name: a, kind: points, points: [[1, 1]]}\n",
        )
        .unwrap_err();
        assert!(e.message.contains("`,`, `;` or tab"));
    }

    #[test]
    fn expansion_of_each_kind() {
        let text = "probes:
  - {name: g, kind: elevation, x_range: [1, 10], spacing: 1}
  - {name: v, kind: vertical, x: [2.56], z_range: [0.1, 1.5], count: 15}
  - {name: b, kind: bed, x_range: [2.56, 3.84], spacing: 0.04}
  - {name: l, kind: line, start: [1, 0.2], end: [1, 1.2], spacing: 0.1}
  - {name: m, kind: grid, min: [1, 0.1], max: [2, 0.5], counts: [11, 5]}
";
        let sets = expand_all(text).unwrap();
        assert_eq!(sets[0].points.len(), 10);
        assert_eq!(sets[0].points[9].label, "x=10.000");
        assert_eq!(sets[0].vars, vec![Variable::Elevation]);
        assert_eq!(sets[1].points.len(), 15);
        assert!((sets[1].points[14].z - 1.5).abs() < 1e-12 && sets[1].points[0].label == "z=0.100");
        assert_eq!(
            sets[1].vars,
            vec![Variable::U, Variable::V, Variable::Pressure]
        );
        let h = 1.2 * 2f64.sqrt() * 0.02;
        assert_eq!(sets[2].points.len(), 33);
        assert!(sets[2].points.iter().all(|p| (p.z - h).abs() < 1e-12));
        assert!(sets[2].note.contains("interface"));
        assert_eq!(sets[3].points.len(), 11);
        assert!((sets[3].points[10].z - 1.2).abs() < 1e-12);
        assert_eq!(sets[4].points.len(), 55);
    }

    #[test]
    fn the_sample_lines_file_fits_the_papers_flume() {
        let text = include_str!("../../../cases/lines.yaml");
        let lf = parse(text).unwrap();
        let mut case = crate::testutil::case(
            0.02,
            1.4,
            BoxSpec {
                min: [-0.6, -0.2],
                max: [28.2, 2.4],
            },
        );
        case.still_water_level = Some(1.4);
        let src = Source {
            file: Path::new("cases/lines.yaml"),
            text,
        };
        let sets: Vec<ProbeSet> = lf
            .probes
            .iter()
            .enumerate()
            .map(|(i, p)| expand(p, i, &case, &lf.interp, &src).unwrap())
            .collect();
        assert_eq!(sets[0].points.len(), 10);
        assert_eq!(sets[1].points.len(), 501);
        assert_eq!(sets[2].points.len(), 81);
        assert_eq!(sets[3].points.len(), 65);
        assert!((sets[3].points[0].z - case.derived.h).abs() < 1e-12);
        // relative to the run's end: 16.78 s of the paper's 17 s run, 1.78 s of a 2 s run
        assert_eq!(lf.crests[0].time, TimeRef::FromEnd(0.22));
        assert!((lf.crests[0].time.resolve(17.0) - 16.78).abs() < 1e-12);
        assert!((lf.crests[0].time.resolve(2.0) - 1.78).abs() < 1e-12);
        assert_eq!(
            lf.waves.as_ref().and_then(|w| w.window),
            Some(WindowSpec::Range([TimeRef::At(8.0), TimeRef::FromEnd(0.0)]))
        );
        assert_eq!(
            lf.waves
                .as_ref()
                .and_then(|w| w.window)
                .unwrap()
                .range(17.0),
            Some([8.0, 17.0])
        );
        // the report section: the paper's snapshot, its Table 1, gauges that exist
        validate(&lf, &src).unwrap();
        let r = lf.report.as_ref().expect("a report section");
        assert_eq!(r.time, TimeRef::FromEnd(0.22));
        assert_eq!(r.paper.as_ref().unwrap().crests, [2.56, 5.18, 7.98]);
        assert_eq!(r.paper.as_ref().unwrap().troughs, [3.84, 6.64, 9.30]);
        let g = sets
            .iter()
            .find(|s| Some(&s.name) == r.gauges.as_ref())
            .unwrap();
        assert_eq!(g.kind, ProbeKind::Elevation);
        assert_eq!(r.reflection_x, Some(11.0));
        assert_eq!(r.phase_average.as_ref().map(|p| p.x), Some(5.0));
    }

    #[test]
    fn report_section_errors_name_their_field() {
        let base = "probes:\n  - {name: g, kind: elevation, x: [1.0]}\n";
        for (extra, line, field) in [
            ("report: {time: 1, x_range: [3, 1]}\n", 3, "report.x_range"),
            (
                "report:\n  time: 1\n  x_range: [0, 1]\n  spacing_h: 1\n",
                6,
                "report.spacing_h",
            ),
            (
                "report:\n  time: 1\n  x_range: [0, 1]\n  modes: 2\n",
                6,
                "report.modes",
            ),
        ] {
            let e = parse(&format!("{base}{extra}")).unwrap_err();
            assert_eq!(e.field, field, "{e}");
            assert_eq!(e.line, Some(line), "{e}");
        }
        let e = parse(&format!(
            "{base}report: {{time: 1, x_range: [0, 1], tme: 2}}\n"
        ))
        .unwrap_err();
        assert!(e.to_string().contains("tme"), "{e}");
    }

    #[test]
    fn hostile_sizes_are_refused_from_the_estimate_before_building() {
        // (probe set, field, what the message says): each would ask for terabytes if built
        let cases = [
            (
                "{name: a, kind: line, start: [1, 0.5], end: [3, 0.5], count: 1000000000000}",
                "count",
                "would have 1000000000000 points",
            ),
            (
                "{name: a, kind: line, start: [1, 0.5], end: [3, 0.5], count: 18446744073709551615}",
                "count",
                "would have 1.845e19 points",
            ),
            (
                "{name: a, kind: line, start: [1, 0.5], end: [3, 0.5], spacing: 5e-324}",
                "spacing",
                "would have infinitely many points",
            ),
            (
                "{name: a, kind: vertical, x: [1, 2], count: 1000000000000}",
                "count",
                "would have 2000000000000 points",
            ),
            (
                "{name: a, kind: vertical, x: [1, 2, 3], z_range: [0, 1.5], spacing: 1e-6}",
                "spacing",
                "would have 4500003 points",
            ),
            (
                "{name: a, kind: elevation, x_range: [1, 10], spacing: 1e-300}",
                "spacing",
                "would have 9e300 points",
            ),
            (
                "{name: a, kind: elevation, x_range: [1, 10], count: 1000000000000}",
                "count",
                "1000000000000 points",
            ),
            (
                "{name: a, kind: bed, x_range: [1, 10], spacing: 1e-9}",
                "spacing",
                "would have 9000000001 points",
            ),
            (
                "{name: a, kind: grid, min: [1, 0.1], max: [4, 1.5], counts: [1000000000000, 1000000000000]}",
                "counts",
                "would have 1e24 points",
            ),
            (
                "{name: a, kind: grid, min: [1, 0.1], max: [4, 1.5], spacing: 0.0001}",
                "spacing",
                "would have 420044001 points",
            ),
        ];
        for (set, key, want) in cases {
            let text = format!("probes:\n  - {set}\n");
            let t0 = std::time::Instant::now();
            let e = expand_all(&text).unwrap_err();
            assert!(t0.elapsed().as_secs_f64() < 5.0, "{set}: slow");
            assert_eq!(e.field, format!("probes[0].{key}"), "{e}");
            assert_eq!(e.line, Some(2), "{e}");
            assert!(e.message.contains(want), "{set}: {e}");
            assert!(
                e.message.contains("more than the 2 000 000 a set may hold"),
                "{e}"
            );
        }
        // spacings that are not lengths
        for sp in ["0", "-1", ".nan", ".inf", "-.inf"] {
            let text =
                format!("probes:\n  - {{name: a, kind: bed, x_range: [1, 2], spacing: {sp}}}\n");
            let e = expand_all(&text).unwrap_err();
            assert_eq!(e.field, "probes[0].spacing", "{e}");
            assert!(e.message.contains("must be a positive length"), "{e}");
        }
        // a spacing longer than the range: one point, as before
        let sets =
            expand_all("probes:\n  - {name: a, kind: bed, x_range: [1, 2], spacing: 1e300}\n")
                .unwrap();
        assert_eq!(sets[0].points.len(), 1);
        // an elevation search to z = 1e300: refused, not searched for ever
        let e =
            expand_all("probes:\n  - {name: a, kind: elevation, x: [1], z_range: [0, 1e300]}\n")
                .unwrap_err();
        assert_eq!(e.field, "probes[0].z_range", "{e}");
        assert!(e.message.contains("would take 2e302 steps a gauge"), "{e}");
        // the estimate is the count spaced() builds
        for (a, b, c, sp) in [
            (0.0, 1.0, None, Some(0.1)),
            (0.0, 1.0, None, Some(0.3)),
            (2.0, 1.0, Some(7), None),
        ] {
            assert_eq!(spaced_len(a, b, c, sp), spaced(a, b, c, sp).len() as f64);
        }
        assert!(spaced(0.0, 1.0, None, Some(5e-324)).is_empty());
        assert!(spaced(0.0, 1.0, Some(usize::MAX), None).is_empty());
    }

    #[test]
    fn crest_and_report_sizes_are_capped() {
        let base = "probes:\n  - {name: g, kind: elevation, x: [1.0]}\n";
        for (extra, field, want) in [
            (
                "crests:\n  - {time: 1, x_range: [1, 2], profile_count: 1000000000000}\n",
                "crests[0].profile_count",
                "1000000000000 points on a profile is too many (at most 10000",
            ),
            (
                "crests:\n  - {time: 1, x_range: [1, 2], bed_count: 18446744073709551615}\n",
                "crests[0].bed_count",
                "too many",
            ),
            (
                "crests:\n  - {time: 1, x_range: [1, 2], spacing: 5e-324}\n",
                "crests[0].spacing",
                "would have infinitely many points",
            ),
            (
                "crests:\n  - {time: 1, x_range: [1, 2], spacing: .inf}\n",
                "crests[0].spacing",
                "must be a positive length",
            ),
            (
                "crests:\n  - {time: .nan, x_range: [1, 2]}\n",
                "crests[0].time",
                "NaN is not a time",
            ),
            (
                "report: {time: 1, x_range: [1, 2], spacing: 1e-300}\n",
                "report.spacing",
                "would have 1.000e300 points",
            ),
            (
                "report: {time: 1, x_range: [1, 2], profile_count: 1000000000000}\n",
                "report.profile_count",
                "too many",
            ),
            (
                "report: {time: 1, x_range: [1, 2], phase_average: {x: 5, count: 1000000000000}}\n",
                "report.phase_average.count",
                "too many",
            ),
            (
                "report: {time: .inf, x_range: [1, 2]}\n",
                "report.time",
                "inf is not a time",
            ),
        ] {
            let e = parse(&format!("{base}{extra}")).unwrap_err();
            assert_eq!(e.field, field, "{e}");
            assert!(e.line.is_some(), "{e}");
            assert!(e.message.contains(want), "{extra}: {e}");
        }
        // against the case: a crest search along 1e300 m at spacing dp
        let text = format!("{base}crests:\n  - {{time: 1, x_range: [0, 1e300]}}\n");
        let lf = parse(&text).unwrap();
        let case = crate::testutil::case(
            0.02,
            1.4,
            BoxSpec {
                min: [-0.5, -0.5],
                max: [12.0, 2.0],
            },
        );
        let src = Source {
            file: Path::new("lines.yaml"),
            text: &text,
        };
        let e = check_sizes(&lf, &case, &src).unwrap_err();
        assert_eq!(e.field, "crests[0].x_range", "{e}");
        assert!(e.message.contains("would have 5e301 points"), "{e}");
        let ok = format!("{base}crests:\n  - {{time: 1, x_range: [0, 10]}}\n");
        check_sizes(&parse(&ok).unwrap(), &case, &src).unwrap();
    }

    #[test]
    fn empty_and_non_finite_times_are_refused_where_they_are_written() {
        let probe = "probes:\n  - {name: g, kind: elevation, x: [1.0]}\n";
        for (times, field, want) in [
            (
                "times: {list: []}\n",
                "times.list",
                "an empty list selects no output time",
            ),
            ("times: {nearest: []}\n", "times.nearest", "an empty list"),
            (
                "times: {list: [1, .nan]}\n",
                "times.list",
                "item 1 is NaN, not a time",
            ),
            (
                "times: {nearest: [.inf]}\n",
                "times.nearest",
                "item 0 is inf, not a time",
            ),
            ("times: {from: .nan}\n", "times.from", "NaN is not a time"),
            ("times: {to: -.inf}\n", "times.to", "-inf is not a time"),
        ] {
            let e = parse(&format!("{times}{probe}")).unwrap_err();
            assert_eq!((e.field.as_str(), e.line), (field, Some(1)), "{e}");
            assert!(e.message.contains(want), "{e}");
        }
    }

    #[test]
    fn times_relative_to_the_end_and_steady_windows_parse_and_resolve() {
        for (text, want) in [
            ("16.78", TimeRef::At(16.78)),
            ("3", TimeRef::At(3.0)),
            ("end", TimeRef::FromEnd(0.0)),
            ("end - 0.22", TimeRef::FromEnd(0.22)),
            ("end-9", TimeRef::FromEnd(9.0)),
            ("  end -  1e-1 ", TimeRef::FromEnd(0.1)),
        ] {
            assert_eq!(TimeRef::parse(text), Ok(want), "{text}");
        }
        assert_eq!(TimeRef::FromEnd(0.22).resolve(17.0), 17.0 - 0.22);
        assert_eq!(TimeRef::At(3.0).resolve(17.0), 3.0);
        assert_eq!(TimeRef::FromEnd(0.22).describe(), "end - 0.22");
        assert_eq!(TimeRef::FromEnd(0.0).describe(), "end");
        for bad in [
            "soon",
            "end + 1",
            "end - -1",
            "end * 2",
            "start",
            "end - .inf",
        ] {
            assert!(TimeRef::parse(bad).is_err(), "{bad}");
        }
        assert!(TimeRef::parse("end + 1")
            .unwrap_err()
            .contains("after the run's end"));
        // in the file: numbers, `end - X` and `steady`, with the error at the field's line
        let text = "probes:
  - {name: g, kind: elevation, x: [1.0]}
waves: {probes: g, window: steady}
crests:
  - {time: end - 0.5, x_range: [0.5, 2]}
  - {time: 4, x_range: [0.5, 2]}
report:
  time: end
  x_range: [0.5, 2]
  window: [2, end - 1]
  phase_average: {x: 1, window: steady}
";
        let lf = parse(text).unwrap();
        assert_eq!(lf.waves.unwrap().window, Some(WindowSpec::Steady));
        assert_eq!(lf.crests[0].time, TimeRef::FromEnd(0.5));
        assert_eq!(lf.crests[1].time, 4.0);
        let r = lf.report.unwrap();
        assert_eq!(r.time, TimeRef::FromEnd(0.0));
        assert_eq!(r.window.unwrap().range(10.0), Some([2.0, 9.0]));
        assert_eq!(r.window.unwrap().describe(), "[2, end - 1]");
        assert_eq!(r.phase_average.unwrap().window, Some(WindowSpec::Steady));
        assert_eq!(WindowSpec::Steady.range(10.0), None);
        let base = "probes:\n  - {name: g, kind: elevation, x: [1.0]}\n";
        for (extra, line, field, want) in [
            (
                "crests:\n  - {time: later, x_range: [1, 2]}\n",
                4,
                "crests[0].time",
                "`end - SECONDS`",
            ),
            (
                "waves:\n  probes: g\n  window: stedy\n",
                5,
                "waves.window",
                "expected `steady`",
            ),
            (
                "waves:\n  probes: g\n  window: [end, end - 2]\n",
                5,
                "waves.window",
                "t_to > t_from",
            ),
            (
                "waves:\n  probes: g\n  window: [3, 1]\n",
                5,
                "waves.window",
                "t_to > t_from",
            ),
            (
                "report:\n  time: end + 2\n  x_range: [1, 2]\n",
                4,
                "report.time",
                "after the run's end",
            ),
        ] {
            let e = parse(&format!("{base}{extra}")).unwrap_err();
            assert_eq!(e.field, field, "{e}");
            assert_eq!(e.line, Some(line), "{e}");
            assert!(e.message.contains(want), "{extra}: {e}");
        }
    }

    #[test]
    fn the_shipped_probes_files_parse() {
        for text in [
            include_str!("../../../cases/dam_break_lines.yaml"),
            include_str!("../../../cases/still_tank_lines.yaml"),
        ] {
            let lf = parse(text).unwrap();
            assert!(!lf.probes.is_empty());
            assert!(lf.report.is_none(), "no paddle in these cases: no report");
        }
    }

    #[test]
    fn spacing_includes_the_end_when_it_divides() {
        assert_eq!(spaced(0.0, 1.0, None, Some(0.1)).len(), 11);
        assert_eq!(spaced(0.0, 1.0, None, Some(0.3)).len(), 4);
        assert_eq!(spaced(0.0, 1.0, Some(3), None), vec![0.0, 0.5, 1.0]);
    }
}
