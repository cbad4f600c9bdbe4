//! Antecedents compiled to code over the table of input memberships.
//!
//! The membership `μ_{i,t}(x_i)` of every term `t` of every input `i` is computed once per
//! evaluation into a table (slot `offsets[i] + t`). A rule's antecedent tree then becomes
//! a [`Program`]: one slot, the T-norm or S-norm of two slots (the common shapes), or
//! postfix code ([`Op`]) over the slots and the rule block's operators. Propositions with
//! hedges, on outputs, or `any` are evaluated from the tree when the code reaches them.

use alloc::vec::Vec;

use crate::model::rule::{Expression, Proposition, VariableRef};

/// How a rule's antecedent is evaluated.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Program {
    /// `slot` of the membership table (a plain proposition)
    One(usize),
    /// conjunction of two plain propositions
    And2(usize, usize),
    /// disjunction of two plain propositions
    Or2(usize, usize),
    /// postfix code `code[start..end]`
    Code(usize, usize),
    /// too deep for the operand stack: walk the tree
    Tree,
}

/// Postfix code of an antecedent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Op {
    /// a plain proposition on an input: the membership table's slot
    Slot(usize),
    /// any other proposition (hedges, outputs, `any`): evaluated from the rule's tree
    Prop(usize),
    And,
    Or,
}

/// Largest operand stack of compiled antecedents.
pub(crate) const MAX_STACK: usize = 32;

pub(crate) fn compile(
    e: &Expression,
    offsets: &[usize],
    props: &mut usize,
    out: &mut Vec<Op>,
    depth: usize,
) -> usize {
    match e {
        Expression::Proposition(p) => {
            let k = *props;
            *props += 1;
            match (p.variable, p.term, p.hedges.is_empty()) {
                (VariableRef::Input(i), Some(t), true) => match offsets.get(i) {
                    Some(&o) => out.push(Op::Slot(o + t)),
                    None => out.push(Op::Prop(k)),
                },
                _ => out.push(Op::Prop(k)),
            }
            depth + 1
        }
        Expression::And(a, b) | Expression::Or(a, b) => {
            let da = compile(a, offsets, props, out, depth);
            let db = compile(b, offsets, props, out, depth + 1);
            out.push(if matches!(e, Expression::And(..)) {
                Op::And
            } else {
                Op::Or
            });
            da.max(db)
        }
    }
}

pub(crate) fn nth_proposition(e: &Expression, n: usize) -> Option<&Proposition> {
    let mut k = 0;
    let mut found = None;
    fn walk<'a>(e: &'a Expression, n: usize, k: &mut usize, found: &mut Option<&'a Proposition>) {
        match e {
            Expression::Proposition(p) => {
                if *k == n {
                    *found = Some(p);
                }
                *k += 1;
            }
            Expression::And(a, b) | Expression::Or(a, b) => {
                walk(a, n, k, found);
                walk(b, n, k, found);
            }
        }
    }
    walk(e, n, &mut k, &mut found);
    found
}

/// The program of every rule of every block, with their code in one contiguous vector.
pub(crate) fn programs(
    blocks: &[crate::model::rule_block::RuleBlock],
    offsets: &[usize],
) -> (Vec<Vec<Program>>, Vec<Op>) {
    let mut code = Vec::new();
    let programs = blocks
        .iter()
        .map(|b| {
            b.rules
                .iter()
                .map(|r| {
                    let start = code.len();
                    let mut props = 0;
                    let depth = compile(&r.antecedent, offsets, &mut props, &mut code, 0);
                    let program = match code.get(start..) {
                        _ if depth > MAX_STACK => Program::Tree,
                        Some(&[Op::Slot(a)]) => Program::One(a),
                        Some(&[Op::Slot(a), Op::Slot(b), Op::And]) => Program::And2(a, b),
                        Some(&[Op::Slot(a), Op::Slot(b), Op::Or]) => Program::Or2(a, b),
                        _ => Program::Code(start, code.len()),
                    };
                    if !matches!(program, Program::Code(..)) {
                        code.truncate(start);
                    }
                    program
                })
                .collect()
        })
        .collect();
    (programs, code)
}
