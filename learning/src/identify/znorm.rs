//! Z-normalisation of one SAX window with a variance threshold, with the std convention switchable.
//!
//! Conventions (algorithms.md A.2): jmotif-sax 2.0 / saxpy divide by `n` (population std, the
//! default here); jmotif-sax <= 1.2 (GrammarViz 2.0, 2016) divided by `n - 1` (sample std).
//! A window whose std is below the threshold becomes all zeros (jmotif 2.0).

use serde::{Deserialize, Serialize};

/// Which divisor the standard deviation of a window uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum StdConvention {
    /// Divide by `n` (jmotif-sax 2.0, saxpy 2.0.1): the current reference, the default.
    #[default]
    Population,
    /// Divide by `n - 1` (jmotif-sax <= 1.2, used by GrammarViz 2.0 in 2016).
    Sample,
}

/// Mean of a slice (the caller guarantees it is non-empty).
pub fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// Standard deviation of a slice around `mean` with the given convention (two-pass, stable).
pub fn std_dev(values: &[f64], mean: f64, convention: StdConvention) -> f64 {
    let n = values.len() as f64;
    let ss: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
    let divisor = match convention {
        StdConvention::Population => n,
        StdConvention::Sample => n - 1.0,
    };
    if divisor <= 0.0 { 0.0 } else { (ss / divisor).sqrt() }
}

/// Z-normalises `window` into `out` (same length): `(x - mean) / sd`, or all zeros when
/// `sd < threshold` or the window is constant. Returns `false` in the zero case.
pub fn znorm_into(window: &[f64], threshold: f64, convention: StdConvention, out: &mut [f64]) -> bool {
    let m = mean(window);
    let sd = std_dev(window, m, convention);
    // A constant window has no shape: flat even with threshold 0 (0/0 would be NaN).
    if sd < threshold || sd == 0.0 {
        out.iter_mut().for_each(|o| *o = 0.0);
        return false;
    }
    for (o, v) in out.iter_mut().zip(window) {
        *o = (v - m) / sd;
    }
    true
}

/// Z-normalises a window into a new vector (see [`znorm_into`]).
pub fn znorm(window: &[f64], threshold: f64, convention: StdConvention) -> Vec<f64> {
    let mut out = vec![0.0; window.len()];
    znorm_into(window, threshold, convention, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine64() -> Vec<f64> {
        (0..64).map(|i| (4.0 * std::f64::consts::PI * i as f64 / 63.0).sin()).collect()
    }

    #[test]
    fn window_zero_matches_golden_mean_and_population_std() {
        // algorithms.md A.4: window 0 of the sine series, w = 16.
        let s = sine64();
        let m = mean(&s[..16]);
        let sd = std_dev(&s[..16], m, StdConvention::Population);
        assert!((m - 0.625763).abs() < 1e-6, "mean {m}");
        assert!((sd - 0.317250).abs() < 1e-6, "sd {sd}");
        let sd_sample = std_dev(&s[..16], m, StdConvention::Sample);
        assert!((sd_sample - sd * (16.0f64 / 15.0).sqrt()).abs() < 1e-12);
    }

    /// Issue 16, item 13: threshold 0 turned a constant window into NaN (read as letter a).
    #[test]
    fn a_constant_window_is_flat_even_with_threshold_zero() {
        let z = znorm(&[2.5; 8], 0.0, StdConvention::Population);
        assert_eq!(z, vec![0.0; 8]);
    }

    #[test]
    fn below_threshold_gives_zeros_and_normalised_has_unit_std() {
        assert_eq!(znorm(&[1.0, 1.0005, 0.9995], 0.01, StdConvention::Population), vec![0.0; 3]);
        let z = znorm(&[1.0, 2.0, 4.0, 8.0], 0.01, StdConvention::Population);
        let m = mean(&z);
        assert!(m.abs() < 1e-12);
        assert!((std_dev(&z, m, StdConvention::Population) - 1.0).abs() < 1e-12);
    }
}
