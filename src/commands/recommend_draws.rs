//! `slhap recommend FILE --counts 2..12 --draws K`: per demonstration count, how often each
//! template wins over random subsets of a recording's demonstrations (and, when the file's
//! experiment is labelled, how often the expected one does), as `--experiments` reports for
//! generated data.

use crate::UsageError;
use crate::commands::recommend::FileInput;
use crate::text::relevance::template_number;
use serde::Serialize;
use slhap_learning::relevance::{
    EvaluationSpec, ExperimentLabels, KnowledgeBase, Measure, RelevanceConfig, WinnerCount, draw_winners, evaluate, top_winner,
};
use std::collections::BTreeMap;
use std::fmt::Write as _;

/// Parses `--counts`: `A..B` (inclusive, like the seed's 2..12), `A..=B`, `A,B,C` or `A`;
/// every count must be 2 to `pool`.
pub fn parse_counts(s: &str, pool: usize) -> Result<Vec<usize>, UsageError> {
    let bad = |why: String| UsageError(format!("--counts `{s}`: {why}"));
    let number = |t: &str| t.trim().parse::<usize>().map_err(|_| bad(format!("`{}` is not a whole number", t.trim())));
    let counts: Vec<usize> = if let Some((a, b)) = s.split_once("..") {
        let (a, b) = (number(a)?, number(b.strip_prefix('=').unwrap_or(b))?);
        if a > b {
            return Err(bad(format!("{a} is more than {b}, expected LOW..HIGH")));
        }
        (a..=b).collect()
    } else {
        s.split(',').map(number).collect::<Result<_, _>>()?
    };
    if let Some(&c) = counts.iter().find(|&&c| !(2..=pool).contains(&c)) {
        return Err(bad(format!("{c} is outside 2 to {pool} (the demonstrations used)")));
    }
    Ok(counts)
}

/// One demonstration count and measure over the draws.
#[derive(Debug, Clone, Serialize)]
pub struct DrawRow {
    /// Demonstrations per draw.
    pub demonstrations: usize,
    /// Measure used.
    pub measure: Measure,
    /// Winning templates, most frequent first.
    pub winners: Vec<WinnerCount>,
    /// Fraction of the draws the most frequent winner won.
    pub top_fraction: f64,
    /// Draws in which no template was rankable.
    pub no_winner: usize,
    /// Fraction of the draws the expected template won (labelled experiments only).
    pub win_fraction: Option<f64>,
    /// Mean nDCG@1 over the draws (labelled experiments only).
    pub mean_ndcg_at_1: Option<f64>,
    /// Mean nDCG@3 over the draws (labelled experiments only).
    pub mean_ndcg_at_3: Option<f64>,
}

/// Everything `recommend FILE --counts` reports.
#[derive(Debug, Clone, Serialize)]
pub struct FileDraws {
    /// The recording.
    pub file: String,
    /// Demonstrations drawn from.
    pub pool: usize,
    /// Draws per count.
    pub draws: usize,
    /// Seed of the draws.
    pub seed: u64,
    /// Frame roles used.
    pub roles: BTreeMap<String, String>,
    /// The labelled experiment, if any.
    pub experiment: Option<String>,
    /// Its expected template.
    pub expected: Option<String>,
    /// Rows by count, then measure (entropy, conditional).
    pub rows: Vec<DrawRow>,
}

impl FileDraws {
    /// The row of `count` demonstrations and `measure`.
    pub fn row(&self, count: usize, measure: Measure) -> Option<&DrawRow> {
        self.rows.iter().find(|r| r.demonstrations == count && r.measure == measure)
    }
}

/// Ranks `draws` random subsets of `input`'s demonstrations per count with both measures.
pub fn file_draws(
    kb: &KnowledgeBase,
    labels: Option<&ExperimentLabels>,
    input: &FileInput,
    config: &RelevanceConfig,
    counts: Vec<usize>,
    draws: usize,
    seed: u64,
) -> anyhow::Result<FileDraws> {
    let spec = EvaluationSpec { counts, draws, seed, measures: Measure::ALL.to_vec() };
    let rows: Vec<DrawRow> = match labels {
        Some(l) => evaluate(kb, &input.roles, l, &input.demos, config, &spec)
            .map_err(|e| input.usage_error(e))?
            .into_iter()
            .map(|r| DrawRow {
                top_fraction: top_winner(&r.winners, r.draws).map_or(0.0, |t| t.1),
                no_winner: r.no_winner,
                demonstrations: r.demonstrations,
                measure: r.measure,
                winners: r.winners,
                win_fraction: Some(r.win_fraction),
                mean_ndcg_at_1: Some(r.mean_ndcg_at_1),
                mean_ndcg_at_3: Some(r.mean_ndcg_at_3),
            })
            .collect(),
        None => draw_winners(kb, &input.roles, &input.demos, config, &spec)
            .map_err(|e| input.usage_error(e))?
            .into_iter()
            .map(|r| DrawRow {
                top_fraction: r.top().map_or(0.0, |t| t.1),
                demonstrations: r.demonstrations,
                measure: r.measure,
                winners: r.winners,
                no_winner: r.no_winner,
                win_fraction: None,
                mean_ndcg_at_1: None,
                mean_ndcg_at_3: None,
            })
            .collect(),
    };
    Ok(FileDraws {
        file: input.source.clone(),
        pool: input.demos.len(),
        draws,
        seed,
        roles: input.roles.0.clone(),
        experiment: labels.map(|l| l.name.clone()),
        expected: labels.map(|l| l.expected.clone()),
        rows,
    })
}

/// The draws as a table: per count and measure, the most frequent winner and its share, and
/// the expected template's wins and nDCG where the experiment is labelled.
pub fn draws_text(kb: &KnowledgeBase, d: &FileDraws) -> String {
    let mut out = String::new();
    let short = |t: &str| format!("T{} {t}", template_number(kb, t));
    let _ = writeln!(out, "{}: {} demonstrations, {} random draws per count (seed {})", d.file, d.pool, d.draws, d.seed);
    if !d.roles.is_empty() {
        let roles: Vec<String> = d.roles.iter().map(|(k, v)| format!("{k} = {v}")).collect();
        let _ = writeln!(out, "roles: {}", roles.join(", "));
    }
    if let (Some(e), Some(x)) = (&d.experiment, &d.expected) {
        let _ = writeln!(out, "experiment {e}: expected {}", short(x));
    }
    let labelled = d.expected.is_some();
    let _ = write!(out, "\n{:>5}", "demos");
    for m in Measure::ALL {
        let _ = write!(out, " | {:<41} {:>5}", format!("{m}: most frequent winner"), "share");
        if labelled {
            let _ = write!(out, " {:>8} {:>6} {:>6}", "expected", "nDCG@1", "nDCG@3");
        }
    }
    let _ = writeln!(out);
    let counts: Vec<usize> = d.rows.iter().map(|r| r.demonstrations).fold(Vec::new(), |mut v, n| {
        if v.last() != Some(&n) {
            v.push(n);
        }
        v
    });
    for n in counts {
        let _ = write!(out, "{n:>5}");
        for m in Measure::ALL {
            let Some(r) = d.row(n, m) else { continue };
            let top = r.winners.first().map_or_else(|| "none rankable".to_string(), |w| short(&w.template));
            let _ = write!(out, " | {top:<41} {:>4.0}%", 100.0 * r.top_fraction);
            if let (Some(w), Some(n1), Some(n3)) = (r.win_fraction, r.mean_ndcg_at_1, r.mean_ndcg_at_3) {
                let _ = write!(out, " {:>7.1}% {n1:>6.3} {n3:>6.3}", 100.0 * w);
            }
        }
        let _ = writeln!(out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_parse_ranges_lists_and_single_numbers_within_the_pool() {
        assert_eq!(parse_counts("2..12", 12).unwrap(), (2..=12).collect::<Vec<_>>());
        assert_eq!(parse_counts("2..=4", 12).unwrap(), vec![2, 3, 4]);
        assert_eq!(parse_counts("3", 12).unwrap(), vec![3]);
        assert_eq!(parse_counts("2, 3,6", 12).unwrap(), vec![2, 3, 6]);
        assert_eq!(parse_counts("2..14", 12).unwrap_err().0, "--counts `2..14`: 13 is outside 2 to 12 (the demonstrations used)");
        assert_eq!(parse_counts("1", 12).unwrap_err().0, "--counts `1`: 1 is outside 2 to 12 (the demonstrations used)");
        assert_eq!(parse_counts("5..3", 12).unwrap_err().0, "--counts `5..3`: 5 is more than 3, expected LOW..HIGH");
        assert_eq!(parse_counts("two", 12).unwrap_err().0, "--counts `two`: `two` is not a whole number");
    }
}
