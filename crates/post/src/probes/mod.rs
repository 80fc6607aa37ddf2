//! The probes file (`lines.yaml`): which case, which output times, which probe sets, and what
//! to analyse. Parsed with `deny_unknown_fields` (a typo is an error with the nearest valid key)
//! and validated with errors that name the file, the line and the field.
//!
//! ```yaml
//! case: ../out/flume      # case directory, relative to this file (default: the last gencase wrote)
//! times: {from: 10, to: 17}   # or {list: [16.78]}, {nearest: [16.78]}, {every: 2}; default all
//! interp: {threshold: 0.5, surface_threshold: 0.5, step_dp: 0.25, crossing: first}
//! probes:
//!   - {name: gauges, kind: elevation, x: [1, 2, 3]}
//!   - {name: crest_line, kind: vertical, x: [2.56], spacing: 0.02}
//!   - {name: bed, kind: bed, x_range: [2.56, 3.84], spacing: 0.02}
//!   - {name: section, kind: line, start: [1, 0.5], end: [3, 0.5], count: 21}
//!   - {name: pts, kind: points, points: [[2, 1.0], [4, 1.2]], variables: [u, w, p]}
//!   - {name: field, kind: grid, min: [1, 0.1], max: [4, 1.5], spacing: 0.05}
//! waves: {probes: gauges, window: [end - 7, end]}   # or [10, 17], or `steady` per gauge
//! crests: [{time: end - 0.22, x_range: [0.5, 10.5]}]  # or 16.78, or `end`
//! report: {time: end - 0.22, x_range: [0.5, 10.5], gauges: gauges, reflection_x: 11}
//! runup: {}              # the run-up on the case's beach (or {toe: [8, 0], slope: 0.1, ...})
//! ```
//!
//! Times ([`TimeRef`]) and windows ([`WindowSpec`]) can be relative to the run's end (`end`,
//! `end - 0.22`) or, for windows, `steady` (the part of the run where the wave at each gauge
//! is steady), so one file fits a 17 s run and a 2 s test run; post resolves them once against
//! the run's frames and lists the resolved times in summary.txt.

// `!(b > a)` also rejects NaN, on purpose.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod expand;
mod report_spec;
mod runup_spec;
mod schema;
mod validate;

pub use expand::*;
pub use runup_spec::*;
pub use schema::*;
pub use validate::*;

pub use report_spec::{
    validate_compare, validate_report, CompareSpec, CurrentSpec, PaperSpec, PhaseAverageSpec,
    ReportSpec, WaveSpec,
};

#[cfg(test)]
mod tests;
