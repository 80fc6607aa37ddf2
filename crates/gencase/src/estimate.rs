//! The particle count and memory a scene needs, computed from its geometry before any particle
//! is placed, so that a spacing far too fine (or a typo in `layers`) is refused at once instead
//! of filling for hours or exhausting the memory.

use crate::fill::{Region, Scene, Wall};
use crate::geometry::bounds;
use std::path::Path;

/// Peak bytes the fill and the writing of `initial.vtk` take per particle: the fill's lattice
/// set (16-byte keys, up to 58 bytes with hashbrown's growth) and its boundary and fluid lists
/// (40 and 24 bytes, up to three times that while a vector grows), the particle set (33 bytes,
/// growing), the normals (8), and the VTK writer's arrays (about 130 bytes), not all at once:
/// measured peaks are about 145 bytes a particle for the shipped cases, and the allocation
/// test (`crates/gencase/tests/alloc_bound.rs`) holds every generated case to this bound.
pub const BYTES_PER_PARTICLE: f64 = 400.0;

/// Fixed overhead of a run of gencase beyond the particles [bytes].
pub const BASE_BYTES: f64 = 8.0 * 1024.0 * 1024.0;

/// The most particles a case may have (see [`flume_core::resolve::MAX_PARTICLES`]).
pub const MAX_PARTICLES: f64 = flume_core::resolve::MAX_PARTICLES as f64;

/// The most lattice cells along either axis of the geometry (its extent / dp).
pub const MAX_CELLS_PER_AXIS: f64 = 1e7;

/// The most lattice points the fill may test (every primitive's bounding box in cells).
pub const MAX_LATTICE_VISITS: f64 = 4.0 * MAX_PARTICLES;

/// What filling a scene will take, from its geometry alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Particles: fluid area / dp^2, plus boundary area / dp^2 (boxes) and wall length x
    /// layers / dp (polylines, with their corners).
    pub particles: f64,
    /// Lattice points the fill tests (the primitives' bounding boxes in cells).
    pub lattice_visits: f64,
    /// The geometry's largest extent in cells (extent / dp).
    pub cells_per_axis: f64,
    /// Peak memory of the fill and the writing [bytes].
    pub bytes: f64,
}

fn polygon_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    let mut a = 0.0;
    for i in 0..n {
        let (u, v) = (p[i], p[(i + 1) % n]);
        a += u[0] * v[1] - v[0] * u[1];
    }
    0.5 * a.abs()
}

/// Cells of a box of size `w` x `h` at spacing `dp`, counting the partial cells at the edges.
fn cells(w: f64, h: f64, dp: f64) -> f64 {
    (w / dp + 2.0) * (h / dp + 2.0)
}

impl Estimate {
    /// The estimate for `scene`. Non-finite inputs give non-finite (refused) estimates.
    pub fn of(scene: &Scene) -> Self {
        let dp = scene.dp;
        let mut particles = 0.0;
        let mut visits = 0.0;
        let mut lo = [f64::INFINITY; 2];
        let mut hi = [f64::NEG_INFINITY; 2];
        let mut grow = |a: [f64; 2], b: [f64; 2]| {
            for k in 0..2 {
                lo[k] = lo[k].min(a[k]);
                hi[k] = hi[k].max(b[k]);
            }
        };
        let region = |r: &Region| -> (f64, f64, [f64; 2], [f64; 2]) {
            let (a, b) = r.bounds();
            let (w, h) = (b[0] - a[0], b[1] - a[1]);
            let area = match r {
                Region::Box(..) => w * h,
                Region::Polygon(p) => polygon_area(p).min(w * h),
            };
            (area / (dp * dp), cells(w, h, dp), a, b)
        };
        for f in &scene.fluid {
            let (n, v, a, b) = region(&f.region);
            particles += n;
            visits += v;
            grow(a, b);
        }
        for w in &scene.walls {
            match w {
                Wall::Solid(r, _, _) | Wall::Body(r, _, _) => {
                    let (n, v, a, b) = region(r);
                    particles += n;
                    visits += v;
                    grow(a, b);
                }
                Wall::Line(line, layers) => {
                    let l = *layers as f64;
                    let t = l * dp;
                    let length: f64 = line
                        .points
                        .windows(2)
                        .map(|s| ((s[1][0] - s[0][0]).powi(2) + (s[1][1] - s[0][1]).powi(2)).sqrt())
                        .sum();
                    // along the segments, plus a square of layers at every vertex (the corners)
                    particles += length / dp * l + line.points.len() as f64 * (l + 1.0).powi(2);
                    let (a, b) = bounds(&line.points);
                    let m = t + dp;
                    visits += cells(b[0] - a[0] + 2.0 * m, b[1] - a[1] + 2.0 * m, dp);
                    grow([a[0] - m, a[1] - m], [b[0] + m, b[1] + m]);
                }
            }
        }
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        Self {
            particles,
            lattice_visits: visits,
            cells_per_axis: extent / dp,
            bytes: BASE_BYTES + particles * BYTES_PER_PARTICLE,
        }
    }

    /// Why the scene cannot be filled whatever the memory (the hard bounds), or None.
    pub fn hard_limit(&self) -> Option<String> {
        if !within(self.cells_per_axis, MAX_CELLS_PER_AXIS) {
            Some(format!(
                "the geometry spans {} particle spacings, more than the {:.0e} one axis may have",
                count(self.cells_per_axis),
                MAX_CELLS_PER_AXIS
            ))
        } else if !within(self.particles, MAX_PARTICLES) {
            Some(format!(
                "the case would have about {} particles, more than the {} supported",
                count(self.particles),
                count(MAX_PARTICLES)
            ))
        } else if !within(self.lattice_visits, MAX_LATTICE_VISITS) {
            Some(format!(
                "filling would test {} lattice points (the shapes' bounding boxes), more than {}",
                count(self.lattice_visits),
                count(MAX_LATTICE_VISITS)
            ))
        } else {
            None
        }
    }

    /// Why the estimate exceeds `available` bytes of memory, or None.
    pub fn memory_limit(&self, available: Option<u64>) -> Option<String> {
        let avail = available? as f64;
        (self.bytes > avail).then(|| {
            format!(
                "the case would have about {} particles and needs about {} of memory to generate, {} are available (MemAvailable)",
                count(self.particles),
                bytes(self.bytes),
                bytes(avail)
            )
        })
    }
}

/// Whether `v` is a number no larger than `max` (NaN is not).
fn within(v: f64, max: f64) -> bool {
    v.is_finite() && v <= max
}

/// A count for messages: `1234567` as `1.23e6` when large, non-finite as is.
pub fn count(n: f64) -> String {
    if n.is_finite() && n < 1e6 {
        format!("{:.0}", n)
    } else {
        format!("{n:.3e}")
    }
}

/// Bytes for messages (MB, GB, or an exponent when absurd).
pub fn bytes(b: f64) -> String {
    if !b.is_finite() || b >= 1e15 {
        format!("{b:.3e} bytes")
    } else if b >= 1e9 {
        format!("{:.1} GB", b / 1e9)
    } else {
        format!("{:.0} MB", (b / 1e6).max(1.0))
    }
}

/// The memory available to a new process [bytes]: `MemAvailable` of `/proc/meminfo`, or None
/// where there is none (not Linux).
pub fn available_memory() -> Option<u64> {
    available_in(Path::new("/proc/meminfo"))
}

fn available_in(path: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(path).ok()?;
    parse_mem_available(&text)
}

/// `MemAvailable` in bytes from the text of `/proc/meminfo`.
pub fn parse_mem_available(text: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kb.checked_mul(1024)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fill::tests::tank;

    #[test]
    fn counts_area_and_walls() {
        let e = Estimate::of(&tank(0.02, 4));
        // 1250 fluid, (0.8 + 1 + 0.8) / 0.02 * 4 = 520 wall, 4 * 25 corners
        assert!(
            (e.particles - (1250.0 + 520.0 + 100.0)).abs() < 1e-6,
            "{e:?}"
        );
        assert!(e.hard_limit().is_none());
        assert!((e.cells_per_axis - (1.0 + 2.0 * 0.1) / 0.02).abs() < 1e-9);
    }

    #[test]
    fn absurd_spacings_and_layers_hit_the_hard_bounds() {
        let e = Estimate::of(&tank(1e-300, 4));
        assert!(e.hard_limit().unwrap().contains("particle spacings"));
        let e = Estimate::of(&tank(1e-6, 4));
        assert!(e.hard_limit().unwrap().contains("particles"), "{e:?}");
        let e = Estimate::of(&tank(0.02, 4_000_000_000));
        assert!(e.hard_limit().is_some());
        let e = Estimate::of(&tank(f64::NAN, 4));
        assert!(e.hard_limit().is_some());
    }

    #[test]
    fn memory_is_compared_with_what_is_available() {
        let e = Estimate::of(&tank(0.0005, 4));
        assert!(e.hard_limit().is_none());
        let m = e.memory_limit(Some(100 << 20)).unwrap();
        assert!(
            m.contains("2.0") && m.contains("particles") && m.contains("105 MB"),
            "{m}"
        );
        assert!(e.memory_limit(Some(1 << 40)).is_none());
        assert!(e.memory_limit(None).is_none());
        assert_eq!(
            parse_mem_available("MemTotal: 10 kB\nMemAvailable:   2048 kB\n"),
            Some(2048 * 1024)
        );
        assert_eq!(parse_mem_available("MemTotal: 10 kB\n"), None);
    }
}
