//! The Wilson score interval of a success rate (Wilson 1927), written out here: it is four
//! lines, and none of the stack's statistics crates (statrs) has it.

use serde::Serialize;

/// z of a two-sided 95 % interval.
pub const Z95: f64 = 1.959_963_984_540_054;

/// A 95 % Wilson score interval of `successes` out of `trials` (both bounds 0 for no trials).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Wilson {
    /// Lower bound.
    pub low: f64,
    /// Upper bound.
    pub high: f64,
}

impl Wilson {
    /// The interval of `successes` of `trials` at z = 1.96.
    pub fn of(successes: usize, trials: usize) -> Self {
        if trials == 0 {
            return Self { low: 0.0, high: 0.0 };
        }
        let (n, p, z2) = (trials as f64, successes as f64 / trials as f64, Z95 * Z95);
        let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
        let half = Z95 / (1.0 + z2 / n) * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
        Self { low: (centre - half).max(0.0), high: (centre + half).min(1.0) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_published_values() {
        // Newcombe (1998), Table I: 81/263 gives 0.2553–0.3662; 15/148 gives 0.0624–0.1605.
        let w = Wilson::of(81, 263);
        assert!((w.low - 0.2553).abs() < 5e-4 && (w.high - 0.3662).abs() < 5e-4, "{w:?}");
        let w = Wilson::of(15, 148);
        assert!((w.low - 0.0624).abs() < 5e-4 && (w.high - 0.1605).abs() < 5e-4, "{w:?}");
        // All successes: the upper bound is 1 and the lower one below it; 50 of 50 gives 0.929.
        let w = Wilson::of(50, 50);
        assert!((w.low - 0.9287).abs() < 5e-4 && w.high == 1.0, "{w:?}");
        assert_eq!(Wilson::of(0, 0), Wilson { low: 0.0, high: 0.0 });
    }
}
