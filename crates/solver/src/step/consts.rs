//! The f32 constants of the passes, derived once from [`SimParams`] and the [`Grid`] for both
//! backends: the CPU's interaction pass reads them as they are, the GPU's `ConstsUniform`
//! (`crate::device::layout`) copies them into the WGSL `Consts` struct, so both see the same
//! bits (docs/physics.md §2, §4).

use super::grid::Grid;
use super::params::SimParams;
use flume_core::case::DensityDiffusion;
use flume_core::kernel::Wendland;

/// Constants of the passes, in f32.
#[derive(Debug, Clone, Copy)]
pub struct Consts {
    /// The kernel.
    pub kernel: Wendland<f32>,
    /// (2h)^2.
    pub support2: f32,
    /// eta^2 = 0.01 h^2.
    pub eta2: f32,
    /// Particle mass.
    pub mass: f32,
    /// 2 alpha c0 h: the viscosity term is `-visc dot/(r^2+eta^2) / (rho_a + rho_b)`.
    pub visc: f32,
    /// Cell side.
    pub cell: f32,
    /// 2 h delta c0, the diffusion prefactor.
    pub ddt: f32,
    /// rho0.
    pub rho0: f32,
    /// rho0 g / B, for the hydrostatic density difference of Fourtakas' term.
    pub kg: f32,
    /// 1 / gamma.
    pub inv_gamma: f32,
    /// The diffusion term.
    pub diffusion: DensityDiffusion,
}

impl Consts {
    /// The constants for `p` on the grid `grid` (the kernel's f32 constants as
    /// [`Wendland::new`] computes them in f32).
    pub fn new(p: &SimParams, grid: &Grid) -> Self {
        Self {
            kernel: Wendland::new(p.h as f32),
            support2: (p.support * p.support) as f32,
            eta2: p.eta2 as f32,
            mass: p.mass as f32,
            visc: (2.0 * p.alpha * p.c0 * p.h) as f32,
            cell: grid.cell as f32,
            ddt: (2.0 * p.h * p.delta * p.c0) as f32,
            rho0: p.rho0 as f32,
            kg: (p.rho0 * p.g / p.b) as f32,
            inv_gamma: (1.0 / p.gamma) as f32,
            diffusion: p.diffusion,
        }
    }
}
