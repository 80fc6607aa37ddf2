//! The GPU backend's errors (in their own module, so that the device helpers, the passes and
//! the backend all name them without importing one another).

/// Errors of the GPU backend.
#[derive(Debug, thiserror::Error)]
pub enum GpuError {
    /// No adapter: no GPU driver, or none of the backends tried works here.
    #[error("no GPU adapter found (tried {tried}): {detail}; run with --device cpu instead")]
    NoAdapter {
        /// The backends tried.
        tried: &'static str,
        /// wgpu's reason.
        detail: String,
    },
    /// The adapter would not open a device.
    #[error("cannot open a device on {adapter}: {detail}; run with --device cpu instead")]
    Device {
        /// The adapter, described.
        adapter: String,
        /// wgpu's reason.
        detail: String,
    },
    /// The particles cannot be stepped (as on the CPU).
    #[error(transparent)]
    Input(#[from] crate::step::input::InputError),
    /// `--device auto` found only a CPU implementation of the GPU API.
    #[error("the only adapter, {0}, is a CPU implementation")]
    OnlyCpuAdapter(String),
    /// A GPU benchmark on a CPU implementation, not asked for.
    #[error("refusing to report a GPU benchmark figure on {0}: it is a CPU implementation; ask explicitly to measure it anyway (the figure is then not a GPU figure)")]
    CpuBenchmark(String),
    /// A particle id needs more than the 30 bits the GPU tags hold.
    #[error("particle id {id} is too large for the GPU backend (at most 2^30 - 1)")]
    IdTooLarge {
        /// The id.
        id: u32,
    },
    /// A buffer exceeds what the adapter allows in one binding.
    #[error("{what} needs {bytes} bytes, more than this adapter allows in one buffer binding ({limit} bytes); use a coarser dp or --device cpu")]
    TooLarge {
        /// Which buffer.
        what: &'static str,
        /// Its size.
        bytes: u64,
        /// The adapter's limit.
        limit: u64,
    },
    /// Creating the device's resources failed (out of memory, or a validation error).
    #[error("creating GPU resources failed: {0}")]
    Resources(String),
    /// The device was lost or a read-back failed.
    #[error("the GPU device was lost or a read-back failed: {0}")]
    Lost(String),
}
