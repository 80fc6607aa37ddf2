//! The case directory's manifest: what our programs created there, so that a rerun of gencase
//! removes only that and never a user's files or folders.
//!
//! `<case dir>/.openflume-manifest` is a text file, one entry per line, each a path relative to
//! the case directory in `/`-separated normal components; a directory ends in `/`; `./` stands
//! for the case directory itself (gencase created it). Lines starting with `#` are comments.
//! Entries are recorded by the program that creates them ([`Manifest::record`]): gencase the
//! directory, `case.yaml` and `initial.vtk`; the solver `frames/`, `gauges/`, `checkpoints/`,
//! `run_log.csv`, `removed.csv` and `blowup_last_good.vtk`; post its `post/` folder.
//!
//! A line that is not such a path (absolute, with `..`, a hand edit) is ignored when loading,
//! so a damaged manifest can never name anything outside the case directory.

use std::collections::BTreeSet;
use std::io;
use std::path::{Component, Path, PathBuf};

/// The manifest's file name in the case directory.
pub const MANIFEST_FILE: &str = ".openflume-manifest";

/// The entry that stands for the case directory itself.
pub const ROOT_ENTRY: &str = "./";

const HEADER: &str = "# openflume manifest: what gencase, solver and post created in this directory, one path a line (folders end in /).\n# A rerun of gencase removes these entries and nothing else.\n";

/// The entries recorded in one case directory's manifest.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Manifest {
    entries: BTreeSet<String>,
}

/// One entry: a path relative to the case directory, and whether it is a directory.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    /// The path, relative to the case directory (`frames`, `case.yaml`).
    pub rel: PathBuf,
    /// Whether it was recorded as a directory.
    pub dir: bool,
}

/// The canonical text of `rel` as an entry (`frames/`, `run_log.csv`), or None when it is not
/// a path inside the directory (empty, absolute, `.` or `..` components, non-UTF-8, a newline).
fn normalise(rel: &str, dir: bool) -> Option<String> {
    if rel == ROOT_ENTRY || rel == "." {
        return Some(ROOT_ENTRY.to_string());
    }
    if rel.is_empty() || rel.contains(['\n', '\r', '\0', '\\']) {
        return None;
    }
    let p = Path::new(rel);
    let mut parts = Vec::new();
    for c in p.components() {
        match c {
            Component::Normal(s) => parts.push(s.to_str()?),
            _ => return None,
        }
    }
    if parts.is_empty() {
        return None;
    }
    let mut s = parts.join("/");
    if dir || rel.ends_with('/') {
        s.push('/');
    }
    Some(s)
}

impl Manifest {
    /// The manifest's path in `case_root`.
    pub fn path(case_root: &Path) -> PathBuf {
        case_root.join(MANIFEST_FILE)
    }

    /// Reads the manifest of `case_root`: None when there is none (a directory not ours, or a
    /// case written by an older gencase). Lines that are not entries are ignored.
    pub fn load(case_root: &Path) -> io::Result<Option<Self>> {
        let text = match std::fs::read_to_string(Self::path(case_root)) {
            Ok(t) => t,
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(e),
        };
        Ok(Some(Self::parse(&text)))
    }

    /// The manifest in `text` (the file's format), ignoring comments and lines that are not
    /// paths inside the directory.
    pub fn parse(text: &str) -> Self {
        let entries = text
            .lines()
            .map(str::trim_end)
            .filter(|l| !l.is_empty() && !l.starts_with('#'))
            .filter_map(|l| normalise(l, false))
            .collect();
        Self { entries }
    }

    /// The file's text.
    pub fn to_text(&self) -> String {
        let mut s = String::from(HEADER);
        for e in &self.entries {
            s.push_str(e);
            s.push('\n');
        }
        s
    }

    /// Adds `rel` (a file, or a directory when `dir`); returns whether it was new. Paths
    /// outside the directory are refused with `InvalidInput`.
    pub fn insert(&mut self, rel: &str, dir: bool) -> io::Result<bool> {
        let e = normalise(rel, dir).ok_or_else(|| {
            io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("`{rel}` is not a path inside the case directory"),
            )
        })?;
        Ok(self.entries.insert(e))
    }

    /// Removes `rel` from the manifest (file or directory entry); returns whether it was there.
    pub fn forget(&mut self, rel: &str) -> bool {
        let a = normalise(rel, false).map(|e| self.entries.remove(&e));
        let b = normalise(rel, true).map(|e| self.entries.remove(&e));
        a == Some(true) || b == Some(true)
    }

    /// Whether `rel` is recorded (as a file or a directory).
    pub fn contains(&self, rel: &str) -> bool {
        normalise(rel, false).is_some_and(|e| self.entries.contains(&e))
            || normalise(rel, true).is_some_and(|e| self.entries.contains(&e))
    }

    /// Whether the case directory itself was created by our programs.
    pub fn created_root(&self) -> bool {
        self.entries.contains(ROOT_ENTRY)
    }

    /// The recorded entries other than the directory itself, in sorted order.
    pub fn entries(&self) -> Vec<Entry> {
        self.entries
            .iter()
            .filter(|e| e.as_str() != ROOT_ENTRY)
            .map(|e| Entry {
                rel: PathBuf::from(e.trim_end_matches('/')),
                dir: e.ends_with('/'),
            })
            .collect()
    }

    /// Writes the manifest into `case_root` atomically.
    pub fn save(&self, case_root: &Path) -> io::Result<()> {
        crate::fsio::write_string_atomic(&Self::path(case_root), &self.to_text())
    }

    /// Records that our program created `rel` (a file; a directory when it ends in `/`) in
    /// `case_root`: idempotent (nothing is written when it is already recorded), written
    /// atomically. The case directory must exist.
    pub fn record(case_root: &Path, rel: &str) -> io::Result<()> {
        Self::record_entry(case_root, rel, false)
    }

    /// Records the directory `rel` (as [`Manifest::record`] with a trailing `/`).
    pub fn record_dir(case_root: &Path, rel: &str) -> io::Result<()> {
        Self::record_entry(case_root, rel, true)
    }

    /// Records `path` if it lies directly or deeper inside `case_root` (post's output folder
    /// may be anywhere); does nothing otherwise.
    pub fn record_if_inside(case_root: &Path, path: &Path, dir: bool) -> io::Result<()> {
        let (Ok(root), Ok(p)) = (std::path::absolute(case_root), std::path::absolute(path)) else {
            return Ok(());
        };
        match p.strip_prefix(&root).ok().and_then(Path::to_str) {
            Some(rel) if !rel.is_empty() => Self::record_entry(case_root, rel, dir),
            _ => Ok(()),
        }
    }

    fn record_entry(case_root: &Path, rel: &str, dir: bool) -> io::Result<()> {
        let mut m = Self::load(case_root)?.unwrap_or_default();
        if m.insert(rel, dir)? {
            m.save(case_root)?;
        }
        Ok(())
    }
}

/// Removes the entry `e` from `case_root`: a file or a link (never followed), a directory with
/// what it holds. Returns whether something was there to remove.
pub fn remove_entry(case_root: &Path, e: &Entry) -> io::Result<bool> {
    let p = case_root.join(&e.rel);
    let meta = match std::fs::symlink_metadata(&p) {
        Ok(m) => m,
        Err(err) if err.kind() == io::ErrorKind::NotFound => return Ok(false),
        Err(err) => return Err(err),
    };
    if meta.is_dir() {
        // std's remove_dir_all does not follow symbolic links inside the tree.
        std::fs::remove_dir_all(&p)?;
    } else {
        std::fs::remove_file(&p)?;
    }
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn record_is_idempotent_and_round_trips() {
        let d = tempfile::tempdir().unwrap();
        assert_eq!(Manifest::load(d.path()).unwrap(), None);
        Manifest::record(d.path(), "case.yaml").unwrap();
        Manifest::record_dir(d.path(), "frames").unwrap();
        Manifest::record(d.path(), "frames/").unwrap();
        Manifest::record(d.path(), "case.yaml").unwrap();
        Manifest::record(d.path(), "./").unwrap();
        let m = Manifest::load(d.path()).unwrap().unwrap();
        assert!(m.created_root());
        assert_eq!(
            m.entries(),
            vec![
                Entry {
                    rel: "case.yaml".into(),
                    dir: false
                },
                Entry {
                    rel: "frames".into(),
                    dir: true
                },
            ]
        );
        let text = std::fs::read_to_string(Manifest::path(d.path())).unwrap();
        assert!(text.ends_with("./\ncase.yaml\nframes/\n"), "{text}");
    }

    #[test]
    fn paths_outside_the_directory_are_refused_and_ignored() {
        let d = tempfile::tempdir().unwrap();
        for bad in ["", "/etc", "../x", "a/../../b", "..", "a\nb"] {
            assert!(Manifest::record(d.path(), bad).is_err(), "{bad:?} accepted");
        }
        let m = Manifest::parse("# c\n../up\n/abs\nok.csv\nsub/dir/\n..\n\n");
        let rels: Vec<_> = m.entries().into_iter().map(|e| e.rel).collect();
        assert_eq!(rels, [PathBuf::from("ok.csv"), PathBuf::from("sub/dir")]);
        assert!(!m.created_root());
    }

    #[test]
    fn record_if_inside_only_records_inside() {
        let d = tempfile::tempdir().unwrap();
        let root = d.path().join("case");
        std::fs::create_dir(&root).unwrap();
        Manifest::record_if_inside(&root, &d.path().join("elsewhere"), true).unwrap();
        assert_eq!(Manifest::load(&root).unwrap(), None);
        Manifest::record_if_inside(&root, &root.join("post"), true).unwrap();
        assert!(Manifest::load(&root).unwrap().unwrap().contains("post/"));
    }

    #[cfg(unix)]
    #[test]
    fn removing_a_link_leaves_its_target() {
        let d = tempfile::tempdir().unwrap();
        let target = d.path().join("users");
        std::fs::create_dir(&target).unwrap();
        std::fs::write(target.join("keep.txt"), "x").unwrap();
        let root = d.path().join("case");
        std::fs::create_dir(&root).unwrap();
        std::os::unix::fs::symlink(&target, root.join("frames")).unwrap();
        let e = Entry {
            rel: "frames".into(),
            dir: true,
        };
        assert!(remove_entry(&root, &e).unwrap());
        assert!(target.join("keep.txt").is_file());
        assert!(!remove_entry(&root, &e).unwrap());
    }
}
