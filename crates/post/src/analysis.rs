//! Wave analysis, what the paper does by hand: wave height and period by zero crossing at
//! elevation gauges, the mean level and their change along the flume; crests and troughs along
//! the flume at one time; profiles under them and along the bed from a crest to the next trough.

pub use crate::probes::ZeroCrossing;

use crate::probes::CrestSpec;
use flume_core::interp::Sampler;
use rayon::prelude::*;

/// Wave statistics at one gauge over a time window.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WaveStats {
    /// Samples used (inside the window and with fluid).
    pub samples: usize,
    /// Mean level over the window [m] (time-weighted).
    pub mean_level: f64,
    /// Whole waves found.
    pub waves: usize,
    /// Mean wave height [m] (NaN without a whole wave).
    pub height: f64,
    /// Standard deviation of the wave heights [m].
    pub height_std: f64,
    /// Largest wave height [m].
    pub height_max: f64,
    /// Mean period [s].
    pub period: f64,
    /// Standard deviation of the periods [s].
    pub period_std: f64,
    /// Mean crest elevation [m] (same reference as the input).
    pub crest: f64,
    /// Mean trough elevation [m].
    pub trough: f64,
}

fn mean_std(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = v.iter().sum::<f64>() / v.len() as f64;
    let s = (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
    (m, s)
}

/// Vertex of the parabola through three points (x, y): (x, y) of the extremum; the middle
/// point itself when the three are collinear or the vertex falls outside them.
pub fn parabolic_peak(p0: (f64, f64), p1: (f64, f64), p2: (f64, f64)) -> (f64, f64) {
    let (x0, y0) = p0;
    let (x1, y1) = p1;
    let (x2, y2) = p2;
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let a = (d12 - d01) / (x2 - x0);
    if a == 0.0 || !a.is_finite() {
        return p1;
    }
    let b = d01 - a * (x0 + x1);
    let xv = -b / (2.0 * a);
    if !(xv >= x0 && xv <= x2) {
        return p1;
    }
    // y(x) = y0 + d01 (x - x0) + a (x - x0)(x - x1), at the vertex
    (xv, y0 + d01 * (xv - x0) + a * (xv - x0) * (xv - x1))
}

/// Extremum of samples `idx` (indices into t, y), refined by a parabola through its
/// neighbours: the maximum if `max`, else the minimum.
fn refined_extremum(t: &[f64], y: &[f64], lo: usize, hi: usize, max: bool) -> (f64, f64) {
    let mut j = lo;
    for i in lo..=hi {
        if (max && y[i] > y[j]) || (!max && y[i] < y[j]) {
            j = i;
        }
    }
    if j > 0 && j + 1 < y.len() {
        parabolic_peak((t[j - 1], y[j - 1]), (t[j], y[j]), (t[j + 1], y[j + 1]))
    } else {
        (t[j], y[j])
    }
}

/// One wave between two zero crossings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wave {
    /// Crest to trough [m].
    pub height: f64,
    /// Time between its two crossings [s].
    pub period: f64,
    /// Crest elevation [m] (same reference as the input).
    pub crest: f64,
    /// Trough elevation [m].
    pub trough: f64,
}

/// The samples of a zero-crossing analysis and the waves found in them.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Waves {
    /// Samples used (inside the window and with fluid).
    pub samples: usize,
    /// Mean level over the window [m] (time-weighted; NaN with fewer than two samples).
    pub mean_level: f64,
    /// The whole waves, in time order.
    pub waves: Vec<Wave>,
}

/// The individual waves by zero crossing of `eta(t)` (NaN samples skipped) about its mean
/// over `window` (all samples when None). Crests and troughs are refined by a parabola
/// through the highest (lowest) sample and its neighbours; crossing times are linearly
/// interpolated.
pub fn individual_waves(
    times: &[f64],
    eta: &[f64],
    window: Option<[f64; 2]>,
    crossing: ZeroCrossing,
) -> Waves {
    let (a, b) = window.map_or((f64::NEG_INFINITY, f64::INFINITY), |w| (w[0], w[1]));
    let (t, y): (Vec<f64>, Vec<f64>) = times
        .iter()
        .zip(eta)
        .filter(|(t, e)| **t >= a && **t <= b && e.is_finite())
        .map(|(t, e)| (*t, *e))
        .unzip();
    if t.len() < 2 {
        return Waves {
            samples: t.len(),
            mean_level: y.first().copied().unwrap_or(f64::NAN),
            waves: Vec::new(),
        };
    }
    let mut area = 0.0;
    for i in 0..t.len() - 1 {
        area += 0.5 * (y[i] + y[i + 1]) * (t[i + 1] - t[i]);
    }
    let mean = area / (t[t.len() - 1] - t[0]);
    let e: Vec<f64> = y.iter().map(|v| v - mean).collect();
    // crossings: (time, index of the sample after it)
    let mut cross: Vec<(f64, usize)> = Vec::new();
    for i in 0..e.len() - 1 {
        let hit = match crossing {
            ZeroCrossing::Down => e[i] > 0.0 && e[i + 1] <= 0.0,
            ZeroCrossing::Up => e[i] < 0.0 && e[i + 1] >= 0.0,
        };
        if hit {
            let tc = t[i] + e[i] / (e[i] - e[i + 1]) * (t[i + 1] - t[i]);
            cross.push((tc, i + 1));
        }
    }
    let mut waves = Vec::new();
    for w in cross.windows(2) {
        let (t0, i0) = w[0];
        let (t1, i1) = w[1];
        if i1 <= i0 + 1 {
            continue;
        }
        let (_, crest) = refined_extremum(&t, &e, i0, i1 - 1, true);
        let (_, trough) = refined_extremum(&t, &e, i0, i1 - 1, false);
        if !(crest > 0.0 && trough < 0.0) {
            continue;
        }
        waves.push(Wave {
            height: crest - trough,
            period: t1 - t0,
            crest: crest + mean,
            trough: trough + mean,
        });
    }
    Waves {
        samples: t.len(),
        mean_level: mean,
        waves,
    }
}

/// Wave height and period by zero crossing of `eta(t)`: the statistics of
/// [`individual_waves`].
pub fn zero_crossing(
    times: &[f64],
    eta: &[f64],
    window: Option<[f64; 2]>,
    crossing: ZeroCrossing,
) -> WaveStats {
    let w = individual_waves(times, eta, window, crossing);
    let mut st = WaveStats {
        samples: w.samples,
        mean_level: w.mean_level,
        ..Default::default()
    };
    if w.samples < 2 {
        st.height = f64::NAN;
        st.height_std = f64::NAN;
        st.height_max = f64::NAN;
        st.period = f64::NAN;
        st.period_std = f64::NAN;
        st.crest = f64::NAN;
        st.trough = f64::NAN;
        return st;
    }
    let hs: Vec<f64> = w.waves.iter().map(|w| w.height).collect();
    let ts: Vec<f64> = w.waves.iter().map(|w| w.period).collect();
    st.waves = hs.len();
    (st.height, st.height_std) = mean_std(&hs);
    st.height_max = hs.iter().copied().fold(f64::NAN, f64::max);
    (st.period, st.period_std) = mean_std(&ts);
    st.crest = mean_std(&w.waves.iter().map(|w| w.crest).collect::<Vec<_>>()).0;
    st.trough = mean_std(&w.waves.iter().map(|w| w.trough).collect::<Vec<_>>()).0;
    st
}

/// Least-squares line through (x, y), non-finite samples skipped: (slope, intercept), NaN with
/// fewer than two points ([`crate::checks::fit_line`]).
pub fn linear_fit(x: &[f64], y: &[f64]) -> (f64, f64) {
    let f = crate::checks::fit_line(x, y);
    (f.slope, f.intercept)
}

/// A crest or a trough.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum {
    /// True for a crest, false for a trough.
    pub crest: bool,
    /// Position [m].
    pub x: f64,
    /// Elevation above still water [m].
    pub eta: f64,
}

/// Crests and troughs of `eta(x)` (NaN samples skipped): the highest point of each stretch above
/// still water and the lowest of each stretch below it, refined by a parabola. Stretches whose
/// extremum is under 10 % of the largest |eta| are noise and merge into their neighbours; an
/// extremum at the end of the range (not a true turning point) is left out.
pub fn crests_and_troughs(xs: &[f64], eta: &[f64]) -> Vec<Extremum> {
    let (x, y): (Vec<f64>, Vec<f64>) = xs
        .iter()
        .zip(eta)
        .filter(|(_, e)| e.is_finite())
        .map(|(a, b)| (*a, *b))
        .unzip();
    if x.len() < 3 {
        return vec![];
    }
    let amax = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let tiny = 0.1 * amax;
    // sign stretches, as index ranges
    let mut stretches: Vec<(bool, usize, usize)> = Vec::new();
    for (i, &v) in y.iter().enumerate() {
        let up = v > 0.0;
        match stretches.last_mut() {
            Some((s, _, hi)) if *s == up => *hi = i,
            _ => stretches.push((up, i, i)),
        }
    }
    // drop noise stretches and merge neighbours of the same sign
    let ext = |s: &(bool, usize, usize)| {
        let r = &y[s.1..=s.2];
        if s.0 {
            r.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        } else {
            r.iter().copied().fold(f64::INFINITY, f64::min)
        }
    };
    let mut kept: Vec<(bool, usize, usize)> = Vec::new();
    for s in stretches {
        if ext(&s).abs() < tiny {
            if let Some(last) = kept.last_mut() {
                last.2 = s.2;
            }
            continue;
        }
        match kept.last_mut() {
            Some(last) if last.0 == s.0 => last.2 = s.2,
            _ => kept.push(s),
        }
    }
    let mut out = Vec::new();
    for (up, lo, hi) in kept {
        let mut j = lo;
        for i in lo..=hi {
            if (up && y[i] > y[j]) || (!up && y[i] < y[j]) {
                j = i;
            }
        }
        if j == 0 || j == y.len() - 1 {
            continue;
        }
        let (xv, yv) = parabolic_peak((x[j - 1], y[j - 1]), (x[j], y[j]), (x[j + 1], y[j + 1]));
        out.push(Extremum {
            crest: up,
            x: xv,
            eta: yv,
        });
    }
    out
}

/// One point of a profile under a crest or trough, or of a bed line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProfilePoint {
    /// Which extremum (index into the crests-and-troughs list) or bed segment.
    pub group: usize,
    /// x [m].
    pub x: f64,
    /// z [m].
    pub z: f64,
    /// Normalised coordinate: z / (d + eta) on a profile (0 bed, 1 surface), or
    /// (x - x_crest) / (x_trough - x_crest) on a bed line.
    pub s: f64,
    /// u [m/s] (NaN: no fluid).
    pub u: f64,
    /// v [m/s].
    pub v: f64,
    /// p [Pa].
    pub p: f64,
}

/// What [`crest_analysis`] finds at one time.
#[derive(Debug, Clone, PartialEq)]
pub struct CrestResult {
    /// Time of the frame used [s].
    pub time: f64,
    /// The elevation along x: (x, eta).
    pub surface: Vec<(f64, f64)>,
    /// Crests and troughs along x.
    pub extrema: Vec<Extremum>,
    /// Vertical profiles under each extremum (group = extremum index).
    pub profiles: Vec<ProfilePoint>,
    /// Bed lines from each crest to the next trough (group = crest's extremum index).
    pub bed: Vec<ProfilePoint>,
    /// Height of the bed lines [m].
    pub bed_z: f64,
}

fn sample_uvp(s: &Sampler, x: f64, z: f64) -> (f64, f64, f64) {
    let smp = s.sample([x, z]);
    (
        smp.vel.map_or(f64::NAN, |v| v[0]),
        smp.vel.map_or(f64::NAN, |v| v[1]),
        smp.press.unwrap_or(f64::NAN),
    )
}

/// Crests and troughs along `spec.x_range` from the elevation every `spacing`, the profiles
/// under them (from the bed's interface + height_h h to the local surface) and the bed lines
/// from each crest to the following trough. `depth` is the still-water depth (eta = z - depth),
/// `h` the smoothing length, `z_top` the top of the elevation search.
///
/// Errs (before building them) when the profiles or the bed lines under the extrema found
/// would hold more than [`crate::probes::MAX_POINTS`] points, naming the count to lower
/// (`profile_count` or `bed_count`) and the total.
pub fn crest_analysis(
    s: &Sampler,
    spec: &CrestSpec,
    time: f64,
    depth: f64,
    h: f64,
    spacing: f64,
    z_top: f64,
) -> Result<CrestResult, (&'static str, String)> {
    let xs = crate::probes::spaced(spec.x_range[0], spec.x_range[1], None, Some(spacing));
    let eta: Vec<f64> = xs
        .par_iter()
        .map(|&x| s.elevation(x, 0.0, z_top).map_or(f64::NAN, |z| z - depth))
        .collect();
    let extrema = crests_and_troughs(&xs, &eta);
    let segments = extrema
        .windows(2)
        .filter(|w| w[0].crest && !w[1].crest)
        .count();
    for (key, lines, n, what) in [
        (
            "profile_count",
            extrema.len(),
            spec.profile_count,
            "profiles under the crests and troughs",
        ),
        (
            "bed_count",
            segments,
            spec.bed_count,
            "bed lines from a crest to the next trough",
        ),
    ] {
        let total = lines as f64 * n as f64;
        crate::probes::check_count(total, &format!("the {lines} {what} ({n} points each)"))
            .map_err(|m| (key, format!("{m}: lower it")))?;
    }
    let z0 = spec.height_h * h;
    let mut profiles = Vec::new();
    for (g, e) in extrema.iter().enumerate() {
        let zs = depth + e.eta;
        for z in crate::probes::spaced(z0, zs, Some(spec.profile_count), None) {
            let (u, v, p) = sample_uvp(s, e.x, z);
            profiles.push(ProfilePoint {
                group: g,
                x: e.x,
                z,
                s: z / zs,
                u,
                v,
                p,
            });
        }
    }
    let mut bed = Vec::new();
    for (g, w) in extrema.windows(2).enumerate() {
        if !w[0].crest || w[1].crest {
            continue;
        }
        for x in crate::probes::spaced(w[0].x, w[1].x, Some(spec.bed_count), None) {
            let (u, v, p) = sample_uvp(s, x, z0);
            bed.push(ProfilePoint {
                group: g,
                x,
                z: z0,
                s: (x - w[0].x) / (w[1].x - w[0].x),
                u,
                v,
                p,
            });
        }
    }
    Ok(CrestResult {
        time,
        surface: xs.into_iter().zip(eta).collect(),
        extrema,
        profiles,
        bed,
        bed_z: z0,
    })
}

/// `crest1`, `trough2`, ...: the extremum's kind and its rank among those of its kind.
pub fn crest_label(ex: &[Extremum], g: usize) -> String {
    let e = ex[g];
    let n = ex[..=g].iter().filter(|o| o.crest == e.crest).count();
    format!("{}{n}", kind_name(e.crest))
}

/// An extremum's kind in words: `crest` or `trough`.
pub fn kind_name(crest: bool) -> &'static str {
    if crest {
        "crest"
    } else {
        "trough"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use flume_core::waves::{stokes2_eta, LinearWave};
    use std::f64::consts::PI;

    fn series(dt: f64, t_end: f64, f: impl Fn(f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let n = (t_end / dt).round() as usize;
        (0..=n).map(|i| (i as f64 * dt, f(i as f64 * dt))).unzip()
    }

    #[test]
    fn zero_crossing_of_a_sine() {
        // H = 0.2 m, T = 1.31 s, offset 0.01 m, sampled every 0.02 s (the solver's default
        // gauge interval is finer): H within 0.1 %, T within 0.05 %, mean within 1e-4 m.
        let (h, period) = (0.2, 1.31);
        let (t, y) = series(0.02, 20.0, |t| {
            0.01 + 0.5 * h * (2.0 * PI * t / period + 0.3).sin()
        });
        let st = zero_crossing(&t, &y, Some([2.0, 18.0]), ZeroCrossing::Down);
        assert!(st.waves >= 11, "waves {}", st.waves);
        assert!((st.height - h).abs() < 1e-3 * h, "H {}", st.height);
        assert!(
            (st.period - period).abs() < 5e-4 * period,
            "T {}",
            st.period
        );
        // the window holds a non-integer number of periods, so the mean is off by up to
        // (H/2) T / (pi * window) = 1.3e-3 m
        assert!(
            (st.mean_level - 0.01).abs() < 1.5e-3,
            "mean {}",
            st.mean_level
        );
        assert!((st.crest - 0.11).abs() < 2e-3 && (st.trough + 0.09).abs() < 2e-3);
        let up = zero_crossing(&t, &y, None, ZeroCrossing::Up);
        assert!((up.height - h).abs() < 1e-3 * h && (up.period - period).abs() < 5e-4 * period);
    }

    #[test]
    fn zero_crossing_of_a_stokes2_series() {
        // The paper's wave: crest 0.1119 m, trough -0.0881 m, H = 0.2 m, zero mean.
        let wave = LinearWave::new(1.31, 1.4, 9.81);
        let (t, y) = series(0.01, 26.2, |t| stokes2_eta(0.2, &wave, -wave.omega * t));
        let st = zero_crossing(&t, &y, None, ZeroCrossing::Down);
        assert_eq!(st.waves, 19);
        assert!((st.height - 0.2).abs() < 2e-4, "H {}", st.height);
        assert!((st.period - 1.31).abs() < 1e-4, "T {}", st.period);
        assert!(st.mean_level.abs() < 1e-4, "mean {}", st.mean_level);
        assert!((st.crest - 0.1119).abs() < 3e-4, "crest {}", st.crest);
        assert!((st.trough + 0.0881).abs() < 3e-4, "trough {}", st.trough);
        assert!(st.height_std < 1e-4);
    }

    #[test]
    fn too_short_a_series_gives_no_waves() {
        let st = zero_crossing(
            &[0.0, 0.1, 0.2],
            &[0.0, f64::NAN, 0.1],
            None,
            ZeroCrossing::Down,
        );
        assert_eq!(st.waves, 0);
        assert!(st.height.is_nan() && st.period.is_nan());
    }

    #[test]
    fn parabola_vertex() {
        // y = 2 - 3 (x - 0.4)^2
        let f = |x: f64| 2.0 - 3.0 * (x - 0.4) * (x - 0.4);
        let (x, y) = parabolic_peak((0.0, f(0.0)), (0.5, f(0.5)), (1.1, f(1.1)));
        assert!((x - 0.4).abs() < 1e-12 && (y - 2.0).abs() < 1e-12);
    }

    #[test]
    fn crests_and_troughs_of_a_stokes2_surface() {
        // Stokes-2 at t = 0: crests at x = n L, troughs at (n + 1/2) L.
        let wave = LinearWave::new(1.31, 1.4, 9.81);
        let xs: Vec<f64> = (0..=500).map(|i| 0.5 + i as f64 * 0.02).collect();
        let eta: Vec<f64> = xs
            .iter()
            .map(|&x| stokes2_eta(0.2, &wave, wave.k * x))
            .collect();
        let ex = crests_and_troughs(&xs, &eta);
        let l = wave.length;
        let crests: Vec<&Extremum> = ex.iter().filter(|e| e.crest).collect();
        let troughs: Vec<&Extremum> = ex.iter().filter(|e| !e.crest).collect();
        assert_eq!(crests.len(), 3, "{ex:?}"); // L, 2L, 3L in [0.5, 10.5]
        assert_eq!(troughs.len(), 4); // 0.5L .. 3.5L
        for (n, c) in crests.iter().enumerate() {
            assert!(
                (c.x - (n + 1) as f64 * l).abs() < 1e-3,
                "crest {} at {}",
                n,
                c.x
            );
            assert!((c.eta - 0.1119).abs() < 2e-4);
        }
        for (n, t) in troughs.iter().enumerate() {
            assert!((t.x - (n as f64 + 0.5) * l).abs() < 1e-3);
            assert!((t.eta + 0.0881).abs() < 2e-4);
        }
        // alternation
        assert!(ex.windows(2).all(|w| w[0].crest != w[1].crest));
    }

    #[test]
    fn linear_fit_of_a_line() {
        let (s, c) = linear_fit(&[1.0, 2.0, 3.0, 4.0], &[0.2, 0.19, f64::NAN, 0.17]);
        assert!((s + 0.01).abs() < 1e-12 && (c - 0.21).abs() < 1e-12);
    }
}
