//! Property test: the probes-file parser and its validation reject mangled input with an
//! error, never a panic (bounded case counts, so it runs in CI in seconds).

use post::probes::{validate, LinesFile, Source};
use proptest::prelude::*;
use std::path::Path;

#[path = "../../core/tests/common/mod.rs"]
#[macro_use]
mod common;

const LINES: &str = include_str!("../../../cases/lines.yaml");

fn parse(text: &str) {
    let file = Path::new("fuzz.yaml");
    if let Ok(lf) = flume_core::case::parse_yaml::<LinesFile>(file, text) {
        let _ = validate(&lf, &Source { file, text });
    }
}

parser_survives_mangled_text!(
    probes_parser_survives_line_edits,
    probes_parser_survives_arbitrary_text,
    parse,
    LINES,
    lines: 200,
    cut: 60
);
