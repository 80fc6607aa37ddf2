//! Constantin's results as rules ([`RULES`]): for each, what it states, what it measures and
//! how it passes, and the measurement on a [`Field`]'s profiles and bed lines.

use super::{fit_line, rms, sign_changes, thin, trend, BedLine, Check, Field, Item, Profile};
use super::{Settings, Trend};

fn check(
    id: &'static str,
    statement: &'static str,
    measure: String,
    items: Vec<Item>,
    curves: Vec<(String, Vec<(f64, f64)>)>,
    axes: (&'static str, &'static str),
) -> Check {
    let pass = !items.is_empty() && items.iter().all(|i| i.pass);
    Check {
        id: id.into(),
        statement: statement.into(),
        measure,
        items,
        pass,
        curves,
        axes,
    }
}

/// An item measured without a line (slope and its error NaN).
fn item(label: &str, value: f64, detail: String, pass: bool) -> Item {
    Item {
        label: label.to_string(),
        value,
        slope: f64::NAN,
        slope_se: f64::NAN,
        detail,
        pass,
    }
}

fn trend_item(label: &str, t: &Trend, increasing: bool, s: &Settings, detail: String) -> Item {
    Item {
        label: label.to_string(),
        value: t.fraction,
        slope: t.fit.slope,
        slope_se: t.fit.slope_se,
        detail,
        pass: t.holds(increasing, s.min_fraction),
    }
}

/// A trend's fitted slope in an item's detail: `name = slope +- standard error unit`, both
/// to `digits` decimals.
fn slope_detail(t: &Trend, name: &str, digits: usize, unit: &str) -> String {
    let (slope, se) = (t.fit.slope, t.fit.slope_se);
    format!("{name} = {slope:.digits$} +- {se:.digits$} {unit}")
}

/// Curve points (value, z) of a profile trend, for a figure with z on the vertical axis.
fn flip(t: &Trend) -> Vec<(f64, f64)> {
    t.samples.iter().map(|&(z, v)| (v, z)).collect()
}

/// Items and figure curves of one rule.
type Measured = (Vec<Item>, Vec<(String, Vec<(f64, f64)>)>);

/// One of Constantin's results as a rule: what it states, what it measures and how it
/// passes (from the thresholds in [`Settings`]), the figure's axes, and the measurement.
struct Rule {
    /// Short identifier ([`Check::id`]).
    id: &'static str,
    /// The statement checked.
    statement: &'static str,
    /// What an item's value measures and the rule for passing.
    measure: fn(&Settings) -> String,
    /// Axis labels (x, y) of its figure.
    axes: (&'static str, &'static str),
    /// Measures every item of the field.
    run: fn(&Field, &Settings) -> Measured,
}

/// The trend checks' rule text.
fn trend_rule(s: &Settings) -> String {
    format!(
        "fraction of consecutive samples (thinned to >= {:.4} m) in order; passes at >= {} with the slope's sign beyond 2 standard errors",
        s.min_spacing, s.min_fraction
    )
}

/// The v = 0 checks' rule text.
fn v_rule(s: &Settings) -> String {
    format!(
        "RMS(w) / ((H/2) omega = {:.4} m/s); passes below {}",
        s.vel_scale, s.v_tolerance
    )
}

/// A v = 0 rule on the crest lines or the trough lines (`run`): v against z.
const fn v_zero_line(
    id: &'static str,
    statement: &'static str,
    run: fn(&Field, &Settings) -> Measured,
) -> Rule {
    Rule {
        id,
        statement,
        measure: v_rule,
        axes: ("v [m/s]", "z [m]"),
        run,
    }
}

/// Constantin's results, in the report's order.
const RULES: [Rule; 10] = [
    Rule {
        id: "crest_u_depth",
        statement: "under the crest, u decreases with depth (du/dz > 0 on the crest line)",
        measure: trend_rule,
        axes: ("u [m/s]", "z [m]"),
        run: crest_u_depth,
    },
    Rule {
        id: "bed_u_monotonic",
        statement: "along the bed, u decreases monotonically from under the crest to under the trough, changing sign once",
        measure: |s| format!("{}; and exactly one sign change", trend_rule(s)),
        axes: ("distance from the crest [m]", "u [m/s]"),
        run: bed_u_monotonic,
    },
    Rule {
        id: "trough_u_depth",
        statement: "under the trough, u is negative and |u| decreases with depth",
        measure: |s| {
            format!(
                "{} (of |u| rising with z); and u < 0 at that fraction of the samples",
                trend_rule(s)
            )
        },
        axes: ("u [m/s]", "z [m]"),
        run: trough_u_depth,
    },
    v_zero_line("v_zero_crest", "w = 0 on the crest line", |f, s| {
        v_zero_profiles(&f.crests, s)
    }),
    v_zero_line("v_zero_trough", "w = 0 on the trough line", |f, s| {
        v_zero_profiles(&f.troughs, s)
    }),
    Rule {
        id: "v_zero_bed",
        statement: "w = 0 on the bed",
        measure: |s| {
            format!(
                "{} (on the bed line, interface + h, where the exact v is not quite 0)",
                v_rule(s)
            )
        },
        axes: ("distance from the crest [m]", "v [m/s]"),
        run: v_zero_bed,
    },
    Rule {
        id: "p_depth",
        statement: "pressure strictly increases with depth",
        measure: trend_rule,
        axes: ("pressure [Pa]", "z [m]"),
        run: p_depth,
    },
    Rule {
        id: "p_horizontal",
        statement: "pressure strictly decreases horizontally away from the crest line (on the bed line)",
        measure: trend_rule,
        axes: ("distance from the crest [m]", "pressure [Pa]"),
        run: p_horizontal,
    },
    Rule {
        id: "p_max_bed_crest",
        statement: "the pressure's maximum is on the bed under the crest",
        measure: |s| {
            let sp = s.min_spacing;
            format!("the largest pressure over all samples; passes within {sp:.4} m of a crest line and of the bed line")
        },
        axes: ("x [m]", "pressure on the bed line [Pa]"),
        run: p_max_bed_crest,
    },
    Rule {
        id: "p_min_surface",
        statement: "the pressure's minimum (0 gauge) is on the free surface",
        measure: |s| {
            let sp = s.min_spacing;
            format!(
                "|p extrapolated to the surface| / (rho g H = {:.0} Pa); passes below {} with each profile's minimum within {sp:.4} m of its top sample",
                s.p_scale, s.p_surface_tolerance
            )
        },
        axes: ("pressure [Pa]", "z - z_surface [m]"),
        run: p_min_surface,
    },
];

/// Runs every check on `f`.
pub fn constantin(f: &Field, s: &Settings) -> Vec<Check> {
    RULES
        .iter()
        .map(|r| {
            let (items, curves) = (r.run)(f, s);
            check(r.id, r.statement, (r.measure)(s), items, curves, r.axes)
        })
        .collect()
}

/// A trend check under each profile of `profs`: `y` of the profile in order along z (rising
/// with `increasing`, else falling), the item's detail from the trend; curves (value, z).
fn profile_trends<'a>(
    profs: impl IntoIterator<Item = &'a Profile>,
    y: fn(&Profile) -> &[f64],
    increasing: bool,
    s: &Settings,
    detail: impl Fn(&Trend) -> String,
) -> Measured {
    let mut items = vec![];
    let mut curves = vec![];
    for p in profs {
        let t = trend(&p.z, y(p), s.min_spacing, increasing);
        items.push(trend_item(&p.label, &t, increasing, s, detail(&t)));
        curves.push((p.label.clone(), flip(&t)));
    }
    (items, curves)
}

/// A falling-trend check along each bed line: `y` of the line against the distance from the
/// crest; `judge` gives the item's detail and whether the line passes beyond the trend
/// (from the line, its distances and the trend). Curves (distance, value).
fn bed_trends(
    beds: &[BedLine],
    y: fn(&BedLine) -> &[f64],
    s: &Settings,
    judge: impl Fn(&BedLine, &[f64], &Trend) -> (String, bool),
) -> Measured {
    let mut items = vec![];
    let mut curves = vec![];
    for b in beds {
        let d = b.distance();
        let t = trend(&d, y(b), s.min_spacing, false);
        let (detail, pass) = judge(b, &d, &t);
        let mut it = trend_item(&b.label, &t, false, s, detail);
        it.pass &= pass;
        items.push(it);
        curves.push((b.label.clone(), t.samples.clone()));
    }
    (items, curves)
}

/// 1. Under the crest, u decreases with depth: u increases with z.
fn crest_u_depth(f: &Field, s: &Settings) -> Measured {
    let detail = |t: &Trend| slope_detail(t, "du/dz", 4, "1/s");
    profile_trends(&f.crests, |p| p.flow.u.as_slice(), true, s, detail)
}

/// 2. Along the bed, u decreases from under the crest to under the trough, changing sign once.
fn bed_u_monotonic(f: &Field, s: &Settings) -> Measured {
    bed_trends(
        &f.beds,
        |b| b.flow.u.as_slice(),
        s,
        |b, d, t| {
            let (_, ty) = thin(d, &b.flow.u, s.min_spacing);
            let sc = sign_changes(&ty);
            let slope = slope_detail(t, "du/dx", 4, "1/s");
            let detail = format!("{slope} from the crest; {sc} sign change(s)");
            (detail, sc == 1)
        },
    )
}

/// 3. Under the trough, u < 0 and |u| decreases with depth.
fn trough_u_depth(f: &Field, s: &Settings) -> Measured {
    let sp = s.min_spacing;
    let mut items = vec![];
    let mut curves = vec![];
    for p in &f.troughs {
        let abs_u: Vec<f64> = p.flow.u.iter().map(|v| v.abs()).collect();
        let t = trend(&p.z, &abs_u, sp, true);
        let (_, tu) = thin(&p.z, &p.flow.u, sp);
        let neg = tu.iter().filter(|v| **v < 0.0).count() as f64 / tu.len().max(1) as f64;
        let mut it = trend_item(
            &p.label,
            &t,
            true,
            s,
            format!(
                "{}; u < 0 at {:.0} % of the samples",
                slope_detail(&t, "d|u|/dz", 4, "1/s"),
                100.0 * neg
            ),
        );
        it.pass &= neg >= s.min_fraction;
        items.push(it);
        curves.push((
            p.label.clone(),
            thin(&p.z, &p.flow.u, sp)
                .1
                .into_iter()
                .zip(thin(&p.z, &p.flow.u, sp).0)
                .collect(),
        ));
    }
    (items, curves)
}

/// One item of a v = 0 check: RMS(v) against the velocity scale.
fn v_item(label: &str, v: &[f64], s: &Settings) -> Item {
    let r = rms(v) / s.vel_scale;
    let detail = format!(
        "RMS(w) = {:.5} m/s over {} samples",
        rms(v),
        v.iter().filter(|x| x.is_finite()).count()
    );
    item(label, r, detail, r < s.v_tolerance)
}

/// 4. v = 0 on the crest lines or the trough lines.
fn v_zero_profiles(profs: &[Profile], s: &Settings) -> Measured {
    let items = profs
        .iter()
        .map(|p| v_item(&p.label, &p.flow.v, s))
        .collect();
    let curves = profs
        .iter()
        .map(|p| {
            (
                p.label.clone(),
                p.flow.v.iter().zip(&p.z).map(|(v, z)| (*v, *z)).collect(),
            )
        })
        .collect();
    (items, curves)
}

/// 4. v = 0 on the bed.
fn v_zero_bed(f: &Field, s: &Settings) -> Measured {
    let items = f
        .beds
        .iter()
        .map(|b| v_item(&b.label, &b.flow.v, s))
        .collect();
    let curves = f
        .beds
        .iter()
        .map(|b| {
            (
                b.label.clone(),
                b.distance()
                    .into_iter()
                    .zip(b.flow.v.iter().copied())
                    .collect(),
            )
        })
        .collect();
    (items, curves)
}

/// 5. Pressure strictly increases with depth (decreases with z).
fn p_depth(f: &Field, s: &Settings) -> Measured {
    let profs = f.crests.iter().chain(&f.troughs);
    let detail = |t: &Trend| slope_detail(t, "dp/dz", 1, "Pa/m");
    profile_trends(profs, |p| p.flow.p.as_slice(), false, s, detail)
}

/// 6. Pressure strictly decreases horizontally away from the crest line (on the bed).
fn p_horizontal(f: &Field, s: &Settings) -> Measured {
    bed_trends(
        &f.beds,
        |b| b.flow.p.as_slice(),
        s,
        |_, _, t| (slope_detail(t, "dp/dx", 1, "Pa/m from the crest"), true),
    )
}

/// 7. The pressure's maximum is on the bed under the crest.
fn p_max_bed_crest(f: &Field, s: &Settings) -> Measured {
    let sp = s.min_spacing;
    let mut best: Option<(f64, f64, f64, String)> = None; // (p, x, z, where)
    let mut consider = |p: f64, x: f64, z: f64, w: &str| {
        if p.is_finite() && best.as_ref().is_none_or(|b| p > b.0) {
            best = Some((p, x, z, w.to_string()));
        }
    };
    for pr in f.crests.iter().chain(&f.troughs) {
        for i in 0..pr.z.len() {
            consider(pr.flow.p[i], pr.x, pr.z[i], &pr.label);
        }
    }
    for b in &f.beds {
        for i in 0..b.x.len() {
            consider(b.flow.p[i], b.x[i], b.z, &b.label);
        }
    }
    let z_bed = f
        .beds
        .first()
        .map(|b| b.z)
        .or_else(|| f.crests.first().and_then(|p| p.z.first().copied()))
        .unwrap_or(0.0);
    let mut items = vec![];
    let best_pt = best.as_ref().map(|b| (b.1, b.0));
    if let Some((pmax, x, z, w)) = best {
        let (dist, near) = f
            .crests
            .iter()
            .map(|c| ((c.x - x).abs(), c.label.clone()))
            .fold((f64::INFINITY, String::new()), |a, b| {
                if b.0 < a.0 {
                    b
                } else {
                    a
                }
            });
        let pass = dist <= sp && z <= z_bed + sp;
        let detail = format!(
            "maximum {pmax:.1} Pa at x = {x:.3} m, z = {z:.4} m (on {w}); {dist:.4} m from {near}, {:.4} m above the bed line",
            z - z_bed
        );
        items.push(item("all samples", pmax, detail, pass));
    }
    let mut curves: Vec<(String, Vec<(f64, f64)>)> = f
        .beds
        .iter()
        .map(|b| {
            (
                b.label.clone(),
                b.x.iter().copied().zip(b.flow.p.iter().copied()).collect(),
            )
        })
        .collect();
    if let Some(pt) = best_pt {
        curves.push(("maximum".into(), vec![pt]));
    }
    (items, curves)
}

/// 8. The pressure's minimum (0 gauge) is on the free surface.
fn p_min_surface(f: &Field, s: &Settings) -> Measured {
    let sp = s.min_spacing;
    let mut items = vec![];
    let mut curves = vec![];
    for pr in f.crests.iter().chain(&f.troughs) {
        let valid: Vec<usize> = (0..pr.z.len())
            .filter(|&i| pr.flow.p[i].is_finite())
            .collect();
        let Some(&top) = valid.last() else { continue };
        let imin = valid
            .iter()
            .copied()
            .fold(top, |a, i| if pr.flow.p[i] < pr.flow.p[a] { i } else { a });
        // extrapolated from where the kernel has full support (a Shepard sum nearer the
        // surface averages the particles below, so it reads high)
        let z_hi = pr.surface - s.support;
        let near: Vec<usize> = valid
            .iter()
            .copied()
            .filter(|&i| pr.z[i] <= z_hi && pr.z[i] >= z_hi - 2.0 * sp)
            .collect();
        let zs: Vec<f64> = near.iter().map(|&i| pr.z[i]).collect();
        let ps: Vec<f64> = near.iter().map(|&i| pr.flow.p[i]).collect();
        let fit = fit_line(&zs, &ps);
        let p_surf = if fit.slope.is_finite() {
            fit.intercept + fit.slope * pr.surface
        } else {
            pr.flow.p[top]
        };
        let at_top = pr.z[imin] >= pr.z[top] - sp;
        let r = p_surf.abs() / s.p_scale;
        let detail = format!(
            "minimum {:.1} Pa at z = {:.4} m ({:.4} m below the surface at {:.4} m); extrapolated to the surface {:.1} Pa",
            pr.flow.p[imin],
            pr.z[imin],
            pr.surface - pr.z[imin],
            pr.surface,
            p_surf
        );
        items.push(item(
            &pr.label,
            r,
            detail,
            at_top && r < s.p_surface_tolerance,
        ));
        curves.push((
            pr.label.clone(),
            valid
                .iter()
                .map(|&i| (pr.flow.p[i], pr.z[i] - pr.surface))
                .collect(),
        ));
    }
    (items, curves)
}
