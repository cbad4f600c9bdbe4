//! fuzzylite Language (FLL): reader and writer.
//!
//! An FLL file is a list of `key: value` lines. `Engine:`, `InputVariable:`,
//! `OutputVariable:` and `RuleBlock:` open a section (their value is the name); the other keys
//! are properties of the current section (indentation is customary but not significant).
//! `#` starts a comment. Properties:
//!
//! | section         | keys |
//! |-----------------|------|
//! | Engine          | `description` |
//! | InputVariable   | `description`, `enabled`, `range`, `lock-range`, `term` |
//! | OutputVariable  | the above, `aggregation` (old name `accumulation`), `defuzzifier`, `default`, `lock-previous` (old `lock-valid`) |
//! | RuleBlock       | `description`, `enabled`, `conjunction`, `disjunction`, `implication`, `activation`, `rule` |
//!
//! A term is `term: NAME CLASS PARAMETERS…` with an optional trailing height, or
//! `term: NAME Function FORMULA`. Norms are fuzzylite class names or `none`.

mod defuzzifier;
mod read;
mod write;

pub(crate) use read::read;
pub(crate) use write::{term_text, unique_term_names, write};

use crate::Format;

const FORMAT: Format = Format::Fll;
