//! Seeds and the cache key: every inner search is seeded from the study seed and the sizes it
//! searches for (SplitMix64), so that the same sizes always get the same control search, whatever the
//! order of evaluation or the thread count; that makes the cache of repeated designs exact.

use super::*;

/// The cache key of a design: the bits of its three sizes.
pub fn design_key(x: &[f64; 3]) -> [u64; 3] {
    [x[0].to_bits(), x[1].to_bits(), x[2].to_bits()]
}

/// The seed of the inner search of the sizes `x`: derived from the study seed and the sizes
/// themselves, so that the same sizes always get the same control search (what makes the cache
/// exact, and the result independent of the order of evaluation).
pub fn design_seed(seed: u64, x: &[f64; 3]) -> u64 {
    let [a, b, c] = design_key(x);
    derive_seed(derive_seed(derive_seed(seed, a), b), c)
}

/// Marks the evaluations of `batch` whose sizes `history` or an earlier entry of `batch` already
/// holds as cached (no inner evaluations of their own), as [`Study::evaluate_batch`] does; for a
/// driver (Ray) that evaluated them anyway, so that both give the same history.
pub fn mark_cached(history: &[Evaluation], batch: &mut [Evaluation]) {
    let mut seen: std::collections::HashSet<[u64; 3]> = history.iter().map(|e| e.design.key()).collect();
    for e in batch {
        if !seen.insert(e.design.key()) {
            e.cached = true;
            e.inner_evaluations = 0;
        }
    }
}

/// SplitMix64: derives independent seeds for the inner searches.
pub fn derive_seed(seed: u64, index: u64) -> u64 {
    let mut z = seed ^ index.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
