//! Steps A (concatenation) to E for a set of primitives, for the four variants of seed 001
//! Table II, and the per-primitive output (interval, motif, utilities, plot data).
//!
//! **What a variant outputs as "the selected trajectory".** Table II of seed 001 scores the
//! variants without step E over 234 = 9 users x 26 items, which is every primitive occurrence of
//! the four sequences (main1 14 + main2 8 + nut 2 + tire 2), while ABCDE is scored over
//! 72 = 9 x 8, one per primitive. So a variant without E outputs *every occurrence of the chosen
//! motif* (one trajectory per primitive occurrence it covers; an occurrence it misses counts as
//! not viable in the evaluation), listed best utility first; ABCDE outputs the one occurrence
//! step E picks. When a motif was found, `PrimitiveResult::selected[0]` is therefore a usable
//! single trajectory.

use std::collections::HashSet;
use std::str::FromStr;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::concat::{Concatenated, PrimitiveOccurrences, SPACER_VALUE, Section};
use super::error::IdentifyError;
use super::numerosity::NumerosityReduction;
use super::ranking::{Candidate, Heuristic, NetUtility, density_histogram, is_valid, rank};
use super::rules::{Span, sax_grammar};
use super::sax::SaxParams;
use super::selection::{SelectionCandidate, SelectionConfig, SelectionMethod, TimeInterval, select_global, select_independent};
use super::sweep::{SweepConfig, SweepRun, sweep};
use super::trajectory::{DtwBand, TrajectoryChoice, choose_trajectory};

/// The algorithm variants compared in seed 001 Table II.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Variant {
    /// Steps A, B, C with the length heuristic.
    #[serde(rename = "abc-length")]
    AbcLength,
    /// Steps A–D with the length heuristic.
    #[serde(rename = "abcd-length")]
    AbcdLength,
    /// Steps A–D with the density heuristic.
    #[serde(rename = "abcd-density")]
    AbcdDensity,
    /// Steps A–E with the density heuristic (the complete algorithm).
    #[serde(rename = "abcde-density")]
    AbcdeDensity,
}

impl Variant {
    /// All four, in Table II order.
    pub const ALL: [Variant; 4] = [Variant::AbcLength, Variant::AbcdLength, Variant::AbcdDensity, Variant::AbcdeDensity];

    /// The step C heuristic.
    pub fn heuristic(self) -> Heuristic {
        match self {
            Variant::AbcLength | Variant::AbcdLength => Heuristic::Length,
            Variant::AbcdDensity | Variant::AbcdeDensity => Heuristic::Density,
        }
    }
    /// True when step D runs.
    pub fn global_selection(self) -> bool {
        self != Variant::AbcLength
    }
    /// True when step E runs.
    pub fn trajectory_selection(self) -> bool {
        self == Variant::AbcdeDensity
    }
    /// The command-line name, e.g. `abcde-density`.
    pub fn name(self) -> &'static str {
        match self {
            Variant::AbcLength => "abc-length",
            Variant::AbcdLength => "abcd-length",
            Variant::AbcdDensity => "abcd-density",
            Variant::AbcdeDensity => "abcde-density",
        }
    }
    /// The variant of a command-line name ([`Variant::name`]).
    pub fn parse(name: &str) -> Option<Variant> {
        Variant::ALL.into_iter().find(|v| v.name() == name)
    }
    /// The steps as Table II writes them, e.g. `A,B,C,D`.
    pub fn steps(self) -> &'static str {
        match self {
            Variant::AbcLength => "A,B,C",
            Variant::AbcdLength | Variant::AbcdDensity => "A,B,C,D",
            Variant::AbcdeDensity => "A,B,C,D,E",
        }
    }
}

impl FromStr for Variant {
    type Err = IdentifyError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Variant::ALL.into_iter().find(|v| v.name() == s).ok_or_else(|| {
            IdentifyError::config("variant", format!("one of abc-length, abcd-length, abcd-density, abcde-density, got {s:?}"))
        })
    }
}

/// Everything tunable in identification.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IdentifyConfig {
    /// Step B's parameter grid and SAX settings.
    pub sweep: SweepConfig,
    /// Resampling period (s); `None` = the median sample interval of each primitive's data.
    pub sample_period: Option<f64>,
    /// Step C: also drop motifs with two occurrences in one section (see `ranking`).
    pub one_per_section: bool,
    /// Step C: how occurrence utilities are averaged (see `ranking`).
    pub net_utility: NetUtility,
    /// Step D's search limits.
    pub selection: SelectionConfig,
    /// At most this many best-ranked candidates per primitive enter step D (0 = all). Step D
    /// keeps one bit per pair of candidates, so this bounds its memory and time; 200 loses
    /// nothing measurable on synthetic data (the optimum uses candidates near the top).
    pub max_candidates: usize,
    /// Step E's DTW.
    pub dtw: DtwBand,
    /// Step D: the chosen occurrences keep the narration's order (see `selection`); off, only
    /// overlaps are excluded, as the seed states it.
    #[serde(default = "keep_order_default")]
    pub keep_order: bool,
}

fn keep_order_default() -> bool {
    true
}

impl Default for IdentifyConfig {
    fn default() -> Self {
        IdentifyConfig {
            sweep: SweepConfig::default(),
            sample_period: None,
            one_per_section: true,
            net_utility: NetUtility::PrimitiveMean,
            selection: SelectionConfig::default(),
            max_candidates: 200,
            dtw: DtwBand::Full,
            keep_order: true,
        }
    }
}

impl IdentifyConfig {
    /// The seeds' algorithm as published: no one-per-section filter, net utility averaged over
    /// the motif's own occurrences, GrammarViz's rule intervals.
    pub fn seed() -> Self {
        let mut c =
            IdentifyConfig { one_per_section: false, net_utility: NetUtility::MotifMean, keep_order: false, ..IdentifyConfig::default() };
        c.sweep.intervals = super::rules::IntervalConvention::GrammarViz;
        c
    }
}

/// Steps A and B and the density histogram of one primitive: what all variants share.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MinedPrimitive {
    /// The primitive's name.
    pub primitive: String,
    /// Its concatenated signal.
    pub concat: Concatenated,
    /// The sweep's runs with their valid motifs.
    pub runs: Vec<SweepRun>,
    /// Valid motif occurrences covering each concatenated index, over the sweep.
    pub density: Vec<u32>,
}

/// One selected trajectory: an interval of a demonstration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SelectedTrajectory {
    /// Index of the primitive occurrence (enclosing section) it lies in.
    pub occurrence: usize,
    /// Its demonstration.
    pub demo: usize,
    /// Start, in that demonstration's seconds.
    pub start: f64,
    /// End (time of the last sample), in that demonstration's seconds.
    pub end: f64,
}

/// One occurrence of the chosen motif.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotifOccurrence {
    /// Index of the primitive occurrence.
    pub occurrence: usize,
    /// Its demonstration.
    pub demo: usize,
    /// Start (s, demonstration time).
    pub start: f64,
    /// End (s, demonstration time of the last sample).
    pub end: f64,
    /// The interval in the concatenated signal.
    pub span: Span,
    /// Its step C utility.
    pub utility: f64,
}

/// The chosen motif of a primitive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotifReport {
    /// SAX parameters of the run that produced it.
    pub params: SaxParams,
    /// Numerosity reduction of the sweep.
    pub numerosity: NumerosityReduction,
    /// Rule number in that run's grammar.
    pub rule: usize,
    /// The rule's right-hand side (SAX words and sub-rules).
    pub rule_text: String,
    /// Heuristic that scored it.
    pub heuristic: Heuristic,
    /// Mean utility over its occurrences.
    pub net_utility: f64,
    /// Its occurrences, in signal order.
    pub occurrences: Vec<MotifOccurrence>,
}

/// What a plot of the concatenated signal with the motif shaded needs (seed 001 Fig. 4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlotData {
    /// Sample period of the signal (s).
    pub sample_period: f64,
    /// The concatenated signal (sections and spacers).
    pub values: Vec<f64>,
    /// Where each section lies.
    pub sections: Vec<Section>,
    /// Spacer value.
    pub spacer_value: f64,
    /// Density histogram per parameter run (valid motif occurrences per run covering a sample).
    pub density: Vec<f64>,
    /// The chosen motif's occurrences.
    pub shaded: Vec<Span>,
    /// The selected trajectory (step E's winner, or the best occurrence without E).
    pub selected: Option<Span>,
}

/// The identification of one primitive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrimitiveResult {
    /// The primitive's name.
    pub primitive: String,
    /// The selected trajectories: one with step E, every motif occurrence (best first) without.
    pub selected: Vec<SelectedTrajectory>,
    /// The chosen motif (`None` if the primitive had no valid motif compatible with the others).
    pub motif: Option<MotifReport>,
    /// Step E's details.
    pub trajectory: Option<TrajectoryChoice>,
    /// Valid motifs over the sweep (before removing duplicates).
    pub valid_motifs: usize,
    /// Distinct candidates after ranking.
    pub candidates: usize,
    /// Parameter runs of the sweep.
    pub runs: usize,
    /// Plot data.
    pub plot: PlotData,
}

/// How step D went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SelectionReport {
    /// The method that ran.
    pub method: SelectionMethod,
    /// Proven optimal over the candidates that entered step D.
    pub proven_optimal: bool,
    /// Search nodes.
    pub nodes: u64,
    /// Summed net utility of the chosen motifs.
    pub total_utility: f64,
    /// Candidates per primitive that entered step D.
    pub candidates_considered: Vec<usize>,
}

/// The output of identification for one set of primitives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identification {
    /// The variant that ran.
    pub variant: Variant,
    /// One result per primitive, in input order.
    pub primitives: Vec<PrimitiveResult>,
    /// Step D's report (method `independent` for ABC).
    pub selection: SelectionReport,
}

impl Identification {
    /// The result of a primitive by name.
    pub fn primitive(&self, name: &str) -> Option<&PrimitiveResult> {
        self.primitives.iter().find(|p| p.primitive == name)
    }
}

/// Steps A and B for every primitive (parallel), with step C's validity filter and histogram.
pub fn mine(problems: &[PrimitiveOccurrences], config: &IdentifyConfig) -> Result<Vec<MinedPrimitive>, IdentifyError> {
    if problems.is_empty() {
        return Err(IdentifyError::config("primitives", "at least one primitive"));
    }
    let mut names = HashSet::new();
    for p in problems {
        if !names.insert(p.primitive.as_str()) {
            return Err(IdentifyError::Primitive { primitive: p.primitive.clone(), expected: "a name used once".into() });
        }
    }
    config.sweep.validate()?;
    problems
        .par_iter()
        .map(|p| {
            let concat = Concatenated::build(p, config.sweep.max_window(), config.sample_period)?;
            let keep = |m: &super::rules::RuleMotif| is_valid(&concat, m, config.one_per_section);
            let runs = sweep(&concat.values, &config.sweep, &keep)?;
            let density = density_histogram(concat.values.len(), &runs);
            Ok(MinedPrimitive { primitive: p.primitive.clone(), concat, runs, density })
        })
        .collect()
}

fn selection_candidate(concat: &Concatenated, c: &Candidate, keep_order: bool) -> SelectionCandidate {
    let intervals = c
        .spans
        .iter()
        .filter_map(|s| concat.locate(*s))
        .map(|(sec, start, end)| TimeInterval {
            demo: concat.sections[sec].demo,
            start,
            end,
            step: concat.sections[sec].step.filter(|_| keep_order),
        })
        .collect();
    SelectionCandidate { utility: c.net_utility, intervals }
}

/// Steps C (ranking), D and E on mined primitives for one variant.
pub fn finish(mined: &[MinedPrimitive], config: &IdentifyConfig, variant: Variant) -> Result<Identification, IdentifyError> {
    let heuristic = variant.heuristic();
    let ranked: Vec<Vec<Candidate>> =
        mined.par_iter().map(|m| rank(&m.concat, &m.runs, heuristic, &m.density, config.net_utility)).collect();
    let considered: Vec<&[Candidate]> = ranked
        .iter()
        .map(|r| if config.max_candidates > 0 && r.len() > config.max_candidates { &r[..config.max_candidates] } else { &r[..] })
        .collect();
    let sel_cands: Vec<Vec<SelectionCandidate>> = mined
        .iter()
        .zip(&considered)
        .map(|(m, cs)| cs.iter().map(|c| selection_candidate(&m.concat, c, config.keep_order)).collect())
        .collect();
    let outcome = if variant.global_selection() { select_global(&sel_cands, &config.selection) } else { select_independent(&sel_cands) };
    let primitives = mined
        .par_iter()
        .enumerate()
        .map(|(p, m)| {
            let chosen = outcome.choice[p].map(|i| &considered[p][i]);
            primitive_result(m, chosen, ranked[p].len(), config, variant)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Identification {
        variant,
        primitives,
        selection: SelectionReport {
            method: outcome.method,
            proven_optimal: outcome.proven_optimal,
            nodes: outcome.nodes,
            total_utility: outcome.total_utility,
            candidates_considered: considered.iter().map(|c| c.len()).collect(),
        },
    })
}

fn primitive_result(
    m: &MinedPrimitive,
    chosen: Option<&Candidate>,
    candidates: usize,
    config: &IdentifyConfig,
    variant: Variant,
) -> Result<PrimitiveResult, IdentifyError> {
    let concat = &m.concat;
    let n_runs = m.runs.len().max(1) as f64;
    let mut plot = PlotData {
        sample_period: concat.sample_period,
        values: concat.values.clone(),
        sections: concat.sections.clone(),
        spacer_value: SPACER_VALUE,
        density: m.density.iter().map(|d| *d as f64 / n_runs).collect(),
        shaded: Vec::new(),
        selected: None,
    };
    let valid_motifs = m.runs.iter().map(|r| r.motifs.len()).sum();
    let mut result = PrimitiveResult {
        primitive: m.primitive.clone(),
        selected: Vec::new(),
        motif: None,
        trajectory: None,
        valid_motifs,
        candidates,
        runs: m.runs.len(),
        plot: plot.clone(),
    };
    let Some(c) = chosen else { return Ok(result) };
    let occurrences: Vec<MotifOccurrence> = c
        .spans
        .iter()
        .zip(&c.utilities)
        .filter_map(|(s, u)| {
            concat.locate(*s).map(|(sec, start, end)| MotifOccurrence {
                occurrence: concat.sections[sec].occurrence,
                demo: concat.sections[sec].demo,
                start,
                end,
                span: *s,
                utility: *u,
            })
        })
        .collect();
    // Rerun the motif's own parameter set for its rule text (deterministic, one run).
    let g = sax_grammar(&concat.values, &c.params, config.sweep.numerosity)?;
    let rule_text = if c.rule < g.grammar.rules.len() { g.rule_text(c.rule) } else { String::new() };
    let to_selected = |o: &MotifOccurrence| SelectedTrajectory { occurrence: o.occurrence, demo: o.demo, start: o.start, end: o.end };
    if variant.trajectory_selection() {
        let series: Vec<&[f64]> = occurrences.iter().map(|o| &concat.values[o.span.start..o.span.end]).collect();
        let choice = choose_trajectory(&series, config.dtw)?;
        result.selected = vec![to_selected(&occurrences[choice.winner])];
        plot.selected = Some(occurrences[choice.winner].span);
        result.trajectory = Some(choice);
    } else {
        let mut order: Vec<usize> = (0..occurrences.len()).collect();
        order.sort_by(|&a, &b| occurrences[b].utility.total_cmp(&occurrences[a].utility).then(a.cmp(&b)));
        result.selected = order.iter().map(|&i| to_selected(&occurrences[i])).collect();
        plot.selected = order.first().map(|&i| occurrences[i].span);
    }
    plot.shaded = occurrences.iter().map(|o| o.span).collect();
    result.plot = plot;
    result.motif = Some(MotifReport {
        params: c.params,
        numerosity: config.sweep.numerosity,
        rule: c.rule,
        rule_text,
        heuristic: variant.heuristic(),
        net_utility: c.net_utility,
        occurrences,
    });
    Ok(result)
}

/// Identifies every primitive of one set of demonstrations (e.g. one user's four sequences).
pub fn identify(problems: &[PrimitiveOccurrences], config: &IdentifyConfig, variant: Variant) -> Result<Identification, IdentifyError> {
    let mined = mine(problems, config)?;
    finish(&mined, config, variant)
}

/// Runs several variants sharing one sweep (for the Table II comparison).
pub fn identify_variants(
    problems: &[PrimitiveOccurrences],
    config: &IdentifyConfig,
    variants: &[Variant],
) -> Result<Vec<Identification>, IdentifyError> {
    let mined = mine(problems, config)?;
    variants.iter().map(|v| finish(&mined, config, *v)).collect()
}

/// Identifies many independent sets (e.g. every user) in parallel, results in input order:
/// the function to benchmark on a whole dataset.
pub fn identify_batch(
    sets: &[Vec<PrimitiveOccurrences>],
    config: &IdentifyConfig,
    variant: Variant,
) -> Result<Vec<Identification>, IdentifyError> {
    sets.par_iter().map(|s| identify(s, config, variant)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::identify::concat::Occurrence;

    #[test]
    fn variant_names_round_trip() {
        for v in Variant::ALL {
            assert_eq!(v.name().parse::<Variant>().unwrap(), v);
            assert_eq!(serde_json::to_string(&v).unwrap(), format!("\"{}\"", v.name()));
        }
        assert!("abcde".parse::<Variant>().is_err());
        assert_eq!(Variant::AbcdLength.steps(), "A,B,C,D");
        assert!(!Variant::AbcLength.global_selection() && Variant::AbcdeDensity.trajectory_selection());
    }

    #[test]
    fn bad_input_is_an_error_naming_it() {
        let occ = Occurrence { demo: 0, times: vec![0.0, 0.01, 0.02], values: vec![0.1, 0.2, 0.3], step: None };
        let p = |name: &str, o: Occurrence| PrimitiveOccurrences { primitive: name.into(), occurrences: vec![o] };
        let config = IdentifyConfig::default();
        let dup = [p("Screw", occ.clone()), p("Screw", occ.clone())];
        assert!(identify(&dup, &config, Variant::AbcdeDensity).unwrap_err().to_string().contains("Screw"));
        assert!(identify(&[], &config, Variant::AbcdeDensity).is_err());
        let bad = Occurrence { values: vec![0.1, 0.2], ..occ.clone() };
        let e = identify(&[p("Hang", occ), p("Unhang", bad)], &config, Variant::AbcdeDensity).unwrap_err();
        assert!(e.to_string().contains("Unhang") && e.to_string().contains("occurrence 0"), "{e}");
    }

    #[test]
    fn too_short_data_gives_no_motif_not_a_panic() {
        let occ = |demo| Occurrence { demo, times: vec![0.0, 0.01, 0.02], values: vec![0.1, 0.2, 0.3], step: None };
        let p = PrimitiveOccurrences { primitive: "Screw".into(), occurrences: vec![occ(0), occ(1)] };
        let id = identify(&[p], &IdentifyConfig::default(), Variant::AbcdeDensity).unwrap();
        assert!(id.primitives[0].motif.is_none() && id.primitives[0].selected.is_empty());
    }
}
