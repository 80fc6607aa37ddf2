//! The benchmark: a fixed number of steps of a case from its initial state, no output during
//! the steps, then one frame written to a temporary directory to time the output. Prints
//! particle-steps per second, wall seconds per simulated second and the time by phase.

use crate::motion::Paddle;
use crate::step::backend::{Backend, HostParticles, Selection};
use crate::step::params::SimParams;
use crate::timestep::TimeStep;
use crate::SolverError;
use flume_core::ResolvedCase;
use std::time::{Duration, Instant};

/// What a benchmark measured.
#[derive(Debug, Clone, PartialEq)]
pub struct BenchReport {
    /// Case name.
    pub case: String,
    /// Backend name.
    pub backend: &'static str,
    /// Worker threads.
    pub threads: usize,
    /// Particles (fluid and boundary) at the start.
    pub particles: usize,
    /// Fluid particles at the start.
    pub fluid: usize,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time covered [s].
    pub sim_time: f64,
    /// Wall time of the steps.
    pub wall: Duration,
    /// Sum over steps of the particles stepped.
    pub particle_steps: u64,
    /// Neighbour lists, interaction, integration [s].
    pub phases: [f64; 3],
    /// Writing one frame [s].
    pub frame_write: f64,
}

impl BenchReport {
    /// Particle-steps per second.
    pub fn rate(&self) -> f64 {
        self.particle_steps as f64 / self.wall.as_secs_f64().max(1e-12)
    }

    /// The report, several lines.
    pub fn text(&self) -> String {
        let w = self.wall.as_secs_f64();
        let pct = |x: f64| 100.0 * x / w.max(1e-12);
        let other = w - self.phases.iter().sum::<f64>();
        format!(
            "bench: case {} on {} with {} threads: {} particles ({} fluid)\n\
             bench: {} steps, {:.5} s simulated, {:.3} s wall\n\
             bench: {:.3e} particle-steps/s, {:.1} wall s per simulated s, {:.2} ms per step\n\
             bench: neighbour lists {:.3} s ({:.0} %), interaction {:.3} s ({:.0} %), integration {:.3} s ({:.0} %), other {:.3} s ({:.0} %)\n\
             bench: output: one frame in {:.3} s",
            self.case,
            self.backend,
            self.threads,
            self.particles,
            self.fluid,
            self.steps,
            self.sim_time,
            w,
            self.rate(),
            w / self.sim_time.max(1e-12),
            1e3 * w / self.steps.max(1) as f64,
            self.phases[0],
            pct(self.phases[0]),
            self.phases[1],
            pct(self.phases[1]),
            self.phases[2],
            pct(self.phases[2]),
            other,
            pct(other),
            self.frame_write
        )
    }
}

/// Runs `steps` steps of `backend` (freshly uploaded from `case`).
pub fn bench(
    backend: &mut dyn Backend,
    case: &ResolvedCase,
    params: &SimParams,
    steps: u64,
    case_dir: &std::path::Path,
) -> Result<BenchReport, SolverError> {
    let paddle = Paddle::from_case(case, case_dir)?;
    let mut ts = TimeStep::for_run(params);
    let particles = backend.total_count();
    let fluid = backend.fluid_count();
    let p0 = backend.phase_times();
    let start = Instant::now();
    let mut t = 0.0;
    let mut particle_steps = 0;
    for k in 0..steps {
        let dt = ts.dt;
        particle_steps += backend.total_count() as u64;
        let st = backend.step(dt, &paddle.step(t, dt));
        t += dt;
        ts.update(&st);
        if st.blow_up {
            return Err(SolverError::BlowUp {
                time: t,
                step: k + 1,
                why: "during the benchmark".into(),
                saved: String::new(),
            });
        }
    }
    let wall = start.elapsed();
    let p1 = backend.phase_times();
    let tmp = tempfile::tempdir().map_err(|e| SolverError::io(&std::env::temp_dir(), e))?;
    let t0 = Instant::now();
    let mut host = HostParticles::default();
    backend.download(Selection::All, &mut host);
    let opts = flume_core::vtk::FrameOptions {
        arrays: case.run.output_arrays.clone(),
        f64_points: false,
    };
    flume_core::vtk::write_frame(
        &tmp.path().join("bench.vtk"),
        &host.set,
        &host.press,
        t,
        &opts,
    )?;
    let frame_write = t0.elapsed().as_secs_f64();
    Ok(BenchReport {
        case: case.name.clone(),
        backend: backend.name(),
        threads: rayon::current_num_threads(),
        particles,
        fluid,
        steps,
        sim_time: t,
        wall,
        particle_steps,
        phases: [
            (p1.neighbours - p0.neighbours).as_secs_f64(),
            (p1.interaction - p0.interaction).as_secs_f64(),
            (p1.integration - p0.integration).as_secs_f64(),
        ],
        frame_write,
    })
}
