//! Guards on YAML input files before the parser sees them, and hints for common slips.
//!
//! Case and probes files are a few kilobytes. A file many megabytes long, or nested thousands
//! of levels deep (`[[[[...`), is not one of ours: the YAML parser would take tens of seconds
//! on it before failing, so such input is refused in one linear scan first. A UTF-8 byte order
//! mark (which Windows editors write) is dropped. Parser messages about a tab or a decimal
//! comma get a hint in plain words.

use crate::error::CaseError;
use std::path::Path;

/// The largest input file read, in bytes (case and probes files are a few kB).
pub const MAX_INPUT_BYTES: u64 = 4 << 20;
/// The deepest nesting of maps and lists accepted (the case format needs 5).
pub const MAX_NESTING: usize = 64;

/// `text` without a leading UTF-8 byte order mark.
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// Where the input nests deeper than [`MAX_NESTING`]: the 1-based line, or `None` when it
/// does not. Counts flow brackets (`[`, `{` outside quotes and comments) plus block levels
/// (indentation steps and `- ` list markers), in one pass.
pub fn too_deep(text: &str) -> Option<usize> {
    let mut indents: Vec<usize> = Vec::new();
    let mut flow = 0usize;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start_matches(' ');
        if flow == 0 && !trimmed.is_empty() && !trimmed.starts_with('#') {
            let mut indent = line.len() - trimmed.len();
            while indents.last().is_some_and(|&d| d >= indent) {
                indents.pop();
            }
            indents.push(indent);
            // `- - - x` opens a list per marker on one line
            let mut rest = trimmed;
            while let Some(r) = rest.strip_prefix('-') {
                if !(r.is_empty() || r.starts_with(' ')) {
                    break;
                }
                indent += 2;
                indents.push(indent);
                rest = r.trim_start_matches(' ');
            }
        }
        let mut quote: Option<char> = None;
        let mut prev = ' ';
        for c in line.chars() {
            match quote {
                Some(q) if c == q => quote = None,
                Some(_) => {}
                None => match c {
                    '#' if prev == ' ' || prev == '\t' => break,
                    '"' | '\'' if matches!(prev, ' ' | '[' | '{' | ',' | ':') => quote = Some(c),
                    '[' | '{' => flow += 1,
                    ']' | '}' => flow = flow.saturating_sub(1),
                    _ => {}
                },
            }
            if indents.len() + flow > MAX_NESTING {
                return Some(i + 1);
            }
            prev = c;
        }
        if indents.len() + flow > MAX_NESTING {
            return Some(i + 1);
        }
    }
    None
}

/// A hint for a parser `message` about `line_text` (the line the parser stopped on), if one
/// of the common slips explains it: a tab where YAML wants spaces, a decimal comma.
pub fn hint(message: &str, line_text: Option<&str>) -> Option<String> {
    if line_text.is_some_and(|l| l.contains('\t')) || message.contains("tab") {
        return Some(
            "the line holds a tab: YAML indents with spaces only, replace the tab by spaces".into(),
        );
    }
    // serde: invalid type: string "0,02", expected f64
    if let Some(rest) = message.split("invalid type: string \"").nth(1) {
        let value = rest.split('"').next().unwrap_or("");
        let digits = |s: &str| !s.is_empty() && s.chars().all(|c| c.is_ascii_digit());
        let v = value.trim().trim_start_matches(['-', '+']);
        if let Some((a, b)) = v.split_once(',') {
            if digits(a) && digits(b) {
                return Some(format!(
                    "`{}` has a decimal comma: write numbers with a decimal point, `{}`",
                    value.trim(),
                    value.trim().replace(',', ".")
                ));
            }
        }
    }
    None
}

/// Reads a YAML file into `T`, with located errors. Files larger than
/// [`MAX_INPUT_BYTES`](crate::yaml_input::MAX_INPUT_BYTES) are refused before they are read;
/// a byte order mark is dropped (the returned text is without it, so lines match).
pub fn read_yaml<T: serde::de::DeserializeOwned>(path: &Path) -> Result<(T, String), CaseError> {
    use crate::yaml_input::MAX_INPUT_BYTES;
    use std::io::Read;
    let cannot =
        |e: std::io::Error| CaseError::whole_file(path, format!("cannot read the file: {e}"));
    let file = std::fs::File::open(path).map_err(cannot)?;
    if file.metadata().map_err(cannot)?.is_dir() {
        return Err(CaseError::whole_file(
            path,
            "is a directory, not a YAML file",
        ));
    }
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(CaseError::whole_file(
            path,
            format!(
                "the file is larger than {} MB: not a case or probes file",
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        CaseError::whole_file(
            path,
            format!(
                "the file is not UTF-8 text (byte {} is not valid): save it as UTF-8",
                e.utf8_error().valid_up_to() + 1
            ),
        )
    })?;
    let text = crate::yaml_input::strip_bom(&text).to_string();
    let value = parse_yaml(path, &text)?;
    Ok((value, text))
}

/// Parses YAML `text` (from `path`, for messages) into `T`, with located errors. Refuses input
/// nested deeper than [`MAX_NESTING`](crate::yaml_input::MAX_NESTING) before parsing; adds a
/// hint to a parser message about a tab or a decimal comma; long quoted values are elided.
pub fn parse_yaml<T: serde::de::DeserializeOwned>(path: &Path, text: &str) -> Result<T, CaseError> {
    use crate::yaml_input::{hint, strip_bom, too_deep, MAX_NESTING};
    let text = strip_bom(text);
    if text.trim().is_empty() {
        return Err(CaseError::whole_file(path, "the file is empty"));
    }
    if let Some(line) = too_deep(text) {
        return Err(CaseError {
            line: Some(line),
            ..CaseError::whole_file(
                path,
                format!("nested more than {MAX_NESTING} levels deep: not a case or probes file"),
            )
        });
    }
    serde_norway::from_str(text).map_err(|e| {
        let mut err = CaseError::from_yaml(path, &e);
        let line_text = err.line.and_then(|l| text.lines().nth(l.saturating_sub(1)));
        if let Some(h) = hint(&err.message, line_text) {
            err.message = format!("{} ({h})", err.message);
        }
        err.message = crate::message::elide_quoted(&err.message);
        err
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_is_measured_in_one_pass() {
        assert_eq!(too_deep("a: 1\nb:\n  c: [1, {d: 2}]\n"), None);
        let deep = format!("x: {}{}", "[".repeat(100_000), "]".repeat(100_000));
        let t = std::time::Instant::now();
        assert_eq!(too_deep(&deep), Some(1));
        assert!(t.elapsed().as_secs_f64() < 5.0);
        // block nesting by indentation, and list markers on one line
        let mut block = String::new();
        for i in 0..70 {
            block += &format!("{}k{i}:\n", " ".repeat(i));
        }
        assert_eq!(too_deep(&block), Some(MAX_NESTING + 1));
        let dashes = format!("{}x\n", "- ".repeat(70));
        assert_eq!(too_deep(&dashes), Some(1));
        // brackets in quotes and comments do not count
        let quoted = format!("a: \"{}\" # {}\n", "[".repeat(100), "{".repeat(100));
        assert_eq!(too_deep(&quoted), None);
        // the shipped cases pass
        for case in [
            include_str!("../../../cases/flume.yaml"),
            include_str!("../../../cases/lines.yaml"),
            include_str!("../../../cases/dam_break.yaml"),
            include_str!("../../../cases/still_tank.yaml"),
        ] {
            assert_eq!(too_deep(case), None);
        }
    }

    #[test]
    fn hints_for_tabs_and_decimal_commas() {
        let h = hint(
            "invalid type: string \"0,02\", expected f64",
            Some("dp: 0,02"),
        )
        .unwrap();
        assert!(h.contains("decimal comma") && h.contains("`0.02`"), "{h}");
        let h = hint(
            "found character that cannot start any token",
            Some("\tdp: 1"),
        )
        .unwrap();
        assert!(h.contains("tab"), "{h}");
        assert_eq!(
            hint("invalid type: string \"fine\", expected f64", None),
            None
        );
        assert_eq!(
            hint("invalid type: string \"1,2,3\", expected f64", None),
            None
        );
        assert_eq!(strip_bom("\u{feff}dp: 1"), "dp: 1");
    }
}

#[cfg(test)]
mod through_the_parser {
    use crate::case::{parse_yaml, CaseFile};
    use std::path::Path;

    const FLUME: &str = include_str!("../../../cases/flume.yaml");

    fn err(text: &str) -> crate::case::CaseError {
        parse_yaml::<CaseFile>(Path::new("c.yaml"), text).expect_err("must be refused")
    }

    #[test]
    fn a_bom_is_not_a_missing_field() {
        let with_bom = format!("\u{feff}{FLUME}");
        let a: CaseFile = parse_yaml(Path::new("c.yaml"), &with_bom).unwrap();
        let b: CaseFile = parse_yaml(Path::new("c.yaml"), FLUME).unwrap();
        assert_eq!(a, b);
    }

    #[test]
    fn slips_get_plain_hints_and_deep_nesting_is_refused_at_once() {
        let e = err(&FLUME.replace("dp: 0.02", "dp: 0,02"));
        assert_eq!(e.line, Some(5), "{e}");
        assert!(
            e.to_string()
                .contains("write numbers with a decimal point, `0.02`"),
            "{e}"
        );
        let e = err(&FLUME.replace("  depth: 1.4", "\tdepth: 1.4"));
        assert!(e.to_string().contains("replace the tab by spaces"), "{e}");
        let deep = format!("name: {}{}\n", "[".repeat(100_000), "]".repeat(100_000));
        let t = std::time::Instant::now();
        let e = err(&deep);
        assert!(t.elapsed().as_secs_f64() < 5.0);
        assert!(e.to_string().contains("nested more than 64 levels"), "{e}");
        // a huge value is not echoed back whole
        let long = FLUME.replace("dp: 0.02", &format!("dp: {}", "7".repeat(1_000_000) + "x"));
        let e = err(&long).to_string();
        assert!(e.len() < 700, "{} characters", e.len());
    }

    /// Aliases that expand to 10^9 nodes ("billion laughs") end in an error at once, not in
    /// the memory's exhaustion.
    #[test]
    fn alias_bombs_are_refused_quickly() {
        let mut text = String::from("a: &a [x, x, x, x, x, x, x, x, x, x]\n");
        let names = ["b", "c", "d", "e", "f", "g", "h", "i"];
        let mut prev = "a";
        for n in names {
            text += &format!("{n}: &{n} [*{prev}, *{prev}, *{prev}, *{prev}, *{prev}, *{prev}, *{prev}, *{prev}, *{prev}, *{prev}]\n");
            prev = n;
        }
        text += "name: *i\ndp: 0.02\n";
        let t = std::time::Instant::now();
        let _ = err(&text);
        assert!(t.elapsed().as_secs_f64() < 10.0, "{:?}", t.elapsed());
    }
}
