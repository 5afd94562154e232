//! Fig. 3 of seed 000 for the simulated study: in the Suggestions condition,
//! (a) teaching effort and (b) task quality against the number of suggestions
//! accepted, with the fitted regression lines.

use plotters::prelude::*;
use slhap_learning::hierarchy::study::StudyResult;
use slhap_learning::hierarchy::{Condition, HypothesisTest};
use std::path::Path;

const BLUE: RGBColor = RGBColor(31, 119, 180);
const RED: RGBColor = RGBColor(214, 39, 40);

/// Draws the two panels side by side.
pub fn draw(r: &StudyResult, out: &Path) -> anyhow::Result<()> {
    let Some(HypothesisTest::Regressions { effort, quality }) = r.hypotheses.iter().find(|h| h.id == "H4").map(|h| h.test.clone()) else {
        anyhow::bail!("the study result has no H4 regressions");
    };
    let pts: Vec<(f64, f64, f64)> = r
        .teachers
        .iter()
        .filter(|t| t.condition == Condition::Suggestions && t.correct)
        .filter_map(|t| t.quality.map(|q| (t.accepted as f64, t.effort as f64, q as f64)))
        .collect();
    let root = SVGBackend::new(out, (1100, 480)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        &format!(
            "Accepting more suggestions decreases teaching effort and increases task quality ({}, seed {})",
            r.population, r.config.seed
        ),
        ("sans-serif", 18),
    )?;
    let (left, right) = root.split_horizontally(550);
    let x_max = pts.iter().map(|p| p.0).fold(1.0, f64::max) + 1.0;
    for (area, title, ys, reg, colour) in [
        (&left, "(a) teaching effort (commands)", pts.iter().map(|p| (p.0, p.1)).collect::<Vec<_>>(), &effort, BLUE),
        (&right, "(b) task quality (non-primitives learned)", pts.iter().map(|p| (p.0, p.2)).collect::<Vec<_>>(), &quality, RED),
    ] {
        let y_min = ys.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        let y_max = ys.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        let pad = ((y_max - y_min) * 0.15).max(1.0);
        let mut c = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 16))
            .margin(14)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(-0.5..x_max, (y_min - pad)..(y_max + pad))?;
        c.configure_mesh().x_desc("suggestions accepted").light_line_style(WHITE.mix(0.0)).draw()?;
        c.draw_series(ys.iter().map(|&(x, y)| Circle::new((x, y), 4, colour.mix(0.7).filled())))?
            .label(format!("{} in Suggestions", r.population))
            .legend(move |(x, y)| Circle::new((x + 10, y), 4, colour.filled()));
        let line = [(-0.5, reg.intercept - 0.5 * reg.slope), (x_max, reg.intercept + x_max * reg.slope)];
        c.draw_series(LineSeries::new(line, BLACK.stroke_width(2)))?
            .label(format!("slope {:+.2}, p = {:.1e}", reg.slope, reg.p))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
        crate::plots::legend(&mut c, SeriesLabelPosition::UpperRight)?;
    }
    root.present()?;
    Ok(())
}
