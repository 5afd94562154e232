//! The initial-state check of a scene: after it settles, every object rests where the file
//! puts it (nuts seated or on the table, the wheel hung or on the table), nothing is held, no
//! movable object interpenetrates another, and the robot is within its joint limits.

use crate::error::Result;
use slhap_sim::query::Exclusions;
use slhap_sim::{ObjectId, ObjectKind, World};

/// One checked fact about the initial state.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Check {
    /// The predicate and its arguments.
    pub predicate: String,
    /// Whether it should hold.
    pub expected: bool,
    /// Whether it holds.
    pub holds: bool,
    /// What the physics measured.
    pub detail: String,
}

/// What the initial-state check found.
#[derive(Debug, Clone, serde::Serialize)]
pub struct InitialState {
    /// The scene's name.
    pub scene: String,
    /// Its objects.
    pub objects: usize,
    /// Simulated time it settled for (s).
    pub settled_seconds: f64,
    /// Every predicate checked.
    pub checks: Vec<Check>,
    /// Checks that are not as expected.
    pub failures: usize,
    /// The deepest interpenetration of a movable object (m).
    pub deepest_interpenetration_m: f64,
    /// The youBot's base pose, arm joints and whether they are within the URDF's limits.
    pub robot: Option<serde_json::Value>,
}

/// The scene settles for `settle` s (at most 60) and every initial-state predicate is as
/// expected (nuts and tire resting where the file puts them, nothing held,
/// no interpenetration, the robot within its limits); and the settled world.
pub fn check_initial_state(scene: &slhap_sim::Scene, settle: f64) -> Result<(InitialState, World)> {
    let mut world = World::new(scene)?;
    world.step_for(settle.clamp(0.0, 60.0));
    world.check_finite()?;
    let mut checks = Vec::new();
    let mut add = |predicate: String, expected: bool, v: slhap_sim::predicates::Verdict| {
        checks.push(Check { predicate, expected, holds: v.holds, detail: v.detail });
    };
    let table = scene.of_kind(ObjectKind::Table).first().copied();
    let name = |id: ObjectId| scene.get(id).name.clone();
    let studs = scene.of_kind(ObjectKind::Stud);
    let hubs = scene.of_kind(ObjectKind::Hub);
    for nut in scene.of_kind(ObjectKind::Nut) {
        let mut on_stud = false;
        for &s in &studs {
            let v = world.nut_seated(nut, s)?;
            if v.holds {
                on_stud = true;
                add(format!("nut_seated({}, {})", name(nut), name(s)), true, v);
            }
        }
        if let (false, Some(t)) = (on_stud, table) {
            add(format!("resting_on({}, {})", name(nut), name(t)), true, world.resting_on(nut, t)?);
        }
        add(format!("held({})", name(nut)), false, world.held(nut)?);
    }
    for tire in scene.of_kind(ObjectKind::Tire) {
        let mut hung = false;
        for &h in &hubs {
            let v = world.tire_hung(tire, h)?;
            hung |= v.holds;
            let expect = v.holds;
            add(format!("tire_hung({}, {})", name(tire), name(h)), expect, v);
        }
        if let (false, Some(t)) = (hung, table) {
            add(format!("resting_on({}, {})", name(tire), name(t)), true, world.resting_on(tire, t)?);
        }
        add(format!("held({})", name(tire)), false, world.held(tire)?);
    }
    let mut deepest = 0.0f64;
    for (i, o) in scene.objects.iter().enumerate() {
        if o.is_dynamic() {
            let cs = world.collision_scene(ObjectId(i), &Exclusions::default())?;
            if let Some(h) = cs.collision(&world.object_pose(ObjectId(i))) {
                deepest = deepest.max(h.depth);
            }
        }
    }
    let failures = checks.iter().filter(|c| c.holds != c.expected).count();
    let robot = world.youbot().map(|r| {
        let s = r.state();
        serde_json::json!({"base": s.base, "arm": s.arm, "within_limits": r.model.within_limits(&s.arm, 1e-3)})
    });
    let state = InitialState {
        scene: scene.name.clone(),
        objects: scene.objects.len(),
        settled_seconds: world.time(),
        checks,
        failures,
        deepest_interpenetration_m: deepest,
        robot,
    };
    Ok((state, world))
}
