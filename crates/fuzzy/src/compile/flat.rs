//! Rule blocks flattened: when every rule of a `General` block is a plain proposition or
//! the conjunction or disjunction of two (the shape of a rule table such as the paper's) and
//! no conclusion has hedges, the block compiles to one contiguous list of rules
//! `(slots, weight, conclusions)` and one list of conclusions `(output, term)`, read in order
//! without walking the rule structures. Conclusions about disabled outputs are left out
//! (they never fire), and so are those about outputs whose centroid is mapped from another
//! output's when no proposition reads them ([`crate::compile::alias`]).

use alloc::vec::Vec;

use crate::compile::antecedent::Program;
use crate::model::engine::Engine;
use crate::model::rule_block::{Activation, RuleBlock};

/// How a flat rule combines its one or two membership slots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FlatOp {
    /// `μ[a]`
    One,
    /// `T(μ[a], μ[b])` (the block's conjunction)
    And,
    /// `S(μ[a], μ[b])` (the block's disjunction)
    Or,
}

/// A rule of a flat block.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct FlatRule {
    pub op: FlatOp,
    pub a: usize,
    pub b: usize,
    pub weight: f64,
    /// its conclusions: `conclusions[start..end]`
    pub start: usize,
    pub end: usize,
}

/// A flattened `General` rule block.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FlatBlock {
    pub rules: Vec<FlatRule>,
    /// `(output, term)` of every conclusion, rule after rule
    pub conclusions: Vec<(usize, usize)>,
}

/// The flat form of block `b` (whose rules compiled to `programs`), if it has one, without
/// the conclusions about the outputs `drop` marks.
pub(crate) fn flatten(
    engine: &Engine,
    b: &RuleBlock,
    programs: &[Program],
    drop: &[bool],
) -> Option<FlatBlock> {
    if b.activation != Activation::General {
        return None;
    }
    let mut rules = Vec::with_capacity(b.rules.len());
    let mut conclusions = Vec::new();
    for (r, p) in b.rules.iter().zip(programs) {
        let (op, a, c) = match *p {
            Program::One(a) => (FlatOp::One, a, a),
            Program::And2(a, c) => (FlatOp::And, a, c),
            Program::Or2(a, c) => (FlatOp::Or, a, c),
            _ => return None,
        };
        if r.consequent.iter().any(|c| !c.hedges.is_empty()) {
            return None;
        }
        let start = conclusions.len();
        conclusions.extend(
            r.consequent
                .iter()
                .filter(|c| engine.outputs.get(c.output).is_some_and(|v| v.enabled))
                .filter(|c| drop.get(c.output) != Some(&true))
                .map(|c| (c.output, c.term)),
        );
        rules.push(FlatRule {
            op,
            a,
            b: c,
            weight: r.weight,
            start,
            end: conclusions.len(),
        });
    }
    Some(FlatBlock { rules, conclusions })
}
