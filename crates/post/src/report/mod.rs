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
use crate::report_json::CaseInfo;
pub use crate::report_json::{
    ExtremumRow, GaugeRow, PhaseAverage, PhaseFit, ProfileRow, ReportJson, Skipped,
};

use crate::analysis::{self, CrestResult, ZeroCrossing};
use crate::checks::{self, BedLine, Check, Field, Flow, Profile, Settings};
use crate::csv_out::{fmt_coord, fmt_num, fmt_value, write_table};
use crate::plot::{self, Chart, Curve};
use crate::reflection::{self, Reflection};
use crate::PostError;
use flume_core::streamfn::StreamWave;
use flume_core::waves::{stokes2_eta, LinearWave};
use flume_core::ResolvedCase;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The whole report: report.json's document and what only the figures draw.
#[derive(Debug, Clone)]
pub struct Report {
    /// Every number of the report, as report.json holds it.
    pub json: ReportJson,
    /// The comparison with other runs (`report.compare`), with its curves; its table is also
    /// in `json` ([`Report::set_comparison`]).
    pub comparison: Option<crate::compare::Comparison>,
    /// The exact wave's profiles and bed lines sampled as SPH's (the comparison's reference).
    exact_field: Field,
    exact_nominal: Vec<Profile>,
    exact_local: Vec<Profile>,
    stokes: Vec<Profile>,
    bed_exact: Vec<BedLine>,
    bed_exact_local: Vec<BedLine>,
    curves_exact: Vec<(f64, f64)>,
    curves_stokes: Vec<(f64, f64)>,
    /// Decimals of times in plot titles, from the output interval ([`crate::plot::series_digits`]).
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

impl Report {
    /// This report as a compared run reads it back from report.json.
    pub fn as_run(&self) -> ReportJson {
        serde_json::to_value(&self.json)
            .ok()
            .and_then(|v| serde_json::from_value(v).ok())
            .unwrap_or_default()
    }

    /// The exact wave for the comparison's plots: crest and trough levels, the target H,
    /// its bed line from crest to trough and its profile under the crest.
    pub fn reference(&self) -> crate::compare::Reference {
        crate::compare::Reference {
            crest: self.json.exact_crest,
            trough: self.json.exact_trough,
            height: self.wave().height,
            bed: self.exact_field.beds.first().cloned(),
            crest_profile: self.exact_field.crests.first().cloned(),
        }
    }

    /// Sets the comparison, its table also into report.json's document.
    pub fn set_comparison(&mut self, c: crate::compare::Comparison) {
        self.json.comparison = Some(c.table());
        self.comparison = Some(c);
    }

    /// H and T compared with (a built report always has them; NaN otherwise).
    pub fn wave(&self) -> WaveSpec {
        self.json.wave.unwrap_or(WaveSpec {
            height: f64::NAN,
            period: f64::NAN,
        })
    }

    /// The SPH profiles and bed lines (empty where none were sampled).
    fn sph(&self) -> &Field {
        static NONE: Field = Field {
            crests: Vec::new(),
            troughs: Vec::new(),
            beds: Vec::new(),
        };
        self.json.sph_lines.as_ref().unwrap_or(&NONE)
    }

    /// The checks' thresholds' thinning distance [m].
    fn min_spacing(&self) -> f64 {
        self.json.settings.map_or(f64::NAN, |s| s.min_spacing)
    }
}

/// A few lines for the summary.
pub fn summary(r: &Report) -> String {
    let r = &r.json;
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
