//! Helpers the solver's unit tests share.

/// Pseudo-random numbers in [0, 1) from a fixed LCG (Knuth's MMIX constants), so that the
/// tests' jittered inputs are reproducible.
pub(crate) fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}
