//! The classical fourth-order Runge–Kutta method.

use super::{OdeState, combine, zeros_like};

/// Classical Runge–Kutta 4 with fixed step: `y ← y + h/6 (k1 + 2k2 + 2k3 + k4)`. Global error
/// O(h⁴); stability on the negative real axis for `|λ h| ≤ 2.785`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Rk4;

impl Rk4 {
    /// Advances `y` from `t` to `t + h` in one step. Allocation-free (5 stack copies of the
    /// state), 4 evaluations of `f`.
    #[inline]
    pub fn step<S, F>(f: &mut F, t: f64, h: f64, y: &mut S)
    where
        S: OdeState,
        F: FnMut(f64, &S, &mut S),
    {
        let mut k1 = zeros_like(y);
        let mut k2 = zeros_like(y);
        let mut k3 = zeros_like(y);
        let mut k4 = zeros_like(y);
        let mut tmp = zeros_like(y);
        let half = 0.5 * h;
        f(t, y, &mut k1);
        combine(&mut tmp, y, half, &[(1.0, &k1)]);
        f(t + half, &tmp, &mut k2);
        combine(&mut tmp, y, half, &[(1.0, &k2)]);
        f(t + half, &tmp, &mut k3);
        combine(&mut tmp, y, h, &[(1.0, &k3)]);
        f(t + h, &tmp, &mut k4);
        let h6 = h / 6.0;
        let (k1, k2, k3, k4) = (k1.as_slice(), k2.as_slice(), k3.as_slice(), k4.as_slice());
        for ((((yi, a), b), c), d) in y.as_mut_slice().iter_mut().zip(k1).zip(k2).zip(k3).zip(k4) {
            *yi += h6 * (a + 2.0 * b + 2.0 * c + d);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = cos(t) y: y = exp(sin t); the error at t = 1 falls as h⁴.
    #[test]
    fn fourth_order_on_scalar_ode() {
        let exact = 1.0_f64.sin().exp();
        let err = |n: usize| {
            let h = 1.0 / n as f64;
            let mut y = [1.0];
            let mut f = |t: f64, y: &[f64; 1], d: &mut [f64; 1]| d[0] = t.cos() * y[0];
            for k in 0..n {
                Rk4::step(&mut f, k as f64 * h, h, &mut y);
            }
            (y[0] - exact).abs()
        };
        let ratio = err(20) / err(40);
        assert!((ratio - 16.0).abs() < 1.0, "ratio {ratio}");
    }
}
