//! Writing the loads' analysis ([`crate::loads`]): `loads.csv` (one column per body and
//! component, units in the header; one row per statistic), each face set's force
//! `<set>_force.csv`, and per body and component the time series with its peaks and troughs
//! marked (`plots/loads_<body>_<component>`).

use crate::csv_out::{fmt_coord, fmt_value, write_table, CsvStyle};
use crate::loads::{LoadResult, Signal};
use crate::plot::{self, Chart, Curve};
use crate::PostError;
use std::path::{Path, PathBuf};

/// The rows of `loads.csv`: each statistic's label.
const ROWS: [&str; 10] = [
    "window from [s]",
    "window to [s]",
    "samples",
    "waves",
    "mean",
    "max",
    "min",
    "F1/3 (mean of the highest third of the peaks)",
    "trough 1/3 (mean of the lowest third of the troughs)",
    "amplitude (mean of half the peak-to-trough ranges)",
];

/// A result's cells, in the order of [`ROWS`].
fn cells(r: &LoadResult) -> [String; 10] {
    let s = &r.stats;
    [
        fmt_coord(r.window[0]),
        fmt_coord(r.window[1]),
        s.samples.to_string(),
        s.waves.to_string(),
        fmt_value(s.mean),
        fmt_value(s.max),
        fmt_value(s.min),
        fmt_value(s.f13),
        fmt_value(s.trough13),
        fmt_value(s.amplitude),
    ]
}

/// Writes `loads.csv` in `out`: the first column names the statistic, then one column per
/// result headed `Fx caisson [N/m]` (the statistics in that unit, the counts and window
/// as their rows say).
pub fn write_loads_csv(
    out: &Path,
    results: &[LoadResult],
    sep: &CsvStyle,
) -> Result<PathBuf, PostError> {
    let mut header = vec!["statistic".to_string()];
    header.extend(results.iter().map(|r| r.signal.header()));
    let all: Vec<[String; 10]> = results.iter().map(cells).collect();
    let rows: Vec<Vec<String>> = ROWS
        .iter()
        .enumerate()
        .map(|(k, label)| {
            let mut row = vec![label.to_string()];
            row.extend(all.iter().map(|c| c[k].clone()));
            row
        })
        .collect();
    let p = out.join("loads.csv");
    write_table(&p, sep, &header, &rows)?;
    Ok(p)
}

/// Writes a face set's force `<name>_force.csv`: time, Fx and Fz [N/m].
pub fn write_face_csv(
    out: &Path,
    name: &str,
    signals: &[Signal; 2],
    sep: &CsvStyle,
) -> Result<PathBuf, PostError> {
    let header = vec![
        "time [s]".to_string(),
        signals[0].header(),
        signals[1].header(),
    ];
    let rows: Vec<Vec<String>> = signals[0]
        .times
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            vec![
                fmt_coord(t),
                fmt_value(signals[0].values[i]),
                fmt_value(signals[1].values[i]),
            ]
        })
        .collect();
    let p = out.join(format!("{name}_force.csv"));
    write_table(&p, sep, &header, &rows)?;
    Ok(p)
}

/// The file-name stem of a result's plot: `loads_caisson_Fx`, `loads_face_wall_p_Fz` (anything
/// but letters, digits, `_` and `-` becomes `_`).
pub fn plot_stem(r: &LoadResult) -> String {
    let raw = format!("loads_{}_{}", r.signal.body, r.signal.component);
    raw.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Plots each result under `plots`: the whole record, the analysed (smoothed) signal where it
/// differs, the mean, and the waves' peaks and troughs as markers.
pub fn plot_loads(plots: &Path, results: &[LoadResult]) -> Result<Vec<PathBuf>, PostError> {
    let mut files = Vec::new();
    for r in results {
        let s = &r.signal;
        let mut curves = vec![Curve {
            label: "record".into(),
            points: s
                .times
                .iter()
                .copied()
                .zip(s.values.iter().copied())
                .collect(),
        }];
        let raw_in_window: Vec<(f64, f64)> = s
            .times
            .iter()
            .copied()
            .zip(s.values.iter().copied())
            .filter(|p| p.0 >= r.window[0] && p.0 <= r.window[1] && p.1.is_finite())
            .collect();
        if raw_in_window != r.analysed {
            curves.push(Curve {
                label: "analysed (moving average)".into(),
                points: r.analysed.clone(),
            });
        }
        curves.push(Curve {
            label: format!("mean {}", fmt_value(r.stats.mean)),
            points: vec![(r.window[0], r.stats.mean), (r.window[1], r.stats.mean)],
        });
        let lines = curves.len();
        curves.push(Curve {
            label: format!(
                "peaks ({} waves, F1/3 {})",
                r.stats.waves,
                fmt_value(r.stats.f13)
            ),
            points: r.waves.peaks.clone(),
        });
        curves.push(Curve {
            label: "troughs".into(),
            points: r.waves.troughs.clone(),
        });
        let marked: Vec<bool> = (0..curves.len()).map(|k| k >= lines).collect();
        let title = format!(
            "{} on {} against time: waves by zero up-crossing over {}-{} s",
            s.component,
            s.body,
            fmt_coord(r.window[0]),
            fmt_coord(r.window[1])
        );
        let ylab = format!("{} [{}]", s.component, s.unit);
        files.extend(plot::write_marked(
            &plots.join(plot_stem(r)),
            &Chart::time_series(&title, &ylab, &curves),
            &marked,
        )?);
    }
    Ok(files)
}
