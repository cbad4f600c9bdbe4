//! From an [`Engine`] (plain data) to what a [`System`](crate::System) evaluates: the compile
//! step, run once by [`Engine::build`](crate::Engine::build).
//!
//! 1. **Validation** ([`Engine::validate`]): every name, range, term parameter, operator and
//!    rule reference is checked, so that evaluation needs no checks that could fail.
//! 2. **Name resolution**: `Function` terms bind their variable names to input and output
//!    indices.
//! 3. **Fuzzification** (`nonzero`): per input, which terms can be nonzero on each
//!    interval between their support ends, so that evaluation skips the others.
//! 4. **Antecedents** become programs over a table of input memberships
//!    (`antecedent`); blocks of plain rules are flattened (`flat`).
//! 5. **Term pieces**: the terms of a piecewise-linear output are cut at the union of their
//!    breakpoints and tabulated as `(value, slope)` per piece, so that evaluation reads the
//!    straight pieces instead of sampling terms.
//! 6. **Affine images** (`alias`): an output whose terms and conclusions are an affine
//!    (or mirrored) image of an earlier output's takes that output's centroid, mapped.
//! 7. **Buffer sizing** (`sizing`): how many activations each output can receive, and how
//!    much the exact integrator can need at once, bounded from the rules; every buffer is
//!    allocated here, with that capacity, and never grows.

pub(crate) mod alias;
pub(crate) mod antecedent;
pub(crate) mod flat;
pub(crate) mod nonzero;
pub(crate) mod sizing;
mod validate;

use alloc::string::String;
use alloc::vec::Vec;

use crate::defuzz::PlTable;
use crate::error::FuzzyError;
use crate::model::engine::Engine;
use crate::term::TermKind;
use antecedent::{Op, Program};

/// A validated engine with everything evaluation reads but never changes.
#[derive(Debug, Clone)]
pub(crate) struct Compiled {
    /// the engine, with its `Function` terms bound
    pub engine: Engine,
    /// slot of input `i`'s first term in the membership table
    pub offsets: Vec<usize>,
    /// size of the membership table (terms of all inputs)
    pub memberships: usize,
    /// per input, which of its terms can be nonzero where (`nonzero`)
    pub places: Vec<Option<nonzero::Places>>,
    /// per block and rule, how its antecedent is evaluated
    pub programs: Vec<Vec<Program>>,
    /// all postfix code, contiguous (`programs` hold ranges into it)
    pub code: Vec<Op>,
    /// per block, its flat form if it has one ([`flat`])
    pub flat: Vec<Option<flat::FlatBlock>>,
    /// per output, the most conclusions one evaluation can fire about it
    pub activations: Vec<usize>,
    /// most rules in one block
    pub max_rules: usize,
    /// per output, the straight pieces of its terms (exact integration of piecewise-linear
    /// terms only)
    pub tables: Vec<Option<PlTable>>,
    /// per output, the earlier output whose centroid it is an affine image of (`alias`)
    pub aliases: Vec<Option<alias::Alias>>,
    /// sizes of the exact integrator's buffers: activations, points, cuts, terms of the
    /// largest tabulated output
    pub scratch: (usize, usize, usize, usize),
}

impl Compiled {
    /// Validates `engine` and compiles it.
    pub(crate) fn new(engine: Engine) -> Result<Compiled, FuzzyError> {
        Compiled::with_images(engine, true)
    }

    /// Validates `engine` and compiles it; with `images`, outputs that are affine images of
    /// an earlier one take its centroid, mapped (`alias`).
    pub(crate) fn with_images(mut engine: Engine, images: bool) -> Result<Compiled, FuzzyError> {
        engine.validate()?;
        let in_names: Vec<String> = engine.inputs.iter().map(|v| v.name.clone()).collect();
        let out_names: Vec<String> = engine.outputs.iter().map(|v| v.name.clone()).collect();
        let ins: Vec<&str> = in_names.iter().map(|s| s.as_str()).collect();
        let outs: Vec<&str> = out_names.iter().map(|s| s.as_str()).collect();
        for t in engine
            .inputs
            .iter_mut()
            .flat_map(|v| v.terms.iter_mut())
            .chain(engine.outputs.iter_mut().flat_map(|v| v.terms.iter_mut()))
        {
            if let TermKind::Function { formula } = &mut t.kind {
                formula.bind(&ins, &outs)?;
            }
        }
        let mut activations = alloc::vec![0usize; engine.outputs.len()];
        let mut max_rules = 0;
        for b in &engine.rule_blocks {
            max_rules = max_rules.max(b.rules.len());
            for c in b.rules.iter().flat_map(|r| &r.consequent) {
                if let Some(n) = activations.get_mut(c.output) {
                    *n += 1;
                }
            }
        }
        let mut offsets = Vec::with_capacity(engine.inputs.len());
        let mut memberships = 0;
        for v in &engine.inputs {
            offsets.push(memberships);
            memberships += v.terms.len();
        }
        let (programs, code) = antecedent::programs(&engine.rule_blocks, &offsets);
        let aliases = if images {
            alias::aliases(&engine)
        } else {
            alloc::vec![None; engine.outputs.len()]
        };
        // an output mapped from another's centroid needs its own activations only if a
        // proposition could read them (a program that is not all input slots)
        let unread = !programs.iter().flatten().any(|p| match *p {
            Program::Tree => true,
            Program::Code(start, end) => code
                .get(start..end)
                .is_none_or(|ops| ops.iter().any(|op| matches!(op, Op::Prop(_)))),
            _ => false,
        });
        let drop: Vec<bool> = aliases.iter().map(|a| unread && a.is_some()).collect();
        let flat = engine
            .rule_blocks
            .iter()
            .zip(&programs)
            .map(|(b, p)| flat::flatten(&engine, b, p, &drop))
            .collect();
        let (mut acts, mut points, mut cuts) = (0usize, 2usize, 2usize);
        for j in 0..engine.outputs.len() {
            if let Some(n) = sizing::exact_need(&engine, j) {
                acts = acts.max(n.acts);
                points = points.max(n.points);
                cuts = cuts.max(n.cuts);
            }
        }
        let tables: Vec<Option<PlTable>> = engine
            .outputs
            .iter()
            .map(|v| {
                if v.defuzzifier.is_exact() {
                    PlTable::new(&v.terms, v.min, v.max)
                } else {
                    None
                }
            })
            .collect();
        let terms = engine
            .outputs
            .iter()
            .zip(&tables)
            .filter(|(_, t)| t.is_some())
            .map(|(v, _)| v.terms.len())
            .max()
            .unwrap_or(0);
        let places = engine
            .inputs
            .iter()
            .map(|v| nonzero::Places::new(&v.terms))
            .collect();
        Ok(Compiled {
            places,
            aliases,
            engine,
            offsets,
            memberships,
            programs,
            code,
            flat,
            activations,
            max_rules,
            tables,
            scratch: (acts, points, cuts, terms),
        })
    }
}
