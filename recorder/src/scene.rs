//! The scene's shapes as one `/scene` message: a `foxglove.SceneUpdate` with one
//! frame-locked entity per frame that has shapes (cubes, cylinders and spheres, lifetime 0). The
//! entity's `slhap.shapes` metadata keeps each shape's id and place in the original list,
//! so the reader gives back exactly the `VisualShape`s that were written.

use crate::layout::SCENE_SHAPES_KEY;
use crate::time::timestamp;
use foxglove::messages::{
    Color, CubePrimitive, CylinderPrimitive, Duration, KeyValuePair, Pose, Quaternion, SceneEntity, SceneUpdate, SpherePrimitive, Vector3,
};
use foxglove::{Decode, Encode};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use serde::{Deserialize, Serialize};
use slhap_sim::demonstration::{VisualKind, VisualShape};

/// One entry of an entity's `slhap.shapes` list.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ShapeTag {
    /// Position of the shape in `Demonstration::visuals`.
    order: usize,
    /// The shape's id.
    id: String,
}

fn pose_msg(p: &Isometry3<f64>) -> Pose {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    Pose { position: Some(Vector3 { x: t.x, y: t.y, z: t.z }), orientation: Some(Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }) }
}

fn color_msg(c: [f32; 4]) -> Color {
    Color { r: f64::from(c[0]), g: f64::from(c[1]), b: f64::from(c[2]), a: f64::from(c[3]) }
}

fn check_shape(s: &VisualShape) -> Result<(), String> {
    let t = s.pose.translation.vector;
    let q = s.pose.rotation.quaternion();
    let numbers_ok = t.iter().chain(q.coords.iter()).all(|v| v.is_finite())
        && s.color.iter().all(|c| c.is_finite())
        && match &s.kind {
            VisualKind::Cube { size } => size.iter().all(|v| v.is_finite() && *v >= 0.0),
            VisualKind::Cylinder { diameter, height } => diameter.is_finite() && height.is_finite() && *diameter >= 0.0 && *height >= 0.0,
            VisualKind::Sphere { diameter } => diameter.is_finite() && *diameter >= 0.0,
        };
    if numbers_ok { Ok(()) } else { Err(format!("shape `{}` of frame `{}` has a non-finite or negative number", s.id, s.frame)) }
}

/// Encodes the scene of `visuals`, logged at `log_time`, into `buf` (cleared first).
pub(crate) fn encode_scene(buf: &mut Vec<u8>, visuals: &[VisualShape], log_time: u64) -> Result<(), String> {
    let stamp = timestamp(log_time);
    // Frames in order of their first shape; each keeps its cube, cylinder and sphere tags
    // apart so the tag list can read cubes first, then cylinders, then spheres.
    let mut entities: Vec<(SceneEntity, [Vec<ShapeTag>; 3])> = Vec::new();
    for (order, s) in visuals.iter().enumerate() {
        check_shape(s)?;
        let k = match entities.iter().position(|(e, _)| e.frame_id == s.frame) {
            Some(k) => k,
            None => {
                let e = SceneEntity {
                    timestamp: Some(stamp),
                    frame_id: s.frame.clone(),
                    id: s.frame.clone(),
                    lifetime: Some(Duration::new(0, 0)),
                    frame_locked: true,
                    ..Default::default()
                };
                entities.push((e, Default::default()));
                entities.len() - 1
            }
        };
        let (e, tags) = &mut entities[k];
        let tag = ShapeTag { order, id: s.id.clone() };
        match s.kind {
            VisualKind::Cube { size } => {
                e.cubes.push(CubePrimitive {
                    pose: Some(pose_msg(&s.pose)),
                    size: Some(Vector3 { x: size[0], y: size[1], z: size[2] }),
                    color: Some(color_msg(s.color)),
                });
                tags[0].push(tag);
            }
            VisualKind::Cylinder { diameter, height } => {
                e.cylinders.push(CylinderPrimitive {
                    pose: Some(pose_msg(&s.pose)),
                    size: Some(Vector3 { x: diameter, y: diameter, z: height }),
                    bottom_scale: 1.0,
                    top_scale: 1.0,
                    color: Some(color_msg(s.color)),
                });
                tags[1].push(tag);
            }
            VisualKind::Sphere { diameter } => {
                e.spheres.push(SpherePrimitive {
                    pose: Some(pose_msg(&s.pose)),
                    size: Some(Vector3 { x: diameter, y: diameter, z: diameter }),
                    color: Some(color_msg(s.color)),
                });
                tags[2].push(tag);
            }
        }
    }
    let mut update = SceneUpdate { deletions: Vec::new(), entities: Vec::with_capacity(entities.len()) };
    for (mut e, tags) in entities {
        let tags: Vec<ShapeTag> = tags.into_iter().flatten().collect();
        let value = serde_json::to_string(&tags).map_err(|e| e.to_string())?;
        e.metadata.push(KeyValuePair { key: SCENE_SHAPES_KEY.to_string(), value });
        update.entities.push(e);
    }
    buf.clear();
    update.encode(buf).map_err(|e| format!("protobuf encoding failed: {e}"))
}

fn pose_of(p: Option<Pose>, what: &str) -> Result<Isometry3<f64>, String> {
    let Some(Pose { position: Some(t), orientation: Some(r) }) = p else {
        return Err(format!("{what} lacks its pose"));
    };
    let q = nalgebra::Quaternion::new(r.w, r.x, r.y, r.z);
    if (q.norm() - 1.0).abs() > 1e-6 {
        return Err(format!("{what} has an orientation of norm {}, not a unit quaternion", q.norm()));
    }
    // new_unchecked keeps the stored components bit for bit.
    Ok(Isometry3::from_parts(Translation3::new(t.x, t.y, t.z), UnitQuaternion::new_unchecked(q)))
}

fn color_of(c: Option<Color>, what: &str) -> Result<[f32; 4], String> {
    let c = c.ok_or_else(|| format!("{what} lacks its color"))?;
    Ok([c.r as f32, c.g as f32, c.b as f32, c.a as f32])
}

/// Decodes a `/scene` message logged at `log_time` back into the shapes, in their
/// original order.
pub(crate) fn decode_scene(data: &[u8], log_time: u64) -> Result<Vec<VisualShape>, String> {
    let update = SceneUpdate::decode(data).map_err(|e| format!("not a foxglove.SceneUpdate: {e}"))?;
    let mut shapes: Vec<(usize, VisualShape)> = Vec::new();
    for e in update.entities {
        let ns = e.timestamp.map(|s| s.total_nanos());
        if ns != Some(log_time) {
            return Err(format!("entity `{}` has timestamp {ns:?} ns but the log time is {log_time} ns", e.id));
        }
        let tags_json = e
            .metadata
            .iter()
            .find(|kv| kv.key == SCENE_SHAPES_KEY)
            .ok_or_else(|| format!("entity `{}` has no `{SCENE_SHAPES_KEY}` metadata", e.id))?;
        let tags: Vec<ShapeTag> =
            serde_json::from_str(&tags_json.value).map_err(|err| format!("entity `{}`: bad `{SCENE_SHAPES_KEY}`: {err}", e.id))?;
        if tags.len() != e.cubes.len() + e.cylinders.len() + e.spheres.len() {
            return Err(format!(
                "entity `{}` tags {} shapes but has {} cubes, {} cylinders and {} spheres",
                e.id,
                tags.len(),
                e.cubes.len(),
                e.cylinders.len(),
                e.spheres.len()
            ));
        }
        // The primitives in the tags' order: cubes, then cylinders, then spheres.
        let prims = e
            .cubes
            .into_iter()
            .map(|c| ("cube", c.pose, c.color, c.size))
            .chain(e.cylinders.into_iter().map(|c| ("cylinder", c.pose, c.color, c.size)))
            .chain(e.spheres.into_iter().map(|c| ("sphere", c.pose, c.color, c.size)));
        for (tag, (name, pose, color, size)) in tags.into_iter().zip(prims) {
            let what = format!("{name} `{}`", tag.id);
            let size = size.ok_or_else(|| format!("{what} lacks its size"))?;
            let kind = match name {
                "cube" => VisualKind::Cube { size: [size.x, size.y, size.z] },
                "cylinder" if size.x != size.y => {
                    return Err(format!("{what} has an elliptic base ({} x {}), which the layout does not use", size.x, size.y));
                }
                "cylinder" => VisualKind::Cylinder { diameter: size.x, height: size.z },
                _ if size.x != size.y || size.x != size.z => {
                    return Err(format!("{what} is an ellipsoid ({} x {} x {}), which the layout does not use", size.x, size.y, size.z));
                }
                _ => VisualKind::Sphere { diameter: size.x },
            };
            let shape =
                VisualShape { frame: e.frame_id.clone(), pose: pose_of(pose, &what)?, color: color_of(color, &what)?, id: tag.id, kind };
            shapes.push((tag.order, shape));
        }
    }
    shapes.sort_by_key(|(order, _)| *order);
    for (i, (order, s)) in shapes.iter().enumerate() {
        if *order != i {
            return Err(format!("shape `{}` has order {order}, expected {i} (orders must be 0, 1, 2, ... without gaps)", s.id));
        }
    }
    Ok(shapes.into_iter().map(|(_, s)| s).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3 as V3;

    fn shape(frame: &str, id: &str, kind: VisualKind, z: f64) -> VisualShape {
        VisualShape {
            frame: frame.into(),
            id: id.into(),
            kind,
            pose: Isometry3::new(V3::new(0.0, 0.0, z), V3::new(0.1, 0.0, 0.3)),
            color: [0.1, 0.2, 0.3, 0.6],
        }
    }

    #[test]
    fn shapes_round_trip_in_their_original_order() {
        // Interleaved frames and kinds: the order must survive the grouping by entity.
        let visuals = vec![
            shape("nut 1", "nut 1/hex", VisualKind::Cylinder { diameter: 0.02, height: 0.01 }, 0.005),
            shape("table", "table/box", VisualKind::Cube { size: [1.0, 0.5, 0.75] }, 0.375),
            shape("nut 1", "nut 1/marker", VisualKind::Cube { size: [0.001, 0.001, 0.001] }, 0.02),
            shape("tire", "tire/disc", VisualKind::Cylinder { diameter: 0.3, height: 0.02 }, 0.01),
            shape("nut 1", "nut 1/ball", VisualKind::Sphere { diameter: 0.04 }, 0.0),
        ];
        let mut buf = Vec::new();
        encode_scene(&mut buf, &visuals, 42).unwrap();
        let update = SceneUpdate::decode(buf.as_slice()).unwrap();
        assert_eq!(update.entities.len(), 3);
        assert_eq!(update.entities[0].spheres.len(), 1);
        assert_eq!(update.entities[0].spheres[0].size.unwrap().z, 0.04);
        let nut = &update.entities[0];
        assert_eq!((nut.frame_id.as_str(), nut.cubes.len(), nut.cylinders.len()), ("nut 1", 1, 1));
        assert!(nut.frame_locked);
        assert_eq!(nut.lifetime.map(|d| (d.sec(), d.nsec())), Some((0, 0)));
        assert_eq!(nut.cylinders[0].size.unwrap().x, 0.02);
        assert_eq!((nut.cylinders[0].bottom_scale, nut.cylinders[0].top_scale), (1.0, 1.0));
        assert_eq!(nut.cylinders[0].color.unwrap().a, f64::from(0.6f32));
        assert_eq!(decode_scene(&buf, 42).unwrap(), visuals);
        assert!(decode_scene(&buf, 43).unwrap_err().contains("log time is 43 ns"));
    }

    #[test]
    fn an_empty_scene_is_an_empty_update() {
        let mut buf = Vec::new();
        encode_scene(&mut buf, &[], 0).unwrap();
        assert_eq!(decode_scene(&buf, 0).unwrap(), Vec::new());
    }

    #[test]
    fn bad_shapes_are_named() {
        let mut buf = Vec::new();
        let bad = shape("nut 1", "nut 1/hex", VisualKind::Cylinder { diameter: -1.0, height: 0.01 }, 0.0);
        assert_eq!(
            encode_scene(&mut buf, &[bad], 0).unwrap_err(),
            "shape `nut 1/hex` of frame `nut 1` has a non-finite or negative number"
        );
    }
}
