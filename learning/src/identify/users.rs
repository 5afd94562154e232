//! Identification over a dataset: each user's recordings identified independently (seed 001
//! ran the algorithm for each user), in parallel, each scored against the recordings' ground
//! truth beside the narration-only baseline (and GrammarViz alone when asked for).

use super::evaluate::evaluate;
use super::{
    Evaluation, Identification, IdentifyConfig, IdentifyError, Method, NarratedOccurrence, PrimitiveTruth, Unreconciled, Variant,
    evaluate_detections, evaluate_picks, grammarviz_alone, identify_variants, narrated_input, narration_only, truth_of,
};
use rayon::prelude::*;
use slhap_sim::demonstration::{Demonstration, UserRecordings};

/// One user's identification input, result and score.
pub struct UserResult {
    /// The user.
    pub user: String,
    /// The ground truth of the input's occurrences.
    pub truth: Vec<PrimitiveTruth>,
    /// One identification per variant run.
    pub results: Vec<(Identification, Evaluation)>,
    /// The plans demonstrated, as primitive abbreviations (PUT, H, ...).
    pub plans: Vec<Vec<String>>,
    /// Per primitive (as in the identification), what each occurrence's narration said and
    /// where it is.
    pub narrated: Vec<Vec<NarratedOccurrence>>,
    /// Narrations the plan does not confirm, left out.
    pub unreconciled: Vec<Unreconciled>,
    /// The baselines' evaluations: narration-only, then GrammarViz alone when asked for.
    pub baselines: Vec<Evaluation>,
}

/// Runs `variants` of the identification on one user's recordings and scores them beside the
/// narration-only baseline; with `grammarviz` also the GrammarViz-alone row (steps A–B over
/// whole recordings, which takes longer).
pub fn identify_user(
    u: &UserRecordings,
    config: &IdentifyConfig,
    variants: &[Variant],
    grammarviz: bool,
) -> Result<UserResult, IdentifyError> {
    let problem = |problem: String| IdentifyError::User { user: u.user.clone(), problem };
    let first = u.demos.first().ok_or_else(|| problem("no recordings".into()))?;
    let label = u.labels.first().map(String::as_str).unwrap_or("recording");
    let objects = first.attached_scene(label).map_err(|e| problem(format!("{label}: the attached scene: {e}")))?.names_and_kinds();
    let refs: Vec<&Demonstration> = u.demos.iter().collect();
    let input = narrated_input(&refs, &u.labels, &objects)?;
    let truth = truth_of(&input, &refs)?;
    let in_user = |e: IdentifyError| problem(e.to_string());
    let ids = identify_variants(&input.problems, config, variants).map_err(in_user)?;
    let results = ids
        .into_iter()
        .map(|id| {
            let ev = evaluate(&id, &truth).map_err(in_user)?;
            Ok((id, ev))
        })
        .collect::<Result<Vec<_>, IdentifyError>>()?;
    let mut baselines = vec![evaluate_picks(Method::NarrationOnly, &narration_only(&input), &truth).map_err(in_user)?];
    if grammarviz {
        let found = grammarviz_alone(&refs, &input, config).map_err(in_user)?;
        let names: Vec<String> = found.iter().map(|f| f.primitive.clone()).collect();
        let chosen: Vec<_> = found.iter().flat_map(|f| f.chosen.iter().cloned()).collect();
        let all: Vec<_> = found.into_iter().flat_map(|f| f.all).collect();
        baselines.push(evaluate_detections(&names, &chosen, &all, &truth).map_err(in_user)?);
    }
    let plans = u.demos.iter().map(|d| d.meta.steps.iter().map(|c| c.primitive.abbrev().to_string()).collect()).collect();
    Ok(UserResult { user: u.user.clone(), truth, results, plans, narrated: input.narrated, unreconciled: input.unreconciled, baselines })
}

/// [`identify_user`] for every user, in parallel.
pub fn identify_users(
    users: &[UserRecordings],
    config: &IdentifyConfig,
    variants: &[Variant],
    grammarviz: bool,
) -> Result<Vec<UserResult>, IdentifyError> {
    users.par_iter().map(|u| identify_user(u, config, variants, grammarviz)).collect()
}

/// The evaluations of variant slot `k` across users.
pub fn evaluations(results: &[UserResult], k: usize) -> Vec<Evaluation> {
    results.iter().filter_map(|r| r.results.get(k).map(|(_, e)| e.clone())).collect()
}

/// Every evaluation of every user: the variants and the baselines (for Table II).
pub fn all_evaluations(results: &[UserResult]) -> Vec<Evaluation> {
    results.iter().flat_map(|r| r.results.iter().map(|(_, e)| e.clone()).chain(r.baselines.iter().cloned())).collect()
}
