//! `solver [CASE_DIR]`: runs a case directory written by gencase. A thin layer over
//! [`solver::run`].

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;

/// Weakly compressible SPH solver for numerical wave flumes.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Cli {
    /// The case directory gencase wrote (default: the last one gencase wrote from here).
    case_dir: Option<PathBuf>,
    /// Simulated time to run to [s] (overrides run.tmax).
    #[arg(long, allow_negative_numbers = true)]
    tmax: Option<f64>,
    /// Interval between VTK frames [s] (overrides run.tout).
    #[arg(long, allow_negative_numbers = true)]
    tout: Option<f64>,
    /// Worker threads (default: all cores; more than the machine's cores are capped, with a
    /// warning).
    #[arg(long, allow_negative_numbers = true)]
    threads: Option<usize>,
    /// Where to run: cpu (rayon), gpu (wgpu: Vulkan, Metal, DX12 or GL) or auto (the GPU when a
    /// real one is found, not a CPU implementation such as lavapipe; the CPU otherwise).
    #[arg(long, value_enum, default_value_t = solver::Device::Auto)]
    device: solver::Device,
    /// Print nothing but errors.
    #[arg(long, short)]
    quiet: bool,
    /// Benchmark: run this many steps (default 200) from the initial state without output and
    /// print particle-steps per second and the time by phase. Put it after the case directory,
    /// or write --bench=STEPS.
    #[arg(long, value_name = "STEPS", num_args = 0..=1, default_missing_value = "200")]
    bench: Option<u64>,
    /// Let --bench measure the GPU backend on a CPU implementation of the GPU API (lavapipe);
    /// the figure is labelled as not a GPU figure.
    #[arg(long)]
    bench_allow_cpu_adapter: bool,
    /// With --bench on the GPU: wait for the GPU after each phase (six times a step instead of
    /// once) so that the sort, the interaction and the integration are timed apart; the
    /// throughput then includes those waits, and the difference from a plain --bench is the
    /// cost of synchronising.
    #[arg(long)]
    bench_phases: bool,
    /// Continue from the newest good checkpoint in the case's checkpoints/ directory (written
    /// every run.checkpoint_wall seconds of wall time, every run.checkpoint_every simulated
    /// seconds, at the end and when the run is interrupted by Ctrl-C or SIGTERM).
    #[arg(long)]
    restart: bool,
    /// Wall-clock interval between checkpoints [s], 0 for none (overrides run.checkpoint_wall).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    checkpoint_wall: Option<f64>,
    /// Simulated-time interval between checkpoints [s], 0 for none (overrides
    /// run.checkpoint_every).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    checkpoint_every: Option<f64>,
    /// Run even if the memory and disk estimate says the run does not fit, or over an earlier
    /// run in the case directory (its frames, gauges, checkpoints and logs are replaced;
    /// without --force the solver refuses to start over them: --restart continues a run).
    #[arg(long)]
    force: bool,
}

/// On a headless Linux machine (no `XDG_RUNTIME_DIR`, as over ssh or in CI), Mesa's Vulkan
/// drivers probe for a Wayland display while wgpu enumerates adapters and libwayland prints
/// "error: XDG_RUNTIME_DIR is invalid or not set" twice, which reads as if the solver had
/// failed. Point the variable at a private empty directory first: the probe then finds no
/// display quietly. Runs before any thread exists; does nothing where the variable is valid.
fn quiet_wayland_probe() {
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::{MetadataExt, PermissionsExt};
        let valid = std::env::var_os("XDG_RUNTIME_DIR")
            .map(|d| std::path::Path::new(&d).is_dir())
            .unwrap_or(false);
        if valid {
            return;
        }
        // One per user: another user's directory of this name fails the chmod and is left alone.
        let Ok(uid) = std::fs::metadata("/proc/self").map(|m| m.uid()) else {
            return;
        };
        let dir = std::env::temp_dir().join(format!("openflume-runtime-{uid}"));
        if std::fs::create_dir_all(&dir).is_ok()
            && std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).is_ok()
        {
            std::env::set_var("XDG_RUNTIME_DIR", &dir);
        }
    }
}

fn main() -> ExitCode {
    quiet_wayland_probe();
    let cli = Cli::parse();
    let opts = solver::Options {
        case_dir: cli.case_dir,
        tmax: cli.tmax,
        tout: cli.tout,
        threads: cli.threads,
        device: cli.device,
        quiet: cli.quiet,
        bench: cli.bench,
        bench_allow_cpu_adapter: cli.bench_allow_cpu_adapter,
        bench_phases: cli.bench_phases,
        restart: cli.restart,
        checkpoint_wall: cli.checkpoint_wall,
        checkpoint_every: cli.checkpoint_every,
        force: cli.force,
    };
    let cwd = match std::env::current_dir() {
        Ok(d) => d,
        Err(e) => {
            eprintln!("solver: error: cannot read the current directory: {e}");
            return ExitCode::FAILURE;
        }
    };
    match solver::run(&opts, &cwd) {
        Ok(_) => ExitCode::SUCCESS,
        // stopped by SIGINT or SIGTERM after a checkpoint: the shell's 128 + SIGINT
        Err(e @ solver::SolverError::Interrupted { .. }) => {
            eprintln!("solver: {}", flume_core::message::error_report(&e));
            ExitCode::from(130)
        }
        Err(e) => flume_core::message::failure("solver", &e),
    }
}
