//! Checkpoints: the solver's full state between two steps, enough for `solver --restart` to
//! continue exactly as an uninterrupted run would (bitwise on the CPU backend).
//!
//! File format (version [`VERSION`], little-endian), `checkpoints/ckpt_<step>.bin`:
//!
//! ```text
//! magic "OFLMCKPT" | version u32 | payload length u64 | crc32 of the payload u32 | payload
//! ```
//!
//! The payload holds the case stamp (dp, h, initial particle count: a checkpoint of another case
//! is refused), the loop's state (time, steps, the next dt, the dt-floor counts, the output
//! schedule, the gauges' next sample time and their files' lengths, the frames written, the run
//! and removal logs, removals not yet logged), the structures' part (the lengths of
//! `forces.csv`, `bodies.csv` and `overtopping.csv`, the overtopping sections' counts and each
//! particle's side of them at the last sample, the floating bodies' motion and clocks: see
//! [`Structures`]) and the particles (f64 positions and densities, f32 velocities, as the CPU
//! backend keeps them). The paddle needs nothing: its law is a function of time.
//!
//! The reader checks the size, magic, version and checksum before it parses, and every count
//! against the bytes that remain before it allocates, so a truncated, corrupt, foreign or
//! hostile file gets one clear message and never a panic or an absurd allocation. Files are
//! written atomically (temp file + rename); the last two are kept.

use crate::step::backend::{RemovalReason, Removed, RigidState, SimState, StateParticle};
use flume_core::particles::Kind;
use flume_core::vtk::SeriesEntry;
use std::path::{Path, PathBuf};

/// The first bytes of a checkpoint.
pub const MAGIC: &[u8; 8] = b"OFLMCKPT";
/// The format version this solver writes and reads (2: with the structures' part).
pub const VERSION: u32 = 2;
const HEADER: usize = 8 + 4 + 8 + 4;
/// Bytes of one particle record.
const PARTICLE: usize = 16 + 16 + 8 + 8 + 4 + 1 + 1;
/// Bytes of one pending removal record.
const PENDING: usize = 8 + 4 + 16 + 8 + 1;
/// Bytes of one floating body's record: centre, angle, velocity, angular velocity, clock.
const BODY: usize = 7 * 8;

/// Which case a checkpoint belongs to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseStamp {
    /// Particle spacing [m].
    pub dp: f64,
    /// Smoothing length [m].
    pub h: f64,
    /// Particles in the initial state.
    pub particles: u64,
}

/// Everything a restart needs.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// The case.
    pub stamp: CaseStamp,
    /// Simulated time [s].
    pub time: f64,
    /// Steps taken.
    pub steps: u64,
    /// The next step's dt [s].
    pub dt: f64,
    /// How often dt hit the floor so far.
    pub dt_floored: u64,
    /// Consecutive steps at the floor up to now.
    pub dt_floor_run: u64,
    /// Sum of particles stepped.
    pub particle_steps: u64,
    /// Fluid particles removed so far.
    pub removed: u64,
    /// Fluid particles at the start.
    pub fluid_initial: u64,
    /// The frame interval the schedule was made with [s].
    pub tout: f64,
    /// Time of the next frame [s].
    pub next_out: f64,
    /// Time of the last frame [s].
    pub last_frame_t: f64,
    /// Time of the next simulated-time checkpoint [s] (infinite: none).
    pub next_checkpoint_t: f64,
    /// The gauges' next sample time [s].
    pub gauge_next: f64,
    /// Bytes of the elevation and point gauge files written so far (`u64::MAX`: no such file).
    pub gauge_len: [u64; 2],
    /// Wall time of the run so far [s].
    pub wall: f64,
    /// Frames written.
    pub series: Vec<SeriesEntry>,
    /// The run log so far.
    pub run_log: String,
    /// The removal log so far.
    pub removed_log: String,
    /// Removals not yet in the removal log, with their times.
    pub pending: Vec<(f64, Removed)>,
    /// The structures' gauges and the floating bodies.
    pub structures: Structures,
    /// The particles.
    pub state: SimState,
}

/// The structures' part of a checkpoint (docs/physics.md §6.6, §6.7, §9.8): what a restart
/// needs to continue `forces.csv`, `bodies.csv` and `overtopping.csv` and the floating bodies'
/// motion as an uninterrupted run would.
#[derive(Debug, Clone, PartialEq)]
pub struct Structures {
    /// Bytes of `forces.csv`, `bodies.csv` and `overtopping.csv` written so far (`u64::MAX`:
    /// the run has no such file).
    pub lens: [u64; 3],
    /// The time of the gauges' last sample [s] (where the next discharge's interval starts).
    pub last_sample: Option<f64>,
    /// Per overtopping section: the cumulative volume [m^3/m] and each particle's side of the
    /// section at the last sample, by id ([`crate::overtopping::Section::state`]).
    pub sections: Vec<(f64, Vec<u8>)>,
    /// Per floating body, in the case's order: its state and its clock [s].
    pub bodies: Vec<(RigidState, f64)>,
}

impl Default for Structures {
    /// No structures: no files, no sections, no bodies.
    fn default() -> Self {
        Self {
            lens: [u64::MAX; 3],
            last_sample: None,
            sections: Vec::new(),
            bodies: Vec::new(),
        }
    }
}

/// Encodes `c` as a checkpoint file's bytes.
pub fn encode(c: &Checkpoint) -> Vec<u8> {
    let n = c.state.particles.len();
    let mut p = Vec::with_capacity(256 + n * PARTICLE + c.run_log.len() + c.removed_log.len());
    let f = |p: &mut Vec<u8>, v: f64| p.extend_from_slice(&v.to_le_bytes());
    let u = |p: &mut Vec<u8>, v: u64| p.extend_from_slice(&v.to_le_bytes());
    let s = |p: &mut Vec<u8>, v: &str| {
        p.extend_from_slice(&(v.len() as u64).to_le_bytes());
        p.extend_from_slice(v.as_bytes());
    };
    f(&mut p, c.stamp.dp);
    f(&mut p, c.stamp.h);
    u(&mut p, c.stamp.particles);
    f(&mut p, c.time);
    u(&mut p, c.steps);
    f(&mut p, c.dt);
    u(&mut p, c.dt_floored);
    u(&mut p, c.dt_floor_run);
    u(&mut p, c.particle_steps);
    u(&mut p, c.removed);
    u(&mut p, c.fluid_initial);
    f(&mut p, c.tout);
    f(&mut p, c.next_out);
    f(&mut p, c.last_frame_t);
    f(&mut p, c.next_checkpoint_t);
    f(&mut p, c.gauge_next);
    u(&mut p, c.gauge_len[0]);
    u(&mut p, c.gauge_len[1]);
    f(&mut p, c.wall);
    u(&mut p, c.series.len() as u64);
    for e in &c.series {
        s(&mut p, &e.name);
        f(&mut p, e.time);
    }
    s(&mut p, &c.run_log);
    s(&mut p, &c.removed_log);
    u(&mut p, c.pending.len() as u64);
    for (t, r) in &c.pending {
        f(&mut p, *t);
        p.extend_from_slice(&r.id.to_le_bytes());
        f(&mut p, r.pos[0]);
        f(&mut p, r.pos[1]);
        f(&mut p, r.rho);
        p.push(match r.reason {
            RemovalReason::OutOfDomain => 1,
            RemovalReason::Density => 2,
        });
    }
    let st = &c.structures;
    for &l in &st.lens {
        u(&mut p, l);
    }
    f(&mut p, st.last_sample.unwrap_or(f64::NAN));
    u(&mut p, st.sections.len() as u64);
    for (volume, side) in &st.sections {
        f(&mut p, *volume);
        u(&mut p, side.len() as u64);
        p.extend_from_slice(side);
    }
    u(&mut p, st.bodies.len() as u64);
    for (b, clock) in &st.bodies {
        for v in [
            b.pos[0], b.pos[1], b.angle, b.vel[0], b.vel[1], b.omega, *clock,
        ] {
            f(&mut p, v);
        }
    }
    u(&mut p, n as u64);
    for q in &c.state.particles {
        f(&mut p, q.pos[0]);
        f(&mut p, q.pos[1]);
        f(&mut p, q.rest[0]);
        f(&mut p, q.rest[1]);
        f(&mut p, q.rho);
        p.extend_from_slice(&q.vel[0].to_le_bytes());
        p.extend_from_slice(&q.vel[1].to_le_bytes());
        p.extend_from_slice(&q.id.to_le_bytes());
        p.push(q.kind as u8);
        p.push(q.removed);
    }
    let mut out = Vec::with_capacity(HEADER + p.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&VERSION.to_le_bytes());
    out.extend_from_slice(&(p.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(&p).to_le_bytes());
    out.extend_from_slice(&p);
    out
}

/// Why a checkpoint file cannot be decoded (the message names no path).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DecodeError {
    /// Shorter than the header, but starting like one.
    #[error("truncated ({0} bytes, no whole header)")]
    ShortHeader(usize),
    /// Not a checkpoint at all.
    #[error("not a solver checkpoint ({0})")]
    NotCheckpoint(&'static str),
    /// Another format version.
    #[error("checkpoint format version {0}; this solver reads version {VERSION} only: continue with the solver that wrote it, or run from the start")]
    Version(u32),
    /// Fewer bytes than the header says.
    #[error("truncated: the header says {declared} bytes of data, the file has {have}")]
    Truncated {
        /// Bytes of data the header declares.
        declared: u64,
        /// Bytes of data the file has.
        have: u64,
    },
    /// More bytes than the header says.
    #[error("{0} bytes of junk after the data")]
    Junk(u64),
    /// The data do not match their checksum.
    #[error("corrupt: the checksum does not match (the file was damaged)")]
    Checksum,
    /// The data end inside a field.
    #[error("truncated inside the {0}")]
    TruncatedIn(&'static str),
    /// A number that must be finite is not.
    #[error("the {what} is not a finite number ({value})")]
    NotFinite {
        /// The field.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A count larger than the bytes left can hold.
    #[error("it claims {n} {what}, more than the {left} bytes left can hold")]
    Count {
        /// The count.
        n: u64,
        /// Of what.
        what: &'static str,
        /// Bytes left.
        left: u64,
    },
    /// A text field that is not UTF-8.
    #[error("the {0} is not UTF-8 text")]
    NotUtf8(&'static str),
    /// A number that must be positive is not.
    #[error("the {what} is not positive ({value})")]
    NotPositive {
        /// The field.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// The next checkpoint time is NaN.
    #[error("the next checkpoint time is NaN")]
    NanCheckpointTime,
    /// An unknown removal reason code.
    #[error("unknown removal reason {0}")]
    RemovalReason(u8),
    /// More particles than the case has.
    #[error("it holds {n} particles, more than the {max} of its case")]
    TooManyParticles {
        /// Particles in the file.
        n: usize,
        /// Particles of the case.
        max: u64,
    },
    /// An unknown particle type.
    #[error("particle {0} has an unknown type")]
    ParticleType(u32),
    /// An overtopping section's side code other than unseen, upstream or downstream.
    #[error("an overtopping section has an unknown side code {0}")]
    SideCode(u8),
    /// An unknown removal code.
    #[error("particle {id} has an unknown removal code {code}")]
    RemovalCode {
        /// The particle.
        id: u32,
        /// Its code.
        code: u8,
    },
    /// A particle still in the run with a non-finite state.
    #[error("particle {0} has a non-finite position, velocity or density")]
    ParticleNotFinite(u32),
    /// Bytes after the last particle.
    #[error("{0} bytes left over after the particles")]
    LeftOver(usize),
}

/// Why no checkpoint can be used.
#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    /// Reading the file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The failure.
        source: std::io::Error,
    },
    /// The file is not a valid checkpoint.
    #[error("{}: {problem}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        problem: DecodeError,
    },
    /// The directory holds no checkpoint.
    #[error("no checkpoint in {}: run without --restart (checkpoints are written every run.checkpoint_wall seconds of wall time, every run.checkpoint_every simulated seconds, and when the run is interrupted)", dir.display())]
    NoCheckpoint {
        /// The checkpoints directory.
        dir: PathBuf,
    },
    /// Every checkpoint in the directory is unreadable.
    #[error("no readable checkpoint: {}; run without --restart to start again", join(.0))]
    NoneReadable(Vec<CheckpointError>),
}

/// The errors, joined with `; `.
fn join(errors: &[CheckpointError]) -> String {
    errors
        .iter()
        .map(|e| e.to_string())
        .collect::<Vec<_>>()
        .join("; ")
}

/// A bounds-checked reader over the payload.
struct Cursor<'a> {
    b: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], DecodeError> {
        if self.b.len() - self.at < n {
            return Err(DecodeError::TruncatedIn(what));
        }
        let s = &self.b[self.at..self.at + n];
        self.at += n;
        Ok(s)
    }
    fn u64(&mut self, what: &'static str) -> Result<u64, DecodeError> {
        Ok(u64::from_le_bytes(
            self.take(8, what)?.try_into().unwrap_or([0; 8]),
        ))
    }
    fn u32(&mut self, what: &'static str) -> Result<u32, DecodeError> {
        Ok(u32::from_le_bytes(
            self.take(4, what)?.try_into().unwrap_or([0; 4]),
        ))
    }
    fn f32(&mut self, what: &'static str) -> Result<f32, DecodeError> {
        Ok(f32::from_bits(self.u32(what)?))
    }
    fn f64(&mut self, what: &'static str) -> Result<f64, DecodeError> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    fn u8(&mut self, what: &'static str) -> Result<u8, DecodeError> {
        Ok(self.take(1, what)?[0])
    }
    fn finite(&mut self, what: &'static str) -> Result<f64, DecodeError> {
        let v = self.f64(what)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(DecodeError::NotFinite { what, value: v })
        }
    }
    /// A finite f64 that must also be > 0.
    fn positive(&mut self, what: &'static str) -> Result<f64, DecodeError> {
        let v = self.finite(what)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(DecodeError::NotPositive { what, value: v })
        }
    }
    /// A count of records of `size` bytes each, checked against the bytes left.
    fn count(&mut self, size: usize, what: &'static str) -> Result<usize, DecodeError> {
        let n = self.u64(what)?;
        let left = (self.b.len() - self.at) as u64;
        let fits = match n.checked_mul(size.max(1) as u64) {
            Some(b) => b <= left,
            None => false,
        };
        if !fits {
            return Err(DecodeError::Count { n, what, left });
        }
        Ok(n as usize)
    }
    fn string(&mut self, what: &'static str) -> Result<String, DecodeError> {
        let n = self.count(1, what)?;
        let b = self.take(n, what)?;
        String::from_utf8(b.to_vec()).map_err(|_| DecodeError::NotUtf8(what))
    }
}

impl Cursor<'_> {
    /// The structures' part, checked (finite numbers, known side codes).
    fn structures(&mut self) -> Result<Structures, DecodeError> {
        let c = self;
        let mut lens = [0; 3];
        for l in &mut lens {
            *l = c.u64("structure gauge length")?;
        }
        let last = c.f64("last sample time")?;
        let last_sample = if last.is_nan() {
            None
        } else if last.is_finite() {
            Some(last)
        } else {
            return Err(DecodeError::NotFinite {
                what: "last sample time",
                value: last,
            });
        };
        let nsec = c.count(16, "overtopping sections")?;
        let mut sections = Vec::with_capacity(nsec);
        for _ in 0..nsec {
            let volume = c.finite("overtopping volume")?;
            let n = c.count(1, "overtopping sides")?;
            let side = c.take(n, "overtopping sides")?.to_vec();
            if let Some(&bad) = side.iter().find(|&&s| s > 2) {
                return Err(DecodeError::SideCode(bad));
            }
            sections.push((volume, side));
        }
        let nb = c.count(BODY, "floating bodies")?;
        let mut bodies = Vec::with_capacity(nb);
        for _ in 0..nb {
            let mut v = [0.0; 7];
            for x in &mut v {
                *x = c.finite("floating body")?;
            }
            let state = RigidState {
                pos: [v[0], v[1]],
                angle: v[2],
                vel: [v[3], v[4]],
                omega: v[5],
            };
            bodies.push((state, v[6]));
        }
        Ok(Structures {
            lens,
            last_sample,
            sections,
            bodies,
        })
    }

    /// One pending removal: time, id, position, density, reason.
    fn removal(&mut self) -> Result<(f64, Removed), DecodeError> {
        let c = self;
        let t = c.finite("removal time")?;
        let id = c.u32("removal id")?;
        let pos = [c.f64("removal position")?, c.f64("removal position")?];
        let rho = c.f64("removal density")?;
        let reason = match c.u8("removal reason")? {
            1 => RemovalReason::OutOfDomain,
            2 => RemovalReason::Density,
            r => return Err(DecodeError::RemovalReason(r)),
        };
        Ok((
            t,
            Removed {
                id,
                pos,
                rho,
                reason,
            },
        ))
    }

    /// One particle's state, checked (a known type and removal code; finite unless removed).
    fn particle(&mut self) -> Result<StateParticle, DecodeError> {
        let c = self;
        let pos = [c.f64("particles")?, c.f64("particles")?];
        let rest = [c.f64("particles")?, c.f64("particles")?];
        let rho = c.f64("particles")?;
        let vel = [c.f32("particles")?, c.f32("particles")?];
        let id = c.u32("particles")?;
        let kind = Kind::from_code(c.u8("particles")?).ok_or(DecodeError::ParticleType(id))?;
        let removed = c.u8("particles")?;
        if removed > 2 {
            return Err(DecodeError::RemovalCode { id, code: removed });
        }
        let finite = pos.iter().chain(&rest).all(|v| v.is_finite())
            && rho.is_finite()
            && vel.iter().all(|v| v.is_finite());
        if removed == 0 && !finite {
            return Err(DecodeError::ParticleNotFinite(id));
        }
        Ok(StateParticle {
            pos,
            rest,
            rho,
            vel,
            id,
            kind,
            removed,
        })
    }
}

/// Checks the header (magic, version, length, checksum) and returns the payload.
fn payload(bytes: &[u8]) -> Result<&[u8], DecodeError> {
    if bytes.len() < HEADER {
        if bytes.starts_with(MAGIC) || MAGIC.starts_with(bytes) {
            return Err(DecodeError::ShortHeader(bytes.len()));
        }
        return Err(DecodeError::NotCheckpoint("too short, wrong magic"));
    }
    if &bytes[..8] != MAGIC {
        return Err(DecodeError::NotCheckpoint("wrong magic bytes"));
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap_or([0; 4]));
    if version != VERSION {
        return Err(DecodeError::Version(version));
    }
    let len = u64::from_le_bytes(bytes[12..20].try_into().unwrap_or([0; 8]));
    let crc = u32::from_le_bytes(bytes[20..24].try_into().unwrap_or([0; 4]));
    let have = (bytes.len() - HEADER) as u64;
    if len != have {
        return Err(if len > have {
            DecodeError::Truncated {
                declared: len,
                have,
            }
        } else {
            DecodeError::Junk(have - len)
        });
    }
    let payload = &bytes[HEADER..];
    if crc32fast::hash(payload) != crc {
        return Err(DecodeError::Checksum);
    }
    Ok(payload)
}

/// Decodes a checkpoint file's bytes; the error says what is wrong (without the path).
pub fn decode(bytes: &[u8]) -> Result<Checkpoint, DecodeError> {
    let payload = payload(bytes)?;
    let mut c = Cursor { b: payload, at: 0 };
    let stamp = CaseStamp {
        dp: c.finite("dp")?,
        h: c.finite("h")?,
        particles: c.u64("particle count")?,
    };
    let time = c.finite("time")?;
    let steps = c.u64("step count")?;
    let dt = c.positive("dt")?;
    let dt_floored = c.u64("dt_min count")?;
    let dt_floor_run = c.u64("dt_min run")?;
    let particle_steps = c.u64("particle-step count")?;
    let removed = c.u64("removed count")?;
    let fluid_initial = c.u64("initial fluid count")?;
    let tout = c.positive("tout")?;
    let next_out = c.finite("next frame time")?;
    let last_frame_t = c.finite("last frame time")?;
    let next_checkpoint_t = c.f64("next checkpoint time")?;
    if next_checkpoint_t.is_nan() {
        return Err(DecodeError::NanCheckpointTime);
    }
    let gauge_next = c.finite("next gauge time")?;
    let gauge_len = [c.u64("gauge length")?, c.u64("gauge length")?];
    let wall = c.finite("wall time")?;
    let nseries = c.count(16, "frame entries")?;
    let mut series = Vec::with_capacity(nseries);
    for _ in 0..nseries {
        let name = c.string("frame name")?;
        let time = c.finite("frame time")?;
        series.push(SeriesEntry { name, time });
    }
    let run_log = c.string("run log")?;
    let removed_log = c.string("removal log")?;
    let npending = c.count(PENDING, "pending removals")?;
    let mut pending = Vec::with_capacity(npending);
    for _ in 0..npending {
        pending.push(c.removal()?);
    }
    let structures = c.structures()?;
    let n = c.count(PARTICLE, "particles")?;
    if n as u64 > stamp.particles {
        return Err(DecodeError::TooManyParticles {
            n,
            max: stamp.particles,
        });
    }
    let mut particles = Vec::with_capacity(n);
    for _ in 0..n {
        particles.push(c.particle()?);
    }
    if c.at != payload.len() {
        return Err(DecodeError::LeftOver(payload.len() - c.at));
    }
    Ok(Checkpoint {
        stamp,
        time,
        steps,
        dt,
        dt_floored,
        dt_floor_run,
        particle_steps,
        removed,
        fluid_initial,
        tout,
        next_out,
        last_frame_t,
        next_checkpoint_t,
        gauge_next,
        gauge_len,
        wall,
        series,
        run_log,
        removed_log,
        pending,
        structures,
        state: SimState { particles },
    })
}

/// Reads and checks the checkpoint `path`; the error names the file.
pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    decode(&bytes).map_err(|problem| CheckpointError::Invalid {
        path: path.to_path_buf(),
        problem,
    })
}

/// The file name of the checkpoint after `steps` steps.
pub fn file_name(steps: u64) -> String {
    format!("ckpt_{steps:012}.bin")
}

/// The checkpoints in `dir`, newest (most steps) first.
pub fn list(dir: &Path) -> Vec<(u64, PathBuf)> {
    let mut v: Vec<(u64, PathBuf)> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let step = name.strip_prefix("ckpt_")?.strip_suffix(".bin")?;
            if step.len() != 12 || !step.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            Some((step.parse().ok()?, e.path()))
        })
        .collect();
    v.sort_by_key(|e| std::cmp::Reverse(e.0));
    v
}

/// Writes `c` atomically into `dir` and deletes all but the newest two checkpoints; returns
/// the file written.
pub fn write(dir: &Path, c: &Checkpoint) -> std::io::Result<PathBuf> {
    let path = dir.join(file_name(c.steps));
    // In a case directory, the checkpoints folder is recorded as the solver's (see manifest).
    if let Some(root) = dir.parent().filter(|r| r.join("case.yaml").is_file()) {
        flume_core::manifest::Manifest::record_if_inside(root, dir, true)?;
    }
    let bytes = encode(c);
    flume_core::fsio::write_atomic(&path, |w| w.write_all(&bytes))?;
    for (_, old) in list(dir).into_iter().skip(2) {
        let _ = std::fs::remove_file(old);
    }
    Ok(path)
}

/// Deletes every checkpoint in `dir` (a fresh run's must not be mixed with an earlier one's).
pub fn clear(dir: &Path) -> std::io::Result<()> {
    for (_, p) in list(dir) {
        std::fs::remove_file(&p)?;
    }
    Ok(())
}

/// The newest readable checkpoint in `dir`, with warnings about newer ones that are not; newer
/// unreadable ones are renamed to `*.bad` so that later checkpoints do not sort behind them.
pub fn latest(dir: &Path) -> Result<(PathBuf, Checkpoint, Vec<String>), CheckpointError> {
    let all = list(dir);
    if all.is_empty() {
        return Err(CheckpointError::NoCheckpoint {
            dir: dir.to_path_buf(),
        });
    }
    let mut bad: Vec<(PathBuf, CheckpointError)> = Vec::new();
    for (_, p) in &all {
        match read(p) {
            Ok(c) => {
                let mut warnings = Vec::new();
                for (b, why) in &bad {
                    let mut to = b.clone().into_os_string();
                    to.push(".bad");
                    let _ = std::fs::rename(b, &to);
                    warnings.push(format!(
                        "skipped the newer checkpoint {why} (renamed to *.bad); continuing from {}",
                        p.display()
                    ));
                }
                return Ok((p.clone(), c, warnings));
            }
            Err(e) => bad.push((p.clone(), e)),
        }
    }
    Err(CheckpointError::NoneReadable(
        bad.into_iter().map(|(_, e)| e).collect(),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sample() -> Checkpoint {
        Checkpoint {
            stamp: CaseStamp {
                dp: 0.01,
                h: 0.017,
                particles: 3,
            },
            time: 1.25,
            steps: 1234,
            dt: 1.5e-4,
            dt_floored: 2,
            dt_floor_run: 1,
            particle_steps: 3702,
            removed: 1,
            fluid_initial: 2,
            tout: 0.1,
            next_out: 1.3,
            last_frame_t: 1.2,
            next_checkpoint_t: f64::INFINITY,
            gauge_next: 1.26,
            gauge_len: [120, u64::MAX],
            wall: 3.5,
            series: vec![SeriesEntry {
                name: "part_0000.vtk".into(),
                time: 0.0,
            }],
            run_log: "time [s]\n0,1\n".into(),
            removed_log: "time [s],id\n".into(),
            pending: vec![(
                1.2,
                Removed {
                    id: 2,
                    pos: [f64::NAN, 0.5],
                    rho: 1400.0,
                    reason: RemovalReason::Density,
                },
            )],
            structures: Structures {
                lens: [u64::MAX, 77, 301],
                last_sample: Some(1.24),
                sections: vec![(0.012_345, vec![0, 1, 2]), (-1e-9, vec![])],
                bodies: vec![(
                    RigidState {
                        pos: [0.3, 0.1 + 1e-16],
                        angle: -0.02,
                        vel: [1e-5, -0.25],
                        omega: 0.5,
                    },
                    1.25,
                )],
            },
            state: SimState {
                particles: vec![
                    StateParticle {
                        pos: [0.1 + 1e-17, 0.2],
                        rest: [0.1, 0.2],
                        rho: 1_000.000_000_1,
                        vel: [0.25, -1e-7],
                        id: 0,
                        kind: Kind::Fluid,
                        removed: 0,
                    },
                    StateParticle {
                        pos: [0.0, -0.005],
                        rest: [0.0, -0.005],
                        rho: 1000.0,
                        vel: [0.0, 0.0],
                        id: 1,
                        kind: Kind::Moving,
                        removed: 0,
                    },
                ],
            },
        }
    }

    #[test]
    fn round_trip_is_exact() {
        let c = sample();
        let d = decode(&encode(&c)).unwrap();
        // NaN != NaN: compare the pending removal's bits, the rest with ==.
        assert!(d.pending[0].1.pos[0].is_nan());
        let (mut c2, mut d2) = (c.clone(), d.clone());
        c2.pending.clear();
        d2.pending.clear();
        assert_eq!(c2, d2);
        assert_eq!(encode(&d), encode(&c));
    }

    #[test]
    fn damaged_files_get_one_clear_message() {
        let good = encode(&sample());
        let e = decode(&good[..good.len() - 1]).unwrap_err();
        assert!(matches!(e, DecodeError::Truncated { .. }), "{e}");
        assert!(e.to_string().contains("truncated"), "{e}");
        let e = decode(&good[..10]).unwrap_err();
        assert_eq!(e, DecodeError::ShortHeader(10));
        assert!(e.to_string().contains("truncated"), "{e}");
        let e = decode(b"# vtk DataFile Version 3.0\n").unwrap_err();
        assert!(e.to_string().contains("not a solver checkpoint"), "{e}");
        let mut b = good.clone();
        b[8] = 7;
        let e = decode(&b).unwrap_err().to_string();
        assert!(e.contains("version 7") && e.contains("version 2"), "{e}");
        let mut b = good.clone();
        let last = b.len() - 3;
        b[last] ^= 0x10;
        assert_eq!(decode(&b).unwrap_err(), DecodeError::Checksum);
        let mut b = good.clone();
        b.push(0);
        assert_eq!(decode(&b).unwrap_err(), DecodeError::Junk(1));
        // an overtopping side code other than 0, 1, 2 (with a valid checksum)
        let mut c = sample();
        c.structures.sections[0].1[1] = 9;
        assert_eq!(decode(&encode(&c)).unwrap_err(), DecodeError::SideCode(9));
        // a floating body's state that is not finite
        let mut c = sample();
        c.structures.bodies[0].0.omega = f64::INFINITY;
        let e = decode(&encode(&c)).unwrap_err();
        assert!(e.to_string().contains("floating body"), "{e}");
    }

    /// A hostile file with a valid checksum that claims 2^60 particles is refused before any
    /// allocation.
    #[test]
    fn hostile_counts_are_refused_before_allocating() {
        let mut c = sample();
        c.stamp.particles = u64::MAX;
        let mut b = encode(&c);
        // the particle count is the 8 bytes before the 2 particle records
        let at = b.len() - 2 * PARTICLE - 8;
        b[at..at + 8].copy_from_slice(&(1u64 << 60).to_le_bytes());
        let crc = crc32fast::hash(&b[HEADER..]);
        b[20..24].copy_from_slice(&crc.to_le_bytes());
        let e = decode(&b).unwrap_err();
        assert!(matches!(e, DecodeError::Count { .. }), "{e}");
        assert!(e.to_string().contains("more than the"), "{e}");
    }

    #[test]
    fn keeps_the_last_two_and_falls_back_past_a_bad_one() {
        let dir = tempfile::tempdir().unwrap();
        let mut c = sample();
        for s in [10, 20, 30] {
            c.steps = s;
            write(dir.path(), &c).unwrap();
        }
        let l = list(dir.path());
        assert_eq!(l.iter().map(|x| x.0).collect::<Vec<_>>(), vec![30, 20]);
        std::fs::write(&l[0].1, b"garbage").unwrap();
        let (p, got, warn) = latest(dir.path()).unwrap();
        assert_eq!(got.steps, 20);
        assert_eq!(p, l[1].1);
        assert!(warn[0].contains("not a solver checkpoint"), "{warn:?}");
        assert_eq!(list(dir.path()).len(), 1, "the bad one is renamed away");
        clear(dir.path()).unwrap();
        let e = latest(dir.path()).unwrap_err();
        assert!(matches!(e, CheckpointError::NoCheckpoint { .. }), "{e}");
        assert!(e.to_string().contains("no checkpoint"), "{e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

        /// Arbitrary bytes never panic the reader.
        #[test]
        fn random_bytes_never_panic(b in proptest::collection::vec(any::<u8>(), 0..400)) {
            let _ = decode(&b);
        }

        /// A valid file with bytes changed, the checksum fixed up (so the parser itself is
        /// exercised), or cut anywhere, never panics the reader.
        #[test]
        fn mangled_files_never_panic(
            edits in proptest::collection::vec((any::<usize>(), any::<u8>()), 1..8),
            cut in any::<usize>(),
            fix_crc in any::<bool>(),
        ) {
            let mut b = encode(&sample());
            for (at, v) in edits {
                let n = b.len();
                b[HEADER + at % (n - HEADER)] = v;
            }
            if fix_crc {
                let crc = crc32fast::hash(&b[HEADER..]);
                b[20..24].copy_from_slice(&crc.to_le_bytes());
            }
            let _ = decode(&b);
            let _ = decode(&b[..cut % (b.len() + 1)]);
        }
    }
}
