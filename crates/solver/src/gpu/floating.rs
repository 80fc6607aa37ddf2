//! The GPU backend's share of floating bodies (docs/physics.md §6.7): building their passes,
//! and the three points of a step where they act (see `crate::equations::floating::gpu` for
//! why the loads are read back each half step).

use super::GpuBackend;
use crate::device::GpuError;
use crate::equations::floating::RigidBody;
use crate::equations::neighbours;
use crate::motion::PaddleState;
use crate::step::backend::StateError;
use std::time::Instant;

impl GpuBackend {
    /// Takes the case's floating bodies: builds their passes and places their particles (in
    /// buffer A) at the bodies' state.
    pub(super) fn install_floating(&mut self, bodies: Vec<RigidBody>) -> Result<(), StateError> {
        if bodies.is_empty() {
            self.floating = None;
            return Ok(());
        }
        if self.passes.mdbc.is_some() {
            // shaders/mdbc.wgsl gives moving particles the paddle's wall only (docs/physics.md §6.7)
            return Err(StateError::FloatingMdbcUnsupported);
        }
        let b = &self.bufs;
        let sorted = neighbours::gpu::Sorted {
            starts: &b.starts,
            hot0: &b.hot0,
            hot1: &b.hot1,
            skey: &b.skey,
        };
        let mut fl = crate::equations::floating::gpu::Floating::new(
            &self.gpu,
            &b.consts,
            &b.step,
            sorted,
            [&b.parts[0], &b.parts[1]],
            &b.kgc,
            bodies,
            &self.grid,
        );
        // the particles at the bodies' state (buffer A between steps)
        self.write_step(0.0, &PaddleState::default());
        fl.write(&self.gpu, &self.grid);
        let mut enc = self.encoder();
        fl.encode_place(&self.gpu, &mut enc, 1, self.alive);
        self.gpu.queue.submit([enc.finish()]);
        self.wait().map_err(|e| StateError::Device(Box::new(e)))?;
        self.floating = Some(fl);
        self.prepared = false;
        Ok(())
    }

    /// The floating bodies' share of phase `k` of a step (just encoded into `enc`): after an
    /// interaction pass, submits, reads the bodies' loads back and integrates them (predictor
    /// or corrector, on the host in f64); after the predictor or the corrector, places their
    /// particles. Returns the encoder to go on with.
    pub(super) fn floating_phase(
        &mut self,
        k: usize,
        mut enc: wgpu::CommandEncoder,
        dt: f64,
    ) -> Result<wgpu::CommandEncoder, GpuError> {
        let Some(fl) = self.floating.as_mut() else {
            return Ok(enc);
        };
        match k {
            1 | 4 => {
                let s = usize::from(k == 4);
                self.gpu.queue.submit([enc.finish()]);
                let t0 = Instant::now();
                let loads = fl.loads(&self.gpu, s, &self.grid, self.alive)?;
                self.read_wait += t0.elapsed();
                fl.advance(s, &loads, self.params.g, dt);
                fl.write(&self.gpu, &self.grid);
                enc = self
                    .gpu
                    .device
                    .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                        label: Some("step"),
                    });
            }
            2 | 5 => fl.encode_place(&self.gpu, &mut enc, usize::from(k == 5), self.alive),
            _ => {}
        }
        Ok(enc)
    }
}
