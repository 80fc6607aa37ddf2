//! The crests file and the profiles under the crests and troughs.

use super::*;
use analysis::ProfilePoint;

/// Writes the crests, surface, profiles and bed CSVs of one crest analysis and, with `plots`,
/// their plots; `digits` is the time's precision in the plots' titles.
pub(super) fn write_crests(
    out: &Path,
    c: &CrestResult,
    depth: f64,
    case: &ResolvedCase,
    sep: &CsvStyle,
    plots: bool,
    digits: usize,
) -> Result<Vec<PathBuf>, PostError> {
    let tag = format!("t{:.3}", c.time);
    let rho_g = case.constants.rho0 * case.constants.g;
    let mut files = vec![
        write_csv(
            out.join(format!("crests_{tag}.csv")),
            sep,
            &["name", "kind", "x [m]", "eta [m]", "z_surface [m]"],
            &extrema_rows(c, depth),
        )?,
        write_csv(
            out.join(format!("surface_{tag}.csv")),
            sep,
            &["x [m]", "eta [m]"],
            &surface_rows(c),
        )?,
        write_csv(
            out.join(format!("profiles_{tag}.csv")),
            sep,
            &[
                "profile",
                "x [m]",
                "z [m]",
                "z/(d+eta) [-]",
                "u [m/s]",
                "w [m/s]",
                "p [Pa]",
                "rho0 g (d+eta-z) [Pa]",
            ],
            &profile_rows(c, depth, rho_g),
        )?,
        write_csv(
            out.join(format!("bed_{tag}.csv")),
            sep,
            &[
                "segment",
                "x [m]",
                "z [m]",
                "(x-x_crest)/(x_trough-x_crest) [-]",
                "u [m/s]",
                "w [m/s]",
                "p [Pa]",
            ],
            &bed_rows(c),
        )?,
    ];
    if plots {
        let t_text = plot::fmt_time(c.time, digits);
        files.extend(write_crest_plots(&out.join("plots"), c, &tag, &t_text)?);
    }
    Ok(files)
}

/// Writes a CSV with header `cols` at `path`; returns the path.
fn write_csv(
    path: PathBuf,
    sep: &CsvStyle,
    cols: &[&str],
    rows: &[Vec<String>],
) -> Result<PathBuf, PostError> {
    let header: Vec<String> = cols.iter().map(|s| s.to_string()).collect();
    write_table(&path, sep, &header, rows)?;
    Ok(path)
}

/// The crests file's rows: each crest and trough, its position, eta and surface height.
fn extrema_rows(c: &CrestResult, depth: f64) -> Vec<Vec<String>> {
    let ex = &c.extrema;
    ex.iter()
        .enumerate()
        .map(|(g, e)| {
            vec![
                analysis::crest_label(ex, g),
                analysis::kind_name(e.crest).into(),
                fmt_coord(e.x),
                fmt_value(e.eta),
                fmt_value(depth + e.eta),
            ]
        })
        .collect()
}

/// The surface file's rows: (x, eta).
fn surface_rows(c: &CrestResult) -> Vec<Vec<String>> {
    c.surface
        .iter()
        .map(|(x, e)| vec![fmt_coord(*x), fmt_value(*e)])
        .collect()
}

/// The profiles file's rows, with the hydrostatic pressure under each point's surface.
fn profile_rows(c: &CrestResult, depth: f64, rho_g: f64) -> Vec<Vec<String>> {
    let ex = &c.extrema;
    c.profiles
        .iter()
        .map(|q| {
            let zs = depth + ex[q.group].eta;
            let mut row = point_cells(analysis::crest_label(ex, q.group), q);
            row.push(fmt_value(rho_g * (zs - q.z)));
            row
        })
        .collect()
}

/// The bed file's rows, named by their crest-to-trough segment.
fn bed_rows(c: &CrestResult) -> Vec<Vec<String>> {
    c.bed
        .iter()
        .map(|q| point_cells(segment_label(&c.extrema, q.group), q))
        .collect()
}

/// A profile or bed sample's cells: `label`, x, z, its normalised coordinate s, u, w, p.
fn point_cells(label: String, q: &analysis::ProfilePoint) -> Vec<String> {
    vec![
        label,
        fmt_coord(q.x),
        fmt_coord(q.z),
        fmt_value(q.s),
        fmt_value(q.u),
        fmt_value(q.v),
        fmt_value(q.p),
    ]
}

/// The name of the bed segment from extremum `g` to the next (`crest1-trough1`).
fn segment_label(ex: &[analysis::Extremum], g: usize) -> String {
    format!(
        "{}-{}",
        analysis::crest_label(ex, g),
        analysis::crest_label(ex, g + 1)
    )
}

/// Writes a chart without markers at `stem`.
fn write_chart(
    stem: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve],
) -> Result<Vec<PathBuf>, PostError> {
    plot::write(
        stem,
        &Chart {
            title,
            x_label,
            y_label,
            curves,
            markers: false,
        },
    )
}

/// The crest analysis's plots under `pd`: the surface, and u, w and p under the crests and
/// troughs and along the bed.
fn write_crest_plots(
    pd: &Path,
    c: &CrestResult,
    tag: &str,
    t_text: &str,
) -> Result<Vec<PathBuf>, PostError> {
    let ex = &c.extrema;
    let surf = vec![
        Curve {
            label: "eta".into(),
            points: c.surface.clone(),
        },
        Curve {
            label: "crests and troughs".into(),
            points: ex.iter().map(|e| (e.x, e.eta)).collect(),
        },
    ];
    let mut files = write_chart(
        &pd.join(format!("surface_{tag}")),
        &format!("surface at t = {t_text} s"),
        "x [m]",
        "eta [m]",
        &surf,
    )?;
    for (name, pick) in [("u", 0usize), ("w", 1), ("p", 2)] {
        let val = |q: &ProfilePoint| [q.u, q.v, q.p][pick];
        let unit = if pick == 2 { "Pa" } else { "m/s" };
        let xl = format!("{name} [{unit}]");
        let curves: Vec<Curve> = (0..ex.len())
            .map(|g| Curve {
                label: analysis::crest_label(ex, g),
                points: group_points(&c.profiles, g, |q| (val(q), q.s)),
            })
            .collect();
        files.extend(write_chart(
            &pd.join(format!("profiles_{tag}_{name}")),
            &format!("{name} under crests and troughs, t = {t_text} s"),
            &xl,
            "z/(d+eta) [-]",
            &curves,
        )?);
        let mut segs: Vec<usize> = c.bed.iter().map(|q| q.group).collect();
        segs.dedup();
        if segs.is_empty() {
            continue;
        }
        let curves: Vec<Curve> = segs
            .iter()
            .map(|&g| Curve {
                label: segment_label(ex, g),
                points: group_points(&c.bed, g, |q| (q.s, val(q))),
            })
            .collect();
        files.extend(write_chart(
            &pd.join(format!("bed_{tag}_{name}")),
            &format!(
                "{name} along the bed (z = {:.4} m), crest to trough, t = {t_text} s",
                c.bed_z
            ),
            "(x - x_crest)/(x_trough - x_crest) [-]",
            &xl,
            &curves,
        )?);
    }
    Ok(files)
}

/// The points of group `g` of `pts`, each made a plot point by `point`.
fn group_points(
    pts: &[ProfilePoint],
    g: usize,
    point: impl Fn(&ProfilePoint) -> (f64, f64),
) -> Vec<(f64, f64)> {
    pts.iter().filter(|q| q.group == g).map(point).collect()
}

/// The crests and troughs at each `crests:` time (its nearest frame), listing the resolved
/// times; a time with none found is warned of and skipped.
pub(super) fn crests_at_times(
    inp: &Inputs,
    src: &Source,
    notes: &mut Notes,
) -> Result<Vec<CrestResult>, PostError> {
    let (lf, case) = (&inp.lf, &inp.case);
    let mut crests = Vec::new();
    for (i, c) in lf.crests.iter().enumerate() {
        let spec = probes::TimesSpec {
            nearest: Some(vec![c.time.resolve(inp.run_end)]),
            ..Default::default()
        };
        let fr = sample::select_times(&inp.all_frames, &spec, src)
            .map_err(|e| src.item_err("crests", i, Some("time"), e.message))?
            .into_iter()
            .next()
            .ok_or_else(|| src.item_err("crests", i, Some("time"), "no output frame"))?;
        if let Some(why) = outside_domain(case, c.x_range) {
            return Err(src.item_err("crests", i, Some("x_range"), why).into());
        }
        let ff = sample::FluidFrame::read(&fr, case, lf.include_boundary, &inp.needs)?;
        let s = ff.sampler(case, lf.interp);
        let spacing = c.spacing.unwrap_or(case.dp);
        let result = analysis::crest_analysis(
            &s,
            c,
            fr.time,
            inp.depth,
            case.derived.h,
            spacing,
            case.domain.max[1],
        )
        .map_err(|(key, m)| src.item_err("crests", i, Some(key), m))?;
        notes.resolved.push(format!(
            "crests[{i}].time = {} -> frame t = {} s",
            c.time.describe(),
            fmt_coord(fr.time)
        ));
        if result.extrema.is_empty() {
            notes.warnings.push(format!(
                "crests[{i}] at t = {} s: no crest or trough found along x = {} to {} m: skipped (no crests file)",
                fmt_coord(fr.time),
                fmt_coord(c.x_range[0]),
                fmt_coord(c.x_range[1])
            ));
            continue;
        }
        crests.push(result);
    }
    Ok(crests)
}
