//! Named structures in the flow (`geometry.bodies`, `flume.bodies`): a name, a box or a
//! polygon, and how the body moves (only `fixed` today). gencase fills each with boundary
//! particles (docs/case_format.md); the solver writes the loads on each to
//! `gauges/forces.csv` (docs/physics.md §6.6).

use super::checks::{check_box, check_polygon, finite2};
use super::geometry::BoxSpec;
use crate::error::CaseError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// How a body moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BodyMotion {
    /// Held in place: a structure whose loads are measured.
    #[default]
    Fixed,
    /// Moved by the fluid's forces (not yet supported: refused with a message).
    Floating,
}

/// A named body: exactly one of `box` or `polygon`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BodySpec {
    /// Its name (the columns of `gauges/forces.csv`; letters, digits, `_` and `-`).
    pub name: String,
    /// An axis-aligned box filled with boundary particles.
    #[serde(rename = "box")]
    pub box_: Option<BoxSpec>,
    /// A closed polygon [x, z] filled with boundary particles.
    pub polygon: Option<Vec<[f64; 2]>>,
    /// How it moves: `fixed` (the default; `floating` is not yet supported).
    pub motion: BodyMotion,
}

impl BodySpec {
    /// The outline as a closed polygon (a box's four corners counter-clockwise).
    pub fn outline(&self) -> Vec<[f64; 2]> {
        match (&self.box_, &self.polygon) {
            (Some(b), _) => vec![b.min, [b.max[0], b.min[1]], b.max, [b.min[0], b.max[1]]],
            (_, Some(p)) => p.clone(),
            _ => Vec::new(),
        }
    }

    /// The outline's area [m^2 per metre width] and centroid [x, z] (the shoelace formulas).
    pub fn area_centre(&self) -> (f64, [f64; 2]) {
        area_centre(&self.outline())
    }
}

/// Area and centroid of a closed polygon (shoelace; the area's sign dropped). A degenerate
/// polygon gives area 0 and the vertices' mean.
pub fn area_centre(p: &[[f64; 2]]) -> (f64, [f64; 2]) {
    let n = p.len();
    let (mut a2, mut cx, mut cz) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (q, r) = (p[i], p[(i + 1) % n]);
        let c = q[0] * r[1] - r[0] * q[1];
        a2 += c;
        cx += (q[0] + r[0]) * c;
        cz += (q[1] + r[1]) * c;
    }
    if a2.abs() < 1e-300 || n == 0 {
        let m = n.max(1) as f64;
        let sx = p.iter().map(|q| q[0]).sum::<f64>() / m;
        let sz = p.iter().map(|q| q[1]).sum::<f64>() / m;
        return (0.0, [sx, sz]);
    }
    ((a2 / 2.0).abs(), [cx / (3.0 * a2), cz / (3.0 * a2)])
}

/// A moment point of `gauges.moments`: the loads' moment on `body` is taken about `about`
/// instead of the body's centre.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MomentPoint {
    /// The body's name.
    pub body: String,
    /// The point [x, z] [m].
    pub about: [f64; 2],
}

/// An overtopping section of `gauges.overtopping`: the vertical section at `x` above `z_min`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OvertoppingSection {
    /// The section's x [m].
    pub x: f64,
    /// Only fluid above this height counts [m].
    pub z_min: f64,
}

/// Whether `name` may name a body: not empty, at most 64 characters of letters, digits, `_`
/// and `-` (it goes into CSV headers and messages).
fn name_ok(name: &str) -> bool {
    !name.is_empty()
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

/// Checks a body list (`list`: its field, `geometry.bodies` or `flume.bodies`): names valid
/// and distinct, exactly one valid shape each, a polygon with an area, motion `fixed`.
pub fn check_bodies(
    file: &Path,
    text: &str,
    list: &str,
    bodies: &[BodySpec],
) -> Result<(), CaseError> {
    let err = |key: &str, msg: String| {
        Err(CaseError::at_field(
            file,
            text,
            &format!("{list}.{key}"),
            msg,
        ))
    };
    for (i, b) in bodies.iter().enumerate() {
        if !name_ok(&b.name) {
            return err(
                "name",
                format!(
                    "body {}: `{}` is not a body name: give 1 to 64 letters, digits, `_` or `-`",
                    i + 1,
                    b.name
                ),
            );
        }
        if bodies[..i].iter().any(|o| o.name == b.name) {
            return err(
                "name",
                format!("body {}: the name `{}` is given twice", i + 1, b.name),
            );
        }
        match (&b.box_, &b.polygon) {
            (Some(bx), None) => check_box(file, text, &format!("{list}.box"), i, bx)?,
            (None, Some(p)) => {
                check_polygon(file, text, &format!("{list}.polygon"), i, p, 3)?;
                if b.area_centre().0 <= 0.0 {
                    return err(
                        "polygon",
                        format!("body {} (`{}`): the polygon has no area", i + 1, b.name),
                    );
                }
            }
            _ => {
                return err(
                    "box",
                    format!(
                        "body {} (`{}`) needs exactly one of `box` or `polygon`",
                        i + 1,
                        b.name
                    ),
                )
            }
        }
        if b.motion == BodyMotion::Floating {
            return err(
                "motion",
                format!(
                    "body {} (`{}`): floating bodies are not yet supported: use `motion: fixed`",
                    i + 1,
                    b.name
                ),
            );
        }
    }
    Ok(())
}

/// Checks the moment points against the bodies' names and the sections' numbers.
pub fn check_moments(
    file: &Path,
    text: &str,
    moments: &[MomentPoint],
    names: &[&str],
) -> Result<(), CaseError> {
    for (i, m) in moments.iter().enumerate() {
        if !names.contains(&m.body.as_str()) {
            let hint = crate::locate::nearest(&m.body, names)
                .map(|n| format!("; did you mean `{n}`?"))
                .unwrap_or_default();
            let known = if names.is_empty() {
                "the case has no bodies".to_string()
            } else {
                format!("the bodies are {}", names.join(", "))
            };
            return Err(CaseError::at_field(
                file,
                text,
                "gauges.moments.body",
                format!(
                    "moment point {}: no body is named `{}`{hint} ({known})",
                    i + 1,
                    m.body
                ),
            ));
        }
        if !finite2(&m.about) {
            return Err(CaseError::at_field(
                file,
                text,
                "gauges.moments.about",
                format!("moment point {}: [x, z] must be finite numbers", i + 1),
            ));
        }
        if moments[..i].iter().any(|o| o.body == m.body) {
            return Err(CaseError::at_field(
                file,
                text,
                "gauges.moments.body",
                format!(
                    "moment point {}: body `{}` has a moment point already",
                    i + 1,
                    m.body
                ),
            ));
        }
    }
    Ok(())
}
