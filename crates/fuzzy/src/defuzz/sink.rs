//! [`Sink`]: what an exact walk over the aggregated set's pieces computes — the moments
//! `∫μ`, `∫x·μ` (centroid) or the abscissa where the running area reaches a target
//! (bisector).
//!
//! On a piece `[c, d]` where `μ` is linear from `f_c` to `f_d`,
//!
//! ```text
//! ∫_c^d μ = (d−c)(f_c+f_d)/2,     ∫_c^d x·μ = (d−c)(f_c(2c+d) + f_d(c+2d))/6,
//! ```
//!
//! and the area `∫_c^{c+t} μ = f_c·t + k·t²/2` (`k` the slope) reaches `r` at
//! `t = 2r / (f_c + √(f_c² + 2kr))`, the root without cancellation.

use crate::defuzz::gauss_kronrod::gk15;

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
    pub(crate) fn linear(&mut self, c: f64, d: f64, fc: f64, fd: f64) {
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
    pub(crate) fn smooth(&mut self, lo: f64, hi: f64, a: f64, m: f64, f: &dyn Fn(f64) -> f64) {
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
