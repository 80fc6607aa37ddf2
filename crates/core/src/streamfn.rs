//! The exact (fully nonlinear) steady periodic wave over a flat bed, by the Fourier
//! stream-function method (Rienecker & Fenton 1981; Fenton 1988).
//!
//! In a frame moving with the wave (X = x - c t, z up from the bed) the flow is steady with
//! stream function `psi(X, z) = -U z + sum_j B_j sinh(j k z) / cosh(j k d) cos(j k X)`, where
//! `u = dpsi/dz`, `w = -dpsi/dX`. The unknowns are the surface heights eta_m at M + 1 points
//! from crest (X = 0) to trough (X = L/2), the coefficients B_1..B_N, the mean speed U, the
//! flux Q, the Bernoulli constant R and k; the equations are the kinematic (psi = -Q) and
//! dynamic (Bernoulli) surface conditions at each point, the mean depth, the height and the
//! period with a mean-current criterion. Newton's method with a finite-difference Jacobian
//! solves them to about 1e-12, starting from linear theory.

use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// How the wave's period relates to its speed: which mean current is zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Current {
    /// Stokes' first definition: the Eulerian mean current is zero (c = U).
    Eulerian,
    /// Stokes' second definition: zero mass transport (no net flux, as in a closed flume).
    MassTransport,
}

/// Errors solving for the wave.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StreamError {
    /// Newton's method did not converge (the wave may be too high: past breaking).
    #[error("the stream-function solution did not converge (residual {0:e}); the wave may be beyond breaking")]
    NoConvergence(f64),
    /// Bad parameters.
    #[error("invalid wave parameters: {0}")]
    Invalid(String),
}

/// A solved steady wave.
#[derive(Debug, Clone)]
pub struct StreamWave {
    /// Still-water (mean) depth d [m].
    pub depth: f64,
    /// Wave height H [m].
    pub height: f64,
    /// Period T [s].
    pub period: f64,
    /// Gravity [m/s^2].
    pub g: f64,
    /// Wavenumber k [1/m].
    pub k: f64,
    /// Phase speed c = L / T [m/s].
    pub celerity: f64,
    /// Mean speed of the flow in the wave's frame U [m/s].
    pub mean_speed: f64,
    /// Volume flux in the wave's frame Q [m^2/s].
    pub flux: f64,
    /// Bernoulli constant R [m^2/s^2].
    pub bernoulli: f64,
    /// Coefficients B_j [m^2/s].
    pub coef: Vec<f64>,
    /// Surface heights above the bed at X_m = m L / (2M), crest to trough [m].
    pub eta_nodes: Vec<f64>,
    /// Final residual (max abs over the equations).
    pub residual: f64,
}

/// `sinh(j k z) / cosh(j k d)` and `cosh(j k z) / cosh(j k d)` without overflow.
fn ratios(jk: f64, z: f64, d: f64) -> (f64, f64) {
    // e^{jk(z-d)} (1 -/+ e^{-2jkz}) / (1 + e^{-2jkd})
    let e = (jk * (z - d)).exp();
    let a = (-2.0 * jk * z).exp();
    let b = 1.0 + (-2.0 * jk * d).exp();
    (e * (1.0 - a) / b, e * (1.0 + a) / b)
}

struct Layout {
    m: usize,
    n: usize,
}

impl Layout {
    fn len(&self) -> usize {
        self.m + 1 + self.n + 4
    }
}

/// Moving-frame velocity (u, w) at (X, z) from unknown vector parts.
fn velocity(k: f64, u_mean: f64, b: &[f64], d: f64, x: f64, z: f64) -> (f64, f64) {
    let mut u = -u_mean;
    let mut w = 0.0;
    for (j0, bj) in b.iter().enumerate() {
        let jk = (j0 + 1) as f64 * k;
        let (s, c) = ratios(jk, z, d);
        u += bj * jk * c * (jk * x).cos();
        w += bj * jk * s * (jk * x).sin();
    }
    (u, w)
}

fn psi(k: f64, u_mean: f64, b: &[f64], d: f64, x: f64, z: f64) -> f64 {
    let mut p = -u_mean * z;
    for (j0, bj) in b.iter().enumerate() {
        let jk = (j0 + 1) as f64 * k;
        p += bj * ratios(jk, z, d).0 * (jk * x).cos();
    }
    p
}

/// One height step's equations: the unknowns' layout, depth `d`, height `h`, period `t`,
/// gravity `g` and the current criterion.
struct Problem<'a> {
    lay: &'a Layout,
    d: f64,
    h: f64,
    t: f64,
    g: f64,
    cur: Current,
}

fn residuals(v: &[f64], p: &Problem, out: &mut [f64]) {
    let Problem {
        lay,
        d,
        h,
        t,
        g,
        cur,
    } = *p;
    let m = lay.m;
    let eta = &v[0..=m];
    let b = &v[m + 1..m + 1 + lay.n];
    let (u_mean, q, r, k) = (
        v[m + 1 + lay.n],
        v[m + 2 + lay.n],
        v[m + 3 + lay.n],
        v[m + 4 + lay.n],
    );
    let l = 2.0 * PI / k;
    for i in 0..=m {
        let x = i as f64 * l / (2.0 * m as f64);
        out[i] = psi(k, u_mean, b, d, x, eta[i]) + q;
        let (u, w) = velocity(k, u_mean, b, d, x, eta[i]);
        out[m + 1 + i] = 0.5 * (u * u + w * w) + g * eta[i] - r;
    }
    let mut mean = 0.5 * (eta[0] + eta[m]);
    for e in &eta[1..m] {
        mean += e;
    }
    mean /= m as f64;
    let base = 2 * (m + 1);
    out[base] = mean - d;
    out[base + 1] = eta[0] - eta[m] - h;
    let c = l / t;
    out[base + 2] = match cur {
        Current::Eulerian => u_mean - c,
        // zero mass transport in the fixed frame: the flux Q in the wave frame equals c d
        Current::MassTransport => q - c * d,
    };
}

impl StreamWave {
    #[allow(clippy::needless_range_loop)]
    /// Solves for the steady wave of height `height`, period `period` on depth `depth`, with
    /// `n` Fourier modes (16 to 32 is plenty below breaking).
    pub fn solve(
        depth: f64,
        height: f64,
        period: f64,
        g: f64,
        current: Current,
        n: usize,
    ) -> Result<Self, StreamError> {
        if !(depth > 0.0 && height > 0.0 && period > 0.0 && g > 0.0 && n >= 2) {
            return Err(StreamError::Invalid(format!(
                "d {depth}, H {height}, T {period}, g {g}, N {n}"
            )));
        }
        let lay = Layout { m: n, n };
        let m = lay.m;
        // Linear start, then continuation in height for robustness.
        let lin = crate::waves::LinearWave::new(period, depth, g);
        let mut v = vec![0.0; lay.len()];
        let steps = ((height / depth) / 0.05).ceil().max(1.0) as usize;
        for s in 1..=steps {
            let hs = height * s as f64 / steps as f64;
            if s == 1 {
                let (k, c) = (lin.k, lin.celerity);
                for i in 0..=m {
                    let x = i as f64 * PI / m as f64;
                    v[i] = depth + 0.5 * hs * x.cos();
                }
                v[m + 1] = 0.5 * hs * c / (k * depth).tanh();
                v[m + 1 + n] = c;
                v[m + 2 + n] = c * depth;
                v[m + 3 + n] = 0.5 * c * c + g * depth;
                v[m + 4 + n] = k;
            } else {
                // scale the previous solution's wave part to the new height
                let f = hs / (height * (s - 1) as f64 / steps as f64);
                for i in 0..=m {
                    v[i] = depth + (v[i] - depth) * f;
                }
                for j in 0..n {
                    v[m + 1 + j] *= f;
                }
            }
            let problem = Problem {
                lay: &lay,
                d: depth,
                h: hs,
                t: period,
                g,
                cur: current,
            };
            let res = newton(&mut v, &problem)?;
            if s == steps {
                let k = v[m + 4 + n];
                return Ok(Self {
                    depth,
                    height,
                    period,
                    g,
                    k,
                    celerity: 2.0 * PI / k / period,
                    mean_speed: v[m + 1 + n],
                    flux: v[m + 2 + n],
                    bernoulli: v[m + 3 + n],
                    coef: v[m + 1..m + 1 + n].to_vec(),
                    eta_nodes: v[0..=m].to_vec(),
                    residual: res,
                });
            }
        }
        unreachable!("the loop returns at its last step")
    }

    /// Wavelength L [m].
    pub fn wavelength(&self) -> f64 {
        2.0 * PI / self.k
    }

    /// Surface height above the bed at phase distance `x` from a crest [m] (found from the
    /// kinematic condition psi = -Q by Newton's method on z).
    pub fn surface(&self, x: f64) -> f64 {
        // start from the cosine interpolation of the nodes
        let m = self.eta_nodes.len() - 1;
        let l = self.wavelength();
        let mut xr = x.rem_euclid(l);
        if xr > 0.5 * l {
            xr = l - xr;
        }
        let pos = xr / (0.5 * l) * m as f64;
        let i = (pos.floor() as usize).min(m - 1);
        let f = pos - i as f64;
        let mut z = self.eta_nodes[i] * (1.0 - f) + self.eta_nodes[i + 1] * f;
        for _ in 0..50 {
            let p = psi(self.k, self.mean_speed, &self.coef, self.depth, xr, z) + self.flux;
            let (u, _) = velocity(self.k, self.mean_speed, &self.coef, self.depth, xr, z);
            let dz = p / u;
            z -= dz;
            if dz.abs() < 1e-14 {
                break;
            }
        }
        z
    }

    /// Surface elevation above still water at distance `x` from a crest [m].
    pub fn eta(&self, x: f64) -> f64 {
        self.surface(x) - self.depth
    }

    /// Velocity (u, w) in the fixed frame at distance `x` from a crest (at the time the crest
    /// is at x = 0) and height `z` above the bed [m/s].
    pub fn velocity(&self, x: f64, z: f64) -> (f64, f64) {
        let (u, w) = velocity(self.k, self.mean_speed, &self.coef, self.depth, x, z);
        (u + self.celerity, w)
    }

    /// Gauge pressure at (x, z) [Pa] for density `rho`: p / rho = R - g z - |u_moving|^2 / 2.
    pub fn pressure(&self, x: f64, z: f64, rho: f64) -> f64 {
        let (u, w) = velocity(self.k, self.mean_speed, &self.coef, self.depth, x, z);
        rho * (self.bernoulli - self.g * z - 0.5 * (u * u + w * w))
    }
}

fn newton(v: &mut [f64], p: &Problem) -> Result<f64, StreamError> {
    let n = p.lay.len();
    let mut r = vec![0.0; n];
    let mut r2 = vec![0.0; n];
    let mut res = f64::INFINITY;
    for _ in 0..60 {
        residuals(v, p, &mut r);
        res = r.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if res < 1e-12 {
            return Ok(res);
        }
        let mut jac = DMatrix::<f64>::zeros(n, n);
        for c in 0..n {
            let step = 1e-7 * v[c].abs().max(1e-3);
            let keep = v[c];
            v[c] = keep + step;
            residuals(v, p, &mut r2);
            v[c] = keep;
            for row in 0..n {
                jac[(row, c)] = (r2[row] - r[row]) / step;
            }
        }
        let rhs = DVector::from_iterator(n, r.iter().map(|x| -x));
        let Some(dx) = jac.lu().solve(&rhs) else {
            return Err(StreamError::NoConvergence(res));
        };
        for c in 0..n {
            v[c] += dx[c];
        }
        if !v.iter().all(|x| x.is_finite()) {
            return Err(StreamError::NoConvergence(res));
        }
    }
    if res < 1e-9 {
        Ok(res)
    } else {
        Err(StreamError::NoConvergence(res))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::waves::{stokes2_eta, LinearWave};

    #[test]
    fn small_waves_are_linear() {
        let w = StreamWave::solve(1.4, 0.002, 1.31, 9.81, Current::Eulerian, 16).unwrap();
        let lin = LinearWave::new(1.31, 1.4, 9.81);
        assert!(
            (w.wavelength() - lin.length).abs() / lin.length < 1e-4,
            "L {}",
            w.wavelength()
        );
        assert!((w.eta(0.0) - 0.001).abs() < 1e-5);
    }

    #[test]
    fn the_paper_wave_is_longer_than_linear() {
        for cur in [Current::Eulerian, Current::MassTransport] {
            let w = StreamWave::solve(1.4, 0.2, 1.31, 9.81, cur, 24).unwrap();
            let l = w.wavelength();
            assert!(w.residual < 1e-9);
            assert!(l > 2.76 && l < 2.82, "{cur:?}: L = {l}");
            eprintln!(
                "{cur:?}: L = {l:.4} m, c = {:.4} m/s, crest {:.4} m, trough {:.4} m",
                w.celerity,
                w.eta(0.0),
                w.eta(0.5 * l)
            );
            // height and mean level as asked
            assert!((w.eta(0.0) - w.eta(0.5 * l) - 0.2).abs() < 1e-9);
            // crest higher and sharper than the trough is deep, near Stokes-2's asymmetry
            let lin = LinearWave::new(1.31, 1.4, 9.81);
            let s2 = stokes2_eta(0.2, &lin, 0.0);
            assert!(
                (w.eta(0.0) - s2).abs() < 0.01,
                "crest {} vs Stokes-2 {s2}",
                w.eta(0.0)
            );
        }
    }

    #[test]
    fn surface_conditions_hold_between_nodes() {
        let w = StreamWave::solve(1.4, 0.2, 1.31, 9.81, Current::MassTransport, 24).unwrap();
        let l = w.wavelength();
        for i in 0..37 {
            let x = i as f64 * l / 37.0;
            let z = w.surface(x);
            // zero gauge pressure on the surface (the dynamic condition), to 1e-6 of rho g H
            let p = w.pressure(x, z, 1000.0);
            assert!(p.abs() < 1e-6 * 1000.0 * 9.81 * 0.2, "p {p} at x {x}");
        }
        // mean level is the still-water depth
        let mean: f64 = (0..400).map(|i| w.eta(i as f64 * l / 400.0)).sum::<f64>() / 400.0;
        assert!(mean.abs() < 1e-6, "mean {mean}");
    }

    #[test]
    fn constantin_results_hold_for_the_exact_wave() {
        let w = StreamWave::solve(1.4, 0.2, 1.31, 9.81, Current::MassTransport, 24).unwrap();
        let l = w.wavelength();
        let (crest, trough) = (w.surface(0.0), w.surface(0.5 * l));
        let zs: Vec<f64> = (0..30)
            .map(|i| 0.01 + i as f64 * (trough - 0.02) / 29.0)
            .collect();
        // u decreases with depth under the crest, |u| decreases with depth under the trough (u < 0)
        for pair in zs.windows(2) {
            assert!(w.velocity(0.0, pair[1]).0 > w.velocity(0.0, pair[0]).0);
            let (a, b) = (
                w.velocity(0.5 * l, pair[0]).0,
                w.velocity(0.5 * l, pair[1]).0,
            );
            assert!(a < 0.0 && b < 0.0 && b.abs() > a.abs());
        }
        // along the bed u decreases from crest to trough, changing sign once
        let us: Vec<f64> = (0..=50)
            .map(|i| w.velocity(i as f64 * 0.5 * l / 50.0, 0.0).0)
            .collect();
        assert!(us.windows(2).all(|p| p[1] < p[0]));
        assert!(us[0] > 0.0 && us[50] < 0.0);
        // v = 0 on the crest and trough lines and on the bed
        assert!(w.velocity(0.0, 0.7).1.abs() < 1e-12 && w.velocity(0.5 * l, 0.7).1.abs() < 1e-12);
        assert!(w.velocity(0.3, 0.0).1.abs() < 1e-12);
        // pressure: maximum on the bed under the crest, increasing with depth
        let pb = w.pressure(0.0, 0.0, 1000.0);
        assert!(pb > w.pressure(0.2 * l, 0.0, 1000.0) && pb > w.pressure(0.0, 0.5 * crest, 1000.0));
    }
}
