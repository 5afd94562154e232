//! A frozen copy of the world's geometry for planners: the obstacles (every
//! collider except the moving object's and those the caller excludes), split
//! into convex pieces in a bounding-volume hierarchy, and the moving
//! object's own pieces. It owns its shapes (shared, reference-counted), so
//! it is `Send + Sync` and planners can query it from many threads without
//! touching the world.

use crate::geometry::ColliderPart;
use crate::units::{len_from_world, len_to_world, pose_from_world, pose_to_world};
use crate::world::Owner;
use nalgebra::{Isometry3, UnitQuaternion};
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier3d::parry::partitioning::{Bvh, BvhBuildStrategy};
use rapier3d::parry::query::{self, NonlinearRigidMotion};
use rapier3d::prelude::SharedShape;

/// A convex obstacle piece in the world (mm).
#[derive(Clone)]
struct Obstacle {
    pose: Pose,
    shape: SharedShape,
    owner: Owner,
}

/// A convex piece of the moving object, in the object's frame (mm).
#[derive(Clone)]
struct MovingPiece {
    local: Pose,
    shape: SharedShape,
}

/// The result of a collision query: who is hit and how deep.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// The obstacle's owner.
    pub owner: Owner,
    /// Penetration depth (m).
    pub depth: f64,
}

/// Frozen geometry for collision, distance and swept-motion queries of one
/// moving object.
#[derive(Clone)]
pub struct CollisionScene {
    obstacles: Vec<Obstacle>,
    bvh: Bvh,
    moving: Vec<MovingPiece>,
    /// Radius (mm) of the moving object's bounding sphere about its origin.
    moving_radius: f32,
    /// Penetration (m) up to which two shapes still count as apart.
    pub tolerance: f64,
}

fn flatten(shape: &SharedShape, pose: Pose, out: &mut Vec<(Pose, SharedShape)>) {
    if let Some(c) = shape.as_compound() {
        for (local, sub) in c.shapes() {
            flatten(sub, pose * *local, out);
        }
    } else {
        out.push((pose, shape.clone()));
    }
}

impl CollisionScene {
    /// Builds a scene from obstacle colliders (world pose in mm, shape,
    /// owner) and the moving object's collider parts.
    pub(crate) fn new(obstacles: impl IntoIterator<Item = (Pose, SharedShape, Owner)>, moving: &[ColliderPart], tolerance: f64) -> Self {
        let mut pieces = Vec::new();
        for (pose, shape, owner) in obstacles {
            let mut flat = Vec::new();
            flatten(&shape, pose, &mut flat);
            pieces.extend(flat.into_iter().map(|(pose, shape)| Obstacle { pose, shape, owner }));
        }
        let aabbs: Vec<Aabb> = pieces.iter().map(|o| o.shape.compute_aabb(&o.pose)).collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        let mut mv = Vec::new();
        for part in moving {
            let mut flat = Vec::new();
            flatten(&part.shape, part.pose, &mut flat);
            mv.extend(flat.into_iter().map(|(local, shape)| MovingPiece { local, shape }));
        }
        let moving_radius = mv
            .iter()
            .map(|p| {
                let b = p.shape.compute_local_bounding_sphere();
                p.local.transform_point(b.center).length() + b.radius
            })
            .fold(0.0f32, f32::max);
        CollisionScene { obstacles: pieces, bvh, moving: mv, moving_radius, tolerance }
    }

    /// The same scene with each obstacle moved by `delta(owner)` (a world-frame transform in
    /// metres, applied on the left of its pose) where that gives one: the obstacles where the
    /// robot believes them to be, their shapes unchanged.
    pub fn moved(&self, delta: impl Fn(Owner) -> Option<Isometry3<f64>>) -> CollisionScene {
        let mut out = self.clone();
        let mut any = false;
        for o in &mut out.obstacles {
            if let Some(d) = delta(o.owner) {
                o.pose = pose_to_world(&(d * pose_from_world(&o.pose)));
                any = true;
            }
        }
        if any {
            let aabbs: Vec<Aabb> = out.obstacles.iter().map(|o| o.shape.compute_aabb(&o.pose)).collect();
            out.bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        }
        out
    }

    /// Number of convex obstacle pieces.
    pub fn obstacle_pieces(&self) -> usize {
        self.obstacles.len()
    }

    fn candidates<'a>(&'a self, aabb: Aabb) -> impl Iterator<Item = &'a Obstacle> + 'a {
        self.bvh.leaves(move |n| n.aabb().intersects(&aabb)).map(move |i| &self.obstacles[i as usize])
    }

    /// The deepest penetration of the moving object at `pose` (m, SI) into
    /// any obstacle, if deeper than the tolerance.
    pub fn collision(&self, pose: &Isometry3<f64>) -> Option<Hit> {
        let p = pose_to_world(pose);
        let tol = len_to_world(self.tolerance);
        let mut worst: Option<(f32, Owner)> = None;
        for m in &self.moving {
            let mp = p * m.local;
            let aabb = m.shape.compute_aabb(&mp);
            for o in self.candidates(aabb) {
                let depth = super::piece_depth(
                    &super::Piece { pose: mp, shape: m.shape.as_ref(), aabb },
                    &super::Piece { pose: o.pose, shape: o.shape.as_ref(), aabb },
                );
                if depth > tol && worst.is_none_or(|(d, _)| depth > d) {
                    worst = Some((depth, o.owner));
                }
            }
        }
        worst.map(|(d, owner)| Hit { owner, depth: len_from_world(d) })
    }

    /// The deepest contact of the moving object at `pose` (world units,
    /// mm): depth and the direction (unit, world) that moves it out.
    fn deepest_contact(&self, p: &Pose) -> Option<(f32, Vector)> {
        let mut worst: Option<(f32, Vector)> = None;
        for m in &self.moving {
            let mp = *p * m.local;
            let aabb = m.shape.compute_aabb(&mp);
            for o in self.candidates(aabb) {
                if let Ok(Some(c)) = query::contact(&mp, m.shape.as_ref(), &o.pose, o.shape.as_ref(), 0.0) {
                    let depth = -c.dist;
                    if depth > 0.0 && worst.is_none_or(|(d, _)| depth > d) {
                        // normal1 points from the moving piece to the obstacle.
                        worst = Some((depth, -c.normal1));
                    }
                }
            }
        }
        worst
    }

    /// The nearest collision-free pose found by pushing the object out of
    /// its deepest contact, repeatedly (at most 20 pushes): for cleaning
    /// motion-capture noise that puts a resting part inside its support.
    /// `None` when the object cannot be freed that way.
    pub fn push_out(&self, pose: &Isometry3<f64>) -> Option<Isometry3<f64>> {
        let mut p = pose_to_world(pose);
        let tol = len_to_world(self.tolerance);
        for _ in 0..20 {
            match self.deepest_contact(&p) {
                Some((depth, n)) if depth > tol * 0.5 => p.translation += n * (depth + tol * 0.2),
                _ => return Some(crate::units::pose_from_world(&p)),
            }
        }
        None
    }

    /// Whether the moving object at `pose` collides (deeper than the
    /// tolerance) with an obstacle.
    pub fn collides(&self, pose: &Isometry3<f64>) -> bool {
        let p = pose_to_world(pose);
        let tol = len_to_world(self.tolerance);
        self.moving.iter().any(|m| {
            let mp = p * m.local;
            let aabb = m.shape.compute_aabb(&mp);
            self.candidates(aabb).any(|o| match query::contact(&mp, m.shape.as_ref(), &o.pose, o.shape.as_ref(), 0.0) {
                Ok(Some(c)) => -c.dist > tol,
                _ => false,
            })
        })
    }

    /// Signed distance (m) from the moving object at `pose` to the nearest
    /// obstacle within `max_distance`: positive when apart, negative by the
    /// penetration depth; `max_distance` when nothing is that close.
    pub fn signed_distance(&self, pose: &Isometry3<f64>, max_distance: f64) -> f64 {
        let p = pose_to_world(pose);
        let reach = len_to_world(max_distance);
        let mut best = reach;
        for m in &self.moving {
            let mp = p * m.local;
            let aabb = m.shape.compute_aabb(&mp).loosened(reach);
            for o in self.candidates(aabb) {
                if let Ok(Some(c)) = query::contact(&mp, m.shape.as_ref(), &o.pose, o.shape.as_ref(), reach) {
                    best = best.min(c.dist);
                }
            }
        }
        len_from_world(best)
    }

    /// Whether the straight SE(3) motion from `from` to `to` (translation of
    /// the object's origin interpolated linearly, rotation about it at a
    /// constant rate: the same path as slerp) penetrates an obstacle deeper
    /// than the tolerance. Returns the fraction of the motion at the first
    /// such point.
    ///
    /// Pairs that start apart are swept with parry's nonlinear shape cast
    /// (conservative advancement) up to their first contact; from a contact
    /// (a part resting on, or sliding along, a surface) the motion goes on
    /// by conservative advancement of the signed distance plus the
    /// tolerance, so grazing is allowed and a motion that slides from a
    /// contact into a surface is caught. (parry's cast alone ignores a pair
    /// that starts in contact and first separates; that missed paths that
    /// slid into a stud.) Not sampled at points: the step is bounded by the
    /// fastest point's speed.
    pub fn motion_hit(&self, from: &Isometry3<f64>, to: &Isometry3<f64>) -> Option<f64> {
        let p0 = pose_to_world(from);
        let p1 = pose_to_world(to);
        let linvel = p1.translation - p0.translation;
        let dq: UnitQuaternion<f64> = to.rotation * from.rotation.inverse();
        let sa = dq.scaled_axis();
        let angvel = Vector::new(sa.x as f32, sa.y as f32, sa.z as f32);
        // Swept bound: both end boxes, grown by how far a rotating point can
        // bow outwards from the chord (r·(1 − cos(θ/2)) <= r·θ²/8).
        let theta = dq.angle() as f32;
        let bow = self.moving_radius * (theta * theta / 8.0).min(1.0) + 0.01;
        // Bound on any point's displacement over the whole motion (mm).
        let travel = linvel.length() + theta * self.moving_radius;
        let tol = len_to_world(self.tolerance);
        let mut min_t: Option<f32> = None;
        for m in &self.moving {
            let a0 = m.shape.compute_aabb(&(p0 * m.local));
            let a1 = m.shape.compute_aabb(&(p1 * m.local));
            let swept = a0.merged(&a1).loosened(bow);
            // The piece moves with the object: rotation about the object's
            // origin, i.e. about the piece-local point L⁻¹·0.
            let start = p0 * m.local;
            let local_center = m.local.inverse_transform_point(Vector::ZERO);
            let motion = NonlinearRigidMotion::new(start, local_center, linvel, angvel);
            for o in self.candidates(swept) {
                let still = NonlinearRigidMotion::constant_position(o.pose);
                let d0 = match query::contact(&start, m.shape.as_ref(), &o.pose, o.shape.as_ref(), 0.0) {
                    Ok(Some(c)) => c.dist,
                    _ => f32::MAX,
                };
                if d0 < -tol {
                    return Some(0.0);
                }
                let touch = if d0 <= 0.0 {
                    0.0
                } else {
                    match query::cast_shapes_nonlinear(&motion, m.shape.as_ref(), &still, o.shape.as_ref(), 0.0, 1.0, true) {
                        Ok(Some(hit)) => hit.time_of_impact,
                        _ => continue,
                    }
                };
                if min_t.is_some_and(|x| touch >= x) {
                    continue;
                }
                if let Some(t) = advance_in_contact(&motion, m.shape.as_ref(), o, touch, travel, tol) {
                    if min_t.is_none_or(|x| t < x) {
                        min_t = Some(t);
                    }
                }
            }
        }
        min_t.map(|t| t as f64)
    }

    /// Whether the straight motion from `from` to `to` is free of collisions.
    pub fn motion_free(&self, from: &Isometry3<f64>, to: &Isometry3<f64>) -> bool {
        self.motion_hit(from, to).is_none()
    }
}

/// Conservative advancement of `g(t) = signed distance + tol` from time `t`
/// (where the piece touches the obstacle) to the end of the motion: each
/// step moves no point further than `g` (and at least `tol / 2`, so a
/// contact kept all along costs at most `2·travel / tol` steps and can
/// overshoot into a surface by at most `tol / 2`). Returns the time where
/// the penetration first exceeds `tol`.
fn advance_in_contact(
    motion: &NonlinearRigidMotion,
    shape: &dyn rapier3d::parry::shape::Shape,
    o: &Obstacle,
    mut t: f32,
    travel: f32,
    tol: f32,
) -> Option<f32> {
    if travel <= 0.0 {
        return None;
    }
    // Beyond this distance (mm) the pair is far apart for this motion.
    let reach = travel.max(1.0);
    let max_steps = (4.0 * travel / tol).ceil() as usize + 16;
    for _ in 0..max_steps {
        let pose = motion.position_at_time(t);
        let d = match query::contact(&pose, shape, &o.pose, o.shape.as_ref(), reach) {
            Ok(Some(c)) => c.dist,
            _ => reach,
        };
        let g = d + tol;
        if g < 0.0 {
            return Some(t);
        }
        if t >= 1.0 {
            return None;
        }
        t = (t + g.max(tol / 2.0) / travel).min(1.0);
    }
    // Cannot happen with the step floor above; count it as blocked.
    Some(t)
}
