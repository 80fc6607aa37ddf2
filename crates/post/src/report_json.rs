//! report.json's layout: one set of types, [`ReportJson`] and its parts, that its writer
//! ([`crate::report`]) fills and serialises and its reader (the comparison,
//! [`crate::compare`]) deserialises; the version written into the file ([`VERSION`]).
//!
//! Reading is tolerant, so that reports of older versions still read: every key optional,
//! unknown keys ignored, and `null` numbers (serde_json writes a NaN as `null`) read back as
//! NaN ([`crate::nan_json`]).

use crate::analysis::WaveStats;
use crate::checks::{BedLine, Check, Field, Profile, Settings};
use crate::nan_json::{nan, nan_f64, nan_pair, nan_pairs, nan_vec};
use crate::probes::WaveSpec;
use crate::reflection::Reflection;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The version of report.json's layout, written into the file as `version` (first key).
/// Reports from before the field read as version 0.
pub const VERSION: u32 = 1;

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// One crest or trough of the report's table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ExtremumRow {
    /// `crest1`, `trough1`, ...
    pub label: String,
    /// True for a crest.
    pub crest: bool,
    /// Position [m].
    #[serde(deserialize_with = "nan_f64")]
    pub x: f64,
    /// Elevation [m].
    #[serde(deserialize_with = "nan_f64")]
    pub eta: f64,
    /// The paper's nearest position of the same kind within half a wavelength [m].
    pub paper_x: Option<f64>,
    /// Where the fitted exact wave puts the nearest crest or trough [m].
    #[serde(deserialize_with = "nan_f64")]
    pub fitted_x: f64,
    /// Local wave height: a crest's eta less the mean of its neighbouring troughs' (or the
    /// neighbouring crests' mean less a trough's) [m].
    #[serde(deserialize_with = "nan_f64")]
    pub local_height: f64,
}

/// The phase fit of the surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct PhaseFit {
    /// Shift x0 [m]: the exact wave's crests at x0 + n L.
    #[serde(deserialize_with = "nan_f64")]
    pub x0: f64,
    /// Phase k x0 [rad] (eta = eta_exact(theta), theta = k (x - x0)).
    #[serde(deserialize_with = "nan_f64")]
    pub phase: f64,
    /// RMS of eta - eta_exact(x - x0) [m].
    #[serde(deserialize_with = "nan_f64")]
    pub rms: f64,
    /// The same fit with second-order Stokes (linear L) [m].
    #[serde(deserialize_with = "nan_f64")]
    pub stokes_x0: f64,
    /// Its RMS residual [m].
    #[serde(deserialize_with = "nan_f64")]
    pub stokes_rms: f64,
}

/// Wave statistics at one gauge over its steady window.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GaugeRow {
    /// Gauge position [m].
    #[serde(deserialize_with = "nan_f64")]
    pub x: f64,
    /// The window [s]; empty (to <= from + 2T) when the reflection comes first.
    #[serde(deserialize_with = "nan_pair")]
    pub window: [f64; 2],
    /// Zero down-crossing statistics over it.
    #[serde(skip)]
    pub stats: WaveStats,
    /// Whole waves.
    pub waves: usize,
    /// Mean H [m].
    #[serde(deserialize_with = "nan_f64")]
    pub height: f64,
    /// Mean T [s].
    #[serde(deserialize_with = "nan_f64")]
    pub period: f64,
}

/// Profiles under one crest or trough against the theories.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ProfileRow {
    /// Label.
    pub label: String,
    /// Position [m].
    #[serde(deserialize_with = "nan_f64")]
    pub x: f64,
    /// Local height used for the second exact wave [m].
    #[serde(deserialize_with = "nan_f64")]
    pub local_height: f64,
    /// RMS(u_SPH - u_exact) with H nominal, over the samples at least 2h below the surface
    /// [m/s].
    #[serde(deserialize_with = "nan_f64")]
    pub u_rms_nominal: f64,
    /// With H local [m/s].
    #[serde(deserialize_with = "nan_f64")]
    pub u_rms_local: f64,
    /// RMS(p_SPH - p_exact), H nominal [Pa].
    #[serde(deserialize_with = "nan_f64")]
    pub p_rms_nominal: f64,
    /// With H local [Pa].
    #[serde(deserialize_with = "nan_f64")]
    pub p_rms_local: f64,
    /// SPH u at the highest sample with fluid [m/s].
    #[serde(deserialize_with = "nan_f64")]
    pub u_top: f64,
    /// The exact u there, H nominal [m/s].
    #[serde(deserialize_with = "nan_f64")]
    pub u_top_exact: f64,
    /// Height of that sample [m].
    #[serde(deserialize_with = "nan_f64")]
    pub z_top: f64,
}

/// NaN numbers and nothing else: what a reader takes for a key a report lacks.
impl Default for ExtremumRow {
    fn default() -> Self {
        Self {
            label: String::new(),
            crest: false,
            x: f64::NAN,
            eta: f64::NAN,
            paper_x: None,
            fitted_x: f64::NAN,
            local_height: f64::NAN,
        }
    }
}

/// NaN numbers.
impl Default for PhaseFit {
    fn default() -> Self {
        Self {
            x0: f64::NAN,
            phase: f64::NAN,
            rms: f64::NAN,
            stokes_x0: f64::NAN,
            stokes_rms: f64::NAN,
        }
    }
}

/// NaN numbers, no waves.
impl Default for GaugeRow {
    fn default() -> Self {
        Self {
            x: f64::NAN,
            window: [f64::NAN; 2],
            stats: WaveStats::default(),
            waves: 0,
            height: f64::NAN,
            period: f64::NAN,
        }
    }
}

/// NaN numbers.
impl Default for ProfileRow {
    fn default() -> Self {
        Self {
            label: String::new(),
            x: f64::NAN,
            local_height: f64::NAN,
            u_rms_nominal: f64::NAN,
            u_rms_local: f64::NAN,
            p_rms_nominal: f64::NAN,
            p_rms_local: f64::NAN,
            u_top: f64::NAN,
            u_top_exact: f64::NAN,
            z_top: f64::NAN,
        }
    }
}

/// A report section this run cannot support, and why (a short run: no steady window, fewer
/// than two periods of frames, no crest found). Written to report.md and report.json and
/// warned about once on stderr instead of a table of NaN.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Skipped {
    /// The section (`gauges`, `reflection`, `phase_average`, `crests`, ...).
    pub section: String,
    /// Why, in words.
    pub reason: String,
}

impl Skipped {
    /// A skipped `section` with its `reason`.
    pub fn new(section: &str, reason: impl Into<String>) -> Self {
        Self {
            section: section.into(),
            reason: reason.into(),
        }
    }
}

/// A run's settings as far as they are known (from its `case.yaml` or its report).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct CaseInfo {
    /// Particle spacing [m].
    pub dp: Option<f64>,
    /// Fluid particles.
    pub fluid: Option<usize>,
    /// All particles.
    pub total: Option<usize>,
    /// Boundary condition (`dbc`, `mdbc`).
    pub boundary: Option<String>,
    /// mDBC slip mode.
    pub slip: Option<String>,
    /// Density diffusion (`none`, `molteni`, `fourtakas`, ...).
    pub density_diffusion: Option<String>,
    /// Its coefficient delta.
    pub delta: Option<f64>,
    /// Artificial viscosity alpha.
    pub alpha: Option<f64>,
}

impl CaseInfo {
    /// Picks the settings out of a resolved case (`case.yaml`, as a JSON tree), tolerating
    /// missing and unknown keys (another version's case.yaml).
    pub fn from_case(v: &serde_json::Value) -> Self {
        let s = |k: &str| {
            v.pointer(k).and_then(|x| match x {
                serde_json::Value::String(s) => Some(s.clone()),
                serde_json::Value::Bool(b) => Some(b.to_string()),
                serde_json::Value::Number(n) => Some(n.to_string()),
                _ => None,
            })
        };
        let f = |k: &str| v.pointer(k).and_then(serde_json::Value::as_f64);
        let n = |k: &str| {
            v.pointer(k)
                .and_then(serde_json::Value::as_u64)
                .map(|x| x as usize)
        };
        Self {
            dp: f("/dp"),
            fluid: n("/counts/fluid"),
            total: n("/counts/total"),
            boundary: s("/constants/boundary"),
            slip: s("/constants/slip"),
            density_diffusion: s("/constants/density_diffusion"),
            delta: f("/constants/delta"),
            alpha: f("/constants/alpha"),
        }
    }

    /// Reads `case.yaml` tolerantly; None when it is missing or not YAML.
    pub fn read(path: &Path) -> Option<Self> {
        let text = std::fs::read_to_string(path).ok()?;
        let v: serde_norway::Value = serde_norway::from_str(&text).ok()?;
        Some(Self::from_case(&serde_json::to_value(v).ok()?))
    }

    /// The boundary and diffusion settings in words (`dbc; diffusion none; alpha 0.01`).
    pub fn settings(&self) -> String {
        let mut parts = Vec::new();
        if let Some(b) = &self.boundary {
            match &self.slip {
                Some(s) if b == "mdbc" => parts.push(format!("{b} (slip {s})")),
                _ => parts.push(b.clone()),
            }
        }
        if let Some(d) = &self.density_diffusion {
            match self.delta {
                Some(x) if d != "none" => parts.push(format!("diffusion {d} (delta {x})")),
                _ => parts.push(format!("diffusion {d}")),
            }
        }
        if let Some(a) = self.alpha {
            parts.push(format!("alpha {a}"));
        }
        parts.join("; ")
    }
}

/// The phase-averaged profiles at a fixed x and their comparison: report.json's
/// `phase_average`, with the lines its figures draw besides (not written).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct PhaseAverage {
    /// Position [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub x: f64,
    /// Window [s].
    #[serde(default = "nan_window", deserialize_with = "nan_pair")]
    pub window: [f64; 2],
    /// Frames in it.
    pub frames: usize,
    /// Crest elevation of the fitted elevation [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub crest_eta: f64,
    /// Trough elevation [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub trough_eta: f64,
    /// Their difference: the local wave height [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub local_height: f64,
    /// Crest and trough profiles against the exact wave.
    pub rows: Vec<ProfileRow>,
    /// Constantin's checks that apply to the phase-averaged lines (no surface sample).
    pub checks: Vec<Check>,
    /// The bed line from the crest to the trough, phase-averaged at the bed line's height:
    /// the crest at the phase average's x, the trough behind it (x decreasing by the distance
    /// the wave travels after the crest's phase).
    pub bed: Option<BedLine>,
    /// The phase-averaged crest and trough profiles (drawn, not written).
    #[serde(skip)]
    pub(crate) sph: Vec<Profile>,
    /// The exact profiles for H nominal (drawn, not written).
    #[serde(skip)]
    pub(crate) nominal: Vec<Profile>,
    /// The exact profiles for H local (drawn, not written).
    #[serde(skip)]
    pub(crate) local: Vec<Profile>,
    /// The exact bed line for H nominal and H local, sampled alike (drawn, not written).
    #[serde(skip)]
    pub(crate) bed_exact: Vec<BedLine>,
}

fn nan_window() -> [f64; 2] {
    [f64::NAN; 2]
}

/// A missing `generation` reads as 0 (as the reader before [`ReportJson`] read it).
fn zero() -> Option<f64> {
    Some(0.0)
}

impl PhaseAverage {
    /// The first item's value of check `id`, if it applied.
    pub fn value(&self, id: &str) -> Option<f64> {
        self.checks
            .iter()
            .find(|c| c.id == id)
            .and_then(|c| c.items.first())
            .and_then(|i| finite(i.value))
    }
}

/// One run's line of the comparison's table (and of compare.csv).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct CompareRow {
    /// Label.
    pub label: String,
    /// Case directory.
    pub dir: Option<PathBuf>,
    /// The report read.
    pub report: PathBuf,
    /// Whether the report was found and read.
    pub found: bool,
    /// Why not, and how to make it.
    pub missing: Option<String>,
    /// Case name.
    pub case: Option<String>,
    /// dp [m].
    pub dp: Option<f64>,
    /// Fluid particles.
    pub particles: Option<usize>,
    /// Analysis time [s].
    pub time: Option<f64>,
    /// Boundary and diffusion settings in words.
    pub settings: Option<String>,
    /// Crest positions [m].
    #[serde(deserialize_with = "nan_vec")]
    pub crests: Vec<f64>,
    /// Trough positions [m].
    #[serde(deserialize_with = "nan_vec")]
    pub troughs: Vec<f64>,
    /// Mean crest and trough spacing [m].
    pub mean_spacing: Option<f64>,
    /// Generation check H / H_target.
    pub generation: Option<f64>,
    /// H at each of the comparison's gauge positions [m] (None: no such gauge in this run).
    pub heights: Vec<Option<f64>>,
    /// Constantin's checks passed.
    pub checks_passed: Option<usize>,
    /// Constantin's checks that applied (had something to measure).
    pub checks_applicable: Option<usize>,
    /// The bed line used (`crest1-trough2`).
    pub bed_line: Option<String>,
    /// Fraction of consecutive bed samples with u decreasing from the crest.
    pub bed_u_fraction: Option<f64>,
    /// RMS(v) on the bed line / ((H/2) omega).
    pub bed_v_rms: Option<f64>,
    /// Where the bed numbers come from: `samples` (the bed line) or `checks` (an older
    /// report's check values).
    pub bed_from: Option<String>,
    /// The phase-averaged bed line's fraction of consecutive samples decreasing (None: the
    /// report has no phase-averaged bed line).
    pub pa_bed_u_fraction: Option<f64>,
    /// The phase-averaged bed line's RMS(v) / ((H/2) omega).
    pub pa_bed_v_rms: Option<f64>,
    /// The phase average's x [m].
    pub pa_x: Option<f64>,
}

/// The comparison's table as report.json holds it (`comparison`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct ComparisonTable {
    /// Gauge positions of the H rows: every gauge of every run [m].
    #[serde(deserialize_with = "nan_vec")]
    pub gauge_x: Vec<f64>,
    /// One row per run, the main run first; missing runs with `found: false`.
    pub rows: Vec<CompareRow>,
    /// What is missing or left out, and why.
    pub notes: Vec<String>,
}

/// The whole of report.json, keys in the order written: what the report fills and writes,
/// and what the comparison reads back of another run's report.
///
/// Read tolerantly (reports of older versions): a missing key takes its default (0 for the
/// top-level numbers, as before; `None` for what older reports lack: the run's settings, the
/// wave, the thresholds, the sampled surface and lines), unknown keys are ignored and `null`
/// numbers read as NaN.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct ReportJson {
    /// The layout's version ([`VERSION`]; 0: a report from before the field).
    pub version: u32,
    /// Case name.
    pub case: String,
    /// The run's label in a comparison (`report.label`, default the case directory's name).
    pub label: String,
    /// The run's settings (dp, particles, boundary, diffusion), for comparisons.
    pub run_info: Option<CaseInfo>,
    /// Frame time used [s].
    #[serde(deserialize_with = "nan_f64")]
    pub time: f64,
    /// dp [m].
    #[serde(deserialize_with = "nan_f64")]
    pub dp: f64,
    /// h [m].
    #[serde(deserialize_with = "nan_f64")]
    pub h: f64,
    /// Still-water depth [m].
    #[serde(deserialize_with = "nan_f64")]
    pub depth: f64,
    /// H and T.
    pub wave: Option<WaveSpec>,
    /// The exact wave's convention.
    pub current: String,
    /// Linear wavelength [m].
    #[serde(deserialize_with = "nan_f64")]
    pub linear_length: f64,
    /// Linear group velocity [m/s].
    #[serde(deserialize_with = "nan_f64")]
    pub group_velocity: f64,
    /// The exact wave's wavelength [m].
    #[serde(deserialize_with = "nan_f64")]
    pub exact_length: f64,
    /// Its celerity [m/s].
    #[serde(deserialize_with = "nan_f64")]
    pub exact_celerity: f64,
    /// Its crest elevation [m].
    #[serde(deserialize_with = "nan_f64")]
    pub exact_crest: f64,
    /// Its trough elevation [m].
    #[serde(deserialize_with = "nan_f64")]
    pub exact_trough: f64,
    /// Second-order Stokes crest [m].
    #[serde(deserialize_with = "nan_f64")]
    pub stokes_crest: f64,
    /// Second-order Stokes trough [m].
    #[serde(deserialize_with = "nan_f64")]
    pub stokes_trough: f64,
    /// Crests and troughs.
    pub extrema: Vec<ExtremumRow>,
    /// Mean crest-to-crest and trough-to-trough spacing [m] (NaN with fewer than two).
    #[serde(deserialize_with = "nan_f64")]
    pub mean_spacing: f64,
    /// All spacings between consecutive crests and between consecutive troughs [m].
    #[serde(deserialize_with = "nan_vec")]
    pub spacings: Vec<f64>,
    /// The fitted phase.
    pub phase: Option<PhaseFit>,
    /// The gauges' steady-window formula, in words.
    pub window_rule: String,
    /// Gauges.
    pub gauges: Vec<GaugeRow>,
    /// H / H_target one to two wavelengths from the paddle (the generation check; `null`:
    /// none, or NaN).
    #[serde(default = "zero")]
    pub generation: Option<f64>,
    /// Two-gauge reflection per pair.
    pub reflection: Vec<Reflection>,
    /// Mean reflection coefficient.
    pub kr: Option<f64>,
    /// Profile comparisons.
    pub profiles: Vec<ProfileRow>,
    /// Constantin's checks on the SPH profiles.
    pub checks: Vec<Check>,
    /// The same checks on the exact wave (H nominal), sampled alike.
    pub checks_exact: Vec<Check>,
    /// Phase-averaged profiles at a fixed x.
    pub phase_average: Option<PhaseAverage>,
    /// The thresholds.
    pub settings: Option<Settings>,
    /// Notes (what could not be done and why).
    pub notes: Vec<String>,
    /// Sections skipped because this run cannot support them (each also warned on stderr).
    pub skipped: Vec<Skipped>,
    /// `report.time` as written in the probes file (`16.78`, `end - 0.22`).
    pub time_spec: String,
    /// The comparison with other runs (`report.compare`).
    pub comparison: Option<ComparisonTable>,
    /// The sampled surface at the analysis time, (x, eta) [m] (reports from version 1 on).
    #[serde(deserialize_with = "nan_pairs")]
    pub surface: Option<Vec<(f64, f64)>>,
    /// The SPH profiles under the crests and troughs and the bed lines (reports from
    /// version 1 on).
    pub sph_lines: Option<Field>,
}

impl ReportJson {
    /// Reads a report.json.
    pub fn read(path: &Path) -> Result<Self, ReportReadError> {
        let text = std::fs::read_to_string(path).map_err(|source| ReportReadError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text).map_err(|source| ReportReadError::NotAReport {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Parses report.json's text.
    pub fn parse(text: &str) -> Result<Self, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// The document as written: pretty JSON, NaN as `null`.
    pub fn to_text(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self)
    }

    /// The velocity scale (H/2) omega [m/s]: the report's, else from its wave.
    pub fn vel_scale(&self) -> f64 {
        match (self.settings.map(|s| s.vel_scale), self.wave) {
            (Some(v), _) if v.is_finite() => v,
            (_, Some(w)) => 0.5 * w.height * 2.0 * std::f64::consts::PI / w.period,
            _ => f64::NAN,
        }
    }
}

/// Why a report.json could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReportReadError {
    /// The file could not be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The file is not report.json's layout.
    #[error("{}: not a report: {source}", path.display())]
    NotAReport {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        source: serde_json::Error,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_nulls_in_the_shared_rows_and_reports_without_a_version() {
        let r = ReportJson::parse(
            r#"{"version": 1, "extrema": [{"label": "crest1", "crest": true, "x": 2.5, "eta": null, "paper_x": null}],
                "gauges": [{"x": 1.0, "window": [null, 3.0], "waves": 2, "height": null}]}"#,
        )
        .unwrap();
        assert_eq!(r.version, VERSION);
        assert!(r.extrema[0].eta.is_nan() && r.extrema[0].fitted_x.is_nan());
        assert!(r.gauges[0].window[0].is_nan() && r.gauges[0].height.is_nan());
        assert_eq!((r.gauges[0].window[1], r.gauges[0].waves), (3.0, 2));
        assert_eq!(ReportJson::parse("{}").unwrap().version, 0);
    }

    /// A report written by post from frames of a synthetic travelling wave, read back with
    /// [`ReportJson`] and written again, is the same file: every key read back, in the order
    /// written, nulls alike, numbers to their last bits.
    #[test]
    fn a_written_report_reads_back_and_writes_again_the_same() {
        use crate::testutil;
        use std::f64::consts::PI;
        let tmp = tempfile::tempdir().unwrap();
        let (dp, depth, a, l, period) = (0.01, 0.3, 0.05, 1.2, 0.9);
        let mut case = testutil::case_in(dp, depth, [-0.1, -0.1], [3.1, 0.6]);
        let mut frames = Vec::new();
        for k in 0..=24 {
            let t = k as f64 * 0.05;
            let theta = move |x: f64| 2.0 * PI * (x / l - t / period);
            let (s, p) = testutil::block(
                dp,
                0.0,
                3.0,
                |x| depth + a * theta(x).cos(),
                3,
                |x, z| {
                    let u = a * 2.0 * PI / period * theta(x).cos() * (0.5 + z);
                    (u, 0.1 * u, 1000.0, 9810.0 * (depth - z).max(0.0))
                },
            );
            frames.push((t, s, p));
        }
        let n = frames[0].1.len();
        case.counts.fluid = n;
        case.counts.total = n;
        testutil::write_case(&tmp.path().join("case"), &case, &frames, true);
        let lines = "case: case\nprobes:\n  - {name: gauges, kind: elevation, x: [0.6, 1.2, 1.8, 2.4]}\nreport:\n  time: 1.0\n  x_range: [0.2, 2.8]\n  gauges: gauges\n  wave: {height: 0.1, period: 0.9}\n  phase_average: {x: 1.5}\n";
        std::fs::write(tmp.path().join("lines.yaml"), lines).unwrap();
        crate::run(&crate::Options {
            lines: "lines.yaml".into(),
            case: None,
            out: None,
            long: None,
            separator: None,
            decimal_comma: false,
            dry: None,
            plots: Some(false),
            set: vec![],
            cwd: tmp.path().to_path_buf(),
        })
        .unwrap();
        let path = tmp.path().join("case/post/report/report.json");
        let written = std::fs::read_to_string(&path).unwrap();
        let read = ReportJson::read(&path).unwrap();
        assert_eq!(read.version, VERSION);
        assert!(!read.checks.is_empty() && read.surface.is_some());
        let again = read.to_text().unwrap();
        assert_same_but_last_bits(&written, &again);
    }

    /// `a` and `b` line by line the same, but for numbers that differ in their last bits:
    /// serde_json's default parser (without its `float_roundtrip` feature, which would change
    /// how other JSON, the frames' series index, reads) may miss a number's last bit.
    fn assert_same_but_last_bits(a: &str, b: &str) {
        let (la, lb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
        assert_eq!(la.len(), lb.len(), "written again: another number of lines");
        let number = |l: &str| {
            let (head, tail) = l.rsplit_once(' ').unwrap_or(("", l));
            let tail = tail.trim_end_matches(',');
            tail.parse::<f64>()
                .ok()
                .map(|v| (head.to_string(), v, l.ends_with(',')))
        };
        for (x, y) in la.iter().zip(&lb) {
            if x == y {
                continue;
            }
            match (number(x), number(y)) {
                (Some((hx, vx, cx)), Some((hy, vy, cy))) => assert!(
                    hx == hy && cx == cy && (vx - vy).abs() <= 4.0 * f64::EPSILON * vx.abs(),
                    "written again: `{x}` became `{y}`"
                ),
                _ => panic!("written again: `{x}` became `{y}`"),
            }
        }
    }
}
