//! How the hand handles the object in a demonstrated primitive, learned from its identified
//! interval: how far the hand comes down onto the object before it takes it, how far it rises
//! after letting it go, how high a pick-up lifts the object, from how high a put-down lowers
//! it and how high above where it comes to rest the hand lets it go. Measured on the case's
//! smoothed tracks of the object and the hand in the reference's frame; the grasp and the
//! release are found in the tracks (where the object starts moving, where the hand leaves
//! it), never in the ground truth.

use crate::error::{ExecuteError, Result};
use crate::skill::Case;
use nalgebra::Isometry3;
use serde::Serialize;
use slhap_learning::tsr::bounds::AXIS_NAMES;
use slhap_learning::tsr::frame_box::{CoordinateBox, coordinates_in_frame};
use slhap_learning::tsr::{Bounds, Tsr};
use slhap_sim::task::Primitive;

/// How far (m) an object must have moved from where it rested at the start of the interval to
/// count as taken: three times the tracker's 1 mm noise, well above what is left of it after
/// smoothing (0.3 mm) and below the slowest demonstrated motion in a frame's 10 ms.
pub const MOVED: f64 = 0.003;
/// How far (m) the hand's distance from the object may change while it holds it: the
/// demonstrator's compliant grip gives a few millimetres under contact, and a hand that lets
/// go leaves at centimetres a second.
pub const TOGETHER: f64 = 0.005;

/// Half-angle (rad) about the vertical above a grasp within which the hand's straight way down
/// to it counts as its approach: 30°.
pub const APPROACH_CONE: f64 = std::f64::consts::FRAC_PI_6;
/// How far (m) back from the grasp the direction of the hand's approach is read.
pub const LINE_START: f64 = 0.02;
/// How far (m) the hand may stray from the line of its approach and still be on it: three times
/// the tracker's noise left after smoothing, and a curve bends more within a few centimetres.
pub const LINE_TOLERANCE: f64 = 0.002;

/// What a demonstration shows of the hand's handling of its object (m). Each is there for the
/// primitives that have that part: a hold and an approach for those that begin by taking the
/// object, a retreat for those that end by letting it go, a lift for pick-ups, a descent and a release
/// height for put-downs.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Handling {
    /// Height above the object's origin, along its axis, of where the hand closed on it: the
    /// hand's position as the object started moving, in the object's frame where it rested.
    pub hold: Option<f64>,
    /// Height the hand comes down from onto its grasp: the top of the straight last part of its
    /// way there, above where it took the object.
    pub approach: Option<f64>,
    /// Height the hand rises after letting the object go, to its highest in the interval.
    pub retreat: Option<f64>,
    /// Rise of a picked-up object from where it rested to its highest in the interval.
    pub lift: Option<f64>,
    /// Height of a put-down object above where it comes to rest, at the start of the interval.
    pub descent: Option<f64>,
    /// Height of a put-down object above where it comes to rest, when the hand let it go.
    pub release: Option<f64>,
}

impl Handling {
    /// The handling of a demonstration of `p` from its object's poses and the hand's (`None`
    /// where lost) at the same instants, in the reference's frame; an error says what is missing.
    pub fn of_tracks(p: Primitive, objects: &[Isometry3<f64>], hand: &[Option<Isometry3<f64>>]) -> std::result::Result<Handling, String> {
        let (first, last) = match (objects.first(), objects.last()) {
            (Some(a), Some(b)) if hand.len() == objects.len() => (*a, *b),
            _ => return Err(format!("{} object poses and {} hand poses; expected as many, at least one", objects.len(), hand.len())),
        };
        let z = |o: &Isometry3<f64>| o.translation.z;
        let high = objects.iter().map(z).fold(f64::MIN, f64::max);
        let mut out = Handling::default();
        if p.ends_holding() {
            let g = objects
                .iter()
                .position(|o| (o.translation.vector - first.translation.vector).norm() > MOVED)
                .ok_or("the object never moves; expected it to be taken")?;
            let at = hand[..=g].iter().rev().flatten().next().ok_or("the hand is not tracked before the object moves")?;
            // Where the hand closed: where it was as the object started moving, less the
            // object's motion by then.
            let closed = at.translation.vector - (objects[g].translation.vector - first.translation.vector);
            out.hold = Some((first.inverse() * nalgebra::Point3::from(closed)).z);
            // The approach is the straight last part of the hand's way there (within
            // APPROACH_CONE of the vertical): before it, the hand came from elsewhere on a curve
            // (a transition the robot plans itself, or the interval began earlier).
            let way: Vec<nalgebra::Vector3<f64>> = hand[..=g].iter().rev().flatten().map(|h| h.translation.vector - closed).collect();
            let top = match way.iter().find(|d| d.norm() >= LINE_START) {
                Some(u) if u.xy().norm() <= u.z * APPROACH_CONE.tan() => {
                    let u = u.normalize();
                    way.iter().take_while(|d| (*d - u * d.dot(&u)).norm() <= LINE_TOLERANCE).map(|d| d.z).fold(0.0, f64::max)
                }
                _ => 0.0,
            };
            out.approach = Some(top);
            if matches!(p, Primitive::PickUpNut | Primitive::PickUpTire) {
                out.lift = Some(high - z(&first));
            }
        }
        if p.starts_holding() {
            let gap = |i: usize| hand[i].map(|h| (h.translation.vector - objects[i].translation.vector).norm());
            let held = (0..objects.len()).find_map(gap).ok_or("the hand is not tracked")?;
            let (r, at) = (0..objects.len())
                .rev()
                .find_map(|i| hand[i].filter(|_| gap(i).is_some_and(|d| (d - held).abs() <= TOGETHER)).map(|h| (i, z(&h))))
                .ok_or("the hand never holds the object")?;
            let top = hand[r..].iter().flatten().map(z).fold(at, f64::max);
            out.retreat = Some(top - at);
            if matches!(p, Primitive::PutDownNut | Primitive::PutDownTire) {
                out.descent = Some((z(&first) - z(&last)).max(0.0));
                out.release = Some((z(&objects[r]) - z(&last)).max(0.0));
            }
        }
        Ok(out)
    }

    /// The learned values in words (mm), for reports.
    pub fn describe(&self) -> String {
        let parts: Vec<String> = [
            ("hold", self.hold),
            ("approach", self.approach),
            ("lift", self.lift),
            ("descent", self.descent),
            ("release", self.release),
            ("retreat", self.retreat),
        ]
        .iter()
        .filter_map(|(n, v)| v.map(|v| format!("{n} {:.1} mm", v * 1e3)))
        .collect();
        parts.join(", ")
    }
}

/// One occurrence's handling, or why it shows none.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OccurrenceHandling {
    /// The occurrence's demonstration and interval.
    pub source: String,
    /// What it shows.
    pub handling: Option<Handling>,
    /// Why it shows nothing.
    pub error: Option<String>,
}

/// A primitive's handling learned over a user's occurrences of it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct LearnedHandling {
    /// What the executor goes: each height's median over the occurrences that show it.
    pub chosen: Handling,
    /// A put-down's goal region in its reference's frame: the TSR whose bounds Bw are the box
    /// of the end poses of the occurrences that show their handling (where the demonstrator
    /// left the object); `None` for the other primitives.
    pub goal: Option<Tsr>,
    /// Each occurrence's, the selected trajectory's first.
    pub occurrences: Vec<OccurrenceHandling>,
}

impl LearnedHandling {
    /// Learns from `cases`, occurrences of one primitive; an error if none of them shows its
    /// handling (each one's reason listed).
    pub fn learn(cases: &[Case]) -> Result<LearnedHandling> {
        let occurrences: Vec<OccurrenceHandling> = cases
            .iter()
            .map(|c| match Handling::of_tracks(c.primitive(), &c.trajectory, &c.hand) {
                Ok(h) => OccurrenceHandling { source: c.source.clone(), handling: Some(h), error: None },
                Err(e) => OccurrenceHandling { source: c.source.clone(), handling: None, error: Some(e) },
            })
            .collect();
        let shown: Vec<&Handling> = occurrences.iter().filter_map(|o| o.handling.as_ref()).collect();
        if shown.is_empty() {
            let why: Vec<String> = occurrences.iter().map(|o| format!("{}: {}", o.source, o.error.as_deref().unwrap_or("?"))).collect();
            return Err(ExecuteError::invalid(format!("no occurrence shows how the hand handles the object: {}", why.join("; "))));
        }
        let median = |of: fn(&Handling) -> Option<f64>| {
            let mut v: Vec<f64> = shown.iter().filter_map(|h| of(h)).collect();
            v.sort_by(f64::total_cmp);
            v.get(v.len() / 2).copied()
        };
        let goal = match cases.first().map(Case::primitive) {
            Some(Primitive::PutDownNut | Primitive::PutDownTire) => {
                let ends: Vec<Isometry3<f64>> = (cases.iter().zip(&occurrences))
                    .filter(|(_, o)| o.handling.is_some())
                    .filter_map(|(c, _)| c.trajectory.last().copied())
                    .collect();
                Some(goal_region(&ends)?)
            }
            _ => None,
        };
        let chosen = Handling {
            hold: median(|h| h.hold),
            approach: median(|h| h.approach),
            retreat: median(|h| h.retreat),
            lift: median(|h| h.lift),
            descent: median(|h| h.descent),
            release: median(|h| h.release),
        };
        Ok(LearnedHandling { chosen, goal, occurrences })
    }

    /// The goal region in words (mm and degrees, in the reference's frame), for reports; empty
    /// where none was learned.
    pub fn describe_goal(&self) -> String {
        let Some(g) = &self.goal else { return String::new() };
        let shown = self.occurrences.iter().filter(|o| o.handling.is_some()).count();
        let side = |i: usize, scale: f64| format!("{}:{:.1}..{:.1}", AXIS_NAMES[i], g.bw.axes[i][0] * scale, g.bw.axes[i][1] * scale);
        let position: Vec<String> = (0..3).map(|i| side(i, 1e3)).collect();
        let angles: Vec<String> = (3..6).map(|i| side(i, 1f64.to_degrees())).collect();
        format!(
            "goal region {} mm, {} ° in the reference's frame, the box of {shown} demonstrated end poses",
            position.join(" "),
            angles.join(" ")
        )
    }
}

/// The TSR of a put-down's goal (in the reference's frame, T0_w and Tw_e the identity): its
/// bounds are the box of `ends`, the demonstrated end poses, angles on one branch of the circle
/// as the TSR learner takes them. An error for no end pose.
pub fn goal_region(ends: &[Isometry3<f64>]) -> Result<Tsr> {
    let coords = coordinates_in_frame(&Isometry3::identity(), ends, None);
    let b = CoordinateBox::of_unwrapped(&coords)
        .ok_or_else(|| ExecuteError::invalid("no demonstrated end pose to learn a goal region from"))?;
    let axes = std::array::from_fn(|i| [b.lo[i], b.hi[i]]);
    let bw = Bounds::new(axes).map_err(|e| ExecuteError::invalid(format!("goal region: {e}")))?;
    Ok(Tsr::new(Isometry3::identity(), Isometry3::identity(), bw))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Translation3;

    fn at(z: f64) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(0.0, 0.0, z), nalgebra::UnitQuaternion::identity())
    }

    #[test]
    fn a_pick_up_and_a_put_down_are_measured_where_the_hand_takes_and_leaves_the_object() {
        // Pick-up: the hand comes down 70 mm onto the nut (its grip 10 mm above the nut's
        // base), holds, and lifts it 90 mm; one hand sample is lost.
        let mut objects = Vec::new();
        let mut hand = Vec::new();
        for i in 0..=70 {
            objects.push(at(0.0));
            hand.push(Some(at(0.08 - i as f64 * 0.001)));
        }
        for i in 1..=90 {
            objects.push(at(i as f64 * 0.001));
            hand.push(if i == 40 { None } else { Some(at(0.01 + i as f64 * 0.001)) });
        }
        let h = Handling::of_tracks(Primitive::PickUpNut, &objects, &hand).unwrap();
        assert!((h.approach.unwrap() - 0.070).abs() < 1e-9, "{h:?}");
        assert!((h.hold.unwrap() - 0.010).abs() < 1e-9, "{h:?}");
        assert!((h.lift.unwrap() - 0.090).abs() < 1e-9, "{h:?}");
        assert_eq!((h.retreat, h.descent, h.release), (None, None, None));
        // Put-down: lowered 50 mm to 1 mm above where it rests, let go (it falls), the hand
        // holds still and then rises 60 mm. The release is where the hand leaves the object,
        // so the 1 mm fall is not seen in it.
        let (mut objects, mut hand) = (Vec::new(), Vec::new());
        for i in 0..=50 {
            objects.push(at(0.051 - i as f64 * 0.001));
            hand.push(Some(at(0.061 - i as f64 * 0.001)));
        }
        for i in 1..=90usize {
            objects.push(at(0.0));
            hand.push(Some(at(0.011 + i.saturating_sub(30) as f64 * 0.001)));
        }
        let h = Handling::of_tracks(Primitive::PutDownNut, &objects, &hand).unwrap();
        assert!((h.descent.unwrap() - 0.051).abs() < 1e-9, "{h:?}");
        assert!(h.release.unwrap() < 1e-9, "{h:?}");
        assert!((h.retreat.unwrap() - 0.060).abs() < 0.005, "{h:?}");
        // A put-down's goal region is the box of where the demonstrations left the object: a
        // pose inside stays, one outside goes to the nearest side.
        let ends = [at(0.0), Isometry3::translation(0.1, 0.02, 0.001)];
        let goal = goal_region(&ends).unwrap();
        let inside = Isometry3::translation(0.05, 0.01, 0.0005);
        assert!((goal.closest(&inside).translation.vector - inside.translation.vector).norm() < 1e-12);
        let put = goal.closest(&Isometry3::translation(0.3, -0.1, 0.05)).translation.vector;
        assert!((put - nalgebra::Vector3::new(0.1, 0.0, 0.001)).norm() < 1e-12, "{put}");
        assert!(goal_region(&[]).is_err());
        // A pick-up whose object never moves teaches nothing.
        let still = vec![at(0.0); 10];
        let err = Handling::of_tracks(Primitive::PickUpNut, &still, &vec![Some(at(0.05)); 10]).unwrap_err();
        assert!(err.contains("never moves"), "{err}");
    }
}
