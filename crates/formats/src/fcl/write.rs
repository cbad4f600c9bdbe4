//! The FCL writer: one function per block.

use crate::prelude::*;

use fractrack_fuzzy::{
    Activation, Engine, InputVariable, OutputVariable, RuleBlock, Term, TermKind,
};

use super::{FORMAT, defuzzifier, points, snorm_code, tnorm_code};
use crate::context::unrepresentable;
use crate::error::FormatError;
use crate::text::num;
use crate::variable::Shared;

/// The definition after `TERM name := `: the point list where the term has one (see
/// [`points`]), a bare number for a singleton, else fuzzylite's notation.
fn term_text(t: &Term) -> String {
    if let Some(points) = points::of(t) {
        let pts: Vec<String> = points
            .iter()
            .map(|(x, y)| format!("({}, {})", num(*x), num(*y)))
            .collect();
        return pts.join(" ");
    }
    match &t.kind {
        TermKind::Constant { value } => num(*value),
        _ => {
            let full = crate::fll::term_text(t);
            // drop the leading name
            full.split_once(' ')
                .map_or(String::new(), |(_, r)| r.to_string())
        }
    }
}

fn one_line(s: &str) -> String {
    s.replace(['\n', '\r', ';'], " ")
}

/// Writes an engine as FCL (fuzzylite's dialect: the standard's point lists where a term has
/// one, fuzzylite's notation for the others, `ACCU` in `DEFUZZIFY`).
pub(crate) fn write(e: &Engine) -> Result<String, FormatError> {
    crate::fll::unique_term_names(e, FORMAT)?;
    let mut s = String::new();
    s.push_str(&format!("FUNCTION_BLOCK {}\n\n", one_line(&e.name)));
    s.push_str("VAR_INPUT\n");
    for v in &e.inputs {
        s.push_str(&format!("  {}: REAL;\n", v.name));
    }
    s.push_str("END_VAR\n\nVAR_OUTPUT\n");
    for v in &e.outputs {
        s.push_str(&format!("  {}: REAL;\n", v.name));
    }
    s.push_str("END_VAR\n\n");
    for v in &e.inputs {
        fuzzify(&mut s, v);
    }
    for v in &e.outputs {
        defuzzify(&mut s, v);
    }
    for b in &e.rule_blocks {
        rule_block(&mut s, b, e)?;
    }
    s.push_str("END_FUNCTION_BLOCK\n");
    Ok(s)
}

/// The block's first line and the statements inputs and outputs share: `ENABLED`, `RANGE`,
/// the terms.
fn variable(s: &mut String, block: &str, v: Shared<'_>) {
    s.push_str(&format!("{block} {}\n", v.name));
    if !v.enabled {
        s.push_str("  ENABLED : FALSE;\n");
    }
    s.push_str(&format!("  RANGE := ({} .. {});\n", num(v.min), num(v.max)));
    for t in v.terms {
        s.push_str(&format!("  TERM {} := {};\n", t.name, term_text(t)));
    }
}

fn fuzzify(s: &mut String, v: &InputVariable) {
    variable(s, "FUZZIFY", v.into());
    if v.lock_range {
        s.push_str("  LOCK : RANGE;\n");
    }
    s.push_str("END_FUZZIFY\n\n");
}

fn defuzzify(s: &mut String, v: &OutputVariable) {
    variable(s, "DEFUZZIFY", v.into());
    s.push_str(&format!(
        "  METHOD : {};\n",
        defuzzifier::text(&v.defuzzifier)
    ));
    s.push_str(&format!(
        "  ACCU : {};\n",
        v.aggregation.map_or("NONE", snorm_code)
    ));
    s.push_str(&format!("  DEFAULT := {};\n", num(v.default_value)));
    match (v.lock_previous, v.lock_range) {
        (true, true) => s.push_str("  LOCK : PREVIOUS | RANGE;\n"),
        (true, false) => s.push_str("  LOCK : PREVIOUS;\n"),
        (false, true) => s.push_str("  LOCK : RANGE;\n"),
        (false, false) => {}
    }
    s.push_str("END_DEFUZZIFY\n\n");
}

fn rule_block(s: &mut String, b: &RuleBlock, e: &Engine) -> Result<(), FormatError> {
    if b.activation != Activation::General {
        return Err(unrepresentable(
            FORMAT,
            format!(
                "rule block `{}` uses activation {} (FCL knows only the general one)",
                b.name,
                b.activation.fuzzylite_name()
            ),
        ));
    }
    s.push_str(&format!("RULEBLOCK {}\n", one_line(&b.name)));
    if !b.enabled {
        s.push_str("  ENABLED : FALSE;\n");
    }
    s.push_str(&format!(
        "  AND : {};\n",
        b.conjunction.map_or("NONE", tnorm_code)
    ));
    s.push_str(&format!(
        "  OR : {};\n",
        b.disjunction.map_or("NONE", snorm_code)
    ));
    s.push_str(&format!(
        "  ACT : {};\n",
        b.implication.map_or("NONE", tnorm_code)
    ));
    for (k, r) in b.rules.iter().enumerate() {
        s.push_str(&format!(
            "  RULE {} : {};\n",
            k + 1,
            r.to_text(&e.inputs, &e.outputs)
        ));
    }
    s.push_str("END_RULEBLOCK\n\n");
    Ok(())
}
