//! Motion-capture tracks as a learner may use them: a marker's pose per
//! frame, `None` where the tracker lost it, and single-frame outliers (a
//! ghost marker or a swap, a jump of centimetres and back) removed — set to
//! `None`, never replaced by a neighbour's pose, so no learner reads a stale
//! pose for a fresh one.
//!
//! An outlier is recognised by its geometry: a sample lies over
//! [`OUTLIER_JUMP`] from the line between its previous and its next sample
//! (interpolated at its time), and further from it than either neighbour
//! lies from its own neighbours' line; the three samples lie within
//! [`MAX_NEIGHBOUR_GAP`] of each other. Real motion is smooth at 100 Hz:
//! the hand's acceleration moves a sample well under a millimetre from its
//! neighbours' line, so only a jump can.

use nalgebra::Isometry3;
use slhap_sim::demonstration::Demonstration;

/// Smallest jump from both neighbours that makes a sample an outlier (m).
pub const OUTLIER_JUMP: f64 = 0.012;
/// Largest time between a sample and the neighbours it is judged by (s).
pub const MAX_NEIGHBOUR_GAP: f64 = 0.05;

/// The track of tracked frame `index` of `demo`, one entry per recorded
/// frame: `None` where the marker was lost or its sample is an outlier.
pub fn clean_track(demo: &Demonstration, index: usize) -> Vec<Option<Isometry3<f64>>> {
    let raw: Vec<(f64, Option<Isometry3<f64>>)> = demo.frames.iter().map(|f| (f.time, f.poses.get(index).copied().flatten())).collect();
    despike(&raw)
}

/// Removes single-frame outliers from `(time, pose)` samples (see the
/// module docs); missing samples stay missing.
pub fn despike(samples: &[(f64, Option<Isometry3<f64>>)]) -> Vec<Option<Isometry3<f64>>> {
    let present: Vec<usize> = (0..samples.len()).filter(|&i| samples[i].1.is_some()).collect();
    let p = |i: usize| samples[i].1.map(|q| q.translation.vector).unwrap_or_default();
    // Distance of each present sample from its neighbours' line (0 where not judged).
    let deviation: Vec<f64> = (0..present.len())
        .map(|k| {
            if k == 0 || k + 1 == present.len() {
                return 0.0;
            }
            let (a, b, c) = (present[k - 1], present[k], present[k + 1]);
            let (ta, tb, tc) = (samples[a].0, samples[b].0, samples[c].0);
            if tb - ta > MAX_NEIGHBOUR_GAP || tc - tb > MAX_NEIGHBOUR_GAP || tc <= ta {
                return 0.0;
            }
            let line = p(a) + (p(c) - p(a)) * ((tb - ta) / (tc - ta));
            (p(b) - line).norm()
        })
        .collect();
    let mut out: Vec<Option<Isometry3<f64>>> = samples.iter().map(|s| s.1).collect();
    for k in 1..present.len().saturating_sub(1) {
        if deviation[k] > OUTLIER_JUMP && deviation[k] > deviation[k - 1] && deviation[k] > deviation[k + 1] {
            out[present[k]] = None;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Translation3;

    fn at(x: f64) -> Option<Isometry3<f64>> {
        Some(Isometry3::from_parts(Translation3::new(x, 0.0, 0.0), Default::default()))
    }

    #[test]
    fn a_one_frame_jump_goes_and_fast_motion_stays() {
        // 2 cm per frame is fast, consistent motion; sample 5 jumps 5 cm sideways and back.
        let mut s: Vec<(f64, Option<Isometry3<f64>>)> = (0..10).map(|i| (i as f64 * 0.01, at(0.02 * i as f64))).collect();
        s[5].1 = Some(Isometry3::translation(0.10, 0.05, 0.0));
        s[8].1 = None;
        let c = despike(&s);
        assert!(c[5].is_none() && c[8].is_none());
        assert_eq!(c.iter().filter(|p| p.is_some()).count(), 8);
        // A jump next to a long gap is not judged (its neighbour is too far in time).
        let t = vec![(0.0, at(0.0)), (0.01, at(0.05)), (0.2, at(0.0))];
        assert!(despike(&t)[1].is_some());
    }
}
