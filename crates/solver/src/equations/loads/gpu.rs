//! The loads pass on the GPU (`shaders/loads.wgsl`), mirroring the CPU form in this folder
//! ([`super::body_loads`]): per body particle its force and moment (`forces`), then one
//! workgroup per body summing them (`reduce`); built on the first gauge sample of a case with
//! bodies and run only then, with one read-back of 16 bytes per body.

use super::{Load, LoadBody};
use crate::device::{slots, Gpu, GpuError, Pass, Slot};
use crate::equations::neighbours::gpu::Sorted;

/// The pass's WGSL.
pub const SOURCE: &str = shader!("loads.wgsl");

/// Bindings: consts, step (uniforms); hot0, hot1, sorted keys, starts, particles A, bodies
/// (read); per-particle loads, per-body sums.
pub const SLOTS: [Slot; 11] = {
    let mut s = slots(2, 6);
    s[10] = Slot::Read;
    s
};

/// The host mirror of WGSL `Body`.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub struct BodyUniform {
    /// The first particle id.
    pub first: u32,
    /// Its particles.
    pub count: u32,
    /// Its first entry in the per-particle buffer.
    pub slot: u32,
    _p: u32,
    /// The moment point from the grid's origin [m].
    pub about: [f32; 2],
    _q: [f32; 2],
}

/// What the pass reads besides its own buffers.
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    /// `Consts`.
    pub consts: &'a wgpu::Buffer,
    /// `Step` (its `n_alive`).
    pub step: &'a wgpu::Buffer,
    /// The last sort's output.
    pub sorted: Sorted<'a>,
    /// The particles in sorted order (buffer A between steps).
    pub parts: &'a wgpu::Buffer,
    /// The kernel gradient correction's matrices of the last pass (a placeholder without it).
    pub kgc: &'a wgpu::Buffer,
}

/// The two pipelines, their bind group and buffers, for one set of bodies.
#[derive(Debug)]
pub struct Loads {
    forces: Pass,
    reduce: Pass,
    bind: [wgpu::BindGroup; 2],
    out: wgpu::Buffer,
    table: wgpu::Buffer,
    rows: Vec<BodyUniform>,
    _per: wgpu::Buffer,
    staging: wgpu::Buffer,
    bodies: u32,
}

impl Loads {
    /// Builds the pass for `bodies`, whose moment points are taken from the grid's `origin`.
    pub fn new(gpu: &Gpu, inp: &Inputs<'_>, bodies: &[LoadBody], origin: [f64; 2]) -> Self {
        let mut slot = 0u32;
        let table: Vec<BodyUniform> = bodies
            .iter()
            .map(|b| {
                let u = BodyUniform {
                    first: b.first_id,
                    count: b.count,
                    slot,
                    _p: 0,
                    about: [
                        (b.about[0] - origin[0]) as f32,
                        (b.about[1] - origin[1]) as f32,
                    ],
                    _q: [0.0; 2],
                };
                slot += b.count;
                u
            })
            .collect();
        let table_buf = gpu.storage_init("body table", &table);
        let per = gpu.storage("body particle loads", slot.max(1) as u64 * 16);
        let n = bodies.len().max(1) as u64 * 16;
        let out = gpu.storage("body loads", n);
        let staging = gpu.staging("body loads read-back", n);
        let forces = Pass::new(gpu, "loads forces", SOURCE, "forces", &SLOTS);
        let reduce = Pass::new(gpu, "loads reduce", SOURCE, "reduce", &SLOTS);
        let s = inp.sorted;
        let buffers = [
            inp.consts, inp.step, s.hot0, s.hot1, s.skey, s.starts, inp.parts, &table_buf, &per,
            &out, inp.kgc,
        ];
        let bind = [
            forces.bind(gpu, "loads forces", &buffers),
            reduce.bind(gpu, "loads reduce", &buffers),
        ];
        Self {
            forces,
            reduce,
            bind,
            out,
            table: table_buf,
            rows: table,
            _per: per,
            staging,
            bodies: bodies.len() as u32,
        }
    }

    /// Moves the bodies' moment points to `about` (one per body, from the grid's `origin`):
    /// a floating body's moment is taken about its centre at the pass's time.
    pub fn set_about(&mut self, gpu: &Gpu, about: &[[f64; 2]], origin: [f64; 2]) {
        for (r, a) in self.rows.iter_mut().zip(about) {
            r.about = [(a[0] - origin[0]) as f32, (a[1] - origin[1]) as f32];
        }
        gpu.queue
            .write_buffer(&self.table, 0, bytemuck::cast_slice(&self.rows));
    }

    /// Runs both passes over the `alive` particles and reads the loads back.
    pub fn run(&self, gpu: &Gpu, alive: u32) -> Result<Vec<Load>, GpuError> {
        let mut enc = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("loads"),
            });
        {
            let mut p = crate::device::compute_pass(&mut enc, "loads");
            self.forces.dispatch(gpu, &mut p, &self.bind[0], alive);
            // one workgroup per body
            self.reduce
                .dispatch(gpu, &mut p, &self.bind[1], self.bodies * crate::device::WG);
        }
        let len = self.bodies as u64 * 16;
        enc.copy_buffer_to_buffer(&self.out, 0, &self.staging, 0, len);
        gpu.queue.submit([enc.finish()]);
        let mut buf = Vec::new();
        gpu.read_mapped(&self.staging, len, &mut buf)?;
        Ok(buf
            .chunks_exact(16)
            .map(|c| {
                let v: [f32; 4] = bytemuck::pod_read_unaligned(c);
                Load {
                    fx: v[0] as f64,
                    fz: v[1] as f64,
                    m: v[2] as f64,
                }
            })
            .collect())
    }
}
