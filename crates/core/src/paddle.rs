//! The paddle's resolved law, as gencase writes it to `case.yaml` and the solver evaluates it
//! in f64 (docs/physics.md §8.2, §8.6): the regular Madsen piston law, a sum of components
//! (irregular seas, focused groups, a first-order flap), Goring's solitary-wave piston, or a
//! sampled motion file. Nothing random is recomputed: the components are written out, the
//! file's samples copied into the case directory.

use crate::error::CaseError;
use crate::paddle_file::{Hermite, SignalTable};
use crate::wavegen::{ramp, GoringPaddle};
use crate::waves::PistonLaw;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The kind of wavemaker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PaddleKind {
    /// A piston: the paddle's particles translate in x by the displacement X(t).
    #[default]
    Piston,
    /// A flap: the paddle's particles rotate rigidly about the hinge by the angle theta(t)
    /// (positive: the top towards +x).
    Flap,
}

impl PaddleKind {
    /// True for a piston (the default, left out of `case.yaml`).
    pub fn is_piston(&self) -> bool {
        *self == PaddleKind::Piston
    }
}

/// What the motion was made from (for post: only a `regular` wave has a target height and
/// period for its regular-wave analyses).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionSource {
    /// A regular wave (Madsen's piston law, or Biesel's first-order flap).
    #[default]
    Regular,
    /// An irregular sea state from a spectrum.
    Irregular,
    /// A solitary wave (Goring's piston).
    Solitary,
    /// A focused (NewWave) group.
    Focused,
    /// A motion file.
    File,
}

impl MotionSource {
    /// True for a regular wave (the default, left out of `case.yaml`).
    pub fn is_regular(&self) -> bool {
        *self == MotionSource::Regular
    }
}

/// One component of a paddle signal: displacement `amplitude cos(omega t + phase)` at the
/// still-water level.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalComponent {
    /// Paddle displacement amplitude at the still-water level, a_i / (H/S)_i \[m\].
    pub amplitude: f64,
    /// Angular frequency [rad/s].
    pub omega: f64,
    /// Phase \[rad\].
    pub phase: f64,
}

impl SignalComponent {
    /// The component of [amplitude, omega, phase].
    pub fn of([amplitude, omega, phase]: [f64; 3]) -> Self {
        Self {
            amplitude,
            omega,
            phase,
        }
    }
}

/// A sum of components with ramps (docs/physics.md §8.6.3):
/// `X(t) = F(t) sum_i A_i cos(omega_i t + phi_i)`, `F(t) = f(t) f(duration - t)` (only the
/// start ramp without a duration), the second-order terms added to the sum in the same form
/// (§8.6.8); a flap is driven by `theta = atan(X / lever)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComponentLaw {
    /// The components.
    pub components: Vec<SignalComponent>,
    /// The signal's duration \[s\] (ramped down to rest at its end); none: it runs on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Ramp time at each end \[s\].
    pub ramp_time: f64,
    /// A flap's lever d - l \[m\] (still-water depth less the hinge height): the law is the
    /// angle atan(X / lever); none for a piston (the law is X).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lever: Option<f64>,
    /// The second-order subharmonic correction's terms (docs/physics.md §8.6.8), one per pair
    /// of components, in the components' form: part of the paddle's motion but not of the
    /// linear target wave ([`TargetWave`]); empty (left out of `case.yaml`) for a first-order
    /// signal.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub second_order: Vec<SignalComponent>,
}

impl ComponentLaw {
    /// The resolved law of a wavegen signal: its components, duration and ramp, with a flap's
    /// `lever` (none for a piston).
    pub fn from_signal(sig: &crate::wavegen::PaddleSignal, lever: Option<f64>) -> Self {
        ComponentLaw {
            components: sig
                .components
                .iter()
                .map(|c| SignalComponent::of([c.amplitude, c.omega, c.phase]))
                .collect(),
            duration: Some(sig.duration),
            ramp_time: sig.ramp_time,
            lever,
            second_order: sig
                .second_order
                .iter()
                .map(|c| SignalComponent::of([c.amplitude, c.omega, c.phase]))
                .collect(),
        }
    }

    /// F(t) and F'(t).
    pub fn envelope(&self, t: f64) -> (f64, f64) {
        match self.duration {
            None => ramp(t, self.ramp_time),
            Some(d) => {
                if t <= 0.0 || t >= d {
                    return (0.0, 0.0);
                }
                let (a, da) = ramp(t, self.ramp_time);
                let (b, db) = ramp(d - t, self.ramp_time);
                (a * b, da * b - a * db)
            }
        }
    }

    /// The displacement X(t) at the still-water level and its derivative.
    pub fn displacement(&self, t: f64) -> (f64, f64) {
        let (f, df) = self.envelope(t);
        if f == 0.0 && df == 0.0 {
            return (0.0, 0.0);
        }
        let (mut x, mut dx) = (0.0, 0.0);
        for c in self.components.iter().chain(&self.second_order) {
            let th = c.omega * t + c.phase;
            x += c.amplitude * th.cos();
            dx -= c.amplitude * c.omega * th.sin();
        }
        (f * x, df * x + f * dx)
    }

    /// The law's value (X, or the flap's angle) and its derivative.
    pub fn eval(&self, t: f64) -> (f64, f64) {
        let (x, dx) = self.displacement(t);
        match self.lever {
            None => (x, dx),
            Some(l) => {
                let r = x / l;
                (r.atan(), dx / l / (1.0 + r * r))
            }
        }
    }

    /// A bound of |X|: sum |A_i| \[m\], the second-order terms included.
    pub fn bound(&self) -> f64 {
        self.components
            .iter()
            .chain(&self.second_order)
            .map(|c| c.amplitude.abs())
            .sum()
    }
}

/// Goring's solitary-wave piston (docs/physics.md §8.6.4), starting at `start`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SolitaryLaw {
    /// Wave height H \[m\].
    pub height: f64,
    /// Still-water depth d \[m\].
    pub depth: f64,
    /// Gravity [m/s^2].
    pub g: f64,
    /// Half-range of the phase variable (3.8, Goring's).
    pub xi_edge: f64,
    /// When the motion starts \[s\].
    pub start: f64,
}

impl SolitaryLaw {
    /// The paddle (the parameters were checked by gencase and by `validate`).
    pub fn paddle(&self) -> Result<GoringPaddle, crate::wavegen::WaveGenError> {
        GoringPaddle::with_edge(self.height, self.depth, self.g, self.xi_edge)
    }
}

/// A motion file's samples, copied into the case directory, with a start ramp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileLaw {
    /// The samples' CSV file, relative to the case directory.
    pub file: PathBuf,
    /// The start ramp \[s\] (0: none): the law is f(t) s(t).
    pub ramp_time: f64,
}

/// The resolved law of the paddle's one degree of freedom: the displacement X(t) \[m\] of a
/// piston or the angle theta(t) \[rad\] of a flap.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum PaddleLaw {
    /// Madsen's piston law (docs/physics.md §8.2), evaluated as before the other laws existed.
    Regular(PistonLaw),
    /// A sum of components (irregular, focused, a regular flap).
    Components(ComponentLaw),
    /// Goring's solitary-wave piston.
    Solitary(SolitaryLaw),
    /// A sampled motion.
    File(FileLaw),
}

/// A law ready to evaluate (the file's samples loaded).
#[derive(Debug, Clone, PartialEq)]
pub enum Drive {
    /// [`PaddleLaw::Regular`].
    Regular(PistonLaw),
    /// [`PaddleLaw::Components`].
    Components(ComponentLaw),
    /// [`PaddleLaw::Solitary`]: the paddle and its start.
    Solitary(GoringPaddle, f64),
    /// [`PaddleLaw::File`]: the interpolant and the ramp time.
    File(Hermite, f64),
}

/// Active absorption at a piston (AWAS-type, docs/physics.md §8.8), as gencase resolves it
/// into `case.yaml`: the paddle's velocity is corrected by
/// `sqrt(g/d) (eta_target - eta_measured)` with the elevation measured `offset` in front of
/// its face, less a drift term `-x_c / drift` on the correction's own displacement x_c.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Absorption {
    /// Distance of the measuring point in front of the paddle's face \[m\].
    pub offset: f64,
    /// Time between two measurements \[s\].
    pub interval: f64,
    /// Time constant of the first-order low-pass filter on the elevation error \[s\] (0: none).
    pub filter: f64,
    /// Time constant of the drift correction \[s\].
    pub drift: f64,
    /// The largest displacement of the correction either way \[m\].
    pub max_stroke: f64,
    /// The celerity with which a reflected wave travels from the measuring point to the
    /// paddle \[m/s\] (the measurement is applied `offset / celerity` later, less the
    /// filter's and the sampling's own delays).
    pub celerity: f64,
}

impl Absorption {
    /// Every number finite and positive (the filter may be 0): `Err((field, message))`, the
    /// field relative to `paddle.absorption`.
    pub fn check(&self) -> Result<(), (String, String)> {
        for (name, v, zero_ok) in [
            ("offset", self.offset, false),
            ("interval", self.interval, false),
            ("filter", self.filter, true),
            ("drift", self.drift, false),
            ("max_stroke", self.max_stroke, false),
            ("celerity", self.celerity, false),
        ] {
            let ok = v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0));
            if !ok {
                let bound = if zero_ok { ">= 0" } else { "> 0" };
                return Err((
                    name.to_string(),
                    format!("must be a finite number {bound}, got {v}"),
                ));
            }
        }
        Ok(())
    }

    /// How long after a measurement its correction acts \[s\]: the reflected wave's travel
    /// time from the measuring point to the paddle, less the filter's time constant and half
    /// a sampling interval (the delays the measurement already carries), at least 0.
    pub fn delay(&self) -> f64 {
        (self.offset / self.celerity - self.filter - 0.5 * self.interval).max(0.0)
    }
}

/// The elevation a piston's law means to make, in linear (second-order for Madsen's
/// second-order law) progressive-wave theory, for active absorption's target: the
/// evanescent near field left out.
#[derive(Debug, Clone, PartialEq)]
pub enum TargetWave {
    /// Madsen's law: height H = S0 m1(kd) and, for a second-order law, Stokes' bound
    /// harmonic; `eta = f(t) (H/2 cos(theta) + a2 cos(2 theta))`, `theta = omega t + phase - k x`.
    Regular {
        /// The law.
        law: PistonLaw,
        /// Its linear wave.
        wave: crate::waves::LinearWave,
        /// Its height \[m\].
        height: f64,
    },
    /// A sum of components: `eta = F(t) sum_i a_i cos(omega_i t + phi_i + pi/2 - k_i x)`,
    /// `a_i = A_i m1(k_i d)`; with the law's second-order correction, plus the pairs' bound
    /// long waves (docs/physics.md §8.6.8).
    Components {
        /// The law (its envelope).
        law: ComponentLaw,
        /// Per component: elevation amplitude a_i \[m\] and wavenumber k_i [1/m].
        waves: Vec<(f64, f64)>,
        /// Per pair (n, m), omega_n > omega_m, for a law with a second-order correction (else
        /// empty): the bound long wave `b cos(w t + p - q x)` as `[b, w, p, q]`, b = G a_n a_m
        /// \[m\], w = omega_n - omega_m, p = phi_n - phi_m, q = k_n - k_m.
        bound: Vec<[f64; 4]>,
    },
    /// Goring's solitary wave and its start time.
    Solitary(GoringPaddle, f64),
}

impl TargetWave {
    /// The target of `law` on still-water `depth` under gravity `g` (a flap's components
    /// through Biesel's flap transfer function, its hinge at `depth - lever`); none for a
    /// motion file (no wave theory behind it).
    pub fn new(law: &PaddleLaw, depth: f64, g: f64) -> Option<Self> {
        use crate::waves::{piston_transfer, wavenumber, LinearWave};
        match law {
            PaddleLaw::Regular(l) => {
                let wave = LinearWave::new(2.0 * std::f64::consts::PI / l.omega, depth, g);
                let height = l.stroke * piston_transfer(wave.kd());
                Some(TargetWave::Regular {
                    law: *l,
                    wave,
                    height,
                })
            }
            PaddleLaw::Components(c) => {
                let wm = match c.lever {
                    None => crate::wavegen::Wavemaker::Piston,
                    Some(l) => crate::wavegen::Wavemaker::Flap {
                        hinge_height: depth - l,
                    },
                };
                let waves: Vec<(f64, f64)> = c
                    .components
                    .iter()
                    .map(|s| {
                        let k = wavenumber(s.omega, depth, g);
                        (s.amplitude * wm.height_over_stroke(k, depth), k)
                    })
                    .collect();
                let bound = if c.second_order.is_empty() {
                    Vec::new()
                } else {
                    bound_waves(&c.components, &waves, depth, g)
                };
                Some(TargetWave::Components {
                    law: c.clone(),
                    waves,
                    bound,
                })
            }
            PaddleLaw::Solitary(s) => s.paddle().ok().map(|p| TargetWave::Solitary(p, s.start)),
            _ => None,
        }
    }

    /// A component law's wave components: (angular frequency [rad/s], elevation amplitude
    /// a_i \[m\]); none for the other laws.
    pub fn components(&self) -> Option<Vec<(f64, f64)>> {
        match self {
            TargetWave::Components { law, waves, .. } => Some(
                law.components
                    .iter()
                    .zip(waves)
                    .map(|(c, (a, _))| (c.omega, *a))
                    .collect(),
            ),
            _ => None,
        }
    }

    /// The target elevation at `x` \[m\] from the paddle's face at rest, time `t` \[s\].
    pub fn eta(&self, x: f64, t: f64) -> f64 {
        match self {
            TargetWave::Regular { law, wave, height } => {
                let f = ramp(t, law.ramp_time).0;
                let th = law.omega * t + law.phase - wave.k * x;
                let eta = if law.e2 == 0.0 {
                    0.5 * height * th.cos()
                } else {
                    crate::waves::stokes2_eta(*height, wave, th)
                };
                f * eta
            }
            TargetWave::Components { law, waves, bound } => {
                let f = law.envelope(t).0;
                if f == 0.0 {
                    return 0.0;
                }
                let sum: f64 = law
                    .components
                    .iter()
                    .zip(waves)
                    .map(|(c, (a, k))| {
                        a * (c.omega * t + c.phase + std::f64::consts::FRAC_PI_2 - k * x).cos()
                    })
                    .sum();
                let long: f64 = bound
                    .iter()
                    .map(|[b, w, p, q]| b * (w * t + p - q * x).cos())
                    .sum();
                f * (sum + long)
            }
            TargetWave::Solitary(p, start) => p.eta(x, t - start),
        }
    }
}

/// The bound long waves of every pair of `components` (with their elevation amplitudes and
/// wavenumbers `waves`) on `depth` under `g`, as [`TargetWave::Components`] holds them.
fn bound_waves(
    components: &[SignalComponent],
    waves: &[(f64, f64)],
    depth: f64,
    g: f64,
) -> Vec<[f64; 4]> {
    use crate::wavegen::subharmonic::{bound_long_wave, difference_pairs};
    difference_pairs(|i| components[i].omega, components.len())
        .map(|(n, m)| {
            let (cn, cm) = (&components[n], &components[m]);
            let ((an, kn), (am, km)) = (waves[n], waves[m]);
            let b = bound_long_wave(cn.omega, kn, cm.omega, km, depth, g);
            [b.elevation * an * am, b.omega, cn.phase - cm.phase, b.k]
        })
        .collect()
}

impl Drive {
    /// Prepares `law`; a file law reads its samples from `case_dir` (`value_name` names
    /// their column in messages).
    pub fn new(law: &PaddleLaw, case_dir: &Path) -> Result<Self, CaseError> {
        Ok(match law {
            PaddleLaw::Regular(l) => Drive::Regular(*l),
            PaddleLaw::Components(c) => Drive::Components(c.clone()),
            PaddleLaw::Solitary(s) => {
                let p = s.paddle().map_err(|e| {
                    CaseError::whole_file(&case_dir.join("case.yaml"), format!("paddle: {e}"))
                })?;
                Drive::Solitary(p, s.start)
            }
            PaddleLaw::File(f) => {
                let t = SignalTable::read(&case_dir.join(&f.file), "value")?;
                Drive::File(Hermite::new(&t.t, &t.v), f.ramp_time)
            }
        })
    }

    /// The law's value at `t` [m or rad].
    pub fn position(&self, t: f64) -> f64 {
        match self {
            Drive::Regular(l) => l.position(t),
            Drive::Components(c) => c.eval(t).0,
            Drive::Solitary(p, t0) => p.position(t - t0),
            Drive::File(h, r) => ramp(t, *r).0 * h.value(t),
        }
    }

    /// The law's rate at `t` [m/s or rad/s], the exact derivative of [`Drive::position`].
    pub fn velocity(&self, t: f64) -> f64 {
        match self {
            Drive::Regular(l) => l.velocity(t),
            Drive::Components(c) => c.eval(t).1,
            Drive::Solitary(p, t0) => p.velocity(t - t0),
            Drive::File(h, r) => {
                let (f, df) = ramp(t, *r);
                df * h.value(t) + f * h.slope(t)
            }
        }
    }
}

impl PaddleLaw {
    /// The range [lowest, highest] the law's value can take (a bound for the component sums;
    /// the file's samples exactly, since its interpolant stays between them), given the
    /// file's samples for a file law.
    pub fn range(&self, samples: Option<&SignalTable>) -> [f64; 2] {
        match self {
            PaddleLaw::Regular(l) => [-l.max_excursion(), l.max_excursion()],
            PaddleLaw::Components(c) => {
                let b = match c.lever {
                    None => c.bound(),
                    Some(l) => (c.bound() / l).atan(),
                };
                [-b, b]
            }
            PaddleLaw::Solitary(s) => [0.0, s.paddle().map_or(f64::NAN, |p| p.stroke)],
            PaddleLaw::File(_) => samples.map_or([f64::NAN; 2], |t| {
                t.v.iter()
                    .fold([0.0f64, 0.0f64], |[a, b], &v| [a.min(v), b.max(v)])
            }),
        }
    }

    /// The start ramp's duration \[s\] (post's steady window; 0 for a solitary wave).
    pub fn ramp_time(&self) -> f64 {
        match self {
            PaddleLaw::Regular(l) => l.ramp_time,
            PaddleLaw::Components(c) => c.ramp_time,
            PaddleLaw::Solitary(_) => 0.0,
            PaddleLaw::File(f) => f.ramp_time,
        }
    }

    /// Every number finite (and the lengths positive): `Err((field, message))`, the field
    /// relative to `paddle.law`.
    pub fn check(&self) -> Result<(), (String, String)> {
        // `v` must be finite and meet `ok` (the bound `what` names, for the message)
        let need = |name: &str, v: f64, ok: bool, what: &str| {
            if v.is_finite() && ok {
                Ok(())
            } else {
                Err((
                    name.to_string(),
                    format!("must be a finite number{what}, got {v}"),
                ))
            }
        };
        let finite = |name: &str, v: f64| need(name, v, true, "");
        let positive = |name: &str, v: f64| need(name, v, v > 0.0, " > 0");
        let non_negative = |name: &str, v: f64| need(name, v, v >= 0.0, " >= 0");
        match self {
            PaddleLaw::Regular(l) => {
                for (f, v) in crate::named_fields!(l; stroke, e2, omega, phase) {
                    finite(f, v)?;
                }
                non_negative("ramp_time", l.ramp_time)?;
            }
            PaddleLaw::Components(c) => {
                if c.components.is_empty() {
                    return Err(("components".into(), "the law has no component".into()));
                }
                for s in &c.components {
                    finite("components.amplitude", s.amplitude)?;
                    positive("components.omega", s.omega)?;
                    finite("components.phase", s.phase)?;
                }
                for s in &c.second_order {
                    finite("second_order.amplitude", s.amplitude)?;
                    positive("second_order.omega", s.omega)?;
                    finite("second_order.phase", s.phase)?;
                }
                if let Some(d) = c.duration {
                    positive("duration", d)?;
                }
                non_negative("ramp_time", c.ramp_time)?;
                if let Some(l) = c.lever {
                    positive("lever", l)?;
                }
            }
            PaddleLaw::Solitary(s) => {
                non_negative("start", s.start)?;
                s.paddle()
                    .map_err(|e| ("height".to_string(), e.to_string()))?;
            }
            PaddleLaw::File(f) => {
                let inside = !f.file.as_os_str().is_empty()
                    && f.file
                        .components()
                        .all(|c| matches!(c, std::path::Component::Normal(_)));
                if !inside {
                    return Err((
                        "file".into(),
                        format!(
                            "`{}` must be a file name inside the case directory",
                            f.file.display()
                        ),
                    ));
                }
                non_negative("ramp_time", f.ramp_time)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wavegen::{discretise, Jonswap, PaddleSignal, Spacing, Wavemaker};

    /// A JONSWAP sea (`hs`, `tp`, gamma 3.3) cut into `n` equal-frequency components over
    /// `band` [Hz] (`seed`), in water `d` deep, as the signal of a piston and of a flap hinged
    /// `hinge` above the bed (`duration`, `ramp` [s]), each with its lever (None, d - hinge).
    #[allow(clippy::too_many_arguments)]
    fn piston_and_flap(
        (hs, tp): (f64, f64),
        band: [f64; 2],
        n: usize,
        seed: u64,
        (d, g): (f64, f64),
        hinge: f64,
        (duration, ramp): (f64, f64),
    ) -> Vec<(Wavemaker, PaddleSignal, Option<f64>)> {
        let s = Jonswap::new(hs, tp, 3.3).unwrap();
        let comps = discretise(&s, band[0], band[1], n, Spacing::EqualFrequency, seed).unwrap();
        [
            Wavemaker::Piston,
            Wavemaker::Flap {
                hinge_height: hinge,
            },
        ]
        .into_iter()
        .map(|wm| {
            let sig = PaddleSignal::new(&comps, wm, d, g, duration, ramp).unwrap();
            let lever = match wm {
                Wavemaker::Piston => None,
                Wavemaker::Flap { hinge_height } => Some(d - hinge_height),
            };
            (wm, sig, lever)
        })
        .collect()
    }

    #[test]
    fn the_target_wave_is_the_generators_own() {
        let (d, g) = (0.7, 9.81);
        // components: wavegen's far-field elevation on the envelope's plateau
        for (wm, sig, lever) in
            piston_and_flap((0.1, 1.3), [0.4, 2.0], 40, 7, (d, g), 0.1, (30.0, 2.0))
        {
            let law = PaddleLaw::Components(ComponentLaw::from_signal(&sig, lever));
            let target = TargetWave::new(&law, d, g).unwrap();
            for i in 0..100 {
                let (x, t) = (0.05 * i as f64, 5.0 + 0.21 * i as f64);
                let e = target.eta(x, t);
                assert!((e - sig.eta(x, t)).abs() < 1e-12, "{wm:?} x {x} t {t}");
            }
            let amps = target.components().unwrap();
            for (a, c) in amps.iter().zip(&sig.components) {
                assert!((a.1 - c.wave_amplitude).abs() < 1e-12 && a.0 == c.omega);
            }
        }
        // Madsen's law: Stokes' second-order wave, in phase with the paddle's velocity
        let l = PistonLaw::madsen(0.1, 1.5, d, g, 2, 0.3, 1.0);
        let target = TargetWave::new(&PaddleLaw::Regular(l), d, g).unwrap();
        let wave = crate::waves::LinearWave::new(1.5, d, g);
        let t = 4.1;
        let th = l.omega * t + 0.3 - wave.k * 0.5;
        let want = crate::waves::stokes2_eta(0.1, &wave, th);
        assert!((target.eta(0.5, t) - want).abs() < 1e-12);
        // the crest at the paddle comes with the paddle's forward velocity peak
        let first = PistonLaw::madsen(0.1, 1.5, d, g, 1, 0.0, 0.0);
        let tf = TargetWave::new(&PaddleLaw::Regular(first), d, g).unwrap();
        assert!((tf.eta(0.0, 0.0) - 0.05).abs() < 1e-12 && first.velocity(0.0) > 0.0);
        // Goring's wave
        let sol = SolitaryLaw {
            height: 0.1,
            depth: d,
            g,
            xi_edge: 3.8,
            start: 1.0,
        };
        let p = sol.paddle().unwrap();
        let target = TargetWave::new(&PaddleLaw::Solitary(sol), d, g).unwrap();
        assert_eq!(target.eta(0.3, 2.5), p.eta(0.3, 1.5));
        // a motion file has no target
        let file = PaddleLaw::File(FileLaw {
            file: "s.csv".into(),
            ramp_time: 0.0,
        });
        assert!(TargetWave::new(&file, d, g).is_none());
    }

    /// With the second-order correction the target adds each pair's bound long wave
    /// `G a_n a_m cos((omega_n - omega_m) t + phi_n - phi_m - (k_n - k_m) x)` to wavegen's
    /// linear elevation (to 1e-12 m), for a piston and a flap; the correction's terms move the
    /// paddle but are not taken for free waves.
    #[test]
    fn the_target_adds_the_bound_long_waves_of_a_second_order_law() {
        use crate::wavegen::subharmonic::bound_long_wave;
        let (d, g) = (0.5, 9.81);
        for (wm, sig, lever) in
            piston_and_flap((0.08, 1.6), [0.4, 1.2], 6, 4, (d, g), 0.05, (40.0, 3.0))
        {
            let sig = sig.with_second_order(g).unwrap();
            let law = ComponentLaw::from_signal(&sig, lever);
            assert_eq!(law.second_order.len(), 15);
            let target = TargetWave::new(&PaddleLaw::Components(law.clone()), d, g).unwrap();
            for i in 0..40 {
                let (x, t) = (0.13 * i as f64, 5.0 + 0.61 * i as f64);
                let mut long = 0.0;
                for (a, n) in sig.components.iter().enumerate() {
                    for m in &sig.components[..a] {
                        let (n, m) = if n.omega > m.omega { (n, m) } else { (m, n) };
                        let b = bound_long_wave(n.omega, n.k, m.omega, m.k, d, g);
                        let th = (n.omega - m.omega) * t + n.phase - m.phase - (n.k - m.k) * x;
                        long += b.elevation * n.wave_amplitude * m.wave_amplitude * th.cos();
                    }
                }
                let want = sig.eta(x, t) + long;
                assert!(
                    (target.eta(x, t) - want).abs() < 1e-12,
                    "{wm:?} x {x} t {t}"
                );
            }
            assert_eq!(target.components().unwrap().len(), 6);
            let (x, dx) = law.displacement(20.0);
            assert!((x - sig.displacement(20.0)).abs() < 1e-12 && dx.is_finite());
        }
    }

    #[test]
    fn regular_round_trips_with_its_tag() {
        let law = PaddleLaw::Regular(PistonLaw::madsen(0.2, 1.31, 1.4, 9.81, 2, 0.0, 1.0));
        let text = serde_norway::to_string(&law).unwrap();
        assert!(text.starts_with("type: regular"), "{text}");
        let back: PaddleLaw = serde_norway::from_str(&text).unwrap();
        assert_eq!(back, law);
        // unknown fields are refused inside the variant
        let bad = text.replace("stroke", "strok");
        assert!(serde_norway::from_str::<PaddleLaw>(&bad).is_err());
        let PaddleLaw::Regular(l) = law else { panic!() };
        let d = Drive::new(&law, Path::new(".")).unwrap();
        for i in 0..50 {
            let t = i as f64 * 0.077;
            assert_eq!(d.position(t), l.position(t));
            assert_eq!(d.velocity(t), l.velocity(t));
        }
    }

    #[test]
    fn components_are_wavegens_signal_and_its_derivative() {
        let s = Jonswap::new(0.1, 1.3, 3.3).unwrap();
        let comps = discretise(&s, 0.4, 2.0, 40, Spacing::EqualFrequency, 7).unwrap();
        let sig = PaddleSignal::new(&comps, Wavemaker::Piston, 0.7, 9.81, 30.0, 2.0).unwrap();
        let law = ComponentLaw::from_signal(&sig, None);
        for i in 0..600 {
            let t = i as f64 * 0.0513;
            let (x, dx) = law.eval(t);
            assert!((x - sig.displacement(t)).abs() < 1e-12, "t {t}");
            let fd = (law.eval(t + 1e-6).0 - law.eval(t - 1e-6).0) / 2e-6;
            assert!((dx - fd).abs() < 1e-6, "t {t}: {dx} vs {fd}");
        }
        // the flap's angle and its rate
        let flap = ComponentLaw {
            lever: Some(0.5),
            ..law
        };
        let t = 10.3;
        let (th, dth) = flap.eval(t);
        assert!((th - (sig.displacement(t) / 0.5).atan()).abs() < 1e-12);
        let fd = (flap.eval(t + 1e-6).0 - flap.eval(t - 1e-6).0) / 2e-6;
        assert!((dth - fd).abs() < 1e-6);
    }
}
