//! The world-backed checks the learners' traits need — the moving object's collision and swept
//! motion against a frozen scene ([`SceneFeasibility`], the TSR learner's and CBiRRT's
//! `Feasibility`) — and the perturbed scenes skills are tried in (the hub moved and turned, a
//! box beside it, the table moved with what lies on it).

use crate::error::Result;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use slhap_learning::tsr::Feasibility;
use slhap_sim::query::{CollisionScene, Exclusions};
use slhap_sim::scene::{SceneObject, ShapeSpec};
use slhap_sim::{ObjectId, ObjectKind, Scene, World};

/// A scene change for transfer experiments.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Perturbation {
    /// Move the reference object's hub by this much (m) in x.
    pub hub_shift: f64,
    /// Turn it about its axis (rad).
    pub hub_turn: f64,
    /// Put a box obstacle beside it.
    pub obstacle: bool,
    /// Move the table, with what lies on it, by this much (m) in x and y.
    pub table_shift: [f64; 2],
}

impl Perturbation {
    /// The named scene changes of `slhap plan-bench --perturb`: `none`; `moved` (the hub 10 cm
    /// along x and turned 30°); `obstacle` (a box beside it); `both`. `None` for another name.
    pub fn named(name: &str) -> Option<Perturbation> {
        let moved = Perturbation { hub_shift: 0.10, hub_turn: 30f64.to_radians(), ..Perturbation::default() };
        Some(match name {
            "none" => Perturbation::default(),
            "moved" => moved,
            "obstacle" => Perturbation { obstacle: true, ..Perturbation::default() },
            "both" => Perturbation { obstacle: true, ..moved },
            _ => return None,
        })
    }
}

/// The world of `scene` with perturbation `p` applied to the hub of
/// `reference` (the reference itself if it is a hub, else its parent):
/// a box obstacle 20 cm beside the hub, the hub shifted in x and turned; the table moved with
/// the objects that lie on it.
pub fn perturbed_world(scene: &Scene, reference: ObjectId, p: &Perturbation) -> Result<World> {
    let mut scene = scene.clone();
    if p.table_shift != [0.0; 2] {
        let shift = Vector3::new(p.table_shift[0], p.table_shift[1], 0.0);
        let on: Vec<usize> = scene.of_kind(ObjectKind::Table).into_iter().flat_map(|t| on_table(&scene, t)).collect();
        for i in on {
            scene.objects[i].pose.translation.vector += shift;
        }
    }
    let hub = match scene.get(reference).kind {
        ObjectKind::Hub => reference,
        _ => scene.get(reference).parent.unwrap_or(reference),
    };
    if p.obstacle {
        let h = scene.get(hub).pose;
        let at = h * nalgebra::Point3::new(0.0, 0.20, 0.0);
        scene.objects.push(SceneObject {
            name: "obstacle".into(),
            kind: ObjectKind::Obstacle,
            pose: Isometry3::translation(at.x, at.y, 0.0),
            parent: None,
            parts: Vec::new(),
            shape: ShapeSpec::Box { size: [0.10, 0.10, 0.25], mass: None },
            friction: 0.5,
            color: [0.7, 0.25, 0.25],
        });
    }
    let mut world = World::new(&scene)?;
    if p.hub_shift != 0.0 || p.hub_turn != 0.0 {
        let h = world.object_pose(hub);
        let moved = Isometry3::from_parts(
            Translation3::from(h.translation.vector + Vector3::new(p.hub_shift, 0.0, 0.0)),
            UnitQuaternion::from_euler_angles(0.0, 0.0, p.hub_turn) * h.rotation,
        );
        world.move_fixed_object(hub, &moved)?;
    }
    Ok(world)
}

/// Table `table` and the loose objects (no parent) whose origin is over its top, as indices.
fn on_table(scene: &Scene, table: ObjectId) -> Vec<usize> {
    let t = scene.get(table);
    let ShapeSpec::Box { size, .. } = t.shape else {
        return vec![table.0];
    };
    let mut out = vec![table.0];
    for (i, o) in scene.objects.iter().enumerate() {
        let local = t.pose.inverse() * nalgebra::Point3::from(o.pose.translation.vector);
        let over = local.x.abs() <= size[0] / 2.0 && local.y.abs() <= size[1] / 2.0 && local.z >= size[2] - 1e-3;
        if i != table.0 && o.parent.is_none() && o.is_dynamic() && over {
            out.push(i);
        }
    }
    out
}

/// Feasibility of the moving object from the sim's queries.
pub struct SceneFeasibility {
    /// The frozen collision scene.
    pub scene: CollisionScene,
}

impl Feasibility for SceneFeasibility {
    fn pose_free(&self, pose: &Isometry3<f64>) -> bool {
        !self.scene.collides(pose)
    }
    fn motion_free(&self, from: &Isometry3<f64>, to: &Isometry3<f64>) -> bool {
        self.scene.motion_free(from, to)
    }
}

/// The feasibility checker of a case's planning world.
pub fn feasibility(world: &World, target: ObjectId) -> Result<SceneFeasibility> {
    Ok(SceneFeasibility { scene: world.collision_scene(target, &Exclusions { robot: true, ..Default::default() })? })
}
