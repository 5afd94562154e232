//! Collision, distance and swept-motion queries for planners, on the real
//! nut and stud geometry.

use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use slhap_sim::query::Exclusions;
use slhap_sim::world::Owner;
use slhap_sim::{Scene, World};

#[test]
fn nut_on_the_stud_axis_is_free_and_one_millimetre_away() {
    let w = World::new(&Scene::default_scene().unwrap()).unwrap();
    let nut = w.id("nut 1").unwrap();
    let stud = w.id("left hub stud 1").unwrap();
    let cs = w.collision_scene(nut, &Exclusions { robot: true, ..Default::default() }).unwrap();
    let s = w.object_pose(stud);
    let on_axis = s * Isometry3::translation(0.0, 0.0, 0.010);
    assert!(!cs.collides(&on_axis));
    assert!(cs.collision(&on_axis).is_none());
    let d = cs.signed_distance(&on_axis, 0.01);
    println!("on axis: distance {:.4} mm", d * 1e3);
    // 7.0 mm inscribed bore around a 6.0 mm post; the flange is 10 mm below.
    assert!((d - 0.001).abs() < 2e-5, "{d}");
    let off = s * Isometry3::translation(0.002, 0.0, 0.010);
    let hit = cs.collision(&off).expect("2 mm off the axis collides");
    println!("2 mm off: depth {:.3} mm into {:?}", hit.depth * 1e3, hit.owner);
    assert_eq!(hit.owner, Owner::Object(stud.0));
    // Polygonal bore: 1.0 mm at the 12-gon edges, 1.25 mm at its corners.
    assert!(hit.depth > 0.0007 && hit.depth < 0.001, "{}", hit.depth);
    assert!(cs.signed_distance(&off, 0.01) < -0.0009);
    // Excluding the stud makes the same pose free.
    let cs2 = w.collision_scene(nut, &Exclusions { objects: vec![stud], robot: true }).unwrap();
    assert!(!cs2.collides(&off));
}

#[test]
fn swept_motion_sees_what_sampled_endpoints_miss() {
    let w = World::new(&Scene::default_scene().unwrap()).unwrap();
    let nut = w.id("nut 1").unwrap();
    let stud = w.id("left hub stud 1").unwrap();
    let cs = w.collision_scene(nut, &Exclusions { robot: true, ..Default::default() }).unwrap();
    let s = w.object_pose(stud);
    // Down the axis from above the post onto the flange: free.
    let above = s * Isometry3::translation(0.0, 0.0, 0.060);
    let seated = s * Isometry3::translation(0.0, 0.0, 0.0002);
    assert!(cs.motion_free(&above, &seated));
    // Turning about the axis on the post (the twist of Screw): free.
    let turned = s * Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.0002), UnitQuaternion::from_euler_angles(0.0, 0.0, 1.5));
    assert!(cs.motion_free(&seated, &turned));
    // Across the post at mid height: both ends are free, the middle is not.
    let left = s * Isometry3::translation(-0.02, 0.0, 0.02);
    let right = s * Isometry3::translation(0.02, 0.0, 0.02);
    assert!(!cs.collides(&left) && !cs.collides(&right));
    let t = cs.motion_hit(&left, &right).expect("the post is in the way");
    println!("across the post: first contact at {t:.3} of the motion");
    // Contact when the nut's outer face (9.8 mm corner radius) reaches the
    // post (6 mm): 40 mm of travel, contact after about 4.2 mm.
    assert!(t > 0.08 && t < 0.14, "{t}");
    // Tilting on the post past the 5.6° jam angle collides on the way.
    let tilted = s * Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.02), UnitQuaternion::from_euler_angles(0.5, 0.0, 0.0));
    assert!(!cs.motion_free(&(s * Isometry3::translation(0.0, 0.0, 0.02)), &tilted));
}

#[test]
fn a_motion_that_starts_in_contact_and_slides_into_a_surface_is_caught() {
    let w = World::new(&Scene::default_scene().unwrap()).unwrap();
    let nut = w.id("nut 1").unwrap();
    let stud = w.id("left hub stud 1").unwrap();
    let cs = w.collision_scene(nut, &Exclusions { robot: true, ..Default::default() }).unwrap();
    let s = w.object_pose(stud);
    // Seated on the flange (touching it, within the tolerance).
    let touching = s * Isometry3::translation(0.0, 0.0, -0.00002);
    assert!(!cs.collides(&touching));
    // Turning about the axis while touching: grazing, free.
    let turned = s * Isometry3::from_parts(Translation3::new(0.0, 0.0, -0.00002), UnitQuaternion::from_euler_angles(0.0, 0.0, 1.0));
    assert!(cs.motion_free(&touching, &turned));
    // Lifting off and coming back down to a touching pose: free both ways.
    let up = s * Isometry3::translation(0.0, 0.0, 0.02);
    assert!(cs.motion_free(&touching, &up) && cs.motion_free(&up, &touching));
    // Rubbing the post's side (within the tolerance), then moving further
    // into it: parry's cast alone ignores a pair that starts in contact and
    // first separates; this must not.
    let rubbing = s * Isometry3::translation(-0.00099, 0.0, 0.010);
    assert!(cs.signed_distance(&rubbing, 0.01).abs() < 0.00005, "{}", cs.signed_distance(&rubbing, 0.01));
    let deeper = s * Isometry3::from_parts(Translation3::new(-0.0022, 0.0, 0.012), UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3));
    assert!(cs.motion_hit(&rubbing, &deeper).is_some(), "sliding 1.2 mm further into the post from a contact");
    // Sliding along the post while rubbing it: free.
    let along = s * Isometry3::translation(-0.00099, 0.0, 0.030);
    assert!(cs.motion_free(&rubbing, &along));
}

/// Issue 16, item 14: the scene check's sort and sweep finds exactly the pairs that testing
/// every pair finds, on the default scene with some objects moved into others.
#[test]
fn the_sweep_finds_the_same_penetrating_pairs_as_all_pairs() {
    use slhap_sim::geometry::collider_parts;
    use slhap_sim::query::{penetrating_pairs, penetration_between};
    let mut scene = slhap_sim::Scene::default_scene().unwrap();
    let n = scene.objects.len();
    // Nut 1 into nut 2, the tire onto the right hub, a stud 3 mm sideways.
    let find = |name: &str| scene.objects.iter().position(|o| o.name == name).unwrap();
    let (nut1, nut2, tire, right, stud) = (find("nut 1"), find("nut 2"), find("tire"), find("right hub"), find("left hub stud 1"));
    scene.objects[nut1].pose = scene.objects[nut2].pose;
    scene.objects[nut1].pose.translation.vector.x += 0.004;
    scene.objects[tire].pose = scene.objects[right].pose;
    scene.objects[stud].pose.translation.vector.y += 0.003;
    let parts: Vec<_> = scene.objects.iter().map(|o| collider_parts(&o.shape)).collect();
    let mut expected = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let d = penetration_between(&parts[i], &scene.objects[i].pose, &parts[j], &scene.objects[j].pose);
            if d > 0.0 {
                expected.push((i, j, d));
            }
        }
    }
    let placed: Vec<_> = scene.objects.iter().zip(&parts).map(|(o, p)| (p.as_slice(), &o.pose)).collect();
    let got = penetrating_pairs(&placed);
    assert!(expected.len() >= 3, "{expected:?}");
    assert_eq!(got.len(), expected.len(), "{got:?} vs {expected:?}");
    for (g, e) in got.iter().zip(&expected) {
        assert_eq!((g.0, g.1), (e.0, e.1));
        assert!((g.2 - e.2).abs() < 1e-9, "{g:?} vs {e:?}");
    }
}
