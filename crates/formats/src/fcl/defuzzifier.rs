//! FCL's `METHOD`, read and written, and the defaults that depend on it: the one place of the
//! format that knows the defuzzifiers.

use crate::prelude::*;

use fractrack_fuzzy::{
    DEFAULT_RESOLUTION, Defuzzifier, IntegralRule, Integration, MAX_RESOLUTION, OutputVariable,
    SNorm, WeightedKind,
};

use crate::context::Context;
use crate::error::FormatError;

/// The defuzzifier of `METHOD : value` on line `n` (`value` after the colon): a method code
/// and an optional resolution (an extension).
pub(super) fn parse(
    cx: &Context<'_>,
    n: usize,
    col: usize,
    value: &str,
) -> Result<Defuzzifier, FormatError> {
    let (code, arg) = match value.split_once(char::is_whitespace) {
        Some((a, b)) => (a, Some(b.trim())),
        None => (value, None),
    };
    let resolution = match arg {
        None => None,
        Some(a) => Some(
            a.parse::<usize>()
                .ok()
                .filter(|r| (1..=MAX_RESOLUTION).contains(r))
                .ok_or_else(|| {
                    cx.syntax(
                        n,
                        col,
                        &format!("an integer resolution from 1 to {MAX_RESOLUTION}"),
                        a,
                    )
                })?,
        ),
    };
    let class = match code.to_ascii_uppercase().as_str() {
        "COG" => "Centroid",
        "COA" => "Bisector",
        "LM" => "SmallestOfMaximum",
        "RM" => "LargestOfMaximum",
        "MM" => "MeanOfMaximum",
        "COGS" => "WeightedAverage",
        "COGSS" => "WeightedSum",
        _ => return Err(cx.syntax(n, col, "COG, COA, LM, RM, MM, COGS or COGSS", code)),
    };
    Defuzzifier::from_fuzzylite(class, resolution, None).map_err(|e| cx.engine(n, e))
}

/// The text after `METHOD : `. The resolution matters only to sampled defuzzifiers; it is
/// written (an extension: fuzzylite's reader accepts only the bare keyword) only when not
/// fuzzylite's default.
pub(super) fn text(d: &Defuzzifier) -> String {
    let method = match d {
        Defuzzifier::Integral { rule, .. } => match rule {
            IntegralRule::Centroid => "COG",
            IntegralRule::Bisector => "COA",
            IntegralRule::SmallestOfMaximum => "LM",
            IntegralRule::LargestOfMaximum => "RM",
            IntegralRule::MeanOfMaximum => "MM",
        },
        Defuzzifier::WeightedAverage(_) => "COGS",
        Defuzzifier::WeightedSum(_) => "COGSS",
    };
    let sampled = match *d {
        Defuzzifier::Integral {
            rule: IntegralRule::Centroid,
            integration,
            ..
        } => integration != Integration::Exact,
        d => d.is_integral(),
    };
    match d.resolution() {
        Some(r) if sampled && r != DEFAULT_RESOLUTION => format!("{method} {r}"),
        _ => method.to_string(),
    }
}

/// The defaults of an output once its block is read: without `METHOD`, an output whose terms
/// are all Takagi–Sugeno kinds is a weighted average; without `ACCU` in its `DEFUZZIFY`
/// block, an integrating output aggregates with `block_accu`, the `ACCU` of the first rule
/// block that has one (the standard's place), else with MAX.
pub(super) fn defaults(
    v: &mut OutputVariable,
    method_set: bool,
    accu_set: bool,
    block_accu: Option<Option<SNorm>>,
) {
    let ts = !v.terms.is_empty() && v.terms.iter().all(|t| t.kind.is_takagi_sugeno());
    if !method_set && ts {
        v.defuzzifier = Defuzzifier::WeightedAverage(WeightedKind::Automatic);
    }
    if !accu_set && v.defuzzifier.is_integral() {
        v.aggregation = block_accu.unwrap_or(Some(SNorm::Maximum));
    }
}
