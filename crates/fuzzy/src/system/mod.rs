//! The compiled, allocation-free evaluator: [`System`], built by [`Engine::build`].
//!
//! One evaluation: clamp the inputs (`lock_range`), compute the membership table of every
//! input term, evaluate every rule block (rule degrees, activation method, firing), then
//! defuzzify each enabled output from its activations (the crate-private `defuzz` module),
//! or map the centroid of the output it is an affine image of (`compile::alias`). Every
//! buffer was sized by the compile step; nothing allocates, and the error path carries only
//! numbers.

mod evaluation;
mod firing;
mod fuzzy_system;

use alloc::vec::Vec;

pub use evaluation::{Evaluation, OutputStatus};
pub use fuzzy_system::FuzzySystem;

use crate::compile::Compiled;
use crate::defuzz::{self, Activated, Buf, FuzzyOutput, Scratch};
use crate::error::FuzzyError;
use crate::formula::Vars;
use crate::model::defuzzifier::Defuzzifier;
use crate::model::engine::Engine;
use crate::norm::SNorm;
use firing::Ctx;

/// A validated and compiled [`Engine`] with its evaluation buffers (built by
/// [`Engine::build`]).
///
/// A clone is a system of its own, with buffers as large as the original's.
#[derive(Debug, Clone)]
pub struct System {
    plan: Compiled,
    input_values: Vec<f64>,
    output_values: Vec<f64>,
    /// per output, its defuzzified value before `lock_range` in the last evaluation (read by
    /// the outputs that are affine images of it, `compile::alias`)
    raw: Vec<f64>,
    status: Vec<OutputStatus>,
    /// per output, fixed capacity (a clone keeps it: [`Buf`])
    activations: Vec<Buf<Activated>>,
    degrees: Vec<f64>,
    order: Vec<usize>,
    /// memberships of every input term at the current inputs (`offsets[i] + term`)
    memberships: Vec<f64>,
    /// operand stack of the compiled antecedents
    stack: Vec<f64>,
    scratch: Scratch,
}

impl Engine {
    /// Validates the engine, compiles it ([`crate::compile`]) and builds a [`System`] that
    /// evaluates it without allocating.
    ///
    /// # Example
    /// ```
    /// use fractrack_fuzzy::*;
    /// let mut e = Engine::new("dimmer");
    /// e.inputs.push(
    ///     InputVariable::new("ambient", 0.0, 1.0)
    ///         .with_term(Term::new("dark", TermKind::Ramp { start: 0.5, end: 0.0 }))
    ///         .with_term(Term::new("bright", TermKind::Ramp { start: 0.5, end: 1.0 })),
    /// );
    /// e.outputs.push(
    ///     OutputVariable::new("power", 0.0, 1.0)
    ///         .with_term(Term::new("low", TermKind::Triangle { a: 0.0, b: 0.25, c: 0.5 }))
    ///         .with_term(Term::new("high", TermKind::Triangle { a: 0.5, b: 0.75, c: 1.0 })),
    /// );
    /// e.rule_blocks.push(RuleBlock::mamdani("rules"));
    /// e.add_rule(0, "if ambient is dark then power is high").unwrap();
    /// e.add_rule(0, "if ambient is bright then power is low").unwrap();
    /// let mut s = e.build().unwrap();
    /// let mut out = [0.0];
    /// let ev = s.evaluate(&[0.0], &mut out).unwrap();
    /// assert!(ev.all_fired());
    /// assert!((out[0] - 0.75).abs() < 1e-12); // centroid of the unclipped `high` triangle
    /// ```
    pub fn build(self) -> Result<System, FuzzyError> {
        Ok(System::new(Compiled::new(self)?))
    }
}

impl System {
    fn new(plan: Compiled) -> System {
        let (acts, points, cuts, terms) = plan.scratch;
        let n_in = plan.engine.inputs.len();
        let n_out = plan.engine.outputs.len();
        System {
            input_values: alloc::vec![f64::NAN; n_in],
            output_values: alloc::vec![f64::NAN; n_out],
            raw: alloc::vec![f64::NAN; n_out],
            status: alloc::vec![OutputStatus::Default; n_out],
            activations: plan
                .activations
                .iter()
                .map(|&n| Buf::with_capacity(n))
                .collect(),
            degrees: alloc::vec![0.0; plan.max_rules],
            order: alloc::vec![0; plan.max_rules],
            memberships: alloc::vec![0.0; plan.memberships],
            stack: alloc::vec![0.0; crate::compile::antecedent::MAX_STACK],
            scratch: Scratch::new(acts, points, cuts, terms),
            plan,
        }
    }

    /// The engine this system evaluates (for writers and for names).
    pub fn engine(&self) -> &Engine {
        &self.plan.engine
    }

    /// Consumes the system, giving back the engine.
    pub fn into_engine(self) -> Engine {
        self.plan.engine
    }

    /// The current (last evaluated) output values.
    pub fn output_values(&self) -> &[f64] {
        &self.output_values
    }

    /// The same system computing every output directly, none mapped from another's centroid
    /// (to test `compile::alias` against).
    #[cfg(test)]
    pub(crate) fn unaliased(engine: Engine) -> System {
        System::new(Compiled::with_images(engine, false).expect("builds"))
    }

    /// Which output each output's centroid is mapped from, and how.
    #[cfg(test)]
    pub(crate) fn aliases(&self) -> &[Option<crate::compile::alias::Alias>] {
        &self.plan.aliases
    }

    /// The activations of output `j` in the last evaluation, and its table of straight
    /// pieces (for the defuzzification tests).
    #[cfg(test)]
    pub(crate) fn fuzzy_output(&self, j: usize) -> (&[Activated], Option<&defuzz::PlTable>) {
        (
            self.activations.get(j).map_or(&[], |a| a.as_slice()),
            self.plan.tables.get(j).and_then(|t| t.as_ref()),
        )
    }

    fn run(&mut self, inputs: &[f64]) -> Result<(), FuzzyError> {
        let engine = &self.plan.engine;
        let n_in = engine.inputs.len();
        if inputs.len() != n_in {
            return Err(FuzzyError::InputCount {
                expected: n_in,
                found: inputs.len(),
            });
        }
        for (i, (&x, v)) in inputs.iter().zip(&engine.inputs).enumerate() {
            if x.is_nan() {
                return Err(FuzzyError::NanInput { index: i });
            }
            let x = if v.lock_range {
                x.clamp(v.min, v.max)
            } else {
                x
            };
            if let Some(slot) = self.input_values.get_mut(i) {
                *slot = x;
            }
        }
        for a in &mut self.activations {
            a.clear();
        }
        {
            let vars = Vars {
                inputs: &self.input_values,
                outputs: &self.output_values,
            };
            let mut k = 0;
            for (i, (v, &x)) in engine.inputs.iter().zip(&self.input_values).enumerate() {
                let n = v.terms.len();
                let slots = self.memberships.get_mut(k..k + n).unwrap_or(&mut []);
                k += n;
                match self.plan.places.get(i).and_then(|p| p.as_ref()) {
                    // only the terms that can be nonzero at x (compile::nonzero)
                    Some(places) if v.enabled => {
                        slots.fill(0.0);
                        for &t in places.at(x) {
                            if let (Some(m), Some(term)) = (slots.get_mut(t), v.terms.get(t)) {
                                *m = term.membership(x, vars);
                            }
                        }
                    }
                    _ => {
                        for (m, t) in slots.iter_mut().zip(&v.terms) {
                            // a disabled input makes its propositions 0
                            *m = if v.enabled {
                                t.membership(x, vars)
                            } else {
                                0.0
                            };
                        }
                    }
                }
            }
        }
        for (k, (b, programs)) in engine
            .rule_blocks
            .iter()
            .zip(&self.plan.programs)
            .enumerate()
        {
            if !b.enabled {
                continue;
            }
            Ctx {
                programs,
                flat: self.plan.flat.get(k).and_then(|f| f.as_ref()),
                code: &self.plan.code,
                stack: &mut self.stack,
                engine,
                activations: &mut self.activations,
                memberships: &self.memberships,
                offsets: &self.plan.offsets,
                threshold: engine.firing_threshold,
                degrees: &mut self.degrees,
                order: &mut self.order,
            }
            .block(b);
        }
        for (j, v) in engine.outputs.iter().enumerate() {
            // an affine image of an output defuzzified in this evaluation: its centroid mapped
            let mapped = self.plan.aliases.get(j).copied().flatten().and_then(|al| {
                let src = self.raw.get(al.source).copied().unwrap_or(f64::NAN);
                (self.status.get(al.source) == Some(&OutputStatus::Defuzzified))
                    .then_some(al.offset + al.scale * src)
            });
            let Some(status) = self.status.get_mut(j) else {
                continue;
            };
            if !v.enabled {
                *status = OutputStatus::Disabled;
                continue;
            }
            let current = self.output_values.get(j).copied().unwrap_or(f64::NAN);
            let acts = self.activations.get(j).map(|a| a.as_slice()).unwrap_or(&[]);
            // (a mapped output fires exactly when its source does; its own activations may
            // have been left out, compile::flat)
            let value = if let Some(m) = mapped {
                *status = OutputStatus::Defuzzified;
                m
            } else if acts.is_empty() {
                if v.lock_previous && current.is_finite() {
                    *status = OutputStatus::Previous;
                    current
                } else {
                    *status = OutputStatus::Default;
                    v.default_value
                }
            } else {
                *status = OutputStatus::Defuzzified;
                let vars = Vars {
                    inputs: &self.input_values,
                    outputs: &self.output_values,
                };
                match v.defuzzifier {
                    Defuzzifier::WeightedAverage(kind) | Defuzzifier::WeightedSum(kind) => {
                        let average = matches!(v.defuzzifier, Defuzzifier::WeightedAverage(_));
                        defuzz::weighted(kind, average, acts, &v.terms, (v.min, v.max), vars)
                    }
                    d => {
                        let out = FuzzyOutput {
                            acts,
                            terms: &v.terms,
                            agg: v.aggregation.unwrap_or(SNorm::Maximum),
                            min: v.min,
                            max: v.max,
                            vars,
                            table: self.plan.tables.get(j).and_then(|t| t.as_ref()),
                        };
                        defuzz::integral(d, &out, &mut self.scratch)
                    }
                }
            };
            if let Some(slot) = self.raw.get_mut(j) {
                *slot = value;
            }
            let value = if v.lock_range && !value.is_nan() {
                value.clamp(v.min, v.max)
            } else {
                value
            };
            if let Some(slot) = self.output_values.get_mut(j) {
                *slot = value;
            }
        }
        Ok(())
    }
}

impl FuzzySystem for System {
    fn input_count(&self) -> usize {
        self.plan.engine.inputs.len()
    }

    fn output_count(&self) -> usize {
        self.plan.engine.outputs.len()
    }

    fn evaluate(
        &mut self,
        inputs: &[f64],
        outputs: &mut [f64],
    ) -> Result<Evaluation<'_>, FuzzyError> {
        let n_out = self.plan.engine.outputs.len();
        if outputs.len() != n_out {
            return Err(FuzzyError::OutputCount {
                expected: n_out,
                found: outputs.len(),
            });
        }
        self.run(inputs)?;
        outputs.copy_from_slice(&self.output_values);
        Ok(Evaluation {
            status: &self.status,
        })
    }

    fn reset(&mut self) {
        for v in &mut self.output_values {
            *v = f64::NAN;
        }
        for s in &mut self.status {
            *s = OutputStatus::Default;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::defuzzifier::{IntegralRule, Integration};
    use crate::model::rule_block::RuleBlock;
    use crate::model::variable::{InputVariable, OutputVariable};
    use crate::norm::{SNorm, TNorm};
    use crate::term::Term;
    use crate::term::TermKind;
    use alloc::format;
    use alloc::string::String;

    fn tri(n: &str, a: f64, b: f64, c: f64) -> Term {
        Term::new(n, TermKind::Triangle { a, b, c })
    }

    /// x ∈ [0, 1] with three terms; y ∈ [0, 1] with three terms (curved ones if `curved`);
    /// `copies` of the three rules x is t_k → y is u_k in each of two blocks (min and prod).
    fn engine(agg: SNorm, curved: bool, copies: usize, integration: Integration) -> Engine {
        let mut e = Engine::new("t");
        e.inputs.push(
            InputVariable::new("x", 0.0, 1.0)
                .with_term(tri("lo", -0.5, 0.0, 0.5))
                .with_term(tri("mid", 0.0, 0.5, 1.0))
                .with_term(tri("hi", 0.5, 1.0, 1.5)),
        );
        let mut y = OutputVariable::new("y", 0.0, 1.0)
            .with_aggregation(Some(agg))
            .with_defuzzifier(Defuzzifier::integral(
                IntegralRule::Centroid,
                1000,
                integration,
            ));
        for (k, name) in ["a", "b", "c"].into_iter().enumerate() {
            let m = 0.25 + 0.25 * k as f64;
            y = y.with_term(if curved && k == 1 {
                Term::new(name, TermKind::Gaussian { mean: m, sd: 0.1 })
            } else {
                tri(name, m - 0.25, m, m + 0.25)
            });
        }
        e.outputs.push(y);
        for imp in [TNorm::Minimum, TNorm::AlgebraicProduct] {
            e.rule_blocks.push(RuleBlock::new(
                "",
                Some(TNorm::Minimum),
                Some(SNorm::Maximum),
                Some(imp),
            ));
            let b = e.rule_blocks.len() - 1;
            for _ in 0..copies {
                for (t, u) in [("lo", "a"), ("mid", "b"), ("hi", "c")] {
                    e.add_rule(b, &format!("if x is {t} then y is {u}"))
                        .unwrap();
                }
            }
        }
        e
    }

    #[test]
    fn the_exact_integrators_buffers_never_overflow() {
        for agg in [SNorm::Maximum, SNorm::AlgebraicSum, SNorm::UnboundedSum] {
            for curved in [false, true] {
                for copies in [1, 3] {
                    let e = engine(agg, curved, copies, Integration::Exact);
                    let mut s = e.build().unwrap();
                    let mut y = [0.0];
                    for k in 0..=40 {
                        s.evaluate(&[k as f64 / 40.0], &mut y).unwrap();
                        assert!(!s.scratch.lost(), "{agg:?} {curved} {copies} at {k}");
                        assert!(y[0].is_finite(), "{agg:?} {curved} {copies} at {k}");
                    }
                }
            }
        }
    }

    #[test]
    fn maximum_aggregation_sizes_from_the_terms_not_the_rules() {
        // 40 000 rules × 2 blocks: with Maximum only 3 terms × 2 implications remain
        let e = engine(SNorm::Maximum, true, 40_000 / 3, Integration::Exact);
        let need = crate::compile::sizing::exact_need(&e, 0).unwrap();
        assert_eq!(need.acts, 6);
        let mut many = e.build().unwrap();
        let mut one = engine(SNorm::Maximum, true, 1, Integration::Exact)
            .build()
            .unwrap();
        let (mut a, mut b) = ([0.0], [0.0]);
        for x in [0.1, 0.37, 0.5, 0.9] {
            many.evaluate(&[x], &mut a).unwrap();
            one.evaluate(&[x], &mut b).unwrap();
            assert_eq!(a, b, "at {x}");
        }
    }

    #[test]
    fn an_exact_integral_beyond_the_buffer_limit_is_a_build_error() {
        let e = engine(SNorm::AlgebraicSum, true, 2_000, Integration::Exact);
        match e.build() {
            Err(FuzzyError::InvalidOutput { variable, message }) => {
                assert_eq!(variable, "y");
                assert!(message.contains("12000 activations"), "{message}");
                assert!(message.contains("AlgebraicSum"), "{message}");
                assert!(
                    message.contains("more than the 4194304 supported"),
                    "{message}"
                );
            }
            other => panic!("{:?}", other.map(|_| String::from("built"))),
        }
        // sampled integrations need no buffer
        for integration in [Integration::Midpoint, Integration::Endpoints] {
            let mut s = engine(SNorm::AlgebraicSum, true, 2_000, integration)
                .build()
                .unwrap();
            let mut y = [0.0];
            s.evaluate(&[0.3], &mut y).unwrap();
            assert!(y[0].is_finite());
        }
    }
}
