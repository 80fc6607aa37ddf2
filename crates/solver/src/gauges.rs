//! In-solver gauges (the case's `gauges:` section): free-surface elevation at given x and
//! velocity/pressure at given points, through the interpolation that `post` uses
//! ([`flume_core::interp::Sampler`]: Shepard sums over fluid particles, the surface where the
//! kernel sum first drops below its threshold walking up).
//!
//! A gauge samples at the first step with t >= its next sample time (multiples of
//! `gauges.interval`) and records that step's actual time. Rows are appended to
//! `gauges/<name>.csv.partial` and flushed with every frame; the file is renamed to
//! `gauges/<name>.csv` when the run ends, so a file under the final name is always whole.
//! A point without fluid (Shepard sum below the threshold) is written as an empty cell.

use crate::checkpoint::Structures;
use crate::equations::floating::RigidState;
use crate::overtopping::Section;
use crate::step::backend::{HostParticles, Load, LoadBody};
use crate::SolverError;
use flume_core::case::{BoxSpec, GaugeSpec, OvertoppingSection};
use flume_core::csv_style::{Cell, Column, CsvFormat, CsvSettings, NumFormat};
use flume_core::interp::Sampler;
use flume_core::layout::CaseDir;
use flume_core::resolve::ResolvedBody;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

/// One CSV being written: its columns, in the case's style.
struct GaugeFile {
    path: PathBuf,
    partial: PathBuf,
    out: BufWriter<File>,
    columns: Vec<Column>,
    format: CsvFormat,
}

impl GaugeFile {
    fn create(path: PathBuf, columns: Vec<Column>, format: CsvFormat) -> Result<Self, SolverError> {
        let mut partial = path.clone().into_os_string();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
        let f = File::create(&partial).map_err(|e| SolverError::io(&partial, e))?;
        let mut out = BufWriter::new(f);
        out.write_all(format.header(&columns).as_bytes())
            .map_err(|e| SolverError::io(&partial, e))?;
        Ok(Self {
            path,
            partial,
            out,
            columns,
            format,
        })
    }

    /// Reopens a file of an interrupted run for appending, cut back to `len` bytes (what the
    /// checkpoint recorded); the file may be under its partial or (a finished run) final name.
    fn reopen(
        path: PathBuf,
        len: u64,
        columns: Vec<Column>,
        format: CsvFormat,
    ) -> Result<Self, SolverError> {
        let mut partial = path.clone().into_os_string();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
        if !partial.exists() && path.exists() {
            std::fs::rename(&path, &partial).map_err(|e| SolverError::io(&partial, e))?;
        }
        let f = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(&partial)
            .map_err(|e| SolverError::io(&partial, e))?;
        let have = f
            .metadata()
            .map_err(|e| SolverError::io(&partial, e))?
            .len();
        if have < len {
            return Err(SolverError::io(
                &partial,
                std::io::Error::other(format!(
                    "has {have} bytes, the checkpoint recorded {len}: the gauge file was cut; cannot continue its record"
                )),
            ));
        }
        f.set_len(len).map_err(|e| SolverError::io(&partial, e))?;
        drop(f);
        let f = std::fs::OpenOptions::new()
            .append(true)
            .open(&partial)
            .map_err(|e| SolverError::io(&partial, e))?;
        Ok(Self {
            path,
            partial,
            out: BufWriter::new(f),
            columns,
            format,
        })
    }

    /// Bytes written so far (after a flush).
    fn len(&mut self) -> Result<u64, SolverError> {
        self.flush()?;
        std::fs::metadata(&self.partial)
            .map(|m| m.len())
            .map_err(|e| SolverError::io(&self.partial, e))
    }

    fn row(&mut self, cells: &[Cell]) -> Result<(), SolverError> {
        let line = self.format.row(&self.columns, cells);
        self.out
            .write_all(line.as_bytes())
            .map_err(|e| SolverError::io(&self.partial, e))
    }

    fn flush(&mut self) -> Result<(), SolverError> {
        self.out
            .flush()
            .map_err(|e| SolverError::io(&self.partial, e))
    }

    fn finish(mut self) -> Result<(), SolverError> {
        self.flush()?;
        let f = self
            .out
            .into_inner()
            .map_err(|e| SolverError::io(&self.partial, e.into_error()))?;
        f.sync_data()
            .map_err(|e| SolverError::io(&self.partial, e))?;
        std::fs::rename(&self.partial, &self.path).map_err(|e| SolverError::io(&self.path, e))
    }
}

/// A gauge file of an interrupted run reopened at `len` bytes where the case has it (`want`)
/// and the checkpoint recorded it (`len` not `u64::MAX`); none where neither; an error where
/// the two disagree (the case changed since the checkpoint).
fn reopen_if(
    want: bool,
    path: PathBuf,
    len: u64,
    columns: Vec<Column>,
    csv: &CsvSettings,
) -> Result<Option<GaugeFile>, SolverError> {
    match (want, len) {
        (false, u64::MAX) => Ok(None),
        (true, l) if l != u64::MAX => GaugeFile::reopen(path, l, columns, csv.format()).map(Some),
        _ => {
            Err(changed(&path.file_name().map_or_else(String::new, |n| {
                n.to_string_lossy().into_owned()
            })))
        }
    }
}

/// The error of a restart whose case's gauges (`name`) differ from the checkpoint's.
fn changed(name: &str) -> SolverError {
    SolverError::BadOption(format!(
        "the case's gauges ({name}) changed since the checkpoint was written: run without --restart"
    ))
}

/// What the sampler needs besides the particles.
#[derive(Debug, Clone, Copy)]
pub struct SamplerParams {
    /// Particle mass [kg/m].
    pub mass: f64,
    /// Smoothing length [m].
    pub h: f64,
    /// Particle spacing [m].
    pub dp: f64,
}

/// The gauges of a run.
pub struct Gauges {
    spec: GaugeSpec,
    sp: SamplerParams,
    z_range: (f64, f64),
    still_water: Option<f64>,
    next: f64,
    elevation: Option<GaugeFile>,
    points: Option<GaugeFile>,
    row: Vec<Cell<'static>>,
    /// The bodies whose loads go to `forces.csv` (docs/physics.md §6.6).
    bodies: Vec<LoadBody>,
    forces: Option<GaugeFile>,
    /// The floating bodies' motion, `bodies.csv` (docs/physics.md §6.7).
    rigid: Option<GaugeFile>,
    /// The overtopping sections and their file (§9.8).
    sections: Vec<Section>,
    overtopping: Option<GaugeFile>,
    /// The time of the last sample.
    last_t: Option<f64>,
}

/// The columns of `forces.csv`: time, then Fx, Fz (3 decimals) and M (4 decimals) of each body.
fn forces_columns(bodies: &[ResolvedBody]) -> Vec<Column> {
    let mut c = vec![Column::new("time [s]", NumFormat::Fixed(6))];
    for b in bodies {
        let n = &b.name;
        c.push(Column::new(format!("Fx {n} [N/m]"), NumFormat::Fixed(3)));
        c.push(Column::new(format!("Fz {n} [N/m]"), NumFormat::Fixed(3)));
        let [x, z] = b.moment_about;
        c.push(Column::new(
            format!("M {n} about (x={x} z={z}) m [N m/m]"),
            NumFormat::Fixed(4),
        ));
    }
    c
}

/// The columns of `bodies.csv`: time, then each floating body's centre x, z and angle, and
/// their rates u, w, omega (6 decimals; the angle 7).
fn bodies_columns(bodies: &[ResolvedBody]) -> Vec<Column> {
    let mut c = vec![Column::new("time [s]", NumFormat::Fixed(6))];
    for b in bodies.iter().filter(|b| b.floating.is_some()) {
        let n = &b.name;
        for (q, unit, d) in [
            ("x", "m", 6),
            ("z", "m", 6),
            ("angle", "rad", 7),
            ("u", "m/s", 6),
            ("w", "m/s", 6),
            ("omega", "rad/s", 6),
        ] {
            c.push(Column::new(
                format!("{q} {n} [{unit}]"),
                NumFormat::Fixed(d),
            ));
        }
    }
    c
}

/// The columns of `overtopping.csv`: time, then the discharge (empty at the first sample) and
/// the cumulative volume per metre width at each section, 8 decimals.
fn overtopping_columns(sections: &[OvertoppingSection]) -> Vec<Column> {
    let mut c = vec![Column::new("time [s]", NumFormat::Fixed(6))];
    for o in sections {
        let at = format!("at x={} m above z={} m", o.x, o.z_min);
        c.push(Column::new(format!("q {at} [m^2/s]"), NumFormat::Fixed(8)));
        c.push(Column::new(format!("V {at} [m^3/m]"), NumFormat::Fixed(8)));
    }
    c
}

/// The columns of `elevation.csv`: time, then the surface (eta with a still-water level) at
/// each x, 6 decimals.
fn elevation_columns(xs: &[f64], still_water: Option<f64>) -> Vec<Column> {
    let mut c = vec![Column::new("time [s]", NumFormat::Fixed(6))];
    for x in xs {
        let name = match still_water {
            Some(_) => format!("eta at x={x} m [m]"),
            None => format!("surface z at x={x} m [m]"),
        };
        c.push(Column::new(name, NumFormat::Fixed(6)));
    }
    c
}

/// The columns of `points.csv`: time, then u, w (6 decimals) and p (2 decimals) at each point,
/// post's header style too: `u at (x=1 z=0.5) m [m/s]`, no comma in a cell.
fn points_columns(points: &[[f64; 2]]) -> Vec<Column> {
    let mut c = vec![Column::new("time [s]", NumFormat::Fixed(6))];
    for p in points {
        let at = format!("at (x={} z={}) m", p[0], p[1]);
        c.push(Column::new(format!("u {at} [m/s]"), NumFormat::Fixed(6)));
        c.push(Column::new(format!("w {at} [m/s]"), NumFormat::Fixed(6)));
        c.push(Column::new(format!("p {at} [Pa]"), NumFormat::Fixed(2)));
    }
    c
}

impl Gauges {
    /// Opens the gauge files of `spec` under the case's gauges directory (none if the case has
    /// no gauges). Elevation is searched over the domain's height; with a still-water level it
    /// is written as eta = surface z - still-water level.
    pub fn new(
        dir: &CaseDir,
        spec: &GaugeSpec,
        sp: SamplerParams,
        domain: &BoxSpec,
        still_water: Option<f64>,
        csv: &CsvSettings,
    ) -> Result<Self, SolverError> {
        let gdir = dir.gauges_dir();
        if !spec.elevation.is_empty() || !spec.points.is_empty() {
            std::fs::create_dir_all(&gdir).map_err(|e| SolverError::io(&gdir, e))?;
            flume_core::manifest::Manifest::record_dir(&dir.root, "gauges")
                .map_err(|e| SolverError::io(&gdir, e))?;
        }
        let elevation = if spec.elevation.is_empty() {
            None
        } else {
            Some(GaugeFile::create(
                gdir.join("elevation.csv"),
                elevation_columns(&spec.elevation, still_water),
                csv.format(),
            )?)
        };
        let points = if spec.points.is_empty() {
            None
        } else {
            Some(GaugeFile::create(
                gdir.join("points.csv"),
                points_columns(&spec.points),
                csv.format(),
            )?)
        };
        Ok(Self::assemble(
            spec,
            sp,
            domain,
            still_water,
            0.0,
            elevation,
            points,
        ))
    }

    /// Adds `forces.csv` for `bodies`, `bodies.csv` for the floating ones and `overtopping.csv`
    /// for the spec's sections (over particle ids below `ids`), where the case has them; with
    /// `resume` (a restart), reopens them cut back to the checkpoint's lengths and continues
    /// the sections' counts.
    pub fn structures(
        &mut self,
        dir: &CaseDir,
        bodies: &[ResolvedBody],
        ids: usize,
        csv: &CsvSettings,
        resume: Option<&Structures>,
    ) -> Result<(), SolverError> {
        let gdir = dir.gauges_dir();
        let has = [
            !bodies.is_empty(),
            bodies.iter().any(|b| b.floating.is_some()),
            !self.spec.overtopping.is_empty(),
        ];
        if has.iter().any(|&h| h) && !self.any() && resume.is_none() {
            std::fs::create_dir_all(&gdir).map_err(|e| SolverError::io(&gdir, e))?;
            flume_core::manifest::Manifest::record_dir(&dir.root, "gauges")
                .map_err(|e| SolverError::io(&gdir, e))?;
        }
        let names = ["forces.csv", "bodies.csv", "overtopping.csv"];
        let columns = [
            forces_columns(bodies),
            bodies_columns(bodies),
            overtopping_columns(&self.spec.overtopping),
        ];
        let mut files = Vec::with_capacity(3);
        for ((name, cols), (k, &want)) in names.into_iter().zip(columns).zip(has.iter().enumerate())
        {
            let path = gdir.join(name);
            files.push(match resume {
                None if want => Some(GaugeFile::create(path, cols, csv.format())?),
                None => None,
                Some(r) => reopen_if(want, path, r.lens[k], cols, csv)?,
            });
        }
        let [forces, rigid, overtopping]: [Option<GaugeFile>; 3] = files
            .try_into()
            .unwrap_or_else(|_| unreachable!("three files"));
        (self.forces, self.rigid, self.overtopping) = (forces, rigid, overtopping);
        self.bodies = bodies
            .iter()
            .map(|b| LoadBody {
                first_id: b.first_id,
                count: b.count,
                about: b.moment_about,
            })
            .collect();
        self.sections = self
            .spec
            .overtopping
            .iter()
            .map(|o| Section::new(*o, ids))
            .collect();
        if let Some(r) = resume {
            if r.sections.len() != self.sections.len() {
                return Err(changed("overtopping.csv"));
            }
            for (s, (volume, side)) in self.sections.iter_mut().zip(&r.sections) {
                s.restore(*volume, side);
            }
            self.last_t = r.last_sample;
        }
        Ok(())
    }

    /// The structures' part of a checkpoint (without the bodies' motion, which the backend
    /// holds): the files flushed and their lengths, the sections' counts, the last sample time.
    pub fn structure_state(&mut self) -> Result<Structures, SolverError> {
        let mut lens = [u64::MAX; 3];
        for (l, f) in
            lens.iter_mut()
                .zip([&mut self.forces, &mut self.rigid, &mut self.overtopping])
        {
            if let Some(f) = f {
                *l = f.len()?;
            }
        }
        Ok(Structures {
            lens,
            last_sample: self.last_t,
            sections: self
                .sections
                .iter()
                .map(|s| {
                    let (v, side) = s.state();
                    (v, side.to_vec())
                })
                .collect(),
            bodies: Vec::new(),
        })
    }

    /// The bodies whose loads a sample takes (empty: none; then no load pass runs).
    pub fn load_bodies(&self) -> &[LoadBody] {
        &self.bodies
    }

    /// The gauges of an interrupted run: as [`Gauges::new`], but the files are reopened and cut
    /// back to `lens` (`u64::MAX`: the run had no such file), and the next sample is at `next`.
    #[allow(clippy::too_many_arguments)]
    pub fn resume(
        dir: &CaseDir,
        spec: &GaugeSpec,
        sp: SamplerParams,
        domain: &BoxSpec,
        still_water: Option<f64>,
        lens: [u64; 2],
        next: f64,
        csv: &CsvSettings,
    ) -> Result<Self, SolverError> {
        let gdir = dir.gauges_dir();
        let elevation = reopen_if(
            !spec.elevation.is_empty(),
            gdir.join("elevation.csv"),
            lens[0],
            elevation_columns(&spec.elevation, still_water),
            csv,
        )?;
        let points = reopen_if(
            !spec.points.is_empty(),
            gdir.join("points.csv"),
            lens[1],
            points_columns(&spec.points),
            csv,
        )?;
        Ok(Self::assemble(
            spec,
            sp,
            domain,
            still_water,
            next,
            elevation,
            points,
        ))
    }

    /// The gauges with their opened files, the next sample at `next` and no structures yet.
    fn assemble(
        spec: &GaugeSpec,
        sp: SamplerParams,
        domain: &BoxSpec,
        still_water: Option<f64>,
        next: f64,
        elevation: Option<GaugeFile>,
        points: Option<GaugeFile>,
    ) -> Self {
        Self {
            spec: spec.clone(),
            sp,
            z_range: (domain.min[1], domain.max[1]),
            still_water,
            next,
            elevation,
            points,
            row: Vec::new(),
            bodies: Vec::new(),
            forces: None,
            rigid: None,
            sections: Vec::new(),
            overtopping: None,
            last_t: None,
        }
    }

    /// The next sample time [s].
    pub fn next_sample(&self) -> f64 {
        self.next
    }

    /// Flushes the files and returns their lengths (`u64::MAX` for an absent one), for a
    /// checkpoint.
    pub fn lengths(&mut self) -> Result<[u64; 2], SolverError> {
        let mut out = [u64::MAX; 2];
        if let Some(f) = &mut self.elevation {
            out[0] = f.len()?;
        }
        if let Some(f) = &mut self.points {
            out[1] = f.len()?;
        }
        Ok(out)
    }

    /// Whether there are any gauges.
    pub fn any(&self) -> bool {
        self.elevation.is_some()
            || self.points.is_some()
            || self.forces.is_some()
            || self.rigid.is_some()
            || self.overtopping.is_some()
    }

    /// Whether a sample is due at time `t`.
    pub fn due(&self, t: f64) -> bool {
        self.any() && t >= self.next
    }

    /// Samples at time `t` from the fluid particles `fluid`, the bodies' `loads` (in the
    /// order of [`Gauges::load_bodies`]) and the floating bodies' states `rigid` (in the case's
    /// order), and schedules the next sample at the first multiple of the interval after `t`.
    pub fn sample(
        &mut self,
        t: f64,
        fluid: &HostParticles,
        loads: &[Load],
        rigid: &[RigidState],
    ) -> Result<(), SolverError> {
        if let Some(f) = &mut self.rigid {
            self.row.clear();
            self.row.push(Cell::Num(t));
            for r in rigid {
                self.row.extend(
                    [r.pos[0], r.pos[1], r.angle, r.vel[0], r.vel[1], r.omega].map(Cell::Num),
                );
            }
            f.row(&self.row)?;
        }
        if let Some(f) = &mut self.forces {
            self.row.clear();
            self.row.push(Cell::Num(t));
            for l in loads {
                self.row
                    .extend([Cell::Num(l.fx), Cell::Num(l.fz), Cell::Num(l.m)]);
            }
            f.row(&self.row)?;
        }
        if let Some(f) = &mut self.overtopping {
            self.row.clear();
            self.row.push(Cell::Num(t));
            let dt = self.last_t.map(|t0| t - t0);
            for s in &mut self.sections {
                let smp = s.sample(fluid, self.sp.mass, dt);
                self.row.push(Cell::finite(smp.q));
                self.row.push(Cell::Num(smp.volume));
            }
            f.row(&self.row)?;
        }
        self.last_t = Some(t);
        let s = &fluid.set;
        let sampler = Sampler::new(
            &s.pos,
            &s.vel,
            &s.rho,
            &fluid.press,
            self.sp.mass,
            self.sp.h,
            self.sp.dp,
            self.spec.interp,
        );
        if let Some(f) = &mut self.elevation {
            self.row.clear();
            self.row.push(Cell::Num(t));
            for &x in &self.spec.elevation {
                let z = sampler.elevation(x, self.z_range.0, self.z_range.1);
                let v = z.map(|z| z - self.still_water.unwrap_or(0.0));
                self.row.push(Cell::finite(v));
            }
            f.row(&self.row)?;
        }
        if let Some(f) = &mut self.points {
            self.row.clear();
            self.row.push(Cell::Num(t));
            for p in &self.spec.points {
                let smp = sampler.sample(*p);
                self.row.push(Cell::finite(smp.vel.map(|v| v[0])));
                self.row.push(Cell::finite(smp.vel.map(|v| v[1])));
                self.row.push(Cell::finite(smp.press));
            }
            f.row(&self.row)?;
        }
        let k = (t / self.spec.interval).floor() + 1.0;
        self.next = k * self.spec.interval;
        if self.next <= t {
            self.next = t + self.spec.interval;
        }
        Ok(())
    }

    /// Flushes the partial files.
    pub fn flush(&mut self) -> Result<(), SolverError> {
        for f in [
            &mut self.elevation,
            &mut self.points,
            &mut self.forces,
            &mut self.rigid,
            &mut self.overtopping,
        ]
        .into_iter()
        .flatten()
        {
            f.flush()?;
        }
        Ok(())
    }

    /// Flushes and renames the files to their final names (once: afterwards there is nothing
    /// left to write).
    pub fn finish(&mut self) -> Result<(), SolverError> {
        for f in [
            self.elevation.take(),
            self.points.take(),
            self.forces.take(),
            self.rigid.take(),
            self.overtopping.take(),
        ]
        .into_iter()
        .flatten()
        {
            f.finish()?;
        }
        Ok(())
    }
}
