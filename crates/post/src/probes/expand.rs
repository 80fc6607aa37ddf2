//! Probe sets expanded into points, checked against the case.

use super::*;
use flume_core::case::CaseError;
use flume_core::interp::InterpSettings;
use flume_core::ResolvedCase;

/// How to make a set smaller, by the key that sized it.
fn fix_for(key: &str) -> &'static str {
    match key {
        "count" | "counts" => "lower it",
        "spacing" => "raise it (a length in metres)",
        _ => "give a coarser `spacing` or a `count`",
    }
}

/// Expands probe set `index` into points, checking it against the case.
pub fn expand(
    spec: &ProbeSpec,
    index: usize,
    case: &ResolvedCase,
    interp: &InterpSettings,
    src: &Source,
) -> Result<ProbeSet, CaseError> {
    let e = |key: &str, msg: String| src.item_err("probes", index, Some(key), msg);
    let need = |key: &str, v: bool| -> Result<(), CaseError> {
        if v {
            Ok(())
        } else {
            Err(e(key, format!("a {} set needs `{key}`", spec.kind.name())))
        }
    };
    // refuses a set whose size, estimated before anything is built, exceeds MAX_POINTS
    let cap = |key: &str, n: f64, how: String| -> Result<(), CaseError> {
        check_count(n, &format!("the set ({how})"))
            .map_err(|m| e(key, format!("{m}: {}", fix_for(key))))
    };
    let allowed: &[&str] = match spec.kind {
        ProbeKind::Points => &["points"],
        ProbeKind::Line => &["start", "end", "count", "spacing"],
        ProbeKind::Vertical => &["x", "z_range", "count", "spacing"],
        ProbeKind::Elevation => &["x", "x_range", "z_range", "count", "spacing"],
        ProbeKind::Bed => &["x_range", "count", "spacing", "height_h"],
        ProbeKind::Grid => &["min", "max", "spacing", "counts"],
    };
    let given: [(&str, bool); 12] = [
        ("points", spec.points.is_some()),
        ("start", spec.start.is_some()),
        ("end", spec.end.is_some()),
        ("count", spec.count.is_some()),
        ("spacing", spec.spacing.is_some()),
        ("x", spec.x.is_some()),
        ("x_range", spec.x_range.is_some()),
        ("z_range", spec.z_range.is_some()),
        ("height_h", spec.height_h.is_some()),
        ("min", spec.min.is_some()),
        ("max", spec.max.is_some()),
        ("counts", spec.counts.is_some()),
    ];
    for (k, g) in given {
        if g && !allowed.contains(&k) {
            return Err(e(
                k,
                format!(
                    "`{k}` does not apply to a {} set (its keys: {})",
                    spec.kind.name(),
                    allowed.join(", ")
                ),
            ));
        }
    }
    if spec.count.is_some() && spec.spacing.is_some() {
        return Err(e("spacing", "give `count` or `spacing`, not both".into()));
    }
    if let Some(c) = spec.count {
        if c < 1 || (c < 2 && spec.kind == ProbeKind::Line) {
            return Err(e(
                "count",
                format!(
                    "must be at least {}",
                    if spec.kind == ProbeKind::Line { 2 } else { 1 }
                ),
            ));
        }
    }
    if let Some(s) = spec.spacing {
        if !(s.is_finite() && s > 0.0) {
            return Err(e(
                "spacing",
                format!("must be a positive length, got {}", num(s)),
            ));
        }
    }
    let vars = match &spec.variables {
        Some(v) if v.is_empty() => {
            return Err(e("variables", "no variables: give at least one".into()))
        }
        Some(v) => v.clone(),
        None if spec.kind == ProbeKind::Elevation => vec![Variable::Elevation],
        None => vec![Variable::U, Variable::V, Variable::Pressure],
    };
    for (j, v) in vars.iter().enumerate() {
        if (*v == Variable::Elevation) != (spec.kind == ProbeKind::Elevation) {
            let msg = if spec.kind == ProbeKind::Elevation {
                format!("an elevation set records only `eta`, not `{}`", v.name())
            } else {
                format!(
                    "`eta` is recorded by elevation sets (kind: elevation), not by a {} set",
                    spec.kind.name()
                )
            };
            return Err(e("variables", msg));
        }
        if vars[..j].contains(v) {
            return Err(e("variables", format!("`{}` is listed twice", v.name())));
        }
    }
    let dp = case.dp;
    let h = case.derived.h;
    let dom = case.domain;
    let swl = case.still_water_level;
    let wave_h = case.paddle.map_or(0.0, |p| p.wave_height);
    let top = match swl {
        Some(d) => (d + wave_h.max(0.1 * d) + h).min(dom.max[1]),
        None => dom.max[1],
    };
    let inside = |p: [f64; 2]| {
        p[0] >= dom.min[0] && p[0] <= dom.max[0] && p[1] >= dom.min[1] && p[1] <= dom.max[1]
    };
    let domain_txt = format!(
        "x {} to {}, z {} to {} m",
        dom.min[0], dom.max[0], dom.min[1], dom.max[1]
    );
    let mut note = String::new();
    let mut z_top = top;
    let label_x = |x: f64| format!("x={x:.3}");
    let label_z = |z: f64| format!("z={z:.3}");
    let points: Vec<Probe> = match spec.kind {
        ProbeKind::Points => {
            need("points", spec.points.is_some())?;
            let pts = spec.points.as_ref().unwrap();
            if pts.is_empty() {
                return Err(e("points", "no points".into()));
            }
            pts.iter()
                .enumerate()
                .map(|(i, p)| Probe {
                    label: format!("p{i}"),
                    x: p[0],
                    z: p[1],
                })
                .collect()
        }
        ProbeKind::Line => {
            need("start", spec.start.is_some())?;
            need("end", spec.end.is_some())?;
            need("count", spec.count.is_some() || spec.spacing.is_some())
                .map_err(|_| e("count", "a line needs `count` or `spacing`".into()))?;
            let (a, b) = (spec.start.unwrap(), spec.end.unwrap());
            let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            if len == 0.0 {
                return Err(e("end", "the line has zero length".into()));
            }
            let n = spaced_len(0.0, len, spec.count, spec.spacing);
            match spec.count {
                Some(c) => cap("count", n, format!("count {c}"))?,
                None => cap(
                    "spacing",
                    n,
                    format!(
                        "{} m long, spacing {} m",
                        num(len),
                        num(spec.spacing.unwrap_or(0.0))
                    ),
                )?,
            }
            let s = spaced(0.0, len, spec.count, spec.spacing);
            let horizontal = a[1] == b[1];
            let vertical = a[0] == b[0];
            s.iter()
                .enumerate()
                .map(|(i, &d)| {
                    let (x, z) = (
                        a[0] + (b[0] - a[0]) * d / len,
                        a[1] + (b[1] - a[1]) * d / len,
                    );
                    let label = if horizontal {
                        label_x(x)
                    } else if vertical {
                        label_z(z)
                    } else {
                        format!("p{i}")
                    };
                    Probe { label, x, z }
                })
                .collect()
        }
        ProbeKind::Vertical => {
            need("x", spec.x.is_some())?;
            let xs = spec.x.as_ref().unwrap();
            if xs.is_empty() {
                return Err(e("x", "no positions".into()));
            }
            let [z0, z1] = spec.z_range.unwrap_or([0.0, top]);
            if !(z1 > z0) {
                return Err(e(
                    "z_range",
                    format!(
                        "expected [z_from, z_to] with z_to > z_from, got [{}, {}]",
                        num(z0),
                        num(z1)
                    ),
                ));
            }
            let per = spaced_len(z0, z1, spec.count, spec.spacing.or(Some(dp)));
            let n = per * xs.len() as f64;
            let each = format!("{} per vertical at {} x", fmt_count(per), xs.len());
            match (spec.count, spec.spacing) {
                (Some(_), _) => cap("count", n, each)?,
                (None, Some(_)) => cap("spacing", n, each)?,
                (None, None) => cap("z_range", n, format!("{each}, spacing dp = {dp} m"))?,
            }
            let zs = spaced(z0, z1, spec.count, spec.spacing.or(Some(dp)));
            let multi = xs.len() > 1;
            let mut out = Vec::new();
            for &x in xs {
                for &z in &zs {
                    let label = if multi {
                        format!("x={x:.3},z={z:.3}")
                    } else {
                        label_z(z)
                    };
                    out.push(Probe { label, x, z });
                }
            }
            if z0 < h {
                note = format!("points below the bed's interface + h (z < {h:.4} m) have part of their kernel support in the bed and may read no fluid");
            }
            out
        }
        ProbeKind::Elevation => {
            let xs =
                match (&spec.x, spec.x_range) {
                    (Some(_), Some(_)) => {
                        return Err(e("x_range", "give `x` or `x_range`, not both".into()))
                    }
                    (Some(x), None) => x.clone(),
                    (None, Some([a, b])) => {
                        if !(b > a) {
                            return Err(e(
                                "x_range",
                                format!(
                                    "expected [x_from, x_to] with x_to > x_from, got [{}, {}]",
                                    num(a),
                                    num(b)
                                ),
                            ));
                        }
                        if spec.count.is_none() && spec.spacing.is_none() {
                            return Err(e(
                                "x_range",
                                "an elevation range needs `count` or `spacing`".into(),
                            ));
                        }
                        let n = spaced_len(a, b, spec.count, spec.spacing);
                        match spec.count {
                            Some(c) => cap("count", n, format!("count {c}"))?,
                            None => cap(
                                "spacing",
                                n,
                                format!(
                                    "x_range {} m long, spacing {} m",
                                    num(b - a),
                                    num(spec.spacing.unwrap_or(0.0))
                                ),
                            )?,
                        }
                        spaced(a, b, spec.count, spec.spacing)
                    }
                    (None, None) => return Err(e(
                        "x",
                        "an elevation set needs `x` (a list) or `x_range` with a count or spacing"
                            .into(),
                    )),
                };
            if spec.x.is_some() && (spec.count.is_some() || spec.spacing.is_some()) {
                return Err(e(
                    if spec.count.is_some() {
                        "count"
                    } else {
                        "spacing"
                    },
                    "applies to `x_range`, not to a list of `x`".into(),
                ));
            }
            if xs.is_empty() {
                return Err(e("x", "no positions".into()));
            }
            let [z0, z1] = spec.z_range.unwrap_or([0.0, dom.max[1]]);
            if !(z1 > z0) {
                return Err(e(
                    "z_range",
                    format!(
                        "expected [z_from, z_to] with z_to > z_from, got [{}, {}]",
                        num(z0),
                        num(z1)
                    ),
                ));
            }
            let steps = (z1 - z0) / (interp.step_dp * dp);
            if !(steps <= MAX_SEARCH_STEPS) {
                return Err(e(
                    "z_range",
                    format!(
                        "the surface search from z = {} to {} m in steps of {} dp ({} m) would take {} steps a gauge, more than {}: narrow `z_range` or raise interp.step_dp",
                        num(z0),
                        num(z1),
                        num(interp.step_dp),
                        num(interp.step_dp * dp),
                        fmt_count(steps.ceil()),
                        fmt_count(MAX_SEARCH_STEPS)
                    ),
                ));
            }
            z_top = z1;
            note = format!(
                "eta = z_surface - {}: the surface is where the fluid kernel sum drops below {} walking up from z = {z0} m in steps of {} dp ({} crossing)",
                swl.map_or("0 (no still-water level in the case)".to_string(), |d| format!("{d} m (still water)")),
                interp.surface_threshold,
                interp.step_dp,
                match interp.crossing {
                    flume_core::interp::Crossing::First => "first",
                    flume_core::interp::Crossing::Highest => "highest",
                }
            );
            xs.iter()
                .map(|&x| Probe {
                    label: label_x(x),
                    x,
                    z: z0,
                })
                .collect()
        }
        ProbeKind::Bed => {
            need("x_range", spec.x_range.is_some())?;
            let [a, b] = spec.x_range.unwrap();
            if !(b > a) {
                return Err(e(
                    "x_range",
                    format!(
                        "expected [x_from, x_to] with x_to > x_from, got [{}, {}]",
                        num(a),
                        num(b)
                    ),
                ));
            }
            let hh = spec.height_h.unwrap_or(1.0);
            if !(hh.is_finite() && hh > 0.0) {
                return Err(e("height_h", format!("must be positive, got {}", num(hh))));
            }
            let z = hh * h;
            note = format!("bed line at z = {z:.5} m = the bed's interface (z = 0) + {hh} h, h = {h:.5} m: a probe on the wall itself reads no fluid (docs/physics.md §9.3)");
            let n = spaced_len(a, b, spec.count, spec.spacing.or(Some(dp)));
            match (spec.count, spec.spacing) {
                (Some(c), _) => cap("count", n, format!("count {c}"))?,
                (None, s) => cap(
                    if s.is_some() { "spacing" } else { "x_range" },
                    n,
                    format!(
                        "x_range {} m long, spacing {} m",
                        num(b - a),
                        num(s.unwrap_or(dp))
                    ),
                )?,
            }
            spaced(a, b, spec.count, spec.spacing.or(Some(dp)))
                .into_iter()
                .map(|x| Probe {
                    label: label_x(x),
                    x,
                    z,
                })
                .collect()
        }
        ProbeKind::Grid => {
            need("min", spec.min.is_some())?;
            need("max", spec.max.is_some())?;
            let (lo, hi) = (spec.min.unwrap(), spec.max.unwrap());
            if !(hi[0] > lo[0] && hi[1] > lo[1]) {
                return Err(e(
                    "max",
                    format!(
                        "expected max > min in x and z, got min [{}, {}], max [{}, {}]",
                        num(lo[0]),
                        num(lo[1]),
                        num(hi[0]),
                        num(hi[1])
                    ),
                ));
            }
            let (xs, zs) = match (spec.counts, spec.spacing) {
                (Some(_), Some(_)) => {
                    return Err(e("counts", "give `counts` or `spacing`, not both".into()))
                }
                (Some([nx, nz]), None) => {
                    if nx < 2 || nz < 2 {
                        return Err(e("counts", "at least 2 points each way".into()));
                    }
                    cap(
                        "counts",
                        nx as f64 * nz as f64,
                        format!("counts [{nx}, {nz}]"),
                    )?;
                    (
                        spaced(lo[0], hi[0], Some(nx), None),
                        spaced(lo[1], hi[1], Some(nz), None),
                    )
                }
                (None, Some(s)) => {
                    let nx = spaced_len(lo[0], hi[0], None, Some(s));
                    let nz = spaced_len(lo[1], hi[1], None, Some(s));
                    cap(
                        "spacing",
                        nx * nz,
                        format!(
                            "{} by {} points, spacing {} m",
                            fmt_count(nx),
                            fmt_count(nz),
                            num(s)
                        ),
                    )?;
                    (
                        spaced(lo[0], hi[0], None, Some(s)),
                        spaced(lo[1], hi[1], None, Some(s)),
                    )
                }
                (None, None) => {
                    return Err(e("spacing", "a grid needs `spacing` or `counts`".into()))
                }
            };
            let mut out = Vec::with_capacity(xs.len() * zs.len());
            for &z in &zs {
                for &x in &xs {
                    out.push(Probe {
                        label: format!("p{}", out.len()),
                        x,
                        z,
                    });
                }
            }
            out
        }
    };
    if points.len() > MAX_POINTS {
        // the points list itself (kind: points), which the file holds
        return Err(e(
            "points",
            format!(
                "{} points is too many (at most 2 000 000 a set)",
                points.len()
            ),
        ));
    }
    for p in &points {
        if !(p.x.is_finite() && p.z.is_finite() && inside([p.x, p.z])) {
            let key = match spec.kind {
                ProbeKind::Points => "points",
                ProbeKind::Line => "end",
                ProbeKind::Vertical => {
                    if inside([p.x, dom.min[1]]) {
                        "z_range"
                    } else {
                        "x"
                    }
                }
                ProbeKind::Elevation => {
                    if spec.x.is_some() {
                        "x"
                    } else {
                        "x_range"
                    }
                }
                ProbeKind::Bed => "x_range",
                ProbeKind::Grid => "max",
            };
            return Err(e(
                key,
                format!(
                    "probe point ({}, {}) is outside the case's domain ({domain_txt})",
                    num(p.x),
                    num(p.z)
                ),
            ));
        }
    }
    Ok(ProbeSet {
        name: spec.name.clone(),
        kind: spec.kind,
        vars,
        points,
        z_top,
        note,
    })
}
