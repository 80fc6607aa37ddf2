//! The case directory: every path the three programs use comes from here, so `solver` with no
//! argument and `post` find what `gencase` wrote.
//!
//! ```text
//! <case dir>/case.yaml            resolved case (gencase)
//! <case dir>/initial.vtk          initial particles (gencase)
//! <case dir>/frames/part_NNNN.vtk particle frames (solver), frames/parts.vtk.series index
//! <case dir>/run_log.csv          run log (solver)
//! <case dir>/removed.csv          removed fluid particles: time, id, position, reason (solver)
//! <case dir>/gauges/*.csv         in-solver gauges (solver)
//! <case dir>/post/                post-processing output (post)
//! ```
//!
//! Finding the case: gencase records the case directory it wrote in `.openflume-last-case` in
//! the current directory; `solver` and `post` without a case directory read it from there.

use std::path::{Path, PathBuf};

/// The file in the current directory that names the last case gencase wrote.
pub const LAST_CASE_FILE: &str = ".openflume-last-case";

/// Paths inside one case directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CaseDir {
    /// The case directory.
    pub root: PathBuf,
}

impl CaseDir {
    /// The case directory at `root`.
    pub fn new(root: impl Into<PathBuf>) -> Self {
        Self { root: root.into() }
    }

    /// The resolved case.
    pub fn case_file(&self) -> PathBuf {
        self.root.join("case.yaml")
    }
    /// The initial particles, relative to the root.
    pub fn initial_particles_rel() -> &'static Path {
        Path::new("initial.vtk")
    }
    /// The initial particles.
    pub fn initial_particles(&self) -> PathBuf {
        self.root.join(Self::initial_particles_rel())
    }
    /// Directory of the particle frames.
    pub fn frames_dir(&self) -> PathBuf {
        self.root.join("frames")
    }
    /// Frame number `i`.
    pub fn frame(&self, i: usize) -> PathBuf {
        self.frames_dir().join(Self::frame_name(i))
    }
    /// File name of frame `i`.
    pub fn frame_name(i: usize) -> String {
        format!("part_{i:04}.vtk")
    }
    /// The frames' time-series index.
    pub fn series(&self) -> PathBuf {
        self.frames_dir().join("parts.vtk.series")
    }
    /// The run log.
    pub fn run_log(&self) -> PathBuf {
        self.root.join("run_log.csv")
    }
    /// The log of removed fluid particles (time, id, position, density, reason).
    pub fn removed_log(&self) -> PathBuf {
        self.root.join("removed.csv")
    }
    /// Directory of in-solver gauge CSVs.
    pub fn gauges_dir(&self) -> PathBuf {
        self.root.join("gauges")
    }
    /// Directory of post-processing output.
    pub fn post_dir(&self) -> PathBuf {
        self.root.join("post")
    }
    /// Directory of checkpoints.
    pub fn checkpoint_dir(&self) -> PathBuf {
        self.root.join("checkpoints")
    }

    /// Records this case as the last one written, in `.openflume-last-case` in `cwd`.
    pub fn record_last(&self, cwd: &Path) -> std::io::Result<()> {
        let abs = std::path::absolute(&self.root)?;
        crate::fsio::write_string_atomic(&cwd.join(LAST_CASE_FILE), &format!("{}\n", abs.display()))
    }

    /// The case directory `root`, checked: a directory holding a `case.yaml`.
    pub fn open(root: impl Into<PathBuf>) -> Result<Self, CaseDirError> {
        let dir = Self::new(root);
        if !dir.root.is_dir() {
            return Err(CaseDirError::Missing(dir.root));
        }
        if !dir.case_file().is_file() {
            return Err(CaseDirError::NoCaseFile(dir.root));
        }
        Ok(dir)
    }

    /// The last case gencase wrote from `cwd`, or why there is none.
    pub fn find_last(cwd: &Path) -> Result<Self, LastCaseError> {
        let f = cwd.join(LAST_CASE_FILE);
        let text = std::fs::read_to_string(&f).map_err(|_| LastCaseError::NoRecord {
            cwd: cwd.to_path_buf(),
        })?;
        let dir = Self::new(text.trim());
        if !dir.case_file().is_file() {
            return Err(LastCaseError::NoCaseFile {
                record: f,
                dir: dir.root,
            });
        }
        Ok(dir)
    }
}

/// Why a path is not a case directory ([`CaseDir::open`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CaseDirError {
    /// Nothing there, or a file.
    #[error("the case directory {} does not exist or is not a directory: pass the case directory gencase wrote", .0.display())]
    Missing(PathBuf),
    /// A directory without case.yaml.
    #[error("{} holds no case.yaml: not a case directory written by gencase (run `gencase CASE.yaml` first)", .0.display())]
    NoCaseFile(PathBuf),
}

/// Why no case directory was given or found ([`CaseDir::find_last`]).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LastCaseError {
    /// `cwd` holds no record of gencase's last case.
    #[error("no case directory given and no {LAST_CASE_FILE} in {}: run `gencase CASE.yaml` first, or pass the case directory", cwd.display())]
    NoRecord {
        /// Where the record was looked for.
        cwd: PathBuf,
    },
    /// The recorded directory holds no case.yaml.
    #[error("{} names {}, which holds no case.yaml: run gencase again, or pass the case directory", record.display(), dir.display())]
    NoCaseFile {
        /// The record.
        record: PathBuf,
        /// The directory it names.
        dir: PathBuf,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn last_case_round_trip() {
        let cwd = tempfile::tempdir().unwrap();
        assert!(CaseDir::find_last(cwd.path())
            .unwrap_err()
            .to_string()
            .contains("gencase"));
        let dir = CaseDir::new(cwd.path().join("out/x"));
        std::fs::create_dir_all(&dir.root).unwrap();
        dir.record_last(cwd.path()).unwrap();
        let e = CaseDir::find_last(cwd.path()).unwrap_err();
        assert!(matches!(e, LastCaseError::NoCaseFile { .. }), "{e}");
        assert!(e.to_string().contains("no case.yaml"), "{e}");
        std::fs::write(dir.case_file(), "x").unwrap();
        assert_eq!(CaseDir::find_last(cwd.path()).unwrap(), dir);
    }
}
