//! Adaptive Gauss–Kronrod quadrature (7–15 points) for the smooth pieces of curved
//! aggregates, and the root finder that locates their kinks.

use crate::defuzz::buffer::{Buf, push};
use crate::defuzz::gauss_kronrod::gk15;
use crate::defuzz::sink::Sink;

/// Deepest bisection of one interval.
pub(crate) const MAX_DEPTH: u32 = 48;
/// Most subintervals of one integration (the bounded time of an evaluation).
pub(crate) const MAX_PIECES: usize = 4000;
/// Relative tolerance of the adaptive quadrature.
pub(crate) const REL_TOL: f64 = 1e-13;

/// A pending interval of the adaptive integrator with its Kronrod estimates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pending {
    lo: f64,
    hi: f64,
    depth: u32,
    area: f64,
    moment: f64,
}

/// Adds the integrals of `f` and `x·f` on `[a, b]` to `acc`, adaptively: an interval is
/// accepted when the Kronrod estimate of the whole agrees with the sum over its halves and
/// each half's Gauss–Kronrod difference is within the tolerance (both tests, so that a
/// feature that one 15-point rule does not see is still caught).
#[allow(clippy::too_many_arguments)]
pub(crate) fn adaptive(
    f: &dyn Fn(f64) -> f64,
    a: f64,
    b: f64,
    tol: (f64, f64),
    span: f64,
    stack: &mut Buf<Pending>,
    pieces: &mut usize,
    acc: &mut impl Sink,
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

/// Samples per piece when looking for sign changes.
pub(crate) const ROOT_SAMPLES: usize = 12;

/// Pushes onto `out` the roots of `g` in `(a, b)` found by sign changes over
/// [`ROOT_SAMPLES`] sub-intervals, refined by bisection to the last bit.
pub(crate) fn roots(g: &dyn Fn(f64) -> f64, a: f64, b: f64, out: &mut Buf<f64>) {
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
