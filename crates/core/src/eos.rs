//! Tait equation of state and the hydrostatic initial density (docs/physics.md §3).

use num_traits::Float;

/// Speed of sound `c0 = coefsound sqrt(g h_swl)`.
pub fn sound_speed(coefsound: f64, g: f64, hswl: f64) -> f64 {
    coefsound * (g * hswl).sqrt()
}

/// Tait stiffness `B = c0^2 rho0 / gamma`.
pub fn tait_b(c0: f64, rho0: f64, gamma: f64) -> f64 {
    c0 * c0 * rho0 / gamma
}

/// `x^gamma` for the Tait law: repeated multiplication for gamma = 7 (the default), `powf`
/// otherwise. Written out so the WGSL mirror (no `pow`) computes the same thing.
#[inline(always)]
pub fn tait_power<T: Float>(x: T, gamma: T) -> T {
    if gamma == T::from(7.0).unwrap() {
        let x2 = x * x;
        let x4 = x2 * x2;
        x4 * x2 * x
    } else {
        x.powf(gamma)
    }
}

/// Tait pressure `p = B ((rho/rho0)^gamma - 1)` [Pa].
#[inline(always)]
pub fn tait_pressure<T: Float>(rho: T, rho0: T, b: T, gamma: T) -> T {
    b * (tait_power(rho / rho0, gamma) - T::one())
}

/// Density that gives pressure `p` under the Tait law (inverse of [`tait_pressure`]).
pub fn tait_density(p: f64, rho0: f64, b: f64, gamma: f64) -> f64 {
    rho0 * (1.0 + p / b).powf(1.0 / gamma)
}

/// Hydrostatic density at height `z` under a still surface at `surface`:
/// `rho0 (1 + rho0 g (surface - z) / B)^(1/gamma)`; `rho0` above the surface.
pub fn hydrostatic_density(z: f64, surface: f64, rho0: f64, g: f64, b: f64, gamma: f64) -> f64 {
    let depth = (surface - z).max(0.0);
    tait_density(rho0 * g * depth, rho0, b, gamma)
}

/// The model's still water: the Tait law and the still surface its hydrostatic density hangs
/// from (gencase fills the fluid and a floating body's particles at this density, and a
/// floating body's `density` is taken relative to it, docs/physics.md §6.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StillWater {
    /// Reference density rho0 [kg/m^3].
    pub rho0: f64,
    /// Gravity g [m/s^2].
    pub g: f64,
    /// Tait stiffness B [Pa].
    pub b: f64,
    /// Tait exponent gamma.
    pub gamma: f64,
    /// The still surface [m] (minus infinity for no water: rho0 everywhere).
    pub surface: f64,
}

impl StillWater {
    /// The density at height `z`: [`hydrostatic_density`] under the still surface, rho0 above it.
    pub fn density(&self, z: f64) -> f64 {
        if z >= self.surface {
            return self.rho0;
        }
        hydrostatic_density(z, self.surface, self.rho0, self.g, self.b, self.gamma)
    }
}

/// Height of a fluid row in a column compressed to hydrostatic equilibrium, for the row at
/// lattice height `z` (rows dp apart) of a column from `base` up to the lattice surface
/// `surface`.
///
/// A particle of mass rho0 dp^2 at lattice depth `surface - z` carries the weight
/// rho0 g (surface - z) per unit width above it, so its density is [`hydrostatic_density`] at
/// `z`; equilibrium places the rows `dp rho0 / rho` apart, which integrates to
/// `base + (u(base)^(1 - 1/gamma) - u(z)^(1 - 1/gamma)) / (k (1 - 1/gamma))` with
/// `u(z) = 1 + k (surface - z)` and `k = rho0 g / B`. The volumes m / rho then tile the column,
/// the pressure of every row equals the weight of the water above it, and the column's top lies
/// below `surface` by about `g (surface - base)^2 / (2 c0^2)` (0.5 % of the depth at
/// coefsound 10). Above `surface` rows keep their lattice spacing.
pub fn hydrostatic_row_height(
    z: f64,
    base: f64,
    surface: f64,
    rho0: f64,
    g: f64,
    b: f64,
    gamma: f64,
) -> f64 {
    let k = rho0 * g / b;
    let e = 1.0 - 1.0 / gamma;
    let lift = |zz: f64| {
        let u = |v: f64| 1.0 + k * (surface - v);
        if e.abs() < 1e-9 {
            // gamma = 1: the integral of 1 / u
            base + (u(base) / u(zz)).ln() / k
        } else {
            base + (u(base).powf(e) - u(zz).powf(e)) / (k * e)
        }
    };
    if z <= surface {
        lift(z)
    } else {
        lift(surface) + (z - surface)
    }
}

/// The hydrostatic density difference of Fourtakas' diffusion term divided by rho0:
/// `(1 + x)^a - 1` with `x = rho0 g z_ab / B` and `a = 1/gamma`, by its Taylor series to x^4.
///
/// Within a kernel support `|x| <= rho0 g 2h / B` is about 3e-3 for the flume (and below 0.02 for
/// any case with `c0 >= 10 sqrt(g depth)` and `2h` below a fifth of the depth); at |x| = 0.02 the
/// first dropped term, `a(a-1)(a-2)(a-3)(a-4)/120 x^5`, is 3e-8 of the result: rounding in f32.
/// A `powf` per pair stops the pair loop from vectorising (it made the pass 3.6 times slower).
/// The WGSL mirror in `shaders/common.wgsl` evaluates the same polynomial.
#[inline(always)]
pub fn hydrostatic_ratio_minus_one<T: Float>(x: T, a: T) -> T {
    let one = T::one();
    let n = |v: f64| T::from(v).unwrap();
    let c2 = a * (a - one) / n(2.0);
    let c3 = c2 * (a - n(2.0)) / n(3.0);
    let c4 = c3 * (a - n(3.0)) / n(4.0);
    x * (a + x * (c2 + x * (c3 + x * c4)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flume_constants() {
        let c0 = sound_speed(10.0, 9.81, 1.4);
        assert!((c0 - 37.06).abs() < 0.005, "c0 {c0}");
        let b = tait_b(c0, 1000.0, 7.0);
        assert!((b - 196_200.0).abs() < 1.0, "B {b}");
    }

    #[test]
    fn pressure_and_density_invert() {
        let b = tait_b(37.06, 1000.0, 7.0);
        for &p in &[0.0, 100.0, 13_734.0, -500.0] {
            let rho = tait_density(p, 1000.0, b, 7.0);
            let back = tait_pressure(rho, 1000.0, b, 7.0);
            assert!((back - p).abs() < 1e-6 * b, "p {p} back {back}");
        }
        assert_eq!(tait_pressure(1000.0_f64, 1000.0, b, 7.0), 0.0);
        // gamma 7 by multiplication equals powf to rounding.
        let x = 1.0123_f64;
        assert!((tait_power(x, 7.0) - x.powf(7.0)).abs() < 1e-14);
        assert!((tait_power(x, 1.5) - x.powf(1.5)).abs() < 1e-14);
    }

    #[test]
    fn hydrostatic_pressure_is_rho0_g_depth() {
        let b = tait_b(37.06, 1000.0, 7.0);
        let rho = hydrostatic_density(0.01, 1.4, 1000.0, 9.81, b, 7.0);
        let p = tait_pressure(rho, 1000.0, b, 7.0);
        assert!((p - 1000.0 * 9.81 * 1.39).abs() < 1e-6, "p {p}");
        assert_eq!(hydrostatic_density(2.0, 1.4, 1000.0, 9.81, b, 7.0), 1000.0);
    }

    #[test]
    fn hydrostatic_series_matches_powf_within_the_support() {
        let a = 1.0 / 7.0;
        for i in -100..=100 {
            let x = 0.02 * i as f64 / 100.0;
            let exact = (1.0 + x).powf(a) - 1.0;
            let series = hydrostatic_ratio_minus_one(x, a);
            assert!(
                (series - exact).abs() <= 5e-8 * exact.abs() + 1e-15,
                "x {x}: series {series} exact {exact}"
            );
        }
        // Another gamma and f32.
        let exact = (1.01f64).powf(1.0 / 1.5) - 1.0;
        let s32 = hydrostatic_ratio_minus_one(0.01f32, 1.0 / 1.5) as f64;
        assert!((s32 - exact).abs() < 1e-5 * exact, "{s32} {exact}");
    }

    #[test]
    fn hydrostatic_rows_carry_the_weight_above_them() {
        // The still tank: 0.5 m deep, coefsound 10, rows dp = 0.02 apart on the lattice.
        let (rho0, g, gamma, dp) = (1000.0, 9.81, 7.0, 0.02);
        let b = tait_b(sound_speed(10.0, g, 0.5), rho0, gamma);
        let row = |j: usize| (j as f64 + 0.5) * dp;
        let at = |z: f64| hydrostatic_row_height(z, 0.0, 0.5, rho0, g, b, gamma);
        for j in 0..24 {
            // Spacing dp rho0 / rho at the midpoint, to the integration's second order.
            let (z0, z1) = (row(j), row(j + 1));
            let mid = hydrostatic_density(0.5 * (z0 + z1), 0.5, rho0, g, b, gamma);
            let gap = at(z1) - at(z0);
            assert!(
                (gap / (dp * rho0 / mid) - 1.0).abs() < 1e-7,
                "row {j}: {gap}"
            );
        }
        // Lowered top: g d^2 / (2 c0^2) = d / (2 coefsound^2) = 2.5 mm, to second order.
        let drop = 0.5 - at(0.5);
        assert!(
            (drop - 0.5 / 200.0).abs() < 0.05 * 0.5 / 200.0,
            "drop {drop}"
        );
        assert!(at(0.0).abs() < 1e-15);
        assert!((at(0.6) - at(0.5) - 0.1).abs() < 1e-12);
        // gamma = 1 (the log form) agrees with gamma 1 + 1e-6 (the power form).
        let a = hydrostatic_row_height(0.3, 0.0, 0.5, rho0, g, b, 1.0);
        let c = hydrostatic_row_height(0.3, 0.0, 0.5, rho0, g, b, 1.0 + 1e-6);
        assert!(a.is_finite() && (a - c).abs() < 1e-7 && a < 0.3, "{a} {c}");
    }
    #[test]
    fn still_water_is_hydrostatic_below_its_surface_and_rho0_above() {
        let b = tait_b(sound_speed(10.0, 9.81, 0.25), 1000.0, 7.0);
        let w = StillWater {
            rho0: 1000.0,
            g: 9.81,
            b,
            gamma: 7.0,
            surface: 0.25,
        };
        assert_eq!(w.density(0.3), 1000.0);
        assert_eq!(w.density(0.25), 1000.0);
        assert_eq!(
            w.density(0.1),
            hydrostatic_density(0.1, 0.25, 1000.0, 9.81, b, 7.0)
        );
        // 0.15 m under the surface at coefsound 10: about g 0.15 / c0^2 = 0.6 % denser
        assert!((w.density(0.1) / 1000.0 - 1.0 - 0.006).abs() < 2e-4);
        let dry = StillWater {
            surface: f64::NEG_INFINITY,
            ..w
        };
        assert_eq!(dry.density(-5.0), 1000.0);
    }
}
