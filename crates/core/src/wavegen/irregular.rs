//! The paddle signal of a linear multi-component (irregular) sea state, its sampling and its
//! CSV text (docs/physics.md §8.6.3).

use std::f64::consts::{FRAC_PI_2, PI};

use super::spectrum::Component;
use super::subharmonic::{subharmonics, SubharmonicTerm};
use super::transfer::Wavemaker;
use super::{non_negative, positive, ramp, WaveGenError};
use crate::waves::wavenumber;

/// One component of a paddle signal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PaddleComponent {
    /// Frequency \[Hz\].
    pub f: f64,
    /// Angular frequency 2 pi f [rad/s].
    pub omega: f64,
    /// Wavenumber from the linear dispersion relation [1/m].
    pub k: f64,
    /// Target surface-elevation amplitude a_i \[m\].
    pub wave_amplitude: f64,
    /// The wavemaker's H/S at this frequency.
    pub transfer: f64,
    /// Paddle displacement amplitude at the still-water level, a_i / (H/S) \[m\].
    pub amplitude: f64,
    /// Phase phi_i \[rad\].
    pub phase: f64,
}

/// A paddle signal
///
/// `X(t) = F(t) sum_i (a_i / TF(f_i)) cos(2 pi f_i t + phi_i)`,
///
/// X the displacement at the still-water level, TF = H/S of the [`Wavemaker`], and
/// `F(t) = ramp(t) ramp(duration - t)` the cubic ramp of [`crate::waves::PistonLaw`]
/// ([`super::ramp`]) at the start and, mirrored, at the end, so the paddle starts and stops at
/// rest (F = 0 outside [0, duration]). Far from the paddle (beyond the evanescent modes, a
/// few depths) linear theory gives the elevation
/// `eta(x, t) = sum_i a_i cos(omega_i t + phi_i + pi/2 - k_i x)` ([`PaddleSignal::eta`]):
/// the elevation at the paddle is in phase with its velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct PaddleSignal {
    /// The wavemaker.
    pub wavemaker: Wavemaker,
    /// Still-water depth \[m\].
    pub depth: f64,
    /// The components.
    pub components: Vec<PaddleComponent>,
    /// Duration of the signal \[s\].
    pub duration: f64,
    /// Ramp time at each end \[s\] (0: none).
    pub ramp_time: f64,
    /// The second-order subharmonic correction, one term per pair of components (empty: a
    /// first-order signal; [`PaddleSignal::with_second_order`], docs/physics.md §8.6.8). Its
    /// terms are added to X under the same ramps; [`PaddleSignal::eta`] stays linear.
    pub second_order: Vec<SubharmonicTerm>,
}

impl PaddleSignal {
    /// The paddle signal for wave `components` (amplitudes a_i and phases phi_i, e.g. from
    /// [`super::discretise`]) on `depth` under gravity `g`, lasting `duration` with a ramp
    /// of `ramp_time` at each end.
    ///
    /// Errors: non-positive depth, g, duration or component frequency; negative or
    /// non-finite amplitudes or phases; `2 ramp_time > duration`; a bad flap hinge.
    pub fn new(
        components: &[Component],
        wavemaker: Wavemaker,
        depth: f64,
        g: f64,
        duration: f64,
        ramp_time: f64,
    ) -> Result<Self, WaveGenError> {
        wavemaker.validate(depth)?;
        positive("g", g)?;
        positive("duration", duration)?;
        non_negative("ramp time", ramp_time)?;
        if 2.0 * ramp_time > duration {
            return Err(WaveGenError::Invalid(format!(
                "the ramps (2 x {ramp_time} s) do not fit in the duration {duration} s"
            )));
        }
        let mut out = Vec::with_capacity(components.len());
        for c in components {
            positive("component frequency", c.f)?;
            non_negative("component amplitude", c.amplitude)?;
            if !c.phase.is_finite() {
                return Err(WaveGenError::Invalid(format!(
                    "component phase {} is not finite",
                    c.phase
                )));
            }
            let omega = 2.0 * PI * c.f;
            let k = wavenumber(omega, depth, g);
            let transfer = wavemaker.height_over_stroke(k, depth);
            out.push(PaddleComponent {
                f: c.f,
                omega,
                k,
                wave_amplitude: c.amplitude,
                transfer,
                amplitude: c.amplitude / transfer,
                phase: c.phase,
            });
        }
        Ok(Self {
            wavemaker,
            depth,
            components: out,
            duration,
            ramp_time,
            second_order: Vec::new(),
        })
    }

    /// The signal with its subharmonic correction against spurious free long waves
    /// ([`super::subharmonic::subharmonics`]); `g` as in [`PaddleSignal::new`].
    ///
    /// Errors: more than [`super::subharmonic::MAX_SECOND_ORDER_COMPONENTS`] components.
    pub fn with_second_order(mut self, g: f64) -> Result<Self, WaveGenError> {
        self.second_order = subharmonics(&self.components, self.wavemaker, self.depth, g)?;
        Ok(self)
    }

    /// The ramp factor F(t).
    pub fn envelope(&self, t: f64) -> f64 {
        if t <= 0.0 || t >= self.duration {
            return 0.0;
        }
        ramp(t, self.ramp_time).0 * ramp(self.duration - t, self.ramp_time).0
    }

    /// Paddle displacement at the still-water level at time `t` \[m\], ramps included.
    pub fn displacement(&self, t: f64) -> f64 {
        let f = self.envelope(t);
        if f == 0.0 {
            return 0.0;
        }
        let first: f64 = self
            .components
            .iter()
            .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
            .sum();
        let second: f64 = self
            .second_order
            .iter()
            .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
            .sum();
        f * (first + second)
    }

    /// What the paddle is driven by at time `t`: the displacement \[m\] for a piston, the flap
    /// angle `atan(X / (d - l))` \[rad\] for a flap ([`Wavemaker::output`]).
    pub fn output(&self, t: f64) -> f64 {
        self.wavemaker.output(self.displacement(t), self.depth)
    }

    /// Linear far-field surface elevation at `x`, `t` \[m\] (no ramp, no evanescent modes, no
    /// second-order bound waves).
    pub fn eta(&self, x: f64, t: f64) -> f64 {
        self.components
            .iter()
            .map(|c| c.wave_amplitude * (c.omega * t + c.phase + FRAC_PI_2 - c.k * x).cos())
            .sum()
    }

    /// The largest |X| the signal can reach, `sum_i |a_i / TF_i|` \[m\] (a bound), the
    /// second-order terms' |E| included.
    pub fn max_excursion(&self) -> f64 {
        let first: f64 = self.components.iter().map(|c| c.amplitude.abs()).sum();
        first
            + self
                .second_order
                .iter()
                .map(|c| c.amplitude.abs())
                .sum::<f64>()
    }

    /// Samples `(t, output(t))` at `t = 0, dt, 2 dt, ...` up to `duration` inclusive.
    ///
    /// Errors: `dt` not positive, or more than 10^8 samples.
    pub fn sample(&self, dt: f64) -> Result<Vec<(f64, f64)>, WaveGenError> {
        positive("dt", dt)?;
        let n = (self.duration / dt * (1.0 + 1e-12)).floor();
        if n > 1e8 {
            return Err(WaveGenError::Invalid(format!(
                "{n} samples of dt = {dt} s over {} s are too many",
                self.duration
            )));
        }
        Ok((0..=n as usize)
            .map(|i| {
                let t = i as f64 * dt;
                (t, self.output(t))
            })
            .collect())
    }
}

/// The CSV text of a sampled paddle signal, for the case directory: a header
/// `time \[s\],displacement \[m\]` (piston) or `time \[s\],angle \[rad\]` (flap), then one line per
/// sample, time with 6 decimals, the value with 9 ("\n" line ends).
pub fn signal_csv(samples: &[(f64, f64)], wavemaker: Wavemaker) -> String {
    let mut out = String::with_capacity(32 * (samples.len() + 1));
    out.push_str(match wavemaker {
        Wavemaker::Piston => "time [s],displacement [m]\n",
        Wavemaker::Flap { .. } => "time [s],angle [rad]\n",
    });
    for (t, x) in samples {
        out.push_str(&format!("{t:.6},{x:.9}\n"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::spectrum::{discretise, Jonswap, Spacing};
    use super::*;

    const G: f64 = 9.81;

    /// Complex amplitude of the component at `f` in samples `(t, x)` over a window that holds
    /// a whole number of its period differences: `(2/M) sum x_n exp(-i 2 pi f t_n)`.
    fn dft(samples: &[(f64, f64)], f: f64) -> (f64, f64) {
        let m = samples.len() as f64;
        let (mut re, mut im) = (0.0, 0.0);
        for &(t, x) in samples {
            let th = 2.0 * PI * f * t;
            re += x * th.cos();
            im -= x * th.sin();
        }
        (2.0 * re / m, 2.0 * im / m)
    }

    /// The host-only test: the irregular paddle signal, through the transfer function,
    /// reproduces the target spectrum (Hm0 within 3 %, Tp within 2 %).
    #[test]
    fn paddle_signal_reproduces_the_target_spectrum() {
        let (hs, tp, d) = (0.1, 1.5, 0.7);
        let spec = Jonswap::new(hs, tp, 3.3).unwrap();
        // 200 components, df = 0.01 Hz: the signal repeats after 100 s
        let comps = discretise(&spec, 0.3, 2.3, 200, Spacing::EqualFrequency, 2026).unwrap();
        let ramp_time = 10.0;
        let sig = PaddleSignal::new(&comps, Wavemaker::Piston, d, G, 120.0, ramp_time).unwrap();
        let dt = 0.05;
        let samples = sig.sample(dt).unwrap();
        assert_eq!(samples.len(), 2401);
        // one full repeat period after the start ramp, before the end ramp
        let window: Vec<(f64, f64)> = samples[200..2200].to_vec();
        assert!((window[0].0 - ramp_time).abs() < 1e-9);
        // 1. the paddle's components, from the sampled signal alone
        let paddle: Vec<(f64, f64)> = sig.components.iter().map(|c| dft(&window, c.f)).collect();
        // 2. the elevation a far-field gauge (x = 5 m) would see: each paddle component through
        //    the transfer function, shifted by the travel phase
        let x_gauge = 5.0;
        let gauge: Vec<(f64, f64)> = window
            .iter()
            .map(|&(t, _)| {
                let eta = sig
                    .components
                    .iter()
                    .zip(&paddle)
                    .map(|(c, &(re, im))| {
                        let amp = (re * re + im * im).sqrt() * c.transfer;
                        let ph = im.atan2(re);
                        amp * (c.omega * t + ph + FRAC_PI_2 - c.k * x_gauge).cos()
                    })
                    .sum::<f64>();
                (t, eta)
            })
            .collect();
        // it is the linear theory's elevation of the signal
        for &(t, eta) in gauge.iter().step_by(97) {
            assert!((eta - sig.eta(x_gauge, t)).abs() < 1e-9, "t {t}");
        }
        // 3. its periodogram over the repeat period, at the component frequencies
        let df = 0.01;
        let s: Vec<(f64, f64)> = sig
            .components
            .iter()
            .map(|c| {
                let (re, im) = dft(&gauge, c.f);
                (c.f, (re * re + im * im) / (2.0 * df))
            })
            .collect();
        let m0: f64 = s.iter().map(|&(_, e)| e * df).sum();
        let hm0 = 4.0 * m0.sqrt();
        let (fpk, _) = s
            .iter()
            .copied()
            .max_by(|a, b| a.1.partial_cmp(&b.1).unwrap())
            .unwrap();
        let tp_measured = 1.0 / fpk;
        assert!((hm0 - hs).abs() / hs < 0.03, "Hm0 {hm0} vs {hs}");
        assert!(
            (tp_measured - tp).abs() / tp < 0.02,
            "Tp {tp_measured} vs {tp}"
        );
        // and component by component, the measured density is the target's
        for (&(f, e), c) in s.iter().zip(&comps) {
            let target = spec.density(f);
            assert!((e - target).abs() <= 1e-6 * spec.density(1.0 / tp), "f {f}");
            assert_eq!(f, c.f);
        }
    }

    #[test]
    fn ramps_and_bounds() {
        let spec = Jonswap::new(0.1, 1.5, 3.3).unwrap();
        let comps = discretise(&spec, 0.3, 2.3, 50, Spacing::EqualEnergy, 3).unwrap();
        let sig = PaddleSignal::new(&comps, Wavemaker::Piston, 0.7, G, 60.0, 5.0).unwrap();
        assert_eq!(sig.displacement(0.0), 0.0);
        assert_eq!(sig.displacement(60.0), 0.0);
        assert_eq!(sig.displacement(-1.0), 0.0);
        assert_eq!(sig.envelope(30.0), 1.0);
        assert!(sig.envelope(2.5) > 0.0 && sig.envelope(2.5) < 1.0);
        assert!((sig.envelope(2.5) - sig.envelope(57.5)).abs() < 1e-12);
        // the plain sum in the middle
        let t = 30.0;
        let plain: f64 = sig
            .components
            .iter()
            .map(|c| c.amplitude * (c.omega * t + c.phase).cos())
            .sum();
        assert!((sig.displacement(t) - plain).abs() < 1e-15);
        let bound = sig.max_excursion();
        for (_, x) in sig.sample(0.1).unwrap() {
            assert!(x.abs() <= bound);
        }
        // the paddle amplitude is the wave amplitude over H/S
        for c in &sig.components {
            assert!((c.amplitude * c.transfer - c.wave_amplitude).abs() < 1e-15);
        }
    }

    #[test]
    fn flap_signal_is_an_angle() {
        let spec = Jonswap::new(0.1, 1.5, 3.3).unwrap();
        let comps = discretise(&spec, 0.3, 2.3, 40, Spacing::EqualFrequency, 9).unwrap();
        let flap = Wavemaker::Flap { hinge_height: 0.1 };
        let f = PaddleSignal::new(&comps, flap, 0.7, G, 40.0, 4.0).unwrap();
        let p = PaddleSignal::new(&comps, Wavemaker::Piston, 0.7, G, 40.0, 4.0).unwrap();
        for &t in &[5.0, 12.3, 20.0] {
            let x = f.displacement(t);
            assert!((f.output(t) - (x / 0.6).atan()).abs() < 1e-15);
            // the same waves need a larger stroke at the surface from a flap
        }
        for (a, b) in f.components.iter().zip(&p.components) {
            assert!(a.amplitude > b.amplitude);
        }
        assert!(PaddleSignal::new(
            &comps,
            Wavemaker::Flap { hinge_height: 0.8 },
            0.7,
            G,
            40.0,
            4.0
        )
        .is_err());
    }

    #[test]
    fn bad_signals() {
        let c = [Component {
            f: 0.5,
            df: 0.01,
            amplitude: 0.01,
            phase: 0.0,
        }];
        let p = Wavemaker::Piston;
        assert!(PaddleSignal::new(&c, p, 0.7, G, 10.0, 6.0).is_err());
        assert!(PaddleSignal::new(&c, p, 0.0, G, 10.0, 1.0).is_err());
        assert!(PaddleSignal::new(&c, p, 0.7, G, -1.0, 1.0).is_err());
        let mut bad = c;
        bad[0].f = 0.0;
        assert!(PaddleSignal::new(&bad, p, 0.7, G, 10.0, 1.0).is_err());
        bad = c;
        bad[0].phase = f64::INFINITY;
        assert!(PaddleSignal::new(&bad, p, 0.7, G, 10.0, 1.0).is_err());
        let s = PaddleSignal::new(&c, p, 0.7, G, 10.0, 1.0).unwrap();
        assert!(s.sample(0.0).is_err());
        assert!(s.sample(1e-9).is_err());
    }

    #[test]
    fn csv_text() {
        let c = [Component {
            f: 0.5,
            df: 0.01,
            amplitude: 0.02,
            phase: 0.3,
        }];
        let s = PaddleSignal::new(&c, Wavemaker::Piston, 0.7, G, 4.0, 1.0).unwrap();
        let samples = s.sample(0.25).unwrap();
        assert_eq!(samples.len(), 17);
        let text = signal_csv(&samples, Wavemaker::Piston);
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("time [s],displacement [m]"));
        let rows: Vec<(f64, f64)> = lines
            .map(|l| {
                let (a, b) = l.split_once(',').unwrap();
                (a.parse().unwrap(), b.parse().unwrap())
            })
            .collect();
        assert_eq!(rows.len(), 17);
        for (r, s) in rows.iter().zip(&samples) {
            assert!((r.0 - s.0).abs() < 1e-6 && (r.1 - s.1).abs() <= 5e-10);
        }
        let flap = signal_csv(&samples[..1], Wavemaker::Flap { hinge_height: 0.0 });
        assert!(flap.starts_with("time [s],angle [rad]\n0.000000,0.000000000\n"));
    }
}
