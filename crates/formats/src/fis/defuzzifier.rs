//! FIS's `DefuzzMethod`, read and written: the one place of the format that knows the
//! defuzzifiers. FIS has one method for the whole system; which outputs are weighted follows
//! from their terms (Takagi–Sugeno kinds) or from `wtaver`/`wtsum`.

use crate::prelude::*;

use fractrack_fuzzy::{Defuzzifier, Engine, IntegralRule, OutputVariable, SNorm, WeightedKind};

use super::{FORMAT, is_sugeno_output};
use crate::context::{Context, unrepresentable};
use crate::error::FormatError;

/// Gives every output its defuzzifier from `DefuzzMethod` (line, value; absent: `centroid`):
/// a Takagi–Sugeno output, or any output when the method is `wtaver`/`wtsum`, gets the
/// weighted defuzzifier and no aggregation, the others the integral one and `aggregation`.
/// Returns whether some output integrates.
pub(super) fn assign(
    cx: &Context<'_>,
    method: &Option<(usize, String)>,
    outputs: &mut [OutputVariable],
    aggregation: Option<SNorm>,
) -> Result<bool, FormatError> {
    let (dn, dname) = method.clone().unwrap_or((0, "centroid".to_string()));
    let integral = match dname.as_str() {
        "centroid" => Some("Centroid"),
        "bisector" => Some("Bisector"),
        "mom" => Some("MeanOfMaximum"),
        "som" => Some("SmallestOfMaximum"),
        "lom" => Some("LargestOfMaximum"),
        "wtaver" | "wtsum" => None,
        other => {
            return Err(cx.invalid(
                dn,
                format!(
                    "DefuzzMethod `{other}`: expected centroid, bisector, mom, som, lom, wtaver \
                     or wtsum"
                ),
            ));
        }
    };
    let weighted = if dname == "wtsum" {
        Defuzzifier::WeightedSum(WeightedKind::Automatic)
    } else {
        Defuzzifier::WeightedAverage(WeightedKind::Automatic)
    };
    let mut any_integral = false;
    for v in outputs {
        match integral {
            Some(class) if !is_sugeno_output(v) => {
                v.defuzzifier =
                    Defuzzifier::from_fuzzylite(class, None, None).map_err(|e| cx.engine(dn, e))?;
                v.aggregation = aggregation;
                any_integral = true;
            }
            _ => {
                v.defuzzifier = weighted;
                v.aggregation = None;
            }
        }
    }
    Ok(any_integral)
}

/// Whether `v` integrates its fuzzy set (else it is weighted).
pub(super) fn integral(v: &OutputVariable) -> bool {
    v.defuzzifier.is_integral()
}

/// The `DefuzzMethod` of `e`, or why FIS cannot express its outputs' defuzzifiers.
pub(super) fn method(e: &Engine) -> Result<&'static str, FormatError> {
    let integrating: Vec<&OutputVariable> = e.outputs.iter().filter(|v| integral(v)).collect();
    let weighted: Vec<&OutputVariable> = e.outputs.iter().filter(|v| !integral(v)).collect();
    let method = if let Some(first) = integrating.first() {
        if integrating
            .iter()
            .any(|v| v.defuzzifier.fuzzylite_name() != first.defuzzifier.fuzzylite_name())
        {
            return Err(unrepresentable(
                FORMAT,
                "outputs use different defuzzifiers (FIS has one DefuzzMethod)".into(),
            ));
        }
        if let Some(w) = weighted.iter().find(|v| !is_sugeno_output(v)) {
            return Err(unrepresentable(
                FORMAT,
                format!(
                    "output `{}` is weighted (Tsukamoto) but other outputs integrate; FIS \
                     infers weighted outputs only from constant/linear/function terms",
                    w.name
                ),
            ));
        }
        match first.defuzzifier.rule() {
            Some(IntegralRule::Centroid) => "centroid",
            Some(IntegralRule::Bisector) => "bisector",
            Some(IntegralRule::MeanOfMaximum) => "mom",
            Some(IntegralRule::SmallestOfMaximum) => "som",
            _ => "lom",
        }
    } else {
        let sum = weighted
            .iter()
            .filter(|v| matches!(v.defuzzifier, Defuzzifier::WeightedSum(_)))
            .count();
        if sum > 0 && sum < weighted.len() {
            return Err(unrepresentable(
                FORMAT,
                "outputs mix weighted average and weighted sum".into(),
            ));
        }
        if sum > 0 { "wtsum" } else { "wtaver" }
    };
    for v in &e.outputs {
        if let Defuzzifier::WeightedAverage(d) | Defuzzifier::WeightedSum(d) = v.defuzzifier {
            let ts = is_sugeno_output(v);
            let ok = match d {
                WeightedKind::Automatic => true,
                WeightedKind::TakagiSugeno => ts,
                WeightedKind::Tsukamoto => !ts,
            };
            if !ok {
                return Err(unrepresentable(
                    FORMAT,
                    format!(
                        "output `{}`: weighted kind {} is not the one FIS infers from its terms",
                        v.name,
                        d.name()
                    ),
                ));
            }
        }
    }
    Ok(method)
}
