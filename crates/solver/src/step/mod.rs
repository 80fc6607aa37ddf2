//! The contract both backends share: what a run hands a backend and what a backend reports.
//!
//! - [`params`]: [`SimParams`], the run's constants in f64, gathered once from `case.yaml`;
//! - [`consts`]: [`Consts`], the f32 pass constants derived once from [`SimParams`] for both
//!   backends (the CPU passes use it as it is; the GPU's `ConstsUniform` in
//!   [`crate::device::layout`] copies it into the WGSL `Consts` layout);
//! - [`grid`]: [`Grid`], the one cell grid (cells of side 2h from the domain's lower corner)
//!   that the CPU cell list and the GPU's cell + offset positions both use;
//! - [`backend`]: the [`Backend`] trait and the data it exchanges with the step loop;
//! - [`input`]: the checks both backends make on the particles they are given.
//!
//! Change these together: a new setting goes into [`SimParams`]; if a pass needs it in f32 it
//! goes into [`Consts::new`] (and `ConstsUniform`, `shaders/common.wgsl` and the naga layout
//! test, docs/architecture.md §5.1).

pub mod backend;
pub mod consts;
pub mod grid;
pub mod input;
pub mod params;

pub use backend::Backend;
pub use consts::{Consts, LamForm};
pub use grid::Grid;
pub use params::SimParams;
