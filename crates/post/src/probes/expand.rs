//! Probe sets expanded into points, checked against the case.

use super::*;
use flume_core::case::{BoxSpec, CaseError};
use flume_core::interp::InterpSettings;
use flume_core::ResolvedCase;

mod face;
pub use face::{face_geometry, Face};
use face::{face_set, find_body};

/// How to make a set smaller, by the key that sized it.
fn fix_for(key: &str) -> &'static str {
    match key {
        "count" | "counts" => "lower it",
        "spacing" => "raise it (a length in metres)",
        _ => "give a coarser `spacing` or a `count`",
    }
}

/// The probe set being expanded and where its errors point.
struct SetCx<'a> {
    spec: &'a ProbeSpec,
    index: usize,
    src: &'a Source<'a>,
}

impl SetCx<'_> {
    /// An error at `key` of this set.
    fn err(&self, key: &str, msg: String) -> CaseError {
        self.src.item_err("probes", self.index, Some(key), msg)
    }

    /// Refuses the set when `key`, which its kind needs, is not given (`v` false).
    fn need(&self, key: &str, v: bool) -> Result<(), CaseError> {
        if v {
            Ok(())
        } else {
            Err(self.err(
                key,
                format!("a {} set needs `{key}`", self.spec.kind.name()),
            ))
        }
    }

    /// Refuses a set whose size, estimated before anything is built, exceeds MAX_POINTS.
    fn cap(&self, key: &str, n: f64, how: String) -> Result<(), CaseError> {
        check_count(n, &format!("the set ({how})"))
            .map_err(|m| self.err(key, format!("{m}: {}", fix_for(key))))
    }

    /// Caps a set spaced along one length: by `count` when given, else by the spacing
    /// (`default_spacing` when none is given, which then blames `x_range`).
    fn cap_spaced(&self, n: f64, long: String, default_spacing: f64) -> Result<(), CaseError> {
        let spec = self.spec;
        match spec.count {
            Some(c) => self.cap("count", n, format!("count {c}")),
            None => self.cap(
                if spec.spacing.is_some() {
                    "spacing"
                } else {
                    "x_range"
                },
                n,
                format!(
                    "{long} m long, spacing {} m",
                    num(spec.spacing.unwrap_or(default_spacing))
                ),
            ),
        }
    }

    /// Refuses a range `[a, b]` of coordinate `axis` (`x` or `z`) unless b > a.
    fn check_range(&self, key: &str, axis: &str, [a, b]: [f64; 2]) -> Result<(), CaseError> {
        if b > a {
            return Ok(());
        }
        Err(self.err(
            key,
            format!(
                "expected [{axis}_from, {axis}_to] with {axis}_to > {axis}_from, got [{}, {}]",
                num(a),
                num(b)
            ),
        ))
    }
}

/// A kind's points with what the set records besides them.
struct Expanded {
    points: Vec<Probe>,
    /// The top of the set's search, where it is not the water's top.
    z_top: Option<f64>,
    note: String,
}

impl Expanded {
    /// Points with no note and the default top.
    fn plain(points: Vec<Probe>) -> Self {
        Expanded {
            points,
            z_top: None,
            note: String::new(),
        }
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
    let cx = SetCx { spec, index, src };
    check_keys(&cx)?;
    check_count_and_spacing(&cx)?;
    let vars = variables(&cx)?;
    let top = water_top(case);
    let ex = match spec.kind {
        ProbeKind::Points => points_set(&cx, case)?,
        ProbeKind::Line => line_set(&cx)?,
        ProbeKind::Vertical => vertical_set(&cx, case, top)?,
        ProbeKind::Elevation => elevation_set(&cx, case, interp)?,
        ProbeKind::Bed => bed_set(&cx, case)?,
        ProbeKind::Grid => grid_set(&cx)?,
        ProbeKind::Face => face_set(&cx, case)?,
    };
    check_points(&cx, case.domain, &ex.points)?;
    Ok(ProbeSet {
        name: spec.name.clone(),
        kind: spec.kind,
        vars,
        points: ex.points,
        z_top: ex.z_top.unwrap_or(top),
        note: ex.note,
    })
}

/// Refuses a key that the set's kind does not take.
fn check_keys(cx: &SetCx) -> Result<(), CaseError> {
    let spec = cx.spec;
    let allowed: &[&str] = match spec.kind {
        ProbeKind::Points => &["points", "body"],
        ProbeKind::Line => &["start", "end", "count", "spacing"],
        ProbeKind::Vertical => &["x", "z_range", "count", "spacing"],
        ProbeKind::Elevation => &["x", "x_range", "z_range", "count", "spacing"],
        ProbeKind::Bed => &["x_range", "count", "spacing", "height_h"],
        ProbeKind::Grid => &["min", "max", "spacing", "counts"],
        ProbeKind::Face => &["body", "start", "end", "count", "spacing", "height_h"],
    };
    let given: [(&str, bool); 13] = [
        ("body", spec.body.is_some()),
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
            return Err(cx.err(
                k,
                format!(
                    "`{k}` does not apply to a {} set (its keys: {})",
                    spec.kind.name(),
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// Refuses `count` with `spacing`, too small a count and a spacing that is not a length.
fn check_count_and_spacing(cx: &SetCx) -> Result<(), CaseError> {
    let spec = cx.spec;
    if spec.count.is_some() && spec.spacing.is_some() {
        return Err(cx.err("spacing", "give `count` or `spacing`, not both".into()));
    }
    if let Some(c) = spec.count {
        if c < 1 || (c < 2 && spec.kind == ProbeKind::Line) {
            return Err(cx.err(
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
            return Err(cx.err(
                "spacing",
                format!("must be a positive length, got {}", num(s)),
            ));
        }
    }
    Ok(())
}

/// The variables the set records (the kind's default when none are listed), checked.
fn variables(cx: &SetCx) -> Result<Vec<Variable>, CaseError> {
    let spec = cx.spec;
    let vars = match &spec.variables {
        Some(v) if v.is_empty() => {
            return Err(cx.err("variables", "no variables: give at least one".into()))
        }
        Some(v) if spec.kind == ProbeKind::Face && v.as_slice() != [Variable::Pressure] => {
            return Err(cx.err(
                "variables",
                "a face set records only `p` (its integral is the force on the face): leave `variables` out or give [p]".into(),
            ))
        }
        Some(v) => v.clone(),
        None if spec.kind == ProbeKind::Elevation => vec![Variable::Elevation],
        None if spec.kind == ProbeKind::Face => vec![Variable::Pressure],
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
            return Err(cx.err("variables", msg));
        }
        if vars[..j].contains(v) {
            return Err(cx.err("variables", format!("`{}` is listed twice", v.name())));
        }
    }
    Ok(vars)
}

/// The highest the water can reach: still water + the wave height (at least a tenth of the
/// depth) + h, within the domain; the domain's top when the case has no still water.
fn water_top(case: &ResolvedCase) -> f64 {
    let dom = case.domain;
    let wave_h = case.paddle.as_ref().map_or(0.0, |p| p.wave_height);
    match case.still_water_level {
        Some(d) => (d + wave_h.max(0.1 * d) + case.derived.h).min(dom.max[1]),
        None => dom.max[1],
    }
}

/// The label of a point named by its x.
fn label_x(x: f64) -> String {
    format!("x={x:.3}")
}

/// The label of a point named by its z.
fn label_z(z: f64) -> String {
    format!("z={z:.3}")
}

/// A `points` set: the listed points, labelled p0, p1, ...; with `body`, offsets [dx, dz]
/// from the body's centre.
fn points_set(cx: &SetCx, case: &ResolvedCase) -> Result<Expanded, CaseError> {
    cx.need("points", cx.spec.points.is_some())?;
    let pts = cx.spec.points.as_ref().unwrap();
    if pts.is_empty() {
        return Err(cx.err("points", "no points".into()));
    }
    let Some(name) = &cx.spec.body else {
        return Ok(Expanded::plain(labelled_points(pts)));
    };
    let c = find_body(cx, case, name)?.centre;
    let moved: Vec<[f64; 2]> = pts.iter().map(|p| [c[0] + p[0], c[1] + p[1]]).collect();
    let mut ex = Expanded::plain(labelled_points(&moved));
    ex.note = format!(
        "points relative to the centre of body `{name}` ({}, {}) m",
        num(c[0]),
        num(c[1])
    );
    Ok(ex)
}

/// Probes at the points `pts` (x, z), labelled p0, p1, ...
pub fn labelled_points(pts: &[[f64; 2]]) -> Vec<Probe> {
    pts.iter()
        .enumerate()
        .map(|(i, p)| Probe {
            label: format!("p{i}"),
            x: p[0],
            z: p[1],
        })
        .collect()
}

/// A `line` set: points spaced from `start` to `end`, labelled by x or z where the line is
/// horizontal or vertical.
fn line_set(cx: &SetCx) -> Result<Expanded, CaseError> {
    let spec = cx.spec;
    cx.need("start", spec.start.is_some())?;
    cx.need("end", spec.end.is_some())?;
    if !(spec.count.is_some() || spec.spacing.is_some()) {
        return Err(cx.err("count", "a line needs `count` or `spacing`".into()));
    }
    let (a, b) = (spec.start.unwrap(), spec.end.unwrap());
    let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    if len == 0.0 {
        return Err(cx.err("end", "the line has zero length".into()));
    }
    let n = spaced_len(0.0, len, spec.count, spec.spacing);
    cx.cap_spaced(n, num(len), 0.0)?;
    let s = spaced(0.0, len, spec.count, spec.spacing);
    let horizontal = a[1] == b[1];
    let vertical = a[0] == b[0];
    let points = s
        .iter()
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
        .collect();
    Ok(Expanded::plain(points))
}

/// A `vertical` set: at each x, points spaced over `z_range` (default the bed to `top`,
/// spacing dp).
fn vertical_set(cx: &SetCx, case: &ResolvedCase, top: f64) -> Result<Expanded, CaseError> {
    let spec = cx.spec;
    let (dp, h) = (case.dp, case.derived.h);
    cx.need("x", spec.x.is_some())?;
    let xs = spec.x.as_ref().unwrap();
    if xs.is_empty() {
        return Err(cx.err("x", "no positions".into()));
    }
    let [z0, z1] = spec.z_range.unwrap_or([0.0, top]);
    cx.check_range("z_range", "z", [z0, z1])?;
    let per = spaced_len(z0, z1, spec.count, spec.spacing.or(Some(dp)));
    let n = per * xs.len() as f64;
    let each = format!("{} per vertical at {} x", fmt_count(per), xs.len());
    match (spec.count, spec.spacing) {
        (Some(_), _) => cx.cap("count", n, each)?,
        (None, Some(_)) => cx.cap("spacing", n, each)?,
        (None, None) => cx.cap("z_range", n, format!("{each}, spacing dp = {dp} m"))?,
    }
    let zs = spaced(z0, z1, spec.count, spec.spacing.or(Some(dp)));
    let multi = xs.len() > 1;
    let mut points = Vec::new();
    for &x in xs {
        for &z in &zs {
            let label = if multi {
                format!("x={x:.3},z={z:.3}")
            } else {
                label_z(z)
            };
            points.push(Probe { label, x, z });
        }
    }
    let mut ex = Expanded::plain(points);
    if z0 < h {
        ex.note = format!("points below the bed's interface + h (z < {h:.4} m) have part of their kernel support in the bed and may read no fluid");
    }
    Ok(ex)
}

/// An `elevation` set: one gauge at each x, searching for the surface up `z_range` (default
/// the bed to the domain's top).
fn elevation_set(
    cx: &SetCx,
    case: &ResolvedCase,
    interp: &InterpSettings,
) -> Result<Expanded, CaseError> {
    let spec = cx.spec;
    let dp = case.dp;
    let xs = elevation_xs(cx)?;
    if spec.x.is_some() && (spec.count.is_some() || spec.spacing.is_some()) {
        return Err(cx.err(
            if spec.count.is_some() {
                "count"
            } else {
                "spacing"
            },
            "applies to `x_range`, not to a list of `x`".into(),
        ));
    }
    if xs.is_empty() {
        return Err(cx.err("x", "no positions".into()));
    }
    let [z0, z1] = spec.z_range.unwrap_or([0.0, case.domain.max[1]]);
    cx.check_range("z_range", "z", [z0, z1])?;
    let steps = (z1 - z0) / (interp.step_dp * dp);
    if !(steps <= MAX_SEARCH_STEPS) {
        return Err(cx.err(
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
    let points = xs
        .iter()
        .map(|&x| Probe {
            label: label_x(x),
            x,
            z: z0,
        })
        .collect();
    Ok(Expanded {
        points,
        z_top: Some(z1),
        note: elevation_note(case.still_water_level, z0, interp),
    })
}

/// The gauges' x: the `x` list, or `x_range` spaced by `count` or `spacing`.
fn elevation_xs(cx: &SetCx) -> Result<Vec<f64>, CaseError> {
    let spec = cx.spec;
    match (&spec.x, spec.x_range) {
        (Some(_), Some(_)) => Err(cx.err("x_range", "give `x` or `x_range`, not both".into())),
        (Some(x), None) => Ok(x.clone()),
        (None, Some([a, b])) => {
            cx.check_range("x_range", "x", [a, b])?;
            if spec.count.is_none() && spec.spacing.is_none() {
                return Err(cx.err(
                    "x_range",
                    "an elevation range needs `count` or `spacing`".into(),
                ));
            }
            let n = spaced_len(a, b, spec.count, spec.spacing);
            cx.cap_spaced(n, format!("x_range {}", num(b - a)), 0.0)?;
            Ok(spaced(a, b, spec.count, spec.spacing))
        }
        (None, None) => Err(cx.err(
            "x",
            "an elevation set needs `x` (a list) or `x_range` with a count or spacing".into(),
        )),
    }
}

/// How an elevation set measures eta, for its note.
fn elevation_note(swl: Option<f64>, z0: f64, interp: &InterpSettings) -> String {
    format!(
        "eta = z_surface - {}: the surface is where the fluid kernel sum drops below {} walking up from z = {z0} m in steps of {} dp ({} crossing)",
        swl.map_or("0 (no still-water level in the case)".to_string(), |d| format!("{d} m (still water)")),
        interp.surface_threshold,
        interp.step_dp,
        match interp.crossing {
            flume_core::interp::Crossing::First => "first",
            flume_core::interp::Crossing::Highest => "highest",
        }
    )
}

/// A `bed` set: points spaced over `x_range` (default spacing dp) at `height_h` h above the
/// bed.
fn bed_set(cx: &SetCx, case: &ResolvedCase) -> Result<Expanded, CaseError> {
    let spec = cx.spec;
    let (dp, h) = (case.dp, case.derived.h);
    cx.need("x_range", spec.x_range.is_some())?;
    let [a, b] = spec.x_range.unwrap();
    cx.check_range("x_range", "x", [a, b])?;
    let hh = spec.height_h.unwrap_or(1.0);
    if !(hh.is_finite() && hh > 0.0) {
        return Err(cx.err("height_h", format!("must be positive, got {}", num(hh))));
    }
    let z = hh * h;
    let note = format!("bed line at z = {z:.5} m = the bed's interface (z = 0) + {hh} h, h = {h:.5} m: a probe on the wall itself reads no fluid (docs/physics.md §9.3)");
    let n = spaced_len(a, b, spec.count, spec.spacing.or(Some(dp)));
    cx.cap_spaced(n, format!("x_range {}", num(b - a)), dp)?;
    let points = spaced(a, b, spec.count, spec.spacing.or(Some(dp)))
        .into_iter()
        .map(|x| Probe {
            label: label_x(x),
            x,
            z,
        })
        .collect();
    Ok(Expanded {
        points,
        z_top: None,
        note,
    })
}

/// A `grid` set: points from `min` to `max`, row by row in z, labelled p0, p1, ...
fn grid_set(cx: &SetCx) -> Result<Expanded, CaseError> {
    let spec = cx.spec;
    cx.need("min", spec.min.is_some())?;
    cx.need("max", spec.max.is_some())?;
    let (lo, hi) = (spec.min.unwrap(), spec.max.unwrap());
    if !(hi[0] > lo[0] && hi[1] > lo[1]) {
        return Err(cx.err(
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
    let (xs, zs) = grid_axes(cx, lo, hi)?;
    let mut points = Vec::with_capacity(xs.len() * zs.len());
    for &z in &zs {
        for &x in &xs {
            points.push(Probe {
                label: format!("p{}", points.len()),
                x,
                z,
            });
        }
    }
    Ok(Expanded::plain(points))
}

/// The grid's x and z, by `counts` or `spacing` (one of them), capped in size.
fn grid_axes(cx: &SetCx, lo: [f64; 2], hi: [f64; 2]) -> Result<(Vec<f64>, Vec<f64>), CaseError> {
    match (cx.spec.counts, cx.spec.spacing) {
        (Some(_), Some(_)) => Err(cx.err("counts", "give `counts` or `spacing`, not both".into())),
        (Some([nx, nz]), None) => {
            if nx < 2 || nz < 2 {
                return Err(cx.err("counts", "at least 2 points each way".into()));
            }
            cx.cap(
                "counts",
                nx as f64 * nz as f64,
                format!("counts [{nx}, {nz}]"),
            )?;
            Ok((
                spaced(lo[0], hi[0], Some(nx), None),
                spaced(lo[1], hi[1], Some(nz), None),
            ))
        }
        (None, Some(s)) => {
            let nx = spaced_len(lo[0], hi[0], None, Some(s));
            let nz = spaced_len(lo[1], hi[1], None, Some(s));
            cx.cap(
                "spacing",
                nx * nz,
                format!(
                    "{} by {} points, spacing {} m",
                    fmt_count(nx),
                    fmt_count(nz),
                    num(s)
                ),
            )?;
            Ok((
                spaced(lo[0], hi[0], None, Some(s)),
                spaced(lo[1], hi[1], None, Some(s)),
            ))
        }
        (None, None) => Err(cx.err("spacing", "a grid needs `spacing` or `counts`".into())),
    }
}

/// Whether `p` lies in the domain (edges included).
fn inside(dom: BoxSpec, p: [f64; 2]) -> bool {
    p[0] >= dom.min[0] && p[0] <= dom.max[0] && p[1] >= dom.min[1] && p[1] <= dom.max[1]
}

/// Refuses too many points, or a point outside the case's domain.
fn check_points(cx: &SetCx, dom: BoxSpec, points: &[Probe]) -> Result<(), CaseError> {
    if points.len() > MAX_POINTS {
        // the points list itself (kind: points), which the file holds
        return Err(cx.err(
            "points",
            format!(
                "{} points is too many (at most 2 000 000 a set)",
                points.len()
            ),
        ));
    }
    let domain_txt = format!(
        "x {} to {}, z {} to {} m",
        dom.min[0], dom.max[0], dom.min[1], dom.max[1]
    );
    for p in points {
        if !(p.x.is_finite() && p.z.is_finite() && inside(dom, [p.x, p.z])) {
            return Err(cx.err(
                outside_key(cx.spec, dom, p),
                format!(
                    "probe point ({}, {}) is outside the case's domain ({domain_txt})",
                    num(p.x),
                    num(p.z)
                ),
            ));
        }
    }
    Ok(())
}

/// The key to blame for point `p` lying outside the domain.
fn outside_key(spec: &ProbeSpec, dom: BoxSpec, p: &Probe) -> &'static str {
    match spec.kind {
        ProbeKind::Points => "points",
        ProbeKind::Line => "end",
        ProbeKind::Vertical => {
            if inside(dom, [p.x, dom.min[1]]) {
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
        ProbeKind::Face => "end",
    }
}
