//! Stability margins and sensitivity peaks of an open loop `L(jω)` on a [`LogGrid`].
//!
//! One pass over the grid evaluates `L = N/D` at every point, walks its phase from the last
//! point ([`Fotf::walk_phase`]: the factored dead time's `−ωL_f` exact, the rest in steps
//! proved not to hide a turn) and finds, in every grid interval:
//!
//! - each **gain crossover** `|L(jω_c)| = 1`: a sign change of `ln|L|`, refined by Brent's
//!   method to 1e-12 relative in ω; its phase margin `PM = 180° + ∠L(jω_c)` wrapped into
//!   `(−180°, 180°]` and its phase slope `d∠L/dω` (exact, from the log-derivative);
//! - each **phase crossover** `∠L(jω_p) = −180° + 360° k`: every integer `k` that the continued
//!   phase passes over each proved step of the walk (a dead time passes many at high
//!   frequency; a sum of terms with different dead times may wind several times between two
//!   grid points), each refined by Brent's method inside its step, where the phase is
//!   continuous and exact ([`Fotf::phase_in_step`]), then checked by direct evaluation
//!   (`∠L(jω_p) ≡ −180°` to `1e-8°` plus the phase's change over 4·10⁻¹² relative in ω; a
//!   candidate that fails is dropped); its gain margin `GM = −20 log10 |L(jω_p)|`;
//! - the grid maxima of `|S| = |D/(D+N)|` and `|T| = |N/(D+N)|` (`S = 1/(1+L)`,
//!   `T = L/(1+L)`, computed from `N` and `D` so that a pole of `L` on the axis is no
//!   trouble), each refined by a golden-section search over the two grid intervals around the
//!   best grid point (a maximum at a grid end is that end).
//!
//! The reported phase margin is the one smallest in absolute value, the reported gain margin
//! the one smallest in absolute dB (as MATLAB's `margin`), each with its crossover; the delay
//! margin is the smallest `PM·π/180 / ω_c` over the crossovers with `PM > 0` (the extra dead
//! time that brings that crossover's phase to −180°). A margin that does not occur within the
//! grid is [`Measured::Missing`] with the reason.

use num_complex::Complex64;
use serde_json::{Value, json};

use crate::grid::LogGrid;
use crate::refine::{OMEGA_REL_TOL, brent_log, golden_max_log};
use fractrack_fractional::number;

use crate::response::{MAX_WALK_STEPS, PhaseStep, nearest_branch_deg, principal_deg};
use crate::system::Fotf;

/// The largest number of gain or of phase crossovers listed (a long dead time crosses −180°
/// about `ω_max L / 2π` times); beyond it the reported margins are missing with that reason.
pub const MAX_CROSSINGS: usize = 100_000;

/// The relative offset either side of a refined phase crossover at which the phase is looked
/// at again: a change of more than 90° across `ω (1 ± 4e-12)` is a jump (a pole or zero of `L`
/// on the imaginary axis), not a crossing.
const JUMP_PROBE: f64 = 4e-12;

/// The tolerance (degrees) of the check that a refined phase crossover is one: `∠L(jω_p) =
/// −180° (mod 360°)` by direct evaluation, to this plus the phase's change over
/// `4 ω_p` [`OMEGA_REL_TOL`] (the refinement's resolution); a candidate that fails is dropped.
const CROSSING_CHECK_DEG: f64 = 1e-8;

/// A quantity that exists within the grid, or the reason it does not.
#[derive(Debug, Clone, PartialEq)]
pub enum Measured<T> {
    /// the quantity
    Found(T),
    /// why there is none (e.g. `|L| < 1` over the whole grid: no gain crossover)
    Missing(String),
}

impl<T> Measured<T> {
    /// The quantity, if found.
    pub fn value(&self) -> Option<&T> {
        match self {
            Measured::Found(v) => Some(v),
            Measured::Missing(_) => None,
        }
    }

    /// The reason it is missing, if it is.
    pub fn reason(&self) -> Option<&str> {
        match self {
            Measured::Found(_) => None,
            Measured::Missing(r) => Some(r),
        }
    }
}

/// A gain crossover `|L(jω)| = 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainCrossover {
    /// the crossover frequency ω_c, rad/s
    pub omega: f64,
    /// `∠L(jω_c)`, degrees, on the continued phase
    pub phase_deg: f64,
    /// `180° + ∠L(jω_c)` wrapped into `(−180°, 180°]`, degrees
    pub phase_margin_deg: f64,
    /// `d∠L/dω` at ω_c, degrees per rad/s
    pub phase_slope: f64,
}

/// A phase crossover `∠L(jω) = −180° (mod 360°)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseCrossover {
    /// the crossover frequency ω_p, rad/s
    pub omega: f64,
    /// `∠L(jω_p)`, degrees, on the continued phase (`−180° + 360° k`)
    pub phase_deg: f64,
    /// `−20 log10 |L(jω_p)|`, dB
    pub gain_margin_db: f64,
}

/// The delay margin: the extra dead time that first brings a gain crossover to −180°.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DelayMargin {
    /// the delay margin, s
    pub seconds: f64,
    /// the gain crossover it belongs to, rad/s
    pub omega: f64,
}

/// The maximum of `|S|` or `|T|` over the grid's range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// the peak, linear (not dB)
    pub value: f64,
    /// where it is, rad/s
    pub omega: f64,
}

/// The margins and peaks of an open loop over a grid, with every crossover listed.
#[derive(Debug, Clone, PartialEq)]
pub struct Margins {
    /// every gain crossover, increasing ω
    pub gain_crossovers: Vec<GainCrossover>,
    /// every phase crossover, increasing ω
    pub phase_crossovers: Vec<PhaseCrossover>,
    /// the gain crossover whose phase margin is smallest in absolute value
    pub phase_margin: Measured<GainCrossover>,
    /// the phase crossover whose gain margin is smallest in absolute dB
    pub gain_margin: Measured<PhaseCrossover>,
    /// the smallest `PM·π/180 / ω_c` over the crossovers with `PM > 0`
    pub delay_margin: Measured<DelayMargin>,
    /// `M_s = max |1/(1+L)|`
    pub ms: Measured<Peak>,
    /// `M_t = max |L/(1+L)|`
    pub mt: Measured<Peak>,
    /// `d∠L/dω` at the reported gain crossover, degrees per rad/s
    pub phase_slope: Measured<f64>,
}

fn opt<T, U>(m: &Measured<T>, f: impl Fn(&T) -> U) -> Option<U> {
    m.value().map(f)
}

impl Margins {
    /// The JSON object of the margins: `gain_margin_db`, `phase_crossover` (rad/s),
    /// `phase_margin_deg`, `gain_crossover` (rad/s), `delay_margin` (s), `ms`, `ms_omega`, `mt`,
    /// `mt_omega`, `phase_slope` (degrees per rad/s); a missing one is `null`.
    pub fn to_json(&self) -> Value {
        json!({
            "gain_margin_db": opt(&self.gain_margin, |c| c.gain_margin_db),
            "phase_crossover": opt(&self.gain_margin, |c| c.omega),
            "phase_margin_deg": opt(&self.phase_margin, |c| c.phase_margin_deg),
            "gain_crossover": opt(&self.phase_margin, |c| c.omega),
            "delay_margin": opt(&self.delay_margin, |d| d.seconds),
            "ms": opt(&self.ms, |p| p.value),
            "ms_omega": opt(&self.ms, |p| p.omega),
            "mt": opt(&self.mt, |p| p.value),
            "mt_omega": opt(&self.mt, |p| p.omega),
            "phase_slope": opt(&self.phase_slope, |s| *s),
        })
    }

    /// The JSON keys that are `null`, each with its reason.
    pub fn missing(&self) -> Vec<(&'static str, &str)> {
        let groups: [(&[&'static str], Option<&str>); 6] = [
            (
                &["gain_margin_db", "phase_crossover"],
                self.gain_margin.reason(),
            ),
            (
                &["phase_margin_deg", "gain_crossover"],
                self.phase_margin.reason(),
            ),
            (&["delay_margin"], self.delay_margin.reason()),
            (&["ms", "ms_omega"], self.ms.reason()),
            (&["mt", "mt_omega"], self.mt.reason()),
            (&["phase_slope"], self.phase_slope.reason()),
        ];
        groups
            .into_iter()
            .filter_map(|(keys, reason)| reason.map(|r| (keys, r)))
            .flat_map(|(keys, r)| keys.iter().map(move |k| (*k, r)))
            .collect()
    }
}

/// The relative band `|(|N| − |D|)/(|N| + |D|)| ≤ UNIT_BAND` within which `|L| = 1` to
/// rounding: `|L|` is neither above nor below 1 there.
const UNIT_BAND: f64 = 8.0 * f64::EPSILON;

/// `(|N| − |D|)/(|N| + |D|)`: the sign of `|L| − 1`, robust to rounding (exactly 0 within
/// [`UNIT_BAND`]), in `[−1, 1]`; ±1 when one side overflows; NaN when `N = D = 0` or both
/// overflow.
fn unit_excess(n: Complex64, d: Complex64) -> f64 {
    let (nn, dn) = (n.norm(), d.norm());
    let x = match (nn.is_finite(), dn.is_finite()) {
        (true, true) => (nn - dn) / (nn + dn),
        (false, true) => 1.0,
        (true, false) => -1.0,
        (false, false) => f64::NAN,
    };
    if x.abs() <= UNIT_BAND { 0.0 } else { x }
}

/// `x` with a negative zero made positive (no `-0.0` is reported).
fn no_negative_zero(x: f64) -> f64 {
    x + 0.0
}

/// The phase of `L` as a number of half-turns past −180°: `(φ + 180)/360`.
fn turns(phase_deg: f64) -> f64 {
    (phase_deg + 180.0) / 360.0
}

/// The largest `ω·L` (rad) at which a dead time's crossings are resolvable: they are `2π/L`
/// apart, and below this `ω·L` at least 1000 refinement tolerances ([`OMEGA_REL_TOL`]) apart
/// relative to ω (beyond it `f64` cannot place them, and at `ω·L ≳ 2^53` not even count them).
const MAX_RESOLVABLE_OMEGA_L: f64 = std::f64::consts::TAU / (1000.0 * OMEGA_REL_TOL);

struct Best {
    index: usize,
    value: f64,
}

impl Best {
    fn offer(&mut self, index: usize, value: f64) {
        // NaN (N = D = 0 at a point) never wins; an infinity (D + N = 0) does, and is reported
        // as missing
        if !value.is_nan() && (self.value.is_nan() || value > self.value) {
            *self = Best { index, value };
        }
    }
}

/// The grid frequencies at which a peak's numerator (`D` for `S`, `N` for `T`) overflows f64:
/// the first and the last, and whether the last is the grid's end.
#[derive(Clone, Copy, Default)]
struct Overflow {
    first: Option<f64>,
    last: f64,
    to_end: bool,
}

impl Overflow {
    fn mark(&mut self, omega: f64, at_end: bool) {
        self.first.get_or_insert(omega);
        self.last = omega;
        self.to_end = at_end;
    }

    fn reason(&self) -> Option<String> {
        let first = self.first?;
        Some(if self.to_end {
            format!(
                "the response overflows f64 beyond ω = {} rad/s (N or D is not finite)",
                number(first)
            )
        } else {
            format!(
                "the response overflows f64 at ω = {} … {} rad/s (N or D is not finite)",
                number(first),
                number(self.last)
            )
        })
    }
}

/// Why the phase crossovers stopped being searched.
#[derive(Clone, Copy)]
enum Stopped {
    /// more candidates than [`MAX_CROSSINGS`]
    Cap(f64, f64),
    /// `ω·L` beyond [`MAX_RESOLVABLE_OMEGA_L`]
    Unresolvable(f64, f64),
    /// the walk of the phase over a grid interval needed more than [`MAX_WALK_STEPS`] steps
    Unfollowed(f64, f64),
}

impl Fotf {
    /// The margins and peaks of this system taken as an open loop `L`, over `grid`.
    pub fn margins(&self, grid: &LogGrid) -> Margins {
        let (num, den) = (self.num(), self.den());
        let delay = self.factored_delay().abs();
        let mut gain_crossovers = Vec::new();
        let mut phase_crossovers = Vec::new();
        // every Brent solve started, kept or rejected, counts toward MAX_CROSSINGS
        let (mut gain_candidates, mut phase_candidates) = (0usize, 0usize);
        let mut stopped: Option<Stopped> = None;
        let mut best_s = Best {
            index: 0,
            value: f64::NAN,
        };
        let mut best_t = Best {
            index: 0,
            value: f64::NAN,
        };
        let (mut overflow_s, mut overflow_t) = (Overflow::default(), Overflow::default());
        let (mut finite_points, mut unit_points) = (0usize, 0usize);
        let mut previous: Option<(f64, f64)> = None; // (ω, phase °)
        // the phase crossovers of the interval being walked (one buffer, reused)
        let mut pending: Vec<PhaseCrossover> = Vec::new();
        // the last grid point where |L| is not 1 within rounding: (ω, sign, phase °)
        let mut last_side: Option<(f64, f64, f64)> = None;
        let last = grid.len() - 1;
        for i in 0..grid.len() {
            let omega = grid.omega(i);
            let (n, d) = (num.at_omega(omega), den.at_omega(omega));
            let closed = d + n;
            if d.is_finite() {
                best_s.offer(i, d.norm() / closed.norm());
            } else {
                overflow_s.mark(omega, i == last);
            }
            if n.is_finite() {
                best_t.offer(i, n.norm() / closed.norm());
            } else {
                overflow_t.mark(omega, i == last);
            }
            let excess = unit_excess(n, d);
            // the phase, walked from the last point in steps proved not to hide a turn, and the
            // phase crossovers inside each step (kept only if this point has a value)
            pending.clear();
            let mut pending_candidates = 0usize;
            let mut pending_stop: Option<Stopped> = None;
            let phase = match previous {
                None => principal_deg((n / d).arg().to_degrees()),
                Some((w0, p0)) if stopped.is_none() && omega * delay > MAX_RESOLVABLE_OMEGA_L => {
                    pending_stop = Some(Stopped::Unresolvable(omega, omega * delay));
                    self.phase_deg_near(omega, w0, p0)
                }
                Some((w0, p0)) => {
                    let search = stopped.is_none();
                    let walk = self.walk_phase(w0, p0, omega, |step| {
                        if !search || pending_stop.is_some() {
                            return;
                        }
                        // every integer k in (min, max] of the turns over the step, in the
                        // order the phase passes them, so that ω increases
                        let (t0, t1) = (turns(step.phase0_deg), turns(step.phase1_deg));
                        let (lo, hi) = (t0.min(t1).floor(), t0.max(t1).floor());
                        let count = hi - lo;
                        // counted before any is solved: a count beyond the cap is not looped
                        // over (NaN: no count, no loop)
                        let left = MAX_CROSSINGS - (phase_candidates + pending_candidates);
                        if count > left as f64 {
                            pending_stop = Some(Stopped::Cap(w0, omega));
                            return;
                        }
                        // count ≤ MAX_CROSSINGS: an exact small integer
                        for j in 0..count as usize {
                            let j = j as f64;
                            let k = if t1 >= t0 { lo + 1.0 + j } else { hi - j };
                            pending_candidates += 1;
                            if let Some(c) = self.phase_crossover_in(step, k) {
                                pending.push(c);
                            }
                        }
                    });
                    if search && !walk.followed && pending_stop.is_none() {
                        pending_stop = Some(Stopped::Unfollowed(w0, omega));
                    }
                    walk.phase_deg
                }
            };
            if !phase.is_finite() || excess.is_nan() {
                // L has no value here (N = D = 0, or D = 0 exactly: a pole on the grid): the
                // next interval reaches over this point
                continue;
            }
            phase_candidates += pending_candidates;
            phase_crossovers.append(&mut pending);
            if stopped.is_none() {
                stopped = pending_stop;
            }
            finite_points += 1;
            // gain crossovers: |L| − 1 changes sign between the last two points where it has
            // one (a point within rounding of |L| = 1 has none)
            if excess == 0.0 {
                unit_points += 1;
            } else {
                if let Some((ws, xs, ps)) = last_side
                    && (xs > 0.0) != (excess > 0.0)
                {
                    gain_candidates += 1;
                    if gain_candidates > MAX_CROSSINGS {
                        stopped.get_or_insert(Stopped::Cap(ws, omega));
                    } else {
                        let wc = brent_log(
                            |w| unit_excess(num.at_omega(w), den.at_omega(w)),
                            ws,
                            omega,
                            xs,
                            excess,
                            OMEGA_REL_TOL,
                        );
                        let is_new = gain_crossovers.last().is_none_or(|c: &GainCrossover| {
                            (wc - c.omega).abs() > OMEGA_REL_TOL * wc
                        });
                        if is_new {
                            gain_crossovers.push(self.gain_crossover_at(wc, ws, ps));
                        }
                    }
                }
                last_side = Some((omega, excess, phase));
            }
            previous = Some((omega, phase));
        }
        let ms = self.peak(grid, &best_s, PeakOf::Sensitivity, &overflow_s);
        let mt = self.peak(grid, &best_t, PeakOf::Complementary, &overflow_t);
        if let Some(stop) = stopped {
            let reason = match stop {
                Stopped::Cap(a, b) => format!(
                    "more than {MAX_CROSSINGS} crossing candidates within [{}, {}] rad/s \
                     (a long dead time?)",
                    number(grid.omega_min()),
                    number(a.max(b))
                ),
                Stopped::Unresolvable(w, wl) => format!(
                    "ω·L = {} rad at ω = {} rad/s: the dead time's crossings, 2π/L = {} rad/s \
                     apart, are not resolvable in f64",
                    number(wl),
                    number(w),
                    number(std::f64::consts::TAU / delay)
                ),
                Stopped::Unfollowed(a, b) => format!(
                    "the phase turns too fast to follow within [{}, {}] rad/s (more than \
                     {MAX_WALK_STEPS} proved steps in one grid interval: terms whose dead times \
                     differ by much?)",
                    number(a),
                    number(b)
                ),
            };
            // the peaks need the phase too (where L comes near −1): not known where the dead
            // time's phase is not
            let (ms, mt) = match stop {
                Stopped::Unresolvable(..) => (
                    Measured::Missing(reason.clone()),
                    Measured::Missing(reason.clone()),
                ),
                Stopped::Cap(..) | Stopped::Unfollowed(..) => (ms, mt),
            };
            return Margins {
                gain_crossovers,
                phase_crossovers,
                phase_margin: Measured::Missing(reason.clone()),
                gain_margin: Measured::Missing(reason.clone()),
                delay_margin: Measured::Missing(reason.clone()),
                ms,
                mt,
                phase_slope: Measured::Missing(reason),
            };
        }
        let range = format!(
            "within [{}, {}] rad/s",
            number(grid.omega_min()),
            number(grid.omega_max())
        );
        let no_gain_crossover = if finite_points > 0 && unit_points == finite_points {
            "|L| = 1 at every frequency within rounding".to_string()
        } else {
            format!("no gain crossover |L(jω)| = 1 {range}")
        };
        let phase_margin = gain_crossovers
            .iter()
            .copied()
            .min_by(|a, b| {
                a.phase_margin_deg
                    .abs()
                    .total_cmp(&b.phase_margin_deg.abs())
            })
            .map_or_else(
                || Measured::Missing(no_gain_crossover.clone()),
                Measured::Found,
            );
        let gain_margin = phase_crossovers
            .iter()
            .copied()
            .filter(|c| !c.gain_margin_db.is_nan())
            .min_by(|a, b| a.gain_margin_db.abs().total_cmp(&b.gain_margin_db.abs()))
            .map_or_else(
                || Measured::Missing(format!("no phase crossover ∠L(jω) = −180° {range}")),
                Measured::Found,
            );
        let delay_margin = gain_crossovers
            .iter()
            .filter(|c| c.phase_margin_deg > 0.0)
            .map(|c| DelayMargin {
                seconds: c.phase_margin_deg.to_radians() / c.omega,
                omega: c.omega,
            })
            .min_by(|a, b| a.seconds.total_cmp(&b.seconds))
            .map_or_else(
                || {
                    Measured::Missing(if gain_crossovers.is_empty() {
                        no_gain_crossover.clone()
                    } else {
                        "no gain crossover with a positive phase margin".into()
                    })
                },
                Measured::Found,
            );
        let phase_slope = match &phase_margin {
            Measured::Found(c) => Measured::Found(c.phase_slope),
            Measured::Missing(r) => Measured::Missing(r.clone()),
        };
        Margins {
            ms,
            mt,
            gain_crossovers,
            phase_crossovers,
            phase_margin,
            gain_margin,
            delay_margin,
            phase_slope,
        }
    }

    /// The crossover of `∠L = −180° + 360° k` inside one step of the walk of the phase
    /// (over which the phase is continuous and given exactly by [`Fotf::phase_in_step`]),
    /// refined by Brent's method; `None` when it is a jump of the delay-free phase (a pole or
    /// zero of `L` on the imaginary axis) rather than a crossing, or when the exact phase
    /// `∠L(jω_p)` there is not `−180° (mod 360°)` to within [`CROSSING_CHECK_DEG`] plus the
    /// phase's change over 4 refinement tolerances ([`OMEGA_REL_TOL`]) in ω.
    fn phase_crossover_in(&self, step: &PhaseStep, k: f64) -> Option<PhaseCrossover> {
        let target = -180.0 + 360.0 * k;
        let wp = brent_log(
            |w| self.phase_in_step(step, w) - target,
            step.omega0,
            step.omega1,
            step.phase0_deg - target,
            step.phase1_deg - target,
            OMEGA_REL_TOL,
        );
        // a pole or zero of L on the axis makes the delay-free phase jump by 180°: a jump over
        // −180° is no crossover (the dead time's −ωL is left out: it turns the phase fast,
        // but continuously)
        let delay_free = |f: f64| self.at_omega_delay_free(wp * f).arg().to_degrees();
        let below = delay_free(1.0 - JUMP_PROBE);
        let above = nearest_branch_deg(delay_free(1.0 + JUMP_PROBE), below);
        if (above - below).abs() > 90.0 {
            return None;
        }
        // the crossing condition, by direct evaluation of the exact response
        let (l, dlog) = self.at_omega_with_log_derivative(wp);
        let off = principal_deg(l.arg().to_degrees() + 180.0);
        let allowed = CROSSING_CHECK_DEG + 4.0 * OMEGA_REL_TOL * wp * dlog.im.abs().to_degrees();
        // (a NaN is no crossover either)
        if off.is_nan() || off.abs() > allowed {
            return None;
        }
        Some(PhaseCrossover {
            omega: wp,
            phase_deg: target,
            gain_margin_db: no_negative_zero(-20.0 * l.norm().log10()),
        })
    }

    fn gain_crossover_at(&self, omega: f64, near_omega: f64, near_phase: f64) -> GainCrossover {
        let phase_deg = self.phase_deg_near(omega, near_omega, near_phase);
        let (_, dlog) = self.at_omega_with_log_derivative(omega);
        GainCrossover {
            omega,
            phase_deg,
            phase_margin_deg: no_negative_zero(principal_deg(180.0 + phase_deg)),
            phase_slope: dlog.im.to_degrees(),
        }
    }

    fn peak(&self, grid: &LogGrid, best: &Best, of: PeakOf, overflow: &Overflow) -> Measured<Peak> {
        if let Some(reason) = overflow.reason() {
            return Measured::Missing(reason);
        }
        let parts = |w: f64| (self.num().at_omega(w), self.den().at_omega(w));
        let ratio = |n: Complex64, d: Complex64| match of {
            PeakOf::Sensitivity => d.norm() / (d + n).norm(),
            PeakOf::Complementary => n.norm() / (d + n).norm(),
        };
        let at = grid.omega(best.index);
        let (w, v) = if best.index == 0 || best.index + 1 >= grid.len() || !best.value.is_finite() {
            (at, best.value)
        } else {
            let (lo, hi) = (grid.omega(best.index - 1), grid.omega(best.index + 1));
            let (w, v) = golden_max_log(
                |w| {
                    let (n, d) = parts(w);
                    ratio(n, d)
                },
                lo,
                hi,
                OMEGA_REL_TOL,
            );
            if v > best.value || v.is_nan() {
                (w, v)
            } else {
                (at, best.value)
            }
        };
        let (n, d) = parts(w);
        if !(n.is_finite() && d.is_finite()) {
            return Measured::Missing(format!(
                "the response overflows f64 at ω = {} rad/s (N or D is not finite)",
                number(w)
            ));
        }
        // 1 + L = 0 on the axis, to rounding: |D + N| within rounding of 0 relative to
        // |D| + |N|, or a zero of D + N within the refinement's resolution in ω (its distance,
        // to first order |D + N| / |d(D + N)/dω|, at most a few OMEGA_REL_TOL · ω)
        let (_, dn) = self.num().at_omega_with_derivative(w, false);
        let (_, dd) = self.den().at_omega_with_derivative(w, false);
        let resolution = 4.0 * OMEGA_REL_TOL * w * (dn + dd).norm();
        if !v.is_finite()
            || (d + n).norm() <= 64.0 * f64::EPSILON * (d.norm() + n.norm()) + resolution
        {
            return Measured::Missing(format!(
                "1 + L(jω) = 0 near ω = {} rad/s: the closed loop has a pole on the imaginary axis",
                number(w)
            ));
        }
        Measured::Found(Peak { value: v, omega: w })
    }
}

#[derive(Clone, Copy)]
enum PeakOf {
    Sensitivity,
    Complementary,
}
