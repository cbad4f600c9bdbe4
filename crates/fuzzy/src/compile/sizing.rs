//! Buffer sizing: how much the exact integrator of each output can need at once, bounded
//! from the rules at build time so that evaluation never allocates.

use crate::defuzz::quadrature::ROOT_SAMPLES;
use crate::model::engine::Engine;
use crate::norm::{SNorm, TNorm};

pub(crate) use crate::defuzz::scratch::MAX_SCRATCH;

/// What the exact integrator needs to hold at once for one output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct ExactNeed {
    /// activations after merging (`merged`, `lines`)
    pub acts: usize,
    /// breakpoints of the activated terms, plus the range's ends (`points`)
    pub points: usize,
    /// cuts of one piece (`cuts`)
    pub cuts: usize,
}

/// The buffers the exact integrator needs for output `j` (`None` if it is not integrated
/// exactly), computed from the rules with saturating arithmetic.
///
/// With `Maximum` aggregation the activations of one term with one implication merge into
/// one (`max(I(t, w1), I(t, w2)) = I(t, max(w1, w2))`), so at most one activation per
/// distinct (term, implication) pair of the rules concluding about `j` remains, however many
/// rules there are; with other aggregations every conclusion counts. With `m` activations a
/// piece has at most `m` lines, hence `2 + (2m)(2m − 1)/2` pairwise crossings of the `2m`
/// candidate lines, and with curved terms at most `ROOT_SAMPLES` roots of each of the `m`
/// clip differences and (Maximum) `m(m − 1)/2` pair differences.
pub(crate) fn exact_need(engine: &Engine, j: usize) -> Option<ExactNeed> {
    let v = engine.outputs.get(j)?;
    if !v.defuzzifier.is_exact() {
        return None;
    }
    let agg = v.aggregation.unwrap_or(SNorm::Maximum);
    let imp_index = |t: Option<TNorm>| {
        t.and_then(|t| TNorm::ALL.iter().position(|&u| u == t))
            .map_or(0, |k| k + 1)
    };
    let kinds = TNorm::ALL.len() + 1;
    let mut seen = alloc::vec![false; v.terms.len().saturating_mul(kinds)];
    let (mut acts, mut points) = (0usize, 2usize);
    for b in &engine.rule_blocks {
        for r in &b.rules {
            for c in r.consequent.iter().filter(|c| c.output == j) {
                if agg == SNorm::Maximum {
                    let slot = c
                        .term
                        .saturating_mul(kinds)
                        .saturating_add(imp_index(b.implication));
                    match seen.get_mut(slot) {
                        Some(s) if !*s => *s = true,
                        Some(_) => continue,
                        None => {}
                    }
                }
                acts = acts.saturating_add(1);
                let bp = v.terms.get(c.term).map_or(0, |t| t.kind.breakpoint_count());
                points = points.saturating_add(bp);
            }
        }
    }
    let curved = !v.terms.iter().all(|t| t.kind.is_piecewise_linear());
    let pairs = |n: usize| n.saturating_mul(n.saturating_sub(1)) / 2;
    let mut cuts = pairs(acts.saturating_mul(2));
    if curved {
        let diffs = if agg == SNorm::Maximum {
            acts.saturating_add(pairs(acts))
        } else {
            acts
        };
        cuts = cuts.max(ROOT_SAMPLES.saturating_mul(diffs));
    }
    Some(ExactNeed {
        acts,
        points,
        cuts: cuts.saturating_add(2),
    })
}
