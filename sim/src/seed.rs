//! Seed derivation: every random stream of slhap is seeded by [`derive`] from the seed the
//! user gave and a label naming the stream, so the same seed gives the same bytes and two
//! streams of one run never share a seed.

/// The seed of the stream `label` of a run seeded `seed`: the SplitMix64 finaliser of
/// `seed ^ label · φ` (φ = 2⁶⁴ / golden ratio). Labels are small integers or ASCII tags
/// (`0x4d4f_5449_4f4e` = "MOTION").
pub fn derive(seed: u64, label: u64) -> u64 {
    let mut z = seed ^ label.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A label from a name (FNV-1a of its bytes), for streams named by a string such as a plan.
pub fn label(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_and_repeat() {
        assert_eq!(derive(7, 1), derive(7, 1));
        assert_ne!(derive(7, 1), derive(7, 2));
        assert_ne!(derive(7, 1), derive(8, 1));
        assert_ne!(label("main1"), label("main2"));
        // SplitMix64's first output for seed 0 is its finaliser of φ.
        assert_eq!(derive(0, 1), 0xE220_A839_7B1D_CDAF);
    }
}
