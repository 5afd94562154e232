//! Identification figures: the radar chart of viability per primitive for
//! each variant (Fig. 6 of seed 000), and viability and boundary error
//! against motion-capture noise.

use plotters::prelude::*;
use slhap_learning::identify::{NoisePoint, VariantRow};
use std::path::Path;

const COLORS: [RGBColor; 6] = [
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(127, 127, 127),
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(214, 39, 40),
];

/// A radar chart: one axis per primitive, viability (0–1) per variant.
pub fn radar(rows: &[VariantRow], out: &Path) -> anyhow::Result<()> {
    let root = SVGBackend::new(out, (760, 760)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled("viable identifications per primitive and variant", ("sans-serif", 22))?;
    let mut chart = ChartBuilder::on(&root).margin(60).build_cartesian_2d(-1.25f64..1.25f64, -1.25f64..1.25f64)?;
    let names: Vec<String> = rows.first().map(|r| r.rows.iter().map(|t| t.primitive.clone()).collect()).unwrap_or_default();
    let n = names.len().max(1);
    let angle = |k: usize| std::f64::consts::FRAC_PI_2 - std::f64::consts::TAU * k as f64 / n as f64;
    let at = |k: usize, r: f64| (r * angle(k).cos(), r * angle(k).sin());
    for ring in [0.25, 0.5, 0.75, 1.0] {
        let pts: Vec<(f64, f64)> = (0..=n).map(|k| at(k % n, ring)).collect();
        chart.draw_series(std::iter::once(PathElement::new(pts, BLACK.mix(0.15))))?;
        chart.draw_series(std::iter::once(Text::new(
            format!("{:.0}%", ring * 100.0),
            (0.02, ring),
            ("sans-serif", 12).into_font().color(&BLACK.mix(0.5)),
        )))?;
    }
    for (k, name) in names.iter().enumerate() {
        chart.draw_series(std::iter::once(PathElement::new(vec![(0.0, 0.0), at(k, 1.0)], BLACK.mix(0.2))))?;
        let (x, y) = at(k, 1.12);
        chart.draw_series(std::iter::once(Text::new(name.clone(), (x - 0.12, y), ("sans-serif", 15))))?;
    }
    for (i, r) in rows.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        let mut pts: Vec<(f64, f64)> = r.rows.iter().enumerate().map(|(k, t)| at(k, t.viable_fraction())).collect();
        if let Some(first) = pts.first().copied() {
            pts.push(first);
        }
        chart.draw_series(std::iter::once(Polygon::new(pts.clone(), c.mix(0.08))))?;
        chart
            .draw_series(std::iter::once(PathElement::new(pts, c.stroke_width(2))))?
            .label(format!("{} ({:.0}% viable)", r.method.name(), 100.0 * r.all.viable_fraction()))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    crate::plots::legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    root.present()?;
    Ok(())
}

/// Viability and boundary error against each swept kind of noise, one panel per kind, with the
/// narration-only baseline dashed.
pub fn noise_curve(points: &[NoisePoint], out: &Path) -> anyhow::Result<()> {
    let mut kinds: Vec<slhap_sim::demonstration::NoiseKind> = Vec::new();
    for p in points {
        if !kinds.contains(&p.kind) {
            kinds.push(p.kind);
        }
    }
    let root = SVGBackend::new(out, (900, 420 * kinds.len().max(1) as u32)).into_drawing_area();
    root.fill(&WHITE)?;
    let panels = root.split_evenly((kinds.len().max(1), 1));
    for (kind, area) in kinds.iter().zip(panels.iter()) {
        let ps: Vec<&NoisePoint> = points.iter().filter(|p| p.kind == *kind).collect();
        let x_max = ps.iter().map(|p| p.level).fold(0.0, f64::max).max(1e-9) * 1.1;
        let mut chart = ChartBuilder::on(area)
            .caption(format!("ABCDE-density against {} (dashed: narration-only)", kind.unit()), ("sans-serif", 18))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(55)
            .right_y_label_area_size(55)
            .build_cartesian_2d(0.0..x_max, 0.0..1.05)?
            .set_secondary_coord(0.0..x_max, 0.0..0.3);
        chart.configure_mesh().x_desc(kind.unit()).y_desc("viable identifications").light_line_style(WHITE.mix(0.0)).draw()?;
        chart.configure_secondary_axes().y_desc("mean boundary error").draw()?;
        let series = |f: fn(&NoisePoint) -> f64| -> Vec<(f64, f64)> { ps.iter().map(|p| (p.level, f(p))).collect() };
        let (v, e) = (series(|p| p.viable), series(|p| p.error));
        let (bv, be) = (series(|p| p.narration_only_viable), series(|p| p.narration_only_error));
        chart
            .draw_series(LineSeries::new(v.clone(), COLORS[3].stroke_width(2)))?
            .label("viable (left)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], COLORS[3].stroke_width(2)));
        chart.draw_series(v.iter().map(|p| Circle::new(*p, 4, COLORS[3].filled())))?;
        chart.draw_series(DashedLineSeries::new(bv, 6, 4, COLORS[3].stroke_width(1)))?;
        chart
            .draw_secondary_series(LineSeries::new(e.clone(), COLORS[5].stroke_width(2)))?
            .label("boundary error (right)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], COLORS[5].stroke_width(2)));
        chart.draw_secondary_series(e.iter().map(|p| Circle::new(*p, 4, COLORS[5].filled())))?;
        chart.draw_secondary_series(DashedLineSeries::new(be, 6, 4, COLORS[5].stroke_width(1)))?;
        chart.draw_series(std::iter::once(PathElement::new(vec![(0.0, 0.85), (x_max, 0.85)], BLACK.mix(0.3))))?;
        crate::plots::legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
    }
    root.present()?;
    Ok(())
}
