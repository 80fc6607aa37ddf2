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
/// the kernel-sum crossing, docs/physics.md §9.1-9.2) and writes, under <case>/post/ by default:
/// one CSV per probe set (header with units, rows per output time, columns per point; an empty
/// cell where a probe has no fluid, never 0), a points file per set, a VTK series per set to
/// overlay in ParaView, PNG and SVG plots, wave height and period by zero crossing, crests
/// and troughs with the profiles under them, open_run.py for pvpython, and summary.txt.
///
/// One vocabulary with the solver (the x-z plane): u (horizontal velocity [m/s]), w (vertical
/// velocity [m/s]), p (gauge pressure [Pa]), eta (surface elevation [m]), density, kernel_sum;
/// the old names v and pressure are still read. Column headers name the variable, where and
/// the unit as the solver's gauge files do: `eta at x=1 m [m]`, `u at (x=1 z=0.5) m [m/s]`.
/// A wide file past 16,384 columns (what a spreadsheet opens) is written in the long format,
/// with a note. Plots draw every curve: past ten (the palette) they are split into panels,
/// with a note in the title; a probe dry at every time is named in the legend. The solver's
/// own gauges (<case>/gauges/elevation.csv, points.csv) are plotted too where they exist.
///
/// The probes file's keys: `case`, `output`, `times` ({from, to, every} or {list} or
/// {nearest}), `interp` ({threshold, surface_threshold, step_dp, crossing: first|highest}),
/// `include_boundary`, `csv` ({separator: `,` `;` or `\t`, long}), `plots`, `paraview`,
/// `probes` (a list of {name, kind: points|line|vertical|elevation|bed|grid|face, variables: [u, w,
/// p, density, eta, kernel_sum], and the kind's keys: points (and body: offsets from a body's
/// centre); start, end, count|spacing; x, z_range; x_range; height_h; min, max, spacing|counts;
/// face: body, start, end (offsets from the body's centre), count|spacing, height_h}), `loads`
/// ({window: [FROM, TO], smooth: SECONDS}: the analysis of gauges/forces.csv, gauges/bodies.csv
/// and the face sets into loads.csv), `waves` ({probes, window: [FROM, TO]|steady,
/// crossing: down|up, reflection: {x: [X1, X2, X3], band: [F_LO, F_HI]}}) and `crests` (a list of {time, x_range, spacing, profile_count, bed_count,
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
/// fraction decreasing, bed RMS w) in report.md, report.json and compare.csv; a run not made
/// yet is listed with how to make it.
/// Bed lines sit at the bed's interface + h, since a probe on the wall itself reads no fluid.
///
/// Times and windows fit any run: a time (`crests[].time`, `report.time`) is seconds
/// (`16.78`), the run's last output time (`end`) or a time before it (`end - 0.22`: 16.78 s of
/// a 17 s run, 1.78 s of a 2 s run); the nearest output time is used. A window
/// (`waves.window`, `report.window`, `report.phase_average.window`) is `[FROM, TO]` with each
/// end such a time (`[8, 17]`, `[end - 9, end]`) or `steady`: at each gauge (or the phase
/// average's x) from the paddle's ramp end plus the front's travel at the linear group
/// velocity and two periods, to the run's end or the earliest return of the reflection from
/// `report.reflection_x` (the beach's toe), whichever comes first (the default of the report's
/// windows). They are resolved once against the run's frames and listed in summary.txt.
///
/// A report section the run cannot support (a phase average or gauges without two periods of
/// steady frames, no crest followed by a trough, no gauge pair for the reflection) is skipped
/// with one `post: warning: ...` line each on stderr and a note in report.md and report.json
/// (`skipped`), never a table of NaN; so are waves and crests with no wave found.
///
/// The `waves` section's gauges also get their variance density spectrum (Welch: 4 Hann
/// segments with 50 % overlap over the window, the series resampled to a uniform step) in
/// waves_spectrum.csv and plots/waves_spectrum.png, and Hm0, Tp, Tm01, Tm02 with the
/// zero-crossing H1/3, Hmax, Tz, Hrms and the number of waves in waves_spectra.csv and
/// summary.txt; a gauge whose window is shorter than about 5 peak periods (a segment under 2)
/// or that runs dry there gets none, with one warning. `waves.reflection` splits three of the
/// gauges into incident and reflected irregular waves (Mansard & Funke 1980): Hm0 of each and
/// Kr in waves_reflection.csv and summary.txt.
///
/// `runup: {}` measures the run-up on the case's beach in every selected frame: the shoreline
/// is the highest fluid particle within `band_dp` dp (default 3) of the slope, joined to the
/// water at the toe by gaps of at most `gap_h` h (default 2) along it (splashes left out),
/// plus dp/2; runup.csv has time, shoreline x and R above still water, summary.txt the maximum
/// against Synolakis' (1987) law for a non-breaking solitary wave, R/d = 2.831 sqrt(cot beta)
/// (H/d)^(5/4), and his breaking criterion H/d < 0.818 (cot beta)^(-10/9). The toe, slope,
/// still level and H default from case.yaml (its beach, still_water_level and a solitary
/// paddle); `runup: {toe: [x, z], slope: 0.1, still_level: 0.5, height: 0.025}` gives them.
///
/// Any key can be overridden on the command line: `--set report.time=10 --set
/// crests.0.time=10` (dotted keys, a number indexes a list; YAML values; `--set
/// 'report.time=end - 1'`), e.g. for a report at another time into another directory with
/// --out.
///
/// Without `case:` in the file or --case, the case is the one gencase last wrote from the
/// current directory. Shipped probes files, one per shipped case: cases/lines.yaml (the
/// flume), cases/solitary_lines.yaml (the run-up), cases/dam_break_lines.yaml,
/// cases/still_tank_lines.yaml.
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
    /// CSV field separator of every CSV written (the report's too): `,` (default), `;` (as
    /// DualSPHysics writes) or a tab (`\t` or `tab`).
    #[arg(long, value_name = "CHAR", value_parser = separator)]
    separator: Option<char>,
    /// Numbers with a decimal comma (3,927) in every CSV, for spreadsheets in a locale that
    /// reads 3.927 as 3927; the separator becomes `;` unless given (refused with `,`).
    #[arg(long)]
    decimal_comma: bool,
    /// Text written in a CSV cell without a value: a probe without fluid (dry), or a figure
    /// that could not be computed. Default empty (pandas and spreadsheets read an empty cell
    /// as missing; ParaView's CSV reader reads it as 0, so give e.g. `--dry nan` there).
    #[arg(long, value_name = "VALUE")]
    dry: Option<String>,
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

/// `--separator`: `,`, `;`, or a tab (`\t`, `tab` or a tab character).
fn separator(s: &str) -> Result<char, post::probes::BadSeparator> {
    post::csv_out::parse_separator(s).map(char::from)
}

fn real_main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let opts = post::Options {
        lines: cli.lines,
        case: cli.case,
        out: cli.out,
        long: cli.long.then_some(true),
        separator: cli.separator,
        decimal_comma: cli.decimal_comma,
        dry: cli.dry,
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
        // one line: the error and those of its causes it does not already say, values
        // quoted from the input cut to a readable length
        Err(e) => flume_core::message::failure("post", e.as_ref()),
    }
}
