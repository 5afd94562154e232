//! The TSR learning of one primitive (Fig. 8 of seed 000): the feasible-
//! sample ratio along the demonstration with its TV-denoised series and the
//! fitted staircase; and the demonstrated path with the position boxes of
//! the learned guiding TSRs, seen from the side in the reference's frame.

use nalgebra::{Isometry3, Point3};
use plotters::prelude::*;
use slhap_learning::tsr::LearnedTsr;
use std::path::Path;

const BLUE: RGBColor = RGBColor(31, 119, 180);
const RED: RGBColor = RGBColor(214, 39, 40);
const GREY: RGBColor = RGBColor(150, 150, 150);
const GREEN: RGBColor = RGBColor(44, 160, 44);

/// Draws the figure. `trajectory` is the demonstration in the reference's
/// frame, as learned.
pub fn draw(learned: &LearnedTsr, trajectory: &[Isometry3<f64>], title: &str, out: &Path) -> anyhow::Result<()> {
    let root = SVGBackend::new(out, (1200, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let (top, bottom) = root.split_vertically(420);
    let s = &learned.segmentation;
    let n = s.ratios.len().max(2);
    let mut c =
        ChartBuilder::on(&top).margin(12).x_label_area_size(35).y_label_area_size(50).build_cartesian_2d(0.0..(n - 1) as f64, 0.0..1.05)?;
    c.configure_mesh().x_desc("demonstrated pose").y_desc("feasible-sample ratio").light_line_style(WHITE.mix(0.0)).draw()?;
    c.draw_series(s.ratios.iter().enumerate().map(|(i, r)| Circle::new((i as f64, *r), 2, GREY.filled())))?
        .label("ratio")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, GREY.filled()));
    c.draw_series(LineSeries::new(s.denoised.iter().enumerate().map(|(i, r)| (i as f64, *r)), BLUE.stroke_width(2)))?
        .label("TV-denoised")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    c.draw_series(LineSeries::new(s.staircase.iter().enumerate().map(|(i, r)| (i as f64, *r)), RED.stroke_width(3)))?
        .label("staircase (segments)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED.stroke_width(3)));
    crate::plots::legend(&mut c, SeriesLabelPosition::LowerRight)?;

    // Side view: x (radial) against z (axis) of the reference frame, in mm.
    let xs: Vec<(f64, f64)> = trajectory.iter().map(|p| (p.translation.x * 1e3, p.translation.z * 1e3)).collect();
    let (mut x0, mut x1, mut z0, mut z1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for (x, z) in &xs {
        x0 = x0.min(*x);
        x1 = x1.max(*x);
        z0 = z0.min(*z);
        z1 = z1.max(*z);
    }
    let pad = ((x1 - x0).max(z1 - z0) * 0.15).max(5.0);
    let mut boxes = Vec::new();
    for g in learned.guiding.iter().filter(|g| !g.unbounded) {
        let b = &g.tsr.bw.axes;
        let mut corners = Vec::new();
        for &i in &[0, 1] {
            for &j in &[0, 1] {
                for &k in &[0, 1] {
                    let p = g.tsr.t0_w * Point3::new(b[0][i], b[1][j], b[2][k]);
                    corners.push((p.x * 1e3, p.z * 1e3));
                }
            }
        }
        boxes.push(corners);
    }
    let mut c = ChartBuilder::on(&bottom)
        .margin(12)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d((x0 - pad)..(x1 + pad), (z0 - pad)..(z1 + pad))?;
    c.configure_mesh().x_desc("x in the reference frame (mm)").y_desc("z along its axis (mm)").light_line_style(WHITE.mix(0.0)).draw()?;
    for (k, corners) in boxes.iter().enumerate() {
        let hull = hull2d(corners);
        let col = Palette99::pick(k).to_rgba();
        c.draw_series(std::iter::once(Polygon::new(hull.clone(), col.mix(0.15))))?;
        let mut closed = hull.clone();
        if let Some(f) = hull.first() {
            closed.push(*f);
        }
        c.draw_series(std::iter::once(PathElement::new(closed, col.stroke_width(1))))?;
    }
    c.draw_series(LineSeries::new(xs, GREEN.stroke_width(2)))?
        .label("demonstrated path (object origin)")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], GREEN.stroke_width(2)));
    crate::plots::legend(&mut c, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}

/// The convex hull of points in the plane (monotone chain).
fn hull2d(pts: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut p = pts.to_vec();
    p.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut h: Vec<(f64, f64)> = Vec::new();
    for pass in 0..2 {
        let start = h.len();
        let it: Box<dyn Iterator<Item = &(f64, f64)>> = if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in it {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}
