//! The WCSPH solver (docs/physics.md §2-§8): reads a case directory written by `gencase`,
//! steps the particles on a backend (the CPU one, rayon-parallel), writes VTK frames, the run
//! log, the removal log and gauge records.
//!
//! Precision, and why:
//! - positions f64 (at x = 28 m one f32 step is 1.9e-6 m, more than a slow particle near the
//!   bed moves in one step; see `equations::integration`'s test), time f64, the paddle law f64;
//! - density f64 in the state (an f32 step near 1000 kg/m^3 is 6.1e-5, comparable to its
//!   change per step at fine dp); pressure is computed from it in f64;
//! - velocity f32, and all pair arithmetic f32 on relative vectors built from cell-relative
//!   offsets, so it is as precise at x = 28 m as at x = 0.

/// Prints a line to stdout, ignoring a closed pipe (`... | head` is not an error).
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}

/// The full WGSL source of a pass: `shaders/common.wgsl` followed by the pass's own file.
macro_rules! shader {
    ($file:literal) => {
        concat!(
            include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../shaders/common.wgsl"
            )),
            "\n",
            include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../shaders/",
                $file
            ))
        )
    };
}

pub mod absorption;
pub mod bench;
pub mod checkpoint;
pub mod console;
pub mod cpu;
pub mod device;
pub mod equations;
pub mod gauges;
pub mod gpu;
pub mod motion;
pub mod output;
pub mod overtopping;
pub mod resources;
pub mod run;
pub mod signals;
pub mod step;
pub mod timestep;

#[cfg(test)]
mod testutil;

pub use step::{backend, params};

use crate::step::input::InputError;
use flume_core::layout::CaseDir;
use flume_core::ResolvedCase;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Where to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Device {
    /// The CPU backend (rayon).
    Cpu,
    /// The GPU backend (wgpu compute shaders).
    Gpu,
    /// A real GPU when one is found (not lavapipe or another CPU implementation), else the CPU.
    #[default]
    Auto,
}

/// Errors of a run, each a complete message for the user.
#[derive(Debug, thiserror::Error)]
pub enum SolverError {
    /// No case directory given and none recorded, or the given one is not a case directory.
    #[error("{0}")]
    NoCase(String),
    /// `case.yaml` is missing or invalid.
    #[error("{0}")]
    Case(#[from] flume_core::CaseError),
    /// A frame could not be read or written.
    #[error("{0}")]
    Frame(#[from] flume_core::vtk::VtkError),
    /// A file could not be written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A command-line value makes no sense.
    #[error("{0}")]
    BadOption(String),
    /// The case directory holds an earlier run that a new one would replace.
    #[error("{0}")]
    WouldOverwrite(String),
    /// The requested device is not available.
    #[error("{0}")]
    Device(String),
    /// The initial particles cannot be stepped.
    #[error("{path}: {source}")]
    Particles {
        /// The initial particle file.
        path: PathBuf,
        /// What is wrong.
        source: cpu::CpuError,
    },
    /// The run was stopped by a signal, after a checkpoint.
    #[error("{signal}: stopped after the step to t = {time:.6} s (step {step}); {resume}")]
    Interrupted {
        /// SIGINT or SIGTERM.
        signal: &'static str,
        /// Simulated time reached [s].
        time: f64,
        /// Steps taken.
        step: u64,
        /// How to resume (or why one cannot).
        resume: String,
    },
    /// The disk filled up.
    #[error("the disk is full: {what}; {kept}")]
    DiskFull {
        /// The failed write.
        what: String,
        /// What was kept and how to go on.
        kept: String,
    },
    /// A checkpoint cannot be used.
    #[error("cannot restart: {0}")]
    Restart(String),
    /// No checkpoint can be read.
    #[error("cannot restart: {0}")]
    Checkpoint(#[from] checkpoint::CheckpointError),
    /// The backend cannot take the checkpoint's state.
    #[error("cannot restart: {0}")]
    State(#[from] step::backend::StateError),
    /// The run does not fit the machine.
    #[error("{0}")]
    Resources(String),
    /// The simulation blew up.
    #[error("the run blew up at t = {time:.6} s (step {step}): {why}{saved}.\nTry a smaller CFL, density diffusion (constants.density_diffusion), or check the case; the thresholds are run.blowup_dt_floor_steps, run.blowup_removed_step and run.blowup_removed_total")]
    BlowUp {
        /// Simulated time [s].
        time: f64,
        /// Step.
        step: u64,
        /// What happened.
        why: String,
        /// Where the last state was saved ("; the last state is in ..."), or empty.
        saved: String,
    },
}

impl SolverError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// What the user asked for: the solver's command line (each field's doc comment is its
/// `--help` text).
#[derive(Debug, Clone, PartialEq, Default, clap::Args)]
pub struct Options {
    /// The case directory gencase wrote (default: the last one gencase wrote from here).
    pub case_dir: Option<PathBuf>,
    /// Simulated time to run to [s] (overrides run.tmax).
    #[arg(long, allow_negative_numbers = true)]
    pub tmax: Option<f64>,
    /// Interval between VTK frames [s] (overrides run.tout).
    #[arg(long, allow_negative_numbers = true)]
    pub tout: Option<f64>,
    /// Worker threads (default: all cores; more than the machine's cores are capped, with a
    /// warning).
    #[arg(long, allow_negative_numbers = true)]
    pub threads: Option<usize>,
    /// Where to run: cpu (rayon), gpu (wgpu: Vulkan, Metal, DX12 or GL) or auto (the GPU when a
    /// real one is found, not a CPU implementation such as lavapipe; the CPU otherwise).
    #[arg(long, value_enum, default_value_t = Device::Auto)]
    pub device: Device,
    /// Print nothing but errors.
    #[arg(long, short)]
    pub quiet: bool,
    /// Benchmark: run this many steps (default 200) from the initial state without output and
    /// print particle-steps per second and the time by phase. Put it after the case directory,
    /// or write --bench=STEPS.
    #[arg(long, value_name = "STEPS", num_args = 0..=1, default_missing_value = "200")]
    pub bench: Option<u64>,
    /// Let --bench measure the GPU backend on a CPU implementation of the GPU API (lavapipe);
    /// the figure is labelled as not a GPU figure.
    #[arg(long)]
    pub bench_allow_cpu_adapter: bool,
    /// With --bench on the GPU: wait for the GPU after each phase (six times a step instead of
    /// once) so that the sort, the interaction and the integration are timed apart; the
    /// throughput then includes those waits, and the difference from a plain --bench is the
    /// cost of synchronising.
    #[arg(long)]
    pub bench_phases: bool,
    /// Continue from the newest good checkpoint in the case's checkpoints/ directory (written
    /// every run.checkpoint_wall seconds of wall time, every run.checkpoint_every simulated
    /// seconds, at the end and when the run is interrupted by Ctrl-C or SIGTERM).
    #[arg(long)]
    pub restart: bool,
    /// Wall-clock interval between checkpoints [s], 0 for none (overrides run.checkpoint_wall).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub checkpoint_wall: Option<f64>,
    /// Simulated-time interval between checkpoints [s], 0 for none (overrides
    /// run.checkpoint_every).
    #[arg(long, value_name = "SECONDS", allow_negative_numbers = true)]
    pub checkpoint_every: Option<f64>,
    /// Run even if the memory and disk estimate says the run does not fit, or over an earlier
    /// run in the case directory (its frames, gauges, checkpoints and logs are replaced;
    /// without --force the solver refuses to start over them: --restart continues a run).
    #[arg(long)]
    pub force: bool,
}

/// What `run` did.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A run to tmax.
    Run(run::RunSummary),
    /// A benchmark.
    Bench(bench::BenchReport),
}

fn positive(name: &str, v: Option<f64>) -> Result<(), SolverError> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(SolverError::BadOption(format!(
            "--{name} must be a positive number of seconds, got {x}"
        ))),
        _ => Ok(()),
    }
}

/// The worker threads a run uses, and a warning when the request was capped.
#[derive(Debug, Clone, PartialEq)]
pub struct Threads {
    /// Threads to start; `None`: rayon's default (all cores, or `RAYON_NUM_THREADS`).
    pub count: Option<usize>,
    /// Why fewer than asked for, if so.
    pub warning: Option<String>,
}

/// The most worker threads `--threads` starts: more than the machine's cores only adds
/// contention, and thousands of threads stall a machine.
pub const MAX_THREADS_PER_CORE: usize = 1;

/// The machine's cores (1 when unknown).
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The thread count for a `--threads` request on a machine with `cores` cores: all cores by
/// default; a request above the cores is capped with a warning; 0 is refused.
pub fn thread_count(requested: Option<usize>, cores: usize) -> Result<Threads, SolverError> {
    let cap = cores.max(1) * MAX_THREADS_PER_CORE;
    match requested {
        None => Ok(Threads {
            count: None,
            warning: None,
        }),
        Some(0) => Err(SolverError::BadOption(
            "--threads must be at least 1".into(),
        )),
        Some(n) if n > cap => Ok(Threads {
            count: Some(cap),
            warning: Some(format!(
                "--threads {n} is more than this machine's {cores} cores: using {cap}"
            )),
        }),
        Some(n) => Ok(Threads {
            count: Some(n),
            warning: None,
        }),
    }
}

/// Removes the temporary files a killed write left in the case directory and the folders the
/// solver writes into (`.NAME.XXXX.tmp`; see [`flume_core::fsio::remove_stale_tmp`]).
pub fn remove_stale_temporaries(dir: &CaseDir) -> Result<usize, SolverError> {
    let mut n = 0;
    for d in [
        dir.root.clone(),
        dir.frames_dir(),
        dir.gauges_dir(),
        dir.checkpoint_dir(),
    ] {
        n += flume_core::fsio::remove_stale_tmp(&d).map_err(|e| SolverError::io(&d, e))?;
    }
    Ok(n)
}

/// Finds the case directory of `opts` (relative to `cwd`).
pub fn case_dir(opts: &Options, cwd: &Path) -> Result<CaseDir, SolverError> {
    let dir = match &opts.case_dir {
        Some(d) => CaseDir::open(cwd.join(d)).map_err(|e| SolverError::NoCase(e.to_string()))?,
        None => CaseDir::find_last(cwd).map_err(|e| SolverError::NoCase(e.to_string()))?,
    };
    Ok(dir)
}

/// The text log of a run in the case directory: the case line, warnings, progress lines and
/// the summary, as the terminal showed them.
pub fn text_log_path(dir: &CaseDir) -> PathBuf {
    dir.root.join("run.log")
}

/// Runs the solver as `opts` asks, in the current directory `cwd`; messages go to stderr, the
/// summary to stdout, and both to the case's `run.log` (not for a benchmark).
pub fn run(opts: &Options, cwd: &Path) -> Result<Outcome, SolverError> {
    check_options(opts)?;
    let threads = thread_count(opts.threads, cores())?;
    // Said before the case directory (and so the log) is known; logged once it is.
    let mut early: Vec<(bool, String)> = Vec::new();
    if let Some(w) = &threads.warning {
        early.push((true, w.clone()));
    }
    let mut use_gpu = choose_device(opts.device, &mut early);
    let dir = case_dir(opts, cwd)?;
    let mut case = ResolvedCase::load(&dir.case_file())?;
    let floating_mdbc = case.constants.boundary == flume_core::case::BoundaryCondition::Mdbc
        && case.bodies.iter().any(|b| b.floating.is_some());
    if use_gpu && opts.device == Device::Auto && floating_mdbc {
        use_gpu = false;
        early.push((
            false,
            "device auto: using the CPU backend (mDBC on floating bodies runs on the CPU backend only)"
                .into(),
        ));
    }
    apply_overrides(opts, &mut case);
    let log = if opts.bench.is_some() {
        console::RunLog::terminal(opts.quiet)
    } else {
        if !opts.restart && !opts.force {
            check_not_overwriting(&dir)?;
        }
        let path = text_log_path(&dir);
        flume_core::manifest::Manifest::record(&dir.root, "run.log")
            .map_err(|e| SolverError::io(&path, e))?;
        console::RunLog::open(&path, opts.restart, opts.quiet)?
    };
    for (warning, line) in early {
        if warning {
            log.warn(&line);
        } else {
            log.info(&line);
        }
    }
    let r = prepare_and_run(opts, &dir, case, use_gpu, &threads, &log);
    if let Err(e) = &r {
        log.record(&format!("error: {}", flume_core::message::error_line(e)));
    }
    r
}

/// Refuses to start a run from t = 0 over an earlier run's outputs: its frames, gauges and
/// checkpoints would be replaced. `--restart` continues the earlier run, `--force` replaces it.
pub fn check_not_overwriting(dir: &CaseDir) -> Result<(), SolverError> {
    let frames = flume_core::vtk::read_series(&dir.series()).ok();
    let has_checkpoint = std::fs::read_dir(dir.checkpoint_dir())
        .map(|mut d| d.next().is_some())
        .unwrap_or(false);
    let earlier =
        frames.as_ref().is_some_and(|f| !f.is_empty()) || dir.run_log().is_file() || has_checkpoint;
    if !earlier {
        return Ok(());
    }
    let reached = frames
        .and_then(|f| f.last().map(|e| e.time))
        .map(|t| format!(" (frames to t = {t:.4} s)"))
        .unwrap_or_default();
    Err(SolverError::WouldOverwrite(format!(
        "{} already holds a run{reached}: `solver {} --restart --tmax T` continues it to a later T, `--force` runs it again from t = 0 and replaces its outputs",
        dir.root.display(),
        dir.root.display()
    )))
}

/// The command-line values that can be checked before anything is read.
fn check_options(opts: &Options) -> Result<(), SolverError> {
    positive("tmax", opts.tmax)?;
    positive("tout", opts.tout)?;
    if opts.bench == Some(0) {
        return Err(SolverError::BadOption(
            "--bench needs at least 1 step".into(),
        ));
    }
    if opts.restart && opts.bench.is_some() {
        return Err(SolverError::BadOption(
            "--restart and --bench do not go together".into(),
        ));
    }
    for (name, v) in [
        ("checkpoint-wall", opts.checkpoint_wall),
        ("checkpoint-every", opts.checkpoint_every),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SolverError::BadOption(format!(
                    "--{name} must be a number of seconds >= 0 (0: off), got {v}"
                )));
            }
        }
    }
    Ok(())
}

/// Which backend: the GPU when asked (an error later without one), or for `auto` when a real
/// GPU (not a CPU implementation such as lavapipe) is there; the CPU otherwise. What `auto`
/// found is noted in `notes` (warning flag, line).
fn choose_device(device: Device, notes: &mut Vec<(bool, String)>) -> bool {
    match device {
        Device::Cpu => false,
        Device::Gpu => true,
        Device::Auto => match device::auto_choice() {
            Ok(a) => {
                notes.push((false, format!("device auto: GPU backend on {a}")));
                true
            }
            Err(why) => {
                notes.push((false, format!("device auto: using the CPU backend ({why})")));
                false
            }
        },
    }
}

/// The command line's overrides of the case's run settings (checked in [`check_options`]).
fn apply_overrides(opts: &Options, case: &mut ResolvedCase) {
    if let Some(t) = opts.tmax {
        case.run.tmax = t;
    }
    if let Some(t) = opts.tout {
        case.run.tout = t;
    }
    if let Some(v) = opts.checkpoint_wall {
        case.run.checkpoint_wall = v;
    }
    if let Some(v) = opts.checkpoint_every {
        case.run.checkpoint_every = v;
    }
}

/// The newest good checkpoint, checked against the case and the requested tmax.
fn load_resume(
    opts: &Options,
    dir: &CaseDir,
    case: &ResolvedCase,
    log: &console::RunLog,
) -> Result<checkpoint::Checkpoint, SolverError> {
    let (path, ck, warnings) = checkpoint::latest(&dir.checkpoint_dir())?;
    for w in warnings {
        log.warn(&w);
    }
    let want = (case.dp, case.derived.h, case.counts.total as u64);
    let got = (ck.stamp.dp, ck.stamp.h, ck.stamp.particles);
    if want != got {
        return Err(SolverError::Restart(format!(
            "{} belongs to another case (dp {}, h {}, {} particles; this case: dp {}, h {}, {} particles): run without --restart",
            path.display(),
            got.0,
            got.1,
            got.2,
            want.0,
            want.1,
            want.2
        )));
    }
    if case.run.tmax <= ck.time {
        return Err(SolverError::BadOption(format!(
            "{}tmax = {} s is not after the checkpoint's t = {:.6} s ({}): nothing to continue; pass a later --tmax to extend the run",
            if opts.tmax.is_some() { "--" } else { "run." },
            case.run.tmax,
            ck.time,
            path.display()
        )));
    }
    log.info(&format!(
        "restarting from {} at t = {:.6} s (step {})",
        path.display(),
        ck.time,
        ck.steps
    ));
    Ok(ck)
}

/// Checks what the run needs (checkpoint, disk, memory, particles), builds the backend and runs
/// the case or the benchmark.
fn prepare_and_run(
    opts: &Options,
    dir: &CaseDir,
    case: ResolvedCase,
    use_gpu: bool,
    threads: &Threads,
    log: &console::RunLog,
) -> Result<Outcome, SolverError> {
    if opts.bench.is_none() {
        let n = remove_stale_temporaries(dir)?;
        if n > 0 {
            log.info(&format!(
                "removed {n} temporary file(s) an interrupted write left behind"
            ));
        }
    }
    let resume = match opts.restart {
        true => Some(load_resume(opts, dir, &case, log)?),
        false => None,
    };
    let t_start = resume.as_ref().map_or(0.0, |c| c.time);
    if opts.bench.is_none() {
        let est =
            resources::Estimate::new(case.counts.total, t_start, case.run.tmax, case.run.tout);
        let warnings = resources::check(
            &est,
            resources::free_disk(&dir.root),
            resources::available_memory(),
            opts.force,
        )
        .map_err(SolverError::Resources)?;
        for w in warnings {
            log.warn(&w);
        }
    }
    let ppath = case.particles_path(&dir.root);
    let frame = flume_core::vtk::read_frame(&ppath)?;
    // gencase writes every array; an initial state without one would be stepped from
    // placeholders (velocity 0, density 1000, all fluid)
    frame.require_for(&["Vel", "Rhop", "Type"], "the initial state")?;
    case.check_particle_count(frame.particles.len(), &ppath)?;
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads.count {
        builder = builder.num_threads(n);
    }
    let pool = builder.build().map_err(|e| {
        SolverError::BadOption(format!(
            "cannot start {} worker threads: {e}",
            threads.count.unwrap_or_else(cores)
        ))
    })?;
    let params = params::SimParams::from_case(&case);
    let paddle = motion::Paddle::from_case(&case, &dir.root)?.at(t_start);
    pool.install(|| {
        let mut backend = make_backend(opts, use_gpu, &frame, &ppath, params, paddle, log)?;
        let backend = backend.as_mut();
        // a backend that cannot move the case's bodies is a device that cannot run it (the
        // state errors' "cannot restart" is for checkpoints)
        backend
            .set_floating(equations::floating::floating_bodies(&case.bodies))
            .map_err(|e| SolverError::Device(e.to_string()))?;
        if let Some(steps) = opts.bench {
            let r = bench::bench(backend, &case, &params, steps, &dir.root)?;
            if use_gpu && opts.bench_allow_cpu_adapter {
                outln!("(measured on a CPU implementation of the GPU API: not a GPU figure)");
            }
            outln!("{}", r.text());
            return Ok(Outcome::Bench(r));
        }
        let progress = if opts.quiet {
            run::ProgressMode::Quiet
        } else if std::io::stderr().is_terminal() {
            run::ProgressMode::Bar
        } else {
            run::ProgressMode::Plain(Duration::from_secs(10))
        };
        let n = rayon::current_num_threads();
        log.info(&format!(
            "case {} in {}: {} particles ({} fluid), dp {} m, h {:.5} m, c0 {:.3} m/s, to t = {} s, frames every {} s, {}",
            case.name,
            dir.root.display(),
            backend.total_count(),
            backend.fluid_count(),
            case.dp,
            params.h,
            params.c0,
            case.run.tmax,
            case.run.tout,
            if use_gpu { "GPU".to_string() } else { format!("{n} thread{}", if n == 1 { "" } else { "s" }) }
        ));
        if let Some(ck) = &resume {
            backend.import_state(&ck.state)?;
            resume_floating(backend, &case, &ck.structures)?;
        }
        let cfg = run::RunConfig::from_case(&case, progress);
        let s = run::run_case(backend, &case, &params, dir, &cfg, resume.as_ref(), log)?;
        log.summary(&s.text());
        Ok(Outcome::Run(s))
    })
}

/// A restart's floating bodies: the case's, moved to the checkpoint's states and clocks
/// (`structures`), their particles placed accordingly (the same places the checkpoint holds).
fn resume_floating(
    backend: &mut dyn step::Backend,
    case: &ResolvedCase,
    structures: &checkpoint::Structures,
) -> Result<(), SolverError> {
    let mut bodies = equations::floating::floating_bodies(&case.bodies);
    if bodies.len() != structures.bodies.len() {
        return Err(SolverError::BadOption(format!(
            "the case has {} floating bodies, the checkpoint {}: the case changed since it was written; run without --restart",
            bodies.len(),
            structures.bodies.len()
        )));
    }
    if bodies.is_empty() {
        return Ok(());
    }
    for (b, (state, clock)) in bodies.iter_mut().zip(&structures.bodies) {
        b.state = *state;
        b.clock = *clock;
    }
    backend
        .set_floating(bodies)
        .map_err(|e| SolverError::Device(e.to_string()))
}

/// The backend the run asked for, holding the initial particles.
fn make_backend(
    opts: &Options,
    use_gpu: bool,
    frame: &flume_core::vtk::Frame,
    ppath: &Path,
    params: params::SimParams,
    paddle: motion::PaddleKinematics,
    log: &console::RunLog,
) -> Result<Box<dyn backend::Backend>, SolverError> {
    if !use_gpu {
        let b = cpu::CpuBackend::with_normals(
            &frame.particles,
            frame.normals.as_deref(),
            params,
            paddle,
        )
        .map_err(|source| SolverError::Particles {
            path: ppath.to_path_buf(),
            source,
        })?;
        return Ok(Box::new(b));
    }
    let mut g =
        gpu::GpuBackend::with_normals(&frame.particles, frame.normals.as_deref(), params, paddle)
            .map_err(|e| match e {
            gpu::GpuError::Input(
                e @ (InputError::NoNormals | InputError::NormalsLength { .. }),
            ) => SolverError::Device(format!("{}: {e}", ppath.display())),
            e => SolverError::Device(e.to_string()),
        })?;
    log.info(&format!("GPU backend on {}", g.adapter()));
    if opts.bench.is_some() {
        device::bench_guard(g.adapter(), opts.bench_allow_cpu_adapter)
            .map_err(|e| SolverError::Device(e.to_string()))?;
        // one wait per step instead of six (the pure throughput), unless the phases are to
        // be timed apart
        g.set_phase_timing(opts.bench_phases);
    }
    Ok(Box::new(g))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thread_requests_are_capped_at_the_cores() {
        assert_eq!(thread_count(None, 8).unwrap().count, None);
        assert_eq!(thread_count(Some(3), 8).unwrap().count, Some(3));
        let t = thread_count(Some(100_000), 2).unwrap();
        assert_eq!(t.count, Some(2));
        let w = t.warning.unwrap();
        assert!(
            w.contains("--threads 100000") && w.contains("2 cores"),
            "{w}"
        );
        let e = thread_count(Some(0), 2).unwrap_err().to_string();
        assert_eq!(e, "--threads must be at least 1");
        // a machine whose cores are unknown still runs on one
        assert_eq!(thread_count(Some(4), 0).unwrap().count, Some(1));
    }
}
