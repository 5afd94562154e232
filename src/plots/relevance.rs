//! Relevance-template figures of seed 002: nDCG@1 and nDCG@3 bars per experiment and
//! demonstration count (Figs. 22–23), and the grid of selected templates per demonstration
//! count and measure, coloured by how often the expected template won (Figs. 16–21).

use crate::text::relevance::template_number;
use plotters::coord::Shift;
use plotters::prelude::*;
use slhap_execute::experiments::{ExperimentOutcome, ExperimentsSpec, run_experiments};
use slhap_learning::relevance::RelevanceConfig;
use slhap_learning::relevance::{KnowledgeBase, Measure};
use std::collections::BTreeSet;
use std::path::Path;

const FAIL: RGBColor = RGBColor(230, 120, 110);
const WIN: RGBColor = RGBColor(90, 180, 90);

/// Colour of a bar for demonstration count `i` of `n` (light to dark blue).
fn count_color(i: usize, n: usize) -> RGBColor {
    let t = if n > 1 { i as f64 / (n - 1) as f64 } else { 1.0 };
    let mix = |a: f64, b: f64| (a + (b - a) * t).round() as u8;
    RGBColor(mix(190.0, 20.0), mix(215.0, 70.0), mix(240.0, 150.0))
}

/// Colour of a grid cell won in `f` of the draws (red at 0, green at 1).
fn win_color(f: f64) -> RGBColor {
    let t = f.clamp(0.0, 1.0);
    let mix = |a: u8, b: u8| (f64::from(a) + (f64::from(b) - f64::from(a)) * t).round() as u8;
    RGBColor(mix(FAIL.0, WIN.0), mix(FAIL.1, WIN.1), mix(FAIL.2, WIN.2))
}

/// The demonstration counts evaluated, in order.
fn counts(outcomes: &[ExperimentOutcome]) -> Vec<usize> {
    let set: BTreeSet<usize> = outcomes.iter().flat_map(|o| o.rows.iter().map(|r| r.demonstrations)).collect();
    set.into_iter().collect()
}

fn bars(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    outcomes: &[ExperimentOutcome],
    measure: Measure,
    k: usize,
    counts: &[usize],
) -> anyhow::Result<()> {
    let groups = outcomes.len().max(1);
    let mut chart = ChartBuilder::on(area)
        .caption(format!("nDCG@{k} ({measure}; mean over draws)"), ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(30)
        .y_label_area_size(50)
        .build_cartesian_2d(0.0..groups as f64, 0.0..1.05)?;
    chart.configure_mesh().disable_x_mesh().x_labels(0).y_desc(format!("nDCG@{k}")).light_line_style(WHITE.mix(0.0)).draw()?;
    let width = 0.8 / counts.len().max(1) as f64;
    for (g, o) in outcomes.iter().enumerate() {
        for (i, &n) in counts.iter().enumerate() {
            let Some(row) = o.row(n, measure) else { continue };
            let v = if k == 1 { row.mean_ndcg_at_1 } else { row.mean_ndcg_at_3 };
            let x0 = g as f64 + 0.1 + i as f64 * width;
            let style = count_color(i, counts.len()).filled();
            chart.draw_series(std::iter::once(Rectangle::new([(x0, 0.0), (x0 + width * 0.9, v)], style)))?;
        }
        chart.draw_series(std::iter::once(Text::new(o.experiment.clone(), (g as f64 + 0.35, -0.0), ("sans-serif", 15).into_font())))?;
    }
    Ok(())
}

/// nDCG@1 (top) and nDCG@3 (bottom) bars: one group per experiment, one bar per demonstration count.
pub fn ndcg_bars(outcomes: &[ExperimentOutcome], measure: Measure, out: &Path) -> anyhow::Result<()> {
    let counts = counts(outcomes);
    let root = SVGBackend::new(out, (1100, 820)).into_drawing_area();
    root.fill(&WHITE)?;
    let (body, legend) = root.split_vertically(770);
    let (top, bottom) = body.split_vertically(385);
    bars(&top, outcomes, measure, 1, &counts)?;
    bars(&bottom, outcomes, measure, 3, &counts)?;
    // Legend: one swatch per demonstration count.
    let step = 1000 / counts.len().max(1) as i32;
    for (i, n) in counts.iter().enumerate() {
        let x = 60 + i as i32 * step.min(80);
        legend.draw(&Rectangle::new([(x, 12), (x + 18, 30)], count_color(i, counts.len()).filled()))?;
        legend.draw(&Text::new(format!("{n} demos"), (x + 22, 15), ("sans-serif", 13)))?;
    }
    root.present()?;
    Ok(())
}

fn grid_panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    kb: &KnowledgeBase,
    o: &ExperimentOutcome,
    counts: &[usize],
) -> anyhow::Result<()> {
    let measures = Measure::ALL;
    let title = format!("{}: expected T{} {}", o.experiment, template_number(kb, &o.expected), o.expected);
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 16))
        .margin(8)
        .margin_left(110)
        .x_label_area_size(0)
        .y_label_area_size(0)
        .build_cartesian_2d(0.0..counts.len() as f64, -0.35..measures.len() as f64)?;
    for (j, &m) in measures.iter().enumerate() {
        let y = (measures.len() - 1 - j) as f64;
        let label = if m == Measure::Entropy { "entropy" } else { "cond. entropy" };
        let (px, py) = chart.backend_coord(&(0.0, y + 0.5));
        let (bx, by) = area.get_base_pixel();
        area.draw(&Text::new(label, (px - bx - 100, py - by - 7), ("sans-serif", 13)))?;
        for (i, &n) in counts.iter().enumerate() {
            let Some(row) = o.row(n, m) else { continue };
            let x = i as f64;
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x + 0.03, y + 0.05), (x + 0.97, y + 0.95)],
                win_color(row.win_fraction).filled(),
            )))?;
            let winner = row.winners.first().map(|w| format!("T{}", template_number(kb, &w.template))).unwrap_or_default();
            chart.draw_series(std::iter::once(Text::new(winner, (x + 0.3, y + 0.72), ("sans-serif", 14).into_font())))?;
            chart.draw_series(std::iter::once(Text::new(
                format!("{:.0}%", 100.0 * row.win_fraction),
                (x + 0.3, y + 0.38),
                ("sans-serif", 12).into_font(),
            )))?;
        }
    }
    for (i, n) in counts.iter().enumerate() {
        chart.draw_series(std::iter::once(Text::new(format!("{n}"), (i as f64 + 0.45, -0.05), ("sans-serif", 12).into_font())))?;
    }
    Ok(())
}

/// The grid of Figs. 16–21: per experiment, the most frequent winner per demonstration count
/// (columns) and measure (rows), coloured by the fraction of draws the expected template won.
pub fn winner_grid(outcomes: &[ExperimentOutcome], kb: &KnowledgeBase, out: &Path) -> anyhow::Result<()> {
    let counts = counts(outcomes);
    let used: BTreeSet<usize> = outcomes
        .iter()
        .flat_map(|o| {
            o.rows
                .iter()
                .filter_map(|r| r.winners.first())
                .map(|w| template_number(kb, &w.template))
                .chain([template_number(kb, &o.expected)])
        })
        .collect();
    let legend_rows = used.len().div_ceil(3) as u32;
    let panel_h = 190u32;
    let height = panel_h * outcomes.len().max(1) as u32 + 60 + 20 * legend_rows;
    let root = SVGBackend::new(out, (1100, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let root =
        root.titled("selected template per demonstration count (cells: winner of most draws, % expected wins)", ("sans-serif", 18))?;
    let (panels, legend) = root.split_vertically(panel_h * outcomes.len().max(1) as u32);
    for (area, o) in panels.split_evenly((outcomes.len().max(1), 1)).iter().zip(outcomes) {
        grid_panel(area, kb, o, &counts)?;
    }
    legend.draw(&Text::new("x: demonstrations used; rows: relevance measure", (20, 4), ("sans-serif", 13)))?;
    for (k, t) in used.iter().enumerate() {
        let name = kb.templates.get(t.wrapping_sub(1)).map_or("?", |x| x.name.as_str());
        let (col, row) = ((k % 3) as i32, (k / 3) as i32);
        legend.draw(&Text::new(format!("T{t} = {name}"), (20 + col * 360, 24 + row * 20), ("sans-serif", 13)))?;
    }
    root.present()?;
    Ok(())
}

/// Runs the four move experiments of `spec` and draws their nDCG bars to `bars` (and the grid of
/// selected templates to `grid`).
pub fn draw_experiment_plots(
    bars: &Path,
    grid: Option<&Path>,
    spec: &ExperimentsSpec,
    progress: bool,
) -> anyhow::Result<Vec<ExperimentOutcome>> {
    let (kb, labels) = crate::args::load_kb_and_labels(None, None)?;
    let bar = crate::progress::Bar::new(progress);
    let (outcomes, _) = run_experiments(&kb, &labels, &RelevanceConfig::default(), spec, &|p| bar.report(p))?;
    drop(bar);
    ndcg_bars(&outcomes, Measure::Entropy, bars)?;
    if let Some(g) = grid {
        winner_grid(&outcomes, &kb, g)?;
    }
    Ok(outcomes)
}

/// The curve of `recommend FILE --counts --draws`: per measure (one panel each), the fraction of
/// draws each template won against the demonstration count, for every template that was the
/// most frequent winner at some count (the expected one, if known, drawn thick and named so).
pub fn file_curve(d: &crate::commands::recommend_draws::FileDraws, kb: &KnowledgeBase, out: &Path) -> anyhow::Result<()> {
    let mut counts: Vec<usize> = d.rows.iter().map(|r| r.demonstrations).collect();
    counts.dedup();
    let (lo, hi) = (counts.first().copied().unwrap_or(2) as f64, counts.last().copied().unwrap_or(2) as f64);
    let root = SVGBackend::new(out, (900, 820)).into_drawing_area();
    root.fill(&WHITE)?;
    let title = match &d.expected {
        Some(x) => format!("{}: wins over {} draws per count (expected T{} {x})", d.file, d.draws, template_number(kb, x)),
        None => format!("{}: wins over {} draws per count", d.file, d.draws),
    };
    let root = root.titled(&title, ("sans-serif", 16))?;
    // One colour per template across both panels.
    let mut palette: Vec<&str> = d.expected.iter().map(String::as_str).collect();
    for w in d.rows.iter().filter_map(|r| r.winners.first()) {
        if !palette.contains(&w.template.as_str()) {
            palette.push(&w.template);
        }
    }
    for (area, m) in root.split_evenly((2, 1)).iter().zip(Measure::ALL) {
        let rows: Vec<_> = d.rows.iter().filter(|r| r.measure == m).collect();
        let mut templates: Vec<&str> = d.expected.iter().map(String::as_str).collect();
        templates.extend(rows.iter().filter_map(|r| r.winners.first()).map(|w| w.template.as_str()));
        let mut seen = BTreeSet::new();
        templates.retain(|t| seen.insert(*t));
        let mut chart = ChartBuilder::on(area)
            .caption(format!("{m}"), ("sans-serif", 15))
            .margin(12)
            .x_label_area_size(35)
            .y_label_area_size(50)
            .build_cartesian_2d((lo - 0.2)..(hi + 0.2), 0.0..1.05)?;
        chart
            .configure_mesh()
            .x_desc("demonstrations per draw")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_desc("fraction of draws won")
            .light_line_style(WHITE.mix(0.0))
            .draw()?;
        for t in &templates {
            let points: Vec<(f64, f64)> = rows
                .iter()
                .map(|r| {
                    let won = r.winners.iter().find(|w| w.template == *t).map_or(0, |w| w.draws);
                    (r.demonstrations as f64, won as f64 / d.draws as f64)
                })
                .collect();
            let expected = d.expected.as_deref() == Some(*t);
            let color = Palette99::pick(palette.iter().position(|p| p == t).unwrap_or(0)).to_rgba();
            let width = if expected { 3 } else { 1 };
            let label = format!("T{} {t}{}", template_number(kb, t), if expected { " (expected)" } else { "" });
            chart
                .draw_series(LineSeries::new(points.clone(), color.stroke_width(width)))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width)));
            chart.draw_series(points.iter().map(|p| Circle::new(*p, 3, color.filled())))?;
        }
        crate::plots::legend(&mut chart, SeriesLabelPosition::LowerRight)?;
    }
    root.present()?;
    Ok(())
}
