//! The three-stage relevance test of seed 002 Algorithm 1: has the feature changed, has it converged, its entropy.
//!
//! For one feature with start values s and end values e over the demonstrations:
//! 1. **Changed?** The threshold is max(bin width, resolution): one bin of the quantiser (the
//!    original code's threshold, "equal at the quantiser's resolution") but never below the
//!    feature's `resolution`, so sensor noise on a feature that did not move is not a change.
//!    `PairedChange` (default): changed if mean_i |e_i − s_i| > threshold. `MeanDifference`
//!    (Algorithm 1 as written): changed if |mean(e) − mean(s)| > threshold. A displacement
//!    feature (start 0 by definition) is changed if its frame's mean travel exceeds the
//!    threshold, under either test.
//! 2. **Converged?** Population std(e) < std(spread reference) (the start values; for a
//!    displacement, the mismatched pairs, see `features`). Algorithm 1: "R += 1 if std(s) ≤
//!    std(e)".
//! 3. **Entropy**: H(e) and H(e|s) of the quantised joint table, each at its best grid origin
//!    (`quantise`).
//!
//! The relevance cost E of the feature is [not changed] + [not converged] + H (or H(e|s)):
//! Algorithm 1's R, one unit per failed test plus the measure for every feature.
//!
//! **Missing values.** A feature is assessed on the n demonstrations that have it (its
//! column's `present`), out of the N given. The plug-in entropy of n samples is biased low,
//! and the fewer the samples the lower: E[Ĥ_n] ≈ H − (m − 1)/(2n ln 2) bits for m occupied
//! bins (Miller 1955). Left alone, a template whose object the tracker lost in some
//! demonstrations would look more consistent than one seen in all of them. With
//! `gap_correction` (default), each grid's entropy is raised by the bias difference
//! (m − 1)/(2 ln 2)·(1/n − 1/N), the estimate of what the plug-in entropy would have been with
//! N samples; for H(e|s) = H(s, e) − H(s) the term is (m_se − m_s)/(2 ln 2)·(1/n − 1/N). Both
//! are 0 when nothing is missing (n = N), so complete data is scored by the seed's formula
//! unchanged. A feature with n < 2 cannot be assessed (`assessable` false; stages 1 and 2
//! need two values) and its templates are not ranked (`ranking`).

use serde::{Deserialize, Serialize};

use crate::relevance::config::{ChangeTest, Measure, RelevanceConfig};
use crate::relevance::entropy::{conditional_entropy, end_entropy};
use crate::relevance::features::FeatureColumn;
use crate::relevance::quantise::shared_range;

/// The outcome of the three stages for one feature.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeatureRelevance {
    /// Feature name.
    pub feature: String,
    /// Stage 1 verdict.
    pub changed: bool,
    /// Stage 2 verdict.
    pub converged: bool,
    /// H(end) in bits (lowest over the quantiser's grids; with the gap correction if n < N).
    pub entropy: f64,
    /// H(end | start) in bits (lowest over the quantiser's grids; with the gap correction if n < N).
    pub conditional_entropy: f64,
    /// The change statistic stage 1 compared with the threshold.
    pub change: f64,
    /// max(bin width, resolution).
    pub change_threshold: f64,
    /// Population std of the end values.
    pub end_std: f64,
    /// Population std of the spread reference.
    pub reference_std: f64,
    /// n: the demonstrations the feature was assessed on (those that have it).
    pub demonstrations: usize,
    /// Whether n ≥ 2, so the stages could be run.
    pub assessable: bool,
    /// Bits the gap correction added to `entropy` (0 when n = N).
    pub entropy_correction: f64,
    /// Bits the gap correction added to `conditional_entropy` (0 when n = N).
    pub conditional_correction: f64,
}

impl FeatureRelevance {
    /// The relevance cost E = [not changed] + [not converged] + measure, in bits.
    pub fn cost(&self, measure: Measure) -> f64 {
        let penalties = f64::from(u8::from(!self.changed)) + f64::from(u8::from(!self.converged));
        penalties
            + match measure {
                Measure::Entropy => self.entropy,
                Measure::Conditional => self.conditional_entropy,
            }
    }
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() { 0.0 } else { v.iter().sum::<f64>() / v.len() as f64 }
}

/// Population standard deviation (numpy's default `ddof = 0`, as the original).
pub fn population_std(v: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let m = mean(v);
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
}

/// Occupied cells of `counts`.
fn occupied(counts: &[usize]) -> usize {
    counts.iter().filter(|&&c| c > 0).count()
}

/// Runs the three stages on one feature column of a table of `total` demonstrations (N).
pub fn assess_feature(column: &FeatureColumn, config: &RelevanceConfig, total: usize) -> FeatureRelevance {
    let q = config.quantiser;
    let n = column.end.len();
    let (lo, hi) = shared_range(&column.start, &column.end);
    let threshold = q.bin_width(lo, hi).max(column.resolution);
    let change = match (&column.travel, config.change_test) {
        (Some(travel), _) => mean(travel),
        (None, ChangeTest::PairedChange) => mean(&column.start.iter().zip(&column.end).map(|(s, e)| (e - s).abs()).collect::<Vec<_>>()),
        (None, ChangeTest::MeanDifference) => (mean(&column.end) - mean(&column.start)).abs(),
    };
    let end_std = population_std(&column.end);
    let reference_std = population_std(&column.spread_reference);
    // (1/n − 1/N)/(2 ln 2): the Miller–Madow bias difference per occupied bin (module docs).
    let per_bin = if config.gap_correction && n >= 1 && n < total {
        (1.0 / n as f64 - 1.0 / total as f64) / (2.0 * std::f64::consts::LN_2)
    } else {
        0.0
    };
    // Each measure at its best grid, the correction taken on that grid; the quantiser always
    // makes at least one grid, so the fold's start value is never returned.
    let mut best = [(f64::INFINITY, 0.0); 2];
    for t in q.tables(&column.start, &column.end) {
        let m_end = occupied(&t.end_marginal());
        let m_joint = occupied(&t.counts);
        let m_start = occupied(&t.start_marginal());
        let candidates = [
            (end_entropy(&t), per_bin * m_end.saturating_sub(1) as f64),
            (conditional_entropy(&t), per_bin * m_joint.saturating_sub(m_start) as f64),
        ];
        for (b, (h, c)) in best.iter_mut().zip(candidates) {
            if h + c < b.0 {
                *b = (h + c, c);
            }
        }
    }
    let [(entropy, entropy_correction), (conditional, conditional_correction)] = best;
    let assessable = n >= 2;
    FeatureRelevance {
        feature: column.name.clone(),
        changed: assessable && change > threshold,
        converged: assessable && end_std < reference_std,
        entropy,
        conditional_entropy: conditional,
        change,
        change_threshold: threshold,
        end_std,
        reference_std,
        demonstrations: n,
        assessable,
        entropy_correction,
        conditional_correction,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::relevance::quantise::Quantiser;

    fn col(start: &[f64], end: &[f64]) -> FeatureColumn {
        FeatureColumn {
            name: "f".into(),
            start: start.to_vec(),
            end: end.to_vec(),
            spread_reference: start.to_vec(),
            travel: None,
            resolution: 0.01,
            present: (0..start.len()).collect(),
        }
    }

    /// Assessed with nothing missing (N = n).
    fn assess(c: &FeatureColumn, cfg: &RelevanceConfig) -> FeatureRelevance {
        assess_feature(c, cfg, c.end.len())
    }

    fn plain() -> RelevanceConfig {
        RelevanceConfig { quantiser: Quantiser { bins: 9, shifts: 1 }, ..RelevanceConfig::default() }
    }

    #[test]
    fn changed_and_converged_feature_costs_its_entropy_only() {
        // Random starts, ends at 5.0: range [0, 9], all ends in bin 5.
        let r = assess(&col(&[0.0, 9.0, 2.0, 7.0], &[5.0, 5.0, 5.0, 5.0]), &plain());
        assert!(r.changed && r.converged);
        assert_eq!(r.entropy, 0.0);
        assert_eq!(r.cost(Measure::Entropy), 0.0);
        assert!((r.change - 3.5).abs() < 1e-12);
        assert!((r.change_threshold - 1.0).abs() < 1e-12);
    }

    #[test]
    fn unchanged_feature_pays_both_penalties() {
        // Never changes: both tests fail, entropy 0 -> cost 2.
        let r = assess(&col(&[0.3; 3], &[0.3; 3]), &plain());
        assert!(!r.changed && !r.converged);
        assert_eq!(r.cost(Measure::Entropy), 2.0);
        assert_eq!(r.cost(Measure::Conditional), 2.0);
        // Moves by less than its resolution: noise, not a change.
        let r = assess(&col(&[0.300, 0.302, 0.299], &[0.301, 0.298, 0.303]), &plain());
        assert!(!r.changed);
        assert!((r.change_threshold - 0.01).abs() < 1e-12);
    }

    #[test]
    fn divergent_feature_pays_the_convergence_penalty() {
        // Starts together at 1, ends spread over [0, 9]: changed, not converged.
        let r = assess(&col(&[1.0, 1.0, 1.0], &[0.0, 4.5, 9.0]), &plain());
        assert!(r.changed && !r.converged);
        let h = 3f64.log2();
        assert!((r.entropy - h).abs() < 1e-12);
        assert!((r.cost(Measure::Entropy) - (1.0 + h)).abs() < 1e-12);
        // All starts in one bin: knowing the start tells nothing, H(e|s) = H(e).
        assert!((r.conditional_entropy - h).abs() < 1e-12);
    }

    #[test]
    fn mean_difference_misses_a_goal_inside_the_start_range_paired_change_does_not() {
        // Starts symmetric about the goal 5: the means agree, every demonstration moved 4.
        let c = col(&[1.0, 9.0], &[5.0, 5.0]);
        let report = RelevanceConfig { change_test: ChangeTest::MeanDifference, ..plain() };
        assert!(!assess(&c, &report).changed);
        assert!(assess(&c, &plain()).changed);
    }

    #[test]
    fn fitted_grid_origin_keeps_a_cluster_on_a_bin_edge_together() {
        // Range [0, 9]; ends 4.99 and 5.01 straddle the edge at 5 of the plain grid.
        let c = col(&[0.0, 9.0], &[4.99, 5.01]);
        let one = assess(&c, &plain());
        assert!((one.entropy - 1.0).abs() < 1e-12);
        let shifted = RelevanceConfig { quantiser: Quantiser { bins: 9, shifts: 4 }, ..plain() };
        // Grid offsets 0, 1/4, 1/2, 3/4 of a bin: only the unshifted grid cuts the pair.
        assert_eq!(assess(&c, &shifted).entropy, 0.0);
        // Spread ends stay spread on every grid: 0, 3 and 6 are 3 bins apart.
        let spread = col(&[0.0, 9.0, 4.0], &[0.0, 3.0, 6.0]);
        let r = assess(&spread, &shifted);
        assert!((r.entropy - 3f64.log2()).abs() < 1e-12);
        // H(e|s): starts 0 and 9 fall in different bins on every grid, so each end is determined.
        assert_eq!(assess(&c, &shifted).conditional_entropy, 0.0);
    }

    #[test]
    fn a_feature_seen_in_fewer_demonstrations_gets_the_miller_madow_difference() {
        // 2 of N = 3 demonstrations have the feature; their ends are bins apart.
        let mut c = col(&[0.0, 9.0], &[1.0, 8.0]);
        c.present = vec![0, 2];
        let r = assess_feature(&c, &plain(), 3);
        let add = (1.0 / 2.0 - 1.0 / 3.0) / (2.0 * std::f64::consts::LN_2);
        assert_eq!(r.demonstrations, 2);
        assert!(r.assessable);
        assert!((r.entropy_correction - add).abs() < 1e-12);
        assert!((r.entropy - (1.0 + add)).abs() < 1e-12);
        // Each start bin has its own end bin: m_se − m_s = 0, no conditional correction.
        assert_eq!(r.conditional_correction, 0.0);
        // Converged ends (one bin) need no correction; complete data none either.
        let mut tight = col(&[0.0, 9.0], &[5.0, 5.0]);
        tight.present = vec![0, 2];
        assert_eq!(assess_feature(&tight, &plain(), 3).entropy, 0.0);
        assert_eq!(assess(&c, &plain()).entropy, 1.0);
        // Switched off, the plug-in entropy of the two values.
        let off = RelevanceConfig { gap_correction: false, ..plain() };
        assert_eq!(assess_feature(&c, &off, 3).entropy, 1.0);
        // One value: not assessable, and neither changed nor converged.
        let mut one = col(&[0.0], &[5.0]);
        one.present = vec![1];
        let r = assess_feature(&one, &plain(), 3);
        assert!(!r.assessable && !r.changed && !r.converged);
    }
}
