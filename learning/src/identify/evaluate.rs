//! Scoring identifications against ground truth (DESIGN.md sec. 6) and the Table I / Table II
//! layouts of seed 001 as data.
//!
//! A selected interval is *viable* if it contains the essential sub-span of its own occurrence
//! and overlaps no essential sub-span of any other ground-truth occurrence (of any primitive,
//! including other occurrences of the same one) in the same demonstration. Its *boundary error*
//! is, for start and end separately, 0 inside the ground-truth band, else the distance to the
//! band divided by the enclosing section's length; the mean of the two. Error statistics are over
//! viable items only (seed 001 sec. VI.2); the SD is the sample SD (n - 1), 0 below two items.
//! Items: with step E one per primitive; without it one per primitive occurrence (an occurrence
//! the motif misses is a non-viable item), as Table II counts them. The two baselines are scored
//! the same way, one item per occurrence: *narration-only* (each occurrence from its utterance's
//! onset to the next utterance's onset) and *GrammarViz alone* (steps A–B over whole recordings,
//! the densest motif; each occurrence is matched to the motif occurrence covering most of its
//! essential span, and every motif occurrence of the sweep that is no viable instance of the
//! primitive is a false positive, as seed 001 sec. III counts them).

use serde::{Deserialize, Serialize};

use super::error::IdentifyError;
use super::pipeline::{Identification, Variant};
use super::ranking::Heuristic;

/// What produced a set of selected intervals: one of Table II's variants or a baseline.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Method {
    /// Each occurrence from its utterance's onset to the next utterance's onset.
    NarrationOnly,
    /// Steps A–B over whole recordings without narration sections, the densest motif.
    GrammarVizAlone,
    /// A variant of the algorithm.
    Variant(Variant),
}

impl Method {
    /// Table II's rows, in order: the baselines, then the four variants.
    pub const ALL: [Method; 6] = [
        Method::NarrationOnly,
        Method::GrammarVizAlone,
        Method::Variant(Variant::AbcLength),
        Method::Variant(Variant::AbcdLength),
        Method::Variant(Variant::AbcdDensity),
        Method::Variant(Variant::AbcdeDensity),
    ];

    /// The command-line name, e.g. `narration-only` or `abcde-density`.
    pub fn name(self) -> &'static str {
        match self {
            Method::NarrationOnly => "narration-only",
            Method::GrammarVizAlone => "grammarviz-alone",
            Method::Variant(v) => v.name(),
        }
    }

    /// The steps as Table II writes them (`-` for narration alone).
    pub fn steps(self) -> &'static str {
        match self {
            Method::NarrationOnly => "-",
            Method::GrammarVizAlone => "B",
            Method::Variant(v) => v.steps(),
        }
    }

    /// The step C heuristic, if any.
    pub fn heuristic(self) -> Option<Heuristic> {
        match self {
            Method::NarrationOnly => None,
            Method::GrammarVizAlone => Some(Heuristic::Density),
            Method::Variant(v) => Some(v.heuristic()),
        }
    }
}

impl From<Variant> for Method {
    fn from(v: Variant) -> Self {
        Method::Variant(v)
    }
}

impl From<Method> for String {
    fn from(m: Method) -> Self {
        m.name().to_string()
    }
}

impl TryFrom<String> for Method {
    type Error = IdentifyError;
    fn try_from(s: String) -> Result<Self, Self::Error> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| IdentifyError::config("method", format!("one of {}, got {s:?}", Method::ALL.map(|m| m.name()).join(", "))))
    }
}

/// Ground truth of one primitive occurrence (times in its demonstration's seconds).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TruthSpan {
    /// Core start.
    pub start: f64,
    /// Core end.
    pub end: f64,
    /// Accepted start times (lo, hi).
    pub start_band: (f64, f64),
    /// Accepted end times (lo, hi).
    pub end_band: (f64, f64),
    /// The sub-span a viable trajectory must contain (lo, hi).
    pub essential: (f64, f64),
}

/// Ground truth and enclosing section of one occurrence.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OccurrenceTruth {
    /// Its demonstration (must match the occurrence given to `identify`).
    pub demo: usize,
    /// The enclosing section (start, end) of step A.
    pub section: (f64, f64),
    /// The ground truth.
    pub span: TruthSpan,
}

/// Ground truth of every occurrence of one primitive, in the order given to `identify`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrimitiveTruth {
    /// The primitive's name.
    pub primitive: String,
    /// One per occurrence.
    pub occurrences: Vec<OccurrenceTruth>,
}

/// The score of one selected interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct IntervalScore {
    /// Contains its essential span and overlaps no other essential span.
    pub viable: bool,
    /// Contains its own essential span.
    pub contains_essential: bool,
    /// Overlaps another occurrence's essential span.
    pub overlaps_other: bool,
    /// Normalised start error.
    pub start_error: f64,
    /// Normalised end error.
    pub end_error: f64,
    /// Mean of start and end error.
    pub error: f64,
}

/// Distance from `x` to the closed interval `band` (0 inside).
pub fn band_distance(x: f64, band: (f64, f64)) -> f64 {
    if x < band.0 {
        band.0 - x
    } else if x > band.1 {
        x - band.1
    } else {
        0.0
    }
}

fn check_range(name: &str, r: (f64, f64)) -> Result<(), IdentifyError> {
    if !(r.0.is_finite() && r.1.is_finite() && r.0 <= r.1) {
        return Err(IdentifyError::truth(name, format!("finite lo <= hi, got ({}, {})", r.0, r.1)));
    }
    Ok(())
}

/// Scores the interval `[start, end]` against its occurrence's truth, its enclosing section and
/// the essential spans of the other occurrences in the same demonstration.
pub fn score_interval(
    start: f64,
    end: f64,
    own: &TruthSpan,
    section: (f64, f64),
    others_essential: &[(f64, f64)],
) -> Result<IntervalScore, IdentifyError> {
    if !(start.is_finite() && end.is_finite() && start <= end) {
        return Err(IdentifyError::argument("selected interval", format!("finite start <= end, got ({start}, {end})")));
    }
    check_range("start_band", own.start_band)?;
    check_range("end_band", own.end_band)?;
    check_range("essential", own.essential)?;
    check_range("section", section)?;
    let len = section.1 - section.0;
    if len <= 0.0 {
        return Err(IdentifyError::truth("section", "a section of positive length"));
    }
    let contains_essential = start <= own.essential.0 && end >= own.essential.1;
    let overlaps_other = others_essential.iter().any(|o| start < o.1 && o.0 < end);
    let start_error = band_distance(start, own.start_band) / len;
    let end_error = band_distance(end, own.end_band) / len;
    Ok(IntervalScore {
        viable: contains_essential && !overlaps_other,
        contains_essential,
        overlaps_other,
        start_error,
        end_error,
        error: 0.5 * (start_error + end_error),
    })
}

/// One scored item (see the module docs for what an item is).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScoredItem {
    /// The primitive.
    pub primitive: String,
    /// The occurrence scored (`None`: nothing selected).
    pub occurrence: Option<usize>,
    /// The score (`None`: nothing selected, not viable).
    pub score: Option<IntervalScore>,
}

impl ScoredItem {
    /// True when something viable was selected.
    pub fn viable(&self) -> bool {
        self.score.is_some_and(|s| s.viable)
    }
}

/// All scored items of one identification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// What was evaluated.
    pub method: Method,
    /// The items, primitive by primitive.
    pub items: Vec<ScoredItem>,
    /// Motif occurrences reported and how many were false positives (GrammarViz alone only).
    pub false_positives: Option<(usize, usize)>,
}

/// One selected interval to score: the primitive, the occurrence it stands for, and the interval
/// (`None`: nothing was selected for it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pick {
    /// The primitive.
    pub primitive: String,
    /// The occurrence (index into the primitive's ground truth).
    pub occurrence: Option<usize>,
    /// Start and end (s, its demonstration's clock).
    pub interval: Option<(f64, f64)>,
}

/// One motif occurrence found without narration: a primitive, a demonstration, an interval, and
/// the ground-truth occurrences of the primitive it could stand for (those on the signal it was
/// found in).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Detection {
    /// The primitive.
    pub primitive: String,
    /// Its demonstration.
    pub demo: usize,
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
    /// Occurrences (indices into the primitive's ground truth) on the same signal.
    pub eligible: Vec<usize>,
}

fn truth_for<'a>(truth: &'a [PrimitiveTruth], primitive: &str) -> Result<&'a PrimitiveTruth, IdentifyError> {
    truth
        .iter()
        .find(|t| t.primitive == primitive)
        .ok_or_else(|| IdentifyError::truth(format!("primitive {primitive:?}"), "ground truth for every identified primitive"))
}

/// Scores occurrence `occ` of `primitive` selected as `[start, end]`.
fn score_occurrence(truth: &[PrimitiveTruth], primitive: &str, occ: usize, start: f64, end: f64) -> Result<IntervalScore, IdentifyError> {
    let t = truth_for(truth, primitive)?;
    let own = t.occurrences.get(occ).ok_or_else(|| {
        IdentifyError::truth(format!("{primitive}.occurrences[{occ}]"), format!("one of its {} occurrences", t.occurrences.len()))
    })?;
    let others: Vec<(f64, f64)> = truth
        .iter()
        .flat_map(|q| q.occurrences.iter().enumerate().map(move |(j, o)| (q, j, o)))
        .filter(|(q, j, o)| o.demo == own.demo && !(q.primitive == primitive && *j == occ))
        .map(|(_, _, o)| o.span.essential)
        .collect();
    score_interval(start, end, &own.span, own.section, &others)
}

/// Scores picks, one item each.
pub fn evaluate_picks(method: Method, picks: &[Pick], truth: &[PrimitiveTruth]) -> Result<Evaluation, IdentifyError> {
    let items = picks
        .iter()
        .map(|p| {
            let score = match (p.occurrence, p.interval) {
                (Some(k), Some((a, b))) => Some(score_occurrence(truth, &p.primitive, k, a, b)?),
                _ => None,
            };
            Ok(ScoredItem { primitive: p.primitive.clone(), occurrence: p.occurrence, score })
        })
        .collect::<Result<Vec<_>, IdentifyError>>()?;
    Ok(Evaluation { method, items, false_positives: None })
}

/// Scores motif occurrences found without narration (GrammarViz alone): `chosen` holds the
/// selected motif's occurrences, `all` every motif occurrence of the sweep. Each ground-truth
/// occurrence of `primitives` is one item, matched to the chosen occurrence on its signal that
/// covers most of its essential span; the false positives are the occurrences in `all` that are
/// no viable instance of any occurrence they could stand for.
pub fn evaluate_detections(
    primitives: &[String],
    chosen: &[Detection],
    all: &[Detection],
    truth: &[PrimitiveTruth],
) -> Result<Evaluation, IdentifyError> {
    let mut items = Vec::new();
    for p in primitives {
        let t = truth_for(truth, p)?;
        for (k, o) in t.occurrences.iter().enumerate() {
            let (e0, e1) = o.span.essential;
            let best = chosen
                .iter()
                .filter(|d| d.primitive == *p && d.demo == o.demo && d.eligible.contains(&k))
                .map(|d| (d, (d.end.min(e1) - d.start.max(e0)).max(0.0)))
                .filter(|(_, overlap)| *overlap > 0.0)
                .max_by(|a, b| a.1.total_cmp(&b.1));
            let score = match best {
                Some((d, _)) => Some(score_occurrence(truth, p, k, d.start, d.end)?),
                None => None,
            };
            items.push(ScoredItem { primitive: p.clone(), occurrence: Some(k), score });
        }
    }
    let mut false_positives = 0;
    for d in all {
        let mut hit = false;
        for &k in &d.eligible {
            if score_occurrence(truth, &d.primitive, k, d.start, d.end)?.viable {
                hit = true;
                break;
            }
        }
        false_positives += usize::from(!hit);
    }
    Ok(Evaluation { method: Method::GrammarVizAlone, items, false_positives: Some((all.len(), false_positives)) })
}

/// Scores an identification against the ground truth of all its primitives.
pub fn evaluate(id: &Identification, truth: &[PrimitiveTruth]) -> Result<Evaluation, IdentifyError> {
    let mut picks = Vec::new();
    for p in &id.primitives {
        let t = truth_for(truth, &p.primitive)?;
        if t.occurrences.len() != p.plot.sections.len() {
            return Err(IdentifyError::truth(
                format!("{}.occurrences", p.primitive),
                format!("{} occurrences as identified, got {}", p.plot.sections.len(), t.occurrences.len()),
            ));
        }
        for (k, (o, s)) in t.occurrences.iter().zip(&p.plot.sections).enumerate() {
            if o.demo != s.demo {
                return Err(IdentifyError::truth(
                    format!("{}.occurrences[{k}].demo", p.primitive),
                    format!("demo {}, got {}", s.demo, o.demo),
                ));
            }
        }
        if id.variant.trajectory_selection() {
            picks.push(Pick {
                primitive: p.primitive.clone(),
                occurrence: p.selected.first().map(|s| s.occurrence),
                interval: p.selected.first().map(|s| (s.start, s.end)),
            });
        } else {
            for k in 0..t.occurrences.len() {
                let s = p.selected.iter().find(|s| s.occurrence == k);
                picks.push(Pick { primitive: p.primitive.clone(), occurrence: Some(k), interval: s.map(|s| (s.start, s.end)) });
            }
        }
    }
    evaluate_picks(id.variant.into(), &picks, truth)
}

/// One row of Table I.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TableRow {
    /// The primitive ("All" for the total).
    pub primitive: String,
    /// Viable items.
    pub viable: usize,
    /// All items.
    pub total: usize,
    /// Mean boundary error over viable items.
    pub error_mean: f64,
    /// Sample SD of the boundary error over viable items.
    pub error_sd: f64,
}

impl TableRow {
    /// Viable fraction (0 when there are no items).
    pub fn viable_fraction(&self) -> f64 {
        if self.total == 0 { 0.0 } else { self.viable as f64 / self.total as f64 }
    }
}

/// Table I: per primitive and overall.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table {
    /// Per primitive, in order of first appearance.
    pub rows: Vec<TableRow>,
    /// The "All" row.
    pub all: TableRow,
}

impl std::fmt::Display for Table {
    /// Table I as `slhap identify` prints it: primitive, viable / total, viable %, error mean (sd).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "{:<14} {:>13} {:>8} {:>14}", "primitive", "viable", "", "error mean (sd)")?;
        for r in self.rows.iter().chain(std::iter::once(&self.all)) {
            writeln!(
                f,
                "{:<14} {:>6} / {:<4} {:>6.1} %   {:.3} ({:.3})",
                r.primitive,
                r.viable,
                r.total,
                100.0 * r.viable_fraction(),
                r.error_mean,
                r.error_sd
            )?;
        }
        Ok(())
    }
}

fn row<'a>(name: &str, items: impl Iterator<Item = &'a ScoredItem>) -> TableRow {
    let mut total = 0;
    let mut errors = Vec::new();
    for it in items {
        total += 1;
        if let Some(s) = it.score.filter(|s| s.viable) {
            errors.push(s.error);
        }
    }
    let n = errors.len();
    let mean = if n == 0 { 0.0 } else { errors.iter().sum::<f64>() / n as f64 };
    let sd = if n < 2 { 0.0 } else { (errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt() };
    TableRow { primitive: name.to_string(), viable: n, total, error_mean: mean, error_sd: sd }
}

/// Aggregates evaluations (e.g. one per user) into Table I.
pub fn table(evals: &[Evaluation]) -> Table {
    let mut names: Vec<&str> = Vec::new();
    for it in evals.iter().flat_map(|e| &e.items) {
        if !names.contains(&it.primitive.as_str()) {
            names.push(&it.primitive);
        }
    }
    let all_items = || evals.iter().flat_map(|e| &e.items);
    let rows = names.iter().map(|n| row(n, all_items().filter(|it| it.primitive == *n))).collect();
    Table { rows, all: row("All", all_items()) }
}

/// One row of Table II.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantRow {
    /// The variant or baseline.
    pub method: Method,
    /// Its steps, e.g. "A,B,C,D".
    pub steps: String,
    /// Its heuristic, if any.
    pub heuristic: Option<Heuristic>,
    /// Overall viable / total and error statistics.
    pub all: TableRow,
    /// Per primitive rows (for the radar chart of seed 000 Fig. 6).
    pub rows: Vec<TableRow>,
    /// Share of reported motif occurrences that are no viable instance (GrammarViz alone).
    pub false_positive_rate: Option<f64>,
}

/// Table II: evaluations grouped by method, in Table II order (methods absent are skipped).
pub fn variant_table(evals: &[Evaluation]) -> Vec<VariantRow> {
    Method::ALL
        .iter()
        .filter_map(|m| {
            let group: Vec<Evaluation> = evals.iter().filter(|e| e.method == *m).cloned().collect();
            if group.is_empty() {
                return None;
            }
            let t = table(&group);
            let counts: Vec<(usize, usize)> = group.iter().filter_map(|e| e.false_positives).collect();
            let reported: usize = counts.iter().map(|c| c.0).sum();
            let false_positive_rate = (!counts.is_empty())
                .then(|| if reported == 0 { 0.0 } else { counts.iter().map(|c| c.1).sum::<usize>() as f64 / reported as f64 });
            Some(VariantRow {
                method: *m,
                steps: m.steps().to_string(),
                heuristic: m.heuristic(),
                all: t.all,
                rows: t.rows,
                false_positive_rate,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn truth() -> TruthSpan {
        TruthSpan { start: 2.0, end: 6.0, start_band: (1.8, 2.2), end_band: (5.7, 6.1), essential: (3.0, 5.0) }
    }

    #[test]
    fn hand_made_scores() {
        let t = truth();
        let sec = (0.0, 10.0);
        // Inside both bands: error 0, viable.
        let s = score_interval(2.0, 6.0, &t, sec, &[]).unwrap();
        assert!(s.viable && s.error == 0.0);
        // Start 1.0 s early of the band (0.8 s -> 0.08), end 0.4 s late (0.3 s -> 0.03): mean 0.055.
        let s = score_interval(1.0, 6.4, &t, sec, &[]).unwrap();
        assert!((s.start_error - 0.08).abs() < 1e-12 && (s.end_error - 0.03).abs() < 1e-12);
        assert!((s.error - 0.055).abs() < 1e-12 && s.viable);
        // Misses the end of the essential span.
        let s = score_interval(2.0, 4.9, &t, sec, &[]).unwrap();
        assert!(!s.viable && !s.contains_essential);
        // Reaches into the next primitive's essential span.
        let s = score_interval(2.0, 7.5, &t, sec, &[(7.0, 8.0)]).unwrap();
        assert!(!s.viable && s.overlaps_other && s.contains_essential);
        // Touching an essential span at one point is no overlap.
        assert!(score_interval(2.0, 7.0, &t, sec, &[(7.0, 8.0)]).unwrap().viable);
        assert!(score_interval(2.0, 7.0, &t, (3.0, 3.0), &[]).is_err());
        let bad = TruthSpan { essential: (5.0, 3.0), ..t };
        assert!(score_interval(2.0, 7.0, &bad, sec, &[]).is_err());
    }

    #[test]
    fn detections_match_by_essential_overlap_and_count_false_positives() {
        let occ = |demo, start: f64| OccurrenceTruth {
            demo,
            section: (start - 2.0, start + 6.0),
            span: TruthSpan {
                start,
                end: start + 4.0,
                start_band: (start - 0.2, start + 0.2),
                end_band: (start + 3.8, start + 4.2),
                essential: (start + 1.0, start + 3.0),
            },
        };
        let truth = vec![PrimitiveTruth { primitive: "Screw".into(), occurrences: vec![occ(0, 10.0), occ(1, 20.0)] }];
        let det = |demo, start, end, eligible: Vec<usize>| Detection { primitive: "Screw".into(), demo, start, end, eligible };
        // Occurrence 0 is found (the larger overlap wins), occurrence 1 only partly.
        let chosen = vec![det(0, 11.5, 12.0, vec![0]), det(0, 10.0, 14.0, vec![0]), det(1, 21.5, 22.0, vec![1])];
        let mut all = chosen.clone();
        all.push(det(0, 30.0, 31.0, vec![0]));
        // A detection on another signal cannot stand for an occurrence it is not eligible for.
        all.push(det(1, 20.0, 24.0, vec![]));
        let e = evaluate_detections(&["Screw".to_string()], &chosen, &all, &truth).unwrap();
        assert_eq!(e.method, Method::GrammarVizAlone);
        assert_eq!(e.items.len(), 2);
        assert!(e.items[0].viable() && e.items[0].score.unwrap().error == 0.0);
        assert!(!e.items[1].viable());
        assert_eq!(e.false_positives, Some((5, 4)));
        let rows = variant_table(&[e]);
        assert!((rows[0].false_positive_rate.unwrap() - 0.8).abs() < 1e-12);
        assert_eq!(Method::try_from("grammarviz-alone".to_string()).unwrap(), Method::GrammarVizAlone);
        assert_eq!(serde_json::to_string(&Method::NarrationOnly).unwrap(), "\"narration-only\"");
    }

    #[test]
    fn table_rows_aggregate_viable_items_only() {
        let item = |p: &str, viable: bool, error: f64| ScoredItem {
            primitive: p.into(),
            occurrence: Some(0),
            score: Some(IntervalScore {
                viable,
                contains_essential: viable,
                overlaps_other: false,
                start_error: error,
                end_error: error,
                error,
            }),
        };
        let e1 = Evaluation {
            method: Variant::AbcdeDensity.into(),
            items: vec![item("Screw", true, 0.1), item("Hang", false, 0.9)],
            false_positives: None,
        };
        let e2 = Evaluation {
            method: Variant::AbcdeDensity.into(),
            items: vec![item("Screw", true, 0.3), ScoredItem { primitive: "Hang".into(), occurrence: None, score: None }],
            false_positives: None,
        };
        let t = table(&[e1.clone(), e2]);
        assert_eq!(t.rows[0].primitive, "Screw");
        assert_eq!((t.rows[0].viable, t.rows[0].total), (2, 2));
        assert!((t.rows[0].error_mean - 0.2).abs() < 1e-12);
        assert!((t.rows[0].error_sd - 0.02f64.sqrt()).abs() < 1e-12);
        assert_eq!((t.rows[1].viable, t.rows[1].total, t.rows[1].error_mean), (0, 2, 0.0));
        assert_eq!((t.all.viable, t.all.total), (2, 4));
        assert!((t.all.viable_fraction() - 0.5).abs() < 1e-12);
        let v = variant_table(&[e1]);
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].steps, "A,B,C,D,E");
    }
}
