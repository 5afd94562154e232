//! The hierarchy of a recorded demonstration: its narration parsed with the grammar against the
//! scene the recording carries, the state its plan starts in (the plan's own where it is built
//! in, else the scene's), and the HTN a simulated teacher teaches from it
//! ([`learn_from_narration`]).

use super::catalog::ObjectCatalog;
use super::learner::LearnError;
use super::narrated::{NarratedSession, learn_from_narration};
use super::state::{SceneState, StateError};
use rand::SeedableRng;
use slhap_sim::Scene;
use slhap_sim::demonstration::Demonstration;
use slhap_sim::task::{Plan, PrimitiveCall, SymbolicState, parse_narration};

/// Why a recording's hierarchy cannot be learned.
#[derive(Debug, Clone, thiserror::Error)]
pub enum RecordingError {
    /// The recording does not give what learning needs (a scene, a parsable narration, a state).
    #[error("{label}: {message}")]
    Input {
        /// The recording.
        label: String,
        /// What is wrong and what was expected.
        message: String,
    },
    /// The learner refused the narration.
    #[error("{label}: {source}")]
    Learn {
        /// The recording.
        label: String,
        /// The learner's error.
        source: LearnError,
    },
}

/// The symbolic start state of a scene, for the learner.
pub fn scene_state(scene: &Scene, catalog: &ObjectCatalog) -> Result<SceneState, StateError> {
    SceneState::from_symbolic(catalog, &SymbolicState::from_scene(scene))
}

/// The narrated primitives of a demonstration (`label` names it in errors), parsed with the
/// narration grammar, and the state its plan starts in.
pub fn narrated_calls(demo: &Demonstration, label: &str) -> Result<(ObjectCatalog, SceneState, Vec<PrimitiveCall>), RecordingError> {
    let input = |message: String| RecordingError::Input { label: label.to_string(), message };
    let scene = demo.attached_scene(label).map_err(|e| input(e.to_string()))?;
    let catalog = ObjectCatalog::from_scene(&scene);
    let objects = catalog.narration_objects();
    let mut calls = Vec::new();
    for u in &demo.narration {
        calls.push(parse_narration(&u.text, &objects).map_err(|e| input(format!("utterance at {:.2} s \"{}\": {e}", u.onset, u.text)))?);
    }
    if calls.is_empty() {
        return Err(input("the recording has no narration; expected narrated primitives".into()));
    }
    // The plan's own start state where it is built in (main2 keeps a nut on a stud), else the
    // scene's.
    let symbolic = match Plan::builtin(&demo.meta.plan) {
        Ok(plan) => plan.check(&scene).map_err(|e| input(e.to_string()))?.into_iter().next().unwrap_or_default(),
        Err(_) => SymbolicState::from_scene(&scene),
    };
    let state = SceneState::from_symbolic(&catalog, &symbolic).map_err(|e| input(format!("start state: {e}")))?;
    Ok((catalog, state, calls))
}

/// Learns an HTN from the narration of `demo` (`label` names it in errors) with a simulated
/// teacher who accepts each suggestion with probability `accept` (in [0, 1]), seeded by `seed`.
pub fn learn_narrated(
    demo: &Demonstration,
    label: &str,
    accept: f64,
    seed: u64,
) -> Result<(ObjectCatalog, NarratedSession), RecordingError> {
    if !(0.0..=1.0).contains(&accept) {
        return Err(RecordingError::Input {
            label: label.to_string(),
            message: format!("accept {accept}: expected a probability in [0, 1]"),
        });
    }
    let (catalog, state, calls) = narrated_calls(demo, label)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let s = learn_from_narration(&catalog, &state, &calls, accept, &mut rng)
        .map_err(|source| RecordingError::Learn { label: label.to_string(), source })?;
    Ok((catalog, s))
}
