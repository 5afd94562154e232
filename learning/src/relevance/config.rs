//! Parameters of the recommender: quantiser, relevance measure, change test, part gate and α.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::relevance::error::{RelevanceError, Result};
use crate::relevance::quantise::Quantiser;

/// Which relevance measure E_i of a feature enters p(f|θ) = Π e^{−E_i} (seed 002 eq. 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Measure {
    /// H(end).
    Entropy,
    /// H(end | start).
    Conditional,
}

impl Measure {
    /// Both measures, entropy first.
    pub const ALL: [Measure; 2] = [Measure::Entropy, Measure::Conditional];
}

impl fmt::Display for Measure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Measure::Entropy => "entropy",
            Measure::Conditional => "conditional",
        })
    }
}

impl std::str::FromStr for Measure {
    type Err = RelevanceError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "entropy" => Ok(Measure::Entropy),
            "conditional" | "conditional-entropy" => Ok(Measure::Conditional),
            other => Err(RelevanceError::InvalidConfig(format!("measure '{other}', expected 'entropy' or 'conditional'"))),
        }
    }
}

/// How stage 1 ("has the feature changed?") compares start and end values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ChangeTest {
    /// Changed if the mean over demonstrations of |end − start| exceeds the threshold.
    PairedChange,
    /// Changed if |mean(end) − mean(start)| exceeds the threshold (the report's Algorithm 1).
    MeanDifference,
}

/// All parameters of the relevance computation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RelevanceConfig {
    /// Quantiser: bins (9, as the original) and grids for the fitted origin (4).
    pub quantiser: Quantiser,
    /// α of β = −2 log p(f|θ) − α L: the reward per feature of a template.
    ///
    /// A feature is worth adding to a template when its relevance cost E (in bits, including
    /// stage penalties) is below α/2. The report gives no value and the original code uses
    /// α → 0⁺ as a tie-break (facts F.4); the default 0.2 keeps that role (of templates whose
    /// features all converged, the larger is preferred) while a feature whose end values fall
    /// in two bins (≥ 0.41 bit for up to 12 demonstrations) never pays for itself.
    pub alpha: f64,
    /// Stage 1 test.
    pub change_test: ChangeTest,
    /// Penalise (+1 per feature) templates of a part whose own motion features did not change.
    pub part_gate: bool,
    /// Raise the entropy of a feature seen in fewer demonstrations than the others by the
    /// Miller–Madow bias difference (see `stages`), so gaps in the data do not make a feature
    /// look more consistent than it is. No effect when no value is missing.
    #[serde(default = "yes")]
    pub gap_correction: bool,
}

fn yes() -> bool {
    true
}

impl Default for RelevanceConfig {
    fn default() -> Self {
        Self {
            quantiser: Quantiser { bins: 9, shifts: 4 },
            alpha: 0.2,
            change_test: ChangeTest::PairedChange,
            part_gate: true,
            gap_correction: true,
        }
    }
}

impl RelevanceConfig {
    /// The original code's choices where they are well defined: 9 plain bins, mean-difference
    /// change test, no part gate, α → 0⁺ (here 1e-9: a tie-break by L only). The original
    /// code has no rule for missing values (it stops); the gap correction is kept.
    pub fn original() -> Self {
        Self {
            quantiser: Quantiser { bins: 9, shifts: 1 },
            alpha: 1e-9,
            change_test: ChangeTest::MeanDifference,
            part_gate: false,
            gap_correction: true,
        }
    }

    /// Checks that bins ≥ 1, shifts ≥ 1 and α is finite and ≥ 0.
    pub fn validate(&self) -> Result<()> {
        if self.quantiser.bins == 0 {
            return Err(RelevanceError::InvalidConfig("bins is 0, expected at least 1".into()));
        }
        if self.quantiser.shifts == 0 {
            return Err(RelevanceError::InvalidConfig("shifts is 0, expected at least 1".into()));
        }
        if !(self.alpha.is_finite() && self.alpha >= 0.0) {
            return Err(RelevanceError::InvalidConfig(format!("alpha is {}, expected a finite number >= 0", self.alpha)));
        }
        Ok(())
    }
}
