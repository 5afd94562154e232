//! One primitive's concatenated signal with its chosen motif's occurrences
//! shaded and the ground truth marked (Figs. 4–5 of seed 001).

use plotters::prelude::*;
use slhap_learning::identify::{PrimitiveResult, PrimitiveTruth};
use std::path::Path;

/// Draws the figure to an SVG file.
pub fn draw(result: &PrimitiveResult, truth: Option<&PrimitiveTruth>, title: &str, out: &Path) -> anyhow::Result<()> {
    let p = &result.plot;
    let dt = p.sample_period;
    let n = p.values.len().max(1);
    let x = |i: usize| i as f64 * dt;
    let y_max = p.values.iter().cloned().fold(0.05, f64::max) * 1.1;
    let root = SVGBackend::new(out, (1400, 520)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x(n), 0.0..y_max)?;
    chart.configure_mesh().x_desc("concatenated time (s)").y_desc("hand to reference (m)").light_line_style(WHITE.mix(0.0)).draw()?;
    // Spacers between the enclosing sections.
    let mut prev_end = 0;
    for s in &p.sections {
        if s.start > prev_end {
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x(prev_end), 0.0), (x(s.start), y_max)],
                RGBColor(200, 200, 200).mix(0.5).filled(),
            )))?;
        }
        prev_end = s.start + s.len;
    }
    // Ground truth: the core of each occurrence (a band at the top) and its
    // essential sub-span (a darker band below it).
    if let Some(t) = truth {
        for (s, o) in p.sections.iter().zip(&t.occurrences) {
            let at = |time: f64| x(s.start) + (time - s.t0);
            let band = |a: f64, b: f64, y0: f64, y1: f64, c: RGBColor| Rectangle::new([(at(a), y0), (at(b), y1)], c.filled());
            chart.draw_series(std::iter::once(band(o.span.start, o.span.end, y_max * 0.95, y_max, RGBColor(44, 160, 44))))?;
            chart.draw_series(std::iter::once(band(
                o.span.essential.0,
                o.span.essential.1,
                y_max * 0.91,
                y_max * 0.95,
                RGBColor(20, 90, 20),
            )))?;
        }
    }
    for sp in &p.shaded {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x(sp.start), 0.0), (x(sp.end), y_max * 0.9)],
            RGBColor(255, 127, 14).mix(0.25).filled(),
        )))?;
    }
    if let Some(sel) = p.selected {
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x(sel.start), 0.0), (x(sel.end), y_max * 0.9)],
            RGBColor(214, 39, 40).mix(0.35).filled(),
        )))?;
    }
    chart
        .draw_series(LineSeries::new(p.values.iter().enumerate().map(|(i, v)| (x(i), *v)), RGBColor(31, 119, 180).stroke_width(2)))?
        .label("distance")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RGBColor(31, 119, 180)));
    chart
        .draw_series(std::iter::once(Rectangle::new([(0.0, 0.0), (0.0, 0.0)], RGBColor(255, 127, 14).mix(0.25).filled())))?
        .label("motif occurrences")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], RGBColor(255, 127, 14).mix(0.4).filled()));
    chart
        .draw_series(std::iter::once(Rectangle::new([(0.0, 0.0), (0.0, 0.0)], RGBColor(214, 39, 40).mix(0.35).filled())))?
        .label("selected trajectory")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], RGBColor(214, 39, 40).mix(0.5).filled()));
    chart
        .draw_series(std::iter::once(Rectangle::new([(0.0, 0.0), (0.0, 0.0)], RGBColor(44, 160, 44).filled())))?
        .label("ground truth: core (top), essential (below)")
        .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], RGBColor(44, 160, 44).filled()));
    crate::plots::legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()?;
    Ok(())
}
