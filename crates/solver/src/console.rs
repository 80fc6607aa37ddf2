//! What the solver tells the user: on the terminal (stderr for messages and progress, stdout
//! for the summary) and, line for line, in the case's text log `run.log`, so that a run in the
//! background keeps its case line, warnings, progress and summary.

use crate::SolverError;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

/// The run's messages, to the terminal and to `run.log`.
pub struct RunLog {
    file: Mutex<Option<(PathBuf, File)>>,
    quiet: bool,
    start: Instant,
}

impl RunLog {
    /// Messages to the terminal only (a benchmark, or before the case directory is known).
    pub fn terminal(quiet: bool) -> Self {
        Self {
            file: Mutex::new(None),
            quiet,
            start: Instant::now(),
        }
    }

    /// Messages to the terminal and to the text log at `path`: a new log, or appended to the
    /// earlier one when the run continues from a checkpoint.
    pub fn open(path: &Path, append: bool, quiet: bool) -> Result<Self, SolverError> {
        let file = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(path)
            .map_err(|e| SolverError::io(path, e))?;
        Ok(Self {
            file: Mutex::new(Some((path.to_path_buf(), file))),
            quiet,
            start: Instant::now(),
        })
    }

    /// Whether the terminal gets only errors and warnings.
    pub fn quiet(&self) -> bool {
        self.quiet
    }

    /// A line into the log file only (a log that cannot be written is not worth stopping a
    /// run for: the terminal still has it).
    pub fn record(&self, line: &str) {
        let Ok(mut guard) = self.file.lock() else {
            return;
        };
        if let Some((_, f)) = guard.as_mut() {
            let s = self.start.elapsed().as_secs_f64();
            let _ = writeln!(f, "[{s:9.1} s] {line}");
        }
    }

    /// A message: stderr unless quiet, and the log.
    pub fn info(&self, line: &str) {
        if !self.quiet {
            eprintln!("solver: {line}");
        }
        self.record(line);
    }

    /// A warning: stderr always (also when quiet), and the log.
    pub fn warn(&self, line: &str) {
        eprintln!("solver: warning: {line}");
        self.record(&format!("warning: {line}"));
    }

    /// The result: stdout unless quiet (a closed pipe is not an error), and the log.
    pub fn summary(&self, line: &str) {
        if !self.quiet {
            let _ = writeln!(std::io::stdout(), "{line}");
        }
        self.record(line);
    }

    /// The log file's path, if there is one.
    pub fn path(&self) -> Option<PathBuf> {
        self.file
            .lock()
            .ok()
            .and_then(|g| g.as_ref().map(|(p, _)| p.clone()))
    }
}

pub use flume_core::message::human_duration;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_log_keeps_every_kind_of_line_and_appends_on_restart() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("run.log");
        let log = RunLog::open(&p, false, true).unwrap();
        log.info("case x");
        log.warn("something odd");
        log.summary("done");
        drop(log);
        let log = RunLog::open(&p, true, true).unwrap();
        log.info("restarting");
        drop(log);
        let text = std::fs::read_to_string(&p).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4, "{text}");
        assert!(lines[0].ends_with("] case x"), "{text}");
        assert!(lines[1].ends_with("] warning: something odd"), "{text}");
        assert!(lines[3].ends_with("] restarting"), "{text}");
        // a new run starts a new log
        drop(RunLog::open(&p, false, true).unwrap());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "");
    }
}
