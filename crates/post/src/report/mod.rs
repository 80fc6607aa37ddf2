//! The paper-reproduction report (`report:` in the probes file): `<out>/report/report.md` with
//! the plots it links, `report.json` (every number in it), `checks.csv`, `extrema.csv` and
//! `gauges.csv`.
//!
//! What it holds, against the exact steady nonlinear wave (`flume_core::streamfn`, the case's
//! d and T, H nominal and H measured locally, mean-current convention stated) and second-order
//! Stokes theory:
//! 1. the surface along the flume at the analysis time (the paper's Fig. 3), crests and troughs
//!    next to the paper's, crest spacings against the wavelengths, and a fitted phase: the
//!    shift x0 minimising sum (eta_i - eta_exact(x_i - x0))^2 over the flat bed;
//! 2. wave height and period at each elevation gauge over its steady window, from
//!    `ramp + (x - x_paddle) / c_g + 2 T` (the front travels at the linear group velocity,
//!    then two periods to settle) to `(2 x_r - x) / c_g` (the front's reflection from `x_r`,
//!    the beach's toe: the earliest the beach can send it back), the generation check (H one
//!    to two wavelengths from the paddle against the target) and the reflection coefficient by
//!    two gauges (Goda & Suzuki 1976, [`crate::reflection`]);
//! 3. profiles under crests and troughs and along the bed (the paper's Figs. 9 to 14);
//! 4. Constantin's results checked one by one ([`crate::checks`]) on the SPH profiles and, as a
//!    sanity column, on the exact wave sampled the same way (they must all pass there).
//! 5. with `compare:`, other runs (a dp series, other settings) on the same plots and in one
//!    table ([`crate::compare`]).
//!
//! report.json holds every number of the report and the samples the comparison overlays (the
//! surface, the profiles and the bed lines; NaN is written as null).

// `!(b > a)` also rejects NaN, on purpose.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod build;
mod exact;
mod figs;
mod phase;
mod theory;
mod write;

pub use build::build;
pub use exact::exact_field;
pub use theory::{fit_shift, steady_at, steady_window, stokes2_velocity, wave_params, window_at};
pub use write::write;

use exact::*;
use phase::*;
use write::f4;

pub use crate::probes::{CurrentSpec, PaperSpec, PhaseAverageSpec, ReportSpec, WaveSpec};
use crate::report_json::{CaseInfo, RunReport};
pub use crate::report_json::{ExtremumRow, GaugeRow, PhaseFit, ProfileRow, Skipped};

use crate::analysis::{self, CrestResult, ZeroCrossing};
use crate::checks::{self, BedLine, Check, Field, Profile, Settings};
use crate::csv_out::{fmt_coord, fmt_num, fmt_value, write_table};
use crate::plot::{self, Chart, Curve};
use crate::reflection::{self, Reflection};
use crate::PostError;
use flume_core::streamfn::StreamWave;
use flume_core::waves::{stokes2_eta, LinearWave};
use flume_core::ResolvedCase;
use serde::Serialize;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The whole report.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The layout's version, [`crate::report_json::VERSION`].
    pub version: u32,
    /// Case name.
    pub case: String,
    /// The run's label in a comparison (`report.label`, default the case directory's name).
    pub label: String,
    /// The run's settings (dp, particles, boundary, diffusion), for comparisons.
    pub run_info: CaseInfo,
    /// Frame time used [s].
    pub time: f64,
    /// dp [m].
    pub dp: f64,
    /// h [m].
    pub h: f64,
    /// Still-water depth [m].
    pub depth: f64,
    /// H and T.
    pub wave: WaveSpec,
    /// The exact wave's convention.
    pub current: String,
    /// Linear wavelength [m].
    pub linear_length: f64,
    /// Linear group velocity [m/s].
    pub group_velocity: f64,
    /// The exact wave's wavelength [m].
    pub exact_length: f64,
    /// Its celerity [m/s].
    pub exact_celerity: f64,
    /// Its crest elevation [m].
    pub exact_crest: f64,
    /// Its trough elevation [m].
    pub exact_trough: f64,
    /// Second-order Stokes crest [m].
    pub stokes_crest: f64,
    /// Second-order Stokes trough [m].
    pub stokes_trough: f64,
    /// Crests and troughs.
    pub extrema: Vec<ExtremumRow>,
    /// Mean crest-to-crest and trough-to-trough spacing [m] (NaN with fewer than two).
    pub mean_spacing: f64,
    /// All spacings between consecutive crests and between consecutive troughs [m].
    pub spacings: Vec<f64>,
    /// The fitted phase.
    pub phase: Option<PhaseFit>,
    /// The gauges' steady-window formula, in words.
    pub window_rule: String,
    /// Gauges.
    pub gauges: Vec<GaugeRow>,
    /// H / H_target one to two wavelengths from the paddle (the generation check).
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
    pub settings: Settings,
    /// Notes (what could not be done and why).
    pub notes: Vec<String>,
    /// Sections skipped because this run cannot support them (each also warned on stderr).
    pub skipped: Vec<Skipped>,
    /// `report.time` as written in the probes file (`16.78`, `end - 0.22`).
    pub time_spec: String,
    /// The comparison with other runs (`report.compare`).
    pub comparison: Option<crate::compare::Comparison>,
    /// The sampled surface at the analysis time, (x, eta) [m] (null: no surface found).
    pub surface: Vec<(f64, f64)>,
    /// The SPH profiles under the crests and troughs and the bed lines (null: no fluid).
    #[serde(rename = "sph_lines")]
    sph: Field,
    #[serde(skip)]
    exact_field: Field,
    #[serde(skip)]
    exact_nominal: Vec<Profile>,
    #[serde(skip)]
    exact_local: Vec<Profile>,
    #[serde(skip)]
    stokes: Vec<Profile>,
    #[serde(skip)]
    bed_exact: Vec<BedLine>,
    #[serde(skip)]
    bed_exact_local: Vec<BedLine>,
    #[serde(skip)]
    curves_exact: Vec<(f64, f64)>,
    #[serde(skip)]
    curves_stokes: Vec<(f64, f64)>,
    /// Decimals of times in plot titles, from the output interval ([`crate::plot::series_digits`]).
    #[serde(skip)]
    pub time_digits: usize,
}

/// One gauge's elevation series.
pub struct GaugeSeries<'a> {
    /// Position [m].
    pub x: f64,
    /// eta at each output time [m] (NaN: no surface found).
    pub eta: &'a [f64],
}

/// Everything [`build`] reads.
pub struct Inputs<'a> {
    /// The case.
    pub case: &'a ResolvedCase,
    /// The section.
    pub spec: &'a ReportSpec,
    /// The crest analysis at the report's time.
    pub crests: &'a CrestResult,
    /// Output times of the gauge series [s].
    pub times: &'a [f64],
    /// The gauges.
    pub gauges: Vec<GaugeSeries<'a>>,
    /// Samples for the phase-averaged profiles.
    pub phase: Option<PhaseSamples>,
    /// The run's last output time [s] (what `end` means).
    pub run_end: f64,
    /// Sections already skipped while sampling (a phase average without enough frames).
    pub skipped: Vec<Skipped>,
}

/// A vertical line at a fixed x sampled on every frame of a window.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseSamples {
    /// Position [m].
    pub x: f64,
    /// The window [s].
    pub window: [f64; 2],
    /// Heights [m].
    pub z: Vec<f64>,
    /// Frame times [s].
    pub times: Vec<f64>,
    /// Elevation at x per frame [m].
    pub eta: Vec<f64>,
    /// u per frame and height [m/s].
    pub u: Vec<Vec<f64>>,
    /// v per frame and height [m/s].
    pub v: Vec<Vec<f64>>,
    /// p per frame and height [Pa].
    pub p: Vec<Vec<f64>>,
}

/// The phase-averaged profiles and their comparison.
#[derive(Debug, Clone, Serialize)]
pub struct PhaseAverage {
    /// Position [m].
    pub x: f64,
    /// Window [s].
    pub window: [f64; 2],
    /// Frames in it.
    pub frames: usize,
    /// Crest elevation of the fitted elevation [m].
    pub crest_eta: f64,
    /// Trough elevation [m].
    pub trough_eta: f64,
    /// Their difference: the local wave height [m].
    pub local_height: f64,
    /// Crest and trough profiles against the exact wave.
    pub rows: Vec<ProfileRow>,
    /// Constantin's checks that apply to the phase-averaged lines (no surface sample).
    pub checks: Vec<Check>,
    /// The bed line from the crest to the trough, phase-averaged at the bed line's height:
    /// the crest at the phase average's x, the trough behind it (x decreasing by the distance
    /// the wave travels after the crest's phase).
    pub bed: Option<BedLine>,
    #[serde(skip)]
    sph: Vec<Profile>,
    #[serde(skip)]
    nominal: Vec<Profile>,
    #[serde(skip)]
    local: Vec<Profile>,
    /// The exact bed line for H nominal and H local, sampled alike.
    #[serde(skip)]
    bed_exact: Vec<BedLine>,
}

impl Report {
    /// This report as a compared run reads it back from report.json.
    pub fn as_run(&self) -> RunReport {
        serde_json::to_value(self)
            .ok()
            .and_then(|v| serde_json::from_value(v).ok())
            .unwrap_or_default()
    }

    /// The exact wave for the comparison's plots: crest and trough levels, the target H,
    /// its bed line from crest to trough and its profile under the crest.
    pub fn reference(&self) -> crate::compare::Reference {
        crate::compare::Reference {
            crest: self.exact_crest,
            trough: self.exact_trough,
            height: self.wave.height,
            bed: self.exact_field.beds.first().cloned(),
            crest_profile: self.exact_field.crests.first().cloned(),
        }
    }
}

/// A few lines for the summary.
pub fn summary(r: &Report) -> String {
    let mut s = String::new();
    let pass = |cs: &[Check]| cs.iter().filter(|c| c.pass).count();
    let _ = writeln!(
        s,
        "\nreport at t = {} s: {} crests and troughs; mean spacing {} m (linear L {:.4}, exact L {:.4}); fitted phase x0 = {} m; Constantin's checks pass {}/{} on SPH, {}/{} on the exact wave",
        fmt_num(r.time),
        r.extrema.len(),
        f4(r.mean_spacing),
        r.linear_length,
        r.exact_length,
        r.phase.map_or("–".into(), |p| f4(p.x0)),
        pass(&r.checks),
        r.checks.len(),
        pass(&r.checks_exact),
        r.checks_exact.len()
    );
    s
}

#[cfg(test)]
mod tests;
