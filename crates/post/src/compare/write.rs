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
    let mut m = section_text(c, heading);
    if plots {
        write_plots(&dir.join("plots"), c, &mut m, &mut files)?;
    }
    let rows: Vec<Vec<String>> = c.rows.iter().map(csv_row).collect();
    let p = dir.join("compare.csv");
    write_table(&p, style, &csv_header(&c.gauge_x), &rows)?;
    files.push(p);
    Ok((m, files))
}

/// The section's markdown before its plots: the heading, what was read, the table, the
/// missing runs and the other notes.
fn section_text(c: &Comparison, heading: &str) -> String {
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
    m
}

/// One of the comparison's plots: its file stem, its chart's text and its curves.
struct Figure {
    stem: &'static str,
    title: String,
    x_label: &'static str,
    y_label: String,
    markers: bool,
    curves: Vec<Curve>,
}

/// Writes each plot that has curves under `pd`, linking it from the markdown `m`.
fn write_plots(
    pd: &Path,
    c: &Comparison,
    m: &mut String,
    files: &mut Vec<PathBuf>,
) -> Result<(), PostError> {
    let figures = [
        surface_figure(c),
        height_figure(c),
        bed_figure(c, "compare_bed_u", "u", |k| &k.bed_u, |b| &b.flow.u),
        bed_figure(c, "compare_bed_v", "w", |k| &k.bed_v, |b| &b.flow.v),
        crest_u_figure(c),
    ];
    for f in figures.iter().filter(|f| !f.curves.is_empty()) {
        let chart = Chart {
            title: &f.title,
            x_label: f.x_label,
            y_label: &f.y_label,
            curves: &f.curves,
            markers: f.markers,
        };
        files.extend(plot::write(&pd.join(f.stem), &chart)?);
        let _ = writeln!(m, "![{}](plots/{}.png)\n", chart.title, f.stem);
    }
    Ok(())
}

/// Each run's curve that `pick` chooses (runs without one left out), labelled with the run's
/// analysis time where `time` and the time is known.
fn run_curves(c: &Comparison, pick: fn(&Curves) -> &Vec<(f64, f64)>, time: bool) -> Vec<Curve> {
    c.curves
        .iter()
        .filter(|k| !pick(k).is_empty())
        .map(|k| Curve {
            label: if time && k.time.is_finite() {
                format!("{} (t = {:.3} s)", k.label, k.time)
            } else {
                k.label.clone()
            },
            points: pick(k).clone(),
        })
        .collect()
}

/// A horizontal line at `y` from x = `lo` to `hi`.
fn level(label: String, lo: f64, hi: f64, y: f64) -> Curve {
    Curve {
        label,
        points: vec![(lo, y), (hi, y)],
    }
}

/// Plot 1: the surface along the flume, with the exact wave's crest and trough levels.
fn surface_figure(c: &Comparison) -> Figure {
    let rf = &c.reference;
    let mut curves = run_curves(c, |k| &k.surface, true);
    if !curves.is_empty() && rf.crest.is_finite() {
        let xs = curves.iter().flat_map(|k| k.points.iter().map(|p| p.0));
        let (lo, hi) = xs.fold((f64::INFINITY, f64::NEG_INFINITY), |a, x| {
            (a.0.min(x), a.1.max(x))
        });
        curves.push(level(
            format!("exact crest {:.4} m", rf.crest),
            lo,
            hi,
            rf.crest,
        ));
        curves.push(level(
            format!("exact trough {:.4} m", rf.trough),
            lo,
            hi,
            rf.trough,
        ));
    }
    Figure {
        stem: "compare_surface",
        title: "surface elevation along the flume at each run's analysis time".into(),
        x_label: "x [m]",
        y_label: "eta [m]".into(),
        markers: false,
        curves,
    }
}

/// Plot 2: H along the flume, with the target height.
fn height_figure(c: &Comparison) -> Figure {
    let rf = &c.reference;
    let mut curves = run_curves(c, |k| &k.heights, false);
    if !curves.is_empty() && rf.height.is_finite() && rf.height > 0.0 {
        let (lo, hi) = (
            c.gauge_x.first().copied().unwrap_or(0.0),
            c.gauge_x.last().copied().unwrap_or(1.0),
        );
        curves.push(level(
            format!("H target {} m", rf.height),
            lo,
            hi,
            rf.height,
        ));
    }
    Figure {
        stem: "compare_height",
        title: "wave height along the flume (zero down-crossing, steady window)".into(),
        x_label: "x [m]",
        y_label: "H [m]".into(),
        markers: true,
        curves,
    }
}

/// Plot 3: the velocity `name` (`pick`, the exact one `exact`) along the bed line, crest to
/// trough, against the normalised position.
fn bed_figure(
    c: &Comparison,
    stem: &'static str,
    name: &str,
    pick: fn(&Curves) -> &Vec<(f64, f64)>,
    exact: fn(&BedLine) -> &Vec<f64>,
) -> Figure {
    let mut curves = run_curves(c, pick, false);
    if let (false, Some(b)) = (curves.is_empty(), &c.reference.bed) {
        curves.push(Curve {
            label: "exact (stream function)".into(),
            points: normalised(&b.x)
                .into_iter()
                .zip(exact(b).iter().copied())
                .collect(),
        });
    }
    Figure {
        stem,
        title: format!("{name} along the bed line, crest 1 to the next trough"),
        x_label: "(x - x_crest) / (x_trough - x_crest) [-]",
        y_label: format!("{name} [m/s]"),
        markers: false,
        curves,
    }
}

/// Plot 4: u under crest 1 against z, with the exact profile.
fn crest_u_figure(c: &Comparison) -> Figure {
    let mut curves = run_curves(c, |k| &k.crest_u, false);
    if let (false, Some(p)) = (curves.is_empty(), &c.reference.crest_profile) {
        curves.push(Curve {
            label: "exact (stream function)".into(),
            points: p.flow.u.iter().copied().zip(p.z.iter().copied()).collect(),
        });
    }
    Figure {
        stem: "compare_crest_u",
        title: "u under crest 1".into(),
        x_label: "u [m/s]",
        y_label: "z [m]".into(),
        markers: false,
        curves,
    }
}

/// compare.csv's header: the run's columns, H at each gauge of `gauge_x`, the checks' columns.
fn csv_header(gauge_x: &[f64]) -> Vec<String> {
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
    header.extend(gauge_x.iter().map(|x| format!("H x={} [m]", fmt_coord(*x))));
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
    header
}

/// A number's cell, empty for none.
fn value_cell(v: Option<f64>) -> String {
    v.map_or(String::new(), fmt_value)
}

/// A count's (or any plain value's) cell, empty for none.
fn plain_cell<T: ToString>(v: Option<T>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

/// Positions in one cell, separated by spaces.
fn coords_cell(v: &[f64]) -> String {
    v.iter()
        .map(|x| fmt_coord(*x))
        .collect::<Vec<_>>()
        .join(" ")
}

/// One run's compare.csv row, in [`csv_header`]'s order.
fn csv_row(r: &Row) -> Vec<String> {
    let mut v = vec![
        r.label.clone(),
        r.found.to_string(),
        r.dir
            .as_ref()
            .map_or(String::new(), |d| d.display().to_string()),
        r.report.display().to_string(),
        plain_cell(r.dp),
        plain_cell(r.particles),
        r.time.map_or(String::new(), fmt_coord),
        r.settings.clone().unwrap_or_default(),
        coords_cell(&r.crests),
        coords_cell(&r.troughs),
        value_cell(r.mean_spacing),
        value_cell(r.generation),
    ];
    v.extend(r.heights.iter().map(|h| value_cell(*h)));
    v.extend([
        plain_cell(r.checks_passed),
        plain_cell(r.checks_applicable),
        r.bed_line.clone().unwrap_or_default(),
        value_cell(r.bed_u_fraction),
        value_cell(r.bed_v_rms),
        r.bed_from.clone().unwrap_or_default(),
        value_cell(r.pa_bed_u_fraction),
        value_cell(r.pa_bed_v_rms),
        r.missing.clone().unwrap_or_default(),
    ]);
    v
}
