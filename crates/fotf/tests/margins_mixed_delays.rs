//! Phase crossovers of loops whose terms have different dead times (their phase winds or
//! swings between grid points), against closed forms, and as invariants: every reported
//! crossover is one by direct evaluation, and the continued phase does not depend on the
//! grid's density.
//!
//! The closed forms, with `θ = ωτ`:
//!
//! - `L(s) = (b + a e^(−τs)) / s²`: `N(jω) = b + a e^(−jθ) = e^(−jθ) (a + b e^(jθ))`, so for
//!   `a > b` the phase is `∠L = −θ + atan2(b sin θ, a + b cos θ) − 180°` (the second term stays
//!   within ±90°: `N` winds once per period `2π/τ`), and for `b > a` it is
//!   `∠L = atan2(−a sin θ, b + a cos θ) − 180°` (no winding). `∠L ≡ −180°` where `N` is real
//!   and positive: at `θ = 2πk` (`N = a + b`) and, when `b > a`, also at `θ = (2k + 1)π`
//!   (`N = b − a`); `GM = −20 log10 |N|/ω²`.
//! - `L(s) = (b + a e^(−τs)) / (s² e^(−τs/2))`, `a > b`: `N e^(jθ/2) = a e^(−jθ/2) + b e^(jθ/2)
//!   = (a + b) cos(θ/2) − j (a − b) sin(θ/2)`, an ellipse traced clockwise once per `4π` in `θ`:
//!   `∠L = −θ/2 + atan2(b sin θ, a + b cos θ) − 180°`, crossing −180° (mod 360°) at
//!   `θ = 4πk` with `|N| = a + b`. For `a ≈ b` the phase is nearly flat there (slope
//!   `−(a − b)/(2(a + b))` per unit `θ`) and turns by almost 360° in a narrow band around
//!   `θ = 2π (2k + 1)`: at a coarse grid the phase looks still at the grid points while it
//!   winds between them — the fault found by the proptest on 24 December 2026 (a crossover
//!   reported where the phase was −91.7°).

use std::f64::consts::{PI, TAU};

use fractrack_fotf::{Fotf, LogGrid, Term, principal_deg};
use proptest::prelude::*;

/// `(b + a e^(−τs)) / (s² e^(−σs))`.
fn loop_of(a: f64, b: f64, tau: f64, sigma: f64) -> Fotf {
    Fotf::new(
        vec![Term::delayed(a, 0.0, tau), Term::new(b, 0.0)],
        vec![Term::delayed(1.0, 2.0, sigma)],
    )
    .unwrap()
}

/// The continued phase of `loop_of(a, b, tau, sigma)` in closed form, degrees (up to 360° k),
/// for `σ = 0` or (with `a > b`) `σ = τ/2`.
fn closed_phase_deg(a: f64, b: f64, tau: f64, sigma: f64, omega: f64) -> f64 {
    let theta = omega * tau;
    let rad = if a > b {
        -theta + omega * sigma + (b * theta.sin()).atan2(a + b * theta.cos())
    } else {
        (-a * theta.sin()).atan2(b + a * theta.cos())
    };
    rad.to_degrees() - 180.0
}

/// The grid of the fault's report: 10⁻² … 10³ rad/s at 100 points per decade (about 5.5
/// periods of a 1.5 s dead time per interval at the top).
fn coarse() -> LogGrid {
    LogGrid::new(1e-2, 1e3, 100).unwrap()
}

#[test]
fn a_winding_sum_of_two_dead_times_crosses_once_per_period() {
    for (a, b, tau) in [(1.0, 0.9, 1.5), (1.0, 0.99, 1.47), (2.0, 0.5, 0.3)] {
        let m = loop_of(a, b, tau, 0.0).margins(&coarse());
        // θ = 2πk for k = 1 … ⌊10³ τ/2π⌋ (none below 10⁻²)
        let count = (1e3 * tau / TAU).floor() as usize;
        assert_eq!(
            m.phase_crossovers.len(),
            count,
            "a = {a}, b = {b}, τ = {tau}"
        );
        for (k, c) in (1..).zip(&m.phase_crossovers) {
            let w = TAU * k as f64 / tau;
            assert!(
                (c.omega - w).abs() <= 1e-12 * w,
                "k = {k}: {} vs {w}",
                c.omega
            );
            let gm = 40.0 * w.log10() - 20.0 * (a + b).log10();
            assert!(
                (c.gain_margin_db - gm).abs() <= 1e-9,
                "k = {k}: {} vs {gm}",
                c.gain_margin_db
            );
        }
    }
}

#[test]
fn an_oscillating_sum_of_two_dead_times_crosses_twice_per_period() {
    for (a, b, tau) in [(0.9, 1.0, 1.5), (0.5, 2.0, 0.3)] {
        let m = loop_of(a, b, tau, 0.0).margins(&coarse());
        // θ = πk for k = 1 … ⌊10³ τ/π⌋, |N| = b + a at even k, b − a at odd k
        let count = (1e3 * tau / PI).floor() as usize;
        assert_eq!(
            m.phase_crossovers.len(),
            count,
            "a = {a}, b = {b}, τ = {tau}"
        );
        for (k, c) in (1..).zip(&m.phase_crossovers) {
            let w = PI * k as f64 / tau;
            assert!(
                (c.omega - w).abs() <= 1e-12 * w,
                "k = {k}: {} vs {w}",
                c.omega
            );
            let n = if k % 2 == 0 { b + a } else { b - a };
            let gm = 40.0 * w.log10() - 20.0 * n.log10();
            assert!(
                (c.gain_margin_db - gm).abs() <= 1e-9,
                "k = {k}: {} vs {gm}",
                c.gain_margin_db
            );
        }
    }
}

/// The fault's mechanism in closed form: `L(s) = (b s^g + a e^(−τs)) / (s² e^(−τs/2))`.
/// `N e^(jθ/2) = (b ω^g + a) cos(θ/2) + j (b ω^g − a) sin(θ/2)` (`g` a multiple of 4, so
/// `(jω)^g = ω^g`), real and positive exactly at `θ = 4πk` whatever the ratio `b ω^g / a`:
/// the crossovers are `ω_k = 4πk/τ` with `GM = 40 log10 ω_k − 20 log10 (b ω_k^g + a)`. Where
/// `b ω^g ≈ a` (at `ω* = (a/b)^(1/g)`, here about 416 rad/s as in the fault) the ellipse is
/// nearly a segment: the phase is flat at the crossovers and turns by almost 360° in a narrow
/// band between them, several times per grid interval.
#[test]
fn a_half_delay_denominator_hides_the_winding_and_the_crossovers_are_still_found() {
    for (a, b, g, tau) in [
        (1.0, 0.95, 0.0, 1.5),
        (1.0, 0.99, 0.0, 1.47),
        (1.0, 416f64.powi(-4), 4.0, 1.47),
        (2.24, 2.24 * 400f64.powi(-4), 4.0, 1.46773487584226),
        (1.0, 1000f64.powi(-8), 8.0, 0.9),
    ] {
        let l = Fotf::new(
            vec![Term::new(b, g), Term::delayed(a, 0.0, tau)],
            vec![Term::delayed(1.0, 2.0, 0.5 * tau)],
        )
        .unwrap();
        let m = l.margins(&coarse());
        // θ = 4πk for k = 1 … ⌊10³ τ/4π⌋
        let count = (1e3 * tau / (2.0 * TAU)).floor() as usize;
        assert_eq!(
            m.phase_crossovers.len(),
            count,
            "a = {a}, b = {b}, g = {g}, τ = {tau}"
        );
        for (k, c) in (1..).zip(&m.phase_crossovers) {
            let w = 2.0 * TAU * k as f64 / tau;
            assert!(
                (c.omega - w).abs() <= 1e-12 * w,
                "k = {k}: {} vs {w}",
                c.omega
            );
            let gm = 40.0 * w.log10() - 20.0 * (b * w.powf(g) + a).log10();
            assert!(
                (c.gain_margin_db - gm).abs() <= 1e-9,
                "k = {k}: {} vs {gm}",
                c.gain_margin_db
            );
        }
    }
}

#[test]
fn the_continued_phase_of_two_dead_times_is_the_closed_form() {
    for (a, b, tau, sigma) in [
        (1.0, 0.9, 1.5, 0.0),
        (1.0, 0.99, 1.47, 0.0),
        (0.9, 1.0, 1.5, 0.0),
        (1.0, 0.95, 1.5, 0.75),
        (1.0, 0.99, 1.47, 0.735),
    ] {
        let l = loop_of(a, b, tau, sigma);
        let grid = coarse();
        let r = l.response(&grid);
        // the same branch throughout: one multiple of 360° between the two
        let first = closed_phase_deg(a, b, tau, sigma, r[0].omega);
        let offset = 360.0 * ((r[0].phase_deg - first) / 360.0).round();
        for p in &r {
            let want = closed_phase_deg(a, b, tau, sigma, p.omega) + offset;
            assert!(
                (p.phase_deg - want).abs() <= 1e-8 * want.abs().max(1.0),
                "a = {a}, b = {b}, τ = {tau}, ω = {}: {} vs {want}",
                p.omega,
                p.phase_deg
            );
        }
    }
}

fn coef() -> impl Strategy<Value = f64> {
    prop_oneof![0.1f64..4.0, -4.0f64..-0.1]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Numerators and denominators with terms of different dead times: every reported phase
    /// crossover satisfies `∠L(jω) = −180° (mod 360°)` by direct evaluation of the exact
    /// response, to 1e-8° plus the phase's change over 2·10⁻¹² relative in ω (the
    /// refinement's tolerance); they are increasing; at least as many as the net turns of the
    /// phase over the grid; and the continued phase on the grid is the one on a grid ten times
    /// denser (whose every tenth point is the same frequency).
    #[test]
    fn every_phase_crossover_of_mixed_dead_times_satisfies_the_condition(
        num in prop::collection::vec((coef(), 0.0f64..3.0, 0.0f64..2.0), 2..4),
        den in prop::collection::vec((coef(), 0.0f64..3.0, prop_oneof![Just(0.0), 0.0f64..1.0]), 1..3),
    ) {
        let term = |(c, a, l): (f64, f64, f64)| Term::delayed(c, a, l);
        let Ok(l) = Fotf::new(num.into_iter().map(term).collect(), den.into_iter().map(term).collect()) else {
            return Ok(());
        };
        let grid = LogGrid::new(1e-2, 1e2, 100).unwrap();
        let m = l.margins(&grid);
        for c in &m.phase_crossovers {
            let (value, dlog) = l.at_omega_with_log_derivative(c.omega);
            let wrapped = principal_deg(value.arg().to_degrees() + 180.0);
            prop_assert!(
                wrapped.abs() <= 1e-8 + 2e-12 * c.omega * dlog.im.abs().to_degrees(),
                "{} at {}", wrapped, c.omega
            );
            prop_assert_eq!(principal_deg(c.phase_deg + 180.0), 0.0);
        }
        for w in m.phase_crossovers.windows(2) {
            prop_assert!(w[0].omega < w[1].omega, "{} then {}", w[0].omega, w[1].omega);
        }
        let r = l.response(&grid);
        let dense = l.response(&LogGrid::new(1e-2, 1e2, 1000).unwrap());
        let finite: Vec<_> = r.iter().filter(|p| p.phase_deg.is_finite()).collect();
        if let (Some(first), Some(last)) = (finite.first(), finite.last()) {
            let turns = |p: f64| ((p + 180.0) / 360.0).floor();
            let net = (turns(last.phase_deg) - turns(first.phase_deg)).abs();
            // a crossover exactly at a grid point's turn boundary is counted once either way
            prop_assume!(m.gain_margin.reason().is_none_or(|r| r.contains("no phase crossover")));
            prop_assert!(m.phase_crossovers.len() as f64 >= net - 1.0, "{} < {}", m.phase_crossovers.len(), net);
        }
        for (i, p) in r.iter().enumerate() {
            let q = dense[10 * i];
            prop_assert_eq!(p.omega, q.omega);
            if p.phase_deg.is_finite() && q.phase_deg.is_finite() {
                prop_assert!(
                    (p.phase_deg - q.phase_deg).abs() <= 1e-9 * p.phase_deg.abs().max(1.0),
                    "ω = {}: {} vs {}", p.omega, p.phase_deg, q.phase_deg
                );
            }
        }
    }
}
