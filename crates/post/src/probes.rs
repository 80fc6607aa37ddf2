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
//!   - {name: pts, kind: points, points: [[2, 1.0], [4, 1.2]], variables: [u, v, pressure]}
//!   - {name: field, kind: grid, min: [1, 0.1], max: [4, 1.5], spacing: 0.05}
//! waves: {probes: gauges, window: [10, 17]}
//! crests: [{time: 16.78, x_range: [0.5, 10.5]}]
//! report: {time: 16.78, x_range: [0.5, 10.5], gauges: gauges, reflection_x: 11}
//! ```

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
    /// Interpolation settings (SPEC.md section 5).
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
    /// First time of a range [s].
    #[serde(default)]
    pub from: Option<f64>,
    /// Last time of a range [s].
    #[serde(default)]
    pub to: Option<f64>,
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
    /// Vertical velocity [m/s].
    #[serde(alias = "w")]
    V,
    /// Gauge pressure [Pa].
    #[serde(alias = "p")]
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
            Self::V => "v",
            Self::Pressure => "pressure",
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
    /// Variables to record (default `[eta]` for elevation sets, `[u, v, pressure]` otherwise).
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
    /// `[t_from, t_to]` [s] (default: all selected times).
    #[serde(default)]
    pub window: Option<[f64; 2]>,
    /// `down` (zero down-crossing, default) or `up`.
    #[serde(default)]
    pub crossing: crate::analysis::ZeroCrossing,
}

/// Crests and troughs along the flume at one time, and the profiles under them.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CrestSpec {
    /// Time [s]; the nearest output time is used.
    pub time: f64,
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
    if lf.csv.separator != "," && lf.csv.separator != ";" {
        return Err(src.err(
            "csv.separator",
            format!("expected `,` or `;`, got `{}`", lf.csv.separator),
        ));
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
    if let (Some(a), Some(b)) = (t.from, t.to) {
        if b < a {
            return Err(src.err(
                "times.to",
                format!("the range ends ({b} s) before it starts ({a} s)"),
            ));
        }
    }
    if t.every == Some(0) {
        return Err(src.err("times.every", "must be at least 1"));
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
        if let Some([a, b]) = w.window {
            if !(b > a) {
                return Err(src.err(
                    "waves.window",
                    format!("expected [t_from, t_to] with t_to > t_from, got [{a}, {b}]"),
                ));
            }
        }
    }
    for (i, c) in lf.crests.iter().enumerate() {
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
        if let Some(s) = c.spacing {
            if !(s > 0.0) {
                return Err(src.item_err("crests", i, Some("spacing"), "must be positive"));
            }
        }
    }
    Ok(())
}

/// Evenly spaced values from `a` to `b`: `count` of them, or as many as fit `spacing`
/// (the last one at `b` when the spacing divides the length to within 1e-6 of a step).
pub fn spaced(a: f64, b: f64, count: Option<usize>, spacing: Option<f64>) -> Vec<f64> {
    let n = match (count, spacing) {
        (Some(n), _) => n,
        (None, Some(s)) => ((b - a).abs() / s + 1e-6).floor() as usize + 1,
        (None, None) => 2,
    };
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
            return Err(e("spacing", format!("must be a positive length, got {s}")));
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
                    format!("expected [z_from, z_to] with z_to > z_from, got [{z0}, {z1}]"),
                ));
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
            let xs = match (&spec.x, spec.x_range) {
                (Some(_), Some(_)) => {
                    return Err(e("x_range", "give `x` or `x_range`, not both".into()))
                }
                (Some(x), None) => x.clone(),
                (None, Some([a, b])) => {
                    if !(b > a) {
                        return Err(e(
                            "x_range",
                            format!("expected [x_from, x_to] with x_to > x_from, got [{a}, {b}]"),
                        ));
                    }
                    if spec.count.is_none() && spec.spacing.is_none() {
                        return Err(e(
                            "x_range",
                            "an elevation range needs `count` or `spacing`".into(),
                        ));
                    }
                    spaced(a, b, spec.count, spec.spacing)
                }
                (None, None) => {
                    return Err(e(
                        "x",
                        "an elevation set needs `x` (a list) or `x_range` with a count or spacing"
                            .into(),
                    ))
                }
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
                    format!("expected [z_from, z_to] with z_to > z_from, got [{z0}, {z1}]"),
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
                    format!("expected [x_from, x_to] with x_to > x_from, got [{a}, {b}]"),
                ));
            }
            let hh = spec.height_h.unwrap_or(1.0);
            if !(hh.is_finite() && hh > 0.0) {
                return Err(e("height_h", format!("must be positive, got {hh}")));
            }
            let z = hh * h;
            note = format!("bed line at z = {z:.5} m = the bed's interface (z = 0) + {hh} h, h = {h:.5} m: a probe on the wall itself reads no fluid (SPEC.md 5)");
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
                    format!("expected max > min in x and z, got min {lo:?}, max {hi:?}"),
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
                    (
                        spaced(lo[0], hi[0], Some(nx), None),
                        spaced(lo[1], hi[1], Some(nz), None),
                    )
                }
                (None, Some(s)) => (
                    spaced(lo[0], hi[0], None, Some(s)),
                    spaced(lo[1], hi[1], None, Some(s)),
                ),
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
    if points.len() > 2_000_000 {
        return Err(e(
            "spacing",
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
                    p.x, p.z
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
        assert!(e.message.contains("`,` or `;`"));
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
        assert_eq!(lf.crests[0].time, 16.78);
        // the report section: the paper's snapshot, its Table 1, gauges that exist
        validate(&lf, &src).unwrap();
        let r = lf.report.as_ref().expect("a report section");
        assert_eq!(r.time, 16.78);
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
    fn spacing_includes_the_end_when_it_divides() {
        assert_eq!(spaced(0.0, 1.0, None, Some(0.1)).len(), 11);
        assert_eq!(spaced(0.0, 1.0, None, Some(0.3)).len(), 4);
        assert_eq!(spaced(0.0, 1.0, Some(3), None), vec![0.0, 0.5, 1.0]);
    }
}
