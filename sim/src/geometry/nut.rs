//! The hex nut: 12 convex wedges between the outer hexagon and a 12-gon bore
//! whose inscribed radius is exactly the bore radius, with a 45° chamfer at
//! both bore entrances. The bore is really hollow, so a post passes through
//! with the true clearance.

use super::polygon::{hull, polar};
use crate::scene::NutSpec;
use rapier3d::math::Pose;
use rapier3d::prelude::SharedShape;
use std::f64::consts::PI;

/// Number of wedges (a multiple of 6 so each wedge spans at most one
/// hexagon side).
pub(crate) const WEDGES: usize = 12;

/// The wedges of a nut in its frame (origin at the bottom face centre, z up),
/// in mm.
pub(crate) fn nut_parts(n: &NutSpec) -> Vec<(Pose, SharedShape)> {
    let s = crate::units::S;
    let (h, c) = (n.height * s, n.chamfer * s);
    let flat = n.across_flats * s / 2.0;
    let rb = n.bore * s / 2.0;
    let step = 2.0 * PI / WEDGES as f64;
    let half = step / 2.0;
    // Radius of the hexagon at angle a: flats face 0° and every 60° from it,
    // corners are at 30° + k·60°.
    let hex_r = |a: f64| {
        let rel = (a - PI / 6.0).rem_euclid(PI / 3.0) - PI / 6.0;
        flat / rel.cos()
    };
    let mut parts = Vec::with_capacity(WEDGES);
    for k in 0..WEDGES {
        let (a0, a1) = (k as f64 * step, (k + 1) as f64 * step);
        let inner = rb / half.cos();
        let inner_ch = (rb + c) / half.cos();
        let mut pts = Vec::with_capacity(12);
        for a in [a0, a1] {
            let o = polar(hex_r(a), a);
            pts.push([o[0], o[1], 0.0]);
            pts.push([o[0], o[1], h]);
            let i = polar(inner, a);
            if c > 0.0 {
                pts.push([i[0], i[1], c]);
                pts.push([i[0], i[1], h - c]);
                let ic = polar(inner_ch, a);
                pts.push([ic[0], ic[1], 0.0]);
                pts.push([ic[0], ic[1], h]);
            } else {
                pts.push([i[0], i[1], 0.0]);
                pts.push([i[0], i[1], h]);
            }
        }
        if let Some(p) = hull(&pts) {
            parts.push(p);
        }
    }
    parts
}
