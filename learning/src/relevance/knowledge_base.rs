//! The knowledge base: roles, features, parts and templates organised by effect metric, read from TOML and validated.
//!
//! A knowledge base file (the shipped one is `learning/data/move_templates.toml`, seed 002
//! Table 2) has four arrays of tables: `[[role]]` (a frame role and its default frame),
//! `[[feature]]` (one scalar computed from a start/end snapshot pair, of a fixed `kind`),
//! `[[part]]` (a robot part and the features that show whether it moved) and `[[template]]`
//! (a named subset of features with its part, effect metric and type). A user adds features
//! and templates by editing the file; the feature kinds are the building blocks:
//!
//! | kind | fields | value at a snapshot |
//! |---|---|---|
//! | `value` | `key` | the snapshot number `key` (e.g. `arm_joint_1`) |
//! | `position` | `frame`, `axis` | world coordinate of the frame's origin |
//! | `orientation` | `frame`, `component` | world quaternion component, sign folded (see `features`) |
//! | `distance` | `frame`, `other`, `planar` | distance between the two origins (in the xy plane if `planar`) |
//! | `angle` | `frame`, `other` | rotation angle between the two orientations in [0, π], double cover folded |
//! | `displacement` | `frame`, `axis`, `in_frame` | 0 at the start; at the end the frame's travel since the start, along `axis` of `in_frame`'s start pose |
//!
//! `frame`, `other` and `in_frame` name roles. `resolution` (optional, in the feature's unit) is
//! the smallest change that counts as a change; defaults: 0.01 m for lengths, 0.05 rad for
//! angles and `value` features (joint angles), 0.02 for quaternion components.
//!
//! A role may be `still = true`: the primitive never moves that frame (the objects of a
//! *move*), so a pose the tracker lost in one snapshot of a demonstration is taken from the
//! demonstration's other snapshot (`features`).

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

use serde::{Deserialize, Serialize};

use crate::relevance::error::{RelevanceError, Result};
use crate::relevance::roles::FrameRoles;

/// The shipped *move* knowledge base (seed 002 Table 2), as TOML text.
pub const MOVE_TEMPLATES_TOML: &str = include_str!("../../data/move_templates.toml");

/// A coordinate axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// x.
    X,
    /// y.
    Y,
    /// z.
    Z,
}

impl Axis {
    /// 0, 1 or 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }
}

/// A quaternion component, named as in the recorder's `_ox, _oy, _oz, _ow`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum QuatComponent {
    /// Vector part x.
    X,
    /// Vector part y.
    Y,
    /// Vector part z.
    Z,
    /// Scalar part w.
    W,
}

impl QuatComponent {
    /// Index in `[x, y, z, w]` order.
    pub fn index(self) -> usize {
        match self {
            QuatComponent::X => 0,
            QuatComponent::Y => 1,
            QuatComponent::Z => 2,
            QuatComponent::W => 3,
        }
    }
}

/// How a feature's scalar is computed from a snapshot pair; frames are role names.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum FeatureKind {
    /// A snapshot number read as is (joint angles).
    Value {
        /// The snapshot key.
        key: String,
    },
    /// A world coordinate of a frame's origin.
    Position {
        /// Role of the frame.
        frame: String,
        /// Which coordinate.
        axis: Axis,
    },
    /// A world quaternion component of a frame, sign folded to one hemisphere.
    Orientation {
        /// Role of the frame.
        frame: String,
        /// Which component.
        component: QuatComponent,
    },
    /// Distance between the origins of two frames.
    Distance {
        /// Role of the moving frame.
        frame: String,
        /// Role of the reference frame (an object).
        other: String,
        /// Measure in the xy plane only.
        planar: bool,
    },
    /// Rotation angle between two frames' orientations, in [0, π].
    Angle {
        /// Role of the moving frame.
        frame: String,
        /// Role of the reference frame.
        other: String,
    },
    /// Travel of a frame between start and end along an axis of another frame's start pose.
    Displacement {
        /// Role of the moving frame.
        frame: String,
        /// Which axis of `in_frame`.
        axis: Axis,
        /// Role of the frame whose start pose gives the axes.
        in_frame: String,
    },
}

impl FeatureKind {
    /// The kind's name as written in the file.
    pub fn name(&self) -> &'static str {
        match self {
            FeatureKind::Value { .. } => "value",
            FeatureKind::Position { .. } => "position",
            FeatureKind::Orientation { .. } => "orientation",
            FeatureKind::Distance { .. } => "distance",
            FeatureKind::Angle { .. } => "angle",
            FeatureKind::Displacement { .. } => "displacement",
        }
    }

    /// The default resolution of this kind, in its unit.
    pub fn default_resolution(&self) -> f64 {
        match self {
            FeatureKind::Position { .. } | FeatureKind::Distance { .. } | FeatureKind::Displacement { .. } => 0.01,
            FeatureKind::Value { .. } | FeatureKind::Angle { .. } => 0.05,
            FeatureKind::Orientation { .. } => 0.02,
        }
    }

    /// The roles this kind refers to.
    pub fn roles(&self) -> Vec<&str> {
        match self {
            FeatureKind::Value { .. } => vec![],
            FeatureKind::Position { frame, .. } | FeatureKind::Orientation { frame, .. } => {
                vec![frame]
            }
            FeatureKind::Distance { frame, other, .. } | FeatureKind::Angle { frame, other } => {
                vec![frame, other]
            }
            FeatureKind::Displacement { frame, in_frame, .. } => vec![frame, in_frame],
        }
    }
}

/// One feature of the knowledge base.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeatureDef {
    /// Unique name, used by templates.
    pub name: String,
    /// How it is computed.
    pub kind: FeatureKind,
    /// Smallest change that counts as a change, in the feature's unit (> 0).
    pub resolution: f64,
    /// Free text.
    pub description: String,
}

/// A frame role and its default frame.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RoleDef {
    /// Role name used by features.
    pub name: String,
    /// Frame used when the experiment does not map the role.
    pub default: Option<String>,
    /// The primitive does not move this frame (an object the robot moves relative to): a pose
    /// missing from one snapshot of a demonstration is taken from its other snapshot.
    pub still: bool,
    /// Free text.
    pub description: String,
}

/// A robot part and the features whose change shows that the part itself moved.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PartDef {
    /// Part name used by templates (`arm`, `base`).
    pub name: String,
    /// Features of the part's own motion; empty disables the part gate for this part.
    pub moved_if: Vec<String>,
    /// Free text.
    pub description: String,
}

/// Effect metric of a template (seed 002 sec. 4.3.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Metric {
    /// The effect is where the part ends in the world (or in joint space).
    Absolute,
    /// The effect is where the part ends relative to objects, or how far it travelled.
    Relative,
}

/// Type of a template: which aspect of the effect it describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TemplateType {
    /// Positions.
    Position,
    /// Orientations.
    Orientation,
    /// Position and orientation.
    Pose,
    /// Travel between start and end.
    Displacement,
}

/// A template: a named subset of the features, with its part, effect metric and type.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Template {
    /// Unique name.
    pub name: String,
    /// The part it describes.
    pub part: String,
    /// Effect metric.
    pub metric: Metric,
    /// Template type.
    #[serde(rename = "type")]
    pub template_type: TemplateType,
    /// Feature names (L = their number).
    pub features: Vec<String>,
    /// Free text.
    #[serde(default)]
    pub description: String,
}

/// A validated knowledge base.
#[derive(Clone, Debug, PartialEq)]
pub struct KnowledgeBase {
    /// Declared roles.
    pub roles: Vec<RoleDef>,
    /// Features, in file order.
    pub features: Vec<FeatureDef>,
    /// Parts.
    pub parts: Vec<PartDef>,
    /// Templates, in file order (the tie-break order of the ranking).
    pub templates: Vec<Template>,
    feature_index: BTreeMap<String, usize>,
}

impl fmt::Display for Metric {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Metric::Absolute => "absolute",
            Metric::Relative => "relative",
        })
    }
}

impl fmt::Display for TemplateType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            TemplateType::Position => "position",
            TemplateType::Orientation => "orientation",
            TemplateType::Pose => "pose",
            TemplateType::Displacement => "displacement",
        })
    }
}

// ---- the file layout: flat tables, checked field by field against the kind ----

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileKb {
    #[serde(default, rename = "role")]
    roles: Vec<FileRole>,
    #[serde(default, rename = "feature")]
    features: Vec<FileFeature>,
    #[serde(default, rename = "part")]
    parts: Vec<FilePart>,
    #[serde(default, rename = "template")]
    templates: Vec<Template>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRole {
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    default: Option<String>,
    #[serde(default)]
    still: bool,
    #[serde(default)]
    description: String,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FilePart {
    name: String,
    #[serde(default)]
    moved_if: Vec<String>,
    #[serde(default)]
    description: String,
}

#[derive(Debug, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileFeature {
    name: String,
    kind: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    key: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    frame: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    other: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    in_frame: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    axis: Option<Axis>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    component: Option<QuatComponent>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    planar: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    resolution: Option<f64>,
    #[serde(default)]
    description: String,
}

impl FileFeature {
    fn into_def(self) -> Result<FeatureDef> {
        let name = self.name.clone();
        let bad = |problem: String| RelevanceError::InvalidFeature { feature: name.clone(), problem };
        // Which optional fields each kind takes; any other field given is an error.
        let allowed: &[&str] = match self.kind.as_str() {
            "value" => &["key"],
            "position" => &["frame", "axis"],
            "orientation" => &["frame", "component"],
            "distance" => &["frame", "other", "planar"],
            "angle" => &["frame", "other"],
            "displacement" => &["frame", "axis", "in_frame"],
            other => {
                return Err(bad(format!(
                    "unknown kind '{other}', expected one of value, position, orientation, distance, angle, displacement"
                )));
            }
        };
        let present = [
            ("key", self.key.is_some()),
            ("frame", self.frame.is_some()),
            ("other", self.other.is_some()),
            ("in_frame", self.in_frame.is_some()),
            ("axis", self.axis.is_some()),
            ("component", self.component.is_some()),
            ("planar", self.planar.is_some()),
        ];
        for (field, given) in present {
            if given && !allowed.contains(&field) {
                return Err(bad(format!("field '{field}' does not apply to kind '{}'", self.kind)));
            }
        }
        let need = |v: Option<String>, field: &str| v.ok_or_else(|| bad(format!("kind '{}' needs field '{field}'", self.kind)));
        let kind = match self.kind.as_str() {
            "value" => FeatureKind::Value { key: need(self.key, "key")? },
            "position" => FeatureKind::Position {
                frame: need(self.frame, "frame")?,
                axis: self.axis.ok_or_else(|| bad("kind 'position' needs field 'axis'".into()))?,
            },
            "orientation" => FeatureKind::Orientation {
                frame: need(self.frame, "frame")?,
                component: self.component.ok_or_else(|| bad("kind 'orientation' needs field 'component'".into()))?,
            },
            "distance" => FeatureKind::Distance {
                frame: need(self.frame, "frame")?,
                other: need(self.other, "other")?,
                planar: self.planar.unwrap_or(false),
            },
            "angle" => FeatureKind::Angle { frame: need(self.frame, "frame")?, other: need(self.other, "other")? },
            // The kind list above is exhaustive; this arm is "displacement".
            _ => FeatureKind::Displacement {
                frame: need(self.frame, "frame")?,
                axis: self.axis.ok_or_else(|| bad("kind 'displacement' needs field 'axis'".into()))?,
                in_frame: need(self.in_frame, "in_frame")?,
            },
        };
        let resolution = self.resolution.unwrap_or_else(|| kind.default_resolution());
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(bad(format!("resolution is {resolution}, expected a finite number > 0")));
        }
        Ok(FeatureDef { name: self.name, kind, resolution, description: self.description })
    }

    fn from_def(def: &FeatureDef) -> Self {
        let mut f = FileFeature {
            name: def.name.clone(),
            kind: def.kind.name().to_string(),
            resolution: Some(def.resolution),
            description: def.description.clone(),
            ..Default::default()
        };
        match &def.kind {
            FeatureKind::Value { key } => f.key = Some(key.clone()),
            FeatureKind::Position { frame, axis } => {
                f.frame = Some(frame.clone());
                f.axis = Some(*axis);
            }
            FeatureKind::Orientation { frame, component } => {
                f.frame = Some(frame.clone());
                f.component = Some(*component);
            }
            FeatureKind::Distance { frame, other, planar } => {
                f.frame = Some(frame.clone());
                f.other = Some(other.clone());
                f.planar = Some(*planar);
            }
            FeatureKind::Angle { frame, other } => {
                f.frame = Some(frame.clone());
                f.other = Some(other.clone());
            }
            FeatureKind::Displacement { frame, axis, in_frame } => {
                f.frame = Some(frame.clone());
                f.axis = Some(*axis);
                f.in_frame = Some(in_frame.clone());
            }
        }
        f
    }
}

fn check_unique<'a>(what: &'static str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut seen = BTreeSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(RelevanceError::Duplicate { what, name: n.to_string() });
        }
    }
    Ok(())
}

impl KnowledgeBase {
    /// Parses and validates a knowledge base from TOML text.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let file: FileKb = toml::from_str(text).map_err(|e| RelevanceError::KnowledgeBaseSyntax(e.to_string()))?;
        let features = file.features.into_iter().map(FileFeature::into_def).collect::<Result<Vec<_>>>()?;
        let roles = file
            .roles
            .into_iter()
            .map(|r| RoleDef { name: r.name, default: r.default, still: r.still, description: r.description })
            .collect();
        let parts = file.parts.into_iter().map(|p| PartDef { name: p.name, moved_if: p.moved_if, description: p.description }).collect();
        Self::new(roles, features, parts, file.templates)
    }

    /// The shipped *move* knowledge base (`learning/data/move_templates.toml`).
    pub fn move_default() -> Result<Self> {
        Self::from_toml_str(MOVE_TEMPLATES_TOML)
    }

    /// Builds and validates a knowledge base from its parts.
    ///
    /// Checks: unique names; every feature's roles declared; resolutions > 0; every part's
    /// `moved_if` and every template's features defined; every template's part declared;
    /// templates non-empty without repeated features.
    pub fn new(roles: Vec<RoleDef>, features: Vec<FeatureDef>, parts: Vec<PartDef>, templates: Vec<Template>) -> Result<Self> {
        check_unique("role", roles.iter().map(|r| r.name.as_str()))?;
        check_unique("feature", features.iter().map(|f| f.name.as_str()))?;
        check_unique("part", parts.iter().map(|p| p.name.as_str()))?;
        check_unique("template", templates.iter().map(|t| t.name.as_str()))?;
        let role_names: BTreeSet<&str> = roles.iter().map(|r| r.name.as_str()).collect();
        for f in &features {
            for role in f.kind.roles() {
                if !role_names.contains(role) {
                    return Err(RelevanceError::UnknownRole {
                        feature: f.name.clone(),
                        role: role.to_string(),
                        declared: role_names.iter().copied().collect::<Vec<_>>().join(", "),
                    });
                }
            }
            if !(f.resolution.is_finite() && f.resolution > 0.0) {
                return Err(RelevanceError::InvalidFeature {
                    feature: f.name.clone(),
                    problem: format!("resolution is {}, expected a finite number > 0", f.resolution),
                });
            }
        }
        let feature_index: BTreeMap<String, usize> = features.iter().enumerate().map(|(i, f)| (f.name.clone(), i)).collect();
        for p in &parts {
            for f in &p.moved_if {
                if !feature_index.contains_key(f) {
                    return Err(RelevanceError::UnknownPartFeature { part: p.name.clone(), feature: f.clone() });
                }
            }
        }
        let part_names: BTreeSet<&str> = parts.iter().map(|p| p.name.as_str()).collect();
        for t in &templates {
            if !part_names.contains(t.part.as_str()) {
                return Err(RelevanceError::UnknownPart { template: t.name.clone(), part: t.part.clone() });
            }
            if t.features.is_empty() {
                return Err(RelevanceError::InvalidTemplate {
                    template: t.name.clone(),
                    problem: "it lists no features, expected at least one".into(),
                });
            }
            let mut seen = BTreeSet::new();
            for f in &t.features {
                if !feature_index.contains_key(f) {
                    return Err(RelevanceError::UnknownFeature { template: t.name.clone(), feature: f.clone() });
                }
                if !seen.insert(f.as_str()) {
                    return Err(RelevanceError::InvalidTemplate {
                        template: t.name.clone(),
                        problem: format!("feature '{f}' is listed twice"),
                    });
                }
            }
        }
        Ok(Self { roles, features, parts, templates, feature_index })
    }

    /// Adds a template after validating it against this knowledge base.
    pub fn add_template(&mut self, template: Template) -> Result<()> {
        let mut templates = self.templates.clone();
        templates.push(template);
        *self = Self::new(self.roles.clone(), self.features.clone(), self.parts.clone(), templates)?;
        Ok(())
    }

    /// Adds a feature after validating it against this knowledge base.
    pub fn add_feature(&mut self, feature: FeatureDef) -> Result<()> {
        let mut features = self.features.clone();
        features.push(feature);
        *self = Self::new(self.roles.clone(), features, self.parts.clone(), self.templates.clone())?;
        Ok(())
    }

    /// The knowledge base as TOML text in the file layout (round-trips through `from_toml_str`).
    pub fn to_toml_string(&self) -> Result<String> {
        let file = FileKb {
            roles: self
                .roles
                .iter()
                .map(|r| FileRole { name: r.name.clone(), default: r.default.clone(), still: r.still, description: r.description.clone() })
                .collect(),
            features: self.features.iter().map(FileFeature::from_def).collect(),
            parts: self
                .parts
                .iter()
                .map(|p| FilePart { name: p.name.clone(), moved_if: p.moved_if.clone(), description: p.description.clone() })
                .collect(),
            templates: self.templates.clone(),
        };
        toml::to_string(&file).map_err(|e| RelevanceError::KnowledgeBaseSyntax(e.to_string()))
    }

    /// The feature named `name`.
    pub fn feature(&self, name: &str) -> Option<&FeatureDef> {
        self.feature_index.get(name).map(|&i| &self.features[i])
    }

    /// Index of the feature named `name` in `features`.
    pub fn feature_position(&self, name: &str) -> Option<usize> {
        self.feature_index.get(name).copied()
    }

    /// The template named `name`.
    pub fn template(&self, name: &str) -> Option<&Template> {
        self.templates.iter().find(|t| t.name == name)
    }

    /// The part named `name`.
    pub fn part(&self, name: &str) -> Option<&PartDef> {
        self.parts.iter().find(|p| p.name == name)
    }

    /// `roles` plus, for every role it leaves unmapped, the recorded frame named exactly like
    /// the role (`object_1` recorded as `object_1_x` ..), ahead of the role's default: a file
    /// whose frames are named like the roles needs no mapping. `frames` are the frames the
    /// demonstrations record.
    pub fn roles_named_like_frames<'a>(&self, roles: &FrameRoles, frames: impl IntoIterator<Item = &'a str>) -> FrameRoles {
        let frames: BTreeSet<&str> = frames.into_iter().collect();
        self.roles
            .iter()
            .filter(|r| roles.get(&r.name).is_none() && frames.contains(r.name.as_str()))
            .fold(roles.clone(), |acc, r| acc.with(r.name.clone(), r.name.clone()))
    }

    /// The frame for `role`: the experiment's mapping, else the role's default, else an error naming `feature`.
    pub fn resolve_role(&self, role: &str, roles: &FrameRoles, feature: &str) -> Result<String> {
        if let Some(frame) = roles.get(role) {
            return Ok(frame.to_string());
        }
        self.roles
            .iter()
            .find(|r| r.name == role)
            .and_then(|r| r.default.clone())
            .ok_or_else(|| RelevanceError::UnmappedRole { role: role.to_string(), feature: feature.to_string() })
    }

    /// This knowledge base with no `still` roles (no pose is carried between snapshots).
    pub fn without_still_roles(mut self) -> Self {
        for r in &mut self.roles {
            r.still = false;
        }
        self
    }

    /// Names of the features used by some template or part, in `features` order.
    pub fn used_features(&self) -> Vec<&str> {
        let used: BTreeSet<&str> = self
            .templates
            .iter()
            .flat_map(|t| t.features.iter())
            .chain(self.parts.iter().flat_map(|p| p.moved_if.iter()))
            .map(String::as_str)
            .collect();
        self.features.iter().map(|f| f.name.as_str()).filter(|n| used.contains(n)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 17, item 3: frames named like the roles map without `--role`; a mapping wins.
    #[test]
    fn frames_named_like_roles_map_by_default() {
        let kb = KnowledgeBase::move_default().unwrap();
        let roles = kb.roles_named_like_frames(&FrameRoles::new().with("object_2", "table_3"), ["object_1", "object_2", "base_link"]);
        assert_eq!(roles.get("object_1"), Some("object_1"));
        assert_eq!(roles.get("object_2"), Some("table_3"));
        assert_eq!(roles.get("tool_tip"), None, "no frame named tool_tip: the default stays");
    }

    const SMALL: &str = r#"
[[role]]
name = "base"
default = "base_link"

[[feature]]
name = "bx"
kind = "position"
frame = "base"
axis = "x"

[[part]]
name = "base"
moved_if = ["bx"]

[[template]]
name = "t"
part = "base"
metric = "absolute"
type = "position"
features = ["bx"]
description = "x"
"#;

    #[test]
    fn shipped_knowledge_base_has_the_27_templates_of_table_2() {
        let kb = KnowledgeBase::move_default().unwrap();
        assert_eq!(kb.templates.len(), 27);
        let arm = kb.templates.iter().filter(|t| t.part == "arm").count();
        let base = kb.templates.iter().filter(|t| t.part == "base").count();
        assert_eq!((arm, base), (14, 13));
        for part in ["arm", "base"] {
            let of = |m: Metric, ty: TemplateType| {
                kb.templates.iter().filter(|t| t.part == part && t.metric == m && t.template_type == ty).count()
            };
            let abs_pos = if part == "arm" { 2 } else { 1 }; // the arm has joints and tool-tip position
            assert_eq!(of(Metric::Absolute, TemplateType::Position), abs_pos);
            assert_eq!(of(Metric::Absolute, TemplateType::Orientation), 1);
            assert_eq!(of(Metric::Absolute, TemplateType::Pose), 1);
            assert_eq!(of(Metric::Relative, TemplateType::Position), 3);
            assert_eq!(of(Metric::Relative, TemplateType::Orientation), 3);
            assert_eq!(of(Metric::Relative, TemplateType::Pose), 3);
            assert_eq!(of(Metric::Relative, TemplateType::Displacement), 1);
        }
        // L as in the original: joints 5, relative 1 per object and type, pose 2 per object.
        let l = |n: &str| kb.template(n).unwrap().features.len();
        assert_eq!(l("arm_joints"), 5);
        assert_eq!(l("arm_absolute_pose"), 7);
        assert_eq!(l("arm_relative_pose_objects_1_2"), 4);
        assert_eq!(l("base_absolute_pose"), 4);
        assert_eq!(l("base_relative_position_object_1"), 1);
    }

    #[test]
    fn knowledge_base_round_trips_through_toml() {
        let kb = KnowledgeBase::move_default().unwrap();
        let text = kb.to_toml_string().unwrap();
        let again = KnowledgeBase::from_toml_str(&text).unwrap();
        assert_eq!(kb, again);
    }

    #[test]
    fn template_with_unknown_feature_is_an_error_naming_both() {
        let text = SMALL.replace(r#"features = ["bx"]"#, r#"features = ["bx", "by"]"#);
        let e = KnowledgeBase::from_toml_str(&text).unwrap_err();
        assert_eq!(e, RelevanceError::UnknownFeature { template: "t".into(), feature: "by".into() });
        assert_eq!(e.to_string(), "knowledge base: template 't' names unknown feature 'by'");
    }

    #[test]
    fn other_knowledge_base_errors_name_the_entry() {
        let e = KnowledgeBase::from_toml_str(&SMALL.replace("frame = \"base\"", "frame = \"tool\"")).unwrap_err();
        assert!(matches!(e, RelevanceError::UnknownRole { ref feature, ref role, .. } if feature == "bx" && role == "tool"));
        let e = KnowledgeBase::from_toml_str(&SMALL.replace("axis = \"x\"", "axis = \"x\"\nother = \"base\"")).unwrap_err();
        assert_eq!(e.to_string(), "knowledge base: feature 'bx': field 'other' does not apply to kind 'position'");
        let e = KnowledgeBase::from_toml_str(&SMALL.replace("axis = \"x\"\n", "")).unwrap_err();
        assert!(e.to_string().contains("kind 'position' needs field 'axis'"));
        let e = KnowledgeBase::from_toml_str(&SMALL.replace("kind = \"position\"", "kind = \"colour\"")).unwrap_err();
        assert!(e.to_string().contains("unknown kind 'colour'"));
        let e = KnowledgeBase::from_toml_str(&SMALL.replace("part = \"base\"", "part = \"leg\"")).unwrap_err();
        assert!(matches!(e, RelevanceError::UnknownPart { ref part, .. } if part == "leg"));
        let e = KnowledgeBase::from_toml_str(&SMALL.replace("moved_if = [\"bx\"]", "moved_if = [\"q\"]")).unwrap_err();
        assert!(matches!(e, RelevanceError::UnknownPartFeature { ref feature, .. } if feature == "q"));
        let e = KnowledgeBase::from_toml_str(&SMALL.replace("axis = \"x\"", "axis = \"x\"\nresolution = -1.0")).unwrap_err();
        assert!(e.to_string().contains("resolution is -1"));
        let e = KnowledgeBase::from_toml_str(&format!("{SMALL}\n[[feature]]\nname = \"bx\"\nkind = \"value\"\nkey = \"k\"\n")).unwrap_err();
        assert_eq!(e, RelevanceError::Duplicate { what: "feature", name: "bx".into() });
        let e = KnowledgeBase::from_toml_str(&SMALL.replace("description = \"x\"", "colour = 3")).unwrap_err();
        assert!(matches!(e, RelevanceError::KnowledgeBaseSyntax(ref m) if m.contains("colour")));
    }

    #[test]
    fn add_template_validates() {
        let mut kb = KnowledgeBase::from_toml_str(SMALL).unwrap();
        let t = Template {
            name: "t2".into(),
            part: "base".into(),
            metric: Metric::Absolute,
            template_type: TemplateType::Position,
            features: vec!["nope".into()],
            description: String::new(),
        };
        assert!(matches!(kb.add_template(t.clone()), Err(RelevanceError::UnknownFeature { .. })));
        assert_eq!(kb.templates.len(), 1);
        kb.add_template(Template { features: vec!["bx".into()], ..t }).unwrap();
        assert_eq!(kb.templates.len(), 2);
    }

    #[test]
    fn roles_resolve_from_experiment_then_default() {
        let kb = KnowledgeBase::move_default().unwrap();
        let roles = FrameRoles::objects("box", "cavity");
        assert_eq!(kb.resolve_role("object_1", &roles, "f").unwrap(), "box");
        assert_eq!(kb.resolve_role("base", &roles, "f").unwrap(), "base_link");
        let e = kb.resolve_role("object_2", &FrameRoles::new(), "f").unwrap_err();
        assert_eq!(e.to_string(), "role 'object_2' has no frame: the experiment's frame roles must name it (needed by feature 'f')");
    }
}
