//! How long the solver will take on this case, for gencase's summary: the step count from the
//! initial time step, times the particles, over a throughput measured on this project's
//! benchmark (docs/performance.md), scaled to this machine's cores.

use flume_core::case::BoundaryCondition;
use flume_core::resolve::ResolvedCase;

/// Particle-steps per second of one CPU thread on the benchmark flume (dp 0.02, 69,040
/// particles, DBC, no density diffusion; 2-core development VM, `solver --bench`).
pub const CPU_RATE_ONE_THREAD: f64 = 2.9e6;
/// What each further thread adds, as a fraction of the first (2 threads measured 4.66e6).
pub const CPU_EXTRA_THREAD_EFFICIENCY: f64 = 0.6;
/// mDBC's throughput relative to DBC's (dp 0.04 flume, 1 thread: 2.07e6 against 2.6e6).
pub const MDBC_FACTOR: f64 = 0.8;

/// The estimated wall time on the CPU backend with `threads` threads, in seconds.
pub fn cpu_wall_seconds(rc: &ResolvedCase, threads: usize) -> f64 {
    let n = threads.max(1) as f64;
    let mut rate = CPU_RATE_ONE_THREAD * (1.0 + CPU_EXTRA_THREAD_EFFICIENCY * (n - 1.0));
    if rc.constants.boundary == BoundaryCondition::Mdbc {
        rate *= MDBC_FACTOR;
    }
    rc.derived.steps_estimate as f64 * rc.counts.total as f64 / rate
}

/// The summary's line on the run time per backend.
pub fn summary_line(rc: &ResolvedCase, threads: usize) -> String {
    format!(
        "run time: about {} on the CPU backend ({threads} thread{}, at the benchmark's throughput); the GPU backend has no figure measured on a real GPU yet (docs/performance.md)",
        flume_core::message::human_duration(cpu_wall_seconds(rc, threads)),
        if threads == 1 { "" } else { "s" }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_benchmark_flume_takes_what_it_took() {
        let text = include_str!("../../../cases/flume.yaml");
        let p = std::path::Path::new("flume.yaml");
        let case: flume_core::CaseFile = flume_core::case::parse_yaml(p, text).unwrap();
        case.validate(p, text).unwrap();
        let g = crate::generate(&case, p, text).unwrap();
        // measured (docs/results/README.md): 188,824 steps to 17 s took 6,883 s on one busy thread and the
        // idle 2-thread benchmark makes it about 47 min; the estimate steps from dt_initial
        let two = cpu_wall_seconds(&g.resolved, 2);
        assert!(two > 0.5 * 2820.0 && two < 2.0 * 2820.0, "{two}");
        assert!(cpu_wall_seconds(&g.resolved, 1) > two);
        let line = summary_line(&g.resolved, 2);
        assert!(
            line.contains("CPU backend (2 threads") && line.contains("GPU"),
            "{line}"
        );
    }
}
