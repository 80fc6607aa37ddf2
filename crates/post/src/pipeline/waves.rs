//! The waves file and plots, and each gauge's zero-crossing window.

use super::*;

pub(super) fn write_waves(
    out: &Path,
    waves: &[GaugeWaves],
    case: &ResolvedCase,
    sep: &CsvStyle,
    plots: bool,
) -> Result<Vec<PathBuf>, PostError> {
    let mut files = Vec::new();
    let target = case.paddle.map(|p| p.wave_height);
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
                "`steady` needs the case's paddle (or report.wave) for the wave's period: give [FROM, TO]",
            )
        })
        .or_else(|e| case.paddle.map(|p| p.period).ok_or(e))?;
    let x_r = lf.report.as_ref().and_then(|r| r.reflection_x);
    let (t0, t1) = (
        times.first().copied().unwrap_or(0.0),
        times.last().copied().unwrap_or(0.0),
    );
    Ok(Some(report::steady_at(case, period, x, x_r, t0, t1)))
}
