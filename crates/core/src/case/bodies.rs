//! Named structures in the flow (`geometry.bodies`, `flume.bodies`): a name, a box or a
//! polygon, and how the body moves (`fixed`, or `floating` with its mass, inertia, centre and
//! free degrees of freedom). gencase fills each with boundary particles (docs/case_format.md);
//! the solver writes the loads on each to `gauges/forces.csv` (docs/physics.md §6.6) and moves
//! the floating ones as rigid bodies (§6.7).

use super::checks::{check_box, check_polygon, finite2};
use super::geometry::BoxSpec;
use crate::eos::StillWater;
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
    /// The `density` [kg/m^3] the mass was derived from, relative to the model water the body
    /// displaces (absent where `mass` was given); a record, the solver uses `mass`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density: Option<f64>,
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
    /// Floating: its mass per metre width [kg/m], taken as given (or give `density`).
    pub mass: Option<f64>,
    /// Floating: its density [kg/m^3] relative to the model water it displaces: the mass is
    /// `density / rho0` times the mass of the model's still water in its outline, at the
    /// hydrostatic density of each depth (rho0 above the still surface; docs/physics.md §6.7),
    /// so a body of density rho0 is neutral (or give `mass`).
    pub density: Option<f64>,
    /// Floating: its moment of inertia about `centre` [kg m^2/m] (default: the mass spread
    /// over the outline as the model water's with `density`, uniformly with `mass`).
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

    /// A floating body's rigid-body constants (None for a fixed one), in the model `water` it
    /// floats in (docs/physics.md §6.7).
    ///
    /// - The mass: `mass` as given, or from `density` relative to the model water it displaces,
    ///   `(density / rho0) int rho_w(z) dA` over the outline, with `rho_w` the still water's
    ///   hydrostatic density at each depth (rho0 above the still surface): a weakly
    ///   compressible fluid is denser than rho0 under its surface (by about g depth / c0^2, 0.6 %
    ///   0.15 m deep at coefsound 10), so a body of `density` rho0 weighs what the model water in
    ///   its place weighs and stays put.
    /// - The centre: `centre` as given, or the outline's centroid.
    /// - The inertia about the centre: `inertia` as given; else, with `density`, that of its
    ///   mass spread as the model water's, `(density / rho0) int rho_w(z) |r - c|^2 dA`; with
    ///   `mass`, that of the mass spread uniformly, `(m / A) int |r - c|^2 dA`.
    pub fn rigid(&self, water: &StillWater) -> Option<RigidSpec> {
        if self.motion != BodyMotion::Floating {
            return None;
        }
        let outline = self.outline();
        let (area, centroid) = area_centre(&outline);
        let centre = self.centre.unwrap_or(centroid);
        let (mass, spread) = match (self.mass, self.density) {
            (Some(m), _) => {
                let per_area = if area > 0.0 { m / area } else { 0.0 };
                (m, per_area * polar_moment(&outline, centre))
            }
            (None, Some(d)) => {
                let (m, j) =
                    stratified_moments(&outline, centre, |z| water.density(z), &[water.surface]);
                (d / water.rho0 * m, d / water.rho0 * j)
            }
            (None, None) => (f64::NAN, f64::NAN),
        };
        Some(RigidSpec {
            mass,
            inertia: self.inertia.unwrap_or(spread),
            centre,
            dofs: self.dofs.clone().unwrap_or_else(|| ALL_DOFS.to_vec()),
            hold: self.hold.unwrap_or(0.0),
            density: self.mass.is_none().then_some(self.density).flatten(),
        })
    }
}

/// The mass `int rho(z) dA` and the polar moment `int rho(z) |r - about|^2 dA` of a closed
/// polygon whose density `rho` depends on the height only [kg/m and kg m^2/m per metre width],
/// `rho` smooth between the heights in `breaks` (where it may have a kink, as the still
/// water's at its surface).
///
/// By Green's theorem, `int f dA = oint P dz` with `dP/dx = f` counter-clockwise: per edge,
/// `P = rho(z) (x - a_x)` for the mass and `rho(z) ((x - a_x)^3 / 3 + (z - a_z)^2 (x - a_x))`
/// for the moment, integrated along it by 5-point Gauss-Legendre on each piece between the
/// breaks (exact for a polynomial `rho` up to degree 6, the moment's integrand being `rho`
/// times a cubic; a horizontal edge adds nothing); the orientation's sign is dropped. With `rho = 1` it gives the area and
/// [`polar_moment`].
pub fn stratified_moments(
    p: &[[f64; 2]],
    about: [f64; 2],
    rho: impl Fn(f64) -> f64,
    breaks: &[f64],
) -> (f64, f64) {
    const X: [f64; 5] = [
        0.0,
        -0.538_469_310_105_683_1,
        0.538_469_310_105_683_1,
        -0.906_179_845_938_664,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        128.0 / 225.0,
        0.478_628_670_499_366_5,
        0.478_628_670_499_366_5,
        0.236_926_885_056_189_1,
        0.236_926_885_056_189_1,
    ];
    let n = p.len();
    let (mut mass, mut moment, mut a2) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let (q, r) = (p[i], p[(i + 1) % n]);
        a2 += q[0] * r[1] - r[0] * q[1];
        let dz = r[1] - q[1];
        if dz == 0.0 {
            continue;
        }
        // the edge's parameter t in [0, 1], cut where it crosses a break
        let mut cuts = vec![0.0, 1.0];
        cuts.extend(
            breaks
                .iter()
                .map(|b| (b - q[1]) / dz)
                .filter(|t| *t > 0.0 && *t < 1.0),
        );
        cuts.sort_by(f64::total_cmp);
        for w in cuts.windows(2) {
            let (mid, half) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            for (x, wt) in X.iter().zip(W) {
                let t = mid + half * x;
                let dx = q[0] + t * (r[0] - q[0]) - about[0];
                let z = q[1] + t * dz;
                let dzc = z - about[1];
                let f = rho(z) * wt * half * dz;
                mass += f * dx;
                moment += f * (dx * dx * dx / 3.0 + dzc * dzc * dx);
            }
        }
    }
    let sign = if a2 < 0.0 { -1.0 } else { 1.0 };
    (sign * mass, sign * moment)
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::{sound_speed, tait_b};

    /// The still water of the neutral-box test (tests/e2e/floating.rs): 0.25 m deep,
    /// coefsound 10 (c0 = 10 sqrt(g 0.25)), rho0 1000, gamma 7.
    fn water() -> StillWater {
        StillWater {
            rho0: 1000.0,
            g: 9.81,
            b: tait_b(sound_speed(10.0, 9.81, 0.25), 1000.0, 7.0),
            gamma: 7.0,
            surface: 0.25,
        }
    }

    fn floating(yaml: &str) -> BodySpec {
        let mut b: BodySpec = serde_norway::from_str(yaml).unwrap();
        b.motion = BodyMotion::Floating;
        b
    }

    /// With a uniform density the moments are the area and the polar moment, either way round
    /// the outline; a density linear in z gives its exact integral.
    #[test]
    fn stratified_moments_reduce_to_the_area_and_the_polar_moment() {
        let tri = [[0.0, 0.0], [2.0, 0.5], [0.5, 1.5]];
        let about = [0.3, 0.4];
        let (a, _) = area_centre(&tri);
        let j = polar_moment(&tri, about);
        let mut rev = tri;
        rev.reverse();
        for p in [&tri[..], &rev[..]] {
            let (m, i) = stratified_moments(p, about, |_| 1.0, &[0.7]);
            assert!((m - a).abs() < 1e-14 && (i - j).abs() < 1e-14, "{m} {i}");
        }
        // rho = 2 + z over the unit square: int = 2 + 1/2
        let sq = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
        let (m, _) = stratified_moments(&sq, [0.0, 0.0], |z| 2.0 + z, &[]);
        assert!((m - 2.5).abs() < 1e-14, "{m}");
    }

    /// The neutral box: 0.1 m square, 0.05-0.15 m above the bed under 0.25 m of water at
    /// coefsound 10. By hand, with u = 1 + k (surface - z), k = rho0 g / B = 7 / (10^2 0.25)
    /// = 0.28 /m: int rho_w dz = rho0 (u(0.05)^(8/7) - u(0.15)^(8/7)) / (k 8/7), so the
    /// mass of density 1000 is 0.1 x 1000 (1.056^(8/7) - 1.028^(8/7)) / 0.32 = 10.058910 kg/m
    /// (0.59 % over rho0 A = 10), and the inertia about the centre 0.0167648 kg m^2/m (a
    /// midpoint sum of rho_w (W^3 / 12 + W (z - 0.1)^2) dz over 2e5 strips), 0.59 % over
    /// m (L^2 + H^2) / 12 of rho0 A. Half the density, half of both; a `mass` is literal.
    #[test]
    fn a_bodys_density_is_relative_to_the_model_water_it_displaces() {
        let w = water();
        let b =
            floating("name: box\nbox: {min: [0.25, 0.05], max: [0.35, 0.15]}\ndensity: 1000.0\n");
        let r = b.rigid(&w).unwrap();
        assert!((r.mass - 10.058_910_204_6).abs() < 1e-8, "{r:?}");
        assert!((r.inertia - 0.016_764_825_634).abs() < 1e-10, "{r:?}");
        assert!((r.centre[0] - 0.3).abs() < 1e-12 && (r.centre[1] - 0.1).abs() < 1e-12);
        assert_eq!(r.density, Some(1000.0));
        let half =
            floating("name: box\nbox: {min: [0.25, 0.05], max: [0.35, 0.15]}\ndensity: 500.0\n");
        let h = half.rigid(&w).unwrap();
        assert!(
            (h.mass - r.mass / 2.0).abs() < 1e-12 && (h.inertia - r.inertia / 2.0).abs() < 1e-15
        );
        // an explicit mass stays literal, its inertia that of a uniform spread
        let given =
            floating("name: box\nbox: {min: [0.25, 0.05], max: [0.35, 0.15]}\nmass: 10.0\n");
        let g = given.rigid(&w).unwrap();
        assert_eq!((g.mass, g.density), (10.0, None));
        assert!((g.inertia - 10.0 * 0.02 / 12.0).abs() < 1e-15, "{g:?}");
        // and so does an explicit inertia
        let i = floating("name: box\nbox: {min: [0.25, 0.05], max: [0.35, 0.15]}\ndensity: 1000.0\ninertia: 0.5\n");
        assert_eq!(i.rigid(&w).unwrap().inertia, 0.5);
        // no water: rho0 everywhere, density x area
        let dry = StillWater {
            surface: f64::NEG_INFINITY,
            ..w
        };
        assert!((b.rigid(&dry).unwrap().mass - 10.0).abs() < 1e-12);
        // a fixed body has no rigid constants
        let mut fixed = b.clone();
        fixed.motion = BodyMotion::Fixed;
        assert_eq!(fixed.rigid(&w), None);
    }

    /// A body through the surface: the model water's density below the still level, rho0
    /// above. The pontoon of cases/floating_box.yaml (1 m x 0.5 m, 0.25 m under 1.4 m of
    /// water, coefsound 10, density 500): k = 7 / (10^2 1.4) = 0.05 /m, the submerged part
    /// holds 1000 ((1 + 0.25 k)^(8/7) - 1) / (k 8/7) = 250.2224 kg/m of model water, and the
    /// mass is 0.5 (250.2224 + 250) = 250.1112 kg/m.
    #[test]
    fn above_the_still_surface_a_body_counts_rho0() {
        let w = StillWater {
            b: tait_b(sound_speed(10.0, 9.81, 1.4), 1000.0, 7.0),
            surface: 1.4,
            ..water()
        };
        let b =
            floating("name: pontoon\nbox: {min: [6.0, 1.15], max: [7.0, 1.65]}\ndensity: 500.0\n");
        let r = b.rigid(&w).unwrap();
        assert!((r.mass - 250.111_210_84).abs() < 1e-7, "{r:?}");
        // all above the surface: density x area
        let high = StillWater { surface: 1.0, ..w };
        assert!((b.rigid(&high).unwrap().mass - 250.0).abs() < 1e-9);
    }
}
