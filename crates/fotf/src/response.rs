//! The frequency response on a grid: magnitude, the phase continuous in ω, and the walk of the
//! phase between two frequencies in steps proved not to hide a turn ([`Fotf::walk_phase`]),
//! which gives the branch at any frequency between two grid points (for refining crossings).
//!
//! The phase of `L = N/D` is `∠N_r − ∠D_r − ω L_f`, each side with its smallest dead time
//! factored out (`L_f` their difference, exact however fast it turns). A step from `ω` to
//! `ω e^δ` is proved when each side `F` stays within `|F|/2` of its start — then its argument
//! moves by less than 30° and the phase's nearest branch at the end is exact — by the bound
//! `|F(ω e^u) − F(ω)| ≤ |dF/d ln ω| δ + R(δ)` for `|u| ≤ δ`, the remainder `R` from the terms
//! ([`QuasiPoly::reduced_remainder`](crate::QuasiPoly::reduced_remainder)).

use num_complex::Complex64;

use crate::grid::LogGrid;
use crate::quasi_poly::{QuasiPoly, Reduced};
use crate::system::Fotf;

/// One point of a frequency response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResponsePoint {
    /// the frequency ω, rad/s
    pub omega: f64,
    /// `G(jω)`
    pub value: Complex64,
    /// `20 log10 |G(jω)|`, dB
    pub mag_db: f64,
    /// `∠G(jω)`, degrees, continuous in ω along the grid
    pub phase_deg: f64,
}

/// The principal value of an angle in degrees, in `(−180, 180]`.
pub fn principal_deg(deg: f64) -> f64 {
    let wrapped = deg - 360.0 * (deg / 360.0).round();
    if wrapped <= -180.0 {
        wrapped + 360.0
    } else if wrapped > 180.0 {
        wrapped - 360.0
    } else {
        wrapped
    }
}

/// The branch of an angle (degrees) nearest to `near`: `deg + 360 k`.
pub fn nearest_branch_deg(deg: f64, near: f64) -> f64 {
    deg + 360.0 * ((near - deg) / 360.0).round()
}

/// The largest number of steps of one walk of the phase ([`Fotf::walk_phase`]); beyond it the
/// rest of the interval is taken to the nearest branch at once, and the walk says it was not
/// followed (a sum of dead times that differ by `ΔL` turns its phase every `2π/ΔL` rad/s: a
/// step is at most a fraction of that).
pub const MAX_WALK_STEPS: usize = 20_000;

/// The smallest step of the walk, in `ln ω`: where no step this wide can be proved (a zero of
/// `N` or `D` on the imaginary axis, or within rounding of it) one is taken anyway to the
/// nearest branch — the ±180° jump of the phase at a pole or zero of `L` on the axis.
pub const MIN_WALK_STEP: f64 = 1e-13;

/// A side's value within `ROUNDING_GUARD` times the sum of its terms' moduli of zero is
/// within rounding of a zero on the axis: no step from there is proved (it takes
/// [`MIN_WALK_STEP`]).
const ROUNDING_GUARD: f64 = 64.0 * f64::EPSILON;

/// One step of a walk of the phase ([`Fotf::walk_phase`]) from `omega0` to `omega1`. When
/// `certified`, `N` and `D` (each with its smallest dead time factored out) stay within half
/// their modulus of their values at `omega0` over the whole step, so each one's argument moves
/// by less than 30° and the reduced phase by less than 60°: the nearest branch to
/// `reduced_deg` gives the continued phase at any frequency inside
/// ([`Fotf::phase_in_step`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseStep {
    /// where the step starts, rad/s
    pub omega0: f64,
    /// the continued phase there, degrees
    pub phase0_deg: f64,
    /// where it ends, rad/s
    pub omega1: f64,
    /// the continued phase there, degrees
    pub phase1_deg: f64,
    /// the reduced phase `∠(N_r/D_r)` at `omega0`, degrees (the phase plus `ω₀ L_f`, see
    /// [`Fotf::factored_delay`])
    pub reduced0_deg: f64,
    /// whether the step's bound held (otherwise: a jump at a zero on the axis, or the walk's
    /// step budget spent)
    pub certified: bool,
}

/// The end of a walk of the phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Walk {
    /// the continued phase at the walk's end, degrees
    pub phase_deg: f64,
    /// false when [`MAX_WALK_STEPS`] were spent before the end (the rest taken to the nearest
    /// branch at once: not followed)
    pub followed: bool,
}

impl Fotf {
    /// The dead time factored out of the phase, `L_f = L_min(N) − L_min(D)` (s), each side's
    /// smallest dead time ([`QuasiPoly::min_delay`](crate::QuasiPoly::min_delay)): the phase is
    /// `∠(N_r/D_r) − ω L_f` with `N_r`, `D_r` the sides with those factored out. For a system
    /// `G₀ e^(−Ls)` it is `L` ([`common_delay`](Self::common_delay)).
    pub fn factored_delay(&self) -> f64 {
        self.num().min_delay() - self.den().min_delay()
    }

    /// The reduced phase `∠(N_r(jω)/D_r(jω))` at `omega`, principal, degrees.
    fn reduced_principal_deg(&self, omega: f64) -> f64 {
        let n = self.num().reduced_at_omega(omega).value;
        let d = self.den().reduced_at_omega(omega).value;
        (n / d).arg().to_degrees()
    }

    /// The continued phase (degrees) at `omega` inside `step` (between its ends): the reduced
    /// phase's branch nearest the step's start, minus `ω L_f`. Exact for a certified step.
    pub fn phase_in_step(&self, step: &PhaseStep, omega: f64) -> f64 {
        nearest_branch_deg(self.reduced_principal_deg(omega), step.reduced0_deg)
            - (omega * self.factored_delay()).to_degrees()
    }

    /// Walks the phase of `G(jω)` from `from_phase` (degrees) at `from` to `to` (either side,
    /// rad/s) in steps that are proved not to hide a turn, calling `on_step` for each.
    ///
    /// The phase is `∠N_r − ∠D_r − ω L_f` ([`factored_delay`](Self::factored_delay)): the
    /// factored dead time is exact, however fast it turns. From `ω`, a step to `ω e^δ` moves
    /// `N_r` by at most `B_N(δ) = Σ_k |t_k| (e^(|α_k| δ + ΔL_k ω (e^δ − 1)) − 1)`
    /// ([`QuasiPoly::reduced_step_bound`](crate::QuasiPoly::reduced_step_bound), `ΔL_k` a
    /// term's dead time past the side's smallest); the step is the whole rest of the way when
    /// `B_N ≤ |N_r|/2` and `B_D ≤ |D_r|/2` hold for it, otherwise the first-order estimate
    /// `|F|/(2 Σ_k |t_k| (|α_k| + ΔL_k ω))`, halved until both hold. Each side then stays in
    /// the disc of radius `|F|/2` about its start, its argument within 30°: the reduced phase
    /// moves by less than 60° and the nearest branch at the step's end is exact. A
    /// lightly damped resonance, and a sum of terms with different dead times whose phase
    /// winds between grid points, are followed without sampling; a step below
    /// [`MIN_WALK_STEP`] (a zero on the axis: a jump) and the rest after [`MAX_WALK_STEPS`]
    /// are taken to the nearest branch. No allocation.
    pub fn walk_phase(
        &self,
        from: f64,
        from_phase: f64,
        to: f64,
        mut on_step: impl FnMut(&PhaseStep),
    ) -> Walk {
        let (num, den) = (self.num(), self.den());
        let lf = self.factored_delay();
        let full = |omega: f64, reduced: f64| reduced - (omega * lf).to_degrees();
        let mut omega = from;
        let mut reduced = from_phase + (from * lf).to_degrees();
        let mut followed = true;
        let mut steps = 0usize;
        let (mut n, mut d) = (num.reduced_at_omega(omega), den.reduced_at_omega(omega));
        while omega != to {
            let rest = (to / omega).ln();
            let (half_n, half_d) = (0.5 * n.value.norm(), 0.5 * d.value.norm());
            // |F(ω e^u) − F(ω)| ≤ |dF/d ln ω| δ + remainder(δ) ≤ |F|/2 on both sides
            // (the remainder's cheap bound from the sums first, the terms' own if it fails)
            let side_fits = |side: &QuasiPoly, r: &Reduced, half: f64, delta: f64| {
                let linear = r.slope.norm() * delta;
                linear + r.remainder_bound(delta) <= half
                    || linear + side.reduced_remainder(omega, delta) <= half
            };
            let fits =
                |delta: f64| side_fits(num, &n, half_n, delta) && side_fits(den, &d, half_d, delta);
            // a value within rounding of zero proves nothing
            let provable = half_n > ROUNDING_GUARD * n.size && half_d > ROUNDING_GUARD * d.size;
            steps += 1;
            let (delta, certified) =
                if !(n.value.is_finite() && d.value.is_finite() && reduced.is_finite()) {
                    // no value here (an overflow, N = D = 0): nothing to follow
                    (rest.abs(), false)
                } else if steps > MAX_WALK_STEPS {
                    followed = false;
                    (rest.abs(), false)
                } else if !provable {
                    (MIN_WALK_STEP.min(rest.abs()), false)
                } else if fits(rest.abs()) {
                    (rest.abs(), true)
                } else {
                    // the remainder is at least curvature · δ²/2: no step beyond the root of
                    // |dF| δ + curvature δ²/2 = |F|/2 passes
                    let largest = |half: f64, r: &Reduced| {
                        let b = r.slope.norm();
                        half / (0.5 * b + (0.25 * b * b + 0.5 * r.curvature * half).sqrt())
                    };
                    let mut delta = rest.abs().min(largest(half_n, &n)).min(largest(half_d, &d));
                    let mut halvings = 0;
                    while !fits(delta) && halvings < 60 {
                        delta *= 0.5;
                        halvings += 1;
                    }
                    if delta >= MIN_WALK_STEP && fits(delta) {
                        (delta, true)
                    } else {
                        (MIN_WALK_STEP.min(rest.abs()), false)
                    }
                };
            let mut next = if delta >= rest.abs() {
                to
            } else {
                omega * delta.copysign(rest).exp()
            };
            if next == omega || !next.is_finite() {
                next = to;
            }
            let (n_next, d_next) = (num.reduced_at_omega(next), den.reduced_at_omega(next));
            let reduced_next =
                nearest_branch_deg((n_next.value / d_next.value).arg().to_degrees(), reduced);
            on_step(&PhaseStep {
                omega0: omega,
                phase0_deg: full(omega, reduced),
                omega1: next,
                phase1_deg: full(next, reduced_next),
                reduced0_deg: reduced,
                certified,
            });
            omega = next;
            reduced = reduced_next;
            (n, d) = (n_next, d_next);
            if !followed {
                break;
            }
        }
        Walk {
            phase_deg: full(omega, reduced),
            followed,
        }
    }

    /// The phase of `G(jω)` in degrees, continued from the phase `near_phase` (degrees) known
    /// at a nearby frequency `near_omega`, by [`walk_phase`](Self::walk_phase): the factored
    /// dead time contributes exactly `−ωL_f`, so a large change of `ωL` between the two
    /// frequencies is never mistaken for a wrap, and the rest is followed in steps proved not
    /// to hide a turn. This is the one continuation of the response, the margins and their
    /// refinements.
    pub fn phase_deg_near(&self, omega: f64, near_omega: f64, near_phase: f64) -> f64 {
        self.walk_phase(near_omega, near_phase, omega, |_| {})
            .phase_deg
    }

    /// The response at every point of `grid`, the phase unwrapped continuously from its
    /// principal value at the lowest frequency (the dead time's `−ωL` exactly).
    pub fn response(&self, grid: &LogGrid) -> Vec<ResponsePoint> {
        let mut out = Vec::with_capacity(grid.len());
        let mut previous: Option<(f64, f64)> = None;
        for omega in grid.omegas() {
            let value = self.at_omega(omega);
            let phase_deg = match previous {
                None => principal_deg(value.arg().to_degrees()),
                Some((near_omega, near_phase)) => {
                    self.phase_deg_near(omega, near_omega, near_phase)
                }
            };
            previous = Some((omega, phase_deg));
            out.push(ResponsePoint {
                omega,
                value,
                mag_db: 20.0 * value.norm().log10(),
                phase_deg,
            });
        }
        out
    }
}
