//! Constantin's exact qualitative results for a steady periodic irrotational wave
//! (docs/physics.md §9.7), checked one by one on sampled profiles, each with a measured figure
//! and a verdict:
//!
//! - a monotonic trend is measured as the fraction of consecutive samples in the right order,
//!   after thinning the samples to a spacing of at least `min_spacing` (2h by default: finer
//!   samples only measure the particles' noise), plus a least-squares slope with its standard
//!   error; it passes when the fraction is at least `min_fraction` and the slope has the right
//!   sign by more than two standard errors;
//! - `v = 0` on a line is measured as RMS(v) over the velocity scale (H/2) omega and passes
//!   below `v_tolerance`;
//! - the pressure's extrema are reported as where they occur.
//!
//! The same functions run on the exact stream-function wave (the report's sanity column),
//! where every check must pass.

use crate::nan_json::{nan, nan_f64, nan_vec};
use serde::{Deserialize, Serialize};

mod rules;
pub use rules::constantin;

/// A least-squares line with the standard error of its slope.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fit {
    /// Slope.
    pub slope: f64,
    /// Intercept.
    pub intercept: f64,
    /// Standard error of the slope, sqrt(SSR / (n - 2) / Sxx) (NaN with fewer than 3 points).
    pub slope_se: f64,
    /// Points used (finite y only).
    pub n: usize,
}

/// The pairs (x, y) with both finite, in order.
pub fn finite_pairs(x: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    x.iter()
        .zip(y)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect()
}

/// Least-squares line through (x, y), NaN y skipped. Slope and intercept are NaN with fewer
/// than two points (or all x equal), the slope's standard error with fewer than three.
pub fn fit_line(x: &[f64], y: &[f64]) -> Fit {
    let pts = finite_pairs(x, y);
    let n = pts.len();
    let nan = Fit {
        slope: f64::NAN,
        intercept: f64::NAN,
        slope_se: f64::NAN,
        n,
    };
    if n < 2 {
        return nan;
    }
    let nf = n as f64;
    let mx = pts.iter().map(|p| p.0).sum::<f64>() / nf;
    let my = pts.iter().map(|p| p.1).sum::<f64>() / nf;
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    if sxx == 0.0 {
        return nan;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let slope_se = if n > 2 {
        let ssr: f64 = pts
            .iter()
            .map(|p| (p.1 - intercept - slope * p.0).powi(2))
            .sum();
        (ssr / (nf - 2.0) / sxx).sqrt()
    } else {
        f64::NAN
    };
    Fit {
        slope,
        intercept,
        slope_se,
        n,
    }
}

/// The samples (x, y) with finite y, thinned so that consecutive kept samples are at least
/// `min_spacing` apart in x (greedy from the first; x monotonic in either direction).
pub fn thin(x: &[f64], y: &[f64], min_spacing: f64) -> (Vec<f64>, Vec<f64>) {
    let mut out: (Vec<f64>, Vec<f64>) = (vec![], vec![]);
    for (a, b) in x.iter().zip(y) {
        if !(a.is_finite() && b.is_finite()) {
            continue;
        }
        match out.0.last() {
            Some(last) if (a - last).abs() < min_spacing * (1.0 - 1e-9) => {}
            _ => {
                out.0.push(*a);
                out.1.push(*b);
            }
        }
    }
    out
}

/// A monotonic trend measured on thinned samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trend {
    /// Fraction of consecutive thinned samples in the expected order (NaN without a pair).
    pub fraction: f64,
    /// Pairs of consecutive thinned samples.
    pub pairs: usize,
    /// The line through the thinned samples.
    pub fit: Fit,
    /// The thinned samples (x, y).
    #[serde(skip)]
    pub samples: Vec<(f64, f64)>,
}

impl Trend {
    /// Whether the trend holds: fraction >= `min_fraction` and the slope of the expected sign
    /// by more than two standard errors (by its sign alone when there is no error estimate).
    pub fn holds(&self, increasing: bool, min_fraction: f64) -> bool {
        let s = if increasing {
            self.fit.slope
        } else {
            -self.fit.slope
        };
        let sig = if self.fit.slope_se.is_finite() {
            s > 2.0 * self.fit.slope_se
        } else {
            s > 0.0
        };
        self.fraction >= min_fraction && sig
    }
}

/// How well `y` increases (or decreases) with `x`: thinned to `min_spacing`, the fraction of
/// consecutive pairs in the expected order (strictly), and the fitted slope dy/dx.
pub fn trend(x: &[f64], y: &[f64], min_spacing: f64, increasing: bool) -> Trend {
    let (tx, ty) = thin(x, y, min_spacing);
    let mut good = 0usize;
    let pairs = tx.len().saturating_sub(1);
    for i in 0..pairs {
        // "in order" along increasing x
        let (dx, dy) = (tx[i + 1] - tx[i], ty[i + 1] - ty[i]);
        let rising = dy * dx.signum() > 0.0;
        let falling = dy * dx.signum() < 0.0;
        if (increasing && rising) || (!increasing && falling) {
            good += 1;
        }
    }
    Trend {
        fraction: if pairs == 0 {
            f64::NAN
        } else {
            good as f64 / pairs as f64
        },
        pairs,
        fit: fit_line(&tx, &ty),
        samples: tx.into_iter().zip(ty).collect(),
    }
}

/// Sign changes along a series (NaN and exact zeros skipped).
pub fn sign_changes(y: &[f64]) -> usize {
    let s: Vec<bool> = y
        .iter()
        .filter(|v| v.is_finite() && **v != 0.0)
        .map(|v| *v > 0.0)
        .collect();
    s.windows(2).filter(|w| w[0] != w[1]).count()
}

/// Root mean square of the finite values (NaN when there are none).
pub fn rms(v: &[f64]) -> f64 {
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.is_empty() {
        return f64::NAN;
    }
    (f.iter().map(|x| x * x).sum::<f64>() / f.len() as f64).sqrt()
}

/// The flow sampled along a profile or a bed line, one value a sample (written flat into the
/// line's record in report.json).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Flow {
    /// Horizontal velocity [m/s] (NaN: no fluid).
    #[serde(deserialize_with = "nan_vec")]
    pub u: Vec<f64>,
    /// Vertical velocity [m/s].
    #[serde(deserialize_with = "nan_vec")]
    pub v: Vec<f64>,
    /// Gauge pressure [Pa].
    #[serde(deserialize_with = "nan_vec")]
    pub p: Vec<f64>,
}

/// A vertical profile at `x`, z ascending, with the local surface height.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Profile {
    /// Label (`crest1`, `trough2`).
    pub label: String,
    /// x [m].
    #[serde(deserialize_with = "nan_f64")]
    pub x: f64,
    /// Heights above the bed [m], ascending.
    #[serde(deserialize_with = "nan_vec")]
    pub z: Vec<f64>,
    /// The flow at those heights (u NaN: no fluid).
    #[serde(flatten)]
    pub flow: Flow,
    /// Surface height above the bed here [m].
    #[serde(deserialize_with = "nan_f64")]
    pub surface: f64,
}

/// A line along the bed from a crest (first sample) to the next trough (last sample).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct BedLine {
    /// Label (`crest1-trough1`).
    pub label: String,
    /// Height of the line [m].
    #[serde(deserialize_with = "nan_f64")]
    pub z: f64,
    /// x [m], from the crest to the trough.
    #[serde(deserialize_with = "nan_vec")]
    pub x: Vec<f64>,
    /// The flow at those points.
    #[serde(flatten)]
    pub flow: Flow,
}

impl BedLine {
    /// Distance from the crest along the line [m].
    pub fn distance(&self) -> Vec<f64> {
        let x0 = self.x.first().copied().unwrap_or(0.0);
        self.x.iter().map(|x| (x - x0).abs()).collect()
    }
}

/// The profiles the checks run on.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Field {
    /// Profiles under crests.
    pub crests: Vec<Profile>,
    /// Profiles under troughs.
    pub troughs: Vec<Profile>,
    /// Bed lines from each crest to the next trough.
    pub beds: Vec<BedLine>,
}

/// Thresholds of the checks. Read back from a report, a missing threshold is NaN (the
/// thinning distance 0).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Settings {
    /// Thinning distance for the trends [m] (at least 2h).
    #[serde(default, deserialize_with = "nan_f64")]
    pub min_spacing: f64,
    /// Fraction of consecutive samples in order for a trend to hold.
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub min_fraction: f64,
    /// Velocity scale (H/2) omega [m/s].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub vel_scale: f64,
    /// RMS(v) / velocity scale below which v = 0 holds.
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub v_tolerance: f64,
    /// Pressure scale rho g H [Pa].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub p_scale: f64,
    /// |p extrapolated to the surface| / (rho g H) below which the surface minimum holds.
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub p_surface_tolerance: f64,
    /// The kernel's support 2h [m]: samples nearer the surface are not used to extrapolate
    /// the pressure to it.
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub support: f64,
}

/// One measured item of a check (one profile or bed line).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Item {
    /// Which profile or line.
    pub label: String,
    /// The measured figure (a fraction, a ratio, or a pressure) its `measure` names.
    #[serde(deserialize_with = "nan_f64")]
    pub value: f64,
    /// The fitted slope (trends), else NaN.
    #[serde(deserialize_with = "nan_f64")]
    pub slope: f64,
    /// Its standard error, else NaN.
    #[serde(deserialize_with = "nan_f64")]
    pub slope_se: f64,
    /// Free text: what else was measured (sign changes, where an extremum lies).
    pub detail: String,
    /// Whether the item passes.
    pub pass: bool,
}

/// NaN numbers, no text, not passed: what a reader takes for a key a report lacks.
impl Default for Item {
    fn default() -> Self {
        Self {
            label: String::new(),
            value: f64::NAN,
            slope: f64::NAN,
            slope_se: f64::NAN,
            detail: String::new(),
            pass: false,
        }
    }
}

/// One of Constantin's results, checked (read back from a report: without its figure's data).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Check {
    /// Short identifier (stable; used in file names and tests).
    pub id: String,
    /// The statement checked.
    pub statement: String,
    /// What `Item::value` measures and the rule for passing.
    pub measure: String,
    /// Per profile or line.
    pub items: Vec<Item>,
    /// All items pass (and there is at least one).
    pub pass: bool,
    /// Data for its figure: (label, points); the axes are `axes`.
    #[serde(skip)]
    pub curves: Vec<(String, Vec<(f64, f64)>)>,
    /// Axis labels (x, y) of its figure.
    #[serde(skip)]
    pub axes: (&'static str, &'static str),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_slope_and_its_standard_error_by_hand() {
        // x = 0..3, y = 0, 1, 1, 3: slope 0.9, intercept -0.1, SSR 0.7, se = sqrt(0.35 / 5)
        let f = fit_line(&[0.0, 1.0, 2.0, 3.0], &[0.0, 1.0, 1.0, 3.0]);
        assert!((f.slope - 0.9).abs() < 1e-12 && (f.intercept + 0.1).abs() < 1e-12);
        assert!(
            (f.slope_se - 0.07f64.sqrt()).abs() < 1e-12,
            "{}",
            f.slope_se
        );
        // an exact line has no error; NaN samples are skipped
        let f = fit_line(&[0.0, 1.0, 2.0, 3.0], &[1.0, 3.0, f64::NAN, 7.0]);
        assert!((f.slope - 2.0).abs() < 1e-12 && f.slope_se < 1e-12 && f.n == 3);
        assert!(fit_line(&[1.0], &[2.0]).slope.is_nan());
        assert!(fit_line(&[1.0, 2.0], &[2.0, 3.0]).slope_se.is_nan());
    }

    #[test]
    fn standard_error_matches_the_scatter_of_noisy_lines() {
        // y = 0.5 x + noise of sd 0.1 on 21 points: over 400 draws the slopes' spread and the
        // mean reported error agree within 15 %, and the slope lies within 2 se in >= 90 %.
        let mut seed = 12345u64;
        let mut gauss = || {
            let mut u = || {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((seed >> 11) as f64 + 0.5) / (1u64 << 53) as f64
            };
            let (a, b) = (u(), u());
            (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
        };
        let x: Vec<f64> = (0..21).map(|i| i as f64 * 0.1).collect();
        let (mut slopes, mut ses, mut inside) = (vec![], vec![], 0);
        for _ in 0..400 {
            let y: Vec<f64> = x.iter().map(|x| 0.5 * x + 0.1 * gauss()).collect();
            let f = fit_line(&x, &y);
            if (f.slope - 0.5).abs() < 2.0 * f.slope_se {
                inside += 1;
            }
            slopes.push(f.slope);
            ses.push(f.slope_se);
        }
        let m = slopes.iter().sum::<f64>() / 400.0;
        let sd = (slopes.iter().map(|s| (s - m).powi(2)).sum::<f64>() / 399.0).sqrt();
        let se = ses.iter().sum::<f64>() / 400.0;
        assert!((sd / se - 1.0).abs() < 0.15, "spread {sd} vs se {se}");
        assert!(inside >= 360, "{inside} of 400 within 2 se");
    }

    #[test]
    fn monotonic_and_non_monotonic_series() {
        let x: Vec<f64> = (0..=40).map(|i| i as f64 * 0.01).collect();
        // increasing with small noise below the thinning distance: perfect after thinning
        let y: Vec<f64> = x
            .iter()
            .enumerate()
            .map(|(i, x)| x + if i % 2 == 0 { 0.006 } else { -0.006 })
            .collect();
        let raw = trend(&x, &y, 0.0, true);
        assert!((raw.fraction - 0.5).abs() < 0.05, "raw {}", raw.fraction);
        let t = trend(&x, &y, 0.05, true);
        assert_eq!(t.pairs, 8);
        assert_eq!(t.fraction, 1.0);
        assert!(t.holds(true, 0.9) && !t.holds(false, 0.0));
        // a hump: up then down, 4 of 8 pairs rising
        let y: Vec<f64> = x.iter().map(|x| -(x - 0.2).powi(2)).collect();
        let t = trend(&x, &y, 0.05, true);
        assert_eq!(t.fraction, 0.5);
        assert!(!t.holds(true, 0.9));
        // a decreasing series with x running backwards is an increasing one in x
        let xr: Vec<f64> = x.iter().rev().copied().collect();
        let t = trend(&xr, &x.iter().map(|v| -v).collect::<Vec<_>>(), 0.05, false);
        assert_eq!(t.fraction, 0.0);
        // NaN samples are skipped, and too few leave NaN
        assert!(trend(&[0.0, 1.0], &[1.0, f64::NAN], 0.1, true)
            .fraction
            .is_nan());
        assert_eq!(sign_changes(&[1.0, 0.5, f64::NAN, -0.2, -0.3, 0.1]), 2);
        assert!((rms(&[3.0, f64::NAN, -4.0]) - 12.5f64.sqrt()).abs() < 1e-12);
    }
}
