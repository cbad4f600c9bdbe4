//! IEC 61131-7 Fuzzy Control Language (FCL): reader and writer.
//!
//! ```text
//! FUNCTION_BLOCK dimmer
//! VAR_INPUT  ambient : REAL; END_VAR
//! VAR_OUTPUT power : REAL; END_VAR
//! FUZZIFY ambient
//!   RANGE := (0 .. 1);
//!   TERM DARK := (0, 1) (0.25, 1) (0.5, 0);     (* the standard's point list *)
//!   TERM BRIGHT := Triangle 0.5 0.75 1;         (* fuzzylite's notation *)
//! END_FUZZIFY
//! DEFUZZIFY power
//!   TERM LOW := Triangle 0 0.25 0.5;
//!   TERM HIGH := Triangle 0.5 0.75 1;
//!   METHOD : COG;  ACCU : MAX;  DEFAULT := nan;
//! END_DEFUZZIFY
//! RULEBLOCK rules
//!   AND : MIN;  ACT : MIN;
//!   RULE 1 : IF ambient IS DARK THEN power IS HIGH;
//! END_RULEBLOCK
//! END_FUNCTION_BLOCK
//! ```
//!
//! A point list `(x1, μ1) (x2, μ2) …` is a piecewise-linear term (linear between the points,
//! constant beyond the first and the last): read as the triangle or trapezoid it draws when it
//! draws one exactly (see `fcl/points.rs`), else as fuzzylite's `Discrete`; a bare number is a
//! singleton (`Constant`); otherwise a term is a fuzzylite class name and its parameters. The
//! writer writes point lists for the terms that have one (triangles, trapezoids and their
//! shoulders, `Discrete`), so that other FCL tools read them, and fuzzylite's notation for
//! the others. `METHOD`:
//! `COG` (centroid, computed exactly), `COA` (bisector), `LM`/`RM`/`MM` (smallest, largest,
//! mean of maximum), `COGS` (weighted average of singletons), `COGSS` (weighted sum). Operator
//! keywords: T-norms `MIN PROD BDIF DPROD EPROD HPROD NMIN`, S-norms
//! `MAX ASUM BSUM NSUM DSUM ESUM HSUM NMAX SUM`, and `NONE`. `ACCU` may sit in the
//! `DEFUZZIFY` block (fuzzylite) or in the `RULEBLOCK` (the standard). Without `RANGE`, a
//! variable's range is the hull of its terms' supports. Keywords are case-insensitive, rules
//! too (`IF x IS NOT a THEN y IS b WITH 0.5`). Comments: `(* … *)`, `//`, `#`.

mod defuzzifier;
mod points;
mod read;
mod write;

pub(crate) use read::read;
pub(crate) use write::write;

use fractrack_fuzzy::{SNorm, TNorm};

use crate::Format;

const FORMAT: Format = Format::Fcl;

/// The standard's keyword of a T-norm.
fn tnorm_code(t: TNorm) -> &'static str {
    match t {
        TNorm::Minimum => "MIN",
        TNorm::AlgebraicProduct => "PROD",
        TNorm::BoundedDifference => "BDIF",
        TNorm::DrasticProduct => "DPROD",
        TNorm::EinsteinProduct => "EPROD",
        TNorm::HamacherProduct => "HPROD",
        TNorm::NilpotentMinimum => "NMIN",
    }
}

/// The standard's keyword of an S-norm.
fn snorm_code(s: SNorm) -> &'static str {
    match s {
        SNorm::Maximum => "MAX",
        SNorm::AlgebraicSum => "ASUM",
        SNorm::BoundedSum => "BSUM",
        SNorm::NormalizedSum => "NSUM",
        SNorm::DrasticSum => "DSUM",
        SNorm::EinsteinSum => "ESUM",
        SNorm::HamacherSum => "HSUM",
        SNorm::NilpotentMaximum => "NMAX",
        SNorm::UnboundedSum => "SUM",
    }
}
