//! Rules: `if ANTECEDENT then CONSEQUENT [with WEIGHT]`.
//!
//! The antecedent is a tree of propositions `variable is [hedges] term` joined by `and` and
//! `or` (`and` binds tighter; parentheses group). `variable is any` (hedge `any`, no term) is
//! always true. A proposition may name an *output* variable (chained systems): its degree is
//! then the activation already accumulated for that term in the current evaluation.
//!
//! The consequent is one or more conclusions `output is [hedges] term` joined by `and`.
//!
//! Rules are stored as a structure with variable and term indices; [`Rule::parse`] builds one
//! from fuzzylite's text form and [`Rule::to_text`] renders it back.
//!
//! An antecedent is at most [`MAX_ANTECEDENT_DEPTH`] operators deep (a flat chain
//! `a and b and … and z` of `n` propositions is `n − 1` deep, since `and` and `or` are
//! left-associative); the parser rejects deeper ones and so does
//! [`Engine::validate`](crate::Engine::validate), which bounds every recursive walk of the
//! tree. Dropping a tree is iterative, whatever its depth.

use alloc::boxed::Box;
use alloc::vec::Vec;

use crate::norm::Hedge;

/// A reference to a variable of the engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VariableRef {
    /// input variable by index
    Input(usize),
    /// output variable by index
    Output(usize),
}

/// `variable is [hedges] term`.
#[derive(Debug, Clone, PartialEq)]
pub struct Proposition {
    /// The variable the proposition is about.
    pub variable: VariableRef,
    /// Hedges in written order (`not very X` is `[Not, Very]`: applied right to left).
    pub hedges: Vec<Hedge>,
    /// The term's index in the variable; `None` only when the last hedge is `any`.
    pub term: Option<usize>,
}

/// Deepest antecedent tree accepted, in `and`/`or` operators from the root to the deepest
/// proposition: a flat chain of up to 1001 propositions, or nesting of that depth. Rules are
/// processed by recursive walks (evaluation, rendering, the writers); this bound keeps them
/// well within any thread's stack.
pub const MAX_ANTECEDENT_DEPTH: usize = 1000;

/// Deepest parenthesis nesting the rule parser accepts (it recurses on parentheses).
pub const MAX_PARENTHESES: usize = 64;

/// An antecedent expression tree.
#[derive(Debug, Clone, PartialEq)]
pub enum Expression {
    /// a single proposition
    Proposition(Proposition),
    /// conjunction (the rule block's T-norm)
    And(Box<Expression>, Box<Expression>),
    /// disjunction (the rule block's S-norm)
    Or(Box<Expression>, Box<Expression>),
}

/// `output is [hedges] term` in a consequent.
#[derive(Debug, Clone, PartialEq)]
pub struct Conclusion {
    /// The output variable's index.
    pub output: usize,
    /// Hedges in written order, applied right to left to the rule's activation degree.
    pub hedges: Vec<Hedge>,
    /// The term's index in the output variable.
    pub term: usize,
}

/// A rule.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// The `if` part.
    pub antecedent: Expression,
    /// The `then` part (at least one conclusion).
    pub consequent: Vec<Conclusion>,
    /// The weight `w ∈ [0, ∞)` multiplying the antecedent's degree (`with w`; default 1).
    pub weight: f64,
}

impl Drop for Expression {
    /// Iterative, so that no tree depth can overflow the stack (the derived drop recurses).
    fn drop(&mut self) {
        let deep = |e: &Expression| !matches!(e, Expression::Proposition(_));
        let mut stack: Vec<Expression> = Vec::new();
        let take = |e: &mut Expression, stack: &mut Vec<Expression>| {
            if let Expression::And(a, b) | Expression::Or(a, b) = e {
                for child in [a, b] {
                    if deep(child) {
                        stack.push(core::mem::replace(&mut **child, Expression::leaf()));
                    }
                }
            }
        };
        take(self, &mut stack);
        while let Some(mut e) = stack.pop() {
            take(&mut e, &mut stack);
            // `e` now has only leaf children: its own drop does no further work
        }
    }
}

impl Expression {
    /// A placeholder proposition (allocates nothing).
    fn leaf() -> Expression {
        Expression::Proposition(Proposition {
            variable: VariableRef::Input(0),
            hedges: Vec::new(),
            term: None,
        })
    }

    /// The depth of the tree in operators (0 for a single proposition), computed without
    /// recursion. See [`MAX_ANTECEDENT_DEPTH`].
    pub fn depth(&self) -> usize {
        let mut max = 0;
        let mut stack = alloc::vec![(self, 0usize)];
        while let Some((e, d)) = stack.pop() {
            max = max.max(d);
            if let Expression::And(a, b) | Expression::Or(a, b) = e {
                stack.push((a, d + 1));
                stack.push((b, d + 1));
            }
        }
        max
    }

    /// Whether the expression uses `and` anywhere.
    pub fn uses_and(&self) -> bool {
        match self {
            Expression::Proposition(_) => false,
            Expression::And(..) => true,
            Expression::Or(a, b) => a.uses_and() || b.uses_and(),
        }
    }

    /// Whether the expression uses `or` anywhere.
    pub fn uses_or(&self) -> bool {
        match self {
            Expression::Proposition(_) => false,
            Expression::Or(..) => true,
            Expression::And(a, b) => a.uses_or() || b.uses_or(),
        }
    }

    /// Calls `f` on every proposition (left to right).
    pub fn for_each(&self, f: &mut dyn FnMut(&Proposition)) {
        match self {
            Expression::Proposition(p) => f(p),
            Expression::And(a, b) | Expression::Or(a, b) => {
                a.for_each(f);
                b.for_each(f);
            }
        }
    }
}

impl Rule {
    /// A rule with weight 1.
    pub fn new(antecedent: Expression, consequent: Vec<Conclusion>) -> Rule {
        Rule {
            antecedent,
            consequent,
            weight: 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deep_trees_drop_without_recursion() {
        let p = || {
            Expression::Proposition(Proposition {
                variable: VariableRef::Input(0),
                hedges: Vec::new(),
                term: Some(0),
            })
        };
        let mut e = p();
        for k in 0..1_000_000 {
            e = if k % 2 == 0 {
                Expression::And(Box::new(e), Box::new(p()))
            } else {
                Expression::Or(Box::new(p()), Box::new(e))
            };
        }
        assert_eq!(e.depth(), 1_000_000);
        drop(e);
    }
}
