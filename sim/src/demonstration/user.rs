//! A person's demonstration style, drawn from a seed. Every parameter and
//! its distribution is listed in the crate README; `UserStyle::draw(seed, k)`
//! gives user k the same style whatever the number of users.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, LogNormal};
use std::collections::BTreeMap;

/// How one person demonstrates.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct UserStyle {
    /// Scale of every motion's duration (1 = average; larger is slower).
    pub tempo: f64,
    /// Sideways bow of transition paths, as a fraction of their length.
    pub curvature: f64,
    /// How high above the objects the hand travels between primitives (m).
    pub transit_height: f64,
    /// Mean pause between motions (s).
    pub pause_mean: f64,
    /// Probability that an insertion starts misaligned enough to jam.
    pub correction_rate: f64,
    /// Standard deviation of the alignment error of an ordinary insertion (m).
    pub precision: f64,
    /// Where in a primitive the person habitually names it, in narration
    /// phase (0: the transition begins, 1: the core begins, 2: it ends,
    /// negative: seconds before the transition; see the crate README).
    pub narration_phase: f64,
    /// Standard deviation of one utterance's phase around the habit.
    pub narration_spread: f64,
    /// Speech rate (words per second).
    pub speech_rate: f64,
    /// Turns given to a nut when screwing or unscrewing.
    pub twist_turns: f64,
    /// Preferred heading of the hand about the vertical (rad).
    pub hand_yaw: f64,
    /// How often each phrasing of the narration grammar is chosen.
    pub phrasing_weights: [f64; 3],
    /// Standard deviation of the log of each motion's duration factor.
    pub motion_variability: f64,
    /// Probability that a motion inside a core stops part way, pauses and
    /// resumes.
    pub hesitation_rate: f64,
    /// Probability that a transition first heads for a wrong object.
    pub false_start_rate: f64,
    /// Probability that a pick-up's grasp is let go and taken again.
    pub regrasp_rate: f64,
    /// Size of the hand's idle wandering in a pause (m).
    pub fidget: f64,
    /// Preferred side the hand comes in from (rad, about the vertical).
    pub approach_azimuth: f64,
    /// How far to the side of the final descent the hand arrives (m).
    pub approach_offset: f64,
}

impl UserStyle {
    /// The style of user `index` (0-based) of the population `seed`.
    pub fn draw(seed: u64, index: usize) -> UserStyle {
        let mut rng = ChaCha8Rng::seed_from_u64(crate::seed::derive(seed, 0x5553_4552 + index as u64));
        // Lognormal(0, 0.2): 95 % of people within ×0.67–×1.48 of the mean.
        let tempo: f64 = LogNormal::new(0.0f64, 0.2).map(|d| d.sample(&mut rng)).unwrap_or(1.0);
        let tempo = tempo.clamp(0.6, 1.7);
        let w: [f64; 3] = [rng.random_range(0.2..1.0), rng.random_range(0.2..1.0), rng.random_range(0.2..1.0)];
        let total: f64 = w.iter().sum();
        UserStyle {
            tempo,
            curvature: rng.random_range(0.0..0.25),
            transit_height: rng.random_range(0.08..0.20),
            pause_mean: rng.random_range(0.15..0.6),
            correction_rate: rng.random_range(0.05..0.35),
            precision: rng.random_range(0.0002..0.0007),
            narration_phase: rng.random_range(-0.7..1.5),
            narration_spread: rng.random_range(0.1..0.35),
            speech_rate: rng.random_range(2.2..3.2),
            twist_turns: rng.random_range(0.75..2.0),
            hand_yaw: rng.random_range(-0.5..0.5),
            phrasing_weights: [w[0] / total, w[1] / total, w[2] / total],
            motion_variability: rng.random_range(0.08..0.22),
            hesitation_rate: rng.random_range(0.05..0.3),
            false_start_rate: rng.random_range(0.0..0.12),
            regrasp_rate: rng.random_range(0.0..0.25),
            fidget: rng.random_range(0.002..0.012),
            approach_azimuth: rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            approach_offset: rng.random_range(0.0..0.025),
        }
    }

    /// The style as named numbers (for recording metadata).
    pub fn to_map(&self) -> BTreeMap<String, f64> {
        let mut m = BTreeMap::new();
        m.insert("tempo".into(), self.tempo);
        m.insert("curvature".into(), self.curvature);
        m.insert("transit_height".into(), self.transit_height);
        m.insert("pause_mean".into(), self.pause_mean);
        m.insert("correction_rate".into(), self.correction_rate);
        m.insert("precision".into(), self.precision);
        m.insert("narration_phase".into(), self.narration_phase);
        m.insert("narration_spread".into(), self.narration_spread);
        m.insert("speech_rate".into(), self.speech_rate);
        m.insert("twist_turns".into(), self.twist_turns);
        m.insert("hand_yaw".into(), self.hand_yaw);
        m.insert("motion_variability".into(), self.motion_variability);
        m.insert("hesitation_rate".into(), self.hesitation_rate);
        m.insert("false_start_rate".into(), self.false_start_rate);
        m.insert("regrasp_rate".into(), self.regrasp_rate);
        m.insert("fidget".into(), self.fidget);
        m.insert("approach_azimuth".into(), self.approach_azimuth);
        m.insert("approach_offset".into(), self.approach_offset);
        for (i, w) in self.phrasing_weights.iter().enumerate() {
            m.insert(format!("phrasing_weight_{i}"), *w);
        }
        m
    }

    /// Picks a phrasing index by the user's weights.
    pub(crate) fn pick_phrasing(&self, rng: &mut impl Rng, count: usize) -> usize {
        let mut u: f64 = rng.random_range(0.0..1.0);
        for (i, w) in self.phrasing_weights.iter().enumerate().take(count) {
            if u < *w {
                return i;
            }
            u -= w;
        }
        0
    }
}

/// The seed of one demonstration of a dataset: the dataset seed, the plan and the 0-based user.
pub fn demo_seed(seed: u64, plan: &str, user: usize) -> u64 {
    crate::seed::demonstration(seed, plan, user)
}

/// The name of the 0-based user `index` of a dataset (`user 1`, ...).
pub fn user_name(index: usize) -> String {
    format!("user {}", index + 1)
}
