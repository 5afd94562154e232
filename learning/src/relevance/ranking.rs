//! Template scores and ranking: p(f|θ) = Π e^{−E_i}, β = −2 log p − αL, T* = argmin β (seed 002 eqs. 5–7).
//!
//! E_i is a feature's relevance cost (`stages`). The part gate adds 1 to E_i of every feature
//! of a template whose part did not move: none of the part's `moved_if` features passed the
//! change test. Without it, when the base drives with the arm stowed, the tool tip rides along and the
//! tool-tip templates relative to the object are exactly as consistent as the base's; the
//! gate encodes that a template of the arm describes a motion *of the arm*.
//! Ties in β are broken by more features first, then by knowledge-base order.
//!
//! Missing values: each feature is scored on the demonstrations that have it, with the gap
//! correction of `stages`; a template's `demonstrations` is the fewest any of its features was
//! scored on. A template with a feature seen in fewer than 2 demonstrations is not rankable:
//! it is listed after every rankable template, in knowledge-base order, with infinite cost
//! and β (JSON null), and never wins.

use serde::{Deserialize, Serialize};

use crate::relevance::config::{Measure, RelevanceConfig};
use crate::relevance::error::{RelevanceError, Result};
use crate::relevance::features::{CarriedPose, FeatureTable};
use crate::relevance::knowledge_base::{KnowledgeBase, Metric, TemplateType};
use crate::relevance::roles::FrameRoles;
use crate::relevance::snapshot::Demonstration;
use crate::relevance::stages::{FeatureRelevance, assess_feature};

/// Whether a part moved in the demonstrations.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PartMotion {
    /// Part name.
    pub part: String,
    /// True if some `moved_if` feature changed, or the part lists none.
    pub moved: bool,
}

/// The three-stage results of every feature and the motion of every part.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Assessment {
    /// One entry per feature column, in table order.
    pub features: Vec<FeatureRelevance>,
    /// One entry per part.
    pub parts: Vec<PartMotion>,
    /// Number of demonstrations assessed.
    pub demonstrations: usize,
    /// Still frames' poses taken from the demonstration's other snapshot (`features`).
    pub carried: Vec<CarriedPose>,
}

impl Assessment {
    /// Runs the three stages on every column of `table`.
    pub fn new(kb: &KnowledgeBase, table: &FeatureTable, config: &RelevanceConfig) -> Result<Self> {
        config.validate()?;
        let features: Vec<FeatureRelevance> = table.columns.iter().map(|c| assess_feature(c, config, table.demonstrations)).collect();
        let parts = kb
            .parts
            .iter()
            .map(|p| PartMotion {
                part: p.name.clone(),
                moved: p.moved_if.is_empty()
                    || p.moved_if.iter().any(|f| features.iter().find(|r| &r.feature == f).is_some_and(|r| r.changed)),
            })
            .collect();
        Ok(Self { features, parts, demonstrations: table.demonstrations, carried: table.carried.clone() })
    }

    /// The result for feature `name`.
    pub fn feature(&self, name: &str) -> Option<&FeatureRelevance> {
        self.features.iter().find(|r| r.feature == name)
    }

    /// Whether part `name` moved (true for an unknown part: no gate).
    pub fn part_moved(&self, name: &str) -> bool {
        self.parts.iter().find(|p| p.part == name).is_none_or(|p| p.moved)
    }
}

/// A template's score.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TemplateScore {
    /// Template name.
    pub template: String,
    /// Its part.
    pub part: String,
    /// Its effect metric.
    pub metric: Metric,
    /// Its type.
    #[serde(rename = "type")]
    pub template_type: TemplateType,
    /// L, the number of features.
    pub features: usize,
    /// Σ E_i = −ln p(f|θ), including stage penalties and the part gate.
    pub cost: f64,
    /// ln p(f|θ) = −Σ E_i.
    pub log_likelihood: f64,
    /// β = −2 ln p(f|θ) − α L (lower is more relevant).
    pub beta: f64,
    /// Features that failed stage 1.
    pub unchanged: usize,
    /// Features that failed stage 2.
    pub unconverged: usize,
    /// Whether the template's part moved (false: the part gate applied).
    pub part_moved: bool,
    /// The fewest demonstrations any of its features was scored on (the others lack a value).
    pub demonstrations: usize,
    /// Whether every feature was seen in at least 2 demonstrations; if not, cost and β are infinite.
    pub rankable: bool,
}

/// Templates ranked best first under one measure.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ranking {
    /// The measure used.
    pub measure: Measure,
    /// α used.
    pub alpha: f64,
    /// Scores, best (lowest β) first.
    pub scores: Vec<TemplateScore>,
    /// Still frames' poses taken from the demonstration's other snapshot.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub carried: Vec<CarriedPose>,
}

impl Ranking {
    /// The most relevant template T* (`None` when no template is rankable).
    pub fn winner(&self) -> Option<&TemplateScore> {
        self.scores.first().filter(|s| s.rankable)
    }

    /// Template names, best first.
    pub fn names(&self) -> Vec<&str> {
        self.scores.iter().map(|s| s.template.as_str()).collect()
    }

    /// 0-based rank of template `name`.
    pub fn position(&self, name: &str) -> Option<usize> {
        self.scores.iter().position(|s| s.template == name)
    }
}

/// Scores and ranks every template of `kb` from an assessment.
pub fn rank(kb: &KnowledgeBase, assessment: &Assessment, config: &RelevanceConfig, measure: Measure) -> Result<Ranking> {
    config.validate()?;
    let mut scored: Vec<(usize, TemplateScore)> = Vec::with_capacity(kb.templates.len());
    for (order, t) in kb.templates.iter().enumerate() {
        let part_moved = !config.part_gate || assessment.part_moved(&t.part);
        let mut cost = 0.0;
        let mut unchanged = 0;
        let mut unconverged = 0;
        let mut demonstrations = assessment.demonstrations;
        let mut rankable = true;
        for f in &t.features {
            let r = assessment.feature(f).ok_or_else(|| RelevanceError::UnknownFeature { template: t.name.clone(), feature: f.clone() })?;
            cost += r.cost(measure);
            unchanged += usize::from(!r.changed);
            unconverged += usize::from(!r.converged);
            demonstrations = demonstrations.min(r.demonstrations);
            rankable &= r.assessable;
            if !part_moved {
                cost += 1.0;
            }
        }
        if !rankable {
            cost = f64::INFINITY;
        }
        let l = t.features.len();
        scored.push((
            order,
            TemplateScore {
                template: t.name.clone(),
                part: t.part.clone(),
                metric: t.metric,
                template_type: t.template_type,
                features: l,
                cost,
                log_likelihood: -cost,
                beta: 2.0 * cost - config.alpha * l as f64,
                unchanged,
                unconverged,
                part_moved,
                demonstrations,
                rankable,
            },
        ));
    }
    // Rankable first; among the rest (β = ∞) knowledge-base order.
    scored.sort_by(|(oa, a), (ob, b)| {
        let by_size = if a.rankable { b.features.cmp(&a.features) } else { std::cmp::Ordering::Equal };
        b.rankable.cmp(&a.rankable).then(a.beta.total_cmp(&b.beta)).then(by_size).then(oa.cmp(ob))
    });
    Ok(Ranking { measure, alpha: config.alpha, scores: scored.into_iter().map(|(_, s)| s).collect(), carried: assessment.carried.clone() })
}

/// Features, three stages and ranking in one call: the templates of `kb` ranked for `demos`.
pub fn recommend(
    kb: &KnowledgeBase,
    roles: &FrameRoles,
    demos: &[Demonstration],
    config: &RelevanceConfig,
    measure: Measure,
) -> Result<Ranking> {
    let table = FeatureTable::compute(kb, roles, demos)?;
    let assessment = Assessment::new(kb, &table, config)?;
    rank(kb, &assessment, config, measure)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::relevance::features::FeatureColumn;

    const KB: &str = r#"
[[role]]
name = "a"
default = "a"

[[feature]]
name = "f1"
kind = "position"
frame = "a"
axis = "x"

[[feature]]
name = "f2"
kind = "position"
frame = "a"
axis = "y"

[[feature]]
name = "g"
kind = "value"
key = "g"

[[part]]
name = "p"
moved_if = ["f1", "f2"]

[[part]]
name = "q"
moved_if = ["g"]

[[template]]
name = "both"
part = "p"
metric = "absolute"
type = "pose"
features = ["f1", "f2"]

[[template]]
name = "one"
part = "p"
metric = "absolute"
type = "position"
features = ["f1"]

[[template]]
name = "still"
part = "q"
metric = "absolute"
type = "position"
features = ["g"]
"#;

    fn table(cols: &[(&str, &[f64], &[f64])]) -> FeatureTable {
        FeatureTable {
            columns: cols
                .iter()
                .map(|(n, s, e)| FeatureColumn {
                    name: n.to_string(),
                    start: s.to_vec(),
                    end: e.to_vec(),
                    spread_reference: s.to_vec(),
                    travel: None,
                    resolution: 0.01,
                    present: (0..s.len()).collect(),
                })
                .collect(),
            orientation_reference: Default::default(),
            demonstrations: cols[0].1.len(),
            carried: Vec::new(),
        }
    }

    #[test]
    fn beta_follows_the_formula_and_alpha_breaks_ties_towards_more_features() {
        let kb = KnowledgeBase::from_toml_str(KB).unwrap();
        // f1, f2 converge exactly; g never changes (cost 2, part q gated: +1).
        let t = table(&[
            ("f1", &[0.0, 9.0, 3.0], &[5.0, 5.0, 5.0]),
            ("f2", &[1.0, 8.0, 4.0], &[2.0, 2.0, 2.0]),
            ("g", &[0.5, 0.5, 0.5], &[0.5, 0.5, 0.5]),
        ]);
        let cfg = RelevanceConfig { alpha: 0.5, ..RelevanceConfig::default() };
        let a = Assessment::new(&kb, &t, &cfg).unwrap();
        assert!(a.part_moved("p") && !a.part_moved("q"));
        let r = rank(&kb, &a, &cfg, Measure::Entropy).unwrap();
        assert_eq!(r.names(), vec!["both", "one", "still"]);
        let s = &r.scores;
        assert_eq!(s[0].beta, -1.0);
        assert_eq!(s[1].beta, -0.5);
        // still: E = 1 (unchanged) + 1 (unconverged) + 0 + 1 (gate); beta = 6 - 0.5.
        assert_eq!(s[2].cost, 3.0);
        assert_eq!(s[2].beta, 5.5);
        assert_eq!(s[2].log_likelihood, -3.0);
        assert!(!s[2].part_moved);
        // Without the gate the same template costs 2.
        let nogate = RelevanceConfig { part_gate: false, ..cfg };
        let r = rank(&kb, &a, &nogate, Measure::Entropy).unwrap();
        assert_eq!(r.scores[2].cost, 2.0);
        // alpha = 0: exact tie between "both" and "one" broken by more features.
        let zero = RelevanceConfig { alpha: 0.0, ..cfg };
        assert_eq!(rank(&kb, &a, &zero, Measure::Entropy).unwrap().names()[0], "both");
    }

    #[test]
    fn a_spread_feature_is_dropped_when_its_cost_exceeds_alpha_over_two() {
        let kb = KnowledgeBase::from_toml_str(KB).unwrap();
        // f2 ends in two bins of the plain grid: H = 0.918 > alpha/2.
        let t = table(&[
            ("f1", &[0.0, 9.0, 3.0], &[5.0, 5.0, 5.0]),
            ("f2", &[0.0, 9.0, 4.0], &[2.0, 2.0, 7.5]),
            ("g", &[0.5, 0.8, 0.1], &[0.5, 0.9, 0.1]),
        ]);
        let cfg = RelevanceConfig { quantiser: crate::relevance::quantise::Quantiser { bins: 9, shifts: 1 }, ..RelevanceConfig::default() };
        let a = Assessment::new(&kb, &t, &cfg).unwrap();
        let r = rank(&kb, &a, &cfg, Measure::Entropy).unwrap();
        assert_eq!(r.winner().unwrap().template, "one");
        let both = &r.scores[r.position("both").unwrap()];
        let h = -(2.0 / 3.0 * (2.0f64 / 3.0).log2() + 1.0 / 3.0 * (1.0f64 / 3.0).log2());
        assert!((both.cost - h).abs() < 1e-12);
        assert!((both.beta - (2.0 * h - 2.0 * cfg.alpha)).abs() < 1e-12);
    }

    #[test]
    fn invalid_config_is_an_error() {
        let kb = KnowledgeBase::from_toml_str(KB).unwrap();
        let t = table(&[("f1", &[0.0, 1.0], &[0.0, 1.0]), ("f2", &[0.0, 1.0], &[0.0, 1.0]), ("g", &[0.0, 1.0], &[0.0, 1.0])]);
        let bad = RelevanceConfig { alpha: f64::NAN, ..RelevanceConfig::default() };
        assert!(matches!(Assessment::new(&kb, &t, &bad), Err(RelevanceError::InvalidConfig(_))));
    }

    #[test]
    fn a_template_seen_in_one_demonstration_is_listed_last_as_not_rankable() {
        let kb = KnowledgeBase::from_toml_str(KB).unwrap();
        let mut t = table(&[("f1", &[0.0, 9.0, 3.0], &[5.0, 5.0, 5.0]), ("f2", &[1.0], &[2.0]), ("g", &[0.5, 0.8, 0.1], &[0.5, 0.9, 0.1])]);
        t.columns[1].present = vec![2];
        let cfg = RelevanceConfig::default();
        let a = Assessment::new(&kb, &t, &cfg).unwrap();
        let r = rank(&kb, &a, &cfg, Measure::Entropy).unwrap();
        assert_eq!(r.names(), vec!["one", "still", "both"]);
        assert_eq!(r.winner().unwrap().template, "one");
        let both = &r.scores[2];
        assert!(!both.rankable && both.beta.is_infinite());
        assert_eq!((both.demonstrations, r.scores[0].demonstrations), (1, 3));
        assert!(serde_json::to_value(both).unwrap()["beta"].is_null());
        // No rankable template: no winner.
        for c in &mut t.columns {
            c.start.truncate(1);
            c.end.truncate(1);
            c.spread_reference.truncate(1);
            c.present.truncate(1);
        }
        let a = Assessment::new(&kb, &t, &cfg).unwrap();
        assert!(rank(&kb, &a, &cfg, Measure::Entropy).unwrap().winner().is_none());
    }
}
