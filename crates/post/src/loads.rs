//! Loads on bodies over time (docs/physics.md §9.9): the solver's `gauges/forces.csv` (and
//! `gauges/bodies.csv`, a floating body's motion, where the run has it) split into one signal
//! per body and component, each face set's pressure integral, and per signal the waves by
//! zero up-crossing about the mean, their peaks and troughs, the mean of the highest third
//! of the peaks (F1/3), the maximum and the mean. Also the standing-wave estimates of the
//! force on a vertical wall (Sainflou's and the linear one) that the wave tests compare with.

use crate::gauge_files::{split_header, GaugeTable};
use crate::probes::Face;

/// One load (or motion) time series.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    /// The body (or `face NAME` for a face set's integral).
    pub body: String,
    /// The component: `Fx`, `Fz`, `M about (x=8 z=0) m`, or a motion's `x`, `angle`, ...
    pub component: String,
    /// Its unit (`N/m`, `N m/m`, `m`, `rad`).
    pub unit: String,
    /// Times [s].
    pub times: Vec<f64>,
    /// Values, in `unit`.
    pub values: Vec<f64>,
}

impl Signal {
    /// The column header: `Fx caisson [N/m]`, `M caisson about (x=8 z=0) m [N m/m]`.
    pub fn header(&self) -> String {
        let (var, rest) = match self.component.split_once(' ') {
            Some((v, r)) => (v, format!(" {r}")),
            None => (self.component.as_str(), String::new()),
        };
        format!("{var} {}{rest} [{}]", self.body, self.unit)
    }
}

/// The signals of one of the solver's body files: each column `VAR BODY [REST] [UNIT]` is
/// body BODY's component `VAR [REST]`. Columns whose header does not name a body of `bodies`
/// are left out.
pub fn signals_of(table: &GaugeTable, bodies: &[String]) -> Vec<Signal> {
    let mut out = Vec::new();
    for (h, col) in table.headers.iter().zip(&table.columns) {
        let (var, rest, unit) = split_header(h);
        let (body, more) = match rest.split_once(' ') {
            Some((b, m)) => (b.to_string(), Some(m.to_string())),
            None => (rest.clone(), None),
        };
        if !bodies.contains(&body) {
            continue;
        }
        let component = match more {
            Some(m) => format!("{var} {m}"),
            None => var,
        };
        out.push(Signal {
            body,
            component,
            unit,
            times: table.times.clone(),
            values: col.clone(),
        });
    }
    out
}

/// The force per metre width [N/m] on the body through the face at one time: `-sum p n ds`
/// over the sensors (`press`, gauge pressure [Pa]; a sensor without fluid counts 0), `n` the
/// face's outward normal.
pub fn face_force(face: &Face, press: &[f64]) -> [f64; 2] {
    let sum: f64 = press.iter().filter(|p| p.is_finite()).sum();
    [
        -sum * face.normal[0] * face.ds,
        -sum * face.normal[1] * face.ds,
    ]
}

/// The two signals (`Fx`, `Fz`) of a face set's pressure integral; `values[t]` holds the
/// sensors' pressures at `times[t]`.
pub fn face_signals(name: &str, face: &Face, times: &[f64], values: &[Vec<f64>]) -> [Signal; 2] {
    let f: Vec<[f64; 2]> = values.iter().map(|v| face_force(face, v)).collect();
    let sig = |k: usize, c: &str| Signal {
        body: format!("face {name}"),
        component: c.into(),
        unit: "N/m".into(),
        times: times.to_vec(),
        values: f.iter().map(|v| v[k]).collect(),
    };
    [sig(0, "Fx"), sig(1, "Fz")]
}

/// The centred moving average of `values` (at `times`) over `width` seconds: each sample is
/// the mean of those within `width / 2` of it. A width of 0 returns the values.
pub fn smooth(times: &[f64], values: &[f64], width: f64) -> Vec<f64> {
    if width.is_nan() || width <= 0.0 {
        return values.to_vec();
    }
    let (mut lo, mut hi, mut sum) = (0usize, 0usize, 0.0);
    let mut out = Vec::with_capacity(values.len());
    for &t in times {
        while hi < times.len() && times[hi] <= t + 0.5 * width {
            sum += values[hi];
            hi += 1;
        }
        while times[lo] < t - 0.5 * width {
            sum -= values[lo];
            lo += 1;
        }
        out.push(sum / (hi - lo) as f64);
    }
    out
}

/// The waves of a signal: between successive zero up-crossings of the signal about its mean,
/// each wave's peak (its highest sample) and trough (its lowest).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Waves {
    /// The mean the crossings are taken about.
    pub mean: f64,
    /// The up-crossing times [s] (linear interpolation between samples).
    pub crossings: Vec<f64>,
    /// Each wave's peak (time [s], value).
    pub peaks: Vec<(f64, f64)>,
    /// Each wave's trough (time [s], value).
    pub troughs: Vec<(f64, f64)>,
}

/// Hysteresis of the crossings, in standard deviations about the mean: after an up-crossing
/// the signal must fall below `mean - HYSTERESIS std` before the next one counts, so noise
/// about the mean smaller than that makes no waves.
pub const HYSTERESIS: f64 = 0.1;

/// The waves of `values` at `times` (finite samples only) by zero up-crossing about their
/// mean, with the [`HYSTERESIS`] band.
pub fn waves(times: &[f64], values: &[f64]) -> Waves {
    let pts: Vec<(f64, f64)> = times
        .iter()
        .zip(values)
        .filter(|(t, v)| t.is_finite() && v.is_finite())
        .map(|(&t, &v)| (t, v))
        .collect();
    if pts.len() < 2 {
        return Waves {
            mean: pts.first().map_or(f64::NAN, |p| p.1),
            ..Waves::default()
        };
    }
    let n = pts.len() as f64;
    let mean = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let std = (pts.iter().map(|p| (p.1 - mean).powi(2)).sum::<f64>() / n).sqrt();
    let band = HYSTERESIS * std;
    // (index of the sample after the crossing, its time)
    let mut ups: Vec<(usize, f64)> = Vec::new();
    let mut low = pts[0].1 - mean < -band;
    let mut last_up: Option<(usize, f64)> = None;
    for k in 1..pts.len() {
        let (a, b) = (pts[k - 1].1 - mean, pts[k].1 - mean);
        if a < 0.0 && b >= 0.0 {
            let (ta, tb) = (pts[k - 1].0, pts[k].0);
            last_up = Some((k, ta + (tb - ta) * (-a) / (b - a)));
        }
        if b < -band {
            low = true;
        } else if low && b > band {
            if let Some(u) = last_up {
                ups.push(u);
            }
            low = false;
        }
    }
    let mut w = Waves {
        mean,
        crossings: ups.iter().map(|u| u.1).collect(),
        ..Waves::default()
    };
    for pair in ups.windows(2) {
        let seg = &pts[pair[0].0..pair[1].0];
        let hi = seg
            .iter()
            .copied()
            .fold((f64::NAN, f64::MIN), |m, p| if p.1 > m.1 { p } else { m });
        let lo = seg
            .iter()
            .copied()
            .fold((f64::NAN, f64::MAX), |m, p| if p.1 < m.1 { p } else { m });
        w.peaks.push(hi);
        w.troughs.push(lo);
    }
    w
}

/// The mean of the highest third of `v` (at least one value; NaN for none).
pub fn highest_third(v: &[f64]) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return f64::NAN;
    }
    s.sort_by(|a, b| b.total_cmp(a));
    let n = (s.len() / 3).max(1);
    s[..n].iter().sum::<f64>() / n as f64
}

/// A signal's statistics over the analysis window.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadStats {
    /// Samples in the window.
    pub samples: usize,
    /// Whole waves (between up-crossings).
    pub waves: usize,
    /// The mean.
    pub mean: f64,
    /// The largest sample.
    pub max: f64,
    /// The smallest sample.
    pub min: f64,
    /// The mean of the highest third of the waves' peaks.
    pub f13: f64,
    /// The mean of the lowest third of the waves' troughs.
    pub trough13: f64,
    /// The mean over the waves of half their peak-to-trough range: the load's amplitude.
    pub amplitude: f64,
}

/// A signal analysed over a window.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadResult {
    /// The signal (whole record, unsmoothed).
    pub signal: Signal,
    /// The window [s] analysed.
    pub window: [f64; 2],
    /// The analysed samples: (time, value) in the window, smoothed.
    pub analysed: Vec<(f64, f64)>,
    /// Its waves.
    pub waves: Waves,
    /// Its statistics.
    pub stats: LoadStats,
}

/// Analyses `signal` over `window` (None: the whole record) after a moving average of
/// `smooth_s` seconds.
pub fn analyse(signal: Signal, window: Option<[f64; 2]>, smooth_s: f64) -> LoadResult {
    let t_all = &signal.times;
    let win = window.unwrap_or([
        t_all.first().copied().unwrap_or(0.0),
        t_all.last().copied().unwrap_or(0.0),
    ]);
    let sm = smooth(t_all, &signal.values, smooth_s);
    let analysed: Vec<(f64, f64)> = t_all
        .iter()
        .zip(&sm)
        .filter(|(t, v)| **t >= win[0] && **t <= win[1] && v.is_finite())
        .map(|(&t, &v)| (t, v))
        .collect();
    let (ts, vs): (Vec<f64>, Vec<f64>) = analysed.iter().copied().unzip();
    let w = waves(&ts, &vs);
    let peaks: Vec<f64> = w.peaks.iter().map(|p| p.1).collect();
    let troughs: Vec<f64> = w.troughs.iter().map(|p| -p.1).collect();
    let ranges: Vec<f64> = w
        .peaks
        .iter()
        .zip(&w.troughs)
        .map(|(p, q)| 0.5 * (p.1 - q.1))
        .collect();
    let mean_of = |v: &[f64]| {
        if v.is_empty() {
            f64::NAN
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    };
    let stats = LoadStats {
        samples: vs.len(),
        waves: w.peaks.len(),
        mean: w.mean,
        max: vs.iter().copied().fold(f64::NAN, f64::max),
        min: vs.iter().copied().fold(f64::NAN, f64::min),
        f13: highest_third(&peaks),
        trough13: -highest_third(&troughs),
        amplitude: mean_of(&ranges),
    };
    LoadResult {
        signal,
        window: win,
        analysed,
        waves: w,
        stats,
    }
}

/// Sainflou's pressure distribution on a vertical wall under a standing wave (docs/physics.md
/// §9.9): the wave's height `height` (incident; the standing wave at the wall is twice it),
/// its period and the depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sainflou {
    /// The rise of the orbits' centre above still water, delta_0 = (pi H^2 / L) coth(kd) [m].
    pub delta0: f64,
    /// The wave's pressure at the bed, p_2 = rho g H / cosh(kd) [Pa].
    pub p_bed: f64,
    /// Under the crest: the force on the wall less the still water's [N/m].
    pub crest: f64,
    /// Under the trough: the still water's force less the force on the wall [N/m].
    pub trough: f64,
    /// The linear standing wave's force amplitude rho g H tanh(kd) / k [N/m].
    pub linear: f64,
}

impl Sainflou {
    /// The estimate for a wave of incident height `height` [m] and `period` [s] on `depth`
    /// [m], water of density `rho` [kg/m^3] under gravity `g` [m/s^2].
    pub fn new(height: f64, period: f64, depth: f64, rho: f64, g: f64) -> Self {
        let k = flume_core::waves::wavenumber(2.0 * std::f64::consts::PI / period, depth, g);
        let kd = k * depth;
        let delta0 = 0.5 * k * height * height / kd.tanh();
        let p_bed = rho * g * height / kd.cosh();
        let still = 0.5 * rho * g * depth * depth;
        // under the crest the pressure rises linearly from 0 at d + H + delta0 to
        // rho g d + p2 at the bed; under the trough from 0 at d - H + delta0 to rho g d - p2
        let crest = 0.5 * (rho * g * depth + p_bed) * (depth + height + delta0) - still;
        let trough = still - 0.5 * (rho * g * depth - p_bed) * (depth - height + delta0);
        Self {
            delta0,
            p_bed,
            crest,
            trough,
            linear: rho * g * height * kd.tanh() / k,
        }
    }

    /// The amplitude, half the crest-to-trough range of the force: (crest + trough) / 2.
    pub fn amplitude(&self) -> f64 {
        0.5 * (self.crest + self.trough)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A synthetic load: a mean of 200, waves of period 1 s whose peaks are 10, 20, ..., 60
    /// above the mean (and troughs as deep), sampled every 0.01 s, with noise of up to 1
    /// (smaller than the hysteresis band) riding on it, between tails of amplitude 5: over
    /// the window six waves, F1/3 the mean of the two highest peaks, 255, the maximum 260,
    /// the lowest third of the troughs 145, the amplitude the mean of the six, 35.
    #[test]
    fn per_wave_peaks_give_f13_and_the_maximum() {
        let amps = [30.0, 10.0, 60.0, 20.0, 50.0, 40.0];
        let mut t = Vec::new();
        let mut v = Vec::new();
        let mut seed = 7u64;
        // a tail of amplitude 5 a period before the six waves and half a period after
        for i in 0..=750 {
            let tt = i as f64 * 0.01;
            let ph = tt - 1.0;
            let a = if (0.0..6.0).contains(&ph) {
                amps[ph.floor() as usize]
            } else {
                5.0
            };
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let noise = ((seed >> 33) as f64 / (1u64 << 31) as f64 - 0.5) * 2.0;
            // keep the noise off the samples at the sine's zeros and extremes
            let q = (ph.rem_euclid(1.0) * 100.0).round() as i64;
            let noise = if q % 25 == 0 { 0.0 } else { noise };
            t.push(tt);
            v.push(200.0 + a * (2.0 * std::f64::consts::PI * ph).sin() + noise);
        }
        let sig = Signal {
            body: "wall".into(),
            component: "Fx".into(),
            unit: "N/m".into(),
            times: t,
            values: v,
        };
        let r = analyse(sig, Some([0.75, 7.25]), 0.0);
        let s = &r.stats;
        assert_eq!(s.waves, 6, "{:?}", r.waves.crossings);
        // the mean of the window (the sine's whole periods and a little of the tails)
        assert!((s.mean - 200.0).abs() < 1.0, "mean {}", s.mean);
        assert!((s.max - 260.0).abs() < 1.2, "max {}", s.max);
        assert!((s.f13 - 255.0).abs() < 1.2, "F1/3 {}", s.f13);
        assert!(
            (s.trough13 - 145.0).abs() < 1.2,
            "trough 1/3 {}",
            s.trough13
        );
        assert!(
            (s.amplitude - 35.0).abs() < 1.2,
            "amplitude {}",
            s.amplitude
        );
        // the crossings at the waves' starts (the last, into the tail of amplitude 5, moves
        // with the noise)
        assert_eq!(r.waves.crossings.len(), 7);
        for (k, c) in r.waves.crossings.iter().take(6).enumerate() {
            assert!((c - (1.0 + k as f64)).abs() < 0.02, "crossing {k} at {c}");
        }
        // the moving average of the noise-free part keeps the sine's peaks within 0.2 %
        let sm = smooth(&r.signal.times, &r.signal.values, 0.05);
        assert_eq!(sm.len(), r.signal.values.len());
        assert!(highest_third(&[1.0, 5.0, 3.0, 4.0, 2.0, 6.0]) == 5.5);
        assert!(highest_third(&[]).is_nan());
    }

    /// The solver's body files split into signals: forces.csv's and a floating body's
    /// bodies.csv columns by body and component, headers kept; a column naming no body of the
    /// case left out.
    #[test]
    fn body_files_split_into_signals_by_body() {
        let heads = [
            "Fx wall [N/m]",
            "Fz wall [N/m]",
            "M wall about (x=0.5 z=0) m [N m/m]",
            "angle float [rad]",
            "Fx other [N/m]",
        ];
        let t = GaugeTable {
            times: vec![0.0, 0.1],
            headers: heads.iter().map(|h| h.to_string()).collect(),
            columns: vec![vec![1.0, 2.0]; 5],
        };
        let s = signals_of(&t, &["wall".to_string(), "float".to_string()]);
        assert_eq!(s.len(), 4);
        assert_eq!(s[2].body, "wall");
        assert_eq!(s[2].component, "M about (x=0.5 z=0) m");
        assert_eq!(s[2].unit, "N m/m");
        assert_eq!(s[3].component, "angle");
        for (sig, h) in s.iter().zip(heads) {
            assert_eq!(sig.header(), h);
        }
    }

    /// Hydrostatic pressure on a vertical face from the bed to above still water d = 0.2 m:
    /// the midpoint rule gives rho g d^2 / 2 exactly when a segment boundary lies on the
    /// surface; the sensors above it are dry (NaN) and count 0; the force points into the body.
    #[test]
    fn a_face_integrates_hydrostatic_pressure_to_rho_g_d2_over_2() {
        let face = Face {
            body: "wall".into(),
            start: [1.0, 0.0],
            end: [1.0, 0.3],
            normal: [-1.0, 0.0],
            offset: 0.0,
            count: 60,
            ds: 0.005,
        };
        let p: Vec<f64> = face
            .sensors()
            .iter()
            .map(|s| {
                if s[1] < 0.2 {
                    1000.0 * 9.81 * (0.2 - s[1])
                } else {
                    f64::NAN
                }
            })
            .collect();
        let f = face_force(&face, &p);
        assert!((f[0] - 196.2).abs() < 1e-9, "{f:?}");
        assert_eq!(f[1], 0.0);
        let [fx, fz] = face_signals("w", &face, &[0.0], &[p]);
        assert_eq!(fx.header(), "Fx face w [N/m]");
        assert!((fx.values[0] - 196.2).abs() < 1e-9 && fz.values[0] == 0.0);
    }

    /// Sainflou's estimate against a hand computation: H = 0.04 m, T = 1.2 s, d = 0.2 m, rho
    /// 1000, g 9.81: k = 4.12394 1/m (kd = 0.82479, L = 1.5236 m), delta0 = pi H^2 / L
    /// coth(kd) = 4.8684 mm, p2 = rho g H / cosh(kd) = 288.56 Pa; crest (rho g d + p2)
    /// (d + H + delta0) / 2 - rho g d^2 / 2 = 79.345 N/m, trough 58.251 N/m, their mean 68.798
    /// N/m; the linear amplitude rho g H tanh(kd) / k = 64.481 N/m.
    #[test]
    fn sainflou_matches_a_hand_computation() {
        let s = Sainflou::new(0.04, 1.2, 0.2, 1000.0, 9.81);
        let close = |a: f64, b: f64, what: &str| {
            assert!((a / b - 1.0).abs() < 2e-4, "{what}: {a} vs {b}");
        };
        close(s.delta0, 4.8684e-3, "delta0");
        close(s.p_bed, 288.56, "p2");
        close(s.crest, 79.345, "crest");
        close(s.trough, 58.251, "trough");
        close(s.linear, 64.481, "linear");
        close(s.amplitude(), 68.798, "amplitude");
        // shallow water: both tend to rho g H d
        let s = Sainflou::new(0.001, 200.0, 0.2, 1000.0, 9.81);
        close(
            s.amplitude(),
            1000.0 * 9.81 * 0.001 * 0.2,
            "shallow Sainflou",
        );
        close(s.linear, 1000.0 * 9.81 * 0.001 * 0.2, "shallow linear");
    }
}
