//! Angles on the circle: wrapping, the signed excess of an angle over an interval (correct on
//! both sides, see facts D.1), clamping onto an arc, and the smallest arc holding a set of angles.

use std::f64::consts::{PI, TAU};

/// Width at or above which an angular interval is the whole circle (the axis is free).
pub const FULL_CIRCLE: f64 = TAU - 1e-12;

/// Wraps an angle into (-pi, pi].
pub fn wrap_pi(a: f64) -> f64 {
    let w = slhap_sim::angle::wrap_angle(a);
    // wrap_angle gives [-pi, pi); map -pi to pi.
    if w <= -PI { w + TAU } else { w }
}

/// Wraps an angle into [0, 2pi).
pub fn wrap_tau(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    // rem_euclid can round up to exactly TAU for tiny negative inputs.
    if w >= TAU { 0.0 } else { w }
}

/// Whether an interval [lo, hi] covers the whole circle.
pub fn is_full(lo: f64, hi: f64) -> bool {
    // NaN widths count as full, so a corrupt bound never restricts anything.
    (hi - lo).partial_cmp(&FULL_CIRCLE) != Some(std::cmp::Ordering::Less)
}

/// Signed excess of angle `a` over the arc [lo, hi] on the circle: 0 inside, positive by how far
/// `a` is past `hi`, negative by how far it is before `lo`, whichever way round is shorter.
pub fn excess(a: f64, lo: f64, hi: f64) -> f64 {
    if is_full(lo, hi) {
        return 0.0;
    }
    let width = hi - lo;
    let delta = wrap_tau(a - lo);
    if delta <= width {
        return 0.0;
    }
    let above = delta - width;
    let below = TAU - delta;
    if above <= below { above } else { -below }
}

/// The angle of the arc [lo, hi] nearest to `a`, written in the arc's own range [lo, hi]
/// (`a` itself, shifted by a multiple of 2pi, when it is inside).
pub fn clamp(a: f64, lo: f64, hi: f64) -> f64 {
    if is_full(lo, hi) {
        return a;
    }
    let width = hi - lo;
    let delta = wrap_tau(a - lo);
    if delta <= width {
        lo + delta
    } else if delta - width <= TAU - delta {
        hi
    } else {
        lo
    }
}

/// `a` shifted by a multiple of 2pi into (centre - pi, centre + pi].
pub fn unwrap_near(a: f64, centre: f64) -> f64 {
    centre + wrap_pi(a - centre)
}

/// The smallest arc [lo, hi] (hi - lo < 2pi, lo in (-pi, pi]) containing all `angles`;
/// `None` for an empty slice. The arc is the complement of the largest gap between neighbours.
pub fn smallest_arc(angles: &[f64]) -> Option<(f64, f64)> {
    let mut w: Vec<f64> = angles.iter().map(|&a| wrap_tau(a)).collect();
    if w.is_empty() {
        return None;
    }
    w.sort_by(f64::total_cmp);
    let n = w.len();
    // The gap that wraps from the last angle round to the first.
    let mut best_gap = w[0] + TAU - w[n - 1];
    let mut start = 0;
    for i in 1..n {
        let gap = w[i] - w[i - 1];
        if gap > best_gap {
            best_gap = gap;
            start = i;
        }
    }
    let lo = wrap_pi(w[start]);
    Some((lo, lo + (TAU - best_gap)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn wrap_ranges() {
        assert!((wrap_pi(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-12);
        assert!((wrap_pi(-0.5) + 0.5).abs() < 1e-15);
        assert!((wrap_tau(-0.5) - (TAU - 0.5)).abs() < 1e-12);
    }

    #[test]
    fn excess_both_directions() {
        // The cases of the bug in facts D.1: below the lower bound must not wrap to the top.
        assert!((excess(0.10, -0.05, 0.05) - 0.05).abs() < 1e-12);
        assert!((excess(-0.10, -0.05, 0.05) + 0.05).abs() < 1e-12);
        assert!((excess(-0.10, 0.0, 0.0) + 0.10).abs() < 1e-12);
        // Across the +-pi seam: bounds [3.0, 3.3] hold -3.0 (= 3.283).
        assert_eq!(excess(-3.0, 3.0, 3.3), 0.0);
        assert!((excess(-2.9, 3.0, 3.3) - (-2.9 + TAU - 3.3)).abs() < 1e-12);
        assert_eq!(excess(123.0, -PI, PI), 0.0);
    }

    #[test]
    fn excess_matches_brute_force() {
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..2000 {
            let lo = rng.random_range(-4.0..4.0);
            let hi = lo + rng.random_range(0.0..6.0);
            let a = rng.random_range(-10.0..10.0);
            // Brute force: shortest circular distance to any point of the arc.
            let mut best = f64::INFINITY;
            for k in 0..=2000 {
                let b = lo + (hi - lo) * k as f64 / 2000.0;
                best = best.min(wrap_pi(a - b).abs());
            }
            assert!((excess(a, lo, hi).abs() - best).abs() < 4e-3, "a {a} lo {lo} hi {hi}");
            let c = clamp(a, lo, hi);
            assert!(c >= lo - 1e-12 && c <= hi + 1e-12);
            assert!((wrap_pi(a - c).abs() - best).abs() < 4e-3);
        }
    }

    #[test]
    fn smallest_arc_across_seam() {
        let (lo, hi) = smallest_arc(&[3.0, -3.0, 3.1]).unwrap();
        assert!((lo - 3.0).abs() < 1e-12);
        assert!((hi - (TAU - 3.0)).abs() < 1e-12);
        let (lo, hi) = smallest_arc(&[0.2]).unwrap();
        assert!((lo - 0.2).abs() < 1e-12 && (hi - 0.2).abs() < 1e-12);
        assert!(smallest_arc(&[]).is_none());
    }
}
