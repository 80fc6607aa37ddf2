//! Phase-averaged profiles at a fixed x.

use super::*;
use crate::reflection::{eval_harmonics, harmonic_fit};

/// Harmonics of the period fitted for the phase averages (two leave the crest of a wave with
/// H/L = 0.06 about 2 % low; frames must be under T/8 apart to resolve the fourth).
pub(super) const PHASE_HARMONICS: usize = 4;

/// The phase-averaged crest and trough profiles and bed line at `ps.x`, compared with the
/// exact wave of the nominal height and of the local one; None (skipped) without a fit.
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
    let fit = PhaseFit::new(ps, omega);
    let Some(he) = fit.fit(&ps.eta) else {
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
    let wc = extreme_phase(&he, he[2].atan2(he[1]), true);
    let wt = extreme_phase(&he, wc + PI, false);
    let (ec, et) = (eval_harmonics(&he, wc), eval_harmonics(&he, wt));
    let local_height = ec - et;
    let sph = vec![
        fit.profile("crest", wc, depth + ec),
        fit.profile("trough", wt, depth + et),
    ];
    let local = if local_height > 0.0 {
        solve(local_height)
            .map_err(|e| notes.push(format!("phase average: {e}")))
            .ok()
    } else {
        None
    };
    let lw = local.as_ref().unwrap_or(exact);
    let bed = averaged_bed(&fit, lw, [wc, wt], bed_count, notes);
    let bed_exact = exact_beds(bed.as_ref(), [exact, lw], ps.x, rho);
    let waves = Compared {
        exact,
        local: lw,
        x: ps.x,
        local_height,
        rho,
        settings,
    };
    let (mut nominal, mut loc, mut rows) = (Vec::new(), Vec::new(), Vec::new());
    for (k, p) in sph.iter().enumerate() {
        let (n, l, row) = compare_profile(&waves, p, k == 0);
        rows.push(row);
        nominal.push(n);
        loc.push(l);
    }
    let checks = phase_checks(&sph, bed.as_ref(), settings);
    Some(PhaseAverage {
        x: ps.x,
        window: ps.window,
        frames: fit.inside.len(),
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

/// The phase where the fitted elevation `he` is highest (`max`) or lowest, refined on
/// ever finer grids from `w0`.
fn extreme_phase(he: &[f64], w0: f64, max: bool) -> f64 {
    let mut w = w0;
    for step in [0.01, 0.001, 0.0001] {
        w = (-50..=50)
            .map(|i| w + i as f64 * step)
            .max_by(|a, b| {
                let (fa, fb) = (eval_harmonics(he, *a), eval_harmonics(he, *b));
                if max {
                    fa.total_cmp(&fb)
                } else {
                    fb.total_cmp(&fa)
                }
            })
            .unwrap_or(w);
    }
    w
}

/// The harmonic fits of the samples at x over the window.
struct PhaseFit<'a> {
    ps: &'a PhaseSamples,
    omega: f64,
    /// The frames inside the window.
    inside: Vec<usize>,
}

impl<'a> PhaseFit<'a> {
    /// The fits of `ps` at angular frequency `omega`.
    fn new(ps: &'a PhaseSamples, omega: f64) -> Self {
        let inside = (0..ps.times.len())
            .filter(|&i| ps.times[i] >= ps.window[0] && ps.times[i] <= ps.window[1])
            .collect();
        PhaseFit { ps, omega, inside }
    }

    /// The harmonic fit of the series `y` (one value a frame), None with too few samples.
    fn fit(&self, y: &[f64]) -> Option<Vec<f64>> {
        let ps = self.ps;
        harmonic_fit(&ps.times, y, self.omega, ps.window, PHASE_HARMONICS)
    }

    /// The harmonic fit at height `zi`, None where that height is dry in some frame.
    fn coeffs(&self, series: &[Vec<f64>], zi: usize) -> Option<Vec<f64>> {
        let y: Vec<f64> = series.iter().map(|row| row[zi]).collect();
        if self.inside.iter().any(|&i| !y[i].is_finite()) {
            return None;
        }
        self.fit(&y)
    }

    /// The fitted value at height `zi` and `phase`, NaN where that height is dry.
    fn at(&self, series: &[Vec<f64>], zi: usize, phase: f64) -> f64 {
        self.coeffs(series, zi)
            .map_or(f64::NAN, |c| eval_harmonics(&c, phase))
    }

    /// The phase-averaged profile `label` (crest or trough) at `phase`, under `surface`.
    fn profile(&self, label: &str, phase: f64, surface: f64) -> Profile {
        let ps = self.ps;
        let mut p = Profile {
            label: format!("{label} (phase-averaged)"),
            x: ps.x,
            z: ps.z.clone(),
            surface,
            ..Default::default()
        };
        for zi in 0..ps.z.len() {
            p.flow.u.push(self.at(&ps.u, zi, phase));
            p.flow.v.push(self.at(&ps.v, zi, phase));
            p.flow.p.push(self.at(&ps.p, zi, phase));
        }
        p
    }
}

/// The bed line from the crest to the trough, in time at x (phases `[wc, wt]`, `bed_count`
/// points, at least 3), with `lw`'s wavenumber; None, with a note, where its height is dry.
///
/// The fields are functions of k x - omega t, so the phase omega t = wc + k s after the
/// crest's is the crest's snapshot at x - s: the phases from the crest's to the trough's are
/// the bed line from the crest (at x) back to the trough behind it (x - L/2), with
/// s = (phase - wc) / k (k of the local wave). Lowest height of the line: the bed line's.
fn averaged_bed(
    fit: &PhaseFit,
    lw: &StreamWave,
    [wc, wt]: [f64; 2],
    bed_count: usize,
    notes: &mut Vec<String>,
) -> Option<BedLine> {
    let ps = fit.ps;
    let (cu, cv, cp) = match ps.z.is_empty() {
        true => (None, None, None),
        false => (
            fit.coeffs(&ps.u, 0),
            fit.coeffs(&ps.v, 0),
            fit.coeffs(&ps.p, 0),
        ),
    };
    let (Some(cu), Some(cv), Some(cp)) = (cu, cv, cp) else {
        if !ps.z.is_empty() {
            notes.push(format!(
                "phase average at x = {} m: the bed line's height z = {:.4} m is dry in some frame of the window: no phase-averaged bed line",
                ps.x, ps.z[0]
            ));
        }
        return None;
    };
    let k = 2.0 * PI / lw.wavelength();
    let n = bed_count.max(3);
    let phases: Vec<f64> = (0..n)
        .map(|i| wc + (wt - wc) * i as f64 / (n - 1) as f64)
        .collect();
    let eval = |c: &[f64]| -> Vec<f64> { phases.iter().map(|&w| eval_harmonics(c, w)).collect() };
    Some(BedLine {
        label: "crest-trough (phase-averaged)".into(),
        z: ps.z[0],
        x: phases.iter().map(|w| ps.x - (w - wc) / k).collect(),
        flow: Flow {
            u: eval(&cu),
            v: eval(&cv),
            p: eval(&cp),
        },
    })
}

/// The exact bed lines of each wave of `waves` (nominal, local) along the averaged bed line.
fn exact_beds(bed: Option<&BedLine>, waves: [&StreamWave; 2], x: f64, rho: f64) -> Vec<BedLine> {
    bed.iter()
        .flat_map(|b| {
            // signed: the line runs from the crest back to the trough behind it
            let s: Vec<f64> = b.x.iter().map(|bx| bx - x).collect();
            waves.map(|w| {
                let mut e = exact_bed(w, &b.label, &s, 0.0, b.z, rho);
                e.x = b.x.clone();
                e
            })
        })
        .collect()
}

/// What an averaged profile is compared with: the exact waves of the nominal and the local
/// height, at x.
struct Compared<'a> {
    exact: &'a StreamWave,
    local: &'a StreamWave,
    x: f64,
    local_height: f64,
    rho: f64,
    settings: &'a Settings,
}

/// The exact nominal and local profiles under an averaged profile `p` (at the crest where
/// `crest`, else half a wavelength on) and its row of differences.
fn compare_profile(w: &Compared, p: &Profile, crest: bool) -> (Profile, Profile, ProfileRow) {
    let (exact, lw) = (w.exact, w.local);
    let (phe, phl) = if crest {
        (0.0, 0.0)
    } else {
        (0.5 * exact.wavelength(), 0.5 * lw.wavelength())
    };
    let n = exact_profile(exact, &p.label, phe, w.x, &p.z, w.rho);
    let l = exact_profile(lw, &p.label, phl, w.x, &p.z, w.rho);
    let top = (0..p.z.len()).rev().find(|&i| p.flow.u[i].is_finite());
    let support = w.settings.support;
    let row = ProfileRow {
        label: p.label.clone(),
        x: w.x,
        local_height: w.local_height,
        u_rms_nominal: rms_diff(&p.flow.u, &n.flow.u, &p.z, p.surface, support),
        u_rms_local: rms_diff(&p.flow.u, &l.flow.u, &p.z, p.surface, support),
        p_rms_nominal: rms_diff(&p.flow.p, &n.flow.p, &p.z, p.surface, support),
        p_rms_local: rms_diff(&p.flow.p, &l.flow.p, &p.z, p.surface, support),
        u_top: top.map_or(f64::NAN, |i| p.flow.u[i]),
        u_top_exact: top.map_or(f64::NAN, |i| exact.velocity(phe, p.z[i].min(n.surface)).0),
        z_top: top.map_or(f64::NAN, |i| p.z[i]),
    };
    (n, l, row)
}

/// Constantin's checks on the averaged profiles (`sph`: crest, trough) and bed line.
fn phase_checks(sph: &[Profile], bed: Option<&BedLine>, settings: &Settings) -> Vec<Check> {
    let field = Field {
        crests: vec![sph[0].clone()],
        troughs: vec![sph[1].clone()],
        beds: bed.iter().copied().cloned().collect(),
    };
    // no sample on the surface (heights dry in any frame are left out) and no field to find
    // the pressure's maximum in: the profile and bed trends and v = 0 on the lines apply
    checks::constantin(&field, settings)
        .into_iter()
        .filter(|c| !c.items.is_empty() && c.id != "p_min_surface" && c.id != "p_max_bed_crest")
        .collect()
}
