//! How the solver writes its CSV files (`gauges/*.csv`, `run_log.csv`, `removed.csv`): the
//! case file's `run.csv` section, `{separator: ",", decimal_comma: false}` by default. A
//! German-locale spreadsheet wants `;` and a decimal comma (`3,927`), as DualSPHysics writes.

use crate::error::CaseError;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The CSV style of the solver's files.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CsvSettings {
    /// Field separator: `,` (default), `;` or `tab`.
    #[serde(default = "d_separator")]
    pub separator: String,
    /// Numbers with a decimal comma (needs `;` or `tab` as the separator).
    #[serde(default)]
    pub decimal_comma: bool,
}

fn d_separator() -> String {
    ",".into()
}

impl Default for CsvSettings {
    fn default() -> Self {
        Self {
            separator: d_separator(),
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

    /// The separator as text.
    pub fn sep(&self) -> &'static str {
        match self.delimiter() {
            b';' => ";",
            b'\t' => "\t",
            _ => ",",
        }
    }

    /// A number already formatted with a decimal point, in this style.
    pub fn number(&self, formatted: String) -> String {
        if self.decimal_comma {
            formatted.replace('.', ",")
        } else {
            formatted
        }
    }

    /// A header written with `,` between its cells, in this style.
    pub fn header(&self, comma_separated: &str) -> String {
        comma_separated.replace(',', self.sep())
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn styles_and_their_checks() {
        let d = CsvSettings::default();
        assert!(d.is_default());
        assert_eq!(d.number("3.927".into()), "3.927");
        let de = CsvSettings {
            separator: ";".into(),
            decimal_comma: true,
        };
        assert_eq!(de.number("3.927".into()), "3,927");
        assert_eq!(de.header("time [s],u [m/s]"), "time [s];u [m/s]");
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
            .sep(),
            "\t"
        );
    }
}
