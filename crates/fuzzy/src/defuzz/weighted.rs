//! Weighted defuzzification (Takagi–Sugeno, Tsukamoto): `Σ wₖ·zₖ / Σ wₖ` (average) or
//! `Σ wₖ·zₖ` (sum) over the fired conclusions, each counted on its own as in fuzzylite 6.
//!
//! A Takagi–Sugeno term gives `zₖ = term(wₖ)` (a constant, a linear combination of the
//! inputs, a function); a Tsukamoto term is monotonic and gives its inverse `zₖ = μ⁻¹(wₖ)`.

use crate::defuzz::Activated;
use crate::formula::Vars;
use crate::model::defuzzifier::WeightedKind;
use crate::term::Term;

/// The weighted average (`average`) or sum of the activations `acts` of an output over
/// `[min, max]` with terms `terms`.
pub(crate) fn weighted(
    kind: WeightedKind,
    average: bool,
    acts: &[Activated],
    terms: &[Term],
    (min, max): (f64, f64),
    vars: Vars<'_>,
) -> f64 {
    let ts = match kind {
        WeightedKind::TakagiSugeno => true,
        WeightedKind::Tsukamoto => false,
        WeightedKind::Automatic => acts
            .first()
            .and_then(|a| terms.get(a.term))
            .is_some_and(|t| t.kind.is_takagi_sugeno()),
    };
    let (mut sum, mut weights) = (0.0, 0.0);
    for a in acts {
        let Some(t) = terms.get(a.term) else {
            continue;
        };
        let w = a.degree;
        let z = if ts {
            t.membership(w, vars)
        } else {
            t.tsukamoto(w, min, max, vars)
        };
        sum += w * z;
        weights += w;
    }
    if average { sum / weights } else { sum }
}
