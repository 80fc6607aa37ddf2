//! The fused interaction pass (docs/physics.md §4): one walk over the cell list per half step
//! computes, for every particle, the acceleration, the density rate and the time-step maxima.
//!
//! Arithmetic is f32 on relative vectors: each particle carries its f32 offset from its cell's
//! corner (computed from the f64 position once per sort), and `r_ab` is the offset difference
//! plus the cell shift, so it is exact to f32 rounding of a few centimetres wherever the
//! particle is in the flume.
//!
//! Choices, as DualSPHysics makes them:
//! - momentum pressure term `(p_a + p_b) / (rho_a rho_b)`;
//! - a laminar viscosity on fluid and boundary neighbours (beside the artificial term where
//!   alpha > 0): `laminar`, Monaghan, Cleary & Gingold's
//!   `-16 nu m_b (v_ab . r_ab)/((r^2 + eta^2)(rho_a + rho_b)) grad_a W_ab`, or `laminar_lo_shao`,
//!   `4 nu m_b (r_ab . grad_a W_ab) / ((rho_a + rho_b)(r^2 + eta^2)) v_ab`;
//! - continuity `drho_a/dt = sum_b m_b (rho_a / rho_b) v_ab . grad_a W_ab`;
//! - a fluid particle interacts with fluid and boundary neighbours (pressure, artificial
//!   viscosity and continuity alike); a boundary particle computes only its continuity sum,
//!   over fluid neighbours only;
//! - density diffusion (none, Molteni, Fourtakas, Fourtakas full) sums over fluid neighbours
//!   only; with `molteni` and `fourtakas` a fluid particle with any boundary neighbour within 2h
//!   gets none, `fourtakas_full` keeps it.

pub mod gpu;
mod kgc;

#[cfg(test)]
mod gpu_tests;

use super::neighbours::CellList;
pub use crate::step::Consts;
use crate::step::LamForm;
use flume_core::case::DensityDiffusion;
use flume_core::eos::hydrostatic_ratio_minus_one;
use rayon::prelude::*;
use std::ops::Range;

/// The per-particle data the pass reads, in sorted order, single precision.
#[derive(Debug, Clone, Default)]
pub struct Hot {
    /// Offset from the particle's cell corner [m].
    pub off: Vec<[f32; 2]>,
    /// Velocity [m/s].
    pub vel: Vec<[f32; 2]>,
    /// Density [kg/m^3] and its inverse (one division per particle, not per pair).
    pub rho: Vec<[f32; 2]>,
    /// Pressure from the equation of state [Pa].
    pub press: Vec<f32>,
    /// Bucket key `2 cell + fluid`.
    pub key: Vec<u32>,
    /// The same data transposed into one array per quantity, rebuilt by [`interact`] at the
    /// start of each pass (so that whatever wrote the fields above, the mDBC pass included,
    /// is seen).
    pub lanes: Lanes,
}

impl Hot {
    /// The kernel gradient correction's matrix L = [xx, xz, zz] of sorted particle `i` in the
    /// last pass (docs/physics.md §4.1.1; the identity without the correction).
    pub fn correction_matrix(&self, i: usize) -> [f32; 3] {
        let l = &self.lanes;
        if i < l.lxx.len() {
            [l.lxx[i], l.lxz[i], l.lzz[i]]
        } else {
            kgc::IDENTITY
        }
    }
}

/// Lanes of the SIMD loop over candidates.
pub const L: usize = 8;

/// The hot data as structure of arrays, each padded with [`L`] zero entries so the last chunk
/// of a range can load whole vectors (lanes beyond a range are masked out).
#[derive(Debug, Clone, Default)]
pub struct Lanes {
    x: Vec<f32>,
    z: Vec<f32>,
    /// The particle's cell column, as an exact integer in f32.
    col: Vec<f32>,
    vx: Vec<f32>,
    vz: Vec<f32>,
    rho: Vec<f32>,
    irho: Vec<f32>,
    press: Vec<f32>,
    /// 1 for fluid, 0 for boundary.
    fluid: Vec<f32>,
    /// The particle's cell index.
    cell: Vec<u32>,
    /// The kernel gradient correction's matrices L = [xx, xz, zz] (docs/physics.md §4.1.1),
    /// filled only with the correction.
    lxx: Vec<f32>,
    lxz: Vec<f32>,
    lzz: Vec<f32>,
}

impl Lanes {
    /// Transposes `hot` (its first `n` entries).
    fn fill(&mut self, hot: &Hot, nx: usize, n: usize) {
        for v in [
            &mut self.x,
            &mut self.z,
            &mut self.col,
            &mut self.vx,
            &mut self.vz,
            &mut self.rho,
            &mut self.irho,
            &mut self.press,
            &mut self.fluid,
        ] {
            v.clear();
            v.resize(n + L, 0.0);
        }
        self.cell.clear();
        self.cell.extend(hot.key[..n].iter().map(|k| k >> 1));
        const B: usize = 4096;
        let Lanes {
            x,
            z,
            col,
            vx,
            vz,
            rho,
            irho,
            press,
            fluid,
            ..
        } = self;
        x[..n]
            .par_chunks_mut(B)
            .zip(z[..n].par_chunks_mut(B))
            .zip(col[..n].par_chunks_mut(B))
            .zip(vx[..n].par_chunks_mut(B))
            .zip(vz[..n].par_chunks_mut(B))
            .zip(rho[..n].par_chunks_mut(B))
            .zip(irho[..n].par_chunks_mut(B))
            .zip(press[..n].par_chunks_mut(B))
            .zip(fluid[..n].par_chunks_mut(B))
            .enumerate()
            .for_each(
                |(ci, ((((((((x, z), col), vx), vz), rho), irho), press), fluid))| {
                    let r = ci * B..ci * B + x.len();
                    let nx = nx as u32;
                    for (j, (((&key, off), vel), (rh, &p))) in hot.key[r.clone()]
                        .iter()
                        .zip(&hot.off[r.clone()])
                        .zip(&hot.vel[r.clone()])
                        .zip(hot.rho[r.clone()].iter().zip(&hot.press[r]))
                        .enumerate()
                    {
                        [x[j], z[j]] = *off;
                        col[j] = ((key >> 1) % nx) as f32;
                        [vx[j], vz[j]] = *vel;
                        [rho[j], irho[j]] = *rh;
                        press[j] = p;
                        fluid[j] = (key & 1) as f32;
                    }
                },
            );
    }
}

/// Maxima of one pass.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PassStats {
    /// max |a|^2 over fluid (no gravity) [m^2/s^4].
    pub ace2_max: f32,
    /// max |v|^2 over fluid [m^2/s^2].
    pub vel2_max: f32,
    /// max (v_ab . r_ab)/(r^2 + eta^2) over pairs with a fluid particle, at least 0 [1/s].
    pub visc_max: f32,
    /// Some rate came out NaN or infinite.
    pub nonfinite: bool,
}

impl PassStats {
    fn merge(a: Self, b: Self) -> Self {
        Self {
            ace2_max: a.ace2_max.max(b.ace2_max),
            vel2_max: a.vel2_max.max(b.vel2_max),
            visc_max: a.visc_max.max(b.visc_max),
            nonfinite: a.nonfinite || b.nonfinite,
        }
    }
}

const NONE: u8 = 0;
const MOLTENI: u8 = 1;
const FOURTAKAS: u8 = 2;
const FOURTAKAS_FULL: u8 = 3;

/// The shifting sums of a fluid particle a over all its neighbours b:
/// `[sum V_b dW/dx, sum V_b dW/dz, -sum V_b r_ab . grad W]` with V_b = m / rho_b, i.e. the
/// concentration gradient grad C_a and the position divergence div r_a (2 inside the fluid in
/// 2-D, less near the free surface). Boundary particles get zeros.
pub type ShiftSums = [f32; 3];

/// Computes `ace` (acceleration without gravity) and `drho` (density rate) of every particle
/// (sorted order: the first `hot.key.len()` entries) and the pass maxima; where `sums`, also
/// each particle's shifting sums into `shift` (docs/physics.md §5.3), which is as long as
/// `ace` either way. With the kernel gradient correction, `matrices` says whether its matrices
/// are computed afresh (a pass without earlier ones in this order computes them anyway).
pub fn interact(
    cells: &CellList,
    hot: &mut Hot,
    k: &Consts,
    out: Rates<'_>,
    sums: bool,
    matrices: Matrices,
) -> PassStats {
    let n = hot.key.len();
    #[cfg(target_arch = "x86_64")]
    let avx2 = std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    let avx2 = false;
    let mut lanes = std::mem::take(&mut hot.lanes);
    lanes.fill(hot, cells.nx, n);
    if k.kgc_hi > 0.0 && (matrices == Matrices::New || lanes.lxx.len() != n + L) {
        kgc::fill(cells, &mut lanes, n, k, avx2);
    }
    hot.lanes = lanes;
    run_with(cells, &hot.lanes, n, k, out, sums, avx2)
}

/// Whether a pass computes the kernel gradient correction's matrices afresh or keeps those of
/// the step's first pass (same particles in the same order; docs/physics.md §4.1.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Matrices {
    /// From the particles' present positions.
    New,
    /// Those of the last pass, where the particles have not been sorted since.
    Kept,
}

/// What one pass writes, per particle in sorted order.
#[derive(Debug)]
pub struct Rates<'a> {
    /// Acceleration without gravity [m/s^2].
    pub ace: &'a mut [[f32; 2]],
    /// Density rate [kg/m^3/s].
    pub drho: &'a mut [f32],
    /// Shifting sums, written only by a pass asked for them.
    pub shift: &'a mut [ShiftSums],
}

/// [`interact`] on filled lanes, with AVX2 or without.
fn run_with(
    cells: &CellList,
    hot: &Lanes,
    n: usize,
    k: &Consts,
    out: Rates<'_>,
    sums: bool,
    avx2: bool,
) -> PassStats {
    let out = Rates {
        ace: &mut out.ace[..n],
        drho: &mut out.drho[..n],
        shift: &mut out.shift[..n],
    };
    let lam = match (k.lam != 0.0, k.lam_form) {
        (false, _) => LAM_NONE,
        (true, LamForm::Mcg) => LAM_MCG,
        (true, LamForm::LoShao) => LAM_LO_SHAO,
    };
    let inp = Input { cells, hot, k };
    match (lam, sums) {
        (LAM_MCG, false) => with_kgc::<LAM_MCG, false>(inp, out, avx2),
        (LAM_LO_SHAO, false) => with_kgc::<LAM_LO_SHAO, false>(inp, out, avx2),
        (_, false) => with_kgc::<LAM_NONE, false>(inp, out, avx2),
        (LAM_MCG, true) => with_kgc::<LAM_MCG, true>(inp, out, avx2),
        (LAM_LO_SHAO, true) => with_kgc::<LAM_LO_SHAO, true>(inp, out, avx2),
        (_, true) => with_kgc::<LAM_NONE, true>(inp, out, avx2),
    }
}

/// What a pass reads: the cell list, the filled lanes and the constants.
#[derive(Clone, Copy)]
struct Input<'a> {
    cells: &'a CellList,
    hot: &'a Lanes,
    k: &'a Consts,
}

/// The laminar term of a pass: none, Monaghan-Cleary-Gingold's, Lo & Shao's.
const LAM_NONE: u8 = 0;
const LAM_MCG: u8 = 1;
const LAM_LO_SHAO: u8 = 2;

/// [`with_diffusion`] with the kernel gradient correction (`KG`, docs/physics.md §4.1.1) where
/// the case asks for it.
fn with_kgc<const LAM: u8, const SH: bool>(
    inp: Input<'_>,
    out: Rates<'_>,
    avx2: bool,
) -> PassStats {
    if inp.k.kgc_hi > 0.0 {
        with_diffusion::<LAM, SH, true>(inp, out, avx2)
    } else {
        with_diffusion::<LAM, SH, false>(inp, out, avx2)
    }
}

/// [`run`] for the case's diffusion term, with or without the laminar term (`LAM`), the
/// shifting sums (`SH`) and the kernel gradient correction (`KG`).
fn with_diffusion<const LAM: u8, const SH: bool, const KG: bool>(
    inp: Input<'_>,
    out: Rates<'_>,
    avx2: bool,
) -> PassStats {
    match inp.k.diffusion {
        DensityDiffusion::None => run::<NONE, LAM, SH, KG>(inp, out, avx2),
        DensityDiffusion::Molteni => run::<MOLTENI, LAM, SH, KG>(inp, out, avx2),
        DensityDiffusion::Fourtakas => run::<FOURTAKAS, LAM, SH, KG>(inp, out, avx2),
        DensityDiffusion::FourtakasFull => run::<FOURTAKAS_FULL, LAM, SH, KG>(inp, out, avx2),
    }
}

const CHUNK: usize = 256;

fn run<const D: u8, const LAM: u8, const SH: bool, const KG: bool>(
    inp: Input<'_>,
    out: Rates<'_>,
    avx2: bool,
) -> PassStats {
    out.ace
        .par_chunks_mut(CHUNK)
        .zip(out.drho.par_chunks_mut(CHUNK))
        .zip(out.shift.par_chunks_mut(CHUNK))
        .enumerate()
        .map(|(ci, ((ace, drho), shift))| {
            let out = Rates { ace, drho, shift };
            #[cfg(target_arch = "x86_64")]
            if avx2 {
                // SAFETY: `avx2` is true only where the CPU has AVX2 (checked by the caller).
                return unsafe { chunk_avx2::<D, LAM, SH, KG>(ci * CHUNK, inp, out) };
            }
            let _ = avx2;
            chunk::<D, LAM, SH, KG>(ci * CHUNK, inp, out)
        })
        .reduce(PassStats::default, PassStats::merge)
}

/// [`chunk`] compiled for AVX2 (8 lanes per instruction instead of SSE2's 4). The same
/// operations in the same order, and no FMA contraction, so the results are bit for bit those
/// of the SSE2 build.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn chunk_avx2<const D: u8, const LAM: u8, const SH: bool, const KG: bool>(
    first: usize,
    inp: Input<'_>,
    out: Rates<'_>,
) -> PassStats {
    chunk::<D, LAM, SH, KG>(first, inp, out)
}

/// The rates of sorted particles `first..first + out.ace.len()`.
#[inline(always)]
fn chunk<const D: u8, const LAM: u8, const SH: bool, const KG: bool>(
    first: usize,
    inp: Input<'_>,
    out: Rates<'_>,
) -> PassStats {
    let Input { cells, hot, k } = inp;
    let Rates { ace, drho, shift } = out;
    let mut st = PassStats::default();
    for j in 0..ace.len() {
        let i = first + j;
        let c = hot.cell[i] as usize;
        let (cx, cz) = (c % cells.nx, c / cells.nx);
        if hot.fluid[i] == 1.0 {
            let (a, dr, visc, sums) = fluid::<D, LAM, SH, KG>(i, cx, cz, cells, hot, k);
            ace[j] = a;
            drho[j] = dr;
            if SH {
                shift[j] = sums;
            }
            let v = [hot.vx[i], hot.vz[i]];
            st.ace2_max = st.ace2_max.max(a[0] * a[0] + a[1] * a[1]);
            st.vel2_max = st.vel2_max.max(v[0] * v[0] + v[1] * v[1]);
            st.visc_max = st.visc_max.max(visc);
            st.nonfinite |= !(a[0].is_finite() && a[1].is_finite() && dr.is_finite());
        } else {
            ace[j] = [0.0; 2];
            if SH {
                shift[j] = [0.0; 3];
            }
            let dr = boundary(i, cx, cz, cells, hot, k);
            drho[j] = dr;
            st.nonfinite |= !dr.is_finite();
        }
    }
    st
}

/// Per-lane sums of one fluid particle over its candidates.
#[derive(Clone, Copy, Default)]
struct Acc {
    ax: [f32; L],
    az: [f32; L],
    ar: [f32; L],
    dd: [f32; L],
    visc: [f32; L],
    /// Boundary neighbours within 2h (for the diffusion's wall rule).
    bound: [f32; L],
    /// Shifting: sum_b F r_ab / rho_b (x, z) and sum_b F r^2 / rho_b (times m: grad C, -div r).
    gx: [f32; L],
    gz: [f32; L],
    div: [f32; L],
}

/// The particle a whose neighbours are summed.
#[derive(Clone, Copy)]
struct Me {
    /// Offset from its cell's corner.
    o: [f32; 2],
    /// Its cell column as f32.
    col: f32,
    va: [f32; 2],
    ra: f32,
    pa: f32,
    ira: f32,
    /// Its kernel gradient correction matrix [xx, xz, zz] (identity without the correction).
    la: [f32; 3],
}

/// `L` entries of `v` from `base`, for `base` below the particle count `n`: the arrays hold
/// `n + L` entries (padded), so this never runs off the end. Unchecked because the nine checks
/// per chunk cost a tenth of the pass.
#[inline(always)]
fn load(v: &[f32], base: usize) -> &[f32; L] {
    debug_assert!(base + L <= v.len());
    // SAFETY: `base < n` (a sorted index) and `v.len() == n + L` ([`Lanes::fill`]).
    unsafe { &*(v.as_ptr().add(base) as *const [f32; L]) }
}

/// The cells around (cx, cz): rows `z0..=z1`, columns `x0..=x1`.
#[inline(always)]
fn around(cells: &CellList, cx: usize, cz: usize) -> (usize, usize, usize, usize) {
    (
        cz.saturating_sub(1),
        (cz + 1).min(cells.nz - 1),
        cx.saturating_sub(1),
        (cx + 1).min(cells.nx - 1),
    )
}

/// Row `z`, cell columns `x0..=x1`, of the cells around a particle at height `oz` in cell row `cz`:
/// that height in the row's frame and the row's sorted particles.
#[inline(always)]
fn row(
    cells: &CellList,
    k: &Consts,
    (oz, cz): (f32, usize),
    z: usize,
    (x0, x1): (usize, usize),
) -> (f32, Range<usize>) {
    let az = oz - (z as i32 - cz as i32) as f32 * k.cell;
    (az, cells.row_range(z, x0, x1))
}

/// The lane numbers, for the valid-lane mask `IOTA[l] < rem` (an f32 compare vectorises where
/// building a `[bool; L]` per chunk does not).
const IOTA: [f32; L] = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0];

/// The lanes left in a range, as the f32 bound of [`IOTA`].
#[inline(always)]
fn lanes_left(rem: usize) -> f32 {
    rem.min(L) as f32
}

/// The relative vector r_a - r_b and its square for the lanes from `base`: a's offset in b's
/// cell frame minus b's offset, as the cell-by-cell walk computed it (a's x offset shifted by
/// b's column difference in whole cells, exact).
#[inline(always)]
fn rel(me: &Me, az: f32, base: usize, hot: &Lanes, k: &Consts) -> ([f32; L], [f32; L], [f32; L]) {
    let (xb, zb, cb) = (load(&hot.x, base), load(&hot.z, base), load(&hot.col, base));
    let mut dx = [0.0; L];
    let mut dz = [0.0; L];
    let mut r2 = [0.0; L];
    for l in 0..L {
        let ax = me.o[0] - (cb[l] - me.col) * k.cell;
        dx[l] = ax - xb[l];
        dz[l] = az - zb[l];
        r2[l] = dx[l] * dx[l] + dz[l] * dz[l];
    }
    (dx, dz, r2)
}

/// The Wendland gradient factor of the lanes within the support (`m`), 0 elsewhere; the same
/// arithmetic as [`flume_core::kernel::Wendland::grad_factor`] without its branch.
#[inline(always)]
fn grad_factor(k: &Consts, r2: f32, m: bool) -> f32 {
    let q = r2.sqrt() * k.kernel.inv_h;
    let a = 1.0 - q / 2.0;
    let f = k.kernel.grad_coef * a * a * a;
    if m {
        f
    } else {
        0.0
    }
}

/// The rates of fluid particle `i` in cell (cx, cz): (acceleration, density rate, visc max,
/// shifting sums (zeros unless `SH`)).
#[inline(always)]
fn fluid<const D: u8, const LAM: u8, const SH: bool, const KG: bool>(
    i: usize,
    cx: usize,
    cz: usize,
    cells: &CellList,
    hot: &Lanes,
    k: &Consts,
) -> ([f32; 2], f32, f32, ShiftSums) {
    let ra = hot.rho[i];
    let me = Me {
        o: [hot.x[i], hot.z[i]],
        col: hot.col[i],
        va: [hot.vx[i], hot.vz[i]],
        ra,
        pa: hot.press[i],
        ira: 1.0 / ra,
        la: if KG {
            [hot.lxx[i], hot.lxz[i], hot.lzz[i]]
        } else {
            kgc::IDENTITY
        },
    };
    let mut acc = Acc::default();
    // Plain loops, no closures: a closure would be compiled without the caller's AVX2.
    let (z0, z1, x0, x1) = around(cells, cx, cz);
    for z in z0..=z1 {
        let (az, r) = row(cells, k, (me.o[1], cz), z, (x0, x1));
        let mut base = r.start;
        while base < r.end {
            pairs::<D, LAM, SH, KG>(base, lanes_left(r.end - base), az, &me, hot, k, &mut acc);
            base += L;
        }
    }
    let sum = |v: &[f32; L]| v.iter().sum::<f32>();
    let visc = acc.visc.iter().fold(0.0f32, |a, &b| a.max(b));
    let mut dr = k.mass * ra * sum(&acc.ar);
    let near_wall = sum(&acc.bound) > 0.0;
    if D != NONE && (D == FOURTAKAS_FULL || !near_wall) {
        dr += match D {
            MOLTENI => k.ddt * k.mass * sum(&acc.dd),
            _ => -k.ddt * k.mass * sum(&acc.dd),
        };
    }
    let sums = if SH {
        [
            k.mass * sum(&acc.gx),
            k.mass * sum(&acc.gz),
            -k.mass * sum(&acc.div),
        ]
    } else {
        [0.0; 3]
    };
    (
        [k.mass * sum(&acc.ax), k.mass * sum(&acc.az)],
        dr,
        visc,
        sums,
    )
}

/// Fluid particle a against the [`L`] candidates from `base` (fluid and boundary; those beyond
/// 2h or beyond the range's `rem` lanes contribute nothing). Branch-free, so the compiler vectorises it.
#[inline(always)]
fn pairs<const D: u8, const LAM: u8, const SH: bool, const KG: bool>(
    base: usize,
    rem: f32,
    az: f32,
    me: &Me,
    hot: &Lanes,
    k: &Consts,
    acc: &mut Acc,
) {
    let Me {
        va, ra, pa, ira, ..
    } = *me;
    let (dx, dz, r2) = rel(me, az, base, hot, k);
    let (vx, vz) = (load(&hot.vx, base), load(&hot.vz, base));
    let (rho, irho, press) = (
        load(&hot.rho, base),
        load(&hot.irho, base),
        load(&hot.press, base),
    );
    let fl = load(&hot.fluid, base);
    let lb = if KG {
        [
            load(&hot.lxx, base),
            load(&hot.lxz, base),
            load(&hot.lzz, base),
        ]
    } else {
        [&[0.0; L]; 3]
    };
    for l in 0..L {
        let m = (IOTA[l] < rem) & (r2[l] < k.support2);
        let fac = grad_factor(k, r2[l], m);
        let (frx, frz) = (fac * dx[l], fac * dz[l]);
        let dvx = va[0] - vx[l];
        let dvz = va[1] - vz[l];
        let (rb, irb) = (rho[l], irho[l]);
        // One division for 1/(r^2 + eta^2) and 1/(rho_a + rho_b).
        let (r2e, rab) = (r2[l] + k.eta2, ra + rb);
        let inv = 1.0 / (r2e * rab);
        let inv_r2e = inv * rab;
        let dot_rr2 = (dvx * dx[l] + dvz * dz[l]) * inv_r2e;
        let vm = if m { dot_rr2 } else { 0.0 };
        acc.visc[l] = if vm > acc.visc[l] { vm } else { acc.visc[l] };
        // (p_a + p_b)/(rho_a rho_b) + Pi_ab, Pi_ab = -alpha c0 h dot/(r^2+eta^2) / rho_mean.
        let mut term = (pa + press[l]) * ira * irb;
        if KG {
            // the pressure term along (L_a + L_b)/2 grad W (docs/physics.md §4.1.1), the
            // viscous terms below along grad W
            let sxx = 0.5 * (me.la[0] + lb[0][l]);
            let sxz = 0.5 * (me.la[1] + lb[1][l]);
            let szz = 0.5 * (me.la[2] + lb[2][l]);
            acc.ax[l] -= term * (sxx * frx + sxz * frz);
            acc.az[l] -= term * (sxz * frx + szz * frz);
            term = 0.0;
        }
        // Branch-free: the sign of v_ab . r_ab is a coin toss the CPU cannot predict.
        let neg = if dot_rr2 < 0.0 { dot_rr2 } else { 0.0 };
        term -= k.visc * neg * (inv * r2e);
        if LAM == LAM_MCG {
            // the artificial term's form on every pair, 16 nu for 2 alpha c0 h
            term -= k.lam * dot_rr2 * (inv * r2e);
        }
        acc.ax[l] -= term * frx;
        acc.az[l] -= term * frz;
        if LAM == LAM_LO_SHAO {
            // Lo & Shao: 4 nu (r . grad W) / ((rho_a + rho_b)(r^2 + eta^2)) v_ab, per m_b.
            let lam = k.lam * (fac * r2[l]) * inv;
            acc.ax[l] += lam * dvx;
            acc.az[l] += lam * dvz;
        }
        acc.ar[l] += (dvx * frx + dvz * frz) * irb;
        if SH {
            // every neighbour, fluid and boundary, fills the concentration
            acc.gx[l] += frx * irb;
            acc.gz[l] += frz * irb;
            acc.div[l] += fac * r2[l] * irb;
        }
        if D != NONE {
            // Diffusion over fluid neighbours only; a boundary neighbour marks the wall.
            let f = fl[l];
            acc.bound[l] += if m { 1.0 - f } else { 0.0 };
            let dd = match D {
                MOLTENI => (ra * irb - 1.0) * fac * r2[l] * inv_r2e,
                _ => {
                    let rho_h = k.rho0 * hydrostatic_ratio_minus_one(k.kg * dz[l], k.inv_gamma);
                    ((rb - ra) - rho_h) * fac * r2[l] * irb * inv_r2e
                }
            };
            acc.dd[l] += if f == 1.0 { dd } else { 0.0 };
        }
    }
}

/// The density rate of boundary particle `i`: continuity over fluid neighbours only.
#[inline(always)]
fn boundary(i: usize, cx: usize, cz: usize, cells: &CellList, hot: &Lanes, k: &Consts) -> f32 {
    let me = Me {
        o: [hot.x[i], hot.z[i]],
        col: hot.col[i],
        va: [hot.vx[i], hot.vz[i]],
        ra: hot.rho[i],
        pa: 0.0,
        ira: 0.0,
        la: kgc::IDENTITY,
    };
    let mut ar = [0.0f32; L];
    let (z0, z1, x0, x1) = around(cells, cx, cz);
    for z in z0..=z1 {
        let (az, r) = row(cells, k, (me.o[1], cz), z, (x0, x1));
        let mut base = r.start;
        while base < r.end {
            let rem = lanes_left(r.end - base);
            let (dx, dz, r2) = rel(&me, az, base, hot, k);
            let (vx, vz) = (load(&hot.vx, base), load(&hot.vz, base));
            let (irho, fl) = (load(&hot.irho, base), load(&hot.fluid, base));
            for l in 0..L {
                let m = (IOTA[l] < rem) & (r2[l] < k.support2) & (fl[l] == 1.0);
                let fac = grad_factor(k, r2[l], m);
                ar[l] += ((me.va[0] - vx[l]) * dx[l] + (me.va[1] - vz[l]) * dz[l]) * fac * irho[l];
            }
            base += L;
        }
    }
    k.mass * me.ra * ar.iter().sum::<f32>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::step::SimParams;
    use crate::testutil::lcg;
    use flume_core::case::BoxSpec;
    use flume_core::eos::tait_pressure;

    fn out<'a>(
        ace: &'a mut [[f32; 2]],
        drho: &'a mut [f32],
        shift: &'a mut [ShiftSums],
    ) -> Rates<'a> {
        Rates { ace, drho, shift }
    }

    /// The pass without AVX2 (SSE2 only) on `hot`'s filled lanes: maxima, accelerations and
    /// density rates.
    #[allow(clippy::type_complexity)]
    fn sse2_rates(cells: &CellList, hot: &Hot, k: &Consts) -> (PassStats, Vec<[f32; 2]>, Vec<f32>) {
        let n = hot.key.len();
        let (mut a, mut d, mut sh) = (vec![[0.0; 2]; n], vec![0.0; n], vec![[0.0; 3]; n]);
        let st = run_with(
            cells,
            &hot.lanes,
            n,
            k,
            out(&mut a, &mut d, &mut sh),
            true,
            false,
        );
        (st, a, d)
    }

    /// A jittered lattice with random densities and velocities, a bed of boundary particles
    /// (the bottom 3 rows, some moving), sorted; returns the cell list, the hot data (sorted)
    /// and the positions, densities and velocities in sorted order (f64).
    #[allow(clippy::type_complexity)]
    pub(super) fn setup(p: &SimParams) -> (CellList, Hot, Vec<([f64; 2], f64, [f64; 2], bool)>) {
        let dp = p.dp;
        let mut seed = 11;
        let mut pts = Vec::new();
        for j in 0..24 {
            for i in 0..40 {
                let x = 0.1 + i as f64 * dp + 0.2 * dp * (lcg(&mut seed) - 0.5);
                let z = 0.02 + j as f64 * dp + 0.2 * dp * (lcg(&mut seed) - 0.5);
                let fluid = j >= 3;
                let rho = 990.0 + 25.0 * lcg(&mut seed);
                let v = if fluid {
                    [lcg(&mut seed) - 0.5, lcg(&mut seed) - 0.5]
                } else {
                    [0.3 * (i % 2) as f64, 0.0]
                };
                pts.push(([x, z], rho, v, fluid));
            }
        }
        let mut cells = CellList::new(&p.domain, 2.0 * p.h);
        let n = pts.len();
        cells.sort(n, |i| (pts[i].0, pts[i].3, false));
        let perm = cells.perm().to_vec();
        let sorted: Vec<_> = perm.iter().map(|&i| pts[i as usize]).collect();
        let mut hot = Hot::default();
        for (s, &(pos, rho, v, _)) in sorted.iter().enumerate() {
            let key = cells.key_of(perm[s] as usize);
            let c = (key >> 1) as usize;
            let o = cells.cell_origin(c % cells.nx, c / cells.nx);
            hot.off
                .push([(pos[0] - o[0]) as f32, (pos[1] - o[1]) as f32]);
            hot.vel.push([v[0] as f32, v[1] as f32]);
            hot.rho.push([rho as f32, (1.0 / rho) as f32]);
            hot.press
                .push(tait_pressure(rho, p.rho0, p.b, p.gamma) as f32);
            hot.key.push(key);
        }
        (cells, hot, sorted)
    }

    /// The tests' parameters: dp 0.02 in a 1.2 m x 0.8 m domain.
    pub(super) fn params() -> SimParams {
        let domain = BoxSpec {
            min: [0.0, 0.0],
            max: [1.2, 0.8],
        };
        SimParams::for_test(0.02, 0.5, 10.0, domain)
    }

    /// [`setup`] and one pass over it (with the shifting sums, the matrices afresh).
    struct Passed {
        cells: CellList,
        hot: Hot,
        k: Consts,
        st: PassStats,
        ace: Vec<[f32; 2]>,
        drho: Vec<f32>,
        parts: Vec<([f64; 2], f64, [f64; 2], bool)>,
    }

    fn setup_and_pass(p: &SimParams) -> Passed {
        let (cells, mut hot, parts) = setup(p);
        let k = Consts::new(p, &crate::step::Grid::new(p));
        let n = parts.len();
        let (mut ace, mut drho, mut sh) = (vec![[0.0; 2]; n], vec![0.0; n], vec![[0.0; 3]; n]);
        let st = interact(
            &cells,
            &mut hot,
            &k,
            out(&mut ace, &mut drho, &mut sh),
            true,
            Matrices::New,
        );
        Passed {
            cells,
            hot,
            k,
            st,
            ace,
            drho,
            parts,
        }
    }

    /// The pass by brute force over all pairs in f64 (the formulas of the module's header).
    fn reference(p: &SimParams, parts: &[([f64; 2], f64, [f64; 2], bool)]) -> Vec<([f64; 2], f64)> {
        let kern = flume_core::kernel::Wendland::new(p.h);
        let press = |r: f64| tait_pressure(r, p.rho0, p.b, p.gamma);
        let (m, h) = (p.mass, p.h);
        parts
            .iter()
            .map(|&(pa, ra, va, fa)| {
                let (mut acc, mut ar, mut dd, mut wall) = ([0.0f64; 2], 0.0, 0.0, false);
                for &(pb, rb, vb, fb) in parts {
                    let d = [pa[0] - pb[0], pa[1] - pb[1]];
                    let r2 = d[0] * d[0] + d[1] * d[1];
                    if r2 >= 4.0 * h * h || (!fa && !fb) {
                        continue;
                    }
                    let fac = kern.grad_factor(r2.sqrt());
                    let dv = [va[0] - vb[0], va[1] - vb[1]];
                    let dot = dv[0] * d[0] + dv[1] * d[1];
                    ar += dot * fac / rb;
                    if !fa {
                        continue;
                    }
                    wall |= !fb;
                    let mu = dot / (r2 + p.eta2);
                    let pi = if mu < 0.0 {
                        -2.0 * p.alpha * p.c0 * h * mu / (ra + rb)
                    } else {
                        0.0
                    };
                    let term = (press(ra) + press(rb)) / (ra * rb) + pi;
                    acc[0] -= m * term * fac * d[0];
                    acc[1] -= m * term * fac * d[1];
                    let nu = p.laminar_nu();
                    let (mcg, lo_shao) = match p.viscosity {
                        flume_core::case::Viscosity::LaminarLoShao => (0.0, 4.0 * nu),
                        _ => (16.0 * nu, 0.0),
                    };
                    let visc = -mcg * dot / (r2 + p.eta2) / (ra + rb);
                    acc[0] -= m * visc * fac * d[0];
                    acc[1] -= m * visc * fac * d[1];
                    let lam = lo_shao * fac * r2 / ((ra + rb) * (r2 + p.eta2));
                    acc[0] += m * lam * dv[0];
                    acc[1] += m * lam * dv[1];
                    if fb {
                        let rh =
                            p.rho0 * ((1.0 + p.rho0 * p.g / p.b * d[1]).powf(1.0 / p.gamma) - 1.0);
                        dd += match p.diffusion {
                            DensityDiffusion::Molteni => (ra / rb - 1.0) * fac * r2 / (r2 + p.eta2),
                            _ => -((rb - ra) - rh) * fac * r2 / rb / (r2 + p.eta2),
                        };
                    }
                }
                let mut dr = m * ra * ar;
                let keep = match p.diffusion {
                    DensityDiffusion::None => false,
                    DensityDiffusion::FourtakasFull => true,
                    _ => !wall,
                };
                if keep {
                    dr += 2.0 * h * p.delta * p.c0 * m * dd;
                }
                (if fa { acc } else { [0.0; 2] }, dr)
            })
            .collect()
    }

    /// The laminar term alone (the pass with it minus the pass without) against brute force in
    /// f64, within 1e-3 of its largest value, and large enough in this setup (above 1 % of the
    /// largest acceleration) for the comparison to mean something; AVX2 against SSE2 bit for bit.
    #[test]
    fn laminar_term_matches_brute_force() {
        let mut p = params();
        p.alpha = 0.0;
        p.nu = 0.02;
        let rates = |p: &SimParams| {
            let r = setup_and_pass(p);
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                let (_, a2, d2) = sse2_rates(&r.cells, &r.hot, &r.k);
                assert!(a2 == r.ace && d2 == r.drho, "SSE2 and AVX2 differ");
            }
            (r.ace, reference(p, &r.parts))
        };
        let (plain, want_plain) = rates(&p);
        for form in [
            flume_core::case::Viscosity::Laminar,
            flume_core::case::Viscosity::LaminarLoShao,
        ] {
            p.viscosity = form;
            let (lam, want_lam) = rates(&p);
            check_laminar(&plain, &want_plain, &lam, &want_lam, form);
        }
    }

    /// The laminar term (`lam` minus `plain`) against brute force (`want_*`).
    fn check_laminar(
        plain: &[[f32; 2]],
        want_plain: &[([f64; 2], f64)],
        lam: &[[f32; 2]],
        want_lam: &[([f64; 2], f64)],
        form: flume_core::case::Viscosity,
    ) {
        let amax = want_lam
            .iter()
            .map(|w| w.0[0].hypot(w.0[1]))
            .fold(0.0, f64::max);
        let mut dmax = 0.0f64;
        let mut worst = 0.0f64;
        for s in 0..lam.len() {
            for c in 0..2 {
                let want = want_lam[s].0[c] - want_plain[s].0[c];
                let got = lam[s][c] as f64 - plain[s][c] as f64;
                dmax = dmax.max(want.abs());
                worst = worst.max((got - want).abs());
            }
        }
        assert!(
            dmax > 0.01 * amax,
            "{form:?}: laminar term {dmax} vs |a| {amax}"
        );
        assert!(
            worst < 1e-3 * dmax,
            "{form:?}: laminar term off by {worst} (largest {dmax})"
        );
    }

    /// The lane pass against brute force in f64, for each diffusion term, and the AVX2 build
    /// against the SSE2 one bit for bit.
    #[test]
    fn pass_matches_brute_force_and_avx2_matches_sse2() {
        for diffusion in [
            DensityDiffusion::None,
            DensityDiffusion::Molteni,
            DensityDiffusion::Fourtakas,
            DensityDiffusion::FourtakasFull,
        ] {
            let mut p = params();
            p.alpha = 0.2;
            p.diffusion = diffusion;
            let r = setup_and_pass(&p);
            let (st, ace, drho, parts) = (r.st, &r.ace, &r.drho, &r.parts);
            let n = parts.len();
            assert!(!st.nonfinite && st.visc_max > 0.0);
            let want = reference(&p, parts);
            let amax = want
                .iter()
                .map(|w| w.0[0].hypot(w.0[1]))
                .fold(0.0, f64::max);
            let dmax = want.iter().map(|w| w.1.abs()).fold(0.0, f64::max);
            for s in 0..n {
                for c in 0..2 {
                    let e = (ace[s][c] as f64 - want[s].0[c]).abs();
                    assert!(
                        e < 1e-4 * amax,
                        "{diffusion:?} ace {s}: {:?} vs {:?}",
                        ace[s],
                        want[s].0
                    );
                }
                let e = (drho[s] as f64 - want[s].1).abs();
                assert!(
                    e < 1e-4 * dmax,
                    "{diffusion:?} drho {s}: {} vs {}",
                    drho[s],
                    want[s].1
                );
            }
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("avx2") {
                let (st2, a2, d2) = sse2_rates(&r.cells, &r.hot, &r.k);
                assert_eq!(st, st2);
                assert!(
                    &a2 == ace && &d2 == drho,
                    "{diffusion:?}: SSE2 and AVX2 differ"
                );
            }
        }
    }
}
