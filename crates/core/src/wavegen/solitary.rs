//! Goring's (1978) piston trajectory for a solitary wave (docs/physics.md §8.6.4).

use super::{positive, WaveGenError};

/// The piston trajectory that makes a solitary wave of height H on depth d (Goring 1978;
/// Goring & Raichlen 1980). The paddle's flux equals the wave's:
///
/// `dX/dt = c eta(X, t) / (d + eta(X, t))`,  `eta = H sech^2(xi)`,  `xi = k (c (t - t0) - X)`,
/// `k = sqrt(3 H / (4 d^3))`,  `c = sqrt(g (d + H))`.
///
/// Along the trajectory `dxi/dt = k c d / (d + eta)` and `dX/dxi = eta / (k d)`, which
/// integrate in closed form with xi as the parameter, from `xi = -xi_e` at t = 0, X = 0:
///
/// `X(xi) = (H / (k d)) (tanh xi + tanh xi_e)`,
/// `k c t(xi) = (xi + xi_e) + (H / d) (tanh xi + tanh xi_e)`;
///
/// X(t) is found by solving the second for xi with Newton's method (its derivative
/// `1 + (H/d) sech^2 xi >= 1`, so it converges from any start). The motion runs from
/// xi = -xi_e to +xi_e (`xi_e` = 3.8 as in Goring, where eta/H = 2e-3), lasting
/// `T = 2 (xi_e + (H/d) tanh xi_e) / (k c)` (Goring's `2 (3.8 + H/d) / (k c)`), with the
/// stroke `S = (2 H / (k d)) tanh xi_e`: S d is the wave's volume per metre width
/// `V = ∫ eta dx = 2 H / k = 4 d sqrt(H d / 3)` less the tails beyond ±xi_e
/// (a fraction 1 - tanh xi_e = 1.0e-3 for xi_e = 3.8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoringPaddle {
    /// Wave height H \[m\].
    pub height: f64,
    /// Still-water depth d \[m\].
    pub depth: f64,
    /// Decay coefficient k = sqrt(3 H / (4 d^3)) [1/m].
    pub k: f64,
    /// Celerity c = sqrt(g (d + H)) [m/s].
    pub celerity: f64,
    /// Half-range xi_e of the phase variable.
    pub xi_edge: f64,
    /// Time of the crest at the paddle's rest position, t0 = xi_e / (k c) \[s\].
    pub t0: f64,
    /// Duration of the motion T \[s\].
    pub duration: f64,
    /// Total stroke S \[m\].
    pub stroke: f64,
}

impl GoringPaddle {
    /// Goring's paddle for height `height`, depth `depth`, gravity `g`, with the usual
    /// `xi_e` = 3.8.
    ///
    /// Errors: non-positive arguments, or H/d above 0.78 (the wave would break).
    pub fn new(height: f64, depth: f64, g: f64) -> Result<Self, WaveGenError> {
        Self::with_edge(height, depth, g, 3.8)
    }

    /// As [`GoringPaddle::new`] with the motion covering `-xi_edge <= xi <= xi_edge`
    /// (`xi_edge` > 0).
    pub fn with_edge(height: f64, depth: f64, g: f64, xi_edge: f64) -> Result<Self, WaveGenError> {
        positive("wave height", height)?;
        positive("depth", depth)?;
        positive("g", g)?;
        positive("xi_edge", xi_edge)?;
        if height / depth > 0.78 {
            return Err(WaveGenError::OutOfRange {
                name: "H/d",
                value: height / depth,
                reason: "a solitary wave with H/d > 0.78 breaks",
            });
        }
        let k = (3.0 * height / (4.0 * depth.powi(3))).sqrt();
        let celerity = (g * (depth + height)).sqrt();
        let te = xi_edge.tanh();
        Ok(Self {
            height,
            depth,
            k,
            celerity,
            xi_edge,
            t0: xi_edge / (k * celerity),
            duration: 2.0 * (xi_edge + height / depth * te) / (k * celerity),
            stroke: 2.0 * height / (k * depth) * te,
        })
    }

    /// The wave's volume per metre width, `2 H / k = 4 d sqrt(H d / 3)` [m^2].
    pub fn volume(&self) -> f64 {
        2.0 * self.height / self.k
    }

    /// Surface elevation of the wave at `x`, `t` \[m\].
    pub fn eta(&self, x: f64, t: f64) -> f64 {
        let xi = self.k * (self.celerity * (t - self.t0) - x);
        self.height / xi.cosh().powi(2)
    }

    /// The phase xi at time t along the trajectory, clamped to [-xi_e, xi_e].
    fn xi_at(&self, t: f64) -> f64 {
        let e = self.xi_edge;
        if t <= 0.0 {
            return -e;
        }
        if t >= self.duration {
            return e;
        }
        let r = self.height / self.depth;
        let te = e.tanh();
        let target = self.k * self.celerity * t;
        let mut xi = target - e; // exact when H/d -> 0
        for _ in 0..60 {
            let th = xi.tanh();
            let f = xi + e + r * (th + te) - target;
            let df = 1.0 + r * (1.0 - th * th);
            let step = f / df;
            xi -= step;
            if step.abs() < 1e-15 * (1.0 + xi.abs()) {
                break;
            }
        }
        xi.clamp(-e, e)
    }

    /// Paddle displacement X(t) \[m\]: 0 before t = 0, the stroke after the duration.
    pub fn position(&self, t: f64) -> f64 {
        let xi = self.xi_at(t);
        self.height / (self.k * self.depth) * (xi.tanh() + self.xi_edge.tanh())
    }

    /// Paddle velocity dX/dt = c eta / (d + eta) [m/s] (0 outside the motion).
    pub fn velocity(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.duration {
            return 0.0;
        }
        let eta = self.height / self.xi_at(t).cosh().powi(2);
        self.celerity * eta / (self.depth + eta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stroke_is_the_volume() {
        for &(h, d) in &[(0.05, 0.5), (0.1, 0.4), (0.3, 0.7), (0.05, 1.4)] {
            let p = GoringPaddle::new(h, d, 9.81).unwrap();
            let v = (16.0 * h * d.powi(3) / 3.0).sqrt();
            assert!((p.volume() - v).abs() / v < 1e-12);
            assert!((p.volume() - 4.0 * d * (h * d / 3.0).sqrt()).abs() / v < 1e-12);
            // the displacement at the end of the motion times the depth is the volume
            let s = p.position(p.duration);
            assert!((s - p.stroke).abs() < 1e-12 * p.stroke);
            assert!(
                (s * d - v).abs() / v < 0.01,
                "H {h} d {d}: S d {} V {v}",
                s * d
            );
            // short of it by exactly the tails beyond ±xi_e: S d / V = tanh(3.8)
            assert!((s * d / v - 3.8f64.tanh()).abs() < 1e-12);
            // Goring's duration formula
            let tg = 2.0 * (3.8 + h / d) / (p.k * p.celerity);
            assert!((p.duration - tg).abs() / tg < 1e-3);
        }
    }

    #[test]
    fn trajectory_is_monotonic_and_solves_the_ode() {
        let p = GoringPaddle::new(0.1, 0.4, 9.81).unwrap();
        assert_eq!(p.position(0.0), 0.0);
        assert_eq!(p.position(-1.0), 0.0);
        let n = 2000;
        let dt = p.duration / n as f64;
        let mut prev = 0.0;
        for i in 1..=n {
            let t = i as f64 * dt;
            let x = p.position(t);
            assert!(x > prev, "t {t}: {x} <= {prev}");
            prev = x;
        }
        assert_eq!(p.position(p.duration + 1.0), p.stroke);
        // dX/dt = c eta(X, t) / (d + eta(X, t)), by central differences of the closed form
        for i in 1..40 {
            let t = i as f64 * p.duration / 40.0;
            let e = 1e-6;
            let fd = (p.position(t + e) - p.position(t - e)) / (2.0 * e);
            let eta = p.eta(p.position(t), t);
            let ode = p.celerity * eta / (p.depth + eta);
            assert!((fd - ode).abs() < 1e-7, "t {t}: {fd} vs {ode}");
            assert!((p.velocity(t) - ode).abs() < 1e-12);
        }
        // the fastest at the crest, at about the crest's particle speed c H / (d + H)
        let vmax = p.velocity(p.duration / 2.0);
        assert!((vmax - p.celerity * 0.1 / 0.5).abs() < 1e-9, "{vmax}");
        // and an RK4 integration of the ODE agrees with the closed form
        let f = |t: f64, x: f64| {
            let eta = p.eta(x, t);
            p.celerity * eta / (p.depth + eta)
        };
        let (mut t, mut x) = (0.0, 0.0);
        let h = p.duration / 4000.0;
        for _ in 0..4000 {
            let k1 = f(t, x);
            let k2 = f(t + h / 2.0, x + h / 2.0 * k1);
            let k3 = f(t + h / 2.0, x + h / 2.0 * k2);
            let k4 = f(t + h, x + h * k3);
            x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            t += h;
        }
        // the closed form starts on the trajectory, RK4 from X = 0 at t = 0 too
        assert!((x - p.stroke).abs() < 1e-9, "RK4 {x} vs {}", p.stroke);
    }

    #[test]
    fn bad_solitary_waves() {
        assert!(GoringPaddle::new(0.0, 0.5, 9.81).is_err());
        assert!(GoringPaddle::new(0.1, -0.5, 9.81).is_err());
        assert!(GoringPaddle::new(0.5, 0.5, 9.81).is_err());
        assert!(GoringPaddle::with_edge(0.1, 0.5, 9.81, 0.0).is_err());
    }
}
