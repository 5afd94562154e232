//! The relevance recommender's results, as printed.

use slhap_execute::experiments::QuickWinner;
use slhap_learning::relevance::KnowledgeBase;
use std::fmt::Write as _;

/// The 1-based number of a template in knowledge-base order (the report's T1, T2, ...).
pub fn template_number(kb: &KnowledgeBase, name: &str) -> usize {
    kb.templates.iter().position(|t| t.name == name).map_or(0, |i| i + 1)
}

/// Prints the pipeline's winners table.
pub fn quick_winners_text(w: &[QuickWinner], n: usize) -> anyhow::Result<String> {
    let mut out = String::new();
    let kb_names = &KnowledgeBase::move_default()?;
    writeln!(out, "  {:<14} {:<32} {:<38} conditional entropy", "experiment", "expected", "entropy")?;
    for q in w {
        let mark = |t: &str| if t == q.expected { "ok" } else { "--" };
        writeln!(
            out,
            "  {:<14} {:<32} {} T{:<3}{:<31} {} T{:<3}{}",
            q.experiment,
            q.expected,
            mark(&q.entropy),
            template_number(kb_names, &q.entropy),
            q.entropy,
            mark(&q.conditional),
            template_number(kb_names, &q.conditional),
            q.conditional
        )?;
    }
    let hits = w.iter().filter(|q| q.entropy == q.expected).count();
    let chits = w.iter().filter(|q| q.conditional == q.expected).count();
    writeln!(out, "  {n} demonstrations each: entropy picks the expected template in {hits} of 4, conditional entropy in {chits} of 4")?;
    Ok(out)
}
