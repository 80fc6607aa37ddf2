//! Field checks shared by every section: positive and finite numbers, names, output paths,
//! layer counts, boxes and polygons, each error located at its field.

use super::geometry::BoxSpec;
use crate::error::CaseError;
use std::path::Path;

/// The most boundary layers a wall may have. Full kernel support takes ceil(2h/dp) layers (4 at
/// the default h = 1.2 sqrt(2) dp, 7 at h/dp = 3); more than 100 is never needed and only costs
/// particles (a typo such as `layers: 4000000000` would ask for billions).
pub const MAX_LAYERS: u32 = 100;

/// A number for messages: as written for ordinary magnitudes, with an exponent for tiny and
/// huge ones (`1e-300`, not three hundred zeros).
pub fn show(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e15).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Checks that `v` is a finite number > 0 (the error names `field` and its line in `text`).
pub fn check_positive(file: &Path, text: &str, field: &str, v: f64) -> Result<(), CaseError> {
    require(v.is_finite() && v > 0.0, file, text, field, || {
        format!("must be a positive number, got {}", show(v))
    })
}

/// Checks that `v` is a finite number >= 0.
pub fn check_non_negative(file: &Path, text: &str, field: &str, v: f64) -> Result<(), CaseError> {
    require(v.is_finite() && v >= 0.0, file, text, field, || {
        format!("must be >= 0, got {}", show(v))
    })
}

/// `Ok` where `ok` holds, else the error `message()` located at `field` in `text`.
fn require(
    ok: bool,
    file: &Path,
    text: &str,
    field: &str,
    message: impl FnOnce() -> String,
) -> Result<(), CaseError> {
    if ok {
        Ok(())
    } else {
        Err(CaseError::at_field(file, text, field, message()))
    }
}

/// Why `name` is not a case name, or None: a case name is one folder name (the default output
/// directory is `out/<name>`), never a path: not empty, not `.` or `..`, without `/`, `\`,
/// NUL or other control characters, at most 255 bytes.
pub fn name_problem(name: &str) -> Option<String> {
    let head: String = name
        .chars()
        .take(crate::message::MAX_QUOTED_CHARS + 1)
        .collect();
    let shown = format!(
        "`{}`",
        crate::message::elide(
            &head.escape_default().to_string(),
            crate::message::MAX_QUOTED_CHARS
        )
    );
    if name.trim().is_empty() {
        Some("must not be empty".into())
    } else if name == "." || name == ".." {
        Some(format!(
            "{shown} is not a case name: the name is one folder name (the output goes to out/<name>); to write elsewhere set `output:` or use --out"
        ))
    } else if name.contains(['/', '\\']) {
        Some(format!(
            "{shown} must be one folder name, without `/` or `\\` (the output goes to out/<name>); to write elsewhere set `output:` or use --out"
        ))
    } else if name.chars().any(char::is_control) {
        Some(format!("{shown} must not contain control characters"))
    } else if name.len() > 255 {
        Some(format!(
            "is {} bytes long: a folder name has at most 255",
            name.len()
        ))
    } else {
        None
    }
}

/// Checks the case name (see [`name_problem`]); the error names the field `name`.
pub fn check_name(file: &Path, text: &str, name: &str) -> Result<(), CaseError> {
    match name_problem(name) {
        Some(m) => Err(CaseError::at_field(file, text, "name", m)),
        None => Ok(()),
    }
}

/// Why `out` cannot be an output directory, or None: not empty, no NUL or control characters.
pub fn output_problem(out: &Path) -> Option<String> {
    let s = out.to_string_lossy();
    if s.trim().is_empty() {
        Some("must not be empty (leave it out for out/<name>)".into())
    } else if s.chars().any(char::is_control) {
        Some("must not contain control characters".into())
    } else {
        None
    }
}

/// Checks an output directory (see [`output_problem`]).
pub fn check_output(file: &Path, text: &str, field: &str, out: &Path) -> Result<(), CaseError> {
    match output_problem(out) {
        Some(m) => Err(CaseError::at_field(file, text, field, m)),
        None => Ok(()),
    }
}

/// Checks a wall's number of boundary layers: 1 to [`MAX_LAYERS`] (`wall`: the wall's 0-based
/// index, for the message).
pub fn check_layers(
    file: &Path,
    text: &str,
    field: &str,
    wall: Option<usize>,
    layers: u32,
) -> Result<(), CaseError> {
    let which = wall
        .map(|i| format!("wall {}: ", i + 1))
        .unwrap_or_default();
    require(layers != 0, file, text, field, || {
        format!("{which}layers must be at least 1")
    })?;
    require(layers <= MAX_LAYERS, file, text, field, || {
        format!(
            "{which}layers must be at most {MAX_LAYERS}, got {layers}: full kernel support takes ceil(2h/dp) layers (4 at the default h)"
        )
    })
}

pub(super) fn finite2(p: &[f64; 2]) -> bool {
    p[0].is_finite() && p[1].is_finite()
}

/// Checks that `b` is a box: finite corners with min < max in x and z (`i`: the item's
/// 0-based index in its list, for the message).
pub fn check_box(
    file: &Path,
    text: &str,
    field: &str,
    i: usize,
    b: &BoxSpec,
) -> Result<(), CaseError> {
    let bad = !finite2(&b.min) || !finite2(&b.max) || b.max[0] <= b.min[0] || b.max[1] <= b.min[1];
    require(!bad, file, text, field, || {
        format!(
            "item {}: a box needs finite min < max in x and z, got min {:?} max {:?}",
            i + 1,
            b.min,
            b.max
        )
    })
}

pub(super) fn check_polygon(
    file: &Path,
    text: &str,
    field: &str,
    i: usize,
    p: &[[f64; 2]],
    min: usize,
) -> Result<(), CaseError> {
    let bad = p.len() < min || !p.iter().all(finite2);
    require(!bad, file, text, field, || {
        format!(
            "item {}: needs at least {min} finite vertices [x, z], got {}",
            i + 1,
            p.len()
        )
    })
}

/// Which list of `geometry:` regions: fluid regions (`box` or `polygon`) or walls (`box` or
/// `polyline`).
pub(super) struct RegionList {
    /// The list's field, `geometry.fluid` or `geometry.walls`.
    pub list: &'static str,
    /// What one item is called in the message (`fluid region`, `wall`).
    pub noun: &'static str,
    /// The key of the vertex-list form (`polygon`, `polyline`).
    pub points_key: &'static str,
    /// The fewest vertices the vertex-list form takes.
    pub min_points: usize,
}

/// Checks item `i` of a region list: exactly one of a box or a vertex list, and that one valid.
pub(super) fn check_region(
    file: &Path,
    text: &str,
    kind: &RegionList,
    i: usize,
    shape: (Option<&BoxSpec>, Option<&Vec<[f64; 2]>>),
) -> Result<(), CaseError> {
    match shape {
        (Some(b), None) => check_box(file, text, &format!("{}.box", kind.list), i, b),
        (None, Some(p)) => {
            let field = format!("{}.{}", kind.list, kind.points_key);
            check_polygon(file, text, &field, i, p, kind.min_points)
        }
        _ => Err(CaseError::at_field(
            file,
            text,
            kind.list,
            format!(
                "{} {} needs exactly one of `box` or `{}`",
                kind.noun,
                i + 1,
                kind.points_key
            ),
        )),
    }
}
