//! Synthetic cases and frames for the tests: a resolved case built in code, lattices of fluid
//! over a bed of boundary particles with analytic fields, written as a case directory.

use flume_core::layout::CaseDir;
use flume_core::vtk::{write_frame, write_series, FrameOptions, SeriesEntry};
use flume_core::{Kind, ParticleSet, ResolvedCase};
use std::path::Path;

mod read_back;
mod synthetic_case;
pub use read_back::{python_on, read_csv, vtk_or_skip, vtk_script};
pub use synthetic_case::case;

/// [`case`] over the domain from `min` to `max`.
pub fn case_in(dp: f64, depth: f64, min: [f64; 2], max: [f64; 2]) -> ResolvedCase {
    case(dp, depth, flume_core::case::BoxSpec { min, max })
}

/// Fluid on a lattice, columns from `x0` (first column at x0 + dp/2) to `x1`, rows from
/// z = dp/2 up; a column's surface (its top row + dp/2) is the largest multiple of dp not
/// above `top(x)`. Under it
/// `bed_layers` rows of fixed boundary particles (z = -dp/2, -3dp/2, ...). `field(x, z)` gives
/// (u, v, rho, p) of a fluid particle; boundary particles are at rest with rho0 and p = 0.
pub fn block(
    dp: f64,
    x0: f64,
    x1: f64,
    top: impl Fn(f64) -> f64,
    bed_layers: usize,
    field: impl Fn(f64, f64) -> (f64, f64, f64, f64),
) -> (ParticleSet, Vec<f32>) {
    let mut s = ParticleSet::default();
    let mut press = Vec::new();
    let cols = ((x1 - x0) / dp).round() as usize;
    for i in 0..cols {
        let x = x0 + (i as f64 + 0.5) * dp;
        for j in 0..bed_layers {
            s.push([x, -(j as f64 + 0.5) * dp], 1000.0, Kind::Fixed);
            press.push(0.0);
        }
        let rows = (top(x) / dp + 1e-9).floor() as usize;
        for j in 0..rows {
            let z = (j as f64 + 0.5) * dp;
            let (u, v, rho, p) = field(x, z);
            s.push([x, z], rho as f32, Kind::Fluid);
            let k = s.len() - 1;
            s.vel[k] = [u as f32, v as f32];
            press.push(p as f32);
        }
    }
    (s, press)
}

/// Writes `case.yaml`, the frames and their series index into `root`.
pub fn write_case(
    root: &Path,
    case: &ResolvedCase,
    frames: &[(f64, ParticleSet, Vec<f32>)],
    with_press: bool,
) -> CaseDir {
    let mut arrays: Vec<&str> = flume_core::case::FRAME_ARRAYS.to_vec();
    if !with_press {
        arrays.retain(|a| *a != "Press");
    }
    write_case_with(root, case, frames, &arrays)
}

/// [`write_case`] with frames holding only the point `arrays` (as `run.output_arrays`).
pub fn write_case_with(
    root: &Path,
    case: &ResolvedCase,
    frames: &[(f64, ParticleSet, Vec<f32>)],
    arrays: &[&str],
) -> CaseDir {
    let dir = CaseDir::new(root);
    std::fs::create_dir_all(dir.frames_dir()).unwrap();
    case.save(&dir.case_file()).unwrap();
    let opts = FrameOptions {
        f64_points: false,
        arrays: arrays.iter().map(|a| a.to_string()).collect(),
    };
    let mut entries = Vec::new();
    for (i, (t, s, p)) in frames.iter().enumerate() {
        write_frame(&dir.frame(i), s, p, *t, &opts).unwrap();
        entries.push(SeriesEntry {
            name: CaseDir::frame_name(i),
            time: *t,
        });
    }
    write_series(&dir.series(), &entries).unwrap();
    dir
}

#[cfg(test)]
mod tests {
    /// The synthetic case is one a program accepts: written as a case directory and loaded
    /// back, it validates.
    #[test]
    fn the_synthetic_case_validates() {
        let tmp = tempfile::tempdir().unwrap();
        let case = super::case_in(0.02, 0.5, [-0.1, -0.1], [2.0, 1.0]);
        let dir = super::write_case(tmp.path(), &case, &[], true);
        let back = flume_core::ResolvedCase::load(&dir.case_file()).unwrap();
        assert_eq!(back.dp, 0.02);
    }
}
