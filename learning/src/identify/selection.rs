//! Step D, global motif selection: one candidate per primitive so that no two selected
//! occurrences of different primitives overlap on a demonstration's time line, maximising the
//! summed net utility. Where the occurrences' plan steps are known (from the narration's order),
//! the chosen occurrences must also keep that order: an occurrence of a later step may not
//! start before one of an earlier step ends, even where the two do not overlap (the seed's
//! assumption that the user "executes only one action at a time", read with the narration's
//! order; the wide enclosing sections of concurrent narration otherwise let a motif be found on
//! the wrong side of its neighbour).
//!
//! The objective is lexicographic: first the number of primitives that get a motif (a primitive
//! is left without one only if every choice for it conflicts), then the summed utility; among
//! equal optima the lexicographically first choice in rank order wins, so every method returns
//! the same answer. Conflicts between candidates are precomputed as bit rows (a sweep over each
//! demonstration's time line). Exhaustive enumeration (the seed's search over all permutations)
//! runs when the product space is small; otherwise a depth-first branch and bound that branches
//! on the open primitive with the fewest compatible candidates and whose bound adds, for each
//! open primitive, its best candidate still compatible with the partial choice. A node budget
//! caps it; the outcome says whether the optimum was proven. Before it searches, the branch and
//! bound drops dominated candidates: one whose conflicts include all the conflicts of a candidate
//! of the same primitive ranked before it (so never worse, never later in the tie-break) can be
//! swapped for that one in any solution, so dropping it keeps the optimum and its tie-break exact
//! while the search shrinks by orders of magnitude where candidates nest. Memory: one bit per
//! pair of candidates (`IdentifyConfig::max_candidates` bounds it).

use serde::{Deserialize, Serialize};

/// An occurrence on a demonstration's time line.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimeInterval {
    /// The demonstration.
    pub demo: usize,
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
    /// Its occurrence's position in the demonstration's plan, if known.
    #[serde(default)]
    pub step: Option<usize>,
}

impl TimeInterval {
    /// True when both lie in the same demonstration and overlap by more than a point.
    pub fn overlaps(&self, other: &TimeInterval) -> bool {
        self.demo == other.demo && self.start < other.end && other.start < self.end
    }

    /// True when the two cannot both be chosen: they overlap, or their plan steps are known and
    /// the later step's interval starts before the earlier step's ends.
    pub fn conflicts(&self, other: &TimeInterval) -> bool {
        if self.demo != other.demo {
            return false;
        }
        match (self.step, other.step) {
            (Some(a), Some(b)) if a < b => self.end > other.start,
            (Some(a), Some(b)) if b < a => other.end > self.start,
            _ => self.overlaps(other),
        }
    }
}

/// One candidate motif of one primitive, as step D sees it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SelectionCandidate {
    /// Net utility.
    pub utility: f64,
    /// Its occurrences on the demonstrations' time lines.
    pub intervals: Vec<TimeInterval>,
}

/// How a selection was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SelectionMethod {
    /// Without step D: each primitive's best candidate.
    Independent,
    /// Every combination enumerated.
    Exhaustive,
    /// Depth-first branch and bound.
    BranchAndBound,
}

/// Limits of the global search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SelectionConfig {
    /// Exhaustive search when the product of (candidates + 1) is at most this.
    pub exhaustive_limit: u64,
    /// Node budget of the branch and bound.
    pub node_budget: u64,
}

impl Default for SelectionConfig {
    fn default() -> Self {
        SelectionConfig { exhaustive_limit: 200_000, node_budget: 2_000_000 }
    }
}

/// The chosen candidate of every primitive.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SelectionOutcome {
    /// Index of the chosen candidate per primitive (`None`: no compatible candidate).
    pub choice: Vec<Option<usize>>,
    /// Summed net utility of the choice.
    pub total_utility: f64,
    /// Primitives with a motif.
    pub assigned: usize,
    /// The method that ran.
    pub method: SelectionMethod,
    /// True when the choice is proven optimal (always for exhaustive; for branch and bound when
    /// it finished within its budget; never claimed for the independent choice).
    pub proven_optimal: bool,
    /// Search nodes visited.
    pub nodes: u64,
}

#[cfg(test)]
fn conflict(a: &SelectionCandidate, b: &SelectionCandidate) -> bool {
    a.intervals.iter().any(|x| b.intervals.iter().any(|y| x.conflicts(y)))
}

/// Candidate order per primitive: utility descending, then index (the rank order).
fn order(c: &[SelectionCandidate]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..c.len()).collect();
    idx.sort_by(|&a, &b| c[b].utility.total_cmp(&c[a].utility).then(a.cmp(&b)));
    idx
}

/// (assigned, utility) is better than the incumbent.
fn better(assigned: usize, utility: f64, best: &Option<(usize, f64)>) -> bool {
    match best {
        None => true,
        Some((a, u)) => assigned > *a || (assigned == *a && utility > *u),
    }
}

/// Each primitive's best candidate, ignoring overlaps (variant ABC).
pub fn select_independent(candidates: &[Vec<SelectionCandidate>]) -> SelectionOutcome {
    let choice: Vec<Option<usize>> = candidates.iter().map(|c| order(c).first().copied()).collect();
    let total_utility = choice.iter().zip(candidates).filter_map(|(ch, c)| ch.map(|i| c[i].utility)).sum();
    let assigned = choice.iter().filter(|c| c.is_some()).count();
    SelectionOutcome { choice, total_utility, assigned, method: SelectionMethod::Independent, proven_optimal: false, nodes: 0 }
}

/// Candidates renumbered globally in rank order, with a conflict bit matrix between candidates
/// of different primitives (built by a sweep over each demonstration's time line).
struct Prepared {
    /// `order[p][r]` = original index of primitive p's rank-r candidate.
    order: Vec<Vec<usize>>,
    /// First global index of each primitive, and the total at the end.
    offset: Vec<usize>,
    /// Utility by global index.
    utility: Vec<f64>,
    /// Words per bit row.
    words: usize,
    /// Row g: candidates conflicting with global candidate g.
    conflict: Vec<u64>,
}

impl Prepared {
    fn new(candidates: &[Vec<SelectionCandidate>]) -> Self {
        let order: Vec<Vec<usize>> = candidates.iter().map(|c| order(c)).collect();
        // Each primitive's range starts on a word boundary; padding slots stay blocked.
        let mut offset = vec![0];
        for o in &order {
            offset.push(offset[offset.len() - 1] + o.len().div_ceil(64) * 64);
        }
        let total = offset[offset.len() - 1];
        let words = (total / 64).max(1);
        let mut utility = vec![0.0; total];
        // Every interval with its primitive and global index, grouped by demonstration.
        let mut events: Vec<(TimeInterval, usize, usize)> = Vec::new();
        for (p, o) in order.iter().enumerate() {
            for (r, &i) in o.iter().enumerate() {
                let g = offset[p] + r;
                utility[g] = candidates[p][i].utility;
                for iv in &candidates[p][i].intervals {
                    events.push((*iv, p, g));
                }
            }
        }
        events.sort_by(|a, b| a.0.demo.cmp(&b.0.demo).then(a.0.start.total_cmp(&b.0.start)));
        let mut conflict = vec![0u64; total.max(1) * words];
        let mut set = |g: usize, h: usize| {
            conflict[g * words + h / 64] |= 1 << (h % 64);
            conflict[h * words + g / 64] |= 1 << (g % 64);
        };
        let mut lo = 0;
        while lo < events.len() {
            let demo = events[lo].0.demo;
            let hi = lo + events[lo..].iter().take_while(|e| e.0.demo == demo).count();
            // Every pair of one demonstration (the order rule reaches beyond overlaps).
            for a in lo..hi {
                for b in a + 1..hi {
                    let ((x, p, g), (y, q, h)) = (&events[a], &events[b]);
                    if p != q && x.conflicts(y) {
                        set(*g, *h);
                    }
                }
            }
            lo = hi;
        }
        Prepared { order, offset, utility, words, conflict }
    }

    fn primitives(&self) -> usize {
        self.order.len()
    }

    /// Blocks, in `blocked`, every candidate dominated by one of its own primitive ranked before
    /// it: whose conflict row is a superset of the earlier one's.
    fn block_dominated(&self, blocked: &mut [u64]) {
        let w = self.words;
        for (p, o) in self.order.iter().enumerate() {
            let lo = self.offset[p];
            for r2 in 1..o.len() {
                let g2 = lo + r2;
                let row2 = &self.conflict[g2 * w..(g2 + 1) * w];
                let dominated = (0..r2).any(|r1| {
                    let g1 = lo + r1;
                    !is_blocked(blocked, g1) && self.conflict[g1 * w..(g1 + 1) * w].iter().zip(row2).all(|(a, b)| a & !b == 0)
                });
                if dominated {
                    blocked[g2 / 64] |= 1 << (g2 % 64);
                }
            }
        }
    }

    /// The initial blocked row: only the padding slots.
    fn padding(&self) -> Vec<u64> {
        let mut b = vec![0u64; self.words];
        for (p, o) in self.order.iter().enumerate() {
            for g in self.offset[p] + o.len()..self.offset[p + 1] {
                b[g / 64] |= 1 << (g % 64);
            }
        }
        b
    }
}

fn is_blocked(blocked: &[u64], g: usize) -> bool {
    blocked[g / 64] >> (g % 64) & 1 == 1
}

struct Search<'a> {
    prep: &'a Prepared,
    /// Decided primitives: `Some(Some(rank))`, `Some(None)` (left without a motif), or `None`.
    decided: Vec<Option<Option<usize>>>,
    best: Option<(usize, f64)>,
    best_choice: Vec<Option<usize>>,
    nodes: u64,
    budget: u64,
    bound: bool,
    exhausted: bool,
}

impl Search<'_> {
    /// The first (best) candidate of `p` not blocked, and how many are free.
    fn free(&self, blocked: &[u64], p: usize) -> (Option<usize>, usize) {
        let (lo, hi) = (self.prep.offset[p] / 64, self.prep.offset[p + 1] / 64);
        let mut first = None;
        let mut count = 0;
        for (k, b) in blocked[lo..hi].iter().enumerate() {
            let free = !b;
            if free != 0 {
                count += free.count_ones() as usize;
                if first.is_none() {
                    first = Some(64 * k + free.trailing_zeros() as usize);
                }
            }
        }
        (first, count)
    }

    fn choice(&self) -> Vec<Option<usize>> {
        self.decided.iter().enumerate().map(|(p, d)| d.flatten().map(|r| self.prep.order[p][r])).collect()
    }

    /// Better value, or equal value and a lexicographically smaller choice in rank order
    /// (a canonical tie-break, so every search order returns the same optimum).
    fn improves(&self, assigned: usize, utility: f64) -> bool {
        match self.best {
            None => true,
            Some((a, u)) if assigned != a || utility != u => better(assigned, utility, &self.best),
            Some(_) => {
                let key = |c: &[Option<usize>], prep: &Prepared| -> Vec<usize> {
                    c.iter()
                        .enumerate()
                        .map(|(p, x)| x.map_or(usize::MAX, |i| prep.order[p].iter().position(|&j| j == i).unwrap_or(usize::MAX)))
                        .collect()
                };
                key(&self.choice(), self.prep) < key(&self.best_choice, self.prep)
            }
        }
    }

    fn dfs(&mut self, blocked: &[u64], assigned: usize, utility: f64) {
        self.nodes += 1;
        if self.nodes > self.budget {
            self.exhausted = true;
            return;
        }
        // Fail first: the undecided primitive with the fewest free candidates.
        let mut next: Option<(usize, usize)> = None;
        let (mut ua, mut uu) = (assigned, utility);
        for p in 0..self.prep.primitives() {
            if self.decided[p].is_some() {
                continue;
            }
            let (first, count) = self.free(blocked, p);
            if let Some(r) = first {
                ua += 1;
                uu += self.prep.utility[self.prep.offset[p] + r];
            }
            if next.is_none_or(|(_, c)| count < c) {
                next = Some((p, count));
            }
        }
        let Some((p, _)) = next else {
            if self.improves(assigned, utility) {
                self.best = Some((assigned, utility));
                self.best_choice = self.choice();
            }
            return;
        };
        if self.bound
            && let Some((ba, bu)) = self.best
            && (ua < ba || (ua == ba && uu < bu))
        {
            return;
        }
        let (lo, hi) = (self.prep.offset[p], self.prep.offset[p + 1]);
        let w = self.prep.words;
        let mut child = vec![0u64; w];
        for g in lo..hi {
            if is_blocked(blocked, g) {
                continue;
            }
            for (c, (b, row)) in child.iter_mut().zip(blocked.iter().zip(&self.prep.conflict[g * w..(g + 1) * w])) {
                *c = b | row;
            }
            self.decided[p] = Some(Some(g - lo));
            self.dfs(&child, assigned + 1, utility + self.prep.utility[g]);
            self.decided[p] = None;
            if self.exhausted {
                return;
            }
        }
        self.decided[p] = Some(None);
        self.dfs(blocked, assigned, utility);
        self.decided[p] = None;
    }
}

fn run_search(candidates: &[Vec<SelectionCandidate>], bound: bool, budget: u64) -> SelectionOutcome {
    let prep = Prepared::new(candidates);
    let mut s = Search {
        prep: &prep,
        decided: vec![None; candidates.len()],
        best: None,
        best_choice: vec![None; candidates.len()],
        nodes: 0,
        budget,
        bound,
        exhausted: false,
    };
    let mut blocked = prep.padding();
    if bound {
        prep.block_dominated(&mut blocked);
    }
    s.dfs(&blocked, 0, 0.0);
    let choice = s.best_choice;
    // The total in primitive order, independent of the search order.
    let total_utility = choice.iter().zip(candidates).filter_map(|(ch, c)| ch.map(|i| c[i].utility)).sum();
    let assigned = choice.iter().filter(|c| c.is_some()).count();
    SelectionOutcome {
        choice,
        total_utility,
        assigned,
        method: if bound { SelectionMethod::BranchAndBound } else { SelectionMethod::Exhaustive },
        proven_optimal: !s.exhausted,
        nodes: s.nodes,
    }
}

/// Enumerates every combination (no bound): exact, for small product spaces.
pub fn select_exhaustive(candidates: &[Vec<SelectionCandidate>]) -> SelectionOutcome {
    run_search(candidates, false, u64::MAX)
}

/// Depth-first branch and bound with a node budget.
pub fn select_branch_and_bound(candidates: &[Vec<SelectionCandidate>], node_budget: u64) -> SelectionOutcome {
    run_search(candidates, true, node_budget)
}

/// Number of combinations of the product space (saturating).
pub fn product_space(candidates: &[Vec<SelectionCandidate>]) -> u64 {
    candidates.iter().fold(1u64, |acc, c| acc.saturating_mul(c.len() as u64 + 1))
}

/// Exhaustive search when the product space is within the limit, branch and bound otherwise.
pub fn select_global(candidates: &[Vec<SelectionCandidate>], config: &SelectionConfig) -> SelectionOutcome {
    if product_space(candidates) <= config.exhaustive_limit {
        select_exhaustive(candidates)
    } else {
        select_branch_and_bound(candidates, config.node_budget)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_instance(rng: &mut ChaCha8Rng, integer: bool) -> Vec<Vec<SelectionCandidate>> {
        let primitives = rng.random_range(1..5);
        (0..primitives)
            .map(|_| {
                let k = rng.random_range(0..6);
                (0..k)
                    .map(|_| {
                        let n = rng.random_range(1..4);
                        let intervals = (0..n)
                            .map(|_| {
                                let start = rng.random_range(0.0..10.0);
                                TimeInterval {
                                    demo: rng.random_range(0..2),
                                    start,
                                    end: start + rng.random_range(0.2..3.0),
                                    step: rng.random_range(0usize..3).checked_sub(1),
                                }
                            })
                            .collect();
                        let utility = if integer { rng.random_range(1..5) as f64 } else { rng.random_range(0.1..5.0) };
                        SelectionCandidate { utility, intervals }
                    })
                    .collect()
            })
            .collect()
    }

    fn feasible(c: &[Vec<SelectionCandidate>], choice: &[Option<usize>]) -> bool {
        for p in 0..c.len() {
            for q in p + 1..c.len() {
                if let (Some(i), Some(j)) = (choice[p], choice[q])
                    && conflict(&c[p][i], &c[q][j])
                {
                    return false;
                }
            }
        }
        true
    }

    #[test]
    fn exhaustive_and_branch_and_bound_agree_on_random_instances() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for case in 0..600 {
            let c = random_instance(&mut rng, case % 2 == 0);
            let e = select_exhaustive(&c);
            let b = select_branch_and_bound(&c, u64::MAX);
            assert!(feasible(&c, &e.choice));
            assert_eq!(e.choice, b.choice, "case {case}");
            assert_eq!((e.assigned, e.total_utility), (b.assigned, b.total_utility));
            assert!(b.proven_optimal && e.proven_optimal);
            assert!(b.nodes <= e.nodes);
            // Brute force over the full product space, independent of the search code.
            let mut best: Option<(usize, f64)> = None;
            let mut idx = vec![0usize; c.len()];
            loop {
                let choice: Vec<Option<usize>> = idx.iter().zip(&c).map(|(&k, cs)| if k < cs.len() { Some(k) } else { None }).collect();
                if feasible(&c, &choice) {
                    let a = choice.iter().filter(|x| x.is_some()).count();
                    let u: f64 = choice.iter().zip(&c).filter_map(|(ch, cs)| ch.map(|i| cs[i].utility)).sum();
                    if better(a, u, &best) {
                        best = Some((a, u));
                    }
                }
                let mut p = 0;
                while p < c.len() {
                    idx[p] += 1;
                    if idx[p] <= c[p].len() {
                        break;
                    }
                    idx[p] = 0;
                    p += 1;
                }
                if p == c.len() {
                    break;
                }
            }
            let (a, u) = best.unwrap_or((0, 0.0));
            assert_eq!(e.assigned, a);
            assert!((e.total_utility - u).abs() < 1e-9, "case {case}");
        }
    }

    #[test]
    fn budget_exhaustion_is_reported() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let c: Vec<Vec<SelectionCandidate>> = (0..6).map(|_| random_instance(&mut rng, false).concat()).collect();
        let b = select_branch_and_bound(&c, 5);
        assert!(!b.proven_optimal);
        assert_eq!(b.method, SelectionMethod::BranchAndBound);
        let g = select_global(&c, &SelectionConfig { exhaustive_limit: 0, node_budget: u64::MAX });
        assert!(g.proven_optimal && g.method == SelectionMethod::BranchAndBound);
        assert!(feasible(&c, &g.choice));
    }

    #[test]
    fn overlap_is_per_demo_and_strict() {
        let a = TimeInterval { demo: 0, start: 1.0, end: 2.0, step: None };
        assert!(a.overlaps(&TimeInterval { demo: 0, start: 1.5, end: 3.0, step: None }));
        assert!(!a.overlaps(&TimeInterval { demo: 1, start: 1.5, end: 3.0, step: None }));
        assert!(!a.overlaps(&TimeInterval { demo: 0, start: 2.0, end: 3.0, step: None }));
        // With plan steps, order counts: step 4 before step 2 conflicts though apart.
        let early = TimeInterval { demo: 0, start: 5.0, end: 6.0, step: Some(2) };
        let late = TimeInterval { demo: 0, start: 1.0, end: 2.0, step: Some(4) };
        assert!(early.conflicts(&late) && late.conflicts(&early) && !early.overlaps(&late));
        assert!(!TimeInterval { step: Some(4), start: 6.5, end: 7.0, ..late }.conflicts(&early));
    }
}
