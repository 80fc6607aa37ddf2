//! The kernel gradient correction's matrices (docs/physics.md §4.1.1; Bonet & Lok 1999): for
//! each fluid particle a,
//!
//! ```text
//! M_a = sum_b V_b (r_b - r_a) x grad_a W_ab      (fluid and wall neighbours, V_b = m / rho_b)
//! L_a = w M_a^-1 + (1 - w) I
//! ```
//!
//! with w rising linearly from 0 to 1 as the least eigenvalue of M_a (1 in a full support, about
//! a half at the free surface) goes from the blend's `lo` to its `hi`: where the support is
//! truncated the inverse is ill-conditioned, and the particle keeps the plain gradient. Wall
//! particles keep L = I. The interaction's pressure term then runs along (L_a + L_b)/2 grad W,
//! symmetric in a and b, so the pair forces stay equal and opposite.

use super::*;

/// The identity, [xx, xz, zz]: the matrix of a particle the correction leaves alone.
pub(super) const IDENTITY: [f32; 3] = [1.0, 0.0, 1.0];

/// M of fluid particle `i`: [xx, xz, zz] (symmetric: grad W lies along r).
/// Plain loops and no closures, as in the interaction's walk, so that [`chunk_avx2`] compiles
/// it for AVX2.
#[inline(always)]
fn matrix<const AVX: bool>(i: usize, cells: &CellList, hot: &Lanes, k: &Consts) -> [f32; 3] {
    let c = hot.cell[i] as usize;
    let (cx, cz) = (c % cells.nx, c / cells.nx);
    let me = Me {
        o: [hot.x[i], hot.z[i]],
        col: hot.col[i],
        va: [0.0; 2],
        ra: 0.0,
        pa: 0.0,
        ira: 0.0,
        la: IDENTITY,
    };
    let mut acc = Moments::default();
    let (z0, z1, x0, x1) = around(cells, cx, cz);
    for z in z0..=z1 {
        let (az, r) = row(cells, k, (me.o[1], cz), z, (x0, x1));
        for base in r.clone().step_by(L) {
            let rem = lanes_left(r.end - base);
            #[cfg(target_arch = "x86_64")]
            if AVX {
                // SAFETY: AVX is true only in `chunk_avx2`, run where the CPU has AVX2.
                unsafe { simd::moments(&me, hot, k, base, rem, az, &mut acc) };
                continue;
            }
            moments(&me, hot, k, base, rem, az, &mut acc);
        }
    }
    let (mut sxx, mut sxz, mut szz) = (0.0f32, 0.0f32, 0.0f32);
    for l in 0..L {
        sxx += acc.xx[l];
        sxz += acc.xz[l];
        szz += acc.zz[l];
    }
    [k.mass * sxx, k.mass * sxz, k.mass * szz]
}

/// Per-lane sums of M's entries (without the mass).
#[derive(Default)]
struct Moments {
    xx: [f32; L],
    xz: [f32; L],
    zz: [f32; L],
}

/// M's terms of the [`L`] candidates from `base` (as [`super::pairs`]: those beyond 2h or
/// beyond `rem` add nothing): the portable form, [`simd::moments`] the AVX2 one.
#[inline(always)]
fn moments(me: &Me, hot: &Lanes, k: &Consts, base: usize, rem: f32, az: f32, acc: &mut Moments) {
    let (dx, dz, r2) = rel(me, az, base, hot, k);
    let irho = load(&hot.irho, base);
    for l in 0..L {
        let inside = (IOTA[l] < rem) & (r2[l] < k.support2);
        // (r_b - r_a) x grad_a W = -r_ab x (F r_ab)
        let f = grad_factor(k, r2[l], inside) * irho[l];
        acc.xx[l] -= f * dx[l] * dx[l];
        acc.xz[l] -= f * dx[l] * dz[l];
        acc.zz[l] -= f * dz[l] * dz[l];
    }
}

/// [`moments`] written with AVX intrinsics: the compiler unrolls the plain loop into scalar
/// code (it vectorises the interaction's larger lane loop, not this small one), which made the
/// matrices cost twice an interaction pass. The same arithmetic lane by lane (no FMA), so the
/// two agree to rounding (a test below).
#[cfg(target_arch = "x86_64")]
mod simd {
    use super::*;
    use std::arch::x86_64::*;

    /// See [`super::moments`].
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn moments(
        me: &Me,
        hot: &Lanes,
        k: &Consts,
        base: usize,
        rem: f32,
        az: f32,
        acc: &mut Moments,
    ) {
        let xb = _mm256_loadu_ps(load(&hot.x, base).as_ptr());
        let zb = _mm256_loadu_ps(load(&hot.z, base).as_ptr());
        let cb = _mm256_loadu_ps(load(&hot.col, base).as_ptr());
        let irho = _mm256_loadu_ps(load(&hot.irho, base).as_ptr());
        let set = _mm256_set1_ps;
        // a's x offset shifted by b's column difference in whole cells, as `rel` does
        let ax = _mm256_sub_ps(
            set(me.o[0]),
            _mm256_mul_ps(_mm256_sub_ps(cb, set(me.col)), set(k.cell)),
        );
        let dx = _mm256_sub_ps(ax, xb);
        let dz = _mm256_sub_ps(set(az), zb);
        let r2 = _mm256_add_ps(_mm256_mul_ps(dx, dx), _mm256_mul_ps(dz, dz));
        let iota = _mm256_loadu_ps(IOTA.as_ptr());
        let inside = _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_LT_OQ>(iota, set(rem)),
            _mm256_cmp_ps::<_CMP_LT_OQ>(r2, set(k.support2)),
        );
        let q = _mm256_mul_ps(_mm256_sqrt_ps(r2), set(k.kernel.inv_h));
        let a = _mm256_sub_ps(set(1.0), _mm256_div_ps(q, set(2.0)));
        let f = _mm256_mul_ps(
            _mm256_mul_ps(_mm256_mul_ps(set(k.kernel.grad_coef), a), a),
            a,
        );
        let f = _mm256_mul_ps(_mm256_and_ps(f, inside), irho);
        // (r_b - r_a) x grad_a W = -r_ab x (F r_ab)
        sub(&mut acc.xx, _mm256_mul_ps(_mm256_mul_ps(f, dx), dx));
        sub(&mut acc.xz, _mm256_mul_ps(_mm256_mul_ps(f, dx), dz));
        sub(&mut acc.zz, _mm256_mul_ps(_mm256_mul_ps(f, dz), dz));
    }

    /// `sum -= t`, lane by lane.
    #[inline]
    #[target_feature(enable = "avx2")]
    unsafe fn sub(sum: &mut [f32; L], t: __m256) {
        let s = _mm256_sub_ps(_mm256_loadu_ps(sum.as_ptr()), t);
        _mm256_storeu_ps(sum.as_mut_ptr(), s);
    }
}

/// L of the sorted particles `first..first + out.len()`.
#[inline(always)]
fn chunk<const AVX: bool>(
    first: usize,
    out: &mut [[f32; 3]],
    cells: &CellList,
    hot: &Lanes,
    k: &Consts,
) {
    for (j, o) in out.iter_mut().enumerate() {
        let i = first + j;
        *o = if hot.fluid[i] == 1.0 {
            correction(matrix::<AVX>(i, cells, hot, k), k.kgc_lo, k.kgc_hi)
        } else {
            IDENTITY
        };
    }
}

/// [`chunk`] compiled for AVX2, with [`simd::moments`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn chunk_avx2(
    first: usize,
    out: &mut [[f32; 3]],
    cells: &CellList,
    hot: &Lanes,
    k: &Consts,
) {
    chunk::<true>(first, out, cells, hot, k)
}

/// L from M = [xx, xz, zz] and the blend `[lo, hi]` on M's least eigenvalue.
pub(super) fn correction(m: [f32; 3], lo: f32, hi: f32) -> [f32; 3] {
    let [xx, xz, zz] = m;
    let half = 0.5 * (xx - zz);
    let least = 0.5 * (xx + zz) - (half * half + xz * xz).sqrt();
    let w = ((least - lo) / (hi - lo)).clamp(0.0, 1.0);
    let det = xx * zz - xz * xz;
    // w > 0 means least > lo >= 0, so det > 0; the second test catches NaN
    if w == 0.0 || det.is_nan() || det <= 0.0 {
        return IDENTITY;
    }
    let inv = [zz / det, -xz / det, xx / det];
    [w * inv[0] + (1.0 - w), w * inv[1], w * inv[2] + (1.0 - w)]
}

/// Fills the lanes' L of the first `n` particles (padded with zeros to `n + L`, as every lane
/// array).
pub(super) fn fill(cells: &CellList, lanes: &mut Lanes, n: usize, k: &Consts, avx2: bool) {
    let mut mats = vec![IDENTITY; n];
    let hot = &*lanes;
    mats.par_chunks_mut(CHUNK)
        .enumerate()
        .for_each(|(ci, out)| {
            #[cfg(target_arch = "x86_64")]
            if avx2 {
                // SAFETY: `avx2` is true only where the CPU has AVX2 (checked by the caller).
                return unsafe { chunk_avx2(ci * CHUNK, out, cells, hot, k) };
            }
            let _ = avx2;
            chunk::<false>(ci * CHUNK, out, cells, hot, k)
        });
    for (j, v) in [&mut lanes.lxx, &mut lanes.lxz, &mut lanes.lzz]
        .into_iter()
        .enumerate()
    {
        v.clear();
        v.extend(mats.iter().map(|m| m[j]));
        v.resize(n + L, 0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::CpuBackend;
    use crate::motion::PaddleKinematics;
    use crate::step::{Consts, SimParams};
    use flume_core::{case::BoxSpec, particles::Kind, particles::ParticleSet};

    /// The matrices of a jittered block over a bed (the interaction tests' setup) against a
    /// brute-force sum over all pairs in f64: L within 1e-4 (M's entries are about 1, and the
    /// f32 sums over some 30 neighbours round at 1e-6), the AVX2 walk and the portable one
    /// within 1e-6 of each other (the same operations, summed in the same order).
    #[test]
    fn the_matrices_match_brute_force() {
        let mut p = super::super::tests::params();
        p.kgc = Some([0.5, 0.75]);
        let (cells, hot, parts) = super::super::tests::setup(&p);
        let k = Consts::new(&p, &crate::step::Grid::new(&p));
        let n = parts.len();
        let walk = |avx2: bool| {
            let mut lanes = Lanes::default();
            lanes.fill(&hot, cells.nx, n);
            fill(&cells, &mut lanes, n, &k, avx2);
            (0..n)
                .map(|i| [lanes.lxx[i], lanes.lxz[i], lanes.lzz[i]])
                .collect::<Vec<_>>()
        };
        let plain = walk(false);
        let kern = flume_core::kernel::Wendland::new(p.h);
        let (mut worst, mut blended) = (0.0f32, 0);
        for (a, &(pa, _, _, fa)) in parts.iter().enumerate() {
            let want = if fa {
                let mut m = [0.0f64; 3];
                for &(pb, rb, _, _) in &parts {
                    let d = [pa[0] - pb[0], pa[1] - pb[1]];
                    let r2 = d[0] * d[0] + d[1] * d[1];
                    if r2 >= 4.0 * p.h * p.h {
                        continue;
                    }
                    let f = kern.grad_factor(r2.sqrt()) * p.mass / rb;
                    m[0] -= f * d[0] * d[0];
                    m[1] -= f * d[0] * d[1];
                    m[2] -= f * d[1] * d[1];
                }
                correction(m.map(|v| v as f32), 0.5, 0.75)
            } else {
                IDENTITY
            };
            blended += usize::from(want != IDENTITY);
            for j in 0..3 {
                worst = worst.max((plain[a][j] - want[j]).abs());
            }
        }
        eprintln!("matrices: worst |L - brute force| {worst:.2e}, {blended} of {n} corrected");
        assert!(
            worst < 1e-4 && blended > n / 2,
            "worst {worst}, {blended} of {n} corrected"
        );
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            for (a, b) in walk(true).iter().zip(&plain) {
                for j in 0..3 {
                    assert!((a[j] - b[j]).abs() < 1e-6, "AVX2 {a:?}, portable {b:?}");
                }
            }
        }
    }

    /// A full support is corrected in full, a truncated one not at all, one in between in part.
    #[test]
    fn the_blend_follows_the_least_eigenvalue() {
        let l = correction([1.0, 0.0, 1.0], 0.8, 0.95);
        assert_eq!(l, IDENTITY);
        let l = correction([1.25, 0.0, 1.0], 0.8, 0.95);
        assert!((l[0] - 0.8).abs() < 1e-6 && l[1] == 0.0 && (l[2] - 1.0).abs() < 1e-6);
        assert_eq!(correction([1.0, 0.0, 0.5], 0.8, 0.95), IDENTITY);
        // least eigenvalue 0.875: half way, L = (M^-1 + I) / 2
        let l = correction([1.0, 0.0, 0.875], 0.8, 0.95);
        assert!((l[0] - 1.0).abs() < 1e-6, "{l:?}");
        assert!((l[2] - 0.5 * (1.0 / 0.875 + 1.0)).abs() < 1e-6, "{l:?}");
        assert_eq!(correction([f32::NAN, 0.0, 1.0], 0.8, 0.95), IDENTITY);
    }

    /// A block of still water on a lattice, no walls, pressure rho0 g (H - z) through the
    /// equation of state: its own pressure term (no gravity in the rates) holds each particle up
    /// at g. Inside (2h from the block's edges) the plain gradient misses g by the lattice's
    /// M - I (the kernel's second moment on a lattice of h/dp = 1.7 is not exactly the
    /// identity): measured 0.26 m/s^2 RMS; the corrected one at least twice as close (0.11: what
    /// is left is the (p_a + p_b) form's zeroth-order term 2 p_a sum_b V_b grad W, which the
    /// depth's varying density leaves, and which the correction does not remove; on a
    /// disordered block it dominates both). Both conserve momentum: the forces sum to zero
    /// within rounding.
    #[test]
    fn the_corrected_pressure_gradient_is_closer_to_hydrostatic() {
        let (dp, nx, nz) = (0.01, 30, 30);
        let (depth, width) = (nz as f64 * dp, nx as f64 * dp);
        let domain = BoxSpec {
            min: [-0.1, -0.1],
            max: [width + 0.1, depth + 0.1],
        };
        let base = SimParams::for_test(dp, depth, 10.0, domain);
        let mut set = ParticleSet::default();
        for j in 0..nz {
            for i in 0..nx {
                let x = (i as f64 + 0.5) * dp;
                let z = (j as f64 + 0.5) * dp;
                let p = base.rho0 * base.g * (depth - z);
                let rho = base.rho0 * (1.0 + p / base.b).powf(1.0 / base.gamma);
                set.push([x, z], rho as f32, Kind::Fluid);
            }
        }
        let run = |kgc: Option<[f64; 2]>| {
            let mut p = base;
            p.alpha = 0.0;
            p.kgc = kgc;
            let mut b = CpuBackend::new(&set, p, PaddleKinematics::default()).unwrap();
            b.compute_rates();
            let (ace, _) = b.rates();
            let margin = 2.0 * p.h;
            let (mut err2, mut n, mut sum) = (0.0f64, 0usize, [0.0f64; 2]);
            for (q, a) in b.particles().iter().zip(ace) {
                sum[0] += a[0] as f64;
                sum[1] += a[1] as f64;
                let [x, z] = q.pos;
                if x > margin && x < width - margin && z > margin && z < depth - margin {
                    err2 += (a[0] as f64).powi(2) + (a[1] as f64 - p.g).powi(2);
                    n += 1;
                }
            }
            ((err2 / n as f64).sqrt(), sum.map(|s| s / set.len() as f64))
        };
        let (plain, plain_sum) = run(None);
        let (corrected, corrected_sum) = run(Some([0.8, 0.95]));
        eprintln!(
            "hydrostatic block: RMS error of the pressure term {plain:.3} m/s^2 plain, {corrected:.3} corrected; mean force {plain_sum:?}, {corrected_sum:?}"
        );
        assert!(corrected < 0.5 * plain, "{corrected} vs {plain}");
        for s in [plain_sum, corrected_sum] {
            assert!(s[0].abs() < 1e-3 && s[1].abs() < 1e-3, "{s:?}");
        }
    }
}
