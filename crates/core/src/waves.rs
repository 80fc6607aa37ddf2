//! Water-wave theory: linear dispersion, the Madsen (1971) second-order piston paddle law,
//! second-order Stokes surface elevation and the validity checks (docs/physics.md §8).
//!
//! Used by gencase (warnings, domain sizing), the solver (the paddle's motion) and post
//! (theory lines), so all three agree.

use std::f64::consts::PI;

/// Solves the linear dispersion relation `omega^2 = g k tanh(k d)` for k [1/m] by Newton's
/// method, to machine precision.
pub fn wavenumber(omega: f64, depth: f64, g: f64) -> f64 {
    // Start from the deep-water value or the shallow-water one, whichever is larger.
    let mut k = (omega * omega / g).max(omega / (g * depth).sqrt());
    for _ in 0..100 {
        let t = (k * depth).tanh();
        let f = g * k * t - omega * omega;
        let df = g * t + g * k * depth * (1.0 - t * t);
        let dk = f / df;
        k -= dk;
        if dk.abs() <= 1e-15 * k {
            break;
        }
    }
    k
}

/// A regular linear wave of period T on depth d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearWave {
    /// Angular frequency [rad/s].
    pub omega: f64,
    /// Wavenumber [1/m].
    pub k: f64,
    /// Wavelength [m].
    pub length: f64,
    /// Phase speed [m/s].
    pub celerity: f64,
    /// Group velocity [m/s].
    pub group_velocity: f64,
    /// Still-water depth [m].
    pub depth: f64,
}

impl LinearWave {
    /// Linear wave of period `period` on still-water depth `depth` under gravity `g`.
    pub fn new(period: f64, depth: f64, g: f64) -> Self {
        let omega = 2.0 * PI / period;
        let k = wavenumber(omega, depth, g);
        let kd = k * depth;
        let celerity = omega / k;
        let n = 0.5 * (1.0 + 2.0 * kd / (2.0 * kd).sinh());
        Self {
            omega,
            k,
            length: 2.0 * PI / k,
            celerity,
            group_velocity: n * celerity,
            depth,
        }
    }

    /// kd, the relative depth.
    pub fn kd(&self) -> f64 {
        self.k * self.depth
    }
}

/// Madsen's transfer function of a piston paddle, `m1 = 2 sinh^2(kd) / (sinh kd cosh kd + kd)`
/// (wave height over stroke).
pub fn piston_transfer(kd: f64) -> f64 {
    2.0 * kd.sinh().powi(2) / (kd.sinh() * kd.cosh() + kd)
}

/// The piston paddle law: first-order stroke `s0`, second-order amplitude `e2`, with the
/// cubic ramp `f(t) = 1 - (1 - s)^3 (1 + 3 s)`, `s = t / ramp_time`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PistonLaw {
    /// Stroke S0 = H / m1 [m] (the first-order displacement amplitude is S0/2).
    pub stroke: f64,
    /// Second-order displacement amplitude e2 [m] (0 for a first-order paddle).
    pub e2: f64,
    /// Angular frequency [rad/s].
    pub omega: f64,
    /// Phase [rad].
    pub phase: f64,
    /// Ramp duration [s] (0: no ramp).
    pub ramp_time: f64,
}

impl PistonLaw {
    /// The Madsen paddle for wave height `height`, period `period`, depth `depth`, `order` 1 or 2.
    pub fn madsen(
        height: f64,
        period: f64,
        depth: f64,
        g: f64,
        order: u8,
        phase: f64,
        ramp_periods: f64,
    ) -> Self {
        let wave = LinearWave::new(period, depth, g);
        let kd = wave.kd();
        let m1 = piston_transfer(kd);
        let e2 = if order >= 2 {
            height * height / (32.0 * depth) * (3.0 * kd.cosh() / kd.sinh().powi(3) - 2.0 / m1)
        } else {
            0.0
        };
        Self {
            stroke: height / m1,
            e2,
            omega: wave.omega,
            phase,
            ramp_time: ramp_periods * period,
        }
    }

    /// Ramp factor f(t) and its time derivative.
    fn ramp(&self, t: f64) -> (f64, f64) {
        if self.ramp_time <= 0.0 || t >= self.ramp_time {
            return (1.0, 0.0);
        }
        if t <= 0.0 {
            return (0.0, 0.0);
        }
        let s = t / self.ramp_time;
        let f = 1.0 - (1.0 - s).powi(3) * (1.0 + 3.0 * s);
        let df = 12.0 * s * (1.0 - s).powi(2) / self.ramp_time;
        (f, df)
    }

    /// Paddle displacement from rest at time `t` [m].
    pub fn position(&self, t: f64) -> f64 {
        let (f, _) = self.ramp(t);
        let th = self.omega * t + self.phase;
        f * (0.5 * self.stroke * th.sin() + self.e2 * (2.0 * th).sin())
    }

    /// Paddle velocity at time `t` [m/s], the exact derivative of [`PistonLaw::position`]
    /// including the ramp's.
    pub fn velocity(&self, t: f64) -> f64 {
        let (f, df) = self.ramp(t);
        let th = self.omega * t + self.phase;
        let x = 0.5 * self.stroke * th.sin() + self.e2 * (2.0 * th).sin();
        let dx = self.omega * (0.5 * self.stroke * th.cos() + 2.0 * self.e2 * (2.0 * th).cos());
        df * x + f * dx
    }

    /// An upper bound of |displacement| over all time: `S0/2 + |e2|`.
    pub fn max_excursion(&self) -> f64 {
        0.5 * self.stroke + self.e2.abs()
    }
}

/// Second-order Stokes surface elevation at phase `theta = k x - omega t` [m].
pub fn stokes2_eta(height: f64, wave: &LinearWave, theta: f64) -> f64 {
    let kd = wave.kd();
    let a2 = PI * height * height / (8.0 * wave.length) * kd.cosh() * (2.0 + (2.0 * kd).cosh())
        / kd.sinh().powi(3);
    0.5 * height * theta.cos() + a2 * (2.0 * theta).cos()
}

/// Warnings on the wave's validity for a second-order paddle (docs/physics.md §8.3).
pub fn validity_warnings(height: f64, wave: &LinearWave) -> Vec<String> {
    let mut out = Vec::new();
    let d = wave.depth;
    let l = wave.length;
    let ursell = height * l * l / d.powi(3);
    let limit = 8.0 * PI * PI / 3.0;
    if ursell >= limit {
        out.push(format!(
            "Stokes second-order validity: H L^2 / d^3 = {ursell:.2} >= 8 pi^2 / 3 = {limit:.2}"
        ));
    }
    let steep = 0.142 * wave.kd().tanh();
    if height / l > steep {
        out.push(format!(
            "the wave breaks: H/L = {:.4} > 0.142 tanh(kd) = {steep:.4}",
            height / l
        ));
    }
    if height / d > 0.78 {
        out.push(format!("the wave breaks: H/d = {:.3} > 0.78", height / d));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flume() -> LinearWave {
        LinearWave::new(1.31, 1.4, 9.81)
    }

    #[test]
    fn dispersion_of_the_flume() {
        let w = flume();
        assert!((w.omega - 4.7963).abs() < 1e-4);
        assert!((w.k - 2.3515).abs() < 1e-4, "k {}", w.k);
        assert!((w.length - 2.672).abs() < 1e-3);
        assert!((w.celerity - 2.040).abs() < 1e-3);
        assert!((w.group_velocity - 1.038).abs() < 1e-3);
        // residual at machine precision
        let r = w.omega * w.omega - 9.81 * w.k * (w.k * 1.4).tanh();
        assert!(r.abs() < 1e-12, "residual {r}");
        // shallow water: k -> omega / sqrt(g d)
        let k = wavenumber(0.01, 1.0, 9.81);
        assert!((k - 0.01 / 9.81_f64.sqrt()).abs() / k < 1e-4);
    }

    #[test]
    fn madsen_paddle_of_the_flume() {
        let w = flume();
        assert!((piston_transfer(w.kd()) - 1.9588).abs() < 1e-4);
        let p = PistonLaw::madsen(0.2, 1.31, 1.4, 9.81, 2, 0.0, 1.0);
        assert!((p.stroke - 0.10210).abs() < 1e-5, "S0 {}", p.stroke);
        assert!((p.e2 + 0.000897).abs() < 1e-6, "e2 {}", p.e2);
        let p1 = PistonLaw::madsen(0.2, 1.31, 1.4, 9.81, 1, 0.0, 1.0);
        assert_eq!(p1.e2, 0.0);
    }

    #[test]
    fn ramp_and_velocity() {
        let p = PistonLaw::madsen(0.2, 1.31, 1.4, 9.81, 2, 0.3, 1.0);
        assert_eq!(p.position(0.0), 0.0);
        assert_eq!(p.velocity(0.0), 0.0);
        // after the ramp, the plain law
        let t = 2.0;
        let th = p.omega * t + p.phase;
        let plain = 0.5 * p.stroke * th.sin() + p.e2 * (2.0 * th).sin();
        assert!((p.position(t) - plain).abs() < 1e-15);
        // velocity is the derivative, ramp included
        for &t in &[0.1, 0.5, 1.0, 1.3, 2.7] {
            let e = 1e-6;
            let fd = (p.position(t + e) - p.position(t - e)) / (2.0 * e);
            assert!(
                (fd - p.velocity(t)).abs() < 1e-8,
                "t {t}: {fd} vs {}",
                p.velocity(t)
            );
        }
        for i in 0..1000 {
            assert!(p.position(i as f64 * 0.01).abs() <= p.max_excursion());
        }
    }

    #[test]
    fn stokes2_crest_and_trough() {
        let w = flume();
        let crest = stokes2_eta(0.2, &w, 0.0);
        let trough = stokes2_eta(0.2, &w, PI);
        assert!((crest - 0.1119).abs() < 2e-4, "crest {crest}");
        assert!((trough + 0.0881).abs() < 2e-4, "trough {trough}");
    }

    #[test]
    fn validity() {
        assert!(validity_warnings(0.2, &flume()).is_empty());
        assert!(!validity_warnings(1.2, &flume()).is_empty());
    }
}
