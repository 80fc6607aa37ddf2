//! The waves file and plots, and each gauge's zero-crossing window.

use super::*;
use crate::reflection_irregular::IrregularReflection;
use flume_core::paddle::{MotionSource, TargetWave};

pub(super) fn write_waves(
    out: &Path,
    waves: &[GaugeWaves],
    case: &ResolvedCase,
    sep: &CsvStyle,
    plots: bool,
) -> Result<Vec<PathBuf>, PostError> {
    let mut files = Vec::new();
    // only a regular wave has a target height (docs/physics.md §9.4)
    let target = case
        .paddle
        .as_ref()
        .and_then(|p| p.regular_wave())
        .map(|w| w.0);
    let mut names: Vec<&str> = waves.iter().map(|w| w.set.as_str()).collect();
    names.dedup();
    for name in names {
        let ws: Vec<&GaugeWaves> = waves.iter().filter(|w| w.set == name).collect();
        let mut header: Vec<String> = [
            "x [m]",
            "samples",
            "mean level [m]",
            "waves",
            "H [m]",
            "H std [m]",
            "H max [m]",
            "T [s]",
            "T std [s]",
            "crest [m]",
            "trough [m]",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        if target.is_some() {
            header.push("H / H_target [-]".into());
        }
        let rows: Vec<Vec<String>> = ws
            .iter()
            .map(|w| {
                let s = &w.stats;
                let mut r = vec![
                    fmt_coord(w.x),
                    s.samples.to_string(),
                    fmt_value(s.mean_level),
                    s.waves.to_string(),
                    fmt_value(s.height),
                    fmt_value(s.height_std),
                    fmt_value(s.height_max),
                    fmt_value(s.period),
                    fmt_value(s.period_std),
                    fmt_value(s.crest),
                    fmt_value(s.trough),
                ];
                if let Some(h) = target {
                    r.push(fmt_value(s.height / h));
                }
                r
            })
            .collect();
        let p = out.join(format!("waves_{name}.csv"));
        write_table(&p, sep, &header, &rows)?;
        files.push(p);
        if plots && ws.len() >= 2 {
            let mut curves = vec![Curve {
                label: "H (zero crossing)".into(),
                points: ws.iter().map(|w| (w.x, w.stats.height)).collect(),
            }];
            if let Some(h) = target {
                curves.push(Curve {
                    label: "H target (paddle)".into(),
                    points: vec![(ws[0].x, h), (ws[ws.len() - 1].x, h)],
                });
            }
            let title = format!("{name}: wave height along the flume");
            files.extend(plot::write(
                &out.join("plots").join(format!("waves_{name}_height")),
                &Chart {
                    title: &title,
                    x_label: "x [m]",
                    y_label: "H [m]",
                    curves: &curves,
                    markers: true,
                },
            )?);
        }
    }
    Ok(files)
}

/// The zero-crossing window at a gauge at `x`: `waves.window` resolved against the run's end,
/// or the gauge's steady window (`steady`; the case's paddle and the report's `reflection_x`,
/// default the domain's end).
pub(super) fn waves_window(
    w: &probes::WavesSpec,
    lf: &probes::LinesFile,
    case: &ResolvedCase,
    src: &Source,
    x: f64,
    times: &[f64],
    run_end: f64,
) -> Result<Option<[f64; 2]>, PostError> {
    let Some(win) = w.window else {
        return Ok(None);
    };
    if let Some(r) = win.range(run_end) {
        return Ok(Some(r));
    }
    let period = lf
        .report
        .as_ref()
        .and_then(|r| report::wave_params(r, case))
        .map(|p| p.period)
        .ok_or_else(|| {
            src.err(
                "waves.window",
                "`steady` needs a regular wave (the case's paddle, or report.wave) for the wave's period: give [FROM, TO]",
            )
        })
        .or_else(|e| {
            case.paddle
                .as_ref()
                .and_then(|p| p.regular_wave())
                .map(|w| w.1)
                .ok_or(e)
        })?;
    let x_r = lf.report.as_ref().and_then(|r| r.reflection_x);
    let (t0, t1) = (
        times.first().copied().unwrap_or(0.0),
        times.last().copied().unwrap_or(0.0),
    );
    Ok(Some(report::steady_at(case, period, x, x_r, t0, t1)))
}

/// Each gauge's spectrum and zero-crossing statistics, or why it has none: (set, x, analysis).
type GaugeSpectra = Vec<(
    String,
    f64,
    Result<spectrum::GaugeAnalysis, spectrum::SpectrumError>,
)>;

/// The wave statistics and spectra at the elevation gauges `waves:` names, listing the
/// resolved window and warning of gauges without whole waves or a spectrum.
pub(super) fn wave_stats(
    inp: &Inputs,
    src: &Source,
    notes: &mut Notes,
) -> Result<WaveResults, PostError> {
    let mut waves = Vec::new();
    let mut spectra: GaugeSpectra = Vec::new();
    let mut reflection = None;
    if let Some(w) = &inp.lf.waves {
        let windows;
        (waves, windows, spectra) = analyse_gauges(inp, src, w)?;
        if let Some(win) = w.window {
            notes
                .resolved
                .push(window_resolved(win, inp.run_end, &windows));
        }
        check_whole_waves(w, &mut waves, inp.run_end, &mut notes.warnings);
        if let Some(r) = &w.reflection {
            match irregular_reflection(inp, w, r, &windows, &spectra) {
                Ok(r) => reflection = Some(r),
                Err(why) => notes
                    .warnings
                    .push(format!("waves.reflection skipped: {why}")),
            }
        }
    }
    // Gauges without a spectrum (too short a window, dry samples): one warning.
    if waves.is_empty() {
        spectra.clear();
    }
    if let Some(m) = no_spectrum_warning(&spectra) {
        notes.warnings.push(m);
    }
    // the paddle's target wave, for a signal made of components (irregular, focused): its
    // spectrum at each gauge beside the measured one
    let target = inp.case.paddle.as_ref().and_then(|p| {
        let components = matches!(p.source, MotionSource::Irregular | MotionSource::Focused);
        components
            .then(|| TargetWave::new(&p.law, p.depth, inp.case.constants.g))
            .flatten()
            .map(|t| (t, p.x0))
    });
    let spectra = spectra
        .into_iter()
        .filter_map(|(set, x, r)| {
            r.ok().map(|analysis| spectrum::GaugeSpectrum {
                target: target
                    .as_ref()
                    .and_then(|(t, x0)| spectrum::target_spectrum(t, x - x0, &analysis)),
                set,
                x,
                analysis,
            })
        })
        .collect();
    Ok(WaveResults {
        waves,
        spectra,
        reflection,
    })
}

/// What the `waves:` section gives: the gauges' statistics, their spectra and the three-gauge
/// reflection.
pub(super) struct WaveResults {
    /// Zero-crossing statistics per gauge.
    pub waves: Vec<GaugeWaves>,
    /// Spectra of the gauges that have one.
    pub spectra: Vec<spectrum::GaugeSpectrum>,
    /// `waves.reflection`, where it could be made.
    pub reflection: Option<IrregularReflection>,
}

/// Each gauge's statistics, window (x, [from, to]; where it has one) and spectrum.
#[allow(clippy::type_complexity)]
fn analyse_gauges(
    inp: &Inputs,
    src: &Source,
    w: &probes::WavesSpec,
) -> Result<(Vec<GaugeWaves>, Vec<(f64, [f64; 2])>, GaugeSpectra), PostError> {
    let (times, run_end) = (&inp.sampled.times, inp.run_end);
    let mut waves = Vec::new();
    let mut windows = Vec::new();
    let mut spectra = Vec::new();
    for (k, set) in inp.sets.iter().enumerate() {
        if set.kind != ProbeKind::Elevation || w.probes.as_ref().is_some_and(|n| n != &set.name) {
            continue;
        }
        for (i, p) in set.points.iter().enumerate() {
            let eta: Vec<f64> = inp.sampled.values[k].iter().map(|v| v[i]).collect();
            let window = waves_window(w, &inp.lf, &inp.case, src, p.x, times, run_end)?;
            if let Some(win) = window {
                windows.push((p.x, win));
            }
            let stats = analysis::zero_crossing(times, &eta, window, w.crossing);
            spectra.push((
                set.name.clone(),
                p.x,
                spectrum::analyse(times, &eta, window, w.crossing),
            ));
            waves.push(GaugeWaves {
                set: set.name.clone(),
                x: p.x,
                stats,
            });
        }
    }
    Ok((waves, windows, spectra))
}

/// `waves.window` as resolved: its range, or for `steady` the first and last gauges' windows.
fn window_resolved(win: probes::WindowSpec, run_end: f64, windows: &[(f64, [f64; 2])]) -> String {
    match (win.range(run_end), windows.first(), windows.last()) {
        (Some(r), _, _) => format!(
            "waves.window = {} -> {} to {} s",
            win.describe(),
            fmt_coord(r[0]),
            fmt_coord(r[1])
        ),
        (None, Some(a), Some(b)) => format!(
            "waves.window = steady -> {} to {} s at x = {} m ... {} to {} s at x = {} m",
            fmt_coord(a.1[0]),
            fmt_coord(a.1[1]),
            fmt_coord(a.0),
            fmt_coord(b.1[0]),
            fmt_coord(b.1[1]),
            fmt_coord(b.0)
        ),
        _ => "waves.window = steady".into(),
    }
}

/// Warns of gauges with no whole wave in their window; when no gauge has one, drops them all
/// (no waves file).
fn check_whole_waves(
    w: &probes::WavesSpec,
    waves: &mut Vec<GaugeWaves>,
    run_end: f64,
    warnings: &mut Vec<String>,
) {
    if !waves.is_empty() && waves.iter().all(|g| g.stats.waves == 0) {
        warnings.push(format!(
            "waves skipped: no gauge has a whole wave in its window{} (the frames end at t = {} s): no waves file",
            w.window.map_or(String::new(), |win| format!(" ({})", win.describe())),
            fmt_num(run_end)
        ));
        waves.clear();
    } else if waves.iter().any(|g| g.stats.waves == 0) {
        let empty: Vec<String> = waves
            .iter()
            .filter(|g| g.stats.waves == 0)
            .map(|g| fmt_coord(g.x))
            .collect();
        warnings.push(format!(
            "waves: {} of {} gauges have no whole wave in their window (x = {} m): their cells are empty",
            empty.len(),
            waves.len(),
            empty.join(", ")
        ));
    }
}

/// The one warning for the gauges that get no spectrum, if any.
fn no_spectrum_warning(spectra: &GaugeSpectra) -> Option<String> {
    let skipped: Vec<(f64, &spectrum::SpectrumError)> = spectra
        .iter()
        .filter_map(|(_, x, r)| r.as_ref().err().map(|e| (*x, e)))
        .collect();
    let (_, why) = skipped.first()?;
    Some(format!(
        "waves: {} of {} gauges get no spectrum (x = {} m){}: {why}",
        skipped.len(),
        spectra.len(),
        skipped
            .iter()
            .map(|(x, _)| fmt_coord(*x))
            .collect::<Vec<_>>()
            .join(", "),
        if skipped.len() == spectra.len() {
            ", no waves_spectra file"
        } else {
            ""
        },
        why = if skipped.len() > 1 {
            format!("at x = {} m: {why}", fmt_coord(skipped[0].0))
        } else {
            why.to_string()
        }
    ))
}

/// `waves.reflection`: Mansard & Funke's split of the three gauges' records over their common
/// window (the intersection of their windows), resampled to a uniform step; `Err` is the
/// warning when it cannot be made (a gauge missing from the set, dry samples, no band).
pub(super) fn irregular_reflection(
    inp: &Inputs,
    w: &probes::WavesSpec,
    r: &probes::ThreeGaugeSpec,
    windows: &[(f64, [f64; 2])],
    spectra: &GaugeSpectra,
) -> Result<IrregularReflection, String> {
    let times = &inp.sampled.times;
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-6 * (1.0 + a.abs());
    let mut series: Vec<Vec<f64>> = Vec::new();
    for &x in &r.x {
        let found = inp
            .sets
            .iter()
            .enumerate()
            .filter(|(_, s)| {
                s.kind == ProbeKind::Elevation && w.probes.as_ref().is_none_or(|n| n == &s.name)
            })
            .find_map(|(k, s)| {
                let i = s.points.iter().position(|p| near(p.x, x))?;
                Some(inp.sampled.values[k].iter().map(|v| v[i]).collect())
            });
        series.push(found.ok_or_else(|| {
            format!(
                "no elevation gauge at x = {} m in the analysed set (waves.reflection.x names points of `waves.probes`)",
                fmt_coord(x)
            )
        })?);
    }
    let mut window = [f64::NEG_INFINITY, f64::INFINITY];
    for (x, win) in windows {
        if r.x.iter().any(|&g| near(g, *x)) {
            window = [window[0].max(win[0]), window[1].min(win[1])];
        }
    }
    let window = (window[0].is_finite() || window[1].is_finite()).then_some(window);
    let uniform: Vec<spectrum::Uniform> = series
        .iter()
        .map(|eta| spectrum::resample(times, eta, window))
        .collect::<Result<_, _>>()
        .map_err(|e| format!("at the three gauges: {e}"))?;
    let band = match r.band {
        Some(b) => b,
        None => {
            let tp = spectra
                .iter()
                .find(|(_, x, _)| near(*x, r.x[0]))
                .and_then(|(_, _, a)| a.as_ref().ok())
                .map(|a| a.params.tp)
                .ok_or("no spectrum at the first gauge to take the peak frequency from: give waves.reflection.band")?;
            [0.5 / tp, 1.5 / tp]
        }
    };
    let u = &uniform;
    crate::reflection_irregular::three_gauge(
        r.x,
        [&u[0].values, &u[1].values, &u[2].values],
        u[0].dt,
        inp.depth,
        inp.case.constants.g,
        band,
    )
    .map_err(|e| e.to_string())
}

/// The summary's lines on the three-gauge reflection.
pub(super) fn irregular_reflection_summary(r: &IrregularReflection) -> String {
    format!(
        "reflection of irregular waves (Mansard & Funke 1980; gauges at x = {}, {}, {} m, band {} to {} Hz, {} frequencies fitted, {} left out as ill-conditioned):\n  Hm0 incident {} m, Hm0 reflected {} m, Kr {}\n",
        fmt_coord(r.x[0]),
        fmt_coord(r.x[1]),
        fmt_coord(r.x[2]),
        fmt_value(r.band[0]),
        fmt_value(r.band[1]),
        r.bins.0,
        r.bins.1,
        fmt_value(r.hm0_incident),
        fmt_value(r.hm0_reflected),
        fmt_value(r.kr)
    )
}

/// `waves_reflection.csv`: the three-gauge reflection in one row.
pub(super) fn write_irregular_reflection(
    out: &Path,
    r: &IrregularReflection,
    sep: &CsvStyle,
) -> Result<PathBuf, PostError> {
    let header: Vec<String> = [
        "x1 [m]",
        "x2 [m]",
        "x3 [m]",
        "f_lo [Hz]",
        "f_hi [Hz]",
        "Hm0 incident [m]",
        "Hm0 reflected [m]",
        "Kr [-]",
        "frequencies fitted",
        "frequencies left out",
    ]
    .map(String::from)
    .to_vec();
    let row = vec![
        fmt_coord(r.x[0]),
        fmt_coord(r.x[1]),
        fmt_coord(r.x[2]),
        fmt_value(r.band[0]),
        fmt_value(r.band[1]),
        fmt_value(r.hm0_incident),
        fmt_value(r.hm0_reflected),
        fmt_value(r.kr),
        r.bins.0.to_string(),
        r.bins.1.to_string(),
    ];
    let p = out.join("waves_reflection.csv");
    write_table(&p, sep, &header, &[row])?;
    Ok(p)
}
