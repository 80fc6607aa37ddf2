//! The interaction pass on the GPU (`shaders/interact.wgsl`): forces, density rate and the
//! time-step maxima (workgroup reduction, then `atomicMax` on the u32 bits), mirroring the CPU
//! form in this folder ([`super::interact`]).

use crate::device::{Gpu, Slot, StagedPass, Uniforms};

/// The pass's WGSL.
pub const SOURCE: &str = shader!("interact.wgsl");

/// Bindings: consts, step, stage, hot0, hot1, sorted keys, starts (read); rates, stats, shifting
/// sums.
pub const SLOTS: [Slot; 10] = [
    Slot::Uniform,
    Slot::Uniform,
    Slot::Uniform,
    Slot::Read,
    Slot::Read,
    Slot::Read,
    Slot::Read,
    Slot::ReadWrite,
    Slot::ReadWrite,
    Slot::ReadWrite,
];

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
    /// Shifting sums (written by the corrector's pass when shifting).
    pub shift: &'a wgpu::Buffer,
}

/// Builds the pipeline and its bind groups for both half steps.
pub fn build(gpu: &Gpu, u: &Uniforms<'_>, b: &Buffers<'_>) -> StagedPass {
    StagedPass::new(gpu, "interact", SOURCE, &SLOTS, |s| {
        vec![
            u.consts, u.step, u.stage[s], b.hot0, b.hot1, b.skey, b.starts, b.rates, b.stats,
            b.shift,
        ]
    })
}
