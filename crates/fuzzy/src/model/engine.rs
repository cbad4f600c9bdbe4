//! [`Engine`]: a fuzzy system as plain data (fuzzylite's `Engine`).
//!
//! It mirrors fuzzylite's object model (and so the FLL file format) field for field, so that
//! readers and writers of FLL, MATLAB FIS and FCL can fill and read it directly. An `Engine`
//! is plain data; [`Engine::build`] (in [`crate::compile`]) validates it and compiles it into
//! a [`System`](crate::System) that evaluates without allocating.

use alloc::string::{String, ToString};
use alloc::vec::Vec;

use crate::error::FuzzyError;
use crate::model::rule::Rule;
use crate::model::rule_block::RuleBlock;
use crate::model::variable::{InputVariable, OutputVariable};

/// A fuzzy inference system (fuzzylite's `Engine`).
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// The system's name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Input variables, in order: `evaluate`'s `inputs[i]` is `inputs[i]`'s value.
    pub inputs: Vec<InputVariable>,
    /// Output variables, in order: `evaluate` writes `outputs[j]`.
    pub outputs: Vec<OutputVariable>,
    /// Rule blocks, evaluated in order.
    pub rule_blocks: Vec<RuleBlock>,
    /// A rule fires only if its activation degree exceeds this, in `[0, 1)`. The default 0
    /// fires every rule with a positive degree (exact); fuzzylite fires only above its
    /// tolerance, [`FUZZYLITE_EPSILON`](crate::FUZZYLITE_EPSILON) = 1e-6 (`Op::isGt(degree, 0)`),
    /// which can matter only when a degree in (0, 1e-6] is an output's only activation.
    pub firing_threshold: f64,
}

impl Default for Engine {
    fn default() -> Self {
        Engine::new("")
    }
}

impl Engine {
    /// An empty engine (firing threshold 0: every rule with a positive degree fires).
    pub fn new(name: impl Into<String>) -> Engine {
        Engine {
            name: name.into(),
            description: String::new(),
            inputs: Vec::new(),
            outputs: Vec::new(),
            rule_blocks: Vec::new(),
            firing_threshold: 0.0,
        }
    }

    /// Parses `text` as a rule against this engine's variables and appends it to rule block
    /// `block` (which must exist).
    pub fn add_rule(&mut self, block: usize, text: &str) -> Result<(), FuzzyError> {
        let rule = Rule::parse(text, &self.inputs, &self.outputs)
            .map_err(|e| e.in_block(self.rule_blocks.get(block).map_or("", |b| b.name.as_str())))?;
        let n = self.rule_blocks.len();
        let Some(b) = self.rule_blocks.get_mut(block) else {
            return Err(FuzzyError::IndexOutOfBounds {
                block: String::new(),
                rule: 0,
                what: "rule block".to_string(),
                index: block,
                len: n,
            });
        };
        b.rules.push(rule);
        Ok(())
    }

    /// The index of the input variable called `name`.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|v| v.name == name)
    }

    /// The index of the output variable called `name`.
    pub fn output_index(&self, name: &str) -> Option<usize> {
        self.outputs.iter().position(|v| v.name == name)
    }

    /// The text of rule `rule` of block `block` (see [`Rule::to_text`]).
    pub fn rule_text(&self, block: usize, rule: usize) -> Option<String> {
        let r = self.rule_blocks.get(block)?.rules.get(rule)?;
        Some(r.to_text(&self.inputs, &self.outputs))
    }
}
