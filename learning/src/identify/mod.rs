//! Primitive identification from narrated demonstrations (seed 001 sec. IV, seed 000 sec. 5).
//!
//! For every primitive, the enclosing sections of its occurrences (cut by the caller from the
//! narration: from the end of the previous utterance to the start of the next) are concatenated
//! with a spacer (`concat`, step A); SAX + numerosity reduction + Sequitur run over a grid of
//! parameters (`sax`, `numerosity`, `sequitur`, `rules`, `sweep`: step B); motifs are filtered
//! and ranked by a length or density utility (`ranking`: step C); one motif per primitive is
//! chosen so that no two overlap on a demonstration's time line (`selection`: step D); and one
//! occurrence is picked by DTW (`dtw`, `trajectory`: step E). `pipeline` runs the four variants
//! of seed 001 Table II, `evaluate` scores them against ground truth, `contexts` proposes
//! supplemental demonstrations (sec. V), `baseline` the narration-only and GrammarViz-alone rows
//! Table II is read against; `users` runs it all per user over a dataset.
//!
//! Entry points: [`identify`], [`identify_variants`], [`identify_batch`] (the benchmark),
//! [`evaluate()`](evaluate::evaluate), [`table`], [`variant_table`], [`propose_queries`].

pub mod baseline;
pub mod breakpoints;
pub mod concat;
pub mod contexts;
pub mod dtw;
pub mod error;
pub mod evaluate;
pub mod narrated;
pub mod noise;
pub mod numerosity;
pub mod paa;
pub mod pipeline;
pub mod ranking;
pub mod rules;
pub mod sax;
pub mod selection;
pub mod sequitur;
pub mod sweep;
pub mod trajectory;
pub mod users;
pub mod znorm;

#[cfg(test)]
mod end_to_end;

pub use baseline::{UnnarratedMotifs, grammarviz_alone, narration_only};
pub use concat::{Occurrence, PrimitiveOccurrences};
pub use contexts::{QueryProposal, analyze_contexts, propose_queries, propose_queries_with};
pub use error::IdentifyError;
pub use evaluate::{
    Detection, Evaluation, Method, OccurrenceTruth, Pick, PrimitiveTruth, Table, TruthSpan, VariantRow, evaluate_detections,
    evaluate_picks, table, variant_table,
};
pub use narrated::{Disagreement, NarratedInput, NarratedOccurrence, Unreconciled, align_with_plan, narrated_input, truth_of};
pub use noise::{NoisePoint, demonstrate_default, noise_sweep};
pub use numerosity::NumerosityReduction;
pub use pipeline::{
    Identification, IdentifyConfig, PrimitiveResult, SelectedTrajectory, Variant, identify, identify_batch, identify_variants,
};
pub use ranking::Heuristic;
pub use sweep::SweepConfig;
pub use users::{UserResult, all_evaluations, evaluations, identify_user, identify_users};
pub use znorm::StdConvention;
