//! The narrator: when a person names each primitive and what they say.
//!
//! Seed 001 asks users to narrate *concurrently* and reports that "the
//! moment at which the name of the primitive is uttered may occur at an
//! unpredictable time during the primitive's demonstration", so narration
//! is "only a rough estimate of the beginning and the end" (sec. III). The
//! narrator therefore places every utterance after the motion is known, at
//! the user's habitual point of the primitive plus a per-utterance jitter,
//! and keeps only what speech itself requires: utterances in plan order,
//! one at a time, a breath between two. A slow or late speaker's utterance
//! runs into the next primitive's motion; nothing keeps an utterance inside
//! its own primitive. A speaker who falls behind catches up as people do:
//! an utterance that would push the next one past the end of that one's
//! primitive is spoken faster (up to [`FASTEST_WORDS_PER_SECOND`]), so
//! names do not drift a whole primitive late over a long plan. The
//! distributions are listed in the crate README.

use super::record::{NarrationTruth, NoiseParams, Utterance};
use super::user::UserStyle;
use crate::scene::ObjectKind;
use crate::task::{PrimitiveCall, phrasings, render_narration};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// When one primitive happened (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Timing {
    /// The hand set off for it.
    pub transition_start: f64,
    /// Its core began.
    pub core_start: f64,
    /// Its core ended.
    pub core_end: f64,
}

/// Seconds per unit of narration phase before the transition starts.
const LEAD_SECONDS_PER_PHASE: f64 = 1.0;
/// The phase of one utterance is kept in this range (see [`onset_at_phase`]).
pub(crate) const PHASE_RANGE: (f64, f64) = (-1.2, 1.85);
/// Pause between two utterances (s): a breath.
const BREATH: (f64, f64) = (0.1, 0.35);
/// The fastest a hurried speaker names a primitive (words per second).
pub(crate) const FASTEST_WORDS_PER_SECOND: f64 = 4.5;
/// A speaker who is behind starts naming a primitive at the latest this long
/// before its core ends (s), speeding up the previous utterance to make room.
const LATEST_BEFORE_END: f64 = 0.3;

/// The time at narration phase `phase` of a primitive: phase 0 is the
/// start of its transition and 1 the start of its core, linearly between;
/// from 1 to 2 the core, linearly (1.5: half done); below 0, one second per
/// unit before the transition.
pub(crate) fn onset_at_phase(t: &Timing, phase: f64) -> f64 {
    if phase < 0.0 {
        t.transition_start + phase * LEAD_SECONDS_PER_PHASE
    } else if phase < 1.0 {
        t.transition_start + phase * (t.core_start - t.transition_start)
    } else {
        t.core_start + (phase - 1.0) * (t.core_end - t.core_start)
    }
}

/// Narrates `calls` performed at `timings`: the utterances in time order
/// and, per call, what its narration got wrong. `objects` are the scene's
/// names and kinds (a wrong reference is another object of the right
/// kind; where there is none the utterance is skipped instead).
pub(crate) fn narrate(
    calls: &[PrimitiveCall],
    timings: &[Timing],
    user: &UserStyle,
    noise: &NoiseParams,
    objects: &[(String, ObjectKind)],
    rng: &mut ChaCha8Rng,
) -> (Vec<Utterance>, Vec<NarrationTruth>) {
    let mut utterances: Vec<Utterance> = Vec::with_capacity(calls.len());
    let mut truths = Vec::with_capacity(calls.len());
    // The previous utterance's words, onset and breath, while it may still be hurried.
    let mut last: Option<(f64, f64, f64)> = None;
    for (call, t) in calls.iter().zip(timings) {
        // A fixed number of draws per utterance, whatever is chosen.
        let z_phase: f64 = StandardNormal.sample(&mut *rng);
        let z_seconds: f64 = StandardNormal.sample(&mut *rng);
        let u_breath: f64 = rng.random_range(0.0..1.0);
        let u_mistake: f64 = rng.random_range(0.0..1.0);
        let u_kind: f64 = rng.random_range(0.0..1.0);
        let u_which: f64 = rng.random_range(0.0..1.0);
        let u_rate: f64 = rng.random_range(0.0..1.0);
        let k = user.pick_phrasing(rng, phrasings(call.primitive).len());
        let mut said = call.clone();
        let truth = if u_mistake < noise.misnarration_rate {
            let others: Vec<&String> = objects
                .iter()
                .filter(|(n, kind)| *kind == call.primitive.reference_kind() && *n != call.reference)
                .map(|(n, _)| n)
                .collect();
            if u_kind < 0.5 && !others.is_empty() {
                let name = others[((u_which * others.len() as f64) as usize).min(others.len() - 1)].clone();
                said.reference = name.clone();
                NarrationTruth::WrongReference { said: name }
            } else {
                NarrationTruth::Skipped
            }
        } else {
            NarrationTruth::Spoken
        };
        let phase = (user.narration_phase + user.narration_spread * z_phase).clamp(PHASE_RANGE.0, PHASE_RANGE.1);
        let wanted = onset_at_phase(t, phase) + z_seconds * noise.narration_jitter / 2.0;
        if truth != NarrationTruth::Skipped {
            let text = render_narration(&said, k).unwrap_or_else(|_| said.to_string());
            let words = text.split_whitespace().count() as f64;
            let rate = user.speech_rate * (0.85 + 0.3 * u_rate);
            let duration = words / rate + 0.15;
            let latest = t.core_end - LATEST_BEFORE_END;
            let mut free_at = 0.0f64;
            if let (Some((w, onset, breath)), Some(prev)) = (last, utterances.last_mut()) {
                let natural = onset + prev.duration + breath;
                if natural > latest.max(wanted) {
                    // Behind: say the previous one faster, as far as speech allows.
                    let hurried = (w / FASTEST_WORDS_PER_SECOND + 0.15).min(prev.duration);
                    prev.duration = (latest.max(wanted) - breath - onset).clamp(hurried, prev.duration);
                }
                free_at = onset + prev.duration + breath;
            }
            let onset = wanted.max(free_at).max(0.0);
            last = Some((words, onset, BREATH.0 + u_breath * (BREATH.1 - BREATH.0)));
            utterances.push(Utterance { text, call: said, onset, duration });
        }
        truths.push(truth);
    }
    (utterances, truths)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::task::Primitive;
    use rand::SeedableRng;

    fn timing(k: usize) -> Timing {
        let t0 = 4.0 * k as f64;
        Timing { transition_start: t0, core_start: t0 + 1.0, core_end: t0 + 3.5 }
    }

    #[test]
    fn phases_map_onto_the_primitive() {
        let t = timing(1);
        assert_eq!(onset_at_phase(&t, -1.0), 3.0);
        assert_eq!(onset_at_phase(&t, 0.5), 4.5);
        assert_eq!(onset_at_phase(&t, 1.5), 6.25);
    }

    #[test]
    fn utterances_keep_plan_order_never_overlap_and_record_mistakes() {
        let scene = crate::Scene::default_scene().unwrap();
        let objects = scene.names_and_kinds();
        let calls: Vec<PrimitiveCall> = (0..40)
            .map(|i| PrimitiveCall {
                primitive: if i % 2 == 0 { Primitive::Screw } else { Primitive::PickUpNut },
                target: "nut 1".into(),
                reference: if i % 2 == 0 { "left hub stud 1".into() } else { "table".into() },
            })
            .collect();
        let timings: Vec<Timing> = (0..40).map(timing).collect();
        let mut user = UserStyle::draw(1, 0);
        user.narration_phase = 1.5;
        user.speech_rate = 1.5;
        let noise = NoiseParams { misnarration_rate: 0.3, ..NoiseParams::default() };
        let (u, truth) = narrate(&calls, &timings, &user, &noise, &objects, &mut ChaCha8Rng::seed_from_u64(3));
        assert_eq!(truth.len(), 40);
        let skipped = truth.iter().filter(|t| **t == NarrationTruth::Skipped).count();
        let wrong: Vec<&NarrationTruth> = truth.iter().filter(|t| matches!(t, NarrationTruth::WrongReference { .. })).collect();
        assert_eq!(u.len(), 40 - skipped);
        assert!(skipped > 0 && !wrong.is_empty(), "{truth:?}");
        for w in u.windows(2) {
            assert!(w[1].onset >= w[0].onset + w[0].duration + BREATH.0 - 1e-12);
            let words = w[0].text.split_whitespace().count() as f64;
            assert!(w[0].duration >= words / FASTEST_WORDS_PER_SECOND + 0.15 - 1e-12);
        }
        // A slow, late speaker runs into the next primitive.
        let spoken: Vec<usize> = (0..40).filter(|&i| truth[i] != NarrationTruth::Skipped).collect();
        let late = u.iter().zip(&spoken).filter(|(x, i)| x.onset + x.duration > timings[**i].core_end + 0.5).count();
        assert!(late > 0);
        for (x, i) in u.iter().zip(&spoken) {
            if let NarrationTruth::WrongReference { said } = &truth[*i] {
                assert_eq!(&x.call.reference, said);
                assert_ne!(said, &calls[*i].reference);
                assert_eq!(calls[*i].primitive, Primitive::Screw, "only studs have another of their kind");
            }
        }
    }
}
