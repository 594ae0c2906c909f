//! Derived seeds: every run, rollout and random stream gets a seed that is a
//! pure function of its parent's seed and its index, so that no result
//! depends on which thread ran what.

/// SplitMix64's increment (2⁶⁴ divided by the golden ratio), odd.
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;
/// A second odd constant, so that the seed and the index do not cancel.
const INDEX_MULTIPLIER: u64 = 0xD1B5_4A32_D192_ED03;

/// The seed of stream `index` below a parent seeded with `seed` (rollout
/// `index` of a projection, say): the SplitMix64 finaliser of
/// `seed · γ + (index + 1) · c`, so that neighbouring indices and
/// neighbouring seeds give unrelated streams.
///
/// A pure function: rollout `i` gets the same seed on any number of threads,
/// in any batch.
///
/// ```
/// use prospect_plan_core::derive_seed;
/// assert_eq!(derive_seed(7, 3), derive_seed(7, 3));
/// assert_ne!(derive_seed(7, 3), derive_seed(7, 4));
/// assert_ne!(derive_seed(7, 3), derive_seed(8, 3));
/// // Seed 0, index 0 is not a fixed point.
/// assert_ne!(derive_seed(0, 0), 0);
/// ```
pub fn derive_seed(seed: u64, index: u64) -> u64 {
    let mixed = seed
        .wrapping_mul(GAMMA)
        .wrapping_add(index.wrapping_add(1).wrapping_mul(INDEX_MULTIPLIER));
    finalise(mixed)
}

/// SplitMix64's output function (Stafford's "Mix13"): a bijection of `u64`
/// that spreads every input bit over the output.
fn finalise(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}
