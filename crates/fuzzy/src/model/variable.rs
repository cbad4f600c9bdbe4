//! Input and output variables (fuzzylite's `InputVariable`, `OutputVariable`): a range and
//! its linguistic terms.

use alloc::string::String;
use alloc::vec::Vec;

use crate::model::defuzzifier::{DEFAULT_RESOLUTION, Defuzzifier};
use crate::norm::SNorm;
use crate::term::Term;

/// An input variable (fuzzylite's `InputVariable`).
#[derive(Debug, Clone, PartialEq)]
pub struct InputVariable {
    /// Identifier used in rules.
    pub name: String,
    /// Free text.
    pub description: String,
    /// A disabled input makes every proposition about it 0.
    pub enabled: bool,
    /// Range minimum (in the variable's unit).
    pub min: f64,
    /// Range maximum (in the variable's unit).
    pub max: f64,
    /// Clamp the value into `[min, max]` before evaluating (fuzzylite's `lock-range`).
    pub lock_range: bool,
    /// The terms. Names should be unique; duplicates are accepted (as fuzzylite and MATLAB
    /// do; fuzzylite's own examples have some), and a rule naming one resolves to the first.
    /// A rule naming a term that is missing from a variable with duplicates is a
    /// [`FuzzyError::DuplicateTerm`](crate::FuzzyError::DuplicateTerm).
    pub terms: Vec<Term>,
}

/// An output variable (fuzzylite's `OutputVariable`).
#[derive(Debug, Clone, PartialEq)]
pub struct OutputVariable {
    /// Identifier used in rules.
    pub name: String,
    /// Free text.
    pub description: String,
    /// A disabled output is not computed (it keeps its value).
    pub enabled: bool,
    /// Range minimum (in the variable's unit); integral defuzzifiers integrate over the range.
    pub min: f64,
    /// Range maximum.
    pub max: f64,
    /// Clamp the defuzzified value into `[min, max]` (fuzzylite's `lock-range`).
    pub lock_range: bool,
    /// S-norm that aggregates the activated terms (`None`: fuzzylite's `none`; then Mamdani
    /// integral defuzzifiers cannot be used, and weighted ones see each activation).
    pub aggregation: Option<SNorm>,
    /// How the fuzzy output becomes a number.
    pub defuzzifier: Defuzzifier,
    /// The value when no rule fired (NaN if none is declared).
    pub default_value: f64,
    /// When no rule fired, keep the previous (finite) value instead of the default.
    pub lock_previous: bool,
    /// The terms. Names should be unique; duplicates are accepted (as fuzzylite and MATLAB
    /// do; fuzzylite's own examples have some), and a rule naming one resolves to the first.
    /// A rule naming a term that is missing from a variable with duplicates is a
    /// [`FuzzyError::DuplicateTerm`](crate::FuzzyError::DuplicateTerm).
    pub terms: Vec<Term>,
}

impl InputVariable {
    /// An enabled input over `[min, max]` with no terms.
    pub fn new(name: impl Into<String>, min: f64, max: f64) -> InputVariable {
        InputVariable {
            name: name.into(),
            description: String::new(),
            enabled: true,
            min,
            max,
            lock_range: false,
            terms: Vec::new(),
        }
    }

    /// Adds a term (builder style).
    pub fn with_term(mut self, term: Term) -> InputVariable {
        self.terms.push(term);
        self
    }
}

impl OutputVariable {
    /// An enabled output over `[min, max]`: aggregation `Maximum`, exact centroid, default
    /// NaN, no locks, no terms.
    pub fn new(name: impl Into<String>, min: f64, max: f64) -> OutputVariable {
        OutputVariable {
            name: name.into(),
            description: String::new(),
            enabled: true,
            min,
            max,
            lock_range: false,
            aggregation: Some(SNorm::Maximum),
            defuzzifier: Defuzzifier::centroid(DEFAULT_RESOLUTION),
            default_value: f64::NAN,
            lock_previous: false,
            terms: Vec::new(),
        }
    }

    /// Adds a term (builder style).
    pub fn with_term(mut self, term: Term) -> OutputVariable {
        self.terms.push(term);
        self
    }

    /// Sets the defuzzifier (builder style).
    pub fn with_defuzzifier(mut self, defuzzifier: Defuzzifier) -> OutputVariable {
        self.defuzzifier = defuzzifier;
        self
    }

    /// Sets the aggregation (builder style).
    pub fn with_aggregation(mut self, aggregation: Option<SNorm>) -> OutputVariable {
        self.aggregation = aggregation;
        self
    }

    /// Sets the default value (builder style).
    pub fn with_default(mut self, value: f64) -> OutputVariable {
        self.default_value = value;
        self
    }
}
