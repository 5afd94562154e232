//! Progress bars for the libraries' progress callbacks (indicatif), hidden for JSON output.

use indicatif::{ProgressBar, ProgressStyle};
use slhap_sim::progress::Progress;

/// A bar that follows the reports of one library call; cleared when dropped.
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar, drawn only when `visible`.
    pub fn new(visible: bool) -> Bar {
        let bar = if visible { ProgressBar::new(0) } else { ProgressBar::hidden() };
        if let Ok(style) = ProgressStyle::with_template("{msg:<32} {bar:40} {pos}/{len} [{elapsed_precise}]") {
            bar.set_style(style);
        }
        Bar(bar)
    }

    /// Shows one report.
    pub fn report(&self, p: &Progress) {
        if self.0.length() != Some(p.total as u64) {
            self.0.set_length(p.total as u64);
        }
        if self.0.message() != p.stage {
            self.0.set_message(p.stage.clone());
        }
        self.0.set_position(p.done as u64);
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.0.finish_and_clear();
    }
}
