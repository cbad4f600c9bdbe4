//! Rule activation: the degree of each rule's antecedent, the block's activation method
//! (which rules fire), and firing (each conclusion joins its output's activations).

use crate::compile::antecedent::{Op, Program, nth_proposition};
use crate::compile::flat::{FlatBlock, FlatOp};
use crate::defuzz::{Activated, Buf};
use crate::model::engine::Engine;
use crate::model::rule::{Expression, Proposition, Rule, VariableRef};
use crate::model::rule_block::{Activation, Comparison, RuleBlock};
use crate::norm::{Hedge, TNorm, fl_eq, fl_gt, fl_lt};

/// What rule activation reads and writes during one evaluation.
pub(crate) struct Ctx<'a> {
    /// the rule programs of the block being evaluated
    pub programs: &'a [Program],
    pub code: &'a [Op],
    pub stack: &'a mut [f64],
    pub engine: &'a Engine,
    pub activations: &'a mut [Buf<Activated>],
    pub memberships: &'a [f64],
    pub offsets: &'a [usize],
    pub threshold: f64,
    /// the block's flat form, if it has one
    pub flat: Option<&'a FlatBlock>,
    /// per rule of the block: degrees, and an ordering of them (Highest, Lowest, Proportional)
    pub degrees: &'a mut [f64],
    pub order: &'a mut [usize],
}

impl Ctx<'_> {
    /// Evaluates block `b`: the degree of each rule, then fires the rules its activation
    /// method selects.
    pub(crate) fn block(&mut self, b: &RuleBlock) {
        if let Some(flat) = self.flat {
            self.flat(b, flat);
            return;
        }
        let n = b.rules.len();
        match b.activation {
            Activation::General => self.general(b),
            Activation::Threshold { comparison, value } => {
                for (k, r) in b.rules.iter().enumerate() {
                    let d = self.degree(k, r, b);
                    let pass = match comparison {
                        Comparison::LessThan => fl_lt(d, value),
                        Comparison::LessThanOrEqualTo => !fl_gt(d, value),
                        Comparison::EqualTo => fl_eq(d, value),
                        Comparison::NotEqualTo => !fl_eq(d, value),
                        Comparison::GreaterThanOrEqualTo => !fl_lt(d, value),
                        Comparison::GreaterThan => fl_gt(d, value),
                    };
                    if pass {
                        self.trigger(r, d, b.implication);
                    }
                }
            }
            Activation::First {
                count,
                threshold: t,
            }
            | Activation::Last {
                count,
                threshold: t,
            } => {
                let first = matches!(b.activation, Activation::First { .. });
                let mut fired = 0usize;
                for k in 0..n {
                    let idx = if first { k } else { n - 1 - k };
                    let Some(r) = b.rules.get(idx) else { continue };
                    let d = self.degree(idx, r, b);
                    if fired < count && fl_gt(d, 0.0) && !fl_lt(d, t) {
                        self.trigger(r, d, b.implication);
                        fired += 1;
                    }
                }
            }
            Activation::Highest { count } | Activation::Lowest { count } => {
                let highest = matches!(b.activation, Activation::Highest { .. });
                let mut m = 0usize;
                for (k, r) in b.rules.iter().enumerate() {
                    let d = self.degree(k, r, b);
                    if let Some(slot) = self.degrees.get_mut(k) {
                        *slot = d;
                    }
                    if fl_gt(d, 0.0) {
                        if let Some(o) = self.order.get_mut(m) {
                            *o = k;
                        }
                        m += 1;
                    }
                }
                let degrees = &*self.degrees;
                let order = self.order.get_mut(..m).unwrap_or(&mut []);
                order.sort_by(|&x, &y| {
                    let (dx, dy) = (
                        degrees.get(x).copied().unwrap_or(0.0),
                        degrees.get(y).copied().unwrap_or(0.0),
                    );
                    if highest {
                        dy.total_cmp(&dx)
                    } else {
                        dx.total_cmp(&dy)
                    }
                    .then(x.cmp(&y))
                });
                for i in 0..m.min(count) {
                    let k = self.order.get(i).copied().unwrap_or(usize::MAX);
                    if let (Some(r), Some(&d)) = (b.rules.get(k), self.degrees.get(k)) {
                        self.trigger(r, d, b.implication);
                    }
                }
            }
            Activation::Proportional => {
                let mut sum = 0.0;
                for (k, r) in b.rules.iter().enumerate() {
                    let d = self.degree(k, r, b);
                    if let Some(slot) = self.degrees.get_mut(k) {
                        *slot = d;
                    }
                    sum += d;
                }
                for (k, r) in b.rules.iter().enumerate() {
                    let d = self.degrees.get(k).copied().unwrap_or(0.0);
                    let d = if sum > 0.0 { d / sum } else { 0.0 };
                    self.trigger(r, d, b.implication);
                }
            }
        }
    }

    /// `General` activation: every rule whose degree exceeds the threshold fires. A rule
    /// whose first operand of a conjunction is 0 (or NaN) is skipped without evaluating the
    /// rest: `T(0, y) = 0` for every T-norm, and neither 0 nor NaN fires.
    fn general(&mut self, b: &RuleBlock) {
        let m = |s: usize| self.memberships.get(s).copied().unwrap_or(f64::NAN);
        for (k, r) in b.rules.iter().enumerate() {
            let skip = match self.programs.get(k) {
                Some(&Program::One(a)) | Some(&Program::And2(a, _)) => {
                    m(a).partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater)
                }
                _ => false,
            };
            if skip {
                continue;
            }
            let d = self.degree(k, r, b);
            self.trigger(r, d, b.implication);
        }
    }

    /// `General` activation of a flat block: the same as [`Ctx::general`] on the flat lists.
    fn flat(&mut self, b: &RuleBlock, flat: &FlatBlock) {
        let m = |s: usize| self.memberships.get(s).copied().unwrap_or(f64::NAN);
        let positive = |x: f64| x.partial_cmp(&0.0) == Some(core::cmp::Ordering::Greater);
        for r in &flat.rules {
            let x = m(r.a);
            let d = match r.op {
                FlatOp::One | FlatOp::And if !positive(x) => continue,
                // T(x, 0) = 0 for every T-norm: fires only below a negative threshold
                FlatOp::And if self.threshold >= 0.0 && m(r.b) == 0.0 => continue,
                FlatOp::One => x,
                FlatOp::And => b.conjunction.map_or(f64::NAN, |t| t.compute(x, m(r.b))),
                FlatOp::Or => b.disjunction.map_or(f64::NAN, |s| s.compute(x, m(r.b))),
            };
            let d = r.weight * d;
            // a rule fires when its degree exceeds the threshold (NaN never fires)
            if d > self.threshold {
                for &(output, term) in flat.conclusions.get(r.start..r.end).unwrap_or(&[]) {
                    if let Some(list) = self.activations.get_mut(output) {
                        if list.len() < list.capacity() {
                            list.push(Activated {
                                term,
                                degree: d,
                                implication: b.implication,
                            });
                        }
                    }
                }
            }
        }
    }

    /// The activation degree of rule `k` of block `b`: its weight times its antecedent.
    #[inline]
    fn degree(&mut self, k: usize, r: &Rule, b: &RuleBlock) -> f64 {
        let (programs, code) = (self.programs, self.code);
        let m = |s: usize| self.memberships.get(s).copied().unwrap_or(f64::NAN);
        let ops = match programs.get(k).copied().unwrap_or(Program::Tree) {
            Program::One(a) => return r.weight * m(a),
            Program::And2(a, c) => {
                return r.weight * b.conjunction.map_or(f64::NAN, |t| t.compute(m(a), m(c)));
            }
            Program::Or2(a, c) => {
                return r.weight * b.disjunction.map_or(f64::NAN, |s| s.compute(m(a), m(c)));
            }
            Program::Code(start, end) => code.get(start..end).unwrap_or(&[]),
            Program::Tree => return r.weight * self.expr(&r.antecedent, b),
        };
        let mut sp = 0usize;
        for op in ops {
            let v = match *op {
                Op::Slot(s) => self.memberships.get(s).copied().unwrap_or(f64::NAN),
                Op::Prop(n) => {
                    nth_proposition(&r.antecedent, n).map_or(f64::NAN, |p| self.proposition(p))
                }
                Op::And | Op::Or => {
                    let (Some(&y), Some(&x)) = (
                        sp.checked_sub(1).and_then(|i| self.stack.get(i)),
                        sp.checked_sub(2).and_then(|i| self.stack.get(i)),
                    ) else {
                        return f64::NAN;
                    };
                    sp -= 1;
                    let v = if *op == Op::And {
                        b.conjunction.map_or(f64::NAN, |t| t.compute(x, y))
                    } else {
                        b.disjunction.map_or(f64::NAN, |s| s.compute(x, y))
                    };
                    if let Some(slot) = self.stack.get_mut(sp - 1) {
                        *slot = v;
                    }
                    continue;
                }
            };
            if let Some(slot) = self.stack.get_mut(sp) {
                *slot = v;
            }
            sp += 1;
        }
        let top = if sp == 1 {
            self.stack.first().copied()
        } else {
            None
        };
        r.weight * top.unwrap_or(f64::NAN)
    }

    fn expr(&self, e: &Expression, b: &RuleBlock) -> f64 {
        match e {
            Expression::Proposition(p) => self.proposition(p),
            Expression::And(x, y) => {
                let a = self.expr(x, b);
                if a == 0.0 {
                    // T(0, c) = 0 for every T-norm
                    return 0.0;
                }
                let c = self.expr(y, b);
                b.conjunction.map_or(f64::NAN, |t| t.compute(a, c))
            }
            Expression::Or(x, y) => {
                let (a, c) = (self.expr(x, b), self.expr(y, b));
                b.disjunction.map_or(f64::NAN, |s| s.compute(a, c))
            }
        }
    }

    fn proposition(&self, p: &Proposition) -> f64 {
        let mut hedges = p.hedges.iter().rev();
        let mut mu = if p.hedges.last() == Some(&Hedge::Any) {
            hedges.next();
            Hedge::Any.apply(f64::NAN)
        } else {
            match p.variable {
                VariableRef::Input(i) => {
                    let Some(v) = self.engine.inputs.get(i) else {
                        return 0.0;
                    };
                    if !v.enabled {
                        return 0.0;
                    }
                    match (p.term, self.offsets.get(i)) {
                        (Some(t), Some(&o)) => {
                            self.memberships.get(o + t).copied().unwrap_or(f64::NAN)
                        }
                        _ => f64::NAN,
                    }
                }
                VariableRef::Output(j) => {
                    let Some(v) = self.engine.outputs.get(j) else {
                        return 0.0;
                    };
                    if !v.enabled {
                        return 0.0;
                    }
                    let Some(term) = p.term else { return f64::NAN };
                    let mut d = 0.0;
                    for a in self.activations.get(j).map(|a| a.as_slice()).unwrap_or(&[]) {
                        if a.term == term {
                            d = match v.aggregation {
                                Some(s) => s.compute(d, a.degree),
                                None => d + a.degree,
                            };
                        }
                    }
                    d
                }
            }
        };
        for h in hedges {
            mu = h.apply(mu);
        }
        mu
    }

    #[inline]
    fn trigger(&mut self, r: &Rule, degree: f64, implication: Option<TNorm>) {
        // a rule fires when its degree exceeds the threshold (NaN never fires)
        if degree > self.threshold {
            self.fire(r, degree, implication);
        }
    }

    fn fire(&mut self, r: &Rule, degree: f64, implication: Option<TNorm>) {
        // fuzzylite applies consequent hedges cumulatively across the conclusions of a rule
        let mut d = degree;
        for c in &r.consequent {
            let Some(v) = self.engine.outputs.get(c.output) else {
                continue;
            };
            if !v.enabled {
                continue;
            }
            for h in c.hedges.iter().rev() {
                d = h.apply(d);
            }
            if let Some(list) = self.activations.get_mut(c.output) {
                if list.len() < list.capacity() {
                    list.push(Activated {
                        term: c.term,
                        degree: d,
                        implication,
                    });
                }
            }
        }
    }
}
