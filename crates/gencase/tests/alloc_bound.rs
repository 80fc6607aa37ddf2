//! gencase never allocates more than its printed estimate: a counting global allocator tracks
//! the peak of the bytes in use while a case is generated and written, and a property test over
//! case files with numbers at the edges (0, negative, NaN, infinities, denormals, 1e300, huge
//! layer counts) checks that each one is refused or generated without panic, within seconds,
//! and within the estimate.

use flume_core::case::{parse_yaml, CaseFile};
use flume_core::layout::CaseDir;
use gencase::{generate_with, write_case, Limits};
use proptest::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The system allocator, counting the bytes in use and their peak.
struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(n: usize) {
    let now = IN_USE.fetch_add(n, Ordering::Relaxed) + n;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, layout: Layout) {
        unsafe { System.dealloc(p, layout) };
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn realloc(&self, p: *mut u8, layout: Layout, new: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, layout, new) };
        if !q.is_null() {
            // counted as the old and the new block at once (a moving realloc holds both)
            grew(new);
            IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
        }
        q
    }
}

#[global_allocator]
static A: Counting = Counting;

/// One measurement at a time: the counters are global.
static LOCK: Mutex<()> = Mutex::new(());

/// The memory the test lets gencase use: the estimate refuses beyond it.
const AVAILABLE: u64 = 256 << 20;

/// The outcome of generating and writing `text`: the peak bytes above the start, the
/// estimate's bytes (when it got that far), the time taken.
struct Outcome {
    peak: usize,
    estimate: Option<f64>,
    /// Refused after filling because the geometry holds no fluid at this dp (the walls were
    /// filled first, at most `MAX_LAYERS` layers of a bounded geometry).
    no_fluid: bool,
    particles: usize,
    took: Duration,
}

fn measure(text: &str) -> Outcome {
    let _guard = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let dir = tempfile::tempdir().unwrap();
    let out = CaseDir::new(dir.path().join("case"));
    let p = Path::new("prop.yaml");
    let start = Instant::now();
    let base = IN_USE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let mut estimate = None;
    let mut particles = 0;
    let mut no_fluid = false;
    if let Ok(case) = parse_yaml::<CaseFile>(p, text) {
        if case.validate(p, text).is_ok() {
            let limits = Limits {
                available: Some(AVAILABLE),
                force: false,
            };
            match generate_with(&case, p, text, limits) {
                Ok(g) => {
                    estimate = Some(g.estimate.bytes);
                    particles = g.resolved.counts.total;
                    write_case(&g, &out).expect("writing a generated case");
                }
                Err(e) => no_fluid = e.message.contains("holds no fluid particle"),
            }
        }
    }
    let peak = PEAK.load(Ordering::Relaxed).saturating_sub(base);
    Outcome {
        peak,
        estimate,
        no_fluid,
        particles,
        took: start.elapsed(),
    }
}

/// A number as YAML writes it.
fn yaml(v: f64) -> String {
    if v.is_nan() {
        ".nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { ".inf" } else { "-.inf" }.into()
    } else if v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Numbers at the edges, and ordinary ones.
fn edgy(ordinary: &'static [f64]) -> impl Strategy<Value = f64> {
    prop_oneof![
        5 => proptest::sample::select(ordinary),
        1 => proptest::sample::select(&[
            0.0, -0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 5e-324, 1e-300,
            1e300, -1e300, f64::MAX, f64::MIN_POSITIVE,
        ][..]),
    ]
}

fn layers() -> impl Strategy<Value = Option<u64>> {
    proptest::option::of(proptest::sample::select(
        &[
            0u64,
            1,
            4,
            7,
            100,
            101,
            4_000_000_000,
            u32::MAX as u64,
            u64::MAX,
        ][..],
    ))
}

fn flume_case(
    dp: f64,
    depth: f64,
    flat: f64,
    slope: f64,
    beach: f64,
    height: f64,
    layers: Option<u64>,
) -> String {
    let layers = layers
        .map(|l| format!("  layers: {l}\n"))
        .unwrap_or_default();
    format!(
        "name: p\ndp: {}\nflume:\n  depth: {}\n  flat_length: {}\n  beach: {{slope: {}, length: {}}}\n  paddle:\n    height: {}\n    wave: {{height: 0.05, period: 1.5}}\n{layers}",
        yaml(dp), yaml(depth), yaml(flat), yaml(slope), yaml(beach), yaml(height)
    )
}

fn box_case(dp: f64, corners: [f64; 4], wall: [f64; 2], layers: Option<u64>) -> String {
    let layers = layers
        .map(|l| format!("      layers: {l}\n"))
        .unwrap_or_default();
    let [x0, z0, x1, z1] = corners.map(yaml);
    let [w, h] = wall.map(yaml);
    format!(
        "name: p\ndp: {}\ngeometry:\n  fluid:\n    - box: {{min: [{x0}, {z0}], max: [{x1}, {z1}]}}\n  walls:\n    - polyline: [[0, {h}], [0, 0], [{w}, 0], [{w}, {h}]]\n{layers}",
        yaml(dp)
    )
}

fn check(text: &str) -> Result<(), TestCaseError> {
    let o = measure(text);
    prop_assert!(
        o.took < Duration::from_secs(30),
        "took {:?} for\n{text}",
        o.took
    );
    if let Some(est) = o.estimate {
        prop_assert!(
            (o.peak as f64) <= est,
            "peak {} bytes above the estimate {est} ({} particles) for\n{text}",
            o.peak,
            o.particles
        );
    } else if o.no_fluid {
        // refused after filling the walls (the fluid is thinner than the lattice at this dp):
        // bounded by the walls, at most MAX_LAYERS layers of the test's few metres
        prop_assert!(
            o.peak < 64 << 20,
            "a no-fluid refusal allocated {} bytes for\n{text}",
            o.peak
        );
    } else {
        // refused: before allocating anything sized by the input
        prop_assert!(
            o.peak < 4 << 20,
            "a refusal allocated {} bytes for\n{text}",
            o.peak
        );
    }
    Ok(())
}

#[test]
fn the_shipped_cases_stay_within_their_estimate() {
    for name in ["flume.yaml", "still_tank.yaml", "dam_break.yaml"] {
        let text = std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../../cases")
                .join(name),
        )
        .unwrap();
        let o = measure(&text);
        let est = o.estimate.expect("the shipped cases generate");
        assert!(o.particles > 1000);
        let per = o.peak as f64 / o.particles as f64;
        assert!(
            (o.peak as f64) <= est,
            "{name}: peak {} bytes ({per:.0} a particle) above the estimate {est}",
            o.peak
        );
        eprintln!(
            "{name}: {} particles, peak {:.0} bytes a particle",
            o.particles, per
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn flume_cases_at_the_edges(
        dp in edgy(&[0.02, 0.05, 0.01, 0.1]),
        depth in edgy(&[0.3, 0.5, 1.0]),
        flat in edgy(&[1.0, 3.0, 6.0]),
        slope in edgy(&[0.05, 0.1, 1.0]),
        beach in edgy(&[0.0, 2.0, 5.0]),
        height in edgy(&[0.8, 1.5, 2.0]),
        layers in layers(),
    ) {
        check(&flume_case(dp, depth, flat, slope, beach, height, layers))?;
    }

    #[test]
    fn box_cases_at_the_edges(
        dp in edgy(&[0.02, 0.01, 0.05]),
        x0 in edgy(&[0.0, 0.1]),
        z0 in edgy(&[0.0, 0.05]),
        x1 in edgy(&[0.5, 1.0, 2.0]),
        z1 in edgy(&[0.3, 0.5]),
        w in edgy(&[1.0, 2.0, 3.0]),
        h in edgy(&[0.8, 1.0]),
        layers in layers(),
    ) {
        check(&box_case(dp, [x0, z0, x1, z1], [w, h], layers))?;
    }
}
