//! The located error of every YAML input (case file, resolved case, probes file): the file,
//! the line and column, the field and what is wrong.

use crate::locate::{key_line, nearest};
use std::fmt;
use std::path::{Path, PathBuf};

/// An error in a case (or other YAML input) file: where it is and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct CaseError {
    /// The file the error is in.
    pub file: PathBuf,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// 1-based column, when known.
    pub column: Option<usize>,
    /// The field's path, dotted (`flume.beach.length`), or empty for the whole file.
    pub field: String,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for CaseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
            if let Some(c) = self.column {
                write!(f, ":{c}")?;
            }
        }
        if !self.field.is_empty() {
            write!(f, ": field `{}`", self.field)?;
        }
        // A value quoted from the input is cut short: a 100 MB field is not echoed back.
        write!(f, ": {}", crate::message::elide_quoted(&self.message))
    }
}

impl CaseError {
    /// An error about the field at dotted `field`, located in `text` by key.
    pub fn at_field(file: &Path, text: &str, field: &str, message: impl Into<String>) -> Self {
        let path: Vec<&str> = field.split('.').collect();
        Self {
            file: file.to_path_buf(),
            line: key_line(text, &path),
            column: None,
            field: field.to_string(),
            message: message.into(),
        }
    }

    /// An error about the file as a whole (missing, unreadable).
    pub fn whole_file(file: &Path, message: impl Into<String>) -> Self {
        Self {
            file: file.to_path_buf(),
            line: None,
            column: None,
            field: String::new(),
            message: message.into(),
        }
    }

    /// Converts a serde_norway error into a located error, with a "did you mean" for unknown
    /// fields.
    pub fn from_yaml(file: &Path, err: &serde_norway::Error) -> Self {
        let loc = err.location();
        let mut text = err.to_string();
        // serde_norway appends " at line L column C"; we print the position ourselves.
        if let Some(i) = text.rfind(" at line ") {
            text.truncate(i);
        }
        // Its message starts with the field path ("flume.beach: unknown field ...").
        let (mut field, mut message) = match text.split_once(": ") {
            Some((f, m)) if !f.contains(' ') => (f.to_string(), m.to_string()),
            _ => (String::new(), text.clone()),
        };
        if let Some(rest) = message.strip_prefix("unknown field `") {
            if let Some((bad, expected)) = rest.split_once('`') {
                let cands: Vec<&str> = expected
                    .split('`')
                    .enumerate()
                    .filter(|(i, _)| i % 2 == 1)
                    .map(|(_, s)| s)
                    .collect();
                let bad = bad.to_string();
                field = if field.is_empty() {
                    bad.clone()
                } else {
                    format!("{field}.{bad}")
                };
                message = match nearest(&bad, &cands) {
                    Some(n) => format!(
                        "unknown key `{bad}`; did you mean `{n}`? (valid keys: {})",
                        cands.join(", ")
                    ),
                    None => format!("unknown key `{bad}` (valid keys: {})", cands.join(", ")),
                };
            }
        }
        Self {
            file: file.to_path_buf(),
            line: loc.as_ref().map(|l| l.line()),
            column: loc.as_ref().map(|l| l.column()),
            field,
            message,
        }
    }
}
