//! Floating bodies on the GPU: the loads pass (`shaders/loads.wgsl`, [`crate::equations::loads`])
//! reduces each body's force and moment on the device after each interaction pass, the host
//! reads the three floats per body back and integrates the bodies in f64
//! ([`super::RigidBody::predictor`], [`super::RigidBody::corrector`], shared with the CPU
//! backend), and the placement pass (`shaders/floating.wgsl`, mirroring [`super::place`])
//! moves their particles rigidly.
//!
//! Why read back rather than integrate on the device: the rigid-body state stays in f64 and in
//! one function for both backends, and a read of 16 bytes per body twice a step costs two
//! waits per step only in cases with floating bodies (the step is split into three submissions
//! there: up to the first interaction, up to the second, the corrector); an f32 integrator in
//! WGSL would be a second copy of the equations to keep in step with the first.

use super::RigidBody;
use crate::device::{slots, Gpu, GpuError, Slot, StagedPass};
use crate::equations::loads::gpu::{Inputs, Loads};
use crate::equations::neighbours::gpu::Sorted;
use crate::step::backend::Load;
use crate::step::Grid;

/// The placement pass's WGSL.
pub const SOURCE: &str = shader!("floating.wgsl");

/// Bindings: consts, step (uniforms); the bodies (read); the particles (read-write).
pub const SLOTS: [Slot; 4] = slots(2, 1);

/// The host mirror of WGSL `FloatBody`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct FloatBodyUniform {
    /// The first particle id.
    pub first: u32,
    /// Its particles.
    pub count: u32,
    _p0: u32,
    _p1: u32,
    /// The centre at t = 0: cell.
    pub c0_cell: [i32; 2],
    /// The centre at t = 0: offset in the cell [m].
    pub c0_off: [f32; 2],
    /// The centre now: cell.
    pub cell: [i32; 2],
    /// The centre now: offset in the cell [m].
    pub off: [f32; 2],
    /// The centre's velocity [m/s].
    pub vel: [f32; 2],
    /// cos and sin of the angle.
    pub cs: [f32; 2],
    /// Angular velocity [rad/s].
    pub omega: f32,
    _q: [f32; 3],
}

impl FloatBodyUniform {
    /// The placement constants of `b` on `grid`.
    pub fn new(b: &RigidBody, grid: &Grid) -> Self {
        let (c0_cell, c0_off) = grid.to_cell(b.centre0);
        let (cell, off) = grid.to_cell(b.state.pos);
        let (s, c) = b.state.angle.sin_cos();
        Self {
            first: b.first_id,
            count: b.count,
            _p0: 0,
            _p1: 0,
            c0_cell,
            c0_off,
            cell,
            off,
            vel: [b.state.vel[0] as f32, b.state.vel[1] as f32],
            cs: [c as f32, s as f32],
            omega: b.state.omega as f32,
            _q: [0.0; 3],
        }
    }
}

/// The floating bodies of a GPU run: their f64 state, the loads pass of each half step and
/// the placement pass.
#[derive(Debug)]
pub struct Floating {
    /// The bodies and their state.
    pub bodies: Vec<RigidBody>,
    /// [0] after the first sort (particles in buffer B), [1] after the second (buffer A).
    loads: [Loads; 2],
    /// [0] on buffer B (after the predictor), [1] on buffer A (after the corrector).
    place: StagedPass,
    table: wgpu::Buffer,
    rows: Vec<FloatBodyUniform>,
}

impl Floating {
    /// Builds the passes for `bodies` over the particle buffers `parts` ([0] A, [1] B).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        gpu: &Gpu,
        consts: &wgpu::Buffer,
        step: &wgpu::Buffer,
        sorted: Sorted<'_>,
        parts: [&wgpu::Buffer; 2],
        kgc: &wgpu::Buffer,
        bodies: Vec<RigidBody>,
        grid: &Grid,
    ) -> Self {
        let at: Vec<_> = bodies.iter().map(RigidBody::load_body).collect();
        let loads = [parts[1], parts[0]].map(|p| {
            let inp = Inputs {
                consts,
                step,
                sorted,
                parts: p,
                kgc,
            };
            Loads::new(gpu, &inp, &at, grid.origin)
        });
        let rows: Vec<_> = bodies
            .iter()
            .map(|b| FloatBodyUniform::new(b, grid))
            .collect();
        let table = gpu.storage_init("floating bodies", &rows);
        let place = StagedPass::new(gpu, "floating", SOURCE, &SLOTS, |s| {
            vec![consts, step, &table, [parts[1], parts[0]][s]]
        });
        Self {
            bodies,
            loads,
            place,
            table,
            rows,
        }
    }

    /// Writes the bodies' states to the placement table (before the submission that places).
    pub fn write(&mut self, gpu: &Gpu, grid: &Grid) {
        for (r, b) in self.rows.iter_mut().zip(&self.bodies) {
            *r = FloatBodyUniform::new(b, grid);
        }
        gpu.queue
            .write_buffer(&self.table, 0, bytemuck::cast_slice(&self.rows));
    }

    /// The loads on the bodies from the interaction pass of half step `s` just submitted, each
    /// moment about the body's current centre.
    pub fn loads(
        &mut self,
        gpu: &Gpu,
        s: usize,
        grid: &Grid,
        n: u32,
    ) -> Result<Vec<Load>, GpuError> {
        let about: Vec<[f64; 2]> = self.bodies.iter().map(|b| b.state.pos).collect();
        self.loads[s].set_about(gpu, &about, grid.origin);
        self.loads[s].run(gpu, n)
    }

    /// Integrates the bodies over half step `s` (0: predictor, 1: corrector) with `loads`.
    pub fn advance(&mut self, s: usize, loads: &[Load], g: f64, dt: f64) {
        for (b, l) in self.bodies.iter_mut().zip(loads) {
            if s == 0 {
                b.predictor(l, g, dt);
            } else {
                b.corrector(l, g, dt);
            }
        }
    }

    /// Encodes the placement of half step `s` over `n` particles.
    pub fn encode_place(&self, gpu: &Gpu, enc: &mut wgpu::CommandEncoder, s: usize, n: u32) {
        let mut p = crate::device::compute_pass(enc, "floating");
        self.place.dispatch(gpu, &mut p, s, n);
    }
}
