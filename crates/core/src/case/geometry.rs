//! The geometry sections: the `flume:` (paddle, bed, beach, wave) and the free `geometry:`
//! (fluid and wall shapes), and the domain box.

use serde::{Deserialize, Serialize};

/// An axis-aligned box [m].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSpec {
    /// Lower-left corner [x, z].
    pub min: [f64; 2],
    /// Upper-right corner [x, z].
    pub max: [f64; 2],
}

/// The high-level flume: a piston paddle at x = 0, a flat bed, a sloping beach.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FlumeSpec {
    /// Still-water depth d [m].
    pub depth: f64,
    /// Flat bed length L1 from the paddle's face [m].
    pub flat_length: f64,
    /// The beach after the flat bed.
    pub beach: BeachSpec,
    /// Total flume length L3 from the paddle's face [m]; default flat_length + beach length.
    /// Past the beach's end the bed continues level at the beach's top.
    #[serde(default)]
    pub length: Option<f64>,
    /// The paddle (piston or flap) and the wave it makes.
    pub paddle: super::PaddleSpec,
    /// Boundary particle layers (default: enough for full kernel support, ceil(2h/dp)).
    #[serde(default)]
    pub layers: Option<u32>,
    /// Bed length behind the paddle's face [m]; default: the paddle's back stroke, its
    /// thickness and a kernel support. A paddle whose stroke leaves it is an error.
    #[serde(default)]
    pub back_length: Option<f64>,
    /// Named bodies in the flume (structures whose loads are measured); the flume's water is
    /// left out of them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<super::bodies::BodySpec>,
}

/// A plane beach of constant slope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BeachSpec {
    /// Slope rise/run (0.1 for 1:10).
    pub slope: f64,
    /// Horizontal length L2 [m].
    pub length: f64,
}

/// Geometry primitives.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Geometry {
    /// Fluid regions.
    pub fluid: Vec<FluidShape>,
    /// Fixed walls.
    pub walls: Vec<WallShape>,
    /// Named bodies (structures whose loads are measured); they must not overlap the fluid
    /// regions, the walls or each other.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub bodies: Vec<super::bodies::BodySpec>,
}

/// A fluid region: exactly one of `box` or `polygon`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FluidShape {
    /// An axis-aligned box.
    #[serde(rename = "box")]
    pub box_: Option<BoxSpec>,
    /// A closed polygon, vertices [x, z].
    pub polygon: Option<Vec<[f64; 2]>>,
    /// Still surface for the hydrostatic initial density [m]; default the region's top.
    pub surface: Option<f64>,
    /// Where the rows start: on the lattice (default, docs/physics.md §3.3) or compressed to
    /// hydrostatic equilibrium.
    pub rows: Rows,
}

/// How a fluid region's rows are placed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rows {
    /// dp apart on the lattice, with the hydrostatic density (docs/physics.md §3.3, as
    /// DualSPHysics). The volumes m / rho then fall short of dp^2 with depth, the rows close up as
    /// the run starts, and continuity adds that compression to a density that already held it: the
    /// settled pressure exceeds the weight of the water above (by 2.5 % near the bed of a 0.5 m
    /// still tank at coefsound 10).
    #[default]
    Lattice,
    /// Rows moved down to `dp rho0 / rho` apart (same densities): the column starts in
    /// equilibrium, every row's pressure is the weight of the water above it, and the top lies
    /// `g depth^2 / (2 c0^2)` below the region's surface. Each column's contiguous run of rows
    /// is compressed towards its own lowest row (the bed, a beach's step, an obstacle's top).
    Hydrostatic,
}

/// Which side of a polyline its wall lies on, walking from the first vertex to the last.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// Right of the direction of travel.
    #[default]
    Right,
    /// Left of the direction of travel.
    Left,
}

/// A fixed wall: exactly one of `box` (filled) or `polyline` (the wall's interface, with
/// `layers` particle layers on `side`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WallShape {
    /// A box filled with boundary particles.
    #[serde(rename = "box")]
    pub box_: Option<BoxSpec>,
    /// The wall's interface as a polyline [x, z].
    pub polyline: Option<Vec<[f64; 2]>>,
    /// Layers behind a polyline (default ceil(2h/dp)).
    pub layers: Option<u32>,
    /// Side of the polyline the wall lies on.
    pub side: Side,
}
