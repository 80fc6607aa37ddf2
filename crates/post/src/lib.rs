//! `post`: MeasureTool-style probes of a run's particle frames into CSV, VTK and plots, and
//! the wave analysis the paper does by hand (docs/physics.md §9).
//!
//! The flow: the probes file ([`probes`]) names the case, the output times and the probe
//! sets; [`sample`] reads the frames and samples every set through
//! `flume_core::interp::Sampler` (the solver's gauges use the same code); [`csv_out`],
//! [`probe_vtk`] and [`plot`] write the results; [`analysis`] finds wave heights, periods,
//! crests and troughs; [`paraview`] writes `open_run.py`; [`report`] writes the
//! paper-reproduction report (with [`checks`] for Constantin's results and [`reflection`]
//! for the two-gauge method, and [`compare`] for other runs on the same plots). [`flume_core::sets`]
//! applies `--set KEY=VALUE` overrides to the probes file. [`run`] does it all.
//!
//! Nothing is written until every frame has been read and sampled, so bad input leaves no
//! output behind; each file is written atomically (temp + rename).

pub mod analysis;
pub mod checks;
pub mod compare;
pub mod csv_out;
pub mod error;
pub mod gauge_files;
pub mod loads;
pub mod loads_out;
pub mod nan_json;
pub mod paraview;
mod pipeline;
pub mod plot;
pub mod probe_vtk;
pub mod probes;
pub mod reflection;
pub mod reflection_irregular;
pub mod report;
pub mod report_json;
pub mod runup;
pub mod sample;
pub mod solver_gauges;
pub mod spectrum;
#[cfg(test)]
pub(crate) mod testutil;

pub use error::PostError;
pub use pipeline::{run, GaugeWaves, Options, Summary};
