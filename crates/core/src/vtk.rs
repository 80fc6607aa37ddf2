//! Particle frames as legacy binary VTK (big-endian; POLYDATA with one vertex per particle),
//! through vtkio, and the `.vtk.series` index ParaView reads with true time values.
//!
//! Points are written as (x, 0, z): the flume's vertical plane, as DualSPHysics does. Point
//! arrays: `Vel` (vector, m/s), `Rhop` (kg/m^3), `Press` (Pa), `Type` (0 fluid, 1 fixed,
//! 2 moving), `Idp` (particle id). The title line carries the time.

use crate::fsio::write_atomic;
use crate::particles::{Kind, ParticleSet};
use std::path::{Path, PathBuf};
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataSet, IOBuffer, Piece, PolyDataPiece, Version,
    VertexNumbers, Vtk,
};

/// Errors reading or writing frames.
#[derive(Debug, thiserror::Error)]
pub enum VtkError {
    /// An I/O failure.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a particle frame this toolkit can read.
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The frame lacks point arrays that are needed (it was written with `run.output_arrays`
    /// leaving them out); see [`Frame::require`].
    #[error("{}", missing_message(path, missing, needed_for))]
    MissingArrays {
        /// The file.
        path: PathBuf,
        /// The arrays it lacks (`Vel`, `Rhop`, ...).
        missing: Vec<String>,
        /// What needs them ("u and v of probe set `g`"), or empty.
        needed_for: String,
    },
}

fn missing_message(path: &Path, missing: &[String], needed_for: &str) -> String {
    let many = missing.len() > 1;
    let list = quoted_list(missing);
    let what = if needed_for.is_empty() {
        String::new()
    } else {
        format!(", needed for {needed_for}")
    };
    format!(
        "{}: the frame has no {list} array{}{what}: the run was written with `run.output_arrays` lacking {}; rerun the solver with {list} in run.output_arrays (or leave the key out: the default writes all of {})",
        path.display(),
        if many { "s" } else { "" },
        if many { "them" } else { "it" },
        crate::case::FRAME_ARRAYS.join(", ")
    )
}

/// `` `a`, `b` and `c` ``.
fn quoted_list(names: &[String]) -> String {
    let q: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match q.len() {
        0 => String::new(),
        1 => q[0].clone(),
        n => format!("{} and {}", q[..n - 1].join(", "), q[n - 1]),
    }
}

fn format_err(path: &Path, message: impl Into<String>) -> VtkError {
    VtkError::Format {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// Which point arrays a frame file holds. A frame written with `run.output_arrays` leaving
/// some out lacks them; [`read_frame`] then puts placeholders in the [`ParticleSet`] (velocity
/// 0, density 1000, all fluid, ids by index) that must not be used as data: check with
/// [`Frame::require`] first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct FrameArrays {
    /// `Vel`: the velocities.
    pub vel: bool,
    /// `Rhop`: the densities.
    pub rhop: bool,
    /// `Press`: the pressures.
    pub press: bool,
    /// `Type`: fluid, fixed or moving.
    pub kind: bool,
    /// `Idp`: the particle ids.
    pub idp: bool,
    /// `Normal`: the boundary normals.
    pub normal: bool,
}

impl FrameArrays {
    /// Whether the array named `name` (`Vel`, `Rhop`, `Press`, `Type`, `Idp`, `Normal`) is
    /// present; false for any other name.
    pub fn has(&self, name: &str) -> bool {
        match name {
            "Vel" => self.vel,
            "Rhop" => self.rhop,
            "Press" => self.press,
            "Type" => self.kind,
            "Idp" => self.idp,
            "Normal" => self.normal,
            _ => false,
        }
    }
}

/// A frame read back: particles, pressure (if present) and time (if in the title).
#[derive(Debug, Clone)]
pub struct Frame {
    /// The file it was read from.
    pub path: PathBuf,
    /// Which point arrays the file holds; the particles' fields of a missing one are
    /// placeholders, not data.
    pub arrays: FrameArrays,
    /// The particles.
    pub particles: ParticleSet,
    /// Pressure per particle [Pa], if the file has `Press`.
    pub press: Option<Vec<f32>>,
    /// Simulated time [s], from the title.
    pub time: Option<f64>,
    /// Boundary normals (vector from a boundary particle to its wall's interface), if the
    /// file has `Normal` (gencase's initial.vtk does).
    pub normals: Option<Vec<[f32; 2]>>,
}

impl Frame {
    /// Ok when the file holds every array in `arrays` (of `Vel`, `Rhop`, `Press`, `Type`,
    /// `Idp`, `Normal`); else [`VtkError::MissingArrays`] naming the file, the missing arrays and
    /// how to write them (`run.output_arrays`).
    pub fn require(&self, arrays: &[&str]) -> Result<(), VtkError> {
        self.require_for(arrays, "")
    }

    /// [`Frame::require`], the message saying what the arrays are needed for (`needed_for`,
    /// e.g. "u and v of probe set `g`"; empty for nothing said).
    pub fn require_for(&self, arrays: &[&str], needed_for: &str) -> Result<(), VtkError> {
        let mut missing: Vec<String> = Vec::new();
        for a in arrays {
            if !self.arrays.has(a) && !missing.iter().any(|m| m == a) {
                missing.push(a.to_string());
            }
        }
        if missing.is_empty() {
            return Ok(());
        }
        Err(VtkError::MissingArrays {
            path: self.path.clone(),
            missing,
            needed_for: needed_for.to_string(),
        })
    }
}

/// What to write into a frame.
#[derive(Debug, Clone)]
pub struct FrameOptions {
    /// Point arrays to write (of `Vel`, `Rhop`, `Press`, `Type`, `Idp`).
    pub arrays: Vec<String>,
    /// Points in double precision (the initial case) or single (frames, smaller).
    pub f64_points: bool,
}

impl Default for FrameOptions {
    fn default() -> Self {
        Self {
            arrays: crate::case::FRAME_ARRAYS
                .iter()
                .map(|s| s.to_string())
                .collect(),
            f64_points: true,
        }
    }
}

const TITLE_PREFIX: &str = "openflume particles t=";

/// Writes particles (with their pressure `press`) at time `time` to `path`, atomically.
pub fn write_frame(
    path: &Path,
    particles: &ParticleSet,
    press: &[f32],
    time: f64,
    opts: &FrameOptions,
) -> Result<(), VtkError> {
    write_frame_with_normals(path, particles, press, None, time, opts)
}

/// [`write_frame`] with an optional `Normal` vector array (boundary normals, zero for fluid).
pub fn write_frame_with_normals(
    path: &Path,
    particles: &ParticleSet,
    press: &[f32],
    normals: Option<&[[f32; 2]]>,
    time: f64,
    opts: &FrameOptions,
) -> Result<(), VtkError> {
    let n = particles.len();
    let points: IOBuffer = if opts.f64_points {
        particles
            .pos
            .iter()
            .flat_map(|p| [p[0], 0.0, p[1]])
            .collect::<Vec<f64>>()
            .into()
    } else {
        particles
            .pos
            .iter()
            .flat_map(|p| [p[0] as f32, 0.0, p[1] as f32])
            .collect::<Vec<f32>>()
            .into()
    };
    let mut data = Attributes::new();
    let want = |a: &str| opts.arrays.iter().any(|s| s == a);
    if want("Vel") {
        let v: Vec<f32> = particles
            .vel
            .iter()
            .flat_map(|v| [v[0], 0.0, v[1]])
            .collect();
        data.point.push(Attribute::vectors("Vel").with_data(v));
    }
    if want("Rhop") {
        data.point
            .push(Attribute::scalars("Rhop", 1).with_data(particles.rho.clone()));
    }
    if want("Press") {
        data.point
            .push(Attribute::scalars("Press", 1).with_data(press.to_vec()));
    }
    if want("Type") {
        let t: Vec<u8> = particles.kind.iter().map(|&k| k as u8).collect();
        data.point.push(Attribute::scalars("Type", 1).with_data(t));
    }
    if want("Idp") {
        data.point
            .push(Attribute::scalars("Idp", 1).with_data(particles.id.clone()));
    }
    if let Some(nv) = normals {
        let v: Vec<f32> = nv.iter().flat_map(|v| [v[0], 0.0, v[1]]).collect();
        data.point.push(Attribute::vectors("Normal").with_data(v));
    }
    let mut verts = Vec::with_capacity(2 * n);
    for i in 0..n as u32 {
        verts.push(1);
        verts.push(i);
    }
    let vtk = Vtk {
        version: Version::new_legacy(4, 2),
        byte_order: ByteOrder::BigEndian,
        title: format!("{TITLE_PREFIX}{time:.9}"),
        file_path: None,
        data: DataSet::inline(PolyDataPiece {
            points,
            verts: Some(VertexNumbers::Legacy {
                num_cells: n as u32,
                vertices: verts,
            }),
            data,
            ..Default::default()
        }),
    };
    write_atomic(path, |w| encode_legacy(vtk, w)).map_err(|source| VtkError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Writes `vtk` as legacy VTK into `w`. vtkio wraps an I/O failure in its own error and loses
/// its kind (a full disk read `Write error: ... Some(StorageFull)`): the first I/O error is
/// kept and returned as it was, so a full disk is reported as one.
fn encode_legacy(vtk: Vtk, w: &mut dyn std::io::Write) -> std::io::Result<()> {
    let mut rec = crate::fsio::KeepFirstError::new(w);
    match vtk.write_legacy(&mut rec) {
        Ok(()) => Ok(()),
        Err(e) => Err(rec
            .take_error()
            .unwrap_or_else(|| std::io::Error::other(format!("cannot encode the frame: {e}")))),
    }
}

/// Reads a particle frame written by [`write_frame`] (or any legacy VTK POLYDATA with the same
/// arrays). [`Frame::arrays`] records which arrays the file holds; for a missing one the
/// particles carry placeholders (velocity 0, density 1000, all fluid, ids by index) that are
/// not data: callers that use a field check it with [`Frame::require`].
pub fn read_frame(path: &Path) -> Result<Frame, VtkError> {
    let bytes = std::fs::read(path).map_err(|source| VtkError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    if !bytes.starts_with(b"# vtk DataFile") {
        return Err(format_err(
            path,
            "not a legacy VTK file (no '# vtk DataFile' header)",
        ));
    }
    check_counts(&bytes).map_err(|e| format_err(path, e.to_string()))?;
    let vtk = Vtk::parse_legacy_be(&bytes[..]).map_err(|e| {
        format_err(
            path,
            format!("cannot parse the VTK file (truncated or corrupt?): {e}"),
        )
    })?;
    let time = vtk
        .title
        .strip_prefix(TITLE_PREFIX)
        .and_then(|t| t.trim().parse::<f64>().ok());
    let piece = match vtk.data {
        DataSet::PolyData { mut pieces, .. } if pieces.len() == 1 => match pieces.remove(0) {
            Piece::Inline(p) => *p,
            _ => return Err(format_err(path, "expected inline POLYDATA")),
        },
        _ => return Err(format_err(path, "expected a POLYDATA particle file")),
    };
    let coords: Vec<f64> = piece
        .points
        .cast_into::<f64>()
        .ok_or_else(|| format_err(path, "points are not numbers"))?;
    if !coords.len().is_multiple_of(3) {
        return Err(format_err(path, "point coordinates are not triples"));
    }
    let n = coords.len() / 3;
    let mut set = ParticleSet {
        pos: coords.chunks_exact(3).map(|c| [c[0], c[2]]).collect(),
        vel: vec![[0.0; 2]; n],
        rho: vec![1000.0; n],
        kind: vec![Kind::Fluid; n],
        id: (0..n as u32).collect(),
    };
    if set
        .pos
        .iter()
        .any(|p| !(p[0].is_finite() && p[1].is_finite()))
    {
        return Err(format_err(path, "a particle position is not finite"));
    }
    let mut press = None;
    let mut normals = None;
    let mut arrays = FrameArrays::default();
    for attr in piece.data.point {
        let Attribute::DataArray(a) = attr else {
            continue;
        };
        let check = |len: usize, comp: usize| {
            if len != n * comp {
                Err(format_err(
                    path,
                    format!("array {} has {len} values for {n} points", a.name),
                ))
            } else {
                Ok(())
            }
        };
        match a.name.as_str() {
            "Vel" => {
                arrays.vel = true;
                let v: Vec<f32> = a.data.cast_into().unwrap_or_default();
                check(v.len(), 3)?;
                set.vel = v.chunks_exact(3).map(|c| [c[0], c[2]]).collect();
            }
            "Rhop" => {
                arrays.rhop = true;
                let v: Vec<f32> = a.data.cast_into().unwrap_or_default();
                check(v.len(), 1)?;
                set.rho = v;
            }
            "Normal" => {
                arrays.normal = true;
                let v: Vec<f32> = a.data.cast_into().unwrap_or_default();
                check(v.len(), 3)?;
                normals = Some(v.chunks_exact(3).map(|c| [c[0], c[2]]).collect());
            }
            "Press" => {
                arrays.press = true;
                let v: Vec<f32> = a.data.cast_into().unwrap_or_default();
                check(v.len(), 1)?;
                press = Some(v);
            }
            "Type" => {
                arrays.kind = true;
                let v: Vec<u8> = a.data.cast_into().unwrap_or_default();
                check(v.len(), 1)?;
                set.kind = v
                    .iter()
                    .map(|&c| {
                        Kind::from_code(c)
                            .ok_or_else(|| format_err(path, format!("unknown particle Type {c}")))
                    })
                    .collect::<Result<_, _>>()?;
            }
            "Idp" => {
                arrays.idp = true;
                let v: Vec<u32> = a.data.cast_into().unwrap_or_default();
                check(v.len(), 1)?;
                set.id = v;
            }
            _ => {}
        }
    }
    Ok(Frame {
        path: path.to_path_buf(),
        arrays,
        particles: set,
        press,
        time,
        normals,
    })
}

/// The integer after `tag` (at the start of a line) and the rest of that line, if present.
fn header_count(bytes: &[u8], tag: &[u8]) -> Option<(u64, String)> {
    let at = bytes.windows(tag.len()).position(|w| w == tag)?;
    if at > 0 && bytes[at - 1] != b'\n' {
        return None;
    }
    let rest = &bytes[at + tag.len()..];
    let end = rest
        .iter()
        .position(|&b| b == b'\n')
        .unwrap_or(rest.len())
        .min(200);
    let line = String::from_utf8_lossy(&rest[..end]).to_string();
    let mut words = line.split_whitespace();
    let n = words.next()?.parse().ok()?;
    Some((n, words.collect::<Vec<_>>().join(" ")))
}

/// A header count that the file cannot hold (see [`check_counts`]).
#[derive(Debug, thiserror::Error)]
enum CountError {
    #[error("no POINTS section in the header")]
    NoPoints,
    #[error("the header claims {n} points, more than the file's {len} bytes can hold (truncated or corrupt)")]
    Points { n: u64, len: u64 },
    #[error("the VERTICES section claims {total} values, more than the file holds")]
    Vertices { total: u64 },
    #[error("POINT_DATA {m} does not match POINTS {n}")]
    PointData { m: u64, n: u64 },
}

/// Rejects counts in the header that the file's size cannot hold, before the parser sizes
/// buffers from them (a hostile or corrupt header must not make us allocate absurd memory).
fn check_counts(bytes: &[u8]) -> Result<(), CountError> {
    let len = bytes.len() as u64;
    let head = &bytes[..bytes.len().min(4096)];
    let Some((n, ty)) = header_count(head, b"POINTS ") else {
        return Err(CountError::NoPoints);
    };
    let size = if ty.starts_with("double") { 8 } else { 4 };
    if n.saturating_mul(3 * size) > len {
        return Err(CountError::Points { n, len });
    }
    if let Some((_, rest)) = header_count(bytes, b"VERTICES ") {
        let total: u64 = rest
            .split_whitespace()
            .next()
            .and_then(|w| w.parse().ok())
            .unwrap_or(u64::MAX);
        if total.saturating_mul(4) > len {
            return Err(CountError::Vertices { total });
        }
    }
    if let Some((m, _)) = header_count(bytes, b"POINT_DATA ") {
        if m != n {
            return Err(CountError::PointData { m, n });
        }
    }
    Ok(())
}

/// One entry of a time-series index.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SeriesEntry {
    /// File name, relative to the index.
    pub name: String,
    /// Simulated time [s].
    pub time: f64,
}

#[derive(serde::Serialize, serde::Deserialize)]
struct SeriesFile {
    #[serde(rename = "file-series-version")]
    version: String,
    files: Vec<SeriesEntry>,
}

/// Writes a ParaView `.vtk.series` index atomically.
pub fn write_series(path: &Path, entries: &[SeriesEntry]) -> Result<(), VtkError> {
    let f = SeriesFile {
        version: "1.0".into(),
        files: entries.to_vec(),
    };
    let text = serde_json::to_string_pretty(&f).expect("series serialises");
    crate::fsio::write_string_atomic(path, &text).map_err(|source| VtkError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Reads a `.vtk.series` index.
pub fn read_series(path: &Path) -> Result<Vec<SeriesEntry>, VtkError> {
    let text = std::fs::read_to_string(path).map_err(|source| VtkError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let f: SeriesFile = serde_json::from_str(&text)
        .map_err(|e| format_err(path, format!("not a .vtk.series index: {e}")))?;
    Ok(f.files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::FRAME_ARRAYS;

    fn sample() -> ParticleSet {
        let mut s = ParticleSet::default();
        s.push([27.000000123456, 0.01], 1001.5, Kind::Fluid);
        s.push([0.5, -0.01], 1000.0, Kind::Fixed);
        s.push([-0.01, 0.3], 1000.0, Kind::Moving);
        s.vel[0] = [0.25, -0.5];
        s
    }

    #[test]
    fn round_trip_double_points() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.vtk");
        let s = sample();
        write_frame(&p, &s, &[1.0, 2.0, 3.0], 1.25, &FrameOptions::default()).unwrap();
        let f = read_frame(&p).unwrap();
        assert_eq!(f.particles, s);
        assert_eq!(f.press.unwrap(), vec![1.0, 2.0, 3.0]);
        assert_eq!(f.time, Some(1.25));
        assert!(f.normals.is_none());
        write_frame_with_normals(
            &p,
            &s,
            &[0.0; 3],
            Some(&[[0.0, 0.0], [0.0, 0.01], [0.01, 0.0]]),
            0.0,
            &FrameOptions::default(),
        )
        .unwrap();
        assert_eq!(read_frame(&p).unwrap().normals.unwrap()[1], [0.0, 0.01]);
        let head = std::fs::read(&p).unwrap();
        assert!(head.starts_with(b"# vtk DataFile Version"));
    }

    #[test]
    fn single_precision_points_and_subset_of_arrays() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.vtk");
        let opts = FrameOptions {
            arrays: vec!["Vel".into(), "Type".into()],
            f64_points: false,
        };
        write_frame(&p, &sample(), &[0.0; 3], 0.0, &opts).unwrap();
        let f = read_frame(&p).unwrap();
        assert!(f.press.is_none());
        assert_eq!(f.particles.kind[2], Kind::Moving);
        assert!((f.particles.pos[0][0] - 27.0).abs() < 3e-6);
    }

    #[test]
    fn a_frame_records_its_arrays_and_refuses_the_missing_ones() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("part_0003.vtk");
        // all arrays: all present, and the values read back as written
        write_frame(&p, &sample(), &[0.0; 3], 0.0, &FrameOptions::default()).unwrap();
        let f = read_frame(&p).unwrap();
        assert!(
            FRAME_ARRAYS.iter().all(|a| f.arrays.has(a)),
            "{:?}",
            f.arrays
        );
        assert!(!f.arrays.normal && !f.arrays.has("Bogus"));
        f.require(&FRAME_ARRAYS).unwrap();
        assert_eq!(f.path, p);
        // written without Vel, Rhop and Type (run.output_arrays: [Press, Idp])
        let opts = FrameOptions {
            arrays: vec!["Press".into(), "Idp".into()],
            f64_points: true,
        };
        write_frame(&p, &sample(), &[1.0, 2.0, 3.0], 0.0, &opts).unwrap();
        let f = read_frame(&p).unwrap();
        assert!(!f.arrays.vel && !f.arrays.rhop && !f.arrays.kind);
        assert!(f.arrays.press && f.arrays.idp);
        f.require(&["Press", "Idp"]).unwrap();
        let e = f.require(&["Vel"]).unwrap_err();
        assert!(matches!(&e, VtkError::MissingArrays { missing, .. } if missing == &["Vel"]));
        let m = e.to_string();
        assert!(
            m.starts_with(&format!("{}: the frame has no `Vel` array: ", p.display())),
            "{m}"
        );
        assert!(
            m.contains(
                "`run.output_arrays` lacking it; rerun the solver with `Vel` in run.output_arrays"
            ),
            "{m}"
        );
        let m = f
            .require_for(&["Type", "Rhop", "Type", "Press"], "post's sums")
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("no `Type` and `Rhop` arrays, needed for post's sums: ")
                && m.contains("lacking them; rerun the solver with `Type` and `Rhop` in"),
            "{m}"
        );
        assert!(!m.contains('\n'));
    }

    #[test]
    fn rejects_garbage_and_truncation() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.vtk");
        std::fs::write(&p, b"hello").unwrap();
        assert!(matches!(read_frame(&p), Err(VtkError::Format { .. })));
        write_frame(&p, &sample(), &[0.0; 3], 0.0, &FrameOptions::default()).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
        assert!(read_frame(&p).is_err());
    }

    /// A full disk under the VTK encoder is reported as a full disk (ENOSPC), not as the
    /// encoder's own text (`Write error: ... Some(StorageFull)`), so the solver can name the
    /// intact checkpoint.
    #[test]
    fn a_full_disk_keeps_its_kind_through_the_encoder() {
        struct Full;
        impl std::io::Write for Full {
            fn write(&mut self, _: &[u8]) -> std::io::Result<usize> {
                Err(std::io::Error::from_raw_os_error(28))
            }
            fn flush(&mut self) -> std::io::Result<()> {
                Ok(())
            }
        }
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("f.vtk");
        write_frame(&path, &sample(), &[0.0; 3], 0.5, &FrameOptions::default()).unwrap();
        let vtk = Vtk::parse_legacy_be(&std::fs::read(&path).unwrap()[..]).unwrap();
        let e = encode_legacy(vtk, &mut Full).unwrap_err();
        assert_eq!(e.raw_os_error(), Some(28), "{e}");
        assert!(!e.to_string().contains("Some("), "{e}");
    }

    #[test]
    fn rejects_hostile_counts_without_allocating() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("h.vtk");
        let text = b"# vtk DataFile Version 4.2\nx\nBINARY\nDATASET POLYDATA\nPOINTS 4000000000 float\n\0\0\0\0";
        std::fs::write(&p, text).unwrap();
        let e = read_frame(&p).unwrap_err().to_string();
        assert!(e.contains("claims 4000000000 points"), "{e}");
        // a genuine frame passes the check
        write_frame(&p, &sample(), &[0.0; 3], 0.0, &FrameOptions::default()).unwrap();
        check_counts(&std::fs::read(&p).unwrap()).unwrap();
    }

    #[test]
    fn series_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("parts.vtk.series");
        let e = vec![
            SeriesEntry {
                name: "part_0000.vtk".into(),
                time: 0.0,
            },
            SeriesEntry {
                name: "part_0001.vtk".into(),
                time: 0.1,
            },
        ];
        write_series(&p, &e).unwrap();
        assert_eq!(read_series(&p).unwrap(), e);
        assert!(std::fs::read_to_string(&p)
            .unwrap()
            .contains("file-series-version"));
    }
}
