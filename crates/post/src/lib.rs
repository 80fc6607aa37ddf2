//! `post`: MeasureTool-style probes of a run's particle frames into CSV, VTK and plots, and
//! the wave analysis the paper does by hand (docs/physics.md §9).
//!
//! The flow: the probes file ([`probes`]) names the case, the output times and the probe
//! sets; [`sample`] reads the frames and samples every set through
//! `flume_core::interp::Sampler` (the solver's gauges use the same code); [`csv_out`],
//! [`probe_vtk`] and [`plot`] write the results; [`analysis`] finds wave heights, periods,
//! crests and troughs; [`paraview`] writes `open_run.py`; [`report`] writes the
//! paper-reproduction report (with [`checks`] for Constantin's results and [`reflection`]
//! for the two-gauge method, and [`compare`] for other runs on the same plots). [`sets`]
//! applies `--set KEY=VALUE` overrides to the probes file. [`run`] does it all.
//!
//! Nothing is written until every frame has been read and sampled, so bad input leaves no
//! output behind; each file is written atomically (temp + rename).

pub mod analysis;
pub mod checks;
pub mod compare;
pub mod csv_out;
pub mod locate;
pub mod paraview;
pub mod plot;
pub mod probe_vtk;
pub mod probes;
pub mod reflection;
pub mod report;
pub mod sample;
pub mod sets;
pub mod solver_gauges;
pub mod spectrum;
#[cfg(test)]
pub(crate) mod testutil;

use analysis::{CrestResult, WaveStats};
use csv_out::{fmt_coord, fmt_num, fmt_value, write_table, CsvStyle};
use flume_core::case::CaseError;
use flume_core::interp::Crossing;
use flume_core::layout::CaseDir;
use flume_core::ResolvedCase;
use plot::{Chart, Curve};
use probes::{ProbeKind, ProbeSet, Source, Variable};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What can go wrong; each message names the file (and line and field where there is one).
#[derive(Debug, thiserror::Error)]
pub enum PostError {
    /// A located error in the probes file or the case.
    #[error(transparent)]
    Input(#[from] CaseError),
    /// A frame or index that cannot be read.
    #[error(transparent)]
    Vtk(#[from] flume_core::vtk::VtkError),
    /// An I/O failure on a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Anything else, already naming its file.
    #[error("{0}")]
    Message(String),
}

impl PostError {
    /// An error with a message that names its file.
    pub fn msg(m: impl Into<String>) -> Self {
        Self::Message(m.into())
    }
}

/// Command-line overrides of the probes file's keys, and where relative paths start.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// The probes file.
    pub lines: PathBuf,
    /// Case directory (overrides `case:`; relative to `cwd`).
    pub case: Option<PathBuf>,
    /// Output directory (overrides `output:`; relative to `cwd`).
    pub out: Option<PathBuf>,
    /// Long CSV format (overrides `csv.long`).
    pub long: Option<bool>,
    /// CSV separator (overrides `csv.separator`): `,`, `;` or `\t`.
    pub separator: Option<char>,
    /// Numbers with a decimal comma in every CSV (`--decimal-comma`; with `,` as separator
    /// refused, with the default separator switched to `;`).
    pub decimal_comma: bool,
    /// Text for a cell without a value, e.g. a probe without fluid (`--dry`; default empty).
    pub dry: Option<String>,
    /// Draw plots (overrides `plots:`).
    pub plots: Option<bool>,
    /// `--set KEY=VALUE` overrides of any key of the probes file ([`sets`]).
    pub set: Vec<String>,
    /// The current directory (for relative paths and `.openflume-last-case`).
    pub cwd: PathBuf,
}

/// Wave statistics at one gauge.
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeWaves {
    /// Probe set.
    pub set: String,
    /// Gauge position [m].
    pub x: f64,
    /// Statistics.
    pub stats: WaveStats,
}

/// What a run of `post` did.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// The case directory.
    pub case_dir: PathBuf,
    /// The output directory.
    pub out_dir: PathBuf,
    /// Output times used [s].
    pub times: Vec<f64>,
    /// Probe sets and their point counts.
    pub sets: Vec<(String, usize)>,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Wave statistics per gauge.
    pub waves: Vec<GaugeWaves>,
    /// Crests and troughs at the requested times.
    pub crests: Vec<CrestResult>,
    /// The report text (also in `summary.txt`).
    pub report: String,
}

/// The CSV style of this run: the probes file's separator (or `--separator`), `--decimal-comma`
/// (refused with an explicit `,`; with the default `,` the separator becomes `;`, with a note)
/// and `--dry`.
fn csv_style(opts: &Options, lf: &probes::LinesFile) -> Result<CsvStyle, PostError> {
    let mut style = CsvStyle::with_separator(
        csv_out::parse_separator(&lf.csv.separator).map_err(PostError::msg)?,
    );
    style.decimal_comma = opts.decimal_comma;
    if let Some(d) = &opts.dry {
        style.dry = d.clone();
    }
    if style.decimal_comma && style.separator == b',' {
        if opts.separator == Some(',') {
            return Err(PostError::msg(
                "--decimal-comma with --separator ',': every number would become two cells; give --separator ';' or tab",
            ));
        }
        eprintln!(
            "post: note: --decimal-comma: the CSV separator is `;` (a comma is the decimal mark)"
        );
        style.separator = b';';
    }
    style.check().map_err(PostError::msg)?;
    Ok(style)
}

fn resolve_case_dir(
    opts: &Options,
    lf: &probes::LinesFile,
    src: &Source,
) -> Result<CaseDir, PostError> {
    let base = opts
        .lines
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let (dir, from_file) = match (&opts.case, &lf.case) {
        (Some(c), _) => (opts.cwd.join(c), false),
        (None, Some(c)) => (opts.cwd.join(&base).join(c), true),
        (None, None) => return CaseDir::find_last(&opts.cwd).map_err(PostError::msg),
    };
    let dir = CaseDir::new(dir);
    let problem = if !dir.root.is_dir() {
        Some(format!(
            "the case directory {} does not exist",
            dir.root.display()
        ))
    } else if !dir.case_file().is_file() {
        Some(format!(
            "{} holds no case.yaml: not a case directory written by gencase",
            dir.root.display()
        ))
    } else {
        None
    };
    match problem {
        Some(m) if from_file => Err(src.err("case", m).into()),
        Some(m) => Err(PostError::msg(format!("--case: {m}"))),
        None => Ok(dir),
    }
}

/// Runs the whole post-processing described by `opts.lines`.
pub fn run(opts: &Options) -> Result<Summary, PostError> {
    let lines_path = opts.cwd.join(&opts.lines);
    run_lines(opts, &lines_path).map_err(|e| match e {
        // an error about a value an override gave names the override, not the file's line
        PostError::Input(c) if c.file == lines_path => {
            let parsed: Vec<sets::Set> = opts
                .set
                .iter()
                .filter_map(|s| sets::parse(s).ok())
                .collect();
            PostError::Input(sets::blame(c, &parsed))
        }
        e => e,
    })
}

fn run_lines(opts: &Options, lines_path: &Path) -> Result<Summary, PostError> {
    let lines_path = lines_path.to_path_buf();
    let (mut lf, text) = probes::load_with(&lines_path, &opts.set)?;
    let src = Source {
        file: &lines_path,
        text: &text,
    };
    if let Some(l) = opts.long {
        lf.csv.long = l;
    }
    if let Some(s) = opts.separator {
        csv_out::parse_separator(&s.to_string())
            .map_err(|m| PostError::msg(format!("--separator: {m}")))?;
        lf.csv.separator = s.to_string();
    }
    if let Some(p) = opts.plots {
        lf.plots = p;
    }
    probes::validate(&lf, &src)?;
    if lf.plots {
        plot::register_font()?;
    }
    let dir = resolve_case_dir(
        &Options {
            lines: lines_path.clone(),
            ..opts.clone()
        },
        &lf,
        &src,
    )?;
    let case = ResolvedCase::load(&dir.case_file())?;
    probes::check_sizes(&lf, &case, &src)?;
    let sets: Vec<ProbeSet> = lf
        .probes
        .iter()
        .enumerate()
        .map(|(i, p)| probes::expand(p, i, &case, &lf.interp, &src))
        .collect::<Result<_, _>>()?;
    let needs = sample::Needs::of(&lf, &sets);
    let all_frames = sample::list_frames(&dir)?;
    let frames = sample::select_times(&all_frames, &lf.times, &src)?;
    let sampled = sample::sample_all(
        &frames,
        &sets,
        &case,
        lf.interp,
        lf.include_boundary,
        &needs,
    )?;
    let depth = sample::eta_reference(&case);
    // `end` in the probes file: the run's last output time; every relative time and window is
    // resolved against it once, and the resolved times are listed in the summary.
    let run_end = all_frames.last().map_or(0.0, |f| f.time);
    let mut warnings: Vec<String> = Vec::new();
    let mut resolved: Vec<String> = Vec::new();

    // Crests and troughs at chosen times.
    let mut crests = Vec::new();
    for (i, c) in lf.crests.iter().enumerate() {
        let spec = probes::TimesSpec {
            nearest: Some(vec![c.time.resolve(run_end)]),
            ..Default::default()
        };
        let fr = sample::select_times(&all_frames, &spec, &src)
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
        let ff = sample::FluidFrame::read(&fr, &case, lf.include_boundary, &needs)?;
        let s = ff.sampler(&case, lf.interp);
        let spacing = c.spacing.unwrap_or(case.dp);
        let result = analysis::crest_analysis(
            &s,
            c,
            fr.time,
            depth,
            case.derived.h,
            spacing,
            case.domain.max[1],
        )
        .map_err(|(key, m)| src.item_err("crests", i, Some(key), m))?;
        resolved.push(format!(
            "crests[{i}].time = {} -> frame t = {} s",
            c.time.describe(),
            fmt_coord(fr.time)
        ));
        if result.extrema.is_empty() {
            warnings.push(format!(
                "crests[{i}] at t = {} s: no crest or trough found along x = {} to {} m: skipped (no crests file)",
                fmt_coord(fr.time),
                fmt_coord(c.x_range[0]),
                fmt_coord(c.x_range[1])
            ));
            continue;
        }
        crests.push(result);
    }

    // The report: its own crest analysis at its time, the gauges' series, the theories.
    let mut report_data = match &lf.report {
        Some(r) => Some(build_report(
            r,
            &all_frames,
            &sets,
            &sampled,
            &case,
            &lf,
            &src,
            depth,
            &needs,
            run_end,
        )?),
        None => None,
    };
    if let Some(rd) = &report_data {
        resolved.push(format!(
            "report.time = {} -> frame t = {} s",
            rd.time_spec,
            fmt_coord(rd.time)
        ));
        if let Some(pa) = &rd.phase_average {
            resolved.push(format!(
                "report.phase_average.window -> {} to {} s ({} frames)",
                fmt_coord(pa.window[0]),
                fmt_coord(pa.window[1]),
                pa.frames
            ));
        }
        for sk in &rd.skipped {
            warnings.push(format!("report: {} skipped: {}", sk.section, sk.reason));
        }
    }

    // Wave statistics at elevation gauges.
    let mut waves = Vec::new();
    let mut wave_windows: Vec<(f64, [f64; 2])> = Vec::new();
    // their spectra and zero-crossing statistics: (set, x, analysis or why none)
    let mut spectra: Vec<(String, f64, Result<spectrum::GaugeAnalysis, String>)> = Vec::new();
    if let Some(w) = &lf.waves {
        for (k, set) in sets.iter().enumerate() {
            if set.kind != ProbeKind::Elevation || w.probes.as_ref().is_some_and(|n| n != &set.name)
            {
                continue;
            }
            for (i, p) in set.points.iter().enumerate() {
                let eta: Vec<f64> = sampled.values[k].iter().map(|v| v[i]).collect();
                let window = waves_window(w, &lf, &case, &src, p.x, &sampled.times, run_end)?;
                if let Some(win) = window {
                    wave_windows.push((p.x, win));
                }
                let stats = analysis::zero_crossing(&sampled.times, &eta, window, w.crossing);
                spectra.push((
                    set.name.clone(),
                    p.x,
                    spectrum::analyse(&sampled.times, &eta, window, w.crossing),
                ));
                waves.push(GaugeWaves {
                    set: set.name.clone(),
                    x: p.x,
                    stats,
                });
            }
        }
    }

    if let Some(w) = &lf.waves {
        if let Some(win) = w.window {
            resolved.push(
                match (
                    win.range(run_end),
                    wave_windows.first(),
                    wave_windows.last(),
                ) {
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
                },
            );
        }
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

    // Gauges without a spectrum (too short a window, dry samples): one warning.
    if waves.is_empty() {
        spectra.clear();
    }
    let skipped: Vec<(f64, &String)> = spectra
        .iter()
        .filter_map(|(_, x, r)| r.as_ref().err().map(|e| (*x, e)))
        .collect();
    if let Some((_, why)) = skipped.first() {
        warnings.push(format!(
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
        ));
    }
    let spectra: Vec<spectrum::GaugeSpectrum> = spectra
        .into_iter()
        .filter_map(|(set, x, r)| {
            r.ok()
                .map(|analysis| spectrum::GaugeSpectrum { set, x, analysis })
        })
        .collect();

    let base = lines_path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let out_dir = match (&opts.out, &lf.output) {
        (Some(o), _) => opts.cwd.join(o),
        (None, Some(o)) => base.join(o),
        (None, None) => dir.post_dir(),
    };

    // The comparison with other runs: read their reports (a missing one is listed, not an
    // error).
    if let (Some(spec), Some(rd)) = (&lf.report, report_data.as_mut()) {
        if spec.label.is_none() {
            if let Some(n) = dir.root.file_name() {
                rd.label = n.to_string_lossy().into_owned();
            }
        }
        if !spec.compare.is_empty() {
            let lines_arg = opts.lines.display().to_string();
            let mut runs = vec![compare::Run {
                label: rd.label.clone(),
                dir: Some(dir.root.clone()),
                report: out_dir.join("report").join("report.json"),
                data: Ok(rd.as_run()),
                info: Some(rd.run_info.clone()),
            }];
            runs.extend(
                spec.compare
                    .iter()
                    .map(|c| compare::load(c, &opts.cwd, &lines_arg)),
            );
            rd.comparison = Some(compare::compare(&runs, &rd.reference()));
        }
    }

    // A folder post creates inside the case directory is recorded as ours (gencase's rerun
    // removes it); one that exists already (perhaps the user's) is not.
    if !out_dir.exists() {
        flume_core::manifest::Manifest::record_if_inside(&dir.root, &out_dir, true).map_err(
            |source| PostError::Io {
                path: dir.root.clone(),
                source,
            },
        )?;
    }
    // Everything is sampled: now write, first removing what killed writes left behind
    // (`.NAME.XXXX.tmp`, `.NAME.tmp.png`) where this run writes.
    for d in [
        out_dir.clone(),
        out_dir.join("plots"),
        out_dir.join("vtk"),
        out_dir.join("report"),
        out_dir.join("report").join("plots"),
    ] {
        flume_core::fsio::remove_stale_tmp(&d).map_err(|source| PostError::Io {
            path: d.clone(),
            source,
        })?;
    }
    let sep = &csv_style(opts, &lf)?;
    let mut files = Vec::new();
    let mut overlays = Vec::new();
    for (k, set) in sets.iter().enumerate() {
        let p = out_dir.join(format!("{}.csv", set.name));
        csv_out::write_set(
            &p,
            set,
            &sampled.times,
            &sampled.values[k],
            sep,
            lf.csv.long,
        )?;
        files.push(p);
        let p = out_dir.join(format!("{}_points.csv", set.name));
        csv_out::write_points(&p, set, sep)?;
        files.push(p);
        let idx = probe_vtk::write_set_series(
            &out_dir.join("vtk"),
            set,
            &sampled.times,
            &sampled.values[k],
            depth,
        )?;
        overlays.push(paraview::Overlay {
            name: set.name.clone(),
            series: idx.clone(),
            has_vel: set.vars.contains(&Variable::U) && set.vars.contains(&Variable::V),
        });
        files.push(idx);
        if lf.plots {
            files.extend(plot_set(
                &out_dir.join("plots"),
                set,
                &sampled.times,
                &sampled.values[k],
            )?);
        }
    }
    // the solver's own gauges, sampled far finer than the frames, where the run has them
    if lf.plots {
        files.extend(solver_gauges::plot_all(&dir.gauges_dir(), &out_dir.join("plots"))?.0);
    }
    if !waves.is_empty() {
        files.extend(write_waves(&out_dir, &waves, &case, sep, lf.plots)?);
    }
    files.extend(spectrum::write(&out_dir, &spectra, sep, lf.plots)?);
    for c in &crests {
        files.extend(write_crests(
            &out_dir,
            c,
            depth,
            &case,
            sep,
            lf.plots,
            plot::series_digits(&all_frames.iter().map(|f| f.time).collect::<Vec<_>>()),
        )?);
    }
    if lf.paraview {
        let p = out_dir.join("open_run.py");
        let particles = if dir.series().is_file() {
            dir.series()
        } else {
            frames[0].path.clone()
        };
        paraview::write(&p, &particles, &overlays)?;
        files.push(p);
    }
    // A report whose plots compare a wave still ramping up with the steady theory: warned
    // (stderr, summary and report.md).
    if let (Some(spec), Some(rd), true) = (&lf.report, report_data.as_mut(), case.paddle.is_some())
    {
        let steady = |x: f64| {
            report::steady_at(
                &case,
                rd.wave.period,
                x,
                spec.reflection_x,
                f64::NEG_INFINITY,
                f64::INFINITY,
            )[0]
        };
        let phase = rd
            .phase_average
            .as_ref()
            .map(|pa| (pa.x, pa.window, steady(pa.x)));
        if let Some(w) = solver_gauges::unsteady_warning(
            rd.time,
            spec.x_range[1],
            steady(spec.x_range[1]),
            phase,
        ) {
            rd.notes.push(format!("warning: {w}"));
            warnings.push(w);
        }
    }
    if let Some(r) = &report_data {
        files.extend(report::write(&out_dir.join("report"), r, lf.plots, sep)?);
    }
    let mut report = summary_text(&dir, &case, &lf, &sets, &sampled.times, &waves, &crests);
    report.push_str(&spectrum::summary(&spectra));
    for n in csv_out::dry_notes(&sets, &sampled.values) {
        let _ = writeln!(report, "note: {n}");
    }
    if !resolved.is_empty() {
        let _ = writeln!(
            report,
            "\ntimes resolved against this run (end = {} s):",
            fmt_coord(run_end)
        );
        for r in &resolved {
            let _ = writeln!(report, "  {r}");
        }
    }
    for w in &warnings {
        let _ = writeln!(report, "warning: {w}");
        eprintln!("post: warning: {w}");
    }
    if let Some(r) = &report_data {
        report.push_str(&report::summary(r));
        let _ = writeln!(
            report,
            "report: {}",
            out_dir.join("report").join("report.md").display()
        );
    }
    let p = out_dir.join("summary.txt");
    flume_core::fsio::write_string_atomic(&p, &report).map_err(|source| PostError::Io {
        path: p.clone(),
        source,
    })?;
    files.push(p);
    Ok(Summary {
        case_dir: dir.root.clone(),
        out_dir,
        times: sampled.times,
        sets: sets
            .iter()
            .map(|s| (s.name.clone(), s.points.len()))
            .collect(),
        files,
        waves,
        crests,
        report,
    })
}

/// Up to `n` indices spread evenly over `0..len` (always including the last).
fn spread(len: usize, n: usize) -> Vec<usize> {
    if len <= n {
        return (0..len).collect();
    }
    let mut v: Vec<usize> = (0..n).map(|i| (i * (len - 1)) / (n - 1).max(1)).collect();
    v.dedup();
    v
}

fn plot_set(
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
        let ylab = var.header();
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
                files.extend(plot::write(
                    &dir.join(format!("{}_{}", set.name, var.name())),
                    &Chart {
                        title: &title,
                        x_label: "time [s]",
                        y_label: &ylab,
                        curves: &curves,
                        markers: times.len() < 30,
                    },
                )?);
                if set.kind == ProbeKind::Elevation && set.points.len() >= 4 {
                    let curves: Vec<Curve> = spread(times.len(), 4)
                        .into_iter()
                        .map(|t| Curve {
                            label: format!("t = {} s", plot::fmt_time(times[t], digits)),
                            points: set
                                .points
                                .iter()
                                .enumerate()
                                .map(|(i, p)| (p.x, col(t, i, k)))
                                .collect(),
                        })
                        .collect();
                    let title = format!("{}: eta along the flume", set.name);
                    files.extend(plot::write(
                        &dir.join(format!("{}_{}_along_x", set.name, var.name())),
                        &Chart {
                            title: &title,
                            x_label: "x [m]",
                            y_label: &ylab,
                            curves: &curves,
                            markers: set.points.len() < 30,
                        },
                    )?);
                }
            }
            ProbeKind::Line | ProbeKind::Bed | ProbeKind::Vertical => {
                let vertical = set.kind == ProbeKind::Vertical;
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
                let curves: Vec<Curve> = spread(times.len(), 4)
                    .into_iter()
                    .map(|t| Curve {
                        label: format!("t = {} s", plot::fmt_time(times[t], digits)),
                        points: set
                            .points
                            .iter()
                            .enumerate()
                            .map(|(i, p)| {
                                if vertical {
                                    (col(t, i, k), along(p))
                                } else {
                                    (along(p), col(t, i, k))
                                }
                            })
                            .collect(),
                    })
                    .collect();
                let title = format!("{}: {} along the {}", set.name, var.name(), set.kind.name());
                let a_label = if vertical {
                    "z [m]"
                } else if horizontal {
                    "x [m]"
                } else {
                    "distance along the line [m]"
                };
                let (xl, yl) = if vertical {
                    (ylab.as_str(), a_label)
                } else {
                    (a_label, ylab.as_str())
                };
                files.extend(plot::write(
                    &dir.join(format!("{}_{}", set.name, var.name())),
                    &Chart {
                        title: &title,
                        x_label: xl,
                        y_label: yl,
                        curves: &curves,
                        markers: set.points.len() < 30,
                    },
                )?);
            }
            ProbeKind::Grid => {}
        }
    }
    Ok(files)
}

fn write_waves(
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

/// `crest1`, `trough2`, ...: the extremum's kind and its rank among those of its kind.
pub(crate) fn crest_label(ex: &[analysis::Extremum], g: usize) -> String {
    let e = ex[g];
    let n = ex[..=g].iter().filter(|o| o.crest == e.crest).count();
    format!("{}{n}", if e.crest { "crest" } else { "trough" })
}

fn write_crests(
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
                crest_label(ex, g),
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
                crest_label(ex, q.group),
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
    let seg = |g: usize| format!("{}-{}", crest_label(ex, g), crest_label(ex, g + 1));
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
                    label: crest_label(ex, g),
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

fn summary_text(
    dir: &CaseDir,
    case: &ResolvedCase,
    lf: &probes::LinesFile,
    sets: &[ProbeSet],
    times: &[f64],
    waves: &[GaugeWaves],
    crests: &[CrestResult],
) -> String {
    let mut s = String::new();
    let i = &lf.interp;
    let _ = writeln!(
        s,
        "post summary for case `{}` ({})",
        case.name,
        dir.root.display()
    );
    let _ = writeln!(s, "conventions: {}", flume_core::resolve::CONVENTIONS);
    let _ = writeln!(
        s,
        "frames: {} output times from t = {} s to t = {} s; dp = {} m, h = {:.5} m",
        times.len(),
        fmt_coord(times[0]),
        fmt_coord(times[times.len() - 1]),
        case.dp,
        case.derived.h
    );
    let _ = writeln!(
        s,
        "interpolation: Shepard-normalised Wendland sums over {} particles within 2h; a point whose kernel sum is below {} has no fluid (an empty cell in the CSV, NaN in the VTK)",
        if lf.include_boundary { "fluid and boundary" } else { "fluid" },
        i.threshold
    );
    let _ = writeln!(
        s,
        "elevation: eta = z_surface - {} m; the surface is the {} crossing of the kernel sum below {} walking up in steps of {} dp (linear interpolation between steps; on a perfect lattice threshold 0.5 lies on the true surface, top row + dp/2, and 0.4 lies about 0.22 dp above it; the linear interpolation's error grows with the step squared: on a lattice 0.002 dp or less at the default dp/4 against dp/10, 0.011 dp at dp/2)",
        sample::eta_reference(case),
        match i.crossing {
            Crossing::First => "first",
            Crossing::Highest => "highest",
        },
        i.surface_threshold,
        i.step_dp
    );
    for set in sets {
        let _ = write!(
            s,
            "set `{}` ({}, {} points, {})",
            set.name,
            set.kind.name(),
            set.points.len(),
            set.vars
                .iter()
                .map(|v| v.name())
                .collect::<Vec<_>>()
                .join(", ")
        );
        if !set.note.is_empty() {
            let _ = write!(s, ": {}", set.note);
        }
        let _ = writeln!(s);
    }
    if !waves.is_empty() {
        let _ = writeln!(
            s,
            "\nwaves by zero {}-crossing:",
            match lf.waves.as_ref().map(|w| w.crossing) {
                Some(analysis::ZeroCrossing::Up) => "up",
                _ => "down",
            }
        );
        let _ = writeln!(
            s,
            "{:>9} {:>6} {:>10} {:>9} {:>9} {:>9}",
            "x [m]", "waves", "mean [m]", "H [m]", "T [s]", "crest [m]"
        );
        for w in waves {
            let st = &w.stats;
            // a gauge without a whole wave in its window: `–`, not NaN
            let f = |v: f64, d: usize| {
                if v.is_finite() {
                    format!("{v:.d$}")
                } else {
                    "–".into()
                }
            };
            let _ = writeln!(
                s,
                "{:>9.3} {:>6} {:>10} {:>9} {:>9} {:>9}",
                w.x,
                st.waves,
                f(st.mean_level, 5),
                f(st.height, 5),
                f(st.period, 4),
                f(st.crest, 5)
            );
        }
        let xs: Vec<f64> = waves.iter().map(|w| w.x).collect();
        let (dh, h0) = analysis::linear_fit(
            &xs,
            &waves.iter().map(|w| w.stats.height).collect::<Vec<_>>(),
        );
        let (dm, _) = analysis::linear_fit(
            &xs,
            &waves.iter().map(|w| w.stats.mean_level).collect::<Vec<_>>(),
        );
        if dh.is_finite() {
            let href = h0 + dh * xs[0];
            let _ = writeln!(
                s,
                "along the flume (linear fit): H changes by {:.3e} m per m ({:+.2} % per m of H at x = {}), the mean level by {:.3e} m per m",
                dh,
                100.0 * dh / href,
                fmt_coord(xs[0]),
                dm
            );
        }
        if let Some(p) = case.paddle {
            let _ = writeln!(
                s,
                "target (paddle): H = {} m, T = {} s, linear L = {:.4} m",
                p.wave_height, p.period, p.wavelength
            );
        }
    }
    for c in crests {
        let _ = writeln!(
            s,
            "\ncrests and troughs at t = {} s (bed lines at z = {:.5} m = interface + h):",
            fmt_coord(c.time),
            c.bed_z
        );
        for (g, e) in c.extrema.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:<8} x = {:>8.3} m  eta = {:>8.4} m",
                crest_label(&c.extrema, g),
                e.x,
                e.eta
            );
        }
    }
    s
}

#[allow(clippy::too_many_arguments)]
fn build_report(
    r: &report::ReportSpec,
    all_frames: &[sample::FrameRef],
    sets: &[ProbeSet],
    sampled: &sample::Sampled,
    case: &ResolvedCase,
    lf: &probes::LinesFile,
    src: &Source,
    depth: f64,
    needs: &sample::Needs,
    run_end: f64,
) -> Result<report::Report, PostError> {
    if report::wave_params(r, case).is_none() {
        return Err(src
            .err(
                "report",
                "the case has no paddle: give the wave as report.wave: {height, period}",
            )
            .into());
    }
    let spec = probes::TimesSpec {
        nearest: Some(vec![r.time.resolve(run_end)]),
        ..Default::default()
    };
    let fr = sample::select_times(all_frames, &spec, src)
        .map_err(|e| src.err("report.time", e.message))?
        .into_iter()
        .next()
        .ok_or_else(|| src.err("report.time", "no output frame"))?;
    let dom = case.domain;
    if r.x_range[0] < dom.min[0] || r.x_range[1] > dom.max[0] {
        return Err(src
            .err(
                "report.x_range",
                format!(
                    "outside the case's domain (x {} to {} m)",
                    fmt_num(dom.min[0]),
                    fmt_num(dom.max[0])
                ),
            )
            .into());
    }
    // the gauges: (x, eta series) of the named elevation set
    let mut gauges: Vec<(f64, Vec<f64>)> = Vec::new();
    if let Some(name) = &r.gauges {
        let elevation_sets = || {
            sets.iter()
                .filter(|s| s.kind == ProbeKind::Elevation)
                .map(|s| s.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let k = match sets.iter().position(|s| &s.name == name) {
            Some(k) if sets[k].kind == ProbeKind::Elevation => k,
            Some(k) => {
                return Err(src
                    .err(
                        "report.gauges",
                        format!(
                            "`{name}` is a {} set, not an elevation set (elevation sets: {})",
                            sets[k].kind.name(),
                            elevation_sets()
                        ),
                    )
                    .into())
            }
            None => {
                return Err(src
                    .err(
                        "report.gauges",
                        format!(
                            "no probe set `{name}` (elevation sets: {})",
                            elevation_sets()
                        ),
                    )
                    .into())
            }
        };
        for (i, p) in sets[k].points.iter().enumerate() {
            gauges.push((p.x, sampled.values[k].iter().map(|v| v[i]).collect()));
        }
    }
    let ff = sample::FluidFrame::read(&fr, case, lf.include_boundary, needs)?;
    let s = ff.sampler(case, lf.interp);
    let cs = probes::CrestSpec {
        time: probes::TimeRef::At(fr.time),
        x_range: r.x_range,
        spacing: r.spacing,
        profile_count: r.profile_count,
        bed_count: r.bed_count,
        height_h: r.height_h,
    };
    let crest = analysis::crest_analysis(
        &s,
        &cs,
        fr.time,
        depth,
        case.derived.h,
        r.spacing.unwrap_or(case.dp),
        case.domain.max[1],
    )
    .map_err(|(key, m)| src.err(&format!("report.{key}"), m))?;
    let mut skipped = Vec::new();
    let phase = match &r.phase_average {
        Some(pa) => match phase_samples(pa, r, all_frames, case, lf, src, depth, needs)? {
            Ok(ps) => Some(ps),
            Err(why) => {
                skipped.push(report::Skipped::new("phase_average", why));
                None
            }
        },
        None => None,
    };
    report::build(&report::Inputs {
        case,
        spec: r,
        crests: &crest,
        times: &sampled.times,
        phase,
        run_end,
        skipped,
        gauges: gauges
            .iter()
            .map(|(x, e)| report::GaugeSeries { x: *x, eta: e })
            .collect(),
    })
}

/// The zero-crossing window at a gauge at `x`: `waves.window` resolved against the run's end,
/// or the gauge's steady window (`steady`; the case's paddle and the report's `reflection_x`,
/// default the domain's end).
fn waves_window(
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

/// Samples the phase-average line on every frame of its window; `Ok(Err(why))` when the
/// window holds fewer than two periods or fewer than 8 frames (a short run: the section is
/// skipped with a warning).
#[allow(clippy::too_many_arguments)]
fn phase_samples(
    pa: &report::PhaseAverageSpec,
    r: &report::ReportSpec,
    all_frames: &[sample::FrameRef],
    case: &ResolvedCase,
    lf: &probes::LinesFile,
    src: &Source,
    depth: f64,
    needs: &sample::Needs,
) -> Result<Result<report::PhaseSamples, String>, PostError> {
    use rayon::prelude::*;
    let dom = case.domain;
    if pa.x < dom.min[0] || pa.x > dom.max[0] {
        return Err(src
            .err(
                "report.phase_average.x",
                format!(
                    "outside the case's domain (x {} to {} m)",
                    fmt_num(dom.min[0]),
                    fmt_num(dom.max[0])
                ),
            )
            .into());
    }
    let wave = report::wave_params(r, case)
        .ok_or_else(|| src.err("report", "the case has no paddle: give report.wave"))?;
    let (t0, t1) = (
        all_frames.first().map_or(0.0, |f| f.time),
        all_frames.last().map_or(0.0, |f| f.time),
    );
    let window = match pa.window {
        Some(probes::WindowSpec::Range(_)) => {
            pa.window.and_then(|w| w.range(t1)).unwrap_or_default()
        }
        Some(probes::WindowSpec::Steady) => {
            report::steady_at(case, wave.period, pa.x, r.reflection_x, t0, t1)
        }
        None => report::window_at(r, case, wave, pa.x, t0, t1),
    };
    let frames: Vec<&sample::FrameRef> = all_frames
        .iter()
        .filter(|f| f.time >= window[0] && f.time <= window[1])
        .collect();
    let span = window[1] - window[0];
    if frames.len() < 8 || span.is_nan() || span < 2.0 * wave.period {
        return Ok(Err(format!(
            "the window {} to {} s at x = {} m ({}) holds {} output frame(s) over {} s; the phase average needs two periods (2 T = {} s) and at least 8 frames (the frames run from {} to {} s)",
            fmt_num(window[0]),
            fmt_num(window[1]),
            fmt_num(pa.x),
            pa.window.map_or("steady".into(), |w| w.describe()),
            frames.len(),
            fmt_num((window[1] - window[0]).max(0.0)),
            fmt_num(2.0 * wave.period),
            fmt_num(t0),
            fmt_num(t1)
        )));
    }
    let z = probes::spaced(
        r.height_h * case.derived.h,
        depth + wave.height,
        Some(pa.count),
        None,
    );
    type Row = (f64, f64, Vec<f64>, Vec<f64>, Vec<f64>);
    let rows: Vec<Row> = frames
        .par_iter()
        .map(|f| {
            let ff = sample::FluidFrame::read(f, case, lf.include_boundary, needs)?;
            let s = ff.sampler(case, lf.interp);
            let eta = s
                .elevation(pa.x, 0.0, dom.max[1])
                .map_or(f64::NAN, |zs| zs - depth);
            let (mut u, mut v, mut p) = (vec![], vec![], vec![]);
            for &zz in &z {
                let smp = s.sample([pa.x, zz]);
                u.push(smp.vel.map_or(f64::NAN, |q| q[0]));
                v.push(smp.vel.map_or(f64::NAN, |q| q[1]));
                p.push(smp.press.unwrap_or(f64::NAN));
            }
            Ok((f.time, eta, u, v, p))
        })
        .collect::<Result<_, PostError>>()?;
    let mut out = report::PhaseSamples {
        x: pa.x,
        window,
        z,
        times: vec![],
        eta: vec![],
        u: vec![],
        v: vec![],
        p: vec![],
    };
    for (t, e, u, v, p) in rows {
        out.times.push(t);
        out.eta.push(e);
        out.u.push(u);
        out.v.push(v);
        out.p.push(p);
    }
    Ok(Ok(out))
}
