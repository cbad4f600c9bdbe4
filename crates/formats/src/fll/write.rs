//! The FLL writer: one function per section.

use crate::prelude::*;

use fractrack_fuzzy::{
    Engine, Expression, InputVariable, OutputVariable, RuleBlock, SNorm, TNorm, Term, TermKind,
    VariableRef,
};

use super::{FORMAT, defuzzifier};
use crate::Format;
use crate::context::unrepresentable;
use crate::error::FormatError;
use crate::terms;
use crate::text::num;
use crate::variable::Shared;

/// The text of a term after `term: ` (name, class, parameters, height when not 1).
pub(crate) fn term_text(t: &Term) -> String {
    let mut s = format!("{} {}", t.name, t.kind.fuzzylite_name());
    if let TermKind::Function { formula } = &t.kind {
        s.push(' ');
        s.push_str(formula.text());
        return s;
    }
    for p in t.kind.parameters() {
        s.push(' ');
        s.push_str(&num(p));
    }
    if t.height != 1.0 && terms::has_height(&t.kind) {
        s.push(' ');
        s.push_str(&num(t.height));
    }
    s
}

fn one_line(s: &str) -> String {
    s.replace(['\n', '\r', '#'], " ")
}

fn tnorm(t: Option<TNorm>) -> &'static str {
    t.map_or("none", |t| t.name())
}

fn snorm(s: Option<SNorm>) -> &'static str {
    s.map_or("none", |s| s.name())
}

/// Writes an engine as FLL. Every field of the model is written, so reading the text back
/// gives an equal engine (numbers are written in their shortest round-trip form).
pub(crate) fn write(e: &Engine) -> Result<String, FormatError> {
    unique_term_names(e, FORMAT)?;
    let mut s = String::new();
    s.push_str(&format!("Engine: {}\n", one_line(&e.name)));
    description(&mut s, &e.description);
    for v in &e.inputs {
        input(&mut s, v);
    }
    for v in &e.outputs {
        output(&mut s, v);
    }
    for b in &e.rule_blocks {
        rule_block(&mut s, b, e);
    }
    Ok(s)
}

fn description(s: &mut String, d: &str) {
    if !d.is_empty() {
        s.push_str(&format!("  description: {}\n", one_line(d)));
    }
}

/// The section's lines up to `lock-range`, then the terms (after `between`).
fn variable(s: &mut String, section: &str, v: Shared<'_>, between: impl FnOnce(&mut String)) {
    s.push_str(&format!("{section}: {}\n", v.name));
    description(s, v.description);
    s.push_str(&format!("  enabled: {}\n", v.enabled));
    s.push_str(&format!("  range: {} {}\n", num(v.min), num(v.max)));
    s.push_str(&format!("  lock-range: {}\n", v.lock_range));
    between(s);
    for t in v.terms {
        s.push_str(&format!("  term: {}\n", term_text(t)));
    }
}

fn input(s: &mut String, v: &InputVariable) {
    variable(s, "InputVariable", v.into(), |_| {});
}

fn output(s: &mut String, v: &OutputVariable) {
    variable(s, "OutputVariable", v.into(), |s| {
        s.push_str(&format!("  aggregation: {}\n", snorm(v.aggregation)));
        s.push_str(&format!(
            "  defuzzifier: {}\n",
            defuzzifier::text(&v.defuzzifier)
        ));
        s.push_str(&format!("  default: {}\n", num(v.default_value)));
        s.push_str(&format!("  lock-previous: {}\n", v.lock_previous));
    });
}

fn rule_block(s: &mut String, b: &RuleBlock, e: &Engine) {
    s.push_str(&format!("RuleBlock: {}\n", one_line(&b.name)));
    description(s, &b.description);
    s.push_str(&format!("  enabled: {}\n", b.enabled));
    s.push_str(&format!("  conjunction: {}\n", tnorm(b.conjunction)));
    s.push_str(&format!("  disjunction: {}\n", snorm(b.disjunction)));
    s.push_str(&format!("  implication: {}\n", tnorm(b.implication)));
    let params = b.activation.fuzzylite_parameters();
    if params.is_empty() {
        s.push_str(&format!(
            "  activation: {}\n",
            b.activation.fuzzylite_name()
        ));
    } else {
        s.push_str(&format!(
            "  activation: {} {}\n",
            b.activation.fuzzylite_name(),
            params
        ));
    }
    for r in &b.rules {
        s.push_str(&format!("  rule: {}\n", r.to_text(&e.inputs, &e.outputs)));
    }
}

/// Whether term `k` of `terms` has the name of an earlier term.
fn shadowed(terms: &[Term], k: usize) -> bool {
    terms
        .get(k)
        .is_some_and(|t| terms[..k].iter().any(|u| u.name == t.name))
}

/// Calls `f` with every (variable, term index) that `e`'s propositions name.
fn propositions(e: &Expression, f: &mut dyn FnMut(VariableRef, usize)) {
    match e {
        Expression::Proposition(p) => {
            if let Some(t) = p.term {
                f(p.variable, t);
            }
        }
        Expression::And(a, b) | Expression::Or(a, b) => {
            propositions(a, f);
            propositions(b, f);
        }
    }
}

/// Rules name terms: a rule that refers to the second of two terms of the same name cannot be
/// written by name (reading it back would refer to the first). Used by FLL and FCL.
pub(crate) fn unique_term_names(e: &Engine, format: Format) -> Result<(), FormatError> {
    let err = |var: &str, k: usize, terms: &[Term]| {
        unrepresentable(
            format,
            format!(
                "a rule refers to term {} of variable `{var}`, which has the same name `{}` as \
                 an earlier term",
                k + 1,
                terms.get(k).map_or("", |t| t.name.as_str())
            ),
        )
    };
    for b in &e.rule_blocks {
        for r in &b.rules {
            let mut bad: Option<FormatError> = None;
            propositions(&r.antecedent, &mut |v, k| {
                let variable = match v {
                    VariableRef::Input(i) => e.inputs.get(i).map(|v| (&v.name, &v.terms)),
                    VariableRef::Output(j) => e.outputs.get(j).map(|v| (&v.name, &v.terms)),
                };
                if let Some((name, terms)) = variable {
                    if bad.is_none() && shadowed(terms, k) {
                        bad = Some(err(name, k, terms));
                    }
                }
            });
            if let Some(bad) = bad {
                return Err(bad);
            }
            for c in &r.consequent {
                if let Some(v) = e.outputs.get(c.output) {
                    if shadowed(&v.terms, c.term) {
                        return Err(err(&v.name, c.term, &v.terms));
                    }
                }
            }
        }
    }
    Ok(())
}
