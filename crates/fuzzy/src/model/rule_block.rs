//! A block of rules sharing operators (fuzzylite's `RuleBlock`), and how it selects the
//! rules that fire ([`Activation`]).

use alloc::format;
use alloc::string::{String, ToString};
use alloc::vec::Vec;

use crate::error::FuzzyError;
use crate::model::rule::Rule;
use crate::norm::{SNorm, TNorm};

/// How a rule block selects the rules that fire (fuzzylite's activation methods).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Activation {
    /// Every rule with a positive degree fires.
    General,
    /// The first `count` rules (in order) whose degree is ≥ `threshold` (and positive).
    First {
        /// how many rules
        count: usize,
        /// minimum degree
        threshold: f64,
    },
    /// The last `count` rules whose degree is ≥ `threshold` (and positive).
    Last {
        /// how many rules
        count: usize,
        /// minimum degree
        threshold: f64,
    },
    /// The `count` rules with the highest positive degrees.
    Highest {
        /// how many rules
        count: usize,
    },
    /// The `count` rules with the lowest positive degrees.
    Lowest {
        /// how many rules
        count: usize,
    },
    /// Every rule fires with its degree divided by the sum of all degrees.
    Proportional,
    /// Rules whose degree compares to `value` as `comparison` says.
    Threshold {
        /// the comparison
        comparison: Comparison,
        /// the threshold
        value: f64,
    },
}

/// Comparison of the [`Activation::Threshold`] method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Comparison {
    /// `<`
    LessThan,
    /// `<=`
    LessThanOrEqualTo,
    /// `==`
    EqualTo,
    /// `!=`
    NotEqualTo,
    /// `>=`
    GreaterThanOrEqualTo,
    /// `>`
    GreaterThan,
}

impl Comparison {
    /// The operator text (`<`, `<=`, `==`, `!=`, `>=`, `>`).
    pub fn operator(self) -> &'static str {
        match self {
            Comparison::LessThan => "<",
            Comparison::LessThanOrEqualTo => "<=",
            Comparison::EqualTo => "==",
            Comparison::NotEqualTo => "!=",
            Comparison::GreaterThanOrEqualTo => ">=",
            Comparison::GreaterThan => ">",
        }
    }

    /// Parses the operator text.
    pub fn from_operator(s: &str) -> Option<Comparison> {
        [
            Comparison::LessThan,
            Comparison::LessThanOrEqualTo,
            Comparison::EqualTo,
            Comparison::NotEqualTo,
            Comparison::GreaterThanOrEqualTo,
            Comparison::GreaterThan,
        ]
        .into_iter()
        .find(|c| c.operator() == s)
    }
}

impl Activation {
    /// fuzzylite's class name.
    pub fn fuzzylite_name(&self) -> &'static str {
        match self {
            Activation::General => "General",
            Activation::First { .. } => "First",
            Activation::Last { .. } => "Last",
            Activation::Highest { .. } => "Highest",
            Activation::Lowest { .. } => "Lowest",
            Activation::Proportional => "Proportional",
            Activation::Threshold { .. } => "Threshold",
        }
    }

    /// fuzzylite's parameter text (`""`, `"1 0.000"`, `"> 0.500"` …) as FLL writes it after
    /// the class name.
    pub fn fuzzylite_parameters(&self) -> String {
        match *self {
            Activation::General | Activation::Proportional => String::new(),
            Activation::First { count, threshold } | Activation::Last { count, threshold } => {
                format!("{count} {threshold}")
            }
            Activation::Highest { count } | Activation::Lowest { count } => format!("{count}"),
            Activation::Threshold { comparison, value } => {
                format!("{} {value}", comparison.operator())
            }
        }
    }

    /// Builds an activation from fuzzylite's class name and its whitespace-separated
    /// parameters (defaults as fuzzylite: First/Last 1 rule threshold 0, Highest/Lowest 1,
    /// Threshold `>= 0`).
    pub fn from_fuzzylite(class: &str, parameters: &str) -> Result<Activation, FuzzyError> {
        let p: Vec<&str> = parameters.split_whitespace().collect();
        let bad = |name: &str| FuzzyError::UnknownName {
            what: "activation parameter",
            name: format!("{class} {name}"),
        };
        let count = |k: usize| -> Result<usize, FuzzyError> {
            p.get(k)
                .map_or(Ok(1), |s| s.parse::<usize>().map_err(|_| bad(s)))
        };
        let num = |k: usize| -> Result<f64, FuzzyError> {
            p.get(k)
                .map_or(Ok(0.0), |s| s.parse::<f64>().map_err(|_| bad(s)))
        };
        Ok(match class {
            "General" => Activation::General,
            "Proportional" => Activation::Proportional,
            "First" => Activation::First {
                count: count(0)?,
                threshold: num(1)?,
            },
            "Last" => Activation::Last {
                count: count(0)?,
                threshold: num(1)?,
            },
            "Highest" => Activation::Highest { count: count(0)? },
            "Lowest" => Activation::Lowest { count: count(0)? },
            "Threshold" => {
                let comparison = match p.first() {
                    None => Comparison::GreaterThanOrEqualTo,
                    Some(s) => Comparison::from_operator(s).ok_or_else(|| bad(s))?,
                };
                Activation::Threshold {
                    comparison,
                    value: num(1)?,
                }
            }
            _ => {
                return Err(FuzzyError::UnknownName {
                    what: "activation",
                    name: class.to_string(),
                });
            }
        })
    }
}

/// A block of rules sharing operators (fuzzylite's `RuleBlock`).
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBlock {
    /// Name (may be empty).
    pub name: String,
    /// Free text.
    pub description: String,
    /// A disabled block is skipped.
    pub enabled: bool,
    /// T-norm for `and` (`None`: fuzzylite's `none`; then rules may not use `and`).
    pub conjunction: Option<TNorm>,
    /// S-norm for `or`.
    pub disjunction: Option<SNorm>,
    /// T-norm that applies a rule's degree to its consequent terms (Mamdani). `None` is fine
    /// for Takagi–Sugeno/Tsukamoto outputs, which read the degree directly.
    pub implication: Option<TNorm>,
    /// Which rules fire.
    pub activation: Activation,
    /// The rules.
    pub rules: Vec<Rule>,
}

impl RuleBlock {
    /// An enabled block with the given operators, `General` activation and no rules.
    pub fn new(
        name: impl Into<String>,
        conjunction: Option<TNorm>,
        disjunction: Option<SNorm>,
        implication: Option<TNorm>,
    ) -> RuleBlock {
        RuleBlock {
            name: name.into(),
            description: String::new(),
            enabled: true,
            conjunction,
            disjunction,
            implication,
            activation: Activation::General,
            rules: Vec::new(),
        }
    }

    /// A Mamdani block: AND = min, OR = max, implication = min.
    pub fn mamdani(name: impl Into<String>) -> RuleBlock {
        RuleBlock::new(
            name,
            Some(TNorm::Minimum),
            Some(SNorm::Maximum),
            Some(TNorm::Minimum),
        )
    }
}
