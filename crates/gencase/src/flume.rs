//! The high-level `flume:` section compiled to primitives: a piston paddle at x = 0 (moving
//! boundary), a bed from behind the paddle's back stroke to the beach, a plane beach, and an
//! end wall where the beach stays under water.

use crate::fill::{FluidRegion, Region, Scene, Wall};
use crate::geometry::WallLine;
use flume_core::case::{CaseError, FlumeSpec, Side};
use flume_core::particles::Kind;
use flume_core::resolve::PaddleMotion;
use std::path::Path;

/// The flume as primitives, with its paddle and the extent of everything that moves.
#[derive(Debug, Clone)]
pub struct CompiledFlume {
    /// Primitives to fill.
    pub scene: Scene,
    /// The paddle's motion.
    pub paddle: PaddleMotion,
    /// The paddle's signal for the case directory (`paddle_signal.csv`), if any.
    pub signal: Option<String>,
    /// How far the moving particles travel in x, at most \[m\] (the domain check).
    pub reach: f64,
    /// Extent of the geometry including the paddle's whole path (min, max).
    pub extent: ([f64; 2], [f64; 2]),
    /// Warnings for the user.
    pub warnings: Vec<String>,
}

/// Compiles the flume; `layers` boundary layers, spacing `dp`, gravity `g`, smoothing length
/// `h`. Errors name the field in `text` of `file`.
pub fn compile(
    f: &FlumeSpec,
    dp: f64,
    layers: u32,
    g: f64,
    h: f64,
    file: &Path,
    text: &str,
) -> Result<CompiledFlume, CaseError> {
    let err = |field: &str, msg: String| CaseError::at_field(file, text, field, msg);
    let motion = crate::wavemaker::compile(f, dp, g, file, text)?;
    let [back_reach, excursion] = crate::wavemaker::reach(f, motion.range);
    let thickness = layers as f64 * dp;
    let mut warnings = motion.warnings.clone();

    if excursion >= f.flat_length {
        return Err(motion.stroke_field.error(
            file,
            text,
            true,
            format!(
                "the paddle's stroke (up to {excursion:.3} m forward) reaches the beach at x = {} m",
                f.flat_length
            ),
        ));
    }
    let excursion = excursion.max(back_reach);
    let needed_back = excursion + thickness + 2.0 * h;
    let back = match f.back_length {
        Some(b) if b < back_reach + thickness => {
            let msg = format!(
                "the paddle leaves the tank: its back stroke reaches x = {:.3} m (stroke {back_reach:.3} m plus {thickness:.3} m of paddle), behind the bed's end at x = -{b} m",
                -(back_reach + thickness)
            );
            return Err(
                if matches!(motion.stroke_field, crate::wavemaker::StrokeField::File(..)) {
                    motion.stroke_field.error(file, text, false, msg)
                } else {
                    err("flume.back_length", msg)
                },
            );
        }
        Some(b) => b,
        None => needed_back,
    };
    // Snap the bed's back end to the lattice.
    let back = (back / dp).ceil() * dp;

    let beach_top = f.beach.slope * f.beach.length;
    let x_beach = f.flat_length + f.beach.length;
    let x_end = f.length.unwrap_or(x_beach).max(x_beach);
    let mut bed = vec![[-back, 0.0], [f.flat_length, 0.0]];
    if f.beach.length > 0.0 {
        bed.push([x_beach, beach_top]);
    }
    if x_end > x_beach {
        bed.push([x_end, beach_top]);
    }
    let dry_beach = beach_top > f.depth;
    if !dry_beach {
        // The water reaches the end: close the flume with a vertical wall.
        bed.push([x_end, f.paddle.height]);
        warnings.push(format!(
            "the beach ends at z = {beach_top:.3} m, under the still water (d = {} m): an end wall closes the flume at x = {x_end} m (waves reflect)",
            f.depth
        ));
    }
    let fluid_poly = if dry_beach {
        let xc = f.flat_length + f.depth / f.beach.slope;
        vec![
            [0.0, 0.0],
            [f.flat_length, 0.0],
            [xc, f.depth],
            [0.0, f.depth],
        ]
    } else {
        let mut poly = vec![[0.0, 0.0], [f.flat_length, 0.0], [x_beach, beach_top]];
        if x_end > x_beach {
            poly.push([x_end, beach_top]);
        }
        poly.extend([[x_end, f.depth], [0.0, f.depth]]);
        poly
    };
    // The paddle: a plate of boundary layers up to its height; a flap hinged above the bed
    // stands on a fixed wall below its hinge (nothing moves there, docs/physics.md §8.6.2).
    let mut walls = Vec::new();
    match (f.paddle.kind, f.paddle.hinge) {
        (flume_core::case::PaddleKind::Flap, Some(l)) if l > 0.0 => {
            let l = l.min(f.paddle.height);
            walls.push(Wall::Solid(
                Region::Box([-thickness, 0.0], [0.0, l]),
                Kind::Fixed,
                Some([1.0, 0.0]),
            ));
            walls.push(Wall::Solid(
                Region::Box([-thickness, l], [0.0, f.paddle.height]),
                Kind::Moving,
                Some([1.0, 0.0]),
            ));
        }
        _ => walls.push(Wall::Solid(
            Region::Box([-thickness, 0.0], [0.0, f.paddle.height]),
            Kind::Moving,
            Some([1.0, 0.0]),
        )),
    }
    walls.push(Wall::Line(
        WallLine {
            points: bed,
            side: Side::Right,
        },
        layers,
    ));
    let scene = Scene {
        dp,
        fluid: vec![FluidRegion {
            region: Region::Polygon(fluid_poly),
            surface: f.depth,
            rows: flume_core::case::Rows::Lattice,
        }],
        walls,
    };

    warnings.extend(motion_warnings(f, &motion, dp, excursion));
    let top = f.paddle.height.max(beach_top);
    let extent = ([-back, -(thickness + dp)], [x_end, top]);
    Ok(CompiledFlume {
        scene,
        paddle: motion.paddle,
        signal: motion.signal,
        reach: excursion,
        extent,
        warnings,
    })
}

/// The warnings on the wave the paddle makes: its height in dp, the flat bed's length in
/// wavelengths, the stroke against the flat bed.
fn motion_warnings(
    f: &FlumeSpec,
    motion: &crate::wavemaker::Motion,
    dp: f64,
    excursion: f64,
) -> Vec<String> {
    let mut warnings = Vec::new();
    let height = motion.height;
    if height > 0.0 && height / dp < 10.0 {
        warnings.push(format!(
            "H/dp = {:.1} < 10: the wave is resolved by fewer than 10 particles over its height",
            height / dp
        ));
    }
    let wavelength = motion.paddle.wavelength;
    let periodic = !matches!(
        motion.paddle.source,
        flume_core::paddle::MotionSource::Solitary | flume_core::paddle::MotionSource::File
    );
    if periodic && f.flat_length < 2.0 * wavelength {
        warnings.push(format!(
            "the flat bed ({} m) is shorter than two wavelengths ({:.2} m): the wave has little room to form before the beach",
            f.flat_length,
            2.0 * wavelength
        ));
    }
    let stroke = match &motion.paddle.law {
        flume_core::paddle::PaddleLaw::Regular(l) => l.stroke,
        _ => excursion,
    };
    if stroke > 0.1 * f.flat_length {
        warnings.push(format!(
            "the paddle's stroke ({stroke:.3} m) is over a tenth of the flat bed"
        ));
    }
    warnings
}
