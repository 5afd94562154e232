//! The two baselines Table II is read against (seed 001 sec. III): what narration alone gives,
//! and what GrammarViz gives without narration.
//!
//! - [`narration_only`]: each occurrence runs from its utterance's onset to the next utterance's
//!   onset. If narration marked primitives for free this rule would already be right; the
//!   algorithm has to beat it to earn its steps.
//! - [`grammarviz_alone`]: steps A–B over the whole recordings, without narration sections. The
//!   signal of a primitive is the hand's distance to each reference object the plan gives it, over
//!   each whole demonstration (one signal per demonstration and reference, spacers between); the
//!   sweep's motifs are every rule that does not touch a spacer (no count or section filter: there
//!   is no narration to count with), and the motif reported is the densest (the rule-density
//!   curve of GrammarViz, averaged over the motif's occurrences). Every motif occurrence of the
//!   sweep is a claimed instance, so its false-positive rate can be measured (`evaluate`).

use rayon::prelude::*;

use super::concat::{Concatenated, Occurrence, PrimitiveOccurrences};
use super::error::IdentifyError;
use super::evaluate::{Detection, Pick};
use super::narrated::{HAND_FRAME, NarratedInput};
use super::pipeline::IdentifyConfig;
use super::ranking::{Heuristic, NetUtility, density_histogram, rank};
use super::rules::RuleMotif;
use super::sweep::sweep;
use crate::track::clean_track;
use slhap_sim::demonstration::Demonstration;

/// The narration-only rule: one pick per occurrence of `input`.
pub fn narration_only(input: &NarratedInput) -> Vec<Pick> {
    input
        .problems
        .iter()
        .zip(&input.narrated)
        .flat_map(|(p, occs)| {
            occs.iter().enumerate().map(move |(k, o)| Pick {
                primitive: p.primitive.clone(),
                occurrence: Some(k),
                interval: Some(o.narrated),
            })
        })
        .collect()
}

/// What GrammarViz alone reports for one primitive.
#[derive(Debug, Clone, PartialEq)]
pub struct UnnarratedMotifs {
    /// The primitive.
    pub primitive: String,
    /// The densest motif's occurrences.
    pub chosen: Vec<Detection>,
    /// Every motif occurrence of the sweep (distinct motifs).
    pub all: Vec<Detection>,
}

/// GrammarViz alone on the demonstrations of `input` (see the module docs). `demos` are the
/// recordings `input` was cut from, in the same order.
pub fn grammarviz_alone(
    demos: &[&Demonstration],
    input: &NarratedInput,
    config: &IdentifyConfig,
) -> Result<Vec<UnnarratedMotifs>, IdentifyError> {
    config.sweep.validate()?;
    input
        .problems
        .par_iter()
        .zip(&input.narrated)
        .map(|(p, occs)| {
            // One whole-recording signal per (demonstration, reference) of the primitive.
            let mut signals: Vec<(usize, String, Vec<usize>)> = Vec::new();
            for (k, o) in occs.iter().enumerate() {
                match signals.iter_mut().find(|(d, r, _)| *d == o.demo && *r == o.call.reference) {
                    Some(s) => s.2.push(k),
                    None => signals.push((o.demo, o.call.reference.clone(), vec![k])),
                }
            }
            let mut occurrences = Vec::with_capacity(signals.len());
            for (d, reference, _) in &signals {
                let demo = demos.get(*d).ok_or_else(|| IdentifyError::argument("demos", format!("a demonstration {d}")))?;
                let missing = |name: &str| IdentifyError::argument(format!("demonstration {d}"), format!("a tracked `{name}` frame"));
                let hand = clean_track(demo, demo.frame_index(HAND_FRAME).ok_or_else(|| missing(HAND_FRAME))?);
                let r = clean_track(demo, demo.frame_index(reference).ok_or_else(|| missing(reference))?);
                let (mut times, mut values) = (Vec::new(), Vec::new());
                for (k, f) in demo.frames.iter().enumerate() {
                    if let (Some(h), Some(o)) = (hand[k], r[k]) {
                        times.push(f.time);
                        values.push((h.translation.vector - o.translation.vector).norm());
                    }
                }
                occurrences.push(Occurrence { demo: *d, times, values, step: None });
            }
            let whole = PrimitiveOccurrences { primitive: p.primitive.clone(), occurrences };
            let concat = Concatenated::build(&whole, config.sweep.max_window(), config.sample_period)?;
            let keep = |m: &RuleMotif| {
                !m.spans.is_empty() && m.spans.iter().all(|s| !s.is_empty() && s.end <= concat.values.len() && !concat.touches_spacer(*s))
            };
            let runs = sweep(&concat.values, &config.sweep, &keep)?;
            let density = density_histogram(concat.values.len(), &runs);
            let ranked = rank(&concat, &runs, Heuristic::Density, &density, NetUtility::MotifMean);
            let detect = |c: &super::ranking::Candidate| -> Vec<Detection> {
                c.spans
                    .iter()
                    .filter_map(|s| concat.locate(*s))
                    .map(|(sec, start, end)| Detection {
                        primitive: p.primitive.clone(),
                        demo: signals[sec].0,
                        start,
                        end,
                        eligible: signals[sec].2.clone(),
                    })
                    .collect()
            };
            Ok(UnnarratedMotifs {
                primitive: p.primitive.clone(),
                chosen: ranked.first().map(detect).unwrap_or_default(),
                all: ranked.iter().flat_map(detect).collect(),
            })
        })
        .collect()
}
