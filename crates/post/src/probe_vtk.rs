//! A VTK file of each probe set per output time (legacy binary, big-endian, like the particle
//! frames), with a `.vtk.series` index so ParaView plays it in step with the particles.
//!
//! Points are (x, 0, z); elevation gauges sit on the surface they found (on still water where
//! none). Arrays hold the set's variables (`Vel` as a vector when both velocity components are
//! recorded).
//!
//! A `kind: grid` set is written as image data (`DATASET STRUCTURED_POINTS`: `DIMENSIONS nx 1
//! nz`, `ORIGIN`, `SPACING`, x fastest, as the grid is expanded), which ParaView colours as a
//! field directly; every other set, and a grid whose points do not form a regular lattice, is
//! a point cloud (`POLYDATA` vertices, and one polyline through lines, bed lines and elevation
//! gauges).
//!
//! VTK has no "empty" value: a probe with no fluid (a dry cell, left empty in the CSV files)
//! holds NaN in every array, which ParaView draws in the colour map's NaN colour.

use crate::probes::{ProbeKind, ProbeSet};
use crate::PostError;
use flume_core::fsio::write_atomic;
use flume_core::vtk::{write_series, SeriesEntry};
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataSet, Extent, ImageDataPiece, Piece, PolyDataPiece,
    Version, VertexNumbers, Vtk,
};

/// File name of set `name` at output number `i`.
pub fn file_name(name: &str, i: usize) -> String {
    format!("{name}_{i:04}.vtk")
}

/// A regular lattice of points in the x-z plane, x fastest (point `i` at column `i % nx`, row
/// `i / nx`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    /// Points along x.
    pub nx: usize,
    /// Points along z.
    pub nz: usize,
    /// The first point, (x, z) [m].
    pub origin: [f64; 2],
    /// Distance between neighbours along x and along z [m].
    pub spacing: [f64; 2],
}

/// The lattice that the points of a `kind: grid` set form, or `None` for another kind, fewer
/// than 2 points either way, or points off a regular lattice (within a millionth of the
/// spacing).
pub fn grid_lattice(set: &ProbeSet) -> Option<Lattice> {
    if set.kind != ProbeKind::Grid {
        return None;
    }
    let pts = &set.points;
    let first = pts.first()?;
    let (x0, z0) = (first.x, first.z);
    if !(x0.is_finite() && z0.is_finite()) {
        return None;
    }
    // the first row: the points before z changes
    let nx = pts.iter().take_while(|p| p.z == z0).count();
    if nx < 2 || !pts.len().is_multiple_of(nx) {
        return None;
    }
    let nz = pts.len() / nx;
    if nz < 2 {
        return None;
    }
    let dx = (pts[nx - 1].x - x0) / (nx - 1) as f64;
    let dz = (pts[(nz - 1) * nx].z - z0) / (nz - 1) as f64;
    if !(dx.is_finite() && dz.is_finite() && dx > 0.0 && dz > 0.0) {
        return None;
    }
    let tol = 1e-6 * dx.min(dz);
    let on = pts.iter().enumerate().all(|(i, p)| {
        let (ix, iz) = ((i % nx) as f64, (i / nx) as f64);
        (p.x - (x0 + ix * dx)).abs() <= tol && (p.z - (z0 + iz * dz)).abs() <= tol
    });
    on.then_some(Lattice {
        nx,
        nz,
        origin: [x0, z0],
        spacing: [dx, dz],
    })
}

/// Writes one file per time for `set` into `dir`, and `dir/<name>.vtk.series`; returns the
/// index's path. `values[i]` holds output `i`'s values, point by point, the set's variables
/// in order (NaN where a probe has no fluid); `eta_ref` is the still-water level [m] that
/// elevation gauges are drawn above.
pub fn write_set_series(
    dir: &Path,
    set: &ProbeSet,
    times: &[f64],
    values: &[Vec<f64>],
    eta_ref: f64,
) -> Result<PathBuf, PostError> {
    let lattice = grid_lattice(set);
    let mut entries = Vec::with_capacity(times.len());
    for (i, (t, vals)) in times.iter().zip(values).enumerate() {
        let name = file_name(&set.name, i);
        write_one(&dir.join(&name), set, lattice, *t, vals, eta_ref)?;
        entries.push(SeriesEntry { name, time: *t });
    }
    let index = dir.join(format!("{}.vtk.series", set.name));
    write_series(&index, &entries)?;
    Ok(index)
}

/// The point arrays: `Vel` (u, 0, w) when both velocity components are recorded, then one
/// scalar per variable. A value missing from `vals` (a short row) is NaN.
fn arrays(set: &ProbeSet, vals: &[f64]) -> Attributes {
    let n = set.points.len();
    let nv = set.vars.len();
    let col = |k: usize| -> Vec<f32> {
        (0..n)
            .map(|i| vals.get(i * nv + k).map_or(f32::NAN, |v| *v as f32))
            .collect()
    };
    let mut data = Attributes::new();
    let iu = set.vars.iter().position(|v| v.name() == "u");
    let iw = set.vars.iter().position(|v| matches!(v.name(), "v" | "w"));
    if let (Some(a), Some(b)) = (iu, iw) {
        let (u, w) = (col(a), col(b));
        let vel: Vec<f32> = u.iter().zip(&w).flat_map(|(u, w)| [*u, 0.0, *w]).collect();
        data.point.push(Attribute::vectors("Vel").with_data(vel));
    }
    for (k, var) in set.vars.iter().enumerate() {
        data.point
            .push(Attribute::scalars(var.name(), 1).with_data(col(k)));
    }
    data
}

/// The image data for a grid set on `lat`.
fn image_data(lat: Lattice, data: Attributes) -> DataSet {
    DataSet::ImageData {
        extent: Extent::Dims([lat.nx as u32, 1, lat.nz as u32]),
        origin: [lat.origin[0] as f32, 0.0, lat.origin[1] as f32],
        // one point across y: its spacing is unused, but VTK wants it positive
        spacing: [
            lat.spacing[0] as f32,
            lat.spacing[0] as f32,
            lat.spacing[1] as f32,
        ],
        meta: None,
        pieces: vec![Piece::Inline(Box::new(ImageDataPiece {
            extent: Extent::Dims([lat.nx as u32, 1, lat.nz as u32]),
            data,
        }))],
    }
}

/// The point cloud for any set.
fn poly_data(set: &ProbeSet, vals: &[f64], eta_ref: f64, data: Attributes) -> DataSet {
    let n = set.points.len();
    let nv = set.vars.len();
    let elev = set.kind == ProbeKind::Elevation;
    let pts: Vec<f64> = set
        .points
        .iter()
        .enumerate()
        .flat_map(|(i, p)| {
            let z = if elev {
                match vals.get(i * nv) {
                    Some(e) if e.is_finite() => e + eta_ref,
                    _ => eta_ref,
                }
            } else {
                p.z
            };
            [p.x, 0.0, z]
        })
        .collect();
    let mut verts = Vec::with_capacity(2 * n);
    for i in 0..n as u32 {
        verts.push(1);
        verts.push(i);
    }
    let lines = match set.kind {
        ProbeKind::Line | ProbeKind::Bed | ProbeKind::Elevation | ProbeKind::Face if n > 1 => {
            let mut v = vec![n as u32];
            v.extend(0..n as u32);
            Some(VertexNumbers::Legacy {
                num_cells: 1,
                vertices: v,
            })
        }
        _ => None,
    };
    DataSet::inline(PolyDataPiece {
        points: pts.into(),
        verts: Some(VertexNumbers::Legacy {
            num_cells: n as u32,
            vertices: verts,
        }),
        lines,
        data,
        ..Default::default()
    })
}

fn write_one(
    path: &Path,
    set: &ProbeSet,
    lattice: Option<Lattice>,
    time: f64,
    vals: &[f64],
    eta_ref: f64,
) -> Result<(), PostError> {
    let data = arrays(set, vals);
    let data = match lattice {
        Some(lat) => image_data(lat, data),
        None => poly_data(set, vals, eta_ref, data),
    };
    let vtk = Vtk {
        version: Version::new_legacy(4, 2),
        byte_order: ByteOrder::BigEndian,
        title: format!("openflume probes {} t={time:.9}", set.name),
        file_path: None,
        data,
    };
    write_atomic(path, |w| {
        vtk.write_legacy(w)
            .map_err(|e| std::io::Error::other(e.to_string()))
    })
    .map_err(|source| PostError::Io {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::probes::Variable;

    fn set(kind: ProbeKind, vars: Vec<Variable>, pts: &[[f64; 2]]) -> ProbeSet {
        ProbeSet {
            name: "g".into(),
            kind,
            vars,
            points: crate::probes::labelled_points(pts),
            z_top: 0.0,
            note: String::new(),
        }
    }

    /// A grid as `probes::expand` makes it: rows of x at each z.
    fn grid_pts(xs: &[f64], zs: &[f64]) -> Vec<[f64; 2]> {
        zs.iter()
            .flat_map(|z| xs.iter().map(move |x| [*x, *z]))
            .collect()
    }

    /// u, w, p, parsed as a probes file names them (robust to the enum's spelling).
    fn vel_vars() -> Vec<Variable> {
        ["u", "w", "p"]
            .iter()
            .map(|n| serde_json::from_str(&format!("\"{n}\"")).unwrap())
            .collect()
    }

    /// Header lines (before the binary data) of a legacy VTK file.
    fn header(path: &Path) -> Vec<String> {
        let b = std::fs::read(path).unwrap();
        String::from_utf8_lossy(&b)
            .lines()
            .filter(|l| !l.trim().is_empty())
            .take(6)
            .map(String::from)
            .collect()
    }

    #[test]
    fn a_lattice_is_found_only_on_a_regular_grid() {
        let xs: Vec<f64> = (0..5).map(|i| 1.0 + 0.1 * i as f64).collect();
        let zs: Vec<f64> = (0..3).map(|i| 0.05 + 0.2 * i as f64 / 2.0).collect();
        let g = set(ProbeKind::Grid, vec![Variable::U], &grid_pts(&xs, &zs));
        let lat = grid_lattice(&g).expect("a lattice");
        assert_eq!((lat.nx, lat.nz), (5, 3));
        assert!((lat.spacing[0] - 0.1).abs() < 1e-12 && (lat.spacing[1] - 0.1).abs() < 1e-12);
        assert_eq!(lat.origin, [1.0, 0.05]);
        // not a grid kind
        let mut p = g.clone();
        p.kind = ProbeKind::Points;
        assert_eq!(grid_lattice(&p), None);
        // a point moved off the lattice
        let mut bad = g.clone();
        bad.points[7].x += 0.01;
        assert_eq!(grid_lattice(&bad), None);
        // a ragged last row
        let mut ragged = g.clone();
        ragged.points.pop();
        assert_eq!(grid_lattice(&ragged), None);
        // one row only, or none
        let row = set(ProbeKind::Grid, vec![Variable::U], &grid_pts(&xs, &[0.1]));
        assert_eq!(grid_lattice(&row), None);
        assert_eq!(grid_lattice(&set(ProbeKind::Grid, vec![], &[])), None);
        // column-major order is not what expand makes: a point cloud
        let colmajor: Vec<[f64; 2]> = xs
            .iter()
            .flat_map(|x| zs.iter().map(move |z| [*x, *z]))
            .collect();
        assert_eq!(
            grid_lattice(&set(ProbeKind::Grid, vec![Variable::U], &colmajor)),
            None
        );
    }

    #[test]
    fn a_grid_set_is_written_as_structured_points_that_vtk_reads() {
        let dir = tempfile::tempdir().unwrap();
        let (nx, nz) = (4usize, 3usize);
        let xs: Vec<f64> = (0..nx).map(|i| 2.0 + 0.25 * i as f64).collect();
        let zs: Vec<f64> = (0..nz).map(|i| 0.1 + 0.05 * i as f64).collect();
        let vars = vel_vars();
        let nv = vars.len();
        let g = set(ProbeKind::Grid, vars, &grid_pts(&xs, &zs));
        let n = nx * nz;
        // the top row is dry (NaN)
        let frame = |t: f64| -> Vec<f64> {
            (0..n * nv)
                .map(|k| {
                    if k / nv >= (nz - 1) * nx {
                        f64::NAN
                    } else {
                        t + k as f64
                    }
                })
                .collect()
        };
        let times = [0.0, 0.5];
        let vals: Vec<Vec<f64>> = times.iter().map(|t| frame(*t)).collect();
        let idx = write_set_series(dir.path(), &g, &times, &vals, 0.0).unwrap();
        let series = std::fs::read_to_string(&idx).unwrap();
        assert!(
            series.contains("g_0001.vtk") && series.contains("0.5"),
            "{series}"
        );
        let f = dir.path().join(file_name("g", 1));
        let h = header(&f);
        assert_eq!(h[0], "# vtk DataFile Version 4.2");
        assert!(h[1].contains("t=0.5"), "{h:?}");
        assert_eq!(h[2], "BINARY");
        assert_eq!(h[3], "DATASET STRUCTURED_POINTS");
        assert_eq!(h[4], "DIMENSIONS 4 1 3");
        assert_eq!(h[5], "ORIGIN 2 0 0.1");
        let text = String::from_utf8_lossy(&std::fs::read(&f).unwrap()).into_owned();
        assert!(text.contains("\nSPACING 0.25 0.25 0.05\n"), "{h:?}");
        assert!(text.contains("POINT_DATA 12"));

        // read back with the real VTK library
        if !crate::testutil::vtk_or_skip(&f) {
            return;
        }
        let body = r#"
print(d.GetClassName())
print(d.IsA('vtkImageData'))
print(d.GetNumberOfPoints())
print(' '.join(str(v) for v in d.GetDimensions()))
print(' '.join('%.6g' % v for v in d.GetSpacing()))
print(','.join(pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())))
u = pd.GetArray('u')
print(sum(1 for i in range(u.GetNumberOfTuples()) if math.isnan(u.GetValue(i))))
print('%.6g' % u.GetValue(1))
"#;
        let script = crate::testutil::vtk_script("vtkStructuredPointsReader", body);
        let text = crate::testutil::python_on(&script, &f, "VTK");
        let l: Vec<&str> = text.lines().collect();
        assert_eq!(l[0], "vtkStructuredPoints", "{text}");
        assert_eq!(l[1], "1", "{text}");
        assert_eq!(l[2], "12", "{text}");
        assert_eq!(l[3], "4 1 3", "{text}");
        assert_eq!(l[4], "0.25 0.25 0.05", "{text}");
        let names: Vec<&str> = l[5].split(',').collect();
        assert!(names.contains(&"Vel") && names.contains(&"u"), "{text}");
        assert_eq!(names.len(), 1 + nv, "{text}");
        assert_eq!(l[6], "4", "the dry top row is NaN: {text}");
        // point 1's u at t = 0.5: 0.5 + 1 * nv
        assert_eq!(l[7], format!("{}", 0.5 + nv as f64), "{text}");
    }

    #[test]
    fn other_sets_stay_point_clouds() {
        let dir = tempfile::tempdir().unwrap();
        let pts = [[1.0, 0.1], [1.5, 0.2], [3.0, 0.05]];
        let s = set(ProbeKind::Points, vec![Variable::Pressure], &pts);
        write_set_series(dir.path(), &s, &[0.0], &[vec![1.0, 2.0, f64::NAN]], 0.0).unwrap();
        let h = header(&dir.path().join(file_name("g", 0)));
        assert_eq!(h[3], "DATASET POLYDATA");
        assert!(h[4].starts_with("POINTS 3 "), "{h:?}");
        // a grid off the lattice falls back to a point cloud
        let mut g = set(
            ProbeKind::Grid,
            vec![Variable::U],
            &grid_pts(&[0.0, 1.0], &[0.0, 1.0]),
        );
        g.points[3].z = 1.5;
        write_set_series(dir.path(), &g, &[0.0], &[vec![0.0; 4]], 0.0).unwrap();
        let h = header(&dir.path().join(file_name("g", 0)));
        assert_eq!(h[3], "DATASET POLYDATA");
        // a short row of values does not panic
        write_set_series(dir.path(), &s, &[0.0], &[vec![1.0]], 0.0).unwrap();
    }
}
