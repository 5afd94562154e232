//! Simple shapes (boxes and cylinders) that draw a scene in a viewer such
//! as Foxglove: one set per object frame and per robot link.

use super::record::{VisualKind, VisualShape};
use crate::scene::{Scene, ShapeSpec};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use urdf_rs::Geometry;

fn rgba(c: [f32; 3]) -> [f32; 4] {
    [c[0], c[1], c[2], 1.0]
}

fn z_at(z: f64) -> Isometry3<f64> {
    Isometry3::translation(0.0, 0.0, z)
}

/// The shapes of every object (frame = object name), of every robot link
/// (frame = link name) and of the hand (frame `hand`).
pub fn scene_visuals(scene: &Scene) -> Vec<VisualShape> {
    let mut v = Vec::new();
    for o in &scene.objects {
        let mut add = |id: &str, kind: VisualKind, pose: Isometry3<f64>, color: [f32; 4]| {
            v.push(VisualShape { frame: o.name.clone(), id: format!("{}/{id}", o.name), kind, pose, color });
        };
        let c = rgba(o.color);
        match &o.shape {
            ShapeSpec::Floor { size } => add("slab", VisualKind::Cube { size: [size[0], size[1], 0.01] }, z_at(-0.005), c),
            ShapeSpec::Box { size, .. } => add("box", VisualKind::Cube { size: *size }, z_at(size[2] / 2.0), c),
            ShapeSpec::Cylinder { diameter, length, .. } => {
                add("cylinder", VisualKind::Cylinder { diameter: *diameter, height: *length }, z_at(length / 2.0), c)
            }
            ShapeSpec::Hub { flange_diameter, flange_thickness, stand_diameter, stand_length } => {
                add(
                    "flange",
                    VisualKind::Cylinder { diameter: *flange_diameter, height: *flange_thickness },
                    z_at(-flange_thickness / 2.0),
                    c,
                );
                if *stand_length > 0.0 {
                    add(
                        "stand",
                        VisualKind::Cylinder { diameter: *stand_diameter, height: *stand_length },
                        z_at(-flange_thickness - stand_length / 2.0),
                        c,
                    );
                }
            }
            ShapeSpec::Stud { diameter, length, .. } => {
                add("post", VisualKind::Cylinder { diameter: *diameter, height: *length }, z_at(length / 2.0), c)
            }
            ShapeSpec::Nut(n) => {
                add("hex", VisualKind::Cylinder { diameter: n.across_flats * 1.1547, height: n.height }, z_at(n.height / 2.0), c)
            }
            ShapeSpec::Frame => {}
            ShapeSpec::Tire(t) => {
                add(
                    "disc",
                    VisualKind::Cylinder { diameter: t.disc_diameter, height: t.disc_thickness },
                    z_at(t.disc_thickness / 2.0),
                    [0.55, 0.56, 0.6, 1.0],
                );
                add(
                    "ring",
                    VisualKind::Cylinder { diameter: t.ring_outer_diameter, height: t.ring_width },
                    z_at(0.002 + t.ring_width / 2.0),
                    [c[0], c[1], c[2], 0.6],
                );
                add(
                    "knob",
                    VisualKind::Cylinder { diameter: t.knob_diameter, height: t.knob_length },
                    z_at(t.disc_thickness + t.knob_length / 2.0),
                    c,
                );
            }
        }
    }
    if let Some(r) = &scene.robot {
        for l in &r.urdf.links {
            for (k, col) in l.collision.iter().enumerate() {
                let [x, y, z] = col.origin.xyz.0;
                let [ro, pi, ya] = col.origin.rpy.0;
                let pose = Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::from_euler_angles(ro, pi, ya));
                let kind = match &col.geometry {
                    Geometry::Box { size } => VisualKind::Cube { size: size.0 },
                    Geometry::Cylinder { radius, length } => VisualKind::Cylinder { diameter: 2.0 * radius, height: *length },
                    _ => continue,
                };
                let color = if l.name.starts_with("arm_link") { [0.95, 0.5, 0.08, 1.0] } else { [0.3, 0.31, 0.34, 1.0] };
                v.push(VisualShape { frame: l.name.clone(), id: format!("{}/{k}", l.name), kind, pose, color });
            }
        }
    }
    if scene.hand.is_some() {
        v.push(VisualShape {
            frame: "hand".into(),
            id: "hand/ball".into(),
            // The renderer's ball: one marker for the hand (and an env's goal) everywhere.
            kind: VisualKind::Sphere { diameter: 2.0 * crate::render::HAND_RADIUS },
            pose: Isometry3::identity(),
            color: [0.93, 0.72, 0.6, 1.0],
        });
    }
    v
}
