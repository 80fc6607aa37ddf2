//! The `report:` section of the probes file and its `compare:` list: their schema and the
//! checks that need no frames (the report itself is [`crate::report`], the comparison
//! [`crate::compare`]).
//!
//! As in `schema.rs`, a key left out of an `Option` field reads as `None` without
//! `#[serde(default)]`.

// `!(b > a)` also rejects NaN, on purpose.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::{
    check_count, profile_count_message, spaced_len, Source, TimeRef, WindowSpec, MAX_PROFILE_POINTS,
};
use flume_core::streamfn::Current;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The `report:` section of the probes file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSpec {
    /// Analysis time: seconds, `end` or `end - SECONDS` ([`TimeRef`]; the
    /// nearest output time is used); the paper's is 16.78 s, `end - 0.22` of its 17 s run.
    pub time: TimeRef,
    /// `[x_from, x_to]` [m] along the flat bed: crests, troughs and the phase fit.
    pub x_range: [f64; 2],
    /// Spacing of the elevation along x [m] (default dp).
    pub spacing: Option<f64>,
    /// The elevation set whose gauges give H, T and the reflection (none: no gauge section).
    pub gauges: Option<String>,
    /// The wave (default: the case's paddle): `{height, period}`.
    pub wave: Option<WaveSpec>,
    /// Mean-current convention of the exact wave: `mass_transport` (default: no net flux, as
    /// in a closed flume) or `eulerian` (zero mean current).
    #[serde(default)]
    pub current: CurrentSpec,
    /// Fourier modes of the stream-function solution (default 24).
    #[serde(default = "d_modes")]
    pub modes: usize,
    /// Where the reflection of the wave front starts [m] (the beach's toe; default the
    /// domain's end, which is later: give it).
    pub reflection_x: Option<f64>,
    /// One window `[t_from, t_to]` (seconds, `end` or `end - SECONDS`) for every gauge
    /// instead of the formula; `steady` (the default) is the formula, per gauge.
    pub window: Option<WindowSpec>,
    /// The paper's crest and trough positions, for the table.
    pub paper: Option<PaperSpec>,
    /// Points on each profile under a crest or trough (default 40).
    #[serde(default = "d_count")]
    pub profile_count: usize,
    /// Points on each bed line from a crest to the next trough (default 40).
    #[serde(default = "d_count")]
    pub bed_count: usize,
    /// Bed lines' height above the bed's interface, in h (default 1).
    #[serde(default = "d_one")]
    pub height_h: f64,
    /// Thinning distance of the trend checks, in h (default 2, the least allowed).
    #[serde(default = "d_two")]
    pub spacing_h: f64,
    /// Fraction of consecutive samples in order for a trend to hold (default 0.9).
    #[serde(default = "d_fraction")]
    pub min_fraction: f64,
    /// RMS(v) / ((H/2) omega) below which v = 0 holds (default 0.1).
    #[serde(default = "d_vtol")]
    pub v_tolerance: f64,
    /// |p at the surface| / (rho g H) below which the surface minimum holds (default 0.1).
    #[serde(default = "d_vtol")]
    pub p_surface_tolerance: f64,
    /// Profiles phase-averaged at a fixed x over several periods (the clean comparison).
    pub phase_average: Option<PhaseAverageSpec>,
    /// This run's label in the comparison (default the case directory's name).
    pub label: Option<String>,
    /// Other runs to compare with, each `{dir, label}` or `{report, label}`
    /// ([`crate::compare`]): their figures on this report's plots and a table of their
    /// numbers (a run not there yet is listed as missing).
    #[serde(default)]
    pub compare: Vec<CompareSpec>,
}

/// Phase-averaged profiles at a fixed x: every frame in the window is sampled on a vertical
/// line, and at each height u, v and p are fitted with a mean and four harmonics of the wave
/// period (least squares, [`crate::reflection::harmonic_fit`]), then evaluated at the crest's
/// and the trough's phase (from the same fit of the elevation there). Heights that are dry
/// in any frame of the window are left out.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhaseAverageSpec {
    /// Position [m].
    pub x: f64,
    /// `[t_from, t_to]` (seconds, `end` or `end - SECONDS`), or `steady` (the default: the
    /// steady window at x, as for the gauges).
    pub window: Option<WindowSpec>,
    /// Points on the vertical line (default 40), from the bed line's height to d + H.
    #[serde(default = "d_count")]
    pub count: usize,
}

fn d_modes() -> usize {
    24
}
fn d_count() -> usize {
    40
}
fn d_one() -> f64 {
    1.0
}
fn d_two() -> f64 {
    2.0
}
fn d_fraction() -> f64 {
    0.9
}
fn d_vtol() -> f64 {
    0.1
}

/// The wave's height and period.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct WaveSpec {
    /// Wave height H [m].
    pub height: f64,
    /// Period T [s].
    pub period: f64,
}

/// The paper's Table 1.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
#[serde(default, deny_unknown_fields)]
pub struct PaperSpec {
    /// Crest positions [m].
    pub crests: Vec<f64>,
    /// Trough positions [m].
    pub troughs: Vec<f64>,
}

/// Mean-current convention of the exact wave.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CurrentSpec {
    /// Zero mass transport.
    #[default]
    MassTransport,
    /// Zero Eulerian mean current.
    Eulerian,
}

impl CurrentSpec {
    /// The stream-function solver's convention.
    pub fn current(self) -> Current {
        match self {
            Self::MassTransport => Current::MassTransport,
            Self::Eulerian => Current::Eulerian,
        }
    }
    /// The convention in words, for the report.
    pub fn describe(self) -> &'static str {
        match self {
            Self::MassTransport => {
                "zero mass transport (no net flux, as in a closed flume; Stokes' second definition)"
            }
            Self::Eulerian => "zero Eulerian mean current (Stokes' first definition)",
        }
    }
}

/// Checks what can be checked without the frames.
pub fn validate_report(r: &ReportSpec, src: &Source) -> Result<(), flume_core::case::CaseError> {
    let bad = |k: &str, m: &str| Err(src.err(&format!("report.{k}"), m.to_string()));
    if !r.time.is_finite() {
        return bad(
            "time",
            &format!(
                "{} is not a time: give a finite time in seconds, `end` or `end - SECONDS`",
                r.time.describe()
            ),
        );
    }
    if !(r.x_range[1] > r.x_range[0]) {
        return bad("x_range", "expected [from, to] with to > from");
    }
    if r.spacing.is_some_and(|s| !(s.is_finite() && s > 0.0)) {
        return bad("spacing", "must be a positive length [m]");
    }
    if let Some(s) = r.spacing {
        let n = spaced_len(r.x_range[0], r.x_range[1], None, Some(s));
        if let Err(m) = check_count(
            n,
            &format!("the elevation search along x_range (spacing {s} m)"),
        ) {
            return bad("spacing", &format!("{m}: raise it"));
        }
    }
    for (k, n) in [
        ("profile_count", r.profile_count),
        ("bed_count", r.bed_count),
    ] {
        if n > MAX_PROFILE_POINTS {
            return bad(k, &profile_count_message(n));
        }
    }
    if r.reflection_x.is_some_and(|x| !x.is_finite()) {
        return bad("reflection_x", "must be a finite position [m]");
    }
    if !(4..=64).contains(&r.modes) {
        return bad("modes", "expected 4 to 64 Fourier modes");
    }
    if r.profile_count < 3 || r.bed_count < 3 {
        return bad(
            "profile_count",
            "profiles and bed lines need at least 3 points",
        );
    }
    if !(r.spacing_h >= 2.0 && r.spacing_h.is_finite()) {
        return bad(
            "spacing_h",
            "trends are sampled at least 2h apart (finer samples only measure noise)",
        );
    }
    if !(r.min_fraction > 0.0 && r.min_fraction <= 1.0) {
        return bad("min_fraction", "expected a fraction in (0, 1]");
    }
    if !(r.v_tolerance > 0.0
        && r.p_surface_tolerance > 0.0
        && r.height_h >= 0.0
        && r.height_h.is_finite())
    {
        return bad("v_tolerance", "tolerances must be > 0 and height_h >= 0");
    }
    if let Some(w) = r.wave {
        if !(w.height > 0.0 && w.period > 0.0 && w.height.is_finite() && w.period.is_finite()) {
            return bad("wave", "height and period must be finite and > 0");
        }
    }
    if let Some(w) = r.window {
        if let Err(m) = w.check() {
            return bad("window", &m.to_string());
        }
    }
    if r.label.as_ref().is_some_and(|l| l.trim().is_empty()) {
        return bad("label", "give a label or leave the key out");
    }
    validate_compare(&r.compare, r.label.as_deref(), src)?;
    if let Some(pa) = &r.phase_average {
        if let Some(Err(m)) = pa.window.map(|w| w.check()) {
            return bad("phase_average.window", &m.to_string());
        }
        if pa.count < 3 {
            return bad("phase_average.count", "at least 3 points");
        }
        if pa.count > MAX_PROFILE_POINTS {
            return bad("phase_average.count", &profile_count_message(pa.count));
        }
        if !pa.x.is_finite() {
            return bad("phase_average.x", "must be a finite position [m]");
        }
    }
    Ok(())
}

/// One run to compare with, as written under `report.compare:`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CompareSpec {
    /// The run's case directory (relative to the current directory, or absolute); its report
    /// is `<dir>/post/report/report.json` unless `report` is given, its settings from
    /// `<dir>/case.yaml`.
    pub dir: Option<PathBuf>,
    /// The run's report directory (holding report.json), e.g. one written with `post --out`.
    pub report: Option<PathBuf>,
    /// The legend and table label (`dp 0.04`).
    pub label: String,
}

/// Checks the `compare:` list: labels given and distinct, each entry with a `dir` or a
/// `report`.
pub fn validate_compare(
    list: &[CompareSpec],
    main_label: Option<&str>,
    src: &Source,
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
