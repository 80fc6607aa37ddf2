//! The crests file and the profiles under the crests and troughs.

use super::*;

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
    let t_text = plot::fmt_time(c.time, digits);
    let rho_g = case.constants.rho0 * case.constants.g;
    let mut files = Vec::new();
    let ex = &c.extrema;
    let rows: Vec<Vec<String>> = ex
        .iter()
        .enumerate()
        .map(|(g, e)| {
            vec![
                analysis::crest_label(ex, g),
                if e.crest {
                    "crest".into()
                } else {
                    "trough".into()
                },
                fmt_coord(e.x),
                fmt_value(e.eta),
                fmt_value(depth + e.eta),
            ]
        })
        .collect();
    let header: Vec<String> = ["name", "kind", "x [m]", "eta [m]", "z_surface [m]"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let p = out.join(format!("crests_{tag}.csv"));
    write_table(&p, sep, &header, &rows)?;
    files.push(p);
    let header: Vec<String> = ["x [m]", "eta [m]"].iter().map(|s| s.to_string()).collect();
    let rows: Vec<Vec<String>> = c
        .surface
        .iter()
        .map(|(x, e)| vec![fmt_coord(*x), fmt_value(*e)])
        .collect();
    let p = out.join(format!("surface_{tag}.csv"));
    write_table(&p, sep, &header, &rows)?;
    files.push(p);
    let header: Vec<String> = [
        "profile",
        "x [m]",
        "z [m]",
        "z/(d+eta) [-]",
        "u [m/s]",
        "w [m/s]",
        "p [Pa]",
        "rho0 g (d+eta-z) [Pa]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let rows: Vec<Vec<String>> = c
        .profiles
        .iter()
        .map(|q| {
            let zs = depth + ex[q.group].eta;
            vec![
                analysis::crest_label(ex, q.group),
                fmt_coord(q.x),
                fmt_coord(q.z),
                fmt_value(q.s),
                fmt_value(q.u),
                fmt_value(q.v),
                fmt_value(q.p),
                fmt_value(rho_g * (zs - q.z)),
            ]
        })
        .collect();
    let p = out.join(format!("profiles_{tag}.csv"));
    write_table(&p, sep, &header, &rows)?;
    files.push(p);
    let header: Vec<String> = [
        "segment",
        "x [m]",
        "z [m]",
        "(x-x_crest)/(x_trough-x_crest) [-]",
        "u [m/s]",
        "w [m/s]",
        "p [Pa]",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let seg = |g: usize| {
        format!(
            "{}-{}",
            analysis::crest_label(ex, g),
            analysis::crest_label(ex, g + 1)
        )
    };
    let rows: Vec<Vec<String>> = c
        .bed
        .iter()
        .map(|q| {
            vec![
                seg(q.group),
                fmt_coord(q.x),
                fmt_coord(q.z),
                fmt_value(q.s),
                fmt_value(q.u),
                fmt_value(q.v),
                fmt_value(q.p),
            ]
        })
        .collect();
    let p = out.join(format!("bed_{tag}.csv"));
    write_table(&p, sep, &header, &rows)?;
    files.push(p);
    if plots {
        let pd = out.join("plots");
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
        let title = format!("surface at t = {t_text} s");
        files.extend(plot::write(
            &pd.join(format!("surface_{tag}")),
            &Chart {
                title: &title,
                x_label: "x [m]",
                y_label: "eta [m]",
                curves: &surf,
                markers: false,
            },
        )?);
        for (name, pick) in [("u", 0usize), ("w", 1), ("p", 2)] {
            let val = |q: &analysis::ProfilePoint| [q.u, q.v, q.p][pick];
            let unit = if pick == 2 { "Pa" } else { "m/s" };
            let groups: Vec<usize> = (0..ex.len()).collect();
            let curves: Vec<Curve> = groups
                .iter()
                .map(|&g| Curve {
                    label: analysis::crest_label(ex, g),
                    points: c
                        .profiles
                        .iter()
                        .filter(|q| q.group == g)
                        .map(|q| (val(q), q.s))
                        .collect(),
                })
                .collect();
            let title = format!("{name} under crests and troughs, t = {t_text} s");
            let xl = format!("{name} [{unit}]");
            files.extend(plot::write(
                &pd.join(format!("profiles_{tag}_{name}")),
                &Chart {
                    title: &title,
                    x_label: &xl,
                    y_label: "z/(d+eta) [-]",
                    curves: &curves,
                    markers: false,
                },
            )?);
            let segs: Vec<usize> = {
                let mut v: Vec<usize> = c.bed.iter().map(|q| q.group).collect();
                v.dedup();
                v
            };
            if !segs.is_empty() {
                let curves: Vec<Curve> = segs
                    .iter()
                    .map(|&g| Curve {
                        label: seg(g),
                        points: c
                            .bed
                            .iter()
                            .filter(|q| q.group == g)
                            .map(|q| (q.s, val(q)))
                            .collect(),
                    })
                    .collect();
                let title = format!(
                    "{name} along the bed (z = {:.4} m), crest to trough, t = {t_text} s",
                    c.bed_z
                );
                files.extend(plot::write(
                    &pd.join(format!("bed_{tag}_{name}")),
                    &Chart {
                        title: &title,
                        x_label: "(x - x_crest)/(x_trough - x_crest) [-]",
                        y_label: &xl,
                        curves: &curves,
                        markers: false,
                    },
                )?);
            }
        }
    }
    Ok(files)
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
        let dom = case.domain;
        if c.x_range[0] < dom.min[0] || c.x_range[1] > dom.max[0] {
            return Err(src
                .item_err(
                    "crests",
                    i,
                    Some("x_range"),
                    format!(
                        "outside the case's domain (x {} to {} m)",
                        fmt_num(dom.min[0]),
                        fmt_num(dom.max[0])
                    ),
                )
                .into());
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
