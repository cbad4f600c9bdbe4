//! Adaptive Dormand–Prince 5(4) with error control.

use super::{OdeState, check_finite, combine, zeros_like};
use crate::error::{SimError, positive};

/// Options of [`Dopri5`] (they read and write themselves under the field names, each
/// defaulting to [`Dopri5Options::default`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Dopri5Options {
    /// relative tolerance, dimensionless
    pub rtol: f64,
    /// absolute tolerance, in the units of each state entry
    pub atol: f64,
    /// smallest step before the integration is declared collapsed, s
    pub h_min: f64,
    /// largest step, s
    pub h_max: f64,
    /// step budget of one call of [`Dopri5::integrate`]
    pub max_steps: usize,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Self {
            rtol: 1e-9,
            atol: 1e-12,
            h_min: 1e-12,
            h_max: 0.1,
            max_steps: 1_000_000,
        }
    }
}

impl Dopri5Options {
    /// Checks the options: tolerances and step limits positive and finite, `h_min <= h_max`,
    /// `max_steps >= 1`. Errors name the option (`rtol`, `atol`, `h_min`, `h_max`,
    /// `max_steps`).
    pub fn validate(&self) -> Result<(), SimError> {
        positive("rtol", self.rtol)?;
        positive("atol", self.atol)?;
        positive("h_min", self.h_min)?;
        positive("h_max", self.h_max)?;
        if self.h_min > self.h_max {
            return Err(SimError::InvalidParameter {
                name: "h_min".to_owned(),
                value: self.h_min,
                requirement: "must not exceed h_max",
            });
        }
        if self.max_steps == 0 {
            return Err(SimError::InvalidParameter {
                name: "max_steps".to_owned(),
                value: 0.0,
                requirement: "must be at least 1",
            });
        }
        Ok(())
    }
}

/// Counters of a [`Dopri5`] integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Dopri5Stats {
    /// accepted steps
    pub accepted: usize,
    /// rejected steps
    pub rejected: usize,
    /// right-hand-side evaluations
    pub evaluations: usize,
}

/// Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.5): 7 stages, FSAL,
/// local extrapolation (the 5th-order solution is propagated), error estimate
/// `‖e‖ = sqrt(mean((e_i / (atol + rtol max(|y_i|, |y_new,i|)))²))`, step control
/// `h ← h · clamp(0.9 ‖e‖^(−1/5), 0.2, 5)`.
///
/// The step size is kept between calls, so integrating interval after interval (one control
/// period each) costs no restart. A step that would have to fall below `h_min` is an error
/// [`SimError::StepSizeTooSmall`] with the time; a non-finite error estimate counts as a
/// rejection, so NaN states end in that error too, never in a silent NaN or an endless loop.
///
/// # Example
/// ```
/// use fractrack_sim::integrate::{Dopri5, Dopri5Options};
/// let mut dp = Dopri5::new(Dopri5Options::default()).unwrap();
/// let mut y = [1.0_f64, 0.0];
/// // harmonic oscillator over one period
/// let mut f = |_t: f64, y: &[f64; 2], d: &mut [f64; 2]| { d[0] = y[1]; d[1] = -y[0]; };
/// dp.integrate(&mut f, 0.0, 2.0 * std::f64::consts::PI, &mut y).unwrap();
/// assert!((y[0] - 1.0).abs() < 1e-8 && y[1].abs() < 1e-8);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Dopri5 {
    opts: Dopri5Options,
    /// proposed next step, 0 before the first call
    h: f64,
    stats: Dopri5Stats,
}

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

impl Dopri5 {
    /// An integrator with validated options.
    pub fn new(opts: Dopri5Options) -> Result<Self, SimError> {
        opts.validate()?;
        Ok(Self {
            opts,
            h: 0.0,
            stats: Dopri5Stats::default(),
        })
    }

    /// The options.
    pub fn options(&self) -> &Dopri5Options {
        &self.opts
    }

    /// Step and evaluation counters since construction.
    pub fn stats(&self) -> Dopri5Stats {
        self.stats
    }

    fn norm<S: OdeState>(&self, e: &S, y0: &S, y1: &S) -> f64 {
        let (rtol, atol) = (self.opts.rtol, self.opts.atol);
        let mut acc = 0.0;
        let n = e.as_slice().len();
        for ((ei, a), b) in e.as_slice().iter().zip(y0.as_slice()).zip(y1.as_slice()) {
            let sc = atol + rtol * a.abs().max(b.abs());
            let q = ei / sc;
            acc += q * q;
        }
        (acc / n.max(1) as f64).sqrt()
    }

    /// Hairer's starting-step heuristic (one extra evaluation).
    fn initial_step<S, F>(&mut self, f: &mut F, t: f64, y: &S, f0: &S, span: f64) -> f64
    where
        S: OdeState,
        F: FnMut(f64, &S, &mut S),
    {
        let zero = zeros_like(y);
        let d0 = self.norm(y, &zero, y);
        let d1 = self.norm(f0, &zero, y);
        let mut h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h0 = h0.min(self.opts.h_max).min(span);
        let mut y1 = zeros_like(y);
        combine(&mut y1, y, h0, &[(1.0, f0)]);
        let mut f1 = zeros_like(y);
        f(t + h0, &y1, &mut f1);
        self.stats.evaluations += 1;
        let mut diff = zeros_like(y);
        combine(&mut diff, &f1, -1.0, &[(1.0, f0)]);
        let d2 = self.norm(&diff, &zero, y) / h0;
        let dm = d1.max(d2);
        let h1 = if dm <= 1e-15 || !dm.is_finite() {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / dm).powf(0.2)
        };
        (100.0 * h0)
            .min(h1)
            .min(self.opts.h_max)
            .max(self.opts.h_min)
    }

    /// Advances `y` from `t0` to exactly `t1 > t0` with as many adaptive steps as the
    /// tolerances need. Allocation-free.
    ///
    /// Errors: [`SimError::StepSizeTooSmall`] (with the time) when the error test would need a
    /// step below `h_min`, [`SimError::TooManySteps`] past `max_steps` steps,
    /// [`SimError::NonFiniteState`] if the right-hand side is not finite at the start. `y` then
    /// holds the last accepted state.
    pub fn integrate<S, F>(
        &mut self,
        f: &mut F,
        t0: f64,
        t1: f64,
        y: &mut S,
    ) -> Result<(), SimError>
    where
        S: OdeState,
        F: FnMut(f64, &S, &mut S),
    {
        let span = t1 - t0;
        if span.is_nan() || span <= 0.0 {
            return Ok(());
        }
        let mut k1 = zeros_like(y);
        f(t0, y, &mut k1);
        self.stats.evaluations += 1;
        check_finite(y, t0)?;
        check_finite(&k1, t0)?;
        if self.h <= 0.0 {
            self.h = self.initial_step(f, t0, y, &k1, span);
        }
        let (mut k2, mut k3, mut k4, mut k5, mut k6, mut k7) = (
            zeros_like(y),
            zeros_like(y),
            zeros_like(y),
            zeros_like(y),
            zeros_like(y),
            zeros_like(y),
        );
        let mut tmp = zeros_like(y);
        let mut ynew = zeros_like(y);
        let mut err = zeros_like(y);
        let mut t = t0;
        let mut steps = 0usize;
        loop {
            let remaining = t1 - t;
            if remaining <= 0.0 {
                return Ok(());
            }
            if steps >= self.opts.max_steps {
                return Err(SimError::TooManySteps {
                    time: t,
                    max_steps: self.opts.max_steps,
                });
            }
            steps += 1;
            // the last step lands exactly on t1 (and does not shrink the proposal)
            let last = self.h >= remaining * (1.0 - 1e-12);
            let h = if last { remaining } else { self.h };
            if t + h == t {
                return Err(SimError::StepSizeTooSmall { time: t, step: h });
            }
            combine(&mut tmp, y, h, &[(A21, &k1)]);
            f(t + C2 * h, &tmp, &mut k2);
            combine(&mut tmp, y, h, &[(A31, &k1), (A32, &k2)]);
            f(t + C3 * h, &tmp, &mut k3);
            combine(&mut tmp, y, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]);
            f(t + C4 * h, &tmp, &mut k4);
            combine(
                &mut tmp,
                y,
                h,
                &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)],
            );
            f(t + C5 * h, &tmp, &mut k5);
            combine(
                &mut tmp,
                y,
                h,
                &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
            );
            f(t + h, &tmp, &mut k6);
            combine(
                &mut ynew,
                y,
                h,
                &[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
            );
            f(t + h, &ynew, &mut k7);
            self.stats.evaluations += 6;
            let zero = zeros_like(y);
            combine(
                &mut err,
                &zero,
                h,
                &[
                    (E1, &k1),
                    (E3, &k3),
                    (E4, &k4),
                    (E5, &k5),
                    (E6, &k6),
                    (E7, &k7),
                ],
            );
            let en = self.norm(&err, y, &ynew);
            let finite_new = ynew.as_slice().iter().all(|v| v.is_finite())
                && k7.as_slice().iter().all(|v| v.is_finite());
            if en.is_finite() && en <= 1.0 && finite_new {
                self.stats.accepted += 1;
                t = if last { t1 } else { t + h };
                *y = ynew;
                k1 = k7;
                let fac = if en == 0.0 {
                    5.0
                } else {
                    (0.9 * en.powf(-0.2)).clamp(0.2, 5.0)
                };
                let hn = (h * fac).min(self.opts.h_max);
                // keep the proposal when the last step was only shortened to hit t1
                self.h = if last {
                    self.h.max(hn).min(self.opts.h_max)
                } else {
                    hn
                };
                if last {
                    return Ok(());
                }
            } else {
                self.stats.rejected += 1;
                let fac = if en.is_finite() && finite_new {
                    (0.9 * en.powf(-0.2)).clamp(0.2, 1.0)
                } else {
                    0.2
                };
                let hn = h * fac;
                if hn < self.opts.h_min {
                    self.h = self.opts.h_min;
                    return Err(SimError::StepSizeTooSmall { time: t, step: hn });
                }
                self.h = hn;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_decay_to_tolerance() {
        let mut dp = Dopri5::new(Dopri5Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Dopri5Options::default()
        })
        .unwrap();
        let mut y = [1.0_f64];
        let mut f = |_t: f64, y: &[f64; 1], d: &mut [f64; 1]| d[0] = -3.0 * y[0];
        // interval after interval, as the executor does
        for k in 0..100 {
            dp.integrate(&mut f, k as f64 * 0.01, (k + 1) as f64 * 0.01, &mut y)
                .unwrap();
        }
        assert!((y[0] - (-3.0_f64).exp()).abs() < 1e-9, "{}", y[0]);
    }

    #[test]
    fn blow_up_is_reported_with_the_time() {
        // y' = y², y(0) = 1 explodes at t = 1
        let mut dp = Dopri5::new(Dopri5Options::default()).unwrap();
        let mut y = [1.0_f64];
        let mut f = |_t: f64, y: &[f64; 1], d: &mut [f64; 1]| d[0] = y[0] * y[0];
        match dp.integrate(&mut f, 0.0, 2.0, &mut y) {
            Err(SimError::StepSizeTooSmall { time, .. }) => {
                assert!((time - 1.0).abs() < 1e-3, "{time}")
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn nan_right_hand_side_is_an_error_not_a_loop() {
        let mut dp = Dopri5::new(Dopri5Options::default()).unwrap();
        let mut y = [1.0_f64];
        // finite at the start, NaN after t = 0.5
        let mut f =
            |t: f64, _y: &[f64; 1], d: &mut [f64; 1]| d[0] = if t > 0.5 { f64::NAN } else { 1.0 };
        let r = dp.integrate(&mut f, 0.0, 1.0, &mut y);
        match r {
            Err(SimError::StepSizeTooSmall { time, .. }) => assert!(time <= 0.5 + 1e-9),
            other => panic!("{other:?}"),
        }
        assert!(y[0].is_finite());
    }

    #[test]
    fn options_are_validated() {
        let e = Dopri5::new(Dopri5Options {
            rtol: -1.0,
            ..Dopri5Options::default()
        })
        .unwrap_err();
        assert_eq!(e.to_string(), "rtol = -1: must be positive and finite");
    }
}
