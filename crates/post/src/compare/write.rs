//! The comparison's table, compare.csv and plots ([`write`]).

use super::*;

pub(super) fn f4o(v: Option<f64>) -> String {
    v.map_or("–".into(), |v| format!("{v:.4}"))
}

pub(super) fn list(v: &[f64]) -> String {
    if v.is_empty() {
        return "–".into();
    }
    v.iter()
        .map(|x| format!("{x:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The table: rows are quantities, columns the runs found.
pub(super) fn table(c: &Comparison) -> String {
    let found: Vec<&Row> = c.rows.iter().filter(|r| r.found).collect();
    let mut m = String::new();
    let _ = write!(m, "| |");
    for r in &found {
        let _ = write!(m, " {} |", r.label.replace('|', "\\|"));
    }
    let _ = writeln!(m);
    let _ = writeln!(m, "|---|{}", "---|".repeat(found.len()));
    let mut line = |name: &str, f: &dyn Fn(&Row) -> String| {
        let _ = write!(m, "| {name} |");
        for r in &found {
            let _ = write!(m, " {} |", f(r).replace('|', "\\|"));
        }
        let _ = writeln!(m);
    };
    line("dp [m]", &|r| r.dp.map_or("–".into(), |v| v.to_string()));
    line("fluid particles", &|r| {
        r.particles.map_or("–".into(), |v| v.to_string())
    });
    line("analysis time [s]", &|r| {
        r.time.map_or("–".into(), |t| format!("{t:.3}"))
    });
    line("boundary, diffusion", &|r| {
        r.settings.clone().unwrap_or("–".into())
    });
    line("crests x [m]", &|r| list(&r.crests));
    line("troughs x [m]", &|r| list(&r.troughs));
    line("mean spacing [m]", &|r| f4o(r.mean_spacing));
    line("generation H / H_target", &|r| f4o(r.generation));
    for (k, x) in c.gauge_x.iter().enumerate() {
        line(&format!("H at x = {} m [m]", fmt_coord(*x)), &|r| {
            f4o(r.heights[k])
        });
    }
    line(
        "Constantin's checks passed",
        &|r| match (r.checks_passed, r.checks_applicable) {
            (Some(p), Some(a)) => format!("{p}/{a}"),
            _ => "–".into(),
        },
    );
    line(
        "bed u, crest 1 to the next trough: fraction of consecutive samples decreasing",
        &|r| match (&r.bed_line, r.bed_u_fraction) {
            (Some(l), Some(v)) => format!("{v:.4} ({l})"),
            _ => "–".into(),
        },
    );
    line("bed line: RMS(w) / ((H/2) omega)", &|r| f4o(r.bed_v_rms));
    line(
        "phase-averaged bed u, crest to trough: fraction decreasing",
        &|r| match (r.pa_bed_u_fraction, r.pa_x) {
            (Some(v), Some(x)) => format!("{v:.4} (x = {} m)", fmt_coord(x)),
            (Some(v), None) => format!("{v:.4}"),
            _ => "–".into(),
        },
    );
    line("phase-averaged bed line: RMS(w) / ((H/2) omega)", &|r| {
        f4o(r.pa_bed_v_rms)
    });
    m
}

/// Writes the comparison's plots (with `plots`) under `dir/plots` and `dir/compare.csv`;
/// returns the markdown section and the files written (compare.csv in `style`).
pub fn write(
    dir: &Path,
    c: &Comparison,
    plots: bool,
    heading: &str,
    style: &crate::csv_out::CsvStyle,
) -> Result<(String, Vec<PathBuf>), PostError> {
    let mut files = Vec::new();
    let mut m = String::new();
    let _ = writeln!(m, "## {heading}\n");
    let found = c.rows.iter().filter(|r| r.found).count();
    let _ = writeln!(
        m,
        "{found} of {} runs found: each run's report and, where its case directory has one, its case.yaml. The bed line runs from crest 1 to the next trough, its position normalised to (x - x_crest) / (x_trough - x_crest) so that runs whose crests lie apart overlay; its u fraction is over samples thinned to the run's own 2h, as in its `bed_u_monotonic` check.\n",
        c.rows.len()
    );
    let _ = writeln!(m, "{}", table(c));
    let missing: Vec<&Row> = c.rows.iter().filter(|r| !r.found).collect();
    if !missing.is_empty() {
        for r in missing {
            let _ = writeln!(
                m,
                "- `{}`: missing: {}",
                r.label,
                r.missing.as_deref().unwrap_or("")
            );
        }
        let _ = writeln!(m);
    }
    let other_notes: Vec<&String> = c
        .notes
        .iter()
        .filter(|n| !n.contains("` is missing: "))
        .collect();
    for n in &other_notes {
        let _ = writeln!(m, "- {n}");
    }
    if !other_notes.is_empty() {
        let _ = writeln!(m);
    }
    if plots {
        let pd = dir.join("plots");
        let mut fig = |m: &mut String, stem: &str, chart: Chart| -> Result<(), PostError> {
            files.extend(plot::write(&pd.join(stem), &chart)?);
            let _ = writeln!(m, "![{}](plots/{stem}.png)\n", chart.title);
            Ok(())
        };
        let rf = &c.reference;
        let with = |f: fn(&Curves) -> &Vec<(f64, f64)>, time: bool| -> Vec<Curve> {
            c.curves
                .iter()
                .filter(|k| !f(k).is_empty())
                .map(|k| Curve {
                    label: if time && k.time.is_finite() {
                        format!("{} (t = {:.3} s)", k.label, k.time)
                    } else {
                        k.label.clone()
                    },
                    points: f(k).clone(),
                })
                .collect()
        };
        // 1. the surface
        let mut curves = with(|k| &k.surface, true);
        if !curves.is_empty() && rf.crest.is_finite() {
            let xs = curves.iter().flat_map(|k| k.points.iter().map(|p| p.0));
            let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |a, x| {
                (a.0.min(x), a.1.max(x))
            });
            curves.push(Curve {
                label: format!("exact crest {:.4} m", rf.crest),
                points: vec![(lo, rf.crest), (hi, rf.crest)],
            });
            curves.push(Curve {
                label: format!("exact trough {:.4} m", rf.trough),
                points: vec![(lo, rf.trough), (hi, rf.trough)],
            });
        }
        if !curves.is_empty() {
            fig(
                &mut m,
                "compare_surface",
                Chart {
                    title: "surface elevation along the flume at each run's analysis time",
                    x_label: "x [m]",
                    y_label: "eta [m]",
                    curves: &curves,
                    markers: false,
                },
            )?;
        }
        // 2. H along the flume
        let mut curves = with(|k| &k.heights, false);
        if !curves.is_empty() {
            let (lo, hi) = (
                c.gauge_x.first().copied().unwrap_or(0.0),
                c.gauge_x.last().copied().unwrap_or(1.0),
            );
            if rf.height.is_finite() && rf.height > 0.0 {
                curves.push(Curve {
                    label: format!("H target {} m", rf.height),
                    points: vec![(lo, rf.height), (hi, rf.height)],
                });
            }
            fig(
                &mut m,
                "compare_height",
                Chart {
                    title: "wave height along the flume (zero down-crossing, steady window)",
                    x_label: "x [m]",
                    y_label: "H [m]",
                    curves: &curves,
                    markers: true,
                },
            )?;
        }
        // 3. u and v along the bed, crest to trough
        for (stem, title, y_label, pick, ex) in [
            (
                "compare_bed_u",
                "u along the bed line, crest 1 to the next trough",
                "u [m/s]",
                (|k: &Curves| &k.bed_u) as fn(&Curves) -> &Vec<(f64, f64)>,
                rf.bed.as_ref().map(|b| b.u.clone()),
            ),
            (
                "compare_bed_v",
                "w along the bed line, crest 1 to the next trough",
                "w [m/s]",
                |k: &Curves| &k.bed_v,
                rf.bed.as_ref().map(|b| b.v.clone()),
            ),
        ] {
            let mut curves = with(pick, false);
            if curves.is_empty() {
                continue;
            }
            if let (Some(b), Some(vals)) = (&rf.bed, ex) {
                curves.push(Curve {
                    label: "exact (stream function)".into(),
                    points: normalised(&b.x).into_iter().zip(vals).collect(),
                });
            }
            fig(
                &mut m,
                stem,
                Chart {
                    title,
                    x_label: "(x - x_crest) / (x_trough - x_crest) [-]",
                    y_label,
                    curves: &curves,
                    markers: false,
                },
            )?;
        }
        // 4. u under crest 1
        let mut curves = with(|k| &k.crest_u, false);
        if !curves.is_empty() {
            if let Some(p) = &rf.crest_profile {
                curves.push(Curve {
                    label: "exact (stream function)".into(),
                    points: p.u.iter().copied().zip(p.z.iter().copied()).collect(),
                });
            }
            fig(
                &mut m,
                "compare_crest_u",
                Chart {
                    title: "u under crest 1",
                    x_label: "u [m/s]",
                    y_label: "z [m]",
                    curves: &curves,
                    markers: false,
                },
            )?;
        }
    }

    let mut header: Vec<String> = [
        "label",
        "found",
        "dir",
        "report",
        "dp [m]",
        "fluid particles",
        "time [s]",
        "settings",
        "crests x [m]",
        "troughs x [m]",
        "mean spacing [m]",
        "generation H / H_target [-]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    header.extend(
        c.gauge_x
            .iter()
            .map(|x| format!("H x={} [m]", fmt_coord(*x))),
    );
    header.extend(
        [
            "checks passed",
            "checks applicable",
            "bed line",
            "bed u fraction decreasing [-]",
            "bed RMS w / ((H/2) omega) [-]",
            "bed numbers from",
            "phase-averaged bed u fraction decreasing [-]",
            "phase-averaged bed RMS w / ((H/2) omega) [-]",
            "missing",
        ]
        .iter()
        .map(|s| s.to_string()),
    );
    let o = |v: Option<f64>| v.map_or(String::new(), fmt_value);
    let join = |v: &[f64]| {
        v.iter()
            .map(|x| fmt_coord(*x))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let rows: Vec<Vec<String>> = c
        .rows
        .iter()
        .map(|r| {
            let mut v = vec![
                r.label.clone(),
                r.found.to_string(),
                r.dir
                    .as_ref()
                    .map_or(String::new(), |d| d.display().to_string()),
                r.report.display().to_string(),
                r.dp.map_or(String::new(), |v| v.to_string()),
                r.particles.map_or(String::new(), |v| v.to_string()),
                r.time.map_or(String::new(), fmt_coord),
                r.settings.clone().unwrap_or_default(),
                join(&r.crests),
                join(&r.troughs),
                o(r.mean_spacing),
                o(r.generation),
            ];
            v.extend(r.heights.iter().map(|h| o(*h)));
            v.extend([
                r.checks_passed.map_or(String::new(), |v| v.to_string()),
                r.checks_applicable.map_or(String::new(), |v| v.to_string()),
                r.bed_line.clone().unwrap_or_default(),
                o(r.bed_u_fraction),
                o(r.bed_v_rms),
                r.bed_from.clone().unwrap_or_default(),
                o(r.pa_bed_u_fraction),
                o(r.pa_bed_v_rms),
                r.missing.clone().unwrap_or_default(),
            ]);
            v
        })
        .collect();
    let p = dir.join("compare.csv");
    write_table(&p, style, &header, &rows)?;
    files.push(p);
    Ok((m, files))
}
