//! The equations, one folder each: the CPU form (the reference, in Rust), the Rust side of
//! its WGSL pass (`gpu.rs`: the pipeline, bind group layout, bind groups and dispatch) and the
//! tests that hold the two together (`gpu_tests.rs`: the CPU form against the WGSL pass on the
//! same input). The WGSL itself lives in the top-level `shaders/` under the same name.
//!
//! | folder | CPU form | WGSL | docs/physics.md |
//! |---|---|---|---|
//! | [`neighbours`] | cell list, counting sort | `shaders/cell_index.wgsl`, `scan.wgsl`, `sort.wgsl` | §2 |
//! | [`mdbc`] | ghost nodes, boundary density and velocity | `shaders/mdbc.wgsl` | §6.2-6.5 |
//! | [`interaction`] | momentum, viscosity, continuity, density diffusion | `shaders/interact.wgsl` | §4 |
//! | [`integration`] | predictor, corrector, DBC, paddle, removal | `shaders/predictor.wgsl`, `corrector.wgsl`, `paddle.wgsl`, `remove.wgsl` | §5.1, §6.1, §7.1 |
//! | [`shifting`] | Fickian particle shifting (its sums come from the interaction pass) | `shaders/shift.wgsl` | §5.3 |
//! | [`damping`] | the passive damping zone (velocities relaxed towards zero) | `shaders/damping.wgsl` | §8.7 |
//! | [`loads`] | force and moment on named bodies (at gauge times, and each half step for floating ones) | `shaders/loads.wgsl` | §6.6 |
//! | [`floating`] | rigid-body motion of floating bodies, their particles moved rigidly | `shaders/floating.wgsl` | §6.7 |
//!
//! A change to an equation touches its folder and its `.wgsl` file together; its parity test
//! in the folder fails if one side moves without the other. The backends (`crate::cpu`,
//! `crate::gpu`) hold only buffers, state and the order of the passes. The shared inputs come
//! from `crate::step` (parameters, f32 constants, the cell grid) and, for the GPU side,
//! `crate::device` (device helpers, WGSL struct mirrors).

pub mod damping;
pub mod floating;
pub mod integration;
pub mod interaction;
pub mod loads;
pub mod mdbc;
pub mod neighbours;
pub mod shifting;

use flume_core::particles::Kind;

/// One particle's persistent state (array of structures: the sort moves one record).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Particle {
    /// Position [m] (f64, see [`integration`]).
    pub pos: [f64; 2],
    /// Position at the start of the step.
    pub pos_pre: [f64; 2],
    /// Rest position (moving boundary particles: `pos = rest + x_paddle(t)`).
    pub rest: [f64; 2],
    /// Density [kg/m^3].
    pub rho: f64,
    /// Density at the start of the step.
    pub rho_pre: f64,
    /// Velocity [m/s].
    pub vel: [f32; 2],
    /// Velocity at the start of the step.
    pub vel_pre: [f32; 2],
    /// Particle id.
    pub id: u32,
    /// Fluid, fixed or moving.
    pub kind: Kind,
    /// [`integration::ALIVE`], or why the particle was removed.
    pub removed: u8,
}
