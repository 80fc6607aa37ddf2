//! Plane geometry for the fill: signed distance to a wall polyline, point in polygon.

use flume_core::case::Side;

/// A wall's interface as a polyline, with the wall on one side.
#[derive(Debug, Clone)]
pub struct WallLine {
    /// Vertices [x, z].
    pub points: Vec<[f64; 2]>,
    /// Which side of the direction of travel the wall lies on.
    pub side: Side,
}

impl WallLine {
    /// The unit normal of segment `i`, pointing into the wall.
    fn normal(&self, i: usize) -> [f64; 2] {
        let (a, b) = (self.points[i], self.points[i + 1]);
        let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
        let len = (dx * dx + dz * dz).sqrt().max(f64::MIN_POSITIVE);
        match self.side {
            Side::Right => [dz / len, -dx / len],
            Side::Left => [-dz / len, dx / len],
        }
    }

    /// Signed distance from `p` to the interface: positive inside the wall, negative on the
    /// fluid side. Near a vertex the sign comes from the sum of the adjacent normals, so convex
    /// and reflex corners are both handled. Beyond the open ends (outside the first and last
    /// segments' spans) the distance is infinite: walls end square, without caps.
    pub fn signed_distance(&self, p: [f64; 2]) -> f64 {
        self.closest(p).0
    }

    /// The signed distance (as [`WallLine::signed_distance`]) and the closest point of the
    /// interface to `p` (`p` itself where there is none).
    pub fn closest(&self, p: [f64; 2]) -> (f64, [f64; 2]) {
        let nseg = self.points.len() - 1;
        let mut best = f64::INFINITY;
        let mut sign = 1.0;
        let mut at = p;
        for i in 0..nseg {
            let (a, b) = (self.points[i], self.points[i + 1]);
            let (dx, dz) = (b[0] - a[0], b[1] - a[1]);
            let len2 = dx * dx + dz * dz;
            if len2 == 0.0 {
                continue;
            }
            let t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / len2;
            // Open ends have no cap: the wall stops square with its first and last vertex.
            if (i == 0 && t < 0.0) || (i == nseg - 1 && t > 1.0) {
                continue;
            }
            let (normal, c) = if t <= 0.0 {
                (self.vertex_normal(i), a)
            } else if t >= 1.0 {
                (self.vertex_normal(i + 1), b)
            } else {
                (self.normal(i), [a[0] + t * dx, a[1] + t * dz])
            };
            let r = [p[0] - c[0], p[1] - c[1]];
            let d = (r[0] * r[0] + r[1] * r[1]).sqrt();
            if d < best {
                best = d;
                at = c;
                sign = if r[0] * normal[0] + r[1] * normal[1] >= 0.0 {
                    1.0
                } else {
                    -1.0
                };
            }
        }
        (sign * best, at)
    }

    /// Pseudo-normal at vertex `v`: the sum of the adjacent segments' normals.
    fn vertex_normal(&self, v: usize) -> [f64; 2] {
        let nseg = self.points.len() - 1;
        let mut n = [0.0, 0.0];
        if v > 0 {
            let a = self.normal(v - 1);
            n = [n[0] + a[0], n[1] + a[1]];
        }
        if v < nseg {
            let b = self.normal(v);
            n = [n[0] + b[0], n[1] + b[1]];
        }
        n
    }

    /// Bounding box of the vertices, (min, max).
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        bounds(&self.points)
    }
}

pub use flume_core::grid::bounds;

/// Whether `p` is inside the closed polygon `poly` (even-odd rule).
pub fn in_polygon(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (poly[i], poly[j]);
        if (a[1] > p[1]) != (b[1] > p[1])
            && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]
        {
            inside = !inside;
        }
        j = i;
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tank_signed_distance() {
        // A tank: left wall down, bed, right wall up; wall on the right = outside.
        let w = WallLine {
            points: vec![[0.0, 1.0], [0.0, 0.0], [2.0, 0.0], [2.0, 1.0]],
            side: Side::Right,
        };
        assert!((w.signed_distance([1.0, 0.3]) + 0.3).abs() < 1e-12);
        assert!((w.signed_distance([1.0, -0.01]) - 0.01).abs() < 1e-12);
        assert!((w.signed_distance([-0.02, 0.5]) - 0.02).abs() < 1e-12);
        assert!((w.signed_distance([2.05, 0.5]) - 0.05).abs() < 1e-12);
        // outside corner: positive, distance to the vertex
        assert!((w.signed_distance([-0.03, -0.04]) - 0.05).abs() < 1e-12);
        // inside corner: negative
        assert!(w.signed_distance([0.01, 0.02]) < 0.0);
    }

    #[test]
    fn step_top_corner_is_not_wall() {
        // bed, a step up at x = 1 to z = 0.2, wall below (right of travel)
        let w = WallLine {
            points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 0.2], [2.0, 0.2]],
            side: Side::Right,
        };
        assert!(w.signed_distance([1.01, 0.21]) < 0.0, "above the step");
        assert!(
            w.signed_distance([0.99, 0.19]) < 0.0,
            "left of the step face"
        );
        assert!(w.signed_distance([1.01, 0.19]) > 0.0, "inside the step");
    }

    #[test]
    fn polygon() {
        let tri = [[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]];
        assert!(in_polygon(&tri, [0.2, 0.2]));
        assert!(!in_polygon(&tri, [0.6, 0.6]));
    }
}
