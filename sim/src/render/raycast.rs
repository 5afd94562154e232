//! A CPU renderer: one ray per pixel through the world's colliders (parry
//! ray casts in the millimetre world), Lambert shading under a sun with
//! shadow rays, a checkered floor. Also reports which object each pixel
//! shows, so tests can check what is visible.

use super::{Camera, Image};
use crate::units::{len_to_world, pose_to_world};
use crate::world::{Owner, World};
use nalgebra::Vector3;
use rapier3d::math::{Pose, Vector};
use rapier3d::parry::bounding_volume::Aabb;
use rapier3d::parry::query::Ray;
use rapier3d::prelude::SharedShape;
use rayon::prelude::*;

/// What a pixel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PixelOwner {
    /// The background.
    Sky,
    /// A scene object or robot link.
    Owner(Owner),
    /// The demonstrator's hand.
    Hand,
}

struct Item {
    pose: Pose,
    shape: SharedShape,
    aabb: Aabb,
    color: [f32; 3],
    owner: PixelOwner,
}

/// A rendered frame and, per pixel, what it shows.
pub struct Frame {
    /// The image.
    pub image: Image,
    /// What each pixel shows, row-major.
    pub owners: Vec<PixelOwner>,
}

const SKY: [f32; 3] = [0.86, 0.90, 0.96];
const SUN: [f64; 3] = [0.35, 0.25, 0.90];

fn robot_color(name: &str) -> [f32; 3] {
    if name.starts_with("arm_link") {
        [0.95, 0.50, 0.08]
    } else if name.starts_with("gripper") {
        [0.20, 0.20, 0.22]
    } else {
        [0.30, 0.31, 0.34]
    }
}

fn items(world: &World) -> Vec<Item> {
    let mut v = Vec::new();
    for (_, c) in world.physics.colliders.iter() {
        let Some(owner) = Owner::from_user_data(c.user_data) else {
            continue;
        };
        let color = match owner {
            Owner::Object(i) => world.scene.objects[i].color,
            Owner::RobotLink(i) => robot_color(world.youbot().map(|r| r.link_name(i)).unwrap_or("")),
        };
        let pose = *c.position();
        v.push(Item { aabb: c.shape().compute_aabb(&pose), pose, shape: c.shared_shape().clone(), color, owner: PixelOwner::Owner(owner) });
    }
    if let Ok(h) = world.hand_pose() {
        let pose = pose_to_world(&h);
        let shape = SharedShape::ball(len_to_world(super::HAND_RADIUS));
        v.push(Item { aabb: shape.compute_aabb(&pose), pose, shape, color: [0.93, 0.72, 0.60], owner: PixelOwner::Hand });
    }
    v
}

fn slab(aabb: &Aabb, o: Vector, inv: Vector, tmax: f32) -> bool {
    let t1 = (aabb.mins - o) * inv;
    let t2 = (aabb.maxs - o) * inv;
    let lo = t1.min(t2).max_element();
    let hi = t1.max(t2).min_element();
    hi >= lo.max(0.0) && lo <= tmax
}

fn cast(items: &[Item], ray: &Ray, tmax: f32) -> Option<(usize, f32, Vector)> {
    let inv = Vector::new(1.0 / ray.dir.x, 1.0 / ray.dir.y, 1.0 / ray.dir.z);
    let mut best: Option<(usize, f32, Vector)> = None;
    for (i, it) in items.iter().enumerate() {
        let limit = best.map_or(tmax, |b| b.1);
        if !slab(&it.aabb, ray.origin, inv, limit) {
            continue;
        }
        if let Some(hit) = it.shape.cast_ray_and_get_normal(&it.pose, ray, limit, true) {
            if hit.time_of_impact < limit {
                best = Some((i, hit.time_of_impact, hit.normal));
            }
        }
    }
    best
}

/// Renders the world as `camera` sees it.
pub fn render(world: &World, camera: &Camera) -> Frame {
    let items = items(world);
    let eye = Vector::new(len_to_world(camera.eye.x), len_to_world(camera.eye.y), len_to_world(camera.eye.z));
    let sun = Vector3::from(SUN).normalize();
    let sun_w = Vector::new(sun.x as f32, sun.y as f32, sun.z as f32);
    let far = len_to_world(50.0);
    let (w, h) = (camera.width, camera.height);
    let rows: Vec<(Vec<u8>, Vec<PixelOwner>)> = (0..h)
        .into_par_iter()
        .map(|y| {
            let mut rgb = Vec::with_capacity(3 * w as usize);
            let mut own = Vec::with_capacity(w as usize);
            for x in 0..w {
                let d = camera.ray_direction(x as f64, y as f64);
                let ray = Ray::new(eye, Vector::new(d.x as f32, d.y as f32, d.z as f32));
                let (color, owner) = match cast(&items, &ray, far) {
                    None => (SKY, PixelOwner::Sky),
                    Some((i, t, n)) => {
                        let it = &items[i];
                        let p = ray.origin + ray.dir * t;
                        let n = if n.dot(ray.dir) > 0.0 { -n } else { n };
                        let mut base = it.color;
                        if let PixelOwner::Owner(Owner::Object(o)) = it.owner {
                            if world.scene.objects[o].kind == crate::scene::ObjectKind::Floor {
                                let c = ((p.x / 250.0).floor() + (p.y / 250.0).floor()) as i64;
                                if c.rem_euclid(2) == 0 {
                                    base = [base[0] * 0.88, base[1] * 0.88, base[2] * 0.88];
                                }
                            }
                        }
                        let lambert = n.dot(sun_w).max(0.0);
                        let shadow_ray = Ray::new(p + n * 0.05, sun_w);
                        let lit = if lambert > 0.0 && cast(&items, &shadow_ray, far).is_none() { lambert } else { 0.0 };
                        let k = 0.35 + 0.65 * lit;
                        ([base[0] * k, base[1] * k, base[2] * k], it.owner)
                    }
                };
                for c in color {
                    rgb.push((c.clamp(0.0, 1.0).powf(1.0 / 2.2) * 255.0).round() as u8);
                }
                own.push(owner);
            }
            (rgb, own)
        })
        .collect();
    let mut rgb = Vec::with_capacity(3 * (w * h) as usize);
    let mut owners = Vec::with_capacity((w * h) as usize);
    for (r, o) in rows {
        rgb.extend(r);
        owners.extend(o);
    }
    Frame { image: Image { width: w, height: h, rgb }, owners }
}
