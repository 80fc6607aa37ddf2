//! The paddle's motion from `flume.paddle` (docs/physics.md §8.2, §8.6): the resolved law for
//! `case.yaml`, the signal written to the case directory (`paddle_signal.csv`), the range of
//! the paddle's travel for the stroke checks, and the resolution checks of the generated
//! waves.

use flume_core::case::{
    CaseError, FlumeSpec, MotionKind, PaddleKind, SpacingKind, SpectrumKind, WaveKind, WaveSpec,
};
use flume_core::paddle::{
    Absorption, ComponentLaw, FileLaw, MotionSource, PaddleLaw, SignalComponent, SolitaryLaw,
};
use flume_core::paddle_file::SignalTable;
use flume_core::resolve::PaddleMotion;
use flume_core::wavegen::{
    self, discretise, signal_csv, FocusedGroup, GoringPaddle, Jonswap, PaddleSignal, Spacing,
    Wavemaker,
};
use flume_core::waves::{validity_warnings, wavenumber, LinearWave, PistonLaw};
use std::f64::consts::{FRAC_PI_2, PI};
use std::path::Path;

/// The name of the paddle's signal in the case directory.
pub const SIGNAL_FILE: &str = "paddle_signal.csv";

/// The sampling interval of the written signal \[s\].
pub const SIGNAL_DT: f64 = 0.01;

/// The shortest wavelength at the peak period, in dp, and the lowest wave height, in dp, that
/// gencase accepts for a generated irregular, focused or solitary wave (docs/physics.md
/// §8.6.7).
pub const MIN_WAVELENGTH_DP: f64 = 20.0;
/// See [`MIN_WAVELENGTH_DP`].
pub const MIN_HEIGHT_DP: f64 = 3.0;

/// The paddle's motion and what goes with it.
#[derive(Debug, Clone)]
pub struct Motion {
    /// The resolved motion.
    pub paddle: PaddleMotion,
    /// The signal's CSV text for the case directory (irregular, focused, solitary, file).
    pub signal: Option<String>,
    /// The law's range [lowest, highest] (m for a piston, rad for a flap).
    pub range: [f64; 2],
    /// The field a stroke error names, and (for a file) the rows of its extremes: (line of
    /// the lowest, line of the highest) in the motion file.
    pub stroke_field: StrokeField,
    /// Warnings for the user.
    pub warnings: Vec<String>,
    /// The wave's height (or 0) for the H/dp warning, and the period for the wavelength one.
    pub height: f64,
    /// See `height`.
    pub period: f64,
}

/// Where a stroke that does not fit is reported.
#[derive(Debug, Clone)]
pub enum StrokeField {
    /// A field of the case file.
    Case(String),
    /// The motion file, its column and the lines of the lowest and highest rows.
    File(std::path::PathBuf, String, [usize; 2]),
}

impl StrokeField {
    /// The error at the forward (`forward`) or back end of the stroke.
    pub fn error(&self, file: &Path, text: &str, forward: bool, msg: String) -> CaseError {
        match self {
            StrokeField::Case(f) => CaseError::at_field(file, text, f, msg),
            StrokeField::File(p, col, lines) => CaseError {
                file: p.clone(),
                line: Some(lines[usize::from(forward)]),
                column: Some(2),
                field: col.clone(),
                message: msg,
            },
        }
    }
}

fn wavemaker(f: &FlumeSpec) -> Wavemaker {
    match f.paddle.kind {
        PaddleKind::Piston => Wavemaker::Piston,
        PaddleKind::Flap => Wavemaker::Flap {
            hinge_height: f.paddle.hinge.unwrap_or(0.0),
        },
    }
}

/// What every kind's compilation needs.
struct Ctx<'a> {
    f: &'a FlumeSpec,
    dp: f64,
    g: f64,
    file: &'a Path,
    text: &'a str,
    wm: Wavemaker,
    lever: Option<f64>,
}

impl Ctx<'_> {
    fn field(k: &str) -> String {
        format!("flume.paddle.wave.{k}")
    }

    fn err(&self, k: &str, msg: String) -> CaseError {
        CaseError::at_field(self.file, self.text, &Self::field(k), msg)
    }

    fn wg(&self, k: &str, e: wavegen::WaveGenError) -> CaseError {
        self.err(k, e.to_string())
    }

    /// The resolved motion with the linear wave of `period`.
    fn base(&self, source: MotionSource, law: PaddleLaw, height: f64, period: f64) -> PaddleMotion {
        let p = &self.f.paddle;
        let wave = LinearWave::new(period, self.f.depth, self.g);
        PaddleMotion {
            x0: 0.0,
            kind: p.kind,
            hinge: p.hinge,
            source,
            law,
            wave_height: height,
            period,
            depth: self.f.depth,
            wavelength: wave.length,
            k: wave.k,
            absorption: None,
        }
    }

    /// A motion of `law` from `source`, its stroke reported at wave field `key`.
    fn motion(
        &self,
        source: MotionSource,
        law: PaddleLaw,
        (height, period): (f64, f64),
        key: &str,
        signal: Option<String>,
    ) -> Motion {
        let range = law.range(None);
        Motion {
            paddle: self.base(source, law, height, period),
            signal,
            range,
            stroke_field: StrokeField::Case(Self::field(key)),
            warnings: Vec::new(),
            height,
            period,
        }
    }

    /// The resolution rule (docs/physics.md §8.6.7): a wavelength `length` (at `what`, field
    /// `lk`) under [`MIN_WAVELENGTH_DP`] dp or a height (field `k`) under [`MIN_HEIGHT_DP`] dp.
    fn check_resolution(
        &self,
        k: &str,
        height: f64,
        what: &str,
        length: f64,
        lk: &str,
    ) -> Result<(), CaseError> {
        let dp = self.dp;
        // a rounding's slack: H = 3 dp written as 0.075 at dp 0.025 passes
        let dp_less = dp * (1.0 - 1e-9);
        if length < MIN_WAVELENGTH_DP * dp_less {
            return Err(self.err(
                lk,
                format!(
                    "the wavelength at {what} ({length:.3} m) is under {MIN_WAVELENGTH_DP} dp ({:.3} m): the flume cannot resolve it at dp = {dp} m; use a smaller dp or a longer period",
                    MIN_WAVELENGTH_DP * dp
                ),
            ));
        }
        if height < MIN_HEIGHT_DP * dp_less {
            return Err(self.err(
                k,
                format!(
                    "the wave height ({height} m) is under {MIN_HEIGHT_DP} dp ({:.3} m): the flume cannot resolve it at dp = {dp} m; use a smaller dp",
                    MIN_HEIGHT_DP * dp
                ),
            ));
        }
        Ok(())
    }

    fn spectrum(&self, w: &WaveSpec, hs: f64, tp: f64) -> Result<Jonswap, CaseError> {
        match w.spectrum.unwrap_or_default() {
            SpectrumKind::Jonswap => Jonswap::new(hs, tp, w.gamma()),
            SpectrumKind::PiersonMoskowitz => Jonswap::pierson_moskowitz(hs, tp),
        }
        .map_err(|e| self.wg("hs", e))
    }

    /// The signal with its subharmonic correction when `second_order: true` (docs/physics.md
    /// §8.6.8); its terms then enter the written signal, the resolved law and its range.
    fn second_order(&self, w: &WaveSpec, sig: PaddleSignal) -> Result<PaddleSignal, CaseError> {
        if !w.second_order() {
            return Ok(sig);
        }
        sig.with_second_order(self.g)
            .map_err(|e| self.wg("second_order", e))
    }

    fn sampled(&self, sig: &PaddleSignal) -> Result<String, CaseError> {
        let samples = sig.sample(SIGNAL_DT).map_err(|e| self.wg("duration", e))?;
        Ok(signal_csv(&samples, self.wm))
    }

    /// `motion: file`: the samples read, checked and copied.
    fn file_motion(&self) -> Result<Motion, CaseError> {
        let p = &self.f.paddle;
        let rel = p.file.as_ref().expect("validated: motion file");
        let path = match self.file.parent() {
            Some(dir) => dir.join(rel),
            None => rel.clone(),
        };
        let column = match p.kind {
            PaddleKind::Piston => "displacement [m]",
            PaddleKind::Flap => "angle [rad]",
        };
        let table = SignalTable::read(&path, column)?;
        let ramp = p.ramp.unwrap_or(0.0);
        let law = PaddleLaw::File(FileLaw {
            file: SIGNAL_FILE.into(),
            ramp_time: ramp,
        });
        let range = law.range(Some(&table));
        let arg = |better: fn(f64, f64) -> bool| {
            (0..table.v.len()).fold(0, |b, i| if better(table.v[i], table.v[b]) { i } else { b })
        };
        let (lo, hi) = (arg(|a, b| a < b), arg(|a, b| a > b));
        let tmax = *table.t.last().expect("validated: rows");
        let mut warnings = Vec::new();
        if ramp == 0.0 && table.v[0].abs() > 0.1 * self.dp {
            warnings.push(format!(
                "{}: the motion starts at {} (not at rest) without a ramp (`flume.paddle.ramp`): the paddle starts there",
                path.display(),
                table.v[0]
            ));
        }
        Ok(Motion {
            paddle: self.base(MotionSource::File, law, 0.0, tmax),
            signal: Some(table.to_csv()),
            range,
            stroke_field: StrokeField::File(
                path,
                table.columns[1].clone(),
                [table.lines[lo], table.lines[hi]],
            ),
            warnings,
            height: 0.0,
            period: tmax,
        })
    }

    /// A regular wave: Madsen's piston law, or Biesel's first-order flap as one component.
    fn regular(&self, w: &WaveSpec) -> Motion {
        let (h, t) = (w.height.expect("validated"), w.period.expect("validated"));
        let d = self.f.depth;
        let wave = LinearWave::new(t, d, self.g);
        let law = match self.lever {
            None => PaddleLaw::Regular(PistonLaw::madsen(
                h,
                t,
                d,
                self.g,
                w.order_for(self.f.paddle.kind),
                w.phase(),
                w.ramp_periods(),
            )),
            // X = f(t) ((S/2) sin(omega t + phase) + e2 sin(2 (omega t + phase))) at the
            // still-water level (e2 = 0 at order 1), theta = atan(X / (d - l))
            Some(l) => PaddleLaw::Components(ComponentLaw {
                components: {
                    let mut c = vec![SignalComponent {
                        amplitude: 0.5 * h / self.wm.height_over_stroke(wave.k, d),
                        omega: wave.omega,
                        phase: w.phase() - FRAC_PI_2,
                    }];
                    if w.order_for(self.f.paddle.kind) >= 2 {
                        c.push(SignalComponent {
                            amplitude: self.wm.second_order_amplitude(wave.k, d, h),
                            omega: 2.0 * wave.omega,
                            phase: 2.0 * w.phase() - FRAC_PI_2,
                        });
                    }
                    c
                },
                duration: None,
                ramp_time: w.ramp_periods() * t,
                lever: Some(l),
                second_order: Vec::new(),
            }),
        };
        let mut m = self.motion(MotionSource::Regular, law, (h, t), "height", None);
        m.warnings = validity_warnings(h, &wave);
        m
    }

    /// An irregular sea from a spectrum.
    fn irregular(&self, w: &WaveSpec) -> Result<Motion, CaseError> {
        let (hs, tp) = (w.hs.expect("validated"), w.tp.expect("validated"));
        let (d, g, dp) = (self.f.depth, self.g, self.dp);
        let wave = LinearWave::new(tp, d, g);
        self.check_resolution("hs", hs, "Tp", wave.length, "tp")?;
        let s = self.spectrum(w, hs, tp)?;
        let [lo, hi] = w.band(tp);
        let spacing = match w.spacing.unwrap_or_default() {
            SpacingKind::EqualFrequency => Spacing::EqualFrequency,
            SpacingKind::EqualEnergy => Spacing::EqualEnergy,
        };
        let n = w.component_count();
        let comps = discretise(&s, lo, hi, n, spacing, w.seed.unwrap_or(1))
            .map_err(|e| self.wg("f_min", e))?;
        let duration = w.duration.expect("validated");
        let sig = PaddleSignal::new(&comps, self.wm, d, g, duration, w.ramp.unwrap_or(2.0 * tp))
            .map_err(|e| self.wg("duration", e))?;
        let sig = self.second_order(w, sig)?;
        let mut warnings = Vec::new();
        let repeat = n as f64 / (hi - lo);
        if spacing == Spacing::EqualFrequency && duration > repeat * (1.0 + 1e-9) {
            warnings.push(format!(
                "flume.paddle.wave: the signal repeats after 1/df = {repeat:.1} s, within its duration ({duration} s): use more components or equal_energy spacing"
            ));
        }
        let short = comps
            .iter()
            .filter(|c| 2.0 * PI / wavenumber(2.0 * PI * c.f, d, g) < 10.0 * dp)
            .count();
        if short > 0 {
            warnings.push(format!(
                "flume.paddle.wave: {short} of {n} components have wavelengths under 10 dp: they are under-resolved and will be damped (lower f_max or dp)"
            ));
        }
        let law = PaddleLaw::Components(ComponentLaw::from_signal(&sig, self.lever));
        let signal = Some(self.sampled(&sig)?);
        let mut m = self.motion(MotionSource::Irregular, law, (hs, tp), "hs", signal);
        m.warnings = warnings;
        Ok(m)
    }

    /// A focused NewWave group.
    fn focused(&self, w: &WaveSpec) -> Result<Motion, CaseError> {
        let (a, tp) = (w.amplitude.expect("validated"), w.tp.expect("validated"));
        let (d, g) = (self.f.depth, self.g);
        let wave = LinearWave::new(tp, d, g);
        self.check_resolution("amplitude", 2.0 * a, "Tp", wave.length, "tp")?;
        let s = self.spectrum(w, w.hs.unwrap_or(1.0), tp)?;
        let [lo, hi] = w.band(tp);
        let (xf, tf) = (w.focus_x.expect("validated"), w.focus_t.expect("validated"));
        let n = w.component_count();
        let group = FocusedGroup::new(&s, lo, hi, n, a, xf, tf, d, g)
            .map_err(|e| self.wg("amplitude", e))?;
        let duration = w.duration.unwrap_or(2.0 * tf);
        let sig = group
            .paddle_signal(self.wm, duration, w.ramp.unwrap_or(2.0 * tp))
            .map_err(|e| self.wg("duration", e))?;
        let sig = self.second_order(w, sig)?;
        let law = PaddleLaw::Components(ComponentLaw::from_signal(&sig, self.lever));
        let signal = Some(self.sampled(&sig)?);
        let mut m = self.motion(
            MotionSource::Focused,
            law,
            (2.0 * a, tp),
            "amplitude",
            signal,
        );
        if xf > self.f.flat_length {
            m.warnings.push(format!(
                "flume.paddle.wave.focus_x: the focus ({xf} m) lies beyond the flat bed ({} m): the group shoals on the beach before it focuses",
                self.f.flat_length
            ));
        }
        Ok(m)
    }

    /// Goring's solitary wave.
    fn solitary(&self, w: &WaveSpec) -> Result<Motion, CaseError> {
        let h = w.height.expect("validated");
        let d = self.f.depth;
        let xi = w.xi_edge.unwrap_or(3.8);
        let sol = GoringPaddle::with_edge(h, d, self.g, xi).map_err(|e| self.wg("height", e))?;
        // the wave's length between its edges (eta / H = sech^2 xi_e)
        let length = 2.0 * xi / sol.k;
        self.check_resolution("height", h, "the solitary wave's edges", length, "height")?;
        let start = w.start.unwrap_or(0.0);
        let law = PaddleLaw::Solitary(SolitaryLaw {
            height: h,
            depth: d,
            g: self.g,
            xi_edge: xi,
            start,
        });
        let mut csv = String::from("time [s],displacement [m]\n");
        let n = ((start + sol.duration) / SIGNAL_DT).ceil() as usize;
        for i in 0..=n {
            let t = i as f64 * SIGNAL_DT;
            csv.push_str(&format!("{t:.6},{:.9}\n", sol.position(t - start)));
        }
        let mut m = self.motion(
            MotionSource::Solitary,
            law,
            (h, sol.duration),
            "height",
            Some(csv),
        );
        m.paddle.wavelength = length;
        m.paddle.k = 2.0 * PI / length;
        Ok(m)
    }
}

/// Compiles the paddle's motion; `file` is the case file (a motion file is relative to it).
pub fn compile(
    f: &FlumeSpec,
    dp: f64,
    g: f64,
    file: &Path,
    text: &str,
) -> Result<Motion, CaseError> {
    let p = &f.paddle;
    let cx = Ctx {
        f,
        dp,
        g,
        file,
        text,
        wm: wavemaker(f),
        lever: (p.kind == PaddleKind::Flap).then(|| f.depth - p.hinge.unwrap_or(0.0)),
    };
    if p.motion == MotionKind::File {
        return cx.file_motion();
    }
    let w: &WaveSpec = p.wave.as_ref().expect("validated: wave");
    let mut m = match w.kind {
        WaveKind::Regular => cx.regular(w),
        WaveKind::Irregular => cx.irregular(w)?,
        WaveKind::Focused => cx.focused(w)?,
        WaveKind::Solitary => cx.solitary(w)?,
    };
    if let Some(a) = &p.absorption {
        let period = m.paddle.period;
        // the celerity of a wave coming back, and the default measuring interval: a fiftieth
        // of the period, or a twentieth of a solitary wave's passage time 1 / (k c)
        let (celerity, interval) = match &m.paddle.law {
            PaddleLaw::Solitary(s) => {
                let c = (g * (s.depth + s.height)).sqrt();
                let k = (3.0 * s.height / (4.0 * s.depth.powi(3))).sqrt();
                (c, 1.0 / (20.0 * k * c))
            }
            _ => (m.paddle.wavelength / period, period / 50.0),
        };
        let travel = m.range[1] - m.range[0];
        let resolved = Absorption {
            offset: a.offset.unwrap_or(0.5 * f.depth),
            interval: a.interval.unwrap_or(interval),
            filter: a.filter.unwrap_or(0.0),
            drift: a.drift.unwrap_or(5.0 * period),
            max_stroke: a.max_stroke.unwrap_or(travel),
            celerity,
        };
        if resolved.offset >= f.flat_length {
            return Err(CaseError::at_field(
                file,
                text,
                "flume.paddle.absorption.offset",
                format!(
                    "the measuring point ({} m in front of the paddle) lies beyond the flat bed ({} m)",
                    resolved.offset, f.flat_length
                ),
            ));
        }
        // the correction may take the paddle as far again either way
        m.range = [
            m.range[0] - resolved.max_stroke,
            m.range[1] + resolved.max_stroke,
        ];
        m.paddle.absorption = Some(resolved);
    }
    Ok(m)
}

/// How far the paddle's face reaches at its top, forward and back \[m\], for a law of range
/// `range`: the displacement itself for a piston; `r sin(theta)` for a flap, r the height of
/// the paddle's top above the hinge.
pub fn reach(f: &FlumeSpec, range: [f64; 2]) -> [f64; 2] {
    match f.paddle.kind {
        PaddleKind::Piston => [-range[0], range[1]],
        PaddleKind::Flap => {
            let r = f.paddle.height - f.paddle.hinge.unwrap_or(0.0);
            [r * (-range[0]).sin().max(0.0), r * range[1].sin().max(0.0)]
        }
    }
}
