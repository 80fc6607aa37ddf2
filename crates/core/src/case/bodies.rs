//! Named structures in the flow (`geometry.bodies`, `flume.bodies`): a name, a box or a
//! polygon, and how the body moves (`fixed`, or `floating` with its mass, inertia, centre and
//! free degrees of freedom). gencase fills each with boundary particles (docs/case_format.md);
//! the solver writes the loads on each to `gauges/forces.csv` (docs/physics.md §6.6) and moves
//! the floating ones as rigid bodies (§6.7).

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
    /// Moved by the fluid's forces and gravity as a rigid body (docs/physics.md §6.7).
    Floating,
}

/// A rigid body's degree of freedom in the x-z plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Dof {
    /// Translation along x.
    Surge,
    /// Translation along z.
    Heave,
    /// Rotation about the y axis through the centre (counter-clockwise positive).
    Pitch,
}

/// Every degree of freedom, the default of `dofs`.
pub const ALL_DOFS: [Dof; 3] = [Dof::Surge, Dof::Heave, Dof::Pitch];

/// A floating body's rigid-body constants, per metre width, as gencase records them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidSpec {
    /// Mass [kg/m].
    pub mass: f64,
    /// Moment of inertia about `centre` [kg m^2/m].
    pub inertia: f64,
    /// The centre the body turns about and whose motion is reported [x, z] [m].
    pub centre: [f64; 2],
    /// The free degrees of freedom (the others are held at their initial value).
    pub dofs: Vec<Dof>,
    /// The time [s] the body is held in place at the start while the fluid settles, then let
    /// go (0: free from the start).
    #[serde(default)]
    pub hold: f64,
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
    /// How it moves: `fixed` (the default) or `floating`.
    pub motion: BodyMotion,
    /// Floating: its mass per metre width [kg/m] (or give `density`).
    pub mass: Option<f64>,
    /// Floating: its uniform density [kg/m^3] (or give `mass`).
    pub density: Option<f64>,
    /// Floating: its moment of inertia about `centre` [kg m^2/m] (default: the mass spread
    /// uniformly over the outline).
    pub inertia: Option<f64>,
    /// Floating: the centre [x, z] [m] it turns about (default: the outline's centroid).
    pub centre: Option<[f64; 2]>,
    /// Floating: the free degrees of freedom (default: all three, `[surge, heave, pitch]`).
    pub dofs: Option<Vec<Dof>>,
    /// Floating: hold the body in place for the first `hold` seconds, while the fluid's
    /// start-up transient passes, then let it go [s] (default 0, free from the start).
    pub hold: Option<f64>,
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

    /// A floating body's rigid-body constants (None for a fixed one): the mass from `mass` or
    /// `density` x area, the centre given or the centroid, the inertia given or that of the
    /// mass spread uniformly over the outline about the centre (docs/physics.md §6.7).
    pub fn rigid(&self) -> Option<RigidSpec> {
        if self.motion != BodyMotion::Floating {
            return None;
        }
        let outline = self.outline();
        let (area, centroid) = area_centre(&outline);
        let mass = match (self.mass, self.density) {
            (Some(m), _) => m,
            (None, Some(d)) => d * area,
            (None, None) => f64::NAN,
        };
        let centre = self.centre.unwrap_or(centroid);
        let inertia = self.inertia.unwrap_or_else(|| {
            let per_area = if area > 0.0 { mass / area } else { 0.0 };
            per_area * polar_moment(&outline, centre)
        });
        Some(RigidSpec {
            mass,
            inertia,
            centre,
            dofs: self.dofs.clone().unwrap_or_else(|| ALL_DOFS.to_vec()),
            hold: self.hold.unwrap_or(0.0),
        })
    }
}

/// The polar second moment of area of a closed polygon about `about`, `int (x^2 + z^2) dA`
/// over it with x, z from `about` [m^4 per metre width] (the shoelace form of Green's theorem,
/// the sign of the orientation dropped).
pub fn polar_moment(p: &[[f64; 2]], about: [f64; 2]) -> f64 {
    let n = p.len();
    let mut s = 0.0;
    let mut a2 = 0.0;
    for i in 0..n {
        let (x0, z0) = (p[i][0] - about[0], p[i][1] - about[1]);
        let (x1, z1) = (p[(i + 1) % n][0] - about[0], p[(i + 1) % n][1] - about[1]);
        let c = x0 * z1 - x1 * z0;
        a2 += c;
        s += c * (x0 * x0 + x0 * x1 + x1 * x1 + z0 * z0 + z0 * z1 + z1 * z1);
    }
    (s / 12.0).abs() * if a2 == 0.0 { 0.0 } else { 1.0 }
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
/// and distinct, exactly one valid shape each, a polygon with an area, and the floating keys
/// (`check_rigid`).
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
        check_rigid(&err, i, b)?;
    }
    Ok(())
}

/// Checks a body's floating keys: with `motion: floating` exactly one of `mass` or `density`,
/// each positive and finite, an optional positive `inertia`, a finite `centre`, `dofs`
/// naming each degree of freedom at most once and a `hold` time of 0 or more; with
/// `motion: fixed` none of them.
fn check_rigid(
    err: &dyn Fn(&str, String) -> Result<(), CaseError>,
    i: usize,
    b: &BodySpec,
) -> Result<(), CaseError> {
    let who = format!("body {} (`{}`)", i + 1, b.name);
    if b.motion == BodyMotion::Fixed {
        for (key, given) in [
            ("mass", b.mass.is_some()),
            ("density", b.density.is_some()),
            ("inertia", b.inertia.is_some()),
            ("centre", b.centre.is_some()),
            ("dofs", b.dofs.is_some()),
            ("hold", b.hold.is_some()),
        ] {
            if given {
                return err(
                    key,
                    format!(
                        "{who}: `{key}` applies to `motion: floating` only (this body is fixed)"
                    ),
                );
            }
        }
        return Ok(());
    }
    match (b.mass, b.density) {
        (Some(_), Some(_)) => {
            return err(
                "mass",
                format!("{who}: give one of `mass` [kg/m] or `density` [kg/m^3], not both"),
            )
        }
        (None, None) => {
            return err(
                "motion",
                format!("{who}: a floating body needs `mass` [kg/m] or `density` [kg/m^3]"),
            )
        }
        _ => {}
    }
    for (key, v, unit) in [
        ("mass", b.mass, "kg/m"),
        ("density", b.density, "kg/m^3"),
        ("inertia", b.inertia, "kg m^2/m"),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return err(
                    key,
                    format!("{who}: `{key}` must be a positive number [{unit}], got {v}"),
                );
            }
        }
    }
    if let Some(t) = b.hold {
        if !(t.is_finite() && t >= 0.0) {
            return err(
                "hold",
                format!("{who}: `hold` must be a time [s] of 0 or more, got {t}"),
            );
        }
    }
    if let Some(c) = &b.centre {
        if !finite2(c) {
            return err(
                "centre",
                format!("{who}: `centre` must be finite numbers [x, z] [m]"),
            );
        }
    }
    if let Some(d) = &b.dofs {
        if d.is_empty() {
            return err(
                "dofs",
                format!("{who}: `dofs` frees none of surge, heave, pitch: use `motion: fixed` for a body that does not move"),
            );
        }
        if let Some(k) = (1..d.len()).find(|&k| d[..k].contains(&d[k])) {
            return err("dofs", format!("{who}: `dofs` names {:?} twice", d[k]));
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
