//! Reading the probes file and the checks that need no frames: values, sizes and limits.

use super::*;
use flume_core::case::CaseError;
use flume_core::ResolvedCase;
use std::path::Path;

/// Reads the probes file, with located errors.
pub fn load(path: &Path) -> Result<(LinesFile, String), CaseError> {
    flume_core::case::read_yaml(path)
}

/// Reads the probes file with `--set KEY=VALUE` overrides applied ([`flume_core::sets`]).
pub fn load_with(path: &Path, sets: &[String]) -> Result<(LinesFile, String), CaseError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| CaseError::whole_file(path, format!("cannot read the file: {e}")))?;
    let lf = flume_core::sets::parse_with(path, &text, sets)?;
    Ok((lf, text))
}

/// Checks what can be checked without the case.
pub fn validate(lf: &LinesFile, src: &Source) -> Result<(), CaseError> {
    lf.interp.validate(src.file, src.text, "interp")?;
    if let Err(m) = parse_separator(&lf.csv.separator) {
        return Err(src.err("csv.separator", m.to_string()));
    }
    check_times(&lf.times, src)?;
    if let Some(r) = &lf.report {
        validate_report(r, src)?;
    }
    if let Some(l) = &lf.loads {
        check_loads(l, src)?;
    }
    if let Some(r) = &lf.runup {
        check_runup(r, src)?;
    }
    if lf.probes.is_empty()
        && lf.crests.is_empty()
        && lf.report.is_none()
        && lf.loads.is_none()
        && lf.runup.is_none()
    {
        return Err(src.err(
            "probes",
            "no probe sets: add at least one under `probes:` (or a `crests:` or `runup:` entry)",
        ));
    }
    check_set_names(&lf.probes, src)?;
    if let Some(w) = &lf.waves {
        check_waves(w, &lf.probes, src)?;
    }
    for (i, c) in lf.crests.iter().enumerate() {
        check_crest(i, c, src)?;
    }
    Ok(())
}

/// Checks `loads:`: a window of finite, ordered times (not `steady`), a smoothing width that
/// is a finite length of time >= 0.
fn check_loads(l: &LoadsSpec, src: &Source) -> Result<(), CaseError> {
    match l.window {
        Some(WindowSpec::Steady) => {
            return Err(src.err(
                "loads.window",
                "`steady` is a window of the wave gauges; give the loads' window as [FROM, TO] (seconds, `end` or `end - SECONDS`)",
            ))
        }
        Some(w) => w
            .check()
            .map_err(|e| src.err("loads.window", e.to_string()))?,
        None => {}
    }
    if let Some(s) = l.smooth {
        if !(s.is_finite() && s >= 0.0) {
            return Err(src.err(
                "loads.smooth",
                format!(
                    "the moving average's width must be a time >= 0 [s], got {}",
                    num(s)
                ),
            ));
        }
    }
    Ok(())
}

/// Checks `times:`: one way of selecting, an ordered range of finite times, a positive
/// `every` and lists of finite times that are not empty.
fn check_times(t: &TimesSpec, src: &Source) -> Result<(), CaseError> {
    if t.list.is_some() as u8
        + t.nearest.is_some() as u8
        + (t.from.is_some() || t.to.is_some()) as u8
        > 1
    {
        return Err(src.err(
            "times",
            "give one of `list`, `nearest`, or a range (`from`/`to`)",
        ));
    }
    let ordered = match (t.from, t.to) {
        (Some(TimeRef::At(a)), Some(TimeRef::At(b))) => !(b < a),
        (Some(TimeRef::FromEnd(a)), Some(TimeRef::FromEnd(b))) => !(b > a),
        _ => true,
    };
    if !ordered {
        return Err(src.err(
            "times.to",
            format!(
                "the range ends ({} s) before it starts ({} s)",
                t.to.map(|v| v.describe()).unwrap_or_default(),
                t.from.map(|v| v.describe()).unwrap_or_default()
            ),
        ));
    }
    if t.every == Some(0) {
        return Err(src.err("times.every", "must be at least 1"));
    }
    for (key, v) in [("from", t.from), ("to", t.to)] {
        if let Some(v) = v {
            if !v.is_finite() {
                return Err(src.err(
                    &format!("times.{key}"),
                    format!("{} is not a time: give a finite time in seconds (or `end`, `end - SECONDS`), or leave `{key}` out for no bound", v.describe()),
                ));
            }
        }
    }
    for (key, list) in [("list", &t.list), ("nearest", &t.nearest)] {
        let Some(list) = list else { continue };
        if list.is_empty() {
            return Err(src.err(
                &format!("times.{key}"),
                "an empty list selects no output time: give at least one time [s], or leave `times` out for every frame",
            ));
        }
        if let Some((i, v)) = list.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(src.err(
                &format!("times.{key}"),
                format!(
                    "item {i} is {}, not a time: give finite times in seconds",
                    num(*v)
                ),
            ));
        }
    }
    Ok(())
}

/// Checks that each probe set's name is a usable file name, used once.
fn check_set_names(probes: &[ProbeSpec], src: &Source) -> Result<(), CaseError> {
    for (i, p) in probes.iter().enumerate() {
        if p.name.is_empty()
            || !p
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            return Err(src.item_err(
                "probes",
                i,
                Some("name"),
                format!(
                    "`{}` is not a usable file name: use letters, digits, `_` and `-`",
                    p.name
                ),
            ));
        }
        if let Some(j) = probes[..i].iter().position(|q| q.name == p.name) {
            return Err(src.item_err(
                "probes",
                i,
                Some("name"),
                format!("the name `{}` is already used by probe set {j}", p.name),
            ));
        }
    }
    Ok(())
}

/// Checks `waves:`: the elevation set it names (or that there is one) and its window.
fn check_waves(w: &WavesSpec, probes: &[ProbeSpec], src: &Source) -> Result<(), CaseError> {
    if let Some(name) = &w.probes {
        match probes.iter().find(|p| &p.name == name) {
            None => return Err(src.err("waves.probes", format!("no probe set named `{name}`"))),
            Some(p) if p.kind != ProbeKind::Elevation => {
                return Err(src.err(
                    "waves.probes",
                    format!(
                        "`{name}` is a {} set; wave analysis needs an elevation set",
                        p.kind.name()
                    ),
                ))
            }
            _ => {}
        }
    } else if !probes.iter().any(|p| p.kind == ProbeKind::Elevation) {
        return Err(src.err(
            "waves",
            "wave analysis needs an elevation probe set (kind: elevation)",
        ));
    }
    if let Some(win) = w.window {
        win.check()
            .map_err(|m| src.err("waves.window", m.to_string()))?;
    }
    if let Some(r) = &w.reflection {
        let [a, b, c] = r.x;
        if !r.x.iter().all(|v| v.is_finite()) || a == b || b == c || a == c {
            return Err(src.err(
                "waves.reflection.x",
                format!("needs three different finite gauge positions, got [{a}, {b}, {c}]"),
            ));
        }
        if let Some([lo, hi]) = r.band {
            // `!(lo > 0)` also rejects NaN
            if !(lo > 0.0 && hi > lo && hi.is_finite()) {
                return Err(src.err(
                    "waves.reflection.band",
                    format!("needs 0 < f_lo < f_hi [Hz], got [{lo}, {hi}]"),
                ));
            }
        }
    }
    Ok(())
}

/// Checks crest analysis `i`: a finite time, an ordered `x_range`, its point counts, its
/// height and its spacing (and the search's size along x_range).
fn check_crest(i: usize, c: &CrestSpec, src: &Source) -> Result<(), CaseError> {
    if !c.time.is_finite() {
        return Err(src.item_err(
            "crests",
            i,
            Some("time"),
            format!(
                "{} is not a time: give a finite time in seconds, `end` or `end - SECONDS`",
                c.time.describe()
            ),
        ));
    }
    if !(c.x_range[1] > c.x_range[0]) {
        return Err(src.item_err(
            "crests",
            i,
            Some("x_range"),
            "expected [x_from, x_to] with x_to > x_from",
        ));
    }
    if c.profile_count < 2 || c.bed_count < 2 {
        return Err(src.item_err(
            "crests",
            i,
            Some(if c.profile_count < 2 {
                "profile_count"
            } else {
                "bed_count"
            }),
            "must be at least 2",
        ));
    }
    for (key, n) in [
        ("profile_count", c.profile_count),
        ("bed_count", c.bed_count),
    ] {
        if n > MAX_PROFILE_POINTS {
            return Err(src.item_err("crests", i, Some(key), profile_count_message(n)));
        }
    }
    if !(c.height_h.is_finite() && c.height_h >= 0.0) {
        return Err(src.item_err(
            "crests",
            i,
            Some("height_h"),
            format!("must be a number >= 0 (in h), got {}", num(c.height_h)),
        ));
    }
    if let Some(s) = c.spacing {
        if !(s.is_finite() && s > 0.0) {
            return Err(src.item_err(
                "crests",
                i,
                Some("spacing"),
                format!("must be a positive length, got {}", num(s)),
            ));
        }
        let n = spaced_len(c.x_range[0], c.x_range[1], None, Some(s));
        check_count(
            n,
            &format!("the elevation search along x_range (spacing {} m)", num(s)),
        )
        .map_err(|m| src.item_err("crests", i, Some("spacing"), format!("{m}: raise it")))?;
    }
    Ok(())
}

/// Checks, against the case, the sizes that the case's dp decides: the elevation searches
/// along crests' and the report's `x_range` (spacing default dp) and the surface search
/// from the bed to the domain's top in steps of `interp.step_dp` dp. Run before anything is
/// built.
pub fn check_sizes(lf: &LinesFile, case: &ResolvedCase, src: &Source) -> Result<(), CaseError> {
    let dp = case.dp;
    // crests and the report search each position from the bed (z = 0) to the domain's top
    let steps = case.domain.max[1] / (lf.interp.step_dp * dp);
    let searches = !lf.crests.is_empty() || lf.report.is_some();
    if searches && !(steps <= MAX_SEARCH_STEPS) {
        return Err(src.err(
            "interp.step_dp",
            format!(
                "the surface search up to the domain's top in steps of {} dp ({} m) would take {} steps a position, more than {}: raise it",
                lf.interp.step_dp,
                lf.interp.step_dp * dp,
                fmt_count(steps.ceil()),
                fmt_count(MAX_SEARCH_STEPS)
            ),
        ));
    }
    for (i, c) in lf.crests.iter().enumerate() {
        if c.spacing.is_none() {
            let n = spaced_len(c.x_range[0], c.x_range[1], None, Some(dp));
            check_count(
                n,
                &format!("the elevation search along x_range at spacing dp = {dp} m"),
            )
            .map_err(|m| {
                src.item_err(
                    "crests",
                    i,
                    Some("x_range"),
                    format!("{m}: give a `spacing`"),
                )
            })?;
        }
    }
    if let Some(r) = &lf.report {
        let s = r.spacing.unwrap_or(dp);
        let n = spaced_len(r.x_range[0], r.x_range[1], None, Some(s));
        let key = if r.spacing.is_some() {
            "report.spacing"
        } else {
            "report.x_range"
        };
        check_count(
            n,
            &format!(
                "the elevation search along report.x_range (spacing {} m)",
                num(s)
            ),
        )
        .map_err(|m| src.err(key, format!("{m}: give a coarser `spacing`")))?;
    }
    Ok(())
}

/// The most points a probe set (or a crest analysis's profiles, or its bed lines) may hold.
pub const MAX_POINTS: usize = 2_000_000;

/// The most points on one profile under a crest or trough, on one bed line from a crest to
/// the next trough, or on the phase-averaged vertical (`profile_count`, `bed_count`,
/// `phase_average.count`; default 40). A profile spans at most the water depth, a few thousand
/// dp at the finest practical resolution: 10 000 points sample it finer than the kernel can
/// resolve, and the phase average keeps three values per point for every frame of its window.
pub const MAX_PROFILE_POINTS: usize = 10_000;

/// The message for a profile count above [`MAX_PROFILE_POINTS`].
pub fn profile_count_message(n: usize) -> String {
    format!("{n} points on a profile is too many (at most {MAX_PROFILE_POINTS}; the default is 40)")
}

/// The most steps one elevation search may take ((z range) / (step_dp dp)).
pub const MAX_SEARCH_STEPS: f64 = 1e7;

/// How many values [`spaced`] gives for these arguments, computed in f64 without building
/// them: NaN or infinite for a NaN, zero or denormal spacing or an infinite range.
pub fn spaced_len(a: f64, b: f64, count: Option<usize>, spacing: Option<f64>) -> f64 {
    match (count, spacing) {
        (Some(n), _) => n as f64,
        (None, Some(s)) => ((b - a).abs() / s + 1e-6).floor() + 1.0,
        (None, None) => 2.0,
    }
}

/// A number as a message repeats it: as written for ordinary sizes (`0.02`, `16.78`), in
/// exponent form for tiny and huge ones (`5e-324`, `1e300`, not 300 digits), `NaN`, `inf`.
pub fn num(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A count for a message: `1234`, `1e300`, `infinitely many`, `an undefined number of`.
pub fn fmt_count(n: f64) -> String {
    if n.is_nan() {
        "an undefined number of".into()
    } else if n.is_infinite() {
        "infinitely many".into()
    } else if n.abs() < 1e15 {
        format!("{n:.0}")
    } else {
        let s = format!("{n:e}");
        if s.len() > 10 {
            format!("{n:.3e}")
        } else {
            s
        }
    }
}

/// Ok when `n` points (an estimate from [`spaced_len`]) fit [`MAX_POINTS`]; else what is wrong.
pub fn check_count(n: f64, what: &str) -> Result<(), TooManyPoints> {
    if n <= MAX_POINTS as f64 {
        return Ok(());
    }
    Err(TooManyPoints {
        what: what.to_string(),
        count: n,
    })
}

/// A set (or a search, a line) of more points than [`MAX_POINTS`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what} would have {} points, more than the 2 000 000 a set may hold", fmt_count(*count))]
pub struct TooManyPoints {
    /// What would have them (`the set (x_range with spacing 1e-9 m)`).
    pub what: String,
    /// How many [`spaced_len`] estimates (NaN: not a number of points).
    pub count: f64,
}

/// Evenly spaced values from `a` to `b`: `count` of them, or as many as fit `spacing`
/// (the last one at `b` when the spacing divides the length to within 1e-6 of a step).
/// Callers check the size with [`spaced_len`] first; beyond [`MAX_POINTS`] (or for a NaN
/// size) this gives no values rather than allocate.
pub fn spaced(a: f64, b: f64, count: Option<usize>, spacing: Option<f64>) -> Vec<f64> {
    let len = spaced_len(a, b, count, spacing);
    if !(len <= MAX_POINTS as f64) {
        return Vec::new();
    }
    let n = len as usize;
    if n <= 1 {
        return vec![a];
    }
    match (count, spacing) {
        (None, Some(s)) => (0..n)
            .map(|i| a + (b - a).signum() * s * i as f64)
            .collect(),
        _ => (0..n)
            .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
            .collect(),
    }
}
