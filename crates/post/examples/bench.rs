//! Benchmark of reading frames and probing: `cargo run --profile test -p post --example bench
//! [FRAMES] [PROBES]` prints the wall time per frame for frames the size of the dp 0.01 flume's
//! flat part (250 k fluid particles) and a grid of PROBES points (default 10 000) plus ten
//! elevation gauges, and the time that makes for 400 frames.

#[path = "../src/testutil/synthetic_case.rs"]
mod synthetic_case;

use flume_core::case::BoxSpec;
use flume_core::layout::CaseDir;
use flume_core::vtk::{write_frame, write_series, FrameOptions, SeriesEntry};
use flume_core::{Kind, ParticleSet};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let frames: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(6);
    let probes: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10_000);
    let (dp, depth, cols) = (0.01, 1.4, 1786usize);
    let tmp = tempfile::tempdir().unwrap();
    let dir = CaseDir::new(tmp.path().join("case"));
    std::fs::create_dir_all(dir.frames_dir()).unwrap();
    let domain = BoxSpec {
        min: [-0.1, -0.1],
        max: [cols as f64 * dp + 0.1, 2.0],
    };
    let mut case = synthetic_case::case(dp, depth, domain);
    case.name = "bench".into();
    case.source = "bench.yaml".into();
    let mut entries = Vec::new();
    let mut n = 0;
    let mut counts = case.counts;
    for f in 0..frames {
        let t = f as f64 * 0.05;
        let mut s = ParticleSet::default();
        let mut press = Vec::new();
        for i in 0..cols {
            let x = (i as f64 + 0.5) * dp;
            for j in 0..4 {
                s.push([x, -(j as f64 + 0.5) * dp], 1000.0, Kind::Fixed);
                press.push(0.0);
            }
            let top = depth + 0.1 * (2.35 * x - 4.8 * t).cos();
            let mut z = top - 0.5 * dp;
            while z > 0.25 * dp {
                s.push([x, z], 1000.0, Kind::Fluid);
                let k = s.len() - 1;
                s.vel[k] = [(0.3 * (2.35 * x - 4.8 * t).cos()) as f32, 0.0];
                press.push((9810.0 * (top - z)) as f32);
                z -= dp;
            }
        }
        n = s.len();
        counts.fluid = s.count(Kind::Fluid);
        counts.fixed = s.count(Kind::Fixed);
        counts.total = n;
        write_frame(&dir.frame(f), &s, &press, t, &FrameOptions::default()).unwrap();
        entries.push(SeriesEntry {
            name: CaseDir::frame_name(f),
            time: t,
        });
    }
    write_series(&dir.series(), &entries).unwrap();
    case.counts = counts;
    case.save(&dir.case_file()).unwrap();
    let side = (probes as f64).sqrt().round() as usize;
    let lines = format!(
        "case: case\nplots: false\nparaview: false\nprobes:\n  - {{name: grid, kind: grid, min: [1, 0.05], max: [17, 1.35], counts: [{side}, {side}]}}\n  - {{name: gauges, kind: elevation, x_range: [1, 10], spacing: 1}}\n"
    );
    std::fs::write(tmp.path().join("lines.yaml"), lines).unwrap();
    let opts = post::Options {
        lines: "lines.yaml".into(),
        cwd: tmp.path().to_path_buf(),
        ..Default::default()
    };
    let t0 = Instant::now();
    post::run(&opts).unwrap();
    let dt = t0.elapsed().as_secs_f64();
    let per = dt / frames as f64;
    println!(
        "post bench: {frames} frames of {n} particles, {} probe points + 10 elevation gauges, {} threads: {dt:.2} s, {per:.3} s a frame (CSV and probe VTK included) -> 400 frames in {:.1} min",
        side * side,
        rayon::current_num_threads(),
        per * 400.0 / 60.0
    );
}
