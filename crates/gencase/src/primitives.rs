//! The `geometry:` section (fluid boxes and polygons, wall boxes and polylines) as a scene.

use crate::fill::{FluidRegion, Region, Scene, Wall};
use crate::geometry::WallLine;
use flume_core::case::{CaseError, Geometry};
use flume_core::particles::Kind;
use std::path::Path;

/// The scene of the primitives and the still-water height for c0 (highest surface minus the
/// lowest fluid).
pub fn compile(
    g: &Geometry,
    dp: f64,
    default_layers: u32,
    file: &Path,
    text: &str,
) -> Result<(Scene, f64), CaseError> {
    let mut fluid = Vec::new();
    for s in &g.fluid {
        let region = match (&s.box_, &s.polygon) {
            (Some(b), _) => Region::Box(b.min, b.max),
            (_, Some(p)) => Region::Polygon(p.clone()),
            _ => unreachable!("validated: exactly one shape"),
        };
        let surface = s.surface.unwrap_or_else(|| region.bounds().1[1]);
        fluid.push(FluidRegion {
            region,
            surface,
            rows: s.rows,
        });
    }
    let mut walls = Vec::new();
    let mut wall_top = f64::NEG_INFINITY;
    let (mut wlo, mut whi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut grow = |(a, b): ([f64; 2], [f64; 2])| {
        for k in 0..2 {
            wlo[k] = wlo[k].min(a[k]);
            whi[k] = whi[k].max(b[k]);
        }
    };
    for s in &g.walls {
        match (&s.box_, &s.polyline) {
            (Some(b), _) => {
                wall_top = wall_top.max(b.max[1]);
                grow((b.min, b.max));
                walls.push(Wall::Solid(Region::Box(b.min, b.max), Kind::Fixed, None));
            }
            (_, Some(p)) => {
                let line = WallLine {
                    points: p.clone(),
                    side: s.side,
                };
                wall_top = wall_top.max(line.bounds().1[1]);
                grow(line.bounds());
                walls.push(Wall::Line(line, s.layers.unwrap_or(default_layers)));
            }
            _ => unreachable!("validated: exactly one shape"),
        }
    }
    let top = fluid
        .iter()
        .map(|f| f.surface)
        .fold(f64::NEG_INFINITY, f64::max);
    let bottom = fluid
        .iter()
        .map(|f| f.region.bounds().0[1])
        .fold(f64::INFINITY, f64::min);
    if !g.walls.is_empty() && top > wall_top {
        return Err(CaseError::at_field(
            file,
            text,
            "geometry.fluid",
            format!("the water (up to z = {top} m) is above the walls (top z = {wall_top} m)"),
        ));
    }
    if !g.walls.is_empty() {
        // Water beside or below every wall has nothing to hold it: it would flow out of the
        // tank (and the domain) at once.
        let tol = 1e-9 * dp;
        for (i, f) in fluid.iter().enumerate() {
            let (lo, hi) = f.region.bounds();
            if lo[0] < wlo[0] - tol || hi[0] > whi[0] + tol || lo[1] < wlo[1] - tol {
                return Err(CaseError::at_field(
                    file,
                    text,
                    "geometry.fluid",
                    format!(
                        "fluid region {} (x [{}, {}], z [{}, {}] m) reaches outside the walls (x [{}, {}] m, bottom z = {} m): the water would flow out of the tank",
                        i + 1,
                        lo[0],
                        hi[0],
                        lo[1],
                        hi[1],
                        wlo[0],
                        whi[0],
                        wlo[1]
                    ),
                ));
            }
        }
    }
    Ok((Scene { dp, fluid, walls }, (top - bottom).max(dp)))
}
