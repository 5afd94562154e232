//! The slhap MCAP layout in one place (DESIGN.md section 5): topics, schema names,
//! encodings, the JSON schemas of slhap's own messages, and the metadata names and keys.
//! The writer writes exactly this and the reader refuses anything else.

/// Topic of the motion-capture poses: one `foxglove.FrameTransforms` per frame.
pub const TOPIC_TF: &str = "/tf";
/// Topic of the scene's shapes: one `foxglove.SceneUpdate`, at the first frame's time.
pub const TOPIC_SCENE: &str = "/scene";
/// Topic of the narration: one `slhap.Narration` per utterance.
pub const TOPIC_NARRATION: &str = "/narration";
/// Topic of the narration as text for Foxglove's log panel: one `foxglove.Log` per utterance.
pub const TOPIC_NARRATION_LOG: &str = "/narration/log";
/// Topic of the ground truth: one `slhap.PrimitiveSpan` per primitive occurrence.
pub const TOPIC_GROUND_TRUTH: &str = "/ground_truth/primitives";
/// Topic of the robot's joints: one `slhap.JointState` per sample.
pub const TOPIC_JOINT_STATES: &str = "/youbot/joint_states";
/// Topic of the feature snapshots of move demonstrations: one `slhap.FeatureSnapshot` each.
pub const TOPIC_SNAPSHOTS: &str = "/snapshots";

/// Schema name of `/tf` messages.
pub const SCHEMA_FRAME_TRANSFORMS: &str = "foxglove.FrameTransforms";
/// Schema name of `/scene` messages.
pub const SCHEMA_SCENE_UPDATE: &str = "foxglove.SceneUpdate";
/// Schema name of `/narration/log` messages.
pub const SCHEMA_LOG: &str = "foxglove.Log";
/// Schema name of `/narration` messages.
pub const SCHEMA_NARRATION: &str = "slhap.Narration";
/// Schema name of `/ground_truth/primitives` messages.
pub const SCHEMA_PRIMITIVE_SPAN: &str = "slhap.PrimitiveSpan";
/// Schema name of `/youbot/joint_states` messages.
pub const SCHEMA_JOINT_STATE: &str = "slhap.JointState";
/// Schema name of `/snapshots` messages.
pub const SCHEMA_FEATURE_SNAPSHOT: &str = "slhap.FeatureSnapshot";

/// Schema encoding of Foxglove's well-known types (a serialized FileDescriptorSet).
pub const SCHEMA_ENCODING_PROTOBUF: &str = "protobuf";
/// Schema encoding of slhap's own types.
pub const SCHEMA_ENCODING_JSONSCHEMA: &str = "jsonschema";
/// Message encoding of Foxglove's well-known types.
pub const MESSAGE_ENCODING_PROTOBUF: &str = "protobuf";
/// Message encoding of slhap's own types.
pub const MESSAGE_ENCODING_JSON: &str = "json";

/// Name of the metadata record that describes the recording (written first).
pub const METADATA_DEMONSTRATION: &str = "slhap.demonstration";
/// Name of the metadata record written by `finish`/`finish_partial` (last in the data section).
pub const METADATA_RECORDING: &str = "slhap.recording";
/// Value of the `layout` key: the version of this layout.
pub const LAYOUT_VERSION: &str = "slhap-mcap/1";

/// Keys of the `slhap.demonstration` metadata record (values are strings; structured
/// values are JSON strings).
pub mod meta_keys {
    /// The layout version, [`super::LAYOUT_VERSION`].
    pub const LAYOUT: &str = "layout";
    /// `demonstration`, `moves` or `episode`.
    pub const KIND: &str = "kind";
    /// The plan's name.
    pub const PLAN: &str = "plan";
    /// The plan's primitives: JSON list of `{primitive, target, reference}`.
    pub const STEPS: &str = "steps";
    /// Who demonstrated.
    pub const USER: &str = "user";
    /// The user's style parameters: JSON object of numbers.
    pub const USER_STYLE: &str = "user_style";
    /// The seed, in decimal.
    pub const SEED: &str = "seed";
    /// Noise settings: JSON object.
    pub const NOISE: &str = "noise";
    /// The scene's name.
    pub const SCENE: &str = "scene";
    /// Generator name and version.
    pub const GENERATOR: &str = "generator";
    /// Names of the tracked frames: JSON list of strings.
    pub const FRAME_NAMES: &str = "frame_names";
    /// Anything else: JSON object of strings.
    pub const EXTRA: &str = "extra";
    /// Name of the scene file attachment (empty: none).
    pub const SCENE_FILE: &str = "scene_file";
    /// Name of the URDF attachment (key absent: none).
    pub const URDF_FILE: &str = "urdf_file";
}

/// Keys of the `slhap.recording` metadata record.
pub mod recording_keys {
    /// `complete` or `partial`.
    pub const STATUS: &str = "status";
    /// Why a partial file was finished early (only when partial).
    pub const REASON: &str = "reason";
    /// Number of `/tf` messages written.
    pub const FRAMES: &str = "frames";
    /// Number of `/narration` messages written.
    pub const UTTERANCES: &str = "utterances";
    /// Number of `/ground_truth/primitives` messages written.
    pub const SPANS: &str = "spans";
    /// Number of `/snapshots` messages written.
    pub const SNAPSHOTS: &str = "snapshots";
    /// Number of `/youbot/joint_states` messages written.
    pub const JOINT_STATES: &str = "joint_states";
}

/// Key of the `/scene` entity metadata entry that lists the entity's shapes
/// (JSON list of `{"order": n, "id": "..."}`, cubes first, then cylinders, then spheres).
pub const SCENE_SHAPES_KEY: &str = "slhap.shapes";
/// Parent frame of every `/tf` transform.
pub const WORLD_FRAME: &str = "world";
/// `name` field of `/narration/log` messages.
pub const NARRATION_LOG_NAME: &str = "narration";
/// Media type of a scene file attachment.
pub const MEDIA_TYPE_SCENE: &str = "application/toml";
/// Media type of a URDF attachment.
pub const MEDIA_TYPE_URDF: &str = "application/xml";

/// What one topic of the layout carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TopicSpec {
    /// The topic name.
    pub topic: &'static str,
    /// The schema name.
    pub schema_name: &'static str,
    /// The schema encoding (`protobuf` or `jsonschema`).
    pub schema_encoding: &'static str,
    /// The message encoding (`protobuf` or `json`).
    pub message_encoding: &'static str,
}

/// Every topic of the layout, in the order the writer adds their channels.
pub const TOPICS: [TopicSpec; 7] = [
    TopicSpec {
        topic: TOPIC_TF,
        schema_name: SCHEMA_FRAME_TRANSFORMS,
        schema_encoding: SCHEMA_ENCODING_PROTOBUF,
        message_encoding: MESSAGE_ENCODING_PROTOBUF,
    },
    TopicSpec {
        topic: TOPIC_SCENE,
        schema_name: SCHEMA_SCENE_UPDATE,
        schema_encoding: SCHEMA_ENCODING_PROTOBUF,
        message_encoding: MESSAGE_ENCODING_PROTOBUF,
    },
    TopicSpec {
        topic: TOPIC_NARRATION,
        schema_name: SCHEMA_NARRATION,
        schema_encoding: SCHEMA_ENCODING_JSONSCHEMA,
        message_encoding: MESSAGE_ENCODING_JSON,
    },
    TopicSpec {
        topic: TOPIC_NARRATION_LOG,
        schema_name: SCHEMA_LOG,
        schema_encoding: SCHEMA_ENCODING_PROTOBUF,
        message_encoding: MESSAGE_ENCODING_PROTOBUF,
    },
    TopicSpec {
        topic: TOPIC_GROUND_TRUTH,
        schema_name: SCHEMA_PRIMITIVE_SPAN,
        schema_encoding: SCHEMA_ENCODING_JSONSCHEMA,
        message_encoding: MESSAGE_ENCODING_JSON,
    },
    TopicSpec {
        topic: TOPIC_JOINT_STATES,
        schema_name: SCHEMA_JOINT_STATE,
        schema_encoding: SCHEMA_ENCODING_JSONSCHEMA,
        message_encoding: MESSAGE_ENCODING_JSON,
    },
    TopicSpec {
        topic: TOPIC_SNAPSHOTS,
        schema_name: SCHEMA_FEATURE_SNAPSHOT,
        schema_encoding: SCHEMA_ENCODING_JSONSCHEMA,
        message_encoding: MESSAGE_ENCODING_JSON,
    },
];

/// The layout's entry for `topic`, if it is one of ours.
pub fn topic_spec(topic: &str) -> Option<&'static TopicSpec> {
    TOPICS.iter().find(|t| t.topic == topic)
}

/// JSON schema of `slhap.Narration`.
pub const JSON_SCHEMA_NARRATION: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "slhap.Narration",
  "description": "One narrated utterance and the primitive call it names. timestamp = log time = onset.",
  "type": "object",
  "properties": {
    "timestamp": {"$ref": "#/$defs/time"},
    "utterance": {"type": "string", "description": "What was said"},
    "primitive": {"$ref": "#/$defs/primitive"},
    "args": {"$ref": "#/$defs/args"},
    "onset": {"type": "number", "minimum": 0, "description": "When speech began (s, simulation time)"},
    "duration": {"type": "number", "minimum": 0, "description": "How long it lasted (s)"}
  },
  "required": ["timestamp", "utterance", "primitive", "args", "onset", "duration"],
  "additionalProperties": false,
  "$defs": {
    "time": {"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0, "maximum": 4294967295}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}, "required": ["sec", "nsec"], "additionalProperties": false},
    "primitive": {"enum": ["PickUpNut", "PutDownNut", "Screw", "Unscrew", "PickUpTire", "PutDownTire", "Hang", "Unhang"]},
    "args": {"type": "object", "properties": {"target": {"type": "string"}, "reference": {"type": "string"}}, "required": ["target", "reference"], "additionalProperties": false}
  }
}"##;

/// JSON schema of `slhap.PrimitiveSpan`.
pub const JSON_SCHEMA_PRIMITIVE_SPAN: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "slhap.PrimitiveSpan",
  "description": "Ground truth of one primitive occurrence (DESIGN.md section 4). timestamp = log time = start.",
  "type": "object",
  "properties": {
    "timestamp": {"$ref": "#/$defs/time"},
    "index": {"type": "integer", "minimum": 0, "description": "Position in the plan"},
    "primitive": {"$ref": "#/$defs/primitive"},
    "args": {"$ref": "#/$defs/args"},
    "start": {"type": "number", "description": "Start of the core (s)"},
    "end": {"type": "number", "description": "End of the core (s)"},
    "start_band": {"$ref": "#/$defs/interval"},
    "end_band": {"$ref": "#/$defs/interval"},
    "essential": {"$ref": "#/$defs/interval"},
    "corrections": {"type": "integer", "minimum": 0, "description": "Jams noticed and corrected"},
    "transition_start": {"type": "number", "description": "When the hand set off for this primitive (s)"},
    "false_starts": {"type": "integer", "minimum": 0, "description": "Times the hand first headed for a wrong object in the transition"},
    "regrasps": {"type": "integer", "minimum": 0, "description": "Grasps let go and taken again in the core"},
    "hesitations": {"type": "integer", "minimum": 0, "description": "Motions in the core stopped part way and resumed"},
    "narration": {
      "description": "What the narration of this primitive said: spoken as performed, a wrong reference object, or nothing",
      "oneOf": [
        {"type": "object", "properties": {"kind": {"const": "spoken"}}, "required": ["kind"], "additionalProperties": false},
        {"type": "object", "properties": {"kind": {"const": "wrong_reference"}, "said": {"type": "string"}}, "required": ["kind", "said"], "additionalProperties": false},
        {"type": "object", "properties": {"kind": {"const": "skipped"}}, "required": ["kind"], "additionalProperties": false}
      ]
    }
  },
  "required": ["timestamp", "index", "primitive", "args", "start", "end", "start_band", "end_band", "essential", "corrections", "transition_start", "false_starts", "regrasps", "hesitations", "narration"],
  "additionalProperties": false,
  "$defs": {
    "time": {"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0, "maximum": 4294967295}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}, "required": ["sec", "nsec"], "additionalProperties": false},
    "primitive": {"enum": ["PickUpNut", "PutDownNut", "Screw", "Unscrew", "PickUpTire", "PutDownTire", "Hang", "Unhang"]},
    "args": {"type": "object", "properties": {"target": {"type": "string"}, "reference": {"type": "string"}}, "required": ["target", "reference"], "additionalProperties": false},
    "interval": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2, "description": "[from, to] (s)"}
  }
}"##;

/// JSON schema of `slhap.JointState`.
pub const JSON_SCHEMA_JOINT_STATE: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "slhap.JointState",
  "description": "The robot's joints at one instant; the four lists have one entry per joint. timestamp = log time.",
  "type": "object",
  "properties": {
    "timestamp": {"$ref": "#/$defs/time"},
    "names": {"type": "array", "items": {"type": "string"}},
    "positions": {"type": "array", "items": {"type": "number"}, "description": "rad or m"},
    "velocities": {"type": "array", "items": {"type": "number"}, "description": "rad/s or m/s"},
    "efforts": {"type": "array", "items": {"type": "number"}, "description": "N m or N"}
  },
  "required": ["timestamp", "names", "positions", "velocities", "efforts"],
  "additionalProperties": false,
  "$defs": {
    "time": {"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0, "maximum": 4294967295}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}, "required": ["sec", "nsec"], "additionalProperties": false}
  }
}"##;

/// JSON schema of `slhap.FeatureSnapshot`.
pub const JSON_SCHEMA_FEATURE_SNAPSHOT: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "slhap.FeatureSnapshot",
  "description": "Start or end state of one move demonstration: named numbers, null for a lost marker. timestamp = log time.",
  "type": "object",
  "properties": {
    "timestamp": {"$ref": "#/$defs/time"},
    "demo": {"type": "integer", "minimum": 0, "description": "Which demonstration of the file"},
    "phase": {"enum": ["start", "end"]},
    "features": {"type": "object", "additionalProperties": {"type": ["number", "null"]}, "description": "<frame>_x/_y/_z/_ox/_oy/_oz/_ow and arm_joint_1..5"},
    "labels": {"type": "object", "additionalProperties": {"type": "string"}, "description": "Non-numeric fields of an imported snapshot, as text (e.g. state = initial); empty for generated snapshots"}
  },
  "required": ["timestamp", "demo", "phase", "features", "labels"],
  "additionalProperties": false,
  "$defs": {
    "time": {"type": "object", "properties": {"sec": {"type": "integer", "minimum": 0, "maximum": 4294967295}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}, "required": ["sec", "nsec"], "additionalProperties": false}
  }
}"##;

/// The JSON schema registered for a JSON schema name of the layout.
pub fn json_schema(schema_name: &str) -> Option<&'static str> {
    match schema_name {
        SCHEMA_NARRATION => Some(JSON_SCHEMA_NARRATION),
        SCHEMA_PRIMITIVE_SPAN => Some(JSON_SCHEMA_PRIMITIVE_SPAN),
        SCHEMA_JOINT_STATE => Some(JSON_SCHEMA_JOINT_STATE),
        SCHEMA_FEATURE_SNAPSHOT => Some(JSON_SCHEMA_FEATURE_SNAPSHOT),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use foxglove::Encode;
    use foxglove::messages::{FrameTransforms, Log, SceneUpdate};
    use slhap_sim::task::Primitive;

    #[test]
    fn protobuf_schema_names_match_the_foxglove_crate() {
        for (name, schema) in [
            (SCHEMA_FRAME_TRANSFORMS, FrameTransforms::get_schema()),
            (SCHEMA_SCENE_UPDATE, SceneUpdate::get_schema()),
            (SCHEMA_LOG, Log::get_schema()),
        ] {
            let schema = schema.unwrap();
            assert_eq!(schema.name, name);
            assert_eq!(schema.encoding, SCHEMA_ENCODING_PROTOBUF);
            assert!(!schema.data.is_empty());
        }
        assert_eq!(FrameTransforms::get_message_encoding(), MESSAGE_ENCODING_PROTOBUF);
    }

    #[test]
    fn json_schemas_parse_and_name_themselves() {
        for spec in TOPICS.iter().filter(|t| t.schema_encoding == SCHEMA_ENCODING_JSONSCHEMA) {
            let text = json_schema(spec.schema_name).unwrap();
            let v: serde_json::Value = serde_json::from_str(text).unwrap();
            assert_eq!(v["title"], spec.schema_name);
            assert_eq!(v["additionalProperties"], false);
            let required = v["required"].as_array().unwrap();
            assert!(required.iter().any(|r| r == "timestamp"), "{} needs a timestamp", spec.schema_name);
            // Every property is required: the writer always writes all of them.
            assert_eq!(required.len(), v["properties"].as_object().unwrap().len());
        }
    }

    #[test]
    fn primitive_enums_list_exactly_the_vocabulary() {
        let names: Vec<&str> = Primitive::ALL.iter().map(|p| p.name()).collect();
        for text in [JSON_SCHEMA_NARRATION, JSON_SCHEMA_PRIMITIVE_SPAN] {
            let v: serde_json::Value = serde_json::from_str(text).unwrap();
            let listed: Vec<&str> = v["$defs"]["primitive"]["enum"].as_array().unwrap().iter().map(|s| s.as_str().unwrap()).collect();
            assert_eq!(listed, names);
        }
    }

    #[test]
    fn topics_are_unique_and_found() {
        for (i, a) in TOPICS.iter().enumerate() {
            assert_eq!(topic_spec(a.topic), Some(a));
            for b in &TOPICS[i + 1..] {
                assert_ne!(a.topic, b.topic);
            }
        }
        assert_eq!(topic_spec("/camera/rgb"), None);
    }
}
