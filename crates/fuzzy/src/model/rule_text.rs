//! The text form of rules: fuzzylite's `if … then … [with w]`, parsed by [`Rule::parse`]
//! against the variables and rendered back by [`Rule::to_text`].

use alloc::boxed::Box;
use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use crate::error::FuzzyError;
use crate::model::rule::{
    Conclusion, Expression, MAX_ANTECEDENT_DEPTH, MAX_PARENTHESES, Proposition, Rule, VariableRef,
};
use crate::model::variable::{InputVariable, OutputVariable};
use crate::norm::Hedge;

const KEYWORDS: [&str; 6] = ["if", "then", "with", "and", "or", "is"];

fn tokenize(text: &str) -> Vec<&str> {
    let mut out = Vec::new();
    for word in text.split_whitespace() {
        let mut rest = word;
        while !rest.is_empty() {
            if let Some(r) = rest.strip_prefix('(') {
                out.push("(");
                rest = r;
            } else if let Some(r) = rest.strip_prefix(')') {
                out.push(")");
                rest = r;
            } else {
                let end = rest.find(['(', ')']).unwrap_or(rest.len());
                out.push(&rest[..end]);
                rest = &rest[end..];
            }
        }
    }
    out
}

struct RuleParser<'a, 't> {
    toks: &'t [&'a str],
    pos: usize,
    text: &'a str,
    inputs: &'t [InputVariable],
    outputs: &'t [OutputVariable],
    /// open parentheses at the current position
    parens: usize,
}

/// Longest rule text quoted in an error message (in characters).
const QUOTE: usize = 200;

impl<'a> RuleParser<'a, '_> {
    fn syntax(&self, message: String) -> FuzzyError {
        FuzzyError::RuleSyntax {
            block: String::new(),
            rule: crate::error::excerpt(self.text, QUOTE),
            message,
        }
    }

    /// `op(left, right)` of depths `dl`, `dr`, or an error when that is too deep.
    fn join(
        &self,
        op: fn(Box<Expression>, Box<Expression>) -> Expression,
        (left, dl): (Expression, usize),
        (right, dr): (Expression, usize),
    ) -> Result<(Expression, usize), FuzzyError> {
        let depth = 1 + dl.max(dr);
        if depth > MAX_ANTECEDENT_DEPTH {
            return Err(self.syntax(format!(
                "the antecedent is nested deeper than {MAX_ANTECEDENT_DEPTH} operators \
                 (`and`/`or`; at most {} propositions in a chain)",
                MAX_ANTECEDENT_DEPTH + 1
            )));
        }
        Ok((op(Box::new(left), Box::new(right)), depth))
    }

    fn peek(&self) -> Option<&'a str> {
        self.toks.get(self.pos).copied()
    }

    fn next(&mut self) -> Option<&'a str> {
        let t = self.peek();
        if t.is_some() {
            self.pos += 1;
        }
        t
    }

    /// An expression and its depth in operators.
    fn or_expr(&mut self) -> Result<(Expression, usize), FuzzyError> {
        let mut left = self.and_expr()?;
        while self.peek() == Some("or") {
            self.pos += 1;
            let right = self.and_expr()?;
            left = self.join(Expression::Or, left, right)?;
        }
        Ok(left)
    }

    fn and_expr(&mut self) -> Result<(Expression, usize), FuzzyError> {
        let mut left = self.primary()?;
        while self.peek() == Some("and") {
            self.pos += 1;
            let right = self.primary()?;
            left = self.join(Expression::And, left, right)?;
        }
        Ok(left)
    }

    fn primary(&mut self) -> Result<(Expression, usize), FuzzyError> {
        if self.peek() == Some("(") {
            if self.parens >= MAX_PARENTHESES {
                return Err(
                    self.syntax(format!("parentheses nested deeper than {MAX_PARENTHESES}"))
                );
            }
            self.pos += 1;
            self.parens += 1;
            let e = self.or_expr()?;
            self.parens -= 1;
            if self.next() != Some(")") {
                return Err(self.syntax("expected `)`".to_string()));
            }
            return Ok(e);
        }
        let Some(name) = self.next() else {
            return Err(self.syntax("expected a variable name, found the end".to_string()));
        };
        if KEYWORDS.contains(&name) || name == "(" || name == ")" {
            return Err(self.syntax(format!("expected a variable name, found `{name}`")));
        }
        let variable = if let Some(i) = self.inputs.iter().position(|v| v.name == name) {
            VariableRef::Input(i)
        } else if let Some(j) = self.outputs.iter().position(|v| v.name == name) {
            VariableRef::Output(j)
        } else {
            return Err(FuzzyError::UnknownVariable {
                rule: crate::error::excerpt(self.text, QUOTE),
                variable: name.to_string(),
            });
        };
        self.expect_is(name)?;
        let (hedges, term) = self.hedges_and_term(variable, name, true)?;
        Ok((
            Expression::Proposition(Proposition {
                variable,
                hedges,
                term,
            }),
            0,
        ))
    }

    fn expect_is(&mut self, name: &str) -> Result<(), FuzzyError> {
        match self.next() {
            Some("is") => Ok(()),
            Some(t) => Err(self.syntax(format!("expected `is` after `{name}`, found `{t}`"))),
            None => Err(self.syntax(format!("expected `is` after `{name}`, found the end"))),
        }
    }

    fn hedges_and_term(
        &mut self,
        variable: VariableRef,
        var_name: &str,
        allow_any: bool,
    ) -> Result<(Vec<Hedge>, Option<usize>), FuzzyError> {
        let mut hedges = Vec::new();
        loop {
            let Some(tok) = self.peek() else {
                return Err(self.syntax(format!("expected a term of `{var_name}`, found the end")));
            };
            if let Some(h) = Hedge::from_name(tok) {
                // a term may be called like a hedge: prefer the term when the variable has it
                // and nothing but a keyword or the end follows
                let follows = self.toks.get(self.pos + 1).copied();
                let is_last = follows.is_none_or(|t| KEYWORDS.contains(&t) || t == ")");
                if !(is_last && self.term_index(variable, tok).is_some()) {
                    self.pos += 1;
                    hedges.push(h);
                    if h == Hedge::Any {
                        if !allow_any {
                            return Err(self.syntax("`any` is not allowed in a consequent".into()));
                        }
                        return Ok((hedges, None));
                    }
                    continue;
                }
            }
            self.pos += 1;
            if KEYWORDS.contains(&tok) || tok == "(" || tok == ")" {
                return Err(self.syntax(format!("expected a term of `{var_name}`, found `{tok}`")));
            }
            let Some(t) = self.term_index(variable, tok) else {
                if let Some(duplicate) = self.duplicate_term(variable) {
                    return Err(FuzzyError::DuplicateTerm {
                        variable: var_name.to_string(),
                        duplicate: duplicate.to_string(),
                        term: tok.to_string(),
                    });
                }
                return Err(FuzzyError::UnknownTerm {
                    rule: crate::error::excerpt(self.text, QUOTE),
                    variable: var_name.to_string(),
                    term: tok.to_string(),
                });
            };
            return Ok((hedges, Some(t)));
        }
    }

    /// The first name that two terms of `variable` share, if any.
    fn duplicate_term(&self, variable: VariableRef) -> Option<&str> {
        let terms: &[crate::term::Term] = match variable {
            VariableRef::Input(i) => &self.inputs.get(i)?.terms,
            VariableRef::Output(j) => &self.outputs.get(j)?.terms,
        };
        let mut seen = alloc::collections::BTreeSet::new();
        terms
            .iter()
            .map(|t| t.name.as_str())
            .find(|n| !seen.insert(*n))
    }

    fn term_index(&self, variable: VariableRef, name: &str) -> Option<usize> {
        match variable {
            VariableRef::Input(i) => self
                .inputs
                .get(i)?
                .terms
                .iter()
                .position(|t| t.name == name),
            VariableRef::Output(j) => self
                .outputs
                .get(j)?
                .terms
                .iter()
                .position(|t| t.name == name),
        }
    }
}

impl Rule {
    /// Parses fuzzylite's rule text, resolving names against the variables.
    ///
    /// # Example
    /// ```
    /// use fractrack_fuzzy::*;
    /// let mut x = InputVariable::new("x", -1.0, 1.0);
    /// x.terms.push(Term::new("low", TermKind::Ramp { start: 0.0, end: -1.0 }));
    /// let mut y = OutputVariable::new("y", 0.0, 1.0);
    /// y.terms.push(Term::new("high", TermKind::Ramp { start: 0.0, end: 1.0 }));
    /// let text = "if x is not very low then y is high with 0.5";
    /// let rule = Rule::parse(text, &[x.clone()], &[y.clone()]).unwrap();
    /// assert_eq!(rule.weight, 0.5);
    /// assert_eq!(rule.to_text(&[x], &[y]), text);
    /// ```
    pub fn parse(
        text: &str,
        inputs: &[InputVariable],
        outputs: &[OutputVariable],
    ) -> Result<Rule, FuzzyError> {
        let body = text.split('#').next().unwrap_or("");
        let toks = tokenize(body);
        let mut p = RuleParser {
            toks: &toks,
            pos: 0,
            text,
            inputs,
            outputs,
            parens: 0,
        };
        if p.next() != Some("if") {
            return Err(p.syntax("expected `if` at the start".to_string()));
        }
        let (antecedent, _) = p.or_expr()?;
        match p.next() {
            Some("then") => {}
            Some(t) => return Err(p.syntax(format!("expected `and`, `or` or `then`, found `{t}`"))),
            None => return Err(p.syntax("expected `then`, found the end".to_string())),
        }
        let mut consequent = Vec::new();
        loop {
            let Some(name) = p.next() else {
                return Err(p.syntax("expected an output variable, found the end".to_string()));
            };
            let Some(j) = outputs.iter().position(|v| v.name == name) else {
                return Err(FuzzyError::UnknownVariable {
                    rule: crate::error::excerpt(text, QUOTE),
                    variable: name.to_string(),
                });
            };
            p.expect_is(name)?;
            let (hedges, term) = p.hedges_and_term(VariableRef::Output(j), name, false)?;
            let Some(term) = term else {
                return Err(p.syntax(format!("expected a term of `{name}`")));
            };
            consequent.push(Conclusion {
                output: j,
                hedges,
                term,
            });
            match p.next() {
                Some("and") => continue,
                Some("with") => {
                    let Some(w) = p.next() else {
                        return Err(p.syntax("expected a weight after `with`".to_string()));
                    };
                    let weight: f64 = w
                        .parse()
                        .map_err(|_| p.syntax(format!("expected a numeric weight, found `{w}`")))?;
                    if let Some(t) = p.next() {
                        return Err(p.syntax(format!("unexpected `{t}` after the weight")));
                    }
                    return Ok(Rule {
                        antecedent,
                        consequent,
                        weight,
                    });
                }
                None => return Ok(Rule::new(antecedent, consequent)),
                Some(t) => {
                    return Err(p.syntax(format!("expected `and`, `with` or the end, found `{t}`")));
                }
            }
        }
    }

    /// Renders the rule in fuzzylite's text form (`with w` only when `w ≠ 1`). Indices out
    /// of bounds render as `?`.
    pub fn to_text(&self, inputs: &[InputVariable], outputs: &[OutputVariable]) -> String {
        let mut s = String::from("if ");
        render(&self.antecedent, inputs, outputs, &mut s);
        s.push_str(" then ");
        for (k, c) in self.consequent.iter().enumerate() {
            if k > 0 {
                s.push_str(" and ");
            }
            let var = outputs.get(c.output);
            s.push_str(var.map_or("?", |v| v.name.as_str()));
            s.push_str(" is ");
            for h in &c.hedges {
                s.push_str(h.name());
                s.push(' ');
            }
            s.push_str(
                var.and_then(|v| v.terms.get(c.term))
                    .map_or("?", |t| t.name.as_str()),
            );
        }
        if self.weight != 1.0 {
            s.push_str(&format!(" with {}", self.weight));
        }
        s
    }
}

fn render(e: &Expression, inputs: &[InputVariable], outputs: &[OutputVariable], s: &mut String) {
    match e {
        Expression::Proposition(p) => {
            let (name, terms) = match p.variable {
                VariableRef::Input(i) => match inputs.get(i) {
                    Some(v) => (v.name.as_str(), Some(&v.terms)),
                    None => ("?", None),
                },
                VariableRef::Output(j) => match outputs.get(j) {
                    Some(v) => (v.name.as_str(), Some(&v.terms)),
                    None => ("?", None),
                },
            };
            s.push_str(name);
            s.push_str(" is");
            for h in &p.hedges {
                s.push(' ');
                s.push_str(h.name());
            }
            if let Some(t) = p.term {
                s.push(' ');
                s.push_str(
                    terms
                        .and_then(|ts| ts.get(t))
                        .map_or("?", |t| t.name.as_str()),
                );
            }
        }
        Expression::And(a, b) => {
            for (k, x) in [a, b].into_iter().enumerate() {
                if k == 1 {
                    s.push_str(" and ");
                }
                // `or` below `and` needs parentheses; so does a right-nested `and`
                let paren = matches!(**x, Expression::Or(..))
                    || (k == 1 && matches!(**x, Expression::And(..)));
                if paren {
                    s.push('(');
                }
                render(x, inputs, outputs, s);
                if paren {
                    s.push(')');
                }
            }
        }
        Expression::Or(a, b) => {
            render(a, inputs, outputs, s);
            s.push_str(" or ");
            let paren = matches!(**b, Expression::Or(..));
            if paren {
                s.push('(');
            }
            render(b, inputs, outputs, s);
            if paren {
                s.push(')');
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::term::{Term, TermKind};

    fn vars() -> (Vec<InputVariable>, Vec<OutputVariable>) {
        let t = |n: &str| {
            Term::new(
                n,
                TermKind::Triangle {
                    a: 0.0,
                    b: 0.5,
                    c: 1.0,
                },
            )
        };
        (
            alloc::vec![InputVariable::new("e_v", 0.0, 1.0).with_term(t("NG"))],
            alloc::vec![OutputVariable::new("k_p", 0.0, 1.0).with_term(t("NG"))],
        )
    }

    fn chain(n: usize, op: &str) -> String {
        let mut s = String::from("if e_v is NG");
        for _ in 1..n {
            s.push_str(op);
            s.push_str("e_v is NG");
        }
        s.push_str(" then k_p is NG");
        s
    }

    #[test]
    fn long_chains_are_an_error_not_a_deep_tree() {
        let (i, o) = vars();
        for op in [" and ", " or "] {
            let err = Rule::parse(&chain(100_000, op), &i, &o).unwrap_err();
            let FuzzyError::RuleSyntax { rule, message, .. } = err else {
                panic!("{err:?}")
            };
            assert!(message.contains("deeper than 1000 operators"), "{message}");
            assert!(rule.chars().count() <= QUOTE + 1, "{rule}");
            // the limit itself parses
            let r = Rule::parse(&chain(MAX_ANTECEDENT_DEPTH + 1, op), &i, &o).unwrap();
            assert_eq!(r.antecedent.depth(), MAX_ANTECEDENT_DEPTH);
            assert!(Rule::parse(&chain(MAX_ANTECEDENT_DEPTH + 2, op), &i, &o).is_err());
        }
        let nested = |n: usize| {
            alloc::format!(
                "if {}e_v is NG{} then k_p is NG",
                "( ".repeat(n),
                " )".repeat(n)
            )
        };
        let err = Rule::parse(&nested(100_000), &i, &o).unwrap_err();
        assert!(
            alloc::format!("{err}").contains("parentheses nested deeper than 64"),
            "{err}"
        );
        assert!(Rule::parse(&nested(MAX_PARENTHESES), &i, &o).is_ok());
    }
}
