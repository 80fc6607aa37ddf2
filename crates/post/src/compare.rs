//! The comparison of runs (`report.compare:` in the probes file): the same figures for every
//! run on one plot, and a table of the numbers that decide convergence, for a dp series or
//! for runs that differ in their boundary or diffusion settings.
//!
//! Each compared run is read from its report (`<dir>/post/report/report.json`, or the `report:`
//! directory given) and its case (`<dir>/case.yaml`, when there), tolerantly: an older report
//! lacks the sampled surface, bed line and profiles, so its curves are left out (and said so)
//! and its bed-line numbers come from its checks. A run that does not exist is listed as
//! missing, with how to make it: the report shows whichever runs exist.
//!
//! The plots: the surface along the flume at each run's analysis time with the exact wave's
//! crest and trough levels; H along the flume from the gauges; u and v along the bed line from
//! crest 1 to the next trough against the normalised position `(x - x_crest) / (x_trough -
//! x_crest)` (so runs whose crests lie apart overlay); u under crest 1 against z.

use crate::checks::{self, BedLine, Field, Profile};
use crate::csv_out::{fmt_coord, fmt_value, write_table};
use crate::plot::{self, Chart, Curve};
use crate::report::WaveSpec;
use crate::PostError;
use serde::{Deserialize, Deserializer, Serialize};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One run to compare with, as written under `report.compare:`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareSpec {
    /// The run's case directory (relative to the current directory, or absolute); its report
    /// is `<dir>/post/report/report.json` unless `report` is given, its settings from
    /// `<dir>/case.yaml`.
    #[serde(default)]
    pub dir: Option<PathBuf>,
    /// The run's report directory (holding report.json), e.g. one written with `post --out`.
    #[serde(default)]
    pub report: Option<PathBuf>,
    /// The legend and table label (`dp 0.04`).
    pub label: String,
}

/// Checks the `compare:` list: labels given and distinct, each entry with a `dir` or a
/// `report`.
pub fn validate(
    list: &[CompareSpec],
    main_label: Option<&str>,
    src: &crate::probes::Source,
) -> Result<(), flume_core::case::CaseError> {
    for (i, c) in list.iter().enumerate() {
        let bad = |m: String| Err(src.err("report.compare", format!("item {i}: {m}")));
        if c.label.trim().is_empty() {
            return bad("give a label (the legend's text)".into());
        }
        if c.dir.is_none() && c.report.is_none() {
            return bad(format!(
                "`{}` needs `dir:` (a case directory) or `report:` (a report directory)",
                c.label
            ));
        }
        if list[..i].iter().any(|o| o.label == c.label) || main_label == Some(c.label.as_str()) {
            return bad(format!(
                "the label `{}` is used twice: labels tell the runs apart",
                c.label
            ));
        }
    }
    Ok(())
}

fn nan() -> f64 {
    f64::NAN
}

/// Deserialises a number written as `null` (a NaN in JSON) as NaN.
pub fn nan_f64<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Deserialises a list of numbers with `null`s (NaNs in JSON) as NaNs.
pub fn nan_vec<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    Ok(Vec::<Option<f64>>::deserialize(d)?
        .into_iter()
        .map(|v| v.unwrap_or(f64::NAN))
        .collect())
}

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
    fn value(&self, id: &str) -> Option<f64> {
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

/// One run: where it is, and what was read (or why it could not be).
#[derive(Debug, Clone)]
pub struct Run {
    /// Label.
    pub label: String,
    /// Its case directory, when known.
    pub dir: Option<PathBuf>,
    /// Its report.json.
    pub report: PathBuf,
    /// The report, or why there is none and how to make it.
    pub data: Result<RunReport, String>,
    /// Its settings: from `<dir>/case.yaml`, else from its report.
    pub info: Option<CaseInfo>,
}

/// Finds and reads a compared run. `cwd` is where relative paths start; `lines` is the probes
/// file as given, for the hint on how to make a missing report.
pub fn load(spec: &CompareSpec, cwd: &Path, lines: &str) -> Run {
    let dir = spec.dir.as_ref().map(|d| cwd.join(d));
    let report_dir = match (&spec.report, &dir) {
        (Some(r), _) => cwd.join(r),
        (None, Some(d)) => d.join("post").join("report"),
        (None, None) => PathBuf::new(),
    };
    let report = report_dir.join("report.json");
    // paths in the hints as given (the commands run from the same directory)
    let show = |p: &Path| p.display().to_string();
    let case_arg = spec.dir.as_deref().map_or("CASE_DIR".to_string(), show);
    let data = if dir.as_ref().is_some_and(|d| !d.is_dir()) {
        Err(format!(
            "no case directory {case_arg}: make it with `gencase CASE.yaml --dp DP --out {case_arg}`, run `solver {case_arg}`, then `post {lines} --case {case_arg}`"
        ))
    } else if !report.is_file() {
        let how = match &spec.report {
            // <out>/report/report.json: post --out <out>
            Some(r) => format!(
                "write it with `post {lines} --case {case_arg} --out {}`",
                show(r.parent().unwrap_or(Path::new(".")))
            ),
            None => format!("write it with `post {lines} --case {case_arg}`"),
        };
        Err(format!("no report {}: {how}", show(&report)))
    } else {
        RunReport::read(&report)
    };
    let mut info = dir
        .as_ref()
        .and_then(|d| CaseInfo::read(&d.join("case.yaml")));
    if info.is_none() {
        info = data.as_ref().ok().and_then(|r| r.run_info.clone());
    }
    Run {
        label: spec.label.clone(),
        dir,
        report,
        data,
        info,
    }
}

/// The exact wave for the plots: its crest and trough levels, the target H, and the exact
/// bed line (crest to trough) and crest profile sampled as the report samples SPH.
#[derive(Debug, Clone, Default)]
pub struct Reference {
    /// Crest elevation [m].
    pub crest: f64,
    /// Trough elevation [m].
    pub trough: f64,
    /// Target wave height [m].
    pub height: f64,
    /// The exact bed line from the crest to the trough.
    pub bed: Option<BedLine>,
    /// The exact profile under the crest.
    pub crest_profile: Option<Profile>,
}

/// The crest-to-trough coordinate along a bed line: `(x - x_0) / (x_last - x_0)`, 0 under the
/// crest, 1 under the trough (a bed line runs from a crest to the next trough).
pub fn normalised(x: &[f64]) -> Vec<f64> {
    let (Some(&a), Some(&b)) = (x.first(), x.last()) else {
        return vec![];
    };
    let span = b - a;
    x.iter()
        .map(|v| {
            if span != 0.0 {
                (v - a) / span
            } else {
                f64::NAN
            }
        })
        .collect()
}

/// A bed line's numbers: the fraction of consecutive samples (thinned to `min_spacing`) in
/// which u decreases from the crest, and RMS(v) / `vel_scale`.
pub fn bed_stats(b: &BedLine, min_spacing: f64, vel_scale: f64) -> (f64, f64) {
    let t = checks::trend(&b.distance(), &b.u, min_spacing, false);
    (t.fraction, checks::rms(&b.v) / vel_scale)
}

/// One run's line of the table (and of compare.csv).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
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
    pub crests: Vec<f64>,
    /// Trough positions [m].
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

/// One run's curves for the plots.
#[derive(Debug, Clone, Default)]
struct Curves {
    label: String,
    time: f64,
    surface: Vec<(f64, f64)>,
    heights: Vec<(f64, f64)>,
    bed_u: Vec<(f64, f64)>,
    bed_v: Vec<(f64, f64)>,
    crest_u: Vec<(f64, f64)>,
}

/// The comparison: the table, what was left out, and the curves.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// Gauge positions of the H rows: every gauge of every run [m].
    pub gauge_x: Vec<f64>,
    /// One row per run, the main run first; missing runs with `found: false`.
    pub rows: Vec<Row>,
    /// What is missing or left out, and why.
    pub notes: Vec<String>,
    #[serde(skip)]
    curves: Vec<Curves>,
    #[serde(skip)]
    reference: Reference,
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Compares `runs` (the main run first) against the exact wave `reference`.
pub fn compare(runs: &[Run], reference: &Reference) -> Comparison {
    let mut notes = Vec::new();
    let mut gauge_x: Vec<f64> = runs
        .iter()
        .filter_map(|r| r.data.as_ref().ok())
        .flat_map(|d| d.gauges.iter())
        // gauges without a steady window in any run are left out
        .filter(|g| g.x.is_finite() && g.height.is_finite())
        .map(|g| g.x)
        .collect();
    gauge_x.sort_by(f64::total_cmp);
    gauge_x.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let main_wave = runs.first().and_then(|r| r.data.as_ref().ok()?.wave);
    let mut rows = Vec::new();
    let mut curves = Vec::new();
    for run in runs {
        let mut row = Row {
            label: run.label.clone(),
            dir: run.dir.clone(),
            report: run.report.clone(),
            found: false,
            missing: None,
            case: None,
            dp: run.info.as_ref().and_then(|i| i.dp),
            particles: run.info.as_ref().and_then(|i| i.fluid),
            time: None,
            settings: run
                .info
                .as_ref()
                .map(CaseInfo::settings)
                .filter(|s| !s.is_empty()),
            crests: vec![],
            troughs: vec![],
            mean_spacing: None,
            generation: None,
            heights: vec![None; gauge_x.len()],
            checks_passed: None,
            checks_applicable: None,
            bed_line: None,
            bed_u_fraction: None,
            bed_v_rms: None,
            bed_from: None,
            pa_bed_u_fraction: None,
            pa_bed_v_rms: None,
            pa_x: None,
        };
        let d = match &run.data {
            Ok(d) => d,
            Err(m) => {
                notes.push(format!("`{}` is missing: {m}", run.label));
                row.missing = Some(m.clone());
                rows.push(row);
                continue;
            }
        };
        row.found = true;
        row.case = (!d.case.is_empty()).then(|| d.case.clone());
        row.dp = row.dp.or(finite(d.dp));
        row.time = finite(d.time);
        row.crests = d.extrema.iter().filter(|e| e.crest).map(|e| e.x).collect();
        row.troughs = d.extrema.iter().filter(|e| !e.crest).map(|e| e.x).collect();
        row.mean_spacing = finite(d.mean_spacing);
        row.generation = finite(d.generation);
        for g in &d.gauges {
            if let Some(k) = gauge_x.iter().position(|x| (x - g.x).abs() < 1e-9) {
                row.heights[k] = finite(g.height);
            }
        }
        if !d.checks.is_empty() {
            let applicable: Vec<&RunCheck> =
                d.checks.iter().filter(|c| !c.items.is_empty()).collect();
            row.checks_applicable = Some(applicable.len());
            row.checks_passed = Some(applicable.iter().filter(|c| c.pass).count());
        }
        if let (Some(w), Some(m)) = (d.wave, main_wave) {
            if w != m {
                notes.push(format!(
                    "`{}` has another wave (H = {} m, T = {} s) than the first run's (H = {} m, T = {} s): the exact wave drawn is the first run's",
                    run.label, w.height, w.period, m.height, m.period
                ));
            }
        }
        let vel_scale = d.vel_scale();
        let min_spacing = d.settings.map_or(0.0, |s| s.min_spacing);
        let mut c = Curves {
            label: run.label.clone(),
            time: d.time,
            surface: d.surface.clone().unwrap_or_default(),
            heights: d
                .gauges
                .iter()
                .map(|g| (g.x, g.height))
                .filter(|p| p.0.is_finite() && p.1.is_finite())
                .collect(),
            ..Default::default()
        };
        let mut lacks = Vec::new();
        if d.surface.is_none() {
            lacks.push("the sampled surface");
        }
        if d.sph_lines.is_none() {
            lacks.push("the bed line's and the profiles' samples");
        }
        if let Some(pa) = &d.phase_average {
            row.pa_bed_u_fraction = pa.value("bed_u_monotonic");
            row.pa_bed_v_rms = pa.value("v_zero_bed");
            row.pa_x = finite(pa.x);
        }
        let bed = d.sph_lines.as_ref().and_then(|f| f.beds.first());
        match bed {
            Some(b) => {
                let (frac, vr) = bed_stats(b, min_spacing, vel_scale);
                row.bed_line = Some(b.label.clone());
                row.bed_u_fraction = finite(frac);
                row.bed_v_rms = finite(vr);
                row.bed_from = Some("samples".into());
                let s = normalised(&b.x);
                c.bed_u = s.iter().copied().zip(b.u.iter().copied()).collect();
                c.bed_v = s.iter().copied().zip(b.v.iter().copied()).collect();
            }
            None => {
                if d.sph_lines.is_some() {
                    notes.push(format!(
                        "`{}`: no bed line (no crest followed by a trough in its x_range)",
                        run.label
                    ));
                }
                // an older report: the first bed line's values from its checks
                let item = |id: &str| {
                    d.checks
                        .iter()
                        .find(|c| c.id == id)
                        .and_then(|c| c.items.first())
                };
                if let Some(i) = item("bed_u_monotonic") {
                    row.bed_line = Some(i.label.clone());
                    row.bed_u_fraction = finite(i.value);
                    row.bed_from = Some("checks".into());
                }
                if let Some(i) = item("v_zero_bed") {
                    row.bed_v_rms = finite(i.value);
                    row.bed_from = Some("checks".into());
                }
            }
        }
        if let Some(f) = &d.sph_lines {
            match f.crests.first() {
                Some(p) => c.crest_u = p.u.iter().copied().zip(p.z.iter().copied()).collect(),
                None => notes.push(format!("`{}`: no crest found", run.label)),
            }
        }
        if !lacks.is_empty() {
            notes.push(format!(
                "`{}`: its report ({}) lacks {} (written by an older post): left out of the plots{}; run post on it again to add them",
                run.label,
                run.report.display(),
                lacks.join(", "),
                if row.bed_from.as_deref() == Some("checks") {
                    ", the bed line's numbers taken from its checks"
                } else {
                    ""
                }
            ));
        }
        rows.push(row);
        curves.push(c);
    }
    Comparison {
        gauge_x,
        rows,
        notes,
        curves,
        reference: reference.clone(),
    }
}

fn f4o(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.4}"))
}

fn list(v: &[f64]) -> String {
    if v.is_empty() {
        return "–".into();
    }
    v.iter()
        .map(|x| format!("{x:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The table: rows are quantities, columns the runs found.
fn table(c: &Comparison) -> String {
    let found: Vec<&Row> = c.rows.iter().filter(|r| r.found).collect();
    let mut m = String::new();
    let _ = write!(m, "| |");
    for r in &found {
        let _ = write!(m, " {} |", r.label.replace('|', "\\|"));
    }
    let _ = writeln!(m);
    let _ = writeln!(m, "|---|{}", "---|".repeat(found.len()));
    let mut line = |name: &str, f: &dyn Fn(&Row) -> String| {
        let _ = write!(m, "| {name} |");
        for r in &found {
            let _ = write!(m, " {} |", f(r).replace('|', "\\|"));
        }
        let _ = writeln!(m);
    };
    line("dp [m]", &|r| r.dp.map_or("–".into(), |v| v.to_string()));
    line("fluid particles", &|r| {
        r.particles.map_or("–".into(), |v| v.to_string())
    });
    line("analysis time [s]", &|r| {
        r.time.map_or("–".into(), |t| format!("{t:.3}"))
    });
    line("boundary, diffusion", &|r| {
        r.settings.clone().unwrap_or("–".into())
    });
    line("crests x [m]", &|r| list(&r.crests));
    line("troughs x [m]", &|r| list(&r.troughs));
    line("mean spacing [m]", &|r| f4o(r.mean_spacing));
    line("generation H / H_target", &|r| f4o(r.generation));
    for (k, x) in c.gauge_x.iter().enumerate() {
        line(&format!("H at x = {} m [m]", fmt_coord(*x)), &|r| {
            f4o(r.heights[k])
        });
    }
    line(
        "Constantin's checks passed",
        &|r| match (r.checks_passed, r.checks_applicable) {
            (Some(p), Some(a)) => format!("{p}/{a}"),
            _ => "–".into(),
        },
    );
    line(
        "bed u, crest 1 to the next trough: fraction of consecutive samples decreasing",
        &|r| match (&r.bed_line, r.bed_u_fraction) {
            (Some(l), Some(v)) => format!("{v:.4} ({l})"),
            _ => "–".into(),
        },
    );
    line("bed line: RMS(w) / ((H/2) omega)", &|r| f4o(r.bed_v_rms));
    line(
        "phase-averaged bed u, crest to trough: fraction decreasing",
        &|r| match (r.pa_bed_u_fraction, r.pa_x) {
            (Some(v), Some(x)) => format!("{v:.4} (x = {} m)", fmt_coord(x)),
            (Some(v), None) => format!("{v:.4}"),
            _ => "–".into(),
        },
    );
    line("phase-averaged bed line: RMS(w) / ((H/2) omega)", &|r| {
        f4o(r.pa_bed_v_rms)
    });
    m
}

/// Writes the comparison's plots (with `plots`) under `dir/plots` and `dir/compare.csv`;
/// returns the markdown section and the files written (compare.csv in `style`).
pub fn write(
    dir: &Path,
    c: &Comparison,
    plots: bool,
    heading: &str,
    style: &crate::csv_out::CsvStyle,
) -> Result<(String, Vec<PathBuf>), PostError> {
    let mut files = Vec::new();
    let mut m = String::new();
    let _ = writeln!(m, "## {heading}\n");
    let found = c.rows.iter().filter(|r| r.found).count();
    let _ = writeln!(
        m,
        "{found} of {} runs found: each run's report and, where its case directory has one, its case.yaml. The bed line runs from crest 1 to the next trough, its position normalised to (x - x_crest) / (x_trough - x_crest) so that runs whose crests lie apart overlay; its u fraction is over samples thinned to the run's own 2h, as in its `bed_u_monotonic` check.\n",
        c.rows.len()
    );
    let _ = writeln!(m, "{}", table(c));
    let missing: Vec<&Row> = c.rows.iter().filter(|r| !r.found).collect();
    if !missing.is_empty() {
        for r in missing {
            let _ = writeln!(
                m,
                "- `{}`: missing: {}",
                r.label,
                r.missing.as_deref().unwrap_or("")
            );
        }
        let _ = writeln!(m);
    }
    let other_notes: Vec<&String> = c
        .notes
        .iter()
        .filter(|n| !n.contains("` is missing: "))
        .collect();
    for n in &other_notes {
        let _ = writeln!(m, "- {n}");
    }
    if !other_notes.is_empty() {
        let _ = writeln!(m);
    }
    if plots {
        let pd = dir.join("plots");
        let mut fig = |m: &mut String, stem: &str, chart: Chart| -> Result<(), PostError> {
            files.extend(plot::write(&pd.join(stem), &chart)?);
            let _ = writeln!(m, "![{}](plots/{stem}.png)\n", chart.title);
            Ok(())
        };
        let rf = &c.reference;
        let with = |f: fn(&Curves) -> &Vec<(f64, f64)>, time: bool| -> Vec<Curve> {
            c.curves
                .iter()
                .filter(|k| !f(k).is_empty())
                .map(|k| Curve {
                    label: if time && k.time.is_finite() {
                        format!("{} (t = {:.3} s)", k.label, k.time)
                    } else {
                        k.label.clone()
                    },
                    points: f(k).clone(),
                })
                .collect()
        };
        // 1. the surface
        let mut curves = with(|k| &k.surface, true);
        if !curves.is_empty() && rf.crest.is_finite() {
            let xs = curves.iter().flat_map(|k| k.points.iter().map(|p| p.0));
            let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |a, x| {
                (a.0.min(x), a.1.max(x))
            });
            curves.push(Curve {
                label: format!("exact crest {:.4} m", rf.crest),
                points: vec![(lo, rf.crest), (hi, rf.crest)],
            });
            curves.push(Curve {
                label: format!("exact trough {:.4} m", rf.trough),
                points: vec![(lo, rf.trough), (hi, rf.trough)],
            });
        }
        if !curves.is_empty() {
            fig(
                &mut m,
                "compare_surface",
                Chart {
                    title: "surface elevation along the flume at each run's analysis time",
                    x_label: "x [m]",
                    y_label: "eta [m]",
                    curves: &curves,
                    markers: false,
                },
            )?;
        }
        // 2. H along the flume
        let mut curves = with(|k| &k.heights, false);
        if !curves.is_empty() {
            let (lo, hi) = (
                c.gauge_x.first().copied().unwrap_or(0.0),
                c.gauge_x.last().copied().unwrap_or(1.0),
            );
            if rf.height.is_finite() && rf.height > 0.0 {
                curves.push(Curve {
                    label: format!("H target {} m", rf.height),
                    points: vec![(lo, rf.height), (hi, rf.height)],
                });
            }
            fig(
                &mut m,
                "compare_height",
                Chart {
                    title: "wave height along the flume (zero down-crossing, steady window)",
                    x_label: "x [m]",
                    y_label: "H [m]",
                    curves: &curves,
                    markers: true,
                },
            )?;
        }
        // 3. u and v along the bed, crest to trough
        for (stem, title, y_label, pick, ex) in [
            (
                "compare_bed_u",
                "u along the bed line, crest 1 to the next trough",
                "u [m/s]",
                (|k: &Curves| &k.bed_u) as fn(&Curves) -> &Vec<(f64, f64)>,
                rf.bed.as_ref().map(|b| b.u.clone()),
            ),
            (
                "compare_bed_v",
                "w along the bed line, crest 1 to the next trough",
                "w [m/s]",
                |k: &Curves| &k.bed_v,
                rf.bed.as_ref().map(|b| b.v.clone()),
            ),
        ] {
            let mut curves = with(pick, false);
            if curves.is_empty() {
                continue;
            }
            if let (Some(b), Some(vals)) = (&rf.bed, ex) {
                curves.push(Curve {
                    label: "exact (stream function)".into(),
                    points: normalised(&b.x).into_iter().zip(vals).collect(),
                });
            }
            fig(
                &mut m,
                stem,
                Chart {
                    title,
                    x_label: "(x - x_crest) / (x_trough - x_crest) [-]",
                    y_label,
                    curves: &curves,
                    markers: false,
                },
            )?;
        }
        // 4. u under crest 1
        let mut curves = with(|k| &k.crest_u, false);
        if !curves.is_empty() {
            if let Some(p) = &rf.crest_profile {
                curves.push(Curve {
                    label: "exact (stream function)".into(),
                    points: p.u.iter().copied().zip(p.z.iter().copied()).collect(),
                });
            }
            fig(
                &mut m,
                "compare_crest_u",
                Chart {
                    title: "u under crest 1",
                    x_label: "u [m/s]",
                    y_label: "z [m]",
                    curves: &curves,
                    markers: false,
                },
            )?;
        }
    }

    let mut header: Vec<String> = [
        "label",
        "found",
        "dir",
        "report",
        "dp [m]",
        "fluid particles",
        "time [s]",
        "settings",
        "crests x [m]",
        "troughs x [m]",
        "mean spacing [m]",
        "generation H / H_target [-]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(
        c.gauge_x
            .iter()
            .map(|x| format!("H x={} [m]", fmt_coord(*x))),
    );
    header.extend(
        [
            "checks passed",
            "checks applicable",
            "bed line",
            "bed u fraction decreasing [-]",
            "bed RMS w / ((H/2) omega) [-]",
            "bed numbers from",
            "phase-averaged bed u fraction decreasing [-]",
            "phase-averaged bed RMS w / ((H/2) omega) [-]",
            "missing",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    let o = |v: Option<f64>| v.map_or(String::new(), fmt_value);
    let join = |v: &[f64]| {
        v.iter()
            .map(|x| fmt_coord(*x))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let rows: Vec<Vec<String>> = c
        .rows
        .iter()
        .map(|r| {
            let mut v = vec![
                r.label.clone(),
                r.found.to_string(),
                r.dir
                    .as_ref()
                    .map_or(String::new(), |d| d.display().to_string()),
                r.report.display().to_string(),
                r.dp.map_or(String::new(), |v| v.to_string()),
                r.particles.map_or(String::new(), |v| v.to_string()),
                r.time.map_or(String::new(), fmt_coord),
                r.settings.clone().unwrap_or_default(),
                join(&r.crests),
                join(&r.troughs),
                o(r.mean_spacing),
                o(r.generation),
            ];
            v.extend(r.heights.iter().map(|h| o(*h)));
            v.extend([
                r.checks_passed.map_or(String::new(), |v| v.to_string()),
                r.checks_applicable.map_or(String::new(), |v| v.to_string()),
                r.bed_line.clone().unwrap_or_default(),
                o(r.bed_u_fraction),
                o(r.bed_v_rms),
                r.bed_from.clone().unwrap_or_default(),
                o(r.pa_bed_u_fraction),
                o(r.pa_bed_v_rms),
                r.missing.clone().unwrap_or_default(),
            ]);
            v
        })
        .collect();
    let p = dir.join("compare.csv");
    write_table(&p, style, &header, &rows)?;
    files.push(p);
    Ok((m, files))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bed(label: &str, x: &[f64], u: &[f64], v: &[f64]) -> BedLine {
        BedLine {
            label: label.into(),
            z: 0.07,
            x: x.to_vec(),
            u: u.to_vec(),
            v: v.to_vec(),
            p: vec![0.0; x.len()],
        }
    }

    fn run(label: &str, d: Result<RunReport, String>) -> Run {
        Run {
            label: label.into(),
            dir: None,
            report: PathBuf::from(format!("{label}/report.json")),
            data: d,
            info: None,
        }
    }

    fn report(beds: Vec<BedLine>) -> RunReport {
        RunReport {
            case: "flume".into(),
            time: 16.8,
            dp: 0.04,
            wave: Some(WaveSpec {
                height: 0.2,
                period: 1.31,
            }),
            settings: Some(RunSettings {
                min_spacing: 0.0,
                vel_scale: 0.1,
            }),
            surface: Some(vec![(1.0, 0.1), (2.0, -0.1)]),
            sph_lines: Some(Field {
                crests: vec![Profile {
                    label: "crest1".into(),
                    x: 2.4,
                    z: vec![0.1, 0.5, 1.0],
                    u: vec![0.3, 0.4, 0.6],
                    ..Default::default()
                }],
                beds,
                ..Default::default()
            }),
            ..Default::default()
        }
    }

    #[test]
    fn normalised_crest_to_trough_coordinate() {
        assert_eq!(
            normalised(&[2.0, 2.5, 3.0, 3.5]),
            [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0]
        );
        // crests apart, the same shape: the same coordinates
        let a = normalised(&[2.38, 2.78, 3.18]);
        let b = normalised(&[2.50, 2.90, 3.30]);
        for (p, q) in a.iter().zip(&b) {
            assert!((p - q).abs() < 1e-12);
        }
        assert!(normalised(&[]).is_empty());
        assert!(normalised(&[1.0])[0].is_nan());
    }

    #[test]
    fn known_bed_fractions_and_rms_come_out_in_the_table() {
        let x = [0.0, 0.1, 0.2, 0.3, 0.4];
        // u decreasing at every step; v = 0.01 everywhere: RMS / 0.1 = 0.1
        let a = bed(
            "crest1-trough1",
            &x,
            &[0.5, 0.3, 0.1, -0.1, -0.3],
            &[0.01; 5],
        );
        // one rise in four steps: 0.75; v alternating +-0.02: 0.2
        let b = bed(
            "crest1-trough2",
            &x,
            &[0.5, 0.3, 0.35, 0.0, -0.2],
            &[0.02, -0.02, 0.02, -0.02, 0.02],
        );
        let c = compare(
            &[
                run("dp 0.03", Ok(report(vec![a]))),
                run("dp 0.04", Ok(report(vec![b]))),
            ],
            &Reference::default(),
        );
        assert_eq!(c.rows.len(), 2);
        let (r0, r1) = (&c.rows[0], &c.rows[1]);
        assert_eq!(r0.bed_u_fraction, Some(1.0));
        assert!((r0.bed_v_rms.unwrap() - 0.1).abs() < 1e-12);
        assert_eq!(r1.bed_u_fraction, Some(0.75));
        assert!((r1.bed_v_rms.unwrap() - 0.2).abs() < 1e-12);
        assert_eq!(r1.bed_line.as_deref(), Some("crest1-trough2"));
        assert_eq!(r1.bed_from.as_deref(), Some("samples"));
        let t = table(&c);
        assert!(t.contains("| dp 0.03 | dp 0.04 |"), "{t}");
        assert!(
            t.contains("| 1.0000 (crest1-trough1) | 0.7500 (crest1-trough2) |"),
            "{t}"
        );
        assert!(
            t.contains("| bed line: RMS(w) / ((H/2) omega) | 0.1000 | 0.2000 |"),
            "{t}"
        );
        // the curves are on the crest-to-trough coordinate
        assert_eq!(c.curves[1].bed_u[2], (0.5, 0.35));
        assert!(c.notes.is_empty(), "{:?}", c.notes);
    }

    #[test]
    fn phase_averaged_bed_numbers_are_read_from_the_report() {
        let text = r#"{"case": "flume", "time": 17.0,
            "phase_average": {"x": 5.0, "frames": 76, "checks": [
              {"id": "crest_u_depth", "pass": true, "items": [{"label": "crest (phase-averaged)", "value": 1.0}]},
              {"id": "bed_u_monotonic", "pass": false, "items": [{"label": "crest-trough (phase-averaged)", "value": 0.875}]},
              {"id": "v_zero_bed", "pass": true, "items": [{"label": "crest-trough (phase-averaged)", "value": 0.0123}]}]}}"#;
        let with = RunReport::parse(text).unwrap();
        let without = RunReport::parse(r#"{"case": "flume", "time": 17.0}"#).unwrap();
        let c = compare(
            &[run("mdbc", Ok(with)), run("old", Ok(without))],
            &Reference::default(),
        );
        let (r0, r1) = (&c.rows[0], &c.rows[1]);
        assert_eq!(r0.pa_bed_u_fraction, Some(0.875));
        assert_eq!(r0.pa_bed_v_rms, Some(0.0123));
        assert_eq!(r0.pa_x, Some(5.0));
        assert_eq!((r1.pa_bed_u_fraction, r1.pa_bed_v_rms), (None, None));
        let t = table(&c);
        assert!(
            t.contains(
                "| phase-averaged bed u, crest to trough: fraction decreasing | 0.8750 (x = 5 m) | – |"
            ),
            "{t}"
        );
        assert!(
            t.contains("| phase-averaged bed line: RMS(w) / ((H/2) omega) | 0.0123 | – |"),
            "{t}"
        );
    }

    #[test]
    fn a_missing_run_is_listed_as_missing() {
        let tmp = tempfile::tempdir().unwrap();
        let spec = CompareSpec {
            dir: Some("out/flume_dp002".into()),
            report: None,
            label: "dp 0.02".into(),
        };
        let r = load(&spec, tmp.path(), "cases/lines.yaml");
        let m = r.data.as_ref().unwrap_err();
        assert!(
            m.starts_with("no case directory out/flume_dp002: make it with `gencase CASE.yaml --dp DP --out out/flume_dp002`"),
            "{m}"
        );
        assert!(
            m.contains("`post cases/lines.yaml --case out/flume_dp002`"),
            "{m}"
        );
        // a case directory without a report: how to write one
        std::fs::create_dir_all(tmp.path().join("out/flume_dp002")).unwrap();
        let r2 = load(&spec, tmp.path(), "cases/lines.yaml");
        let m2 = r2.data.as_ref().unwrap_err();
        assert!(
            m2.contains("no report") && m2.contains("post/report/report.json"),
            "{m2}"
        );
        let c = compare(
            &[run("dp 0.03", Ok(report(vec![]))), r],
            &Reference::default(),
        );
        assert_eq!(c.rows.len(), 2);
        assert!(!c.rows[1].found);
        assert_eq!(c.curves.len(), 1);
        assert!(c
            .notes
            .iter()
            .any(|n| n.starts_with("`dp 0.02` is missing")));
        let (md, files) = write(
            tmp.path(),
            &c,
            false,
            "5. Runs compared",
            &crate::csv_out::CsvStyle::default(),
        )
        .unwrap();
        assert!(md.contains("1 of 2 runs found"), "{md}");
        assert!(
            md.contains("- `dp 0.02`: missing: no case directory"),
            "{md}"
        );
        assert!(!md.contains("| dp 0.02 |"), "{md}");
        let csv = std::fs::read_to_string(&files[0]).unwrap();
        assert_eq!(csv.lines().count(), 3);
        assert!(
            csv.lines().nth(2).unwrap().starts_with("dp 0.02,false,"),
            "{csv}"
        );
        // the same table with `;`, a decimal comma and a dry text: parsed back by the csv crate
        let style = crate::csv_out::CsvStyle {
            separator: b';',
            decimal_comma: true,
            dry: "NA".into(),
            ..Default::default()
        };
        let (_, files) = write(tmp.path(), &c, false, "5. Runs compared", &style).unwrap();
        let mut rd = csv::ReaderBuilder::new()
            .delimiter(b';')
            .from_path(&files[0])
            .unwrap();
        let width = rd.headers().unwrap().len();
        assert!(width > 5);
        let rows: Vec<csv::StringRecord> = rd.records().map(|r| r.unwrap()).collect();
        assert_eq!(rows.len(), 2);
        let first: Vec<&str> = rows[0].iter().collect();
        assert_eq!(first.len(), width);
        assert!(first.iter().all(|c| !c.is_empty()), "{first:?}");
        assert!(first.contains(&"NA"), "{first:?}");
        assert!(first.iter().any(|c| c.contains(',')), "{first:?}");
        assert!(first
            .iter()
            .all(|c| !(c.contains('.') && c.parse::<f64>().is_ok())));
    }

    #[test]
    fn old_reports_are_read_tolerantly() {
        // no surface, no bed line samples, NaNs as null, unknown keys: the bed numbers from
        // the checks, the rest skipped and said so
        let json = r#"{"case": "flume", "time": 16.8, "dp": 0.04, "mean_spacing": null,
            "wave": {"height": 0.2, "period": 1.31}, "something_new": [1, 2],
            "extrema": [{"label": "trough1", "crest": false, "x": 0.81, "eta": -0.1},
                        {"label": "crest1", "crest": true, "x": 2.38, "eta": 0.09}],
            "gauges": [{"x": 1.0, "height": 0.199, "waves": 8}, {"x": 2.0, "height": null}],
            "generation": 0.81,
            "checks": [
              {"id": "bed_u_monotonic", "pass": true, "items": [{"label": "crest1-trough2", "value": 1.0}]},
              {"id": "v_zero_bed", "pass": true, "items": [{"label": "crest1-trough2", "value": 0.008}]},
              {"id": "p_min_surface", "pass": false, "items": []}]}"#;
        let d = RunReport::parse(json).unwrap();
        assert!(d.mean_spacing.is_nan() && d.surface.is_none() && d.sph_lines.is_none());
        let c = compare(&[run("old", Ok(d))], &Reference::default());
        let r = &c.rows[0];
        assert_eq!(
            (r.crests.clone(), r.troughs.clone()),
            (vec![2.38], vec![0.81])
        );
        // the gauge with no H (no steady window) is left out
        assert_eq!(
            (c.gauge_x.clone(), r.heights.clone()),
            (vec![1.0], vec![Some(0.199)])
        );
        assert_eq!((r.checks_passed, r.checks_applicable), (Some(2), Some(2)));
        assert_eq!(r.bed_u_fraction, Some(1.0));
        assert_eq!(r.bed_v_rms, Some(0.008));
        assert_eq!(r.bed_from.as_deref(), Some("checks"));
        assert_eq!(r.mean_spacing, None);
        assert!(
            c.notes[0]
                .contains("lacks the sampled surface, the bed line's and the profiles' samples")
                && c.notes[0].contains("taken from its checks"),
            "{:?}",
            c.notes
        );
        assert!(RunReport::parse("[1, 2]").is_err());
    }

    #[test]
    fn case_info_from_a_resolved_case() {
        let yaml = "dp: 0.03\nconstants:\n  alpha: 0.01\n  density_diffusion: fourtakas\n  delta: 0.1\n  boundary: mdbc\n  slip: no_slip\n  a_new_key: 3\ncounts: {fluid: 28000, fixed: 10, moving: 2, total: 28012}\n";
        let v: serde_norway::Value = serde_norway::from_str(yaml).unwrap();
        let i = CaseInfo::from_case(&serde_json::to_value(v).unwrap());
        assert_eq!(i.dp, Some(0.03));
        assert_eq!(i.fluid, Some(28000));
        assert_eq!(
            i.settings(),
            "mdbc (slip no_slip); diffusion fourtakas (delta 0.1); alpha 0.01"
        );
        let i = CaseInfo::from_case(
            &serde_json::json!({"constants": {"boundary": "dbc", "density_diffusion": "none", "delta": 0.1}}),
        );
        assert_eq!(i.settings(), "dbc; diffusion none");
        assert_eq!(CaseInfo::default().settings(), "");
    }
}
