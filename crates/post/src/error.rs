//! The crate's error type.

use flume_core::case::CaseError;
use std::path::PathBuf;

/// What can go wrong; each message names the file (and line and field where there is one).
#[derive(Debug, thiserror::Error)]
pub enum PostError {
    /// A located error in the probes file or the case.
    #[error(transparent)]
    Input(#[from] CaseError),
    /// A frame or index that cannot be read.
    #[error(transparent)]
    Vtk(#[from] flume_core::vtk::VtkError),
    /// An I/O failure on a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Anything else, already naming its file.
    #[error("{0}")]
    Message(String),
}

impl PostError {
    /// An error with a message that names its file.
    pub fn msg(m: impl Into<String>) -> Self {
        Self::Message(m.into())
    }
}
