//! Every CSV file of the toolkit is written here: the solver's (`gauges/*.csv`, `run_log.csv`,
//! `removed.csv`) and post's (probe sets, points, waves, crests, spectra, the report's and the
//! comparison's tables).
//!
//! - [`CsvSettings`]: the case file's `run.csv` section, `{separator: ",", decimal_comma:
//!   false}` by default. A German-locale spreadsheet wants `;` and a decimal comma (`3,927`), as
//!   DualSPHysics writes.
//! - [`CsvFormat`]: the style a file is written in (separator, decimal mark, the text of a cell
//!   without a value); it writes a header of [`Column`]s, whose names carry their units
//!   (`time [s]`), and rows of [`Cell`]s, each number in its column's [`NumFormat`].
//!
//! A line is what the `csv` crate's writer writes by default (a cell is quoted only when it holds
//! the separator, a quote or a line break; a row of one empty cell is `""`), ended by `\n`.

use crate::error::CaseError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The CSV style of the solver's files.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CsvSettings {
    /// Field separator: `,` (default), `;` or `tab`.
    pub separator: String,
    /// Numbers with a decimal comma (needs `;` or `tab` as the separator).
    pub decimal_comma: bool,
}

impl Default for CsvSettings {
    fn default() -> Self {
        Self {
            separator: ",".into(),
            decimal_comma: false,
        }
    }
}

impl CsvSettings {
    /// Whether these are the defaults (then `case.yaml` leaves the section out).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// The separator byte, if the setting names one of the three.
    pub fn delimiter_of(separator: &str) -> Option<u8> {
        match separator {
            "," => Some(b','),
            ";" => Some(b';'),
            "tab" | "\t" => Some(b'\t'),
            _ => None,
        }
    }

    /// The separator byte (`,` for a setting that did not validate).
    pub fn delimiter(&self) -> u8 {
        Self::delimiter_of(&self.separator).unwrap_or(b',')
    }

    /// The style the solver writes its files in (empty cells where a value is missing).
    pub fn format(&self) -> CsvFormat {
        CsvFormat {
            separator: self.delimiter(),
            decimal_comma: self.decimal_comma,
            missing: String::new(),
        }
    }

    /// Checks the section `prefix` (`run.csv`).
    pub fn validate(&self, file: &Path, text: &str, prefix: &str) -> Result<(), CaseError> {
        let Some(d) = Self::delimiter_of(&self.separator) else {
            return Err(CaseError::at_field(
                file,
                text,
                &format!("{prefix}.separator"),
                format!(
                    "`{}` is not a separator: use `,`, `;` or `tab`",
                    self.separator
                ),
            ));
        };
        if self.decimal_comma && d == b',' {
            return Err(CaseError::at_field(
                file,
                text,
                &format!("{prefix}.decimal_comma"),
                "a decimal comma needs another separator than `,`: set `separator: \";\"` (or tab)",
            ));
        }
        Ok(())
    }
}

/// How a column's numbers are written: the formats in use, one per kind of column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NumFormat {
    /// `N` decimals (`{:.N}`; NaN as `NaN`): the solver's times, positions, pressures.
    Fixed(usize),
    /// Scientific with `N` decimals (`{:.Ne}`, `1.250000e-5`): the run log's dt.
    Exp(usize),
    /// The shortest text that reads back as the same f32 (post's values, from f32 particle
    /// data); NaN as a missing value.
    ShortestF32,
    /// Up to 9 decimals, trailing zeros removed, `-0` as `0` (post's times and coordinates);
    /// NaN as a missing value.
    Trimmed9,
}

impl NumFormat {
    /// `v` in this format, with a decimal point; empty where the format writes NaN as missing.
    pub fn format(self, v: f64) -> String {
        match self {
            Self::Fixed(n) => format!("{v:.n$}"),
            Self::Exp(n) => format!("{v:.n$e}"),
            Self::ShortestF32 => {
                if v.is_nan() {
                    String::new()
                } else {
                    format!("{}", v as f32)
                }
            }
            Self::Trimmed9 => {
                if v.is_nan() {
                    return String::new();
                }
                let s = format!("{v:.9}");
                let s = s.trim_end_matches('0').trim_end_matches('.');
                if s == "-0" {
                    "0".into()
                } else {
                    s.to_string()
                }
            }
        }
    }
}

/// A column of a CSV file: its name with the unit (`time [s]`, `x [m]`) and the format of its
/// numbers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Column {
    /// Header text, the unit in brackets.
    pub name: String,
    /// How the column's numbers are written.
    pub format: NumFormat,
}

impl Column {
    /// A column named `name` (unit included) whose numbers are written in `format`.
    pub fn new(name: impl Into<String>, format: NumFormat) -> Self {
        Self {
            name: name.into(),
            format,
        }
    }
}

/// One cell of a row.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Cell<'a> {
    /// A number, written in its column's [`NumFormat`].
    Num(f64),
    /// No value (a gauge without fluid): the style's missing text.
    Missing,
    /// A count or an index.
    Int(u64),
    /// Text, written as is.
    Text(&'a str),
    /// Text formatted before it reached the writer (post's cells): empty is a missing value,
    /// and text that reads as a number with a decimal point gets the style's decimal mark.
    Formatted(&'a str),
}

impl Cell<'_> {
    /// A number where there is a finite one, else [`Cell::Missing`].
    pub fn finite(v: Option<f64>) -> Self {
        match v {
            Some(v) if v.is_finite() => Cell::Num(v),
            _ => Cell::Missing,
        }
    }
}

/// The style a CSV file is written in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CsvFormat {
    /// Field separator: `,`, `;` or tab.
    pub separator: u8,
    /// Numbers with a decimal comma (`3,927`); never with `,` as separator.
    pub decimal_comma: bool,
    /// Text of a cell without a value (empty by default).
    pub missing: String,
}

impl Default for CsvFormat {
    fn default() -> Self {
        Self {
            separator: b',',
            decimal_comma: false,
            missing: String::new(),
        }
    }
}

impl CsvFormat {
    /// A number already formatted with a decimal point, with this style's decimal mark.
    pub fn decimal(&self, formatted: String) -> String {
        if self.decimal_comma {
            formatted.replace('.', ",")
        } else {
            formatted
        }
    }

    /// The header line of `columns`: their names.
    pub fn header(&self, columns: &[Column]) -> String {
        self.line(columns.iter().map(|c| c.name.as_str()))
    }

    /// A header line of names given as text (units included).
    pub fn header_of<S: AsRef<str>>(&self, names: &[S]) -> String {
        self.line(names.iter().map(|s| s.as_ref()))
    }

    /// A row of `columns`: `cells[i]` in `columns[i]`'s format.
    pub fn row(&self, columns: &[Column], cells: &[Cell]) -> String {
        debug_assert_eq!(columns.len(), cells.len(), "a cell per column");
        let text: Vec<String> = columns
            .iter()
            .zip(cells)
            .map(|(col, c)| self.cell(col.format, c))
            .collect();
        self.line(text.iter().map(String::as_str))
    }

    /// A row of text formatted before it reached the writer (each a [`Cell::Formatted`]).
    pub fn formatted_row<S: AsRef<str>>(&self, cells: &[S]) -> String {
        let text: Vec<String> = cells
            .iter()
            .map(|c| self.cell(NumFormat::Trimmed9, &Cell::Formatted(c.as_ref())))
            .collect();
        self.line(text.iter().map(String::as_str))
    }

    /// One cell as written, before quoting.
    fn cell(&self, format: NumFormat, c: &Cell) -> String {
        let s = match *c {
            Cell::Num(v) => self.decimal(format.format(v)),
            Cell::Missing => String::new(),
            Cell::Int(i) => i.to_string(),
            Cell::Text(t) => return t.to_string(),
            Cell::Formatted(t) => {
                if self.decimal_comma && t.contains('.') && t.parse::<f64>().is_ok() {
                    t.replace('.', ",")
                } else {
                    t.to_string()
                }
            }
        };
        if s.is_empty() {
            self.missing.clone()
        } else {
            s
        }
    }

    /// Cells joined by the separator, each quoted where it must be, and a line break.
    fn line<'s>(&self, cells: impl Iterator<Item = &'s str>) -> String {
        let sep = self.separator as char;
        let mut out = String::new();
        for (n, c) in cells.enumerate() {
            if n > 0 {
                out.push(sep);
            }
            if c.contains([sep, '"', '\n', '\r']) {
                out.push('"');
                out.push_str(&c.replace('"', "\"\""));
                out.push('"');
            } else {
                out.push_str(c);
            }
        }
        if out.is_empty() {
            // one empty cell (or none): `""`, which no reader takes for a blank line
            out.push_str("\"\"");
        }
        out.push('\n');
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn styles_and_their_checks() {
        let d = CsvSettings::default();
        assert!(d.is_default());
        assert_eq!(d.format().decimal("3.927".into()), "3.927");
        let de = CsvSettings {
            separator: ";".into(),
            decimal_comma: true,
        };
        assert_eq!(de.format().decimal("3.927".into()), "3,927");
        let cols = [
            Column::new("time [s]", NumFormat::Fixed(6)),
            Column::new("u [m/s]", NumFormat::Fixed(6)),
        ];
        assert_eq!(de.format().header(&cols), "time [s];u [m/s]\n");
        assert_eq!(de.delimiter(), b';');
        let p = Path::new("c.yaml");
        let text = "run:\n  csv: {separator: ',', decimal_comma: true}\n";
        let bad = CsvSettings {
            separator: ",".into(),
            decimal_comma: true,
        };
        let e = bad.validate(p, text, "run.csv").unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.line),
            ("run.csv.decimal_comma", Some(2))
        );
        let e = CsvSettings {
            separator: "|".into(),
            decimal_comma: false,
        }
        .validate(p, text, "run.csv")
        .unwrap_err();
        assert!(e.message.contains("`|` is not a separator"), "{e}");
        assert_eq!(
            CsvSettings {
                separator: "tab".into(),
                decimal_comma: true
            }
            .format()
            .separator,
            b'\t'
        );
    }

    #[test]
    fn numbers_in_their_columns_formats() {
        let cols = [
            Column::new("time [s]", NumFormat::Fixed(9)),
            Column::new("dt [s]", NumFormat::Exp(6)),
            Column::new("steps", NumFormat::Fixed(0)),
            Column::new("u [m/s]", NumFormat::ShortestF32),
            Column::new("x [m]", NumFormat::Trimmed9),
            Column::new("reason", NumFormat::Fixed(0)),
        ];
        let cells = [
            Cell::Num(0.5),
            Cell::Num(1.25e-5),
            Cell::Int(12),
            Cell::Num(0.1),
            Cell::Num(0.1 + 0.2),
            Cell::Text("a.b"),
        ];
        let f = CsvFormat::default();
        assert_eq!(
            f.row(&cols, &cells),
            "0.500000000,1.250000e-5,12,0.1,0.3,a.b\n"
        );
        let de = CsvFormat {
            separator: b';',
            decimal_comma: true,
            missing: "nan".into(),
        };
        assert_eq!(
            de.row(&cols, &cells),
            "0,500000000;1,250000e-5;12;0,1;0,3;a.b\n"
        );
        assert_eq!(NumFormat::Trimmed9.format(-0.0), "0");
        assert_eq!(NumFormat::Trimmed9.format(f64::NAN), "");
        assert_eq!(NumFormat::ShortestF32.format(f64::NAN), "");
        assert_eq!(NumFormat::Fixed(2).format(f64::NAN), "NaN");
        assert_eq!(Cell::finite(Some(f64::INFINITY)), Cell::Missing);
        assert_eq!(Cell::finite(None), Cell::Missing);
        // post's pre-formatted cells: a missing value is the missing text, a number's point a
        // comma, text as it is
        assert_eq!(
            de.formatted_row(&["16.78", "", "p1.5", "-3.5"]),
            "16,78;nan;p1.5;-3,5\n"
        );
    }

    #[test]
    fn cells_are_quoted_as_the_csv_crate_quotes_them() {
        let f = CsvFormat::default();
        assert_eq!(
            f.header_of(&["a,b", "say \"x\"", "two\nlines", "c"]),
            "\"a,b\",\"say \"\"x\"\"\",\"two\nlines\",c\n"
        );
        assert_eq!(f.header_of(&[""]), "\"\"\n");
        assert_eq!(f.header_of(&["", ""]), ",\n");
        let semi = CsvFormat {
            separator: b';',
            ..CsvFormat::default()
        };
        assert_eq!(semi.header_of(&["a,b", "c;d"]), "a,b;\"c;d\"\n");
    }
}
