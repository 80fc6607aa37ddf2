//! The pipeline `post` runs: read and check the probes file, sample the frames, analyse,
//! write every output, compare and report.

mod crests;
mod loads_stage;
mod outputs;
mod plots;
mod report_inputs;
mod runup_stage;
mod summary;
mod waves;

use crests::*;
use loads_stage::*;
use outputs::*;
use plots::*;
use report_inputs::*;
use runup_stage::*;
use summary::*;
use waves::*;

use crate::analysis::{CrestResult, WaveStats};
use crate::csv_out::{fmt_coord, fmt_num, fmt_value, write_table, CsvStyle};
use crate::plot::{Chart, Curve};
use crate::probes::{ProbeKind, ProbeSet, Source, Variable};
use crate::{
    analysis, compare, csv_out, paraview, plot, probe_vtk, probes, report, sample, solver_gauges,
    spectrum, PostError,
};
use flume_core::interp::Crossing;
use flume_core::layout::CaseDir;
use flume_core::sets;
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
    /// `--set KEY=VALUE` overrides of any key of the probes file ([`flume_core::sets`]).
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
/// Why a section's x range `[lo, hi]` is refused: it leaves the case's domain (`None`: it
/// does not).
fn outside_domain(case: &ResolvedCase, [lo, hi]: [f64; 2]) -> Option<String> {
    let dom = case.domain;
    (lo < dom.min[0] || hi > dom.max[0]).then(|| {
        format!(
            "outside the case's domain (x {} to {} m)",
            fmt_num(dom.min[0]),
            fmt_num(dom.max[0])
        )
    })
}

fn csv_style(opts: &Options, lf: &probes::LinesFile) -> Result<CsvStyle, PostError> {
    let mut style = CsvStyle::with_separator(
        csv_out::parse_separator(&lf.csv.separator).map_err(|e| PostError::msg(e.to_string()))?,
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
    style.check().map_err(|e| PostError::msg(e.to_string()))?;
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
        (None, None) => {
            return CaseDir::find_last(&opts.cwd).map_err(|e| PostError::msg(e.to_string()))
        }
    };
    CaseDir::open(dir).map_err(|e| match from_file {
        true => src.err("case", e.to_string()).into(),
        false => PostError::msg(format!("--case: {e}")),
    })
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

/// What the stages after sampling read: the probes file, the case, its frames and the sampled
/// sets.
struct Inputs {
    lf: probes::LinesFile,
    dir: CaseDir,
    case: ResolvedCase,
    sets: Vec<ProbeSet>,
    /// Every output frame of the run.
    all_frames: Vec<sample::FrameRef>,
    /// The frames `times:` selects.
    frames: Vec<sample::FrameRef>,
    needs: sample::Needs,
    sampled: sample::Sampled,
    /// The still-water level eta is measured from [m].
    depth: f64,
    /// The run's last output time, which `end` in the probes file means [s].
    run_end: f64,
}

/// What the summary lists besides the results: relative times resolved, and warnings.
#[derive(Default)]
struct Notes {
    resolved: Vec<String>,
    warnings: Vec<String>,
}

fn run_lines(opts: &Options, lines_path: &Path) -> Result<Summary, PostError> {
    let lines_path = lines_path.to_path_buf();
    let (mut lf, text) = probes::load_with(&lines_path, &opts.set)?;
    let src = Source {
        file: &lines_path,
        text: &text,
    };
    apply_overrides(opts, &mut lf)?;
    let inp = load_and_sample(opts, &lines_path, lf, &src)?;
    let mut notes = Notes::default();
    let crests = crests_at_times(&inp, &src, &mut notes)?;
    let mut report_data = report_stage(&inp, &src, &mut notes)?;
    let WaveResults {
        waves,
        spectra,
        reflection,
    } = wave_stats(&inp, &src, &mut notes)?;
    let loads = loads_stage(&inp, &src, &mut notes)?;
    let runup = runup_stage(&inp, &src, &mut notes)?;
    let out_dir = output_dir(opts, &lines_path, &inp);
    if let (Some(spec), Some(rd)) = (&inp.lf.report, report_data.as_mut()) {
        add_comparison(opts, &inp.dir, spec, rd, &out_dir);
    }
    prepare_output_dir(&inp.dir, &out_dir)?;
    let sep = &csv_style(opts, &inp.lf)?;
    let (mut files, overlays) = write_sets(&inp, &out_dir, sep)?;
    files.extend(write_analyses(
        &inp, &out_dir, sep, &waves, &spectra, &crests,
    )?);
    if let Some(r) = &reflection {
        files.push(write_irregular_reflection(&out_dir, r, sep)?);
    }
    files.extend(write_loads(&out_dir, &loads, sep, inp.lf.plots)?);
    if let Some(r) = &runup {
        files.extend(write_runup(&out_dir, r, sep, inp.lf.plots)?);
    }
    if inp.lf.paraview {
        files.push(write_paraview(&inp, &out_dir, &overlays)?);
    }
    if let (Some(spec), Some(rd)) = (&inp.lf.report, report_data.as_mut()) {
        warn_unsteady(&inp.case, spec, rd, &mut notes);
    }
    if let Some(r) = &report_data {
        files.extend(report::write(
            &out_dir.join("report"),
            r,
            inp.lf.plots,
            sep,
        )?);
    }
    let mut report = summary_report(
        &inp,
        &waves,
        &spectra,
        &crests,
        &notes,
        report_data.as_ref(),
        &out_dir,
    );
    if let Some(r) = &reflection {
        report.push_str(&irregular_reflection_summary(r));
    }
    report.push_str(&loads_summary(&loads));
    if let Some(r) = &runup {
        report.push_str(&runup_summary(r));
    }
    let p = out_dir.join("summary.txt");
    flume_core::fsio::write_string_atomic(&p, &report).map_err(|source| PostError::Io {
        path: p.clone(),
        source,
    })?;
    files.push(p);
    Ok(Summary {
        case_dir: inp.dir.root.clone(),
        out_dir,
        sets: inp
            .sets
            .iter()
            .map(|s| (s.name.clone(), s.points.len()))
            .collect(),
        times: inp.sampled.times,
        files,
        waves,
        crests,
        report,
    })
}

/// Applies the command line's `--long`, `--separator` (checked) and `--plots` to the file.
fn apply_overrides(opts: &Options, lf: &mut probes::LinesFile) -> Result<(), PostError> {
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
    Ok(())
}

/// Validates the probes file, loads its case, expands the probe sets and samples them at the
/// selected frames.
fn load_and_sample(
    opts: &Options,
    lines_path: &Path,
    lf: probes::LinesFile,
    src: &Source,
) -> Result<Inputs, PostError> {
    probes::validate(&lf, src)?;
    if lf.plots {
        plot::register_font()?;
    }
    let dir = resolve_case_dir(
        &Options {
            lines: lines_path.to_path_buf(),
            ..opts.clone()
        },
        &lf,
        src,
    )?;
    let case = ResolvedCase::load(&dir.case_file())?;
    probes::check_sizes(&lf, &case, src)?;
    let sets: Vec<ProbeSet> = lf
        .probes
        .iter()
        .enumerate()
        .map(|(i, p)| probes::expand(p, i, &case, &lf.interp, src))
        .collect::<Result<_, _>>()?;
    let needs = sample::Needs::of(&lf, &sets);
    let all_frames = sample::list_frames(&dir)?;
    let frames = sample::select_times(&all_frames, &lf.times, src)?;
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
    Ok(Inputs {
        lf,
        dir,
        case,
        sets,
        all_frames,
        frames,
        needs,
        sampled,
        depth,
        run_end,
    })
}

/// Where the outputs go: `--out`, else `output:` (relative to the probes file), else the
/// case's post folder.
fn output_dir(opts: &Options, lines_path: &Path, inp: &Inputs) -> PathBuf {
    let base = lines_path
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    match (&opts.out, &inp.lf.output) {
        (Some(o), _) => opts.cwd.join(o),
        (None, Some(o)) => base.join(o),
        (None, None) => inp.dir.post_dir(),
    }
}

/// Records a new output folder inside the case directory as post's, and removes what killed
/// writes left behind (`.NAME.XXXX.tmp`, `.NAME.tmp.png`) where this run writes.
fn prepare_output_dir(dir: &CaseDir, out_dir: &Path) -> Result<(), PostError> {
    // A folder post creates inside the case directory is recorded as ours (gencase's rerun
    // removes it); one that exists already (perhaps the user's) is not.
    if !out_dir.exists() {
        flume_core::manifest::Manifest::record_if_inside(&dir.root, out_dir, true).map_err(
            |source| PostError::Io {
                path: dir.root.clone(),
                source,
            },
        )?;
    }
    for d in [
        out_dir.to_path_buf(),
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
    Ok(())
}
