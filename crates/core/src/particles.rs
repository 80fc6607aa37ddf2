//! The particle set: structure of arrays with a kind per particle.
//!
//! Precision: positions are f64 (a float32 position at x = 28 m has a step of 1.9e-6 m, which
//! rounds away the slow motion near the bed); velocity, density and pressure are f32 in files.

/// What a particle is. The numeric value is the `Type` array in the VTK files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum Kind {
    /// Fluid.
    Fluid = 0,
    /// Fixed boundary (walls, bed, beach).
    Fixed = 1,
    /// Moving boundary (the paddle).
    Moving = 2,
}

impl Kind {
    /// From the `Type` array's value.
    pub fn from_code(c: u8) -> Option<Self> {
        match c {
            0 => Some(Self::Fluid),
            1 => Some(Self::Fixed),
            2 => Some(Self::Moving),
            _ => None,
        }
    }

    /// Whether this is a boundary particle.
    pub fn is_boundary(self) -> bool {
        self != Self::Fluid
    }
}

/// Particles as parallel arrays.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParticleSet {
    /// Positions [x, z] [m].
    pub pos: Vec<[f64; 2]>,
    /// Velocities [u, w] [m/s].
    pub vel: Vec<[f32; 2]>,
    /// Densities [kg/m^3].
    pub rho: Vec<f32>,
    /// Kinds.
    pub kind: Vec<Kind>,
    /// Particle ids, stable over a run.
    pub id: Vec<u32>,
}

impl ParticleSet {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Empties the set, keeping its allocations.
    pub fn clear(&mut self) {
        self.pos.clear();
        self.vel.clear();
        self.rho.clear();
        self.kind.clear();
        self.id.clear();
    }

    /// Appends one particle with its velocity and id.
    pub fn push_with(&mut self, pos: [f64; 2], vel: [f32; 2], rho: f32, kind: Kind, id: u32) {
        self.pos.push(pos);
        self.vel.push(vel);
        self.rho.push(rho);
        self.kind.push(kind);
        self.id.push(id);
    }

    /// Appends particle `i` of `other`.
    pub fn push_from(&mut self, other: &Self, i: usize) {
        self.push_with(
            other.pos[i],
            other.vel[i],
            other.rho[i],
            other.kind[i],
            other.id[i],
        );
    }

    /// Appends one particle at rest with id = its index.
    pub fn push(&mut self, pos: [f64; 2], rho: f32, kind: Kind) {
        self.id.push(self.pos.len() as u32);
        self.pos.push(pos);
        self.vel.push([0.0, 0.0]);
        self.rho.push(rho);
        self.kind.push(kind);
    }

    /// Number of particles of `kind`.
    pub fn count(&self, kind: Kind) -> usize {
        self.kind.iter().filter(|&&k| k == kind).count()
    }

    /// The particles for which `keep` holds, in order.
    pub fn filtered(&self, keep: impl Fn(usize) -> bool) -> Self {
        let mut out = Self::default();
        for i in (0..self.len()).filter(|&i| keep(i)) {
            out.pos.push(self.pos[i]);
            out.vel.push(self.vel[i]);
            out.rho.push(self.rho[i]);
            out.kind.push(self.kind[i]);
            out.id.push(self.id[i]);
        }
        out
    }

    /// Checks that all arrays have the same length.
    pub fn is_consistent(&self) -> bool {
        let n = self.pos.len();
        self.vel.len() == n && self.rho.len() == n && self.kind.len() == n && self.id.len() == n
    }
}
