//! The exact centroid and bisector as fractrack 12fff28 computed them (the single `defuzz.rs`
//! of commit 768aae8, copied verbatim but for what evaluates nothing: the sampled rules, the
//! buffer sizing from an `Engine`, its own tests). A test oracle: the new integrator (whose
//! arithmetic is reordered, and whose outputs may be mapped from another's centroid,
//! [`crate::compile::alias`]) must agree with it to [`tests::BOUND`] of the output's scale on
//! every input, see the tests at the end.
#![allow(dead_code)]

use alloc::vec::Vec;

use crate::defuzz::Activated;
use crate::formula::Vars;
use crate::norm::{SNorm, TNorm};
use crate::term::Term;

#[derive(Debug, Clone, Copy)]
struct Line {
    /// value at the piece's left end
    y0: f64,
    slope: f64,
    w: f64,
    imp: TNorm,
}

/// The straight pieces of every term of a piecewise-linear output, precomputed at build time
/// on the intervals between consecutive breakpoints of all its terms.
#[derive(Debug, Clone)]
struct PlTable {
    /// sorted breakpoints in `[min, max]`, both ends included
    xs: Vec<f64>,
    /// `(value at the interval's left end, slope)` of term `t` on interval `i` at
    /// `[t · (xs.len() − 1) + i]`; `None` where the term is 0
    lines: Vec<Option<(f64, f64)>>,
}

impl PlTable {
    fn new(terms: &[Term], min: f64, max: f64) -> Option<PlTable> {
        if !terms.iter().all(|t| t.kind.is_piecewise_linear()) {
            return None;
        }
        let mut xs = alloc::vec![min, max];
        for t in terms {
            t.kind.breakpoints(&mut |x| {
                if x > min && x < max {
                    xs.push(x)
                }
            });
        }
        xs.sort_unstable_by(f64::total_cmp);
        xs.dedup();
        let n = xs.len() - 1;
        if terms.len().saturating_mul(n) > MAX_SCRATCH {
            // too large to tabulate: the integrator finds the lines at evaluation instead
            return None;
        }
        let mut lines = Vec::with_capacity(terms.len() * n);
        for t in terms {
            for w in xs.windows(2) {
                let [a, b] = *w else { continue };
                let (x1, x2) = (a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0);
                let (y1, y2) = (t.membership(x1, Vars::EMPTY), t.membership(x2, Vars::EMPTY));
                lines.push(if y1 == 0.0 && y2 == 0.0 {
                    None
                } else {
                    let slope = (y2 - y1) / (x2 - x1);
                    Some((y1 - slope * (x1 - a), slope))
                });
            }
        }
        Some(PlTable { xs, lines })
    }
}

/// A buffer of fixed capacity that remembers whether a push found it full (the item is
/// then dropped, and the integration that needed it reports NaN rather than a value computed
/// from incomplete data). Derefs to the `Vec` for reading.
#[derive(Debug)]
pub(crate) struct Buf<T> {
    v: Vec<T>,
    lost: bool,
}

impl<T> Buf<T> {
    pub(crate) fn with_capacity(n: usize) -> Buf<T> {
        Buf {
            v: Vec::with_capacity(n),
            lost: false,
        }
    }
}

/// Written by hand: a derived clone (a `Vec` clone) would keep the contents but drop the
/// spare capacity, and the capacity is the buffer's size limit.
impl<T: Clone> Clone for Buf<T> {
    fn clone(&self) -> Buf<T> {
        let mut v = Vec::with_capacity(self.v.capacity());
        v.extend_from_slice(&self.v);
        Buf { v, lost: self.lost }
    }
}

impl<T> core::ops::Deref for Buf<T> {
    type Target = Vec<T>;
    fn deref(&self) -> &Vec<T> {
        &self.v
    }
}

impl<T> core::ops::DerefMut for Buf<T> {
    fn deref_mut(&mut self) -> &mut Vec<T> {
        &mut self.v
    }
}

/// Preallocated buffers for the integrators (sized at build time by `exact_need`; never
/// grown; a clone keeps their capacity, see [`Buf`]).
#[derive(Debug, Clone)]
pub(crate) struct Scratch {
    tables: Vec<Option<PlTable>>,
    merged: Buf<Activated>,
    points: Buf<f64>,
    lines: Buf<Line>,
    cuts: Buf<f64>,
    stack: Buf<Pending>,
}

const MAX_DEPTH: u32 = 48;
const MAX_PIECES: usize = 4000;
const REL_TOL: f64 = 1e-13;

/// Largest buffer (in values) the exact integrator of one output may need: 4 194 304 values,
/// 32 MiB of `f64`. `Engine::validate` refuses an exact centroid or
/// bisector whose activations would need more (see `exact_need`); the table of straight
/// pieces (a fast path) is skipped beyond it.
pub(crate) const MAX_SCRATCH: usize = 1 << 22;

#[inline]
fn push<T>(v: &mut Buf<T>, x: T) {
    if v.v.len() < v.v.capacity() {
        v.v.push(x);
    } else {
        v.lost = true;
    }
}

/// What the exact integrator needs to hold at once for one output.
impl Scratch {
    fn reset_lost(&mut self) {
        self.merged.lost = false;
        self.points.lost = false;
        self.lines.lost = false;
        self.cuts.lost = false;
        self.stack.lost = false;
    }

    /// Whether a buffer overflowed since [`Scratch::reset_lost`].
    pub(crate) fn lost(&self) -> bool {
        self.merged.lost || self.points.lost || self.lines.lost || self.cuts.lost || self.stack.lost
    }

    /// Buffers for one output with `terms` on `[min, max]` (in place of `for_engine`: the
    /// table as it built it, the buffers large enough for any test, the stack as it sized it).
    /// `tabulate: false` leaves the table out, as the old code did for a table too large.
    pub(crate) fn for_output(terms: &[Term], min: f64, max: f64, tabulate: bool) -> Scratch {
        Scratch {
            tables: alloc::vec![if tabulate {
                PlTable::new(terms, min, max)
            } else {
                None
            }],
            merged: Buf::with_capacity(1 << 12),
            points: Buf::with_capacity(1 << 14),
            lines: Buf::with_capacity(1 << 12),
            cuts: Buf::with_capacity(1 << 16),
            stack: Buf::with_capacity(MAX_DEPTH as usize + 4),
        }
    }
}

#[inline]
fn mu(x: f64, acts: &[Activated], terms: &[Term], agg: SNorm, vars: Vars<'_>) -> f64 {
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

/// Gauss–Kronrod 7–15 nodes (positive half, last is 0) and weights.
const XGK: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_2,
    0.140_653_259_715_525_9,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_8,
];
/// Gauss 7-point weights for the nodes XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// (Kronrod area, Gauss area, Kronrod moment, Gauss moment) of `f` on `[a, b]`.
fn gk15(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64, f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let (mut ka, mut ga, mut km, mut gm) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..8 {
        let (Some(&xk), Some(&wk)) = (XGK.get(k), WGK.get(k)) else {
            continue;
        };
        let wg = if k % 2 == 1 {
            WG.get(k / 2).copied().unwrap_or(0.0)
        } else {
            0.0
        };
        let pts: &[f64] = if k == 7 { &[0.0] } else { &[-1.0, 1.0] };
        for &s in pts {
            let x = c + s * h * xk;
            let y = f(x);
            ka += wk * y;
            km += wk * y * x;
            ga += wg * y;
            gm += wg * y * x;
        }
    }
    (ka * h, ga * h, km * h, gm * h)
}

/// A pending interval of the adaptive integrator with its Kronrod estimates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pending {
    lo: f64,
    hi: f64,
    depth: u32,
    area: f64,
    moment: f64,
}

/// Receives the pieces of an exact integration, in increasing abscissa.
pub(crate) enum Sink {
    /// accumulates `∫μ` and `∫x·μ`
    Moments { area: f64, moment: f64 },
    /// finds the abscissa where `∫_min^x μ` reaches `target`
    Bisect { target: f64, sum: f64, at: f64 },
}

impl Sink {
    /// A piece on `[c, d]` where `μ` is linear from `fc` to `fd`.
    #[inline]
    fn linear(&mut self, c: f64, d: f64, fc: f64, fd: f64) {
        let h = d - c;
        match self {
            Sink::Moments { area, moment } => {
                *area += 0.5 * h * (fc + fd);
                *moment += h * (fc * (2.0 * c + d) + fd * (c + 2.0 * d)) / 6.0;
            }
            Sink::Bisect { target, sum, at } => {
                if !at.is_nan() {
                    return;
                }
                let piece = 0.5 * h * (fc + fd);
                if *sum + piece >= *target && piece > 0.0 {
                    // ∫_c^{c+t} μ = fc·t + k·t²/2 = r, k = (fd − fc)/h
                    let r = (*target - *sum).max(0.0);
                    let k = (fd - fc) / h;
                    let disc = (fc * fc + 2.0 * k * r).max(0.0);
                    let den = fc + libm::sqrt(disc);
                    let t = if den > 0.0 { 2.0 * r / den } else { 0.0 };
                    *at = c + t.clamp(0.0, h);
                }
                *sum += piece;
            }
        }
    }

    /// A smooth piece on `[lo, hi]` with the given integrals of `f`.
    fn smooth(&mut self, lo: f64, hi: f64, a: f64, m: f64, f: &dyn Fn(f64) -> f64) {
        match self {
            Sink::Moments { area, moment } => {
                *area += a;
                *moment += m;
            }
            Sink::Bisect { target, sum, at } => {
                if !at.is_nan() {
                    return;
                }
                if *sum + a >= *target && a > 0.0 {
                    // bisection on x with the 15-point rule on [lo, x] (the piece is smooth)
                    let r = *target - *sum;
                    let (mut l, mut h) = (lo, hi);
                    for _ in 0..60 {
                        let mid = 0.5 * (l + h);
                        if !(l < mid && mid < h) {
                            break;
                        }
                        if gk15(f, lo, mid).0 < r {
                            l = mid;
                        } else {
                            h = mid;
                        }
                    }
                    *at = 0.5 * (l + h);
                }
                *sum += a;
            }
        }
    }
}

/// Adds the integrals of `f` and `x·f` on `[a, b]` to `acc`, adaptively: an interval is
/// accepted when the Kronrod estimate of the whole agrees with the sum over its halves and
/// each half's Gauss–Kronrod difference is within the tolerance (both tests, so that a
/// feature that one 15-point rule does not see is still caught).
#[allow(clippy::too_many_arguments)]
fn adaptive(
    f: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
    tol: (f64, f64),
    span: f64,
    stack: &mut Buf<Pending>,
    pieces: &mut usize,
    acc: &mut Sink,
) {
    stack.clear();
    let (ka, _, km, _) = gk15(f, a, b);
    push(
        stack,
        Pending {
            lo: a,
            hi: b,
            depth: 0,
            area: ka,
            moment: km,
        },
    );
    while let Some(p) = stack.pop() {
        let mid = 0.5 * (p.lo + p.hi);
        if !(p.lo < mid && mid < p.hi) {
            acc.smooth(p.lo, p.hi, p.area, p.moment, f);
            continue;
        }
        let (la, lga, lm, lgm) = gk15(f, p.lo, mid);
        let (ra, rga, rm, rgm) = gk15(f, mid, p.hi);
        *pieces += 2;
        let frac = (p.hi - p.lo) / span;
        let err_a = (p.area - (la + ra))
            .abs()
            .max((la - lga).abs() + (ra - rga).abs());
        let err_m = (p.moment - (lm + rm))
            .abs()
            .max((lm - lgm).abs() + (rm - rgm).abs());
        let converged = err_a <= tol.0 * frac && err_m <= tol.1 * frac;
        if converged
            || p.depth >= MAX_DEPTH
            || *pieces >= MAX_PIECES
            || stack.len() + 2 > stack.capacity()
        {
            acc.smooth(p.lo, mid, la, lm, f);
            acc.smooth(mid, p.hi, ra, rm, f);
        } else {
            let depth = p.depth + 1;
            push(
                stack,
                Pending {
                    lo: mid,
                    hi: p.hi,
                    depth,
                    area: ra,
                    moment: rm,
                },
            );
            push(
                stack,
                Pending {
                    lo: p.lo,
                    hi: mid,
                    depth,
                    area: la,
                    moment: lm,
                },
            );
        }
    }
}

fn is_linear_combination(agg: SNorm, acts: &[Activated]) -> bool {
    matches!(agg, SNorm::Maximum | SNorm::UnboundedSum)
        && acts.iter().all(|a| {
            matches!(
                a.implication,
                Some(TNorm::Minimum | TNorm::AlgebraicProduct) | None
            )
        })
}

#[inline]
fn lines_mu(x: f64, a: f64, lines: &[Line], agg: SNorm) -> f64 {
    let mut r = 0.0;
    if agg == SNorm::Maximum {
        // the common Mamdani case, without the norms' dispatch
        for l in lines {
            let t = l.y0 + l.slope * (x - a);
            let v = match l.imp {
                TNorm::Minimum => crate::norm::min(t, l.w),
                TNorm::AlgebraicProduct => t * l.w,
                other => other.compute(t, l.w),
            };
            r = crate::norm::max(r, v);
        }
        return r;
    }
    for l in lines {
        let t = l.y0 + l.slope * (x - a);
        r = agg.compute(r, l.imp.compute(t, l.w));
    }
    r
}

/// Up to this many lines per piece, the piece is integrated with buffers on the call stack.
const SMALL: usize = 4;

/// Samples per piece when looking for sign changes.
const ROOT_SAMPLES: usize = 12;

/// Pushes onto `out` the roots of `g` in `(a, b)` found by sign changes over
/// [`ROOT_SAMPLES`] sub-intervals, refined by bisection to the last bit.
fn roots(g: &dyn Fn(f64) -> f64, a: f64, b: f64, out: &mut Buf<f64>) {
    let h = (b - a) / ROOT_SAMPLES as f64;
    let mut x0 = a;
    let mut g0 = g(a);
    for j in 1..=ROOT_SAMPLES {
        let x1 = if j == ROOT_SAMPLES {
            b
        } else {
            a + j as f64 * h
        };
        let g1 = g(x1);
        if g1 == 0.0 && j < ROOT_SAMPLES {
            push(out, x1);
        }
        if (g0 < 0.0 && g1 > 0.0) || (g0 > 0.0 && g1 < 0.0) {
            // Illinois false position: superlinear, and the bracket always shrinks
            let (mut lo, mut hi, mut glo, mut ghi) = (x0, x1, g0, g1);
            let mut side = 0i8;
            for _ in 0..100 {
                let mut x = (lo * ghi - hi * glo) / (ghi - glo);
                if !(x > lo && x < hi) {
                    x = 0.5 * (lo + hi);
                    if !(x > lo && x < hi) {
                        break;
                    }
                }
                let gx = g(x);
                if gx == 0.0 {
                    lo = x;
                    hi = x;
                    break;
                }
                if (gx < 0.0) == (glo < 0.0) {
                    lo = x;
                    glo = gx;
                    if side == -1 {
                        ghi *= 0.5;
                    }
                    side = -1;
                } else {
                    hi = x;
                    ghi = gx;
                    if side == 1 {
                        glo *= 0.5;
                    }
                    side = 1;
                }
                if hi - lo <= 4.0 * f64::EPSILON * lo.abs().max(hi.abs()) {
                    break;
                }
            }
            let r = 0.5 * (lo + hi);
            if r > a && r < b {
                push(out, r);
            }
        }
        x0 = x1;
        g0 = g1;
    }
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
    acc: &mut Sink,
) {
    if linear {
        if let [l] = lines {
            // one activated term: a line, clipped at w (min) or scaled by w (product)
            let at = |x: f64| l.y0 + l.slope * (x - a);
            let mut add = |c: f64, d: f64, fc: f64, fd: f64| acc.linear(c, d, fc, fd);
            let (ya, yb) = (at(a), at(b));
            match l.imp {
                TNorm::AlgebraicProduct => add(a, b, l.w * ya, l.w * yb),
                _ => {
                    let x = if l.slope != 0.0 {
                        a + (l.w - l.y0) / l.slope
                    } else {
                        f64::NAN
                    };
                    if x > a && x < b {
                        add(a, x, crate::norm::min(ya, l.w), l.w);
                        add(x, b, l.w, crate::norm::min(yb, l.w));
                    } else {
                        add(a, b, crate::norm::min(ya, l.w), crate::norm::min(yb, l.w));
                    }
                }
            }
            return;
        }
    }
    if linear && lines.len() <= SMALL {
        // a few activated terms: the same as below with the buffers on the call stack
        let mut pts = [0.0f64; 2 + SMALL * (2 * SMALL - 1)];
        pts[0] = a;
        pts[1] = b;
        let mut np = 2usize;
        let mut add = |c1: f64, s1: f64, c2: f64, s2: f64| {
            if s1 != s2 {
                let x = a + (c2 - c1) / (s1 - s2);
                if x > a && x < b {
                    if let Some(slot) = pts.get_mut(np) {
                        *slot = x;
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
        for (k, lk) in lines.iter().enumerate() {
            let (ck, sk, clip_k) = eff(lk);
            if clip_k {
                add(ck, sk, lk.w, 0.0);
            }
            for ll in lines.iter().skip(k + 1) {
                let (cl, sl, clip_l) = eff(ll);
                add(ck, sk, cl, sl);
                if clip_l {
                    add(ck, sk, ll.w, 0.0);
                }
                if clip_k {
                    add(cl, sl, lk.w, 0.0);
                }
            }
        }
        let pts = pts.get_mut(..np).unwrap_or(&mut []);
        pts.sort_unstable_by(f64::total_cmp);
        let mut c = a;
        let mut fc = lines_mu(a, a, lines, agg);
        for &d in pts.iter().skip(1) {
            if d > c {
                let fd = lines_mu(d, a, lines, agg);
                acc.linear(c, d, fc, fd);
                c = d;
                fc = fd;
            }
        }
        return;
    }
    // cut at every crossing of two of the candidate lines {L_k, w_k (min), w_k·L_k (prod)}
    cuts.clear();
    push(cuts, a);
    push(cuts, b);
    let cand = |k: usize| -> (f64, f64) {
        let l = lines.get(k / 2).copied().unwrap_or(Line {
            y0: 0.0,
            slope: 0.0,
            w: 0.0,
            imp: TNorm::Minimum,
        });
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

/// Walks the aggregated set exactly, piece by piece in increasing abscissa, into `sink`.
#[allow(clippy::too_many_arguments)]
fn exact_walk(
    sink: &mut Sink,
    output: usize,
    acts_in: &[Activated],
    terms: &[Term],
    agg: SNorm,
    min: f64,
    max: f64,
    vars: Vars<'_>,
    sc: &mut Scratch,
) {
    sc.reset_lost();
    let Scratch {
        tables,
        merged,
        points,
        lines,
        cuts,
        stack,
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
    let pl = acts.iter().all(|a| {
        terms
            .get(a.term)
            .is_some_and(|t| t.kind.is_piecewise_linear())
    });
    let linear = pl && is_linear_combination(agg, acts);
    if let (true, Some(Some(table))) = (linear, tables.get(output)) {
        // fast path: the pieces of every term were found at build time
        let n = table.xs.len().saturating_sub(1);
        let mut pieces = 0usize;
        for (i, w) in table.xs.windows(2).enumerate() {
            let [a, b] = *w else { continue };
            lines.clear();
            for act in acts {
                if let Some(Some((y0, slope))) = table.lines.get(act.term * n + i) {
                    push(
                        lines,
                        Line {
                            y0: *y0,
                            slope: *slope,
                            w: act.degree,
                            imp: act.implication.unwrap_or(TNorm::Minimum),
                        },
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
                    max - min,
                    stack,
                    &mut pieces,
                    sink,
                );
            }
        }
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
            // cut at the kinks: clipping crossings μ_k(x) = w_k (min implication) and, for
            // max/min aggregation, crossings of two activated terms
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
                    adaptive(&f, c, d, tol, span, stack, &mut pieces, acc);
                }
            }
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
                Line {
                    y0: y1 - slope * (x1 - a),
                    slope,
                    w: act.degree,
                    imp: act.implication.unwrap_or(TNorm::Minimum),
                },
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
#[allow(clippy::too_many_arguments)]
fn exact_centroid(
    output: usize,
    acts: &[Activated],
    terms: &[Term],
    agg: SNorm,
    min: f64,
    max: f64,
    vars: Vars<'_>,
    sc: &mut Scratch,
) -> f64 {
    let mut sink = Sink::Moments {
        area: 0.0,
        moment: 0.0,
    };
    exact_walk(&mut sink, output, acts, terms, agg, min, max, vars, sc);
    if sc.lost() {
        return f64::NAN;
    }
    match sink {
        Sink::Moments { area, moment } => moment / area,
        Sink::Bisect { .. } => f64::NAN,
    }
}

/// The exact bisector: the abscissa that splits the area in two halves (NaN if it is 0).
#[allow(clippy::too_many_arguments)]
fn exact_bisector(
    output: usize,
    acts: &[Activated],
    terms: &[Term],
    agg: SNorm,
    min: f64,
    max: f64,
    vars: Vars<'_>,
    sc: &mut Scratch,
) -> f64 {
    let mut sink = Sink::Moments {
        area: 0.0,
        moment: 0.0,
    };
    exact_walk(&mut sink, output, acts, terms, agg, min, max, vars, sc);
    if sc.lost() {
        return f64::NAN;
    }
    let Sink::Moments { area, .. } = sink else {
        return f64::NAN;
    };
    if area.is_nan() || area <= 0.0 {
        return f64::NAN;
    }
    let mut sink = Sink::Bisect {
        target: 0.5 * area,
        sum: 0.0,
        at: f64::NAN,
    };
    exact_walk(&mut sink, output, acts, terms, agg, min, max, vars, sc);
    if sc.lost() {
        return f64::NAN;
    }
    match sink {
        Sink::Bisect { at, .. } => at,
        Sink::Moments { .. } => f64::NAN,
    }
}

#[cfg(test)]
mod tests {
    //! The new integrator against the oracle, bit for bit: on the paper's scheduler over a
    //! dense grid of its inputs, and on random piecewise-linear and curved outputs.

    use super::*;
    use crate::defuzz::{FuzzyOutput, PlTable as Table, Scratch as NewScratch, exact};
    use crate::system::{FuzzySystem, System};
    use crate::term::TermKind;
    use alloc::format;
    use alloc::string::String;
    use proptest::prelude::*;

    /// How far a result may be from the oracle's, relative to the output's scale (the larger
    /// of its span and the magnitudes of its ends): rounding, not method.
    pub(super) const BOUND: f64 = 1e-12;

    /// Within [`BOUND`] of the output range `(min, max)`'s scale, or both NaN.
    fn same(new: f64, old: f64, (min, max): (f64, f64)) -> bool {
        let scale = (max - min).max(min.abs()).max(max.abs());
        (new - old).abs() <= BOUND * scale || (new.is_nan() && old.is_nan())
    }

    /// The new centroid and bisector of `acts` (with the table when `tabulate` and the terms
    /// allow one, else without) against the oracle's with the same choice.
    fn compare(
        acts: &[Activated],
        terms: &[Term],
        agg: SNorm,
        (min, max): (f64, f64),
        tabulate: bool,
    ) -> Result<(), String> {
        let mut old = Scratch::for_output(terms, min, max, tabulate);
        let oc = exact_centroid(0, acts, terms, agg, min, max, Vars::EMPTY, &mut old);
        let ob = exact_bisector(0, acts, terms, agg, min, max, Vars::EMPTY, &mut old);
        let table = if tabulate {
            Table::new(terms, min, max)
        } else {
            None
        };
        let out = FuzzyOutput {
            acts,
            terms,
            agg,
            min,
            max,
            vars: Vars::EMPTY,
            table: table.as_ref(),
        };
        let mut sc = NewScratch::new(1 << 12, 1 << 14, 1 << 16, terms.len());
        let (nc, nb) = (
            exact::centroid(&out, &mut sc),
            exact::bisector(&out, &mut sc),
        );
        if same(nc, oc, (min, max)) && same(nb, ob, (min, max)) {
            Ok(())
        } else {
            Err(format!(
                "centroid {nc:e} vs {oc:e}, bisector {nb:e} vs {ob:e} (tabulated: {}) for \
                 {acts:?} of {terms:?}, {agg:?} on [{min}, {max}]",
                table.is_some()
            ))
        }
    }

    /// The paper's scheduler with these output ranges, as built and with every output
    /// integrated directly (whose activations the oracle integrates).
    fn paper(outputs: [(f64, f64); 3]) -> (System, System) {
        let e = crate::testing::paper_engine(outputs);
        (
            e.clone().build().expect("paper scheduler builds"),
            System::unaliased(e),
        )
    }

    /// Evaluates `s` at `x` and checks every output against the oracle on the activations
    /// the system fired: the system's own value against the old centroid, and with `full`
    /// also both integrals with and without the table.
    fn check_paper(
        (s, direct): &mut (System, System),
        x: [f64; 2],
        full: bool,
    ) -> Result<(), String> {
        let mut y = [0.0; 3];
        s.evaluate(&x, &mut y).map_err(|e| format!("{e}"))?;
        direct
            .evaluate(&x, &mut [0.0; 3])
            .map_err(|e| format!("{e}"))?;
        for (j, &yj) in y.iter().enumerate() {
            let s = &*direct;
            let v = &s.engine().outputs[j];
            let (acts, table) = s.fuzzy_output(j);
            if table.is_none() {
                return Err(format!("output {j} has no table"));
            }
            let mut old = Scratch::for_output(&v.terms, v.min, v.max, true);
            let (min, max) = (v.min, v.max);
            let want = exact_centroid(
                0,
                acts,
                &v.terms,
                SNorm::Maximum,
                min,
                max,
                Vars::EMPTY,
                &mut old,
            );
            if !same(yj, want, (min, max)) {
                return Err(format!("at {x:?}, output {j}: {yj:e} vs the old {want:e}"));
            }
            for tabulate in [true, false].into_iter().filter(|_| full) {
                compare(acts, &v.terms, SNorm::Maximum, (min, max), tabulate)
                    .map_err(|e| format!("at {x:?}, output {j}: {e}"))?;
            }
        }
        Ok(())
    }

    #[test]
    fn paper_scheduler_agrees_with_the_old_centroid_on_a_dense_grid() {
        // e_v and e_omega a little beyond their ranges, through every vertex of their terms
        let mut s = paper([(0.0, 20.0), (0.0, 3.0), (0.0, 0.7)]);
        for i in -120..=120 {
            for j in -120..=120 {
                let x = [f64::from(i) / 96.0, f64::from(j) / 48.0];
                if let Err(e) = check_paper(&mut s, x, false) {
                    panic!("{e}");
                }
            }
        }
    }

    #[test]
    fn paper_scheduler_agrees_with_the_old_centroid_with_other_gain_ranges() {
        let mut s = paper([(0.5, 7.3), (-1.1, 0.13), (1e-3, 2e-3)]);
        for i in -30..=30 {
            for j in -30..=30 {
                let x = [f64::from(i) / 25.0 + 0.013, f64::from(j) / 12.0 - 0.007];
                if let Err(e) = check_paper(&mut s, x, true) {
                    panic!("{e}");
                }
            }
        }
    }

    /// A vertex in `[-1, 2]`: on a grid of eighths (shared vertices, crossings on them) or
    /// anywhere.
    fn vertex() -> impl Strategy<Value = f64> {
        prop_oneof![(-8i32..=16).prop_map(|k| f64::from(k) / 8.0), -1.0f64..2.0]
    }

    fn sorted<const N: usize>() -> impl Strategy<Value = [f64; N]> {
        proptest::array::uniform::<_, N>(vertex()).prop_map(|mut v| {
            v.sort_by(f64::total_cmp);
            v
        })
    }

    fn linear_term() -> impl Strategy<Value = TermKind> {
        prop_oneof![
            4 => sorted::<3>().prop_map(|[a, b, c]| TermKind::Triangle { a, b, c }),
            3 => sorted::<4>().prop_map(|[a, b, c, d]| TermKind::Trapezoid { a, b, c, d }),
            1 => sorted::<2>().prop_map(|[start, end]| TermKind::Rectangle { start, end }),
            1 => (vertex(), vertex()).prop_map(|(start, end)| TermKind::Ramp { start, end }),
        ]
    }

    fn curved_term() -> impl Strategy<Value = TermKind> {
        (vertex(), 0.05f64..0.5).prop_map(|(mean, sd)| TermKind::Gaussian { mean, sd })
    }

    /// Activations of `n` terms: degrees on a grid of eighths, 1, anywhere in (0, 1], or 0
    /// (a negative firing threshold lets those fire); implications from one of a few
    /// palettes (one kind, or mixed).
    fn activations(n: usize) -> impl Strategy<Value = Vec<Activated>> {
        let degree = prop_oneof![
            3 => Just(1.0),
            3 => (1i32..=8).prop_map(|k| f64::from(k) / 8.0),
            3 => 1e-3f64..=1.0,
            1 => Just(0.0),
        ];
        let palette = prop_oneof![
            3 => Just(alloc::vec![None]),
            3 => Just(alloc::vec![Some(TNorm::Minimum)]),
            3 => Just(alloc::vec![Some(TNorm::AlgebraicProduct)]),
            2 => Just(alloc::vec![Some(TNorm::Minimum), Some(TNorm::AlgebraicProduct)]),
            1 => Just(alloc::vec![None, Some(TNorm::Minimum)]),
            1 => Just(alloc::vec![Some(TNorm::BoundedDifference)]),
        ];
        (
            palette,
            prop::collection::vec((0..n, degree, 0usize..2), 1..8),
        )
            .prop_map(|(palette, v)| {
                v.into_iter()
                    .map(|(term, degree, k)| Activated {
                        term,
                        degree,
                        implication: palette.get(k % palette.len()).copied().flatten(),
                    })
                    .collect()
            })
    }

    fn aggregation() -> impl Strategy<Value = SNorm> {
        prop_oneof![
            6 => Just(SNorm::Maximum),
            2 => Just(SNorm::UnboundedSum),
            1 => Just(SNorm::AlgebraicSum),
        ]
    }

    fn range() -> impl Strategy<Value = (f64, f64)> {
        prop_oneof![Just((0.0, 1.0)), Just((-0.5, 1.5)), Just((0.1, 0.9))]
    }

    /// Up to six piecewise-linear terms and activations of them.
    fn linear_output() -> impl Strategy<Value = (Vec<Term>, Vec<Activated>)> {
        prop::collection::vec(linear_term(), 1..=6).prop_flat_map(|kinds| {
            let n = kinds.len();
            let terms: Vec<Term> = kinds
                .into_iter()
                .enumerate()
                .map(|(k, kind)| Term::new(format!("t{k}"), kind))
                .collect();
            (Just(terms), activations(n))
        })
    }

    /// Up to four terms, some of them Gaussian, and activations of them.
    fn curved_output() -> impl Strategy<Value = (Vec<Term>, Vec<Activated>)> {
        prop::collection::vec(prop_oneof![linear_term(), curved_term()], 1..=4).prop_flat_map(
            |kinds| {
                let n = kinds.len();
                let terms: Vec<Term> = kinds
                    .into_iter()
                    .enumerate()
                    .map(|(k, kind)| Term::new(format!("t{k}"), kind))
                    .collect();
                (Just(terms), activations(n))
            },
        )
    }

    /// Failures are kept beside this file, in `oracle.proptest-regressions` (proptest's
    /// default place is parallel to `src/`, which this file is not in).
    fn regressions() -> Option<alloc::boxed::Box<dyn proptest::test_runner::FailurePersistence>> {
        Some(alloc::boxed::Box::new(
            proptest::test_runner::FileFailurePersistence::WithSource("proptest-regressions"),
        ))
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            failure_persistence: regressions(),
            ..ProptestConfig::with_cases(1000)
        })]

        #[test]
        fn paper_scheduler_agrees_with_the_old_centroid_anywhere(
            ev in -1.5f64..1.5,
            ew in -3.0f64..3.0,
        ) {
            let mut s = paper([(0.0, 20.0), (0.0, 3.0), (0.0, 0.7)]);
            let r = check_paper(&mut s, [ev, ew], true);
            prop_assert!(r.is_ok(), "{:?}", r);
        }

        #[test]
        fn random_piecewise_linear_outputs_agree_with_the_old_integrals(
            (terms, acts) in linear_output(),
            agg in aggregation(),
            range in range(),
        ) {
            for tabulate in [true, false] {
                let r = compare(&acts, &terms, agg, range, tabulate);
                prop_assert!(r.is_ok(), "{:?}", r);
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig {
            failure_persistence: regressions(),
            ..ProptestConfig::with_cases(200)
        })]

        #[test]
        fn random_curved_outputs_agree_with_the_old_integrals(
            (terms, acts) in curved_output(),
            agg in aggregation(),
            range in range(),
        ) {
            let r = compare(&acts, &terms, agg, range, true);
            prop_assert!(r.is_ok(), "{:?}", r);
        }
    }
}
