//! Collision geometry of scene objects, built by hand in world units (mm):
//! exact primitives where parry has them, convex pieces with exact
//! clearances for the hollow parts.

mod nut;
mod polygon;
mod stud;
mod tire;

use crate::scene::ShapeSpec;
use crate::units::S;
use rapier3d::math::{Pose, Vector};
use rapier3d::prelude::SharedShape;

pub(crate) use stud::z_cylinder;

/// One collider of an object: its shape and pose in the object's frame (mm),
/// and its mass in kg where the object is dynamic.
#[derive(Clone)]
pub struct ColliderPart {
    /// The shape (a compound for hollow parts).
    pub shape: SharedShape,
    /// Pose in the object's frame, in mm.
    pub pose: Pose,
    /// Mass of this collider (kg) for dynamic objects.
    pub mass: Option<f64>,
}

fn single(pose: Pose, shape: SharedShape, mass: Option<f64>) -> ColliderPart {
    ColliderPart { shape, pose, mass }
}

/// The pieces as one collider: the piece itself if there is one, a compound of several, and
/// none for no pieces (parry refuses an empty compound).
fn compound(pieces: Vec<(Pose, SharedShape)>, mass: Option<f64>) -> Option<ColliderPart> {
    match pieces.len() {
        0 => None,
        1 => pieces.into_iter().next().map(|(pose, shape)| single(pose, shape, mass)),
        _ => Some(ColliderPart { shape: SharedShape::compound(pieces), pose: Pose::IDENTITY, mass }),
    }
}

/// The colliders of an object of shape `spec`, in its frame (of a shape that
/// [`try_collider_parts`] refuses, the pieces that build).
pub fn collider_parts(spec: &ShapeSpec) -> Vec<ColliderPart> {
    build(spec).0
}

/// The colliders of an object of shape `spec`, or why its convex pieces do not all build: a
/// nut or stud so thin for its height that a piece degenerates (found by fuzzing: a nut 6 m
/// tall and 17 mm across left parry an empty compound, and it panicked).
pub fn try_collider_parts(spec: &ShapeSpec) -> Result<Vec<ColliderPart>, String> {
    match build(spec) {
        (parts, None) => Ok(parts),
        (_, Some(problem)) => Err(problem),
    }
}

/// The colliders of `spec` and, if some piece did not build, why.
fn build(spec: &ShapeSpec) -> (Vec<ColliderPart>, Option<String>) {
    let s = S as f32;
    let whole = |parts: Vec<ColliderPart>| (parts, None);
    match spec {
        ShapeSpec::Floor { size } => {
            // A 100 mm slab whose top face is the floor's frame.
            let (hx, hy) = ((size[0] as f32) * s / 2.0, (size[1] as f32) * s / 2.0);
            whole(vec![single(Pose::from_translation(Vector::new(0.0, 0.0, -50.0)), SharedShape::cuboid(hx, hy, 50.0), None)])
        }
        ShapeSpec::Box { size, mass } => {
            let h = [(size[0] as f32) * s / 2.0, (size[1] as f32) * s / 2.0, (size[2] as f32) * s / 2.0];
            whole(vec![single(Pose::from_translation(Vector::new(0.0, 0.0, h[2])), SharedShape::cuboid(h[0], h[1], h[2]), *mass)])
        }
        ShapeSpec::Cylinder { diameter, length, mass } => {
            let (p, sh) = z_cylinder(diameter * S / 2.0, 0.0, length * S);
            whole(vec![single(p, sh, *mass)])
        }
        ShapeSpec::Hub { flange_diameter, flange_thickness, stand_diameter, stand_length } => {
            let t = flange_thickness * S;
            let (p, sh) = z_cylinder(flange_diameter * S / 2.0, -t, 0.0);
            let mut v = vec![single(p, sh, None)];
            if *stand_length > 0.0 {
                let (p, sh) = z_cylinder(stand_diameter * S / 2.0, -t - stand_length * S, -t);
                v.push(single(p, sh, None));
            }
            whole(v)
        }
        ShapeSpec::Stud { diameter, length, chamfer } => {
            let pieces = stud::stud_parts(*diameter, *length, *chamfer);
            let expected = if *chamfer > 0.0 { 2 } else { 1 };
            let problem = (pieces.len() < expected)
                .then(|| format!("the stud's chamfer does not build ({chamfer} m on {diameter} m across, {length} m long)"));
            (compound(pieces, None).into_iter().collect(), problem)
        }
        ShapeSpec::Nut(n) => {
            let pieces = nut::nut_parts(n);
            let problem = (pieces.len() < nut::WEDGES).then(|| {
                format!(
                    "{} of the nut's {} wedges degenerate (height {} m beside {} m across flats); expected the proportions of a nut",
                    nut::WEDGES - pieces.len(),
                    nut::WEDGES,
                    n.height,
                    n.across_flats
                )
            });
            (compound(pieces, Some(n.mass)).into_iter().collect(), problem)
        }
        ShapeSpec::Tire(t) => {
            let parts = tire::tire_parts(t);
            let problem = parts
                .iter()
                .any(|(pieces, _)| pieces.is_empty())
                .then(|| "a part of the tire (disc, ring or knob) has no volume".to_string());
            (parts.into_iter().filter_map(|(pieces, mass)| compound(pieces, Some(mass))).collect(), problem)
        }
        ShapeSpec::Frame => whole(Vec::new()),
    }
}
