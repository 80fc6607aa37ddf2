//! The damping-zone pass on the GPU (`shaders/damping.wgsl`), mirroring the CPU form in this
//! folder ([`super::damp`]): after the corrector and the shifting, on buffer A.

use crate::device::{Gpu, Pass, Slot, Uniforms};

/// The pass's WGSL.
pub const SOURCE: &str = shader!("damping.wgsl");

/// Bindings: consts, step, particles (read-write).
pub const SLOTS: [Slot; 3] = [Slot::Uniform, Slot::Uniform, Slot::ReadWrite];

/// The damping pass's pipeline and bind group over buffer A.
#[derive(Debug)]
pub struct Damping {
    pass: Pass,
    bind: wgpu::BindGroup,
}

impl Damping {
    /// Builds the pass over the particles `parts` (buffer A).
    pub fn new(gpu: &Gpu, u: &Uniforms<'_>, parts: &wgpu::Buffer) -> Self {
        let pass = Pass::new(gpu, "damping", SOURCE, "main", &SLOTS);
        let bind = pass.bind(gpu, "damping", &[u.consts, u.step, parts]);
        Self { pass, bind }
    }

    /// Dispatches the pass over `n` particles.
    pub fn dispatch(&self, gpu: &Gpu, p: &mut wgpu::ComputePass<'_>, n: u32) {
        self.pass.dispatch(gpu, p, &self.bind, n);
    }
}
