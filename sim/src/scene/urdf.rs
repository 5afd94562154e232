//! Validation of robot descriptions (URDF) before rapier3d-urdf sees them:
//! the loader indexes links by name and would panic on a joint whose parent
//! or child is missing, and it would read mesh files from anywhere.

use super::SceneError;
use super::source::check_reference;
use std::collections::{HashMap, HashSet};
use urdf_rs::{Geometry, JointType, Robot};

/// The deepest element nesting accepted: a URDF nests five deep (robot, link, visual,
/// geometry, box); urdf-rs's parser recurses once per level and overflowed the stack on a
/// document nested 100,000 deep.
pub const MAX_URDF_DEPTH: usize = 32;

/// The most XML nodes accepted (the youBot's URDF has about 2,000).
const MAX_URDF_NODES: u32 = 1_000_000;

/// Checks that `text` is well-formed XML without a DTD, at most [`MAX_URDF_DEPTH`] deep,
/// with roxmltree (which does not recurse), so urdf-rs only sees documents it can take; a
/// syntax error names its line.
fn check_xml(text: &str, file: &str) -> Result<(), SceneError> {
    let options = roxmltree::ParsingOptions { allow_dtd: false, nodes_limit: MAX_URDF_NODES, ..Default::default() };
    let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| match e {
        // roxmltree gives no position for a cut text: it is the last line.
        roxmltree::Error::UnexpectedEndOfStream => SceneError::new(
            file,
            Some(text.lines().count().max(1)),
            "",
            "not a well-formed XML document: the text ends inside an element (a cut file?)",
        ),
        e => SceneError::new(file, Some(e.pos().row as usize), "", format!("not a well-formed XML document: {e}")),
    })?;
    // Depth by node id: descendants come in document order, each after its parent.
    let mut depth = vec![0usize; doc.descendants().len()];
    for n in doc.descendants() {
        let d = n.parent().map_or(0, |p| depth[p.id().get_usize()] + 1);
        depth[n.id().get_usize()] = d;
        if n.is_element() && d > MAX_URDF_DEPTH {
            return Err(SceneError::new(
                file,
                Some(doc.text_pos_at(n.range().start).row as usize),
                format!("<{}>", n.tag_name().name()),
                format!("elements nest more than {MAX_URDF_DEPTH} deep; expected a URDF (5 deep)"),
            ));
        }
    }
    Ok(())
}

/// Parses and validates URDF text; `file` labels errors.
pub fn validate_urdf(text: &str, file: &str) -> Result<Robot, SceneError> {
    check_xml(text, file)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| SceneError::new(file, None, "", format!("not a valid URDF document: {e}")))?;
    let line_of = |kind: &str, name: &str| find_element_line(text, kind, name);
    let err = |kind: &str, name: &str, msg: String| SceneError::new(file, line_of(kind, name), format!("{kind} \"{name}\""), msg);
    if robot.links.is_empty() {
        return Err(SceneError::new(file, None, "robot", "expected at least one <link>"));
    }
    let mut links = HashSet::new();
    for l in &robot.links {
        if !links.insert(l.name.as_str()) {
            return Err(err("link", &l.name, "duplicate link name".into()));
        }
        for (i, g) in l.collision.iter().map(|c| &c.geometry).chain(l.visual.iter().map(|v| &v.geometry)).enumerate() {
            check_geometry(file, line_of("link", &l.name), &format!("link \"{}\" geometry {i}", l.name), g)?;
        }
        for o in l.collision.iter().map(|c| &c.origin).chain(l.visual.iter().map(|v| &v.origin)).chain([&l.inertial.origin]) {
            if o.xyz.0.iter().chain(o.rpy.0.iter()).any(|v| !v.is_finite() || v.abs() > MAX_ROBOT_EXTENT) {
                return Err(err(
                    "link",
                    &l.name,
                    format!("an origin {:?} rpy {:?} is not finite or more than {MAX_ROBOT_EXTENT} m from the link", o.xyz.0, o.rpy.0),
                ));
            }
        }
        for v in &l.visual {
            if let Some(tex) = v.material.as_ref().and_then(|m| m.texture.as_ref()) {
                check_reference(file, line_of("link", &l.name), &format!("link \"{}\" texture", l.name), &tex.filename)?;
            }
        }
        let m = l.inertial.mass.value;
        if !m.is_finite() || m < 0.0 {
            return Err(err("link", &l.name, format!("expected a mass >= 0 kg, got {m}")));
        }
        if m == 0.0 && !l.collision.is_empty() {
            return Err(err("link", &l.name, "has collision shapes but no <inertial> mass; expected a mass > 0".into()));
        }
        let i = &l.inertial.inertia;
        for (n, v) in [("ixx", i.ixx), ("iyy", i.iyy), ("izz", i.izz), ("ixy", i.ixy), ("ixz", i.ixz), ("iyz", i.iyz)] {
            if !v.is_finite() {
                return Err(err("link", &l.name, format!("inertia {n} is {v}; expected a finite number")));
            }
        }
        if m > 0.0 && (i.ixx <= 0.0 || i.iyy <= 0.0 || i.izz <= 0.0) {
            return Err(err("link", &l.name, "expected positive principal inertias ixx, iyy, izz".into()));
        }
    }
    let mut joints = HashSet::new();
    let mut parent_of: HashMap<&str, &str> = HashMap::new();
    for j in &robot.joints {
        if !joints.insert(j.name.as_str()) {
            return Err(err("joint", &j.name, "duplicate joint name".into()));
        }
        if !links.contains(j.parent.link.as_str()) {
            return Err(err("joint", &j.name, format!("parent link \"{}\" is not defined", j.parent.link)));
        }
        if !links.contains(j.child.link.as_str()) {
            return Err(err("joint", &j.name, format!("child link \"{}\" is not defined", j.child.link)));
        }
        if let Some(other) = parent_of.insert(j.child.link.as_str(), j.name.as_str()) {
            return Err(err("joint", &j.name, format!("link \"{}\" already has parent joint \"{other}\"", j.child.link)));
        }
        let nums = j.origin.xyz.0.iter().chain(j.origin.rpy.0.iter()).chain(j.axis.xyz.0.iter());
        if nums.into_iter().any(|v| !v.is_finite()) {
            return Err(err("joint", &j.name, "origin and axis must be finite numbers".into()));
        }
        if j.origin.xyz.0.iter().any(|v| v.abs() > MAX_ROBOT_EXTENT) {
            return Err(err(
                "joint",
                &j.name,
                format!("origin {:?} is more than {MAX_ROBOT_EXTENT} m from its parent link", j.origin.xyz.0),
            ));
        }
        match j.joint_type {
            JointType::Revolute | JointType::Prismatic => {
                if !(j.limit.lower.is_finite() && j.limit.upper.is_finite() && j.limit.lower <= j.limit.upper) {
                    return Err(err(
                        "joint",
                        &j.name,
                        format!("expected limits lower <= upper, got {} .. {}", j.limit.lower, j.limit.upper),
                    ));
                }
            }
            JointType::Fixed | JointType::Continuous => {}
            ref t => {
                return Err(err(
                    "joint",
                    &j.name,
                    format!("joint type {t:?} is not supported; expected revolute, continuous, prismatic or fixed"),
                ));
            }
        }
        if matches!(j.joint_type, JointType::Revolute | JointType::Prismatic | JointType::Continuous) {
            let a = j.axis.xyz.0;
            if (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt() < 1e-9 {
                return Err(err("joint", &j.name, "expected a non-zero axis".into()));
            }
        }
    }
    // Cycles first: in a cycle every link has a parent, so there may be no root at all.
    let parent_link: HashMap<&str, &str> = robot.joints.iter().map(|j| (j.child.link.as_str(), j.parent.link.as_str())).collect();
    let mut acyclic: HashSet<&str> = HashSet::new();
    for l in &robot.links {
        let mut path = vec![l.name.as_str()];
        let mut on_path: HashSet<&str> = HashSet::from([l.name.as_str()]);
        let mut cur = l.name.as_str();
        while let Some(&up) = parent_link.get(cur) {
            if acyclic.contains(up) {
                break;
            }
            if !on_path.insert(up) {
                let start = path.iter().position(|n| *n == up).unwrap_or(0);
                let mut cycle: Vec<&str> = path[start..].to_vec();
                cycle.push(up);
                return Err(err(
                    "link",
                    up,
                    format!("is part of a joint cycle (child -> parent): {}; expected a tree of links", cycle.join(" -> ")),
                ));
            }
            path.push(up);
            cur = up;
        }
        acyclic.extend(path);
    }
    let roots: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).filter(|n| !parent_of.contains_key(n)).collect();
    if roots.len() != 1 {
        return Err(SceneError::new(
            file,
            roots.get(1).and_then(|n| line_of("link", n)),
            "robot",
            format!("expected one root link, found {}: {}; every other link needs a parent joint", roots.len(), roots.join(", ")),
        ));
    }
    Ok(robot)
}

/// The largest size of a link's shape and the farthest joint origin a robot may give (m):
/// a mobile manipulator, not a building (parry panicked on a box of 5e28 m, found by fuzzing).
pub const MAX_ROBOT_EXTENT: f64 = 10.0;

fn check_geometry(file: &str, line: Option<usize>, field: &str, g: &Geometry) -> Result<(), SceneError> {
    let positive = |what: &str, v: f64| {
        if v.is_finite() && (1e-6..=MAX_ROBOT_EXTENT).contains(&v) {
            Ok(())
        } else {
            Err(SceneError::new(file, line, field, format!("{what} must be a number from 0.000001 to {MAX_ROBOT_EXTENT} m, got {v}")))
        }
    };
    match g {
        Geometry::Box { size } => size.0.iter().try_for_each(|v| positive("box size", *v)),
        Geometry::Cylinder { radius, length } | Geometry::Capsule { radius, length } => {
            positive("radius", *radius)?;
            positive("length", *length)
        }
        Geometry::Sphere { radius } => positive("radius", *radius),
        Geometry::Mesh { filename, .. } => {
            check_reference(file, line, field, filename)?;
            Err(SceneError::new(
                file,
                line,
                field,
                format!("mesh `{filename}`: meshes are not supported; expected primitive shapes (box, cylinder, sphere, capsule)"),
            ))
        }
    }
}

/// The line of `<kind name="name"` in `text`.
fn find_element_line(text: &str, kind: &str, name: &str) -> Option<usize> {
    let pat = format!("name=\"{name}\"");
    text.lines().position(|l| l.contains(&format!("<{kind}")) && l.contains(&pat)).map(|i| i + 1)
}
