//! Spectral and zero-crossing analysis of an elevation gauge: the series resampled to a
//! uniform step, its Welch variance density spectrum S(f) [m^2/Hz], the spectral moments and
//! parameters (Hm0, Tp, Tm01, Tm02) and the zero-crossing statistics of its individual waves
//! (H1/3, Hmax, Tz, Hrms).
//!
//! Conventions:
//! - A gauge series with a dry sample (NaN: no fluid at the gauge) inside the window is
//!   refused, not patched: a gap would bias the variance, and a gauge that runs dry is not one
//!   whose spectrum means much. [`resample`] says why.
//! - The spectrum is one-sided, normalised so that the sum of S over its bins times df (the
//!   integral over f) equals the mean over the segments of the Hann-weighted variance, which
//!   is the series' variance up to the estimate's scatter; the spectral moments are the same
//!   sums, m_n = sum f^n S df.
//! - For post's gauges ([`analyse`]) the window is split into [`SEGMENTS`] Hann segments with
//!   50 % overlap (each segment 2/5 of the window); a gauge whose segment holds fewer than
//!   [`MIN_PERIODS`] peak periods (the window shorter than about 5 peak periods), or fewer than
//!   [`MIN_SEGMENT`] samples, or that has no whole wave, gets no spectrum (skipped with the
//!   reason).

use crate::analysis::{self, ZeroCrossing};
use crate::csv_out::{self, fmt_coord, fmt_value, write_table, CsvStyle};
use crate::plot::{self, Chart, Curve};
use crate::probes::ProbeKind;
use crate::PostError;
use realfft::RealFftPlanner;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Welch segments of post's gauge spectra.
pub const SEGMENTS: usize = 4;
/// The fewest peak periods a segment must hold.
pub const MIN_PERIODS: f64 = 2.0;
/// The fewest samples a segment must hold.
pub const MIN_SEGMENT: usize = 16;

/// A series at a uniform time step.
#[derive(Debug, Clone, PartialEq)]
pub struct Uniform {
    /// First time [s].
    pub t0: f64,
    /// Step [s].
    pub dt: f64,
    /// Values.
    pub values: Vec<f64>,
}

/// Why a gauge's series gives no trustworthy spectrum.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    /// Fewer than 2 samples in the window.
    #[error("{0} samples in the window")]
    TooFewSamples(usize),
    /// Dry samples (no fluid at the gauge) in the window.
    #[error("{dry} of {n} samples in the window are dry (no fluid at the gauge)")]
    Dry {
        /// Dry samples.
        dry: usize,
        /// Samples in the window.
        n: usize,
    },
    /// Sample times that do not increase.
    #[error("the sample times do not increase")]
    TimesNotIncreasing,
    /// Segments longer than the series.
    #[error("segments of {seg_len} samples do not fit a series of {len}")]
    SegmentsDoNotFit {
        /// Samples per segment.
        seg_len: usize,
        /// Samples in the series.
        len: usize,
    },
    /// The FFT refused its buffers (a bug if it happens: their sizes are the plan's).
    #[error("FFT: {0}")]
    Fft(String),
    /// No whole wave by zero crossing.
    #[error("no whole wave in the window")]
    NoWholeWave,
    /// Too few samples for the segments.
    #[error(
        "{n} samples in the window: {SEGMENTS} half-overlapping segments need at least {need}"
    )]
    TooFewForSegments {
        /// Samples in the window.
        n: usize,
        /// Samples needed.
        need: usize,
    },
    /// Segments shorter than [`MIN_PERIODS`] peak periods.
    #[error("a window of {window:.4} s makes segments of {segment:.4} s, fewer than {MIN_PERIODS} peak periods of {period:.4} s (give a window of at least {need:.4} s)")]
    WindowTooShort {
        /// The window's length [s].
        window: f64,
        /// A segment's length [s].
        segment: f64,
        /// The peak (or zero-crossing) period [s].
        period: f64,
        /// The window needed [s].
        need: f64,
    },
}

/// Resamples `eta(times)` inside `window` (all when None) to a uniform step, the median step
/// of the samples there, by linear interpolation, from the first sample in the window to the
/// last. Refused (with the reason) with a dry (NaN) sample in the window, with times that do
/// not increase, or with fewer than 2 samples.
pub fn resample(
    times: &[f64],
    eta: &[f64],
    window: Option<[f64; 2]>,
) -> Result<Uniform, SpectrumError> {
    let (a, b) = window.map_or((f64::NEG_INFINITY, f64::INFINITY), |w| (w[0], w[1]));
    let idx: Vec<usize> = (0..times.len().min(eta.len()))
        .filter(|&i| times[i] >= a && times[i] <= b)
        .collect();
    if idx.len() < 2 {
        return Err(SpectrumError::TooFewSamples(idx.len()));
    }
    let dry = idx.iter().filter(|&&i| !eta[i].is_finite()).count();
    if dry > 0 {
        return Err(SpectrumError::Dry { dry, n: idx.len() });
    }
    let t: Vec<f64> = idx.iter().map(|&i| times[i]).collect();
    let y: Vec<f64> = idx.iter().map(|&i| eta[i]).collect();
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    if steps.iter().any(|s| s.is_nan() || *s <= 0.0) {
        return Err(SpectrumError::TimesNotIncreasing);
    }
    steps.sort_by(f64::total_cmp);
    let dt = steps[steps.len() / 2];
    let (t0, t1) = (t[0], t[t.len() - 1]);
    let n = ((t1 - t0) / dt + 1e-9).floor() as usize + 1;
    let mut values = Vec::with_capacity(n);
    let mut j = 0;
    for k in 0..n {
        let tk = t0 + k as f64 * dt;
        while j + 2 < t.len() && t[j + 1] < tk {
            j += 1;
        }
        let s = ((tk - t[j]) / (t[j + 1] - t[j])).clamp(0.0, 1.0);
        values.push(y[j] + s * (y[j + 1] - y[j]));
    }
    Ok(Uniform { t0, dt, values })
}

/// A one-sided variance density spectrum.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin spacing [Hz].
    pub df: f64,
    /// Frequencies [Hz], 0 to the Nyquist frequency.
    pub f: Vec<f64>,
    /// Variance density [m^2/Hz].
    pub s: Vec<f64>,
    /// Segments averaged.
    pub segments: usize,
    /// Samples per segment.
    pub segment_len: usize,
}

/// The segment length that splits `n` samples into `segments` segments with 50 % overlap
/// (even, so the overlap is exact).
pub fn segment_len(n: usize, segments: usize) -> usize {
    2 * (n / (segments + 1))
}

/// Welch's variance density spectrum of `x` at step `dt`: segments of `seg_len` samples with
/// 50 % overlap (the samples past the last whole segment unused), each less its mean and
/// under a Hann window, their periodograms averaged. One-sided, normalised so that
/// `sum(s) * df` is the mean over the segments of `sum(w^2 x^2) / sum(w^2)`, the variance.
pub fn welch(x: &[f64], dt: f64, seg_len: usize) -> Result<Spectrum, SpectrumError> {
    if seg_len < 4 || seg_len > x.len() {
        return Err(SpectrumError::SegmentsDoNotFit {
            seg_len,
            len: x.len(),
        });
    }
    let step = (seg_len / 2).max(1);
    let segments = (x.len() - seg_len) / step + 1;
    // periodic Hann (exact for the 50 % overlap)
    let w: Vec<f64> = (0..seg_len)
        .map(|i| {
            let c = (std::f64::consts::PI * i as f64 / seg_len as f64).sin();
            c * c
        })
        .collect();
    let w2: f64 = w.iter().map(|v| v * v).sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(seg_len);
    let mut input = fft.make_input_vec();
    let mut out = fft.make_output_vec();
    let nb = out.len();
    let mut acc = vec![0.0; nb];
    for k in 0..segments {
        let seg = &x[k * step..k * step + seg_len];
        let mean = seg.iter().sum::<f64>() / seg_len as f64;
        for i in 0..seg_len {
            input[i] = (seg[i] - mean) * w[i];
        }
        fft.process(&mut input, &mut out)
            .map_err(|e| SpectrumError::Fft(e.to_string()))?;
        for (a, c) in acc.iter_mut().zip(&out) {
            *a += c.norm_sqr();
        }
    }
    let df = 1.0 / (seg_len as f64 * dt);
    let scale = dt / (w2 * segments as f64);
    let s: Vec<f64> = acc
        .iter()
        .enumerate()
        .map(|(i, a)| {
            // one-sided: every bin but 0 and (even length) Nyquist holds its mirror too
            let two = if i == 0 || (seg_len.is_multiple_of(2) && i == nb - 1) {
                1.0
            } else {
                2.0
            };
            two * a * scale
        })
        .collect();
    Ok(Spectrum {
        df,
        f: (0..nb).map(|i| i as f64 * df).collect(),
        s,
        segments,
        segment_len: seg_len,
    })
}

/// Spectral moment m_n = integral of f^n S df (the sum over the bins times df).
pub fn moment(sp: &Spectrum, n: i32) -> f64 {
    sp.f.iter()
        .zip(&sp.s)
        .map(|(f, s)| f.powi(n) * s)
        .sum::<f64>()
        * sp.df
}

/// Spectral parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpectralParams {
    /// m0 [m^2].
    pub m0: f64,
    /// Spectral significant wave height 4 sqrt(m0) [m].
    pub hm0: f64,
    /// Peak frequency [Hz] (parabola through the highest bin and its neighbours).
    pub f_peak: f64,
    /// Peak period 1 / f_peak [s].
    pub tp: f64,
    /// Mean period m0 / m1 [s].
    pub tm01: f64,
    /// Zero-crossing period sqrt(m0 / m2) [s].
    pub tm02: f64,
}

/// Hm0, Tp, Tm01 and Tm02 of `sp`. The peak is the highest bin above f = 0, refined by the
/// vertex of the parabola through the logarithms of it and its neighbours (a Gaussian fit,
/// nearly exact for a Hann-windowed line), or of S itself where a neighbour is zero.
pub fn params(sp: &Spectrum) -> SpectralParams {
    let (m0, m1, m2) = (moment(sp, 0), moment(sp, 1), moment(sp, 2));
    let mut j = 1.min(sp.s.len() - 1);
    for i in 1..sp.s.len() {
        if sp.s[i] > sp.s[j] {
            j = i;
        }
    }
    let f_peak = if j >= 1 && j + 1 < sp.s.len() && sp.s[j] > 0.0 {
        let (a, b, c) = (sp.s[j - 1], sp.s[j], sp.s[j + 1]);
        let p = |i: usize, v: f64| (sp.f[i], v);
        if a > 0.0 && c > 0.0 {
            analysis::parabolic_peak(p(j - 1, a.ln()), p(j, b.ln()), p(j + 1, c.ln())).0
        } else {
            analysis::parabolic_peak(p(j - 1, a), p(j, b), p(j + 1, c)).0
        }
    } else {
        sp.f[j]
    };
    SpectralParams {
        m0,
        hm0: 4.0 * m0.max(0.0).sqrt(),
        f_peak,
        tp: 1.0 / f_peak,
        tm01: m0 / m1,
        tm02: (m0 / m2).sqrt(),
    }
}

/// Zero-crossing statistics of the individual waves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroCrossingStats {
    /// Whole waves.
    pub waves: usize,
    /// Mean height of the highest third (of the floor of N/3 highest waves, at least one) [m].
    pub h13: f64,
    /// Highest wave [m].
    pub hmax: f64,
    /// Root mean square height [m].
    pub hrms: f64,
    /// Mean zero-crossing period [s].
    pub tz: f64,
}

/// The statistics of `waves` (NaN without a wave).
pub fn zero_crossing_stats(waves: &[analysis::Wave]) -> ZeroCrossingStats {
    let n = waves.len();
    if n == 0 {
        return ZeroCrossingStats {
            waves: 0,
            h13: f64::NAN,
            hmax: f64::NAN,
            hrms: f64::NAN,
            tz: f64::NAN,
        };
    }
    let mut h: Vec<f64> = waves.iter().map(|w| w.height).collect();
    h.sort_by(|a, b| b.total_cmp(a));
    let third = (n / 3).max(1);
    ZeroCrossingStats {
        waves: n,
        h13: h[..third].iter().sum::<f64>() / third as f64,
        hmax: h[0],
        hrms: (h.iter().map(|v| v * v).sum::<f64>() / n as f64).sqrt(),
        tz: waves.iter().map(|w| w.period).sum::<f64>() / n as f64,
    }
}

/// One gauge's spectral and zero-crossing analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeAnalysis {
    /// The window analysed: first and last sample time [s].
    pub window: [f64; 2],
    /// Uniform step of the resampled series [s].
    pub dt: f64,
    /// The spectrum.
    pub spectrum: Spectrum,
    /// Its parameters.
    pub params: SpectralParams,
    /// The zero-crossing statistics.
    pub zc: ZeroCrossingStats,
}

/// A gauge's analysis over `window` (all samples when None): the zero-crossing statistics of
/// the samples as they are, the spectrum of the series resampled to a uniform step split
/// into [`SEGMENTS`] segments. `Err(why)` where the series gives no trustworthy spectrum
/// (see the module's conventions).
pub fn analyse(
    times: &[f64],
    eta: &[f64],
    window: Option<[f64; 2]>,
    crossing: ZeroCrossing,
) -> Result<GaugeAnalysis, SpectrumError> {
    let u = resample(times, eta, window)?;
    let zc = zero_crossing_stats(&analysis::individual_waves(times, eta, window, crossing).waves);
    if zc.waves == 0 {
        return Err(SpectrumError::NoWholeWave);
    }
    let n = u.values.len();
    let len = segment_len(n, SEGMENTS);
    if len < MIN_SEGMENT {
        return Err(SpectrumError::TooFewForSegments {
            n,
            need: (MIN_SEGMENT / 2) * (SEGMENTS + 1),
        });
    }
    let spectrum = welch(&u.values, u.dt, len)?;
    let params = params(&spectrum);
    let seg_t = len as f64 * u.dt;
    let period = params.tp.max(zc.tz);
    let need = MIN_PERIODS * period;
    if seg_t.is_nan() || need.is_nan() || seg_t < need {
        return Err(SpectrumError::WindowTooShort {
            window: (n - 1) as f64 * u.dt,
            segment: seg_t,
            period,
            need: MIN_PERIODS * period * (SEGMENTS + 1) as f64 / 2.0,
        });
    }
    Ok(GaugeAnalysis {
        window: [u.t0, u.t0 + (n - 1) as f64 * u.dt],
        dt: u.dt,
        spectrum,
        params,
        zc,
    })
}

/// The target wave's spectrum at a gauge: the paddle law's linear elevation there
/// ([`flume_core::paddle::TargetWave`]) sampled at the measured series' uniform times and
/// analysed the same way, so measured and target are compared bin for bin.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetSpectrum {
    /// The spectrum.
    pub spectrum: Spectrum,
    /// Its parameters.
    pub params: SpectralParams,
}

/// The target's spectrum at gauge `x` (relative to the paddle's face at rest) over the
/// measured analysis' window and step; none where the Welch estimate fails.
pub fn target_spectrum(
    target: &flume_core::paddle::TargetWave,
    x: f64,
    measured: &GaugeAnalysis,
) -> Option<TargetSpectrum> {
    let n = measured.spectrum.segment_len;
    let [t0, t1] = measured.window;
    let count = ((t1 - t0) / measured.dt + 1e-9).floor() as usize + 1;
    let values: Vec<f64> = (0..count)
        .map(|k| target.eta(x, t0 + k as f64 * measured.dt))
        .collect();
    let spectrum = welch(&values, measured.dt, n).ok()?;
    let params = params(&spectrum);
    Some(TargetSpectrum { spectrum, params })
}

/// A gauge's analysis in post's output.
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeSpectrum {
    /// Probe set.
    pub set: String,
    /// Gauge position [m].
    pub x: f64,
    /// The analysis.
    pub analysis: GaugeAnalysis,
    /// The target wave's spectrum there, for an irregular or focused paddle signal.
    pub target: Option<TargetSpectrum>,
}

fn gauge_label(g: &GaugeSpectrum, sets: usize) -> String {
    let at = csv_out::at(ProbeKind::Elevation, g.x, 0.0);
    if sets > 1 {
        format!("{} {at}", g.set)
    } else {
        at
    }
}

/// Writes `waves_spectra.csv` (a row per gauge: window, spectral parameters, zero-crossing
/// statistics, and the target's Hm0 and Tp where the paddle's signal has one),
/// `waves_spectrum.csv` (f and S column pairs per gauge, and the target's S beside them: the
/// gauges' windows may differ, and so their bins) and, with `plots`,
/// `plots/waves_spectrum.png` and `.svg` (S(f) per gauge and its target up to 5 peak
/// frequencies).
pub fn write(
    out: &Path,
    gauges: &[GaugeSpectrum],
    style: &CsvStyle,
    plots: bool,
) -> Result<Vec<PathBuf>, PostError> {
    let mut files = Vec::new();
    if gauges.is_empty() {
        return Ok(files);
    }
    let mut names: Vec<&str> = gauges.iter().map(|g| g.set.as_str()).collect();
    names.dedup();
    let sets = names.len();
    let header: Vec<String> = [
        "set", "x [m]", "from [s]", "to [s]", "dt [s]", "segments", "df [Hz]", "Hm0 [m]", "Tp [s]",
        "Tm01 [s]", "Tm02 [s]", "H1/3 [m]", "Hmax [m]", "Tz [s]", "Hrms [m]", "waves",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let targets = gauges.iter().any(|g| g.target.is_some());
    let mut header = header;
    if targets {
        header.extend(["target Hm0 [m]", "target Tp [s]", "Hm0 / target [-]"].map(String::from));
    }
    let rows: Vec<Vec<String>> = gauges
        .iter()
        .map(|g| {
            let a = &g.analysis;
            vec![
                g.set.clone(),
                fmt_coord(g.x),
                fmt_coord(a.window[0]),
                fmt_coord(a.window[1]),
                fmt_coord(a.dt),
                a.spectrum.segments.to_string(),
                fmt_value(a.spectrum.df),
                fmt_value(a.params.hm0),
                fmt_value(a.params.tp),
                fmt_value(a.params.tm01),
                fmt_value(a.params.tm02),
                fmt_value(a.zc.h13),
                fmt_value(a.zc.hmax),
                fmt_value(a.zc.tz),
                fmt_value(a.zc.hrms),
                a.zc.waves.to_string(),
            ]
            .into_iter()
            .chain(targets.then(|| target_cells(g)).into_iter().flatten())
            .collect()
        })
        .collect();
    let p = out.join("waves_spectra.csv");
    write_table(&p, style, &header, &rows)?;
    files.push(p);

    let mut header = Vec::new();
    for g in gauges {
        let l = gauge_label(g, sets);
        header.push(format!("f at {l} [Hz]"));
        header.push(format!("S at {l} [m^2/Hz]"));
        if targets {
            header.push(format!("target S at {l} [m^2/Hz]"));
        }
    }
    let len = gauges
        .iter()
        .map(|g| g.analysis.spectrum.f.len())
        .max()
        .unwrap_or(0);
    let rows: Vec<Vec<String>> = (0..len)
        .map(|i| {
            gauges
                .iter()
                .flat_map(|g| {
                    let sp = &g.analysis.spectrum;
                    let mut cells = match (sp.f.get(i), sp.s.get(i)) {
                        (Some(f), Some(s)) => vec![fmt_coord(*f), fmt_value(*s)],
                        _ => vec![String::new(), String::new()],
                    };
                    if targets {
                        let t = g.target.as_ref().and_then(|t| t.spectrum.s.get(i));
                        cells.push(t.map_or_else(String::new, |v| fmt_value(*v)));
                    }
                    cells
                })
                .collect()
        })
        .collect();
    let p = out.join("waves_spectrum.csv");
    write_table(&p, style, &header, &rows)?;
    files.push(p);

    if plots {
        let f_max = 5.0
            * gauges
                .iter()
                .map(|g| g.analysis.params.f_peak)
                .filter(|f| f.is_finite())
                .fold(0.0, f64::max);
        let curve = |label: String, sp: &Spectrum| Curve {
            label,
            points: sp
                .f
                .iter()
                .zip(&sp.s)
                .filter(|(f, _)| f_max <= 0.0 || **f <= f_max)
                .map(|(f, s)| (*f, *s))
                .collect(),
        };
        let mut curves: Vec<Curve> = gauges
            .iter()
            .map(|g| curve(gauge_label(g, sets), &g.analysis.spectrum))
            .collect();
        curves.extend(gauges.iter().filter_map(|g| {
            let t = g.target.as_ref()?;
            Some(curve(
                format!("target {}", gauge_label(g, sets)),
                &t.spectrum,
            ))
        }));
        files.extend(plot::write(
            &out.join("plots").join("waves_spectrum"),
            &Chart {
                title: "variance density spectrum (Welch, Hann, 50 % overlap)",
                x_label: "f [Hz]",
                y_label: "S [m^2/Hz]",
                curves: &curves,
                markers: false,
            },
        )?);
    }
    Ok(files)
}

/// The target's cells of a gauge's row: Hm0, Tp and the measured Hm0 over the target's (empty
/// without a target).
fn target_cells(g: &GaugeSpectrum) -> Vec<String> {
    match &g.target {
        Some(t) => vec![
            fmt_value(t.params.hm0),
            fmt_value(t.params.tp),
            fmt_value(g.analysis.params.hm0 / t.params.hm0),
        ],
        None => vec![String::new(); 3],
    }
}

/// The summary's lines: a header and a line per gauge.
pub fn summary(gauges: &[GaugeSpectrum]) -> String {
    let mut s = String::new();
    if gauges.is_empty() {
        return s;
    }
    let _ = writeln!(
        s,
        "\nwave spectra (Welch, {SEGMENTS} Hann segments, 50 % overlap) and zero-crossing statistics:"
    );
    let _ = writeln!(
        s,
        "{:>9} {:>9} {:>8} {:>8} {:>8} {:>9} {:>9} {:>8} {:>6}",
        "x [m]",
        "Hm0 [m]",
        "Tp [s]",
        "Tm01 [s]",
        "Tm02 [s]",
        "H1/3 [m]",
        "Hmax [m]",
        "Tz [s]",
        "waves"
    );
    for g in gauges {
        let (p, z) = (&g.analysis.params, &g.analysis.zc);
        let _ = writeln!(
            s,
            "{:>9.3} {:>9.5} {:>8.4} {:>8.4} {:>8.4} {:>9.5} {:>9.5} {:>8.4} {:>6}",
            g.x, p.hm0, p.tp, p.tm01, p.tm02, z.h13, z.hmax, z.tz, z.waves
        );
    }
    if gauges.iter().any(|g| g.target.is_some()) {
        let _ = writeln!(
            s,
            "the paddle's target wave at the gauges (its linear elevation, same window and analysis):"
        );
        let _ = writeln!(
            s,
            "{:>9} {:>9} {:>8} {:>12} {:>12}",
            "x [m]", "Hm0 [m]", "Tp [s]", "Hm0/target", "Tp/target"
        );
        for g in gauges {
            if let Some(t) = &g.target {
                let p = &g.analysis.params;
                let _ = writeln!(
                    s,
                    "{:>9.3} {:>9.5} {:>8.4} {:>12.4} {:>12.4}",
                    g.x,
                    t.params.hm0,
                    t.params.tp,
                    p.hm0 / t.params.hm0,
                    p.tp / t.params.tp
                );
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn variance(x: &[f64]) -> f64 {
        let m = x.iter().sum::<f64>() / x.len() as f64;
        x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64
    }

    /// Deterministic uniform noise in [-1, 1) (a 64-bit LCG).
    fn noise(n: usize, seed: u64) -> Vec<f64> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
            })
            .collect()
    }

    #[test]
    fn spectrum_parseval_for_noise_and_a_sine() {
        let x = noise(8192, 7);
        let sp = welch(&x, 0.1, 512).unwrap();
        assert_eq!(sp.segments, 31);
        let (m0, var) = (moment(&sp, 0), variance(&x));
        assert!((m0 / var - 1.0).abs() < 0.02, "noise: m0 {m0} var {var}");
        // a sine off the bins, with an offset
        let dt = 0.02;
        let y: Vec<f64> = (0..3000)
            .map(|i| 0.3 + 0.07 * (2.0 * PI * 0.737 * i as f64 * dt + 0.4).sin())
            .collect();
        let sp = welch(&y, dt, segment_len(y.len(), SEGMENTS)).unwrap();
        let (m0, var) = (moment(&sp, 0), variance(&y));
        assert!((m0 / var - 1.0).abs() < 0.02, "sine: m0 {m0} var {var}");
        // the bins: 0 to Nyquist
        assert!((sp.f[sp.f.len() - 1] - 0.5 / dt).abs() < 1e-9);
    }

    #[test]
    fn spectrum_of_a_resolvable_sine() {
        // f0 = 0.8 Hz, dt = 0.025 s, segments of 400 samples (10 s): f0 is bin 8
        let (a, f0, dt) = (0.05, 0.8, 0.025);
        let n = 2000;
        let t: Vec<f64> = (0..n).map(|i| i as f64 * dt).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|t| a * (2.0 * PI * f0 * t + 0.3).sin())
            .collect();
        let sp = welch(&y, dt, 400).unwrap();
        let p = params(&sp);
        let hm0 = 2.0 * 2f64.sqrt() * a;
        assert!((p.hm0 / hm0 - 1.0).abs() < 0.02, "Hm0 {}", p.hm0);
        assert!((p.tp * f0 - 1.0).abs() < 0.02, "Tp {}", p.tp);
        assert!((p.tm01 * f0 - 1.0).abs() < 0.03, "Tm01 {}", p.tm01);
        assert!((p.tm02 * f0 - 1.0).abs() < 0.03, "Tm02 {}", p.tm02);
        let zc = zero_crossing_stats(
            &analysis::individual_waves(&t, &y, None, ZeroCrossing::Down).waves,
        );
        assert!((zc.h13 / (2.0 * a) - 1.0).abs() < 0.01, "H1/3 {}", zc.h13);
        assert!((zc.hmax / (2.0 * a) - 1.0).abs() < 0.01, "Hmax {}", zc.hmax);
        assert!((zc.hrms / (2.0 * a) - 1.0).abs() < 0.01, "Hrms {}", zc.hrms);
        assert!((zc.tz * f0 - 1.0).abs() < 0.01, "Tz {}", zc.tz);
        assert!(zc.waves >= 38, "waves {}", zc.waves);
        // the whole chain through `analyse`, on unevenly spaced samples: the same figures
        let tj: Vec<f64> = (0..n)
            .map(|i| i as f64 * dt + if i % 3 == 1 { 0.002 } else { 0.0 })
            .collect();
        let yj: Vec<f64> = tj
            .iter()
            .map(|t| a * (2.0 * PI * f0 * t + 0.3).sin())
            .collect();
        let g = analyse(&tj, &yj, None, ZeroCrossing::Down).unwrap();
        assert!((g.dt - dt).abs() < 1e-12, "dt {}", g.dt);
        assert!(
            (g.params.hm0 / hm0 - 1.0).abs() < 0.02,
            "Hm0 {}",
            g.params.hm0
        );
        assert!((g.params.tp * f0 - 1.0).abs() < 0.02, "Tp {}", g.params.tp);
        assert!((g.zc.tz * f0 - 1.0).abs() < 0.01, "Tz {}", g.zc.tz);
    }

    #[test]
    fn spectrum_of_a_jonswap_sum() {
        // JONSWAP-like shape (gamma 3.3) at fp = 0.5 Hz, 60 components from 0.25 to 1.5 Hz
        // with deterministic phases; Hm0 against 4 sqrt(sum a_i^2 / 2).
        let (fp, gamma) = (0.5, 3.3_f64);
        let shape = |f: f64| {
            let sigma = if f <= fp { 0.07 } else { 0.09 };
            let r = (-(f - fp).powi(2) / (2.0 * sigma * sigma * fp * fp)).exp();
            f.powi(-5) * (-1.25 * (fp / f).powi(4)).exp() * gamma.powf(r)
        };
        let nc = 60;
        let (f_lo, f_hi) = (0.25, 1.5);
        let dfc = (f_hi - f_lo) / nc as f64;
        let comps: Vec<(f64, f64, f64)> = (0..nc)
            .map(|i| {
                let f = f_lo + (i as f64 + 0.5) * dfc;
                let amp = (2.0 * 1e-3 * shape(f) * dfc).sqrt();
                let phase = 2.0 * PI * ((i * i * 37 + i * 11) % 101) as f64 / 101.0;
                (amp, f, phase)
            })
            .collect();
        let hm0 = 4.0 * (comps.iter().map(|c| c.0 * c.0 / 2.0).sum::<f64>()).sqrt();
        let dt = 0.05;
        let n = 40_000; // 2000 s
        let y: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                comps
                    .iter()
                    .map(|(a, f, p)| a * (2.0 * PI * f * t + p).cos())
                    .sum()
            })
            .collect();
        let sp = welch(&y, dt, 2000).unwrap();
        let p = params(&sp);
        assert!((p.hm0 / hm0 - 1.0).abs() < 0.05, "Hm0 {} vs {hm0}", p.hm0);
        assert!(
            (p.tp * fp - 1.0).abs() < 0.03,
            "Tp {} vs {}",
            p.tp,
            1.0 / fp
        );
        assert!(p.tm01 < p.tp && p.tm02 < p.tm01, "{p:?}");
    }

    #[test]
    fn resample_interpolates_and_refuses_dry_series() {
        let t = [0.0, 0.1, 0.19, 0.3, 0.4];
        let y = [0.0, 1.0, 1.9, 3.0, 4.0];
        let u = resample(&t, &y, None).unwrap();
        assert!((u.dt - 0.1).abs() < 1e-12);
        assert_eq!(u.values.len(), 5);
        for (k, v) in u.values.iter().enumerate() {
            assert!((v - k as f64).abs() < 1e-9, "{k}: {v}");
        }
        let u = resample(&t, &y, Some([0.15, 0.5])).unwrap();
        assert_eq!(u.t0, 0.19);
        let e = resample(&t, &[0.0, f64::NAN, 1.0, 1.0, 1.0], None).unwrap_err();
        assert_eq!(e, SpectrumError::Dry { dry: 1, n: 5 });
        let e = e.to_string();
        assert!(e.contains("1 of 5 samples") && e.contains("dry"), "{e}");
        // a dry sample outside the window does not matter
        assert!(resample(&t, &[f64::NAN, 1.0, 2.0, 3.0, 4.0], Some([0.05, 1.0])).is_ok());
        assert!(resample(&[0.0, 0.1, 0.1], &[0.0; 3], None).is_err());
    }

    #[test]
    fn too_short_a_window_is_refused() {
        // 3 periods of 1 s: segments of 1.2 s hold fewer than 2 periods
        let t: Vec<f64> = (0..=60).map(|i| i as f64 * 0.05).collect();
        let y: Vec<f64> = t.iter().map(|t| 0.03 * (2.0 * PI * t).cos()).collect();
        let e = analyse(&t, &y, None, ZeroCrossing::Down).unwrap_err();
        assert!(matches!(e, SpectrumError::WindowTooShort { .. }), "{e}");
        assert!(e.to_string().contains("fewer than 2 peak periods"), "{e}");
    }

    #[test]
    fn the_target_spectrum_is_the_measured_ones_twin() {
        use flume_core::paddle::{ComponentLaw, PaddleLaw, SignalComponent, TargetWave};
        // one component of elevation amplitude a: Hm0 = 4 a / sqrt(2)
        let (d, g, a) = (0.5, 9.81, 0.03);
        let omega = 2.0 * std::f64::consts::PI / 1.25;
        let k = flume_core::waves::wavenumber(omega, d, g);
        let m1 = flume_core::waves::piston_transfer(k * d);
        let law = PaddleLaw::Components(ComponentLaw {
            components: vec![SignalComponent {
                amplitude: a / m1,
                omega,
                phase: 0.4,
            }],
            duration: None,
            ramp_time: 0.0,
            lever: None,
            second_order: Vec::new(),
        });
        let target = TargetWave::new(&law, d, g).unwrap();
        let x = 2.0;
        let t: Vec<f64> = (0..4000).map(|i| i as f64 * 0.01).collect();
        let y: Vec<f64> = t.iter().map(|&t| target.eta(x, t)).collect();
        let measured = analyse(&t, &y, Some([5.0, 35.0]), ZeroCrossing::Down).unwrap();
        let ts = target_spectrum(&target, x, &measured).unwrap();
        // the same series through the same analysis
        assert!((ts.params.hm0 - measured.params.hm0).abs() < 1e-12);
        assert!((ts.params.tp - measured.params.tp).abs() < 1e-12);
        let want = 4.0 * a / 2f64.sqrt();
        assert!(
            (ts.params.hm0 / want - 1.0).abs() < 0.03,
            "{} vs {want}",
            ts.params.hm0
        );
        assert!((ts.params.tp / 1.25 - 1.0).abs() < 0.02, "{}", ts.params.tp);
    }
}
