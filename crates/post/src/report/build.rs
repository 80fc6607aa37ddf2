//! The report's numbers from the run's samples ([`build`]).

use super::*;

/// Builds the report (no files).
pub fn build(inp: &Inputs) -> Result<Report, PostError> {
    let (case, spec, c) = (inp.case, inp.spec, inp.crests);
    let th = Theory::new(inp)?;
    let mut notes = Vec::new();

    // 1. crests and troughs, spacings, phase
    let ex = &c.extrema;
    let local_h = local_heights(ex);
    let xs: Vec<f64> = c.surface.iter().map(|p| p.0).collect();
    let es: Vec<f64> = c.surface.iter().map(|p| p.1).collect();
    let phase = fit_phase(&th, &xs, &es);
    if phase.is_none() {
        notes.push("no surface found along x_range: no phase fit".into());
    }
    let extrema = extremum_rows(&th, ex, phase, &local_h);
    let (spacings, mean_spacing) = crest_spacings(ex);

    // 2. gauges
    let window_rule = window_rule(inp, &th, &mut notes);
    let mut skipped = inp.skipped.clone();
    let (gauges, gauges_ok) = gauge_rows(inp, &th, &mut skipped);
    let generation = generation(&th, &gauges, gauges_ok, &mut notes);
    let (refl, kr) = reflections(inp, &th, &gauges, gauges_ok, &mut skipped);

    // 3. profiles
    let (mut lines, local_cache) = crest_profiles(&th, c, &local_h, &mut notes);
    bed_lines(&th, c, &local_h, &local_cache, &mut lines);

    // 4. Constantin's checks
    let settings = check_settings(&th);
    let ef = exact_field(
        &th.exact,
        c.bed_z,
        spec.profile_count,
        spec.bed_count,
        th.rho,
    );
    let (checks_sph, checks_exact) =
        constantin_checks(&th, c, &lines.sph, &ef, &settings, &mut skipped);
    skipped.extend(no_extrema(spec, c));
    let phase_average = phase_average(inp, &th, &settings, &mut notes, &mut skipped);
    let (curves_exact, curves_stokes) = fitted_curves(&th, &xs, phase);
    let (exact, lin, l) = (&th.exact, &th.lin, th.l);
    Ok(Report {
        json: ReportJson {
            version: crate::report_json::VERSION,
            case: case.name.clone(),
            label: spec.label.clone().unwrap_or_else(|| case.name.clone()),
            run_info: Some(
                serde_json::to_value(case)
                    .map(|v| CaseInfo::from_case(&v))
                    .unwrap_or_default(),
            ),
            time: c.time,
            dp: case.dp,
            h: case.derived.h,
            depth: th.depth,
            wave: Some(th.wave),
            current: spec.current.describe().into(),
            linear_length: lin.length,
            group_velocity: lin.group_velocity,
            exact_length: l,
            exact_celerity: exact.celerity,
            exact_crest: exact.eta(0.0),
            exact_trough: exact.eta(0.5 * l),
            stokes_crest: stokes2_eta(th.hh, lin, 0.0),
            stokes_trough: stokes2_eta(th.hh, lin, PI),
            extrema,
            mean_spacing,
            spacings,
            phase,
            window_rule,
            gauges,
            generation,
            reflection: refl,
            kr,
            profiles: lines.profiles,
            checks: checks_sph,
            checks_exact,
            phase_average,
            settings: Some(settings),
            notes,
            skipped,
            time_spec: spec.time.describe(),
            comparison: None,
            surface: Some(c.surface.clone()),
            sph_lines: Some(lines.sph),
        },
        comparison: None,
        time_digits: crate::plot::series_digits(inp.times),
        exact_field: ef,
        exact_nominal: lines.exact_nominal,
        exact_local: lines.exact_local,
        stokes: lines.stokes,
        bed_exact: lines.bed_exact,
        bed_exact_local: lines.bed_exact_local,
        curves_exact,
        curves_stokes,
    })
}

/// The waves the report compares the run with (H and T nominal, the case's depth), and the
/// constants they were solved with.
struct Theory<'a> {
    case: &'a ResolvedCase,
    spec: &'a ReportSpec,
    wave: WaveSpec,
    g: f64,
    rho: f64,
    depth: f64,
    /// Nominal height [m] and period [s].
    hh: f64,
    tt: f64,
    omega: f64,
    exact: StreamWave,
    lin: LinearWave,
    /// The exact wave's length [m].
    l: f64,
}

impl<'a> Theory<'a> {
    /// The nominal waves of `inp`'s case and section: an error without a wave (no paddle and
    /// no report.wave) or when the exact wave does not converge.
    fn new(inp: &Inputs<'a>) -> Result<Self, PostError> {
        let (case, spec) = (inp.case, inp.spec);
        let g = case.constants.g;
        let depth = crate::sample::eta_reference(case);
        let Some(wave) = wave_params(spec, case) else {
            return Err(PostError::msg(
                "report: the case has no paddle, so give the wave as report.wave: {height, period}",
            ));
        };
        let (hh, tt) = (wave.height, wave.period);
        let exact = solve_exact(spec, depth, g, tt, hh)?;
        Ok(Self {
            case,
            spec,
            wave,
            g,
            rho: case.constants.rho0,
            depth,
            hh,
            tt,
            omega: 2.0 * PI / tt,
            lin: LinearWave::new(tt, depth, g),
            l: exact.wavelength(),
            exact,
        })
    }

    /// The exact wave of height `h` with the nominal period, depth and current.
    fn solve(&self, h: f64) -> Result<StreamWave, PostError> {
        solve_exact(self.spec, self.depth, self.g, self.tt, h)
    }
}

/// The exact steady wave of height `h`, period `tt` in `depth` (the section's current and
/// modes), with the wave named in the error.
fn solve_exact(
    spec: &ReportSpec,
    depth: f64,
    g: f64,
    tt: f64,
    h: f64,
) -> Result<StreamWave, PostError> {
    StreamWave::solve(depth, h, tt, g, spec.current.current(), spec.modes).map_err(|e| {
        PostError::msg(format!(
            "report: the exact wave for H = {h} m, T = {tt} s, d = {depth} m: {e}"
        ))
    })
}

/// Each crest's or trough's height against the mean of its neighbours of the other kind (NaN
/// without one).
fn local_heights(ex: &[analysis::Extremum]) -> Vec<f64> {
    (0..ex.len())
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
        .collect()
}

/// The shift fitting the exact wave to the surface (`xs`, `es`), with Stokes' fitted alike;
/// none without a surface.
fn fit_phase(th: &Theory, xs: &[f64], es: &[f64]) -> Option<PhaseFit> {
    let (l, lin) = (th.l, &th.lin);
    fit_shift(xs, es, l, |x| th.exact.eta(x)).map(|(x0, r)| {
        let (sx0, sr) = fit_shift(xs, es, lin.length, |x| stokes2_eta(th.hh, lin, lin.k * x))
            .unwrap_or((f64::NAN, f64::NAN));
        PhaseFit {
            x0,
            phase: 2.0 * PI * x0 / l,
            rms: r,
            stokes_x0: sx0,
            stokes_rms: sr,
        }
    })
}

/// The crest and trough table: each next to the paper's nearest of its kind (within half a
/// wavelength) and to where the fitted exact wave puts it.
fn extremum_rows(
    th: &Theory,
    ex: &[analysis::Extremum],
    phase: Option<PhaseFit>,
    local_h: &[f64],
) -> Vec<ExtremumRow> {
    let l = th.l;
    let mut extrema = Vec::new();
    for (i, e) in ex.iter().enumerate() {
        // the paper's nearest position of the same kind, within half a wavelength
        let paper_x = th.spec.paper.as_ref().and_then(|p| {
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
    extrema
}

/// The distances between successive crests, then between successive troughs, and their mean
/// (NaN without one).
fn crest_spacings(ex: &[analysis::Extremum]) -> (Vec<f64>, f64) {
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
    (spacings, mean_spacing)
}

/// The paddle's position and ramp time (both 0 without a paddle).
fn paddle_start(case: &ResolvedCase) -> (f64, f64) {
    case.paddle
        .as_ref()
        .map_or((0.0, 0.0), |p| (p.x0, p.law.ramp_time()))
}

/// The one window report.window gives every gauge, if any [s].
fn given_window(inp: &Inputs) -> Option<[f64; 2]> {
    inp.spec.window.and_then(|w| w.range(inp.run_end))
}

/// How the gauges' steady windows are chosen, in words; notes a beach reflection taken at the
/// domain's end.
fn window_rule(inp: &Inputs, th: &Theory, notes: &mut Vec<String>) -> String {
    let spec = inp.spec;
    let (x_paddle, ramp) = paddle_start(th.case);
    let x_r = spec.reflection_x.unwrap_or(th.case.domain.max[0]);
    if spec.reflection_x.is_none() && spec.window.is_none() && !inp.gauges.is_empty() {
        notes.push(format!("report.reflection_x not given: the beach's reflection is taken to start at the domain's end, x = {x_r} m (later than the beach's toe)"));
    }
    let cg = th.lin.group_velocity;
    match given_window(inp) {
        Some(w) => format!("one window for every gauge, given in the probes file as {}: {} to {} s", spec.window.map(|w| w.describe()).unwrap_or_default(), fmt_coord(w[0]), fmt_coord(w[1])),
        None => format!(
            "from t = ramp + (x - x_paddle)/c_g + 2T = {} + (x - {})/{:.4} + {:.4} s (the front at the linear group velocity, then two periods) to t = (2 x_r - x_paddle - x)/c_g with x_r = {} m (the front's reflection from the beach's toe: the earliest it can return)",
            fmt_coord(ramp), fmt_coord(x_paddle), cg, 2.0 * th.tt, fmt_coord(x_r)
        ),
    }
}

/// Wave statistics at each gauge over its steady window, and whether any gauge has a whole
/// wave; without one the rows are dropped and the section skipped.
fn gauge_rows(inp: &Inputs, th: &Theory, skipped: &mut Vec<Skipped>) -> (Vec<GaugeRow>, bool) {
    let tt = th.tt;
    let (t_first, t_last) = (
        inp.times.first().copied().unwrap_or(0.0),
        inp.times.last().copied().unwrap_or(0.0),
    );
    let mut gauges: Vec<GaugeRow> = inp
        .gauges
        .iter()
        .map(|gs| {
            let w = match given_window(inp) {
                Some(w) => [w[0].max(t_first), w[1].min(t_last)],
                None => window_at(inp.spec, th.case, th.wave, gs.x, t_first, t_last),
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
    (gauges, gauges_ok)
}

/// The mean H over the target H at the gauges one to two wavelengths from the paddle; none,
/// with a note, without such a gauge.
fn generation(
    th: &Theory,
    gauges: &[GaugeRow],
    gauges_ok: bool,
    notes: &mut Vec<String>,
) -> Option<f64> {
    let (x_paddle, _) = paddle_start(th.case);
    let l = th.l;
    let gen: Vec<f64> = gauges
        .iter()
        .filter(|r| r.x >= x_paddle + l && r.x <= x_paddle + 2.0 * l && r.height.is_finite())
        .map(|r| r.height / th.hh)
        .collect();
    let generation = (!gen.is_empty()).then(|| gen.iter().sum::<f64>() / gen.len() as f64);
    if generation.is_none() && gauges_ok {
        notes.push(format!("no gauge with a steady window between one and two wavelengths from the paddle (x = {:.3} to {:.3} m): no generation check", x_paddle + l, x_paddle + 2.0 * l));
    }
    generation
}

/// The two-gauge reflection of each gauge with the first later one it shares a steady window
/// of two periods with, and their mean kr; the section skipped, with why, without one.
fn reflections(
    inp: &Inputs,
    th: &Theory,
    gauges: &[GaugeRow],
    gauges_ok: bool,
    skipped: &mut Vec<Skipped>,
) -> (Vec<Reflection>, Option<f64>) {
    let mut refl = Vec::new();
    for (i, a) in gauges.iter().enumerate() {
        for b in gauges.iter().skip(i + 1) {
            let w = [a.window[0].max(b.window[0]), a.window[1].min(b.window[1])];
            if w[1] < w[0] + 2.0 * th.tt {
                continue;
            }
            let za = reflection::first_harmonic(inp.times, inp.gauges[i].eta, th.omega, w);
            let j = gauges.iter().position(|g| std::ptr::eq(g, b)).unwrap_or(0);
            let zb = reflection::first_harmonic(inp.times, inp.gauges[j].eta, th.omega, w);
            if let (Some(za), Some(zb)) = (za, zb) {
                if let Ok(r) = reflection::two_gauge(a.x, za, b.x, zb, th.exact.k) {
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
    (refl, kr)
}

/// The sampled lines and the theories' along them: SPH, the exact wave with H nominal and
/// local, second-order Stokes, and the profiles' differences.
#[derive(Default)]
struct Lines {
    sph: Field,
    exact_nominal: Vec<Profile>,
    exact_local: Vec<Profile>,
    stokes: Vec<Profile>,
    profiles: Vec<ProfileRow>,
    bed_exact: Vec<BedLine>,
    bed_exact_local: Vec<BedLine>,
}

/// The exact waves solved for local heights, each height once.
type LocalWaves = Vec<(f64, StreamWave)>;

/// The exact wave of the local height `lh` (cached, or solved and cached); none for a height
/// that is not positive, or, noted under `label`, one that does not converge.
fn local_wave(
    th: &Theory,
    lh: f64,
    label: &str,
    cache: &mut LocalWaves,
    notes: &mut Vec<String>,
) -> Option<StreamWave> {
    if !(lh.is_finite() && lh > 0.0) {
        return None;
    }
    match cache.iter().position(|(h, _)| *h == lh) {
        Some(k) => Some(cache[k].1.clone()),
        None => match th.solve(lh) {
            Ok(w) => {
                cache.push((lh, w.clone()));
                Some(w)
            }
            Err(err) => {
                notes.push(format!("{label}: {err}"));
                None
            }
        },
    }
}

/// The SPH profile under extremum `gi` of the crest analysis.
fn sph_profile(th: &Theory, c: &CrestResult, gi: usize) -> Profile {
    let e = &c.extrema[gi];
    let pts: Vec<&analysis::ProfilePoint> = c.profiles.iter().filter(|q| q.group == gi).collect();
    Profile {
        label: analysis::crest_label(&c.extrema, gi),
        x: e.x,
        z: pts.iter().map(|q| q.z).collect(),
        flow: flow_at(&pts),
        surface: th.depth + e.eta,
    }
}

/// The flow at the sampled points `pts`.
fn flow_at(pts: &[&analysis::ProfilePoint]) -> Flow {
    Flow {
        u: pts.iter().map(|q| q.u).collect(),
        v: pts.iter().map(|q| q.v).collect(),
        p: pts.iter().map(|q| q.p).collect(),
    }
}

/// Second-order Stokes under a crest or trough `e` at the heights `z` (no pressure).
fn stokes_profile(th: &Theory, label: &str, e: &analysis::Extremum, z: &[f64]) -> Profile {
    let theta = if e.crest { 0.0 } else { PI };
    let mut st = Profile {
        label: label.to_string(),
        x: e.x,
        z: z.to_vec(),
        surface: th.depth + stokes2_eta(th.hh, &th.lin, theta),
        ..Default::default()
    };
    for &z in z {
        let (u, v) = stokes2_velocity(th.hh, &th.lin, theta, z);
        st.flow.u.push(u);
        st.flow.v.push(v);
        st.flow.p.push(f64::NAN);
    }
    st
}

/// How the SPH profile `pr` differs from the exact wave's with H nominal (`nom`, at `x_phase`)
/// and local (`loc`, height `lh`), and its u at its highest sample with fluid.
fn profile_row(
    th: &Theory,
    pr: &Profile,
    nom: &Profile,
    loc: &Profile,
    lh: f64,
    x_phase: f64,
) -> ProfileRow {
    let support = th.case.derived.support;
    let top = (0..pr.z.len()).rev().find(|&i| pr.flow.u[i].is_finite());
    ProfileRow {
        label: pr.label.clone(),
        x: pr.x,
        local_height: lh,
        u_rms_nominal: rms_diff(&pr.flow.u, &nom.flow.u, &pr.z, pr.surface, support),
        u_rms_local: rms_diff(&pr.flow.u, &loc.flow.u, &pr.z, pr.surface, support),
        p_rms_nominal: rms_diff(&pr.flow.p, &nom.flow.p, &pr.z, pr.surface, support),
        p_rms_local: rms_diff(&pr.flow.p, &loc.flow.p, &pr.z, pr.surface, support),
        u_top: top.map_or(f64::NAN, |i| pr.flow.u[i]),
        // the exact u at that height, or at the exact surface when the SPH surface is higher
        u_top_exact: top.map_or(f64::NAN, |i| {
            th.exact.velocity(x_phase, pr.z[i].min(nom.surface)).0
        }),
        z_top: top.map_or(f64::NAN, |i| pr.z[i]),
    }
}

/// The profiles under each crest and trough with the theories' (the bed lines still empty),
/// and the local waves solved for them.
fn crest_profiles(
    th: &Theory,
    c: &CrestResult,
    local_h: &[f64],
    notes: &mut Vec<String>,
) -> (Lines, LocalWaves) {
    let (l, rho) = (th.l, th.rho);
    let mut lines = Lines::default();
    let mut local_cache = LocalWaves::new();
    for (gi, e) in c.extrema.iter().enumerate() {
        let pr = sph_profile(th, c, gi);
        let label = pr.label.clone();
        let ph = if e.crest { 0.0 } else { 0.5 * l };
        let nom = exact_profile(&th.exact, &label, ph, e.x, &pr.z, rho);
        let lh = local_h[gi];
        let loc_wave = local_wave(th, lh, &label, &mut local_cache, notes);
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
        let st = stokes_profile(th, &label, e, &pr.z);
        lines
            .profiles
            .push(profile_row(th, &pr, &nom, &loc, lh, ph));
        if e.crest {
            lines.sph.crests.push(pr);
        } else {
            lines.sph.troughs.push(pr);
        }
        lines.exact_nominal.push(nom);
        lines.exact_local.push(loc);
        lines.stokes.push(st);
    }
    (lines, local_cache)
}

/// The bed lines from each crest to the trough after it, with the exact wave's along them (H
/// nominal, and the crest's local H where it was solved).
fn bed_lines(
    th: &Theory,
    c: &CrestResult,
    local_h: &[f64],
    local_cache: &LocalWaves,
    lines: &mut Lines,
) {
    let (ex, rho) = (&c.extrema, th.rho);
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
            flow: flow_at(&pts),
        };
        // the exact wave with its crest on this crest, its trough half its wavelength on
        let xc = ex[gi].x;
        let exact = &th.exact;
        lines
            .bed_exact
            .push(exact_bed(exact, &label, &b.x, xc, c.bed_z, rho));
        let lh = local_h[gi];
        let lw = local_cache.iter().find(|(h, _)| *h == lh).map(|p| &p.1);
        lines.bed_exact_local.push(exact_bed(
            lw.unwrap_or(exact),
            &label,
            &b.x,
            xc,
            c.bed_z,
            rho,
        ));
        lines.sph.beds.push(b);
    }
}

/// The settings of Constantin's checks for this case and wave.
fn check_settings(th: &Theory) -> Settings {
    let spec = th.spec;
    Settings {
        min_spacing: spec.spacing_h * th.case.derived.h,
        min_fraction: spec.min_fraction,
        vel_scale: 0.5 * th.hh * th.omega,
        v_tolerance: spec.v_tolerance,
        p_scale: th.rho * th.g * th.hh,
        p_surface_tolerance: spec.p_surface_tolerance,
        support: th.case.derived.support,
    }
}

/// Constantin's checks on the SPH lines `sph` and on the exact wave sampled alike (`ef`);
/// both empty, the section skipped where crests and troughs were found, without a bed line.
fn constantin_checks(
    th: &Theory,
    c: &CrestResult,
    sph: &Field,
    ef: &Field,
    settings: &Settings,
    skipped: &mut Vec<Skipped>,
) -> (Vec<Check>, Vec<Check>) {
    // the checks compare a crest with the trough after it: without such a pair (a short run,
    // the wave not along x_range yet) they are skipped, not run on half a wave
    if !sph.beds.is_empty() {
        return (
            checks::constantin(sph, settings),
            checks::constantin(ef, settings),
        );
    }
    if !c.extrema.is_empty() {
        let spec = th.spec;
        skipped.push(Skipped::new(
            "checks",
            format!(
                "no crest followed by a trough along x = {} to {} m at t = {} s ({} extrema found): Constantin's checks need both",
                fmt_coord(spec.x_range[0]),
                fmt_coord(spec.x_range[1]),
                fmt_coord(c.time),
                c.extrema.len()
            ),
        ));
    }
    (Vec::new(), Vec::new())
}

/// The crests section skipped, when no crest or trough was found along x_range.
fn no_extrema(spec: &ReportSpec, c: &CrestResult) -> Option<Skipped> {
    c.extrema.is_empty().then(|| {
        Skipped::new(
            "crests",
            format!(
                "no crest or trough found along x = {} to {} m at t = {} s: no crest table, profiles or Constantin checks",
                fmt_coord(spec.x_range[0]),
                fmt_coord(spec.x_range[1]),
                fmt_coord(c.time)
            ),
        )
    })
}

/// Points (x, y) of a curve.
type Points = Vec<(f64, f64)>;

/// The phase-averaged profiles at report.phase_average's x, when its samples were taken.
fn phase_average(
    inp: &Inputs,
    th: &Theory,
    settings: &Settings,
    notes: &mut Vec<String>,
    skipped: &mut Vec<Skipped>,
) -> Option<PhaseAverage> {
    let solve = |h: f64| th.solve(h);
    phase_averaged(
        inp.phase.as_ref()?,
        &th.exact,
        &solve,
        settings,
        th.depth,
        th.omega,
        th.rho,
        inp.spec.bed_count,
        notes,
        skipped,
    )
}

/// The fitted exact and Stokes surfaces at the SPH surface's `xs` (none without a phase fit).
fn fitted_curves(th: &Theory, xs: &[f64], phase: Option<PhaseFit>) -> (Points, Points) {
    let (exact, lin) = (&th.exact, &th.lin);
    match phase {
        Some(p) => (
            xs.iter().map(|&x| (x, exact.eta(x - p.x0))).collect(),
            xs.iter()
                .map(|&x| (x, stokes2_eta(th.hh, lin, lin.k * (x - p.stokes_x0))))
                .collect(),
        ),
        None => (vec![], vec![]),
    }
}
