//! The run-up stage: `runup:` resolved against the case, each selected frame's shoreline on
//! the slope ([`crate::runup`]), `runup.csv`, its plot and the summary's lines with
//! Synolakis' law and breaking criterion (docs/physics.md §9.10).

use super::*;
use crate::probes::{resolve_runup, HeightSource, RunupSetup};
use crate::runup::{self, RunupSeries, ShorelineRule, Slope};
use rayon::prelude::*;

/// The run-up's setup and series.
pub(super) struct RunupResult {
    pub setup: RunupSetup,
    pub series: RunupSeries,
}

/// The shoreline of every frame `times:` selects, with `runup:` resolved; None without a
/// `runup:` section.
pub(super) fn runup_stage(
    inp: &Inputs,
    src: &Source,
    notes: &mut Notes,
) -> Result<Option<RunupResult>, PostError> {
    let Some(spec) = &inp.lf.runup else {
        return Ok(None);
    };
    let setup = resolve_runup(spec, &inp.case, src)?;
    let rule = ShorelineRule {
        slope: Slope {
            toe: setup.toe,
            slope: setup.slope,
        },
        band: setup.band,
        gap: setup.gap,
        dp: setup.dp,
    };
    let needs = sample::Needs {
        arrays: vec![(
            "Type",
            "telling fluid particles from wall particles in the run-up".to_string(),
        )],
    };
    let shore: Vec<Option<runup::Shoreline>> = inp
        .frames
        .par_iter()
        .map(|f| {
            let ff = sample::FluidFrame::read(f, &inp.case, false, &needs)?;
            Ok(runup::shoreline(&ff.pos, &rule))
        })
        .collect::<Vec<Result<_, PostError>>>()
        .into_iter()
        .collect::<Result<_, PostError>>()?;
    let dry: Vec<String> = inp
        .frames
        .iter()
        .zip(&shore)
        .filter(|(_, s)| s.is_none())
        .map(|(f, _)| fmt_coord(f.time))
        .collect();
    if !dry.is_empty() {
        notes.warnings.push(format!(
            "runup: no fluid wets the slope within {} m of its toe ({}, {}) at t = {} s: those rows of runup.csv are empty",
            fmt_num(setup.gap),
            fmt_coord(setup.toe[0]),
            fmt_coord(setup.toe[1]),
            dry.join(", ")
        ));
    }
    Ok(Some(RunupResult {
        setup,
        series: RunupSeries {
            times: inp.frames.iter().map(|f| f.time).collect(),
            shore,
            still_level: setup.still_level,
        },
    }))
}

/// Writes `runup.csv` (time, shoreline x, run-up R) and, with plots, `plots/runup`.
pub(super) fn write_runup(
    out_dir: &Path,
    r: &RunupResult,
    sep: &CsvStyle,
    plots: bool,
) -> Result<Vec<PathBuf>, PostError> {
    let s = &r.series;
    let header = [
        "time [s]".to_string(),
        "shoreline x [m]".to_string(),
        "run-up R above still water [m]".to_string(),
    ];
    let rows: Vec<Vec<String>> = (0..s.times.len())
        .map(|i| {
            let x = s.shore[i].map_or(f64::NAN, |sh| sh.x);
            vec![fmt_coord(s.times[i]), fmt_value(x), fmt_value(s.runup(i))]
        })
        .collect();
    let p = out_dir.join("runup.csv");
    write_table(&p, sep, &header, &rows)?;
    let mut files = vec![p];
    if plots {
        let mut curves = vec![Curve {
            label: "run-up R (SPH)".into(),
            points: (0..s.times.len())
                .map(|i| (s.times[i], s.runup(i)))
                .collect(),
        }];
        if let (Some(law), Some(&t0), Some(&t1)) =
            (law_of(&r.setup), s.times.first(), s.times.last())
        {
            curves.push(Curve {
                label: format!(
                    "Synolakis (1987) R = {} m",
                    fmt_num(law.r_over_d * r.setup.depth)
                ),
                points: vec![
                    (t0, law.r_over_d * r.setup.depth),
                    (t1, law.r_over_d * r.setup.depth),
                ],
            });
        }
        files.extend(plot::write(
            &out_dir.join("plots").join("runup"),
            &Chart::time_series(
                "run-up on the slope above the still water against time",
                "R [m]",
                &curves,
            ),
        )?);
    }
    Ok(files)
}

/// Synolakis' numbers for a setup with a wave height.
struct Law {
    h_over_d: f64,
    r_over_d: f64,
    limit: f64,
}

fn law_of(setup: &RunupSetup) -> Option<Law> {
    let (h, _) = setup.height?;
    let h_over_d = h / setup.depth;
    Some(Law {
        h_over_d,
        r_over_d: runup::synolakis_runup(h_over_d, setup.slope),
        limit: runup::breaking_limit(setup.slope),
    })
}

/// The summary's run-up lines: the slope and rule, the maximum R and its time, and beside it
/// Synolakis' law with the ratio and his breaking criterion.
pub(super) fn runup_summary(r: &RunupResult) -> String {
    let (st, s) = (&r.setup, &r.series);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "\nrun-up (runup.csv): slope 1:{} (rise/run {}) from its toe at ({}, {}) m, still water at z = {} m (depth at the toe d = {} m); the shoreline is the highest fluid particle within {} m of the slope joined to the water by gaps of at most {} m, plus dp/2",
        fmt_num(1.0 / st.slope),
        fmt_num(st.slope),
        fmt_coord(st.toe[0]),
        fmt_coord(st.toe[1]),
        fmt_coord(st.still_level),
        fmt_num(st.depth),
        fmt_num(st.band),
        fmt_num(st.gap)
    );
    let Some((rmax, i)) = s.max() else {
        let _ = writeln!(out, "  no frame has a shoreline on the slope");
        return out;
    };
    let x = s.shore[i].map_or(f64::NAN, |sh| sh.x);
    let _ = writeln!(
        out,
        "  maximum run-up R = {} m (R/d = {}) at t = {} s, shoreline x = {} m ({} frames from {} to {} s)",
        fmt_num(rmax),
        fmt_num(rmax / st.depth),
        fmt_coord(s.times[i]),
        fmt_num(x),
        s.times.len(),
        fmt_coord(s.times[0]),
        fmt_coord(*s.times.last().unwrap_or(&s.times[0]))
    );
    match (law_of(st), st.height) {
        (Some(law), Some((h, from))) => {
            let from = match from {
                HeightSource::Given => "runup.height",
                HeightSource::SolitaryPaddle => "the paddle's solitary wave",
            };
            let _ = writeln!(
                out,
                "  Synolakis (1987), non-breaking solitary wave: R/d = 2.831 sqrt(cot beta) (H/d)^(5/4) = {} (R = {} m) for H = {} m ({from}), H/d = {}; measured/law = {}",
                fmt_num(law.r_over_d),
                fmt_num(law.r_over_d * st.depth),
                fmt_num(h),
                fmt_num(law.h_over_d),
                fmt_num(rmax / st.depth / law.r_over_d)
            );
            let verdict = if law.h_over_d < law.limit {
                "below it: the wave does not break and the law applies"
            } else {
                "above it: the wave breaks and the law does not apply"
            };
            let _ = writeln!(
                out,
                "  Synolakis' breaking criterion: H/d = {} against 0.818 (cot beta)^(-10/9) = {}, {verdict}",
                fmt_num(law.h_over_d),
                fmt_num(law.limit)
            );
        }
        _ => {
            let _ = writeln!(
                out,
                "  no wave height to compare with Synolakis' law: the paddle's wave is not solitary; give runup.height [m]"
            );
        }
    }
    out
}
