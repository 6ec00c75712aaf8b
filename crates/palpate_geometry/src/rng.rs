//! The seeded random-number generator behind every random choice in palpate.
//!
//! ChaCha8 is used rather than `StdRng` because its output is specified and
//! stable across rand versions: the same seed gives the same table, bit for
//! bit. Independent streams (one per trial, per strategy, per thread) are
//! derived with [`derive_seed`] rather than by sharing one generator, so the
//! result does not depend on thread scheduling.

use rand::SeedableRng;

/// The generator type palpate uses everywhere.
pub type SeededRng = rand_chacha::ChaCha8Rng;

/// A generator seeded from `seed`.
#[must_use]
pub fn seeded_rng(seed: u64) -> SeededRng {
    SeededRng::seed_from_u64(seed)
}

/// A new seed for the independent stream `stream` of `seed` (SplitMix64
/// finaliser over both), so that derived streams do not overlap in practice.
#[must_use]
pub fn derive_seed(seed: u64, stream: u64) -> u64 {
    let mut z = seed
        ^ stream
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngExt;

    #[test]
    fn same_seed_same_stream() {
        let a: Vec<u64> = (0..4)
            .map(|_| 0)
            .scan(seeded_rng(3), |r, _: u64| Some(r.random::<u64>()))
            .collect();
        let b: Vec<u64> = (0..4)
            .map(|_| 0)
            .scan(seeded_rng(3), |r, _: u64| Some(r.random::<u64>()))
            .collect();
        assert_eq!(a, b);
    }

    #[test]
    fn derived_streams_differ() {
        assert_ne!(derive_seed(1, 0), derive_seed(1, 1));
        assert_ne!(derive_seed(1, 0), derive_seed(2, 0));
    }
}
