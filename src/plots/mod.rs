//! Figures people would rather look at than read, drawn with plotters as SVG.

pub mod htn_tree;
pub mod identification;
pub mod motifs;
pub mod relevance;
pub mod signal;
pub mod study;
pub mod tsr;

use plotters::coord::CoordTranslate;
use plotters::prelude::*;

/// Draws a chart's series legend at `position` in the house style (white, boxed).
pub fn legend<'a, 'b: 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, CT>,
    position: SeriesLabelPosition,
) -> anyhow::Result<()> {
    chart.configure_series_labels().position(position).background_style(WHITE.mix(0.9)).border_style(BLACK).draw()?;
    Ok(())
}
