//! Validation: every reference, parameter and operator of an [`Engine`] is checked once,
//! before compiling; the error names the culprit (variable, term, block, rule, value).

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use crate::compile::sizing::{MAX_SCRATCH, exact_need};
use crate::error::FuzzyError;
use crate::model::defuzzifier::{Integration, MAX_RESOLUTION};
use crate::model::engine::Engine;
use crate::model::rule::{MAX_ANTECEDENT_DEPTH, Rule, VariableRef};
use crate::model::rule_block::{Activation, RuleBlock};
use crate::model::variable::OutputVariable;
use crate::norm::Hedge;
use crate::term::{Term, TermKind};

impl Engine {
    /// Checks that no two variables (inputs and outputs together) share a name. Readers call
    /// it before resolving rules by name, so that a duplicated variable is reported as such
    /// rather than as a rule naming an unknown one; [`Engine::validate`] calls it too.
    pub fn validate_names(&self) -> Result<(), FuzzyError> {
        let mut seen = alloc::collections::BTreeSet::new();
        for name in self
            .inputs
            .iter()
            .map(|v| &v.name)
            .chain(self.outputs.iter().map(|v| &v.name))
        {
            if !seen.insert(name.as_str()) {
                return Err(FuzzyError::DuplicateVariable { name: name.clone() });
            }
        }
        Ok(())
    }

    /// Checks every reference, parameter and operator; the error names the culprit.
    pub fn validate(&self) -> Result<(), FuzzyError> {
        self.validate_names()?;
        let n_in = self.inputs.len();
        // (duplicate names were refused by `validate_names` above)
        let check_variable = |what: &str, name: &str, (min, max), terms: &[Term]| {
            check_name(what.to_string(), name)?;
            check_range(name, min, max)?;
            check_terms(name, terms, n_in)
        };
        for v in &self.inputs {
            check_variable("input variable", &v.name, (v.min, v.max), &v.terms)?;
        }
        for v in &self.outputs {
            check_variable("output variable", &v.name, (v.min, v.max), &v.terms)?;
            check_defuzzifier(v)?;
        }
        if !(self.firing_threshold >= 0.0 && self.firing_threshold < 1.0) {
            return Err(FuzzyError::InvalidActivation {
                block: String::new(),
                parameter: "firing_threshold",
                value: self.firing_threshold,
            });
        }
        let out_names: Vec<&str> = self.outputs.iter().map(|o| o.name.as_str()).collect();
        let in_names: Vec<&str> = self.inputs.iter().map(|o| o.name.as_str()).collect();
        for v in self
            .inputs
            .iter()
            .map(|v| &v.terms)
            .chain(self.outputs.iter().map(|v| &v.terms))
        {
            for t in v {
                if let TermKind::Function { formula } = &t.kind {
                    formula.clone().bind(&in_names, &out_names)?;
                }
            }
        }
        for b in &self.rule_blocks {
            let act_err = |parameter, value| FuzzyError::InvalidActivation {
                block: b.name.clone(),
                parameter,
                value,
            };
            match b.activation {
                Activation::First { threshold, .. } | Activation::Last { threshold, .. }
                    if threshold.is_nan() =>
                {
                    return Err(act_err("threshold", threshold));
                }
                Activation::Threshold { value, .. } if value.is_nan() => {
                    return Err(act_err("value", value));
                }
                _ => {}
            }
            for (k, r) in b.rules.iter().enumerate() {
                self.validate_rule(b, k, r)?;
            }
        }
        for (j, v) in self.outputs.iter().enumerate() {
            let Some(need) = exact_need(self, j) else {
                continue;
            };
            let limit = MAX_SCRATCH;
            if need.cuts > limit || need.points > limit {
                return Err(FuzzyError::InvalidOutput {
                    variable: v.name.clone(),
                    message: format!(
                        "the exact {} of {} activations (aggregation {}) needs buffers of {} \
                         values, more than the {limit} supported; use Maximum aggregation \
                         (activations of one term then merge) or a sampled integration \
                         (Integration::Midpoint or Endpoints)",
                        v.defuzzifier.fuzzylite_name(),
                        need.acts,
                        v.aggregation.map_or("none", |a| a.name()),
                        need.cuts.max(need.points),
                    ),
                });
            }
        }
        Ok(())
    }

    fn validate_rule(&self, b: &RuleBlock, k: usize, r: &Rule) -> Result<(), FuzzyError> {
        // first, so that the recursive checks below walk a bounded tree
        let depth = r.antecedent.depth();
        if depth > MAX_ANTECEDENT_DEPTH {
            return Err(FuzzyError::RuleSyntax {
                block: b.name.clone(),
                rule: format!("rule {}", k + 1),
                message: format!(
                    "the antecedent is {depth} operators deep, more than the {} supported",
                    MAX_ANTECEDENT_DEPTH
                ),
            });
        }
        let oob = |what: String, index: usize, len: usize| FuzzyError::IndexOutOfBounds {
            block: b.name.clone(),
            rule: k,
            what,
            index,
            len,
        };
        let mut err = None;
        r.antecedent.for_each(&mut |p| {
            if err.is_some() {
                return;
            }
            let (name, terms) = match p.variable {
                VariableRef::Input(i) => match self.inputs.get(i) {
                    Some(v) => (&v.name, v.terms.len()),
                    None => {
                        err = Some(oob("input variable".into(), i, self.inputs.len()));
                        return;
                    }
                },
                VariableRef::Output(j) => match self.outputs.get(j) {
                    Some(v) => (&v.name, v.terms.len()),
                    None => {
                        err = Some(oob("output variable".into(), j, self.outputs.len()));
                        return;
                    }
                },
            };
            match p.term {
                Some(t) if t >= terms => err = Some(oob(format!("term of `{name}`"), t, terms)),
                None if p.hedges.last() != Some(&Hedge::Any) => {
                    err = Some(FuzzyError::RuleSyntax {
                        block: b.name.clone(),
                        rule: r.to_text(&self.inputs, &self.outputs),
                        message: format!(
                            "proposition on `{name}` has no term (only `any` may omit it)"
                        ),
                    })
                }
                _ => {}
            }
        });
        if let Some(e) = err {
            return Err(e);
        }
        if r.consequent.is_empty() {
            return Err(FuzzyError::RuleSyntax {
                block: b.name.clone(),
                rule: r.to_text(&self.inputs, &self.outputs),
                message: "the consequent is empty".to_string(),
            });
        }
        for c in &r.consequent {
            let Some(v) = self.outputs.get(c.output) else {
                return Err(oob("output variable".into(), c.output, self.outputs.len()));
            };
            if c.term >= v.terms.len() {
                return Err(oob(format!("term of `{}`", v.name), c.term, v.terms.len()));
            }
            if c.hedges.contains(&Hedge::Any) {
                return Err(FuzzyError::RuleSyntax {
                    block: b.name.clone(),
                    rule: r.to_text(&self.inputs, &self.outputs),
                    message: "`any` is not allowed in a consequent".to_string(),
                });
            }
            if v.defuzzifier.is_integral() {
                if b.implication.is_none() {
                    return Err(FuzzyError::MissingOperator {
                        block: b.name.clone(),
                        rule: r.to_text(&self.inputs, &self.outputs),
                        operator: "implication",
                    });
                }
                if v.aggregation.is_none() {
                    return Err(FuzzyError::InvalidOutput {
                        variable: v.name.clone(),
                        message: format!(
                            "an integral defuzzifier ({}) needs an aggregation operator",
                            v.defuzzifier.fuzzylite_name()
                        ),
                    });
                }
            }
        }
        let text = || r.to_text(&self.inputs, &self.outputs);
        if r.antecedent.uses_and() && b.conjunction.is_none() {
            return Err(FuzzyError::MissingOperator {
                block: b.name.clone(),
                rule: text(),
                operator: "conjunction",
            });
        }
        if r.antecedent.uses_or() && b.disjunction.is_none() {
            return Err(FuzzyError::MissingOperator {
                block: b.name.clone(),
                rule: text(),
                operator: "disjunction",
            });
        }
        if !(r.weight.is_finite() && r.weight >= 0.0) {
            return Err(FuzzyError::InvalidWeight {
                block: b.name.clone(),
                rule: text(),
                weight: r.weight,
            });
        }
        Ok(())
    }
}

/// A name usable in rules: not empty, not starting with a digit, without whitespace, control
/// characters (which a terminal or a table would take as its own), parentheses or `#`.
fn check_name(what: String, name: &str) -> Result<(), FuzzyError> {
    let invalid = |reason| FuzzyError::InvalidName {
        what: what.clone(),
        name: name.to_string(),
        reason,
    };
    let mut chars = name.chars();
    match chars.next() {
        None => return Err(invalid("must not be empty")),
        Some(c) if c.is_ascii_digit() => {
            return Err(invalid("must not start with a digit"));
        }
        _ => {}
    }
    if name
        .chars()
        .any(|c| c.is_whitespace() || c.is_control() || c == '(' || c == ')' || c == '#')
    {
        return Err(invalid(
            "must not contain whitespace, control characters, parentheses or `#`",
        ));
    }
    Ok(())
}

/// The terms of variable `var` (of an engine of `inputs` inputs): names, heights, parameters.
fn check_terms(var: &str, terms: &[Term], inputs: usize) -> Result<(), FuzzyError> {
    for t in terms {
        check_name(format!("term of variable `{var}`"), &t.name)?;
        let param = |parameter, value, reason| FuzzyError::InvalidParameter {
            variable: var.to_string(),
            term: t.name.clone(),
            parameter,
            value,
            reason,
        };
        if !t.height.is_finite() {
            return Err(param("height", t.height, "must be finite"));
        }
        t.kind
            .check()
            .map_err(|(parameter, value, reason)| param(parameter, value, reason))?;
        if let TermKind::Linear { coefficients } = &t.kind {
            if coefficients.len() != inputs && coefficients.len() != inputs + 1 {
                return Err(FuzzyError::LinearCoefficients {
                    variable: var.to_string(),
                    term: t.name.clone(),
                    inputs,
                    found: coefficients.len(),
                });
            }
        }
    }
    Ok(())
}

/// A range `[min, max]` with `min ≤ max`.
fn check_range(var: &str, min: f64, max: f64) -> Result<(), FuzzyError> {
    if min.is_nan() || max.is_nan() || min > max {
        return Err(FuzzyError::InvalidRange {
            variable: var.to_string(),
            min,
            max,
        });
    }
    Ok(())
}

/// The defuzzifier of output `v`: its resolution, and a range and a rule it can integrate.
fn check_defuzzifier(v: &OutputVariable) -> Result<(), FuzzyError> {
    let out_err = |message: String| FuzzyError::InvalidOutput {
        variable: v.name.clone(),
        message,
    };
    if let Some(r) = v.defuzzifier.resolution() {
        let integration = v.defuzzifier.integration();
        let min = if integration == Some(Integration::Endpoints) {
            2
        } else {
            1
        };
        if r < min || r > MAX_RESOLUTION {
            return Err(FuzzyError::InvalidResolution {
                variable: v.name.clone(),
                resolution: r,
                min,
                max: MAX_RESOLUTION,
            });
        }
        if !(v.min.is_finite() && v.max.is_finite() && v.min < v.max) {
            return Err(out_err(format!(
                "an integral defuzzifier needs a finite range with min < max, got [{}, {}]",
                v.min, v.max
            )));
        }
        let exact_rule = v.defuzzifier.rule().is_some_and(|r| r.has_exact());
        if !exact_rule && integration == Some(Integration::Exact) {
            return Err(out_err(format!(
                "exact search is implemented for the centroid and the bisector, not \
                 for {}; use Integration::Midpoint (fuzzylite) or Endpoints (MATLAB)",
                v.defuzzifier.fuzzylite_name()
            )));
        }
    }
    Ok(())
}

#[cfg(test)]
mod name_tests {
    use super::check_name;

    #[test]
    fn names_hold_no_control_character() {
        assert!(check_name("input".into(), "e_v").is_ok());
        assert!(check_name("input".into(), "a.b").is_ok());
        for bad in [
            "a\u{1b}[31m",
            "a\0b",
            "a\rb",
            "a\u{85}b",
            "a b",
            "a#b",
            "",
            "1a",
        ] {
            assert!(check_name("input".into(), bad).is_err(), "{bad:?}");
        }
    }
}
