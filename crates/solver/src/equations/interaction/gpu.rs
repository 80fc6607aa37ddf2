//! The interaction pass on the GPU (`shaders/interact.wgsl`): forces, density rate and the
//! time-step maxima (workgroup reduction, then `atomicMax` on the u32 bits), mirroring the CPU
//! form in this folder ([`super::interact`]).

use crate::device::{slots, Gpu, Slot, StagedPass, Uniforms};
use crate::equations::neighbours::gpu::Sorted;

/// The pass's WGSL.
pub const SOURCE: &str = shader!("interact.wgsl");

/// Bindings: consts, step, stage, hot0, hot1, sorted keys, starts (read); rates, stats, shifting
/// sums.
pub const SLOTS: [Slot; 10] = slots(3, 4);

/// The buffers the pass reads and writes (beside the uniforms).
#[derive(Debug, Clone, Copy)]
pub struct Buffers<'a> {
    /// The sort's output (read).
    pub sorted: Sorted<'a>,
    /// Accelerations and density rates (written).
    pub rates: &'a wgpu::Buffer,
    /// The step's maxima (atomic).
    pub stats: &'a wgpu::Buffer,
    /// Shifting sums (written by the corrector's pass when shifting).
    pub shift: &'a wgpu::Buffer,
}

/// Builds the pipeline and its bind groups for both half steps.
pub fn build(gpu: &Gpu, u: &Uniforms<'_>, b: &Buffers<'_>) -> StagedPass {
    let t = b.sorted;
    StagedPass::new(gpu, "interact", SOURCE, &SLOTS, |s| {
        vec![
            u.consts, u.step, u.stage[s], t.hot0, t.hot1, t.skey, t.starts, b.rates, b.stats,
            b.shift,
        ]
    })
}
