//! Incident and reflected waves from two elevation gauges (Goda & Suzuki 1976), for regular
//! waves: each gauge's complex amplitude at the wave frequency comes from a least-squares fit
//! of `eta(t) = m + Re(Z e^{-i omega t}) + Re(Z2 e^{-2 i omega t})` over a common window (so a
//! window of any length and uneven sampling are fine, and the second harmonic of a nonlinear
//! wave does not leak into the first), and the two amplitudes are split into the wave going
//! +x, `a_I cos(k x - omega t + phi_I)`, and the one going -x, by
//! `Z(x) = I e^{ikx} + R e^{-ikx}` at the two gauges.
//!
//! The split is ill-conditioned when the gauges are a multiple of half a wavelength apart
//! (sin(k dx) = 0); Goda and Suzuki ask for 0.05 < dx / L < 0.45, which [`two_gauge`]
//! enforces modulo half a wavelength (for a regular wave only sin(k dx) matters).
//! [`harmonic_fit`] also serves the report's phase averages.

use crate::nan_json::{nan, nan_f64};
use serde::{Deserialize, Serialize};

/// A complex number (re, im), just what the split needs.
#[derive(Debug, Clone, Copy, PartialEq)]
struct C(f64, f64);

impl C {
    fn expi(a: f64) -> Self {
        C(a.cos(), a.sin())
    }
    fn mul(self, o: C) -> C {
        C(self.0 * o.0 - self.1 * o.1, self.0 * o.1 + self.1 * o.0)
    }
    fn sub(self, o: C) -> C {
        C(self.0 - o.0, self.1 - o.1)
    }
    fn abs(self) -> f64 {
        self.0.hypot(self.1)
    }
    fn div(self, o: C) -> C {
        let d = o.0 * o.0 + o.1 * o.1;
        C(
            (self.0 * o.0 + self.1 * o.1) / d,
            (self.1 * o.0 - self.0 * o.1) / d,
        )
    }
}

/// Solves the small dense system `a x = b` by Gaussian elimination with partial pivoting;
/// None when singular.
#[allow(clippy::needless_range_loop)]
fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let n = b.len();
    for c in 0..n {
        let piv = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[piv][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, piv);
        b.swap(c, piv);
        for r in c + 1..n {
            let f = a[r][c] / a[c][c];
            for k in c..n {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = vec![0.0; n];
    for r in (0..n).rev() {
        let s: f64 = (r + 1..n).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    Some(x)
}

/// Least-squares fit of `m + sum_j (A_j cos(j omega t) + B_j sin(j omega t))`, j = 1..=`n`, to
/// the samples with t in `window` (NaN skipped): `[m, A_1, B_1, A_2, B_2, ...]`. None with
/// fewer than max(8, 4n + 2) samples or less than one period.
pub fn harmonic_fit(
    t: &[f64],
    y: &[f64],
    omega: f64,
    window: [f64; 2],
    n: usize,
) -> Option<Vec<f64>> {
    let pts: Vec<(f64, f64)> = t
        .iter()
        .zip(y)
        .filter(|(t, e)| **t >= window[0] && **t <= window[1] && e.is_finite())
        .map(|(t, e)| (*t, *e))
        .collect();
    if pts.len() < (4 * n + 2).max(8) {
        return None;
    }
    let span = pts[pts.len() - 1].0 - pts[0].0;
    if span * omega < 2.0 * std::f64::consts::PI {
        return None;
    }
    let m = 2 * n + 1;
    let mut a = vec![vec![0.0; m]; m];
    let mut b = vec![0.0; m];
    let mut f = vec![0.0; m];
    for (t, e) in pts {
        f[0] = 1.0;
        for j in 1..=n {
            let w = j as f64 * omega * t;
            f[2 * j - 1] = w.cos();
            f[2 * j] = w.sin();
        }
        for i in 0..m {
            for k in 0..m {
                a[i][k] += f[i] * f[k];
            }
            b[i] += f[i] * e;
        }
    }
    solve(a, b)
}

/// [`harmonic_fit`] with two harmonics: `[m, A1, B1, A2, B2]`.
pub fn harmonics(t: &[f64], y: &[f64], omega: f64, window: [f64; 2]) -> Option<[f64; 5]> {
    harmonic_fit(t, y, omega, window, 2).map(|x| [x[0], x[1], x[2], x[3], x[4]])
}

/// A fitted series (`[m, A_1, B_1, ...]` of [`harmonic_fit`]) evaluated at phase `wt` =
/// omega t [rad].
pub fn eval_harmonics(c: &[f64], wt: f64) -> f64 {
    let mut v = c[0];
    for j in 1..=(c.len() - 1) / 2 {
        let w = j as f64 * wt;
        v += c[2 * j - 1] * w.cos() + c[2 * j] * w.sin();
    }
    v
}

/// The complex amplitude (A, B) of the first harmonic, `A cos(omega t) + B sin(omega t)`, by
/// least squares over the samples with t in `window` (NaN skipped), fitting the mean and the
/// second harmonic alongside (see [`harmonics`]).
pub fn first_harmonic(t: &[f64], eta: &[f64], omega: f64, window: [f64; 2]) -> Option<[f64; 2]> {
    harmonics(t, eta, omega, window).map(|x| [x[1], x[2]])
}

/// Incident and reflected amplitudes from two gauges.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Reflection {
    /// Gauge positions [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub x1: f64,
    /// Second gauge [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub x2: f64,
    /// Their distance over the wavelength [-].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub spacing_over_l: f64,
    /// Incident (+x) first-harmonic amplitude [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub incident: f64,
    /// Reflected (-x) amplitude [m].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub reflected: f64,
    /// Reflection coefficient a_R / a_I [-].
    #[serde(default = "nan", deserialize_with = "nan_f64")]
    pub kr: f64,
}

/// Two gauges too near a multiple of half a wavelength apart for the two-gauge method.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("gauges at x = {x1} and {x2} m are {ratio:.3} wavelengths apart: the two-gauge method needs 0.05 to 0.45 (modulo half a wavelength)")]
pub struct GaugeSpacing {
    /// The first gauge [m].
    pub x1: f64,
    /// The second gauge [m].
    pub x2: f64,
    /// Their distance in wavelengths.
    pub ratio: f64,
}

/// Goda & Suzuki's two-gauge split of first-harmonic amplitudes `z1` at `x1` and `z2` at `x2`
/// (each (A, B) of `A cos(omega t) + B sin(omega t)`) for wavenumber `k`. Err when the gauges'
/// distance is outside 0.05 to 0.45 wavelengths (modulo half a wavelength).
pub fn two_gauge(
    x1: f64,
    z1: [f64; 2],
    x2: f64,
    z2: [f64; 2],
    k: f64,
) -> Result<Reflection, GaugeSpacing> {
    let l = 2.0 * std::f64::consts::PI / k;
    let ratio = (x2 - x1).abs() / l;
    let r = ratio % 0.5;
    if !(0.05..=0.45).contains(&r) {
        return Err(GaugeSpacing { x1, x2, ratio });
    }
    let (z1, z2) = (C(z1[0], z1[1]), C(z2[0], z2[1]));
    let (e1, e2) = (C::expi(k * x1), C::expi(k * x2));
    let det = C::expi(k * (x1 - x2)).sub(C::expi(-k * (x1 - x2)));
    let inc = z1.div(e2).sub(z2.div(e1)).div(det);
    let refl = z2.mul(e1).sub(z1.mul(e2)).div(det);
    Ok(Reflection {
        x1,
        x2,
        spacing_over_l: ratio,
        incident: inc.abs(),
        reflected: refl.abs(),
        kr: refl.abs() / inc.abs(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn two_gauges_split_an_incident_and_a_reflected_wave() {
        // a_I = 0.1 m going +x, a_R = 0.03 m going -x (Kr = 0.3), with a second harmonic
        // bound to the incident wave and a mean set-down; gauges 0.8 m apart, sampled every
        // 0.1 s over 9.3 periods (not a whole number): Kr within 0.02, a_I within 2 %.
        let (t_p, k) = (1.31, 2.27);
        let omega = 2.0 * PI / t_p;
        let eta = |x: f64, t: f64| {
            -0.002
                + 0.1 * (k * x - omega * t + 0.4).cos()
                + 0.03 * (k * x + omega * t + 1.1).cos()
                + 0.012 * (2.0 * (k * x - omega * t + 0.4)).cos()
        };
        let times: Vec<f64> = (0..=122).map(|i| 3.0 + 0.1 * i as f64).collect();
        let (x1, x2) = (4.0, 4.8);
        let s1: Vec<f64> = times.iter().map(|&t| eta(x1, t)).collect();
        let s2: Vec<f64> = times.iter().map(|&t| eta(x2, t)).collect();
        let w = [3.0, 15.2];
        let z1 = first_harmonic(&times, &s1, omega, w).unwrap();
        let z2 = first_harmonic(&times, &s2, omega, w).unwrap();
        let r = two_gauge(x1, z1, x2, z2, k).unwrap();
        assert!((r.kr - 0.3).abs() < 0.02, "Kr {}", r.kr);
        assert!((r.incident - 0.1).abs() < 0.002, "a_I {}", r.incident);
        // the order of the gauges does not matter
        let q = two_gauge(x2, z2, x1, z1, k).unwrap();
        assert!((q.kr - r.kr).abs() < 1e-9);
        // a purely progressive wave has no reflection
        let s1: Vec<f64> = times
            .iter()
            .map(|&t| 0.1 * (k * x1 - omega * t).cos())
            .collect();
        let s2: Vec<f64> = times
            .iter()
            .map(|&t| 0.1 * (k * x2 - omega * t).cos())
            .collect();
        let r = two_gauge(
            x1,
            first_harmonic(&times, &s1, omega, w).unwrap(),
            x2,
            first_harmonic(&times, &s2, omega, w).unwrap(),
            k,
        )
        .unwrap();
        assert!(r.kr < 1e-6, "Kr {}", r.kr);
    }

    #[test]
    fn harmonic_fit_recovers_a_steep_periodic_series() {
        // mean 0.01, three harmonics, sampled every T/13 over 4.3 periods: every coefficient
        // within 1e-12, and the evaluation at any phase matches
        let omega = 2.0 * PI / 1.31;
        let f = |wt: f64| {
            0.01 + 0.1 * wt.cos() - 0.02 * wt.sin()
                + 0.012 * (2.0 * wt).cos()
                + 0.002 * (3.0 * wt).sin()
        };
        let t: Vec<f64> = (0..56).map(|i| 0.3 + i as f64 * 1.31 / 13.0).collect();
        let y: Vec<f64> = t.iter().map(|t| f(omega * t)).collect();
        let c = harmonic_fit(&t, &y, omega, [0.0, 100.0], 4).unwrap();
        let want = [0.01, 0.1, -0.02, 0.012, 0.0, 0.0, 0.002, 0.0, 0.0];
        for (a, b) in c.iter().zip(want) {
            assert!((a - b).abs() < 1e-12, "{c:?}");
        }
        for wt in [0.0, 1.0, 2.5, 4.0] {
            assert!((eval_harmonics(&c, wt) - f(wt)).abs() < 1e-12);
        }
        // two harmonics cannot hold the third: harmonics() leaves it out
        let c2 = harmonics(&t, &y, omega, [0.0, 100.0]).unwrap();
        assert!((c2[1] - 0.1).abs() < 1e-3);
        // too few samples for four harmonics
        assert!(harmonic_fit(&t[..12], &y[..12], omega, [0.0, 100.0], 4).is_none());
    }

    #[test]
    fn gauges_half_a_wavelength_apart_are_refused() {
        let k = 2.0 * PI / 2.0;
        assert!(two_gauge(0.0, [1.0, 0.0], 1.0, [1.0, 0.0], k).is_err());
        assert!(two_gauge(0.0, [1.0, 0.0], 2.05, [1.0, 0.0], k).is_err());
        assert!(two_gauge(0.0, [1.0, 0.0], 1.06, [1.0, 0.0], k).is_err());
        assert!(two_gauge(0.0, [1.0, 0.0], 1.2, [1.0, 0.0], k).is_ok());
        assert!(first_harmonic(&[0.0, 0.1], &[0.0, 0.1], 1.0, [0.0, 1.0]).is_none());
    }
}
