//! Property test: the probes file's parser, its validation, its size checks against a case and
//! the expansion of its probe sets, on mangled YAML with numbers at the edges (0, negative,
//! NaN, inf, denormals, 1e300, huge counts) in counts, spacings, ranges, times and step_dp.
//! Each case must return (an error or the sets) without a panic, within seconds, and without
//! one allocation larger than the biggest set post allows: `MAX_POINTS` probe points plus a
//! margin. A counting global allocator records the largest single allocation; the file's tests
//! take `SERIAL` around what they measure, so no other test's allocations are counted and no
//! test resets the counter under another.

#[path = "../src/testutil/synthetic_case.rs"]
mod synthetic_case;

use flume_core::case::BoxSpec;
use flume_core::ResolvedCase;
use post::probes::{self, LinesFile, Probe, Source, MAX_POINTS};
use post::sample::{select_times, FrameRef};
use proptest::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The system allocator, recording the largest single allocation.
struct Counting;

static LARGEST: AtomicUsize = AtomicUsize::new(0);

/// Held by each test while it resets, fills and reads `LARGEST` (the tests run in parallel).
static SERIAL: Mutex<()> = Mutex::new(());

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        LARGEST.fetch_max(layout.size(), Ordering::Relaxed);
        // SAFETY: as above.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LARGEST.fetch_max(new_size, Ordering::Relaxed);
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

/// The largest allocation a probes file may cause: a full set of `MAX_POINTS` probe points
/// (the biggest buffer expansion builds) plus 1 MiB for everything else.
const BOUND: usize = MAX_POINTS * std::mem::size_of::<Probe>() + (1 << 20);

/// A case 12.5 m by 2.5 m, dp 0.02, still water 1.4 m (as the crate's unit tests build it).
fn case() -> ResolvedCase {
    let domain = BoxSpec {
        min: [-0.5, -0.5],
        max: [12.0, 2.0],
    };
    synthetic_case::case(0.02, 1.4, domain)
}

/// Numbers at the edges, as a user might write them in YAML.
const EDGES: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "2",
    "3",
    "40",
    ".nan",
    ".inf",
    "-.inf",
    "5e-324",
    "1e-300",
    "1e-7",
    "0.001",
    "0.05",
    "0.5",
    "1e300",
    "1e12",
    "1000000000000",
    "2000001",
    "4000000000",
    "18446744073709551615",
    "18446744073709551616",
    "1.5",
    "abc",
    "",
];

/// Probes files with edge values in their numeric slots (`{0}`, `{1}`, ...): one section each,
/// so that most of them parse and reach the size checks and the expansion.
const TEMPLATES: &[&str] = &[
    "probes:\n  - {name: l, kind: line, start: [1, 0.5], end: [{0}, 0.5], count: {1}}\n",
    "probes:\n  - {name: l, kind: line, start: [1, {2}], end: [{0}, 0.5], spacing: {1}}\n",
    "probes:\n  - {name: v, kind: vertical, x: [2, {2}], z_range: [{0}, {1}], spacing: {3}}\n",
    "probes:\n  - {name: v, kind: vertical, x: [{2}], z_range: [{0}, {1}], count: {3}}\n",
    "probes:\n  - {name: e, kind: elevation, x_range: [{0}, {1}], spacing: {2}}\n",
    "probes:\n  - {name: e, kind: elevation, x_range: [1, {0}], count: {1}}\n",
    "interp: {step_dp: {0}}\nprobes:\n  - {name: e, kind: elevation, x: [{2}], z_range: [0, {1}]}\n",
    "probes:\n  - {name: b, kind: bed, x_range: [{0}, 3], spacing: {1}, height_h: {2}}\n",
    "probes:\n  - {name: b, kind: bed, x_range: [1, {0}], count: {1}}\n",
    "probes:\n  - {name: g, kind: grid, min: [1, {2}], max: [{3}, 1.5], counts: [{0}, {1}]}\n",
    "probes:\n  - {name: g, kind: grid, min: [{1}, 0.1], max: [4, {2}], spacing: {0}}\n",
    "probes:\n  - {name: p, kind: points, points: [[{0}, {1}]]}\n",
    "times: {list: [{0}, {1}]}\nprobes:\n  - {name: e, kind: elevation, x: [1]}\n",
    "times: {nearest: [{0}]}\nprobes:\n  - {name: e, kind: elevation, x: [1]}\n",
    "times: {from: {0}, to: {1}, every: {2}}\nprobes:\n  - {name: e, kind: elevation, x: [1]}\n",
    "interp: {step_dp: {3}}\ncrests:\n  - {time: {0}, x_range: [0.5, {1}], spacing: {2}}\n",
    "crests:\n  - {time: 1, x_range: [0.5, 10], profile_count: {0}, bed_count: {1}, height_h: {2}}\n",
    "interp: {step_dp: {3}}\nreport: {time: {0}, x_range: [0.5, {1}], spacing: {2}}\n",
    "report: {time: 1, x_range: [0.5, 10], profile_count: {0}, bed_count: {1}, phase_average: {x: {2}, count: {3}}}\n",
];

fn fill(template: &str, values: &[&str]) -> String {
    // a slot left empty is YAML too (`count: `, null)
    let mut t = template.to_string();
    for (i, v) in values.iter().enumerate() {
        t = t.replace(&format!("{{{i}}}"), v);
    }
    t
}

/// Everything post does with a probes file before it reads a frame.
fn exercise(text: &str, case: &ResolvedCase, frames: &[FrameRef]) {
    let file = Path::new("fuzz.yaml");
    let Ok(lf) = flume_core::case::parse_yaml::<LinesFile>(file, text) else {
        return;
    };
    let src = Source { file, text };
    if probes::validate(&lf, &src).is_err() {
        return;
    }
    let _ = select_times(frames, &lf.times, &src);
    if probes::check_sizes(&lf, case, &src).is_err() {
        return;
    }
    for (i, p) in lf.probes.iter().enumerate() {
        if let Ok(set) = probes::expand(p, i, case, &lf.interp, &src) {
            assert!(set.points.len() <= MAX_POINTS);
        }
    }
}

fn edge() -> impl Strategy<Value = &'static str> {
    prop::sample::select(EDGES)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn probes_files_at_the_edges_stay_within_time_and_memory(
        template in prop::sample::select(TEMPLATES),
        values in prop::collection::vec(edge(), 4),
        cut in prop::option::weighted(0.2, (0usize..400, 0usize..20)),
        insert in "[ -~\n]{0,6}",
    ) {
        let case = case();
        let frames: Vec<FrameRef> = (0..21)
            .map(|k| FrameRef { time: k as f64 * 0.5, path: PathBuf::from(format!("part_{k:04}.vtk")) })
            .collect();
        let mut text = fill(template, &values);
        // sometimes mangled: a stretch cut out and a few characters put in its place
        if let Some((at, len)) = cut {
            let at = at % text.len();
            let end = (at + len).min(text.len());
            if text.is_char_boundary(at) && text.is_char_boundary(end) {
                text.replace_range(at..end, &insert);
            }
        }
        let serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
        LARGEST.store(0, Ordering::Relaxed);
        let t0 = Instant::now();
        exercise(&text, &case, &frames);
        let took = t0.elapsed();
        let largest = LARGEST.load(Ordering::Relaxed);
        drop(serial);
        prop_assert!(took < Duration::from_secs(30), "took {took:?} on\n{text}");
        prop_assert!(largest < BOUND, "an allocation of {largest} bytes (bound {BOUND}) on\n{text}");
    }
}

/// The bound is not vacuous: the counter sees allocations, and a set at the cap stays under it.
#[test]
fn the_counter_sees_a_full_set_under_the_bound() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let big: Vec<u8> = Vec::with_capacity(3 << 20);
    assert!(LARGEST.load(Ordering::Relaxed) >= 3 << 20);
    drop(big);
    assert!(MAX_POINTS * std::mem::size_of::<Probe>() < BOUND);
}
