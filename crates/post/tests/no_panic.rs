//! Property test: the probes-file parser and its validation reject mangled input with an
//! error, never a panic (bounded case counts, so it runs in CI in seconds).

use post::probes::{validate, LinesFile, Source};
use proptest::prelude::*;
use std::path::Path;

#[path = "../../core/tests/common/mod.rs"]
mod common;
use common::splice_line;

const LINES: &str = include_str!("../../../cases/lines.yaml");

fn parse(text: &str) {
    let file = Path::new("fuzz.yaml");
    if let Ok(lf) = flume_core::case::parse_yaml::<LinesFile>(file, text) {
        let _ = validate(&lf, &Source { file, text });
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn probes_parser_survives_line_edits(line in 0usize..200, cut in 0usize..60, insert in "[ -~]{0,12}") {
        parse(&splice_line(LINES, line, cut, &insert));
    }

    #[test]
    fn probes_parser_survives_arbitrary_text(text in "[ -~\n]{0,300}") {
        parse(&text);
    }
}
