//! Evaluation over random draws: per demonstration count and measure, how often the expected template wins and mean nDCG@1/@3.
//!
//! For each count n, `draws` subsets of n demonstrations are drawn without replacement from
//! the pool with one `ChaCha8Rng` seeded from `seed` (all subsets drawn first, in count order,
//! so the draws do not depend on threads); each subset is ranked under every measure in
//! parallel and the results collected in draw order.

use std::collections::BTreeMap;

use rand::SeedableRng;
use rand::seq::index::sample;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::relevance::config::{Measure, RelevanceConfig};
use crate::relevance::error::{RelevanceError, Result};
use crate::relevance::features::FeatureTable;
use crate::relevance::knowledge_base::KnowledgeBase;
use crate::relevance::labels::ExperimentLabels;
use crate::relevance::ranking::{Assessment, Ranking, rank};
use crate::relevance::roles::FrameRoles;
use crate::relevance::snapshot::Demonstration;

/// What to evaluate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvaluationSpec {
    /// Demonstration counts (each ≥ 2 and ≤ the pool size), e.g. 2..=12.
    pub counts: Vec<usize>,
    /// Random subsets per count.
    pub draws: usize,
    /// Seed of the subset draws.
    pub seed: u64,
    /// Measures to rank with.
    pub measures: Vec<Measure>,
}

impl Default for EvaluationSpec {
    fn default() -> Self {
        Self { counts: (2..=12).collect(), draws: 50, seed: 0, measures: Measure::ALL.to_vec() }
    }
}

/// How often a template won.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct WinnerCount {
    /// Template name.
    pub template: String,
    /// Draws it won.
    pub draws: usize,
}

/// The result for one experiment, demonstration count and measure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvaluationRow {
    /// Experiment name (from the labels).
    pub experiment: String,
    /// Demonstrations per draw.
    pub demonstrations: usize,
    /// Measure used.
    pub measure: Measure,
    /// Number of draws.
    pub draws: usize,
    /// Draws whose winner is the expected template.
    pub wins: usize,
    /// wins / draws.
    pub win_fraction: f64,
    /// Mean nDCG@1 over the draws.
    pub mean_ndcg_at_1: f64,
    /// Mean nDCG@3 over the draws.
    pub mean_ndcg_at_3: f64,
    /// Winning templates, most frequent first (ties by name).
    pub winners: Vec<WinnerCount>,
    /// Draws in which no template was rankable.
    pub no_winner: usize,
}

/// The most frequent of `winners` and the fraction of `draws` it won.
pub fn top_winner(winners: &[WinnerCount], draws: usize) -> Option<(&str, f64)> {
    winners.first().map(|w| (w.template.as_str(), w.draws as f64 / draws as f64))
}

/// The winners over random draws for one demonstration count and measure, without labels.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WinnerRow {
    /// Demonstrations per draw.
    pub demonstrations: usize,
    /// Measure used.
    pub measure: Measure,
    /// Number of draws.
    pub draws: usize,
    /// Winning templates, most frequent first (ties by name).
    pub winners: Vec<WinnerCount>,
    /// Draws in which no template was rankable (every template had a feature seen in fewer than 2).
    pub no_winner: usize,
}

impl WinnerRow {
    /// The most frequent winner and the fraction of draws it won.
    pub fn top(&self) -> Option<(&str, f64)> {
        top_winner(&self.winners, self.draws)
    }
}

/// Checks a spec against a pool of `pool` demonstrations.
fn check_spec(config: &RelevanceConfig, spec: &EvaluationSpec, pool: usize) -> Result<()> {
    config.validate()?;
    if spec.draws == 0 {
        return Err(RelevanceError::InvalidConfig("draws is 0, expected at least 1".into()));
    }
    if spec.measures.is_empty() {
        return Err(RelevanceError::InvalidConfig("no measures given, expected entropy and/or conditional".into()));
    }
    for &n in &spec.counts {
        if n < 2 {
            return Err(RelevanceError::TooFewDemonstrations { got: n, need: 2 });
        }
        if n > pool {
            return Err(RelevanceError::InvalidConfig(format!("count {n} exceeds the pool of {pool} demonstrations")));
        }
    }
    Ok(())
}

/// Ranks `spec.draws` random subsets of `pool` per count and applies `score` to each ranking.
///
/// Returns, per count in `spec.counts` order, per draw, per measure, `(winner, score)`.
fn draw<T: Send>(
    kb: &KnowledgeBase,
    roles: &FrameRoles,
    pool: &[Demonstration],
    config: &RelevanceConfig,
    spec: &EvaluationSpec,
    score: impl Fn(&Ranking) -> Result<T> + Sync,
) -> Result<Vec<Vec<Vec<(Option<String>, T)>>>> {
    check_spec(config, spec, pool.len())?;
    let mut rng = ChaCha8Rng::seed_from_u64(spec.seed);
    let jobs: Vec<Vec<usize>> =
        spec.counts.iter().flat_map(|&n| (0..spec.draws).map(|_| sample(&mut rng, pool.len(), n).into_vec()).collect::<Vec<_>>()).collect();
    let results: Vec<Result<Vec<(Option<String>, T)>>> = jobs
        .par_iter()
        .map(|idx| {
            let subset: Vec<&Demonstration> = idx.iter().map(|&i| &pool[i]).collect();
            let table = FeatureTable::compute_refs(kb, roles, &subset)?;
            let assessment = Assessment::new(kb, &table, config)?;
            spec.measures
                .iter()
                .map(|&m| {
                    let r = rank(kb, &assessment, config, m)?;
                    Ok((r.winner().map(|w| w.template.clone()), score(&r)?))
                })
                .collect()
        })
        .collect();
    let mut results: Vec<Vec<(Option<String>, T)>> = results.into_iter().collect::<Result<_>>()?;
    let mut blocks = Vec::with_capacity(spec.counts.len());
    for _ in &spec.counts {
        let rest = results.split_off(spec.draws);
        blocks.push(std::mem::replace(&mut results, rest));
    }
    Ok(blocks)
}

/// Winner counts of measure `mi` over one block of draws.
fn winners_of<T>(block: &[Vec<(Option<String>, T)>], mi: usize) -> (Vec<WinnerCount>, usize) {
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    let mut none = 0;
    for d in block {
        match &d[mi].0 {
            Some(w) => *counts.entry(w.as_str()).or_default() += 1,
            None => none += 1,
        }
    }
    let mut winners: Vec<WinnerCount> = counts.into_iter().map(|(t, c)| WinnerCount { template: t.to_string(), draws: c }).collect();
    winners.sort_by(|a, b| b.draws.cmp(&a.draws).then(a.template.cmp(&b.template)));
    (winners, none)
}

/// How often each template wins over random subsets of `pool` (a recording without labels).
///
/// Rows come in the order of `spec.counts`, then `spec.measures`; the draws are those
/// `evaluate` makes with the same spec.
pub fn draw_winners(
    kb: &KnowledgeBase,
    roles: &FrameRoles,
    pool: &[Demonstration],
    config: &RelevanceConfig,
    spec: &EvaluationSpec,
) -> Result<Vec<WinnerRow>> {
    let blocks = draw(kb, roles, pool, config, spec, |_| Ok(()))?;
    let mut rows = Vec::new();
    for (block, &n) in blocks.iter().zip(&spec.counts) {
        for (mi, &measure) in spec.measures.iter().enumerate() {
            let (winners, no_winner) = winners_of(block, mi);
            rows.push(WinnerRow { demonstrations: n, measure, draws: spec.draws, winners, no_winner });
        }
    }
    Ok(rows)
}

/// Evaluates the recommender on random subsets of `pool` for one experiment.
///
/// Rows come in the order of `spec.counts`, then `spec.measures`.
pub fn evaluate(
    kb: &KnowledgeBase,
    roles: &FrameRoles,
    labels: &ExperimentLabels,
    pool: &[Demonstration],
    config: &RelevanceConfig,
    spec: &EvaluationSpec,
) -> Result<Vec<EvaluationRow>> {
    let blocks = draw(kb, roles, pool, config, spec, |r| Ok((labels.is_win(r), labels.ndcg(r, 1)?, labels.ndcg(r, 3)?)))?;
    let mut rows = Vec::new();
    for (block, &n) in blocks.iter().zip(&spec.counts) {
        for (mi, &measure) in spec.measures.iter().enumerate() {
            let (winners, no_winner) = winners_of(block, mi);
            let (mut wins, mut n1, mut n3) = (0, 0.0, 0.0);
            for draw in block {
                let (win, a, b) = draw[mi].1;
                wins += usize::from(win);
                n1 += a;
                n3 += b;
            }
            let d = spec.draws as f64;
            rows.push(EvaluationRow {
                experiment: labels.name.clone(),
                demonstrations: n,
                measure,
                draws: spec.draws,
                wins,
                win_fraction: wins as f64 / d,
                mean_ndcg_at_1: n1 / d,
                mean_ndcg_at_3: n3 / d,
                winners,
                no_winner,
            });
        }
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::relevance::labels::LabelSet;
    use crate::relevance::synthetic::{self, Experiment};

    fn pools(seed: u64, n: usize) -> Vec<(Experiment, Vec<Demonstration>)> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        Experiment::ALL.iter().map(|&e| (e, synthetic::demonstrations(e, n, &mut rng))).collect()
    }

    #[test]
    fn synthetic_experiments_pick_the_expected_template_with_three_demonstrations() {
        let kb = KnowledgeBase::move_default().unwrap();
        let labels = LabelSet::move_default(&kb).unwrap();
        let roles = synthetic::roles();
        let cfg = RelevanceConfig::default();
        for e in Experiment::ALL {
            let expected = &labels.experiment(e.name()).unwrap().expected;
            let mut wins = 0;
            for seed in 0..20 {
                let mut rng = ChaCha8Rng::seed_from_u64(1000 + seed);
                let demos = synthetic::demonstrations(e, 3, &mut rng);
                let r = crate::relevance::ranking::recommend(&kb, &roles, &demos, &cfg, Measure::Entropy).unwrap();
                if seed == 0 {
                    assert_eq!(&r.winner().unwrap().template, expected, "{}", e.name());
                }
                wins += usize::from(&r.winner().unwrap().template == expected);
            }
            assert!(wins >= 18, "{}: {wins} of 20", e.name());
        }
    }

    #[test]
    fn evaluation_over_draws_reports_wins_and_ndcg_per_count_and_measure() {
        let kb = KnowledgeBase::move_default().unwrap();
        let labels = LabelSet::move_default(&kb).unwrap();
        let roles = synthetic::roles();
        let cfg = RelevanceConfig::default();
        let spec = EvaluationSpec { counts: (2..=12).collect(), draws: 40, seed: 3, measures: Measure::ALL.to_vec() };
        let mut entropy3 = 0.0;
        let mut conditional3 = 0.0;
        let (mut ndcg3_at_2, mut ndcg3_at_12) = (0.0, 0.0);
        for (e, pool) in pools(9, 24) {
            let l = labels.experiment(e.name()).unwrap();
            let rows = evaluate(&kb, &roles, l, &pool, &cfg, &spec).unwrap();
            assert_eq!(rows.len(), 22);
            assert_eq!((rows[0].demonstrations, rows[0].measure), (2, Measure::Entropy));
            assert_eq!((rows[1].demonstrations, rows[1].measure), (2, Measure::Conditional));
            assert_eq!(rows[21].demonstrations, 12);
            let row = |n: usize, m: Measure| rows.iter().find(|r| r.demonstrations == n && r.measure == m).unwrap();
            for r in &rows {
                assert_eq!(r.winners.iter().map(|w| w.draws).sum::<usize>(), 40);
                // nDCG@1 is 1 for a win and at least 1/7 otherwise.
                assert!(r.mean_ndcg_at_1 >= r.win_fraction - 1e-12);
                assert!(r.mean_ndcg_at_1 >= r.win_fraction + (1.0 - r.win_fraction) / 7.0 - 1e-12);
                assert!((0.0..=1.0).contains(&r.mean_ndcg_at_3));
            }
            let e3 = row(3, Measure::Entropy);
            assert!(e3.win_fraction >= 0.9, "{}: {}", e.name(), e3.win_fraction);
            assert_eq!(e3.winners[0].template, l.expected);
            entropy3 += e3.win_fraction;
            conditional3 += row(3, Measure::Conditional).win_fraction;
            let (a, b) = (row(2, Measure::Entropy).mean_ndcg_at_3, row(12, Measure::Entropy).mean_ndcg_at_3);
            assert!(b >= a - 0.02, "{}: nDCG@3 {a} with 2, {b} with 12", e.name());
            assert_eq!(row(12, Measure::Entropy).win_fraction, 1.0);
            ndcg3_at_2 += a;
            ndcg3_at_12 += b;
        }
        // The seed: entropy 100 %, conditional entropy 62.8 % (sec. 5.6).
        assert!(conditional3 < entropy3 - 0.5, "{conditional3} vs {entropy3}");
        assert!(ndcg3_at_12 > ndcg3_at_2 + 0.1);
    }

    #[test]
    fn evaluation_is_deterministic_per_seed() {
        let kb = KnowledgeBase::move_default().unwrap();
        let labels = LabelSet::move_default(&kb).unwrap();
        let l = labels.experiment("base-relative").unwrap();
        let pool = pools(4, 10).swap_remove(1).1;
        let spec = EvaluationSpec { counts: vec![2, 3], draws: 25, seed: 8, measures: vec![Measure::Entropy] };
        let cfg = RelevanceConfig::default();
        let a = evaluate(&kb, &synthetic::roles(), l, &pool, &cfg, &spec).unwrap();
        let b = evaluate(&kb, &synthetic::roles(), l, &pool, &cfg, &spec).unwrap();
        assert_eq!(a, b);
        let c = evaluate(&kb, &synthetic::roles(), l, &pool, &cfg, &EvaluationSpec { seed: 9, ..spec.clone() }).unwrap();
        assert_ne!(a, c);
    }

    #[test]
    fn evaluation_rejects_bad_specs() {
        let kb = KnowledgeBase::move_default().unwrap();
        let labels = LabelSet::move_default(&kb).unwrap();
        let l = labels.experiment("arm-absolute").unwrap();
        let pool = pools(5, 4).swap_remove(2).1;
        let cfg = RelevanceConfig::default();
        let run = |spec: EvaluationSpec| evaluate(&kb, &synthetic::roles(), l, &pool, &cfg, &spec);
        let base = EvaluationSpec { counts: vec![2], draws: 2, seed: 0, measures: vec![Measure::Entropy] };
        assert_eq!(
            run(EvaluationSpec { counts: vec![1], ..base.clone() }).unwrap_err(),
            RelevanceError::TooFewDemonstrations { got: 1, need: 2 }
        );
        let e = run(EvaluationSpec { counts: vec![5], ..base.clone() }).unwrap_err();
        assert_eq!(e.to_string(), "configuration: count 5 exceeds the pool of 4 demonstrations");
        assert!(run(EvaluationSpec { draws: 0, ..base.clone() }).is_err());
        assert!(run(EvaluationSpec { measures: vec![], ..base }).is_err());
    }
}
