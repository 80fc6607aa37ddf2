//! Property tests: the case parser and the VTK reader reject mangled input with an error,
//! never a panic (bounded case counts, so they run in CI in seconds).

use flume_core::case::{parse_yaml, CaseFile};
use flume_core::particles::{Kind, ParticleSet};
use flume_core::vtk::{read_frame, write_frame, FrameOptions};
use proptest::prelude::*;
use std::path::Path;

#[macro_use]
mod common;

const CASE: &str = include_str!("../../../cases/flume.yaml");

fn frame_bytes() -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("f.vtk");
    let mut s = ParticleSet::default();
    for i in 0..20 {
        s.push(
            [i as f64 * 0.02, 0.01],
            1000.0 + i as f32,
            if i % 3 == 0 { Kind::Fixed } else { Kind::Fluid },
        );
    }
    write_frame(&p, &s, &[0.0; 20], 0.5, &FrameOptions::default()).unwrap();
    std::fs::read(p).unwrap()
}

fn parse_case(text: &str) {
    let p = Path::new("fuzz.yaml");
    if let Ok(c) = parse_yaml::<CaseFile>(p, text) {
        let _ = c.validate(p, text);
    }
}

parser_survives_mangled_text!(
    case_parser_survives_line_edits,
    case_parser_survives_arbitrary_text,
    parse_case,
    CASE,
    lines: 30,
    cut: 40
);

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn vtk_reader_survives_corruption(pos in 0usize..4000, byte in any::<u8>(), keep in 0usize..4000) {
        let mut b = frame_bytes();
        let i = pos % b.len();
        b[i] = byte;
        b.truncate(keep.max(1).min(b.len()));
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.vtk");
        std::fs::write(&p, &b).unwrap();
        let _ = read_frame(&p);
    }
}
