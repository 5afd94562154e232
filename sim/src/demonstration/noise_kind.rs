//! The kinds of recording imperfection (tracker noise, drift, occlusions, outliers, narration
//! mistakes) as one-number levels, for sweeps of how identification degrades.

use super::NoiseParams;

/// A level outside a kind's range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{} level {level}: expected 0 to {max} ({})", .kind.name(), .kind.unit())]
pub struct LevelError {
    /// The kind.
    pub kind: NoiseKind,
    /// The level asked for.
    pub level: f64,
    /// The largest level accepted.
    pub max: f64,
}

/// A kind of recording imperfection that `slhap plot noise` sweeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseKind {
    /// White position noise (mm s.d.; rotation noise half as many degrees,
    /// per-utterance narration jitter 0.6 s per mm).
    Position,
    /// Drifting marker bias (mm, stationary s.d.).
    Drift,
    /// Occlusion gaps per marker per minute.
    Occlusion,
    /// Single-frame outliers per marker and frame.
    Outliers,
    /// Narration mistakes per utterance.
    Misnarration,
}

impl NoiseKind {
    /// Every kind, in the order `--kind all` draws them.
    pub const ALL: [NoiseKind; 5] =
        [NoiseKind::Position, NoiseKind::Drift, NoiseKind::Occlusion, NoiseKind::Outliers, NoiseKind::Misnarration];

    /// Parses a `--kind` name.
    pub fn parse(s: &str) -> Option<NoiseKind> {
        NoiseKind::ALL.into_iter().find(|k| k.name() == s)
    }

    /// Its command-line name.
    pub fn name(self) -> &'static str {
        match self {
            NoiseKind::Position => "position",
            NoiseKind::Drift => "drift",
            NoiseKind::Occlusion => "occlusion",
            NoiseKind::Outliers => "outliers",
            NoiseKind::Misnarration => "misnarration",
        }
    }

    /// What a level means, for axis labels.
    pub fn unit(self) -> &'static str {
        match self {
            NoiseKind::Position => "position noise s.d. (mm)",
            NoiseKind::Drift => "marker drift s.d. (mm)",
            NoiseKind::Occlusion => "occlusion gaps per marker per minute",
            NoiseKind::Outliers => "outliers per marker and frame",
            NoiseKind::Misnarration => "narration mistakes per utterance",
        }
    }

    /// The levels swept by default (the default noise is among them).
    pub fn default_levels(self) -> &'static [f64] {
        match self {
            NoiseKind::Position => &[0.5, 1.0, 2.0, 4.0],
            NoiseKind::Drift => &[0.0, 0.3, 1.0, 3.0],
            NoiseKind::Occlusion => &[0.0, 2.0, 6.0, 12.0],
            NoiseKind::Outliers => &[0.0, 0.0005, 0.002, 0.01],
            NoiseKind::Misnarration => &[0.0, 0.05, 0.1, 0.2],
        }
    }

    /// The default noise with this kind set to `level`, or an error naming the range.
    pub fn params(self, level: f64) -> Result<NoiseParams, LevelError> {
        let hi = match self {
            NoiseKind::Position | NoiseKind::Drift => 20.0,
            NoiseKind::Occlusion => 60.0,
            NoiseKind::Outliers => 0.1,
            NoiseKind::Misnarration => 1.0,
        };
        if !(level.is_finite() && (0.0..=hi).contains(&level)) {
            return Err(LevelError { kind: self, level, max: hi });
        }
        let d = NoiseParams::default();
        Ok(match self {
            NoiseKind::Position => {
                NoiseParams { position_sd: level / 1000.0, rotation_sd: (level * 0.5).to_radians(), narration_jitter: 0.6 * level, ..d }
            }
            NoiseKind::Drift => NoiseParams { drift_sd: level / 1000.0, ..d },
            NoiseKind::Occlusion => NoiseParams { occlusions_per_minute: level, ..d },
            NoiseKind::Outliers => NoiseParams { outlier_probability: level, ..d },
            NoiseKind::Misnarration => NoiseParams { misnarration_rate: level, ..d },
        })
    }
}
