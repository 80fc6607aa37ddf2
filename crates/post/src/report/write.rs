//! report.md, report.json, the report's CSV files and its plots ([`write`]).

use super::figs::{img, Figs};
use super::*;

/// Curves of quantity `k` (0: u, 1: v, 2: pressure) along labelled bed lines, x mapped by
/// `x_of`.
pub(super) fn bed_curves(
    k: usize,
    lines: [(String, &BedLine); 3],
    x_of: impl Fn(f64) -> f64,
) -> Vec<Curve> {
    lines
        .into_iter()
        .map(|(label, bl)| Curve {
            label,
            points: bl
                .x
                .iter()
                .zip([&bl.flow.u, &bl.flow.v, &bl.flow.p][k])
                .map(|(x, a)| (x_of(*x), *a))
                .collect(),
        })
        .collect()
}

/// The quantities drawn along profiles and bed lines, by `k`: name and unit of u, v (as w)
/// and pressure.
const QUANTITIES: [(&str, &str); 3] = [("u", "m/s"), ("w", "m/s"), ("p", "Pa")];

/// Quantity `k` (0: u, 1: v, 2: pressure) of profile `p` as points (value, z).
fn profile_points(p: &Profile, k: usize) -> Vec<(f64, f64)> {
    let v = [&p.flow.u, &p.flow.v, &p.flow.p][k];
    v.iter().zip(&p.z).map(|(a, z)| (*a, *z)).collect()
}

/// One decimal, `–` for NaN.
pub(super) fn f1(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.1}")
    } else {
        "–".into()
    }
}

pub(super) fn f4(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.4}")
    } else {
        "–".into()
    }
}

/// Text for a markdown table cell (a `|` would end the cell).
pub(super) fn cell(s: &str) -> String {
    s.replace('|', "\\|")
}

pub(super) fn verdict(p: bool) -> &'static str {
    if p {
        "PASS"
    } else {
        "FAIL"
    }
}

pub(super) fn strs(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// Writes the report into `dir` (report.md, report.json, CSVs, and with `plots` the figures
/// under `dir/plots`), every CSV in `style`; returns the files written.
pub fn write(
    dir: &Path,
    r: &Report,
    plots: bool,
    style: &crate::csv_out::CsvStyle,
) -> Result<Vec<PathBuf>, PostError> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| PostError::Io { path: p, source }
    };
    let mut figs = Figs {
        pd: dir.join("plots"),
        plots,
        files: Vec::new(),
    };
    let mut m = String::new();
    intro(&mut m, r);
    surface(&mut m, &mut figs, r)?;
    gauges(&mut m, &mut figs, r)?;
    profiles(&mut m, &mut figs, r)?;
    phase_average(&mut m, &mut figs, r)?;
    checks(&mut m, &mut figs, r)?;
    let mut files = figs.files;
    if let Some(c) = &r.comparison {
        let (sec, fs) = crate::compare::write(dir, c, plots, "5. Runs compared", style)?;
        m.push_str(&sec);
        files.extend(fs);
    }
    if !r.json.notes.is_empty() {
        let _ = writeln!(m, "## Notes\n");
        for n in &r.json.notes {
            let _ = writeln!(m, "- {n}");
        }
    }

    let p = dir.join("report.md");
    flume_core::fsio::write_string_atomic(&p, &m).map_err(io(&p))?;
    files.push(p);
    let p = dir.join("report.json");
    let json = r
        .json
        .to_text()
        .map_err(|e| PostError::msg(format!("{}: {e}", p.display())))?;
    flume_core::fsio::write_string_atomic(&p, &json).map_err(io(&p))?;
    files.push(p);

    for (name, header, rows) in tables(r) {
        let p = dir.join(name);
        write_table(&p, style, &strs(header), &rows)?;
        files.push(p);
    }
    Ok(files)
}

/// A CSV table: its file name, header and rows.
type Table = (&'static str, &'static [&'static str], Vec<Vec<String>>);

/// The report's tables: the checks, the crests and troughs, the gauges' waves.
fn tables(r: &Report) -> [Table; 3] {
    let mut checks = Vec::new();
    for (src, cs) in [("sph", &r.json.checks), ("exact", &r.json.checks_exact)] {
        for c in cs {
            for it in &c.items {
                checks.push(vec![
                    c.id.to_string(),
                    src.into(),
                    it.label.clone(),
                    fmt_value(it.value),
                    fmt_value(it.slope),
                    fmt_value(it.slope_se),
                    it.pass.to_string(),
                    it.detail.clone(),
                ]);
            }
        }
    }
    let extrema = r
        .json
        .extrema
        .iter()
        .map(|e| {
            vec![
                e.label.clone(),
                analysis::kind_name(e.crest).into(),
                fmt_coord(e.x),
                fmt_value(e.eta),
                e.paper_x.map_or(String::new(), fmt_coord),
                fmt_coord(e.fitted_x),
                fmt_value(e.local_height),
            ]
        })
        .collect();
    let gauges = r
        .json
        .gauges
        .iter()
        .map(|g| {
            vec![
                fmt_coord(g.x),
                fmt_coord(g.window[0]),
                fmt_coord(g.window[1]),
                g.waves.to_string(),
                fmt_value(g.height),
                fmt_value(g.height / r.wave().height),
                fmt_value(g.period),
                fmt_value(g.period / r.wave().period),
            ]
        })
        .collect();
    [
        ("checks.csv", &CHECKS_HEADER, checks),
        ("extrema.csv", &EXTREMA_HEADER, extrema),
        ("gauges.csv", &GAUGES_HEADER, gauges),
    ]
}

/// checks.csv's columns.
const CHECKS_HEADER: [&str; 8] = [
    "check",
    "data",
    "item",
    "value",
    "slope",
    "slope s.e.",
    "pass",
    "detail",
];
/// extrema.csv's columns.
const EXTREMA_HEADER: [&str; 7] = [
    "name",
    "kind",
    "x [m]",
    "eta [m]",
    "paper x [m]",
    "fitted exact x [m]",
    "local H [m]",
];
/// gauges.csv's columns.
const GAUGES_HEADER: [&str; 8] = [
    "x [m]",
    "window from [s]",
    "window to [s]",
    "waves",
    "H [m]",
    "H / H_target [-]",
    "T [s]",
    "T / T_target [-]",
];

/// Why a section was skipped, where it was.
fn skip_note(m: &mut String, r: &Report, section: &str) {
    if let Some(sk) = r.json.skipped.iter().find(|k| k.section == section) {
        let _ = writeln!(m, "Skipped: {}.\n", sk.reason);
    }
}

/// The report's title, the run's and the theory's figures and the sections skipped.
fn intro(m: &mut String, r: &Report) {
    let _ = writeln!(
        m,
        "# Report: case `{}` at t = {} s\n",
        r.json.case,
        fmt_coord(r.json.time)
    );
    let _ = writeln!(
        m,
        "dp = {} m, h = {:.4} m, still water d = {} m; wave H = {} m, T = {} s. Coordinates: {}\n",
        r.json.dp,
        r.json.h,
        r.json.depth,
        r.wave().height,
        r.wave().period,
        flume_core::resolve::CONVENTIONS
    );
    let _ = writeln!(
        m,
        "Theory for this wave: linear L = {:.4} m, c_g = {:.4} m/s; exact steady wave (Fourier stream function, Rienecker & Fenton 1981; {}) L = {:.4} m, c = {:.4} m/s, crest {:.4} m, trough {:.4} m; second-order Stokes crest {:.4} m, trough {:.4} m.\n",
        r.json.linear_length, r.json.group_velocity, r.json.current, r.json.exact_length, r.json.exact_celerity, r.json.exact_crest, r.json.exact_trough, r.json.stokes_crest, r.json.stokes_trough
    );

    if !r.json.skipped.is_empty() {
        let _ = writeln!(m, "Skipped sections (this run cannot support them):\n");
        for sk in &r.json.skipped {
            let _ = writeln!(m, "- **{}** skipped: {}", sk.section, cell(&sk.reason));
        }
        let _ = writeln!(m);
    }
}

/// Section 1: the surface along the flume, the crests and troughs, the fitted phase.
fn surface(m: &mut String, figs: &mut Figs, r: &Report) -> Result<(), PostError> {
    // 1. surface
    let _ = writeln!(
        m,
        "## 1. Surface elevation along the flume (the paper's Fig. 3)\n"
    );
    let mut curves = vec![Curve {
        label: "SPH".into(),
        points: r.json.surface.clone().unwrap_or_default(),
    }];
    if !r.curves_exact.is_empty() {
        curves.push(Curve {
            label: "exact (stream function), fitted phase".into(),
            points: r.curves_exact.clone(),
        });
        curves.push(Curve {
            label: "Stokes 2nd order, fitted phase".into(),
            points: r.curves_stokes.clone(),
        });
    }
    let title = format!(
        "surface elevation at t = {} s",
        crate::plot::fmt_time(r.json.time, r.time_digits)
    );
    let f = figs.fig(
        "surface",
        Chart {
            title: &title,
            x_label: "x [m]",
            y_label: "eta [m]",
            curves: &curves,
            markers: false,
        },
    )?;
    img(m, "surface elevation", f);
    let _ = writeln!(m, "| | x SPH [m] | eta [m] | paper x [m] | SPH - paper [m] | fitted exact x [m] | local H [m] |");
    let _ = writeln!(m, "|---|---|---|---|---|---|---|");
    for e in &r.json.extrema {
        let px = e.paper_x.unwrap_or(f64::NAN);
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} | {} | {} | {} |",
            e.label,
            f4(e.x),
            f4(e.eta),
            f4(px),
            f4(e.x - px),
            f4(e.fitted_x),
            f4(e.local_height)
        );
    }
    if r.json.mean_spacing.is_finite() {
        let _ = writeln!(
            m,
            "\nCrest-to-crest and trough-to-trough spacings: {} m; mean {} m, against linear L = {:.4} m ({:+.2} %) and exact L = {:.4} m ({:+.2} %). Absolute positions depend on the paddle's phase, its ramp and the x origin; the spacings do not.\n",
            r.json.spacings.iter().map(|s| f4(*s)).collect::<Vec<_>>().join(", "),
            f4(r.json.mean_spacing),
            r.json.linear_length,
            100.0 * (r.json.mean_spacing / r.json.linear_length - 1.0),
            r.json.exact_length,
            100.0 * (r.json.mean_spacing / r.json.exact_length - 1.0)
        );
    } else {
        let _ = writeln!(
            m,
            "\nCrest spacings: fewer than two crests (or two troughs) along x_range at this time: no spacing to compare with the wavelengths.\n"
        );
    }
    if let Some(p) = r.json.phase {
        let _ = writeln!(
            m,
            "Fitted phase: eta(x) = eta_exact(x - x0) by least squares over the flat bed gives x0 = {:.4} m (mod L), phase k x0 = {:.4} rad, RMS residual {:.4} m; second-order Stokes fits x0 = {:.4} m with RMS {:.4} m.\n",
            p.x0, p.phase, p.rms, p.stokes_x0, p.stokes_rms
        );
    }
    Ok(())
}

/// Section 2: wave height and period at the gauges, generation and reflection.
fn gauges(m: &mut String, figs: &mut Figs, r: &Report) -> Result<(), PostError> {
    // 2. gauges
    let _ = writeln!(m, "## 2. Wave height and period along the flume\n");
    let _ = writeln!(m, "Steady window per gauge: {}.\n", r.json.window_rule);
    if r.json.skipped.iter().any(|k| k.section == "gauges") {
        skip_note(m, r, "gauges");
    } else if r.json.gauges.is_empty() {
        let _ = writeln!(m, "No gauges (report.gauges names no elevation set).\n");
    } else {
        let _ = writeln!(
            m,
            "| x [m] | window [s] | waves | H [m] | H / H_target | T [s] | T / T_target |"
        );
        let _ = writeln!(m, "|---|---|---|---|---|---|---|");
        for g in &r.json.gauges {
            let _ = writeln!(
                m,
                "| {} | {} to {} | {} | {} | {} | {} | {} |",
                fmt_coord(g.x),
                f4(g.window[0]),
                f4(g.window[1]),
                g.waves,
                f4(g.height),
                f4(g.height / r.wave().height),
                f4(g.period),
                f4(g.period / r.wave().period)
            );
        }
        along_flume(m, figs, r, &HEIGHT, |g| g.height, r.wave().height)?;
        along_flume(m, figs, r, &PERIOD, |g| g.period, r.wave().period)?;
    }
    match r.json.generation {
        Some(g) => {
            let _ = writeln!(m, "Generation check: H one to two wavelengths from the paddle is {:.4} of the target ({:+.2} %), separating the paddle's error from the decay along the flume.\n", g, 100.0 * (g - 1.0));
        }
        None if r.json.gauges.is_empty() => {}
        None => {
            let _ = writeln!(m, "Generation check: no gauge one to two wavelengths from the paddle with a steady window.\n");
        }
    }
    skip_note(m, r, "reflection");
    if !r.json.reflection.is_empty() {
        let _ = writeln!(m, "Reflection (two gauges, Goda & Suzuki 1976; first harmonic at omega = 2 pi / T by least squares, exact k = 2 pi / {:.4} m):\n", r.json.exact_length);
        let _ = writeln!(m, "| x1 [m] | x2 [m] | dx / L | a_I [m] | a_R [m] | Kr |");
        let _ = writeln!(m, "|---|---|---|---|---|---|");
        for q in &r.json.reflection {
            let _ = writeln!(
                m,
                "| {} | {} | {:.3} | {:.4} | {:.4} | {:.3} |",
                fmt_coord(q.x1),
                fmt_coord(q.x2),
                q.spacing_over_l,
                q.incident,
                q.reflected,
                q.kr
            );
        }
        if let Some(kr) = r.json.kr {
            let _ = writeln!(m, "\nMean reflection coefficient Kr = {kr:.3}.\n");
        }
    }
    Ok(())
}

/// A wave quantity at the gauges, drawn along the flume against its target.
struct AlongFlume {
    /// Its name: `height` gives the figure `gauges_height`, `wave height along the flume`.
    name: &'static str,
    /// Its symbol and unit: the y axis `H [m]`, the target's line `H target`.
    symbol: &'static str,
    unit: &'static str,
    /// The gauges' curve's label.
    label: &'static str,
}

/// H along the flume.
const HEIGHT: AlongFlume = AlongFlume {
    name: "height",
    symbol: "H",
    unit: "m",
    label: "H (zero down-crossing, steady window)",
};

/// T along the flume.
const PERIOD: AlongFlume = AlongFlume {
    name: "period",
    symbol: "T",
    unit: "s",
    label: "T (zero down-crossing)",
};

/// The figure of `q` (`value` at a gauge) at `r`'s gauges (at least one) against its
/// `target`, linked into `m`.
fn along_flume(
    m: &mut String,
    figs: &mut Figs,
    r: &Report,
    q: &AlongFlume,
    value: fn(&GaugeRow) -> f64,
    target: f64,
) -> Result<(), PostError> {
    let x_ends = (r.json.gauges[0].x, r.json.gauges[r.json.gauges.len() - 1].x);
    let curves = vec![
        Curve {
            label: q.label.into(),
            points: r.json.gauges.iter().map(|g| (g.x, value(g))).collect(),
        },
        Curve {
            label: format!("{} target", q.symbol),
            points: vec![(x_ends.0, target), (x_ends.1, target)],
        },
    ];
    let f = figs.fig(
        &format!("gauges_{}", q.name),
        Chart {
            title: &format!("wave {} along the flume", q.name),
            x_label: "x [m]",
            y_label: &format!("{} [{}]", q.symbol, q.unit),
            curves: &curves,
            markers: true,
        },
    )?;
    img(m, &format!("wave {}", q.name), f);
    Ok(())
}

/// Section 3: profiles under crests and troughs and along the bed.
fn profiles(m: &mut String, figs: &mut Figs, r: &Report) -> Result<(), PostError> {
    // 3. profiles
    let _ = writeln!(
        m,
        "## 3. Profiles under crests and troughs and along the bed (the paper's Figs. 9 to 14)\n"
    );
    skip_note(m, r, "crests");
    let _ = writeln!(m, "SPH against the exact wave with H nominal ({} m) and with H measured locally, second-order Stokes beside (velocities only; not stretched above still water). RMS differences over the samples at least 2h below the local surface (nearer it the surface truncates the kernel):\n", r.wave().height);
    let _ = writeln!(m, "| | x [m] | local H [m] | RMS du, H nominal [m/s] | RMS du, H local [m/s] | RMS dp, H nominal [Pa] | RMS dp, H local [Pa] | u SPH at z [m/s] | u exact there [m/s] | z [m] |");
    let _ = writeln!(m, "|---|---|---|---|---|---|---|---|---|---|");
    for p in &r.json.profiles {
        let _ = writeln!(
            m,
            "| {} | {} | {} | {} |",
            p.label,
            f4(p.x),
            f4(p.local_height),
            profile_cells(p, f1)
        );
    }
    let all: Vec<&Profile> = r.sph().crests.iter().chain(&r.sph().troughs).collect();
    for (k, (name, _)) in QUANTITIES.iter().enumerate() {
        let pick = |p: &Profile| profile_points(p, k);
        for sp in &all {
            let i = r
                .exact_nominal
                .iter()
                .position(|p| p.label == sp.label)
                .unwrap_or(0);
            let mut curves = vec![
                Curve {
                    label: "SPH".into(),
                    points: pick(sp),
                },
                Curve {
                    label: format!("exact, H = {} m", r.wave().height),
                    points: pick(&r.exact_nominal[i]),
                },
                Curve {
                    label: format!("exact, H local = {} m", f4(r.json.profiles[i].local_height)),
                    points: pick(&r.exact_local[i]),
                },
            ];
            if k < 2 {
                curves.push(Curve {
                    label: "Stokes 2nd order".into(),
                    points: pick(&r.stokes[i]),
                });
            }
            let title = format!(
                "{name} under {} (x = {:.3} m), t = {} s",
                sp.label,
                sp.x,
                crate::plot::fmt_time(r.json.time, r.time_digits)
            );
            let stem = format!("profile_{}_{name}", sp.label);
            let f = figs.profile(&stem, &title, QUANTITIES[k], &curves)?;
            if k == 0 || k == 2 {
                img(m, &title, f);
            }
        }
        for (bi, b) in r.sph().beds.iter().enumerate() {
            let curves = bed_curves(
                k,
                [
                    ("SPH".into(), b),
                    (
                        format!("exact, H = {} m", r.wave().height),
                        &r.bed_exact[bi],
                    ),
                    ("exact, H local (crest's)".into(), &r.bed_exact_local[bi]),
                ],
                |x| x,
            );
            let title = format!("{name} along the bed (z = {:.4} m), {}", b.z, b.label);
            let stem = format!("bed_{}_{name}", b.label);
            let f = figs.bed(&stem, &title, "x [m]", QUANTITIES[k], &curves)?;
            if k != 1 {
                img(m, &title, f);
            }
        }
    }
    Ok(())
}

/// The cells of a profile row after its label (and position): RMS du and dp with H nominal
/// and local (dp written by `p_fmt`), u at the highest sample with fluid, the exact u there
/// and its z.
fn profile_cells(p: &ProfileRow, p_fmt: fn(f64) -> String) -> String {
    format!(
        "{} | {} | {} | {} | {} | {} | {}",
        f4(p.u_rms_nominal),
        f4(p.u_rms_local),
        p_fmt(p.p_rms_nominal),
        p_fmt(p.p_rms_local),
        f4(p.u_top),
        f4(p.u_top_exact),
        f4(p.z_top)
    )
}

/// Section 3b: the phase-averaged profiles.
fn phase_average(m: &mut String, figs: &mut Figs, r: &Report) -> Result<(), PostError> {
    // 3b. phase-averaged profiles
    if r.json.phase_average.is_none() && r.json.skipped.iter().any(|k| k.section == "phase_average")
    {
        let _ = writeln!(m, "## 3b. Phase-averaged profiles\n");
        skip_note(m, r, "phase_average");
    }
    if let Some(pa) = &r.json.phase_average {
        let _ = writeln!(
            m,
            "## 3b. Phase-averaged profiles at x = {} m\n\n{} frames from t = {} to {} s: at each height u, v and p fitted with a mean and four harmonics of T (least squares), evaluated at the crest's and the trough's phase of the elevation fitted alike there (crest {:.4} m, trough {:.4} m: local H = {:.4} m). Heights dry in any frame are left out; RMS differences over heights at least 2h below the surface. The bed line is the lowest height's fit from the crest's phase to the trough's, read as the line from the crest back to the trough behind it (distance s = (phase - phase of the crest) / k: the fields travel as k x - omega t). This is the clean comparison: the snapshot's noise averages out, the wave's own phase does not.\n",
            fmt_coord(pa.x),
            pa.frames,
            fmt_coord(pa.window[0]),
            fmt_coord(pa.window[1]),
            pa.crest_eta,
            pa.trough_eta,
            pa.local_height
        );
        let _ = writeln!(m, "| | RMS du, H nominal [m/s] | RMS du, H local [m/s] | RMS dp, H nominal [Pa] | RMS dp, H local [Pa] | u at z [m/s] | u exact there [m/s] | z [m] |");
        let _ = writeln!(m, "|---|---|---|---|---|---|---|---|");
        for p in &pa.rows {
            let p_fmt = |v: f64| format!("{v:.1}");
            let _ = writeln!(m, "| {} | {} |", p.label, profile_cells(p, p_fmt));
        }
        let _ = writeln!(
            m,
            "\n| check | SPH (phase-averaged) | exact wave |\n|---|---|---|"
        );
        for c in &pa.checks {
            let ex = r
                .json
                .checks_exact
                .iter()
                .find(|e| e.id == c.id)
                .is_some_and(|e| e.pass);
            let vals: Vec<String> = c
                .items
                .iter()
                .map(|i| format!("{} {}", i.label, f4(i.value)))
                .collect();
            let _ = writeln!(
                m,
                "| `{}` | {} ({}) | {} |",
                c.id,
                verdict(c.pass),
                cell(&vals.join("; ")),
                verdict(ex)
            );
        }
        let _ = writeln!(m);
        for (k, (name, _)) in QUANTITIES.iter().enumerate() {
            let pick = |p: &Profile| profile_points(p, k);
            let mut curves = Vec::new();
            for i in 0..pa.sph.len() {
                curves.push(Curve {
                    label: format!("SPH {}", pa.sph[i].label),
                    points: pick(&pa.sph[i]),
                });
                curves.push(Curve {
                    label: format!(
                        "exact H = {} m, {}",
                        r.wave().height,
                        if i == 0 { "crest" } else { "trough" }
                    ),
                    points: pick(&pa.nominal[i]),
                });
                curves.push(Curve {
                    label: format!(
                        "exact H local = {:.4} m, {}",
                        pa.local_height,
                        if i == 0 { "crest" } else { "trough" }
                    ),
                    points: pick(&pa.local[i]),
                });
            }
            let title = format!("phase-averaged {name} at x = {} m", fmt_coord(pa.x));
            let stem = format!("phase_average_{name}");
            let f = figs.profile(&stem, &title, QUANTITIES[k], &curves)?;
            img(m, &title, f);
            if let (Some(b), [en, el]) = (&pa.bed, &pa.bed_exact[..]) {
                let curves = bed_curves(
                    k,
                    [
                        ("SPH (phase-averaged)".into(), b),
                        (format!("exact, H = {} m", r.wave().height), en),
                        (format!("exact, H local = {:.4} m", pa.local_height), el),
                    ],
                    |x| (x - pa.x).abs(),
                );
                let title = format!(
                    "phase-averaged {name} along the bed (z = {:.4} m), crest to trough",
                    b.z
                );
                let stem = format!("phase_average_bed_{name}");
                let along = "distance from the crest [m]";
                let f = figs.bed(&stem, &title, along, QUANTITIES[k], &curves)?;
                img(m, &title, f);
            }
        }
    }
    Ok(())
}

/// Section 4: Constantin's checks, one by one.
fn checks(m: &mut String, figs: &mut Figs, r: &Report) -> Result<(), PostError> {
    // 4. checks
    let _ = writeln!(m, "## 4. Constantin's exact results, one by one\n");
    skip_note(m, r, "checks");
    skip_note(m, r, "crests");
    let _ = writeln!(m, "Trends are sampled at least {:.4} m ({} h) apart; the exact column runs the same checks on the exact wave (H nominal) sampled alike and must pass.\n", r.min_spacing(), crate::csv_out::fmt_num(r.min_spacing() / r.json.h));
    let _ = writeln!(m, "| check | statement | SPH | exact wave |");
    let _ = writeln!(m, "|---|---|---|---|");
    for (a, b) in r.json.checks.iter().zip(&r.json.checks_exact) {
        let _ = writeln!(
            m,
            "| `{}` | {} | {} | {} |",
            a.id,
            cell(&a.statement),
            verdict(a.pass),
            verdict(b.pass)
        );
    }
    let _ = writeln!(m);
    for (a, b) in r.json.checks.iter().zip(&r.json.checks_exact) {
        let _ = writeln!(
            m,
            "### `{}`: {}\n\nMeasure: {}.\n",
            a.id, a.statement, a.measure
        );
        let _ = writeln!(
            m,
            "| data | item | value | slope | slope s.e. | detail | verdict |"
        );
        let _ = writeln!(m, "|---|---|---|---|---|---|---|");
        for (src, c) in [("SPH", a), ("exact", b)] {
            for it in &c.items {
                let _ = writeln!(
                    m,
                    "| {src} | {} | {} | {} | {} | {} | {} |",
                    it.label,
                    f4(it.value),
                    f4(it.slope),
                    f4(it.slope_se),
                    cell(&it.detail),
                    verdict(it.pass)
                );
            }
        }
        let mut curves: Vec<Curve> = a
            .curves
            .iter()
            .map(|(l, p)| Curve {
                label: format!("SPH {l}"),
                points: p.clone(),
            })
            .collect();
        curves.extend(b.curves.iter().map(|(l, p)| Curve {
            label: format!("exact {l}"),
            points: p.clone(),
        }));
        let title = format!(
            "{}: SPH {} / exact {}",
            a.id,
            verdict(a.pass),
            verdict(b.pass)
        );
        let f = figs.fig(
            &format!("check_{}", a.id),
            Chart {
                title: &title,
                x_label: a.axes.0,
                y_label: a.axes.1,
                curves: &curves,
                markers: true,
            },
        )?;
        img(m, &a.id, f);
    }
    Ok(())
}
