//! report.json's layout, shared by its writer ([`crate::report`]) and its reader (the
//! comparison, [`crate::compare`]): the version written into the file, the rows both sides
//! use (crests and troughs, gauges, profiles, the fitted phase, skipped sections, a run's
//! settings) and what a compared run is read back as ([`RunReport`]).
//!
//! Reading is tolerant, so that reports of older versions still read: every key optional
//! (a missing number is NaN), unknown keys ignored, and `null` numbers (serde_json writes a
//! NaN as `null`) read back as NaN ([`crate::nan_json`]).

use crate::analysis::WaveStats;
use crate::checks::Field;
use crate::nan_json::{nan, nan_f64, nan_pair, nan_pairs};
use crate::probes::WaveSpec;
use serde::{Deserialize, Serialize};
use std::path::Path;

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

/// One item of a check as a report stores it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RunItem {
    /// What it measures on (`crest1-trough2`).
    #[serde(default)]
    pub label: String,
    /// The measured value.
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub value: f64,
}

/// One of Constantin's checks as a report stores it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RunCheck {
    /// Its id (`bed_u_monotonic`).
    #[serde(default)]
    pub id: String,
    /// Whether it passed.
    #[serde(default)]
    pub pass: bool,
    /// Its items (none: the check did not apply).
    #[serde(default)]
    pub items: Vec<RunItem>,
}

/// The thresholds a report used, as far as the comparison needs them.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
pub struct RunSettings {
    /// Thinning distance of the trends [m].
    #[serde(default, deserialize_with = "nan_f64")]
    pub min_spacing: f64,
    /// Velocity scale (H/2) omega [m/s].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub vel_scale: f64,
}

/// A run's `report.json` as the comparison reads it back; every key optional, unknown keys
/// ignored, `null` numbers NaN.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(default)]
pub struct RunReport {
    /// The layout's version ([`VERSION`]; 0: a report from before the field).
    pub version: u32,
    /// Case name.
    pub case: String,
    /// Analysis time [s].
    #[serde(deserialize_with = "nan_f64")]
    pub time: f64,
    /// dp [m].
    #[serde(deserialize_with = "nan_f64")]
    pub dp: f64,
    /// H and T.
    pub wave: Option<WaveSpec>,
    /// The exact wave's wavelength [m].
    #[serde(deserialize_with = "nan_f64")]
    pub exact_length: f64,
    /// The exact wave's crest elevation [m].
    #[serde(deserialize_with = "nan_f64")]
    pub exact_crest: f64,
    /// Its trough elevation [m].
    #[serde(deserialize_with = "nan_f64")]
    pub exact_trough: f64,
    /// Crests and troughs.
    pub extrema: Vec<ExtremumRow>,
    /// Mean crest-to-crest and trough-to-trough spacing [m].
    #[serde(deserialize_with = "nan_f64")]
    pub mean_spacing: f64,
    /// Gauges.
    pub gauges: Vec<GaugeRow>,
    /// The generation check H / H_target.
    #[serde(deserialize_with = "nan_f64")]
    pub generation: f64,
    /// Constantin's checks on SPH.
    pub checks: Vec<RunCheck>,
    /// The thresholds.
    pub settings: Option<RunSettings>,
    /// The run's settings (reports from this version on).
    pub run_info: Option<CaseInfo>,
    /// The sampled surface at the analysis time, (x, eta) (reports from this version on).
    #[serde(deserialize_with = "nan_pairs")]
    pub surface: Option<Vec<(f64, f64)>>,
    /// The SPH profiles and bed lines (reports from this version on).
    pub sph_lines: Option<Field>,
    /// The phase-averaged lines' checks, where the report has them.
    pub phase_average: Option<RunPhaseAverage>,
}

/// What the comparison reads of a report's phase average.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(default)]
pub struct RunPhaseAverage {
    /// Its x [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub x: f64,
    /// Constantin's checks on the phase-averaged lines.
    pub checks: Vec<RunCheck>,
}

impl RunPhaseAverage {
    /// The first item's value of check `id`, if it applied.
    pub fn value(&self, id: &str) -> Option<f64> {
        self.checks
            .iter()
            .find(|c| c.id == id)
            .and_then(|c| c.items.first())
            .and_then(|i| finite(i.value))
    }
}

impl RunReport {
    /// Reads a report.json.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("{}: not a report: {e}", path.display()))
    }

    /// Parses report.json's text.
    pub fn parse(text: &str) -> Result<Self, String> {
        serde_json::from_str(text).map_err(|e| e.to_string())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_nulls_in_the_shared_rows_and_reports_without_a_version() {
        let r = RunReport::parse(
            r#"{"version": 1, "extrema": [{"label": "crest1", "crest": true, "x": 2.5, "eta": null, "paper_x": null}],
                "gauges": [{"x": 1.0, "window": [null, 3.0], "waves": 2, "height": null}]}"#,
        )
        .unwrap();
        assert_eq!(r.version, VERSION);
        assert!(r.extrema[0].eta.is_nan() && r.extrema[0].fitted_x.is_nan());
        assert!(r.gauges[0].window[0].is_nan() && r.gauges[0].height.is_nan());
        assert_eq!((r.gauges[0].window[1], r.gauges[0].waves), (3.0, 2));
        assert_eq!(RunReport::parse("{}").unwrap().version, 0);
    }
}
