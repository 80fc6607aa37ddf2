//! What the comparison reads of a run's report.json (and its case.yaml).

use super::*;
use crate::nan_json::{nan, nan_f64};
use serde::Deserializer;

fn nan_pairs<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<(f64, f64)>>, D::Error> {
    Ok(
        Option::<Vec<(Option<f64>, Option<f64>)>>::deserialize(d)?.map(|v| {
            v.into_iter()
                .map(|(a, b)| (a.unwrap_or(f64::NAN), b.unwrap_or(f64::NAN)))
                .collect()
        }),
    )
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

/// A crest or trough as a report stores it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RunExtremum {
    /// `crest1`, `trough1`, ...
    #[serde(default)]
    pub label: String,
    /// True for a crest.
    #[serde(default)]
    pub crest: bool,
    /// Position [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub x: f64,
}

/// A gauge as a report stores it.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RunGauge {
    /// Position [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub x: f64,
    /// Mean H over its steady window [m] (NaN without whole waves).
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub height: f64,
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

/// What the comparison reads of a run's `report.json`; every key optional, unknown keys
/// ignored, `null` numbers NaN.
#[derive(Debug, Clone, PartialEq, Default, Deserialize)]
#[serde(default)]
pub struct RunReport {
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
    pub extrema: Vec<RunExtremum>,
    /// Mean crest-to-crest and trough-to-trough spacing [m].
    #[serde(deserialize_with = "nan_f64")]
    pub mean_spacing: f64,
    /// Gauges.
    pub gauges: Vec<RunGauge>,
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
    pub(super) fn value(&self, id: &str) -> Option<f64> {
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
