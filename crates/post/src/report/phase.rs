//! Phase-averaged profiles at a fixed x.

use super::*;

/// Harmonics of the period fitted for the phase averages (two leave the crest of a wave with
/// H/L = 0.06 about 2 % low; frames must be under T/8 apart to resolve the fourth).
pub(super) const PHASE_HARMONICS: usize = 4;

#[allow(clippy::too_many_arguments)]
pub(super) fn phase_averaged(
    ps: &PhaseSamples,
    exact: &StreamWave,
    solve: &dyn Fn(f64) -> Result<StreamWave, PostError>,
    settings: &Settings,
    depth: f64,
    omega: f64,
    rho: f64,
    bed_count: usize,
    notes: &mut Vec<String>,
    skipped: &mut Vec<Skipped>,
) -> Option<PhaseAverage> {
    use crate::reflection::{eval_harmonics, harmonic_fit};
    let fit = |y: &[f64]| harmonic_fit(&ps.times, y, omega, ps.window, PHASE_HARMONICS);
    let Some(he) = fit(&ps.eta) else {
        skipped.push(Skipped::new(
            "phase_average",
            format!(
                "at x = {} m the elevation has too few samples in {} to {} s for a fit of {PHASE_HARMONICS} harmonics",
                fmt_coord(ps.x),
                fmt_coord(ps.window[0]),
                fmt_coord(ps.window[1])
            ),
        ));
        return None;
    };
    // the crest's phase: where the fitted elevation is highest (from the first harmonic's,
    // refined on a grid), the trough's where it is lowest
    let search = |w0: f64, max: bool| {
        let mut w = w0;
        for step in [0.01, 0.001, 0.0001] {
            w = (-50..=50)
                .map(|i| w + i as f64 * step)
                .max_by(|a, b| {
                    let (fa, fb) = (eval_harmonics(&he, *a), eval_harmonics(&he, *b));
                    if max {
                        fa.total_cmp(&fb)
                    } else {
                        fb.total_cmp(&fa)
                    }
                })
                .unwrap_or(w);
        }
        w
    };
    let wc = search(he[2].atan2(he[1]), true);
    let wt = search(wc + PI, false);
    let (ec, et) = (eval_harmonics(&he, wc), eval_harmonics(&he, wt));
    let local_height = ec - et;
    let inside: Vec<usize> = (0..ps.times.len())
        .filter(|&i| ps.times[i] >= ps.window[0] && ps.times[i] <= ps.window[1])
        .collect();
    // the harmonic fit at height zi, None where that height is dry in some frame
    let coeffs = |series: &[Vec<f64>], zi: usize| -> Option<Vec<f64>> {
        let y: Vec<f64> = series.iter().map(|row| row[zi]).collect();
        if inside.iter().any(|&i| !y[i].is_finite()) {
            return None;
        }
        fit(&y)
    };
    let at = |series: &[Vec<f64>], zi: usize, phase: f64| -> f64 {
        coeffs(series, zi).map_or(f64::NAN, |c| eval_harmonics(&c, phase))
    };
    let mut sph = Vec::new();
    for (label, phase, eta) in [("crest", wc, ec), ("trough", wt, et)] {
        let mut p = Profile {
            label: format!("{label} (phase-averaged)"),
            x: ps.x,
            z: ps.z.clone(),
            surface: depth + eta,
            ..Default::default()
        };
        for zi in 0..ps.z.len() {
            p.u.push(at(&ps.u, zi, phase));
            p.v.push(at(&ps.v, zi, phase));
            p.p.push(at(&ps.p, zi, phase));
        }
        sph.push(p);
    }
    let local = if local_height > 0.0 {
        solve(local_height)
            .map_err(|e| notes.push(format!("phase average: {e}")))
            .ok()
    } else {
        None
    };
    let lw = local.as_ref().unwrap_or(exact);
    // The bed line from the crest to the trough, in time at x: the fields are functions of
    // k x - omega t, so the phase omega t = wc + k s after the crest's is the crest's snapshot
    // at x - s: the phases from the crest's to the trough's are the bed line from the crest
    // (at x) back to the trough behind it (x - L/2), with s = (phase - wc) / k (k of the local
    // wave). Lowest height of the line: the bed line's. Left out (with a note) where that
    // height is dry in some frame.
    let (cu, cv, cp) = match ps.z.is_empty() {
        true => (None, None, None),
        false => (coeffs(&ps.u, 0), coeffs(&ps.v, 0), coeffs(&ps.p, 0)),
    };
    let bed = match (cu, cv, cp) {
        (Some(cu), Some(cv), Some(cp)) => {
            let k = 2.0 * PI / lw.wavelength();
            let n = bed_count.max(3);
            let phases: Vec<f64> = (0..n)
                .map(|i| wc + (wt - wc) * i as f64 / (n - 1) as f64)
                .collect();
            let eval =
                |c: &[f64]| -> Vec<f64> { phases.iter().map(|&w| eval_harmonics(c, w)).collect() };
            Some(BedLine {
                label: "crest-trough (phase-averaged)".into(),
                z: ps.z[0],
                x: phases.iter().map(|w| ps.x - (w - wc) / k).collect(),
                u: eval(&cu),
                v: eval(&cv),
                p: eval(&cp),
            })
        }
        _ => {
            if !ps.z.is_empty() {
                notes.push(format!(
                    "phase average at x = {} m: the bed line's height z = {:.4} m is dry in some frame of the window: no phase-averaged bed line",
                    ps.x, ps.z[0]
                ));
            }
            None
        }
    };
    let bed_exact: Vec<BedLine> = bed
        .iter()
        .flat_map(|b| {
            // signed: the line runs from the crest back to the trough behind it
            let s: Vec<f64> = b.x.iter().map(|x| x - ps.x).collect();
            [exact, lw].map(|w| {
                let mut e = exact_bed(w, &b.label, &s, 0.0, b.z, rho);
                e.x = b.x.clone();
                e
            })
        })
        .collect();
    let (mut nominal, mut loc, mut rows) = (Vec::new(), Vec::new(), Vec::new());
    for (k, p) in sph.iter().enumerate() {
        let (phe, phl) = if k == 0 {
            (0.0, 0.0)
        } else {
            (0.5 * exact.wavelength(), 0.5 * lw.wavelength())
        };
        let n = exact_profile(exact, &p.label, phe, ps.x, &p.z, rho);
        let l = exact_profile(lw, &p.label, phl, ps.x, &p.z, rho);
        let top = (0..p.z.len()).rev().find(|&i| p.u[i].is_finite());
        rows.push(ProfileRow {
            label: p.label.clone(),
            x: ps.x,
            local_height,
            u_rms_nominal: rms_diff(&p.u, &n.u, &p.z, p.surface, settings.support),
            u_rms_local: rms_diff(&p.u, &l.u, &p.z, p.surface, settings.support),
            p_rms_nominal: rms_diff(&p.p, &n.p, &p.z, p.surface, settings.support),
            p_rms_local: rms_diff(&p.p, &l.p, &p.z, p.surface, settings.support),
            u_top: top.map_or(f64::NAN, |i| p.u[i]),
            u_top_exact: top.map_or(f64::NAN, |i| exact.velocity(phe, p.z[i].min(n.surface)).0),
            z_top: top.map_or(f64::NAN, |i| p.z[i]),
        });
        nominal.push(n);
        loc.push(l);
    }
    let field = Field {
        crests: vec![sph[0].clone()],
        troughs: vec![sph[1].clone()],
        beds: bed.iter().cloned().collect(),
    };
    // no sample on the surface (heights dry in any frame are left out) and no field to find
    // the pressure's maximum in: the profile and bed trends and v = 0 on the lines apply
    let checks = checks::constantin(&field, settings)
        .into_iter()
        .filter(|c| !c.items.is_empty() && c.id != "p_min_surface" && c.id != "p_max_bed_crest")
        .collect();
    Some(PhaseAverage {
        x: ps.x,
        window: ps.window,
        frames: inside.len(),
        crest_eta: ec,
        trough_eta: et,
        local_height,
        rows,
        checks,
        bed,
        sph,
        nominal,
        local: loc,
        bed_exact,
    })
}
