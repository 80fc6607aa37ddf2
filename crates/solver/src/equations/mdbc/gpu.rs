//! The mDBC pass on the GPU (`shaders/mdbc.wgsl`): boundary densities and velocities from their
//! ghost nodes, mirroring [`super::cpu_pass`] (see [`super`] for the method). Run after each
//! sort, before the interaction pass, on the sorted buffer; only with `boundary: mdbc`.

use crate::device::{slots, Gpu, Slot, StagedPass, Uniforms};
use crate::equations::neighbours::gpu::Sorted;

/// The pass's WGSL.
pub const SOURCE: &str = shader!("mdbc.wgsl");

/// Bindings: consts, step, stage, sorted keys, starts, normals by id (read); particles, hot0
/// (offset, velocity), hot1 (density, pressure) (read-write: fluid entries are read, boundary
/// ones written).
pub const SLOTS: [Slot; 9] = slots(3, 3);

/// The interface vectors of `normals` (in the order of `ids`) rearranged by particle id, zero
/// for ids without one (the layout of the shader's `normals` binding and of the CPU backend's
/// table).
pub fn normals_by_id(ids: &[u32], normals: &[[f32; 2]]) -> Vec<[f32; 2]> {
    let top = ids.iter().copied().max().unwrap_or(0) as usize;
    let mut by_id = vec![[0.0f32; 2]; top + 1];
    for (&id, &n) in ids.iter().zip(normals) {
        by_id[id as usize] = n;
    }
    by_id
}

/// The buffers the pass reads and writes (beside the uniforms).
#[derive(Debug, Clone, Copy)]
pub struct Buffers<'a> {
    /// The sort's output (keys and starts read, hot0 and hot1 read-write).
    pub sorted: Sorted<'a>,
    /// Interface vectors by id ([`normals_by_id`], read).
    pub normals: &'a wgpu::Buffer,
    /// The sorted particles of each half step ([0] buffer B, [1] buffer A).
    pub parts: [&'a wgpu::Buffer; 2],
}

/// Builds the pipeline and its bind groups for both half steps.
pub fn build(gpu: &Gpu, u: &Uniforms<'_>, b: &Buffers<'_>) -> StagedPass {
    let t = b.sorted;
    StagedPass::new(gpu, "mdbc", SOURCE, &SLOTS, |s| {
        vec![
            u.consts, u.step, u.stage[s], t.skey, t.starts, b.normals, b.parts[s], t.hot0, t.hot1,
        ]
    })
}
