//! The solver's own gauges (`<case>/gauges/elevation.csv` and `points.csv`, sampled every
//! gauge interval, far finer than the frames) plotted beside post's: `gauges_solver_eta`,
//! `gauges_solver_u`, `gauges_solver_w`, `gauges_solver_p` under the plots folder. Their headers
//! are the solver's, in the one style post writes too: `eta at x=1 m [m]`,
//! `u at (x=1 z=0.5) m [m/s]`. And the warning on a report whose plots compare a wave still
//! ramping up with the steady theory ([`unsteady_warning`]).

use crate::csv_out::fmt_num;
use crate::plot::{self, Chart, Curve};
use crate::PostError;
use std::path::{Path, PathBuf};

pub use crate::gauge_files::{read, split_header, GaugeTable};

/// Plots the solver's gauge files of the case in `gauges_dir` (those that exist) under
/// `plots_dir`; returns the files written and the curves drawn.
pub fn plot_all(gauges_dir: &Path, plots_dir: &Path) -> Result<(Vec<PathBuf>, usize), PostError> {
    let mut files = Vec::new();
    let mut drawn = 0;
    for name in ["elevation.csv", "points.csv"] {
        let path = gauges_dir.join(name);
        if !path.is_file() {
            continue;
        }
        let t = read(&path)?;
        if t.times.is_empty() {
            continue;
        }
        let digits = plot::series_digits(&t.times);
        // one plot per variable, in the order the file gives them
        let mut vars: Vec<(String, String)> = Vec::new();
        for h in &t.headers {
            let (v, _, u) = split_header(h);
            if !vars.iter().any(|(w, _)| *w == v) {
                vars.push((v, u));
            }
        }
        for (var, unit) in vars {
            let curves: Vec<Curve> = t
                .headers
                .iter()
                .zip(&t.columns)
                .filter(|(h, _)| split_header(h).0 == var)
                .map(|(h, col)| Curve {
                    label: split_header(h).1,
                    points: t.times.iter().copied().zip(col.iter().copied()).collect(),
                })
                .collect();
            let title = format!(
                "solver gauges ({name}): {var} against time, every {} s",
                plot::fmt_time(sample_interval(&t.times), digits)
            );
            let ylab = if unit.is_empty() {
                var.clone()
            } else {
                format!("{var} [{unit}]")
            };
            let stem_var = if var == "surface z" {
                "z"
            } else {
                var.as_str()
            };
            let stem_var: String = stem_var
                .chars()
                .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
                .collect();
            let d = plot::write_counted(
                &plots_dir.join(format!("gauges_solver_{stem_var}")),
                &Chart::time_series(&title, &ylab, &curves),
            )?;
            drawn += d.curves;
            files.extend(d.files);
        }
    }
    Ok((files, drawn))
}

fn sample_interval(times: &[f64]) -> f64 {
    let mut d: Vec<f64> = times
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    d.sort_by(f64::total_cmp);
    d.get(d.len() / 2).copied().unwrap_or(f64::NAN)
}

/// The warning for a report whose plots compare an unsteady wave with the steady theory: when
/// the analysis time `time` comes before `steady_far`, the time from which the wave is steady
/// at the far end `x_far` of the analysed stretch (the report's steady-window start,
/// [`crate::report::steady_at`]: the paddle's ramp, the travel at the group velocity and two
/// periods), or a phase-average window `(x, window, steady at x)` starts before the wave is
/// steady there. None when steady.
pub fn unsteady_warning(
    time: f64,
    x_far: f64,
    steady_far: f64,
    phase: Option<(f64, [f64; 2], f64)>,
) -> Option<String> {
    let mut w = Vec::new();
    if time < steady_far {
        w.push(format!(
            "the report's time t = {} s is before the wave is steady over its stretch (at x = {} m from t = {} s: the paddle's ramp, the travel at the group velocity and two periods): its plots compare a wave still ramping up with the steady exact wave",
            fmt_num(time),
            fmt_num(x_far),
            fmt_num(steady_far)
        ));
    }
    if let Some((x, win, steady)) = phase {
        if win[0] < steady {
            w.push(format!(
                "the phase-average window starts at t = {} s, before the wave is steady at x = {} m (t = {} s): its profiles mix the ramp-up with the steady wave",
                fmt_num(win[0]),
                fmt_num(x),
                fmt_num(steady)
            ));
        }
    }
    (!w.is_empty()).then(|| w.join("; "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn headers_split_into_variable_place_and_unit() {
        assert_eq!(
            split_header("eta at x=2.7 m [m]"),
            ("eta".into(), "x=2.7 m".into(), "m".into())
        );
        assert_eq!(
            split_header("u at (x=1 z=0.5) m [m/s]"),
            ("u".into(), "(x=1 z=0.5) m".into(), "m/s".into())
        );
        assert_eq!(
            split_header("surface z at x=3 m [m]"),
            ("surface z".into(), "x=3 m".into(), "m".into())
        );
    }

    #[test]
    fn the_solvers_gauges_are_read_and_plotted_every_column() {
        let dir = tempfile::tempdir().unwrap();
        let g = dir.path().join("gauges");
        std::fs::create_dir_all(&g).unwrap();
        let mut e = String::from("time [s]");
        for x in 0..12 {
            e.push_str(&format!(",eta at x={x} m [m]"));
        }
        e.push('\n');
        for i in 0..200 {
            let t = i as f64 * 0.005;
            e.push_str(&format!("{t:.6}"));
            for x in 0..12 {
                // gauge 11 dry throughout
                if x == 11 {
                    e.push(',');
                } else {
                    e.push_str(&format!(",{:.6}", 0.1 * (t * 4.0 - x as f64).sin()));
                }
            }
            e.push('\n');
        }
        std::fs::write(g.join("elevation.csv"), e).unwrap();
        std::fs::write(
            g.join("points.csv"),
            "time [s],u at (x=1 z=0.5) m [m/s],w at (x=1 z=0.5) m [m/s],p at (x=1 z=0.5) m [Pa]\n0.000000,0.1,0.0,4000.00\n0.005000,0.2,,4001.00\n",
        )
        .unwrap();
        // the solver's `run.csv: {separator: ";", decimal_comma: true}` style reads alike
        std::fs::write(
            g.join("de.csv"),
            "time [s];eta at x=1 m [m];eta at x=2 m [m]\n0,005000;0,012500;\n",
        )
        .unwrap();
        let t = read(&g.join("de.csv")).unwrap();
        assert_eq!(t.headers, ["eta at x=1 m [m]", "eta at x=2 m [m]"]);
        assert_eq!(t.times, [0.005]);
        assert_eq!(t.columns[0], [0.0125]);
        assert!(t.columns[1][0].is_nan());
        std::fs::remove_file(g.join("de.csv")).unwrap();
        let t = read(&g.join("elevation.csv")).unwrap();
        assert_eq!(t.headers.len(), 12);
        assert_eq!(t.times.len(), 200);
        assert!(t.columns[11].iter().all(|v| v.is_nan()));
        let pd = dir.path().join("plots");
        let (files, curves) = plot_all(&g, &pd).unwrap();
        // eta: 12 curves; points: u, w, p one each
        assert_eq!(curves, 15);
        for stem in ["eta", "u", "w", "p"] {
            assert!(
                files.contains(&pd.join(format!("gauges_solver_{stem}.png"))),
                "{stem}"
            );
        }
        let svg = std::fs::read_to_string(pd.join("gauges_solver_eta.svg")).unwrap();
        assert!(svg.contains("x=11 m (dry: no fluid)"));
        assert!(svg.contains("every 0.0050 s"), "title with the interval");
        // no gauges: nothing
        let (files, _) = plot_all(&dir.path().join("none"), &pd).unwrap();
        assert!(files.is_empty());
    }

    #[test]
    fn a_report_before_the_wave_is_steady_is_warned_about() {
        // steady at the stretch's end (5 m) from 7 s
        let w = unsteady_warning(3.0, 5.0, 7.0, None).unwrap();
        assert!(w.contains("t = 3 s") && w.contains("from t = 7 s"), "{w}");
        assert!(unsteady_warning(7.5, 5.0, 7.0, None).is_none());
        let w = unsteady_warning(7.5, 5.0, 7.0, Some((4.0, [5.0, 9.0], 6.0))).unwrap();
        assert!(w.contains("phase-average window starts at t = 5 s"), "{w}");
        assert!(!w.contains("report's time"), "{w}");
        assert!(unsteady_warning(7.5, 5.0, 7.0, Some((4.0, [6.0, 9.0], 6.0))).is_none());
        // 16-digit numbers are printed short
        let w = unsteady_warning(0.600133824123, 5.0, 7.123456789, None).unwrap();
        assert!(w.contains("t = 0.600134 s") && w.contains("7.12346"), "{w}");
    }
}
