//! The step loop and the output schedule, backend-agnostic: time in f64 on the host, the
//! paddle's law evaluated here, dt chosen by [`crate::timestep`], frames at every `tout`
//! (at the first step with t >= k tout, recording the actual time), gauges at their own
//! interval, progress on a terminal or as plain log lines.
//!
//! [`run_case`] drives a [`Run`]: the start (frame 0), one [`Run::step`] after another (the
//! step, the blow-up checks of [`blowup`], gauges, frames and [`checkpointing`]) and the end
//! (the last frame, a final checkpoint, the summary).

mod blowup;
mod checkpointing;
mod progress;
mod settle;

pub use checkpointing::is_disk_full;

use crate::absorption::ActiveAbsorption;
use crate::checkpoint::{self, CaseStamp, Checkpoint};
use crate::console::RunLog;
use crate::gauges::{Gauges, SamplerParams};
use crate::motion::{Paddle, PaddleState};
use crate::output::{LogRow, Outputs, Written};
use crate::step::backend::{Backend, HostParticles, PhaseTimes, Removed, Selection};
use crate::step::params::SimParams;
use crate::timestep::TimeStep;
use crate::SolverError;
use blowup::{BlowUpFound, Scratch, StepReport};
use checkpointing::{disk_error, write_checkpoint, Checkpointing};
use flume_core::layout::CaseDir;
use flume_core::ResolvedCase;
use progress::Progress;
use std::fmt::Write as _;
use std::time::{Duration, Instant};

/// How progress is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProgressMode {
    /// An indicatif bar (stderr is a terminal).
    Bar,
    /// A plain line on stderr every `every`.
    Plain(Duration),
    /// Nothing.
    Quiet,
}

/// What to run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunConfig {
    /// Simulated time to reach [s].
    pub tmax: f64,
    /// Frame interval [s].
    pub tout: f64,
    /// Progress display.
    pub progress: ProgressMode,
    /// Wall-clock interval between checkpoints [s] (0: none by wall clock).
    pub checkpoint_wall: f64,
    /// Simulated-time interval between checkpoints [s] (0: none by simulated time).
    pub checkpoint_every: f64,
    /// When to stop a run as blown up.
    pub blowup: BlowUpLimits,
}

/// Thresholds of the blow-up diagnosis (the case's `run.blowup_*`; 0 turns one off).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlowUpLimits {
    /// Consecutive steps with dt at the floor.
    pub dt_floor_steps: u64,
    /// Fraction of the fluid removed in one step (and at least [`MIN_MASS_REMOVAL`] particles).
    pub removed_step: f64,
    /// Fraction of the initial fluid removed in all.
    pub removed_total: f64,
}

/// The fewest particles one step must remove to count as removal en masse.
pub const MIN_MASS_REMOVAL: usize = 10;

impl BlowUpLimits {
    /// The case's thresholds.
    pub fn from_case(r: &flume_core::case::RunSettings) -> Self {
        Self {
            dt_floor_steps: r.blowup_dt_floor_steps,
            removed_step: r.blowup_removed_step,
            removed_total: r.blowup_removed_total,
        }
    }
}

impl RunConfig {
    /// The run settings of `case` with progress `progress`.
    pub fn from_case(case: &ResolvedCase, progress: ProgressMode) -> Self {
        Self {
            tmax: case.run.tmax,
            tout: case.run.tout,
            progress,
            checkpoint_wall: case.run.checkpoint_wall,
            checkpoint_every: case.run.checkpoint_every,
            blowup: BlowUpLimits::from_case(&case.run),
        }
    }
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached [s].
    pub time: f64,
    /// Wall time of the loop, outputs included.
    pub wall: Duration,
    /// Sum over steps of the particles stepped.
    pub particle_steps: u64,
    /// Of [`steps`](Self::steps), those taken before the checkpoint this run continued from.
    pub resumed_steps: u64,
    /// Of [`particle_steps`](Self::particle_steps), those before the checkpoint.
    pub resumed_particle_steps: u64,
    /// Particles at the end (fluid and boundary).
    pub particles: usize,
    /// Fluid particles at the end.
    pub fluid: usize,
    /// Fluid particles removed.
    pub removed: usize,
    /// How often dt hit the floor.
    pub dt_floored: u64,
    /// Frames written.
    pub frames: usize,
    /// The backend's phase times.
    pub phases: PhaseTimes,
    /// Time spent writing frames, logs and gauges.
    pub output: Duration,
}

impl RunSummary {
    /// Particle-steps per wall second of this run (after a restart, only the steps taken since
    /// the checkpoint count: the wall time is this run's).
    pub fn rate(&self) -> f64 {
        (self.particle_steps - self.resumed_particle_steps) as f64
            / self.wall.as_secs_f64().max(1e-9)
    }

    /// The summary line the solver prints at the end.
    pub fn text(&self) -> String {
        let continued = if self.resumed_steps > 0 {
            format!(" ({} of them in this run)", self.steps - self.resumed_steps)
        } else {
            String::new()
        };
        format!(
            "solver: done: {} steps{continued} to t = {:.4} s in {} wall, {:.3e} particle-steps/s ({} particles, {} removed, {} dt_min hits, {} frames; neighbours {:.1} s, interaction {:.1} s, integration {:.1} s, output {:.1} s)",
            self.steps,
            self.time,
            crate::console::human_duration(self.wall.as_secs_f64()),
            self.rate(),
            self.particles,
            self.removed,
            self.dt_floored,
            self.frames,
            self.phases.neighbours.as_secs_f64(),
            self.phases.interaction.as_secs_f64(),
            self.phases.integration.as_secs_f64(),
            self.output.as_secs_f64()
        )
    }
}

/// The step loop's state that a checkpoint carries (besides the particles and the outputs).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LoopState {
    t: f64,
    steps: u64,
    particle_steps: u64,
    removed: usize,
    fluid_initial: usize,
    next_out: f64,
    last_frame_t: f64,
    next_ckpt_t: f64,
    floor_run: u64,
    wall_base: f64,
}

/// The first checkpoint time after `t` with `every` > 0 (infinity without periodic checkpoints).
fn next_checkpoint_after(t: f64, every: f64) -> f64 {
    if every > 0.0 {
        ((t / every).floor() + 1.0) * every
    } else {
        f64::INFINITY
    }
}

impl LoopState {
    /// The state at t = 0.
    fn fresh(fluid_initial: usize, cfg: &RunConfig) -> Self {
        Self {
            t: 0.0,
            steps: 0,
            particle_steps: 0,
            removed: 0,
            fluid_initial,
            next_out: cfg.tout,
            last_frame_t: 0.0,
            next_ckpt_t: next_checkpoint_after(0.0, cfg.checkpoint_every),
            floor_run: 0,
            wall_base: 0.0,
        }
    }

    /// The state a checkpoint carries; a changed tout takes effect from the next frame on.
    fn from_checkpoint(c: &Checkpoint, cfg: &RunConfig) -> Self {
        let next_out = if c.tout == cfg.tout {
            c.next_out
        } else {
            let eps = 1e-9 * cfg.tout;
            ((c.time + eps) / cfg.tout).floor() * cfg.tout + cfg.tout
        };
        Self {
            t: c.time,
            steps: c.steps,
            particle_steps: c.particle_steps,
            removed: c.removed as usize,
            fluid_initial: c.fluid_initial as usize,
            next_out,
            last_frame_t: c.last_frame_t,
            next_ckpt_t: if cfg.checkpoint_every > 0.0 {
                c.next_checkpoint_t
                    .min(next_checkpoint_after(c.time, cfg.checkpoint_every))
            } else {
                f64::INFINITY
            },
            floor_run: c.dt_floor_run,
            wall_base: c.wall,
        }
    }
}

/// What a run writes: frames and logs, gauges, and the removals not yet in the log.
struct RunOutputs {
    outputs: Outputs,
    gauges: Gauges,
    pending: Vec<(f64, Removed)>,
    /// The host copy a frame is written from.
    host: HostParticles,
}

impl RunOutputs {
    /// The outputs in `dir`: new ones (a run from t = 0), or as checkpoint `resume` left them.
    fn open(
        dir: &CaseDir,
        case: &ResolvedCase,
        params: &SimParams,
        resume: Option<&Checkpoint>,
    ) -> Result<Self, SolverError> {
        let written = resume.map(|c| Written {
            series: c.series.clone(),
            run_log: c.run_log.clone(),
            removed_log: c.removed_log.clone(),
        });
        let outputs = Outputs::open(
            dir,
            case.run.output_types,
            &case.run.output_arrays,
            &case.run.csv,
            written,
        )?;
        let (sample, domain, swl, csv) = (
            sampler(params),
            &params.domain,
            case.still_water_level,
            &case.run.csv,
        );
        if resume.is_some() && case.paddle.as_ref().is_some_and(|p| p.absorption.is_some()) {
            return Err(SolverError::BadOption(
                "a case with active absorption cannot be restarted yet (the absorbing paddle's state is not in the checkpoint): run without --restart".into(),
            ));
        }
        let gauges = match resume {
            None => {
                let mut g = Gauges::new(dir, &case.gauges, sample, domain, swl, csv)?;
                g.structures(dir, &case.bodies, case.counts.total, csv, None)?;
                g
            }
            Some(c) => {
                let mut g = Gauges::resume(
                    dir,
                    &case.gauges,
                    sample,
                    domain,
                    swl,
                    c.gauge_len,
                    c.gauge_next,
                    csv,
                )?;
                let (bodies, total) = (&case.bodies, case.counts.total);
                g.structures(dir, bodies, total, csv, Some(&c.structures))?;
                g
            }
        };
        Ok(Self {
            outputs,
            gauges,
            pending: resume.map_or_else(Vec::new, |c| c.pending.clone()),
            host: HostParticles::default(),
        })
    }

    /// One output: frame, log row, gauge flush.
    fn write(&mut self, backend: &mut dyn Backend, t: f64, row: LogRow) -> Result<(), SolverError> {
        backend.download(Selection::All, &mut self.host);
        self.outputs.frame(&self.host, t)?;
        self.outputs.log(&row, &self.pending)?;
        self.pending.clear();
        self.gauges.flush()
    }
}

/// The gauges' sampling constants.
fn sampler(params: &SimParams) -> SamplerParams {
    SamplerParams {
        mass: params.mass,
        h: params.h,
        dp: params.dp,
    }
}

/// One run in progress: the loop state, the outputs and the checkpoints.
struct Run<'a> {
    dir: &'a CaseDir,
    cfg: &'a RunConfig,
    params: &'a SimParams,
    log: &'a RunLog,
    start: Instant,
    paddle: Paddle,
    /// Active absorption at the piston, if the case has it.
    awas: Option<ActiveAbsorption>,
    /// The gauges' interpolation settings (the absorbing paddle measures with them).
    interp: flume_core::interp::InterpSettings,
    ts: TimeStep,
    st: LoopState,
    ck: Checkpointing,
    io: RunOutputs,
    scratch: Scratch,
    /// The particles removed in the current step.
    removed: Vec<Removed>,
    progress: Progress<'a>,
    output_time: Duration,
    /// Slack on the frame times.
    eps: f64,
    /// The settling time still to go before t = 0 [s] (docs/physics.md §5.4; 0: settled).
    settle_left: f64,
}

/// Runs `backend` from t = 0 (or from `resume`, a checkpoint already imported into `backend`)
/// to `cfg.tmax`, writing the case's outputs and checkpoints into `dir`.
pub fn run_case(
    backend: &mut dyn Backend,
    case: &ResolvedCase,
    params: &SimParams,
    dir: &CaseDir,
    cfg: &RunConfig,
    resume: Option<&Checkpoint>,
    log: &RunLog,
) -> Result<RunSummary, SolverError> {
    let start = Instant::now();
    let mut run = Run::new(backend, case, params, dir, cfg, resume, log, start)?;
    crate::signals::install();
    if resume.is_none() {
        run.settle(backend, case.run.settle, case.run.settle_strength)?;
    }
    run.start(backend, resume.is_none())?;
    let end = cfg.tmax * (1.0 - 1e-12);
    while run.st.t < end {
        run.step(backend)?;
    }
    run.finish(
        backend,
        resume.map_or((0, 0), |c| (c.steps, c.particle_steps)),
    )
}

impl<'a> Run<'a> {
    /// Opens the outputs (new, or as `resume` left them) and the loop state.
    #[allow(clippy::too_many_arguments)]
    fn new(
        backend: &mut dyn Backend,
        case: &ResolvedCase,
        params: &'a SimParams,
        dir: &'a CaseDir,
        cfg: &'a RunConfig,
        resume: Option<&Checkpoint>,
        log: &'a RunLog,
        start: Instant,
    ) -> Result<Self, SolverError> {
        let mut ts = TimeStep::for_run(params);
        let mut ck = Checkpointing {
            dir: dir.checkpoint_dir(),
            stamp: CaseStamp {
                dp: params.dp,
                h: params.h,
                particles: case.counts.total as u64,
            },
            supported: true,
            last: None,
            last_steps: None,
            last_wall: Instant::now(),
        };
        let (io, st) = match resume {
            None => {
                checkpoint::clear(&ck.dir).map_err(|e| SolverError::io(&ck.dir, e))?;
                let io = RunOutputs::open(dir, case, params, None)?;
                (io, LoopState::fresh(backend.fluid_count(), cfg))
            }
            Some(c) => {
                let io = RunOutputs::open(dir, case, params, Some(c))?;
                ts.dt = c.dt;
                ts.floored = c.dt_floored;
                ck.last_steps = Some(c.steps);
                (io, LoopState::from_checkpoint(c, cfg))
            }
        };
        let progress = Progress::new(cfg.progress, cfg.tmax, resume.map_or(0.0, |c| c.time), log);
        Ok(Self {
            dir,
            cfg,
            params,
            log,
            start,
            paddle: Paddle::from_case(case, &dir.root)?,
            awas: ActiveAbsorption::from_case(case, params.g),
            interp: case.gauges.interp,
            ts,
            st,
            ck,
            io,
            scratch: Scratch::default(),
            removed: Vec::new(),
            progress,
            output_time: Duration::ZERO,
            eps: 1e-9 * cfg.tout,
            settle_left: 0.0,
        })
    }

    /// Wall time of the run so far, the time before a restart included [s].
    fn wall(&self) -> f64 {
        self.st.wall_base + self.start.elapsed().as_secs_f64()
    }

    /// The run-log row of the current state.
    fn row(&self, backend: &dyn Backend) -> LogRow {
        LogRow {
            time: self.st.t,
            dt: self.ts.dt,
            steps: self.st.steps,
            fluid: backend.fluid_count(),
            removed: self.st.removed,
            dt_floored: self.ts.floored,
            wall: self.wall(),
        }
    }

    /// A frame with its log row at the current time.
    fn write_output(&mut self, backend: &mut dyn Backend) -> Result<(), SolverError> {
        let row = self.row(backend);
        self.io.write(backend, self.st.t, row)
    }

    /// The removals the backend made at upload and, from t = 0 (`fresh`), frame 0.
    fn start(&mut self, backend: &mut dyn Backend, fresh: bool) -> Result<(), SolverError> {
        backend.take_removed(&mut self.removed);
        self.st.removed += self.removed.len();
        let t = self.st.t;
        self.io
            .pending
            .extend(self.removed.drain(..).map(|r| (t, r)));
        if fresh {
            let t0 = Instant::now();
            if self.io.gauges.due(0.0) {
                backend.download(Selection::Fluid, &mut self.scratch.fluid);
                let loads = backend.body_loads(self.io.gauges.load_bodies());
                let rigid: Vec<_> = backend.floating().iter().map(|b| b.state).collect();
                self.io
                    .gauges
                    .sample(0.0, &self.scratch.fluid, &loads, &rigid)?;
            }
            self.write_output(backend)
                .map_err(|e| disk_error(e, None))?;
            self.output_time += t0.elapsed();
        }
        Ok(())
    }

    /// One step, its checks and what is due after it (gauges, a frame, a checkpoint); while
    /// settling, the step at rest and its checks only.
    fn step(&mut self, backend: &mut dyn Backend) -> Result<(), SolverError> {
        let dt = self.ts.dt;
        let fluid_before = backend.fluid_count();
        self.st.particle_steps += backend.total_count() as u64;
        let settling = self.settle_left > 0.0;
        let step = if settling {
            let rest = self.paddle.at(0.0).at_rest();
            let s = backend.step(
                dt,
                &PaddleState {
                    half: rest,
                    full: rest,
                },
            );
            self.settle_left -= dt;
            s
        } else {
            let mut kin = self.paddle.step(self.st.t, dt);
            if let Some(a) = &mut self.awas {
                a.apply(self.st.t, dt, &mut kin);
            }
            let s = backend.step(dt, &kin);
            if let Some(a) = &mut self.awas {
                a.advance(dt);
            }
            self.st.t += dt;
            s
        };
        self.st.steps += 1;
        self.removed.clear();
        if step.removed > 0 {
            backend.take_removed(&mut self.removed);
            self.st.removed += self.removed.len();
            let t = self.st.t;
            self.io.pending.extend(self.removed.iter().map(|r| (t, *r)));
        }
        let floored_before = self.ts.floored;
        self.ts.update(&step);
        self.st.floor_run = if self.ts.floored > floored_before {
            self.st.floor_run + 1
        } else {
            0
        };
        let to = Instant::now();
        let report = StepReport {
            blow_up: step.blow_up,
            removed: &self.removed,
            fluid_before,
        };
        let found = blowup::diagnose(
            backend,
            &report,
            &self.st,
            &self.cfg.blowup,
            self.params,
            self.dir,
            &mut self.scratch,
        );
        if let Some(b) = found {
            return Err(match self.blow_up(backend, b, dt) {
                Ok(e) | Err(e) => e,
            });
        }
        if settling {
            return match crate::signals::requested() {
                Some(signal) => Err(self.interrupted(backend, signal)),
                None => Ok(()),
            };
        }
        self.after_step(backend)?;
        self.output_time += to.elapsed();
        self.progress.update(
            self.st.t,
            self.st.steps,
            self.ts.dt,
            backend.total_count(),
            self.st.removed,
            self.start.elapsed(),
        );
        Ok(())
    }

    /// Gauges, a frame and a checkpoint where due; stops the run on a signal.
    fn after_step(&mut self, backend: &mut dyn Backend) -> Result<(), SolverError> {
        let t = self.st.t;
        let gauges_due = self.io.gauges.due(t);
        if gauges_due || self.awas.as_ref().is_some_and(|a| a.due(t)) {
            backend.download(Selection::Fluid, &mut self.scratch.fluid);
        }
        if let Some(a) = self.awas.as_mut().filter(|a| a.due(t)) {
            let s = &self.scratch.fluid.set;
            let p = self.params;
            a.measure(
                t,
                self.paddle.at(t).displacement,
                &s.pos,
                &s.rho,
                p.mass,
                p.h,
                p.dp,
                self.interp,
            );
        }
        if gauges_due {
            let loads = backend.body_loads(self.io.gauges.load_bodies());
            let rigid: Vec<_> = backend.floating().iter().map(|b| b.state).collect();
            self.io
                .gauges
                .sample(t, &self.scratch.fluid, &loads, &rigid)
                .map_err(|e| disk_error(e, self.ck.last.as_deref()))?;
        }
        if t >= self.st.next_out - self.eps {
            self.write_output(backend)
                .map_err(|e| disk_error(e, self.ck.last.as_deref()))?;
            self.st.last_frame_t = t;
            let tout = self.cfg.tout;
            self.st.next_out = ((t + self.eps) / tout).floor() * tout + tout;
        }
        let by_wall = self.cfg.checkpoint_wall > 0.0
            && self.ck.last_wall.elapsed().as_secs_f64() >= self.cfg.checkpoint_wall;
        let by_sim = t >= self.st.next_ckpt_t;
        if by_sim {
            self.st.next_ckpt_t = next_checkpoint_after(t, self.cfg.checkpoint_every);
        }
        // One checkpoint per step at most: periodic, or on a signal (then the run stops).
        let signal = crate::signals::requested();
        if by_wall || by_sim || signal.is_some() {
            self.checkpoint(backend)?;
        }
        match signal {
            Some(signal) => Err(self.interrupted(backend, signal)),
            None => Ok(()),
        }
    }

    /// Writes a checkpoint of the current state.
    fn checkpoint(&mut self, backend: &mut dyn Backend) -> Result<(), SolverError> {
        let wall = self.wall();
        write_checkpoint(
            &mut self.ck,
            backend,
            &self.st,
            &self.ts,
            self.cfg.tout,
            &self.io.outputs,
            &mut self.io.gauges,
            &self.io.pending,
            wall,
            self.log,
        )
    }

    /// The error that stops a run on `signal`, after the pending output: gauge rows (kept as
    /// .partial: the run is not finished) and a run-log row with the removals so far. A restart
    /// rewrites the logs from the checkpoint, so this row does not reappear in the continued
    /// run's log.
    fn interrupted(&mut self, backend: &mut dyn Backend, signal: &'static str) -> SolverError {
        let row = self.row(backend);
        if let Err(e) = self.io.outputs.log(&row, &self.io.pending) {
            return e;
        }
        self.io.pending.clear();
        if let Err(e) = self.io.gauges.flush() {
            return e;
        }
        self.progress.finish();
        SolverError::Interrupted {
            signal,
            time: self.st.t,
            step: self.st.steps,
            resume: match (&self.ck.last, self.ck.supported) {
                _ if self.settle_left > 0.0 => {
                    "it was still settling before t = 0, so no frame, gauge sample or checkpoint was written: run it again".into()
                }
                (Some(p), true) => format!(
                    "checkpoint {} written; resume with: solver {} --restart",
                    p.display(),
                    self.dir.root.display()
                ),
                _ => format!(
                    "the {} backend writes no checkpoints, so this run cannot be resumed",
                    backend.name()
                ),
            },
        }
    }

    /// Saves what helps to see a blow-up (the last good state, the state after the step) and
    /// returns the error naming it; `Err` where saving failed.
    fn blow_up(
        &mut self,
        backend: &mut dyn Backend,
        b: BlowUpFound,
        dt: f64,
    ) -> Result<SolverError, SolverError> {
        let sc = &mut self.scratch;
        backend.download(Selection::All, &mut sc.diag);
        let have_good = backend.download_last_good(&mut sc.good);
        let last_good = self.dir.root.join("blowup_last_good.vtk");
        let mut saved = String::new();
        let t = self.st.t;
        if have_good {
            self.io
                .outputs
                .inspection_frame(&last_good, &sc.good, t - dt)?;
            let _ = write!(
                saved,
                "\n  the last good state (t = {:.6} s) is in {}",
                t - dt,
                last_good.display()
            );
        }
        self.write_output(backend)?;
        let _ = write!(
            saved,
            "\n  the state after the step is frame {}",
            self.dir.frame(self.io.outputs.frames() - 1).display()
        );
        if let Some(p) = &self.ck.last {
            let _ = write!(saved, "\n  the last checkpoint is {}", p.display());
        }
        self.progress.finish();
        self.io.gauges.finish()?;
        let sc = &self.scratch;
        let who = blowup::fmt_particles(
            &b.suspects,
            have_good.then_some(&sc.good),
            &sc.diag,
            &self.removed,
        );
        Ok(SolverError::BlowUp {
            time: t,
            step: self.st.steps,
            why: format!("{}{who}", b.why),
            saved,
        })
    }

    /// The last frame (unless the last step wrote one), a final checkpoint (so that the run
    /// can be continued to a later tmax) and the summary; `resumed` are the steps and
    /// particle-steps before the checkpoint this run continued from.
    fn finish(
        mut self,
        backend: &mut dyn Backend,
        resumed: (u64, u64),
    ) -> Result<RunSummary, SolverError> {
        if self.st.last_frame_t != self.st.t {
            let to = Instant::now();
            self.write_output(backend)
                .map_err(|e| disk_error(e, self.ck.last.as_deref()))?;
            self.st.last_frame_t = self.st.t;
            self.output_time += to.elapsed();
        }
        self.progress.finish();
        let to = Instant::now();
        self.checkpoint(backend)?;
        self.io
            .gauges
            .finish()
            .map_err(|e| disk_error(e, self.ck.last.as_deref()))?;
        self.output_time += to.elapsed();
        Ok(RunSummary {
            steps: self.st.steps,
            time: self.st.t,
            wall: self.start.elapsed(),
            particle_steps: self.st.particle_steps,
            resumed_steps: resumed.0,
            resumed_particle_steps: resumed.1,
            particles: backend.total_count(),
            fluid: backend.fluid_count(),
            removed: self.st.removed,
            dt_floored: self.ts.floored,
            frames: self.io.outputs.frames(),
            phases: backend.phase_times(),
            output: self.output_time,
        })
    }
}
