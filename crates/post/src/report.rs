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

use crate::analysis::{self, CrestResult, WaveStats, ZeroCrossing};
use crate::checks::{self, BedLine, Check, Field, Profile, Settings};
use crate::csv_out::{fmt_coord, fmt_num, fmt_value, write_table};
use crate::plot::{self, Chart, Curve};
use crate::probes::{TimeRef, WindowSpec};
use crate::reflection::{self, Reflection};
use crate::PostError;
use flume_core::streamfn::{Current, StreamWave};
use flume_core::waves::{stokes2_eta, LinearWave};
use flume_core::ResolvedCase;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The `report:` section of the probes file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReportSpec {
    /// Analysis time: seconds, `end` or `end - SECONDS` ([`crate::probes::TimeRef`]; the
    /// nearest output time is used); the paper's is 16.78 s, `end - 0.22` of its 17 s run.
    pub time: TimeRef,
    /// `[x_from, x_to]` [m] along the flat bed: crests, troughs and the phase fit.
    pub x_range: [f64; 2],
    /// Spacing of the elevation along x [m] (default dp).
    #[serde(default)]
    pub spacing: Option<f64>,
    /// The elevation set whose gauges give H, T and the reflection (none: no gauge section).
    #[serde(default)]
    pub gauges: Option<String>,
    /// The wave (default: the case's paddle): `{height, period}`.
    #[serde(default)]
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
    #[serde(default)]
    pub reflection_x: Option<f64>,
    /// One window `[t_from, t_to]` (seconds, `end` or `end - SECONDS`) for every gauge
    /// instead of the formula; `steady` (the default) is the formula, per gauge.
    #[serde(default)]
    pub window: Option<WindowSpec>,
    /// The paper's crest and trough positions, for the table.
    #[serde(default)]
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
    #[serde(default)]
    pub phase_average: Option<PhaseAverageSpec>,
    /// This run's label in the comparison (default the case directory's name).
    #[serde(default)]
    pub label: Option<String>,
    /// Other runs to compare with, each `{dir, label}` or `{report, label}`
    /// ([`crate::compare`]): their figures on this report's plots and a table of their
    /// numbers (a run not there yet is listed as missing).
    #[serde(default)]
    pub compare: Vec<crate::compare::CompareSpec>,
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
    #[serde(default)]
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
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PaperSpec {
    /// Crest positions [m].
    #[serde(default)]
    pub crests: Vec<f64>,
    /// Trough positions [m].
    #[serde(default)]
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
    fn current(self) -> Current {
        match self {
            Self::MassTransport => Current::MassTransport,
            Self::Eulerian => Current::Eulerian,
        }
    }
    fn describe(self) -> &'static str {
        match self {
            Self::MassTransport => {
                "zero mass transport (no net flux, as in a closed flume; Stokes' second definition)"
            }
            Self::Eulerian => "zero Eulerian mean current (Stokes' first definition)",
        }
    }
}

/// Checks what can be checked without the frames.
pub fn validate(
    r: &ReportSpec,
    src: &crate::probes::Source,
) -> Result<(), flume_core::case::CaseError> {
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
        let n = crate::probes::spaced_len(r.x_range[0], r.x_range[1], None, Some(s));
        if let Err(m) = crate::probes::check_count(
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
        if n > crate::probes::MAX_PROFILE_POINTS {
            return bad(k, &crate::probes::profile_count_message(n));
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
            return bad("window", &m);
        }
    }
    if r.label.as_ref().is_some_and(|l| l.trim().is_empty()) {
        return bad("label", "give a label or leave the key out");
    }
    crate::compare::validate(&r.compare, r.label.as_deref(), src)?;
    if let Some(pa) = &r.phase_average {
        if let Some(Err(m)) = pa.window.map(|w| w.check()) {
            return bad("phase_average.window", &m);
        }
        if pa.count < 3 {
            return bad("phase_average.count", "at least 3 points");
        }
        if pa.count > crate::probes::MAX_PROFILE_POINTS {
            return bad(
                "phase_average.count",
                &crate::probes::profile_count_message(pa.count),
            );
        }
        if !pa.x.is_finite() {
            return bad("phase_average.x", "must be a finite position [m]");
        }
    }
    Ok(())
}

/// The report's wave: `report.wave`, else the case's paddle's.
pub fn wave_params(spec: &ReportSpec, case: &ResolvedCase) -> Option<WaveSpec> {
    spec.wave.or(case.paddle.map(|p| WaveSpec {
        height: p.wave_height,
        period: p.period,
    }))
}

/// The steady window at `x`: `report.window` if given, else [`steady_window`] for the case's
/// paddle (x, ramp), the linear group velocity and `report.reflection_x` (default the
/// domain's end), clipped to `[t_first, t_last]`.
pub fn window_at(
    spec: &ReportSpec,
    case: &ResolvedCase,
    wave: WaveSpec,
    x: f64,
    t_first: f64,
    t_last: f64,
) -> [f64; 2] {
    if let Some(w) = spec.window.and_then(|w| w.range(t_last)) {
        return w;
    }
    steady_at(case, wave.period, x, spec.reflection_x, t_first, t_last)
}

/// The steady window at `x` ([`steady_window`]) for the case's paddle (its x and ramp), the
/// linear group velocity of period `period` in the still-water depth, and the reflection from
/// `reflection_x` (default the domain's end), clipped to `[t_first, t_last]`: what `window:
/// steady` resolves to.
pub fn steady_at(
    case: &ResolvedCase,
    period: f64,
    x: f64,
    reflection_x: Option<f64>,
    t_first: f64,
    t_last: f64,
) -> [f64; 2] {
    let lin = LinearWave::new(period, crate::sample::eta_reference(case), case.constants.g);
    let (x_paddle, ramp) = case.paddle.map_or((0.0, 0.0), |p| (p.x0, p.law.ramp_time));
    let x_r = reflection_x.unwrap_or(case.domain.max[0]);
    steady_window(
        x,
        x_paddle,
        ramp,
        lin.group_velocity,
        period,
        x_r,
        t_first,
        t_last,
    )
}

/// A periodic function tabulated over one period, linearly interpolated (for the phase fit:
/// the exact wave's surface costs a Newton solve per point).
struct Periodic {
    l: f64,
    vals: Vec<f64>,
}

impl Periodic {
    fn new(l: f64, n: usize, f: impl Fn(f64) -> f64) -> Self {
        Self {
            l,
            vals: (0..=n).map(|i| f(l * i as f64 / n as f64)).collect(),
        }
    }
    fn at(&self, x: f64) -> f64 {
        let n = self.vals.len() - 1;
        let s = x.rem_euclid(self.l) / self.l * n as f64;
        let i = (s.floor() as usize).min(n - 1);
        let f = s - i as f64;
        self.vals[i] * (1.0 - f) + self.vals[i + 1] * f
    }
}

/// The shift x0 in [0, L) minimising `sum (eta_i - f(x_i - x0))^2` for an L-periodic `f` with
/// its crest at 0 (so crests lie at x0 + n L): a scan at L/400 refined by golden section.
/// Returns (x0, RMS residual); None without at least 3 finite samples.
pub fn fit_shift(xs: &[f64], eta: &[f64], l: f64, f: impl Fn(f64) -> f64) -> Option<(f64, f64)> {
    let pts: Vec<(f64, f64)> = xs
        .iter()
        .zip(eta)
        .filter(|(x, e)| x.is_finite() && e.is_finite())
        .map(|(x, e)| (*x, *e))
        .collect();
    if pts.len() < 3 {
        return None;
    }
    let table = Periodic::new(l, 4096, f);
    let cost = |x0: f64| -> f64 {
        pts.iter()
            .map(|(x, e)| (e - table.at(x - x0)).powi(2))
            .sum()
    };
    let n = 400;
    let step = l / n as f64;
    let best = (0..n)
        .map(|i| i as f64 * step)
        .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))?;
    let (mut a, mut b) = (best - step, best + step);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (cost(c), cost(d));
    for _ in 0..80 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = cost(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = cost(d);
        }
    }
    let x0 = (0.5 * (a + b)).rem_euclid(l);
    Some((x0, (cost(x0) / pts.len() as f64).sqrt()))
}

/// A gauge's steady window: from `ramp + (x - x_paddle) / cg + 2 T` to
/// `(2 x_r - x_paddle - x) / cg` (the reflection of the front from `x_r`), clipped to the
/// frames' times `[t_first, t_last]`.
#[allow(clippy::too_many_arguments)]
pub fn steady_window(
    x: f64,
    x_paddle: f64,
    ramp: f64,
    cg: f64,
    period: f64,
    x_r: f64,
    t_first: f64,
    t_last: f64,
) -> [f64; 2] {
    let from = ramp + (x - x_paddle) / cg + 2.0 * period;
    let to = (2.0 * x_r - x_paddle - x) / cg;
    [from.max(t_first), to.min(t_last)]
}

/// Second-order Stokes velocity (u, w) at phase `theta = k x - omega t` and height `z` above
/// the bed (no stretching above still water) [m/s].
pub fn stokes2_velocity(height: f64, wave: &LinearWave, theta: f64, z: f64) -> (f64, f64) {
    let (k, w, d) = (wave.k, wave.omega, wave.depth);
    let a1 = 0.5 * height * w / (k * d).sinh();
    let a2 = 3.0 / 16.0 * w * k * height * height / (k * d).sinh().powi(4);
    (
        a1 * (k * z).cosh() * theta.cos() + a2 * (2.0 * k * z).cosh() * (2.0 * theta).cos(),
        a1 * (k * z).sinh() * theta.sin() + a2 * (2.0 * k * z).sinh() * (2.0 * theta).sin(),
    )
}

/// One crest or trough of the report's table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExtremumRow {
    /// `crest1`, `trough1`, ...
    pub label: String,
    /// True for a crest.
    pub crest: bool,
    /// Position [m].
    pub x: f64,
    /// Elevation [m].
    pub eta: f64,
    /// The paper's nearest position of the same kind within half a wavelength [m].
    pub paper_x: Option<f64>,
    /// Where the fitted exact wave puts the nearest crest or trough [m].
    pub fitted_x: f64,
    /// Local wave height: a crest's eta less the mean of its neighbouring troughs' (or the
    /// neighbouring crests' mean less a trough's) [m].
    pub local_height: f64,
}

/// The phase fit of the surface.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PhaseFit {
    /// Shift x0 [m]: the exact wave's crests at x0 + n L.
    pub x0: f64,
    /// Phase k x0 [rad] (eta = eta_exact(theta), theta = k (x - x0)).
    pub phase: f64,
    /// RMS of eta - eta_exact(x - x0) [m].
    pub rms: f64,
    /// The same fit with second-order Stokes (linear L) [m].
    pub stokes_x0: f64,
    /// Its RMS residual [m].
    pub stokes_rms: f64,
}

/// Wave statistics at one gauge over its steady window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaugeRow {
    /// Gauge position [m].
    pub x: f64,
    /// The window [s]; empty (to <= from + 2T) when the reflection comes first.
    pub window: [f64; 2],
    /// Zero down-crossing statistics over it.
    #[serde(skip)]
    pub stats: WaveStats,
    /// Whole waves.
    pub waves: usize,
    /// Mean H [m].
    pub height: f64,
    /// Mean T [s].
    pub period: f64,
}

/// Profiles under one crest or trough against the theories.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileRow {
    /// Label.
    pub label: String,
    /// Position [m].
    pub x: f64,
    /// Local height used for the second exact wave [m].
    pub local_height: f64,
    /// RMS(u_SPH - u_exact) with H nominal, over the samples at least 2h below the surface
    /// [m/s].
    pub u_rms_nominal: f64,
    /// With H local [m/s].
    pub u_rms_local: f64,
    /// RMS(p_SPH - p_exact), H nominal [Pa].
    pub p_rms_nominal: f64,
    /// With H local [Pa].
    pub p_rms_local: f64,
    /// SPH u at the highest sample with fluid [m/s].
    pub u_top: f64,
    /// The exact u there, H nominal [m/s].
    pub u_top_exact: f64,
    /// Height of that sample [m].
    pub z_top: f64,
}

/// The whole report.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Case name.
    pub case: String,
    /// The run's label in a comparison (`report.label`, default the case directory's name).
    pub label: String,
    /// The run's settings (dp, particles, boundary, diffusion), for comparisons.
    pub run_info: crate::compare::CaseInfo,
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

/// A report section this run cannot support, and why (a short run: no steady window, fewer
/// than two periods of frames, no crest found). Written to report.md and report.json and
/// warned about once on stderr instead of a table of NaN.
#[derive(Debug, Clone, PartialEq, Serialize)]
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

/// Curves of quantity `k` (0: u, 1: v, 2: pressure) along labelled bed lines, x mapped by
/// `x_of`.
fn bed_curves(k: usize, lines: [(String, &BedLine); 3], x_of: impl Fn(f64) -> f64) -> Vec<Curve> {
    lines
        .into_iter()
        .map(|(label, bl)| Curve {
            label,
            points: bl
                .x
                .iter()
                .zip([&bl.u, &bl.v, &bl.p][k])
                .map(|(x, a)| (x_of(*x), *a))
                .collect(),
        })
        .collect()
}

/// Samples the exact wave (crest at x = `xc`, pointing along +x) like the SPH profiles.
fn exact_profile(
    w: &StreamWave,
    label: &str,
    x_phase: f64,
    x: f64,
    z: &[f64],
    rho: f64,
) -> Profile {
    let zs = w.surface(x_phase);
    let mut p = Profile {
        label: label.into(),
        x,
        z: z.to_vec(),
        surface: zs,
        ..Default::default()
    };
    for &zz in z {
        if zz <= zs + 1e-12 {
            let (u, v) = w.velocity(x_phase, zz);
            p.u.push(u);
            p.v.push(v);
            p.p.push(w.pressure(x_phase, zz, rho));
        } else {
            p.u.push(f64::NAN);
            p.v.push(f64::NAN);
            p.p.push(f64::NAN);
        }
    }
    p
}

fn exact_bed(w: &StreamWave, label: &str, x: &[f64], x_crest: f64, z: f64, rho: f64) -> BedLine {
    let mut b = BedLine {
        label: label.into(),
        z,
        x: x.to_vec(),
        ..Default::default()
    };
    for &xx in x {
        let (u, v) = w.velocity(xx - x_crest, z);
        b.u.push(u);
        b.v.push(v);
        b.p.push(w.pressure(xx - x_crest, z, rho));
    }
    b
}

/// The exact wave sampled as the report samples SPH: a profile under its crest (x = 0) and
/// its trough (L/2) with `n` points from `z0` to the surface, a bed line at `z0` from the
/// crest to the trough with `nb` points.
pub fn exact_field(w: &StreamWave, z0: f64, n: usize, nb: usize, rho: f64) -> Field {
    let l = w.wavelength();
    let zc = crate::probes::spaced(z0, w.surface(0.0), Some(n), None);
    let zt = crate::probes::spaced(z0, w.surface(0.5 * l), Some(n), None);
    let xb = crate::probes::spaced(0.0, 0.5 * l, Some(nb), None);
    Field {
        crests: vec![exact_profile(w, "crest", 0.0, 0.0, &zc, rho)],
        troughs: vec![exact_profile(w, "trough", 0.5 * l, 0.5 * l, &zt, rho)],
        beds: vec![exact_bed(w, "crest-trough", &xb, 0.0, z0, rho)],
    }
}

/// RMS of a - b over the samples with z at least `support` below `surface` (nearer it the
/// surface truncates the kernel and the Shepard sums read the particles below).
fn rms_diff(a: &[f64], b: &[f64], z: &[f64], surface: f64, support: f64) -> f64 {
    let d: Vec<f64> = a
        .iter()
        .zip(b)
        .zip(z)
        .filter(|(_, z)| **z <= surface - support)
        .map(|((x, y), _)| x - y)
        .collect();
    checks::rms(&d)
}

/// Builds the report (no files).
pub fn build(inp: &Inputs) -> Result<Report, PostError> {
    let case = inp.case;
    let spec = inp.spec;
    let c = inp.crests;
    let g = case.constants.g;
    let rho = case.constants.rho0;
    let depth = crate::sample::eta_reference(case);
    let Some(wave) = wave_params(spec, case) else {
        return Err(PostError::msg(
            "report: the case has no paddle, so give the wave as report.wave: {height, period}",
        ));
    };
    let (hh, tt) = (wave.height, wave.period);
    let solve = |h: f64| {
        StreamWave::solve(depth, h, tt, g, spec.current.current(), spec.modes).map_err(|e| {
            PostError::msg(format!(
                "report: the exact wave for H = {h} m, T = {tt} s, d = {depth} m: {e}"
            ))
        })
    };
    let exact = solve(hh)?;
    let lin = LinearWave::new(tt, depth, g);
    let l = exact.wavelength();
    let mut notes = Vec::new();

    // 1. crests and troughs, spacings, phase
    let ex = &c.extrema;
    let local_h: Vec<f64> = (0..ex.len())
        .map(|i| {
            let nb: Vec<f64> = [i.wrapping_sub(1), i + 1]
                .iter()
                .filter_map(|&j| ex.get(j))
                .filter(|o| o.crest != ex[i].crest)
                .map(|o| o.eta)
                .collect();
            if nb.is_empty() {
                return f64::NAN;
            }
            let m = nb.iter().sum::<f64>() / nb.len() as f64;
            (ex[i].eta - m).abs()
        })
        .collect();
    let xs: Vec<f64> = c.surface.iter().map(|p| p.0).collect();
    let es: Vec<f64> = c.surface.iter().map(|p| p.1).collect();
    let phase = fit_shift(&xs, &es, l, |x| exact.eta(x)).map(|(x0, r)| {
        let (sx0, sr) = fit_shift(&xs, &es, lin.length, |x| stokes2_eta(hh, &lin, lin.k * x))
            .unwrap_or((f64::NAN, f64::NAN));
        PhaseFit {
            x0,
            phase: 2.0 * PI * x0 / l,
            rms: r,
            stokes_x0: sx0,
            stokes_rms: sr,
        }
    });
    if phase.is_none() {
        notes.push("no surface found along x_range: no phase fit".into());
    }
    let mut extrema = Vec::new();
    for (i, e) in ex.iter().enumerate() {
        // the paper's nearest position of the same kind, within half a wavelength
        let paper_x = spec.paper.as_ref().and_then(|p| {
            if e.crest { &p.crests } else { &p.troughs }
                .iter()
                .copied()
                .filter(|px| (px - e.x).abs() < 0.5 * l)
                .min_by(|a, b| (a - e.x).abs().total_cmp(&(b - e.x).abs()))
        });
        let fitted_x = phase.map_or(f64::NAN, |p| {
            let off = if e.crest { 0.0 } else { 0.5 * l };
            let base = p.x0 + off;
            base + ((e.x - base) / l).round() * l
        });
        extrema.push(ExtremumRow {
            label: crate::crest_label(ex, i),
            crest: e.crest,
            x: e.x,
            eta: e.eta,
            paper_x,
            fitted_x,
            local_height: local_h[i],
        });
    }
    let mut spacings = Vec::new();
    for kind in [true, false] {
        let p: Vec<f64> = ex.iter().filter(|e| e.crest == kind).map(|e| e.x).collect();
        spacings.extend(p.windows(2).map(|w| w[1] - w[0]));
    }
    let mean_spacing = if spacings.is_empty() {
        f64::NAN
    } else {
        spacings.iter().sum::<f64>() / spacings.len() as f64
    };
    let stokes_crest = stokes2_eta(hh, &lin, 0.0);
    let stokes_trough = stokes2_eta(hh, &lin, PI);

    // 2. gauges
    let (x_paddle, ramp) = case.paddle.map_or((0.0, 0.0), |p| (p.x0, p.law.ramp_time));
    let x_r = spec.reflection_x.unwrap_or(case.domain.max[0]);
    if spec.reflection_x.is_none() && spec.window.is_none() && !inp.gauges.is_empty() {
        notes.push(format!("report.reflection_x not given: the beach's reflection is taken to start at the domain's end, x = {x_r} m (later than the beach's toe)"));
    }
    let cg = lin.group_velocity;
    let window_rule = match spec.window.and_then(|w| w.range(inp.run_end)) {
        Some(w) => format!("one window for every gauge, given in the probes file as {}: {} to {} s", spec.window.map(|w| w.describe()).unwrap_or_default(), fmt_coord(w[0]), fmt_coord(w[1])),
        None => format!(
            "from t = ramp + (x - x_paddle)/c_g + 2T = {} + (x - {})/{:.4} + {:.4} s (the front at the linear group velocity, then two periods) to t = (2 x_r - x_paddle - x)/c_g with x_r = {} m (the front's reflection from the beach's toe: the earliest it can return)",
            fmt_coord(ramp), fmt_coord(x_paddle), cg, 2.0 * tt, fmt_coord(x_r)
        ),
    };
    let (t_first, t_last) = (
        inp.times.first().copied().unwrap_or(0.0),
        inp.times.last().copied().unwrap_or(0.0),
    );
    let mut skipped = inp.skipped.clone();
    let mut gauges: Vec<GaugeRow> = inp
        .gauges
        .iter()
        .map(|gs| {
            let w = match spec.window.and_then(|w| w.range(inp.run_end)) {
                Some(w) => [w[0].max(t_first), w[1].min(t_last)],
                None => window_at(spec, case, wave, gs.x, t_first, t_last),
            };
            let stats = if w[1] > w[0] + 2.0 * tt {
                analysis::zero_crossing(inp.times, gs.eta, Some(w), ZeroCrossing::Down)
            } else {
                analysis::zero_crossing(&[], &[], None, ZeroCrossing::Down)
            };
            GaugeRow {
                x: gs.x,
                window: w,
                stats,
                waves: stats.waves,
                height: stats.height,
                period: stats.period,
            }
        })
        .collect();
    let gauges_ok = gauges.iter().any(|g| g.waves > 0);
    if !inp.gauges.is_empty() && !gauges_ok {
        let earliest = gauges
            .iter()
            .map(|g| g.window[0])
            .fold(f64::INFINITY, f64::min);
        skipped.push(Skipped::new(
            "gauges",
            format!(
                "no gauge has a whole wave in a steady window of more than two periods (T = {} s): the frames end at t = {} s, the earliest steady window starts at t = {} s; run longer for wave heights and periods at the gauges",
                fmt_num(tt),
                fmt_num(t_last),
                fmt_num(earliest)
            ),
        ));
        gauges.clear();
    }
    let gen: Vec<f64> = gauges
        .iter()
        .filter(|r| r.x >= x_paddle + l && r.x <= x_paddle + 2.0 * l && r.height.is_finite())
        .map(|r| r.height / hh)
        .collect();
    let generation = (!gen.is_empty()).then(|| gen.iter().sum::<f64>() / gen.len() as f64);
    if generation.is_none() && gauges_ok {
        notes.push(format!("no gauge with a steady window between one and two wavelengths from the paddle (x = {:.3} to {:.3} m): no generation check", x_paddle + l, x_paddle + 2.0 * l));
    }
    let omega = 2.0 * PI / tt;
    let mut refl = Vec::new();
    for (i, a) in gauges.iter().enumerate() {
        for b in gauges.iter().skip(i + 1) {
            let w = [a.window[0].max(b.window[0]), a.window[1].min(b.window[1])];
            if w[1] < w[0] + 2.0 * tt {
                continue;
            }
            let za = reflection::first_harmonic(inp.times, inp.gauges[i].eta, omega, w);
            let j = gauges.iter().position(|g| std::ptr::eq(g, b)).unwrap_or(0);
            let zb = reflection::first_harmonic(inp.times, inp.gauges[j].eta, omega, w);
            if let (Some(za), Some(zb)) = (za, zb) {
                if let Ok(r) = reflection::two_gauge(a.x, za, b.x, zb, exact.k) {
                    refl.push(r);
                    break;
                }
            }
        }
    }
    let kr = (!refl.is_empty()).then(|| refl.iter().map(|r| r.kr).sum::<f64>() / refl.len() as f64);
    if kr.is_none() && inp.gauges.len() >= 2 && !gauges_ok {
        skipped.push(Skipped::new(
            "reflection",
            "the two-gauge reflection needs the gauges' steady windows, and no gauge has one in this run (see gauges)",
        ));
    } else if kr.is_none() && inp.gauges.len() >= 2 {
        skipped.push(Skipped::new(
            "reflection",
            "no gauge pair 0.05 to 0.45 wavelengths apart with a common steady window of two periods: no reflection coefficient",
        ));
    }

    // 3. profiles
    let mut sph = Field::default();
    let mut exact_nominal = Vec::new();
    let mut exact_local = Vec::new();
    let mut stokes = Vec::new();
    let mut profiles = Vec::new();
    let mut local_cache: Vec<(f64, StreamWave)> = Vec::new();
    let support = 2.0 * case.derived.h;
    for (gi, e) in ex.iter().enumerate() {
        let pts: Vec<&analysis::ProfilePoint> =
            c.profiles.iter().filter(|q| q.group == gi).collect();
        let label = crate::crest_label(ex, gi);
        let pr = Profile {
            label: label.clone(),
            x: e.x,
            z: pts.iter().map(|q| q.z).collect(),
            u: pts.iter().map(|q| q.u).collect(),
            v: pts.iter().map(|q| q.v).collect(),
            p: pts.iter().map(|q| q.p).collect(),
            surface: depth + e.eta,
        };
        let ph = if e.crest { 0.0 } else { 0.5 * l };
        let nom = exact_profile(&exact, &label, ph, e.x, &pr.z, rho);
        let lh = local_h[gi];
        let loc_wave = if lh.is_finite() && lh > 0.0 {
            match local_cache.iter().position(|(h, _)| *h == lh) {
                Some(k) => Some(local_cache[k].1.clone()),
                None => match solve(lh) {
                    Ok(w) => {
                        local_cache.push((lh, w.clone()));
                        Some(w)
                    }
                    Err(err) => {
                        notes.push(format!("{label}: {err}"));
                        None
                    }
                },
            }
        } else {
            None
        };
        let loc = loc_wave.as_ref().map_or_else(
            || nom.clone(),
            |w| {
                exact_profile(
                    w,
                    &label,
                    if e.crest { 0.0 } else { 0.5 * w.wavelength() },
                    e.x,
                    &pr.z,
                    rho,
                )
            },
        );
        let th = if e.crest { 0.0 } else { PI };
        let mut st = Profile {
            label: label.clone(),
            x: e.x,
            z: pr.z.clone(),
            surface: depth + stokes2_eta(hh, &lin, th),
            ..Default::default()
        };
        for &z in &pr.z {
            let (u, v) = stokes2_velocity(hh, &lin, th, z);
            st.u.push(u);
            st.v.push(v);
            st.p.push(f64::NAN);
        }
        let top = (0..pr.z.len()).rev().find(|&i| pr.u[i].is_finite());
        profiles.push(ProfileRow {
            label: label.clone(),
            x: e.x,
            local_height: lh,
            u_rms_nominal: rms_diff(&pr.u, &nom.u, &pr.z, pr.surface, support),
            u_rms_local: rms_diff(&pr.u, &loc.u, &pr.z, pr.surface, support),
            p_rms_nominal: rms_diff(&pr.p, &nom.p, &pr.z, pr.surface, support),
            p_rms_local: rms_diff(&pr.p, &loc.p, &pr.z, pr.surface, support),
            u_top: top.map_or(f64::NAN, |i| pr.u[i]),
            // the exact u at that height, or at the exact surface when the SPH surface is higher
            u_top_exact: top.map_or(f64::NAN, |i| exact.velocity(ph, pr.z[i].min(nom.surface)).0),
            z_top: top.map_or(f64::NAN, |i| pr.z[i]),
        });
        if e.crest {
            sph.crests.push(pr);
        } else {
            sph.troughs.push(pr);
        }
        exact_nominal.push(nom);
        exact_local.push(loc);
        stokes.push(st);
    }
    let mut bed_exact = Vec::new();
    let mut bed_exact_local = Vec::new();
    let mut segs: Vec<usize> = c.bed.iter().map(|q| q.group).collect();
    segs.dedup();
    for gi in segs {
        let pts: Vec<&analysis::ProfilePoint> = c.bed.iter().filter(|q| q.group == gi).collect();
        let label = format!(
            "{}-{}",
            crate::crest_label(ex, gi),
            crate::crest_label(ex, gi + 1)
        );
        let b = BedLine {
            label: label.clone(),
            z: c.bed_z,
            x: pts.iter().map(|q| q.x).collect(),
            u: pts.iter().map(|q| q.u).collect(),
            v: pts.iter().map(|q| q.v).collect(),
            p: pts.iter().map(|q| q.p).collect(),
        };
        // the exact wave with its crest on this crest, its trough half its wavelength on
        let xc = ex[gi].x;
        bed_exact.push(exact_bed(&exact, &label, &b.x, xc, c.bed_z, rho));
        let lh = local_h[gi];
        let lw = local_cache.iter().find(|(h, _)| *h == lh).map(|p| &p.1);
        bed_exact_local.push(exact_bed(
            lw.unwrap_or(&exact),
            &label,
            &b.x,
            xc,
            c.bed_z,
            rho,
        ));
        sph.beds.push(b);
    }

    // 4. Constantin's checks
    let settings = Settings {
        min_spacing: spec.spacing_h * case.derived.h,
        min_fraction: spec.min_fraction,
        vel_scale: 0.5 * hh * omega,
        v_tolerance: spec.v_tolerance,
        p_scale: rho * g * hh,
        p_surface_tolerance: spec.p_surface_tolerance,
        support: 2.0 * case.derived.h,
    };
    let ef = exact_field(&exact, c.bed_z, spec.profile_count, spec.bed_count, rho);
    // the checks compare a crest with the trough after it: without such a pair (a short run,
    // the wave not along x_range yet) they are skipped, not run on half a wave
    let (checks_sph, checks_exact) = if sph.beds.is_empty() {
        if !ex.is_empty() {
            skipped.push(Skipped::new(
                "checks",
                format!(
                    "no crest followed by a trough along x = {} to {} m at t = {} s ({} extrema found): Constantin's checks need both",
                    fmt_coord(spec.x_range[0]),
                    fmt_coord(spec.x_range[1]),
                    fmt_coord(c.time),
                    ex.len()
                ),
            ));
        }
        (Vec::new(), Vec::new())
    } else {
        (
            checks::constantin(&sph, &settings),
            checks::constantin(&ef, &settings),
        )
    };
    if ex.is_empty() {
        skipped.push(Skipped::new(
            "crests",
            format!(
                "no crest or trough found along x = {} to {} m at t = {} s: no crest table, profiles or Constantin checks",
                fmt_coord(spec.x_range[0]),
                fmt_coord(spec.x_range[1]),
                fmt_coord(c.time)
            ),
        ));
    }
    let phase_average = match &inp.phase {
        Some(ps) => phase_averaged(
            ps,
            &exact,
            &solve,
            &settings,
            depth,
            omega,
            rho,
            spec.bed_count,
            &mut notes,
            &mut skipped,
        ),
        None => None,
    };
    let (curves_exact, curves_stokes) = match phase {
        Some(p) => (
            xs.iter().map(|&x| (x, exact.eta(x - p.x0))).collect(),
            xs.iter()
                .map(|&x| (x, stokes2_eta(hh, &lin, lin.k * (x - p.stokes_x0))))
                .collect(),
        ),
        None => (vec![], vec![]),
    };
    Ok(Report {
        time_digits: crate::plot::series_digits(inp.times),
        case: case.name.clone(),
        label: spec.label.clone().unwrap_or_else(|| case.name.clone()),
        run_info: serde_json::to_value(case)
            .map(|v| crate::compare::CaseInfo::from_case(&v))
            .unwrap_or_default(),
        time: c.time,
        dp: case.dp,
        h: case.derived.h,
        depth,
        wave,
        current: spec.current.describe().into(),
        linear_length: lin.length,
        group_velocity: cg,
        exact_length: l,
        exact_celerity: exact.celerity,
        exact_crest: exact.eta(0.0),
        exact_trough: exact.eta(0.5 * l),
        stokes_crest,
        stokes_trough,
        extrema,
        mean_spacing,
        spacings,
        phase,
        window_rule,
        gauges,
        generation,
        reflection: refl,
        kr,
        profiles,
        checks: checks_sph,
        checks_exact,
        phase_average,
        settings,
        notes,
        skipped,
        time_spec: spec.time.describe(),
        comparison: None,
        surface: c.surface.clone(),
        sph,
        exact_field: ef,
        exact_nominal,
        exact_local,
        stokes,
        bed_exact,
        bed_exact_local,
        curves_exact,
        curves_stokes,
    })
}

impl Report {
    /// This report as a compared run reads it back from report.json.
    pub fn as_run(&self) -> crate::compare::RunReport {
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

/// Harmonics of the period fitted for the phase averages (two leave the crest of a wave with
/// H/L = 0.06 about 2 % low; frames must be under T/8 apart to resolve the fourth).
const PHASE_HARMONICS: usize = 4;

#[allow(clippy::too_many_arguments)]
fn phase_averaged(
    ps: &PhaseSamples,
    exact: &StreamWave,
    solve: &dyn Fn(f64) -> Result<StreamWave, PostError>,
    settings: &Settings,
    depth: f64,
    omega: f64,
    rho: f64,
    bed_count: usize,
    notes: &mut Vec<String>,
    skipped: &mut Vec<Skipped>,
) -> Option<PhaseAverage> {
    use crate::reflection::{eval_harmonics, harmonic_fit};
    let fit = |y: &[f64]| harmonic_fit(&ps.times, y, omega, ps.window, PHASE_HARMONICS);
    let Some(he) = fit(&ps.eta) else {
        skipped.push(Skipped::new(
            "phase_average",
            format!(
                "at x = {} m the elevation has too few samples in {} to {} s for a fit of {PHASE_HARMONICS} harmonics",
                fmt_coord(ps.x),
                fmt_coord(ps.window[0]),
                fmt_coord(ps.window[1])
            ),
        ));
        return None;
    };
    // the crest's phase: where the fitted elevation is highest (from the first harmonic's,
    // refined on a grid), the trough's where it is lowest
    let search = |w0: f64, max: bool| {
        let mut w = w0;
        for step in [0.01, 0.001, 0.0001] {
            w = (-50..=50)
                .map(|i| w + i as f64 * step)
                .max_by(|a, b| {
                    let (fa, fb) = (eval_harmonics(&he, *a), eval_harmonics(&he, *b));
                    if max {
                        fa.total_cmp(&fb)
                    } else {
                        fb.total_cmp(&fa)
                    }
                })
                .unwrap_or(w);
        }
        w
    };
    let wc = search(he[2].atan2(he[1]), true);
    let wt = search(wc + PI, false);
    let (ec, et) = (eval_harmonics(&he, wc), eval_harmonics(&he, wt));
    let local_height = ec - et;
    let inside: Vec<usize> = (0..ps.times.len())
        .filter(|&i| ps.times[i] >= ps.window[0] && ps.times[i] <= ps.window[1])
        .collect();
    // the harmonic fit at height zi, None where that height is dry in some frame
    let coeffs = |series: &[Vec<f64>], zi: usize| -> Option<Vec<f64>> {
        let y: Vec<f64> = series.iter().map(|row| row[zi]).collect();
        if inside.iter().any(|&i| !y[i].is_finite()) {
            return None;
        }
        fit(&y)
    };
    let at = |series: &[Vec<f64>], zi: usize, phase: f64| -> f64 {
        coeffs(series, zi).map_or(f64::NAN, |c| eval_harmonics(&c, phase))
    };
    let mut sph = Vec::new();
    for (label, phase, eta) in [("crest", wc, ec), ("trough", wt, et)] {
        let mut p = Profile {
            label: format!("{label} (phase-averaged)"),
            x: ps.x,
            z: ps.z.clone(),
            surface: depth + eta,
            ..Default::default()
        };
        for zi in 0..ps.z.len() {
            p.u.push(at(&ps.u, zi, phase));
            p.v.push(at(&ps.v, zi, phase));
            p.p.push(at(&ps.p, zi, phase));
        }
        sph.push(p);
    }
    let local = if local_height > 0.0 {
        solve(local_height)
            .map_err(|e| notes.push(format!("phase average: {e}")))
            .ok()
    } else {
        None
    };
    let lw = local.as_ref().unwrap_or(exact);
    // The bed line from the crest to the trough, in time at x: the fields are functions of
    // k x - omega t, so the phase omega t = wc + k s after the crest's is the crest's snapshot
    // at x - s: the phases from the crest's to the trough's are the bed line from the crest
    // (at x) back to the trough behind it (x - L/2), with s = (phase - wc) / k (k of the local
    // wave). Lowest height of the line: the bed line's. Left out (with a note) where that
    // height is dry in some frame.
    let (cu, cv, cp) = match ps.z.is_empty() {
        true => (None, None, None),
        false => (coeffs(&ps.u, 0), coeffs(&ps.v, 0), coeffs(&ps.p, 0)),
    };
    let bed = match (cu, cv, cp) {
        (Some(cu), Some(cv), Some(cp)) => {
            let k = 2.0 * PI / lw.wavelength();
            let n = bed_count.max(3);
            let phases: Vec<f64> = (0..n)
                .map(|i| wc + (wt - wc) * i as f64 / (n - 1) as f64)
                .collect();
            let eval =
                |c: &[f64]| -> Vec<f64> { phases.iter().map(|&w| eval_harmonics(c, w)).collect() };
            Some(BedLine {
                label: "crest-trough (phase-averaged)".into(),
                z: ps.z[0],
                x: phases.iter().map(|w| ps.x - (w - wc) / k).collect(),
                u: eval(&cu),
                v: eval(&cv),
                p: eval(&cp),
            })
        }
        _ => {
            if !ps.z.is_empty() {
                notes.push(format!(
                    "phase average at x = {} m: the bed line's height z = {:.4} m is dry in some frame of the window: no phase-averaged bed line",
                    ps.x, ps.z[0]
                ));
            }
            None
        }
    };
    let bed_exact: Vec<BedLine> = bed
        .iter()
        .flat_map(|b| {
            // signed: the line runs from the crest back to the trough behind it
            let s: Vec<f64> = b.x.iter().map(|x| x - ps.x).collect();
            [exact, lw].map(|w| {
                let mut e = exact_bed(w, &b.label, &s, 0.0, b.z, rho);
                e.x = b.x.clone();
                e
            })
        })
        .collect();
    let (mut nominal, mut loc, mut rows) = (Vec::new(), Vec::new(), Vec::new());
    for (k, p) in sph.iter().enumerate() {
        let (phe, phl) = if k == 0 {
            (0.0, 0.0)
        } else {
            (0.5 * exact.wavelength(), 0.5 * lw.wavelength())
        };
        let n = exact_profile(exact, &p.label, phe, ps.x, &p.z, rho);
        let l = exact_profile(lw, &p.label, phl, ps.x, &p.z, rho);
        let top = (0..p.z.len()).rev().find(|&i| p.u[i].is_finite());
        rows.push(ProfileRow {
            label: p.label.clone(),
            x: ps.x,
            local_height,
            u_rms_nominal: rms_diff(&p.u, &n.u, &p.z, p.surface, settings.support),
            u_rms_local: rms_diff(&p.u, &l.u, &p.z, p.surface, settings.support),
            p_rms_nominal: rms_diff(&p.p, &n.p, &p.z, p.surface, settings.support),
            p_rms_local: rms_diff(&p.p, &l.p, &p.z, p.surface, settings.support),
            u_top: top.map_or(f64::NAN, |i| p.u[i]),
            u_top_exact: top.map_or(f64::NAN, |i| exact.velocity(phe, p.z[i].min(n.surface)).0),
            z_top: top.map_or(f64::NAN, |i| p.z[i]),
        });
        nominal.push(n);
        loc.push(l);
    }
    let field = Field {
        crests: vec![sph[0].clone()],
        troughs: vec![sph[1].clone()],
        beds: bed.iter().cloned().collect(),
    };
    // no sample on the surface (heights dry in any frame are left out) and no field to find
    // the pressure's maximum in: the profile and bed trends and v = 0 on the lines apply
    let checks = checks::constantin(&field, settings)
        .into_iter()
        .filter(|c| !c.items.is_empty() && c.id != "p_min_surface" && c.id != "p_max_bed_crest")
        .collect();
    Some(PhaseAverage {
        x: ps.x,
        window: ps.window,
        frames: inside.len(),
        crest_eta: ec,
        trough_eta: et,
        local_height,
        rows,
        checks,
        bed,
        sph,
        nominal,
        local: loc,
        bed_exact,
    })
}

/// One decimal, `–` for NaN.
fn f1(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.1}")
    } else {
        "–".into()
    }
}

fn f4(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.4}")
    } else {
        "–".into()
    }
}

/// Text for a markdown table cell (a `|` would end the cell).
fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn verdict(p: bool) -> &'static str {
    if p {
        "PASS"
    } else {
        "FAIL"
    }
}

fn strs(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// Writes the report into `dir` (report.md, report.json, CSVs, and with `plots` the figures
/// under `dir/plots`), every CSV in `style`; returns the files written.
pub fn write(
    dir: &Path,
    r: &Report,
    plots: bool,
    style: &crate::csv_out::CsvStyle,
) -> Result<Vec<PathBuf>, PostError> {
    let mut files = Vec::new();
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| PostError::Io { path: p, source }
    };
    let pd = dir.join("plots");
    let mut fig = |stem: &str, chart: Chart| -> Result<Option<String>, PostError> {
        if !plots {
            return Ok(None);
        }
        files.extend(plot::write(&pd.join(stem), &chart)?);
        Ok(Some(format!("plots/{stem}.png")))
    };
    let img = |m: &mut String, alt: &str, f: Option<String>| {
        if let Some(f) = f {
            let _ = writeln!(m, "\n![{alt}]({f})\n");
        }
    };
    let mut m = String::new();
    let _ = writeln!(
        m,
        "# Report: case `{}` at t = {} s\n",
        r.case,
        fmt_coord(r.time)
    );
    let _ =
        writeln!(
        m,
        "dp = {} m, h = {:.4} m, still water d = {} m; wave H = {} m, T = {} s. Coordinates: {}\n",
        r.dp, r.h, r.depth, r.wave.height, r.wave.period, flume_core::resolve::CONVENTIONS
    );
    let _ = writeln!(
        m,
        "Theory for this wave: linear L = {:.4} m, c_g = {:.4} m/s; exact steady wave (Fourier stream function, Rienecker & Fenton 1981; {}) L = {:.4} m, c = {:.4} m/s, crest {:.4} m, trough {:.4} m; second-order Stokes crest {:.4} m, trough {:.4} m.\n",
        r.linear_length, r.group_velocity, r.current, r.exact_length, r.exact_celerity, r.exact_crest, r.exact_trough, r.stokes_crest, r.stokes_trough
    );

    if !r.skipped.is_empty() {
        let _ = writeln!(m, "Skipped sections (this run cannot support them):\n");
        for sk in &r.skipped {
            let _ = writeln!(m, "- **{}** skipped: {}", sk.section, cell(&sk.reason));
        }
        let _ = writeln!(m);
    }
    let skip_note = |m: &mut String, section: &str| {
        if let Some(sk) = r.skipped.iter().find(|k| k.section == section) {
            let _ = writeln!(m, "Skipped: {}.\n", sk.reason);
        }
    };

    // 1. surface
    let _ = writeln!(
        m,
        "## 1. Surface elevation along the flume (the paper's Fig. 3)\n"
    );
    let mut curves = vec![Curve {
        label: "SPH".into(),
        points: r.surface.clone(),
    }];
    if !r.curves_exact.is_empty() {
        curves.push(Curve {
            label: "exact (stream function), fitted phase".into(),
            points: r.curves_exact.clone(),
        });
        curves.push(Curve {
            label: "Stokes 2nd order, fitted phase".into(),
            points: r.curves_stokes.clone(),
        });
    }
    let title = format!(
        "surface elevation at t = {} s",
        crate::plot::fmt_time(r.time, r.time_digits)
    );
    let f = fig(
        "surface",
        Chart {
            title: &title,
            x_label: "x [m]",
            y_label: "eta [m]",
            curves: &curves,
            markers: false,
        },
    )?;
    img(&mut m, "surface elevation", f);
    let _ = writeln!(m, "| | x SPH [m] | eta [m] | paper x [m] | SPH - paper [m] | fitted exact x [m] | local H [m] |");
    let _ = writeln!(m, "|---|---|---|---|---|---|---|");
    for e in &r.extrema {
        let px = e.paper_x.unwrap_or(f64::NAN);
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {} | {} | {} |",
            e.label,
            f4(e.x),
            f4(e.eta),
            f4(px),
            f4(e.x - px),
            f4(e.fitted_x),
            f4(e.local_height)
        );
    }
    if r.mean_spacing.is_finite() {
        let _ = writeln!(
            m,
            "\nCrest-to-crest and trough-to-trough spacings: {} m; mean {} m, against linear L = {:.4} m ({:+.2} %) and exact L = {:.4} m ({:+.2} %). Absolute positions depend on the paddle's phase, its ramp and the x origin; the spacings do not.\n",
            r.spacings.iter().map(|s| f4(*s)).collect::<Vec<_>>().join(", "),
            f4(r.mean_spacing),
            r.linear_length,
            100.0 * (r.mean_spacing / r.linear_length - 1.0),
            r.exact_length,
            100.0 * (r.mean_spacing / r.exact_length - 1.0)
        );
    } else {
        let _ = writeln!(
            m,
            "\nCrest spacings: fewer than two crests (or two troughs) along x_range at this time: no spacing to compare with the wavelengths.\n"
        );
    }
    if let Some(p) = r.phase {
        let _ = writeln!(
            m,
            "Fitted phase: eta(x) = eta_exact(x - x0) by least squares over the flat bed gives x0 = {:.4} m (mod L), phase k x0 = {:.4} rad, RMS residual {:.4} m; second-order Stokes fits x0 = {:.4} m with RMS {:.4} m.\n",
            p.x0, p.phase, p.rms, p.stokes_x0, p.stokes_rms
        );
    }

    // 2. gauges
    let _ = writeln!(m, "## 2. Wave height and period along the flume\n");
    let _ = writeln!(m, "Steady window per gauge: {}.\n", r.window_rule);
    if r.skipped.iter().any(|k| k.section == "gauges") {
        skip_note(&mut m, "gauges");
    } else if r.gauges.is_empty() {
        let _ = writeln!(m, "No gauges (report.gauges names no elevation set).\n");
    } else {
        let _ = writeln!(
            m,
            "| x [m] | window [s] | waves | H [m] | H / H_target | T [s] | T / T_target |"
        );
        let _ = writeln!(m, "|---|---|---|---|---|---|---|");
        for g in &r.gauges {
            let _ = writeln!(
                m,
                "| {} | {} to {} | {} | {} | {} | {} | {} |",
                fmt_coord(g.x),
                f4(g.window[0]),
                f4(g.window[1]),
                g.waves,
                f4(g.height),
                f4(g.height / r.wave.height),
                f4(g.period),
                f4(g.period / r.wave.period)
            );
        }
        let hp: Vec<(f64, f64)> = r.gauges.iter().map(|g| (g.x, g.height)).collect();
        let x_ends = (r.gauges[0].x, r.gauges[r.gauges.len() - 1].x);
        let curves = vec![
            Curve {
                label: "H (zero down-crossing, steady window)".into(),
                points: hp,
            },
            Curve {
                label: "H target".into(),
                points: vec![(x_ends.0, r.wave.height), (x_ends.1, r.wave.height)],
            },
        ];
        let f = fig(
            "gauges_height",
            Chart {
                title: "wave height along the flume",
                x_label: "x [m]",
                y_label: "H [m]",
                curves: &curves,
                markers: true,
            },
        )?;
        img(&mut m, "wave height", f);
        let curves = vec![
            Curve {
                label: "T (zero down-crossing)".into(),
                points: r.gauges.iter().map(|g| (g.x, g.period)).collect(),
            },
            Curve {
                label: "T target".into(),
                points: vec![(x_ends.0, r.wave.period), (x_ends.1, r.wave.period)],
            },
        ];
        let f = fig(
            "gauges_period",
            Chart {
                title: "wave period along the flume",
                x_label: "x [m]",
                y_label: "T [s]",
                curves: &curves,
                markers: true,
            },
        )?;
        img(&mut m, "wave period", f);
    }
    match r.generation {
        Some(g) => {
            let _ = writeln!(m, "Generation check: H one to two wavelengths from the paddle is {:.4} of the target ({:+.2} %), separating the paddle's error from the decay along the flume.\n", g, 100.0 * (g - 1.0));
        }
        None if r.gauges.is_empty() => {}
        None => {
            let _ = writeln!(m, "Generation check: no gauge one to two wavelengths from the paddle with a steady window.\n");
        }
    }
    skip_note(&mut m, "reflection");
    if !r.reflection.is_empty() {
        let _ = writeln!(m, "Reflection (two gauges, Goda & Suzuki 1976; first harmonic at omega = 2 pi / T by least squares, exact k = 2 pi / {:.4} m):\n", r.exact_length);
        let _ = writeln!(m, "| x1 [m] | x2 [m] | dx / L | a_I [m] | a_R [m] | Kr |");
        let _ = writeln!(m, "|---|---|---|---|---|---|");
        for q in &r.reflection {
            let _ = writeln!(
                m,
                "| {} | {} | {:.3} | {:.4} | {:.4} | {:.3} |",
                fmt_coord(q.x1),
                fmt_coord(q.x2),
                q.spacing_over_l,
                q.incident,
                q.reflected,
                q.kr
            );
        }
        if let Some(kr) = r.kr {
            let _ = writeln!(m, "\nMean reflection coefficient Kr = {kr:.3}.\n");
        }
    }

    // 3. profiles
    let _ = writeln!(
        m,
        "## 3. Profiles under crests and troughs and along the bed (the paper's Figs. 9 to 14)\n"
    );
    skip_note(&mut m, "crests");
    let _ = writeln!(m, "SPH against the exact wave with H nominal ({} m) and with H measured locally, second-order Stokes beside (velocities only; not stretched above still water). RMS differences over the samples at least 2h below the local surface (nearer it the surface truncates the kernel):\n", r.wave.height);
    let _ = writeln!(m, "| | x [m] | local H [m] | RMS du, H nominal [m/s] | RMS du, H local [m/s] | RMS dp, H nominal [Pa] | RMS dp, H local [Pa] | u SPH at z [m/s] | u exact there [m/s] | z [m] |");
    let _ = writeln!(m, "|---|---|---|---|---|---|---|---|---|---|");
    for p in &r.profiles {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            p.label,
            f4(p.x),
            f4(p.local_height),
            f4(p.u_rms_nominal),
            f4(p.u_rms_local),
            f1(p.p_rms_nominal),
            f1(p.p_rms_local),
            f4(p.u_top),
            f4(p.u_top_exact),
            f4(p.z_top)
        );
    }
    let all: Vec<&Profile> = r.sph.crests.iter().chain(&r.sph.troughs).collect();
    for (k, (name, unit)) in [("u", "m/s"), ("w", "m/s"), ("p", "Pa")].iter().enumerate() {
        let pick = |p: &Profile| -> Vec<(f64, f64)> {
            let v = [&p.u, &p.v, &p.p][k];
            v.iter().zip(&p.z).map(|(a, z)| (*a, *z)).collect()
        };
        for sp in &all {
            let i = r
                .exact_nominal
                .iter()
                .position(|p| p.label == sp.label)
                .unwrap_or(0);
            let mut curves = vec![
                Curve {
                    label: "SPH".into(),
                    points: pick(sp),
                },
                Curve {
                    label: format!("exact, H = {} m", r.wave.height),
                    points: pick(&r.exact_nominal[i]),
                },
                Curve {
                    label: format!("exact, H local = {} m", f4(r.profiles[i].local_height)),
                    points: pick(&r.exact_local[i]),
                },
            ];
            if k < 2 {
                curves.push(Curve {
                    label: "Stokes 2nd order".into(),
                    points: pick(&r.stokes[i]),
                });
            }
            let title = format!(
                "{name} under {} (x = {:.3} m), t = {} s",
                sp.label,
                sp.x,
                crate::plot::fmt_time(r.time, r.time_digits)
            );
            let xl = format!("{name} [{unit}]");
            let f = fig(
                &format!("profile_{}_{name}", sp.label),
                Chart {
                    title: &title,
                    x_label: &xl,
                    y_label: "z [m]",
                    curves: &curves,
                    markers: false,
                },
            )?;
            if k == 0 || k == 2 {
                img(&mut m, &title, f);
            }
        }
        for (bi, b) in r.sph.beds.iter().enumerate() {
            let curves = bed_curves(
                k,
                [
                    ("SPH".into(), b),
                    (format!("exact, H = {} m", r.wave.height), &r.bed_exact[bi]),
                    ("exact, H local (crest's)".into(), &r.bed_exact_local[bi]),
                ],
                |x| x,
            );
            let title = format!("{name} along the bed (z = {:.4} m), {}", b.z, b.label);
            let yl = format!("{name} [{unit}]");
            let f = fig(
                &format!("bed_{}_{name}", b.label),
                Chart {
                    title: &title,
                    x_label: "x [m]",
                    y_label: &yl,
                    curves: &curves,
                    markers: false,
                },
            )?;
            if k != 1 {
                img(&mut m, &title, f);
            }
        }
    }

    // 3b. phase-averaged profiles
    if r.phase_average.is_none() && r.skipped.iter().any(|k| k.section == "phase_average") {
        let _ = writeln!(m, "## 3b. Phase-averaged profiles\n");
        skip_note(&mut m, "phase_average");
    }
    if let Some(pa) = &r.phase_average {
        let _ = writeln!(
            m,
            "## 3b. Phase-averaged profiles at x = {} m\n\n{} frames from t = {} to {} s: at each height u, v and p fitted with a mean and four harmonics of T (least squares), evaluated at the crest's and the trough's phase of the elevation fitted alike there (crest {:.4} m, trough {:.4} m: local H = {:.4} m). Heights dry in any frame are left out; RMS differences over heights at least 2h below the surface. The bed line is the lowest height's fit from the crest's phase to the trough's, read as the line from the crest back to the trough behind it (distance s = (phase - phase of the crest) / k: the fields travel as k x - omega t). This is the clean comparison: the snapshot's noise averages out, the wave's own phase does not.\n",
            fmt_coord(pa.x),
            pa.frames,
            fmt_coord(pa.window[0]),
            fmt_coord(pa.window[1]),
            pa.crest_eta,
            pa.trough_eta,
            pa.local_height
        );
        let _ = writeln!(m, "| | RMS du, H nominal [m/s] | RMS du, H local [m/s] | RMS dp, H nominal [Pa] | RMS dp, H local [Pa] | u at z [m/s] | u exact there [m/s] | z [m] |");
        let _ = writeln!(m, "|---|---|---|---|---|---|---|---|");
        for p in &pa.rows {
            let _ = writeln!(
                m,
                "| {} | {} | {} | {:.1} | {:.1} | {} | {} | {} |",
                p.label,
                f4(p.u_rms_nominal),
                f4(p.u_rms_local),
                p.p_rms_nominal,
                p.p_rms_local,
                f4(p.u_top),
                f4(p.u_top_exact),
                f4(p.z_top)
            );
        }
        let _ = writeln!(
            m,
            "\n| check | SPH (phase-averaged) | exact wave |\n|---|---|---|"
        );
        for c in &pa.checks {
            let ex = r
                .checks_exact
                .iter()
                .find(|e| e.id == c.id)
                .is_some_and(|e| e.pass);
            let vals: Vec<String> = c
                .items
                .iter()
                .map(|i| format!("{} {}", i.label, f4(i.value)))
                .collect();
            let _ = writeln!(
                m,
                "| `{}` | {} ({}) | {} |",
                c.id,
                verdict(c.pass),
                cell(&vals.join("; ")),
                verdict(ex)
            );
        }
        let _ = writeln!(m);
        for (k, (name, unit)) in [("u", "m/s"), ("w", "m/s"), ("p", "Pa")].iter().enumerate() {
            let pick = |p: &Profile| -> Vec<(f64, f64)> {
                let v = [&p.u, &p.v, &p.p][k];
                v.iter().zip(&p.z).map(|(a, z)| (*a, *z)).collect()
            };
            let mut curves = Vec::new();
            for i in 0..pa.sph.len() {
                curves.push(Curve {
                    label: format!("SPH {}", pa.sph[i].label),
                    points: pick(&pa.sph[i]),
                });
                curves.push(Curve {
                    label: format!(
                        "exact H = {} m, {}",
                        r.wave.height,
                        if i == 0 { "crest" } else { "trough" }
                    ),
                    points: pick(&pa.nominal[i]),
                });
                curves.push(Curve {
                    label: format!(
                        "exact H local = {:.4} m, {}",
                        pa.local_height,
                        if i == 0 { "crest" } else { "trough" }
                    ),
                    points: pick(&pa.local[i]),
                });
            }
            let title = format!("phase-averaged {name} at x = {} m", fmt_coord(pa.x));
            let xl = format!("{name} [{unit}]");
            let f = fig(
                &format!("phase_average_{name}"),
                Chart {
                    title: &title,
                    x_label: &xl,
                    y_label: "z [m]",
                    curves: &curves,
                    markers: false,
                },
            )?;
            img(&mut m, &title, f);
            if let (Some(b), [en, el]) = (&pa.bed, &pa.bed_exact[..]) {
                let curves = bed_curves(
                    k,
                    [
                        ("SPH (phase-averaged)".into(), b),
                        (format!("exact, H = {} m", r.wave.height), en),
                        (format!("exact, H local = {:.4} m", pa.local_height), el),
                    ],
                    |x| (x - pa.x).abs(),
                );
                let title = format!(
                    "phase-averaged {name} along the bed (z = {:.4} m), crest to trough",
                    b.z
                );
                let yl = format!("{name} [{unit}]");
                let f = fig(
                    &format!("phase_average_bed_{name}"),
                    Chart {
                        title: &title,
                        x_label: "distance from the crest [m]",
                        y_label: &yl,
                        curves: &curves,
                        markers: false,
                    },
                )?;
                img(&mut m, &title, f);
            }
        }
    }

    // 4. checks
    let _ = writeln!(m, "## 4. Constantin's exact results, one by one\n");
    skip_note(&mut m, "checks");
    skip_note(&mut m, "crests");
    let _ = writeln!(m, "Trends are sampled at least {:.4} m ({} h) apart; the exact column runs the same checks on the exact wave (H nominal) sampled alike and must pass.\n", r.settings.min_spacing, crate::csv_out::fmt_num(r.settings.min_spacing / r.h));
    let _ = writeln!(m, "| check | statement | SPH | exact wave |");
    let _ = writeln!(m, "|---|---|---|---|");
    for (a, b) in r.checks.iter().zip(&r.checks_exact) {
        let _ = writeln!(
            m,
            "| `{}` | {} | {} | {} |",
            a.id,
            cell(a.statement),
            verdict(a.pass),
            verdict(b.pass)
        );
    }
    let _ = writeln!(m);
    for (a, b) in r.checks.iter().zip(&r.checks_exact) {
        let _ = writeln!(
            m,
            "### `{}`: {}\n\nMeasure: {}.\n",
            a.id, a.statement, a.measure
        );
        let _ = writeln!(
            m,
            "| data | item | value | slope | slope s.e. | detail | verdict |"
        );
        let _ = writeln!(m, "|---|---|---|---|---|---|---|");
        for (src, c) in [("SPH", a), ("exact", b)] {
            for it in &c.items {
                let _ = writeln!(
                    m,
                    "| {src} | {} | {} | {} | {} | {} | {} |",
                    it.label,
                    f4(it.value),
                    f4(it.slope),
                    f4(it.slope_se),
                    cell(&it.detail),
                    verdict(it.pass)
                );
            }
        }
        let mut curves: Vec<Curve> = a
            .curves
            .iter()
            .map(|(l, p)| Curve {
                label: format!("SPH {l}"),
                points: p.clone(),
            })
            .collect();
        curves.extend(b.curves.iter().map(|(l, p)| Curve {
            label: format!("exact {l}"),
            points: p.clone(),
        }));
        let title = format!(
            "{}: SPH {} / exact {}",
            a.id,
            verdict(a.pass),
            verdict(b.pass)
        );
        let f = fig(
            &format!("check_{}", a.id),
            Chart {
                title: &title,
                x_label: a.axes.0,
                y_label: a.axes.1,
                curves: &curves,
                markers: true,
            },
        )?;
        img(&mut m, a.id, f);
    }
    if let Some(c) = &r.comparison {
        let (sec, fs) = crate::compare::write(dir, c, plots, "5. Runs compared", style)?;
        m.push_str(&sec);
        files.extend(fs);
    }
    if !r.notes.is_empty() {
        let _ = writeln!(m, "## Notes\n");
        for n in &r.notes {
            let _ = writeln!(m, "- {n}");
        }
    }

    let p = dir.join("report.md");
    flume_core::fsio::write_string_atomic(&p, &m).map_err(io(&p))?;
    files.push(p);
    let p = dir.join("report.json");
    let json = serde_json::to_string_pretty(r)
        .map_err(|e| PostError::msg(format!("{}: {e}", p.display())))?;
    flume_core::fsio::write_string_atomic(&p, &json).map_err(io(&p))?;
    files.push(p);

    let header = strs(&[
        "check",
        "data",
        "item",
        "value",
        "slope",
        "slope s.e.",
        "pass",
        "detail",
    ]);
    let mut rows = Vec::new();
    for (src, cs) in [("sph", &r.checks), ("exact", &r.checks_exact)] {
        for c in cs {
            for it in &c.items {
                rows.push(vec![
                    c.id.to_string(),
                    src.into(),
                    it.label.clone(),
                    fmt_value(it.value),
                    fmt_value(it.slope),
                    fmt_value(it.slope_se),
                    it.pass.to_string(),
                    it.detail.clone(),
                ]);
            }
        }
    }
    let p = dir.join("checks.csv");
    write_table(&p, style, &header, &rows)?;
    files.push(p);
    let header = strs(&[
        "name",
        "kind",
        "x [m]",
        "eta [m]",
        "paper x [m]",
        "fitted exact x [m]",
        "local H [m]",
    ]);
    let rows: Vec<Vec<String>> = r
        .extrema
        .iter()
        .map(|e| {
            vec![
                e.label.clone(),
                if e.crest {
                    "crest".into()
                } else {
                    "trough".into()
                },
                fmt_coord(e.x),
                fmt_value(e.eta),
                e.paper_x.map_or(String::new(), fmt_coord),
                fmt_coord(e.fitted_x),
                fmt_value(e.local_height),
            ]
        })
        .collect();
    let p = dir.join("extrema.csv");
    write_table(&p, style, &header, &rows)?;
    files.push(p);
    let header = strs(&[
        "x [m]",
        "window from [s]",
        "window to [s]",
        "waves",
        "H [m]",
        "H / H_target [-]",
        "T [s]",
        "T / T_target [-]",
    ]);
    let rows: Vec<Vec<String>> = r
        .gauges
        .iter()
        .map(|g| {
            vec![
                fmt_coord(g.x),
                fmt_coord(g.window[0]),
                fmt_coord(g.window[1]),
                g.waves.to_string(),
                fmt_value(g.height),
                fmt_value(g.height / r.wave.height),
                fmt_value(g.period),
                fmt_value(g.period / r.wave.period),
            ]
        })
        .collect();
    let p = dir.join("gauges.csv");
    write_table(&p, style, &header, &rows)?;
    files.push(p);
    Ok(files)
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
mod tests {
    use super::*;

    fn paper_wave() -> StreamWave {
        StreamWave::solve(1.4, 0.2, 1.31, 9.81, Current::MassTransport, 24).unwrap()
    }

    #[test]
    fn phase_fit_recovers_a_shift_of_the_exact_surface() {
        // The exact surface shifted by 1.234 m, sampled every 2 cm over 0.5 to 10.5 m: the
        // shift back within 1 mm; with 2 mm of alternating noise still within 1 mm.
        let w = paper_wave();
        let l = w.wavelength();
        let xs: Vec<f64> = (0..=500).map(|i| 0.5 + 0.02 * i as f64).collect();
        for shift in [1.234, 0.01, 2.75] {
            let eta: Vec<f64> = xs.iter().map(|&x| w.eta(x - shift)).collect();
            let (x0, rms) = fit_shift(&xs, &eta, l, |x| w.eta(x)).unwrap();
            let err = (x0 - shift).rem_euclid(l).min((shift - x0).rem_euclid(l));
            assert!(err < 1e-3, "shift {shift}: fitted {x0}");
            assert!(rms < 1e-4, "rms {rms}");
        }
        let eta: Vec<f64> = xs
            .iter()
            .enumerate()
            .map(|(i, &x)| w.eta(x - 1.234) + if i % 2 == 0 { 0.002 } else { -0.002 })
            .collect();
        let (x0, _) = fit_shift(&xs, &eta, l, |x| w.eta(x)).unwrap();
        assert!((x0 - 1.234).abs() < 1e-3, "noisy: {x0}");
        assert!(fit_shift(&[1.0, 2.0], &[0.1, 0.2], l, |x| w.eta(x)).is_none());
    }

    #[test]
    fn constantin_holds_for_the_exact_wave() {
        // Sampled as the report samples the paper's flume (dp 0.02: h = 0.0339 m, bed line at
        // interface + h, 40 points): every check passes, and v = 0 holds to 1e-9 on the crest
        // and trough lines (the bed line sits h above the bed, where v is 0.6 % of the scale).
        let w = paper_wave();
        let h = 1.2 * 2f64.sqrt() * 0.02;
        let f = exact_field(&w, h, 40, 40, 1000.0);
        let omega = 2.0 * PI / 1.31;
        let s = Settings {
            min_spacing: 2.0 * h,
            min_fraction: 0.9,
            vel_scale: 0.1 * omega,
            v_tolerance: 0.1,
            p_scale: 1000.0 * 9.81 * 0.2,
            p_surface_tolerance: 0.1,
            support: 2.0 * h,
        };
        let cs = checks::constantin(&f, &s);
        assert_eq!(cs.len(), 10);
        for c in &cs {
            assert!(c.pass, "{}: {:?}", c.id, c.items);
            assert!(!c.items.is_empty());
        }
        let get = |id: &str| cs.iter().find(|c| c.id == id).unwrap();
        assert!(get("v_zero_crest").items[0].value < 1e-9);
        assert!(get("v_zero_trough").items[0].value < 1e-9);
        assert!(get("v_zero_bed").items[0].value < 0.01);
        assert_eq!(get("crest_u_depth").items[0].value, 1.0);
        assert_eq!(get("bed_u_monotonic").items[0].value, 1.0);
        // extrapolated linearly from 2h to 2h + 4h below the surface: within 3 % of rho g H
        // of 0 (the exact p curves there: -24 Pa under the crest, +42 Pa under the trough)
        for i in &get("p_min_surface").items {
            assert!(i.value < 0.03, "{i:?}");
        }
        // a field that breaks the trends fails them: u reversed under the crest
        let mut bad = f.clone();
        bad.crests[0].u.reverse();
        bad.beds[0].p.reverse();
        let cs = checks::constantin(&bad, &s);
        let get = |id: &str| cs.iter().find(|c| c.id == id).unwrap();
        assert!(!get("crest_u_depth").pass && !get("p_horizontal").pass);
    }

    #[test]
    fn steady_window_formula() {
        // x = 5 m in the paper's flume: ramp 1.31 s, c_g 1.038 m/s, beach toe at 11 m
        let w = steady_window(5.0, 0.0, 1.31, 1.038, 1.31, 11.0, 0.0, 17.0);
        assert!((w[0] - (1.31 + 5.0 / 1.038 + 2.62)).abs() < 1e-12);
        assert!((w[1] - 17.0 / 1.038).abs() < 1e-12);
        // clipped to the frames
        let w = steady_window(1.0, 0.0, 0.0, 1.0, 1.0, 30.0, 4.0, 10.0);
        assert_eq!(w, [4.0, 10.0]);
    }

    #[test]
    fn stokes2_velocity_approaches_the_exact_wave_for_small_height() {
        // H = 0.05 m (H/L = 0.019): under the crest and the trough, at the bed and at still
        // water, within 1 % of (H/2) omega (the exact wave's Eulerian convention, as Stokes').
        let w = StreamWave::solve(1.4, 0.05, 1.31, 9.81, Current::Eulerian, 24).unwrap();
        let lin = LinearWave::new(1.31, 1.4, 9.81);
        let scale = 0.025 * lin.omega;
        for (x, th) in [(0.0, 0.0), (0.5 * w.wavelength(), PI)] {
            for z in [0.05, 0.7, 1.4] {
                let (u, _) = w.velocity(x, z);
                let (us, _) = stokes2_velocity(0.05, &lin, th, z);
                assert!((u - us).abs() < 0.01 * scale, "x {x} z {z}: {u} vs {us}");
            }
        }
        // a quarter wavelength on, w is the largest
        let (_, ws) = stokes2_velocity(0.05, &lin, 0.5 * PI, 1.4);
        let (_, we) = w.velocity(0.25 * w.wavelength(), 1.4);
        assert!((ws - we).abs() < 0.02 * scale, "{ws} vs {we}");
    }
}
