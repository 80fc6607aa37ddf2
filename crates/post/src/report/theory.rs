//! The wave the report compares with: its parameters, each gauge's steady window, the
//! fitted phase and second-order Stokes velocities.

use super::*;

/// The report's wave: `report.wave`, else the case's paddle's regular wave (none for an
/// irregular, solitary, focused or file-driven paddle: they have no target height and period).
pub fn wave_params(spec: &ReportSpec, case: &ResolvedCase) -> Option<WaveSpec> {
    spec.wave.or(case
        .paddle
        .as_ref()
        .and_then(|p| p.regular_wave())
        .map(|(height, period)| WaveSpec { height, period }))
}

/// The steady window at `x`: `report.window` if given, else [`steady_window`] for the case's
/// paddle (x, ramp), the linear group velocity and `report.reflection_x` (default the
/// domain's end), clipped to `[t_first, t_last]`.
pub fn window_at(
    spec: &ReportSpec,
    case: &ResolvedCase,
    wave: WaveSpec,
    x: f64,
    t_first: f64,
    t_last: f64,
) -> [f64; 2] {
    if let Some(w) = spec.window.and_then(|w| w.range(t_last)) {
        return w;
    }
    steady_at(case, wave.period, x, spec.reflection_x, t_first, t_last)
}

/// The steady window at `x` ([`steady_window`]) for the case's paddle (its x and ramp), the
/// linear group velocity of period `period` in the still-water depth, and the reflection from
/// `reflection_x` (default the domain's end), clipped to `[t_first, t_last]`: what `window:
/// steady` resolves to.
pub fn steady_at(
    case: &ResolvedCase,
    period: f64,
    x: f64,
    reflection_x: Option<f64>,
    t_first: f64,
    t_last: f64,
) -> [f64; 2] {
    let lin = LinearWave::new(period, crate::sample::eta_reference(case), case.constants.g);
    let (x_paddle, ramp) = case
        .paddle
        .as_ref()
        .map_or((0.0, 0.0), |p| (p.x0, p.law.ramp_time()));
    let x_r = reflection_x.unwrap_or(case.domain.max[0]);
    steady_window(
        x,
        x_paddle,
        ramp,
        lin.group_velocity,
        period,
        x_r,
        t_first,
        t_last,
    )
}

/// A periodic function tabulated over one period, linearly interpolated (for the phase fit:
/// the exact wave's surface costs a Newton solve per point).
struct Periodic {
    l: f64,
    vals: Vec<f64>,
}

impl Periodic {
    fn new(l: f64, n: usize, f: impl Fn(f64) -> f64) -> Self {
        Self {
            l,
            vals: (0..=n).map(|i| f(l * i as f64 / n as f64)).collect(),
        }
    }
    fn at(&self, x: f64) -> f64 {
        let n = self.vals.len() - 1;
        let s = x.rem_euclid(self.l) / self.l * n as f64;
        let i = (s.floor() as usize).min(n - 1);
        let f = s - i as f64;
        self.vals[i] * (1.0 - f) + self.vals[i + 1] * f
    }
}

/// The shift x0 in [0, L) minimising `sum (eta_i - f(x_i - x0))^2` for an L-periodic `f` with
/// its crest at 0 (so crests lie at x0 + n L): a scan at L/400 refined by golden section.
/// Returns (x0, RMS residual); None without at least 3 finite samples.
pub fn fit_shift(xs: &[f64], eta: &[f64], l: f64, f: impl Fn(f64) -> f64) -> Option<(f64, f64)> {
    let pts = crate::checks::finite_pairs(xs, eta);
    if pts.len() < 3 {
        return None;
    }
    let table = Periodic::new(l, 4096, f);
    let cost = |x0: f64| -> f64 {
        pts.iter()
            .map(|(x, e)| (e - table.at(x - x0)).powi(2))
            .sum()
    };
    let n = 400;
    let step = l / n as f64;
    let best = (0..n)
        .map(|i| i as f64 * step)
        .min_by(|a, b| cost(*a).total_cmp(&cost(*b)))?;
    let (mut a, mut b) = (best - step, best + step);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (cost(c), cost(d));
    for _ in 0..80 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = cost(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = cost(d);
        }
    }
    let x0 = (0.5 * (a + b)).rem_euclid(l);
    Some((x0, (cost(x0) / pts.len() as f64).sqrt()))
}

/// A gauge's steady window: from `ramp + (x - x_paddle) / cg + 2 T` to
/// `(2 x_r - x_paddle - x) / cg` (the reflection of the front from `x_r`), clipped to the
/// frames' times `[t_first, t_last]`.
#[allow(clippy::too_many_arguments)]
pub fn steady_window(
    x: f64,
    x_paddle: f64,
    ramp: f64,
    cg: f64,
    period: f64,
    x_r: f64,
    t_first: f64,
    t_last: f64,
) -> [f64; 2] {
    let from = ramp + (x - x_paddle) / cg + 2.0 * period;
    let to = (2.0 * x_r - x_paddle - x) / cg;
    [from.max(t_first), to.min(t_last)]
}

/// Second-order Stokes velocity (u, w) at phase `theta = k x - omega t` and height `z` above
/// the bed (no stretching above still water) [m/s].
pub fn stokes2_velocity(height: f64, wave: &LinearWave, theta: f64, z: f64) -> (f64, f64) {
    let (k, w, d) = (wave.k, wave.omega, wave.depth);
    let a1 = 0.5 * height * w / (k * d).sinh();
    let a2 = 3.0 / 16.0 * w * k * height * height / (k * d).sinh().powi(4);
    (
        a1 * (k * z).cosh() * theta.cos() + a2 * (2.0 * k * z).cosh() * (2.0 * theta).cos(),
        a1 * (k * z).sinh() * theta.sin() + a2 * (2.0 * k * z).sinh() * (2.0 * theta).sin(),
    )
}
