//! Loading and validating scene files. Every error names the file, the line,
//! the field and what was expected; nothing here panics on bad input.

use super::error::line_of_offset;
use super::locate::{FieldPath, locate};
use super::model::default_color;
use super::schema::{ObjectFile, PoseFile, SceneFile, fields_of};
use super::source::Source;
use super::urdf::validate_urdf;
use super::{NutSpec, ObjectId, ObjectKind, RobotSpec, Scene, SceneError, SceneObject, ShapeSpec, TireSpec};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Deepest allowed interpenetration of two bodies in a scene file (m).
const OVERLAP_TOLERANCE: f64 = 1e-4;

/// Default Coulomb friction of object surfaces (the facts file's
/// measurements used 0.5).
pub const DEFAULT_FRICTION: f64 = 0.5;
/// The smallest size or mass a scene may give (m or kg).
pub const MIN_MAGNITUDE: f64 = 1e-6;
/// The largest size or mass a scene may give (m or kg).
pub const MAX_MAGNITUDE: f64 = 1e4;
/// The longest name of a scene or an object (characters).
pub const MAX_NAME_CHARS: usize = 100;
/// The largest coordinate of a pose (m).
pub const MAX_POSITION: f64 = 1e3;

impl Scene {
    /// Loads and validates the scene file at `path`; files it references are
    /// read from the same folder.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let file = path.display().to_string();
        // A FIFO or a device named as the scene is refused before reading, as is a file over
        // the size limit.
        let text = super::source::read_regular(path, "the scene file").map_err(|e| SceneError::new(&file, None, "", e))?;
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Scene::parse(&text, &file, &Source::Dir(dir))
    }

    /// Loads one of the scenes compiled into the binary: `tire_mockup` (the
    /// default), `car_four_hubs` or `work_arena`.
    pub fn builtin(name: &str) -> Result<Scene, SceneError> {
        let file_name = if name.ends_with(".toml") { name.to_string() } else { format!("{name}.toml") };
        let label = format!("builtin:{}", file_name.trim_end_matches(".toml"));
        let text = super::source::BUILTIN.iter().find(|(n, _)| *n == file_name).map(|(_, t)| *t).ok_or_else(|| {
            SceneError::new(&label, None, "", "no such built-in scene; expected tire_mockup, car_four_hubs or work_arena")
        })?;
        Scene::parse(text, &label, &Source::Builtin)
    }

    /// The default scene: the tire-rotation mockup.
    pub fn default_scene() -> Result<Scene, SceneError> {
        Scene::builtin("tire_mockup")
    }

    /// The scene a command-line or API argument names: a scene file, `builtin:<name>`, or the
    /// default scene when absent.
    pub fn from_argument(arg: Option<&str>) -> Result<Scene, SceneError> {
        match arg {
            None => Scene::default_scene(),
            Some(s) if s.starts_with("builtin:") => Scene::builtin(&s["builtin:".len()..]),
            Some(path) => Scene::load(Path::new(path)),
        }
    }

    /// Parses scene text; `file` labels errors and referenced files are read
    /// from `dir`.
    pub fn from_toml(text: &str, file: &str, dir: &Path) -> Result<Scene, SceneError> {
        Scene::parse(text, file, &Source::Dir(dir.to_path_buf()))
    }

    /// Parses scene text whose referenced files are given in memory (name,
    /// text): the scene and URDF attached to a recording.
    pub fn from_memory(text: &str, file: &str, files: &[(String, String)]) -> Result<Scene, SceneError> {
        Scene::parse(text, file, &Source::Memory(files.to_vec()))
    }

    pub(crate) fn parse(text: &str, file: &str, source: &Source) -> Result<Scene, SceneError> {
        let raw: SceneFile = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|s| line_of_offset(text, s.start));
            SceneError::new(file, line, "", e.message().to_string())
        })?;
        let ctx = Ctx { file, text };
        build(&ctx, raw, source)
    }
}

struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn err(&self, path: &FieldPath, message: impl Into<String>) -> SceneError {
        SceneError::new(self.file, locate(self.text, path), path.to_string(), message)
    }

    /// A name is spoken in narration and written into recordings as a frame name: no
    /// control characters (a NUL, a line break) and at most [`MAX_NAME_CHARS`] characters.
    fn printable(&self, path: &FieldPath, name: &str) -> Result<(), SceneError> {
        if let Some(c) = name.chars().find(|c| c.is_control()) {
            return Err(self.err(path, format!("the name contains the control character {:?}; expected printable text", c)));
        }
        if name.chars().count() > MAX_NAME_CHARS {
            return Err(self.err(path, format!("the name has {} characters; expected at most {MAX_NAME_CHARS}", name.chars().count())));
        }
        Ok(())
    }

    fn finite(&self, path: &FieldPath, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() { Ok(v) } else { Err(self.err(path, format!("expected a finite number, got {v}"))) }
    }

    fn positive(&self, path: &FieldPath, v: f64) -> Result<f64, SceneError> {
        self.finite(path, v)?;
        if v <= 0.0 {
            return Err(self.err(path, format!("expected a positive number, got {v}")));
        }
        // Plausibility: a tabletop scene in a millimetre world. Beyond these the physics
        // breaks (parry panics on sizes of 1e20, the solver produces NaN at 1e10).
        if !(MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&v) {
            return Err(self.err(
                path,
                format!("expected a size or mass from {MIN_MAGNITUDE} to {MAX_MAGNITUDE} (m or kg: a tabletop scene), got {v}"),
            ));
        }
        Ok(v)
    }

    fn non_negative(&self, path: &FieldPath, v: f64) -> Result<f64, SceneError> {
        self.finite(path, v)?;
        if v >= 0.0 { Ok(v) } else { Err(self.err(path, format!("expected a number >= 0, got {v}"))) }
    }

    fn pose(&self, path: &FieldPath, p: &PoseFile) -> Result<Isometry3<f64>, SceneError> {
        for (i, v) in p.xyz.iter().enumerate() {
            self.finite(&path.key("xyz").index(i), *v)?;
            if v.abs() > MAX_POSITION {
                return Err(
                    self.err(&path.key("xyz").index(i), format!("expected a position within {MAX_POSITION} m of the origin, got {v}"))
                );
            }
        }
        for (i, v) in p.rpy.iter().enumerate() {
            self.finite(&path.key("rpy").index(i), *v)?;
        }
        Ok(Isometry3::from_parts(
            Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
            UnitQuaternion::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]),
        ))
    }
}

fn build(ctx: &Ctx, raw: SceneFile, source: &Source) -> Result<Scene, SceneError> {
    let root = FieldPath::default();
    if raw.name.trim().is_empty() {
        return Err(ctx.err(&root.key("name"), "expected a non-empty scene name"));
    }
    ctx.printable(&root.key("name"), &raw.name)?;
    // Names: non-empty, printable and unique.
    let mut ids: HashMap<&str, usize> = HashMap::new();
    for (i, o) in raw.objects.iter().enumerate() {
        let p = root.key("object").index(i).key("name");
        if o.name.trim().is_empty() || o.name.trim() != o.name {
            return Err(ctx.err(&p, "expected a non-empty name without leading or trailing spaces"));
        }
        ctx.printable(&p, &o.name)?;
        if let Some(first) = ids.insert(o.name.as_str(), i) {
            return Err(ctx.err(&p, format!("duplicate object name `{}` (first used by object[{first}])", o.name)));
        }
    }
    let floors = raw.objects.iter().filter(|o| o.kind == ObjectKind::Floor).count();
    if floors != 1 {
        return Err(ctx.err(&root.key("object"), format!("expected exactly one object of kind `floor`, found {floors}")));
    }
    // Fields per kind.
    for (i, o) in raw.objects.iter().enumerate() {
        let p = root.key("object").index(i);
        let (required, optional) = fields_of(o.kind);
        let present = o.present();
        for r in required {
            if !present.contains(r) {
                return Err(ctx.err(&p, format!("object `{}` of kind `{}` needs field `{r}`", o.name, o.kind)));
            }
        }
        for f in &present {
            if !required.contains(f) && !optional.contains(f) && *f != "friction" && *f != "color" {
                return Err(ctx.err(
                    &p.key(f),
                    format!("field `{f}` does not apply to an object of kind `{}` (it takes {})", o.kind, required.join(", ")),
                ));
            }
        }
    }
    // Poses of objects without a parent first, then parts relative to them.
    let mut objects: Vec<SceneObject> = Vec::with_capacity(raw.objects.len());
    for (i, o) in raw.objects.iter().enumerate() {
        objects.push(object(ctx, &root.key("object").index(i), o)?);
    }
    // Parents: a stud's is a hub, a hub's a car.
    for (i, o) in raw.objects.iter().enumerate() {
        if let Some(parent) = &o.parent {
            let p = root.key("object").index(i).key("parent");
            let Some(&pi) = ids.get(parent.as_str()) else {
                return Err(ctx.err(&p, format!("parent `{parent}` names no object")));
            };
            let expected = match o.kind {
                ObjectKind::Stud => ObjectKind::Hub,
                _ => ObjectKind::Car,
            };
            if raw.objects[pi].kind != expected {
                return Err(ctx.err(&p, format!("parent `{parent}` is a {}, expected a {expected}", raw.objects[pi].kind)));
            }
            objects[i].parent = Some(ObjectId(pi));
        }
    }
    // A part's pose is relative to its parent: compose from the root down
    // (car, hub, stud: at most two levels).
    let relative: Vec<Isometry3<f64>> = objects.iter().map(|o| o.pose).collect();
    for i in 0..objects.len() {
        let mut pose = relative[i];
        let mut cur = objects[i].parent;
        while let Some(ObjectId(pi)) = cur {
            pose = relative[pi] * pose;
            cur = objects[pi].parent;
        }
        objects[i].pose = pose;
    }
    for (i, o) in raw.objects.iter().enumerate() {
        let Some(parts) = &o.parts else { continue };
        let p = root.key("object").index(i).key("parts");
        if parts.is_empty() {
            return Err(ctx.err(&p, "expected at least one part"));
        }
        for (k, part) in parts.iter().enumerate() {
            let Some(&pi) = ids.get(part.as_str()) else {
                return Err(ctx.err(&p.index(k), format!("part `{part}` names no object")));
            };
            if objects[pi].parent != Some(ObjectId(i)) {
                return Err(ctx.err(
                    &p.index(k),
                    format!(
                        "part `{part}` must name `{}` as its parent ({})",
                        o.name,
                        match &raw.objects[pi].parent {
                            Some(other) => format!("its parent is `{other}`"),
                            None => "it has no parent".to_string(),
                        }
                    ),
                ));
            }
            objects[i].parts.push(ObjectId(pi));
        }
    }
    for (i, o) in objects.iter().enumerate() {
        if let Some(ObjectId(pi)) = o.parent {
            if !objects[pi].parts.contains(&ObjectId(i)) {
                let p = root.key("object").index(pi).key("parts");
                return Err(ctx.err(&p, format!("`{}` names `{}` as parent but is not in its parts", o.name, objects[pi].name)));
            }
        }
    }
    let robot = match &raw.robot {
        Some(r) => Some(robot(ctx, &root.key("robot"), r, source)?),
        None => None,
    };
    let hand = match &raw.hand {
        Some(h) => Some(ctx.pose(&root.key("hand").key("pose"), &h.pose)?),
        None => None,
    };
    let scene = Scene {
        name: raw.name.clone(),
        description: raw.description.clone(),
        file: ctx.file.to_string(),
        text: ctx.text.to_string(),
        robot,
        hand,
        objects,
    };
    check_overlaps(ctx, &scene)?;
    Ok(scene)
}

fn object(ctx: &Ctx, p: &FieldPath, o: &ObjectFile) -> Result<SceneObject, SceneError> {
    let pose = match &o.pose {
        Some(pf) => ctx.pose(&p.key("pose"), pf)?,
        None => Isometry3::identity(),
    };
    let friction = match o.friction {
        Some(f) => ctx.non_negative(&p.key("friction"), f)?,
        None => DEFAULT_FRICTION,
    };
    let color = match o.color {
        Some(c) => {
            for (k, v) in c.iter().enumerate() {
                let v = ctx.finite(&p.key("color").index(k), *v)?;
                if !(0.0..=1.0).contains(&v) {
                    return Err(ctx.err(&p.key("color").index(k), format!("expected a colour component in [0, 1], got {v}")));
                }
            }
            [c[0] as f32, c[1] as f32, c[2] as f32]
        }
        None => default_color(o.kind),
    };
    let shape = shape(ctx, p, o, &pose)?;
    Ok(SceneObject { name: o.name.clone(), kind: o.kind, pose, parent: None, parts: Vec::new(), shape, friction, color })
}

/// A field every kind that needs it has (the per-kind check ran first).
fn req<T: Copy>(ctx: &Ctx, p: &FieldPath, name: &str, v: Option<T>) -> Result<T, SceneError> {
    v.ok_or_else(|| ctx.err(p, format!("missing field `{name}`")))
}

fn sizes<const N: usize>(ctx: &Ctx, p: &FieldPath, v: &Option<Vec<f64>>) -> Result<[f64; N], SceneError> {
    let Some(v) = v else {
        return Err(ctx.err(p, "missing field `size`"));
    };
    let p = p.key("size");
    if v.len() != N {
        return Err(ctx.err(&p, format!("expected {N} sizes (m), got {}", v.len())));
    }
    let mut out = [0.0; N];
    for (i, x) in v.iter().enumerate() {
        out[i] = ctx.positive(&p.index(i), *x)?;
    }
    Ok(out)
}

fn shape(ctx: &Ctx, p: &FieldPath, o: &ObjectFile, pose: &Isometry3<f64>) -> Result<ShapeSpec, SceneError> {
    let mass = |ctx: &Ctx| -> Result<f64, SceneError> { ctx.positive(&p.key("mass"), req(ctx, p, "mass", o.mass)?) };
    Ok(match o.kind {
        ObjectKind::Floor => ShapeSpec::Floor { size: sizes::<2>(ctx, p, &o.size)? },
        ObjectKind::Car => {
            let (roll, pitch, _) = pose.rotation.euler_angles();
            if pose.translation.z.abs() > 1e-9 || roll.abs() > 1e-9 || pitch.abs() > 1e-9 {
                return Err(ctx.err(&p.key("pose"), "a car's frame lies on the floor: expected z = 0 and roll = pitch = 0"));
            }
            ShapeSpec::Frame
        }
        ObjectKind::Table | ObjectKind::Platform | ObjectKind::Obstacle => {
            ShapeSpec::Box { size: sizes::<3>(ctx, p, &o.size)?, mass: None }
        }
        ObjectKind::Item => match (&o.size, o.diameter, o.length) {
            (Some(_), None, None) => ShapeSpec::Box { size: sizes::<3>(ctx, p, &o.size)?, mass: Some(mass(ctx)?) },
            (None, Some(d), Some(l)) => ShapeSpec::Cylinder {
                diameter: ctx.positive(&p.key("diameter"), d)?,
                length: ctx.positive(&p.key("length"), l)?,
                mass: Some(mass(ctx)?),
            },
            _ => return Err(ctx.err(p, "an item needs either `size` (a box) or `diameter` and `length` (a cylinder)")),
        },
        ObjectKind::Hub => {
            let f = req(ctx, p, "flange", o.flange)?;
            let fp = p.key("flange");
            let flange_diameter = ctx.positive(&fp.key("diameter"), f.diameter)?;
            let flange_thickness = ctx.positive(&fp.key("thickness"), f.thickness)?;
            let stand_diameter = ctx.positive(&p.key("stand_diameter"), req(ctx, p, "stand_diameter", o.stand_diameter)?)?;
            let (roll, pitch, _) = pose.rotation.euler_angles();
            if roll.abs() > 1e-9 || pitch.abs() > 1e-9 {
                return Err(ctx.err(&p.key("pose").key("rpy"), "a hub's axis must be vertical: expected roll = pitch = 0"));
            }
            let stand_length = pose.translation.z - flange_thickness;
            if stand_length < 0.0 {
                return Err(ctx.err(
                    &p.key("pose").key("xyz").index(2),
                    format!(
                        "the flange's top face (z = {}) must be at least its thickness ({flange_thickness}) above the floor",
                        pose.translation.z
                    ),
                ));
            }
            ShapeSpec::Hub { flange_diameter, flange_thickness, stand_diameter, stand_length }
        }
        ObjectKind::Stud => {
            let diameter = ctx.positive(&p.key("diameter"), req(ctx, p, "diameter", o.diameter)?)?;
            let length = ctx.positive(&p.key("length"), req(ctx, p, "length", o.length)?)?;
            let chamfer = ctx.non_negative(&p.key("chamfer"), req(ctx, p, "chamfer", o.chamfer)?)?;
            if chamfer >= diameter / 2.0 || chamfer >= length {
                return Err(ctx.err(&p.key("chamfer"), format!("expected a chamfer smaller than the radius and the length, got {chamfer}")));
            }
            ShapeSpec::Stud { diameter, length, chamfer }
        }
        ObjectKind::Nut => {
            let across_flats = ctx.positive(&p.key("across_flats"), req(ctx, p, "across_flats", o.across_flats)?)?;
            let height = ctx.positive(&p.key("height"), req(ctx, p, "height", o.height)?)?;
            let bore = ctx.positive(&p.key("bore"), req(ctx, p, "bore", o.bore)?)?;
            let chamfer = ctx.non_negative(&p.key("chamfer"), req(ctx, p, "chamfer", o.chamfer)?)?;
            if bore + 2.0 * chamfer >= across_flats {
                return Err(
                    ctx.err(&p.key("bore"), format!("expected bore + 2 × chamfer < across_flats ({across_flats}), got bore {bore}"))
                );
            }
            if 2.0 * chamfer >= height {
                return Err(ctx.err(&p.key("chamfer"), "expected a chamfer smaller than half the height"));
            }
            ShapeSpec::Nut(NutSpec { across_flats, height, bore, chamfer, mass: mass(ctx)? })
        }
        ObjectKind::Tire => {
            let d = req(ctx, p, "disc", o.disc)?;
            let h = req(ctx, p, "holes", o.holes)?;
            let r = req(ctx, p, "ring", o.ring)?;
            let k = req(ctx, p, "knob", o.knob)?;
            let (dp, hp, rp, kp) = (p.key("disc"), p.key("holes"), p.key("ring"), p.key("knob"));
            let t = TireSpec {
                disc_diameter: ctx.positive(&dp.key("diameter"), d.diameter)?,
                disc_thickness: ctx.positive(&dp.key("thickness"), d.thickness)?,
                disc_mass: ctx.positive(&dp.key("mass"), d.mass)?,
                hole_diameter: ctx.positive(&hp.key("diameter"), h.diameter)?,
                hole_pitch_diameter: ctx.positive(&hp.key("pitch_diameter"), h.pitch_diameter)?,
                hole_count: h.count,
                ring_outer_diameter: ctx.positive(&rp.key("outer_diameter"), r.outer_diameter)?,
                ring_inner_diameter: ctx.positive(&rp.key("inner_diameter"), r.inner_diameter)?,
                ring_width: ctx.positive(&rp.key("width"), r.width)?,
                ring_mass: ctx.positive(&rp.key("mass"), r.mass)?,
                knob_diameter: ctx.positive(&kp.key("diameter"), k.diameter)?,
                knob_length: ctx.positive(&kp.key("length"), k.length)?,
                knob_mass: ctx.positive(&kp.key("mass"), k.mass)?,
            };
            if t.hole_count == 0 || t.hole_count > 8 {
                return Err(ctx.err(&hp.key("count"), format!("expected 1 to 8 holes, got {}", t.hole_count)));
            }
            let hole_out = t.hole_pitch_diameter / 2.0 + t.hole_diameter / 2.0;
            let hole_in = t.hole_pitch_diameter / 2.0 - t.hole_diameter / 2.0;
            if hole_out + 0.005 > t.disc_diameter / 2.0 || hole_in < 0.005 {
                return Err(ctx.err(&hp, "expected the holes at least 5 mm inside the disc's edge and away from its centre"));
            }
            if t.ring_inner_diameter < t.disc_diameter || t.ring_outer_diameter <= t.ring_inner_diameter {
                return Err(ctx.err(&rp, "expected disc diameter <= ring inner diameter < ring outer diameter"));
            }
            ShapeSpec::Tire(t)
        }
    })
}

fn robot(ctx: &Ctx, p: &FieldPath, r: &super::schema::RobotFile, source: &Source) -> Result<RobotSpec, SceneError> {
    let line = locate(ctx.text, &p.key("urdf"));
    let field = p.key("urdf").to_string();
    let urdf_text = source.read(ctx.file, line, &field, &r.urdf)?;
    let urdf = validate_urdf(&urdf_text, &r.urdf)?;
    // The world builds the youBot from these joints and links: a URDF without one of them
    // is refused here, not when the world is built.
    crate::robot::YoubotModel::from_urdf(&urdf, &r.urdf)?;
    for (i, v) in r.base.xy.iter().enumerate() {
        ctx.finite(&p.key("base").key("xy").index(i), *v)?;
    }
    ctx.finite(&p.key("base").key("yaw"), r.base.yaw)?;
    for (i, v) in r.arm.iter().enumerate() {
        let at = p.key("arm").index(i);
        ctx.finite(&at, *v)?;
        // The arm's joints are `arm_joint_1`..`arm_joint_5` (robot::ARM_JOINTS); a start
        // outside a joint's limits makes the motors fight the limit from the first step.
        let name = format!("arm_joint_{}", i + 1);
        if let Some(j) = urdf.joints.iter().find(|j| j.name == name) {
            let (lo, hi) = (j.limit.lower, j.limit.upper);
            if hi > lo && !(lo - 1e-6..=hi + 1e-6).contains(v) {
                return Err(ctx.err(&at, format!("{v} rad is outside the limits of {name} in {}: expected {lo} to {hi}", r.urdf)));
            }
        }
    }
    ctx.non_negative(&p.key("gripper"), r.gripper)?;
    Ok(RobotSpec {
        urdf_file: r.urdf.clone(),
        urdf_text,
        urdf,
        base: [r.base.xy[0], r.base.xy[1], r.base.yaw],
        arm: r.arm,
        gripper: r.gripper,
    })
}

/// Refuses scenes with an object whose collision pieces do not all build, in which two fixed
/// bodies overlap, or a movable object starts inside another body.
fn check_overlaps(ctx: &Ctx, scene: &Scene) -> Result<(), SceneError> {
    // Each object's pieces are built once: for the shape check and for the overlaps.
    let parts: Vec<_> = scene
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| {
            crate::geometry::try_collider_parts(&o.shape)
                .map_err(|problem| ctx.err(&FieldPath::default().key("object").index(i), format!("`{}`: {problem}", o.name)))
        })
        .collect::<Result<_, _>>()?;
    let placed: Vec<_> = scene.objects.iter().zip(&parts).map(|(o, p)| (p.as_slice(), &o.pose)).collect();
    for (i, j, depth) in crate::query::penetrating_pairs(&placed) {
        let (a, b) = (&scene.objects[i], &scene.objects[j]);
        let related = a.parent == Some(ObjectId(j)) || b.parent == Some(ObjectId(i));
        if related {
            continue;
        }
        let tolerance = if a.is_dynamic() || b.is_dynamic() { 5.0 * OVERLAP_TOLERANCE } else { OVERLAP_TOLERANCE };
        if depth > tolerance {
            let what = if a.is_dynamic() || b.is_dynamic() { "bodies" } else { "static bodies" };
            let path = FieldPath::default().key("object").index(j).key("pose");
            return Err(ctx.err(
                &path,
                format!("{what} `{}` and `{}` overlap by {:.2} mm; expected them apart or touching", a.name, b.name, depth * 1000.0),
            ));
        }
    }
    Ok(())
}
