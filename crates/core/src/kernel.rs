//! The 2-D Wendland (quintic) kernel, support 2h (docs/physics.md §2.1).
//!
//! `W(q) = alpha_D (1 - q/2)^4 (2q + 1)`, `alpha_D = 7 / (4 pi h^2)`, `q = r / h`, and
//! `grad_a W = F(r) r_ab` with `F = -(5 alpha_D / h^2) (1 - q/2)^3`. The functions are generic
//! over `f32`/`f64` so the CPU hot loop (f32) and the post-processing (f64) share one definition;
//! `shaders/common.wgsl` mirrors [`Wendland::w`] and [`Wendland::grad_factor`] operation for operation.

use num_traits::Float;

/// Precomputed constants of the Wendland kernel for one smoothing length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wendland<T> {
    /// Smoothing length h [m].
    pub h: T,
    /// 1/h.
    pub inv_h: T,
    /// Normalisation `7 / (4 pi h^2)`.
    pub alpha_d: T,
    /// Gradient prefactor `-5 alpha_D / h^2`.
    pub grad_coef: T,
    /// Support radius squared, `(2h)^2`.
    pub support2: T,
}

impl<T: Float> Wendland<T> {
    /// Kernel constants for smoothing length `h`.
    pub fn new(h: T) -> Self {
        let c = |v: f64| T::from(v).unwrap();
        let alpha_d = c(7.0) / (c(4.0) * c(std::f64::consts::PI) * h * h);
        Self {
            h,
            inv_h: T::one() / h,
            alpha_d,
            grad_coef: -c(5.0) * alpha_d / (h * h),
            support2: c(4.0) * h * h,
        }
    }

    /// Kernel value W at distance `r` (zero beyond 2h).
    #[inline(always)]
    pub fn w(&self, r: T) -> T {
        let Some((q, a)) = self.inside(r) else {
            return T::zero();
        };
        let a2 = a * a;
        let two = T::one() + T::one();
        self.alpha_d * a2 * a2 * (two * q + T::one())
    }

    /// Gradient factor F(r): `grad_a W_ab = F(r_ab) (r_a - r_b)` (zero beyond 2h).
    #[inline(always)]
    pub fn grad_factor(&self, r: T) -> T {
        let Some((_, a)) = self.inside(r) else {
            return T::zero();
        };
        self.grad_coef * a * a * a
    }

    /// `(q, 1 - q/2)` with `q = r/h` inside the support (q < 2); `None` beyond it.
    #[inline(always)]
    fn inside(&self, r: T) -> Option<(T, T)> {
        let two = T::one() + T::one();
        let q = r * self.inv_h;
        if q >= two {
            return None;
        }
        Some((q, T::one() - q / two))
    }
}

/// Smoothing length `h = coefh sqrt(2) dp` in 2-D (docs/physics.md §2.2).
pub fn smoothing_length(coefh: f64, dp: f64) -> f64 {
    coefh * std::f64::consts::SQRT_2 * dp
}

/// The kernel's support radius 2h [m] (also the cell side of the neighbour search).
pub fn support(h: f64) -> f64 {
    2.0 * h
}

/// eta^2 = 0.01 h^2 [m^2], the guard against r = 0 in the viscosity and diffusion terms
/// (docs/physics.md §4).
pub fn eta2(h: f64) -> f64 {
    0.01 * h * h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_to_one() {
        let h = 0.0339_f64;
        let k = Wendland::new(h);
        // Integrate W over the plane in polar coordinates: int_0^2h W(r) 2 pi r dr.
        let n = 20_000;
        let dr = 2.0 * h / n as f64;
        let sum: f64 = (0..n)
            .map(|i| {
                let r = (i as f64 + 0.5) * dr;
                k.w(r) * 2.0 * std::f64::consts::PI * r * dr
            })
            .sum();
        assert!((sum - 1.0).abs() < 1e-6, "integral {sum}");
    }

    #[test]
    fn gradient_matches_finite_difference() {
        let h = 0.05_f64;
        let k = Wendland::new(h);
        for &r in &[0.01, 0.03, 0.05, 0.07, 0.09] {
            let eps = 1e-7;
            let dwdr = (k.w(r + eps) - k.w(r - eps)) / (2.0 * eps);
            // grad W = dW/dr * r_vec / r, so F = dW/dr / r.
            let f = k.grad_factor(r);
            assert!((f * r - dwdr).abs() < 1e-5 * dwdr.abs().max(1.0), "r={r}");
        }
        assert_eq!(k.w(2.0 * h), 0.0);
        assert_eq!(k.grad_factor(2.5 * h), 0.0);
    }

    #[test]
    fn f32_and_f64_agree() {
        let k64 = Wendland::new(0.0339_f64);
        let k32 = Wendland::new(0.0339_f32);
        for i in 0..100 {
            let r = i as f64 * 0.0007;
            let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(1e-3);
            assert!(rel(k64.w(r), k32.w(r as f32) as f64) < 1e-5);
            assert!(rel(k64.grad_factor(r), k32.grad_factor(r as f32) as f64) < 1e-5);
        }
    }

    #[test]
    fn smoothing_length_of_flume() {
        assert!((smoothing_length(1.2, 0.02) - 0.033941).abs() < 1e-6);
    }
}
