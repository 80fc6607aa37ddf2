//! The report's numbers from the run's samples ([`build`]).

use super::*;

/// Builds the report (no files).
pub fn build(inp: &Inputs) -> Result<Report, PostError> {
    let case = inp.case;
    let spec = inp.spec;
    let c = inp.crests;
    let g = case.constants.g;
    let rho = case.constants.rho0;
    let depth = crate::sample::eta_reference(case);
    let Some(wave) = wave_params(spec, case) else {
        return Err(PostError::msg(
            "report: the case has no paddle, so give the wave as report.wave: {height, period}",
        ));
    };
    let (hh, tt) = (wave.height, wave.period);
    let solve = |h: f64| {
        StreamWave::solve(depth, h, tt, g, spec.current.current(), spec.modes).map_err(|e| {
            PostError::msg(format!(
                "report: the exact wave for H = {h} m, T = {tt} s, d = {depth} m: {e}"
            ))
        })
    };
    let exact = solve(hh)?;
    let lin = LinearWave::new(tt, depth, g);
    let l = exact.wavelength();
    let mut notes = Vec::new();

    // 1. crests and troughs, spacings, phase
    let ex = &c.extrema;
    let local_h: Vec<f64> = (0..ex.len())
        .map(|i| {
            let nb: Vec<f64> = [i.wrapping_sub(1), i + 1]
                .iter()
                .filter_map(|&j| ex.get(j))
                .filter(|o| o.crest != ex[i].crest)
                .map(|o| o.eta)
                .collect();
            if nb.is_empty() {
                return f64::NAN;
            }
            let m = nb.iter().sum::<f64>() / nb.len() as f64;
            (ex[i].eta - m).abs()
        })
        .collect();
    let xs: Vec<f64> = c.surface.iter().map(|p| p.0).collect();
    let es: Vec<f64> = c.surface.iter().map(|p| p.1).collect();
    let phase = fit_shift(&xs, &es, l, |x| exact.eta(x)).map(|(x0, r)| {
        let (sx0, sr) = fit_shift(&xs, &es, lin.length, |x| stokes2_eta(hh, &lin, lin.k * x))
            .unwrap_or((f64::NAN, f64::NAN));
        PhaseFit {
            x0,
            phase: 2.0 * PI * x0 / l,
            rms: r,
            stokes_x0: sx0,
            stokes_rms: sr,
        }
    });
    if phase.is_none() {
        notes.push("no surface found along x_range: no phase fit".into());
    }
    let mut extrema = Vec::new();
    for (i, e) in ex.iter().enumerate() {
        // the paper's nearest position of the same kind, within half a wavelength
        let paper_x = spec.paper.as_ref().and_then(|p| {
            if e.crest { &p.crests } else { &p.troughs }
                .iter()
                .copied()
                .filter(|px| (px - e.x).abs() < 0.5 * l)
                .min_by(|a, b| (a - e.x).abs().total_cmp(&(b - e.x).abs()))
        });
        let fitted_x = phase.map_or(f64::NAN, |p| {
            let off = if e.crest { 0.0 } else { 0.5 * l };
            let base = p.x0 + off;
            base + ((e.x - base) / l).round() * l
        });
        extrema.push(ExtremumRow {
            label: analysis::crest_label(ex, i),
            crest: e.crest,
            x: e.x,
            eta: e.eta,
            paper_x,
            fitted_x,
            local_height: local_h[i],
        });
    }
    let mut spacings = Vec::new();
    for kind in [true, false] {
        let p: Vec<f64> = ex.iter().filter(|e| e.crest == kind).map(|e| e.x).collect();
        spacings.extend(p.windows(2).map(|w| w[1] - w[0]));
    }
    let mean_spacing = if spacings.is_empty() {
        f64::NAN
    } else {
        spacings.iter().sum::<f64>() / spacings.len() as f64
    };
    let stokes_crest = stokes2_eta(hh, &lin, 0.0);
    let stokes_trough = stokes2_eta(hh, &lin, PI);

    // 2. gauges
    let (x_paddle, ramp) = case.paddle.map_or((0.0, 0.0), |p| (p.x0, p.law.ramp_time));
    let x_r = spec.reflection_x.unwrap_or(case.domain.max[0]);
    if spec.reflection_x.is_none() && spec.window.is_none() && !inp.gauges.is_empty() {
        notes.push(format!("report.reflection_x not given: the beach's reflection is taken to start at the domain's end, x = {x_r} m (later than the beach's toe)"));
    }
    let cg = lin.group_velocity;
    let window_rule = match spec.window.and_then(|w| w.range(inp.run_end)) {
        Some(w) => format!("one window for every gauge, given in the probes file as {}: {} to {} s", spec.window.map(|w| w.describe()).unwrap_or_default(), fmt_coord(w[0]), fmt_coord(w[1])),
        None => format!(
            "from t = ramp + (x - x_paddle)/c_g + 2T = {} + (x - {})/{:.4} + {:.4} s (the front at the linear group velocity, then two periods) to t = (2 x_r - x_paddle - x)/c_g with x_r = {} m (the front's reflection from the beach's toe: the earliest it can return)",
            fmt_coord(ramp), fmt_coord(x_paddle), cg, 2.0 * tt, fmt_coord(x_r)
        ),
    };
    let (t_first, t_last) = (
        inp.times.first().copied().unwrap_or(0.0),
        inp.times.last().copied().unwrap_or(0.0),
    );
    let mut skipped = inp.skipped.clone();
    let mut gauges: Vec<GaugeRow> = inp
        .gauges
        .iter()
        .map(|gs| {
            let w = match spec.window.and_then(|w| w.range(inp.run_end)) {
                Some(w) => [w[0].max(t_first), w[1].min(t_last)],
                None => window_at(spec, case, wave, gs.x, t_first, t_last),
            };
            let stats = if w[1] > w[0] + 2.0 * tt {
                analysis::zero_crossing(inp.times, gs.eta, Some(w), ZeroCrossing::Down)
            } else {
                analysis::zero_crossing(&[], &[], None, ZeroCrossing::Down)
            };
            GaugeRow {
                x: gs.x,
                window: w,
                stats,
                waves: stats.waves,
                height: stats.height,
                period: stats.period,
            }
        })
        .collect();
    let gauges_ok = gauges.iter().any(|g| g.waves > 0);
    if !inp.gauges.is_empty() && !gauges_ok {
        let earliest = gauges
            .iter()
            .map(|g| g.window[0])
            .fold(f64::INFINITY, f64::min);
        skipped.push(Skipped::new(
            "gauges",
            format!(
                "no gauge has a whole wave in a steady window of more than two periods (T = {} s): the frames end at t = {} s, the earliest steady window starts at t = {} s; run longer for wave heights and periods at the gauges",
                fmt_num(tt),
                fmt_num(t_last),
                fmt_num(earliest)
            ),
        ));
        gauges.clear();
    }
    let gen: Vec<f64> = gauges
        .iter()
        .filter(|r| r.x >= x_paddle + l && r.x <= x_paddle + 2.0 * l && r.height.is_finite())
        .map(|r| r.height / hh)
        .collect();
    let generation = (!gen.is_empty()).then(|| gen.iter().sum::<f64>() / gen.len() as f64);
    if generation.is_none() && gauges_ok {
        notes.push(format!("no gauge with a steady window between one and two wavelengths from the paddle (x = {:.3} to {:.3} m): no generation check", x_paddle + l, x_paddle + 2.0 * l));
    }
    let omega = 2.0 * PI / tt;
    let mut refl = Vec::new();
    for (i, a) in gauges.iter().enumerate() {
        for b in gauges.iter().skip(i + 1) {
            let w = [a.window[0].max(b.window[0]), a.window[1].min(b.window[1])];
            if w[1] < w[0] + 2.0 * tt {
                continue;
            }
            let za = reflection::first_harmonic(inp.times, inp.gauges[i].eta, omega, w);
            let j = gauges.iter().position(|g| std::ptr::eq(g, b)).unwrap_or(0);
            let zb = reflection::first_harmonic(inp.times, inp.gauges[j].eta, omega, w);
            if let (Some(za), Some(zb)) = (za, zb) {
                if let Ok(r) = reflection::two_gauge(a.x, za, b.x, zb, exact.k) {
                    refl.push(r);
                    break;
                }
            }
        }
    }
    let kr = (!refl.is_empty()).then(|| refl.iter().map(|r| r.kr).sum::<f64>() / refl.len() as f64);
    if kr.is_none() && inp.gauges.len() >= 2 && !gauges_ok {
        skipped.push(Skipped::new(
            "reflection",
            "the two-gauge reflection needs the gauges' steady windows, and no gauge has one in this run (see gauges)",
        ));
    } else if kr.is_none() && inp.gauges.len() >= 2 {
        skipped.push(Skipped::new(
            "reflection",
            "no gauge pair 0.05 to 0.45 wavelengths apart with a common steady window of two periods: no reflection coefficient",
        ));
    }

    // 3. profiles
    let mut sph = Field::default();
    let mut exact_nominal = Vec::new();
    let mut exact_local = Vec::new();
    let mut stokes = Vec::new();
    let mut profiles = Vec::new();
    let mut local_cache: Vec<(f64, StreamWave)> = Vec::new();
    let support = 2.0 * case.derived.h;
    for (gi, e) in ex.iter().enumerate() {
        let pts: Vec<&analysis::ProfilePoint> =
            c.profiles.iter().filter(|q| q.group == gi).collect();
        let label = analysis::crest_label(ex, gi);
        let pr = Profile {
            label: label.clone(),
            x: e.x,
            z: pts.iter().map(|q| q.z).collect(),
            u: pts.iter().map(|q| q.u).collect(),
            v: pts.iter().map(|q| q.v).collect(),
            p: pts.iter().map(|q| q.p).collect(),
            surface: depth + e.eta,
        };
        let ph = if e.crest { 0.0 } else { 0.5 * l };
        let nom = exact_profile(&exact, &label, ph, e.x, &pr.z, rho);
        let lh = local_h[gi];
        let loc_wave = if lh.is_finite() && lh > 0.0 {
            match local_cache.iter().position(|(h, _)| *h == lh) {
                Some(k) => Some(local_cache[k].1.clone()),
                None => match solve(lh) {
                    Ok(w) => {
                        local_cache.push((lh, w.clone()));
                        Some(w)
                    }
                    Err(err) => {
                        notes.push(format!("{label}: {err}"));
                        None
                    }
                },
            }
        } else {
            None
        };
        let loc = loc_wave.as_ref().map_or_else(
            || nom.clone(),
            |w| {
                exact_profile(
                    w,
                    &label,
                    if e.crest { 0.0 } else { 0.5 * w.wavelength() },
                    e.x,
                    &pr.z,
                    rho,
                )
            },
        );
        let th = if e.crest { 0.0 } else { PI };
        let mut st = Profile {
            label: label.clone(),
            x: e.x,
            z: pr.z.clone(),
            surface: depth + stokes2_eta(hh, &lin, th),
            ..Default::default()
        };
        for &z in &pr.z {
            let (u, v) = stokes2_velocity(hh, &lin, th, z);
            st.u.push(u);
            st.v.push(v);
            st.p.push(f64::NAN);
        }
        let top = (0..pr.z.len()).rev().find(|&i| pr.u[i].is_finite());
        profiles.push(ProfileRow {
            label: label.clone(),
            x: e.x,
            local_height: lh,
            u_rms_nominal: rms_diff(&pr.u, &nom.u, &pr.z, pr.surface, support),
            u_rms_local: rms_diff(&pr.u, &loc.u, &pr.z, pr.surface, support),
            p_rms_nominal: rms_diff(&pr.p, &nom.p, &pr.z, pr.surface, support),
            p_rms_local: rms_diff(&pr.p, &loc.p, &pr.z, pr.surface, support),
            u_top: top.map_or(f64::NAN, |i| pr.u[i]),
            // the exact u at that height, or at the exact surface when the SPH surface is higher
            u_top_exact: top.map_or(f64::NAN, |i| exact.velocity(ph, pr.z[i].min(nom.surface)).0),
            z_top: top.map_or(f64::NAN, |i| pr.z[i]),
        });
        if e.crest {
            sph.crests.push(pr);
        } else {
            sph.troughs.push(pr);
        }
        exact_nominal.push(nom);
        exact_local.push(loc);
        stokes.push(st);
    }
    let mut bed_exact = Vec::new();
    let mut bed_exact_local = Vec::new();
    let mut segs: Vec<usize> = c.bed.iter().map(|q| q.group).collect();
    segs.dedup();
    for gi in segs {
        let pts: Vec<&analysis::ProfilePoint> = c.bed.iter().filter(|q| q.group == gi).collect();
        let label = format!(
            "{}-{}",
            analysis::crest_label(ex, gi),
            analysis::crest_label(ex, gi + 1)
        );
        let b = BedLine {
            label: label.clone(),
            z: c.bed_z,
            x: pts.iter().map(|q| q.x).collect(),
            u: pts.iter().map(|q| q.u).collect(),
            v: pts.iter().map(|q| q.v).collect(),
            p: pts.iter().map(|q| q.p).collect(),
        };
        // the exact wave with its crest on this crest, its trough half its wavelength on
        let xc = ex[gi].x;
        bed_exact.push(exact_bed(&exact, &label, &b.x, xc, c.bed_z, rho));
        let lh = local_h[gi];
        let lw = local_cache.iter().find(|(h, _)| *h == lh).map(|p| &p.1);
        bed_exact_local.push(exact_bed(
            lw.unwrap_or(&exact),
            &label,
            &b.x,
            xc,
            c.bed_z,
            rho,
        ));
        sph.beds.push(b);
    }

    // 4. Constantin's checks
    let settings = Settings {
        min_spacing: spec.spacing_h * case.derived.h,
        min_fraction: spec.min_fraction,
        vel_scale: 0.5 * hh * omega,
        v_tolerance: spec.v_tolerance,
        p_scale: rho * g * hh,
        p_surface_tolerance: spec.p_surface_tolerance,
        support: 2.0 * case.derived.h,
    };
    let ef = exact_field(&exact, c.bed_z, spec.profile_count, spec.bed_count, rho);
    // the checks compare a crest with the trough after it: without such a pair (a short run,
    // the wave not along x_range yet) they are skipped, not run on half a wave
    let (checks_sph, checks_exact) = if sph.beds.is_empty() {
        if !ex.is_empty() {
            skipped.push(Skipped::new(
                "checks",
                format!(
                    "no crest followed by a trough along x = {} to {} m at t = {} s ({} extrema found): Constantin's checks need both",
                    fmt_coord(spec.x_range[0]),
                    fmt_coord(spec.x_range[1]),
                    fmt_coord(c.time),
                    ex.len()
                ),
            ));
        }
        (Vec::new(), Vec::new())
    } else {
        (
            checks::constantin(&sph, &settings),
            checks::constantin(&ef, &settings),
        )
    };
    if ex.is_empty() {
        skipped.push(Skipped::new(
            "crests",
            format!(
                "no crest or trough found along x = {} to {} m at t = {} s: no crest table, profiles or Constantin checks",
                fmt_coord(spec.x_range[0]),
                fmt_coord(spec.x_range[1]),
                fmt_coord(c.time)
            ),
        ));
    }
    let phase_average = match &inp.phase {
        Some(ps) => phase_averaged(
            ps,
            &exact,
            &solve,
            &settings,
            depth,
            omega,
            rho,
            spec.bed_count,
            &mut notes,
            &mut skipped,
        ),
        None => None,
    };
    let (curves_exact, curves_stokes) = match phase {
        Some(p) => (
            xs.iter().map(|&x| (x, exact.eta(x - p.x0))).collect(),
            xs.iter()
                .map(|&x| (x, stokes2_eta(hh, &lin, lin.k * (x - p.stokes_x0))))
                .collect(),
        ),
        None => (vec![], vec![]),
    };
    Ok(Report {
        time_digits: crate::plot::series_digits(inp.times),
        case: case.name.clone(),
        label: spec.label.clone().unwrap_or_else(|| case.name.clone()),
        run_info: serde_json::to_value(case)
            .map(|v| crate::compare::CaseInfo::from_case(&v))
            .unwrap_or_default(),
        time: c.time,
        dp: case.dp,
        h: case.derived.h,
        depth,
        wave,
        current: spec.current.describe().into(),
        linear_length: lin.length,
        group_velocity: cg,
        exact_length: l,
        exact_celerity: exact.celerity,
        exact_crest: exact.eta(0.0),
        exact_trough: exact.eta(0.5 * l),
        stokes_crest,
        stokes_trough,
        extrema,
        mean_spacing,
        spacings,
        phase,
        window_rule,
        gauges,
        generation,
        reflection: refl,
        kr,
        profiles,
        checks: checks_sph,
        checks_exact,
        phase_average,
        settings,
        notes,
        skipped,
        time_spec: spec.time.describe(),
        comparison: None,
        surface: c.surface.clone(),
        sph,
        exact_field: ef,
        exact_nominal,
        exact_local,
        stokes,
        bed_exact,
        bed_exact_local,
        curves_exact,
        curves_stokes,
    })
}
