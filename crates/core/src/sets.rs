//! `--set KEY=VALUE` overrides of a YAML input file, the same for gencase's case file and
//! post's probes file: a dotted key (`run.tmax`, `crests.0.time`, `report.compare.1.dir`; a
//! number indexes a list, one past its end appends an item) and a YAML value (`10`, `[1, 2]`,
//! `{dir: out/a, label: a}`). [`parse_with`] applies them to the file's YAML tree before it is
//! parsed, so an unknown key or a bad value is the same error as in the file, naming the key.

use crate::error::CaseError;
use serde_norway::Value;
use std::path::Path;

/// One parsed override.
#[derive(Debug, Clone, PartialEq)]
pub struct Set {
    /// As given (`report.time=10`).
    pub text: String,
    /// The dotted key's parts (`["report", "time"]`).
    pub key: Vec<String>,
    /// The value.
    pub value: Value,
}

/// The longest override a message repeats, in characters (a 100 MB value is not echoed).
pub const MAX_SHOWN_CHARS: usize = 80;

/// `s` as a message repeats it: cut to [`MAX_SHOWN_CHARS`] with `…` and its length.
pub fn shown(s: &str) -> String {
    crate::message::elide(s, MAX_SHOWN_CHARS)
}

/// A `--set` that cannot be applied; `set` is the override as given, cut to
/// [`MAX_SHOWN_CHARS`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SetError {
    /// No `=`.
    #[error("--set {set}: expected KEY=VALUE (a dotted key and a YAML value)")]
    NotKeyValue {
        /// The override.
        set: String,
    },
    /// `a..b`, `.a` or `a.`.
    #[error(
        "--set {set}: the key has an empty part (expected a dotted key such as crests.0.time)"
    )]
    EmptyKeyPart {
        /// The override.
        set: String,
    },
    /// The value does not parse as YAML.
    #[error("--set {set}: the value is not YAML: {why}")]
    NotYaml {
        /// The override.
        set: String,
        /// The YAML parser's message.
        why: String,
    },
    /// A list entered by name.
    #[error("--set {set}: `{at}` is a list: index it by number (e.g. `{at}.0`)")]
    ListByName {
        /// The override.
        set: String,
        /// The list's key.
        at: String,
    },
    /// An index past the end of a list (one past appends).
    #[error(
        "--set {set}: `{at}` has {len} item(s): index {index} is beyond its end (at most {len})"
    )]
    BeyondEnd {
        /// The override.
        set: String,
        /// The list's key.
        at: String,
        /// Its items.
        len: usize,
        /// The index asked for.
        index: usize,
    },
    /// A key below a plain value.
    #[error("--set {set}: `{at}` is a value, not a section or a list")]
    NotASection {
        /// The override.
        set: String,
        /// The value's key.
        at: String,
    },
}

/// Parses `KEY=VALUE` (the value as YAML).
pub fn parse(s: &str) -> Result<Set, SetError> {
    let set = shown(s);
    let Some((key, value)) = s.split_once('=') else {
        return Err(SetError::NotKeyValue { set });
    };
    let key: Vec<String> = key
        .trim()
        .split('.')
        .map(|k| k.trim().to_string())
        .collect();
    if key.iter().any(String::is_empty) {
        return Err(SetError::EmptyKeyPart { set });
    }
    let value: Value = if value.trim().is_empty() {
        Value::Null
    } else {
        serde_norway::from_str(value).map_err(|e| SetError::NotYaml {
            set: set.clone(),
            why: crate::message::elide_quoted(&e.to_string()),
        })?
    };
    Ok(Set {
        text: s.to_string(),
        key,
        value,
    })
}

/// Applies `set` to the YAML tree `root`: mappings are entered by key (created where
/// missing), lists by index (an index one past the end appends an item).
pub fn apply(root: &mut Value, set: &Set) -> Result<(), SetError> {
    let text = || shown(&set.text);
    let mut node = root;
    for (i, part) in set.key.iter().enumerate() {
        let index = part.parse::<usize>().ok();
        if node.is_null() {
            *node = match index {
                Some(_) => Value::Sequence(Vec::new()),
                None => Value::Mapping(Default::default()),
            };
        }
        let here = || shown(&set.key[..i].join("."));
        node = match node {
            Value::Mapping(map) => map
                .entry(Value::String(part.clone()))
                .or_insert(Value::Null),
            Value::Sequence(list) => {
                let Some(k) = index else {
                    return Err(SetError::ListByName {
                        set: text(),
                        at: here(),
                    });
                };
                if k > list.len() {
                    return Err(SetError::BeyondEnd {
                        set: text(),
                        at: here(),
                        len: list.len(),
                        index: k,
                    });
                }
                if k == list.len() {
                    list.push(Value::Null);
                }
                &mut list[k]
            }
            _ => {
                return Err(SetError::NotASection {
                    set: text(),
                    at: here(),
                })
            }
        };
    }
    *node = set.value.clone();
    Ok(())
}

/// A field path as the error messages write it (`crests[0].time`) in dotted form
/// (`crests.0.time`).
fn dotted(field: &str) -> String {
    field.replace('[', ".").replace(']', "")
}

/// The override that set `field` (or a section holding it, or a value inside it), if any.
pub fn setter<'a>(sets: &'a [Set], field: &str) -> Option<&'a Set> {
    let f: Vec<String> = dotted(field).split('.').map(str::to_string).collect();
    if f.iter().all(String::is_empty) {
        return None;
    }
    // the last override wins, as when they are applied
    sets.iter().rev().find(|s| {
        let n = s.key.len().min(f.len());
        s.key[..n] == f[..n]
    })
}

/// An error about `field` rewritten for the override that set it: no line (the value is not
/// the file's), the message naming the override.
pub fn blame(mut e: CaseError, sets: &[Set]) -> CaseError {
    if e.message.contains("(from --set ") {
        return e;
    }
    if let Some(s) = setter(sets, &e.field) {
        e.line = None;
        e.column = None;
        e.message = format!("{} (from --set {})", e.message, shown(&s.text));
    }
    e
}

/// Parses the probes file `text` (from `path`) into `T` with the overrides `sets` applied.
/// Errors are the file's own (located, with the nearest valid key for a typo); those caused
/// by an override name it.
pub fn parse_with<T: serde::de::DeserializeOwned>(
    path: &Path,
    text: &str,
    sets: &[String],
) -> Result<T, CaseError> {
    if sets.is_empty() {
        return crate::yaml_input::parse_yaml(path, text);
    }
    let parsed: Vec<Set> = sets
        .iter()
        .map(|s| parse(s).map_err(|e| CaseError::whole_file(path, e.to_string())))
        .collect::<Result<_, _>>()?;
    let mut root: Value = if text.trim().is_empty() {
        Value::Mapping(Default::default())
    } else {
        serde_norway::from_str(text).map_err(|e| CaseError::from_yaml(path, &e))?
    };
    for s in &parsed {
        apply(&mut root, s).map_err(|e| CaseError::whole_file(path, e.to_string()))?;
    }
    // parsed from text (not from the tree), so that errors carry the field's whole path
    let merged = serde_norway::to_string(&root)
        .map_err(|e| CaseError::whole_file(path, format!("--set: {e}")))?;
    crate::yaml_input::parse_yaml::<T>(path, &merged).map_err(|mut err| {
        // the file's own error (the same without the overrides): with its line
        if let Err(own) = crate::yaml_input::parse_yaml::<T>(path, text) {
            if own.field == err.field && own.message == err.message {
                return own;
            }
        }
        if setter(&parsed, &err.field).is_some() {
            return blame(err, &parsed);
        }
        let f = dotted(&err.field);
        let parts: Vec<&str> = f.split('.').collect();
        err.line = crate::locate::key_line(text, &parts);
        err.column = None;
        err
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree(text: &str) -> Value {
        serde_norway::from_str(text).unwrap()
    }

    #[test]
    fn dotted_keys_enter_sections_and_lists() {
        let mut v = tree("report: {time: 16.78}\ncrests:\n  - {time: 1, x_range: [0, 1]}\n");
        for s in [
            "report.time=10",
            "crests.0.time=10",
            "crests.1={time: 2, x_range: [0, 2]}",
            "report.compare.0.dir=out/a",
            "waves.window=[8, 17]",
        ] {
            apply(&mut v, &parse(s).unwrap()).unwrap();
        }
        let want = tree(
            "report: {time: 10, compare: [{dir: out/a}]}\ncrests:\n  - {time: 10, x_range: [0, 1]}\n  - {time: 2, x_range: [0, 2]}\nwaves: {window: [8, 17]}\n",
        );
        assert_eq!(v, want);
    }

    #[test]
    fn bad_overrides_say_what_is_wrong() {
        let e = parse("report.time").unwrap_err();
        assert!(matches!(e, SetError::NotKeyValue { .. }), "{e}");
        assert!(e.to_string().contains("KEY=VALUE"), "{e}");
        let e = parse("report..time=1").unwrap_err().to_string();
        assert!(e.contains("empty part"), "{e}");
        let e = parse("report.time=[1").unwrap_err().to_string();
        assert!(e.contains("not YAML"), "{e}");
        let mut v = tree("report: {time: 1}\ncrests: [{time: 1}]\n");
        let e = apply(&mut v, &parse("crests.3.time=1").unwrap()).unwrap_err();
        assert!(
            matches!(
                &e,
                SetError::BeyondEnd {
                    len: 1,
                    index: 3,
                    ..
                }
            ),
            "{e}"
        );
        let e = e.to_string();
        assert!(
            e.contains("`crests` has 1 item") && e.contains("index 3"),
            "{e}"
        );
        let e = apply(&mut v, &parse("crests.time=1").unwrap())
            .unwrap_err()
            .to_string();
        assert!(e.contains("`crests` is a list"), "{e}");
        let e = apply(&mut v, &parse("report.time.x=1").unwrap())
            .unwrap_err()
            .to_string();
        assert!(e.contains("`report.time` is a value"), "{e}");
    }

    #[test]
    fn the_setter_of_a_field() {
        let sets: Vec<Set> = ["report.time=1", "crests.0={time: 1}", "report=null"]
            .iter()
            .map(|s| parse(s).unwrap())
            .collect();
        assert_eq!(setter(&sets, "report.x_range").unwrap().text, "report=null");
        assert_eq!(
            setter(&sets[..2], "crests[0].time").unwrap().text,
            "crests.0={time: 1}"
        );
        assert_eq!(setter(&sets[..1], "report").unwrap().text, "report.time=1");
        assert!(setter(&sets[..1], "crests[0].time").is_none());
        assert!(setter(&sets, "").is_none());
    }
}
