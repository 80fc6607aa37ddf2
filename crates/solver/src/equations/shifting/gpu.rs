//! The shifting pass on the GPU (`shaders/shift.wgsl`), mirroring the CPU form in this folder
//! ([`super::shift`]): after the corrector, on buffer A, from the sums the corrector's
//! interaction pass wrote.

use crate::device::{Gpu, Pass, Slot, Uniforms};

/// The pass's WGSL.
pub const SOURCE: &str = shader!("shift.wgsl");

/// Bindings: consts, step, particles (read-write), shifting sums (read).
pub const SLOTS: [Slot; 4] = [Slot::Uniform, Slot::Uniform, Slot::ReadWrite, Slot::Read];

/// The pipeline and its bind group, built once.
#[derive(Debug)]
pub struct Shift {
    pass: Pass,
    bind: wgpu::BindGroup,
}

impl Shift {
    /// Builds the pass over particles `parts` (buffer A) and the sums `sums`.
    pub fn new(gpu: &Gpu, u: &Uniforms<'_>, parts: &wgpu::Buffer, sums: &wgpu::Buffer) -> Self {
        let pass = Pass::new(gpu, "shift", SOURCE, "main", &SLOTS);
        let bind = pass.bind(gpu, "shift", &[u.consts, u.step, parts, sums]);
        Self { pass, bind }
    }

    /// Dispatches the pass over `n` particles.
    pub fn dispatch(&self, gpu: &Gpu, p: &mut wgpu::ComputePass<'_>, n: u32) {
        self.pass.dispatch(gpu, p, &self.bind, n);
    }
}
