//! summary.txt's text.

use super::*;

pub(super) fn summary_text(
    dir: &CaseDir,
    case: &ResolvedCase,
    lf: &probes::LinesFile,
    sets: &[ProbeSet],
    times: &[f64],
    waves: &[GaugeWaves],
    crests: &[CrestResult],
) -> String {
    let mut s = String::new();
    let i = &lf.interp;
    let _ = writeln!(
        s,
        "post summary for case `{}` ({})",
        case.name,
        dir.root.display()
    );
    let _ = writeln!(s, "conventions: {}", flume_core::resolve::CONVENTIONS);
    let _ = writeln!(
        s,
        "frames: {} output times from t = {} s to t = {} s; dp = {} m, h = {:.5} m",
        times.len(),
        fmt_coord(times[0]),
        fmt_coord(times[times.len() - 1]),
        case.dp,
        case.derived.h
    );
    let _ = writeln!(
        s,
        "interpolation: Shepard-normalised Wendland sums over {} particles within 2h; a point whose kernel sum is below {} has no fluid (an empty cell in the CSV, NaN in the VTK)",
        if lf.include_boundary { "fluid and boundary" } else { "fluid" },
        i.threshold
    );
    let _ = writeln!(
        s,
        "elevation: eta = z_surface - {} m; the surface is the {} crossing of the kernel sum below {} walking up in steps of {} dp (linear interpolation between steps; on a perfect lattice threshold 0.5 lies on the true surface, top row + dp/2, and 0.4 lies about 0.22 dp above it; the linear interpolation's error grows with the step squared: on a lattice 0.002 dp or less at the default dp/4 against dp/10, 0.011 dp at dp/2)",
        sample::eta_reference(case),
        match i.crossing {
            Crossing::First => "first",
            Crossing::Highest => "highest",
        },
        i.surface_threshold,
        i.step_dp
    );
    for set in sets {
        let _ = write!(
            s,
            "set `{}` ({}, {} points, {})",
            set.name,
            set.kind.name(),
            set.points.len(),
            set.vars
                .iter()
                .map(|v| v.name())
                .collect::<Vec<_>>()
                .join(", ")
        );
        if !set.note.is_empty() {
            let _ = write!(s, ": {}", set.note);
        }
        let _ = writeln!(s);
    }
    if !waves.is_empty() {
        let _ = writeln!(
            s,
            "\nwaves by zero {}-crossing:",
            match lf.waves.as_ref().map(|w| w.crossing) {
                Some(analysis::ZeroCrossing::Up) => "up",
                _ => "down",
            }
        );
        let _ = writeln!(
            s,
            "{:>9} {:>6} {:>10} {:>9} {:>9} {:>9}",
            "x [m]", "waves", "mean [m]", "H [m]", "T [s]", "crest [m]"
        );
        for w in waves {
            let st = &w.stats;
            // a gauge without a whole wave in its window: `–`, not NaN
            let f = |v: f64, d: usize| {
                if v.is_finite() {
                    format!("{v:.d$}")
                } else {
                    "–".into()
                }
            };
            let _ = writeln!(
                s,
                "{:>9.3} {:>6} {:>10} {:>9} {:>9} {:>9}",
                w.x,
                st.waves,
                f(st.mean_level, 5),
                f(st.height, 5),
                f(st.period, 4),
                f(st.crest, 5)
            );
        }
        let xs: Vec<f64> = waves.iter().map(|w| w.x).collect();
        let (dh, h0) = analysis::linear_fit(
            &xs,
            &waves.iter().map(|w| w.stats.height).collect::<Vec<_>>(),
        );
        let (dm, _) = analysis::linear_fit(
            &xs,
            &waves.iter().map(|w| w.stats.mean_level).collect::<Vec<_>>(),
        );
        if dh.is_finite() {
            let href = h0 + dh * xs[0];
            let _ = writeln!(
                s,
                "along the flume (linear fit): H changes by {:.3e} m per m ({:+.2} % per m of H at x = {}), the mean level by {:.3e} m per m",
                dh,
                100.0 * dh / href,
                fmt_coord(xs[0]),
                dm
            );
        }
        if let Some(p) = &case.paddle {
            s.push_str(&paddle_target(p));
        }
    }
    for c in crests {
        let _ = writeln!(
            s,
            "\ncrests and troughs at t = {} s (bed lines at z = {:.5} m = interface + h):",
            fmt_coord(c.time),
            c.bed_z
        );
        for (g, e) in c.extrema.iter().enumerate() {
            let _ = writeln!(
                s,
                "  {:<8} x = {:>8.3} m  eta = {:>8.4} m",
                analysis::crest_label(&c.extrema, g),
                e.x,
                e.eta
            );
        }
    }
    s
}

/// summary.txt: the summary text, the spectra, the dry-cell notes, the resolved times, the
/// warnings (also on stderr) and the report's summary.
pub(super) fn summary_report(
    inp: &Inputs,
    waves: &[GaugeWaves],
    spectra: &[spectrum::GaugeSpectrum],
    crests: &[CrestResult],
    notes: &Notes,
    report_data: Option<&report::Report>,
    out_dir: &Path,
) -> String {
    let mut report = summary_text(
        &inp.dir,
        &inp.case,
        &inp.lf,
        &inp.sets,
        &inp.sampled.times,
        waves,
        crests,
    );
    report.push_str(&spectrum::summary(spectra));
    for n in csv_out::dry_notes(&inp.sets, &inp.sampled.values) {
        let _ = writeln!(report, "note: {n}");
    }
    if !notes.resolved.is_empty() {
        let _ = writeln!(
            report,
            "\ntimes resolved against this run (end = {} s):",
            fmt_coord(inp.run_end)
        );
        for r in &notes.resolved {
            let _ = writeln!(report, "  {r}");
        }
    }
    for w in &notes.warnings {
        let _ = writeln!(report, "warning: {w}");
        eprintln!("post: warning: {w}");
    }
    if let Some(r) = report_data {
        report.push_str(&report::summary(r));
        let _ = writeln!(
            report,
            "report: {}",
            out_dir.join("report").join("report.md").display()
        );
    }
    report
}

/// The summary's line on the paddle's target wave (a regular wave's H and T; none otherwise).
fn paddle_target(p: &flume_core::resolve::PaddleMotion) -> String {
    match p.regular_wave() {
        Some((h, t)) => format!(
            "target (paddle): H = {h} m, T = {t} s, linear L = {:.4} m\n",
            p.wavelength
        ),
        None => format!(
            "paddle: {} wave (H = {} m, T = {} s as gencase resolved them, docs/case_format.md): not a regular wave, so no target for these statistics\n",
            source_name(p.source),
            p.wave_height,
            p.period
        ),
    }
}

/// The name of a paddle's motion source.
fn source_name(s: flume_core::paddle::MotionSource) -> &'static str {
    use flume_core::paddle::MotionSource::*;
    match s {
        Regular => "regular",
        Irregular => "irregular",
        Solitary => "solitary",
        Focused => "focused",
        File => "file-driven",
    }
}
