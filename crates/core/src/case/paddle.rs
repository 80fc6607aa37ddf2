//! The paddle of the `flume:` section (`flume.paddle`): a piston or a flap, driven by a
//! generated wave (regular, irregular, solitary, focused) or by a motion file
//! (docs/case_format.md, docs/physics.md §8.2 and §8.6), and its checks.

use super::CaseError;
pub use crate::paddle::PaddleKind;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The paddle and what drives it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaddleSpec {
    /// Paddle height above the bed [m].
    pub height: f64,
    /// Piston (default) or flap.
    #[serde(default)]
    pub kind: PaddleKind,
    /// A flap's hinge height above the bed [m] (negative: below the bed); below the
    /// still-water level.
    #[serde(default)]
    pub hinge: Option<f64>,
    /// What drives the paddle: a generated `wave` (default) or a motion `file`.
    #[serde(default)]
    pub motion: MotionKind,
    /// The wave to generate (`motion: wave`).
    #[serde(default)]
    pub wave: Option<WaveSpec>,
    /// The motion file (`motion: file`), relative to the case file: columns time [s] and
    /// displacement [m] (piston) or angle [rad] (flap).
    #[serde(default)]
    pub file: Option<PathBuf>,
    /// The start ramp of a motion file [s] (default 0: none).
    #[serde(default)]
    pub ramp: Option<f64>,
    /// Active absorption at the piston (`absorption: {}` for the defaults).
    #[serde(default)]
    pub absorption: Option<AbsorptionSpec>,
}

/// Active absorption at a piston (AWAS-type, docs/physics.md §8.8): every key has a default.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AbsorptionSpec {
    /// Distance of the measuring point in front of the paddle's face [m] (default d/2).
    #[serde(default)]
    pub offset: Option<f64>,
    /// Time between measurements [s] (default T/50, T the wave's period).
    #[serde(default)]
    pub interval: Option<f64>,
    /// Time constant of the low-pass filter on the measured error [s] (default 0: none).
    #[serde(default)]
    pub filter: Option<f64>,
    /// Time constant of the drift correction [s] (default 5 T).
    #[serde(default)]
    pub drift: Option<f64>,
    /// The correction's largest displacement either way [m] (default: the law's own travel).
    #[serde(default)]
    pub max_stroke: Option<f64>,
}

/// What drives the paddle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// A wave generated from `paddle.wave`.
    #[default]
    Wave,
    /// Samples from `paddle.file`.
    File,
}

/// The kind of wave to generate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaveKind {
    /// A regular wave: Madsen's piston law or Biesel's flap (to first or second order).
    #[default]
    Regular,
    /// An irregular sea state from a spectrum.
    Irregular,
    /// A solitary wave (Goring's piston).
    Solitary,
    /// A focused NewWave group.
    Focused,
}

/// The spectrum of an irregular sea or a focused group.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpectrumKind {
    /// JONSWAP with peak enhancement `gamma`.
    #[default]
    Jonswap,
    /// Pierson-Moskowitz (JONSWAP with gamma = 1).
    PiersonMoskowitz,
}

/// How the spectrum's frequency range is cut into components.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpacingKind {
    /// Equal bands; the signal repeats after 1/df.
    #[default]
    EqualFrequency,
    /// Bands of equal variance; the signal does not repeat.
    EqualEnergy,
}

/// The wave to generate. Which keys apply depends on `kind` (docs/case_format.md).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WaveSpec {
    /// regular (default), irregular, solitary or focused.
    #[serde(default)]
    pub kind: WaveKind,
    /// Wave height H [m] (regular, solitary).
    #[serde(default)]
    pub height: Option<f64>,
    /// Wave period T [s] (regular).
    #[serde(default)]
    pub period: Option<f64>,
    /// 1 (linear) or 2 (second order: Madsen's law, or its flap form, docs/physics.md
    /// §8.6.2); default 2 for a piston, 1 for a flap.
    #[serde(default)]
    pub order: Option<u8>,
    /// Phase [rad] (regular).
    #[serde(default)]
    pub phase: Option<f64>,
    /// Ramp duration in periods (regular; default 1).
    #[serde(default)]
    pub ramp_periods: Option<f64>,
    /// The spectrum (irregular, focused; default jonswap).
    #[serde(default)]
    pub spectrum: Option<SpectrumKind>,
    /// Significant wave height Hs = Hm0 [m] (irregular, focused).
    #[serde(default)]
    pub hs: Option<f64>,
    /// Peak period Tp [s] (irregular, focused).
    #[serde(default)]
    pub tp: Option<f64>,
    /// JONSWAP peak enhancement (default 3.3).
    #[serde(default)]
    pub gamma: Option<f64>,
    /// Number of components (default 100 irregular, 64 focused).
    #[serde(default)]
    pub components: Option<usize>,
    /// Seed of the random phases (irregular; default 1).
    #[serde(default)]
    pub seed: Option<u64>,
    /// equal_frequency (default) or equal_energy (irregular).
    #[serde(default)]
    pub spacing: Option<SpacingKind>,
    /// Lowest frequency [Hz] (default 0.5 / Tp).
    #[serde(default)]
    pub f_min: Option<f64>,
    /// Highest frequency [Hz] (default 2.5 / Tp).
    #[serde(default)]
    pub f_max: Option<f64>,
    /// The signal's duration [s] (irregular: required; focused: default 2 focus_t).
    #[serde(default)]
    pub duration: Option<f64>,
    /// Ramp time at each end of the signal [s] (irregular, focused; default 2 Tp).
    #[serde(default)]
    pub ramp: Option<f64>,
    /// Crest amplitude A at the focus [m] (focused).
    #[serde(default)]
    pub amplitude: Option<f64>,
    /// Focus position [m] from the paddle's face at rest (focused).
    #[serde(default)]
    pub focus_x: Option<f64>,
    /// Focus time [s] (focused).
    #[serde(default)]
    pub focus_t: Option<f64>,
    /// When the paddle starts to move [s] (solitary; default 0).
    #[serde(default)]
    pub start: Option<f64>,
    /// The half-range of Goring's phase variable (solitary; default 3.8).
    #[serde(default)]
    pub xi_edge: Option<f64>,
    /// The second-order subharmonic correction against spurious free long waves (irregular,
    /// focused; default false; docs/physics.md §8.6.8).
    #[serde(default)]
    pub second_order: Option<bool>,
}

impl WaveSpec {
    /// The keys given, by name, with the kinds they apply to.
    fn keys(&self) -> Vec<(&'static str, bool, &'static [WaveKind])> {
        use WaveKind::*;
        const R: &[WaveKind] = &[Regular];
        const RS: &[WaveKind] = &[Regular, Solitary];
        const IF: &[WaveKind] = &[Irregular, Focused];
        const I: &[WaveKind] = &[Irregular];
        const F: &[WaveKind] = &[Focused];
        const S: &[WaveKind] = &[Solitary];
        vec![
            ("height", self.height.is_some(), RS),
            ("period", self.period.is_some(), R),
            ("order", self.order.is_some(), R),
            ("phase", self.phase.is_some(), R),
            ("ramp_periods", self.ramp_periods.is_some(), R),
            ("spectrum", self.spectrum.is_some(), IF),
            ("hs", self.hs.is_some(), IF),
            ("tp", self.tp.is_some(), IF),
            ("gamma", self.gamma.is_some(), IF),
            ("components", self.components.is_some(), IF),
            ("seed", self.seed.is_some(), I),
            ("spacing", self.spacing.is_some(), I),
            ("f_min", self.f_min.is_some(), IF),
            ("f_max", self.f_max.is_some(), IF),
            ("duration", self.duration.is_some(), IF),
            ("ramp", self.ramp.is_some(), IF),
            ("amplitude", self.amplitude.is_some(), F),
            ("focus_x", self.focus_x.is_some(), F),
            ("focus_t", self.focus_t.is_some(), F),
            ("start", self.start.is_some(), S),
            ("xi_edge", self.xi_edge.is_some(), S),
            ("second_order", self.second_order.is_some(), IF),
        ]
    }

    /// The required keys of each kind.
    fn required(&self) -> &'static [&'static str] {
        match self.kind {
            WaveKind::Regular => &["height", "period"],
            WaveKind::Irregular => &["hs", "tp", "duration"],
            WaveKind::Solitary => &["height"],
            WaveKind::Focused => &["amplitude", "tp", "focus_x", "focus_t"],
        }
    }

    /// The regular wave's order (default 2 for a piston, 1 for a flap).
    pub fn order_for(&self, kind: PaddleKind) -> u8 {
        self.order.unwrap_or(match kind {
            PaddleKind::Piston => 2,
            PaddleKind::Flap => 1,
        })
    }

    /// The regular wave's ramp in periods (default 1).
    pub fn ramp_periods(&self) -> f64 {
        self.ramp_periods.unwrap_or(1.0)
    }

    /// The regular wave's phase (default 0).
    pub fn phase(&self) -> f64 {
        self.phase.unwrap_or(0.0)
    }

    /// Whether the subharmonic correction is on (default false).
    pub fn second_order(&self) -> bool {
        self.second_order.unwrap_or(false)
    }

    /// The number of components (default 100 irregular, 64 focused).
    pub fn component_count(&self) -> usize {
        self.components.unwrap_or(match self.kind {
            WaveKind::Focused => 64,
            _ => 100,
        })
    }

    /// The JONSWAP gamma (1 for Pierson-Moskowitz).
    pub fn gamma(&self) -> f64 {
        match self.spectrum.unwrap_or_default() {
            SpectrumKind::Jonswap => self.gamma.unwrap_or(3.3),
            SpectrumKind::PiersonMoskowitz => 1.0,
        }
    }

    /// The frequency range [f_min, f_max] [Hz] for peak period `tp`.
    pub fn band(&self, tp: f64) -> [f64; 2] {
        [
            self.f_min.unwrap_or(0.5 / tp),
            self.f_max.unwrap_or(2.5 / tp),
        ]
    }
}

fn kind_name(k: WaveKind) -> &'static str {
    match k {
        WaveKind::Regular => "regular",
        WaveKind::Irregular => "irregular",
        WaveKind::Solitary => "solitary",
        WaveKind::Focused => "focused",
    }
}

impl PaddleSpec {
    /// Checks the paddle on still-water `depth`; errors name the field in `text` of `file`.
    pub fn validate(&self, file: &Path, text: &str, depth: f64) -> Result<(), CaseError> {
        let err = |field: &str, msg: String| Err(CaseError::at_field(file, text, field, msg));
        let positive = |field: &str, v: f64| super::check_positive(file, text, field, v);
        let non_negative = |field: &str, v: f64| super::check_non_negative(file, text, field, v);
        positive("flume.paddle.height", self.height)?;
        match (self.kind, self.hinge) {
            (PaddleKind::Piston, Some(_)) => {
                return err(
                    "flume.paddle.hinge",
                    "a piston has no hinge: set `kind: flap` or remove `hinge`".into(),
                )
            }
            (PaddleKind::Flap, None) => {
                return err(
                    "flume.paddle.kind",
                    "a flap needs `hinge:` (the hinge's height above the bed, m; negative: below the bed)".into(),
                )
            }
            (PaddleKind::Flap, Some(l)) if !l.is_finite() || l >= depth => {
                return err(
                    "flume.paddle.hinge",
                    format!("the hinge ({l} m) must lie below the still-water level (depth {depth} m)"),
                );
            }
            _ => {}
        }
        if let Some(a) = &self.absorption {
            self.validate_absorption(a, file, text)?;
        }
        match self.motion {
            MotionKind::File => {
                if self.file.is_none() {
                    return err(
                        "flume.paddle.motion",
                        "`motion: file` needs `file:` (a CSV of time [s] and displacement [m] or angle [rad], relative to the case file)".into(),
                    );
                }
                if self.wave.is_some() {
                    return err(
                        "flume.paddle.wave",
                        "not used with `motion: file`: remove it, or set `motion: wave`".into(),
                    );
                }
                if let Some(r) = self.ramp {
                    non_negative("flume.paddle.ramp", r)?;
                }
                Ok(())
            }
            MotionKind::Wave => {
                for (key, given) in [("file", self.file.is_some()), ("ramp", self.ramp.is_some())] {
                    if given {
                        return err(
                            &format!("flume.paddle.{key}"),
                            "only used with `motion: file`".into(),
                        );
                    }
                }
                let Some(w) = &self.wave else {
                    return err(
                        "flume.paddle",
                        "missing `wave:` (the wave to generate), or set `motion: file` and `file:`"
                            .into(),
                    );
                };
                self.validate_wave(w, file, text)
            }
        }
    }

    fn validate_absorption(
        &self,
        a: &AbsorptionSpec,
        file: &Path,
        text: &str,
    ) -> Result<(), CaseError> {
        let err = |msg: &str| {
            Err(CaseError::at_field(
                file,
                text,
                "flume.paddle.absorption",
                msg.to_string(),
            ))
        };
        if self.kind == PaddleKind::Flap {
            return err("active absorption is implemented for a piston only: use `kind: piston`, or a damping zone (`damping:`)");
        }
        if self.motion == MotionKind::File {
            return err("active absorption needs the target wave of a generated wave: a motion file has none (use `motion: wave`)");
        }
        let f = |k: &str| format!("flume.paddle.absorption.{k}");
        for (k, v) in crate::named_fields!(a; offset, interval, drift, max_stroke) {
            if let Some(v) = v {
                super::check_positive(file, text, &f(k), v)?;
            }
        }
        if let Some(v) = a.filter {
            super::check_non_negative(file, text, &f("filter"), v)?;
        }
        Ok(())
    }

    fn validate_wave(&self, w: &WaveSpec, file: &Path, text: &str) -> Result<(), CaseError> {
        let err = |field: &str, msg: String| Err(CaseError::at_field(file, text, field, msg));
        let f = |k: &str| format!("flume.paddle.wave.{k}");
        let positive = |k: &str, v: Option<f64>| match v {
            Some(v) => super::check_positive(file, text, &f(k), v),
            None => Ok(()),
        };
        let kind = kind_name(w.kind);
        for (key, given, kinds) in w.keys() {
            if given && !kinds.contains(&w.kind) {
                let list: Vec<&str> = kinds.iter().map(|k| kind_name(*k)).collect();
                return err(
                    &f(key),
                    format!(
                        "applies to {} waves only, this wave is `kind: {kind}`",
                        list.join(" and ")
                    ),
                );
            }
        }
        for key in w.required() {
            let given = w.keys().iter().any(|(k, g, _)| k == key && *g);
            if !given {
                return err(
                    "flume.paddle.wave",
                    format!("a {kind} wave needs `{key}:` (docs/case_format.md)"),
                );
            }
        }
        let named = crate::named_fields!(w;
            height, period, hs, tp, duration, amplitude, f_min, f_max, xi_edge);
        for (k, v) in named {
            positive(k, v)?;
        }
        for (k, v) in crate::named_fields!(w; ramp_periods, ramp, start, focus_t) {
            if let Some(v) = v {
                super::check_non_negative(file, text, &f(k), v)?;
            }
        }
        for (k, v) in crate::named_fields!(w; phase, focus_x) {
            if matches!(v, Some(x) if !x.is_finite()) {
                return err(&f(k), "must be a finite number".into());
            }
        }
        if let Some(g) = w.gamma {
            if !(g.is_finite() && (1.0..=20.0).contains(&g)) {
                return err(&f("gamma"), format!("must be in [1, 20], got {g}"));
            }
            if w.spectrum == Some(SpectrumKind::PiersonMoskowitz) {
                return err(
                    &f("gamma"),
                    "not used by pierson_moskowitz (gamma = 1): remove it or use jonswap".into(),
                );
            }
        }
        if w.components == Some(0) {
            return err(&f("components"), "needs at least one component".into());
        }
        if let Some(n) = w.components {
            if n > 100_000 {
                return err(&f("components"), format!("{n} components: at most 100000"));
            }
        }
        let most = crate::wavegen::subharmonic::MAX_SECOND_ORDER_COMPONENTS;
        if w.second_order() && w.component_count() > most {
            let n = w.component_count();
            let key = if w.components.is_some() {
                "components"
            } else {
                "second_order"
            };
            return err(
                &f(key),
                format!("`second_order: true` adds a term per pair of components: at most {most} components, got {n}"),
            );
        }
        let order = w.order_for(self.kind);
        if !matches!(order, 1 | 2) {
            return err(&f("order"), format!("must be 1 or 2, got {order}"));
        }
        if self.kind == PaddleKind::Flap && w.kind == WaveKind::Solitary {
            return err(
                &f("kind"),
                "Goring's solitary wave is a piston motion: use `kind: piston`".into(),
            );
        }
        if let Some(tp) = w.tp {
            let [lo, hi] = w.band(tp);
            if lo >= hi {
                return err(
                    &f("f_max"),
                    format!("the frequency range needs f_min < f_max, got [{lo}, {hi}] Hz"),
                );
            }
        }
        if let (Some(d), Some(r)) = (w.duration, w.ramp) {
            if 2.0 * r > d {
                return err(
                    &f("ramp"),
                    format!("the two ramps (2 x {r} s) do not fit in the duration ({d} s)"),
                );
            }
        }
        Ok(())
    }
}
