//! Plans: sequences of primitive calls with the initial state they start
//! from. Built in: `main1`, `main2`, `nut`, `tire` (seed 001 sec. VI, on the
//! tire mockup) and `rotate4` (the four-hub car); any other plan comes from
//! a TOML or JSON file.

use super::state::{Place, PreconditionError, SymbolicState};
use super::{Primitive, PrimitiveCall};
use crate::scene::{ObjectKind, Scene};
use serde::Deserialize;

/// A placement a plan starts from, different from the scene file's.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub enum Placement {
    /// This nut starts seated on this stud.
    Seated {
        /// The nut.
        nut: String,
        /// The stud.
        stud: String,
    },
    /// This tire starts hung on this hub.
    Hung {
        /// The tire.
        tire: String,
        /// The hub.
        hub: String,
    },
}

/// A plan.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Plan {
    /// Its name.
    pub name: String,
    /// The scene it is written for (`tire_mockup`, ...), if it says.
    pub scene: Option<String>,
    /// The primitives, in order.
    pub steps: Vec<PrimitiveCall>,
    /// Placements applied to the scene before the first step.
    pub initial: Vec<Placement>,
}

/// A plan file could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The file is not a valid plan document.
    #[error("{file}: {message}")]
    Format {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
    /// No built-in plan has that name.
    #[error("no built-in plan `{0}`; expected main1, main2, nut, tire or rotate4 (or a .toml/.json plan file)")]
    Unknown(String),
    /// A step's preconditions fail in the scene.
    #[error("plan `{plan}`: {error}")]
    Precondition {
        /// The plan.
        plan: String,
        /// The failing step.
        error: PreconditionError,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanFile {
    name: String,
    #[serde(default)]
    scene: Option<String>,
    #[serde(rename = "step")]
    steps: Vec<StepFile>,
    #[serde(default)]
    initial: InitialFile,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StepFile {
    primitive: String,
    target: String,
    reference: String,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct InitialFile {
    #[serde(default)]
    seated: Vec<SeatedFile>,
    #[serde(default)]
    hung: Vec<HungFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SeatedFile {
    nut: String,
    stud: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HungFile {
    tire: String,
    hub: String,
}

fn call(p: Primitive, target: &str, reference: &str) -> PrimitiveCall {
    PrimitiveCall { primitive: p, target: target.into(), reference: reference.into() }
}

impl Plan {
    /// The names of the built-in plans.
    pub const BUILTIN: [&'static str; 5] = ["main1", "main2", "nut", "tire", "rotate4"];

    /// The plans of the default dataset ([`DEFAULT_PLANS`]), in that order.
    pub fn default_plans() -> Result<Vec<Plan>, PlanError> {
        DEFAULT_PLANS.iter().map(|p| Plan::builtin(p)).collect()
    }

    /// A built-in plan by name.
    pub fn builtin(name: &str) -> Result<Plan, PlanError> {
        use Primitive::*;
        let (t, tab, l, r) = ("tire", "table", "left hub", "right hub");
        let (ls, rs) = ("left hub stud 1", "right hub stud 1");
        let steps = match name {
            // Mount the wheel with one nut, move it to the other hub, unmount.
            "main1" => vec![
                call(PickUpTire, t, tab),
                call(Hang, t, l),
                call(PickUpNut, "nut 1", tab),
                call(Screw, "nut 1", ls),
                call(Unscrew, "nut 1", ls),
                call(PutDownNut, "nut 1", tab),
                call(Unhang, t, l),
                call(Hang, t, r),
                call(PickUpNut, "nut 2", tab),
                call(Screw, "nut 2", rs),
                call(Unscrew, "nut 2", rs),
                call(PutDownNut, "nut 2", tab),
                call(Unhang, t, r),
                call(PutDownTire, t, tab),
            ],
            // The nut is stored on a stud of the other hub.
            "main2" => vec![
                call(PickUpTire, t, tab),
                call(Hang, t, l),
                call(Unscrew, "nut 1", rs),
                call(Screw, "nut 1", ls),
                call(Unscrew, "nut 1", ls),
                call(Screw, "nut 1", rs),
                call(Unhang, t, l),
                call(PutDownTire, t, tab),
            ],
            "nut" => vec![call(PickUpNut, "nut 3", tab), call(PutDownNut, "nut 3", tab)],
            "tire" => vec![call(PickUpTire, t, tab), call(PutDownTire, t, tab)],
            "rotate4" => return Ok(rotate4()),
            other => return Err(PlanError::Unknown(other.to_string())),
        };
        let initial = if name == "main2" { vec![Placement::Seated { nut: "nut 1".into(), stud: rs.into() }] } else { Vec::new() };
        Ok(Plan { name: name.into(), scene: Some("tire_mockup".into()), steps, initial })
    }

    /// Parses a plan file (TOML, or JSON when the name ends in `.json`).
    pub fn from_text(text: &str, file: &str) -> Result<Plan, PlanError> {
        let fmt = |message: String| PlanError::Format { file: file.to_string(), message };
        let raw: PlanFile = if file.ends_with(".json") {
            serde_json::from_str(text).map_err(|e| fmt(format!("line {}: {e}", e.line())))?
        } else {
            toml::from_str(text).map_err(|e| {
                let line = e.span().map(|s| crate::scene::line_of_offset(text, s.start));
                fmt(match line {
                    Some(l) => format!("line {l}: {}", e.message()),
                    None => e.message().to_string(),
                })
            })?
        };
        let mut steps = Vec::with_capacity(raw.steps.len());
        for (i, s) in raw.steps.iter().enumerate() {
            let p = Primitive::parse(&s.primitive).ok_or_else(|| {
                fmt(format!(
                    "step {}: unknown primitive `{}`; expected one of {}",
                    i + 1,
                    s.primitive,
                    Primitive::ALL.map(|p| p.name()).join(", ")
                ))
            })?;
            steps.push(call(p, &s.target, &s.reference));
        }
        if steps.is_empty() {
            return Err(fmt("a plan needs at least one step".into()));
        }
        let mut initial: Vec<Placement> = raw.initial.seated.into_iter().map(|s| Placement::Seated { nut: s.nut, stud: s.stud }).collect();
        initial.extend(raw.initial.hung.into_iter().map(|h| Placement::Hung { tire: h.tire, hub: h.hub }));
        Ok(Plan { name: raw.name, scene: raw.scene, steps, initial })
    }

    /// Loads a plan: a built-in name, or a path to a `.toml` or `.json` file.
    pub fn load(name_or_path: &str) -> Result<Plan, PlanError> {
        if Plan::BUILTIN.contains(&name_or_path) {
            return Plan::builtin(name_or_path);
        }
        if name_or_path.ends_with(".toml") || name_or_path.ends_with(".json") {
            let text = std::fs::read_to_string(name_or_path)
                .map_err(|e| PlanError::Format { file: name_or_path.into(), message: format!("cannot read: {e}") })?;
            return Plan::from_text(&text, name_or_path);
        }
        Err(PlanError::Unknown(name_or_path.into()))
    }

    /// The symbolic start state of this plan in `scene`.
    pub fn initial_state(&self, scene: &Scene) -> Result<SymbolicState, PlanError> {
        let mut s = SymbolicState::from_scene(scene);
        let bad = |reason: String| PlanError::Precondition {
            plan: self.name.clone(),
            error: PreconditionError { step: 0, call: call(Primitive::PickUpNut, "-", "-"), reason },
        };
        for p in &self.initial {
            match p {
                Placement::Seated { nut, stud } => {
                    if scene.object(nut).map(|o| o.kind) != Some(ObjectKind::Nut)
                        || scene.object(stud).map(|o| o.kind) != Some(ObjectKind::Stud)
                    {
                        return Err(bad(format!("initial placement: `{nut}` on `{stud}` needs a nut and a stud of the scene")));
                    }
                    s.places.insert(nut.clone(), Place::Stud(stud.clone()));
                }
                Placement::Hung { tire, hub } => {
                    if scene.object(tire).map(|o| o.kind) != Some(ObjectKind::Tire)
                        || scene.object(hub).map(|o| o.kind) != Some(ObjectKind::Hub)
                    {
                        return Err(bad(format!("initial placement: `{tire}` on `{hub}` needs a tire and a hub of the scene")));
                    }
                    s.places.insert(tire.clone(), Place::Hub(hub.clone()));
                }
            }
        }
        Ok(s)
    }

    /// Checks every step's preconditions in `scene`; returns the state
    /// before each step and after the last.
    pub fn check(&self, scene: &Scene) -> Result<Vec<SymbolicState>, PlanError> {
        let mut s = self.initial_state(scene)?;
        let mut states = vec![s.clone()];
        for (i, c) in self.steps.iter().enumerate() {
            s.apply(scene, i + 1, c).map_err(|error| PlanError::Precondition { plan: self.name.clone(), error })?;
            states.push(s.clone());
        }
        Ok(states)
    }
}

/// The four-hub tire rotation: front tires to the rear hubs and back.
fn rotate4() -> Plan {
    use Primitive::*;
    let hubs = ["front left hub", "front right hub", "rear left hub", "rear right hub"];
    let tires = ["tire 1", "tire 2", "tire 3", "tire 4"];
    // Where each tire goes: front <-> rear on the same side.
    let dest = [2usize, 3, 0, 1];
    let mut steps = Vec::new();
    let mut nut = 1;
    let mut nuts_of = vec![Vec::new(); 4];
    for (h, nuts) in nuts_of.iter_mut().enumerate() {
        for k in 1..=3 {
            nuts.push((format!("nut {nut}"), format!("{} stud {k}", hubs[h])));
            nut += 1;
        }
    }
    // Take every tire off (nuts to the table, tire to the table).
    for h in 0..4 {
        for (n, s) in &nuts_of[h] {
            steps.push(call(Unscrew, n, s));
            steps.push(call(PutDownNut, n, "table"));
        }
        steps.push(call(Unhang, tires[h], hubs[h]));
        steps.push(call(PutDownTire, tires[h], "table"));
    }
    // Hang each tire on its new hub and bolt it with that hub's nuts.
    for h in 0..4 {
        let to = dest[h];
        steps.push(call(PickUpTire, tires[h], "table"));
        steps.push(call(Hang, tires[h], hubs[to]));
        for (k, (n, _)) in nuts_of[to].iter().enumerate() {
            steps.push(call(PickUpNut, n, "table"));
            steps.push(call(Screw, n, &format!("{} stud {}", hubs[to], k + 1)));
        }
    }
    Plan { name: "rotate4".into(), scene: Some("car_four_hubs".into()), steps, initial: Vec::new() }
}

/// The plans of the default dataset, in the order a user's recordings are sorted (seed 001 sec. VI).
pub const DEFAULT_PLANS: [&str; 4] = ["main1", "main2", "nut", "tire"];
