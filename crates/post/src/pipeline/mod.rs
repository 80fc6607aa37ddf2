//! The pipeline `post` runs: read and check the probes file, sample the frames, analyse,
//! write every output, compare and report.

mod crests;
mod plots;
mod report_inputs;
mod summary;
mod waves;

use crests::*;
use plots::*;
use report_inputs::*;
use summary::*;
use waves::*;

use crate::analysis::{CrestResult, WaveStats};
use crate::csv_out::{fmt_coord, fmt_num, fmt_value, write_table, CsvStyle};
use crate::plot::{Chart, Curve};
use crate::probes::{ProbeKind, ProbeSet, Source, Variable};
use crate::{
    analysis, compare, csv_out, paraview, plot, probe_vtk, probes, report, sample, sets,
    solver_gauges, spectrum, PostError,
};
use flume_core::interp::Crossing;
use flume_core::layout::CaseDir;
use flume_core::ResolvedCase;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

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
