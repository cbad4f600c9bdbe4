//! The aggregate of a few activated lines on one piece, cut at the crossings of its
//! candidate lines and integrated in closed form.
//!
//! On a piece `[a, b]` of the output range every activated piecewise-linear term is one
//! line `L_k`, and its activation is `min(L_k, w_k)` (clipped, `min` implication) or
//! `w_k·L_k` (scaled, product). Every corner of the aggregate (maximum or sum) inside the
//! piece is a crossing of two of the candidate lines `{L_k, w_k (min), w_k·L_k (product)}`,
//! `x = a + (c₂ − c₁)/(s₁ − s₂)`. Cut at all of them, the aggregate is one line on each
//! sub-piece `[c, d]`, evaluated at its ends and handed to the [`Sink`] in closed form.
//!
//! The arithmetic is free to differ from fractrack's first exact centroid at the rounding
//! level (the results agree to 1e-12 of the output's scale, a test against that integrator
//! kept as an oracle): what matters is the exact method, done with as little work as the
//! piece allows.
//!
//! - **One clipped line** ([`clipped`]): one kink, where `L = w`, found with the slope's
//!   inverse tabulated with the line (a product, no division).
//! - **Two opposed clipped lines** ([`opposed`], the paper's common piece: a falling and a
//!   rising term between two peaks). `g_f = min(F, w_f)` is nonincreasing and
//!   `g_r = min(R, w_r)` nondecreasing, so `g_f − g_r` changes sign once, at the point
//!   `x*` where the two meet: `μ = g_f` left of it, `g_r` right of it, each cut at its own
//!   kink. `x*` is in closed form (the lines' tabulated crossing, or where one line reaches
//!   the other's level), so: four sub-pieces, no division, no sort, no branch on the data.
//! - **Two clipped lines in general** ([`two_clipped`]) and **up to [`SMALL`] lines**
//!   (`few`): every candidate crossing cuts (also those that are not corners), put in order
//!   by a sorting network or an insertion sort on the call stack.
//!
//! The sub-pieces go to the sink in increasing abscissa.

use crate::defuzz::line::{Line, lines_mu, lines_mu_known};
use crate::defuzz::sink::Sink;
use crate::norm::{SNorm, TNorm};

/// Most lines handled here; more go to the general cutter of [`crate::defuzz::exact`].
pub(crate) const SMALL: usize = 4;

/// Most candidate crossings of [`SMALL`] lines: each clipped line with its level, and per pair
/// the two lines and each line with the other's level.
const MAX_CROSSINGS: usize = SMALL + 3 * SMALL * (SMALL - 1) / 2;

/// Integrates the aggregate (`agg` maximum or unbounded sum) of `lines` over `[a, b]` into
/// `acc`; `1 ≤ lines.len() ≤ SMALL`.
#[inline]
pub(crate) fn piece(a: f64, b: f64, lines: &[Line], agg: SNorm, acc: &mut impl Sink) {
    match (lines, agg) {
        ([l], _) => one(a, b, l, acc),
        ([l0, l1], SNorm::Maximum) if l0.imp == TNorm::Minimum && l1.imp == TNorm::Minimum => {
            two_clipped(a, b, l0, l1, crossing(a, b, l0, l1), acc)
        }
        _ => few(a, b, lines, agg, acc),
    }
}

/// One activated term: a line, clipped at `w` (min) or scaled by `w` (product).
#[inline]
pub(crate) fn one(a: f64, b: f64, l: &Line, acc: &mut impl Sink) {
    let at = |x: f64| l.y0 + l.slope * (x - a);
    let (ya, yb) = (at(a), at(b));
    match l.imp {
        TNorm::AlgebraicProduct => acc.linear(a, b, l.w * ya, l.w * yb),
        _ => {
            let x = if l.slope != 0.0 {
                a + (l.w - l.y0) / l.slope
            } else {
                f64::NAN
            };
            if x > a && x < b {
                acc.linear(a, x, crate::norm::min(ya, l.w), l.w);
                acc.linear(x, b, l.w, crate::norm::min(yb, l.w));
            } else {
                acc.linear(a, b, crate::norm::min(ya, l.w), crate::norm::min(yb, l.w));
            }
        }
    }
}

/// `x` clamped to `[p, q]` (`p` for NaN).
#[inline(always)]
fn inside(x: f64, p: f64, q: f64) -> f64 {
    if x > p { if x < q { x } else { q } } else { p }
}

/// The aggregate's value at a cut `x` found as a clipped line's kink (where the line reaches
/// its level `w`): `w` itself when the kink is inside `(p, q)`, else `clamped`, the value at
/// the end it was clamped to.
///
/// The line's own value there, `y₀ + s·(x − a)`, carries the rounding of `y₀` (about
/// `ε·|y₀|`, with `y₀` up to 1), which is large against a small level: at a degree of
/// `10⁻⁵` it moved a centroid by `10⁻¹²` of the output's span. At the kink the clipped line
/// *is* its level, so the level is the exact value.
#[inline(always)]
fn at_kink(kink: f64, p: f64, q: f64, w: f64, clamped: f64) -> f64 {
    if kink > p && kink < q { w } else { clamped }
}

/// One line `y0 + slope·(x − a)`, clipped at `w`, with `inv = 1/slope` (0 for a flat line):
/// two sub-pieces split at the kink clamped to `[a, b]` (one of them empty when the kink is
/// outside), without a branch on the data.
#[inline]
pub(crate) fn clipped(a: f64, b: f64, y0: f64, slope: f64, inv: f64, w: f64, acc: &mut impl Sink) {
    let g = |x: f64| crate::norm::min(y0 + slope * (x - a), w);
    let kink = a + (w - y0) * inv;
    let x = inside(kink, a, b);
    let fx = at_kink(kink, a, b, w, g(x));
    acc.linear(a, x, crate::norm::min(y0, w), fx);
    acc.linear(x, b, fx, g(b));
}

/// A line of a piece: `(value at the left end, slope, 1/slope or 0)`, and its clipping level.
pub(crate) type Clipped = ((f64, f64, f64), f64);

/// `max(min(F, w_f), min(R, w_r))` on `[a, b]` for a nonincreasing `F` and a nondecreasing
/// `R`, not both flat, of which one is nonnegative at every point, and `xc` where their
/// lines cross (see the module docs).
///
/// The two meet at the value `v = min(w_f, w_r, F(x_c))`: at `x_c` if `F(x_c)` is the
/// smallest, else where `R` reaches `w_f` (if `w_f ≤ w_r`) or where `F` reaches `w_r`. A
/// flat line's inverse slope is taken as `∓∞`, which puts those points beyond the piece's
/// ends exactly when the flat term dominates. Clamped to `[a, b]`, that point and the two
/// kinks clamped to their sides give four sub-pieces (some of them empty), without a branch
/// on the data.
#[inline]
pub(crate) fn opposed(a: f64, b: f64, fall: Clipped, rise: Clipped, xc: f64, acc: &mut impl Sink) {
    let (((cf, sf, invf), wf), ((cr, sr, invr), wr)) = (fall, rise);
    let invf = if sf == 0.0 { f64::NEG_INFINITY } else { invf };
    let invr = if sr == 0.0 { f64::INFINITY } else { invr };
    let gf = |x: f64| crate::norm::min(cf + sf * (x - a), wf);
    let gr = |x: f64| crate::norm::min(cr + sr * (x - a), wr);
    let lc = cf + sf * (xc - a);
    // where they meet, and the level there when it is where one line reaches the other's
    // level (NaN at the lines' own crossing: the value is computed)
    let (meet, level) = if lc <= wf && lc <= wr {
        (xc, f64::NAN)
    } else if wf <= wr {
        (a + (wf - cr) * invr, wf)
    } else {
        (a + (wr - cf) * invf, wr)
    };
    let xs = inside(meet, a, b);
    // g_f is wf up to its kink and F after it; g_r is R up to its kink and wr after it
    let (rkf, rkr) = (a + (wf - cf) * invf, a + (wr - cr) * invr);
    let (kf, kr) = (inside(rkf, a, xs), inside(rkr, xs, b));
    let v = crate::norm::max(gf(xs), gr(xs));
    // at a kink, and where one reaches the other's level, the value is that level exactly
    // (see `at_kink`); a kink clamped to `a`, `xs` or `b` takes the value there (at `xs`,
    // where g_f and g_r meet, `v`)
    let v = if level.is_nan() {
        v
    } else {
        at_kink(meet, a, b, level, v)
    };
    let (ga, gb) = (gf(a), gr(b));
    let fkf = if rkf > a {
        if rkf < xs { wf } else { v }
    } else {
        ga
    };
    let fkr = if rkr > xs {
        if rkr < b { wr } else { gb }
    } else {
        v
    };
    acc.linear(a, kf, ga, fkf);
    acc.linear(kf, xs, fkf, v);
    acc.linear(xs, kr, v, fkr);
    acc.linear(kr, b, fkr, gb);
}

/// Two to [`SMALL`] lines: cut at every candidate crossing inside `(a, b)`.
///
/// A cut where a line reaches a level (its own or another line's) carries that line's
/// activation there, known exactly (see [`at_kink`]); the others are evaluated.
#[inline]
fn few(a: f64, b: f64, lines: &[Line], agg: SNorm, acc: &mut impl Sink) {
    const NONE: (usize, f64) = (usize::MAX, 0.0);
    let mut pts = [(0.0f64, NONE); MAX_CROSSINGS];
    let mut np = 0usize;
    let mut add = |c1: f64, s1: f64, c2: f64, s2: f64, known: (usize, f64)| {
        if s1 != s2 {
            let x = a + (c2 - c1) / (s1 - s2);
            if x > a && x < b {
                if let Some(slot) = pts.get_mut(np) {
                    *slot = (x, known);
                    np += 1;
                }
            }
        }
    };
    // the activated line of a term (scaled for product) and whether it is clipped (min)
    let eff = |l: &Line| match l.imp {
        TNorm::AlgebraicProduct => (l.w * l.y0, l.w * l.slope, false),
        _ => (l.y0, l.slope, true),
    };
    // line `k`'s activation where its (effective) line reaches the level `v`: `v` scaled,
    // `min(v, w)` clipped at `min` (another implication: not known, computed)
    let reached = |k: usize, l: &Line, v: f64| match l.imp {
        TNorm::AlgebraicProduct => (k, v),
        TNorm::Minimum => (k, crate::norm::min(v, l.w)),
        _ => NONE,
    };
    for (k, lk) in lines.iter().enumerate() {
        let (ck, sk, clip_k) = eff(lk);
        if clip_k {
            add(ck, sk, lk.w, 0.0, reached(k, lk, lk.w));
        }
        for (l, ll) in lines.iter().enumerate().skip(k + 1) {
            let (cl, sl, clip_l) = eff(ll);
            add(ck, sk, cl, sl, NONE);
            if clip_l {
                add(ck, sk, ll.w, 0.0, reached(k, lk, ll.w));
            }
            if clip_k {
                add(cl, sl, lk.w, 0.0, reached(l, ll, lk.w));
            }
        }
    }
    let pts = pts.get_mut(..np).unwrap_or(&mut []);
    // insertion sort: a handful of values, all in (a, b) (no NaN, no signed zeros)
    for i in 1..pts.len() {
        let mut j = i;
        while j > 0 && pts[j - 1].0 > pts[j].0 {
            pts.swap(j - 1, j);
            j -= 1;
        }
    }
    let mut c = a;
    let mut fc = lines_mu(a, a, lines, agg);
    for &(d, known) in pts.iter().chain(core::iter::once(&(b, NONE))) {
        if d > c {
            let fd = lines_mu_known(d, a, lines, agg, known);
            acc.linear(c, d, fc, fd);
            c = d;
            fc = fd;
        }
    }
}

/// Where the unclipped lines `l0` and `l1` of the piece `[a, b]` cross, or `b` if not inside
/// it (not at all, when they are parallel): `a + (c₁ − c₀)/(s₀ − s₁)`. It depends on the
/// lines only, not on their degrees, so it is tabulated with them.
#[inline]
pub(crate) fn crossing(a: f64, b: f64, l0: &Line, l1: &Line) -> f64 {
    let x = a + (l1.y0 - l0.y0) / (l0.slope - l1.slope);
    if x > a && x < b { x } else { b }
}

/// The maximum of two clipped lines in general: the crossings, cuts and values of [`few`],
/// without branches until the pieces are handed over. The five candidate
/// crossings are computed all (a crossing outside `(a, b)`, or of parallel lines, becomes
/// `b`, which is a cut already) and put in order by a sorting network; `x01` is
/// [`crossing`]`(a, b, l0, l1)`.
#[inline]
pub(crate) fn two_clipped(a: f64, b: f64, l0: &Line, l1: &Line, x01: f64, acc: &mut impl Sink) {
    let (c0, s0, w0) = (l0.y0, l0.slope, l0.w);
    let (c1, s1, w1) = (l1.y0, l1.slope, l1.w);
    let g0 = |x: f64| crate::norm::min(c0 + s0 * (x - a), w0);
    let g1 = |x: f64| crate::norm::min(c1 + s1 * (x - a), w1);
    let mu = |v0: f64, v1: f64| crate::norm::max(crate::norm::max(0.0, v0), v1);
    let fb = mu(g0(b), g1(b));
    // a line's crossing with a level `(c2, 0)`, as `few` computes it (`s1 − 0 = s1`), and
    // the aggregate there, with that line's activation the level (exactly, see `at_kink`);
    // outside `(a, b)`, `b`
    let level = |c1: f64, s1: f64, c2: f64| a + (c2 - c1) / s1;
    let cut = |x: f64, v: f64| if x > a && x < b { (x, v) } else { (b, fb) };
    let (k00, k01) = (level(c0, s0, w0), level(c0, s0, w1));
    let (k10, k11) = (level(c1, s1, w0), level(c1, s1, w1));
    let mut x = [
        cut(k00, mu(w0, g1(k00))),
        cut(x01, mu(g0(x01), g1(x01))),
        cut(k01, mu(crate::norm::min(w1, w0), g1(k01))),
        cut(k10, mu(g0(k10), crate::norm::min(w0, w1))),
        cut(k11, mu(g0(k11), w1)),
    ];
    // an optimal network for five values (nine comparators) on the abscissae; no NaN, and
    // equal abscissae are the same bits (b, or crossings in (a, b), never −0)
    for (i, j) in [
        (0, 1),
        (3, 4),
        (2, 4),
        (2, 3),
        (0, 3),
        (0, 2),
        (1, 4),
        (1, 3),
        (1, 2),
    ] {
        if let (Some(&p), Some(&q)) = (x.get(i), x.get(j)) {
            let (lo, hi) = if q.0 < p.0 { (q, p) } else { (p, q) };
            if let Some(s) = x.get_mut(i) {
                *s = lo;
            }
            if let Some(s) = x.get_mut(j) {
                *s = hi;
            }
        }
    }
    let mut c = a;
    let mut fc = mu(g0(a), g1(a));
    for &(d, fd) in x.iter().chain(core::iter::once(&(b, fb))) {
        if d > c {
            acc.linear(c, d, fc, fd);
            c = d;
            fc = fd;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::defuzz::sink::Moments;
    use proptest::prelude::*;

    /// `(area, centroid)` of what `f` hands to a sink.
    fn moments(f: impl FnOnce(&mut Moments)) -> (f64, f64) {
        let mut m = Moments::default();
        f(&mut m);
        (m.area(), m.centroid())
    }

    fn slope(sign: f64) -> impl Strategy<Value = f64> {
        prop_oneof![1 => Just(0.0), 4 => (0.01f64..10.0).prop_map(move |s| sign * s)]
    }

    fn level() -> impl Strategy<Value = f64> {
        prop_oneof![Just(1.0), Just(0.5), 1e-3f64..=1.0]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]

        /// The closed forms of one and of two opposed clipped lines against the general
        /// cutter (every candidate crossing), on lines that stay nonnegative.
        #[test]
        fn closed_forms_agree_with_the_general_cutter(
            (a, len) in (-2.0f64..2.0, 0.01f64..3.0),
            (sf, sr) in (slope(-1.0), slope(1.0)),
            (tf, tr) in (0.0f64..=1.0, 0.0f64..=1.0),
            (wf, wr) in (level(), level()),
        ) {
            prop_assume!(sf != 0.0 || sr != 0.0);
            let b = a + len;
            // F falls to its end value tf·(height) ≥ 0, R rises from tr·(…) ≥ 0
            let (cf, cr) = (tf * 1.5 - sf * len, tr * 1.5);
            let (cf, cr) = (cf.max(0.0), cr);
            let (lf, lr) = (
                Line::new(cf, sf, wf, TNorm::Minimum),
                Line::new(cr, sr, wr, TNorm::Minimum),
            );
            let inv = |s: f64| if s != 0.0 { 1.0 / s } else { 0.0 };
            let xc = a + (cr - cf) / (sf - sr);
            let want = moments(|m| few(a, b, &[lf, lr], SNorm::Maximum, m));
            let got = moments(|m| {
                opposed(a, b, ((cf, sf, inv(sf)), wf), ((cr, sr, inv(sr)), wr), xc, m)
            });
            let scale = a.abs().max(b.abs());
            prop_assert!((got.0 - want.0).abs() <= 1e-12 * want.0.abs().max(1.0), "{got:?} {want:?}");
            prop_assert!((got.1 - want.1).abs() <= 1e-12 * scale, "{got:?} {want:?}");
            for (l, w) in [((cf, sf), wf), ((cr, sr), wr)] {
                let want = moments(|m| few(a, b, &[Line::new(l.0, l.1, w, TNorm::Minimum)], SNorm::Maximum, m));
                let got = moments(|m| clipped(a, b, l.0, l.1, inv(l.1), w, m));
                prop_assert!((got.0 - want.0).abs() <= 1e-12 * want.0.abs().max(1.0), "{got:?} {want:?}");
                prop_assert!((got.1 - want.1).abs() <= 1e-12 * scale || (got.1.is_nan() && want.1.is_nan()), "{got:?} {want:?}");
            }
        }
    }
}
