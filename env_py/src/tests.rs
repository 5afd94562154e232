//! Unit tests of the Rust core (no Python involved).

use crate::args::EnvArgs;
use crate::core::EnvCore;

fn core(json: &str) -> EnvCore {
    EnvCore::new(EnvArgs::from_json(json).unwrap()).unwrap()
}

#[test]
fn reach_is_deterministic_per_seed() {
    let run = || {
        let mut c = core(r#"{"kind": "reach"}"#);
        c.reset(Some(7)).unwrap();
        let mut all = c.obs().to_vec();
        for k in 0..50 {
            let a: Vec<f32> = (0..9).map(|i| ((k * 9 + i) as f32 * 0.37).sin()).collect();
            c.step(&a).unwrap();
            all.extend_from_slice(c.obs());
        }
        all
    };
    assert_eq!(run(), run());
}

#[test]
fn bad_actions_and_arguments_are_refused() {
    let mut c = core(r#"{"kind": "reach"}"#);
    c.reset(Some(1)).unwrap();
    assert!(c.step(&[0.0; 8]).is_err());
    let mut a = [0.0f32; 9];
    a[4] = f32::NAN;
    assert!(matches!(c.step(&a), Err(crate::EnvError::Action(_))));
    assert!(EnvArgs::from_json(r#"{"kind": "primitive", "primitive": "Dance"}"#).is_err());
    assert!(EnvArgs::from_json(r#"{"kind": "reach", "colour": 3}"#).is_err());
}

#[test]
fn kinematic_arm_stays_within_its_limits() {
    let mut c = core(r#"{"kind": "reach"}"#);
    c.reset(Some(2)).unwrap();
    let model = slhap_sim::robot::YoubotModel::from_urdf(&c.scene().robot.as_ref().unwrap().urdf, "youbot.urdf").unwrap();
    for _ in 0..400 {
        c.step(&[1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]).unwrap();
    }
    let v = c.robot_view();
    assert!(model.within_limits(&v.arm, 1e-9), "{:?}", v.arm);
    assert!((v.arm[0] - model.arm_limits[0].1).abs() < 1e-9, "joint 1 ends on its upper limit");
    assert!((v.fingers[0] - 0.0115).abs() < 1e-9);
}

#[test]
fn a_put_down_succeeds_only_in_its_goal_region() {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    let mut c = core(r#"{"kind": "primitive", "primitive": "PutDownNut"}"#);
    c.reset(Some(0)).unwrap();
    let mut squeeze = [0.0f32; 9];
    squeeze[8] = -1.0;
    c.step(&squeeze).unwrap();
    assert!(c.holding(), "the grasped nut is held");
    let goal = c.goal();
    let nut = c.scene().id("nut 1").unwrap();
    let start = c.world_now().unwrap().object_pose(nut).translation.vector;
    let across = (start - goal).xy().norm();
    let [near, far] = crate::task::PUT_DOWN_SPOT_DISTANCE;
    assert!((near - 1e-9..=far + 1e-9).contains(&across), "the goal spot is {across} m across from the pick-up");
    // Opening the fingers drops the nut where it was picked up: not a put-down at the goal.
    let mut open = [0.0f32; 9];
    open[8] = 1.0;
    let run = |c: &mut EnvCore, n: usize| (0..n).any(|_| c.step(&open).unwrap().terminated);
    assert!(!run(&mut c, 80), "a dropped nut 10 cm or more from its goal spot is no success");
    // Beside the goal spot, 1 cm beyond the tolerance, upright and at rest: still no success.
    let place = |c: &mut EnvCore, at: Vector3<f64>, tilt: f64| {
        let pose = Isometry3::from_parts(
            Translation3::from(at + Vector3::new(0.0, 0.0, 0.001)),
            UnitQuaternion::from_euler_angles(tilt, 0.0, 0.0),
        );
        c.world_mut_for_test().unwrap().set_object_pose(nut, &pose).unwrap();
    };
    let r = crate::task::PUT_DOWN_RADIUS_NUT;
    place(&mut c, goal + Vector3::new(r + 0.01, 0.0, 0.0), 0.0);
    assert!(!run(&mut c, 40), "{} m from the goal spot is outside its region", r + 0.01);
    // On its side on the goal spot: no success.
    place(&mut c, goal + Vector3::new(0.0, 0.0, 0.0085), std::f64::consts::FRAC_PI_2);
    assert!(!run(&mut c, 40), "a nut on its side is not put down");
    // On the goal spot, upright: success, with the bonus.
    place(&mut c, goal, 0.0);
    let mut done = false;
    for _ in 0..40 {
        let o = c.step(&open).unwrap();
        if o.terminated {
            assert!(o.is_success && o.reward > 5.0);
            done = true;
            break;
        }
    }
    assert!(done, "a nut at rest on its goal spot, released, is put down");
}

#[test]
fn vector_autoreset_matches_an_unseeded_reset() {
    // A core reset with seed s, run to its step limit, then reset unseeded, equals a core
    // that saw the same: what the vector env's NEXT_STEP autoreset relies on.
    let json = r#"{"kind": "reach", "max_episode_steps": 3}"#;
    let (mut a, mut b) = (core(json), core(json));
    a.reset(Some(9)).unwrap();
    b.reset(Some(9)).unwrap();
    for _ in 0..3 {
        a.step(&[0.3; 9]).unwrap();
        b.step(&[0.3; 9]).unwrap();
    }
    assert!(matches!(a.step(&[0.0; 9]), Err(crate::EnvError::NeedsReset(_))));
    a.reset(None).unwrap();
    b.reset(None).unwrap();
    assert_eq!(a.obs(), b.obs());
    assert_eq!(a.episode_seed(), b.episode_seed());
    assert!(a.episode_seed() < 1 << 63);
}
