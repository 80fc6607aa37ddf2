//! `post LINES.yaml`: probes a run's particle frames into CSV, VTK and plots.

/// Prints a line to stdout, ignoring a closed pipe (`... | head` is not an error).
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

/// MeasureTool-style post-processing of a wave-flume run.
///
/// Reads the probes file (LINES.yaml), samples the run's particle frames at its probe sets
/// (Shepard-normalised Wendland interpolation over fluid particles; free-surface elevation by
/// the kernel-sum crossing, SPEC.md section 5) and writes, under <case>/post/ by default:
/// one CSV per probe set (header with units, rows per output time, columns per point; an empty
/// cell where a probe has no fluid, never 0), a points file per set, a VTK series per set to
/// overlay in ParaView, PNG and SVG plots, wave height and period by zero crossing, crests
/// and troughs with the profiles under them, open_run.py for pvpython, and summary.txt.
///
/// The probes file's keys: `case`, `output`, `times` ({from, to, every} or {list} or
/// {nearest}), `interp` ({threshold, surface_threshold, step_dp, crossing: first|highest}),
/// `include_boundary`, `csv` ({separator, long}), `plots`, `paraview`, `probes` (a list of
/// {name, kind: points|line|vertical|elevation|bed|grid, variables: [u, v, pressure, density,
/// eta, kernel_sum], and the kind's keys: points; start, end, count|spacing; x, z_range;
/// x_range; height_h; min, max, spacing|counts}), `waves` ({probes, window, crossing:
/// down|up}) and `crests` (a list of {time, x_range, spacing, profile_count, bed_count,
/// height_h}) and `report` (the paper-reproduction report under <out>/report/: report.md with
/// its plots, report.json, checks.csv, extrema.csv, gauges.csv; keys time, x_range, spacing,
/// gauges, wave, current, modes, reflection_x, window, paper, profile_count, bed_count,
/// height_h, spacing_h, min_fraction, v_tolerance, p_surface_tolerance, phase_average,
/// label, compare). `report.compare` is a list of other runs, each {dir: CASE_DIR, label} or
/// {report: REPORT_DIR, label} (paths relative to the current directory; a run's report is
/// <dir>/post/report/report.json unless `report` is given): the report then overlays every
/// run that exists on one plot each (surface, H along the flume, bed u and v from crest 1 to
/// the next trough on a normalised crest-to-trough position, u under crest 1) and tabulates
/// them (dp, particles, settings, crests, troughs, spacing, generation, H, checks, bed u
/// fraction decreasing, bed RMS v) in report.md, report.json and compare.csv; a run not made
/// yet is listed with how to make it.
/// Bed lines sit at the bed's interface + h, since a probe on the wall itself reads no fluid.
///
/// Any key can be overridden on the command line: `--set report.time=10 --set
/// crests.0.time=10` (dotted keys, a number indexes a list; YAML values), e.g. for a report at
/// another time into another directory with --out.
///
/// Without `case:` in the file or --case, the case is the one gencase last wrote from the
/// current directory. A sample probes file is cases/lines.yaml in the repository.
#[derive(Parser, Debug)]
#[command(name = "post", version, about, long_about)]
struct Cli {
    /// The probes file (YAML).
    lines: PathBuf,
    /// Case directory (overrides `case:` in the probes file).
    #[arg(long)]
    case: Option<PathBuf>,
    /// Output directory (overrides `output:`; default <case>/post).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Long CSV format: one row per time and point (time, point, x, z, variables...).
    #[arg(long)]
    long: bool,
    /// CSV field separator: `,` (default) or `;` (as DualSPHysics writes).
    #[arg(long, value_name = "CHAR")]
    separator: Option<char>,
    /// Override any key of the probes file: `--set report.time=10 --set crests.0.time=10`
    /// (dotted key, a number indexes a list; YAML value; repeatable). For variants without
    /// copying the file.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Do not draw plots.
    #[arg(long)]
    no_plots: bool,
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
}

fn real_main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let opts = post::Options {
        lines: cli.lines,
        case: cli.case,
        out: cli.out,
        long: cli.long.then_some(true),
        separator: cli.separator,
        plots: cli.no_plots.then_some(false),
        set: cli.set,
        cwd: std::env::current_dir()?,
    };
    let s = post::run(&opts)?;
    if !cli.quiet {
        outln!("{}", s.report.trim_end_matches('\n'));
        outln!(
            "\nwrote {} files under {}",
            s.files.len(),
            s.out_dir.display()
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    match real_main() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("post: error: {e:#}");
            ExitCode::from(1)
        }
    }
}
