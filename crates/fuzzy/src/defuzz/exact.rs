//! The exact centroid and bisector of an aggregated fuzzy set (see [`crate::defuzz`]).

use crate::defuzz::buffer::{Buf, push};
use crate::defuzz::crossings::{self, SMALL};
use crate::defuzz::gauss_kronrod::gk15;
use crate::defuzz::line::{Line, lines_mu};
use crate::defuzz::mu;
use crate::defuzz::quadrature::{Pending, REL_TOL, adaptive, roots};
use crate::defuzz::scratch::Scratch;
use crate::defuzz::sink::{Bisect, Moments, Sink};
use crate::defuzz::tabulated;
use crate::defuzz::{Activated, FuzzyOutput, PlTable};
use crate::norm::{SNorm, TNorm};

fn is_linear_combination(agg: SNorm, acts: &[Activated]) -> bool {
    matches!(agg, SNorm::Maximum | SNorm::UnboundedSum)
        && acts.iter().all(|a| {
            matches!(
                a.implication,
                Some(TNorm::Minimum | TNorm::AlgebraicProduct) | None
            )
        })
}

/// Integrates the aggregate of `lines` (activated terms, each linear on `(a, b)`) over
/// `[a, b]`: cuts at every crossing of two candidate lines, then closed forms (`linear`) or
/// adaptive quadrature on each sub-piece.
#[allow(clippy::too_many_arguments)]
fn line_piece(
    a: f64,
    b: f64,
    lines: &[Line],
    cuts: &mut Buf<f64>,
    agg: SNorm,
    linear: bool,
    tol: (f64, f64),
    span: f64,
    stack: &mut Buf<Pending>,
    pieces: &mut usize,
    acc: &mut impl Sink,
) {
    if linear && lines.len() <= SMALL {
        crossings::piece(a, b, lines, agg, acc);
        return;
    }
    // cut at every crossing of two of the candidate lines {L_k, w_k (min), w_k·L_k (prod)}
    cuts.clear();
    push(cuts, a);
    push(cuts, b);
    let cand = |k: usize| -> (f64, f64) {
        let l = lines
            .get(k / 2)
            .copied()
            .unwrap_or(Line::new(0.0, 0.0, 0.0, TNorm::Minimum));
        match (l.imp, k % 2) {
            (TNorm::AlgebraicProduct, _) => (l.w * l.y0, l.w * l.slope),
            (_, 0) => (l.y0, l.slope),
            (_, _) => (l.w, 0.0),
        }
    };
    let nc = 2 * lines.len();
    for p in 0..nc {
        let (c1, s1) = cand(p);
        for q in (p + 1)..nc {
            let (c2, s2) = cand(q);
            if s1 != s2 {
                let x = a + (c2 - c1) / (s1 - s2);
                if x > a && x < b {
                    push(cuts, x);
                }
            }
        }
    }
    cuts.sort_unstable_by(f64::total_cmp);
    cuts.dedup();
    let g = |x: f64| lines_mu(x, a, lines, agg);
    if linear {
        // trapezoid-like closed forms on each linear sub-piece
        let mut c = a;
        let mut fc = g(a);
        for &d in cuts.iter().skip(1) {
            if d > c {
                let fd = g(d);
                acc.linear(c, d, fc, fd);
                c = d;
                fc = fd;
            }
        }
    } else {
        for cw in cuts.windows(2) {
            let [c, d] = *cw else { continue };
            if d > c {
                adaptive(&g, c, d, tol, span, stack, pieces, acc);
            }
        }
    }
}

/// The fast path of [`walk`] for linear combinations of piecewise-linear terms: the straight
/// pieces of every term were found at build time (`table`); only the intervals where an
/// activated term is nonzero are visited.
#[allow(clippy::too_many_arguments)]
#[inline]
fn tabulated_walk(
    sink: &mut impl Sink,
    acts: &[Activated],
    table: &PlTable,
    agg: SNorm,
    span: f64,
    lines: &mut Buf<Line>,
    cuts: &mut Buf<f64>,
    stack: &mut Buf<Pending>,
) {
    let n = table.xs.len().saturating_sub(1);
    let (mut lo, mut hi) = (n, 0usize);
    for act in acts {
        if let Some(&(first, end)) = table.spans.get(act.term) {
            lo = lo.min(first);
            hi = hi.max(end);
        }
    }
    let mut pieces = 0usize;
    for i in lo..hi {
        let (Some(&a), Some(&b)) = (table.xs.get(i), table.xs.get(i + 1)) else {
            continue;
        };
        lines.clear();
        for act in acts {
            if let Some(Some((y0, slope))) = table.lines.get(act.term * n + i) {
                push(
                    lines,
                    Line::new(
                        *y0,
                        *slope,
                        act.degree,
                        act.implication.unwrap_or(TNorm::Minimum),
                    ),
                );
            }
        }
        if !lines.is_empty() {
            line_piece(
                a,
                b,
                lines,
                cuts,
                agg,
                true,
                (0.0, 0.0),
                span,
                stack,
                &mut pieces,
                sink,
            );
        }
    }
}

/// One piece `(a, b)` of [`walk`] where some activated term is curved: cut at the kinks
/// (clipping crossings `μ_k(x) = w_k` for min implication and, for max aggregation, crossings
/// of two activated terms), then adaptive quadrature of `f` (the aggregate) on each sub-piece.
#[allow(clippy::too_many_arguments)]
#[inline]
fn curved_piece(
    a: f64,
    b: f64,
    acts: &[Activated],
    out: &FuzzyOutput<'_>,
    f: &impl Fn(f64) -> f64,
    tol: (f64, f64),
    cuts: &mut Buf<f64>,
    stack: &mut Buf<Pending>,
    pieces: &mut usize,
    acc: &mut impl Sink,
) {
    let FuzzyOutput {
        terms,
        agg,
        min,
        max,
        vars,
        ..
    } = *out;
    let span = max - min;
    cuts.clear();
    push(cuts, a);
    push(cuts, b);
    let act = |k: usize, x: f64| -> f64 {
        acts.get(k).map_or(0.0, |a| {
            let t = terms
                .get(a.term)
                .map_or(f64::NAN, |t| t.membership(x, vars));
            a.implication.unwrap_or(TNorm::Minimum).compute(t, a.degree)
        })
    };
    let n = acts.len();
    for k in 0..n {
        let Some(ak) = acts.get(k) else { continue };
        if ak.implication.unwrap_or(TNorm::Minimum) == TNorm::Minimum {
            let t = terms.get(ak.term);
            let g = |x: f64| t.map_or(0.0, |t| t.membership(x, vars)) - ak.degree;
            roots(&g, a, b, cuts);
        }
        if matches!(agg, SNorm::Maximum) {
            for l in (k + 1)..n {
                roots(&|x: f64| act(k, x) - act(l, x), a, b, cuts);
            }
        }
    }
    cuts.sort_unstable_by(f64::total_cmp);
    cuts.dedup();
    for cw in cuts.windows(2) {
        let [c, d] = *cw else { continue };
        if d.partial_cmp(&c) == Some(core::cmp::Ordering::Greater) {
            adaptive(f, c, d, tol, span, stack, pieces, acc);
        }
    }
}

/// Walks the aggregated set exactly, piece by piece in increasing abscissa, into `sink`.
fn walk(sink: &mut impl Sink, out: &FuzzyOutput<'_>, sc: &mut Scratch) {
    let FuzzyOutput {
        acts: acts_in,
        terms,
        agg,
        min,
        max,
        vars,
        table,
    } = *out;
    sc.reset_lost();
    if let (Some(table), SNorm::Maximum) = (table, agg) {
        if tabulated::maximum(sink, acts_in, table, &mut sc.degrees) {
            return;
        }
    }
    let Scratch {
        merged,
        points,
        lines,
        cuts,
        stack,
        ..
    } = sc;
    // With max aggregation and monotone implications, repeated activations of one term
    // reduce to the strongest: max(I(t, w1), I(t, w2)) = I(t, max(w1, w2)).
    merged.clear();
    for a in acts_in {
        if agg == SNorm::Maximum {
            if let Some(m) = merged
                .iter_mut()
                .find(|m| m.term == a.term && m.implication == a.implication)
            {
                m.degree = m.degree.max(a.degree);
                continue;
            }
        }
        push(merged, *a);
    }
    let acts: &[Activated] = merged;
    // a table exists only when every term is piecewise linear
    let pl = table.is_some()
        || acts.iter().all(|a| {
            terms
                .get(a.term)
                .is_some_and(|t| t.kind.is_piecewise_linear())
        });
    let linear = pl && is_linear_combination(agg, acts);
    if let (true, Some(table)) = (linear, table) {
        // fast path: the pieces of every term were found at build time
        tabulated_walk(sink, acts, table, agg, max - min, lines, cuts, stack);
        return;
    }

    points.clear();
    push(points, min);
    push(points, max);
    for a in acts {
        if let Some(t) = terms.get(a.term) {
            t.kind.breakpoints(&mut |x| {
                if x > min && x < max {
                    push(points, x)
                }
            });
        }
    }
    points.sort_unstable_by(f64::total_cmp);
    points.dedup();

    let span = max - min;
    let f = |x: f64| mu(x, acts, terms, agg, vars);
    // tolerances for the adaptive parts, from a coarse estimate of the area
    let tol = if linear {
        (0.0, 0.0)
    } else {
        let mut est = 0.0;
        for w in points.windows(2) {
            if let [a, b] = *w {
                est += gk15(&f, a, b).0.abs();
            }
        }
        let t = REL_TOL * est.max(f64::MIN_POSITIVE);
        (t, t * min.abs().max(max.abs()).max(span))
    };

    let acc = sink;
    let mut pieces = 0usize;
    for w in points.windows(2) {
        let [a, b] = *w else { continue };
        if b.partial_cmp(&a) != Some(core::cmp::Ordering::Greater) {
            continue;
        }
        if !pl {
            curved_piece(a, b, acts, out, &f, tol, cuts, stack, &mut pieces, acc);
            continue;
        }
        // straight line of every activated term on (a, b), from two interior samples
        lines.clear();
        let (x1, x2) = (a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0);
        for act in acts {
            let Some(t) = terms.get(act.term) else {
                continue;
            };
            let (lo, hi) = t.kind.support();
            if hi < a || lo > b {
                continue;
            }
            let (y1, y2) = (t.membership(x1, vars), t.membership(x2, vars));
            if y1 == 0.0 && y2 == 0.0 {
                continue;
            }
            let slope = (y2 - y1) / (x2 - x1);
            push(
                lines,
                Line::new(
                    y1 - slope * (x1 - a),
                    slope,
                    act.degree,
                    act.implication.unwrap_or(TNorm::Minimum),
                ),
            );
        }
        if lines.is_empty() {
            continue;
        }
        line_piece(
            a,
            b,
            lines,
            cuts,
            agg,
            linear,
            tol,
            span,
            stack,
            &mut pieces,
            acc,
        );
    }
}

/// The exact centroid `∫x·μ / ∫μ` (NaN if the area is 0).
pub(crate) fn centroid(out: &FuzzyOutput<'_>, sc: &mut Scratch) -> f64 {
    let mut sink = Moments::default();
    walk(&mut sink, out, sc);
    if sc.lost() {
        return f64::NAN;
    }
    sink.centroid()
}

/// The exact bisector: the abscissa that splits the area in two halves (NaN if it is 0).
pub(crate) fn bisector(out: &FuzzyOutput<'_>, sc: &mut Scratch) -> f64 {
    let mut moments = Moments::default();
    walk(&mut moments, out, sc);
    if sc.lost() {
        return f64::NAN;
    }
    let area = moments.area();
    if area.is_nan() || area <= 0.0 {
        return f64::NAN;
    }
    let mut sink = Bisect {
        target: 0.5 * area,
        sum: 0.0,
        at: f64::NAN,
    };
    walk(&mut sink, out, sc);
    if sc.lost() {
        return f64::NAN;
    }
    sink.at
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::defuzz::PlTable;
    use crate::formula::Vars;
    use crate::term::{Term, TermKind};

    #[test]
    fn gk15_integrates_polynomials_exactly() {
        let (ka, _, km, _) = gk15(&|x| x * x * x + 2.0 * x, 0.0, 2.0);
        assert!((ka - (4.0 + 4.0)).abs() < 1e-13);
        assert!((km - (32.0 / 5.0 + 16.0 / 3.0)).abs() < 1e-13);
    }

    #[test]
    fn triangle_centroid_and_bisector_closed_form() {
        // the unclipped triangle 0-1-3: centroid (0 + 1 + 3)/3, bisector 3 − √3
        let terms = [Term::new(
            "t",
            TermKind::Triangle {
                a: 0.0,
                b: 1.0,
                c: 3.0,
            },
        )];
        let acts = [Activated {
            term: 0,
            degree: 1.0,
            implication: Some(TNorm::Minimum),
        }];
        let mut sc = Scratch::new(1, 8, 4, 1);
        let out = FuzzyOutput {
            acts: &acts,
            terms: &terms,
            agg: SNorm::Maximum,
            min: 0.0,
            max: 3.0,
            vars: Vars::EMPTY,
            table: None,
        };
        let bis = bisector(&out, &mut sc);
        // area 1.5: left part x²/2 on [0, 1] holds 0.5, then (3 − x)²/4 from the right
        // reaches 0.75 at x = 3 − √3
        assert!((bis - (3.0 - libm::sqrt(3.0))).abs() < 1e-15, "{bis}");
        let c = centroid(&out, &mut sc);
        assert!((c - 4.0 / 3.0).abs() < 1e-15, "{c}");
        // the same with the tabulated pieces
        let table = PlTable::new(&terms, 0.0, 3.0);
        let out = FuzzyOutput {
            table: table.as_ref(),
            ..out
        };
        assert!(table.is_some());
        assert!((bisector(&out, &mut sc) - (3.0 - libm::sqrt(3.0))).abs() < 1e-15);
        assert!((centroid(&out, &mut sc) - 4.0 / 3.0).abs() < 1e-15);
    }
}
