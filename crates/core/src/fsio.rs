//! Writing files atomically: into a temporary file in the target's directory, then renamed
//! over the final name, so a crash never leaves a truncated file that looks complete.

use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Writes `path` atomically with the bytes that `write` produces.
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir)?;
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("file");
    let tmp = tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(".tmp")
        .tempfile_in(dir)?;
    {
        let mut w = BufWriter::new(tmp.as_file());
        write(&mut w)?;
        w.flush()?;
    }
    tmp.as_file().sync_data()?;
    // tempfile creates 0600; outputs are ordinary files others may read.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))?;
    }
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// Writes a string to `path` atomically.
pub fn write_string_atomic(path: &Path, text: &str) -> io::Result<()> {
    write_atomic(path, |w| w.write_all(text.as_bytes()))
}

/// A writer that passes bytes through and keeps the first I/O error, for encoders that wrap
/// the error in their own type and lose its kind (so a full disk is still reported as one).
pub struct KeepFirstError<'a> {
    inner: &'a mut dyn Write,
    first: Option<io::Error>,
}

impl<'a> KeepFirstError<'a> {
    /// Wraps `inner`.
    pub fn new(inner: &'a mut dyn Write) -> Self {
        Self { inner, first: None }
    }

    /// The first I/O error a write or flush met, if any.
    pub fn take_error(&mut self) -> Option<io::Error> {
        self.first.take()
    }

    fn keep(&mut self, e: io::Error) -> io::Error {
        // io::Error is not Clone: keep the original, hand the encoder a copy of its kind.
        let copy = io::Error::new(e.kind(), e.to_string());
        if self.first.is_none() {
            self.first = Some(e);
        }
        copy
    }
}

impl Write for KeepFirstError<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.inner.write(buf).map_err(|e| self.keep(e))
    }
    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush().map_err(|e| self.keep(e))
    }
}

/// Removes the temporary files [`write_atomic`] leaves behind when a process is killed
/// mid-write (`.NAME.XXXXXX.tmp` in `dir`, not recursive) and returns how many it removed.
/// A missing `dir` is not an error. Only names of that exact shape are touched, so a user's
/// own `notes.tmp` stays.
pub fn remove_stale_tmp(dir: &Path) -> io::Result<usize> {
    let entries = match std::fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(e),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry?;
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        if is_stale_tmp_name(name) && entry.file_type()?.is_file() {
            std::fs::remove_file(entry.path())?;
            removed += 1;
        }
    }
    Ok(removed)
}

/// Whether `name` has the shape of [`write_atomic`]'s temporary files: `.` + a final name +
/// `.` + a random suffix + `.tmp` (plots write `.NAME.tmp.png` the same way).
fn is_stale_tmp_name(name: &str) -> bool {
    let Some(rest) = name.strip_prefix('.') else {
        return false;
    };
    let body = rest
        .strip_suffix(".tmp")
        .or_else(|| rest.strip_suffix(".tmp.png"));
    matches!(body, Some(b) if b.contains('.') || rest.ends_with(".tmp.png"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that fails as a full disk does.
    struct Full;
    impl Write for Full {
        fn write(&mut self, _: &[u8]) -> io::Result<usize> {
            Err(io::Error::from_raw_os_error(28))
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn the_first_io_error_keeps_its_kind_through_an_encoder() {
        let mut full = Full;
        let mut w = KeepFirstError::new(&mut full);
        // an encoder that turns the error into text, as vtkio does
        let r = write!(w, "POINTS 3 float").map_err(|e| format!("Write error: {e:?}"));
        assert!(r.is_err());
        let e = w.take_error().expect("kept");
        assert_eq!(e.raw_os_error(), Some(28));
        assert_eq!(e.kind(), io::ErrorKind::StorageFull);
    }

    #[test]
    fn stale_temporaries_are_removed_and_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path();
        for n in [
            ".part_0003.vtk.a1B2c3.tmp",
            ".case.yaml.XyZ123.tmp",
            ".plot.tmp.png",
        ] {
            std::fs::write(d.join(n), "x").unwrap();
        }
        for n in ["notes.tmp", "part_0003.vtk", ".hidden", "a.tmp.txt"] {
            std::fs::write(d.join(n), "x").unwrap();
        }
        assert_eq!(remove_stale_tmp(d).unwrap(), 3);
        let mut left: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, [".hidden", "a.tmp.txt", "notes.tmp", "part_0003.vtk"]);
        assert_eq!(remove_stale_tmp(&d.join("missing")).unwrap(), 0);
    }

    #[test]
    fn failed_write_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.txt");
        let r = write_atomic(&p, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("boom"))
        });
        assert!(r.is_err());
        assert!(!p.exists());
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            0,
            "temp file left behind"
        );
        write_string_atomic(&p, "whole").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "whole");
    }
}
