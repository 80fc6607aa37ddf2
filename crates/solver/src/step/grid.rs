//! The one cell grid of a run: cells of side 2h (the kernel support) from the domain's lower
//! corner, and the conversions between f64 positions and cell + f32 offset (the GPU's storage).

use super::params::SimParams;
use flume_core::case::BoxSpec;

/// The cell grid (cells of side 2h from the domain's lower corner).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// Lower-left corner of cell (0, 0) [m].
    pub origin: [f64; 2],
    /// Cell side [m].
    pub cell: f64,
    /// Cells along x.
    pub nx: usize,
    /// Cells along z.
    pub nz: usize,
}

impl Grid {
    /// The grid of `p`: cells of side 2h over the domain.
    pub fn new(p: &SimParams) -> Self {
        Self::with_cell(&p.domain, p.support)
    }

    /// A grid of cells of side `cell` covering `domain` (at least one cell each way).
    pub fn with_cell(domain: &BoxSpec, cell: f64) -> Self {
        let nx = (((domain.max[0] - domain.min[0]) / cell).ceil() as usize).max(1);
        let nz = (((domain.max[1] - domain.min[1]) / cell).ceil() as usize).max(1);
        Self {
            origin: domain.min,
            cell,
            nx,
            nz,
        }
    }

    /// Number of cells.
    pub fn ncell(&self) -> usize {
        self.nx * self.nz
    }

    /// A length from the origin as whole cells plus an f32 remainder in [0, cell).
    pub fn split(&self, d: f64) -> (i32, f32) {
        let c = (d / self.cell).floor();
        let mut ci = c as i32;
        let mut o = (d - ci as f64 * self.cell) as f32;
        let side = self.cell as f32;
        if o >= side {
            o -= side;
            ci += 1;
        }
        if o < 0.0 {
            o += side;
            ci -= 1;
        }
        (ci, o)
    }

    /// Position [m] as cell + offset.
    pub fn to_cell(&self, p: [f64; 2]) -> ([i32; 2], [f32; 2]) {
        let (cx, ox) = self.split(p[0] - self.origin[0]);
        let (cz, oz) = self.split(p[1] - self.origin[1]);
        ([cx, cz], [ox, oz])
    }

    /// Cell + offset as a position [m].
    pub fn to_pos(&self, c: [i32; 2], o: [f32; 2]) -> [f64; 2] {
        [
            self.origin[0] + c[0] as f64 * self.cell + o[0] as f64,
            self.origin[1] + c[1] as f64 * self.cell + o[1] as f64,
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Cell + f32 offset round-trips a position to 1e-8 m anywhere in a 30 m flume, and a
    /// 9.16e-7 m move at x = 27 m survives (plain f32 rounds it away).
    #[test]
    fn cell_offset_resolution() {
        let p = SimParams::for_test(
            0.02,
            1.4,
            10.0,
            BoxSpec {
                min: [-0.5, -0.3],
                max: [30.0, 2.0],
            },
        );
        let g = Grid::new(&p);
        for &x in &[-0.5, -0.123456789, 0.0, 1.0, 13.37, 27.0, 29.999999] {
            let (c, o) = g.to_cell([x, 0.7]);
            assert!(o[0] >= 0.0 && (o[0] as f64) < g.cell);
            let back = g.to_pos(c, o);
            assert!((back[0] - x).abs() < 1e-8, "{x} -> {back:?}");
            assert!((back[1] - 0.7).abs() < 1e-8);
        }
        let (c, o) = g.to_cell([27.0, 0.7]);
        let moved = g.to_pos(c, [o[0] + 9.16e-7, o[1]]);
        assert!((moved[0] - 27.0 - 9.16e-7).abs() < 1e-8);
    }
}
