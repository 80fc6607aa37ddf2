//! Lattice fill of geometry primitives (docs/physics.md §1.1 and §3.3).
//!
//! Every particle sits on one global lattice, `x = (i + 1/2) dp`, `z = (j + 1/2) dp`, so that a
//! wall whose interface lies on a multiple of dp has its particles at dp/2, 3dp/2, ... behind it
//! and the fluid at dp/2, 3dp/2, ... in front: the interface is dp/2 beyond the outer layer.
//! Lattice points are keyed by their integer indices, so two primitives never put two particles
//! on one spot; boundary particles win over fluid.

use crate::geometry::{bounds, in_polygon, WallLine};
use flume_core::case::Rows;
use flume_core::eos::{hydrostatic_density, hydrostatic_row_height};
use flume_core::particles::{Kind, ParticleSet};
use std::collections::{HashMap, HashSet};

/// A region of the plane.
#[derive(Debug, Clone)]
pub enum Region {
    /// Axis-aligned box (min, max).
    Box([f64; 2], [f64; 2]),
    /// Closed polygon.
    Polygon(Vec<[f64; 2]>),
}

impl Region {
    /// Whether `p` is strictly inside.
    pub fn contains(&self, p: [f64; 2]) -> bool {
        match self {
            Region::Box(lo, hi) => p[0] > lo[0] && p[0] < hi[0] && p[1] > lo[1] && p[1] < hi[1],
            Region::Polygon(poly) => in_polygon(poly, p),
        }
    }

    /// Bounding box (min, max).
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        match self {
            Region::Box(lo, hi) => (*lo, *hi),
            Region::Polygon(poly) => bounds(poly),
        }
    }
}

/// Fluid in a region, hydrostatic under a still surface at `surface`.
#[derive(Debug, Clone)]
pub struct FluidRegion {
    /// Where the fluid is.
    pub region: Region,
    /// Still surface for the initial density [m].
    pub surface: f64,
    /// How the rows are placed.
    pub rows: Rows,
}

/// A boundary primitive.
#[derive(Debug, Clone)]
pub enum Wall {
    /// A region filled with boundary particles of a kind (fixed, or moving for the paddle).
    /// Its particles' normals point through the box face facing the fluid: the given
    /// axis-aligned unit direction, or the nearest face when None.
    Solid(Region, Kind, Option<[f64; 2]>),
    /// A fixed wall behind an interface polyline, `layers` particles thick.
    Line(WallLine, u32),
    /// A named body (its index among the scene's bodies): a region filled with boundary
    /// particles of its kind (fixed, or moving for a floating body) whose normals point to the
    /// nearest point of its outline. Bodies come after the other walls, so each body's
    /// particles are one run of ids (among the fixed, or the moving after the paddle's).
    Body(Region, usize, Kind),
}

/// Everything to fill.
#[derive(Debug, Clone)]
pub struct Scene {
    /// Lattice spacing [m].
    pub dp: f64,
    /// Fluid regions.
    pub fluid: Vec<FluidRegion>,
    /// Walls; earlier walls win where two overlap.
    pub walls: Vec<Wall>,
}

impl Scene {
    /// The highest still surface of the fluid regions (minus infinity without fluid): a
    /// floating body's particles start at the hydrostatic density under it, and its `density`
    /// is taken relative to the still water under it (docs/physics.md §6.7).
    pub fn still_surface(&self) -> f64 {
        self.fluid
            .iter()
            .map(|f| f.surface)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// Constants the fill needs for the initial density.
#[derive(Debug, Clone, Copy)]
pub struct DensityLaw {
    /// rho0 [kg/m^3].
    pub rho0: f64,
    /// g [m/s^2].
    pub g: f64,
    /// Tait B [Pa].
    pub b: f64,
    /// Tait gamma.
    pub gamma: f64,
}

impl DensityLaw {
    /// The still water of this law under `surface`.
    pub fn still_water(&self, surface: f64) -> flume_core::eos::StillWater {
        flume_core::eos::StillWater {
            rho0: self.rho0,
            g: self.g,
            b: self.b,
            gamma: self.gamma,
            surface,
        }
    }
}

type Key = (i64, i64);

fn index_range(lo: f64, hi: f64, dp: f64) -> std::ops::RangeInclusive<i64> {
    ((lo / dp - 0.5).floor() as i64)..=((hi / dp - 0.5).ceil() as i64)
}

fn point(k: Key, dp: f64) -> [f64; 2] {
    [(k.0 as f64 + 0.5) * dp, (k.1 as f64 + 0.5) * dp]
}

fn lattice_in(lo: [f64; 2], hi: [f64; 2], dp: f64) -> impl Iterator<Item = Key> {
    let xs = index_range(lo[0], hi[0], dp);
    index_range(lo[1], hi[1], dp).flat_map(move |j| xs.clone().map(move |i| (i, j)))
}

/// Tolerance for "on the line" tests, relative to dp.
const EPS: f64 = 1e-9;

/// Fills the scene: boundary particles (fixed first, then moving) followed by fluid, ids in
/// that order.
pub fn fill(scene: &Scene, law: DensityLaw) -> Filled {
    let dp = scene.dp;
    let mut taken: HashSet<Key> = HashSet::new();
    // (a u32 body index keeps an entry at 40 bytes, as without bodies: crates/gencase/tests/alloc_bound.rs)
    let mut walls: Vec<(Key, Kind, [f64; 2], u32)> = Vec::new();
    let mut nbodies = 0;
    for wall in &scene.walls {
        match wall {
            Wall::Body(region, b, kind) => {
                nbodies = nbodies.max(b + 1);
                let (lo, hi) = region.bounds();
                for k in lattice_in(lo, hi, dp) {
                    let p = point(k, dp);
                    if region.contains(p) && taken.insert(k) {
                        let n = match region {
                            Region::Box(lo, hi) => body_box_normal(*lo, *hi, p),
                            Region::Polygon(poly) => {
                                let c = closest_on_outline(poly, p);
                                [c[0] - p[0], c[1] - p[1]]
                            }
                        };
                        walls.push((k, *kind, n, *b as u32));
                    }
                }
            }
            Wall::Solid(region, kind, facing) => {
                let (lo, hi) = region.bounds();
                for k in lattice_in(lo, hi, dp) {
                    let p = point(k, dp);
                    if region.contains(p) && taken.insert(k) {
                        let n = match region {
                            Region::Box(lo, hi) => box_normal(*lo, *hi, p, *facing),
                            Region::Polygon(_) => [0.0, 0.0],
                        };
                        walls.push((k, *kind, n, NO_BODY));
                    }
                }
            }
            Wall::Line(line, layers) => {
                let t = *layers as f64 * dp;
                let (lo, hi) = line.bounds();
                let lo = [lo[0] - t - dp, lo[1] - t - dp];
                let hi = [hi[0] + t + dp, hi[1] + t + dp];
                for k in lattice_in(lo, hi, dp) {
                    let p = point(k, dp);
                    let (d, c) = line.closest(p);
                    if d > EPS * dp && d <= t + EPS * dp && taken.insert(k) {
                        walls.push((k, Kind::Fixed, [c[0] - p[0], c[1] - p[1]], NO_BODY));
                    }
                }
            }
        }
    }
    let mut fluid: Vec<(Key, usize)> = Vec::new();
    for (r, fr) in scene.fluid.iter().enumerate() {
        let (lo, hi) = fr.region.bounds();
        for k in lattice_in(lo, hi, dp) {
            let p = point(k, dp);
            if !fr.region.contains(p) || taken.contains(&k) || inside_a_wall(scene, p) {
                continue;
            }
            taken.insert(k);
            fluid.push((k, r));
        }
    }
    let mut set = ParticleSet::default();
    let mut normals = Vec::with_capacity(walls.len() + fluid.len());
    let rho0 = law.rho0 as f32;
    let mut bodies = vec![(u32::MAX, 0u32); nbodies];
    // A floating body's particles start at the hydrostatic density of their depth under the
    // highest still surface (DBC particles change density only as the fluid moves against
    // them: at rho0 the body would first sink until the water compressed them, docs/physics.md
    // §6.7); every other boundary particle at rho0.
    let surface = scene.still_surface();
    for kind in [Kind::Fixed, Kind::Moving] {
        for (k, _, n, b) in walls.iter().filter(|(_, kk, _, _)| *kk == kind) {
            let mut rho = rho0;
            if *b != NO_BODY {
                let e = &mut bodies[*b as usize];
                e.0 = e.0.min(set.len() as u32);
                e.1 += 1;
                if kind == Kind::Moving && surface.is_finite() {
                    let z = point(*k, dp)[1];
                    rho = hydrostatic_density(z, surface, law.rho0, law.g, law.b, law.gamma) as f32;
                }
            }
            set.push(point(*k, dp), rho, kind);
            normals.push([n[0] as f32, n[1] as f32]);
        }
    }
    // For compressed rows: the lowest row of each contiguous run of rows in a (region,
    // column) (the fill walks each region row by row upwards, so a column's rows come in
    // increasing order): the bed, the beach's step under the column, or an obstacle's top.
    let mut run: HashMap<(usize, i64), (i64, i64)> = HashMap::new(); // (last row, run start)
    let starts: Vec<i64> = fluid
        .iter()
        .map(|&(k, r)| {
            let e = run.entry((r, k.0)).or_insert((k.1, k.1));
            if k.1 != e.0 + 1 {
                e.1 = k.1;
            }
            e.0 = k.1;
            e.1
        })
        .collect();
    for ((k, r), start) in fluid.into_iter().zip(starts) {
        let fr = &scene.fluid[r];
        let mut p = point(k, dp);
        let rho = hydrostatic_density(p[1], fr.surface, law.rho0, law.g, law.b, law.gamma);
        if fr.rows == Rows::Hydrostatic {
            // compressed towards the run's lowest row's lower edge
            let base = start as f64 * dp;
            p[1] =
                hydrostatic_row_height(p[1], base, fr.surface, law.rho0, law.g, law.b, law.gamma);
        }
        set.push(p, rho as f32, Kind::Fluid);
        normals.push([0.0, 0.0]);
    }
    Filled {
        particles: set,
        normals,
        bodies,
    }
}

/// The body index of a wall particle that belongs to no body.
const NO_BODY: u32 = u32::MAX;

/// The nearest point to `p` on the closed polygon's outline.
fn closest_on_outline(poly: &[[f64; 2]], p: [f64; 2]) -> [f64; 2] {
    let n = poly.len();
    let mut best = (f64::INFINITY, p);
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dz * dz;
        let t = if len2 > 0.0 {
            (((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let c = [a[0] + t * dx, a[1] + t * dz];
        let d = (c[0] - p[0]).powi(2) + (c[1] - p[1]).powi(2);
        if d < best.0 {
            best = (d, c);
        }
    }
    best.1
}

/// The filled particles and, per particle, the boundary normal: the vector from a boundary
/// particle to the nearest point of its wall's interface (unit normal into the fluid times
/// the distance; the mDBC ghost node is at position + 2 normal). Zero for fluid.
#[derive(Debug, Clone)]
pub struct Filled {
    /// The particles.
    pub particles: ParticleSet,
    /// Boundary normals [m], one per particle.
    pub normals: Vec<[f32; 2]>,
    /// Per body of the scene (by its index): the first particle id and the particle count
    /// (`u32::MAX` and 0 for a body that got no particle).
    pub bodies: Vec<(u32, u32)>,
}

/// Vector from `p` inside the box to the box face facing `facing` (or the nearest face).
fn box_normal(lo: [f64; 2], hi: [f64; 2], p: [f64; 2], facing: Option<[f64; 2]>) -> [f64; 2] {
    let faces = [
        ([-1.0, 0.0], [lo[0] - p[0], 0.0]),
        ([1.0, 0.0], [hi[0] - p[0], 0.0]),
        ([0.0, -1.0], [0.0, lo[1] - p[1]]),
        ([0.0, 1.0], [0.0, hi[1] - p[1]]),
    ];
    let len = |v: [f64; 2]| v[0].abs() + v[1].abs();
    match facing {
        Some(dir) => faces
            .iter()
            .max_by(|a, b| {
                (a.0[0] * dir[0] + a.0[1] * dir[1]).total_cmp(&(b.0[0] * dir[0] + b.0[1] * dir[1]))
            })
            .map(|f| f.1)
            .unwrap(),
        None => faces
            .iter()
            .min_by(|a, b| len(a.1).total_cmp(&len(b.1)))
            .map(|f| f.1)
            .unwrap(),
    }
}

/// A box body's particle's interface vector: to its nearest face, and where two adjacent faces
/// are equally near (the corner particles and the box's diagonals) the sum of both, towards
/// the corner, so the normals keep the box's symmetry (the first of the faces, as
/// [`box_normal`] takes, gave the bottom face one particle more than the top and the right
/// face one more than the left: a net moment and heave under mDBC, #17).
fn body_box_normal(lo: [f64; 2], hi: [f64; 2], p: [f64; 2]) -> [f64; 2] {
    let faces = [
        [lo[0] - p[0], 0.0],
        [hi[0] - p[0], 0.0],
        [0.0, lo[1] - p[1]],
        [0.0, hi[1] - p[1]],
    ];
    let len = |v: &[f64; 2]| v[0].abs() + v[1].abs();
    let near = faces.iter().map(len).fold(f64::INFINITY, f64::min);
    let tol = 1e-9 * (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let tied: Vec<&[f64; 2]> = faces.iter().filter(|f| len(f) <= near + tol).collect();
    // x and z parts from one tied face each (two opposite faces tied: the first)
    let x = tied.iter().find(|f| f[0] != 0.0).map_or(0.0, |f| f[0]);
    let z = tied.iter().find(|f| f[1] != 0.0).map_or(0.0, |f| f[1]);
    [x, z]
}

/// Whether `p` is inside a wall primitive: in a solid region, or within a line wall's band
/// (on or behind its interface, up to its thickness and half a dp more).
fn inside_a_wall(scene: &Scene, p: [f64; 2]) -> bool {
    scene.walls.iter().any(|w| match w {
        Wall::Solid(region, _, _) | Wall::Body(region, _, _) => region.contains(p),
        Wall::Line(line, layers) => {
            let d = line.signed_distance(p);
            d > -EPS * scene.dp && d <= (*layers as f64 + 0.5) * scene.dp
        }
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use flume_core::case::Side;

    const LAW: DensityLaw = DensityLaw {
        rho0: 1000.0,
        g: 9.81,
        b: 196_200.0,
        gamma: 7.0,
    };

    /// A 1 m x 0.5 m box of water in a tank with walls `layers` deep (also used by the
    /// estimate's tests).
    pub(crate) fn tank(dp: f64, layers: u32) -> Scene {
        Scene {
            dp,
            fluid: vec![FluidRegion {
                region: Region::Box([0.0, 0.0], [1.0, 0.5]),
                surface: 0.5,
                rows: Rows::Lattice,
            }],
            walls: vec![Wall::Line(
                WallLine {
                    points: vec![[0.0, 0.8], [0.0, 0.0], [1.0, 0.0], [1.0, 0.8]],
                    side: Side::Right,
                },
                layers,
            )],
        }
    }

    #[test]
    fn tank_counts_match_area() {
        let dp = 0.02;
        let s = fill(&tank(dp, 4), LAW).particles;
        assert_eq!(s.count(Kind::Fluid), 50 * 25);
        // walls: two 4-column walls from z = 0 to 0.8 (40 rows), a bed 4 rows under the
        // width, and the two rounded outside corners (lattice points within 4 dp of the
        // corner: 4 + 4 + 3 + 2 = 13 each).
        assert_eq!(s.count(Kind::Fixed), 2 * 4 * 40 + 4 * 50 + 2 * 13);
        assert!(s.is_consistent());
    }

    #[test]
    fn layers_are_complete_and_interface_is_half_dp() {
        let dp = 0.02;
        let s = fill(&tank(dp, 4), LAW).particles;
        for col in 0..50 {
            let x = (col as f64 + 0.5) * dp;
            let mut zs: Vec<f64> = (0..s.len())
                .filter(|&i| s.kind[i] == Kind::Fixed && (s.pos[i][0] - x).abs() < 1e-9)
                .map(|i| s.pos[i][1])
                .collect();
            zs.sort_by(f64::total_cmp);
            assert_eq!(zs.len(), 4, "column {col}");
            for (l, z) in zs.iter().rev().enumerate() {
                assert!((z + (l as f64 + 0.5) * dp).abs() < 1e-9);
            }
        }
        let lowest = s
            .pos
            .iter()
            .zip(&s.kind)
            .filter(|(_, k)| **k == Kind::Fluid)
            .map(|(p, _)| p[1])
            .fold(f64::INFINITY, f64::min);
        assert!((lowest - dp / 2.0).abs() < 1e-12);
    }

    #[test]
    fn no_overlaps_and_spacing_at_least_dp() {
        let dp = 0.05;
        let mut scene = tank(dp, 3);
        // a sloping wall through the fluid's corner and an overlapping solid box
        scene.walls.push(Wall::Line(
            WallLine {
                points: vec![[0.5, 0.0], [1.0, 0.3]],
                side: Side::Right,
            },
            3,
        ));
        scene.walls.push(Wall::Solid(
            Region::Box([0.2, -0.1], [0.4, 0.1]),
            Kind::Fixed,
            None,
        ));
        let s = fill(&scene, LAW).particles;
        for i in 0..s.len() {
            for j in (i + 1)..s.len() {
                let d = ((s.pos[i][0] - s.pos[j][0]).powi(2) + (s.pos[i][1] - s.pos[j][1]).powi(2))
                    .sqrt();
                assert!(d > 0.999 * dp, "particles {i} and {j} only {d} apart");
            }
        }
        // no fluid under the slope or inside the box
        for i in 0..s.len() {
            let p = s.pos[i];
            if s.kind[i] == Kind::Fluid {
                // within the slope's wall band (3 layers and half a dp)
                let below = (0.6 * (p[0] - 0.5) - p[1]) / (1.0f64 + 0.36).sqrt();
                assert!(
                    !(p[0] > 0.5 && p[0] < 1.0 && below > -1e-9 && below <= 3.5 * dp),
                    "fluid in the slope at {p:?}"
                );
                assert!(
                    !(p[0] > 0.2 && p[0] < 0.4 && p[1] < 0.1),
                    "fluid in the box at {p:?}"
                );
            }
        }
    }

    #[test]
    fn normals_point_to_the_interface() {
        let dp = 0.02;
        let f = fill(&tank(dp, 4), LAW);
        let s = &f.particles;
        for i in 0..s.len() {
            let (p, n) = (s.pos[i], f.normals[i]);
            let ghost = [p[0] + 2.0 * n[0] as f64, p[1] + 2.0 * n[1] as f64];
            if s.kind[i] == Kind::Fluid {
                assert_eq!(n, [0.0, 0.0]);
            } else if p[0] > 0.0 && p[0] < 1.0 {
                // under the bed: straight up to z = 0, ghost mirrored into the fluid
                assert!(
                    n[0].abs() < 1e-7 && (n[1] as f64 + p[1]).abs() < 1e-6,
                    "{p:?} {n:?}"
                );
                assert!((ghost[1] + p[1]).abs() < 1e-6);
            } else if p[1] > 0.0 && p[0] < 0.0 {
                assert!((n[0] as f64 + p[0]).abs() < 1e-6 && n[1].abs() < 1e-7);
            } else if p[0] < 0.0 && p[1] < 0.0 {
                // outside corner: diagonal, towards the corner
                assert!(n[0] > 0.0 && n[1] > 0.0);
            }
        }
        // a paddle-like box facing +x
        let n = box_normal([-0.08, 0.0], [0.0, 2.0], [-0.05, 0.01], Some([1.0, 0.0]));
        assert!((n[0] - 0.05).abs() < 1e-12 && n[1] == 0.0);
        let n = box_normal([0.0, 0.0], [1.0, 1.0], [0.9, 0.5], None);
        assert!((n[0] - 0.1).abs() < 1e-12);
        // a box body's corner and diagonal particles point to the corner
        let (lo, hi) = ([0.0, 0.0], [0.1, 0.1]);
        assert_eq!(body_box_normal(lo, hi, [0.005, 0.005]), [-0.005, -0.005]);
        let n = body_box_normal(lo, hi, [0.095, 0.095]);
        assert!(
            (n[0] - 0.005).abs() < 1e-15 && (n[1] - 0.005).abs() < 1e-15,
            "{n:?}"
        );
        let n = body_box_normal(lo, hi, [0.015, 0.055]);
        assert!((n[0] + 0.015).abs() < 1e-15 && n[1] == 0.0);
    }

    #[test]
    fn hydrostatic_initial_density() {
        let s = fill(&tank(0.02, 4), LAW).particles;
        for i in 0..s.len() {
            let expect = if s.kind[i] == Kind::Fluid {
                hydrostatic_density(s.pos[i][1], 0.5, 1000.0, 9.81, LAW.b, 7.0)
            } else {
                1000.0
            };
            assert!((s.rho[i] as f64 - expect).abs() < 1e-3);
        }
    }

    #[test]
    fn hydrostatic_rows_compress_each_column_towards_its_bottom() {
        // A tank with a beach-like slope on the right (columns start at different heights)
        // and an obstacle inside the water on the left (columns broken by it).
        let dp = 0.02;
        let mut scene = tank(dp, 4);
        scene.walls.insert(
            0,
            Wall::Solid(
                Region::Polygon(vec![[0.6, 0.0], [1.0, 0.0], [1.0, 0.3]]),
                Kind::Fixed,
                None,
            ),
        );
        scene.walls.insert(
            0,
            Wall::Solid(Region::Box([0.2, 0.2], [0.3, 0.3]), Kind::Fixed, None),
        );
        let flat = fill(&scene, LAW).particles;
        scene.fluid[0].rows = Rows::Hydrostatic;
        let packed = fill(&scene, LAW).particles;
        assert_eq!(flat.len(), packed.len());
        // Lattice keys of the fluid.
        let key = |p: [f64; 2]| ((p[0] / dp).floor() as i64, (p[1] / dp).floor() as i64);
        let fluid: HashSet<(i64, i64)> = (0..flat.len())
            .filter(|&i| flat.kind[i] == Kind::Fluid)
            .map(|i| key(flat.pos[i]))
            .collect();
        let (mut moved, mut starts, mut over) = (0.0f64, 0, 0);
        for i in (0..flat.len()).filter(|&i| flat.kind[i] == Kind::Fluid) {
            let (z, zp) = (flat.pos[i][1], packed.pos[i][1]);
            assert_eq!(flat.pos[i][0], packed.pos[i][0]);
            // Same density (by lattice depth), the row only moves down, by at most the
            // column's compression (0.5 m of water with the flume's B here: under 1 mm).
            assert_eq!(flat.rho[i], packed.rho[i]);
            assert!(zp <= z && z - zp < 0.001, "z {z} -> {zp}");
            moved = moved.max(z - zp);
            // Every run of rows is compressed towards its own bottom: its lowest row (on the
            // slope, on the obstacle's top) stays on the lattice within a hundredth of dp.
            let (kx, kz) = key(flat.pos[i]);
            if !fluid.contains(&(kx, kz - 1)) {
                starts += 1;
                over += usize::from(kz > 0);
                assert!(
                    z - zp < 0.01 * dp,
                    "lowest row of a run at {:?} -> {zp}",
                    flat.pos[i]
                );
            }
        }
        // 50 columns, and runs that start above the bed: on the slope and on the obstacle
        assert!(
            starts > 50 && over > 5,
            "{starts} runs, {over} above the bed"
        );
        // The top row of the flat part drops by about g d^2 / (2 c0^2), c0^2 = gamma B / rho0.
        let expect = 9.81 * 0.25 / (2.0 * 7.0 * LAW.b / 1000.0);
        assert!(
            (moved / expect - 1.0).abs() < 0.05,
            "top moved {moved} vs {expect}"
        );
    }
}
