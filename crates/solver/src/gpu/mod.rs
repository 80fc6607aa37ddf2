//! The GPU backend: the CPU backend's WCSPH ([`crate::cpu`]) in wgpu compute shaders, one WGSL
//! file per pass in `shaders/` and one module here per pass owning its layout and dispatch.
//!
//! All state stays on the device between steps. One step is, as on the CPU:
//! sort (cell index with atomic counts, prefix scan, scatter), mDBC (`boundary: mdbc` only),
//! interaction, predictor, paddle; sort, mDBC, interaction, corrector, paddle, removal; then one
//! small read of the step's maxima (48 bytes: the next dt, the blow-up flag and the removal
//! count) and, only when particles were removed, of their records.
//!
//! Precision: single precision arithmetic, but positions are an integer cell plus an f32 offset
//! inside it (resolution ~1e-8 m anywhere in the flume; plain f32 absolute positions round away
//! the slow motion near the bed), and densities are stored as rho - rho0 in f32 (resolution
//! ~1e-7 kg/m^3 instead of 6e-5). Time and the paddle law stay in f64 on the host.
//!
//! Between steps the particles live in buffer A; the first sort moves them to B (predictor
//! there), the second back to A (corrector there), so every bind group is built once.

mod floating;
mod setup;
mod state;

#[cfg(test)]
pub(crate) mod tests;

#[cfg(test)]
mod restart_tests;

pub use crate::device::{auto_choice, bench_guard, probe_adapter, AdapterSummary, Gpu, GpuError};

use crate::device::layout::{self as types, Particle, Record, StepUniform};
use crate::device::{compute_pass, StagedPass};
use crate::equations::floating::RigidBody;
use crate::equations::{integration, mdbc, neighbours};
use crate::motion::{PaddleKinematics, PaddleState};
use crate::step::backend::{
    Backend, HostParticles, Load, LoadBody, PhaseTimes, RemovalReason, Removed, Selection,
    StageStats, StateError, StepStats,
};
use crate::step::input::check_normals;
use crate::step::{Grid, SimParams};
use flume_core::case::BoundaryCondition;
use flume_core::eos::tait_pressure;
use flume_core::particles::{Kind, ParticleSet};
use std::time::{Duration, Instant};

/// The passes with their bind groups, built once (one per equation, see [`crate::equations`]).
#[derive(Debug)]
struct Passes {
    sort: neighbours::gpu::Sort,
    /// With `boundary: mdbc` only.
    mdbc: Option<StagedPass>,
    interaction: StagedPass,
    /// The kernel gradient correction's matrices, with `gradient_correction: kgc` only.
    kgc: Option<StagedPass>,
    integration: integration::gpu::Integration,
}

/// The device buffers.
#[derive(Debug)]
pub(crate) struct Buffers {
    pub(crate) consts: wgpu::Buffer,
    pub(crate) step: wgpu::Buffer,
    pub(crate) parts: [wgpu::Buffer; 2],
    #[allow(dead_code)] // read back by the tests
    pub(crate) starts: wgpu::Buffer,
    #[allow(dead_code)] // read back by the tests
    pub(crate) hot0: wgpu::Buffer,
    #[allow(dead_code)] // read back by the tests
    pub(crate) hot1: wgpu::Buffer,
    #[allow(dead_code)] // read back by the tests
    pub(crate) skey: wgpu::Buffer,
    pub(crate) rates: wgpu::Buffer,
    pub(crate) stats: wgpu::Buffer,
    pub(crate) records: wgpu::Buffer,
    pub(crate) stats_staging: wgpu::Buffer,
    /// The kernel gradient correction's matrices (a placeholder without it).
    pub(crate) kgc: wgpu::Buffer,
    pub(crate) _other: Vec<wgpu::Buffer>,
}

/// Words of the stats buffer: 4 per stage (|a|^2, |v|^2, visc, non-finite) and the removals.
pub(crate) const STATS_WORDS: usize = 12;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Phase {
    Neighbours,
    Interaction,
    Integration,
}

/// The GPU backend.
pub struct GpuBackend {
    gpu: Gpu,
    params: SimParams,
    pub(crate) grid: Grid,
    passes: Passes,
    pub(crate) bufs: Buffers,
    /// Particles in buffer A, removed ones (tagged) included.
    slots: u32,
    /// Particles not removed.
    pub(crate) alive: u32,
    fluid: usize,
    removed: Vec<Removed>,
    times: PhaseTimes,
    phase_timing: bool,
    read: Vec<u8>,
    download_staging: Option<wgpu::Buffer>,
    error: Option<GpuError>,
    read_wait: Duration,
    /// The paddle's velocity at the state's time [m/s] (mDBC's wall velocity before the
    /// predictor, as the CPU backend's).
    paddle_vel: f64,
    /// The paddle's acceleration at the state's time [m/s^2] (mDBC's `clone` form).
    paddle_acc: f64,
    /// The paddle's displacement (a flap's angle) at the state's time (mDBC rotates a flap's
    /// normals by it).
    paddle_angle: f64,
    /// The settling's relaxation rate [1/s] (docs/physics.md §5.4; 0 outside the settling).
    settle_rate: f64,
    /// The loads pass, built at the first gauge sample of a case with bodies.
    loads: Option<crate::equations::loads::gpu::Loads>,
    /// The floating bodies (docs/physics.md §6.7), where the case has them.
    floating: Option<crate::equations::floating::gpu::Floating>,
    /// The hot buffers and buffer A's order hold an interaction pass's inputs.
    prepared: bool,
}

impl std::fmt::Debug for GpuBackend {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GpuBackend")
            .field("adapter", &self.gpu.adapter)
            .field("alive", &self.alive)
            .finish()
    }
}

impl GpuBackend {
    /// Opens the adapter (see [`Gpu::new`]) and uploads `set` as [`crate::cpu::CpuBackend::new`]
    /// does: moving particles at `rest + paddle.displacement` with the paddle's velocity, fixed
    /// ones at rest, fluid particles already outside the domain or the density bounds removed
    /// (and recorded). `boundary: mdbc` needs the normals: [`GpuBackend::with_normals`].
    pub fn new(
        set: &ParticleSet,
        params: SimParams,
        paddle: PaddleKinematics,
    ) -> Result<Self, GpuError> {
        setup::validate(set)?;
        Self::with_gpu(Gpu::new()?, set, params, paddle)
    }

    /// As [`GpuBackend::new`], with the boundary normals of `set` (gencase's `Normal` array,
    /// in `set`'s order), which `boundary: mdbc` needs (as
    /// [`crate::cpu::CpuBackend::with_normals`]).
    pub fn with_normals(
        set: &ParticleSet,
        normals: Option<&[[f32; 2]]>,
        params: SimParams,
        paddle: PaddleKinematics,
    ) -> Result<Self, GpuError> {
        Self::build(Gpu::new, set, normals, params, paddle)
    }

    /// As [`GpuBackend::new`] on an already open device.
    pub fn with_gpu(
        gpu: Gpu,
        set: &ParticleSet,
        params: SimParams,
        paddle: PaddleKinematics,
    ) -> Result<Self, GpuError> {
        Self::with_gpu_normals(gpu, set, None, params, paddle)
    }

    /// As [`GpuBackend::with_normals`] on an already open device.
    pub fn with_gpu_normals(
        gpu: Gpu,
        set: &ParticleSet,
        normals: Option<&[[f32; 2]]>,
        params: SimParams,
        paddle: PaddleKinematics,
    ) -> Result<Self, GpuError> {
        Self::build(|| Ok(gpu), set, normals, params, paddle)
    }

    /// Checks the particles and normals, then opens the device with `open` (so bad input is
    /// reported before a missing device) and builds the backend on it.
    fn build(
        open: impl FnOnce() -> Result<Gpu, GpuError>,
        set: &ParticleSet,
        normals: Option<&[[f32; 2]]>,
        params: SimParams,
        paddle: PaddleKinematics,
    ) -> Result<Self, GpuError> {
        setup::validate(set)?;
        check_normals(set, normals, params.boundary)?;
        let gpu = open()?;
        let grid = Grid::new(&params);
        let n = set.len();
        let up = setup::upload(set, &params, &grid, &paddle);
        let nb = 2 * grid.ncell() + 2;
        setup::check_sizes(&gpu, n, nb)?;

        let dev = gpu.device.clone();
        let oom = dev.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let val = dev.push_error_scope(wgpu::ErrorFilter::Validation);
        // mDBC's interface vectors by id (checked present above)
        let normals = match (params.boundary, normals) {
            (BoundaryCondition::Mdbc, Some(nv)) => Some(mdbc::gpu::normals_by_id(&set.id, nv)),
            _ => None,
        };
        let (bufs, passes) = setup::build(&gpu, &params, &grid, &up.host, normals.as_deref(), nb);
        if let Some(e) = pollster::block_on(val.pop()) {
            return Err(GpuError::Resources(e.to_string()));
        }
        if let Some(e) = pollster::block_on(oom.pop()) {
            return Err(GpuError::Resources(e.to_string()));
        }
        Ok(Self {
            gpu,
            params,
            grid,
            passes,
            bufs,
            slots: n as u32,
            alive: up.alive,
            fluid: up.fluid,
            removed: up.removed,
            times: PhaseTimes::default(),
            phase_timing: true,
            read: Vec::new(),
            download_staging: None,
            error: None,
            read_wait: Duration::ZERO,
            paddle_vel: paddle.velocity,
            paddle_acc: paddle.acceleration,
            paddle_angle: paddle.displacement,
            settle_rate: 0.0,
            loads: None,
            floating: None,
            prepared: false,
        })
    }

    /// The adapter, described.
    pub fn adapter(&self) -> &AdapterSummary {
        &self.gpu.adapter
    }

    /// Whether each phase is submitted and waited for separately so that
    /// [`Backend::phase_times`] can separate them (on by default; off for throughput: the phases
    /// then all count as interaction).
    pub fn set_phase_timing(&mut self, on: bool) {
        self.phase_timing = on;
    }

    /// Wall time spent waiting for the per-step read of the maxima (GPU work included).
    pub fn read_wait(&self) -> Duration {
        self.read_wait
    }

    /// The error that ended stepping, if the device was lost or a read failed (the step then
    /// reports a blow-up).
    pub fn error(&self) -> Option<&GpuError> {
        self.error.as_ref()
    }

    pub(crate) fn encoder(&self) -> wgpu::CommandEncoder {
        self.gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("step"),
            })
    }

    pub(crate) fn write_step(&self, dt: f64, paddle: &PaddleState) {
        let flap = self.params.flap_hinge;
        let ((hc, ho), (fc, fo)) = match flap {
            None => (
                self.grid.split(paddle.half.displacement),
                self.grid.split(paddle.full.displacement),
            ),
            Some(_) => (
                (0, paddle.half.displacement as f32),
                (0, paddle.full.displacement as f32),
            ),
        };
        let (hinge_c, hinge_o) = flap.map_or(([0, 0], [0.0, 0.0]), |h| self.grid.to_cell(h));
        let u = StepUniform {
            dt: dt as f32,
            half_dt: (0.5 * dt) as f32,
            n_slots: self.slots,
            n_alive: self.alive,
            half_cell: hc,
            half_off: ho,
            half_vel: paddle.half.velocity as f32,
            start_vel: self.paddle_vel as f32,
            full_cell: fc,
            full_off: fo,
            full_vel: paddle.full.velocity as f32,
            start_acc: self.paddle_acc as f32,
            half_acc: paddle.half.acceleration as f32,
            flap: u32::from(flap.is_some()),
            hinge_cx: hinge_c[0],
            hinge_cz: hinge_c[1],
            hinge_ox: hinge_o[0],
            hinge_oz: hinge_o[1],
            start_off: if flap.is_some() {
                self.paddle_angle as f32
            } else {
                0.0
            },
            settle_rate: self.settle_rate as f32,
            _p7: 0,
            _p8: 0,
            _p9: 0,
            _p10: 0,
        };
        self.gpu
            .queue
            .write_buffer(&self.bufs.step, 0, bytemuck::bytes_of(&u));
    }

    /// Sort for half step `s` (0: from A to B over all slots, 1: from B to A over the alive).
    pub(crate) fn encode_sort(&self, enc: &mut wgpu::CommandEncoder, s: usize) {
        let n = if s == 0 { self.slots } else { self.alive };
        self.passes.sort.encode(&self.gpu, enc, s, n);
    }

    /// mDBC (with `boundary: mdbc`, as the CPU backend's `apply_mdbc`), the kernel gradient
    /// correction's matrices (with `gradient_correction: kgc`; afresh for each half step, as
    /// the sort reorders the particles between them) and the interaction pass for half step
    /// `s`, on the particles the sort just ordered.
    pub(crate) fn encode_interact(&self, enc: &mut wgpu::CommandEncoder, s: usize) {
        let mut p = compute_pass(enc, "interact");
        if let Some(m) = &self.passes.mdbc {
            m.dispatch(&self.gpu, &mut p, s, self.alive);
        }
        if let Some(k) = &self.passes.kgc {
            k.dispatch(&self.gpu, &mut p, s, self.alive);
        }
        self.passes
            .interaction
            .dispatch(&self.gpu, &mut p, s, self.alive);
    }

    /// The predictor and the paddle (first half step, buffer B).
    pub(crate) fn encode_predictor(&self, enc: &mut wgpu::CommandEncoder) {
        self.passes
            .integration
            .encode_predictor(&self.gpu, enc, self.alive);
    }

    /// The corrector, the paddle and the removal (second half step, buffer A); the damping
    /// pass only where the case has a zone or the settling is under way.
    pub(crate) fn encode_corrector(&self, enc: &mut wgpu::CommandEncoder) {
        let damp = self.params.damping.is_some() || self.settle_rate > 0.0;
        self.passes
            .integration
            .encode_corrector(&self.gpu, enc, self.alive, damp);
    }

    fn wait(&self) -> Result<(), GpuError> {
        self.gpu
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map(|_| ())
            .map_err(|e| GpuError::Lost(e.to_string()))
    }

    fn add_time(&mut self, phase: Phase, d: Duration) {
        match phase {
            Phase::Neighbours => self.times.neighbours += d,
            Phase::Interaction => self.times.interaction += d,
            Phase::Integration => self.times.integration += d,
        }
    }

    /// Encodes and submits one step; with `read`, waits for and returns the raw stats.
    fn submit_step(
        &mut self,
        dt: f64,
        paddle: &PaddleState,
        read: bool,
    ) -> Result<Option<[u32; STATS_WORDS]>, GpuError> {
        let t_step = Instant::now();
        self.prepared = true;
        self.write_step(dt, paddle);
        // the state's time becomes t + dt
        self.paddle_vel = paddle.full.velocity;
        self.paddle_acc = paddle.full.acceleration;
        self.paddle_angle = paddle.full.displacement;
        let mut enc = self.encoder();
        enc.clear_buffer(&self.bufs.stats, 0, None);
        type Encode = fn(&GpuBackend, &mut wgpu::CommandEncoder);
        let phases: [(Phase, Encode); 6] = [
            (Phase::Neighbours, |s, e| s.encode_sort(e, 0)),
            (Phase::Interaction, |s, e| s.encode_interact(e, 0)),
            (Phase::Integration, |s, e| s.encode_predictor(e)),
            (Phase::Neighbours, |s, e| s.encode_sort(e, 1)),
            (Phase::Interaction, |s, e| s.encode_interact(e, 1)),
            (Phase::Integration, |s, e| s.encode_corrector(e)),
        ];
        for (k, (phase, f)) in phases.into_iter().enumerate() {
            let t0 = Instant::now();
            f(self, &mut enc);
            if self.floating.is_some() {
                enc = self.floating_phase(k, enc, dt)?;
            }
            if self.phase_timing {
                self.gpu.queue.submit([enc.finish()]);
                self.wait()?;
                self.add_time(phase, t0.elapsed());
                enc = self.encoder();
            }
        }
        let words = STATS_WORDS as u64 * 4;
        if read {
            enc.copy_buffer_to_buffer(&self.bufs.stats, 0, &self.bufs.stats_staging, 0, words);
        }
        self.gpu.queue.submit([enc.finish()]);
        let out = if read {
            let t0 = Instant::now();
            let mut buf = std::mem::take(&mut self.read);
            let r = self
                .gpu
                .read_mapped(&self.bufs.stats_staging, words, &mut buf);
            let mut s = [0u32; STATS_WORDS];
            if r.is_ok() {
                for (k, w) in s.iter_mut().enumerate() {
                    *w = u32::from_le_bytes([
                        buf[4 * k],
                        buf[4 * k + 1],
                        buf[4 * k + 2],
                        buf[4 * k + 3],
                    ]);
                }
            }
            self.read = buf;
            self.read_wait += t0.elapsed();
            r?;
            Some(s)
        } else {
            None
        };
        if !self.phase_timing {
            self.times.interaction += t_step.elapsed();
        }
        Ok(out)
    }

    /// Takes the step's raw stats into the bookkeeping and the reported maxima.
    fn finish_step(&mut self, s: &[u32; STATS_WORDS]) -> Result<StepStats, GpuError> {
        let f = |b: u32| f32::from_bits(b) as f64;
        let stage = |k: usize| StageStats {
            ace_max: f(s[k]).sqrt(),
            vel_max: f(s[k + 1]).sqrt(),
            visc_max: f(s[k + 2]),
        };
        let (pre, cor) = (stage(0), stage(4));
        // The first sort dropped the particles removed last step.
        self.slots = self.alive;
        let n_removed = s[8].min(self.alive);
        if n_removed > 0 {
            self.read_records(n_removed)?;
            self.alive -= n_removed;
            self.fluid = self.fluid.saturating_sub(n_removed as usize);
        }
        let nan = [pre, cor]
            .iter()
            .any(|st| st.ace_max.is_nan() || st.vel_max.is_nan() || st.visc_max.is_nan());
        Ok(StepStats {
            predictor: pre,
            corrector: cor,
            removed: n_removed as usize,
            blow_up: s[3] != 0 || s[7] != 0 || nan || self.fluid == 0,
        })
    }

    fn read_records(&mut self, count: u32) -> Result<(), GpuError> {
        let size = std::mem::size_of::<Record>();
        let bytes = self
            .gpu
            .read_buffer(&self.bufs.records, 0, count as u64 * size as u64)?;
        for ch in bytes.chunks_exact(size) {
            let r: Record = bytemuck::pod_read_unaligned(ch);
            self.removed.push(Removed {
                id: r.id,
                pos: self.grid.to_pos(r.cell, r.off),
                rho: self.params.rho0 + r.rho as f64,
                reason: if r.reason == 1 {
                    RemovalReason::OutOfDomain
                } else {
                    RemovalReason::Density
                },
            });
        }
        Ok(())
    }

    /// Benchmark only: `steps` steps of a constant `dt` with the paddle at rest and no per-step
    /// read, one wait at the end; returns the wall time. Fails if particles were removed (the
    /// bookkeeping needs the per-step read then).
    pub fn bench_unsynced(&mut self, dt: f64, steps: u64) -> Result<Duration, GpuError> {
        let saved = self.phase_timing;
        self.phase_timing = false;
        let t0 = Instant::now();
        let paddle = PaddleState::default();
        for _ in 0..steps {
            self.submit_step(dt, &paddle, false)?;
            // without the read, keep the counts as the read would (no removal assumed)
            self.slots = self.alive;
        }
        let s = self
            .submit_step(dt, &paddle, true)?
            .unwrap_or([0; STATS_WORDS]);
        let el = t0.elapsed();
        self.phase_timing = saved;
        let st = self.finish_step(&s)?;
        if st.removed > 0 {
            return Err(GpuError::Lost(
                "particles were removed during an unsynced benchmark".into(),
            ));
        }
        Ok(el)
    }

    /// Copies the particle records of buffer A back (the current state, removed ones tagged).
    pub(crate) fn download_raw(&mut self) -> Result<Vec<Particle>, GpuError> {
        let size = std::mem::size_of::<Particle>() as u64;
        let len = self.slots as u64 * size;
        if len == 0 {
            return Ok(Vec::new());
        }
        let cap = self.bufs.parts[0].size();
        let staging = self
            .download_staging
            .get_or_insert_with(|| self.gpu.staging("download", cap))
            .clone();
        let mut enc = self.encoder();
        enc.copy_buffer_to_buffer(&self.bufs.parts[0], 0, &staging, 0, len);
        self.gpu.queue.submit([enc.finish()]);
        let mut buf = Vec::new();
        self.gpu.read_mapped(&staging, len, &mut buf)?;
        Ok(buf
            .chunks_exact(size as usize)
            .map(bytemuck::pod_read_unaligned)
            .collect())
    }

    /// Sorts and runs one interaction pass at the current state without stepping (for tests);
    /// afterwards the particles are in sorted order and [`GpuBackend::rates`] holds the rates.
    pub fn compute_rates(&mut self) -> Result<StageStats, GpuError> {
        self.prepared = true;
        self.write_step(0.0, &PaddleState::default());
        let mut enc = self.encoder();
        enc.clear_buffer(&self.bufs.stats, 0, None);
        self.encode_sort(&mut enc, 0);
        self.encode_interact(&mut enc, 0);
        // keep the between-steps invariant: the state lives in A
        enc.copy_buffer_to_buffer(
            &self.bufs.parts[1],
            0,
            &self.bufs.parts[0],
            0,
            self.bufs.parts[0].size(),
        );
        enc.copy_buffer_to_buffer(
            &self.bufs.stats,
            0,
            &self.bufs.stats_staging,
            0,
            STATS_WORDS as u64 * 4,
        );
        self.gpu.queue.submit([enc.finish()]);
        let mut buf = Vec::new();
        self.gpu
            .read_mapped(&self.bufs.stats_staging, STATS_WORDS as u64 * 4, &mut buf)?;
        self.slots = self.alive;
        let s: [u32; STATS_WORDS] = bytemuck::pod_read_unaligned(&buf[..STATS_WORDS * 4]);
        let f = |b: u32| f32::from_bits(b) as f64;
        Ok(StageStats {
            ace_max: f(s[0]).sqrt(),
            vel_max: f(s[1]).sqrt(),
            visc_max: f(s[2]),
        })
    }

    /// The rates of the last interaction pass (acceleration without gravity, density rate), in
    /// the current particle order (for tests).
    pub fn rates(&self) -> Result<Vec<([f32; 2], f32)>, GpuError> {
        let bytes = self
            .gpu
            .read_buffer(&self.bufs.rates, 0, self.alive as u64 * 16)?;
        Ok(bytes
            .chunks_exact(16)
            .map(|c| {
                let v: [f32; 4] = bytemuck::pod_read_unaligned(c);
                ([v[0], v[1]], v[2])
            })
            .collect())
    }
}

impl Backend for GpuBackend {
    fn name(&self) -> &'static str {
        "gpu"
    }

    fn export_state(&mut self) -> Result<crate::step::backend::SimState, StateError> {
        self.state_out()
    }

    fn import_state(&mut self, state: &crate::step::backend::SimState) -> Result<(), StateError> {
        self.state_in(state)
    }

    fn set_settling(&mut self, rate: f64) {
        self.settle_rate = rate;
    }

    fn step(&mut self, dt: f64, paddle: &PaddleState) -> StepStats {
        if self.error.is_some() {
            return StepStats {
                blow_up: true,
                ..Default::default()
            };
        }
        let r = self
            .submit_step(dt, paddle, true)
            .and_then(|s| self.finish_step(&s.unwrap_or([0; STATS_WORDS])));
        match r {
            Ok(st) => st,
            Err(e) => {
                self.error = Some(e);
                StepStats {
                    blow_up: true,
                    ..Default::default()
                }
            }
        }
    }

    fn download(&mut self, sel: Selection, out: &mut HostParticles) {
        out.clear();
        let parts = match self.download_raw() {
            Ok(p) => p,
            Err(e) => {
                self.error = Some(e);
                return;
            }
        };
        let p = self.params;
        for q in parts {
            let kind = match types::tag_kind(q.tag) {
                types::FLUID => Kind::Fluid,
                types::FIXED => Kind::Fixed,
                types::MOVING => Kind::Moving,
                _ => continue,
            };
            if sel == Selection::Fluid && kind != Kind::Fluid {
                continue;
            }
            let rho = p.rho0 + q.rho as f64;
            let press = tait_pressure(rho, p.rho0, p.b, p.gamma) as f32;
            let pos = self.grid.to_pos(q.cell, q.off);
            out.push(pos, q.vel, rho as f32, kind, q.tag & types::ID_MASK, press);
        }
    }

    fn set_floating(&mut self, bodies: Vec<RigidBody>) -> Result<(), StateError> {
        self.install_floating(bodies)
    }

    fn floating(&self) -> &[RigidBody] {
        self.floating.as_ref().map_or(&[], |f| &f.bodies)
    }

    fn body_loads(&mut self, bodies: &[LoadBody]) -> Vec<Load> {
        if bodies.is_empty() || self.error.is_some() {
            return vec![Load::default(); bodies.len()];
        }
        if !self.prepared {
            if let Err(e) = self.compute_rates() {
                self.error = Some(e);
                return vec![Load::default(); bodies.len()];
            }
        }
        if self.loads.is_none() {
            let b = &self.bufs;
            let inputs = crate::equations::loads::gpu::Inputs {
                consts: &b.consts,
                step: &b.step,
                sorted: neighbours::gpu::Sorted {
                    starts: &b.starts,
                    hot0: &b.hot0,
                    hot1: &b.hot1,
                    skey: &b.skey,
                },
                parts: &b.parts[0],
                kgc: &b.kgc,
            };
            let origin = self.grid.origin;
            self.loads = Some(crate::equations::loads::gpu::Loads::new(
                &self.gpu, &inputs, bodies, origin,
            ));
        }
        let loads = self.loads.as_ref().expect("built above");
        // the sorted buffers hold `slots` particles (those removed in the last step included)
        match loads.run(&self.gpu, self.slots) {
            Ok(l) => l,
            Err(e) => {
                self.error = Some(e);
                vec![Load::default(); bodies.len()]
            }
        }
    }

    fn fluid_count(&self) -> usize {
        self.fluid
    }

    fn total_count(&self) -> usize {
        self.alive as usize
    }

    fn take_removed(&mut self, out: &mut Vec<Removed>) {
        out.append(&mut self.removed);
    }

    fn phase_times(&self) -> PhaseTimes {
        self.times
    }
}
