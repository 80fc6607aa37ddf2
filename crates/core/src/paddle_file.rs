//! A paddle motion given as a table of samples (`paddle.motion: file`, docs/physics.md
//! §8.6.6): the CSV reader, with errors that name the file, the line and the column, and the
//! monotone cubic Hermite interpolant the solver evaluates.

use crate::error::CaseError;
use std::path::Path;

/// The fewest rows a motion file may have (a cubic needs a neighbour on each side).
pub const MIN_ROWS: usize = 3;

/// A table of `(time [s], value)` samples read from a CSV file.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalTable {
    /// The times, strictly increasing \[s\].
    pub t: Vec<f64>,
    /// The values (displacement \[m\] or angle \[rad\]).
    pub v: Vec<f64>,
    /// The 1-based line of each row in its file.
    pub lines: Vec<usize>,
    /// The header's column names (`time [s]`, `displacement [m]`), or defaults without one.
    pub columns: [String; 2],
}

/// An error at `line` and `column` (1-based) of the motion file `file`, field `field`.
fn at(file: &Path, line: usize, column: Option<usize>, field: &str, msg: String) -> CaseError {
    CaseError {
        file: file.to_path_buf(),
        line: Some(line),
        column,
        field: field.to_string(),
        message: msg,
    }
}

impl SignalTable {
    /// Parses the CSV `text` of `file`: two comma-separated columns, time \[s\] and the value,
    /// an optional header line (any line whose first cell is not a number), blank lines and
    /// lines starting with `#` ignored. `value_name` names the second column when there is no
    /// header. Errors: a row without two numbers, a NaN or infinity, times not strictly
    /// increasing, a negative first time, fewer than [`MIN_ROWS`] rows.
    pub fn parse(file: &Path, text: &str, value_name: &str) -> Result<Self, CaseError> {
        let mut columns = ["time [s]".to_string(), value_name.to_string()];
        let (mut t, mut v, mut lines) = (Vec::new(), Vec::new(), Vec::new());
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let s = raw.trim();
            if s.is_empty() || s.starts_with('#') {
                continue;
            }
            let cells: Vec<&str> = s.split(',').map(str::trim).collect();
            if t.is_empty() && lines.is_empty() && cells[0].parse::<f64>().is_err() {
                // the header
                if cells.len() != 2 {
                    return Err(at(
                        file,
                        line,
                        None,
                        "header",
                        format!(
                            "expected two columns (time [s], {value_name}), got {}",
                            cells.len()
                        ),
                    ));
                }
                columns = [cells[0].to_string(), cells[1].to_string()];
                lines.push(0); // marks the header as read
                continue;
            }
            if cells.len() != 2 {
                return Err(at(
                    file,
                    line,
                    None,
                    &columns[0],
                    format!(
                        "expected two comma-separated numbers ({}, {}), got {} cells",
                        columns[0],
                        columns[1],
                        cells.len()
                    ),
                ));
            }
            let mut row = [0.0; 2];
            for (c, cell) in cells.iter().enumerate() {
                let x: f64 = cell.parse().map_err(|_| {
                    at(
                        file,
                        line,
                        Some(c + 1),
                        &columns[c],
                        format!("`{cell}` is not a number"),
                    )
                })?;
                if !x.is_finite() {
                    return Err(at(
                        file,
                        line,
                        Some(c + 1),
                        &columns[c],
                        format!("must be a finite number, got {cell}"),
                    ));
                }
                row[c] = x;
            }
            if let Some(&prev) = t.last() {
                if row[0] <= prev {
                    return Err(at(
                        file,
                        line,
                        Some(1),
                        &columns[0],
                        format!(
                            "times must increase strictly: {} s follows {prev} s",
                            row[0]
                        ),
                    ));
                }
            } else if row[0] < 0.0 {
                return Err(at(
                    file,
                    line,
                    Some(1),
                    &columns[0],
                    format!("the first time must be >= 0 s, got {}", row[0]),
                ));
            }
            t.push(row[0]);
            v.push(row[1]);
            if lines.first() == Some(&0) {
                lines.clear();
            }
            lines.push(line);
        }
        if lines.first() == Some(&0) {
            lines.clear();
        }
        if t.len() < MIN_ROWS {
            return Err(CaseError {
                file: file.to_path_buf(),
                line: lines.last().copied(),
                column: None,
                field: columns[0].clone(),
                message: format!(
                    "{} rows of samples: a motion file needs at least {MIN_ROWS}",
                    t.len()
                ),
            });
        }
        Ok(Self {
            t,
            v,
            lines,
            columns,
        })
    }

    /// Reads and parses `file` ([`SignalTable::parse`]).
    pub fn read(file: &Path, value_name: &str) -> Result<Self, CaseError> {
        let text = std::fs::read_to_string(file).map_err(|e| {
            CaseError::whole_file(file, format!("cannot read the paddle's motion file: {e}"))
        })?;
        Self::parse(file, &text, value_name)
    }

    /// The CSV text of the table (`time [s],<value column>` header, 6 and 9 decimals as
    /// [`crate::wavegen::signal_csv`]; values exactly as read are kept by writing them with
    /// Rust's shortest round-trip form).
    pub fn to_csv(&self) -> String {
        let mut out = format!("{},{}\n", self.columns[0], self.columns[1]);
        for (t, v) in self.t.iter().zip(&self.v) {
            out.push_str(&format!("{t:?},{v:?}\n"));
        }
        out
    }

    /// The row of the largest |value|: (index, value).
    pub fn extreme(&self) -> (usize, f64) {
        let mut best = (0, 0.0f64);
        for (i, &x) in self.v.iter().enumerate() {
            if x.abs() > best.1.abs() {
                best = (i, x);
            }
        }
        best
    }
}

/// A monotone piecewise cubic Hermite interpolant (Fritsch & Carlson 1980, with the slopes of
/// Fritsch & Butland 1984 as in PCHIP): C1, and on each interval it stays between its two
/// samples, so a bound on the samples bounds the motion. Held at the first value before the
/// first time and at the last after the last.
#[derive(Debug, Clone, PartialEq)]
pub struct Hermite {
    t: Vec<f64>,
    v: Vec<f64>,
    m: Vec<f64>,
}

impl Hermite {
    /// The interpolant through `(t, v)` (t strictly increasing, at least 2 points).
    pub fn new(t: &[f64], v: &[f64]) -> Self {
        let n = t.len();
        assert!(
            n >= 2 && v.len() == n,
            "Hermite needs >= 2 matching samples"
        );
        let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
        let d: Vec<f64> = (0..n - 1).map(|i| (v[i + 1] - v[i]) / h[i]).collect();
        let mut m = vec![0.0; n];
        if n == 2 {
            m = vec![d[0], d[0]];
        } else {
            for k in 1..n - 1 {
                if d[k - 1] * d[k] > 0.0 {
                    let w1 = 2.0 * h[k] + h[k - 1];
                    let w2 = h[k] + 2.0 * h[k - 1];
                    m[k] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k]);
                }
            }
            m[0] = end_slope(h[0], h[1], d[0], d[1]);
            m[n - 1] = end_slope(h[n - 2], h[n - 3], d[n - 2], d[n - 3]);
        }
        Self {
            t: t.to_vec(),
            v: v.to_vec(),
            m,
        }
    }

    /// The interval of `t` and the local coordinate: (i, s in [0, 1], h).
    fn locate(&self, t: f64) -> (usize, f64, f64) {
        let i = self
            .t
            .partition_point(|&x| x <= t)
            .clamp(1, self.t.len() - 1)
            - 1;
        let h = self.t[i + 1] - self.t[i];
        (i, (t - self.t[i]) / h, h)
    }

    /// The value at `t`.
    pub fn value(&self, t: f64) -> f64 {
        let n = self.t.len();
        if t <= self.t[0] {
            return self.v[0];
        }
        if t >= self.t[n - 1] {
            return self.v[n - 1];
        }
        let (i, s, h) = self.locate(t);
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        h00 * self.v[i] + h10 * h * self.m[i] + h01 * self.v[i + 1] + h11 * h * self.m[i + 1]
    }

    /// The derivative at `t` (0 outside the samples' range).
    pub fn slope(&self, t: f64) -> f64 {
        let n = self.t.len();
        if t <= self.t[0] || t >= self.t[n - 1] {
            return 0.0;
        }
        let (i, s, h) = self.locate(t);
        let s2 = s * s;
        let d00 = (6.0 * s2 - 6.0 * s) / h;
        let d10 = 3.0 * s2 - 4.0 * s + 1.0;
        let d01 = (-6.0 * s2 + 6.0 * s) / h;
        let d11 = 3.0 * s2 - 2.0 * s;
        d00 * self.v[i] + d10 * self.m[i] + d01 * self.v[i + 1] + d11 * self.m[i + 1]
    }
}

/// PCHIP's one-sided three-point end slope, kept shape-preserving.
fn end_slope(h0: f64, h1: f64, d0: f64, d1: f64) -> f64 {
    let m = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
    if m * d0 <= 0.0 {
        0.0
    } else if d0 * d1 < 0.0 && m.abs() > 3.0 * d0.abs() {
        3.0 * d0
    } else {
        m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A known smooth signal sampled, interpolated and compared at the mid-points with the
    /// function and its derivative: within the interpolation error of a monotone cubic.
    #[test]
    fn follows_a_smooth_signal_within_interpolation_error() {
        let (a, period) = (0.1, 1.3);
        let w = 2.0 * PI / period;
        let f = |t: f64| a * (w * t).sin() + 0.3 * a * (2.3 * w * t + 0.4).cos();
        let df = |t: f64| a * w * (w * t).cos() - 0.3 * a * 2.3 * w * (2.3 * w * t + 0.4).sin();
        let mut worst = [0.0f64; 2];
        for &n_per in &[50usize, 100, 200] {
            let dt = period / n_per as f64;
            let t: Vec<f64> = (0..=10 * n_per).map(|i| i as f64 * dt).collect();
            let v: Vec<f64> = t.iter().map(|&x| f(x)).collect();
            let h = Hermite::new(&t, &v);
            let (mut ev, mut ed) = (0.0f64, 0.0f64);
            for i in 0..t.len() - 1 {
                let tm = 0.5 * (t[i] + t[i + 1]);
                ev = ev.max((h.value(tm) - f(tm)).abs());
                ed = ed.max((h.slope(tm) - df(tm)).abs());
                // the samples themselves exactly
                assert_eq!(h.value(t[i]), v[i]);
            }
            // relative to the amplitude and the velocity scale: value O((w dt)^2) at worst
            // (the flattened extrema), slope O(w dt)
            let wdt = 2.3 * w * dt;
            assert!(ev < 0.25 * a * wdt * wdt, "n {n_per}: value error {ev:e}");
            assert!(ed < 0.6 * a * w * wdt, "n {n_per}: slope error {ed:e}");
            if n_per == 200 {
                worst = [ev / a, ed / (a * w)];
            }
        }
        // 200 samples a period: within 0.1 % of the amplitude, 2 % of the velocity scale
        assert!(worst[0] < 1e-3 && worst[1] < 0.02, "{worst:?}");
    }

    #[test]
    fn monotone_and_c1() {
        // a step: no overshoot
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let v = [0.0, 0.0, 1.0, 1.0, 1.0];
        let h = Hermite::new(&t, &v);
        for i in 0..=400 {
            let x = i as f64 * 0.01;
            let y = h.value(x);
            assert!((-1e-15..=1.0 + 1e-15).contains(&y), "{x}: {y}");
        }
        // the slope is continuous at the knots
        for &k in &t[1..4] {
            assert!((h.slope(k - 1e-9) - h.slope(k + 1e-9)).abs() < 1e-6);
        }
        assert_eq!(h.value(-1.0), 0.0);
        assert_eq!(h.value(9.0), 1.0);
        assert_eq!(h.slope(9.0), 0.0);
    }

    #[test]
    fn bad_files_name_line_and_column() {
        let p = Path::new("m.csv");
        let ok = SignalTable::parse(
            p,
            "time [s],displacement [m]\n0,0\n0.1,0.01\n0.2,0.02\n",
            "x",
        )
        .unwrap();
        assert_eq!(ok.t, vec![0.0, 0.1, 0.2]);
        assert_eq!(ok.lines, vec![2, 3, 4]);
        assert_eq!(ok.columns[1], "displacement [m]");
        // no header
        let nh = SignalTable::parse(p, "0,0\n0.1,0.01\n0.2,0.02\n", "angle [rad]").unwrap();
        assert_eq!(nh.columns[1], "angle [rad]");
        assert_eq!(nh.lines, vec![1, 2, 3]);
        let e = SignalTable::parse(p, "t,x\n0,0\n0.2,0.01\n0.1,0.02\n", "x").unwrap_err();
        assert_eq!(
            (e.line, e.column, e.field.as_str()),
            (Some(4), Some(1), "t")
        );
        assert!(e.message.contains("increase"), "{e}");
        let e = SignalTable::parse(p, "t,x\n0,0\n0.1,NaN\n0.2,0\n", "x").unwrap_err();
        assert_eq!(
            (e.line, e.column, e.field.as_str()),
            (Some(3), Some(2), "x")
        );
        let e = SignalTable::parse(p, "t,x\n0,0\n0.1,abc\n", "x").unwrap_err();
        assert!(e.message.contains("not a number"), "{e}");
        let e = SignalTable::parse(p, "t,x\n0,0\n0.1,0\n", "x").unwrap_err();
        assert!(e.message.contains("at least 3"), "{e}");
        let e = SignalTable::parse(p, "t,x\n0,0,1\n", "x").unwrap_err();
        assert_eq!(e.line, Some(2));
        let e = SignalTable::parse(p, "t,x\n-1,0\n0,0\n1,0\n", "x").unwrap_err();
        assert!(e.message.contains(">= 0"), "{e}");
        assert!(e.to_string().starts_with("m.csv:2:1: field `t`"), "{e}");
    }
}
