//! What the robot perceives: object poses as a motion-capture or camera system reports them.
//!
//! Each look at an object gives its true pose (from the physics) moved by
//! - a fixed calibration bias of that object, drawn once per `Perception` (one per scene) from
//!   its seed and the object's index, so it does not depend on the order of the looks;
//! - white noise drawn per look (default: the demonstrations' motion-capture noise);
//!
//! and is lost (occluded) with a probability per look. `estimate` averages several looks, as a
//! robot that holds still to look would; the noise averages out, the bias does not. Verdicts
//! stay the physics': perception is only what the executor decides from.

use crate::demonstration::NoiseParams;
use crate::seed::derive;
use crate::{ObjectId, World};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::collections::BTreeMap;

/// The noise, bias and occlusion of perceived poses.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PerceptionParams {
    /// Standard deviation of the position noise per look (m, per axis).
    pub position_sd: f64,
    /// Standard deviation of the rotation noise per look (rad, per axis).
    pub rotation_sd: f64,
    /// Standard deviation of each object's fixed position bias (m, per axis).
    pub bias_sd: f64,
    /// Standard deviation of each object's fixed rotation bias (rad, per axis).
    pub bias_rotation_sd: f64,
    /// Probability that a look does not see the object.
    pub occlusion: f64,
}

impl Default for PerceptionParams {
    /// The demonstrations' motion-capture noise: 1 mm and 0.5° per look, a calibration bias per
    /// rigid body of their markers' drift (0.3 mm) and 0.25°; and 5 % of looks occluded.
    fn default() -> Self {
        let mocap = NoiseParams::default();
        Self {
            position_sd: mocap.position_sd,
            rotation_sd: mocap.rotation_sd,
            bias_sd: mocap.drift_sd,
            bias_rotation_sd: 0.25f64.to_radians(),
            occlusion: 0.05,
        }
    }
}

impl PerceptionParams {
    /// Exact poses: no noise, no bias, never occluded.
    pub fn exact() -> Self {
        Self { position_sd: 0.0, rotation_sd: 0.0, bias_sd: 0.0, bias_rotation_sd: 0.0, occlusion: 0.0 }
    }

    /// The defaults with noise and bias scaled by `k` (occlusion unchanged); `k = 0` leaves
    /// only the occlusion.
    pub fn scaled(k: f64) -> Self {
        let d = Self::default();
        Self {
            position_sd: k * d.position_sd,
            rotation_sd: k * d.rotation_sd,
            bias_sd: k * d.bias_sd,
            bias_rotation_sd: k * d.bias_rotation_sd,
            occlusion: d.occlusion,
        }
    }

    /// `k` times the default noise and bias ([`PerceptionParams::scaled`]), exact for 0; `k`
    /// must be from 0 to 10 (the error says so).
    pub fn multiple(k: f64) -> Result<Self, String> {
        if !(k.is_finite() && (0.0..=10.0).contains(&k)) {
            return Err("expected a multiple of the default noise from 0 to 10".into());
        }
        Ok(if k == 0.0 { Self::exact() } else { Self::scaled(k) })
    }

    /// Checks every field is finite, the deviations ≥ 0 and the occlusion in [0, 1).
    pub fn validate(&self) -> Result<(), crate::SimError> {
        let fields = [
            ("position_sd", self.position_sd),
            ("rotation_sd", self.rotation_sd),
            ("bias_sd", self.bias_sd),
            ("bias_rotation_sd", self.bias_rotation_sd),
        ];
        for (name, v) in fields {
            if !(v.is_finite() && v >= 0.0) {
                return Err(crate::SimError::Invalid {
                    what: format!("perception {name}"),
                    why: format!("{v}, expected a finite number >= 0"),
                });
            }
        }
        if !(0.0..1.0).contains(&self.occlusion) {
            return Err(crate::SimError::Invalid {
                what: "perception occlusion".into(),
                why: format!("{}, expected a probability from 0 to below 1", self.occlusion),
            });
        }
        Ok(())
    }
}

/// A perceiving sensor: its parameters, its per-object biases and its noise stream.
#[derive(Debug, Clone)]
pub struct Perception {
    /// The parameters.
    pub params: PerceptionParams,
    seed: u64,
    rng: ChaCha8Rng,
    biases: BTreeMap<usize, Isometry3<f64>>,
}

/// The rigid body `id` is part of: its outermost parent, or itself.
pub fn rigid_root(world: &World, id: ObjectId) -> ObjectId {
    let mut at = id;
    // Parents go stud, hub, car (the loader checks the kinds), so this ends; the bound guards.
    for _ in 0..world.scene().objects.len() {
        match world.scene().get(at).parent {
            Some(p) => at = p,
            None => break,
        }
    }
    at
}

fn gauss3(rng: &mut ChaCha8Rng, sd: f64) -> Vector3<f64> {
    match Normal::new(0.0, sd) {
        Ok(n) if sd > 0.0 => Vector3::new(n.sample(rng), n.sample(rng), n.sample(rng)),
        _ => Vector3::zeros(),
    }
}

fn perturbation(rng: &mut ChaCha8Rng, position_sd: f64, rotation_sd: f64) -> Isometry3<f64> {
    let t = gauss3(rng, position_sd);
    let r = gauss3(rng, rotation_sd);
    Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_scaled_axis(r))
}

impl Perception {
    /// A sensor with `params` (checked), its biases and noise drawn from `seed`.
    pub fn new(params: PerceptionParams, seed: u64) -> Result<Self, crate::SimError> {
        params.validate()?;
        Ok(Self { params, seed, rng: ChaCha8Rng::seed_from_u64(derive(seed, 0x5045_5243)), biases: BTreeMap::new() })
    }

    /// The fixed calibration bias of object `id` (world-frame offset applied to its pose).
    pub fn bias(&mut self, id: ObjectId) -> Isometry3<f64> {
        let (seed, p) = (self.seed, self.params);
        *self.biases.entry(id.0).or_insert_with(|| {
            let mut rng = ChaCha8Rng::seed_from_u64(derive(seed, 0x4249_4153 ^ id.0 as u64));
            perturbation(&mut rng, p.bias_sd, p.bias_rotation_sd)
        })
    }

    /// One look at object `id`: its pose with its bias and this look's noise, or `None` when
    /// the look does not see it. A part (a hub's stud) is seen as its rigid body is, the way a
    /// motion-capture system tracks the markers on the body and reports its parts through the
    /// body's model: the look and the bias are the root's, the part keeps its place on it.
    pub fn look(&mut self, world: &World, id: ObjectId) -> Option<Isometry3<f64>> {
        if self.params.occlusion > 0.0 && self.rng.random::<f64>() < self.params.occlusion {
            return None;
        }
        let root = rigid_root(world, id);
        let bias = self.bias(root);
        let noise = perturbation(&mut self.rng, self.params.position_sd, self.params.rotation_sd);
        let truth = world.object_pose(root);
        // Position errors in the world frame; rotation errors about the object's own origin.
        let t = truth.translation.vector + bias.translation.vector + noise.translation.vector;
        let seen = Isometry3::from_parts(Translation3::from(t), noise.rotation * bias.rotation * truth.rotation);
        Some(if root == id { seen } else { seen * (truth.inverse() * world.object_pose(id)) })
    }

    /// The mean of the looks that see `id` out of `looks` looks (positions averaged, rotations
    /// averaged in the tangent space of the first), or `None` if none does.
    pub fn estimate(&mut self, world: &World, id: ObjectId, looks: usize) -> Option<Isometry3<f64>> {
        let seen: Vec<Isometry3<f64>> = (0..looks).filter_map(|_| self.look(world, id)).collect();
        let first = *seen.first()?;
        // Without noise every look is the same: return it as it is, not a rounded mean.
        if self.params.position_sd == 0.0 && self.params.rotation_sd == 0.0 {
            return Some(first);
        }
        let n = seen.len() as f64;
        let t = seen.iter().map(|p| p.translation.vector).sum::<Vector3<f64>>() / n;
        let r = seen.iter().map(|p| (first.rotation.inverse() * p.rotation).scaled_axis()).sum::<Vector3<f64>>() / n;
        Some(Isometry3::from_parts(Translation3::from(t), first.rotation * UnitQuaternion::from_scaled_axis(r)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scene;

    #[test]
    fn looks_carry_a_fixed_bias_and_noise_that_averages_out_and_are_sometimes_occluded() {
        let w = World::new(&Scene::default_scene().unwrap()).unwrap();
        let nut = w.id("nut 1").unwrap();
        let truth = w.object_pose(nut);
        let mut p = Perception::new(PerceptionParams::default(), 7).unwrap();
        let bias = p.bias(nut);
        assert!(bias.translation.vector.norm() > 0.0 && bias.translation.vector.norm() < 0.005);
        // 2000 looks: about 5 % occluded; their mean is the truth plus the bias, within 0.1 mm.
        let looks: Vec<_> = (0..2000).map(|_| p.look(&w, nut)).collect();
        let lost = looks.iter().filter(|l| l.is_none()).count();
        assert!((60..140).contains(&lost), "{lost} of 2000 occluded");
        let seen: Vec<_> = looks.iter().flatten().collect();
        let mean = seen.iter().map(|l| l.translation.vector).sum::<Vector3<f64>>() / seen.len() as f64;
        assert!((mean - truth.translation.vector - bias.translation.vector).norm() < 1e-4);
        let sd = (seen.iter().map(|l| (l.translation.vector - mean).norm_squared()).sum::<f64>() / seen.len() as f64 / 3.0).sqrt();
        assert!((sd - 0.001).abs() < 1e-4, "per-axis sd {sd}");
        // An estimate of 9 looks is three times closer to truth + bias than one look, on average.
        let err = |e: Isometry3<f64>| (e.translation.vector - truth.translation.vector - bias.translation.vector).norm();
        let one: f64 = (0..200).filter_map(|_| p.look(&w, nut)).map(err).sum::<f64>() / 200.0;
        let nine: f64 = (0..200).filter_map(|_| p.estimate(&w, nut, 9)).map(err).sum::<f64>() / 200.0;
        assert!(nine < one / 2.5, "{nine} vs {one}");
        // The same seed gives the same biases and looks; exact perception is the truth.
        let mut a = Perception::new(PerceptionParams::default(), 7).unwrap();
        assert_eq!(a.bias(nut), bias);
        let mut b = Perception::new(PerceptionParams::default(), 7).unwrap();
        assert_eq!(a.look(&w, nut), b.look(&w, nut));
        let mut exact = Perception::new(PerceptionParams::exact(), 7).unwrap();
        assert_eq!(exact.estimate(&w, nut, 3), Some(truth));
        // A stud is seen through its hub: the hub's bias, its own place on the hub.
        let (hub, stud) = (w.id("right hub").unwrap(), w.id("right hub stud 1").unwrap());
        assert_eq!(rigid_root(&w, stud), hub);
        let biased = PerceptionParams { position_sd: 0.0, rotation_sd: 0.0, occlusion: 0.0, ..PerceptionParams::default() };
        let mut b = Perception::new(biased, 3).unwrap();
        let (h, s) = (b.look(&w, hub).unwrap(), b.look(&w, stud).unwrap());
        let on_hub = w.object_pose(hub).inverse() * w.object_pose(stud);
        assert!(((h * on_hub).translation.vector - s.translation.vector).norm() < 1e-12);
        assert!((h.translation.vector - w.object_pose(hub).translation.vector).norm() > 0.0);
        // Bad parameters are refused with the field named.
        let bad = PerceptionParams { occlusion: 1.0, ..PerceptionParams::default() };
        assert!(Perception::new(bad, 0).unwrap_err().to_string().contains("perception occlusion"));
        let bad = PerceptionParams { bias_sd: f64::NAN, ..PerceptionParams::default() };
        assert!(Perception::new(bad, 0).unwrap_err().to_string().contains("perception bias_sd"));
    }
}
