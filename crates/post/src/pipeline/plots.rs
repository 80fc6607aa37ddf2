//! Each probe set's plots.

use super::*;

/// Up to `n` indices spread evenly over `0..len` (always including the last).
pub(super) fn spread(len: usize, n: usize) -> Vec<usize> {
    if len <= n {
        return (0..len).collect();
    }
    let mut v: Vec<usize> = (0..n).map(|i| (i * (len - 1)) / (n - 1).max(1)).collect();
    v.dedup();
    v
}

/// One curve at each of up to four output times spread over `times` (labelled with the time
/// to `digits`), through the set's probes: `point(t, i, probe)` for time index t, probe i.
fn snapshot_curves(
    set: &ProbeSet,
    times: &[f64],
    digits: usize,
    point: impl Fn(usize, usize, &probes::Probe) -> (f64, f64),
) -> Vec<Curve> {
    spread(times.len(), 4)
        .into_iter()
        .map(|t| Curve {
            label: format!("t = {} s", plot::fmt_time(times[t], digits)),
            points: set
                .points
                .iter()
                .enumerate()
                .map(|(i, p)| point(t, i, p))
                .collect(),
        })
        .collect()
}

pub(super) fn plot_set(
    dir: &Path,
    set: &ProbeSet,
    times: &[f64],
    values: &[Vec<f64>],
) -> Result<Vec<PathBuf>, PostError> {
    let nv = set.vars.len();
    let mut files = Vec::new();
    let col = |t: usize, i: usize, k: usize| values[t][i * nv + k];
    let digits = plot::series_digits(times);
    for (k, var) in set.vars.iter().enumerate() {
        let header = var.header();
        let ylab = header.as_str();
        // the plot `<set>_<var><suffix>` of `curves`, its files added to `files`
        let mut write =
            |suffix: &str, title: &str, axes: (&str, &str), curves: &[Curve], markers| {
                let chart = Chart {
                    title,
                    x_label: axes.0,
                    y_label: axes.1,
                    curves,
                    markers,
                };
                let stem = format!("{}_{}{suffix}", set.name, var.name());
                files.extend(plot::write(&dir.join(stem), &chart)?);
                Ok::<_, PostError>(())
            };
        match set.kind {
            ProbeKind::Elevation | ProbeKind::Points => {
                // every probe its curve (split into panels past the palette's size)
                let curves: Vec<Curve> = (0..set.points.len())
                    .map(|i| Curve {
                        label: csv_out::at(set.kind, set.points[i].x, set.points[i].z),
                        points: times
                            .iter()
                            .enumerate()
                            .map(|(t, &tt)| (tt, col(t, i, k)))
                            .collect(),
                    })
                    .collect();
                let title = format!("{}: {} against time", set.name, var.name());
                write("", &title, ("time [s]", ylab), &curves, times.len() < 30)?;
                if set.kind == ProbeKind::Elevation && set.points.len() >= 4 {
                    let curves = snapshot_curves(set, times, digits, |t, i, p| (p.x, col(t, i, k)));
                    let title = format!("{}: eta along the flume", set.name);
                    let markers = set.points.len() < 30;
                    write("_along_x", &title, ("x [m]", ylab), &curves, markers)?;
                }
            }
            ProbeKind::Line | ProbeKind::Bed | ProbeKind::Vertical | ProbeKind::Face => {
                let vertical = set.kind == ProbeKind::Vertical
                    || (set.kind == ProbeKind::Face
                        && set.points.iter().all(|p| p.x == set.points[0].x));
                let horizontal = set.points.iter().all(|p| p.z == set.points[0].z);
                let x0 = (set.points[0].x, set.points[0].z);
                let along = |p: &probes::Probe| {
                    if vertical {
                        p.z
                    } else if horizontal {
                        p.x
                    } else {
                        ((p.x - x0.0).powi(2) + (p.z - x0.1).powi(2)).sqrt()
                    }
                };
                let curves = snapshot_curves(set, times, digits, |t, i, p| {
                    if vertical {
                        (col(t, i, k), along(p))
                    } else {
                        (along(p), col(t, i, k))
                    }
                });
                let title = format!("{}: {} along the {}", set.name, var.name(), set.kind.name());
                let a_label = if vertical {
                    "z [m]"
                } else if horizontal {
                    "x [m]"
                } else {
                    "distance along the line [m]"
                };
                let axes = if vertical {
                    (ylab, a_label)
                } else {
                    (a_label, ylab)
                };
                write("", &title, axes, &curves, set.points.len() < 30)?;
            }
            ProbeKind::Grid => {}
        }
    }
    Ok(files)
}
