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
pub(crate) trait Sink {
    /// A piece on `[c, d]` where `μ` is linear from `fc` to `fd`.
    fn linear(&mut self, c: f64, d: f64, fc: f64, fd: f64);
    /// A smooth piece on `[lo, hi]` with the given integrals `a = ∫f`, `m = ∫x·f`.
    fn smooth(&mut self, lo: f64, hi: f64, a: f64, m: f64, f: &dyn Fn(f64) -> f64);
}

/// Accumulates `∫μ` and `∫x·μ`, piece by piece in the order the walk hands them over, as
/// `2∫μ` and `6∫x·μ` (the closed forms without their constant divisors, applied once).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Moments {
    area2: f64,
    moment6: f64,
}

impl Moments {
    /// `∫μ`.
    pub(crate) fn area(&self) -> f64 {
        0.5 * self.area2
    }

    /// `∫x·μ / ∫μ`.
    pub(crate) fn centroid(&self) -> f64 {
        self.moment6 / (3.0 * self.area2)
    }
}

/// Finds the abscissa `at` where `∫_min^x μ` reaches `target` (NaN until found).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bisect {
    pub target: f64,
    pub sum: f64,
    pub at: f64,
}

impl Sink for Moments {
    #[inline(always)]
    fn linear(&mut self, c: f64, d: f64, fc: f64, fd: f64) {
        let h = d - c;
        self.area2 += h * (fc + fd);
        self.moment6 += h * (fc * (2.0 * c + d) + fd * (c + 2.0 * d));
    }

    fn smooth(&mut self, _lo: f64, _hi: f64, a: f64, m: f64, _f: &dyn Fn(f64) -> f64) {
        self.area2 += 2.0 * a;
        self.moment6 += 6.0 * m;
    }
}

impl Sink for Bisect {
    fn linear(&mut self, c: f64, d: f64, fc: f64, fd: f64) {
        if !self.at.is_nan() {
            return;
        }
        let h = d - c;
        let piece = 0.5 * h * (fc + fd);
        if self.sum + piece >= self.target && piece > 0.0 {
            // ∫_c^{c+t} μ = fc·t + k·t²/2 = r, k = (fd − fc)/h
            let r = (self.target - self.sum).max(0.0);
            let k = (fd - fc) / h;
            let disc = (fc * fc + 2.0 * k * r).max(0.0);
            let den = fc + libm::sqrt(disc);
            let t = if den > 0.0 { 2.0 * r / den } else { 0.0 };
            self.at = c + t.clamp(0.0, h);
        }
        self.sum += piece;
    }

    fn smooth(&mut self, lo: f64, hi: f64, a: f64, _m: f64, f: &dyn Fn(f64) -> f64) {
        if !self.at.is_nan() {
            return;
        }
        if self.sum + a >= self.target && a > 0.0 {
            // bisection on x with the 15-point rule on [lo, x] (the piece is smooth)
            let r = self.target - self.sum;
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
            self.at = 0.5 * (l + h);
        }
        self.sum += a;
    }
}
