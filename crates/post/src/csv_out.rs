//! CSV files a spreadsheet opens: a header row with units, one file per probe set, rows per
//! output time and columns per point (or the long format: one row per time and point), an
//! empty cell where a probe has no fluid (never a fake 0; `--dry VALUE` writes another text),
//! and a points file giving each probe's coordinates. Every CSV post writes, the report's
//! included, goes through [`write_table`] with one [`CsvStyle`] (separator, decimal comma,
//! dry text, column limit). Every file is written atomically (temp + rename).

pub use crate::probes::parse_separator;

use crate::probes::{ProbeKind, ProbeSet};
use crate::PostError;
use flume_core::csv_style::{CsvFormat, NumFormat};
use flume_core::fsio::write_atomic;
use std::path::Path;

/// A number for a CSV cell: empty for NaN (no fluid), else the shortest text that reads back
/// as the same f32 (values come from f32 particle data).
pub fn fmt_value(v: f64) -> String {
    NumFormat::ShortestF32.format(v)
}

/// A time or coordinate: up to 9 decimals, trailing zeros removed.
pub fn fmt_coord(v: f64) -> String {
    NumFormat::Trimmed9.format(v)
}

/// The most columns a spreadsheet opens (LibreOffice Calc and Excel: 16,384); a wide file that
/// would have more is written in the long format instead.
pub const MAX_COLUMNS: usize = 16_384;

/// How every CSV is written: the field separator, the decimal mark, the text of a cell without
/// a value (a probe without fluid) and the column limit past which a wide probe file is written
/// in the long format.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CsvStyle {
    /// Field separator: `,`, `;` or tab.
    pub separator: u8,
    /// Numbers with a decimal comma (`3,927`), for spreadsheets in locales that read `3.927`
    /// as 3927; never with `,` as separator.
    pub decimal_comma: bool,
    /// Text written for a cell without a value: a point without fluid, or a figure that could
    /// not be computed (default empty; ParaView's CSV reader reads an empty cell as 0, so give
    /// e.g. `nan` there).
    pub dry: String,
    /// Column limit of the wide format ([`MAX_COLUMNS`]).
    pub max_columns: usize,
}

/// A CSV style [`CsvStyle::check`] refuses.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StyleError {
    /// A decimal comma with `,` as the separator.
    #[error("--decimal-comma with `,` as separator would make every number two cells: give --separator ';' or tab")]
    DecimalCommaWithComma,
    /// A dry text (given) holding the separator or a line break.
    #[error("--dry `{0}`: the dry text may not hold the separator or a line break")]
    DryHoldsSeparator(String),
}

impl Default for CsvStyle {
    fn default() -> Self {
        Self {
            separator: b',',
            decimal_comma: false,
            dry: String::new(),
            max_columns: MAX_COLUMNS,
        }
    }
}

impl CsvStyle {
    /// The style for separator `sep` and the rest by default.
    pub fn with_separator(sep: u8) -> Self {
        Self {
            separator: sep,
            ..Self::default()
        }
    }

    /// Checks the combination: a decimal comma with `,` as separator is refused, and a dry
    /// text holding the separator or a line break.
    pub fn check(&self) -> Result<(), StyleError> {
        if self.decimal_comma && self.separator == b',' {
            return Err(StyleError::DecimalCommaWithComma);
        }
        if self.dry.bytes().any(|b| b == self.separator || b == b'\n') {
            return Err(StyleError::DryHoldsSeparator(self.dry.clone()));
        }
        Ok(())
    }

    /// The core writer's style: this separator and decimal mark, the dry text for a cell
    /// without a value.
    pub fn format(&self) -> CsvFormat {
        CsvFormat {
            separator: self.separator,
            decimal_comma: self.decimal_comma,
            missing: self.dry.clone(),
        }
    }

    /// The separator's name for messages (`,`, `;` or `tab`).
    pub fn separator_name(&self) -> String {
        match self.separator {
            b'\t' => "tab".into(),
            b => (b as char).to_string(),
        }
    }
}

/// A number for a message: at most 6 significant digits, trailing zeros removed (`-0.495765`,
/// `1.5e-7`), never the 16 digits of `{}` of an f64.
pub fn fmt_num(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        let s = format!("{v:.5e}");
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        return format!("{m}e{e}");
    }
    let decimals = (5 - mag).max(0) as usize;
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" {
        "0".into()
    } else {
        s
    }
}

/// Writes a table to `path` atomically in `style`, by core's CSV writer: the header as given
/// (names with their units), every data cell already formatted ([`fmt_value`], [`fmt_coord`]):
/// an empty one becomes the dry text, a number gets the decimal comma when asked.
pub fn write_table(
    path: &Path,
    style: &CsvStyle,
    header: &[String],
    rows: &[Vec<String>],
) -> Result<(), PostError> {
    let f = style.format();
    write_atomic(path, |w| {
        w.write_all(f.header_of(header).as_bytes())?;
        for r in rows {
            w.write_all(f.formatted_row(r).as_bytes())?;
        }
        Ok(())
    })
    .map_err(|source| PostError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Where a probe is, as the headers say it (the solver's gauge files alike): `x=1 m` for an
/// elevation gauge, `(x=1 z=0.5) m` for a point.
pub fn at(kind: ProbeKind, x: f64, z: f64) -> String {
    if kind == ProbeKind::Elevation {
        format!("x={} m", fmt_coord(x))
    } else {
        format!("(x={} z={}) m", fmt_coord(x), fmt_coord(z))
    }
}

/// Header of a set's wide CSV: `time [s]`, then `var at WHERE [unit]` per point and variable
/// (`eta at x=1 m [m]`, `u at (x=1 z=0.5) m [m/s]`: the solver's gauge files' style).
pub fn wide_header(set: &ProbeSet) -> Vec<String> {
    let mut h = vec!["time [s]".to_string()];
    for p in &set.points {
        let at = at(set.kind, p.x, p.z);
        for v in &set.vars {
            h.push(format!("{} at {at} [{}]", v.name(), v.unit()));
        }
    }
    h
}

/// Header of a set's long CSV: `time [s], point, x [m], z [m]` (no z for elevation gauges),
/// then one column per variable.
pub fn long_header(set: &ProbeSet) -> Vec<String> {
    let mut h: Vec<String> = vec!["time [s]".into(), "point".into(), "x [m]".into()];
    if set.kind != ProbeKind::Elevation {
        h.push("z [m]".into());
    }
    h.extend(set.vars.iter().map(|v| v.header()));
    h
}

/// Writes one probe set's values (`values[time][point * vars + var]`) to `path`; a wide file
/// whose columns would pass `style.max_columns` is written in the long format, with a note on
/// stderr. Returns whether the file is in the long format.
pub fn write_set(
    path: &Path,
    set: &ProbeSet,
    times: &[f64],
    values: &[Vec<f64>],
    style: &CsvStyle,
    long: bool,
) -> Result<bool, PostError> {
    let nv = set.vars.len();
    let columns = 1 + set.points.len() * nv;
    let long = long
        || {
            let over = columns > style.max_columns;
            if over {
                eprintln!(
                "post: note: {}: {columns} columns in the wide format would pass the {} a spreadsheet opens: written in the long format (one row per time and point)",
                path.display(),
                style.max_columns
            );
            }
            over
        };
    let mut rows = Vec::new();
    if long {
        for (t, vals) in times.iter().zip(values) {
            for (i, p) in set.points.iter().enumerate() {
                let mut r = vec![fmt_coord(*t), i.to_string(), fmt_coord(p.x)];
                if set.kind != ProbeKind::Elevation {
                    r.push(fmt_coord(p.z));
                }
                r.extend(vals[i * nv..(i + 1) * nv].iter().map(|&v| fmt_value(v)));
                rows.push(r);
            }
        }
        write_table(path, style, &long_header(set), &rows)?;
    } else {
        for (t, vals) in times.iter().zip(values) {
            let mut r = vec![fmt_coord(*t)];
            r.extend(vals.iter().map(|&v| fmt_value(v)));
            rows.push(r);
        }
        write_table(path, style, &wide_header(set), &rows)?;
    }
    Ok(long)
}

/// Writes a set's points file: index, label, coordinates (and, for elevation gauges, the
/// vertical range searched).
pub fn write_points(path: &Path, set: &ProbeSet, style: &CsvStyle) -> Result<(), PostError> {
    let elev = set.kind == ProbeKind::Elevation;
    let header: Vec<String> = if elev {
        vec![
            "point".into(),
            "label".into(),
            "x [m]".into(),
            "z_from [m]".into(),
            "z_to [m]".into(),
        ]
    } else {
        vec![
            "point".into(),
            "label".into(),
            "x [m]".into(),
            "z [m]".into(),
        ]
    };
    let rows: Vec<Vec<String>> = set
        .points
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let mut r = vec![
                i.to_string(),
                p.label.clone(),
                fmt_coord(p.x),
                fmt_coord(p.z),
            ];
            if elev {
                r.push(fmt_coord(set.z_top));
            }
            r
        })
        .collect();
    write_table(path, style, &header, &rows)
}

/// A note per set naming its probes without fluid at every output time (`values[set][time]
/// [point * vars + var]`), by their coordinates; their plots' legends mark them too.
pub fn dry_notes(sets: &[ProbeSet], values: &[Vec<Vec<f64>>]) -> Vec<String> {
    let mut out = Vec::new();
    for (set, vals) in sets.iter().zip(values) {
        let nv = set.vars.len();
        let dry: Vec<String> = (0..set.points.len())
            .filter(|&i| {
                !vals.is_empty()
                    && vals
                        .iter()
                        .all(|row| row[i * nv..(i + 1) * nv].iter().all(|v| v.is_nan()))
            })
            .map(|i| at(set.kind, set.points[i].x, set.points[i].z))
            .collect();
        if !dry.is_empty() {
            out.push(format!(
                "set `{}`: {} of {} probes have no fluid at any output time (empty cells, `(dry: no fluid)` in the plots' legends): {}",
                set.name,
                dry.len(),
                set.points.len(),
                dry.join("; ")
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::probes::{Probe, Variable};
    use crate::testutil::read_csv;

    fn set() -> ProbeSet {
        ProbeSet {
            name: "a".into(),
            kind: ProbeKind::Points,
            vars: vec![Variable::U, Variable::Pressure],
            points: vec![
                Probe {
                    label: "p0".into(),
                    x: 1.0,
                    z: 0.5,
                },
                Probe {
                    label: "p1".into(),
                    x: 2.0,
                    z: 3.0,
                },
            ],
            z_top: 0.0,
            note: String::new(),
        }
    }

    #[test]
    fn no_fluid_is_an_empty_cell_not_zero() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        let vals = vec![
            vec![0.25, 1000.5, f64::NAN, f64::NAN],
            vec![0.0, 0.0, f64::NAN, 7.0],
        ];
        let long = write_set(&p, &set(), &[0.1, 0.2], &vals, &CsvStyle::default(), false).unwrap();
        assert!(!long);
        let text = std::fs::read_to_string(&p).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(
            lines[0],
            "time [s],u at (x=1 z=0.5) m [m/s],p at (x=1 z=0.5) m [Pa],u at (x=2 z=3) m [m/s],p at (x=2 z=3) m [Pa]"
        );
        assert_eq!(lines[1], "0.1,0.25,1000.5,,");
        // a true zero stays 0; only NaN (no fluid) is empty
        assert_eq!(lines[2], "0.2,0,0,,7");
        assert_eq!(lines.len(), 3);
    }

    #[test]
    fn headers_name_the_variable_and_the_coordinates_like_the_solver() {
        let mut s = set();
        s.vars = vec![Variable::U, Variable::V, Variable::Pressure];
        let h = wide_header(&s);
        assert_eq!(h[1], "u at (x=1 z=0.5) m [m/s]");
        assert_eq!(h[2], "w at (x=1 z=0.5) m [m/s]");
        assert_eq!(h[3], "p at (x=1 z=0.5) m [Pa]");
        assert!(h.iter().all(|c| !c.contains("p0") && !c.contains("p1")));
        s.kind = ProbeKind::Elevation;
        s.vars = vec![Variable::Elevation];
        s.points[0].x = 2.7;
        // the solver's elevation.csv writes `eta at x=2.7 m [m]`
        assert_eq!(wide_header(&s)[1], "eta at x=2.7 m [m]");
    }

    #[test]
    fn long_format_and_semicolons() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        let vals = vec![vec![0.25, 1000.5, f64::NAN, f64::NAN]];
        let st = CsvStyle::with_separator(b';');
        write_set(&p, &set(), &[16.78], &vals, &st, true).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time [s];point;x [m];z [m];u [m/s];p [Pa]");
        assert_eq!(lines[1], "16.78;0;1;0.5;0.25;1000.5");
        assert_eq!(lines[2], "16.78;1;2;3;;");
    }

    #[test]
    fn tab_decimal_comma_and_dry_value_parse_back() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.csv");
        let vals = vec![vec![0.25, 1000.5, f64::NAN, -3.5]];
        let st = CsvStyle {
            separator: b'\t',
            decimal_comma: true,
            dry: "nan".into(),
            ..CsvStyle::default()
        };
        st.check().unwrap();
        write_set(&p, &set(), &[16.78], &vals, &st, false).unwrap();
        let (h, rows) = read_csv(&p, b'\t');
        assert_eq!(h.len(), 5);
        assert_eq!(h[1], "u at (x=1 z=0.5) m [m/s]");
        assert_eq!(rows, vec![vec!["16,78", "0,25", "1000,5", "nan", "-3,5"]]);
        // the points file too
        let q = dir.path().join("a_points.csv");
        write_points(&q, &set(), &st).unwrap();
        let (h, rows) = read_csv(&q, b'\t');
        assert_eq!(h, vec!["point", "label", "x [m]", "z [m]"]);
        assert_eq!(rows[0], vec!["0", "p0", "1", "0,5"]);
    }

    #[test]
    fn decimal_comma_with_comma_separator_is_refused() {
        let st = CsvStyle {
            decimal_comma: true,
            ..CsvStyle::default()
        };
        let e = st.check().unwrap_err().to_string();
        assert!(
            e.contains("--decimal-comma") && e.contains("--separator"),
            "{e}"
        );
        let st = CsvStyle {
            dry: "a;b".into(),
            ..CsvStyle::with_separator(b';')
        };
        assert!(st.check().is_err());
    }

    #[test]
    fn separators_parse() {
        assert_eq!(parse_separator(",").unwrap(), b',');
        assert_eq!(parse_separator(";").unwrap(), b';');
        assert_eq!(parse_separator("\t").unwrap(), b'\t');
        assert_eq!(parse_separator("\\t").unwrap(), b'\t');
        assert_eq!(parse_separator("tab").unwrap(), b'\t');
        assert!(parse_separator("|")
            .unwrap_err()
            .to_string()
            .contains("`|`"));
    }

    #[test]
    fn a_wide_file_past_the_column_limit_is_written_long() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("g.csv");
        // 8,192 points with two variables: 16,385 columns, one past the limit
        let mut s = set();
        s.points = (0..8192)
            .map(|i| Probe {
                label: format!("p{i}"),
                x: i as f64 * 0.01,
                z: 0.5,
            })
            .collect();
        let vals = vec![vec![1.0; 2 * 8192]];
        let long = write_set(&p, &s, &[0.5], &vals, &CsvStyle::default(), false).unwrap();
        assert!(long);
        let (h, rows) = read_csv(&p, b',');
        assert_eq!(
            h,
            vec!["time [s]", "point", "x [m]", "z [m]", "u [m/s]", "p [Pa]"]
        );
        assert_eq!(rows.len(), 8192);
        // one point fewer fits: wide
        s.points.pop();
        let vals = vec![vec![1.0; 2 * 8191]];
        let long = write_set(&p, &s, &[0.5], &vals, &CsvStyle::default(), false).unwrap();
        assert!(!long);
        let (h, rows) = read_csv(&p, b',');
        assert_eq!(h.len(), 16_383);
        assert_eq!(rows.len(), 1);
    }

    #[test]
    fn one_vocabulary_with_the_old_names_still_read() {
        let v: Vec<Variable> =
            serde_norway::from_str("[u, w, p, eta, density, kernel_sum, v, pressure]").unwrap();
        let names: Vec<&str> = v.iter().map(|x| x.name()).collect();
        assert_eq!(
            names,
            ["u", "w", "p", "eta", "density", "kernel_sum", "w", "p"]
        );
        assert_eq!(Variable::V.header(), "w [m/s]");
        assert_eq!(Variable::Pressure.header(), "p [Pa]");
    }

    #[test]
    fn probes_dry_at_every_time_are_named_by_their_coordinates() {
        let s = set();
        // point 1 (x=2 z=3) dry at both times; point 0 wet once
        let vals = vec![vec![
            vec![f64::NAN, f64::NAN, f64::NAN, f64::NAN],
            vec![0.1, f64::NAN, f64::NAN, f64::NAN],
        ]];
        let n = dry_notes(std::slice::from_ref(&s), &vals);
        assert_eq!(n.len(), 1);
        assert!(
            n[0].contains("set `a`: 1 of 2 probes") && n[0].ends_with("(x=2 z=3) m"),
            "{}",
            n[0]
        );
        let wet = vec![vec![vec![0.1, 1.0, 0.2, 2.0]]];
        assert!(dry_notes(std::slice::from_ref(&s), &wet).is_empty());
    }

    #[test]
    fn core_writes_what_the_csv_crate_wrote() {
        // the cells post's tables can hold: labels with separators, quotes, line breaks, empty
        let rows: Vec<Vec<String>> = vec![
            vec![
                "a,b".into(),
                "say \"x\"".into(),
                "two\nlines".into(),
                "".into(),
            ],
            vec!["c;d".into(), "1.5".into(), "p1.5".into(), "cr\r".into()],
            vec!["".into()],
            vec!["".into(), "".into()],
        ];
        for sep in [b',', b';', b'\t'] {
            let st = CsvStyle::with_separator(sep);
            let f = st.format();
            let mut want = csv::WriterBuilder::new()
                .delimiter(sep)
                .flexible(true)
                .from_writer(Vec::new());
            let mut got = String::new();
            for r in &rows {
                want.write_record(r).unwrap();
                got.push_str(&f.formatted_row(r));
            }
            let want = String::from_utf8(want.into_inner().unwrap()).unwrap();
            assert_eq!(got, want, "separator {}", sep as char);
        }
    }

    #[test]
    fn number_formats() {
        assert_eq!(fmt_coord(0.1 + 0.2), "0.3");
        assert_eq!(fmt_coord(-0.0), "0");
        assert_eq!(fmt_coord(2.56), "2.56");
        assert_eq!(fmt_value(f64::NAN), "");
        assert_eq!(fmt_value(0.4), "0.4");
    }

    #[test]
    fn numbers_in_messages_have_at_most_six_digits() {
        assert_eq!(fmt_num(-0.4957645019878171), "-0.495765");
        assert_eq!(fmt_num(16.78), "16.78");
        assert_eq!(fmt_num(0.1 + 0.2), "0.3");
        assert_eq!(fmt_num(123456.789), "123457");
        assert_eq!(fmt_num(1234567.0), "1.23457e6");
        assert_eq!(fmt_num(1.5e-7), "1.5e-7");
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(28.0), "28");
        assert_eq!(fmt_num(-1e-9 * 0.0), "0");
    }
}
