//! The interaction pass on the GPU (`shaders/interact.wgsl`): forces, density rate and the
//! time-step maxima (workgroup reduction, then `atomicMax` on the u32 bits), mirroring the CPU
//! form in this folder ([`super::interact`]).

use crate::device::{Gpu, Pass, Slot, Uniforms};

/// The pass's WGSL.
pub const SOURCE: &str = shader!("interact.wgsl");

/// Bindings: consts, step, stage, hot0, hot1, sorted keys, starts (read); rates, stats.
pub const SLOTS: [Slot; 9] = [
    Slot::Uniform,
    Slot::Uniform,
    Slot::Uniform,
    Slot::Read,
    Slot::Read,
    Slot::Read,
    Slot::Read,
    Slot::ReadWrite,
    Slot::ReadWrite,
];

/// Builds the pass.
pub fn pass(gpu: &Gpu) -> Pass {
    Pass::new(gpu, "interact", SOURCE, "main", &SLOTS)
}

/// The buffers the pass reads and writes (beside the uniforms).
#[derive(Debug, Clone, Copy)]
pub struct Buffers<'a> {
    /// Offsets and velocities in sorted order (read).
    pub hot0: &'a wgpu::Buffer,
    /// Densities and pressures in sorted order (read).
    pub hot1: &'a wgpu::Buffer,
    /// Sorted bucket keys (read).
    pub skey: &'a wgpu::Buffer,
    /// Bucket starts (read).
    pub starts: &'a wgpu::Buffer,
    /// Accelerations and density rates (written).
    pub rates: &'a wgpu::Buffer,
    /// The step's maxima (atomic).
    pub stats: &'a wgpu::Buffer,
}

/// The pass with its bind groups, built once ([0] first half step, [1] second).
#[derive(Debug)]
pub struct Interaction {
    pass: Pass,
    binds: [wgpu::BindGroup; 2],
}

impl Interaction {
    /// Builds the pipeline and both bind groups.
    pub fn new(gpu: &Gpu, u: &Uniforms<'_>, b: &Buffers<'_>) -> Self {
        let pass = pass(gpu);
        let bind = |s: usize| {
            pass.bind(
                gpu,
                "interact",
                &[
                    u.consts, u.step, u.stage[s], b.hot0, b.hot1, b.skey, b.starts, b.rates,
                    b.stats,
                ],
            )
        };
        let binds = [bind(0), bind(1)];
        Self { pass, binds }
    }

    /// Dispatches half step `s` over `n` particles.
    pub fn dispatch(&self, gpu: &Gpu, p: &mut wgpu::ComputePass<'_>, s: usize, n: u32) {
        self.pass.dispatch(gpu, p, &self.binds[s], n);
    }
}
