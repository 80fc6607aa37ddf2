//! Cell-list neighbour search (cell size 2h, the kernel support) with a counting sort.
//!
//! Each particle gets a bucket key `2 c + f`, c the row-major cell index (x fastest) and
//! f = 1 for fluid, 0 for boundary; removed particles get the last key. A stable counting sort
//! by key gives a permutation; the backend reorders its arrays with it, so that within a cell the
//! boundary particles come first, then the fluid ones, and a cell's neighbours in one grid row
//! lie next to each other in memory. The interaction then walks cell ranges: no per-particle
//! neighbour lists. Particles outside the grid (boundary particles only; fluid outside the
//! domain is removed) are clamped into the edge cells.

pub mod gpu;

#[cfg(test)]
mod gpu_tests;
pub mod scan;

use crate::step::Grid;
use flume_core::case::BoxSpec;
use rayon::prelude::*;
use std::ops::Range;

/// The cell grid over the domain, and the bucket ranges of the last sort.
#[derive(Debug, Clone)]
pub struct CellList {
    /// Lower-left corner of cell (0, 0) [m].
    pub origin: [f64; 2],
    /// Cell side [m] (2h).
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along z.
    pub nz: usize,
    /// `starts[k]..starts[k + 1]` is bucket k in sorted order (length 2 ncell + 2).
    starts: Vec<u32>,
    /// Bucket key per particle, in the order given to [`CellList::sort`].
    keys: Vec<u32>,
    /// Sorted position -> index before the sort.
    perm: Vec<u32>,
}

impl CellList {
    /// A grid of cells of side `cell` covering `domain`.
    pub fn new(domain: &BoxSpec, cell: f64) -> Self {
        Self::on(&Grid::with_cell(domain, cell))
    }

    /// The cell list over `grid` (the run's one grid, [`Grid::new`]).
    pub fn on(grid: &Grid) -> Self {
        let Grid {
            origin,
            cell,
            nx,
            nz,
        } = *grid;
        Self {
            origin,
            cell,
            nx,
            nz,
            starts: vec![0; 2 * nx * nz + 2],
            keys: Vec::new(),
            perm: Vec::new(),
        }
    }

    /// Number of cells.
    pub fn ncell(&self) -> usize {
        self.nx * self.nz
    }

    /// Cell coordinates of `p`, clamped into the grid.
    #[inline]
    pub fn coords(&self, p: [f64; 2]) -> (usize, usize) {
        let fx = ((p[0] - self.origin[0]) / self.cell).floor();
        let fz = ((p[1] - self.origin[1]) / self.cell).floor();
        // `as usize` saturates negatives and NaN to 0.
        (
            (fx as usize).min(self.nx - 1),
            (fz as usize).min(self.nz - 1),
        )
    }

    /// Lower-left corner of cell (cx, cz) [m].
    #[inline]
    pub fn cell_origin(&self, cx: usize, cz: usize) -> [f64; 2] {
        [
            self.origin[0] + cx as f64 * self.cell,
            self.origin[1] + cz as f64 * self.cell,
        ]
    }

    /// Bins and sorts. `info(i)` gives particle i's position, whether it is fluid and whether it
    /// is removed. Afterwards [`CellList::perm`] maps sorted positions to old indices; returns
    /// the number of particles kept (the removed ones sort to the end).
    pub fn sort<F>(&mut self, n: usize, info: F) -> usize
    where
        F: Fn(usize) -> ([f64; 2], bool, bool) + Sync,
    {
        let removed_key = (2 * self.ncell()) as u32;
        self.keys.resize(n, 0);
        let (nx, nz, origin, cell) = (self.nx, self.nz, self.origin, self.cell);
        self.keys
            .par_iter_mut()
            .enumerate()
            .with_min_len(4096)
            .for_each(|(i, k)| {
                let (p, fluid, removed) = info(i);
                *k = if removed {
                    removed_key
                } else {
                    let fx = ((p[0] - origin[0]) / cell).floor();
                    let fz = ((p[1] - origin[1]) / cell).floor();
                    let cx = (fx as usize).min(nx - 1);
                    let cz = (fz as usize).min(nz - 1);
                    2 * (cz * nx + cx) as u32 + fluid as u32
                };
            });
        // Counting sort: histogram, exclusive prefix sum, stable scatter.
        self.starts.iter_mut().for_each(|s| *s = 0);
        for &k in &self.keys {
            self.starts[k as usize + 1] += 1;
        }
        for k in 1..self.starts.len() {
            self.starts[k] += self.starts[k - 1];
        }
        self.perm.resize(n, 0);
        // Scatter using starts as running cursors, then shift them back.
        for (i, &k) in self.keys.iter().enumerate() {
            let c = &mut self.starts[k as usize];
            self.perm[*c as usize] = i as u32;
            *c += 1;
        }
        for k in (1..self.starts.len()).rev() {
            self.starts[k] = self.starts[k - 1];
        }
        self.starts[0] = 0;
        self.starts[removed_key as usize] as usize
    }

    /// Sorted position -> index before the last sort.
    pub fn perm(&self) -> &[u32] {
        &self.perm
    }

    /// Bucket key of particle `old` (index before the sort).
    #[inline]
    pub fn key_of(&self, old: usize) -> u32 {
        self.keys[old]
    }

    /// Sorted range of the boundary particles of cell `c`.
    #[inline]
    pub fn boundary(&self, c: usize) -> Range<usize> {
        self.starts[2 * c] as usize..self.starts[2 * c + 1] as usize
    }

    /// Sorted range of the fluid particles of cell `c`.
    #[inline]
    pub fn fluid(&self, c: usize) -> Range<usize> {
        self.starts[2 * c + 1] as usize..self.starts[2 * c + 2] as usize
    }

    /// Sorted range of all particles (boundary and fluid) of cells `x0..=x1` of row `z`: the
    /// buckets of consecutive cells in a row are adjacent, so this is one contiguous range.
    #[inline]
    pub fn row_range(&self, z: usize, x0: usize, x1: usize) -> Range<usize> {
        let r = z * self.nx;
        self.starts[2 * (r + x0)] as usize..self.starts[2 * (r + x1) + 2] as usize
    }

    /// Calls `f(range, dj)` for each of the up to 3 rows of the 3 x 3 cells around cell
    /// (cx, cz): `range` is [`CellList::row_range`] of the row's up to 3 cells, `dj` the row's
    /// offset in cells.
    #[inline(always)]
    pub fn for_each_row_around(&self, cx: usize, cz: usize, mut f: impl FnMut(Range<usize>, i32)) {
        let z0 = cz.saturating_sub(1);
        let z1 = (cz + 1).min(self.nz - 1);
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(self.nx - 1);
        for z in z0..=z1 {
            f(self.row_range(z, x0, x1), z as i32 - cz as i32);
        }
    }

    /// Calls `f(c, di, dj)` for each of the up to 3 x 3 cells around cell (cx, cz), with their
    /// offsets di, dj in cells.
    #[inline(always)]
    pub fn for_each_around(&self, cx: usize, cz: usize, mut f: impl FnMut(usize, i32, i32)) {
        let z0 = cz.saturating_sub(1);
        let z1 = (cz + 1).min(self.nz - 1);
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(self.nx - 1);
        for z in z0..=z1 {
            let row = z * self.nx;
            for x in x0..=x1 {
                f(row + x, x as i32 - cx as i32, z as i32 - cz as i32);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testutil::lcg;

    #[test]
    fn cell_ranges_find_exactly_the_brute_force_neighbours() {
        let domain = BoxSpec {
            min: [-0.3, -0.1],
            max: [1.2, 0.7],
        };
        let support = 0.07;
        let mut seed = 7;
        let n = 3000;
        let pts: Vec<[f64; 2]> = (0..n)
            .map(|_| [-0.35 + 1.6 * lcg(&mut seed), -0.12 + 0.85 * lcg(&mut seed)])
            .collect();
        let fluid: Vec<bool> = (0..n).map(|i| i % 3 != 0).collect();
        let removed: Vec<bool> = (0..n).map(|i| i % 97 == 0).collect();
        let mut cl = CellList::new(&domain, support);
        let kept = cl.sort(n, |i| (pts[i], fluid[i], removed[i]));
        assert_eq!(kept, removed.iter().filter(|r| !**r).count());
        let perm = cl.perm().to_vec();
        // Every kept particle appears once, in its own cell's bucket of the right kind.
        let mut seen = vec![false; n];
        for (s, &old) in perm.iter().enumerate().take(kept) {
            assert!(!removed[old as usize]);
            assert!(!seen[old as usize]);
            seen[old as usize] = true;
            let (cx, cz) = cl.coords(pts[old as usize]);
            let c = cz * cl.nx + cx;
            let r = if fluid[old as usize] {
                cl.fluid(c)
            } else {
                cl.boundary(c)
            };
            assert!(r.contains(&s), "particle {old} not in its bucket");
        }
        // Neighbours through the cells equal brute force, for particles inside the domain.
        for s in 0..kept {
            let a = perm[s] as usize;
            let pa = pts[a];
            let inside = pa[0] >= domain.min[0]
                && pa[0] < domain.max[0]
                && pa[1] >= domain.min[1]
                && pa[1] < domain.max[1];
            if !inside {
                continue;
            }
            let (cx, cz) = cl.coords(pa);
            let mut found = Vec::new();
            cl.for_each_around(cx, cz, |c, _, _| {
                for r in [cl.boundary(c), cl.fluid(c)] {
                    for t in r {
                        let b = perm[t] as usize;
                        let d = ((pts[b][0] - pa[0]).powi(2) + (pts[b][1] - pa[1]).powi(2)).sqrt();
                        if d < support {
                            found.push(b);
                        }
                    }
                }
            });
            found.sort();
            let mut brute: Vec<usize> = (0..n)
                .filter(|&b| !removed[b])
                .filter(|&b| {
                    ((pts[b][0] - pa[0]).powi(2) + (pts[b][1] - pa[1]).powi(2)).sqrt() < support
                })
                .collect();
            brute.sort();
            assert_eq!(found, brute, "neighbours of {a}");
        }
    }
}
