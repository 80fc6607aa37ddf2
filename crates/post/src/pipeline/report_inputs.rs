//! The report's inputs: its crest analysis, the gauges' series and the phase-average samples.

use super::*;

#[allow(clippy::too_many_arguments)]
pub(super) fn build_report(
    r: &report::ReportSpec,
    all_frames: &[sample::FrameRef],
    sets: &[ProbeSet],
    sampled: &sample::Sampled,
    case: &ResolvedCase,
    lf: &probes::LinesFile,
    src: &Source,
    depth: f64,
    needs: &sample::Needs,
    run_end: f64,
) -> Result<report::Report, PostError> {
    if report::wave_params(r, case).is_none() {
        return Err(src
            .err(
                "report",
                "the case has no paddle: give the wave as report.wave: {height, period}",
            )
            .into());
    }
    let spec = probes::TimesSpec {
        nearest: Some(vec![r.time.resolve(run_end)]),
        ..Default::default()
    };
    let fr = sample::select_times(all_frames, &spec, src)
        .map_err(|e| src.err("report.time", e.message))?
        .into_iter()
        .next()
        .ok_or_else(|| src.err("report.time", "no output frame"))?;
    if let Some(why) = outside_domain(case, r.x_range) {
        return Err(src.err("report.x_range", why).into());
    }
    // the gauges: (x, eta series) of the named elevation set
    let mut gauges: Vec<(f64, Vec<f64>)> = Vec::new();
    if let Some(name) = &r.gauges {
        let elevation_sets = || {
            sets.iter()
                .filter(|s| s.kind == ProbeKind::Elevation)
                .map(|s| s.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        let k = match sets.iter().position(|s| &s.name == name) {
            Some(k) if sets[k].kind == ProbeKind::Elevation => k,
            Some(k) => {
                return Err(src
                    .err(
                        "report.gauges",
                        format!(
                            "`{name}` is a {} set, not an elevation set (elevation sets: {})",
                            sets[k].kind.name(),
                            elevation_sets()
                        ),
                    )
                    .into())
            }
            None => {
                return Err(src
                    .err(
                        "report.gauges",
                        format!(
                            "no probe set `{name}` (elevation sets: {})",
                            elevation_sets()
                        ),
                    )
                    .into())
            }
        };
        for (i, p) in sets[k].points.iter().enumerate() {
            gauges.push((p.x, sampled.values[k].iter().map(|v| v[i]).collect()));
        }
    }
    let ff = sample::FluidFrame::read(&fr, case, lf.include_boundary, needs)?;
    let s = ff.sampler(case, lf.interp);
    let cs = probes::CrestSpec {
        time: probes::TimeRef::At(fr.time),
        x_range: r.x_range,
        spacing: r.spacing,
        profile_count: r.profile_count,
        bed_count: r.bed_count,
        height_h: r.height_h,
    };
    let crest = analysis::crest_analysis(
        &s,
        &cs,
        fr.time,
        depth,
        case.derived.h,
        r.spacing.unwrap_or(case.dp),
        case.domain.max[1],
    )
    .map_err(|(key, m)| src.err(&format!("report.{key}"), m))?;
    let mut skipped = Vec::new();
    let phase = match &r.phase_average {
        Some(pa) => match phase_samples(pa, r, all_frames, case, lf, src, depth, needs)? {
            Ok(ps) => Some(ps),
            Err(why) => {
                skipped.push(report::Skipped::new("phase_average", why.to_string()));
                None
            }
        },
        None => None,
    };
    report::build(&report::Inputs {
        case,
        spec: r,
        crests: &crest,
        times: &sampled.times,
        phase,
        run_end,
        skipped,
        gauges: gauges
            .iter()
            .map(|(x, e)| report::GaugeSeries { x: *x, eta: e })
            .collect(),
    })
}

/// Samples the phase-average line on every frame of its window; `Ok(Err(why))` when the
/// window holds fewer than two periods or fewer than 8 frames (a short run: the section is
/// skipped with a warning).
#[allow(clippy::too_many_arguments)]
pub(super) fn phase_samples(
    pa: &report::PhaseAverageSpec,
    r: &report::ReportSpec,
    all_frames: &[sample::FrameRef],
    case: &ResolvedCase,
    lf: &probes::LinesFile,
    src: &Source,
    depth: f64,
    needs: &sample::Needs,
) -> Result<Result<report::PhaseSamples, TooFewFrames>, PostError> {
    use rayon::prelude::*;
    if let Some(why) = outside_domain(case, [pa.x, pa.x]) {
        return Err(src.err("report.phase_average.x", why).into());
    }
    let wave = report::wave_params(r, case)
        .ok_or_else(|| src.err("report", "the case has no paddle: give report.wave"))?;
    let (t0, t1) = (
        all_frames.first().map_or(0.0, |f| f.time),
        all_frames.last().map_or(0.0, |f| f.time),
    );
    let window = match pa.window {
        Some(probes::WindowSpec::Range(_)) => {
            pa.window.and_then(|w| w.range(t1)).unwrap_or_default()
        }
        Some(probes::WindowSpec::Steady) => {
            report::steady_at(case, wave.period, pa.x, r.reflection_x, t0, t1)
        }
        None => report::window_at(r, case, wave, pa.x, t0, t1),
    };
    let frames: Vec<&sample::FrameRef> = all_frames
        .iter()
        .filter(|f| f.time >= window[0] && f.time <= window[1])
        .collect();
    let span = window[1] - window[0];
    if frames.len() < 8 || span.is_nan() || span < 2.0 * wave.period {
        return Ok(Err(TooFewFrames {
            window,
            x: pa.x,
            spec: pa.window.map_or("steady".into(), |w| w.describe()),
            frames: frames.len(),
            period: wave.period,
            run: [t0, t1],
        }));
    }
    let z = probes::spaced(
        r.height_h * case.derived.h,
        depth + wave.height,
        Some(pa.count),
        None,
    );
    type Row = (f64, f64, Vec<f64>, Vec<f64>, Vec<f64>);
    let rows: Vec<Row> = frames
        .par_iter()
        .map(|f| {
            let ff = sample::FluidFrame::read(f, case, lf.include_boundary, needs)?;
            let s = ff.sampler(case, lf.interp);
            let eta = s
                .elevation(pa.x, 0.0, case.domain.max[1])
                .map_or(f64::NAN, |zs| zs - depth);
            let (mut u, mut v, mut p) = (vec![], vec![], vec![]);
            for &zz in &z {
                let smp = s.sample([pa.x, zz]);
                u.push(smp.vel.map_or(f64::NAN, |q| q[0]));
                v.push(smp.vel.map_or(f64::NAN, |q| q[1]));
                p.push(smp.press.unwrap_or(f64::NAN));
            }
            Ok((f.time, eta, u, v, p))
        })
        .collect::<Result<_, PostError>>()?;
    let mut out = report::PhaseSamples {
        x: pa.x,
        window,
        z,
        times: vec![],
        eta: vec![],
        u: vec![],
        v: vec![],
        p: vec![],
    };
    for (t, e, u, v, p) in rows {
        out.times.push(t);
        out.eta.push(e);
        out.u.push(u);
        out.v.push(v);
        out.p.push(p);
    }
    Ok(Ok(out))
}

/// A phase average's window with too few frames or under two periods: why it is skipped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "the window {} to {} s at x = {} m ({spec}) holds {frames} output frame(s) over {} s; the phase average needs two periods (2 T = {} s) and at least 8 frames (the frames run from {} to {} s)",
    fmt_num(window[0]),
    fmt_num(window[1]),
    fmt_num(*x),
    fmt_num((window[1] - window[0]).max(0.0)),
    fmt_num(2.0 * period),
    fmt_num(run[0]),
    fmt_num(run[1])
)]
pub(super) struct TooFewFrames {
    /// The window [s].
    window: [f64; 2],
    /// The phase average's x [m].
    x: f64,
    /// The window as the file gives it (`steady` without one).
    spec: String,
    /// Frames in the window.
    frames: usize,
    /// The wave's period [s].
    period: f64,
    /// The run's first and last output times [s].
    run: [f64; 2],
}

/// The report (when the file asks for one): its inputs built, its resolved times listed and
/// its skipped sections warned of.
pub(super) fn report_stage(
    inp: &Inputs,
    src: &Source,
    notes: &mut Notes,
) -> Result<Option<report::Report>, PostError> {
    let Some(r) = &inp.lf.report else {
        return Ok(None);
    };
    let rd = build_report(
        r,
        &inp.all_frames,
        &inp.sets,
        &inp.sampled,
        &inp.case,
        &inp.lf,
        src,
        inp.depth,
        &inp.needs,
        inp.run_end,
    )?;
    notes.resolved.push(format!(
        "report.time = {} -> frame t = {} s",
        rd.json.time_spec,
        fmt_coord(rd.json.time)
    ));
    if let Some(pa) = &rd.json.phase_average {
        notes.resolved.push(format!(
            "report.phase_average.window -> {} to {} s ({} frames)",
            fmt_coord(pa.window[0]),
            fmt_coord(pa.window[1]),
            pa.frames
        ));
    }
    for sk in &rd.json.skipped {
        notes
            .warnings
            .push(format!("report: {} skipped: {}", sk.section, sk.reason));
    }
    Ok(Some(rd))
}

/// Labels the run (default: the case directory's name) and compares it with the runs
/// `report.compare` lists (a missing report is listed, not an error).
pub(super) fn add_comparison(
    opts: &Options,
    dir: &CaseDir,
    spec: &report::ReportSpec,
    rd: &mut report::Report,
    out_dir: &Path,
) {
    if spec.label.is_none() {
        if let Some(n) = dir.root.file_name() {
            rd.json.label = n.to_string_lossy().into_owned();
        }
    }
    if spec.compare.is_empty() {
        return;
    }
    let lines_arg = opts.lines.display().to_string();
    let mut runs = vec![compare::Run {
        label: rd.json.label.clone(),
        dir: Some(dir.root.clone()),
        report: out_dir.join("report").join("report.json"),
        data: Ok(rd.as_run()),
        info: rd.json.run_info.clone(),
    }];
    runs.extend(
        spec.compare
            .iter()
            .map(|c| compare::load(c, &opts.cwd, &lines_arg)),
    );
    let c = compare::compare(&runs, &rd.reference());
    rd.set_comparison(c);
}

/// Warns (stderr, summary and report.md) of a report whose plots compare a wave still ramping
/// up with the steady theory; only for a case with a paddle.
pub(super) fn warn_unsteady(
    case: &ResolvedCase,
    spec: &report::ReportSpec,
    rd: &mut report::Report,
    notes: &mut Notes,
) {
    if case.paddle.is_none() {
        return;
    }
    let steady = |x: f64| {
        report::steady_at(
            case,
            rd.wave().period,
            x,
            spec.reflection_x,
            f64::NEG_INFINITY,
            f64::INFINITY,
        )[0]
    };
    let phase = rd
        .json
        .phase_average
        .as_ref()
        .map(|pa| (pa.x, pa.window, steady(pa.x)));
    if let Some(w) = solver_gauges::unsteady_warning(
        rd.json.time,
        spec.x_range[1],
        steady(spec.x_range[1]),
        phase,
    ) {
        rd.json.notes.push(format!("warning: {w}"));
        notes.warnings.push(w);
    }
}
