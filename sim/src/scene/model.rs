//! The validated scene: objects with world poses in SI units, their shapes,
//! their parts, and the robot and hand start states.

use super::ObjectKind;
use nalgebra::Isometry3;

/// Index of an object in [`Scene::objects`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjectId(pub usize);

/// A validated scene. Built by [`Scene::load`], [`Scene::builtin`] or
/// [`Scene::from_toml`].
#[derive(Debug, Clone)]
pub struct Scene {
    /// The scene's name (`name` field).
    pub name: String,
    /// A free-text description.
    pub description: String,
    /// Where the scene came from: a path, or `builtin:<name>`.
    pub file: String,
    /// The scene file's text, kept so recordings can attach it.
    pub text: String,
    /// The robot, if the scene has one.
    pub robot: Option<RobotSpec>,
    /// The demonstrator's hand start pose, if the scene has a hand.
    pub hand: Option<Isometry3<f64>>,
    /// Every object, in file order.
    pub objects: Vec<SceneObject>,
}

/// The robot of a scene: its URDF and its start state.
#[derive(Debug, Clone)]
pub struct RobotSpec {
    /// The URDF file name, relative to the scene's folder.
    pub urdf_file: String,
    /// The URDF text, kept so recordings can attach it.
    pub urdf_text: String,
    /// The parsed, validated URDF.
    pub urdf: urdf_rs::Robot,
    /// Start pose of the base on the floor: x, y (m) and yaw (rad).
    pub base: [f64; 3],
    /// Start positions of arm joints 1–5 (rad).
    pub arm: [f64; 5],
    /// Start position of each gripper finger (m, 0 = closed).
    pub gripper: f64,
}

/// One object of a scene.
#[derive(Debug, Clone)]
pub struct SceneObject {
    /// The name used in narration, e.g. `left hub stud 2`.
    pub name: String,
    /// The object's type.
    pub kind: ObjectKind,
    /// The object's frame in the world (metres). Its origin is the centre of
    /// the bottom face for boxes, cylinders, nuts and the tire's disc, the
    /// centre of the flange's top face for a hub, the centre of the base for
    /// a stud, and the top surface for the floor. A part's pose is given in
    /// its parent's frame in the file.
    pub pose: Isometry3<f64>,
    /// The object this one is a part of (a stud's hub, a hub's car).
    pub parent: Option<ObjectId>,
    /// This object's parts (a hub's studs), in declared order.
    pub parts: Vec<ObjectId>,
    /// Its geometry and mass.
    pub shape: ShapeSpec,
    /// Coulomb friction coefficient of its surfaces.
    pub friction: f64,
    /// Display colour, linear RGB in [0, 1].
    pub color: [f32; 3],
}

impl SceneObject {
    /// Whether the object moves under physics (nuts, the tire, items).
    pub fn is_dynamic(&self) -> bool {
        self.kind.is_movable()
    }

    /// Total mass in kg of a dynamic object, `None` for fixed ones.
    pub fn mass(&self) -> Option<f64> {
        match &self.shape {
            ShapeSpec::Nut(n) => Some(n.mass),
            ShapeSpec::Tire(t) => Some(t.disc_mass + t.ring_mass + t.knob_mass),
            ShapeSpec::Box { mass, .. } | ShapeSpec::Cylinder { mass, .. } => *mass,
            _ => None,
        }
    }
}

/// Geometry of an object, in metres and kilograms.
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeSpec {
    /// The floor: a slab whose top is at the object's frame.
    Floor {
        /// Extent along x and y.
        size: [f64; 2],
    },
    /// A box standing on its bottom face.
    Box {
        /// Extent along x, y, z.
        size: [f64; 3],
        /// Mass of a dynamic box.
        mass: Option<f64>,
    },
    /// A cylinder standing on its bottom face, axis along z.
    Cylinder {
        /// Diameter.
        diameter: f64,
        /// Length along the axis.
        length: f64,
        /// Mass of a dynamic cylinder.
        mass: Option<f64>,
    },
    /// A hub stand: a flange whose top face is the object's frame, on a
    /// pedestal down to the floor.
    Hub {
        /// Flange diameter.
        flange_diameter: f64,
        /// Flange thickness.
        flange_thickness: f64,
        /// Pedestal diameter.
        stand_diameter: f64,
        /// Pedestal length, from the flange's bottom face to the floor.
        stand_length: f64,
    },
    /// A post on a hub, from its base up along z, with a 45° tip chamfer.
    Stud {
        /// Diameter.
        diameter: f64,
        /// Length out of the flange.
        length: f64,
        /// Tip chamfer (radial = axial).
        chamfer: f64,
    },
    /// A hex nut with a through bore.
    Nut(NutSpec),
    /// The wheel.
    Tire(TireSpec),
    /// No geometry: a frame that groups parts (a car).
    Frame,
}

/// A hex nut.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NutSpec {
    /// Width across flats.
    pub across_flats: f64,
    /// Height along the axis.
    pub height: f64,
    /// Bore diameter (the inscribed diameter of its polygon).
    pub bore: f64,
    /// 45° chamfer at both bore entrances.
    pub chamfer: f64,
    /// Mass.
    pub mass: f64,
}

/// The wheel: a disc with holes on a pitch circle, a foam ring around it and
/// a grasp knob on its axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TireSpec {
    /// Disc diameter.
    pub disc_diameter: f64,
    /// Disc thickness.
    pub disc_thickness: f64,
    /// Disc mass.
    pub disc_mass: f64,
    /// Hole diameter (inscribed diameter of its polygon).
    pub hole_diameter: f64,
    /// Pitch-circle diameter of the holes.
    pub hole_pitch_diameter: f64,
    /// Number of holes, evenly spaced from angle 0.
    pub hole_count: u32,
    /// Foam ring outer diameter.
    pub ring_outer_diameter: f64,
    /// Foam ring inner diameter.
    pub ring_inner_diameter: f64,
    /// Foam ring width along the axis.
    pub ring_width: f64,
    /// Foam ring mass.
    pub ring_mass: f64,
    /// Knob diameter.
    pub knob_diameter: f64,
    /// Knob length along the axis, above the disc.
    pub knob_length: f64,
    /// Knob mass.
    pub knob_mass: f64,
}

impl Scene {
    /// The scene file as a recording attaches it: (file name ending in `.toml`, its text).
    pub fn attachment(&self) -> (String, String) {
        let base = self.file.rsplit(['/', '\\']).next().unwrap_or(&self.file);
        let base = base.strip_prefix("builtin:").unwrap_or(base);
        let name = if base.ends_with(".toml") { base.to_string() } else { format!("{base}.toml") };
        (name, self.text.clone())
    }

    /// The robot's URDF as a recording attaches it: (file name, its text).
    pub fn urdf_attachment(&self) -> Option<(String, String)> {
        self.robot.as_ref().map(|r| (r.urdf_file.clone(), r.urdf_text.clone()))
    }

    /// The id of the object named `name`.
    pub fn id(&self, name: &str) -> Option<ObjectId> {
        self.objects.iter().position(|o| o.name == name).map(ObjectId)
    }

    /// The object named `name`.
    pub fn object(&self, name: &str) -> Option<&SceneObject> {
        self.objects.iter().find(|o| o.name == name)
    }

    /// The object with id `id`.
    pub fn get(&self, id: ObjectId) -> &SceneObject {
        &self.objects[id.0]
    }

    /// The length (m) of stud `id`, `None` if it is not a stud.
    pub fn stud_length(&self, id: ObjectId) -> Option<f64> {
        match self.get(id).shape {
            ShapeSpec::Stud { length, .. } => Some(length),
            _ => None,
        }
    }

    /// The ids of every object of kind `kind`, in file order.
    pub fn of_kind(&self, kind: ObjectKind) -> Vec<ObjectId> {
        (0..self.objects.len()).filter(|&i| self.objects[i].kind == kind).map(ObjectId).collect()
    }

    /// Every object name with its kind (the input of the narration parser).
    pub fn names_and_kinds(&self) -> Vec<(String, ObjectKind)> {
        self.objects.iter().map(|o| (o.name.clone(), o.kind)).collect()
    }
}

/// The default display colour of a kind.
pub(crate) fn default_color(kind: ObjectKind) -> [f32; 3] {
    match kind {
        ObjectKind::Floor => [0.78, 0.78, 0.76],
        ObjectKind::Table => [0.62, 0.45, 0.28],
        ObjectKind::Hub => [0.45, 0.47, 0.52],
        ObjectKind::Stud => [0.80, 0.80, 0.82],
        ObjectKind::Nut => [0.92, 0.72, 0.15],
        ObjectKind::Tire => [0.12, 0.12, 0.13],
        ObjectKind::Platform => [0.30, 0.50, 0.70],
        ObjectKind::Obstacle => [0.70, 0.25, 0.25],
        ObjectKind::Item => [0.20, 0.65, 0.30],
        ObjectKind::Car => [0.5, 0.5, 0.5],
    }
}
