//! Integral defuzzification of a Mamdani fuzzy output.
//!
//! The fuzzy output of an output variable is the aggregated set
//!
//! ```text
//! μ(x) = S_k ( I_k( μ_{t_k}(x), w_k ) )
//! ```
//!
//! over the activations `k` (term `t_k` fired with degree `w_k`, implication T-norm `I_k`,
//! aggregation S-norm `S`). The centroid is `∫x·μ / ∫μ` over the output range.
//!
//! **Exact centroid.** Cut the range at every characteristic point of the activated terms
//! (vertices of piecewise-linear terms). On each piece every `μ_{t_k}` is one straight line
//! `L_k`, recovered from two interior samples (so jumps at the cuts do no harm). With `min`
//! implication the activation is `min(L_k, w_k)`; with product it is `w_k·L_k`. Every
//! breakpoint of the aggregated set inside the piece is a crossing of two of the lines
//! `{L_k, w_k, w_k·L_k}`, so after cutting at all pairwise crossings the aggregate is a single
//! line on each sub-piece for `max` (or sum) aggregation, and
//!
//! ```text
//! ∫_c^d μ = (d−c)(f_c+f_d)/2,     ∫_c^d x·μ = (d−c)(f_c(2c+d) + f_d(c+2d))/6
//! ```
//!
//! are exact (see [`crate::defuzz::crossings`] for the closed forms of the common pieces,
//! which cut only at the corners that exist). At a cut where a clipped line reaches a level
//! (its own `w_k` or another's), its activation is that level, taken as it is rather than
//! from the line: `L_k` at the cut carries the rounding of its value at the piece's end
//! (about `ε`), which against a small degree `w_k` would move the centroid by `ε/w_k` of the
//! span. So the centroid stays within a few ulps of the span at any degree
//! (`tests/small_degrees.rs`, closed forms at degrees down to 10⁻¹²); the general cutter for
//! more than four lines on one piece still takes the lines' values. For other norms (e.g. algebraic sum) the aggregate is smooth on each sub-piece
//! and is integrated by adaptive Gauss–Kronrod (7–15 points); curved terms likewise on the
//! pieces between their characteristic points, to a relative tolerance of about 1e-13.
//!
//! **Sampled rules** reproduce other tools: fuzzylite's midpoint rule
//! (`x_i = min + (i+½)·dx`, `dx = (max−min)/R`) and MATLAB's `R` points including both ends.

mod buffer;
mod crossings;
mod exact;
mod gauss_kronrod;
mod line;
// the frozen test oracle: test code, kept out of the product tree
#[cfg(test)]
#[path = "../../testing/oracle.rs"]
mod oracle;
mod pieces;
pub(crate) mod quadrature;
mod sampled;
pub(crate) mod scratch;
mod sink;
mod tabulated;
mod weighted;

use crate::formula::Vars;
use crate::model::defuzzifier::{Defuzzifier, IntegralRule, Integration};
use crate::norm::{SNorm, TNorm};
use crate::term::Term;

pub(crate) use buffer::Buf;
pub(crate) use pieces::PlTable;
pub(crate) use scratch::Scratch;
pub(crate) use weighted::weighted;

/// One fired conclusion: term `term` of the output with degree `degree`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Activated {
    pub term: usize,
    pub degree: f64,
    pub implication: Option<TNorm>,
}

/// The aggregated membership `μ(x) = S_k I_k(μ_{t_k}(x), w_k)` of the activations.
#[inline]
pub(crate) fn mu(x: f64, acts: &[Activated], terms: &[Term], agg: SNorm, vars: Vars<'_>) -> f64 {
    let mut r = 0.0;
    for a in acts {
        let t = terms
            .get(a.term)
            .map_or(f64::NAN, |t| t.membership(x, vars));
        let imp = a.implication.unwrap_or(TNorm::Minimum);
        r = agg.compute(r, imp.compute(t, a.degree));
    }
    r
}

/// A fuzzy output to defuzzify: the activations of its terms and how they combine.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FuzzyOutput<'a> {
    /// the fired conclusions about this output
    pub acts: &'a [Activated],
    /// the output's terms
    pub terms: &'a [Term],
    /// the aggregation S-norm
    pub agg: SNorm,
    /// the range's minimum
    pub min: f64,
    /// the range's maximum
    pub max: f64,
    /// the current inputs and outputs (for `Function` terms)
    pub vars: Vars<'a>,
    /// the terms' straight pieces, when they are piecewise linear (tabulated at build time)
    pub table: Option<&'a PlTable>,
}

/// Defuzzifies `out` with the integral defuzzifier `def`.
pub(crate) fn integral(def: Defuzzifier, out: &FuzzyOutput<'_>, sc: &mut Scratch) -> f64 {
    let (min, max) = (out.min, out.max);
    let f = |x: f64| mu(x, out.acts, out.terms, out.agg, out.vars);
    let Defuzzifier::Integral {
        rule,
        resolution,
        integration,
    } = def
    else {
        return f64::NAN;
    };
    let maximum = |which| sampled::maximum(integration, resolution, min, max, &f, which);
    match (rule, integration) {
        (IntegralRule::Centroid, Integration::Exact) => exact::centroid(out, sc),
        (IntegralRule::Bisector, Integration::Exact) => exact::bisector(out, sc),
        (IntegralRule::Centroid, _) => {
            let (mut area, mut moment) = (0.0, 0.0);
            sampled::sample(integration, resolution, min, max, |x| {
                let y = f(x);
                moment += y * x;
                area += y;
            });
            moment / area
        }
        (IntegralRule::Bisector, _) => sampled::bisector(integration, resolution, min, max, &f),
        (IntegralRule::SmallestOfMaximum, _) => maximum(sampled::Which::Smallest),
        (IntegralRule::MeanOfMaximum, _) => maximum(sampled::Which::Mean),
        (IntegralRule::LargestOfMaximum, _) => maximum(sampled::Which::Largest),
    }
}
