//! Removal means removed (issue 18, acceptance 3): a nut lifted a few millimetres up its stud
//! while held is no longer seated, yet not removed; only clear of the stud's tip is it.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use slhap_sim::world::GraspCompliance;
use slhap_sim::{Scene, World};

#[test]
fn a_nut_held_millimetres_up_its_stud_is_not_removed_until_clear_of_the_tip() {
    let mut w = World::new(&Scene::default_scene().expect("scene")).expect("world");
    let (nut, stud) = (w.id("nut 1").unwrap(), w.id("left hub stud 1").unwrap());
    // Seat the nut: released on the axis above the post, it slides down.
    let s = w.object_pose(stud);
    w.set_object_pose(nut, &(s * Isometry3::translation(0.0003, 0.0, 0.045 + 0.02))).unwrap();
    w.step_for(2.0);
    assert!(w.nut_seated(nut, stud).unwrap().holds);
    assert!(!w.removed_from(nut, stud).unwrap().holds, "a seated nut that nothing holds is not removed");
    // Grasp it with the hand and lift by `dz` along the stud.
    let grip = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.010), UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0));
    let n0 = w.object_pose(nut);
    w.teleport_hand(&(n0 * grip)).unwrap();
    w.step();
    w.grasp(nut, GraspCompliance::default()).unwrap();
    let lift = |w: &mut World, dz: f64| {
        w.set_hand_target(&(Isometry3::translation(0.0, 0.0, dz) * n0 * grip)).unwrap();
        w.step_for(0.5);
    };
    // 1 mm up it still counts as seated (the flange gap allowed is 1 mm); 2 mm up it does not.
    lift(&mut w, 0.002);
    let up = (w.object_pose(stud).inverse() * w.object_pose(nut)).translation.z;
    assert!(up > 0.0015 && up < 0.003, "lifted {up}");
    // The old Unscrew criterion, "not seated and held", would pass here.
    assert!(!w.nut_seated(nut, stud).unwrap().holds && w.held(nut).unwrap().holds);
    let v = w.removed_from(nut, stud).unwrap();
    assert!(!v.holds, "{}", v.detail);
    assert!(v.detail.contains("tip at 45.0 mm"), "{}", v.detail);
    // Clear of the tip: removed.
    lift(&mut w, 0.055);
    let v = w.removed_from(nut, stud).unwrap();
    assert!(v.holds, "{}", v.detail);
    // A nut and a hub is not a question removed_from answers.
    let hub = w.id("left hub").unwrap();
    assert!(w.removed_from(nut, hub).unwrap_err().to_string().contains("expected a nut and a stud or a tire and a hub"));
}
