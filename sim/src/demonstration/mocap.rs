//! The motion-capture cell: what a marker-based tracker such as the seed's
//! Vicon reports of the true poses. Beside white noise on every pose it
//! fails the way trackers do: each marker's bias drifts slowly (an AR(1)
//! process), a marker is occluded for 0.1–1 s while the others are tracked
//! (its pose is `None`), a marker jumps for one frame (a ghost or marker
//! swap), and now and then a whole frame is lost. All of it comes from its
//! own random stream with a fixed number of draws per marker and frame, so
//! the noise never depends on the motion and the same seed gives the same
//! record.

use super::record::{MocapFrame, NoiseParams, OCCLUSION_SECONDS, OUTLIER_JUMP};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// The tracker's state for one marker.
#[derive(Debug, Clone, Copy, Default)]
struct Marker {
    /// Current drift bias (m).
    bias: Vector3<f64>,
    /// Occluded until this time (s).
    hidden_until: f64,
}

/// A motion-capture cell tracking a fixed set of markers.
#[derive(Debug, Clone)]
pub(crate) struct Mocap {
    params: NoiseParams,
    rng: ChaCha8Rng,
    markers: Vec<Marker>,
}

/// What the cell saw at one sample: the frame (or `None` if it was
/// dropped), and how many occlusions began and outliers happened.
pub(crate) struct Sample {
    pub frame: Option<MocapFrame>,
    pub occlusions_started: usize,
    pub outliers: usize,
}

fn normal3(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    let mut n = || -> f64 { StandardNormal.sample(&mut *rng) };
    Vector3::new(n(), n(), n())
}

impl Mocap {
    /// A cell for `markers` markers with `params`, drawing from `rng`.
    pub fn new(params: NoiseParams, rng: ChaCha8Rng, markers: usize) -> Self {
        let mut m = Mocap { params, rng, markers: vec![Marker::default(); markers] };
        // Start the drift in its stationary distribution.
        for k in 0..markers {
            let b = normal3(&mut m.rng) * m.params.drift_sd;
            m.markers[k].bias = b;
        }
        m
    }

    /// Observes the true poses at `time`.
    pub fn observe(&mut self, time: f64, truth: &[Isometry3<f64>]) -> Sample {
        let n = self.params;
        let dt = 1.0 / n.rate_hz.max(1e-9);
        let a = if n.drift_time > 0.0 { (-dt / n.drift_time).exp() } else { 0.0 };
        let occlusion_p = (n.occlusions_per_minute / 60.0 * dt).clamp(0.0, 1.0);
        let dropped = self.rng.random_range(0.0..1.0) < n.drop_probability;
        let mut poses = Vec::with_capacity(truth.len());
        let (mut started, mut outliers) = (0, 0);
        for (k, t) in truth.iter().enumerate() {
            // Fixed draws per marker and frame, whatever happens.
            let white = normal3(&mut self.rng) * n.position_sd;
            let turn = normal3(&mut self.rng) * n.rotation_sd;
            let drift = normal3(&mut self.rng);
            let u_occlude: f64 = self.rng.random_range(0.0..1.0);
            let u_gap: f64 = self.rng.random_range(0.0..1.0);
            let u_outlier: f64 = self.rng.random_range(0.0..1.0);
            let jump_dir = normal3(&mut self.rng);
            let u_jump: f64 = self.rng.random_range(0.0..1.0);
            let m = &mut self.markers[k];
            m.bias = m.bias * a + drift * (n.drift_sd * (1.0 - a * a).sqrt());
            if time >= m.hidden_until && u_occlude < occlusion_p {
                m.hidden_until = time + OCCLUSION_SECONDS.0 + u_gap * (OCCLUSION_SECONDS.1 - OCCLUSION_SECONDS.0);
                started += 1;
            }
            if time < m.hidden_until {
                poses.push(None);
                continue;
            }
            let mut offset = white + m.bias;
            if u_outlier < n.outlier_probability && jump_dir.norm() > 1e-9 {
                offset += jump_dir.normalize() * (OUTLIER_JUMP.0 + u_jump * (OUTLIER_JUMP.1 - OUTLIER_JUMP.0));
                outliers += 1;
            }
            poses.push(Some(Isometry3::from_parts(
                Translation3::from(t.translation.vector + offset),
                UnitQuaternion::from_scaled_axis(turn) * t.rotation,
            )));
        }
        let frame = (!dropped).then_some(MocapFrame { time, poses });
        Sample { frame, occlusions_started: started, outliers: if dropped { 0 } else { outliers } }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn run(params: NoiseParams, seconds: f64) -> (Vec<Option<MocapFrame>>, usize, usize) {
        let mut m = Mocap::new(params, ChaCha8Rng::seed_from_u64(7), 3);
        let truth = vec![Isometry3::identity(); 3];
        let (mut occ, mut out) = (0, 0);
        let frames = (0..(seconds * params.rate_hz) as usize)
            .map(|i| {
                let s = m.observe(i as f64 / params.rate_hz, &truth);
                occ += s.occlusions_started;
                out += s.outliers;
                s.frame
            })
            .collect();
        (frames, occ, out)
    }

    #[test]
    fn occlusions_hide_one_marker_for_a_tenth_to_one_second() {
        let p = NoiseParams { occlusions_per_minute: 6.0, outlier_probability: 0.0, drop_probability: 0.0, ..NoiseParams::default() };
        let (frames, occ, _) = run(p, 600.0);
        // 3 markers × 10 min × 6 per minute, less the time already hidden.
        assert!((150..=190).contains(&occ), "{occ}");
        let mut gaps = Vec::new();
        for k in 0..3 {
            let mut run = 0;
            for f in frames.iter().flatten() {
                if f.poses[k].is_none() {
                    run += 1;
                } else if run > 0 {
                    gaps.push(run);
                    run = 0;
                }
            }
        }
        assert!(gaps.iter().all(|&g| (10..=101).contains(&g)), "{gaps:?}");
        // While one marker is hidden the others are mostly tracked.
        let partial = frames.iter().flatten().filter(|f| f.poses.iter().any(|p| p.is_none()) && f.poses.iter().any(|p| p.is_some()));
        assert!(partial.count() > 0);
    }

    #[test]
    fn drift_is_slow_and_of_the_configured_size() {
        let p = NoiseParams::none(100.0);
        let p = NoiseParams { drift_sd: 0.0003, ..p };
        let (frames, _, _) = run(p, 300.0);
        let x: Vec<f64> = frames.iter().flatten().map(|f| f.poses[0].unwrap().translation.x).collect();
        let sd = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        assert!((0.00015..0.0005).contains(&sd), "{sd}");
        // From one frame to the next it moves far less than the white noise.
        let step = x.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
        assert!(step < 0.0001, "{step}");
    }

    #[test]
    fn outliers_jump_centimetres_for_one_frame() {
        let p = NoiseParams { outlier_probability: 0.01, ..NoiseParams::none(100.0) };
        let (frames, _, out) = run(p, 100.0);
        let jumps: Vec<f64> = frames.iter().flatten().flat_map(|f| f.poses.iter().map(|p| p.unwrap().translation.vector.norm())).collect();
        let big = jumps.iter().filter(|d| **d > 0.019).count();
        assert_eq!(big, out);
        assert!((240..=360).contains(&out), "{out}");
        assert!(jumps.iter().all(|d| *d < 0.0801));
    }
}
