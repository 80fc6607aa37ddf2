//! `gencase CASE.yaml`: fill the geometry with particles and write the case directory.

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

/// Fill a wave flume (or boxes and walls) with SPH particles and write the case directory.
///
/// Writes <output>/case.yaml (every default and derived constant), <output>/initial.vtk (the
/// particles, for ParaView) and records the directory in ./.openflume-last-case, so `solver`
/// and `post` with no case directory use it. The output directory is the case's `output`
/// key, default out/<name>, relative to the current directory; `name` is one folder name.
///
/// Before filling, the particle count and the memory are estimated from the geometry (printed
/// in the summary): a case beyond the available memory is refused (--force generates anyway),
/// one beyond 2^31 particles or 1e7 spacings along an axis always.
///
/// gencase writes only into its own folders: <output>/.openflume-manifest lists what gencase,
/// solver and post created there, and a rerun removes those entries (the earlier run's
/// frames/, gauges/, checkpoints/, post/, logs) and nothing else. An existing non-empty
/// directory that is not a case directory is refused. Warnings go to stderr, also with --quiet.
#[derive(Parser, Debug)]
#[command(name = "gencase", version)]
struct Cli {
    /// The case file (YAML).
    case: PathBuf,
    #[command(flatten)]
    overrides: gencase::Overrides,
    /// Print nothing but errors and warnings.
    #[arg(long, short)]
    quiet: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match gencase::run(&cli.case, &cli.overrides, cli.quiet) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => flume_core::message::failure("gencase", e.as_ref()),
    }
}
