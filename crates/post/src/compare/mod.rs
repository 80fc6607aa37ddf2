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

mod write;

pub use crate::report_json::{CaseInfo, CompareRow as Row, ComparisonTable, ReportJson};
pub use write::write;

use crate::checks::{self, BedLine, Profile};
use crate::csv_out::{fmt_coord, fmt_value, write_table};
use crate::plot::{self, Chart, Curve};
pub use crate::probes::CompareSpec;

use crate::PostError;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One run: where it is, and what was read (or why it could not be).
#[derive(Debug)]
pub struct Run {
    /// Label.
    pub label: String,
    /// Its case directory, when known.
    pub dir: Option<PathBuf>,
    /// Its report.json.
    pub report: PathBuf,
    /// The report, or why there is none and how to make it.
    pub data: Result<ReportJson, MissingReport>,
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
        Err(MissingReport::NoCaseDir {
            dir: case_arg,
            lines: lines.to_string(),
        })
    } else if !report.is_file() {
        let how = match &spec.report {
            // <out>/report/report.json: post --out <out>
            Some(r) => format!(
                "write it with `post {lines} --case {case_arg} --out {}`",
                show(r.parent().unwrap_or(Path::new(".")))
            ),
            None => format!("write it with `post {lines} --case {case_arg}`"),
        };
        Err(MissingReport::NoReport {
            report: show(&report),
            how,
        })
    } else {
        ReportJson::read(&report).map_err(MissingReport::Unreadable)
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

/// Why a compared run has no report to read, and how to make it.
#[derive(Debug, thiserror::Error)]
pub enum MissingReport {
    /// Its case directory (as given) does not exist.
    #[error("no case directory {dir}: make it with `gencase CASE.yaml --dp DP --out {dir}`, run `solver {dir}`, then `post {lines} --case {dir}`")]
    NoCaseDir {
        /// The case directory as given.
        dir: String,
        /// The probes file as given.
        lines: String,
    },
    /// Its report.json does not exist.
    #[error("no report {report}: {how}")]
    NoReport {
        /// The report's path.
        report: String,
        /// How to write it.
        how: String,
    },
    /// Its report.json cannot be read.
    #[error(transparent)]
    Unreadable(#[from] crate::report_json::ReportReadError),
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
    let t = checks::trend(&b.distance(), &b.flow.u, min_spacing, false);
    (t.fraction, checks::rms(&b.flow.v) / vel_scale)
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
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Gauge positions of the H rows: every gauge of every run [m].
    pub gauge_x: Vec<f64>,
    /// One row per run, the main run first; missing runs with `found: false`.
    pub rows: Vec<Row>,
    /// What is missing or left out, and why.
    pub notes: Vec<String>,
    curves: Vec<Curves>,
    reference: Reference,
}

impl Comparison {
    /// Its table as report.json holds it.
    pub fn table(&self) -> ComparisonTable {
        ComparisonTable {
            gauge_x: self.gauge_x.clone(),
            rows: self.rows.clone(),
            notes: self.notes.clone(),
        }
    }
}

fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// Compares `runs` (the main run first) against the exact wave `reference`.
pub fn compare(runs: &[Run], reference: &Reference) -> Comparison {
    let mut notes = Vec::new();
    let gauge_x = gauge_positions(runs);
    let main_wave = runs.first().and_then(|r| r.data.as_ref().ok()?.wave);
    let mut rows = Vec::new();
    let mut curves = Vec::new();
    for run in runs {
        let mut row = empty_row(run, gauge_x.len());
        let d = match &run.data {
            Ok(d) => d,
            Err(m) => {
                notes.push(format!("`{}` is missing: {m}", run.label));
                row.missing = Some(m.to_string());
                rows.push(row);
                continue;
            }
        };
        fill_numbers(&mut row, d, &gauge_x);
        if let (Some(w), Some(m)) = (d.wave, main_wave) {
            if w != m {
                notes.push(format!(
                    "`{}` has another wave (H = {} m, T = {} s) than the first run's (H = {} m, T = {} s): the exact wave drawn is the first run's",
                    run.label, w.height, w.period, m.height, m.period
                ));
            }
        }
        let mut c = base_curves(&run.label, d);
        let lacks = lacking(d);
        if let Some(pa) = &d.phase_average {
            row.pa_bed_u_fraction = pa.value("bed_u_monotonic");
            row.pa_bed_v_rms = pa.value("v_zero_bed");
            row.pa_x = finite(pa.x);
        }
        bed_numbers(&mut row, &mut c, d, &run.label, &mut notes);
        if let Some(f) = &d.sph_lines {
            match f.crests.first() {
                Some(p) => c.crest_u = p.flow.u.iter().copied().zip(p.z.iter().copied()).collect(),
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

/// The gauge positions of the H rows: every gauge of every run read, once, in order (gauges
/// without a steady window in any run left out).
fn gauge_positions(runs: &[Run]) -> Vec<f64> {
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
    gauge_x
}

/// A run's row before its report is read: its label, paths and case settings.
fn empty_row(run: &Run, gauges: usize) -> Row {
    Row {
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
        heights: vec![None; gauges],
        checks_passed: None,
        checks_applicable: None,
        bed_line: None,
        bed_u_fraction: None,
        bed_v_rms: None,
        bed_from: None,
        pa_bed_u_fraction: None,
        pa_bed_v_rms: None,
        pa_x: None,
    }
}

/// Fills the row of a run whose report `d` was read: its case, times, crests and troughs,
/// spacing, generation, H at each of `gauge_x` and its checks' count.
fn fill_numbers(row: &mut Row, d: &ReportJson, gauge_x: &[f64]) {
    row.found = true;
    row.case = (!d.case.is_empty()).then(|| d.case.clone());
    row.dp = row.dp.or(finite(d.dp));
    row.time = finite(d.time);
    row.crests = d.extrema.iter().filter(|e| e.crest).map(|e| e.x).collect();
    row.troughs = d.extrema.iter().filter(|e| !e.crest).map(|e| e.x).collect();
    row.mean_spacing = finite(d.mean_spacing);
    row.generation = d.generation.and_then(finite);
    for g in &d.gauges {
        if let Some(k) = gauge_x.iter().position(|x| (x - g.x).abs() < 1e-9) {
            row.heights[k] = finite(g.height);
        }
    }
    if !d.checks.is_empty() {
        let applicable: Vec<&checks::Check> =
            d.checks.iter().filter(|c| !c.items.is_empty()).collect();
        row.checks_applicable = Some(applicable.len());
        row.checks_passed = Some(applicable.iter().filter(|c| c.pass).count());
    }
}

/// The run's surface and H curves (the bed and crest curves are added later).
fn base_curves(label: &str, d: &ReportJson) -> Curves {
    Curves {
        label: label.to_string(),
        time: d.time,
        surface: d.surface.clone().unwrap_or_default(),
        heights: d
            .gauges
            .iter()
            .map(|g| (g.x, g.height))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect(),
        ..Default::default()
    }
}

/// What an older report lacks of the samples the plots need.
fn lacking(d: &ReportJson) -> Vec<&'static str> {
    let mut lacks = Vec::new();
    if d.surface.is_none() {
        lacks.push("the sampled surface");
    }
    if d.sph_lines.is_none() {
        lacks.push("the bed line's and the profiles' samples");
    }
    lacks
}

/// The bed line's numbers and curves from the report's first bed line; without one, the
/// numbers of an older report's checks (and a note where the report has lines but no bed).
fn bed_numbers(
    row: &mut Row,
    c: &mut Curves,
    d: &ReportJson,
    label: &str,
    notes: &mut Vec<String>,
) {
    if let Some(b) = d.sph_lines.as_ref().and_then(|f| f.beds.first()) {
        let vel_scale = d.vel_scale();
        let min_spacing = d.settings.map_or(0.0, |s| s.min_spacing);
        let (frac, vr) = bed_stats(b, min_spacing, vel_scale);
        row.bed_line = Some(b.label.clone());
        row.bed_u_fraction = finite(frac);
        row.bed_v_rms = finite(vr);
        row.bed_from = Some("samples".into());
        let s = normalised(&b.x);
        c.bed_u = s.iter().copied().zip(b.flow.u.iter().copied()).collect();
        c.bed_v = s.iter().copied().zip(b.flow.v.iter().copied()).collect();
        return;
    }
    if d.sph_lines.is_some() {
        notes.push(format!(
            "`{label}`: no bed line (no crest followed by a trough in its x_range)"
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

#[cfg(test)]
mod tests;
