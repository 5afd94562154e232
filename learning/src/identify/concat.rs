//! Step A, second half: one primitive's enclosing sections resampled onto a uniform grid and
//! concatenated with a constant spacer between them, with the map back to (occurrence, time).
//!
//! **Spacer.** Value [`SPACER_VALUE`] (0.0, "a constant near zero" as in seed 000 sec. 5.1),
//! length `max(window of the sweep)` samples, only *between* sections. It cannot create motifs:
//! (1) a window of length `w <= spacer length` never holds samples of two sections, so no SAX
//! word mixes two occurrences; (2) a window inside the spacer is constant, its std (0) is below
//! any threshold, so it is all zeros: the same word every time, which numerosity reduction
//! collapses; (3) any rule occurrence that covers a spacer sample — every rule made of spacer
//! words or of words whose windows reach into a spacer, and every occurrence that would join two
//! sections — is dropped in step C (`ranking`). The value itself is irrelevant to SAX (windows are
//! z-normalised); 0 keeps plots readable for distances, which are positive.
//!
//! **Resampling.** SAX and DTW assume uniform sampling; recorded frames may drop. Each section is
//! linearly interpolated onto `t0 + k dt` (`dt` = the configured period, or the median sample
//! interval over the primitive's occurrences), so index `i` of a section maps to `t0 + i dt`.

use serde::{Deserialize, Serialize};

use super::error::IdentifyError;
use super::rules::Span;

/// The constant value of the spacer between concatenated sections.
pub const SPACER_VALUE: f64 = 0.0;

/// One occurrence of a primitive: the signal over its enclosing section.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Occurrence {
    /// Which demonstration (overlap in step D is judged per demo on the time line).
    pub demo: usize,
    /// Seconds in that demonstration's clock, strictly increasing (gaps allowed).
    pub times: Vec<f64>,
    /// Hand-to-reference distance in metres, one per time.
    pub values: Vec<f64>,
    /// Its position in its demonstration's plan: step D keeps the chosen occurrences of
    /// different primitives in this order (`None`: no order known, only overlaps are excluded).
    #[serde(default)]
    pub step: Option<usize>,
}

/// All occurrences of one primitive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrimitiveOccurrences {
    /// The primitive's name (e.g. "Screw").
    pub primitive: String,
    /// Its occurrences in the order the caller keeps its ground truth.
    pub occurrences: Vec<Occurrence>,
}

/// Where one occurrence lies in the concatenated signal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// Index of the occurrence in [`PrimitiveOccurrences::occurrences`].
    pub occurrence: usize,
    /// Its demonstration.
    pub demo: usize,
    /// First concatenated index of the section.
    pub start: usize,
    /// Number of (resampled) samples.
    pub len: usize,
    /// Demonstration time of the first sample.
    pub t0: f64,
    /// The occurrence's position in its demonstration's plan, if known.
    #[serde(default)]
    pub step: Option<usize>,
}

impl Section {
    /// One past the last concatenated index.
    pub fn end(&self) -> usize {
        self.start + self.len
    }
}

/// The concatenated signal of one primitive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Concatenated {
    /// Sections and spacers, in order.
    pub values: Vec<f64>,
    /// The sections in order of occurrence.
    pub sections: Vec<Section>,
    /// Sample period of the uniform grid (seconds).
    pub sample_period: f64,
    /// Number of spacer samples between two sections.
    pub spacer_len: usize,
    /// `spacer_prefix[i]` = number of spacer samples before index `i` (length `values.len() + 1`).
    spacer_prefix: Vec<u32>,
    /// Section of every index, `u32::MAX` for the spacer.
    section_of: Vec<u32>,
}

/// Checks one occurrence and returns its median sample interval.
fn validate(primitive: &str, k: usize, o: &Occurrence) -> Result<Vec<f64>, IdentifyError> {
    let err = |field: String, expected: &str| IdentifyError::Occurrence {
        primitive: primitive.to_string(),
        occurrence: k,
        field,
        expected: expected.to_string(),
    };
    if o.times.len() != o.values.len() {
        return Err(err("values".into(), &format!("as many values as times ({}), got {}", o.times.len(), o.values.len())));
    }
    if o.times.len() < 2 {
        return Err(err("times".into(), "at least 2 samples"));
    }
    for (i, (t, v)) in o.times.iter().zip(&o.values).enumerate() {
        if !t.is_finite() {
            return Err(err(format!("times[{i}]"), "a finite time"));
        }
        if !v.is_finite() {
            return Err(err(format!("values[{i}]"), "a finite distance"));
        }
        if i > 0 && *t <= o.times[i - 1] {
            return Err(err(format!("times[{i}]"), "times strictly increasing"));
        }
    }
    Ok(o.times.windows(2).map(|w| w[1] - w[0]).collect())
}

/// Linear interpolation of `(times, values)` on `t0 + k dt`, `k = 0..`, up to the last time.
fn resample(times: &[f64], values: &[f64], dt: f64) -> Vec<f64> {
    let t0 = times[0];
    let span = times[times.len() - 1] - t0;
    let count = (span / dt + 1e-9).floor() as usize + 1;
    let mut out = Vec::with_capacity(count);
    let mut j = 0;
    for k in 0..count {
        let t = t0 + k as f64 * dt;
        while j + 2 < times.len() && times[j + 1] < t {
            j += 1;
        }
        let (ta, tb) = (times[j], times[j + 1]);
        let f = ((t - ta) / (tb - ta)).clamp(0.0, 1.0);
        out.push(values[j] + f * (values[j + 1] - values[j]));
    }
    out
}

impl Concatenated {
    /// Validates, resamples and concatenates one primitive's occurrences.
    /// `sample_period`: `None` = the median sample interval of the occurrences.
    pub fn build(p: &PrimitiveOccurrences, spacer_len: usize, sample_period: Option<f64>) -> Result<Self, IdentifyError> {
        if p.occurrences.is_empty() {
            return Err(IdentifyError::Primitive { primitive: p.primitive.clone(), expected: "at least one occurrence".into() });
        }
        if spacer_len == 0 {
            return Err(IdentifyError::config("spacer length", ">= 1 sample"));
        }
        let mut diffs = Vec::new();
        for (k, o) in p.occurrences.iter().enumerate() {
            diffs.extend(validate(&p.primitive, k, o)?);
        }
        let dt = match sample_period {
            Some(dt) if dt.is_finite() && dt > 0.0 => dt,
            Some(dt) => {
                return Err(IdentifyError::config("sample_period", format!("a positive period, got {dt}")));
            }
            None => {
                diffs.sort_by(f64::total_cmp);
                diffs[diffs.len() / 2]
            }
        };
        let mut values = Vec::new();
        let mut sections = Vec::with_capacity(p.occurrences.len());
        let mut section_of = Vec::new();
        for (k, o) in p.occurrences.iter().enumerate() {
            if k > 0 {
                values.extend(std::iter::repeat_n(SPACER_VALUE, spacer_len));
                section_of.extend(std::iter::repeat_n(u32::MAX, spacer_len));
            }
            let r = resample(&o.times, &o.values, dt);
            sections.push(Section { occurrence: k, demo: o.demo, start: values.len(), len: r.len(), t0: o.times[0], step: o.step });
            section_of.extend(std::iter::repeat_n(k as u32, r.len()));
            values.extend(r);
        }
        let mut spacer_prefix = Vec::with_capacity(values.len() + 1);
        spacer_prefix.push(0u32);
        for s in &section_of {
            let last = *spacer_prefix.last().unwrap_or(&0);
            spacer_prefix.push(last + u32::from(*s == u32::MAX));
        }
        Ok(Concatenated { values, sections, sample_period: dt, spacer_len, spacer_prefix, section_of })
    }

    /// True when index `i` is a spacer sample.
    pub fn is_spacer(&self, i: usize) -> bool {
        self.section_of[i] == u32::MAX
    }

    /// The section holding index `i` (`None` in a spacer).
    pub fn section_at(&self, i: usize) -> Option<usize> {
        let s = self.section_of[i];
        (s != u32::MAX).then_some(s as usize)
    }

    /// True when the span covers at least one spacer sample.
    pub fn touches_spacer(&self, span: Span) -> bool {
        self.spacer_prefix[span.end] > self.spacer_prefix[span.start]
    }

    /// Demonstration time of concatenated index `i` inside section `s`.
    pub fn time(&self, s: usize, i: usize) -> f64 {
        let sec = &self.sections[s];
        sec.t0 + (i - sec.start) as f64 * self.sample_period
    }

    /// The section of a span that lies inside one section, with the demonstration times of its
    /// first and last samples.
    pub fn locate(&self, span: Span) -> Option<(usize, f64, f64)> {
        if span.is_empty() || span.end > self.values.len() || self.touches_spacer(span) {
            return None;
        }
        let s = self.section_at(span.start)?;
        Some((s, self.time(s, span.start), self.time(s, span.end - 1)))
    }

    /// The resampled samples of one section.
    pub fn section_values(&self, s: usize) -> &[f64] {
        let sec = &self.sections[s];
        &self.values[sec.start..sec.end()]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prim(occ: Vec<Occurrence>) -> PrimitiveOccurrences {
        PrimitiveOccurrences { primitive: "Screw".into(), occurrences: occ }
    }

    #[test]
    fn concatenates_with_spacer_and_maps_back() {
        let a = Occurrence { demo: 0, times: vec![1.0, 1.1, 1.2, 1.3], values: vec![1.0, 2.0, 3.0, 4.0], step: None };
        // A dropped frame at 5.2: resampled by interpolation.
        let b = Occurrence { demo: 2, times: vec![5.0, 5.1, 5.3], values: vec![0.5, 0.7, 1.1], step: None };
        let c = Concatenated::build(&prim(vec![a, b]), 3, None).unwrap();
        assert!((c.sample_period - 0.1).abs() < 1e-12);
        assert_eq!(c.values.len(), 4 + 3 + 4);
        assert!(c.is_spacer(4) && c.is_spacer(6) && !c.is_spacer(7));
        assert!((c.values[9] - 0.9).abs() < 1e-12);
        assert!(c.touches_spacer(Span { start: 2, end: 5 }));
        assert!(!c.touches_spacer(Span { start: 0, end: 4 }));
        let (s, t0, t1) = c.locate(Span { start: 8, end: 11 }).unwrap();
        assert_eq!(s, 1);
        assert!((t0 - 5.1).abs() < 1e-12 && (t1 - 5.3).abs() < 1e-12);
        assert_eq!(c.sections[1].demo, 2);
        assert!(c.locate(Span { start: 3, end: 8 }).is_none());
    }

    #[test]
    fn bad_input_names_the_field() {
        let bad = Occurrence { demo: 0, times: vec![0.0, 0.1, 0.1], values: vec![1.0, 1.0, 1.0], step: None };
        let e = Concatenated::build(&prim(vec![bad]), 3, None).unwrap_err();
        assert!(e.to_string().contains("times[2]"), "{e}");
        let bad = Occurrence { demo: 0, times: vec![0.0, 0.1], values: vec![1.0, f64::NAN], step: None };
        let e = Concatenated::build(&prim(vec![bad]), 3, None).unwrap_err();
        assert!(e.to_string().contains("values[1]") && e.to_string().contains("Screw"), "{e}");
        assert!(Concatenated::build(&prim(vec![]), 3, None).is_err());
    }
}
