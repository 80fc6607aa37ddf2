//! The mDBC pass (`shaders/mdbc.wgsl`): boundary densities and velocities from their ghost
//! nodes, mirroring [`crate::mdbc::cpu_pass`] (see [`crate::mdbc`] for the method). Run after
//! each sort, before the interaction pass, on the sorted buffer; only with `boundary: mdbc`.

use super::device::{Gpu, Pass, Slot};

/// The pass's WGSL.
pub const SOURCE: &str = shader!("mdbc.wgsl");

/// Bindings: consts, step, stage, sorted keys, starts, normals by id (read); particles, hot0
/// (offset, velocity), hot1 (density, pressure) (read-write: fluid entries are read, boundary
/// ones written).
pub const SLOTS: [Slot; 9] = [
    Slot::Uniform,
    Slot::Uniform,
    Slot::Uniform,
    Slot::Read,
    Slot::Read,
    Slot::Read,
    Slot::ReadWrite,
    Slot::ReadWrite,
    Slot::ReadWrite,
];

/// Builds the pass.
pub fn pass(gpu: &Gpu) -> Pass {
    Pass::new(gpu, "mdbc", SOURCE, "main", &SLOTS)
}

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
