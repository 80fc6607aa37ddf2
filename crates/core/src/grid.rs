//! A uniform cell grid over 2-D points, for neighbour queries around arbitrary points
//! (probes, gauges). Points are bucketed by cell with a counting sort; a query visits the
//! 3 x 3 cells around a location.

/// Points bucketed into square cells of side `cell` (normally the kernel support 2h).
#[derive(Debug, Clone)]
pub struct CellGrid {
    origin: [f64; 2],
    cell: f64,
    dims: [usize; 2],
    /// `start[c]..start[c + 1]` indexes `order` for cell c.
    start: Vec<u32>,
    /// Point indices sorted by cell.
    order: Vec<u32>,
}

/// Bounding box of points, (min, max): (+inf, -inf) for no points.
pub fn bounds(points: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for p in points {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    (lo, hi)
}

impl CellGrid {
    /// Buckets `points` into cells of side `cell`.
    pub fn new(points: &[[f64; 2]], cell: f64) -> Self {
        let (mut lo, mut hi) = bounds(points);
        if points.is_empty() {
            lo = [0.0; 2];
            hi = [0.0; 2];
        }
        let dims = [
            ((hi[0] - lo[0]) / cell).floor() as usize + 1,
            ((hi[1] - lo[1]) / cell).floor() as usize + 1,
        ];
        let ncell = dims[0] * dims[1];
        let mut grid = Self {
            origin: lo,
            cell,
            dims,
            start: vec![0; ncell + 1],
            order: vec![0; points.len()],
        };
        let cells: Vec<usize> = points
            .iter()
            .map(|p| grid.cell_of(p).unwrap_or(0))
            .collect();
        for &c in &cells {
            grid.start[c + 1] += 1;
        }
        for c in 0..ncell {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        for (i, &c) in cells.iter().enumerate() {
            grid.order[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    fn coords(&self, p: &[f64; 2]) -> [i64; 2] {
        [
            ((p[0] - self.origin[0]) / self.cell).floor() as i64,
            ((p[1] - self.origin[1]) / self.cell).floor() as i64,
        ]
    }

    fn cell_of(&self, p: &[f64; 2]) -> Option<usize> {
        let [i, j] = self.coords(p);
        (i >= 0 && j >= 0 && (i as usize) < self.dims[0] && (j as usize) < self.dims[1])
            .then(|| j as usize * self.dims[0] + i as usize)
    }

    /// Calls `f` with the index of every point in the 3 x 3 cells around `p` (a superset of
    /// the points within one cell size of `p`).
    pub fn for_each_near(&self, p: [f64; 2], mut f: impl FnMut(usize)) {
        let [ci, cj] = self.coords(&p);
        for j in (cj - 1)..=(cj + 1) {
            if j < 0 || j as usize >= self.dims[1] {
                continue;
            }
            let i0 = (ci - 1).max(0);
            let i1 = (ci + 1).min(self.dims[0] as i64 - 1);
            if i0 > i1 {
                continue;
            }
            let row = j as usize * self.dims[0];
            let a = self.start[row + i0 as usize] as usize;
            let b = self.start[row + i1 as usize + 1] as usize;
            for &k in &self.order[a..b] {
                f(k as usize);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_all_points_within_a_cell() {
        let pts: Vec<[f64; 2]> = (0..400)
            .map(|i| {
                [
                    ((i * 37) % 101) as f64 * 0.013,
                    ((i * 53) % 97) as f64 * 0.011,
                ]
            })
            .collect();
        let g = CellGrid::new(&pts, 0.05);
        for q in [
            [0.3, 0.4],
            [0.0, 0.0],
            [1.3, 1.06],
            [-0.2, 0.5],
            [0.77, 0.1],
        ] {
            let mut found = Vec::new();
            g.for_each_near(q, |k| found.push(k));
            for (k, p) in pts.iter().enumerate() {
                let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt();
                if d < 0.05 {
                    assert!(found.contains(&k), "point {k} at {d} missed for {q:?}");
                }
            }
        }
    }
}
