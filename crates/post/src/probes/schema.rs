//! The probes file's schema: the keys of `lines.yaml` and the probe sets they expand to.
//!
//! A key left out of an `Option` field reads as `None` (serde's own rule for `Option`, without
//! `#[serde(default)]`; a field with `deserialize_with` would need the attribute again).

use super::*;
use flume_core::case::CaseError;
use flume_core::interp::InterpSettings;
use flume_core::locate::item_key_line;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Which zero crossings delimit a wave.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ZeroCrossing {
    /// Zero down-crossing (a wave is a crest followed by a trough).
    #[default]
    Down,
    /// Zero up-crossing.
    Up,
}

/// Parses a separator as the probes file or `--separator` gives it: `,`, `;`, or a tab (a tab
/// character, `\t` or `tab`).
pub fn parse_separator(s: &str) -> Result<u8, BadSeparator> {
    match s {
        "," => Ok(b','),
        ";" => Ok(b';'),
        "\t" | "\\t" | "tab" | "TAB" => Ok(b'\t'),
        _ => Err(BadSeparator(s.to_string())),
    }
}

/// A CSV separator (given) other than `,`, `;` or a tab.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("expected `,`, `;` or tab (`\\t` or `tab`), got `{0}`")]
pub struct BadSeparator(pub String);

/// A time [`TimeRef::parse`] refuses; each names the text given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BadTime {
    /// Neither a number nor `end` nor `end - SECONDS`.
    #[error("expected a time: seconds (`16.78`), `end` (the run's last output time) or `end - SECONDS` (`end - 0.22`), got `{0}`")]
    NotATime(String),
    /// `end + SECONDS`.
    #[error("`{0}` is after the run's end: give `end` or `end - SECONDS`")]
    AfterEnd(String),
    /// `end - X` with X negative or not finite.
    #[error("`{text}`: the offset before the end must be a finite number of seconds >= 0, got {}", num(*offset))]
    BadOffset {
        /// The time as given.
        text: String,
        /// X [s].
        offset: f64,
    },
}

/// A window [`WindowSpec::check`] refuses (as written in the file).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum BadWindow {
    /// An end not finite.
    #[error("expected finite times, got {0}")]
    NotFinite(String),
    /// The ends out of order.
    #[error("expected [t_from, t_to] with t_to > t_from, got {0}")]
    NotOrdered(String),
}

/// The whole probes file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinesFile {
    /// Case directory, relative to the probes file's directory (default: the case gencase
    /// last wrote from the current directory).
    pub case: Option<PathBuf>,
    /// Output directory, relative to the probes file's directory (default `<case>/post`).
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
    pub waves: Option<WavesSpec>,
    /// Crests, troughs and the profiles under them at chosen times.
    #[serde(default)]
    pub crests: Vec<CrestSpec>,
    /// The paper-reproduction report ([`crate::report`]).
    pub report: Option<ReportSpec>,
    /// The analysis of the loads on bodies (`gauges/forces.csv`, `gauges/bodies.csv` and the
    /// face sets' pressure integrals); without it the loads are analysed with the defaults
    /// wherever the run has them.
    pub loads: Option<LoadsSpec>,
    /// The run-up on a plane slope, each frame's shoreline and the maximum against Synolakis'
    /// law (`runup: {}` for a flume's beach; docs/physics.md §9.10).
    pub runup: Option<RunupSpec>,
}

/// `loads:`: how the load time series are analysed (docs/programs.md, post's loads).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LoadsSpec {
    /// `[t_from, t_to]` (seconds, `end` or `end - SECONDS`) of the analysis; default the
    /// whole record.
    pub window: Option<WindowSpec>,
    /// Width [s] of the centred moving average applied before the waves are found (default 0:
    /// the raw signal). The solver's loads carry the pressure noise of weakly compressible SPH
    /// at the sound's period; a width of a few times that removes it.
    pub smooth: Option<f64>,
}

fn yes() -> bool {
    true
}

/// Which output times to use. Without keys: every frame.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TimesSpec {
    /// First time of a range: seconds, `end` or `end - SECONDS` ([`TimeRef`]).
    pub from: Option<TimeRef>,
    /// Last time of a range: seconds, `end` or `end - SECONDS`.
    pub to: Option<TimeRef>,
    /// Every n-th frame of the range.
    pub every: Option<usize>,
    /// Exactly these output times [s]; a time that is not an output time is an error.
    pub list: Option<Vec<f64>>,
    /// The output time nearest to each of these [s].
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
    pub fn parse(text: &str) -> Result<Self, BadTime> {
        let t = text.trim();
        let bad = || BadTime::NotATime(text.to_string());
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
                return Err(BadTime::AfterEnd(text.to_string()));
            }
            return Err(bad());
        }
        let Some(d) = rest.strip_prefix('-') else {
            return Err(bad());
        };
        match d.trim().parse::<f64>() {
            Ok(v) if v.is_finite() && v >= 0.0 => Ok(Self::FromEnd(v)),
            Ok(v) => Err(BadTime::BadOffset {
                text: text.to_string(),
                offset: v,
            }),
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
    pub fn check(self) -> Result<(), BadWindow> {
        let Self::Range([a, b]) = self else {
            return Ok(());
        };
        if !(a.is_finite() && b.is_finite()) {
            return Err(BadWindow::NotFinite(self.describe()));
        }
        let ordered = match (a, b) {
            (TimeRef::At(x), TimeRef::At(y)) => y > x,
            (TimeRef::FromEnd(x), TimeRef::FromEnd(y)) => y < x,
            _ => true,
        };
        if !ordered {
            return Err(BadWindow::NotOrdered(self.describe()));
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
#[serde(default, deny_unknown_fields)]
pub struct CsvSpec {
    /// Field separator: `,` (default) or `;` (as DualSPHysics writes).
    pub separator: String,
    /// Long format: one row per time and point (time, point, x, z, variables...).
    pub long: bool,
}

impl Default for CsvSpec {
    fn default() -> Self {
        Self {
            separator: ",".into(),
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
    /// Pressure sensors on a face of a named body: `count` (or `spacing`) sensors at the
    /// middles of equal segments from `start` to `end`, both relative to the body's centre;
    /// post integrates their pressure over the face.
    Face,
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
            Self::Face => "face",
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
    pub variables: Option<Vec<Variable>>,
    /// Points `[x, z]` [m] (points).
    pub points: Option<Vec<[f64; 2]>>,
    /// Start `[x, z]` [m] (line).
    pub start: Option<[f64; 2]>,
    /// End `[x, z]` [m] (line).
    pub end: Option<[f64; 2]>,
    /// Number of points along a line (at least 2).
    pub count: Option<usize>,
    /// Distance between points [m] (line, vertical, bed, elevation along `x_range`, grid).
    pub spacing: Option<f64>,
    /// Positions x [m] (vertical, elevation).
    pub x: Option<Vec<f64>>,
    /// `[x_from, x_to]` [m] (bed, elevation).
    pub x_range: Option<[f64; 2]>,
    /// `[z_from, z_to]` [m]: a vertical line's extent, or an elevation gauge's search range
    /// (default from the bed, z = 0, to above the surface).
    pub z_range: Option<[f64; 2]>,
    /// Height of a bed line above the bed's interface, or of a face set's sensors out of the
    /// body's face into the water, in units of h (default 1).
    pub height_h: Option<f64>,
    /// Lower-left corner `[x, z]` [m] (grid).
    pub min: Option<[f64; 2]>,
    /// Upper-right corner `[x, z]` [m] (grid).
    pub max: Option<[f64; 2]>,
    /// Points along x and z (grid, instead of a spacing).
    pub counts: Option<[usize; 2]>,
    /// A named body of the case (face; points): the positions are relative to its centre
    /// (`case.yaml`'s `centre`, where gencase put it).
    pub body: Option<String>,
}

/// Wave height and period by zero crossing at elevation gauges.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WavesSpec {
    /// The elevation set to analyse (default: every elevation set).
    pub probes: Option<String>,
    /// `[t_from, t_to]` (seconds, `end` or `end - SECONDS`) or `steady` (each gauge's
    /// steady window, [`WindowSpec`]); default all selected times.
    pub window: Option<WindowSpec>,
    /// `down` (zero down-crossing, default) or `up`.
    pub crossing: ZeroCrossing,
    /// Incident and reflected irregular waves from three of the set's gauges (Mansard & Funke
    /// 1980, [`crate::reflection_irregular`]).
    pub reflection: Option<ThreeGaugeSpec>,
}

/// `waves.reflection`: three gauges of the analysed elevation set and the frequency band.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThreeGaugeSpec {
    /// The gauges' x [m], each a point of the analysed set.
    pub x: [f64; 3],
    /// `[f_lo, f_hi]` [Hz]; default 0.5 to 1.5 times the peak frequency of the first gauge's
    /// spectrum (short of 2 f_p, where the second-order bound waves, which do not follow the
    /// linear dispersion relation the split assumes, would count as reflected).
    pub band: Option<[f64; 2]>,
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
