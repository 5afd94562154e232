//! Seed derivation: every random stream of slhap is seeded by [`derive`] from the seed the
//! user gave and a label naming the stream, so the same seed gives the same bytes and two
//! streams of one run never share a seed.

/// The seed of the stream `label` of a run seeded `seed`: the SplitMix64 finaliser of
/// `seed ^ label · φ` (φ = 2⁶⁴ / golden ratio). Labels are small integers or ASCII tags
/// (`0x4d4f_5449_4f4e` = "MOTION").
pub fn derive(seed: u64, label: u64) -> u64 {
    finalise(seed ^ label.wrapping_mul(GOLDEN))
}

/// 2⁶⁴ / golden ratio, SplitMix64's increment.
pub const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output finaliser: a bijective, well-mixed hash of `z`.
pub fn finalise(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

// The three seeds below predate `derive`; they keep their formulas so that every dataset,
// perturbation and planner seed of earlier measurements stays byte-identical. They live here
// so that all seed arithmetic of slhap is in this one module.

/// The seed of the demonstration of `plan` by the 0-based `user` of a dataset seeded `seed`.
pub fn demonstration(seed: u64, plan: &str, user: usize) -> u64 {
    seed.wrapping_mul(GOLDEN) ^ label(plan) ^ ((user as u64 + 1) << 40)
}

/// The `k`-th (1-based) seed of a sequence of planner calls seeded `seed`.
pub fn sequence(seed: u64, k: u64) -> u64 {
    seed.wrapping_mul(GOLDEN).wrapping_add(k)
}

/// The seed of the perturbation of scene `index` of a run seeded `seed`.
pub fn perturbation(seed: u64, index: usize) -> u64 {
    seed ^ (0x5045_5254 + index as u64).wrapping_mul(0x9E37_79B9)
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
