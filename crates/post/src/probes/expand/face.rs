//! Face sets: pressure sensors along a face of a named body, placed from the body's centre,
//! and the body lookup that body-relative points share.

use super::*;

/// The body named `name` in the case, or the error at `body` listing the case's bodies.
pub(super) fn find_body<'c>(
    cx: &SetCx,
    case: &'c ResolvedCase,
    name: &str,
) -> Result<&'c flume_core::resolve::ResolvedBody, CaseError> {
    case.bodies.iter().find(|b| b.name == name).ok_or_else(|| {
        let known: Vec<&str> = case.bodies.iter().map(|b| b.name.as_str()).collect();
        cx.err(
            "body",
            if known.is_empty() {
                format!("the case has no body `{name}`: it has no named bodies (`geometry.bodies` or `flume.bodies` in its case file)")
            } else {
                format!(
                    "the case has no body `{name}`: its bodies are {}",
                    known.join(", ")
                )
            },
        )
    })
}

/// A face set's geometry: the sensors' line (absolute positions), the body's outward normal
/// on it, the number of sensors and the length each stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct Face {
    /// The body's name.
    pub body: String,
    /// The line's start [x, z] [m].
    pub start: [f64; 2],
    /// The line's end [x, z] [m].
    pub end: [f64; 2],
    /// The unit normal out of the body, into the water (the side of the line away from the
    /// body's centre).
    pub normal: [f64; 2],
    /// How far out of the face into the water the sensors sit [m] (`height_h` h).
    pub offset: f64,
    /// Number of sensors.
    pub count: usize,
    /// Each sensor's share of the line [m] (its length over `count`).
    pub ds: f64,
}

impl Face {
    /// The sensors' positions: the middles of `count` equal segments, `offset` out of the
    /// face along the normal.
    pub fn sensors(&self) -> Vec<[f64; 2]> {
        (0..self.count)
            .map(|i| {
                let f = (i as f64 + 0.5) / self.count as f64;
                [
                    self.start[0]
                        + f * (self.end[0] - self.start[0])
                        + self.offset * self.normal[0],
                    self.start[1]
                        + f * (self.end[1] - self.start[1])
                        + self.offset * self.normal[1],
                ]
            })
            .collect()
    }
}

/// The geometry of face set `index` (`spec`, kind `face`) in `case`, checked: the body exists,
/// the line has a length and does not pass through the body's centre, the count is capped.
pub fn face_geometry(
    spec: &ProbeSpec,
    index: usize,
    case: &ResolvedCase,
    src: &Source,
) -> Result<Face, CaseError> {
    let cx = SetCx { spec, index, src };
    cx.need("body", spec.body.is_some())?;
    cx.need("start", spec.start.is_some())?;
    cx.need("end", spec.end.is_some())?;
    let body = find_body(&cx, case, spec.body.as_deref().unwrap_or_default())?;
    let (a, b) = (spec.start.unwrap(), spec.end.unwrap());
    if !(a.iter().chain(&b).all(|v| v.is_finite())) {
        return Err(cx.err("start", "expected finite offsets [dx, dz] [m]".into()));
    }
    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
    if !(len > 0.0) {
        return Err(cx.err(
            "end",
            "the face has zero length (`end` equals `start`)".into(),
        ));
    }
    let count = match (spec.count, spec.spacing) {
        (Some(n), _) => {
            cx.cap("count", n as f64, format!("count {n}"))?;
            n
        }
        (None, Some(s)) => {
            let n = (len / s).round().max(1.0);
            cx.cap(
                "spacing",
                n,
                format!("{} m long, spacing {} m", num(len), num(s)),
            )?;
            n as usize
        }
        (None, None) => {
            return Err(cx.err("count", "a face set needs `count` or `spacing`".into()));
        }
    };
    let t = [(b[0] - a[0]) / len, (b[1] - a[1]) / len];
    let mut n = [t[1], -t[0]];
    // the line's middle relative to the centre decides which side is the body's
    let side = 0.5 * ((a[0] + b[0]) * n[0] + (a[1] + b[1]) * n[1]);
    if side.abs() < 1e-9 * len.max(1.0) {
        return Err(cx.err(
            "start",
            format!(
                "the face from [{}, {}] to [{}, {}] passes through the body's centre, so which side is the water is unknown: give the offsets of a face on the body's outline",
                num(a[0]), num(a[1]), num(b[0]), num(b[1])
            ),
        ));
    }
    if side < 0.0 {
        n = [-n[0], -n[1]];
    }
    let hh = spec.height_h.unwrap_or(1.0);
    if !(hh.is_finite() && hh >= 0.0) {
        return Err(cx.err(
            "height_h",
            format!("must be a distance >= 0 in units of h, got {}", num(hh)),
        ));
    }
    let c = body.centre;
    Ok(Face {
        offset: hh * case.derived.h,
        body: body.name.clone(),
        start: [c[0] + a[0], c[1] + a[1]],
        end: [c[0] + b[0], c[1] + b[1]],
        normal: n,
        count,
        ds: len / count as f64,
    })
}

/// A `face` set: pressure sensors along a face of a body ([`face_geometry`]), labelled by z
/// on a vertical face, by x on a horizontal one, else s0, s1, ...
pub(super) fn face_set(cx: &SetCx, case: &ResolvedCase) -> Result<Expanded, CaseError> {
    let f = face_geometry(cx.spec, cx.index, case, cx.src)?;
    let vertical = f.start[0] == f.end[0];
    let horizontal = f.start[1] == f.end[1];
    let off = f.offset;
    let points = f
        .sensors()
        .into_iter()
        .enumerate()
        .map(|(i, p)| Probe {
            label: if vertical {
                label_z(p[1])
            } else if horizontal {
                label_x(p[0])
            } else {
                format!("s{i}")
            },
            x: p[0],
            z: p[1],
        })
        .collect();
    Ok(Expanded {
        points,
        z_top: None,
        note: format!(
            "pressure sensors on the face of body `{}` (outward normal [{:.4}, {:.4}]), {} m out of it into the water, each standing for {} m of the face; part of a sensor's kernel support lies in the body, so it reads no fluid only below half the interpolation threshold",
            f.body, f.normal[0], f.normal[1], num(off), num(f.ds)
        ),
    })
}
