//! The checks both backends make on the particles they are given: consistent, non-empty,
//! finite, and with one boundary normal per particle where `boundary: mdbc` needs them.

use flume_core::case::BoundaryCondition;
use flume_core::particles::ParticleSet;

/// Particles a backend cannot step.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The particle arrays differ in length.
    #[error("the particle arrays have different lengths")]
    Inconsistent,
    /// No particles.
    #[error("there are no particles")]
    Empty,
    /// A position or density is not finite.
    #[error("particle {id} has a non-finite position or density")]
    NotFinite {
        /// Its id.
        id: u32,
    },
    /// `boundary: mdbc` without boundary normals.
    #[error("initial.vtk has no Normal array: run gencase again")]
    NoNormals,
    /// The normals do not match the particles.
    #[error("the Normal array has {got} entries for {want} particles: run gencase again")]
    NormalsLength {
        /// Entries in the Normal array.
        got: usize,
        /// Particles.
        want: usize,
    },
}

/// The arrays are consistent and not empty, every position and density finite.
pub fn check_particles(set: &ParticleSet) -> Result<(), InputError> {
    if !set.is_consistent() {
        return Err(InputError::Inconsistent);
    }
    if set.is_empty() {
        return Err(InputError::Empty);
    }
    for i in 0..set.len() {
        let (p, r) = (set.pos[i], set.rho[i]);
        if !(p[0].is_finite() && p[1].is_finite() && r.is_finite()) {
            return Err(InputError::NotFinite { id: set.id[i] });
        }
    }
    Ok(())
}

/// `boundary: mdbc` needs one normal per particle; DBC needs none.
pub fn check_normals(
    set: &ParticleSet,
    normals: Option<&[[f32; 2]]>,
    boundary: BoundaryCondition,
) -> Result<(), InputError> {
    match (boundary, normals) {
        (BoundaryCondition::Dbc, _) => Ok(()),
        (BoundaryCondition::Mdbc, None) => Err(InputError::NoNormals),
        (BoundaryCondition::Mdbc, Some(nv)) if nv.len() != set.len() => {
            Err(InputError::NormalsLength {
                got: nv.len(),
                want: set.len(),
            })
        }
        (BoundaryCondition::Mdbc, Some(_)) => Ok(()),
    }
}
