//! The step loop and the output schedule, backend-agnostic: time in f64 on the host, the
//! paddle's law evaluated here, dt chosen by [`crate::timestep`], frames at every `tout`
//! (at the first step with t >= k tout, recording the actual time), gauges at their own
//! interval, progress on a terminal or as plain log lines.

use crate::console::RunLog;
use crate::gauges::{Gauges, SamplerParams};
use crate::motion::Paddle;
use crate::output::{LogRow, Outputs};
use crate::step::backend::{Backend, HostParticles, PhaseTimes, Removed, Selection};
use crate::step::params::SimParams;
use crate::timestep::{DtParams, TimeStep};
use crate::SolverError;
use flume_core::layout::CaseDir;
use flume_core::ResolvedCase;
use indicatif::{ProgressBar, ProgressStyle};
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

struct Progress<'a> {
    mode: ProgressMode,
    bar: Option<ProgressBar>,
    last: Instant,
    tmax: f64,
    /// Simulated time this run started from (0, or the checkpoint's).
    t_start: f64,
    tick: u32,
    log: &'a RunLog,
}

/// How often a progress line goes to the log (and to stderr without a terminal bar).
const PROGRESS_EVERY: Duration = Duration::from_secs(10);

impl<'a> Progress<'a> {
    fn new(mode: ProgressMode, tmax: f64, t_start: f64, log: &'a RunLog) -> Self {
        let bar = (mode == ProgressMode::Bar).then(|| {
            let b = ProgressBar::new((tmax * 1000.0).ceil() as u64);
            b.set_style(
                ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {msg} ETA {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
            );
            b
        });
        Self {
            mode,
            bar,
            last: Instant::now(),
            tmax,
            t_start,
            tick: 0,
            log,
        }
    }

    /// `wall` is this run's wall time so far.
    fn update(
        &mut self,
        t: f64,
        steps: u64,
        dt: f64,
        particles: usize,
        removed: usize,
        wall: Duration,
    ) {
        if let (ProgressMode::Bar, Some(b)) = (self.mode, &self.bar) {
            self.tick += 1;
            if self.tick >= 20 {
                self.tick = 0;
                b.set_position((t * 1000.0) as u64);
                b.set_message(format!(
                    "t {t:.3}/{} s, step {steps}, {particles} particles, {removed} removed",
                    self.tmax
                ));
            }
        }
        let every = match self.mode {
            ProgressMode::Plain(every) => every,
            _ => PROGRESS_EVERY,
        };
        if self.last.elapsed() < every {
            return;
        }
        self.last = Instant::now();
        let w = wall.as_secs_f64();
        let done = t - self.t_start;
        let eta = if done > 0.0 {
            crate::console::human_duration(w / done * (self.tmax - t).max(0.0))
        } else {
            "unknown".into()
        };
        let line = format!(
            "t = {t:.4} / {} s ({:.0} %), step {steps}, dt {dt:.3e} s, {particles} particles, {removed} removed, wall {}, ETA {eta}",
            self.tmax,
            100.0 * t / self.tmax,
            crate::console::human_duration(w)
        );
        match self.mode {
            ProgressMode::Plain(_) => self.log.info(&line),
            _ => self.log.record(&line),
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// The step loop's state that a checkpoint carries (besides the particles and the outputs).
#[derive(Debug, Clone, Copy)]
struct LoopState {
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

/// Where checkpoints go and what they are stamped with.
struct Checkpointing {
    dir: std::path::PathBuf,
    stamp: CaseStamp,
    /// False once the backend said it cannot export its state.
    supported: bool,
    last: Option<std::path::PathBuf>,
    last_steps: Option<u64>,
    last_wall: Instant,
}

#[allow(clippy::too_many_arguments)]
fn write_checkpoint(
    ck: &mut Checkpointing,
    backend: &mut dyn Backend,
    st: &LoopState,
    ts: &TimeStep,
    tout: f64,
    outputs: &Outputs,
    gauges: &mut Gauges,
    pending: &[(f64, Removed)],
    wall: f64,
    log: &RunLog,
) -> Result<(), SolverError> {
    ck.last_wall = Instant::now();
    if !ck.supported || ck.last_steps == Some(st.steps) {
        return Ok(());
    }
    let state = match backend.export_state() {
        Ok(s) => s,
        Err(why) => {
            ck.supported = false;
            log.warn(&format!("{why}; this run writes no checkpoints"));
            return Ok(());
        }
    };
    let gauge_len = gauges.lengths()?;
    let (series, run_log, removed_log) = outputs.snapshot();
    let c = Checkpoint {
        stamp: ck.stamp,
        time: st.t,
        steps: st.steps,
        dt: ts.dt,
        dt_floored: ts.floored,
        dt_floor_run: st.floor_run,
        particle_steps: st.particle_steps,
        removed: st.removed as u64,
        fluid_initial: st.fluid_initial as u64,
        tout,
        next_out: st.next_out,
        last_frame_t: st.last_frame_t,
        next_checkpoint_t: st.next_ckpt_t,
        gauge_next: gauges.next_sample(),
        gauge_len,
        wall,
        series,
        run_log,
        removed_log,
        pending: pending.to_vec(),
        state,
    };
    let path = checkpoint::write(&ck.dir, &c).map_err(|e| {
        let target = ck.dir.join(checkpoint::file_name(st.steps));
        disk_error(SolverError::io(&target, e), ck.last.as_deref())
    })?;
    ck.last = Some(path);
    ck.last_steps = Some(st.steps);
    Ok(())
}

/// Whether `e` is a full disk (or quota).
pub fn is_disk_full(e: &SolverError) -> bool {
    let io = match e {
        SolverError::Io { source, .. } => Some(source),
        SolverError::Frame(flume_core::vtk::VtkError::Io { source, .. }) => Some(source),
        _ => None,
    };
    io.is_some_and(|s| {
        matches!(
            s.kind(),
            std::io::ErrorKind::StorageFull | std::io::ErrorKind::QuotaExceeded
        ) || s.raw_os_error() == Some(28)
    })
}

/// Turns a full-disk error into [`SolverError::DiskFull`] naming the checkpoint kept.
fn disk_error(e: SolverError, kept: Option<&std::path::Path>) -> SolverError {
    if is_disk_full(&e) {
        SolverError::DiskFull {
            what: e.to_string(),
            kept: match kept {
                Some(p) => format!(
                    "the last checkpoint, {}, is intact: free some space and run `solver {} --restart`",
                    p.display(),
                    p.parent()
                        .and_then(|d| d.parent())
                        .map(|d| d.display().to_string())
                        .unwrap_or_default()
                ),
                None => "no checkpoint was written yet: free some space and run again".into(),
            },
        }
    } else {
        e
    }
}

/// A blow-up found after a step.
struct BlowUpFound {
    why: String,
    /// Particles to name, with the quantity.
    suspects: Vec<(u32, &'static str)>,
}

fn fmt_particles(
    suspects: &[(u32, &'static str)],
    good: Option<&HostParticles>,
    now: &HostParticles,
    removed: &[Removed],
) -> String {
    let mut out = String::new();
    let total = suspects.len();
    for (id, what) in suspects.iter().take(8) {
        let find = |h: &HostParticles| {
            h.set
                .id
                .iter()
                .position(|x| x == id)
                .map(|i| (h.set.pos[i], Some(h.set.vel[i]), h.set.rho[i] as f64))
        };
        let at = good.and_then(find);
        let cur = find(now).or_else(|| {
            removed
                .iter()
                .find(|r| r.id == *id)
                .map(|r| (r.pos, None, r.rho))
        });
        let _ = write!(out, "\n  particle {id}: {what}");
        if let Some((p, v, r)) = cur {
            let v = v
                .map(|v| format!(", v = ({:.3e}, {:.3e}) m/s", v[0], v[1]))
                .unwrap_or_default();
            let _ = write!(
                out,
                " (now x = {:.4}, z = {:.4} m{v}, rho = {:.3} kg/m^3)",
                p[0], p[1], r
            );
        }
        if let Some((p, v, r)) = at {
            let v = v.unwrap_or([f32::NAN; 2]);
            let _ = write!(
                out,
                "; at the step's start x = {:.4}, z = {:.4} m, |v| = {:.3e} m/s, rho = {:.3} kg/m^3",
                p[0],
                p[1],
                (v[0] as f64).hypot(v[1] as f64),
                r
            );
        }
    }
    if total > 8 {
        let _ = write!(out, "\n  ... and {} more", total - 8);
    }
    out
}

use crate::checkpoint::{self, CaseStamp, Checkpoint};
use std::fmt::Write as _;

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
    let paddle = Paddle::new(case.paddle.map(|p| p.law));
    let mut ts = TimeStep::new(
        DtParams {
            h: params.h,
            c0: params.c0,
            cfl: params.cfl,
            dt_min: params.dt_min,
        },
        params.dt_initial,
    );
    let sp = SamplerParams {
        mass: params.mass,
        h: params.h,
        dp: params.dp,
    };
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
    let (mut outputs, mut gauges, mut st, mut pending) = match resume {
        None => {
            checkpoint::clear(&ck.dir).map_err(|e| SolverError::io(&ck.dir, e))?;
            let outputs = Outputs::new(
                dir,
                case.run.output_types,
                &case.run.output_arrays,
                &case.run.csv,
            )?;
            let gauges = Gauges::new(
                dir,
                &case.gauges,
                sp,
                &params.domain,
                case.still_water_level,
                &case.run.csv,
            )?;
            let st = LoopState {
                t: 0.0,
                steps: 0,
                particle_steps: 0,
                removed: 0,
                fluid_initial: backend.fluid_count(),
                next_out: cfg.tout,
                last_frame_t: 0.0,
                next_ckpt_t: if cfg.checkpoint_every > 0.0 {
                    cfg.checkpoint_every
                } else {
                    f64::INFINITY
                },
                floor_run: 0,
                wall_base: 0.0,
            };
            (outputs, gauges, st, Vec::new())
        }
        Some(c) => {
            let outputs = Outputs::resume(
                dir,
                case.run.output_types,
                &case.run.output_arrays,
                c.series.clone(),
                c.run_log.clone(),
                c.removed_log.clone(),
                &case.run.csv,
            )?;
            let gauges = Gauges::resume(
                dir,
                &case.gauges,
                sp,
                &params.domain,
                case.still_water_level,
                c.gauge_len,
                c.gauge_next,
                &case.run.csv,
            )?;
            ts.dt = c.dt;
            ts.floored = c.dt_floored;
            // A changed tout takes effect from the next frame on.
            let next_out = if c.tout == cfg.tout {
                c.next_out
            } else {
                let eps = 1e-9 * cfg.tout;
                ((c.time + eps) / cfg.tout).floor() * cfg.tout + cfg.tout
            };
            let st = LoopState {
                t: c.time,
                steps: c.steps,
                particle_steps: c.particle_steps,
                removed: c.removed as usize,
                fluid_initial: c.fluid_initial as usize,
                next_out,
                last_frame_t: c.last_frame_t,
                next_ckpt_t: if cfg.checkpoint_every > 0.0 {
                    c.next_checkpoint_t
                        .min(((c.time / cfg.checkpoint_every).floor() + 1.0) * cfg.checkpoint_every)
                } else {
                    f64::INFINITY
                },
                floor_run: c.dt_floor_run,
                wall_base: c.wall,
            };
            ck.last_steps = Some(c.steps);
            (outputs, gauges, st, c.pending.clone())
        }
    };
    let mut host = HostParticles::default();
    let mut good = HostParticles::default();
    let mut diag = HostParticles::default();
    let mut fluid = HostParticles::default();
    let mut removed_buf: Vec<Removed> = Vec::new();
    let mut bad_ids: Vec<u32> = Vec::new();
    let resumed = resume.map_or((0, 0), |c| (c.steps, c.particle_steps));
    let mut progress = Progress::new(cfg.progress, cfg.tmax, resume.map_or(0.0, |c| c.time), log);
    let mut output_time = Duration::ZERO;
    let eps = 1e-9 * cfg.tout;
    let wall = |st: &LoopState| st.wall_base + start.elapsed().as_secs_f64();
    crate::signals::install();

    backend.take_removed(&mut removed_buf);
    st.removed += removed_buf.len();
    pending.extend(removed_buf.drain(..).map(|r| (st.t, r)));

    // One output: frame, log row, gauge flush.
    let mut write_output = |backend: &mut dyn Backend,
                            outputs: &mut Outputs,
                            gauges: &mut Gauges,
                            pending: &mut Vec<(f64, Removed)>,
                            t: f64,
                            row: LogRow|
     -> Result<(), SolverError> {
        backend.download(Selection::All, &mut host);
        outputs.frame(&host, t)?;
        outputs.log(&row, pending)?;
        pending.clear();
        gauges.flush()
    };
    let row = |st: &LoopState, ts: &TimeStep, backend: &dyn Backend| LogRow {
        time: st.t,
        dt: ts.dt,
        steps: st.steps,
        fluid: backend.fluid_count(),
        removed: st.removed,
        dt_floored: ts.floored,
        wall: wall(st),
    };

    if resume.is_none() {
        let t0 = Instant::now();
        if gauges.due(0.0) {
            backend.download(Selection::Fluid, &mut fluid);
            gauges.sample(0.0, &fluid)?;
        }
        let r = row(&st, &ts, backend);
        write_output(backend, &mut outputs, &mut gauges, &mut pending, 0.0, r)
            .map_err(|e| disk_error(e, None))?;
        output_time += t0.elapsed();
    }

    let end = cfg.tmax * (1.0 - 1e-12);
    while st.t < end {
        let dt = ts.dt;
        let fluid_before = backend.fluid_count();
        st.particle_steps += backend.total_count() as u64;
        let step = backend.step(dt, &paddle.step(st.t, dt));
        st.t += dt;
        st.steps += 1;
        removed_buf.clear();
        if step.removed > 0 {
            backend.take_removed(&mut removed_buf);
            st.removed += removed_buf.len();
            pending.extend(removed_buf.iter().map(|r| (st.t, *r)));
        }
        let floored_before = ts.floored;
        ts.update(&step);
        st.floor_run = if ts.floored > floored_before {
            st.floor_run + 1
        } else {
            0
        };
        let to = Instant::now();

        // Blow-up diagnosis.
        let lim = &cfg.blowup;
        let mut found: Option<BlowUpFound> = None;
        if step.blow_up {
            bad_ids.clear();
            backend.download(Selection::All, &mut diag);
            let mut suspects: Vec<(u32, &'static str)> = Vec::new();
            for i in 0..diag.set.len() {
                let s = &diag.set;
                let what = if !(s.pos[i][0].is_finite() && s.pos[i][1].is_finite()) {
                    "position not finite"
                } else if !(s.vel[i][0].is_finite() && s.vel[i][1].is_finite()) {
                    "velocity not finite"
                } else if !s.rho[i].is_finite() {
                    "density not finite"
                } else {
                    continue;
                };
                suspects.push((s.id[i], what));
            }
            for r in &removed_buf {
                if !(r.pos[0].is_finite() && r.pos[1].is_finite() && r.rho.is_finite()) {
                    suspects.push((r.id, "position or density not finite (removed)"));
                }
            }
            backend.nonfinite_rates(&mut bad_ids);
            for &id in &bad_ids {
                if !suspects.iter().any(|s| s.0 == id) {
                    suspects.push((id, "acceleration or density rate not finite"));
                }
            }
            // Where it started: the NaN spreads from a particle that was extreme at the step's
            // start (or was removed in this step), so name those too, ahead of the rest.
            let n_bad = suspects.len();
            suspects.truncate(3);
            for r in removed_buf.iter().take(3) {
                if !suspects.iter().any(|s| s.0 == r.id) {
                    suspects.push((r.id, r.reason.as_str()));
                }
            }
            if backend.download_last_good(&mut good) {
                let s = &good.set;
                let speed = |i: usize| (s.vel[i][0] as f64).hypot(s.vel[i][1] as f64);
                if let Some(i) = (0..s.len()).max_by(|&a, &b| speed(a).total_cmp(&speed(b))) {
                    if !suspects.iter().any(|x| x.0 == s.id[i]) {
                        suspects.push((s.id[i], "the fastest particle at the step's start"));
                    }
                }
            }
            found = Some(BlowUpFound {
                why: if backend.fluid_count() == 0 {
                    "no fluid particle is left".into()
                } else {
                    format!(
                        "NaN or infinite values in the forces or the state of {n_bad} particles"
                    )
                },
                suspects,
            });
        } else if lim.removed_step > 0.0
            && removed_buf.len() >= MIN_MASS_REMOVAL
            && removed_buf.len() as f64 > lim.removed_step * fluid_before as f64
        {
            let dens = removed_buf
                .iter()
                .filter(|r| r.reason == crate::step::backend::RemovalReason::Density)
                .count();
            found = Some(BlowUpFound {
                why: format!(
                    "{} fluid particles removed in one step ({} with density outside [{}, {}] kg/m^3, {} out of the domain), more than run.blowup_removed_step = {} of the fluid",
                    removed_buf.len(),
                    dens,
                    params.rho_min,
                    params.rho_max,
                    removed_buf.len() - dens,
                    lim.removed_step
                ),
                suspects: removed_buf
                    .iter()
                    .map(|r| (r.id, r.reason.as_str()))
                    .collect(),
            });
        } else if lim.removed_total > 0.0
            && st.removed as f64 > lim.removed_total * st.fluid_initial.max(1) as f64
        {
            found = Some(BlowUpFound {
                why: format!(
                    "{} of {} fluid particles have escaped or been removed, more than run.blowup_removed_total = {} (see {})",
                    st.removed,
                    st.fluid_initial,
                    lim.removed_total,
                    dir.removed_log().display()
                ),
                suspects: removed_buf
                    .iter()
                    .map(|r| (r.id, r.reason.as_str()))
                    .collect(),
            });
        } else if lim.dt_floor_steps > 0 && st.floor_run >= lim.dt_floor_steps {
            backend.download(Selection::Fluid, &mut fluid);
            let s = &fluid.set;
            let mut fast: Vec<usize> = (0..s.len()).collect();
            let speed = |i: usize| (s.vel[i][0] as f64).hypot(s.vel[i][1] as f64);
            fast.sort_by(|&a, &b| speed(b).total_cmp(&speed(a)));
            found = Some(BlowUpFound {
                why: format!(
                    "dt has been at the floor dt_min = {:.3e} s for {} consecutive steps (run.blowup_dt_floor_steps); the fastest fluid particles are named",
                    params.dt_min, st.floor_run
                ),
                suspects: fast
                    .into_iter()
                    .take(5)
                    .map(|i| (s.id[i], "fastest"))
                    .collect(),
            });
        }
        if let Some(b) = found {
            backend.download(Selection::All, &mut diag);
            let have_good = backend.download_last_good(&mut good);
            let last_good = dir.root.join("blowup_last_good.vtk");
            let mut saved = String::new();
            if have_good {
                outputs.inspection_frame(&last_good, &good, st.t - dt)?;
                let _ = write!(
                    saved,
                    "\n  the last good state (t = {:.6} s) is in {}",
                    st.t - dt,
                    last_good.display()
                );
            }
            let r = row(&st, &ts, backend);
            write_output(backend, &mut outputs, &mut gauges, &mut pending, st.t, r)?;
            let _ = write!(
                saved,
                "\n  the state after the step is frame {}",
                dir.frame(outputs.frames() - 1).display()
            );
            if let Some(p) = &ck.last {
                let _ = write!(saved, "\n  the last checkpoint is {}", p.display());
            }
            progress.finish();
            gauges.finish()?;
            let who = fmt_particles(&b.suspects, have_good.then_some(&good), &diag, &removed_buf);
            return Err(SolverError::BlowUp {
                time: st.t,
                step: st.steps,
                why: format!("{}{who}", b.why),
                saved,
            });
        }

        if gauges.due(st.t) {
            backend.download(Selection::Fluid, &mut fluid);
            gauges
                .sample(st.t, &fluid)
                .map_err(|e| disk_error(e, ck.last.as_deref()))?;
        }
        if st.t >= st.next_out - eps {
            let r = row(&st, &ts, backend);
            write_output(backend, &mut outputs, &mut gauges, &mut pending, st.t, r)
                .map_err(|e| disk_error(e, ck.last.as_deref()))?;
            st.last_frame_t = st.t;
            st.next_out = ((st.t + eps) / cfg.tout).floor() * cfg.tout + cfg.tout;
        }
        let by_wall = cfg.checkpoint_wall > 0.0
            && ck.last_wall.elapsed().as_secs_f64() >= cfg.checkpoint_wall;
        let by_sim = st.t >= st.next_ckpt_t;
        if by_sim {
            st.next_ckpt_t = ((st.t / cfg.checkpoint_every).floor() + 1.0) * cfg.checkpoint_every;
        }
        // One checkpoint per step at most: periodic, or on a signal (then the run stops).
        let signal = crate::signals::requested();
        if by_wall || by_sim || signal.is_some() {
            write_checkpoint(
                &mut ck,
                backend,
                &st,
                &ts,
                cfg.tout,
                &outputs,
                &mut gauges,
                &pending,
                wall(&st),
                log,
            )?;
        }
        if let Some(signal) = signal {
            // The pending output: gauge rows (kept as .partial: the run is not finished) and a
            // run-log row with the removals so far. A restart rewrites the logs from the
            // checkpoint, so this row does not reappear in the continued run's log.
            let r = row(&st, &ts, backend);
            outputs.log(&r, &pending)?;
            pending.clear();
            gauges.flush()?;
            progress.finish();
            return Err(SolverError::Interrupted {
                signal,
                time: st.t,
                step: st.steps,
                resume: match (&ck.last, ck.supported) {
                    (Some(p), true) => format!(
                        "checkpoint {} written; resume with: solver {} --restart",
                        p.display(),
                        dir.root.display()
                    ),
                    _ => format!(
                        "the {} backend writes no checkpoints, so this run cannot be resumed",
                        backend.name()
                    ),
                },
            });
        }
        output_time += to.elapsed();
        progress.update(
            st.t,
            st.steps,
            ts.dt,
            backend.total_count(),
            st.removed,
            start.elapsed(),
        );
    }
    if st.last_frame_t != st.t {
        let to = Instant::now();
        let r = row(&st, &ts, backend);
        write_output(backend, &mut outputs, &mut gauges, &mut pending, st.t, r)
            .map_err(|e| disk_error(e, ck.last.as_deref()))?;
        st.last_frame_t = st.t;
        output_time += to.elapsed();
    }
    progress.finish();
    let to = Instant::now();
    // A final checkpoint, so that the run can be continued to a later tmax.
    write_checkpoint(
        &mut ck,
        backend,
        &st,
        &ts,
        cfg.tout,
        &outputs,
        &mut gauges,
        &pending,
        wall(&st),
        log,
    )?;
    gauges
        .finish()
        .map_err(|e| disk_error(e, ck.last.as_deref()))?;
    output_time += to.elapsed();
    Ok(RunSummary {
        steps: st.steps,
        time: st.t,
        wall: start.elapsed(),
        particle_steps: st.particle_steps,
        resumed_steps: resumed.0,
        resumed_particle_steps: resumed.1,
        particles: backend.total_count(),
        fluid: backend.fluid_count(),
        removed: st.removed,
        dt_floored: ts.floored,
        frames: outputs.frames(),
        phases: backend.phase_times(),
        output: output_time,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A full disk (ENOSPC) on a frame or a checkpoint becomes one message that names the
    /// failed file and the intact checkpoint and says how to continue; other errors pass through.
    #[test]
    fn full_disk_names_the_checkpoint_kept() {
        let full = || {
            SolverError::io(
                std::path::Path::new("/c/frames/part_0007.vtk"),
                std::io::Error::from_raw_os_error(28),
            )
        };
        let kept = std::path::Path::new("/c/checkpoints/ckpt_000000001000.bin");
        let e = disk_error(full(), Some(kept)).to_string();
        assert!(
            e.starts_with("the disk is full: /c/frames/part_0007.vtk"),
            "{e}"
        );
        assert!(
            e.contains("ckpt_000000001000.bin, is intact") && e.contains("solver /c --restart"),
            "{e}"
        );
        let e = disk_error(full(), None).to_string();
        assert!(e.contains("no checkpoint was written yet"), "{e}");
        let other = SolverError::io(
            std::path::Path::new("/x"),
            std::io::Error::from(std::io::ErrorKind::PermissionDenied),
        );
        assert!(!is_disk_full(&other));
        assert!(matches!(
            disk_error(other, Some(kept)),
            SolverError::Io { .. }
        ));
    }
}
