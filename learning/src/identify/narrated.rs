//! From recorded demonstrations to identification input (seed 001 sec.
//! IV.A): each utterance is parsed with the narration grammar into a
//! primitive and its reference object and reconciled with the
//! demonstration's plan; the signal of an occurrence is the distance between
//! the hand and the reference object over its enclosing section, from the
//! onset of the previous utterance to the end of the next ("between the
//! preceding and the following narrations": people narrate concurrently, so
//! an utterance can fall anywhere in its primitive and only the neighbours'
//! utterances bound it). Outlying motion-capture samples are dropped and
//! lost markers stay lost (`track`). The ground truth, kept apart, is only
//! used to score the result.
//!
//! **Reconciliation.** Users follow a given plan (seed 001 sec. VI), which
//! the recording names. The utterances are aligned with the plan's steps in
//! order (an edit-distance alignment: a step may go unnarrated, an utterance
//! may name something the plan does not have there, one may name the right
//! primitive with a wrong object). Only utterances that say exactly what
//! their step is become occurrences; the others are reported as
//! [`Unreconciled`] and left out, while their timing still bounds their
//! neighbours' sections. A recording that names no plan is taken as
//! narrated.

use super::concat::{Occurrence, PrimitiveOccurrences};
use super::error::IdentifyError;
use super::evaluate::{OccurrenceTruth, PrimitiveTruth, TruthSpan};
use crate::track::clean_track;
use nalgebra::Isometry3;
use slhap_sim::ObjectKind;
use slhap_sim::demonstration::{Demonstration, Utterance};
use slhap_sim::task::{PrimitiveCall, parse_narration};
use std::collections::HashMap;

/// The frame name of the demonstrator's hand in recordings.
pub const HAND_FRAME: &str = "hand";

/// One narrated occurrence of a primitive in one demonstration.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NarratedOccurrence {
    /// Index of the demonstration in the input.
    pub demo: usize,
    /// Its step in the demonstration's plan (its position in the narration
    /// where the recording names no plan).
    pub index: usize,
    /// What the narration says.
    pub call: PrimitiveCall,
    /// Its enclosing section (s, s): from the onset of the previous
    /// utterance to the end of the next.
    pub section: (f64, f64),
    /// The narration-only estimate of the primitive (s, s): from its
    /// utterance's onset to the next utterance's onset.
    pub narrated: (f64, f64),
}

/// What kind of disagreement between narration and plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Disagreement {
    /// The utterance names other objects than its step.
    Arguments {
        /// What was said.
        said: PrimitiveCall,
        /// What the plan has there.
        plan: PrimitiveCall,
    },
    /// A step of the plan has no utterance.
    NotNarrated {
        /// The step.
        plan: PrimitiveCall,
    },
    /// An utterance matches no step of the plan.
    Unplanned {
        /// What was said.
        said: PrimitiveCall,
    },
}

/// A narration the plan does not confirm: left out of identification.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Unreconciled {
    /// Index of the demonstration in the input.
    pub demo: usize,
    /// The plan step concerned (`None` for an unplanned utterance).
    pub step: Option<usize>,
    /// The utterance's onset (s), if there is an utterance.
    pub onset: Option<f64>,
    /// What disagrees.
    pub disagreement: Disagreement,
    /// The same in words, naming the file, the utterance and its time.
    pub message: String,
}

/// The identification input of a set of demonstrations (one user's).
#[derive(Debug, Clone, PartialEq)]
pub struct NarratedInput {
    /// Per primitive, its occurrences' signals, in order of first appearance.
    pub problems: Vec<PrimitiveOccurrences>,
    /// The same occurrences with what the narration said.
    pub narrated: Vec<Vec<NarratedOccurrence>>,
    /// Narrations left out because the plan does not confirm them.
    pub unreconciled: Vec<Unreconciled>,
}

/// How each utterance (in onset order) lines up with the plan: `Some(step)`
/// or `None` (unplanned); and the steps no utterance stands for. An
/// edit-distance alignment: a step or an utterance left unmatched costs 1,
/// an utterance matched to a step of its primitive with other objects 1,
/// exactly what the step is 0; another primitive never matches.
pub fn align_with_plan(said: &[PrimitiveCall], plan: &[PrimitiveCall]) -> (Vec<Option<usize>>, Vec<usize>) {
    let (m, n) = (said.len(), plan.len());
    const NO: u32 = u32::MAX / 4;
    let sub = |i: usize, j: usize| {
        if said[i] == plan[j] {
            0
        } else if said[i].primitive == plan[j].primitive {
            1
        } else {
            NO
        }
    };
    let mut cost = vec![vec![0u32; n + 1]; m + 1];
    for (i, row) in cost.iter_mut().enumerate() {
        row[0] = i as u32;
    }
    for j in 0..=n {
        cost[0][j] = j as u32;
    }
    for i in 1..=m {
        for j in 1..=n {
            let diag = cost[i - 1][j - 1].saturating_add(sub(i - 1, j - 1));
            cost[i][j] = diag.min(cost[i - 1][j] + 1).min(cost[i][j - 1] + 1);
        }
    }
    let mut of_utterance = vec![None; m];
    let mut unmatched_steps = Vec::new();
    let (mut i, mut j) = (m, n);
    while i > 0 || j > 0 {
        if i > 0 && j > 0 && cost[i][j] == cost[i - 1][j - 1].saturating_add(sub(i - 1, j - 1)) {
            of_utterance[i - 1] = Some(j - 1);
            i -= 1;
            j -= 1;
        } else if j > 0 && cost[i][j] == cost[i][j - 1] + 1 {
            unmatched_steps.push(j - 1);
            j -= 1;
        } else {
            i -= 1;
        }
    }
    unmatched_steps.reverse();
    (of_utterance, unmatched_steps)
}

/// Parses every demonstration's narration, reconciles it with the plan and
/// cuts the hand-to-reference signal of every occurrence over its enclosing
/// section. `labels` name the demonstrations in errors; `objects` are the
/// scene's names and kinds for the grammar.
pub fn narrated_input(
    demos: &[&Demonstration],
    labels: &[String],
    objects: &[(String, ObjectKind)],
) -> Result<NarratedInput, IdentifyError> {
    let mut problems: Vec<PrimitiveOccurrences> = Vec::new();
    let mut narrated: Vec<Vec<NarratedOccurrence>> = Vec::new();
    let mut unreconciled = Vec::new();
    for (d, demo) in demos.iter().enumerate() {
        let label = labels.get(d).cloned().unwrap_or_else(|| format!("demonstration {d}"));
        let fail = |problem: String| IdentifyError::Narration { demo: label.clone(), problem };
        if demo.narration.is_empty() {
            return Err(fail("has no narration; identification needs one utterance per primitive".into()));
        }
        let hand_index = demo.frame_index(HAND_FRAME).ok_or_else(|| fail(format!("tracks no `{HAND_FRAME}` frame")))?;
        let (t_first, t_last) = match (demo.frames.first(), demo.frames.last()) {
            (Some(a), Some(b)) => (a.time, b.time),
            _ => return Err(fail("has no motion-capture frames".into())),
        };
        let mut utterances: Vec<Utterance> = demo.narration.clone();
        utterances.sort_by(|a, b| a.onset.total_cmp(&b.onset));
        let said: Vec<PrimitiveCall> = utterances
            .iter()
            .map(|u| {
                parse_narration(&u.text, objects)
                    .map_err(|e| fail(format!("utterance \"{}\" at {:.2} s cannot be understood: {e}", u.text, u.onset)))
            })
            .collect::<Result<_, _>>()?;
        let plan = &demo.meta.steps;
        let steps: Vec<Option<usize>> = if plan.is_empty() {
            (0..said.len()).map(Some).collect()
        } else {
            let (of_utterance, unmatched) = align_with_plan(&said, plan);
            for j in unmatched {
                unreconciled.push(Unreconciled {
                    demo: d,
                    step: Some(j),
                    onset: None,
                    disagreement: Disagreement::NotNarrated { plan: plan[j].clone() },
                    message: format!("{label}: step {} ({}) of plan {} is not narrated; left out", j + 1, plan[j], demo.meta.plan),
                });
            }
            of_utterance
        };
        let hand = clean_track(demo, hand_index);
        let mut references: HashMap<usize, Vec<Option<Isometry3<f64>>>> = HashMap::new();
        for (i, (u, call)) in utterances.iter().zip(&said).enumerate() {
            let step = match steps[i] {
                Some(j) if plan.is_empty() || plan[j] == *call => j,
                other => {
                    let (disagreement, what) = match other {
                        Some(j) => (
                            Disagreement::Arguments { said: call.clone(), plan: plan[j].clone() },
                            format!("step {} of plan {} is {}", j + 1, demo.meta.plan, plan[j]),
                        ),
                        None => (Disagreement::Unplanned { said: call.clone() }, format!("plan {} has no such step here", demo.meta.plan)),
                    };
                    unreconciled.push(Unreconciled {
                        demo: d,
                        step: other,
                        onset: Some(u.onset),
                        disagreement,
                        message: format!("{label}: utterance \"{}\" at {:.2} s says {call}, but {what}; left out", u.text, u.onset),
                    });
                    continue;
                }
            };
            let r = demo.frame_index(&call.reference).ok_or_else(|| {
                fail(format!(
                    "utterance \"{}\" at {:.2} s names reference `{}`, which the recording does not track",
                    u.text, u.onset, call.reference
                ))
            })?;
            let start = if i == 0 { t_first } else { utterances[i - 1].onset };
            let end = utterances.get(i + 1).map(|n| n.onset + n.duration).unwrap_or(t_last).min(t_last);
            if end <= start {
                return Err(fail(format!(
                    "utterance \"{}\" at {:.2} s has an empty enclosing section ({start:.2}–{end:.2} s): the recording ends before it",
                    u.text, u.onset
                )));
            }
            let next_onset = utterances.get(i + 1).map(|n| n.onset).unwrap_or(t_last).min(t_last);
            let reference = references.entry(r).or_insert_with(|| clean_track(demo, r));
            let (mut times, mut values) = (Vec::new(), Vec::new());
            for (k, f) in demo.frames.iter().enumerate().filter(|(_, f)| f.time >= start && f.time <= end) {
                if let (Some(h), Some(o)) = (hand[k], reference[k]) {
                    times.push(f.time);
                    values.push((h.translation.vector - o.translation.vector).norm());
                }
            }
            if times.len() < 10 {
                return Err(fail(format!(
                    "utterance \"{}\" at {:.2} s: its enclosing section holds {} frames",
                    u.text,
                    u.onset,
                    times.len()
                )));
            }
            let name = call.primitive.name().to_string();
            let k = match problems.iter().position(|p| p.primitive == name) {
                Some(k) => k,
                None => {
                    problems.push(PrimitiveOccurrences { primitive: name, occurrences: Vec::new() });
                    narrated.push(Vec::new());
                    problems.len() - 1
                }
            };
            problems[k].occurrences.push(Occurrence { demo: d, times, values, step: Some(step) });
            narrated[k].push(NarratedOccurrence {
                demo: d,
                index: step,
                call: call.clone(),
                section: (start, end),
                narrated: (u.onset.max(t_first), next_onset.max(u.onset.max(t_first))),
            });
        }
    }
    Ok(NarratedInput { problems, narrated, unreconciled })
}

/// The ground truth of the occurrences in `input`, for scoring: the span
/// of the demonstration's ground truth at the utterance's position.
pub fn truth_of(input: &NarratedInput, demos: &[&Demonstration]) -> Result<Vec<PrimitiveTruth>, IdentifyError> {
    let mut out = Vec::with_capacity(input.problems.len());
    for (p, occs) in input.problems.iter().zip(&input.narrated) {
        let mut occurrences = Vec::with_capacity(occs.len());
        for o in occs {
            let demo = demos.get(o.demo).ok_or_else(|| IdentifyError::truth(format!("demo {}", o.demo), "a demonstration of the input"))?;
            let g = demo.ground_truth.get(o.index).ok_or_else(|| {
                IdentifyError::truth(format!("demo {} primitive {}", o.demo, o.index), "ground truth for every narrated primitive")
            })?;
            if g.call != o.call {
                return Err(IdentifyError::truth(format!("demo {} primitive {}", o.demo, o.index), format!("{}, got {}", o.call, g.call)));
            }
            occurrences.push(OccurrenceTruth {
                demo: o.demo,
                section: o.section,
                span: TruthSpan {
                    start: g.start,
                    end: g.end,
                    start_band: (g.start_band[0], g.start_band[1]),
                    end_band: (g.end_band[0], g.end_band[1]),
                    essential: (g.essential[0], g.essential[1]),
                },
            });
        }
        out.push(PrimitiveTruth { primitive: p.primitive.clone(), occurrences });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use slhap_sim::task::Primitive;

    fn call(p: Primitive, reference: &str) -> PrimitiveCall {
        PrimitiveCall { primitive: p, target: "nut 1".into(), reference: reference.into() }
    }

    #[test]
    fn alignment_finds_skipped_wrong_and_unplanned_utterances() {
        let plan = vec![
            call(Primitive::PickUpNut, "table"),
            call(Primitive::Screw, "left hub stud 1"),
            call(Primitive::Unscrew, "left hub stud 1"),
            call(Primitive::PutDownNut, "table"),
        ];
        // Exactly as planned.
        assert_eq!(align_with_plan(&plan, &plan), (vec![Some(0), Some(1), Some(2), Some(3)], vec![]));
        // The Screw is not narrated, the Unscrew names another stud, a Hang nobody planned.
        let said = vec![
            call(Primitive::PickUpNut, "table"),
            call(Primitive::Unscrew, "left hub stud 2"),
            call(Primitive::Hang, "left hub"),
            call(Primitive::PutDownNut, "table"),
        ];
        let (of, skipped) = align_with_plan(&said, &plan);
        assert_eq!(of, vec![Some(0), Some(2), None, Some(3)]);
        assert_eq!(skipped, vec![1]);
        // Nothing said: every step skipped.
        assert_eq!(align_with_plan(&[], &plan).1, vec![0, 1, 2, 3]);
    }
}
