//! Named bodies (`geometry.bodies`, `flume.bodies`): their regions added to the scene after
//! the walls (so each body's particles are one run of ids), the checks that need the lattice
//! (a body must lie in the tank or domain, get particles, and overlap neither the fluid regions
//! of a `geometry:` case nor the walls nor another body), and what `case.yaml` records of each.

use crate::fill::{Filled, Region, Scene, Wall};
use flume_core::case::{BodyMotion, BodySpec, BoxSpec, CaseError, CaseFile};
use flume_core::eos::StillWater;
use flume_core::particles::Kind;
use flume_core::resolve::ResolvedBody;
use std::path::Path;

/// The region of a validated body.
fn region(b: &BodySpec) -> Region {
    match (&b.box_, &b.polygon) {
        (Some(bx), _) => Region::Box(bx.min, bx.max),
        (_, Some(p)) => Region::Polygon(p.clone()),
        _ => unreachable!("validated: exactly one shape"),
    }
}

/// Lattice points strictly inside `r` (the fill's lattice, x = (i + 1/2) dp).
fn lattice_points(r: &Region, dp: f64) -> impl Iterator<Item = [f64; 2]> + '_ {
    let (lo, hi) = r.bounds();
    let i0 = (lo[0] / dp - 0.5).floor() as i64;
    let i1 = (hi[0] / dp - 0.5).ceil() as i64;
    let j0 = (lo[1] / dp - 0.5).floor() as i64;
    let j1 = (hi[1] / dp - 0.5).ceil() as i64;
    (j0..=j1)
        .flat_map(move |j| (i0..=i1).map(move |i| [(i as f64 + 0.5) * dp, (j as f64 + 0.5) * dp]))
        .filter(move |p| r.contains(*p))
}

/// Adds the case's bodies to `scene` (after every wall). A body in a `geometry:` case that
/// overlaps a fluid region is refused: the fluid regions must leave the bodies out (in a
/// `flume:` case the flume's water is cut around them, as around the beach).
pub fn add(case: &CaseFile, scene: &mut Scene, file: &Path, text: &str) -> Result<(), CaseError> {
    let (list, bodies) = case.bodies();
    for (i, b) in bodies.iter().enumerate() {
        let r = region(b);
        if case.geometry.is_some() {
            for (k, f) in scene.fluid.iter().enumerate() {
                if let Some(p) = lattice_points(&r, scene.dp).find(|p| f.region.contains(*p)) {
                    return Err(CaseError::at_field(
                        file,
                        text,
                        &format!("{list}.{}", shape_key(b)),
                        format!(
                            "body {} (`{}`) overlaps fluid region {} (at ({:.4}, {:.4}) m): leave the body out of the fluid regions",
                            i + 1,
                            b.name,
                            k + 1,
                            p[0],
                            p[1]
                        ),
                    ));
                }
            }
        }
        let kind = match b.motion {
            BodyMotion::Fixed => Kind::Fixed,
            BodyMotion::Floating => Kind::Moving,
        };
        scene.walls.push(Wall::Body(r, i, kind));
    }
    Ok(())
}

fn shape_key(b: &BodySpec) -> &'static str {
    if b.box_.is_some() {
        "box"
    } else {
        "polygon"
    }
}

/// Warnings for floating bodies under settings that upset their loads
/// (docs/results/README.md): mDBC with `slip: wall` (the default), in which the fluid's force on
/// a submerged body swings by more than its weight and a neutral box rises (1.4 dp in 2 s at
/// coefsound 10; `no_slip` keeps it within 0.3 dp); and the kernel gradient correction, which
/// shifts a body's buoyancy by about 0.1 % of its weight (a neutral box sinks 2.3 dp in 2 s
/// with DBC, against 0.75 dp without it; with mDBC it rises 4 dp and tilts).
pub fn floating_warnings(case: &CaseFile) -> Vec<String> {
    use flume_core::case::{BodyMotion, BoundaryCondition, GradientCorrection, Slip};
    let c = &case.constants;
    let floating = case
        .bodies()
        .1
        .iter()
        .any(|b| b.motion == BodyMotion::Floating);
    let mut out = Vec::new();
    if floating && c.boundary == BoundaryCondition::Mdbc && c.slip == Slip::Wall {
        out.push("floating bodies with mDBC and `constants.slip: wall`: the body's force is noisy in that mode (a neutral box rises 1.4 dp in 2 s); `slip: no_slip` keeps it within 0.3 dp (docs/results/README.md)".to_string());
    }
    if floating && c.gradient_correction == GradientCorrection::Kgc {
        out.push("floating bodies with `constants.gradient_correction: kgc`: the correction shifts a body's buoyancy by about 0.1 % of its weight (a neutral box sinks 2.3 dp in 2 s with DBC, 0.75 dp without the correction); leave it at `none` for floating bodies (docs/results/README.md)".to_string());
    }
    out
}

/// Checks each body against what was filled and where it must lie (`within`: the domain
/// given, the flume's extent or the tank's walls, named by `what`), and returns what
/// `case.yaml` records of it, a floating body's mass and inertia in the model `water`.
pub fn resolve(
    case: &CaseFile,
    filled: &Filled,
    water: &StillWater,
    dp: f64,
    within: (&BoxSpec, &str),
    file: &Path,
    text: &str,
) -> Result<Vec<ResolvedBody>, CaseError> {
    let (list, bodies) = case.bodies();
    let mut out = Vec::new();
    for (i, b) in bodies.iter().enumerate() {
        let err = |msg: String| {
            Err(CaseError::at_field(
                file,
                text,
                &format!("{list}.{}", shape_key(b)),
                format!("body {} (`{}`) {msg}", i + 1, b.name),
            ))
        };
        let r = region(b);
        let (lo, hi) = r.bounds();
        let (d, what) = within;
        let tol = 1e-9 * dp;
        if lo[0] < d.min[0] - tol
            || hi[0] > d.max[0] + tol
            || lo[1] < d.min[1] - tol
            || hi[1] > d.max[1] + tol
        {
            return err(format!(
                "(x [{}, {}], z [{}, {}] m) lies outside {what} (x [{}, {}], z [{}, {}] m)",
                lo[0], hi[0], lo[1], hi[1], d.min[0], d.max[0], d.min[1], d.max[1]
            ));
        }
        let (first, count) = filled.bodies.get(i).copied().unwrap_or((u32::MAX, 0));
        if count == 0 {
            return err(format!(
                "holds no lattice point at dp = {dp} m: make it larger than dp"
            ));
        }
        let inside = lattice_points(&r, dp).count();
        if (count as usize) < inside {
            return err(format!(
                "overlaps a wall or an earlier body ({} of its {inside} particles are taken by them): move it clear",
                inside - count as usize
            ));
        }
        let (area, centre) = b.area_centre();
        let about = case
            .gauges
            .moments
            .iter()
            .find(|m| m.body == b.name)
            .map_or(centre, |m| m.about);
        out.push(ResolvedBody {
            name: b.name.clone(),
            first_id: first,
            count,
            area,
            centre,
            moment_about: about,
            floating: b.rigid(water),
        });
    }
    Ok(out)
}

/// The summary's lines about the bodies.
pub fn summary(bodies: &[ResolvedBody]) -> String {
    let mut s = String::new();
    for b in bodies {
        s += &format!(
            "  body `{}`: {} particles (ids {}..{}), area {:.5} m^2, centre ({:.4}, {:.4}) m, moment about ({:.4}, {:.4}) m\n",
            b.name,
            b.count,
            b.first_id,
            b.first_id + b.count,
            b.area,
            b.centre[0],
            b.centre[1],
            b.moment_about[0],
            b.moment_about[1]
        );
        if let Some(r) = &b.floating {
            let dofs: Vec<String> = r
                .dofs
                .iter()
                .map(|d| format!("{d:?}").to_lowercase())
                .collect();
            let from = r
                .density
                .map(|d| format!(" (density {d} relative to the model water it displaces)"))
                .unwrap_or_default();
            s += &format!(
                "    floating: mass {:.4} kg/m{from}, inertia {:.5} kg m^2/m about centre ({:.4}, {:.4}) m, free: {}\n",
                r.mass,
                r.inertia,
                r.centre[0],
                r.centre[1],
                dofs.join(", ")
            );
            if r.hold > 0.0 {
                s += &format!("    held in place for the first {} s\n", r.hold);
            }
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use flume_core::case::CaseFile;
    use std::path::Path;

    /// A 0.5 m tank with 0.2 m of water and `extra` appended (gauges, bodies, domain).
    fn tank(bodies: &str, extra: &str) -> String {
        format!(
            "name: t\ndp: 0.02\n{extra}geometry:\n  fluid:\n    - box: {{min: [0.0, 0.0], max: [0.4, 0.2]}}\n  walls:\n    - polyline: [[0.0, 0.4], [0.0, 0.0], [0.5, 0.0], [0.5, 0.4]]\n  bodies:\n{bodies}"
        )
    }

    fn gen(text: &str) -> Result<crate::Generated, flume_core::case::CaseError> {
        let file = Path::new("case.yaml");
        let case: CaseFile = flume_core::case::parse_yaml(file, text)?;
        case.validate(file, text)?;
        crate::generate(&case, file, text)
    }

    const BLOCK: &str = "    - name: block\n      box: {min: [0.4, 0.0], max: [0.5, 0.3]}\n";

    /// A floating box with the kernel gradient correction is warned of (its buoyancy), and one
    /// without it, or a fixed body with it, is not.
    #[test]
    fn the_correction_with_a_floating_body_is_warned_of() {
        let float = "    - name: box\n      box: {min: [0.1, 0.22], max: [0.2, 0.3]}\n      motion: floating\n      density: 500\n";
        let kgc = "constants: {gradient_correction: kgc}\n";
        let warned = |text: &str| {
            gen(text)
                .unwrap()
                .warnings
                .iter()
                .any(|w| w.contains("gradient_correction: kgc") && w.contains("buoyancy"))
        };
        assert!(warned(&tank(float, kgc)));
        assert!(!warned(&tank(float, "")));
        assert!(!warned(&tank(BLOCK, kgc)));
    }

    #[test]
    fn a_body_is_filled_and_recorded() {
        let g = gen(&tank(BLOCK, "")).unwrap();
        let b = &g.resolved.bodies[0];
        assert_eq!((b.name.as_str(), b.count), ("block", 5 * 15));
        assert!((b.area - 0.03).abs() < 1e-12 && (b.centre[1] - 0.15).abs() < 1e-12);
        let ids = b.first_id..b.first_id + b.count;
        let p = &g.particles;
        for i in 0..p.len() {
            let inside = p.pos[i][0] > 0.4 && p.pos[i][0] < 0.5 && p.pos[i][1] > 0.0;
            assert_eq!(
                ids.contains(&p.id[i]),
                inside,
                "particle {i} at {:?}",
                p.pos[i]
            );
        }
        // the bodies' lines are absent from a case without bodies
        let plain = gen(&tank("", "").replace("  bodies:\n", "")).unwrap();
        let text = serde_norway::to_string(&plain.resolved).unwrap();
        assert!(
            !text.contains("bodies") && !text.contains("moments") && !text.contains("overtopping")
        );
    }

    /// A floating box: moving particles after the fixed ones, its mass from the density
    /// relative to the model water it displaces (core's `BodySpec::rigid`): half of 0.1 m
    /// submerged under the still surface at 0.2 m (coefsound 10, k = rho0 g / B
    /// = 7 / (10^2 0.2) = 0.35 /m) holds 0.1 x 1000 (1.035^(8/7) - 1) / (0.35 x 8/7)
    /// = 10.02475 kg/m of model water, the dry half 10 at rho0, so density 500 gives
    /// 10.01238 kg/m (not 500 x area = 10) and the inertia 0.0417387 kg m^2/m (a midpoint sum;
    /// a uniform box, m (a^2 + b^2) / 12, would give 0.0416667); the dofs recorded; a
    /// polygon's polar moment about a point off its centroid follows the parallel-axis rule.
    #[test]
    fn a_floating_body_is_recorded_with_its_rigid_constants() {
        let raft = "    - name: raft\n      box: {min: [0.4, 0.1], max: [0.5, 0.3]}\n      motion: floating\n      density: 500.0\n      dofs: [heave, pitch]\n";
        let g = gen(&tank(raft, "")).unwrap();
        let b = &g.resolved.bodies[0];
        let r = b.floating.as_ref().unwrap();
        assert!((r.mass - 10.012_376_99).abs() < 1e-7, "{r:?}");
        assert!((r.inertia - 0.041_738_744).abs() < 1e-8, "{r:?}");
        assert_eq!(r.density, Some(500.0));
        assert!((r.centre[0] - 0.45).abs() < 1e-12 && (r.centre[1] - 0.2).abs() < 1e-12);
        assert_eq!(
            r.dofs,
            [flume_core::case::Dof::Heave, flume_core::case::Dof::Pitch]
        );
        assert_eq!(b.first_id as usize, g.resolved.counts.fixed);
        assert_eq!(g.resolved.counts.moving, b.count as usize);
        for i in 0..g.particles.len() {
            let id = g.particles.id[i];
            let ours = id >= b.first_id && id < b.first_id + b.count;
            assert_eq!(
                ours,
                g.particles.kind[i] == flume_core::particles::Kind::Moving
            );
        }
        let square = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
        let j0 = flume_core::case::polar_moment(&square, [1.0, 1.0]);
        assert!((j0 - 16.0 * 2.0 / 12.0).abs() < 1e-12, "{j0}");
        let j1 = flume_core::case::polar_moment(&square, [0.0, 0.0]);
        assert!((j1 - (j0 + 4.0 * 2.0)).abs() < 1e-12, "{j1}");
        // the summary reports it
        let text = crate::bodies::summary(&g.resolved.bodies);
        assert!(
            text.contains(
                "mass 10.0124 kg/m (density 500 relative to the model water it displaces), inertia 0.04174"
            ),
            "{text}"
        );
    }

    /// Floating bodies under mDBC are taken (the CPU backend moves them), with a warning in
    /// `slip: wall`, none with `no_slip` or under DBC.
    #[test]
    fn floating_bodies_under_mdbc_warn_of_wall_slip() {
        let raft = "    - name: raft\n      box: {min: [0.4, 0.1], max: [0.5, 0.3]}\n      motion: floating\n      density: 500.0\n";
        let warned = |constants: &str| {
            let g = gen(&tank(raft, constants)).unwrap();
            g.warnings.iter().any(|w| w.contains("`slip: no_slip`"))
        };
        assert!(warned("constants: {boundary: mdbc}\n"));
        assert!(!warned("constants: {boundary: mdbc, slip: no_slip}\n"));
        assert!(!warned(""));
    }

    /// Each bad input names its field and says what is wrong.
    #[test]
    fn bad_bodies_are_refused_with_their_field() {
        let outside = "    - name: far\n      box: {min: [2.0, 0.0], max: [2.1, 0.3]}\n";
        let in_water = "    - name: sunk\n      box: {min: [0.1, 0.0], max: [0.2, 0.1]}\n";
        let floating = "    - name: raft\n      box: {min: [0.4, 0.0], max: [0.5, 0.3]}\n      motion: floating\n";
        let in_wall = "    - name: deep\n      box: {min: [0.4, -0.1], max: [0.5, 0.3]}\n";
        let dom = "domain: {min: [-0.1, -0.1], max: [0.6, 0.6]}\n";
        for (text, field, words) in [
            (
                tank(outside, dom),
                "geometry.bodies.box",
                "outside the domain",
            ),
            (
                tank(in_water, ""),
                "geometry.bodies.box",
                "overlaps fluid region 1",
            ),
            (
                tank(floating, ""),
                "geometry.bodies.motion",
                "needs `mass` [kg/m] or `density`",
            ),
            (
                tank(
                    &format!("{floating}      mass: 10.0\n      density: 500.0\n"),
                    "",
                ),
                "geometry.bodies.mass",
                "not both",
            ),
            (
                tank(&format!("{floating}      density: -5.0\n"), ""),
                "geometry.bodies.density",
                "positive number",
            ),
            (
                tank(
                    &format!("{floating}      mass: 1.0\n      dofs: [heave, heave]\n"),
                    "",
                ),
                "geometry.bodies.dofs",
                "twice",
            ),
            (
                tank(
                    &format!("{floating}      mass: 1.0\n      hold: -0.5\n"),
                    "",
                ),
                "geometry.bodies.hold",
                "0 or more",
            ),
            (
                tank(&format!("{BLOCK}      hold: 0.5\n"), ""),
                "geometry.bodies.hold",
                "floating` only",
            ),
            (
                tank(&format!("{BLOCK}      inertia: 1.0\n"), ""),
                "geometry.bodies.inertia",
                "floating` only",
            ),
            (tank(in_wall, ""), "geometry.bodies.box", "overlaps a wall"),
            (
                tank(
                    BLOCK,
                    "gauges: {moments: [{body: blok, about: [0.4, 0.0]}]}\n",
                ),
                "gauges.moments.body",
                "did you mean `block`",
            ),
            (
                tank(BLOCK, "gauges: {overtopping: [{x: 3.0, z_min: 0.1}]}\n"),
                "gauges.overtopping",
                "outside the domain",
            ),
            (
                tank(&format!("{BLOCK}{BLOCK}"), ""),
                "geometry.bodies.name",
                "given twice",
            ),
        ] {
            let e = gen(&text)
                .err()
                .unwrap_or_else(|| panic!("accepted:\n{text}"));
            assert_eq!(e.field, field, "{e}");
            assert!(e.message.contains(words), "{e}");
            assert!(
                e.line.is_some() && e.to_string().starts_with("case.yaml:"),
                "{e}"
            );
        }
    }
}
