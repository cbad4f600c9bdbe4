//! [`Line`]: an activated piecewise-linear term on one piece of the output range.

use crate::norm::{SNorm, TNorm};

/// An activated term on one piece: a straight line, clipped at (min) or scaled by (product)
/// its degree `w`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Line {
    /// value at the piece's left end
    pub y0: f64,
    /// slope on the piece
    pub slope: f64,
    /// the activation degree
    pub w: f64,
    /// the implication
    pub imp: TNorm,
}

impl Line {
    /// The line through `y0` at the piece's left end with `slope`, activated with degree `w`
    /// by `imp`.
    #[inline]
    pub(crate) fn new(y0: f64, slope: f64, w: f64, imp: TNorm) -> Line {
        Line { y0, slope, w, imp }
    }
}

/// The activation of line `l` at `x` (the piece starting at `a`): `I(L(x), w)`.
#[inline(always)]
fn activation(l: &Line, x: f64, a: f64) -> f64 {
    let t = l.y0 + l.slope * (x - a);
    match l.imp {
        TNorm::Minimum => crate::norm::min(t, l.w),
        TNorm::AlgebraicProduct => t * l.w,
        other => other.compute(t, l.w),
    }
}

/// The aggregate of `lines` at `x` (the piece starting at `a`).
#[inline]
pub(crate) fn lines_mu(x: f64, a: f64, lines: &[Line], agg: SNorm) -> f64 {
    let mut r = 0.0;
    if agg == SNorm::Maximum {
        // the common Mamdani case, without the norms' dispatch
        for l in lines {
            r = crate::norm::max(r, activation(l, x, a));
        }
        return r;
    }
    for l in lines {
        r = agg.compute(r, activation(l, x, a));
    }
    r
}

/// [`lines_mu`] with the activation of line `k` taken as `v`, its value at `x` known exactly
/// (`x` a kink of that line: where it reaches a level); `k` out of range for none.
#[inline]
pub(crate) fn lines_mu_known(
    x: f64,
    a: f64,
    lines: &[Line],
    agg: SNorm,
    (k, v): (usize, f64),
) -> f64 {
    let mut r = 0.0;
    for (i, l) in lines.iter().enumerate() {
        let act = if i == k { v } else { activation(l, x, a) };
        r = if agg == SNorm::Maximum {
            crate::norm::max(r, act)
        } else {
            agg.compute(r, act)
        };
    }
    r
}
