//! Shared library of the wave-flume toolkit.
//!
//! Everything two of the three programs (`gencase`, `solver`, `post`) need lives here, defined
//! once: the case schema and its resolved form ([`case`], [`resolve`]), the SPH kernel
//! ([`kernel`]) and equation of state ([`eos`]), water-wave theory and the piston paddle law
//! ([`waves`]), the particle set ([`particles`]), VTK frame I/O ([`vtk`]), Shepard
//! interpolation and free-surface elevation ([`interp`], over the cell grid in [`grid`]), and
//! the case directory's layout ([`layout`]).
//!
//! Conventions (docs/physics.md §1.1): 2-D, x along the flume from the paddle's face at rest,
//! z up from the bed's surface, SI units throughout (m, s, kg/m^3, Pa).

pub mod case;
pub mod csv_style;
pub mod eos;
pub mod error;
pub mod fsio;
pub mod grid;
pub mod interp;
pub mod kernel;
pub mod layout;
pub mod locate;
pub mod manifest;
pub mod message;
pub mod paddle;
pub mod paddle_file;
pub mod particles;
pub mod resolve;
pub mod sets;
pub mod streamfn;
pub mod vtk;
pub mod wavegen;
pub mod waves;
pub mod yaml_input;

pub use case::{CaseError, CaseFile};

/// `[("a", s.a), ("b", s.b), ...]`: fields of `s` paired with their names, each name written
/// once, for the checks that name the field of a bad value. With a literal prefix first,
/// `named_fields!("derived.", d; h, c0)` gives `[("derived.h", d.h), ("derived.c0", d.c0)]`.
#[macro_export]
macro_rules! named_fields {
    ($prefix:literal, $s:expr; $($f:ident),+ $(,)?) => {
        [$((concat!($prefix, stringify!($f)), $s.$f)),+]
    };
    ($s:expr; $($f:ident),+ $(,)?) => {
        [$((stringify!($f), $s.$f)),+]
    };
}
pub use particles::{Kind, ParticleSet};
pub use resolve::ResolvedCase;
