//! Output files (docs/architecture.md §3): a legacy VTK frame per output time with the
//! `.vtk.series` index, the run log and the removal log. Every file is written under a temporary
//! name and renamed (the logs are rewritten whole at each flush; they hold one row per frame), so
//! a crash never leaves a truncated file under a final name.
//!
//! Frames hold the particle types and point arrays the case's `run.output_types` and
//! `run.output_arrays` select, ordered by particle id, with single-precision points (x, 0, z)
//! (enough for viewing and probes; the solver itself keeps f64 positions).

use crate::step::backend::{HostParticles, Removed};
use crate::SolverError;
use flume_core::case::OutputTypes;
use flume_core::csv_style::{Cell, Column, CsvFormat, CsvSettings, NumFormat};
use flume_core::layout::CaseDir;
use flume_core::particles::{Kind, ParticleSet};
use flume_core::vtk::{write_frame, write_series, FrameOptions, SeriesEntry};
use std::path::Path;

/// The run log's columns.
pub fn run_log_columns() -> Vec<Column> {
    use NumFormat::*;
    vec![
        Column::new("time [s]", Fixed(9)),
        Column::new("dt [s]", Exp(6)),
        Column::new("steps", Fixed(0)),
        Column::new("fluid particles", Fixed(0)),
        Column::new("removed particles", Fixed(0)),
        Column::new("dt_min hits", Fixed(0)),
        Column::new("wall time [s]", Fixed(3)),
    ]
}

/// The removal log's columns.
pub fn removed_columns() -> Vec<Column> {
    use NumFormat::*;
    vec![
        Column::new("time [s]", Fixed(9)),
        Column::new("id", Fixed(0)),
        Column::new("x [m]", Fixed(6)),
        Column::new("z [m]", Fixed(6)),
        Column::new("rho [kg/m^3]", Fixed(3)),
        Column::new("reason", Fixed(0)),
    ]
}

/// One row of the run log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LogRow {
    /// Simulated time [s].
    pub time: f64,
    /// The next step's dt [s].
    pub dt: f64,
    /// Steps taken.
    pub steps: u64,
    /// Fluid particles now.
    pub fluid: usize,
    /// Fluid particles removed so far.
    pub removed: usize,
    /// How often dt was raised to dt_min so far.
    pub dt_floored: u64,
    /// Wall time since the start of the run [s].
    pub wall: f64,
}

/// What the outputs of an interrupted run had written, as its checkpoint keeps it: the frames
/// of the series index and the logs' texts. Frames in `series` are kept, later ones (written
/// after the checkpoint) deleted, and the logs continue from these texts.
#[derive(Debug, Clone)]
pub struct Written {
    /// The series index's frames.
    pub series: Vec<SeriesEntry>,
    /// The run log's text.
    pub run_log: String,
    /// The removal log's text.
    pub removed_log: String,
}

/// A new run's outputs: frames of an earlier run deleted, the logs' headers.
fn fresh(dir: &CaseDir, csv: &CsvSettings) -> Result<Written, SolverError> {
    let frames = dir.frames_dir();
    let rd = std::fs::read_dir(&frames).map_err(|e| SolverError::io(&frames, e))?;
    for ent in rd.flatten() {
        let name = ent.file_name();
        let name = name.to_string_lossy();
        let stale = name.len() == "part_0000.vtk".len()
            && name.starts_with("part_")
            && name.ends_with(".vtk")
            && name[5..9].bytes().all(|b| b.is_ascii_digit());
        if stale {
            std::fs::remove_file(ent.path()).map_err(|e| SolverError::io(&ent.path(), e))?;
        }
    }
    let f = csv.format();
    Ok(Written {
        series: Vec::new(),
        run_log: f.header(&run_log_columns()),
        removed_log: f.header(&removed_columns()),
    })
}

/// An interrupted run's outputs: its frames checked, later ones deleted, the series index and
/// the logs rewritten as `w` holds them.
fn continued(dir: &CaseDir, w: Written) -> Result<Written, SolverError> {
    for (i, e) in w.series.iter().enumerate() {
        let p = dir.frame(i);
        if e.name != CaseDir::frame_name(i) || !p.is_file() {
            return Err(SolverError::io(
                &p,
                std::io::Error::other(
                    "a frame the checkpoint records is missing: cannot continue this run's series; run without --restart",
                ),
            ));
        }
    }
    let mut k = w.series.len();
    while dir.frame(k).exists() {
        let p = dir.frame(k);
        std::fs::remove_file(&p).map_err(|e| SolverError::io(&p, e))?;
        k += 1;
    }
    write_series(&dir.series(), &w.series)?;
    write_text(&dir.run_log(), &w.run_log)?;
    write_text(&dir.removed_log(), &w.removed_log)?;
    Ok(w)
}

/// The writer of frames, the series index and the logs of one run.
pub struct Outputs {
    dir: CaseDir,
    opts: FrameOptions,
    types: OutputTypes,
    series: Vec<SeriesEntry>,
    run_log: String,
    removed_log: String,
    buf: ParticleSet,
    press: Vec<f32>,
    order: Vec<u32>,
    /// The case's `run.csv` style.
    csv: CsvFormat,
    /// The run log's columns.
    run_cols: Vec<Column>,
    /// The removal log's columns.
    removed_cols: Vec<Column>,
}

impl Outputs {
    /// Prepares the case directory's outputs: for a new run (`resume` `None`), deleting frames
    /// of an earlier run (files named `part_NNNN.vtk` in the frames directory); for an
    /// interrupted one, with what it had written (see [`Written`]).
    pub fn open(
        dir: &CaseDir,
        types: OutputTypes,
        arrays: &[String],
        csv: &CsvSettings,
        resume: Option<Written>,
    ) -> Result<Self, SolverError> {
        let frames = dir.frames_dir();
        std::fs::create_dir_all(&frames).map_err(|e| SolverError::io(&frames, e))?;
        record_outputs(dir)?;
        let Written {
            series,
            run_log,
            removed_log,
        } = match resume {
            None => fresh(dir, csv)?,
            Some(w) => continued(dir, w)?,
        };
        Ok(Self {
            dir: dir.clone(),
            opts: FrameOptions {
                arrays: arrays.to_vec(),
                f64_points: false,
            },
            types,
            series,
            run_log,
            removed_log,
            buf: ParticleSet::default(),
            press: Vec::new(),
            order: Vec::new(),
            csv: csv.format(),
            run_cols: run_log_columns(),
            removed_cols: removed_columns(),
        })
    }

    /// The frames written, the run log and the removal log (for a checkpoint).
    pub fn snapshot(&self) -> (Vec<SeriesEntry>, String, String) {
        (
            self.series.clone(),
            self.run_log.clone(),
            self.removed_log.clone(),
        )
    }

    /// Number of frames written.
    pub fn frames(&self) -> usize {
        self.series.len()
    }

    /// Copies the particles of `host` whose kind `keep` accepts into the frame buffers, in id
    /// order (frames list particles by id, whatever order the backend keeps them in).
    fn gather(&mut self, host: &HostParticles, keep: impl Fn(Kind) -> bool) {
        let s = &host.set;
        self.order.clear();
        self.order
            .extend((0..s.len() as u32).filter(|&i| keep(s.kind[i as usize])));
        self.order.sort_unstable_by_key(|&i| s.id[i as usize]);
        self.buf.clear();
        self.press.clear();
        for &i in &self.order {
            self.buf.push_from(s, i as usize);
            self.press.push(host.press[i as usize]);
        }
    }

    /// Writes the next frame from `host` (all particles) at time `t` and rewrites the index.
    pub fn frame(&mut self, host: &HostParticles, t: f64) -> Result<(), SolverError> {
        let types = self.types;
        self.gather(host, |k| match types {
            OutputTypes::All => true,
            OutputTypes::Fluid => k == Kind::Fluid,
            OutputTypes::FluidMoving => k != Kind::Fixed,
        });
        let b = &self.buf;
        let idx = self.series.len();
        let path = self.dir.frame(idx);
        write_frame(&path, b, &self.press, t, &self.opts)?;
        self.series.push(SeriesEntry {
            name: CaseDir::frame_name(idx),
            time: t,
        });
        write_series(&self.dir.series(), &self.series)?;
        Ok(())
    }

    /// Writes every particle of `host` at time `t` to `path`, outside the series (the last good
    /// state of a run that blew up), with all point arrays.
    pub fn inspection_frame(
        &mut self,
        path: &Path,
        host: &HostParticles,
        t: f64,
    ) -> Result<(), SolverError> {
        flume_core::manifest::Manifest::record_if_inside(&self.dir.root, path, false)
            .map_err(|e| SolverError::io(path, e))?;
        self.gather(host, |_| true);
        let b = &self.buf;
        let opts = FrameOptions {
            arrays: flume_core::case::FRAME_ARRAYS
                .iter()
                .map(|a| a.to_string())
                .collect(),
            f64_points: true,
        };
        write_frame(path, b, &self.press, t, &opts)?;
        Ok(())
    }

    /// Appends a run-log row and records removals; rewrites both logs.
    pub fn log(&mut self, row: &LogRow, removed: &[(f64, Removed)]) -> Result<(), SolverError> {
        let c = &self.csv;
        let cells = [
            Cell::Num(row.time),
            Cell::Num(row.dt),
            Cell::Int(row.steps),
            Cell::Int(row.fluid as u64),
            Cell::Int(row.removed as u64),
            Cell::Int(row.dt_floored),
            Cell::Num(row.wall),
        ];
        self.run_log.push_str(&c.row(&self.run_cols, &cells));
        for (t, r) in removed {
            let cells = [
                Cell::Num(*t),
                Cell::Int(r.id as u64),
                Cell::Num(r.pos[0]),
                Cell::Num(r.pos[1]),
                Cell::Num(r.rho),
                Cell::Text(r.reason.as_str()),
            ];
            self.removed_log
                .push_str(&c.row(&self.removed_cols, &cells));
        }
        write_text(&self.dir.run_log(), &self.run_log)?;
        write_text(&self.dir.removed_log(), &self.removed_log)
    }
}

/// Records the frames folder and the logs in the case directory's manifest (what gencase may
/// remove on a rerun).
fn record_outputs(dir: &CaseDir) -> Result<(), SolverError> {
    use flume_core::manifest::Manifest;
    let io = |e| SolverError::io(&Manifest::path(&dir.root), e);
    Manifest::record_dir(&dir.root, "frames").map_err(io)?;
    Manifest::record(&dir.root, "run_log.csv").map_err(io)?;
    Manifest::record(&dir.root, "removed.csv").map_err(io)
}

fn write_text(path: &Path, text: &str) -> Result<(), SolverError> {
    flume_core::fsio::write_string_atomic(path, text).map_err(|e| SolverError::io(path, e))
}
