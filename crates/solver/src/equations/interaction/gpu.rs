//! The interaction pass on the GPU (`shaders/interact.wgsl`): forces, density rate and the
//! time-step maxima (workgroup reduction, then `atomicMax` on the u32 bits), mirroring the CPU
//! form in this folder ([`super::interact`]); and, with the kernel gradient correction, the
//! pass before it that computes the correction's matrices (`shaders/kgc.wgsl`, [`super::kgc`]).

use crate::device::{slots, Gpu, Slot, StagedPass, Uniforms};
use crate::equations::neighbours::gpu::Sorted;

/// The pass's WGSL.
pub const SOURCE: &str = shader!("interact.wgsl");

/// The correction's matrices' WGSL.
pub const KGC_SOURCE: &str = shader!("kgc.wgsl");

/// Bindings: consts, step, stage, hot0, hot1, sorted keys, starts (read); rates, stats, shifting
/// sums; the correction's matrices (read).
pub const SLOTS: [Slot; 11] = {
    let mut s = slots(3, 4);
    s[10] = Slot::Read;
    s
};

/// The matrices' pass's bindings: consts, step, stage, hot0, hot1, sorted keys, starts (read);
/// the matrices (written).
pub const KGC_SLOTS: [Slot; 8] = slots(3, 4);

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
    /// The kernel gradient correction's matrices, one vec4 per sorted particle (written by the
    /// matrices' pass, read by the interaction; a placeholder without the correction).
    pub kgc: &'a wgpu::Buffer,
}

/// Builds the pipeline and its bind groups for both half steps.
pub fn build(gpu: &Gpu, u: &Uniforms<'_>, b: &Buffers<'_>) -> StagedPass {
    let t = b.sorted;
    StagedPass::new(gpu, "interact", SOURCE, &SLOTS, |s| {
        vec![
            u.consts, u.step, u.stage[s], t.hot0, t.hot1, t.skey, t.starts, b.rates, b.stats,
            b.shift, b.kgc,
        ]
    })
}

/// Builds the matrices' pass (dispatched before each interaction pass, after mDBC's).
pub fn build_kgc(gpu: &Gpu, u: &Uniforms<'_>, b: &Buffers<'_>) -> StagedPass {
    let t = b.sorted;
    StagedPass::new(gpu, "kgc", KGC_SOURCE, &KGC_SLOTS, |s| {
        vec![
            u.consts, u.step, u.stage[s], t.hot0, t.hot1, t.skey, t.starts, b.kgc,
        ]
    })
}
