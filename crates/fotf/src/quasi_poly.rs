//! A sum of terms `Σ c_k s^α_k e^(−L_k s)`: a fractional pseudo-polynomial, possibly with dead
//! times (a quasi-polynomial). Numerators and denominators of a [`Fotf`](crate::Fotf) are these.

use core::f64::consts::FRAC_PI_2;
use num_complex::Complex64;

use crate::term::Term;

/// A sum's reduced value at `s = jω` and what a step in `ln ω` from there needs
/// ([`QuasiPoly::reduced_at_omega`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Reduced {
    /// `P_r(jω) = Σ_k t_k`, the sum with its smallest dead time factored out
    pub value: Complex64,
    /// `dP_r/d ln ω = Σ_k t_k (α_k − jΔL_k ω)`, exact
    pub slope: Complex64,
    /// `Σ_k |t_k|`, the scale of the rounding of `value`
    pub size: f64,
    /// `Σ_k |t_k| c_k²`, `c_k = |α_k| + ΔL_k ω`: the second-order remainder of a step `δ` is
    /// at least this times `δ²/2` ([`QuasiPoly::reduced_remainder`])
    pub curvature: f64,
    /// `max_k c_k`
    pub max_speed: f64,
    /// `Σ_k |t_k| ΔL_k ω`
    pub delay_speed: f64,
}

impl Reduced {
    /// A bound on [`QuasiPoly::reduced_remainder`] from these sums alone, with no term
    /// evaluated again: with `g = e^δ − 1 ≥ δ`, `r_k ≤ c_k g`, `e^r − 1 − r ≤ (r²/2) e^r` and
    /// `e^δ − 1 − δ ≤ (δ²/2) e^δ`, the remainder is at most
    /// `(g²/2) (e^(g max_k c_k) Σ_k |t_k| c_k² + e^δ Σ_k |t_k| ΔL_k ω)`.
    pub fn remainder_bound(&self, delta: f64) -> f64 {
        let g = delta.exp_m1();
        0.5 * g * g * ((g * self.max_speed).exp() * self.curvature + delta.exp() * self.delay_speed)
    }
}

/// A sum of [`Term`]s in canonical form: no zero coefficient, no two terms with the same order
/// and dead time, sorted by decreasing order then increasing dead time, no `−0` order or dead
/// time.
///
/// The frequency response is evaluated from a cached rotation `c e^(jαπ/2)` per term, so that a
/// point costs one `exp` per term (and one `sin_cos` per distinct dead time), with no
/// allocation.
#[derive(Debug, Clone, PartialEq)]
pub struct QuasiPoly {
    terms: Vec<Term>,
    rotated: Vec<Complex64>,
}

impl QuasiPoly {
    /// The canonical sum of `terms` (merged, zeros dropped, sorted). The terms are assumed
    /// checked (finite coefficients and orders, finite non-negative dead times).
    pub fn new(mut terms: Vec<Term>) -> Self {
        terms.retain(|t| t.coef != 0.0);
        // a −0 order or dead time is the +0 one (so that equal systems have equal bits)
        for t in &mut terms {
            t.order += 0.0;
            t.delay += 0.0;
        }
        terms.sort_by(|a, b| {
            b.order
                .total_cmp(&a.order)
                .then(a.delay.total_cmp(&b.delay))
        });
        let mut merged: Vec<Term> = Vec::with_capacity(terms.len());
        for t in terms {
            match merged.last_mut() {
                Some(last) if last.order == t.order && last.delay == t.delay => last.coef += t.coef,
                _ => merged.push(t),
            }
        }
        merged.retain(|t| t.coef != 0.0);
        let rotated = merged
            .iter()
            .map(|t| Complex64::from_polar(1.0, t.order * FRAC_PI_2) * t.coef)
            .collect();
        Self {
            terms: merged,
            rotated,
        }
    }

    /// The constant `c` (zero: no terms).
    pub fn constant(c: f64) -> Self {
        Self::new(vec![Term::new(c, 0.0)])
    }

    /// The terms, canonical order.
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// Whether the sum has no terms (is identically zero).
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The smallest and largest orders (`None` for zero).
    pub fn order_range(&self) -> Option<(f64, f64)> {
        let last = self.terms.last()?;
        Some((
            self.terms
                .iter()
                .map(|t| t.order)
                .fold(last.order, f64::min),
            self.terms[0].order,
        ))
    }

    /// `Some(L)` when every term has the same dead time `L` (zero: `Some(0)`).
    pub fn common_delay(&self) -> Option<f64> {
        let first = self.terms.first().map_or(0.0, |t| t.delay);
        self.terms.iter().all(|t| t.delay == first).then_some(first)
    }

    /// Whether some term has a dead time.
    pub fn has_delay(&self) -> bool {
        self.terms.iter().any(|t| t.delay != 0.0)
    }

    /// The value at a complex `s` (principal branch).
    pub fn eval(&self, s: Complex64) -> Complex64 {
        self.terms.iter().map(|t| t.eval(s)).sum()
    }

    /// The value at `s = jω`, `ω > 0`, exactly; `without_delay` drops every `e^(−jωL)` factor
    /// (for a sum with one common dead time, the value of the delay-free part).
    pub fn at_omega_with(&self, omega: f64, without_delay: bool) -> Complex64 {
        let ln_omega = omega.ln();
        let mut sum = Complex64::new(0.0, 0.0);
        let mut cached_delay = 0.0;
        let mut cached_rotation = Complex64::new(1.0, 0.0);
        for (t, r) in self.terms.iter().zip(&self.rotated) {
            let magnitude = if t.order == 0.0 {
                1.0
            } else {
                (t.order * ln_omega).exp()
            };
            let mut value = r * magnitude;
            if t.delay != 0.0 && !without_delay {
                if t.delay != cached_delay {
                    let (sin, cos) = (omega * t.delay).sin_cos();
                    cached_rotation = Complex64::new(cos, -sin);
                    cached_delay = t.delay;
                }
                value *= cached_rotation;
            }
            sum += value;
        }
        sum
    }

    /// The smallest dead time of the terms, s (0 for the zero sum).
    pub fn min_delay(&self) -> f64 {
        self.terms
            .iter()
            .map(|t| t.delay)
            .reduce(f64::min)
            .unwrap_or(0.0)
    }

    /// The value at `s = jω` with the smallest dead time `L_min` ([`min_delay`](Self::min_delay))
    /// factored out, `P_r(jω) = P(jω) e^(jωL_min) = Σ_k t_k`, `t_k = c_k (jω)^α_k
    /// e^(−jωΔL_k)`, `ΔL_k = L_k − L_min`, with what a step in `ln ω` needs
    /// ([`Reduced`], [`reduced_remainder`](Self::reduced_remainder)). No allocation.
    pub fn reduced_at_omega(&self, omega: f64) -> Reduced {
        let base = self.min_delay();
        let ln_omega = omega.ln();
        let mut out = Reduced::default();
        for (t, r) in self.terms.iter().zip(&self.rotated) {
            let magnitude = if t.order == 0.0 {
                1.0
            } else {
                (t.order * ln_omega).exp()
            };
            let mut value = r * magnitude;
            let relative = t.delay - base;
            if relative != 0.0 {
                let (sin, cos) = (omega * relative).sin_cos();
                value *= Complex64::new(cos, -sin);
            }
            out.value += value;
            out.slope += value * Complex64::new(t.order, -relative * omega);
            let size = t.coef.abs() * magnitude;
            let speed = t.order.abs() + relative * omega;
            out.size += size;
            out.curvature += size * speed * speed;
            out.max_speed = out.max_speed.max(speed);
            out.delay_speed += size * relative * omega;
        }
        out
    }

    /// A bound on the second-order remainder of the reduced value over a step in `ln ω`:
    /// for `|u| ≤ δ`, `|P_r(jω e^u) − P_r(jω) − u dP_r/d ln ω| ≤ Σ_k |t_k| (e^(r_k) − 1 − r_k +
    /// ΔL_k ω (e^δ − 1 − δ))` with `r_k = |α_k| δ + ΔL_k ω (e^δ − 1)`.
    ///
    /// Each term is multiplied by `e^(z_k(u))`, `z_k(u) = α_k u − jΔL_k ω (e^u − 1)`, whose
    /// slope at 0 is `z_k' = α_k − jΔL_k ω`; `e^z − 1 − z'u = (e^z − 1 − z) + (z − z'u)`, where
    /// `|e^z − 1 − z| ≤ e^(|z|) − 1 − |z|` with `|z| ≤ r_k`, and the second part has modulus
    /// `ΔL_k ω |e^u − 1 − u| ≤ ΔL_k ω (e^δ − 1 − δ)`. No allocation.
    pub fn reduced_remainder(&self, omega: f64, delta: f64) -> f64 {
        let base = self.min_delay();
        let ln_omega = omega.ln();
        let grow = delta.exp_m1();
        let bend = grow - delta;
        self.terms
            .iter()
            .map(|t| {
                let magnitude = if t.order == 0.0 {
                    1.0
                } else {
                    (t.order * ln_omega).exp()
                };
                let relative = t.delay - base;
                let r = t.order.abs() * delta + relative * omega * grow;
                t.coef.abs() * magnitude * ((r.exp_m1() - r).max(0.0) + relative * omega * bend)
            })
            .sum()
    }

    /// The value at `s = jω`, `ω > 0`, exactly.
    pub fn at_omega(&self, omega: f64) -> Complex64 {
        self.at_omega_with(omega, false)
    }

    /// `(P(jω), dP(jω)/dω)`: each term's derivative in `ω` is itself times `α/ω − jL`.
    pub fn at_omega_with_derivative(
        &self,
        omega: f64,
        without_delay: bool,
    ) -> (Complex64, Complex64) {
        let ln_omega = omega.ln();
        let mut value = Complex64::new(0.0, 0.0);
        let mut derivative = Complex64::new(0.0, 0.0);
        for (t, r) in self.terms.iter().zip(&self.rotated) {
            let magnitude = if t.order == 0.0 {
                1.0
            } else {
                (t.order * ln_omega).exp()
            };
            let mut v = r * magnitude;
            let delay = if without_delay { 0.0 } else { t.delay };
            if delay != 0.0 {
                let (sin, cos) = (omega * delay).sin_cos();
                v *= Complex64::new(cos, -sin);
            }
            value += v;
            derivative += v * Complex64::new(t.order / omega, -delay);
        }
        (value, derivative)
    }

    /// The product of two sums (orders add, dead times add).
    pub fn mul(&self, other: &Self) -> Self {
        let mut terms = Vec::with_capacity(self.terms.len() * other.terms.len());
        for a in &self.terms {
            for b in &other.terms {
                terms.push(Term::delayed(
                    a.coef * b.coef,
                    a.order + b.order,
                    a.delay + b.delay,
                ));
            }
        }
        Self::new(terms)
    }

    /// The sum of two sums.
    pub fn add(&self, other: &Self) -> Self {
        Self::new(self.terms.iter().chain(&other.terms).copied().collect())
    }

    /// Every coefficient times `k`.
    pub fn scale(&self, k: f64) -> Self {
        Self::new(
            self.terms
                .iter()
                .map(|t| Term::delayed(t.coef * k, t.order, t.delay))
                .collect(),
        )
    }

    /// Every order plus `shift` (multiplication by `s^shift`).
    pub fn shift_order(&self, shift: f64) -> Self {
        Self::new(
            self.terms
                .iter()
                .map(|t| Term::delayed(t.coef, t.order + shift, t.delay))
                .collect(),
        )
    }

    /// Every dead time minus `delay` (division by `e^(−delay s)`); the caller ensures that
    /// every dead time stays `≥ 0`.
    pub fn advance(&self, delay: f64) -> Self {
        Self::new(
            self.terms
                .iter()
                .map(|t| Term::delayed(t.coef, t.order, t.delay - delay))
                .collect(),
        )
    }
}
