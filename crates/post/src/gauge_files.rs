//! Reading the solver's gauge files (`<case>/gauges/*.csv`: `elevation.csv`, `points.csv`,
//! `forces.csv`, `bodies.csv`), in any of the solver's `run.csv` styles, into columns; their
//! headers are `VAR at WHERE [UNIT]` (`eta at x=1 m [m]`) or `VAR BODY ... [UNIT]`
//! (`Fx caisson [N/m]`).

use crate::PostError;
use std::path::Path;

/// One of the solver's gauge files: the column headers after `time [s]` and the values
/// (`columns[k][row]`, NaN for an empty cell: no fluid).
#[derive(Debug, Clone, PartialEq)]
pub struct GaugeTable {
    /// Times [s].
    pub times: Vec<f64>,
    /// Column headers, `time [s]` left out.
    pub headers: Vec<String>,
    /// Values per column.
    pub columns: Vec<Vec<f64>>,
}

/// Reads a gauge file the solver wrote, in any of its `run.csv` styles: the separator (`,`,
/// `;` or tab) found from the header line, a decimal comma read where the separator is not
/// `,`; a cell that is not a number, empty included, is NaN.
pub fn read(path: &Path) -> Result<GaugeTable, PostError> {
    let io = |source| PostError::Io {
        path: path.to_path_buf(),
        source,
    };
    let text = std::fs::read_to_string(path).map_err(io)?;
    let first = text.lines().next().unwrap_or("");
    let sep = if first.contains('\t') {
        b'\t'
    } else if first.contains(';') {
        b';'
    } else {
        b','
    };
    let bad = |e: csv::Error| PostError::msg(format!("{}: {e}", path.display()));
    let mut r = csv::ReaderBuilder::new()
        .flexible(true)
        .delimiter(sep)
        .from_reader(text.as_bytes());
    let headers: Vec<String> = r.headers().map_err(bad)?.iter().map(String::from).collect();
    if headers.first().map(String::as_str) != Some("time [s]") {
        return Err(PostError::msg(format!(
            "{}: not a gauge file of the solver (its first column is not `time [s]`)",
            path.display()
        )));
    }
    let n = headers.len() - 1;
    let mut t = GaugeTable {
        times: vec![],
        headers: headers[1..].to_vec(),
        columns: vec![vec![]; n],
    };
    for rec in r.records() {
        let rec = rec.map_err(bad)?;
        let num = |i: usize| {
            rec.get(i)
                .and_then(|c| {
                    let c = c.trim();
                    if sep == b',' {
                        c.parse::<f64>().ok()
                    } else {
                        c.replace(',', ".").parse::<f64>().ok()
                    }
                })
                .unwrap_or(f64::NAN)
        };
        t.times.push(num(0));
        for (k, col) in t.columns.iter_mut().enumerate() {
            col.push(num(k + 1));
        }
    }
    Ok(t)
}

/// Splits a header `VAR at WHERE [UNIT]` into (VAR, WHERE, UNIT); a header in another form
/// gives its first word, the rest and no unit.
pub fn split_header(h: &str) -> (String, String, String) {
    let (body, unit) = match (h.rfind(" ["), h.ends_with(']')) {
        (Some(i), true) => (&h[..i], h[i + 2..h.len() - 1].to_string()),
        _ => (h, String::new()),
    };
    match body.split_once(" at ") {
        Some((v, at)) => (v.to_string(), at.to_string(), unit),
        None => match body.split_once(' ') {
            Some((v, rest)) => (v.to_string(), rest.to_string(), unit),
            None => (body.to_string(), String::new(), unit),
        },
    }
}
