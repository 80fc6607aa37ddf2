//! Helpers the solver's unit tests share.

/// Pseudo-random numbers in [0, 1) from a fixed LCG (Knuth's MMIX constants), so that the
/// tests' jittered inputs are reproducible.
pub(crate) fn lcg(seed: &mut u64) -> f64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 53) as f64
}

/// Pushes an `n` x `n` block of fluid particles onto `s`, `dp` apart with the first at
/// (dp/2, dp/2), each with the hydrostatic density below a surface at `n dp` for `p`'s
/// constants.
pub(crate) fn push_hydrostatic_block(
    s: &mut flume_core::particles::ParticleSet,
    p: &crate::step::params::SimParams,
    n: usize,
    dp: f64,
) {
    let depth = n as f64 * dp;
    for j in 0..n {
        for i in 0..n {
            let z = (j as f64 + 0.5) * dp;
            let rho = flume_core::eos::hydrostatic_density(z, depth, p.rho0, p.g, p.b, p.gamma);
            s.push(
                [(i as f64 + 0.5) * dp, z],
                rho as f32,
                flume_core::particles::Kind::Fluid,
            );
        }
    }
}
