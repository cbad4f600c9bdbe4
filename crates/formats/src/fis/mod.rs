//! MATLAB Fuzzy Logic Toolbox FIS files: reader and writer.
//!
//! A FIS file has a `[System]` section (name, type, the methods `AndMethod`, `OrMethod`,
//! `ImpMethod`, `AggMethod`, `DefuzzMethod`), one `[InputK]`/`[OutputK]` section per variable
//! (`Name`, `Range=[min max]`, `NumMFs`, `MFk='name':'type',[parameters]`) and a `[Rules]`
//! section with one rule a line:
//!
//! ```text
//! 1 2, 1 3 (1) : 1
//! ```
//!
//! the term index (1-based) of every input, then of every output, the weight in parentheses,
//! and the connective (`1` AND, `2` OR). `0` means "this variable does not take part", a
//! negative index negates the proposition, and (fuzzylite's extension, also Octave's) a
//! fractional part adds a hedge: `.05` somewhat, `.2` very, `.3` extremely, `.4` very very,
//! `.01` seldom, `.99` any.
//!
//! Membership functions and their MATLAB parameter order: `trimf [a b c]`, `trapmf [a b c d]`,
//! `gaussmf [σ c]`, `gauss2mf [σ1 c1 σ2 c2]`, `gbellmf [a b c]` (width, slope, centre),
//! `sigmf [a c]` (slope, inflection), `dsigmf`/`psigmf [a1 c1 a2 c2]`, `smf`/`zmf [a b]`,
//! `pimf [a b c d]`, `constant [c]`, `linear [c1 … cn c0]`; fuzzylite's extensions `rampmf`,
//! `rectmf`, `spikemf`, `cosinemf`, `concavemf`, `binarymf`, `discretemf [x1 y1 x2 y2 …]`
//! and `function [formula]` are read and written too. A trailing extra parameter is the
//! term's height (fuzzylite's convention).
//!
//! The file has one set of methods for the whole system. Reading assigns them to every rule
//! block; an output whose terms are all `constant`/`linear`/`function` (Takagi–Sugeno), or any
//! output when `DefuzzMethod` is `wtaver`/`wtsum`, gets the weighted defuzzifier and no
//! aggregation; the others get `DefuzzMethod` (the centroid is computed exactly) and
//! `AggMethod`. Comment lines `# RuleBlock NAME` in `[Rules]` (written by fuzzylite and by
//! this crate when there are several blocks) split the rules into named blocks.
//!
//! Besides MATLAB's keys, fuzzylite's `Enabled`, `Default`, `LockPrevious` and `LockRange`
//! (outputs) are read and written, the last also on inputs (this crate's extension); writers
//! emit them only when they differ from the defaults (enabled, NaN, unlocked). Constant
//! expressions such as `[-pi/4 pi/4]` are evaluated, and the zero padding of old MATLAB files
//! (`[0.2 0.5 0 0]` for a `gaussmf`) is dropped. A rule whose inputs are all `0` is always
//! true for AND (`x is any`) and always false for OR, as in MATLAB.

mod codes;
mod defuzzifier;
mod read;
mod types;
mod write;

pub(crate) use read::read;
pub(crate) use write::write;

use fractrack_fuzzy::{OutputVariable, SNorm, TNorm};

use crate::Format;

const FORMAT: Format = Format::Fis;

/// MATLAB/fuzzylite name of a T-norm.
fn tnorm_name(t: TNorm) -> &'static str {
    match t {
        TNorm::Minimum => "min",
        TNorm::AlgebraicProduct => "prod",
        TNorm::BoundedDifference => "bounded_difference",
        TNorm::DrasticProduct => "drastic_product",
        TNorm::EinsteinProduct => "einstein_product",
        TNorm::HamacherProduct => "hamacher_product",
        TNorm::NilpotentMinimum => "nilpotent_minimum",
    }
}

/// MATLAB/fuzzylite name of an S-norm.
fn snorm_name(s: SNorm) -> &'static str {
    match s {
        SNorm::Maximum => "max",
        SNorm::AlgebraicSum => "probor",
        SNorm::BoundedSum => "bounded_sum",
        SNorm::DrasticSum => "drastic_sum",
        SNorm::EinsteinSum => "einstein_sum",
        SNorm::HamacherSum => "hamacher_sum",
        SNorm::NormalizedSum => "normalized_sum",
        SNorm::NilpotentMaximum => "nilpotent_maximum",
        SNorm::UnboundedSum => "sum",
    }
}

/// Whether every term of `v` is a Takagi–Sugeno kind (what FIS infers a weighted output from).
fn is_sugeno_output(v: &OutputVariable) -> bool {
    !v.terms.is_empty() && v.terms.iter().all(|t| t.kind.is_takagi_sugeno())
}
