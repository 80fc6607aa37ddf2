//! The `runup:` section: where the beach's slope is, the still-water level the run-up is
//! measured from, the incident wave's height for Synolakis' law, and the shoreline rule's two
//! lengths (docs/physics.md §9.10). Every key defaults from the case, so a flume with a beach
//! needs only `runup: {}`.
//!
//! ```yaml
//! runup: {}                                  # a flume's beach, its still water and solitary wave
//! runup: {toe: [8, 0], slope: 0.1, still_level: 0.5, height: 0.025, band_dp: 3, gap_h: 2}
//! ```

use super::*;
use flume_core::case::CaseError;
use flume_core::paddle::PaddleLaw;
use flume_core::ResolvedCase;
use serde::Deserialize;

/// `runup:` as written in the probes file; every key is optional.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunupSpec {
    /// The slope's toe `[x, z]` [m], where the plane slope leaves the bed (default the
    /// case's beach toe, `case.yaml`'s `beach.toe`). It must lie under the still water.
    pub toe: Option<[f64; 2]>,
    /// The slope, rise/run: 0.1 for 1:10 (default the case's beach).
    pub slope: Option<f64>,
    /// The still-water level z [m] the run-up is measured from (default the case's).
    pub still_level: Option<f64>,
    /// The incident solitary wave's height H [m] for Synolakis' law (default the paddle's
    /// wave when it is solitary; otherwise without it no law is compared).
    pub height: Option<f64>,
    /// How far from the slope's surface a fluid particle counts as wetting it, in dp
    /// (default 3: with DBC the water keeps about 2 dp off a dry beach's surface).
    pub band_dp: Option<f64>,
    /// The largest gap along the slope between wetting particles that still joins them to
    /// the water, in h (default 2: the kernel's support); past a wider gap particles are
    /// splashes.
    pub gap_h: Option<f64>,
}

/// Default [`RunupSpec::band_dp`].
pub const RUNUP_BAND_DP: f64 = 3.0;
/// Default [`RunupSpec::gap_h`].
pub const RUNUP_GAP_H: f64 = 2.0;

/// Where the incident wave height of [`RunupSetup`] came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeightSource {
    /// `runup.height`.
    Given,
    /// The paddle's solitary wave (`case.yaml`'s `paddle.law.solitary.height`).
    SolitaryPaddle,
}

/// `runup:` resolved against the case: every length in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunupSetup {
    /// The slope's toe `[x, z]` [m].
    pub toe: [f64; 2],
    /// Rise/run.
    pub slope: f64,
    /// Still-water level [m].
    pub still_level: f64,
    /// Depth at the toe, still level - toe z [m].
    pub depth: f64,
    /// The incident wave height [m] and where it came from (None: no law is compared).
    pub height: Option<(f64, HeightSource)>,
    /// The wetting band's width [m].
    pub band: f64,
    /// The largest joining gap [m].
    pub gap: f64,
    /// The particle spacing [m].
    pub dp: f64,
}

/// Checks `runup:`'s values that need no case: finite numbers, a positive slope, height,
/// band and gap.
pub fn check_runup(r: &RunupSpec, src: &Source) -> Result<(), CaseError> {
    if let Some(t) = r.toe {
        if !t.iter().all(|v| v.is_finite()) {
            return Err(src.err(
                "runup.toe",
                format!(
                    "expected finite [x, z] [m], got [{}, {}]",
                    num(t[0]),
                    num(t[1])
                ),
            ));
        }
    }
    if let Some(z) = r.still_level {
        if !z.is_finite() {
            return Err(src.err(
                "runup.still_level",
                format!("expected a finite level z [m], got {}", num(z)),
            ));
        }
    }
    for (field, v, what) in [
        (
            "runup.slope",
            r.slope,
            "a slope rise/run > 0 (0.1 for 1:10)",
        ),
        ("runup.height", r.height, "a wave height H > 0 [m]"),
        ("runup.band_dp", r.band_dp, "a band width > 0 in dp"),
        ("runup.gap_h", r.gap_h, "a gap > 0 in h"),
    ] {
        if let Some(v) = v {
            if !(v.is_finite() && v > 0.0) {
                return Err(src.err(field, format!("expected {what}, got {}", num(v))));
            }
        }
    }
    Ok(())
}

/// Resolves `runup:` against the case: the toe, slope and still level from the case's beach
/// and still water where not given (an error naming the key when the case has none), the
/// height from a solitary paddle; the toe must lie under the still water.
pub fn resolve_runup(
    r: &RunupSpec,
    case: &ResolvedCase,
    src: &Source,
) -> Result<RunupSetup, CaseError> {
    let no_beach = |key: &str| {
        src.err(
            &format!("runup.{key}"),
            format!(
                "the case has no beach (its case.yaml records none: a `geometry:` case, or one written before gencase recorded the beach): give runup.{key}"
            ),
        )
    };
    let toe = match (r.toe, case.beach) {
        (Some(t), _) => t,
        (None, Some(b)) => b.toe,
        (None, None) => return Err(no_beach("toe")),
    };
    let slope = match (r.slope, case.beach) {
        (Some(s), _) => s,
        (None, Some(b)) => b.slope,
        (None, None) => return Err(no_beach("slope")),
    };
    let still_level = match (r.still_level, case.still_water_level) {
        (Some(z), _) | (None, Some(z)) => z,
        (None, None) => {
            return Err(src.err(
                "runup.still_level",
                "the case has no still-water level: give runup.still_level [m]",
            ))
        }
    };
    let depth = still_level - toe[1];
    if !(depth > 0.0) {
        let key = if r.toe.is_some() {
            "runup.toe"
        } else {
            "runup.still_level"
        };
        return Err(src.err(
            key,
            format!(
                "the toe (z = {} m) must lie under the still water (z = {} m): the run-up is measured from water that covers it",
                num(toe[1]),
                num(still_level)
            ),
        ));
    }
    let solitary = case.paddle.as_ref().and_then(|p| match &p.law {
        PaddleLaw::Solitary(s) => Some(s.height),
        _ => None,
    });
    let height = match (r.height, solitary) {
        (Some(h), _) => Some((h, HeightSource::Given)),
        (None, Some(h)) => Some((h, HeightSource::SolitaryPaddle)),
        (None, None) => None,
    };
    let h = case.derived.h;
    Ok(RunupSetup {
        toe,
        slope,
        still_level,
        depth,
        height,
        band: r.band_dp.unwrap_or(RUNUP_BAND_DP) * case.dp,
        gap: r.gap_h.unwrap_or(RUNUP_GAP_H) * h,
        dp: case.dp,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use flume_core::paddle::{MotionSource, PaddleKind, SolitaryLaw};
    use flume_core::resolve::{PaddleMotion, ResolvedBeach};
    use std::path::Path;

    /// A flume case: dp 0.01, still water 0.15 m, a 1:10 beach from x = 0.45 m and a
    /// solitary paddle of H = 0.009 m.
    fn beach_case() -> ResolvedCase {
        let mut c = crate::testutil::case_in(0.01, 0.15, [-0.1, -0.05], [2.5, 0.4]);
        c.beach = Some(ResolvedBeach {
            toe: [0.45, 0.0],
            slope: 0.1,
            length: 2.0,
        });
        c.paddle = Some(PaddleMotion {
            x0: 0.0,
            kind: PaddleKind::Piston,
            hinge: None,
            source: MotionSource::Solitary,
            law: PaddleLaw::Solitary(SolitaryLaw {
                height: 0.009,
                depth: 0.15,
                g: 9.81,
                xi_edge: 3.0,
                start: 0.0,
            }),
            wave_height: 0.009,
            period: 3.5,
            depth: 0.15,
            wavelength: 4.0,
            k: 1.5,
            absorption: None,
        });
        c
    }

    /// The setup of the probes file `text` against `case`, or its error.
    fn setup(text: &str, case: &ResolvedCase) -> Result<RunupSetup, CaseError> {
        let file = Path::new("lines.yaml");
        let lf: LinesFile = flume_core::case::parse_yaml(file, text)?;
        let src = Source { file, text };
        validate(&lf, &src)?;
        resolve_runup(&lf.runup.expect("a runup section"), case, &src)
    }

    #[test]
    fn an_empty_section_takes_the_beach_the_still_water_and_the_solitary_wave_from_the_case() {
        let case = beach_case();
        let s = setup("runup: {}\n", &case).unwrap();
        assert_eq!((s.toe, s.slope, s.still_level), ([0.45, 0.0], 0.1, 0.15));
        assert!((s.depth - 0.15).abs() < 1e-12);
        assert_eq!(s.height, Some((0.009, HeightSource::SolitaryPaddle)));
        assert!((s.band - 0.03).abs() < 1e-12);
        assert!((s.gap - 2.0 * case.derived.h).abs() < 1e-12);
        // given keys win
        let s = setup(
            "runup: {toe: [1, 0.05], slope: 0.05, height: 0.01, band_dp: 1}\n",
            &case,
        )
        .unwrap();
        assert_eq!((s.toe, s.slope), ([1.0, 0.05], 0.05));
        assert!((s.depth - 0.1).abs() < 1e-12);
        assert_eq!(s.height, Some((0.01, HeightSource::Given)));
        // no solitary paddle: no height, no law
        let mut c = beach_case();
        c.paddle = None;
        assert_eq!(setup("runup: {}\n", &c).unwrap().height, None);
    }

    #[test]
    fn bad_keys_name_their_line_and_field() {
        let case = beach_case();
        let e = setup("probes: []\nrunup:\n  slope: -0.1\n", &case).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (Some(3), "runup.slope"), "{e}");
        let e = setup("runup:\n  height: 0\n", &case).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (Some(2), "runup.height"), "{e}");
        let e = setup("runup:\n  gap_h: .nan\n", &case).unwrap_err();
        assert_eq!(e.field, "runup.gap_h", "{e}");
        let e = setup("runup:\n  toe: [1, .inf]\n", &case).unwrap_err();
        assert_eq!(e.field, "runup.toe", "{e}");
        // a typo names the nearest key
        let e = setup("runup:\n  slop: 0.1\n", &case).unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
        assert!(e.to_string().contains("slope"), "{e}");
        // a toe above the still water
        let e = setup("runup:\n  toe: [1, 0.2]\n", &case).unwrap_err();
        assert_eq!((e.line, e.field.as_str()), (Some(2), "runup.toe"), "{e}");
        assert!(e.message.contains("under the still water"), "{e}");
        // a case without a beach needs the toe and the slope
        let mut c = beach_case();
        c.beach = None;
        let e = setup("runup: {}\n", &c).unwrap_err();
        assert_eq!(e.field, "runup.toe", "{e}");
        assert!(e.message.contains("no beach"), "{e}");
        let e = setup("runup: {toe: [0.45, 0]}\n", &c).unwrap_err();
        assert_eq!(e.field, "runup.slope", "{e}");
        assert!(setup("runup: {toe: [0.45, 0], slope: 0.1}\n", &c).is_ok());
    }
}
