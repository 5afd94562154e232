//! Success predicates (DESIGN.md section 6), decided by the physics state:
//! is the nut seated on its stud, does the tire hang on its hub, is an
//! object held, does it rest on a surface.

use crate::SimError;
use crate::scene::{ObjectId, ObjectKind, ShapeSpec};
use crate::world::{Owner, World};
use nalgebra::{Point3, Vector3};

/// How high a pick-up lifts its object (m): the `picked` postcondition of PickUpNut and
/// PickUpTire, which bounds the demonstrator's essential interval and decides the robot's verdict.
pub const PICKED_LIFT: f64 = 0.03;
/// Largest distance (m) between a seated nut's axis and its stud's axis.
pub const SEATED_AXIS_TOLERANCE: f64 = 0.0015;
/// Largest gap (m) between a resting part's bottom face and its support.
pub const RESTING_GAP: f64 = 0.001;
/// Largest tilt (rad) of a seated nut: 6°, just above the 5.6° at which a
/// nut on a post of this clearance jams (narrow-passage.md 4a).
pub const SEATED_TILT: f64 = 6.0 * std::f64::consts::PI / 180.0;
/// Largest tilt (rad) of a hung tire: 2°.
pub const HUNG_TILT: f64 = 2.0 * std::f64::consts::PI / 180.0;
/// Extra slack (m) on a post's fit in a tire hole, for mocap-free
/// numerical noise.
pub const HOLE_SLACK: f64 = 0.0003;

/// Why a predicate does or does not hold, for reports.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Verdict {
    /// Whether the predicate holds.
    pub holds: bool,
    /// What was measured, in words and numbers.
    pub detail: String,
}

impl Verdict {
    fn yes(detail: String) -> Self {
        Verdict { holds: true, detail }
    }
    fn no(detail: String) -> Self {
        Verdict { holds: false, detail }
    }
}

fn expect_kind(world: &World, id: ObjectId, kind: ObjectKind) -> Result<(), SimError> {
    let o = world.scene().get(id);
    if o.kind == kind {
        Ok(())
    } else {
        Err(SimError::Invalid { what: "object".into(), why: format!("`{}` is a {}, expected a {kind}", o.name, o.kind) })
    }
}

impl World {
    /// `nut_seated(nut, stud)`: the nut is on the stud (axes within 1.5 mm,
    /// tilt under 6°), resting on the flange or on the wheel hung there, at
    /// rest.
    pub fn nut_seated(&self, nut: ObjectId, stud: ObjectId) -> Result<Verdict, SimError> {
        expect_kind(self, nut, ObjectKind::Nut)?;
        expect_kind(self, stud, ObjectKind::Stud)?;
        let ShapeSpec::Nut(n) = self.scene().get(nut).shape else { unreachable!("kind checked") };
        let ShapeSpec::Stud { length, .. } = self.scene().get(stud).shape else { unreachable!("kind checked") };
        let s = self.object_pose(stud);
        let rel = s.inverse() * self.object_pose(nut);
        let axis = rel.rotation * Vector3::z();
        let tilt = axis.z.abs().min(1.0).acos();
        let centre = rel * Point3::new(0.0, 0.0, n.height / 2.0);
        let radial = (centre.x * centre.x + centre.y * centre.y).sqrt();
        let bottom = centre.z - n.height / 2.0 * tilt.cos();
        // Supports: the flange (z = 0 in the stud frame), or the top of the
        // disc of a tire hung on this stud's hub.
        let mut supports = vec![("flange", 0.0)];
        if let Some(hub) = self.scene().get(stud).parent {
            for t in self.scene().of_kind(ObjectKind::Tire) {
                if self.tire_hung(t, hub).map(|v| v.holds).unwrap_or(false) {
                    if let ShapeSpec::Tire(ts) = self.scene().get(t).shape {
                        let top = (s.inverse() * self.object_pose(t)).translation.z + ts.disc_thickness;
                        supports.push(("wheel", top));
                    }
                }
            }
        }
        let support =
            supports.iter().min_by(|a, b| (bottom - a.1).abs().total_cmp(&(bottom - b.1).abs())).copied().unwrap_or(("flange", 0.0));
        let gap = bottom - support.1;
        let at_rest = self.is_at_rest(nut);
        let detail = format!(
            "axis offset {:.2} mm, tilt {:.1}°, {:.2} mm above the {}, {}",
            radial * 1e3,
            tilt.to_degrees(),
            gap * 1e3,
            support.0,
            if at_rest { "at rest" } else { "moving" }
        );
        let on = radial <= SEATED_AXIS_TOLERANCE && tilt <= SEATED_TILT && gap > -RESTING_GAP && gap <= RESTING_GAP && bottom < length;
        Ok(if on && at_rest { Verdict::yes(detail) } else { Verdict::no(detail) })
    }

    /// `tire_hung(tire, hub)`: every stud of the hub passes through a hole
    /// of the tire, which rests flat on the flange, at rest.
    pub fn tire_hung(&self, tire: ObjectId, hub: ObjectId) -> Result<Verdict, SimError> {
        expect_kind(self, tire, ObjectKind::Tire)?;
        expect_kind(self, hub, ObjectKind::Hub)?;
        let ShapeSpec::Tire(t) = self.scene().get(tire).shape else { unreachable!("kind checked") };
        let h = self.object_pose(hub);
        let tp = self.object_pose(tire);
        let rel = h.inverse() * tp;
        let tilt = (rel.rotation * Vector3::z()).z.min(1.0).acos();
        let gap = rel.translation.z;
        let mut worst = 0.0f64;
        let mut through = 0;
        let studs = &self.scene().get(hub).parts;
        for &stud in studs {
            let ShapeSpec::Stud { diameter, .. } = self.scene().get(stud).shape else {
                continue;
            };
            let p = tp.inverse() * self.object_pose(stud) * Point3::origin();
            let fit = t.hole_diameter / 2.0 - diameter / 2.0 + HOLE_SLACK;
            let best = (0..t.hole_count)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / t.hole_count as f64;
                    let c = (t.hole_pitch_diameter / 2.0) * Vector3::new(a.cos(), a.sin(), 0.0);
                    ((p.x - c.x).powi(2) + (p.y - c.y).powi(2)).sqrt()
                })
                .fold(f64::MAX, f64::min);
            worst = worst.max(best);
            if best <= fit {
                through += 1;
            }
        }
        let at_rest = self.is_at_rest(tire);
        let detail = format!(
            "{through} of {} studs through holes (worst offset {:.2} mm), {:.2} mm above the flange, tilt {:.2}°, {}",
            studs.len(),
            worst * 1e3,
            gap * 1e3,
            tilt.to_degrees(),
            if at_rest { "at rest" } else { "moving" }
        );
        let ok = through == studs.len() && !studs.is_empty() && gap > -RESTING_GAP && gap <= RESTING_GAP && tilt <= HUNG_TILT && at_rest;
        Ok(if ok { Verdict::yes(detail) } else { Verdict::no(detail) })
    }

    /// `removed_from(object, reference)`: a nut held and clear of its stud's
    /// tip, or a tire held and clear of its hub's stud tips (its underside
    /// above them): the criterion of Unscrew and Unhang, for the demonstrator
    /// and the robot alike. A nut lifted 1 mm up its stud is not removed.
    pub fn removed_from(&self, object: ObjectId, reference: ObjectId) -> Result<Verdict, SimError> {
        let o = self.scene().get(object);
        let (tip, what) = match (o.kind, &self.scene().get(reference).kind) {
            (ObjectKind::Nut, ObjectKind::Stud) => (self.scene().stud_length(reference).unwrap_or(0.0), "nut bottom"),
            (ObjectKind::Tire, ObjectKind::Hub) => {
                let studs = &self.scene().get(reference).parts;
                (studs.iter().filter_map(|&s| self.scene().stud_length(s)).fold(0.0, f64::max), "tire underside")
            }
            _ => {
                return Err(SimError::Invalid {
                    what: "object".into(),
                    why: format!(
                        "removed_from(`{}`, `{}`): expected a nut and a stud or a tire and a hub",
                        o.name,
                        self.scene().get(reference).name
                    ),
                });
            }
        };
        let held = self.held(object)?;
        let z = (self.object_pose(reference).inverse() * self.object_pose(object)).translation.z;
        let clear = z >= tip;
        let detail = format!("{what} {:.1} mm up, tip at {:.1} mm; held: {}", z * 1e3, tip * 1e3, held.detail);
        Ok(if clear && held.holds { Verdict::yes(detail) } else { Verdict::no(detail) })
    }

    /// `held(object)`: the demonstrator's hand grasps it, or both youBot
    /// fingers touch it and nothing but the robot does.
    pub fn held(&self, object: ObjectId) -> Result<Verdict, SimError> {
        if !self.scene().get(object).is_dynamic() {
            return Err(SimError::NotMovable(self.scene().get(object).name.clone()));
        }
        if self.held_by_hand() == Some(object) {
            return Ok(Verdict::yes("grasped by the hand".into()));
        }
        let touching = self.touching(object);
        let fingers = self.fingers_touching(object);
        let others: Vec<String> = touching
            .iter()
            .filter_map(|o| match o {
                Owner::Object(i) => Some(self.scene().objects[*i].name.clone()),
                _ => None,
            })
            .collect();
        let detail = format!("touching fingers {fingers:?}, other objects {others:?}");
        Ok(if self.both_fingers_touch(object) && others.is_empty() { Verdict::yes(detail) } else { Verdict::no(detail) })
    }

    /// The youBot finger links (URDF names) touching `object`.
    pub fn fingers_touching(&self, object: ObjectId) -> Vec<&str> {
        self.touching(object)
            .iter()
            .filter_map(|o| match o {
                Owner::RobotLink(i) => self.youbot().map(|r| r.link_name(*i)),
                _ => None,
            })
            .filter(|n| n.starts_with("gripper_finger_link"))
            .collect()
    }

    /// Whether both youBot fingers touch `object`.
    pub fn both_fingers_touch(&self, object: ObjectId) -> bool {
        let f = self.fingers_touching(object);
        f.iter().any(|n| n.ends_with("_l")) && f.iter().any(|n| n.ends_with("_r"))
    }

    /// `resting_on(object, surface)`: the object touches the surface from
    /// above, is not held, and is at rest.
    pub fn resting_on(&self, object: ObjectId, surface: ObjectId) -> Result<Verdict, SimError> {
        if !self.scene().get(object).is_dynamic() {
            return Err(SimError::NotMovable(self.scene().get(object).name.clone()));
        }
        let held = self.held(object)?.holds;
        let mut vertical_contact = false;
        for &c in &self.objects[object.0].colliders {
            for pair in self.physics.narrow_phase.contact_pairs_with(c) {
                let other = if pair.collider1 == c { pair.collider2 } else { pair.collider1 };
                if self.owner(other) != Some(Owner::Object(surface.0)) || !pair.has_any_active_contact() {
                    continue;
                }
                if pair.manifolds().iter().any(|m| !m.points.is_empty() && m.data.normal.z.abs() > 0.7) {
                    vertical_contact = true;
                }
            }
        }
        let at_rest = self.is_at_rest(object);
        let detail = format!(
            "{} {}, {}, {}",
            if vertical_contact { "touches" } else { "does not touch" },
            self.scene().get(surface).name,
            if held { "held" } else { "not held" },
            if at_rest { "at rest" } else { "moving" }
        );
        Ok(if vertical_contact && !held && at_rest { Verdict::yes(detail) } else { Verdict::no(detail) })
    }

    /// Owners of every collider in active contact with object `id`.
    pub fn touching(&self, id: ObjectId) -> Vec<Owner> {
        let mut out = Vec::new();
        for &c in &self.objects[id.0].colliders {
            for pair in self.physics.narrow_phase.contact_pairs_with(c) {
                if !pair.has_any_active_contact() {
                    continue;
                }
                let other = if pair.collider1 == c { pair.collider2 } else { pair.collider1 };
                if let Some(o) = self.owner(other) {
                    if o != Owner::Object(id.0) && !out.contains(&o) {
                        out.push(o);
                    }
                }
            }
        }
        out
    }
}
