//! The aggregate of a few activated lines on one piece, integrated directly.
//!
//! On a piece `[a, b]` of the output range every activated piecewise-linear term is one
//! line `L_k`, and its activation is `g_k = min(L_k, w_k)` (clipped, `min` implication) or
//! `g_k = w_k·L_k` (scaled, product). Each clipped `g_k` has at most one kink, where
//! `L_k = w_k`; between consecutive kinks every `g_k` is a single line. There
//!
//! - the **sum** `Σ g_k` (unbounded-sum aggregation) is one line, and
//! - the **maximum** `max_k g_k` is the upper envelope of the lines: starting from the
//!   highest line at the left end (the steeper one on a tie), the envelope changes only to a
//!   steeper line, at the nearest crossing ahead, so it has at most `n − 1` corners and is
//!   found without sorting any crossings.
//!
//! Each straight stretch goes to the [`Sink`] in closed form, with the aggregate evaluated at
//! its ends — the same pieces as cutting at every pairwise crossing, without the candidates
//! that are not corners.

use crate::defuzz::line::Line;
use crate::defuzz::sink::Sink;
use crate::norm::{SNorm, TNorm};

/// Most lines handled here; more go to the general cutter.
pub(crate) const SMALL: usize = 4;

/// Integrates `max_k g_k` (`agg` Maximum) or `Σ g_k` (UnboundedSum) of `lines` over
/// `[a, b]` into `acc`; `lines.len() ≤ SMALL`.
pub(crate) fn envelope(a: f64, b: f64, lines: &[Line], agg: SNorm, acc: &mut impl Sink) {
    if let [l] = lines {
        // one activated term: a line, clipped at w (min) or scaled by w (product)
        let at = |x: f64| l.y0 + l.slope * (x - a);
        let (ya, yb) = (at(a), at(b));
        match l.imp {
            TNorm::AlgebraicProduct => acc.linear(a, b, l.w * ya, l.w * yb),
            _ => {
                let x = if l.slope != 0.0 {
                    a + (l.w - l.y0) * l.inv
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
        return;
    }
    if let ([l0, l1], SNorm::Maximum) = (lines, agg) {
        // the common case, without branches on the data: the kinks clamped into [a, b]
        // (an absent kink is b) cut the piece in three, each with at most one corner
        let (k0, k1) = (kink(l0, a, b), kink(l1, a, b));
        let xs = [a, k0.min(k1), k0.max(k1), b];
        let (mut c, mut y0, mut y1) = (a, g(l0, a, a), g(l1, a, a));
        for &d in xs.iter().skip(1) {
            let (z0, z1) = (g(l0, a, d), g(l1, a, d));
            two(c, d, (y0, y1), (z0, z1), acc);
            (c, y0, y1) = (d, z0, z1);
        }
        return;
    }
    // the interior kinks of the clipped lines, sorted
    let mut kinks = [0.0f64; SMALL];
    let mut nk = 0usize;
    for l in lines {
        if l.imp != TNorm::AlgebraicProduct && l.slope != 0.0 {
            let x = a + (l.w - l.y0) * l.inv;
            if x > a && x < b {
                if let Some(slot) = kinks.get_mut(nk) {
                    *slot = x;
                    nk += 1;
                }
            }
        }
    }
    let kinks = kinks.get_mut(..nk).unwrap_or(&mut []);
    // insertion sort: at most SMALL values
    for i in 1..kinks.len() {
        let mut j = i;
        while j > 0 && kinks[j - 1] > kinks[j] {
            kinks.swap(j - 1, j);
            j -= 1;
        }
    }
    let n = lines.len().min(SMALL);
    // between kinks each g_k is one line, so its values at the ends define it
    let g = |l: &Line, x: f64| g(l, a, x);
    let mut yc = [0.0f64; SMALL];
    for (y, l) in yc.iter_mut().zip(lines) {
        *y = g(l, a);
    }
    let mut c = a;
    for &d in kinks.iter().chain(core::iter::once(&b)) {
        if d <= c {
            continue;
        }
        let mut yd = [0.0f64; SMALL];
        for (y, l) in yd.iter_mut().zip(lines) {
            *y = g(l, d);
        }
        let (ys, zs) = (yc.get(..n).unwrap_or(&[]), yd.get(..n).unwrap_or(&[]));
        if agg != SNorm::Maximum {
            // a sum of lines is a line
            acc.linear(c, d, ys.iter().sum(), zs.iter().sum());
        } else if let ([y0, y1], [z0, z1]) = (ys, zs) {
            two(c, d, (*y0, *y1), (*z0, *z1), acc);
        } else {
            upper(c, d, ys, zs, acc);
        }
        yc = yd;
        c = d;
    }
}

/// `max(a, b, 0)` (the aggregate of two activations with maximum; NaN-ignoring).
#[inline]
fn max3(a: f64, b: f64) -> f64 {
    0.0f64.max(a).max(b)
}

/// The activation `g(x)` of line `l` of the piece starting at `a`: `min(L(x), w)` or
/// `w·L(x)`.
#[inline]
fn g(l: &Line, a: f64, x: f64) -> f64 {
    let y = l.y0 + l.slope * (x - a);
    match l.imp {
        TNorm::AlgebraicProduct => l.w * y,
        _ => crate::norm::min(y, l.w),
    }
}

/// Where clipped line `l` meets its level `w`, clamped into `[a, b]` (`b` if it has no kink).
#[inline]
fn kink(l: &Line, a: f64, b: f64) -> f64 {
    if l.imp == TNorm::AlgebraicProduct || l.slope == 0.0 {
        return b;
    }
    let x = a + (l.w - l.y0) * l.inv;
    if x > a && x < b { x } else { b }
}

/// The maximum of two lines on `[c, d]` (values `y` at `c`, `z` at `d`), and of 0: two
/// stretches split where the lines cross (the second is empty when they do not).
#[inline(always)]
fn two(c: f64, d: f64, (y0, y1): (f64, f64), (z0, z1): (f64, f64), acc: &mut impl Sink) {
    let (p, q) = (y0 - y1, z0 - z1);
    let cross = (p > 0.0 && q < 0.0) || (p < 0.0 && q > 0.0);
    let t = if cross { p / (p - q) } else { 1.0 };
    let x = if cross { c + (d - c) * t } else { d };
    let (fc, fd) = (max3(y0, y1), max3(z0, z1));
    let fx = if cross {
        max3(y0 + (z0 - y0) * t, y1 + (z1 - y1) * t)
    } else {
        fd
    };
    acc.linear(c, x, fc, fx);
    acc.linear(x, d, fx, fd);
}

/// The upper envelope on `[c, d]` of the lines through `(c, ys[k])` and `(d, zs[k])`.
fn upper(c: f64, d: f64, ys: &[f64], zs: &[f64], acc: &mut impl Sink) {
    let h = d - c;
    let n = ys.len().min(zs.len());
    let at = |k: usize, x: f64| match (ys.get(k), zs.get(k)) {
        (Some(&y), Some(&z)) => y + (z - y) * ((x - c) / h),
        _ => 0.0,
    };
    let slope = |k: usize| match (ys.get(k), zs.get(k)) {
        (Some(&y), Some(&z)) => (z - y) / h,
        _ => 0.0,
    };
    let env = |x: f64| (0..n).fold(0.0, |r, k| crate::norm::max(r, at(k, x)));
    // the highest line at c, the steeper one on a tie
    let mut cur = 0usize;
    for k in 1..n {
        let (yk, yc) = (at(k, c), at(cur, c));
        if yk > yc || (yk == yc && slope(k) > slope(cur)) {
            cur = k;
        }
    }
    let (mut x, mut fx) = (c, env(c));
    // each step moves to a strictly steeper line: at most n − 1 corners
    for _ in 0..n {
        let (yc, sc) = (at(cur, x), slope(cur));
        let mut next: Option<(f64, usize)> = None;
        for j in 0..n {
            let sj = slope(j);
            if sj > sc {
                let xj = (x + (yc - at(j, x)) / (sj - sc)).max(x);
                let better = match next {
                    None => true,
                    Some((xb, jb)) => xj < xb || (xj == xb && sj > slope(jb)),
                };
                if xj < d && better {
                    next = Some((xj, j));
                }
            }
        }
        let Some((xj, j)) = next else { break };
        if xj > x {
            let fj = env(xj);
            acc.linear(x, xj, fx, fj);
            x = xj;
            fx = fj;
        }
        cur = j;
    }
    acc.linear(x, d, fx, env(d));
}
