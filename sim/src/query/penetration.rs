//! Penetration depth between shapes, computed per convex piece in the
//! millimetre world: the independent check the tests, the scene validation
//! and the recordings use to prove that nothing passes through anything.

use crate::geometry::ColliderPart;
use crate::units::{len_from_world, pose_to_world};
use nalgebra::Isometry3;
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::bounding_volume::{Aabb, BoundingVolume};
use rapier3d::parry::query;
use rapier3d::parry::shape::Shape;

/// Depth (mm) above which a contact is re-evaluated at shifted poses: parry's
/// EPA occasionally returns one wild value on a single configuration
/// (narrow-passage.md section 1 saw 17.7 mm where the narrow phase said
/// 0.23 mm), so a deep value is the median of three evaluations 1 µm apart.
const RECHECK_DEPTH_MM: f32 = 0.1;

/// A convex piece placed in the world, with its bounding box.
pub(crate) struct Piece<'a> {
    pub pose: Pose,
    pub shape: &'a dyn Shape,
    pub aabb: Aabb,
}

/// Collects the placed pieces of a set of colliders at `pose`.
pub(crate) fn pieces<'a>(parts: &'a [ColliderPart], pose: &Pose) -> Vec<Piece<'a>> {
    let mut out = Vec::new();
    for part in parts {
        collect(part.shape.as_ref(), &(*pose * part.pose), &mut out);
    }
    out
}

fn collect<'a>(shape: &'a dyn Shape, pose: &Pose, out: &mut Vec<Piece<'a>>) {
    if let Some(c) = shape.as_compound() {
        for (local, sub) in c.shapes() {
            collect(sub.as_ref(), &(*pose * *local), out);
        }
    } else {
        out.push(Piece { pose: *pose, shape, aabb: shape.compute_aabb(pose) });
    }
}

/// Penetration depth (mm, 0 when apart or touching) of two convex pieces.
pub(crate) fn piece_depth(a: &Piece, b: &Piece) -> f32 {
    let depth = |pb: &Pose| match query::contact(&a.pose, a.shape, pb, b.shape, 0.0) {
        Ok(Some(c)) => (-c.dist).max(0.0),
        _ => 0.0,
    };
    let d = depth(&b.pose);
    if d <= RECHECK_DEPTH_MM {
        return d;
    }
    let shift = |dx: f32| Pose::from_parts(b.pose.translation + Vector::new(dx, 0.0, 0.0), b.pose.rotation);
    let mut v = [d, depth(&shift(0.001)), depth(&shift(-0.001))];
    v.sort_by(f32::total_cmp);
    v[1]
}

/// Deepest penetration (mm) between two sets of placed pieces.
pub(crate) fn max_depth(a: &[Piece], b: &[Piece]) -> f32 {
    let mut deepest = 0.0f32;
    for pa in a {
        for pb in b {
            if pa.aabb.intersects(&pb.aabb) {
                deepest = deepest.max(piece_depth(pa, pb));
            }
        }
    }
    deepest
}

/// Deepest penetration (m) between an object made of `parts_a` at `pose_a`
/// and one made of `parts_b` at `pose_b` (SI poses).
pub fn penetration_between(parts_a: &[ColliderPart], pose_a: &Isometry3<f64>, parts_b: &[ColliderPart], pose_b: &Isometry3<f64>) -> f64 {
    let a = pieces(parts_a, &pose_to_world(pose_a));
    let b = pieces(parts_b, &pose_to_world(pose_b));
    let (box_a, box_b) = (merged(&a), merged(&b));
    match (box_a, box_b) {
        (Some(x), Some(y)) if x.intersects(&y) => len_from_world(max_depth(&a, &b)),
        _ => 0.0,
    }
}

/// Every pair of objects (each its parts and SI pose) that penetrate each other, as
/// `(i, j, depth in m)` with `i < j`, in order of `(i, j)`. Each object's pieces are placed
/// once, and only pairs whose bounding boxes meet are tested (sort and sweep along x), so
/// a scene of 2,000 nuts is checked in about the time of its pieces, not of its 2 million
/// pairs.
pub fn penetrating_pairs(objects: &[(&[ColliderPart], &Isometry3<f64>)]) -> Vec<(usize, usize, f64)> {
    let placed: Vec<Vec<Piece<'_>>> = objects.iter().map(|(parts, pose)| pieces(parts, &pose_to_world(pose))).collect();
    let boxes: Vec<Option<Aabb>> = placed.iter().map(|p| merged(p)).collect();
    let mut order: Vec<usize> = (0..objects.len()).filter(|&i| boxes[i].is_some()).collect();
    let min_x = |i: usize| boxes[i].map_or(f32::INFINITY, |b| b.mins.x);
    order.sort_by(|&a, &b| min_x(a).total_cmp(&min_x(b)).then(a.cmp(&b)));
    let mut pairs = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        let Some(bi) = boxes[i] else { continue };
        for &j in &order[k + 1..] {
            let Some(bj) = boxes[j] else { continue };
            if bj.mins.x > bi.maxs.x {
                break;
            }
            if bi.intersects(&bj) {
                // In index order: parry's contact depth of a pair is not exactly symmetric.
                let (a, b) = (i.min(j), i.max(j));
                let depth = len_from_world(max_depth(&placed[a], &placed[b]));
                if depth > 0.0 {
                    pairs.push((a, b, depth));
                }
            }
        }
    }
    pairs.sort_by(|a, b| (a.0, a.1).cmp(&(b.0, b.1)));
    pairs
}

pub(crate) fn merged(p: &[Piece]) -> Option<Aabb> {
    let mut it = p.iter();
    let first = it.next()?.aabb;
    Some(it.fold(first, |acc, x| acc.merged(&x.aabb)))
}

/// Signed distance (m) between two objects: the gap when apart (searched up
/// to `max_distance`), minus the penetration depth when overlapping.
pub fn signed_distance_between(
    parts_a: &[ColliderPart],
    pose_a: &Isometry3<f64>,
    parts_b: &[ColliderPart],
    pose_b: &Isometry3<f64>,
    max_distance: f64,
) -> f64 {
    let a = pieces(parts_a, &pose_to_world(pose_a));
    let b = pieces(parts_b, &pose_to_world(pose_b));
    let reach = crate::units::len_to_world(max_distance);
    let mut best = reach;
    for pa in &a {
        for pb in &b {
            if pa.aabb.loosened(reach).intersects(&pb.aabb) {
                if let Ok(Some(c)) = query::contact(&pa.pose, pa.shape, &pb.pose, pb.shape, reach) {
                    best = best.min(c.dist);
                }
            }
        }
    }
    len_from_world(best)
}
