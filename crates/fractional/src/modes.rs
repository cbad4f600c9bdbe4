//! The engine shared by the sum-of-exponentials and the Oustaloup methods: a convolution
//! `y(t) = ∫₀ᵗ K(t − s) g(s) ds` whose kernel is known as a sum of first-order modes
//! `K(τ) ≈ Σⱼ cⱼ e^{−rⱼ τ}` on lags τ ≥ dt, plus the exact kernel moments on the newest
//! interval `[t_{k−1}, t_k]`.
//!
//! The input `g` is the piecewise-quadratic interpolant of the samples (or its derivative, for
//! derivative-type operators), and every mode is discretised *exactly* for that interpolant:
//! per step and mode this costs one decay and three multiply–adds, with coefficients computed
//! once at construction (no `powf`, no allocation, the same cost at t = 1 s and t = 1 h).
//!
//! * History: `Sⱼ(t_k) = ∫₀^{t_{k−1}} cⱼ e^{−rⱼ(t_k − s)} g(s) ds` obeys
//!   `Sⱼ(t_k) = e^{−rⱼ dt} Sⱼ(t_{k−1}) + (contribution of [t_{k−2}, t_{k−1}])`; that interval is
//!   interpolated through the samples `k−2, k−1, k` (available by then).
//! * Newest interval: `∫_{t_{k−1}}^{t_k} K(t_k − s) g(s) ds` with the quadratic through
//!   `k−2, k−1, k` (linear on the very first interval), integrated against the exact kernel
//!   moments `Λₙ = ∫₀^{dt} K(τ) (τ/dt)ⁿ dτ`.
//! * Derivative-type operators convolve the *derivative* of the interpolant, which costs one
//!   order; they interpolate with cubics through four samples instead (history interval
//!   `[t_{k−2}, t_{k−1}]` through `k−3 … k`, newest interval through `k−3 … k`), written on the
//!   backward differences of the samples (a constant input gives exactly zero), which brings
//!   D^μ sin t from ~1e-7 to ~1e-10 at dt = 1 ms at the same cost.

use crate::quadrature::exp_moments;

/// Largest number of modes an operator may hold.
pub const MAX_MODES: usize = 144;

/// How the samples drive the convolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Drive {
    /// `g` is the interpolant of the samples (integrals, filters).
    Value,
    /// `g` is the derivative of the interpolant (Caputo form of derivative-type operators);
    /// with `jump`, a step of height u₀ at t = 0 (zero initial history) is added, which turns the
    /// Caputo form into the Riemann–Liouville one.
    Slope {
        /// include the step at t = 0
        jump: bool,
    },
}

/// A set of at most `M` first-order modes `cⱼ e^{−rⱼ τ}`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ModeSet<const M: usize> {
    len: usize,
    rate: [f64; M],
    weight: [f64; M],
}

impl<const M: usize> ModeSet<M> {
    pub(crate) fn new() -> Self {
        Self {
            len: 0,
            rate: [0.0; M],
            weight: [0.0; M],
        }
    }

    /// Adds a mode with decay rate `rate` (1/s, ≥ 0) and weight `weight`; modes beyond the
    /// capacity are dropped (callers size their sets below `M`).
    pub(crate) fn push(&mut self, rate: f64, weight: f64) {
        if self.len < M {
            self.rate[self.len] = rate;
            self.weight[self.len] = weight;
            self.len += 1;
        }
    }

    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// `Σⱼ cⱼ e^{−rⱼ τ}`.
    #[cfg(test)]
    pub(crate) fn eval(&self, tau: f64) -> f64 {
        (0..self.len)
            .map(|j| self.weight[j] * libm::exp(-self.rate[j] * tau))
            .sum()
    }

    /// The newest-interval moments `Λₙ` of the kernel the modes define.
    pub(crate) fn local_moments(&self, dt: f64) -> [f64; 3] {
        let mut out = [0.0; 3];
        for j in 0..self.len {
            let m = exp_moments(self.rate[j] * dt);
            for n in 0..3 {
                out[n] += self.weight[j] * dt * m[n];
            }
        }
        out
    }
}

/// The discretised convolution (see the module docs).
///
/// Internally the three per-mode coefficients act on an input triple `x = (x_a, x_b, x_c)`:
/// the samples `(g_{k−2}, g_{k−1}, g_k)` for the value drive, the backward differences
/// `(Δ₃, Δ₂, Δ₁) = (g_{k−2} − g_{k−3}, g_{k−1} − g_{k−2}, g_k − g_{k−1})` for the derivative drive
/// (so that a constant input gives exactly zero).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ModeBank<const M: usize> {
    len: usize,
    decay: [f64; M],
    wa: [f64; M],
    wb: [f64; M],
    wc: [f64; M],
    jump: [f64; M],
    state: [f64; M],
    /// Σⱼ of wa, wb, wc
    sums: [f64; 3],
    initial: f64,
    first: [f64; 2],
    /// newest-interval weights on x_a, x_b, x_c
    newest: [f64; 3],
    /// derivative drive (differences, cubic interpolation)
    slope: bool,
    direct: f64,
    /// 0 before the first sample, 1 after it, 2 after two, 3 after three or more
    phase: u8,
    g0: f64,
    g1: f64,
    g2: f64,
    g3: f64,
}

impl<const M: usize> ModeBank<M> {
    /// A bank for the kernel `modes` (lags ≥ dt) with newest-interval moments `local`, driven as
    /// `drive`, plus a direct feed-through `direct · g_k`.
    pub(crate) fn new(
        modes: &ModeSet<M>,
        local: [f64; 3],
        drive: Drive,
        direct: f64,
        dt: f64,
    ) -> Self {
        let slope = matches!(drive, Drive::Slope { .. });
        let mut bank = Self {
            len: modes.len,
            decay: [0.0; M],
            wa: [0.0; M],
            wb: [0.0; M],
            wc: [0.0; M],
            jump: [0.0; M],
            state: [0.0; M],
            sums: [0.0; 3],
            initial: 0.0,
            first: [0.0; 2],
            newest: [0.0; 3],
            slope,
            direct,
            phase: 0,
            g0: 0.0,
            g1: 0.0,
            g2: 0.0,
            g3: 0.0,
        };
        for j in 0..modes.len {
            let c = modes.weight[j];
            let x = modes.rate[j] * dt;
            let e = libm::exp(-x);
            let [m0, m1, m2] = exp_moments(x);
            bank.decay[j] = e;
            match drive {
                Drive::Value => {
                    // quadratic through k−2, k−1, k on [t_{k−2}, t_{k−1}] (φ = 1, 0, −1)
                    bank.wa[j] = c * dt * e * 0.5 * (m1 + m2);
                    bank.wb[j] = c * dt * e * (m0 - m2);
                    bank.wc[j] = c * dt * e * 0.5 * (m2 - m1);
                }
                Drive::Slope { jump } => {
                    // derivative of the cubic through k−3, k−2, k−1, k (φ = 2, 1, 0, −1);
                    // ∫ e^{−x(1+φ)} (−L'(φ)) dφ with L' = c2 φ² + c1 φ + c0
                    let w = |c2: f64, c1: f64, c0: f64| -c * e * (c2 * m2 + c1 * m1 + c0 * m0);
                    let wk = w(-0.5, 1.0, -1.0 / 3.0);
                    let wk1 = w(1.5, -2.0, -0.5);
                    let wk2 = w(-1.5, 1.0, 1.0);
                    // on the differences Δ₁, Δ₂, Δ₃
                    bank.wc[j] = wk;
                    bank.wb[j] = wk + wk1;
                    bank.wa[j] = wk + wk1 + wk2;
                    if jump {
                        bank.jump[j] = c * e;
                    }
                }
            }
            bank.sums[0] += bank.wa[j];
            bank.sums[1] += bank.wb[j];
            bank.sums[2] += bank.wc[j];
        }
        let [l0, l1, l2] = local;
        match drive {
            Drive::Value => {
                bank.newest = [
                    0.5 * (l2 - l1),
                    2.0 * l1 - l2,
                    0.5 * (l2 - 3.0 * l1 + 2.0 * l0),
                ];
                bank.first = [l0 - l1, l1];
            }
            Drive::Slope { jump } => {
                bank.first = [l0 / dt, -l0 / dt];
                // derivative of the cubic through k, k−1, k−2, k−3 (ψ = 0, 1, 2, 3)
                let w = |c2: f64, c1: f64, c0: f64| -(c2 * l2 + c1 * l1 + c0 * l0) / dt;
                let n0 = w(-0.5, 2.0, -11.0 / 6.0);
                let n1 = w(1.5, -5.0, 3.0);
                let n2 = w(-1.5, 4.0, -1.5);
                bank.newest = [n0 + n1 + n2, n0 + n1, n0];
                if jump {
                    // cell average of the response to the step at t = 0 over the first interval
                    bank.initial = l0 / dt;
                }
            }
        }
        bank
    }

    /// One sample: returns the output at the same instant.
    #[inline]
    pub(crate) fn step(&mut self, g: f64) -> f64 {
        if self.phase < 2 {
            let (coef, rest) = self.prepare();
            return self.finish(g, coef, rest);
        }
        let (xa, xb, xc) = self.triple(g);
        let n = self.len.min(M);
        let state = &mut self.state[..n];
        let decay = &self.decay[..n];
        let wa = &self.wa[..n];
        let wb = &self.wb[..n];
        let wc = &self.wc[..n];
        let mut acc = 0.0;
        for ((((s, d), a), b), c) in state.iter_mut().zip(decay).zip(wa).zip(wb).zip(wc) {
            *s = d * *s + a * xa + b * xb + c * xc;
            acc += *s;
        }
        self.close(acc, (xa, xb, xc), g)
    }

    /// Steps two banks built alike (the same modes, drive, feed-through and dt, so bit for bit
    /// the same coefficients; only their states and samples differ) at once, `p` with the
    /// sample `gp` and `q` with `gq`: exactly `(p.step(gp), q.step(gq))`, faster. The caller
    /// guarantees the likeness.
    ///
    /// Why it is faster: in [`Self::step`] every mode's update is independent, but the sum
    /// `acc += sⱼ` is one serial chain of additions, so a bank costs about one floating-point
    /// addition latency per mode. Here the two banks' chains run side by side in one loop
    /// (two independent chains, which the processor overlaps), and each mode's decay and
    /// weights are loaded once for both. Why it gives the same bits: each bank's modes are
    /// updated with the same expression and summed into its own accumulator in the same
    /// order `j = 0, 1, …`; only the interleaving of two unrelated computations changes.
    /// Banks in their first two steps, or of different sizes, are stepped one after the
    /// other.
    #[inline]
    pub(crate) fn step_twins(p: &mut Self, q: &mut Self, gp: f64, gq: f64) -> (f64, f64) {
        if p.phase < 2 || q.phase < 2 || p.len != q.len {
            return (p.step(gp), q.step(gq));
        }
        let (pa, pb, pc) = p.triple(gp);
        let (qa, qb, qc) = q.triple(gq);
        let n = p.len.min(M);
        let (ps, qs) = (&mut p.state[..n], &mut q.state[..n]);
        let (decay, wa, wb, wc) = (&p.decay[..n], &p.wa[..n], &p.wb[..n], &p.wc[..n]);
        let (mut pacc, mut qacc) = (0.0, 0.0);
        for j in 0..n {
            let (d, a, b, c) = (decay[j], wa[j], wb[j], wc[j]);
            ps[j] = d * ps[j] + a * pa + b * pb + c * pc;
            qs[j] = d * qs[j] + a * qa + b * qb + c * qc;
            pacc += ps[j];
            qacc += qs[j];
        }
        (
            p.close(pacc, (pa, pb, pc), gp),
            q.close(qacc, (qa, qb, qc), gq),
        )
    }

    /// The input triple `(x_a, x_b, x_c)` of the sample `g` (phase ≥ 2; see the type docs).
    #[inline(always)]
    fn triple(&self, g: f64) -> (f64, f64, f64) {
        if self.slope {
            let d1 = g - self.g1;
            let d2 = self.g1 - self.g2;
            // second step: ghost sample with Δ₃ = 2Δ₂ − Δ₁ (the quadratic through 0, 1, 2)
            let d3 = if self.phase == 2 {
                2.0 * d2 - d1
            } else {
                self.g2 - self.g3
            };
            (d3, d2, d1)
        } else {
            (self.g2, self.g1, g)
        }
    }

    /// Ends a step of phase ≥ 2 whose modes summed to `acc`: adds the newest interval and the
    /// feed-through, shifts the sample history, returns the output.
    #[inline(always)]
    fn close(&mut self, acc: f64, (xa, xb, xc): (f64, f64, f64), g: f64) -> f64 {
        let l = &self.newest;
        let y = acc + l[0] * xa + l[1] * xb + l[2] * xc + self.direct * g;
        self.phase = 3;
        self.g3 = self.g2;
        self.g2 = self.g1;
        self.g1 = g;
        y
    }

    /// The input triple as `known + g · slope` for phase ≥ 2.
    fn inputs(&self) -> ([f64; 3], [f64; 3]) {
        let (g1, g2, g3) = (self.g1, self.g2, self.g3);
        match (self.slope, self.phase) {
            (false, _) => ([g2, g1, 0.0], [0.0, 0.0, 1.0]),
            // second step: ghost sample with Δ₃ = 2Δ₂ − Δ₁ (the quadratic through 0, 1, 2)
            (true, 2) => ([3.0 * g1 - 2.0 * g2, g1 - g2, -g1], [-1.0, 0.0, 1.0]),
            (true, _) => ([g2 - g3, g1 - g2, -g1], [0.0, 0.0, 1.0]),
        }
    }

    /// Splits the next output as `coef · g + rest` before the next sample `g` is known (for an
    /// implicit feedback loop); must be followed by [`Self::finish`] with the same `coef, rest`.
    pub(crate) fn prepare(&mut self) -> (f64, f64) {
        match self.phase {
            0 => (self.initial + self.direct, 0.0),
            1 => {
                let mut acc = 0.0;
                for j in 0..self.len.min(M) {
                    self.state[j] = self.jump[j] * self.g0;
                    acc += self.state[j];
                }
                (self.first[0] + self.direct, acc + self.first[1] * self.g1)
            }
            _ => {
                let (k, p) = self.inputs();
                let mut acc = 0.0;
                for j in 0..self.len.min(M) {
                    self.state[j] = self.decay[j] * self.state[j]
                        + self.wa[j] * k[0]
                        + self.wb[j] * k[1]
                        + self.wc[j] * k[2];
                    acc += self.state[j];
                }
                let l = &self.newest;
                let s = &self.sums;
                let coef = (s[0] + l[0]) * p[0]
                    + (s[1] + l[1]) * p[1]
                    + (s[2] + l[2]) * p[2]
                    + self.direct;
                (coef, acc + l[0] * k[0] + l[1] * k[1] + l[2] * k[2])
            }
        }
    }

    /// Completes a step begun with [`Self::prepare`].
    pub(crate) fn finish(&mut self, g: f64, coef: f64, rest: f64) -> f64 {
        match self.phase {
            0 => {
                self.g0 = g;
                self.g1 = g;
                self.phase = 1;
            }
            1 => {
                self.g2 = self.g1;
                self.g1 = g;
                self.phase = 2;
            }
            _ => {
                let (_, p) = self.inputs();
                for j in 0..self.len.min(M) {
                    self.state[j] +=
                        g * (self.wa[j] * p[0] + self.wb[j] * p[1] + self.wc[j] * p[2]);
                }
                self.g3 = self.g2;
                self.g2 = self.g1;
                self.g1 = g;
                self.phase = 3;
            }
        }
        coef * g + rest
    }

    /// Back to the state at construction.
    pub(crate) fn reset(&mut self) {
        self.state = [0.0; M];
        self.phase = 0;
        self.g0 = 0.0;
        self.g1 = 0.0;
        self.g2 = 0.0;
        self.g3 = 0.0;
    }

    /// Number of modes.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Whether every coefficient is finite.
    pub(crate) fn is_finite(&self) -> bool {
        let n = self.len.min(M);
        let arrays = [&self.decay, &self.wa, &self.wb, &self.wc, &self.jump];
        arrays.iter().all(|a| a[..n].iter().all(|x| x.is_finite()))
            && self
                .sums
                .iter()
                .chain(&self.newest)
                .chain(&self.first)
                .all(|x| x.is_finite())
            && self.initial.is_finite()
            && self.direct.is_finite()
    }

    /// Replaces the output at t = 0 per unit first sample (derivative drive with the step at
    /// t = 0: by default the cell average of the kernel over the first interval, which is the
    /// right value when the kernel is singular at 0; a kernel with a finite value at 0+
    /// should report that value).
    pub(crate) fn set_initial(&mut self, weight: f64) {
        if self.initial != 0.0 {
            self.initial = weight;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A single mode e^{−rτ} driven by a quadratic signal is integrated exactly.
    #[test]
    fn single_mode_is_exact_for_quadratic_input() {
        let (r, dt) = (7.0, 0.01);
        let mut modes = ModeSet::<4>::new();
        modes.push(r, 1.0);
        let local = modes.local_moments(dt);
        let mut bank = ModeBank::new(&modes, local, Drive::Value, 0.0, dt);
        // y' = −r y + g, g = 1 + 2t + 3t², y(0) = 0
        let exact = |t: f64| {
            // particular solution p(t) = A + Bt + Ct²: C = 3/r, B = (2 − 2C)/r, A = (1 − B)/r
            let c = 3.0 / r;
            let b = (2.0 - 2.0 * c) / r;
            let a = (1.0 - b) / r;
            a + b * t + c * t * t - a * libm::exp(-r * t)
        };
        for k in 0..500 {
            let t = k as f64 * dt;
            let y = bank.step(1.0 + 2.0 * t + 3.0 * t * t);
            // the first interval is linear: an O(dt³) error that then decays
            assert!((y - exact(t)).abs() < 1e-6 * (1.0 + exact(t)), "k={k}");
            if k > 300 {
                assert!(
                    (y - exact(t)).abs() < 1e-12 * exact(t),
                    "k={k}: {y} vs {}",
                    exact(t)
                );
            }
        }
    }

    #[test]
    fn prepare_finish_equals_step() {
        let dt = 0.01;
        let mut modes = ModeSet::<4>::new();
        modes.push(3.0, 2.0);
        modes.push(0.0, 0.5);
        let local = modes.local_moments(dt);
        for drive in [Drive::Value, Drive::Slope { jump: true }] {
            let mut a = ModeBank::new(&modes, local, drive, 0.3, dt);
            let mut b = a.clone();
            for k in 0..50 {
                let g = libm::sin(k as f64 * 0.1) + 1.0;
                let ya = a.step(g);
                let (c, r) = b.prepare();
                let yb = b.finish(g, c, r);
                assert!((ya - yb).abs() < 1e-14, "{drive:?} k={k}");
            }
            a.reset();
            assert_eq!(a.state, [0.0; 4]);
            assert_eq!(a.phase, 0);
        }
    }

    /// The paired step of banks built alike gives the bits of two single steps.
    #[test]
    fn step_twins_equals_two_steps() {
        let dt = 0.01;
        let mut modes = ModeSet::<4>::new();
        modes.push(3.0, 2.0);
        modes.push(0.5, 0.25);
        modes.push(40.0, 7.0);
        for drive in [
            Drive::Value,
            Drive::Slope { jump: true },
            Drive::Slope { jump: false },
        ] {
            let bank = || ModeBank::new(&modes, modes.local_moments(dt), drive, 0.3, dt);
            let (mut p, mut q) = (bank(), bank());
            let (mut p1, mut q1) = (bank(), bank());
            for k in 0..50 {
                let (gp, gq) = (libm::sin(k as f64 * 0.1) + 1.0, libm::cos(k as f64 * 0.3));
                let (yp, yq) = ModeBank::step_twins(&mut p, &mut q, gp, gq);
                assert_eq!(yp.to_bits(), p1.step(gp).to_bits(), "{drive:?} k={k}");
                assert_eq!(yq.to_bits(), q1.step(gq).to_bits(), "{drive:?} k={k}");
            }
            assert_eq!((p, q), (p1, q1));
        }
    }
}
