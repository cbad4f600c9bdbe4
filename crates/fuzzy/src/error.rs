//! The crate's error type.

use alloc::format;
use alloc::string::{String, ToString};
use fractrack_fractional::number;

/// `text`, cut after its first `keep` characters with `…` appended when longer: error
/// messages quote rules and formulas, which may be megabytes long.
pub(crate) fn excerpt(text: &str, keep: usize) -> String {
    match text.char_indices().nth(keep) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_string(),
    }
}

/// Everything that can go wrong when building or evaluating a fuzzy system.
///
/// Build-time variants name the variable, term, rule block or rule and the bad value;
/// evaluation-time variants ([`FuzzyError::NanInput`], [`FuzzyError::InputCount`],
/// [`FuzzyError::OutputCount`]) carry only indices and numbers, so that evaluation never
/// allocates, not even on the error path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FuzzyError {
    /// A variable or term has an empty name, or a name that is not a valid identifier.
    #[error("invalid name {name:?} for {what}: {reason}")]
    InvalidName {
        /// what was named ("input variable", "term of variable `x`"…)
        what: String,
        /// the offending name
        name: String,
        /// why it is not valid
        reason: &'static str,
    },
    /// Two variables (inputs or outputs) share a name.
    #[error("duplicate variable name `{name}`")]
    DuplicateVariable {
        /// the repeated name
        name: String,
    },
    /// A rule names a term its variable does not have, and the variable has two terms of
    /// one name (a misspelt or duplicated definition is the likely cause). Duplicate term
    /// names are otherwise accepted, as fuzzylite and MATLAB do (a rule naming one resolves to
    /// the first).
    #[error(
        "variable `{variable}` has duplicate terms named `{duplicate}`, and no term `{term}` \
         that a rule names"
    )]
    DuplicateTerm {
        /// the variable
        variable: String,
        /// the name that two of its terms share
        duplicate: String,
        /// the term name the rule asked for
        term: String,
    },
    /// A variable's range is not `min ≤ max` (or is NaN).
    #[error("variable `{variable}`: invalid range [{}, {}] (need min ≤ max, not NaN)", number(*.min), number(*.max))]
    InvalidRange {
        /// the variable
        variable: String,
        /// the declared minimum
        min: f64,
        /// the declared maximum
        max: f64,
    },
    /// A term parameter is invalid (NaN, wrong sign, unsorted…).
    #[error(
        "variable `{variable}`, term `{term}`: invalid parameter `{parameter}` = {}: {reason}", number(*.value))]
    InvalidParameter {
        /// the variable
        variable: String,
        /// the term
        term: String,
        /// the parameter's name
        parameter: &'static str,
        /// its value
        value: f64,
        /// what is required of it
        reason: &'static str,
    },
    /// A term needs a different number of parameters.
    #[error("term kind `{kind}` needs {expected} parameters, got {found}")]
    ParameterCount {
        /// fuzzylite's class name of the term kind
        kind: String,
        /// description of the accepted counts (e.g. "3 or 4 (height)")
        expected: &'static str,
        /// parameters given
        found: usize,
    },
    /// Unknown term kind, norm, hedge, activation or defuzzifier name.
    #[error("unknown {what} `{name}`")]
    UnknownName {
        /// what was looked up ("term kind", "T-norm"…)
        what: &'static str,
        /// the name given
        name: String,
    },
    /// A `Linear` term's coefficients do not match the number of input variables.
    #[error(
        "variable `{variable}`, term `{term}`: Linear needs {inputs} coefficients (one per input) \
         or {inputs}+1 (plus a constant), got {found}"
    )]
    LinearCoefficients {
        /// the output variable
        variable: String,
        /// the term
        term: String,
        /// the number of input variables
        inputs: usize,
        /// the number of coefficients given
        found: usize,
    },
    /// A `Function` term's formula does not parse or names an unknown variable.
    #[error("formula `{formula}`: {message}")]
    Formula {
        /// the formula text
        formula: String,
        /// what is wrong, with the position
        message: String,
    },
    /// A rule does not parse.
    #[error("rule block `{block}`, rule `{rule}`: {message}")]
    RuleSyntax {
        /// the rule block's name (may be empty)
        block: String,
        /// the rule's text
        rule: String,
        /// what was expected
        message: String,
    },
    /// A rule names a variable that does not exist.
    #[error("rule `{rule}`: unknown variable `{variable}`")]
    UnknownVariable {
        /// the rule's text
        rule: String,
        /// the name that was not found
        variable: String,
    },
    /// A rule names a term that its variable does not have.
    #[error("rule `{rule}`: variable `{variable}` has no term `{term}`")]
    UnknownTerm {
        /// the rule's text
        rule: String,
        /// the variable
        variable: String,
        /// the term name that was not found
        term: String,
    },
    /// A rule refers to a variable or term index out of bounds (structural construction).
    #[error("rule block `{block}`, rule {rule}: {what} index {index} out of bounds (have {len})")]
    IndexOutOfBounds {
        /// the rule block
        block: String,
        /// the rule's position in the block
        rule: usize,
        /// "input variable", "output variable", "term of `x`"
        what: String,
        /// the index
        index: usize,
        /// how many there are
        len: usize,
    },
    /// A rule uses `and`/`or`/implication but its rule block declares no such operator.
    #[error("rule block `{block}`, rule `{rule}`: uses {operator} but the block declares none")]
    MissingOperator {
        /// the rule block
        block: String,
        /// the rule's text
        rule: String,
        /// "conjunction", "disjunction" or "implication"
        operator: &'static str,
    },
    /// A rule's weight is not a finite number in `[0, ∞)`.
    #[error("rule block `{block}`, rule `{rule}`: invalid weight {}", number(*.weight))]
    InvalidWeight {
        /// the rule block
        block: String,
        /// the rule's text
        rule: String,
        /// the weight
        weight: f64,
    },
    /// An output variable cannot be defuzzified as configured.
    #[error("output variable `{variable}`: {message}")]
    InvalidOutput {
        /// the output variable
        variable: String,
        /// what is wrong
        message: String,
    },
    /// An integral defuzzifier's resolution (number of samples) is out of range.
    #[error(
        "output variable `{variable}`: invalid defuzzifier resolution {resolution} (need \
         {min} ≤ resolution ≤ {max})"
    )]
    InvalidResolution {
        /// the output variable
        variable: String,
        /// the resolution given
        resolution: usize,
        /// the smallest accepted (1; 2 for MATLAB's rule, which samples both ends)
        min: usize,
        /// the largest accepted, [`MAX_RESOLUTION`](crate::MAX_RESOLUTION)
        max: usize,
    },
    /// An activation method's parameter is invalid.
    #[error("rule block `{block}`: invalid activation parameter `{parameter}` = {}", number(*.value))]
    InvalidActivation {
        /// the rule block
        block: String,
        /// the parameter
        parameter: &'static str,
        /// its value
        value: f64,
    },
    /// An input value is NaN (evaluation).
    #[error("input {index} is NaN")]
    NanInput {
        /// the input variable's index (see `System::engine().inputs[index].name`)
        index: usize,
    },
    /// `evaluate` got a slice of inputs of the wrong length.
    #[error("expected {expected} input values, got {found}")]
    InputCount {
        /// the number of input variables
        expected: usize,
        /// the slice length given
        found: usize,
    },
    /// `evaluate` got a slice of outputs of the wrong length.
    #[error("expected room for {expected} output values, got {found}")]
    OutputCount {
        /// the number of output variables
        expected: usize,
        /// the slice length given
        found: usize,
    },
}

impl FuzzyError {
    /// The error with `block` as the rule block's name where the error has a block field
    /// that is empty ([`crate::Rule::parse`] knows no block: readers and
    /// [`crate::Engine::add_rule`] name it).
    pub fn in_block(self, block: &str) -> FuzzyError {
        match self {
            FuzzyError::RuleSyntax {
                block: b,
                rule,
                message,
            } if b.is_empty() => FuzzyError::RuleSyntax {
                block: block.to_string(),
                rule,
                message,
            },
            other => other,
        }
    }
}
