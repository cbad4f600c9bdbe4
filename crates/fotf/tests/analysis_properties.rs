//! Invariants of the analysis: Matignon and the argument principle agree on commensurate
//! pseudo-polynomials; a gain moves no phase crossover and shifts every gain margin by its dB;
//! the fractional integrator's margins in closed form for any `k`, `α`.

use core::f64::consts::FRAC_PI_2;

use fractrack_fotf::stability::argument::{ArgumentCount, count_rhp_zeros};
use fractrack_fotf::{Fotf, LogGrid, Method, QuasiPoly, Term, stability_of};
use proptest::prelude::*;

fn coef() -> impl Strategy<Value = f64> {
    prop_oneof![0.1f64..4.0, -4.0f64..-0.1]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn matignon_and_the_argument_principle_agree(
        m in prop::sample::select(vec![1u64, 2, 3, 4, 5, 10]),
        top in 1u64..30,
        lower in prop::collection::vec((0u64..30, coef()), 1..4),
        lead in coef(),
        constant in coef(),
    ) {
        let top = top.min(3 * m).max(1);
        let mut terms = vec![Term::new(lead, top as f64 / m as f64), Term::new(constant, 0.0)];
        for (n, c) in lower {
            let n = n % top;
            if n > 0 {
                terms.push(Term::new(c, n as f64 / m as f64));
            }
        }
        let p = QuasiPoly::new(terms);
        let s = stability_of(&p).unwrap();
        prop_assert_eq!(s.method, Method::Matignon);
        // q = 1/m' with m' the orders' own least common denominator (which divides m)
        let q = s.q.unwrap();
        // how far the nearest root is from the boundary |arg λ| = qπ/2
        let closest = s
            .roots
            .iter()
            .map(|z| (z.arg().abs() - q * FRAC_PI_2).abs())
            .fold(f64::INFINITY, f64::min);
        prop_assume!(closest > 1e-6);
        let count = s.unstable_count.unwrap();
        match count_rhp_zeros(&p).unwrap() {
            ArgumentCount::RightHalfPlane { zeros, .. } => prop_assert_eq!(zeros, count, "{:?}", p),
            other => prop_assert!(false, "{:?}: {:?}", p, other),
        }
        prop_assert_eq!(s.stable, count == 0);
    }

    #[test]
    fn a_gain_shifts_every_gain_margin_and_moves_no_phase_crossover(g in 0.05f64..20.0, delay in 0.0f64..0.5) {
        // L = e^{−Ls} 2(s + 0.3)/(s (s² + 0.1 s + 4))
        let l = Fotf::new(
            vec![Term::delayed(2.0, 1.0, delay), Term::delayed(0.6, 0.0, delay)],
            vec![Term::new(1.0, 3.0), Term::new(0.1, 2.0), Term::new(4.0, 1.0)],
        ).unwrap();
        let grid = LogGrid::new(1e-2, 1e2, 200).unwrap();
        let a = l.margins(&grid);
        let b = l.scaled(g).unwrap().margins(&grid);
        prop_assert_eq!(a.phase_crossovers.len(), b.phase_crossovers.len());
        for (x, y) in a.phase_crossovers.iter().zip(&b.phase_crossovers) {
            prop_assert!((x.omega - y.omega).abs() <= 1e-11 * x.omega);
            prop_assert!((x.gain_margin_db - 20.0 * g.log10() - y.gain_margin_db).abs() <= 1e-9);
        }
    }

    #[test]
    fn a_fractional_integrator_crosses_at_k_to_the_one_over_alpha(log_wc in -2.9f64..3.9, alpha in 0.2f64..1.95) {
        // k chosen so that ω_c = k^(1/α) lies inside the grid
        let k = 10f64.powf(log_wc * alpha);
        let l = Fotf::new(vec![Term::new(k, 0.0)], vec![Term::new(1.0, alpha)]).unwrap();
        let m = l.margins(&LogGrid::default());
        let c = *m.phase_margin.value().unwrap();
        prop_assert!((c.omega - k.powf(1.0 / alpha)).abs() <= 1e-12 * c.omega);
        prop_assert!((c.phase_margin_deg - (180.0 - 90.0 * alpha)).abs() <= 1e-10);
        // the closed loop s^α + k (α < 2) is stable: its roots need |arg s| = π/α > π/2
        let cl = l.closed_loop_stability().unwrap();
        prop_assert!(cl.stable, "{}", cl.reason);
    }
}

fn term() -> impl Strategy<Value = Term> {
    (coef(), 0.0f64..3.0, prop_oneof![Just(0.0), 0.0f64..2.0])
        .prop_map(|(c, a, l)| Term::delayed(c, a, l))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn margins_always_give_the_ten_keys_and_consistent_choices(
        num in prop::collection::vec(term(), 1..4),
        den in prop::collection::vec(term(), 1..5),
    ) {
        let Ok(l) = Fotf::new(num, den) else { return Ok(()) };
        let grid = LogGrid::new(1e-2, 1e3, 100).unwrap();
        let m = l.margins(&grid);
        let json = m.to_json();
        let keys = [
            "gain_margin_db", "phase_crossover", "phase_margin_deg", "gain_crossover",
            "delay_margin", "ms", "ms_omega", "mt", "mt_omega", "phase_slope",
        ];
        prop_assert_eq!(json.as_object().unwrap().len(), keys.len());
        for key in keys {
            let null = json[key].is_null();
            prop_assert_eq!(null, m.missing().iter().any(|(k, _)| *k == key), "{}", key);
        }
        // the reported margins are the smallest in magnitude among those listed
        if let Some(c) = m.phase_margin.value() {
            prop_assert!(m.gain_crossovers.iter().all(|x| x.phase_margin_deg.abs() >= c.phase_margin_deg.abs()));
            prop_assert!(c.phase_margin_deg > -180.0 && c.phase_margin_deg <= 180.0);
        }
        if let Some(c) = m.gain_margin.value() {
            prop_assert!(m.phase_crossovers.iter().all(|x| x.gain_margin_db.abs() >= c.gain_margin_db.abs()));
        }
        for w in m.gain_crossovers.windows(2) {
            prop_assert!(w[0].omega < w[1].omega);
        }
        for w in m.phase_crossovers.windows(2) {
            prop_assert!(w[0].omega <= w[1].omega);
        }
        // every crossover is one: |L| = 1, ∠L = −180° (mod 360°), at 1e-12 in ω
        for c in &m.gain_crossovers {
            let (_, dlog) = l.at_omega_with_log_derivative(c.omega);
            let mag = l.at_omega(c.omega).norm().ln();
            prop_assert!(mag.abs() <= 1e-10 + 2e-12 * c.omega * dlog.re.abs(), "{} at {}", mag, c.omega);
        }
        for c in &m.phase_crossovers {
            let wrapped = fractrack_fotf::principal_deg(l.at_omega(c.omega).arg().to_degrees() + 180.0);
            let (_, dlog) = l.at_omega_with_log_derivative(c.omega);
            prop_assert!(wrapped.abs() <= 1e-8 + 2e-12 * c.omega * dlog.im.abs().to_degrees(), "{} at {}", wrapped, c.omega);
        }
        // the peaks are at least every grid value of |S| and |T|
        if let (Some(ms), Some(mt)) = (m.ms.value(), m.mt.value()) {
            for w in grid.omegas() {
                let (n, d) = (l.num().at_omega(w), l.den().at_omega(w));
                prop_assert!(ms.value >= (d / (d + n)).norm() * (1.0 - 1e-12));
                prop_assert!(mt.value >= (n / (d + n)).norm() * (1.0 - 1e-12));
            }
        }
    }

    #[test]
    fn roots_satisfy_vieta_and_are_backward_stable(
        top in 1u64..200,
        lower in prop::collection::vec((0u64..200, coef()), 0..4),
        lead in coef(),
        constant in coef(),
    ) {
        let mut terms = vec![(top, lead), (0, constant)];
        for (n, c) in lower {
            let n = n % top;
            if n > 0 && terms.iter().all(|t| t.0 != n) {
                terms.push((n, c));
            }
        }
        let r = fractrack_fotf::stability::roots::polynomial_roots(&terms).unwrap();
        prop_assert_eq!(r.roots.len(), top as usize);
        // at the level of the rounding of a degree-n evaluation (the stopping rule: 4 times
        // ε Σ (n π + …) per term)
        prop_assert!(r.max_backward_error <= 64.0 * (top as f64 + 2.0) * f64::EPSILON, "{:e}", r.max_backward_error);
        // Σ roots = −c_{n−1}/c_n
        let next = terms.iter().find(|t| t.0 + 1 == top).map_or(0.0, |t| t.1);
        let sum: fractrack_fotf::Complex64 = r.roots.iter().sum();
        let scale: f64 = r.roots.iter().map(|z| z.norm()).sum();
        prop_assert!((sum.re + next / lead).abs() <= 1e-10 * scale.max(1.0), "{} vs {}", sum, -next / lead);
        prop_assert!(sum.im.abs() <= 1e-10 * scale.max(1.0));
    }
}

/// A fault found by the proptest above on 24 December 2026, now mended: with terms of
/// different dead times in the numerator (a quasi-polynomial, whose phase oscillates with
/// period 2π/1.47 ≈ 4.3 rad/s while the grid steps by ~10 rad/s at ω ≈ 400), a phase
/// crossover was reported at ω ≈ 416.14 where the phase is −91.7°, not −180°: the former
/// continuation by halving was off by 360° over tiny ranges of ω and Brent converged onto
/// such an edge. The phase is now walked in proved steps (docs/frequency-analysis.md §1) and
/// every crossover checked by direct evaluation; this loop has 117 crossovers, as a dense scan
/// counts.
#[test]
fn every_phase_crossover_of_mixed_dead_times_is_one() {
    let num = vec![
        Term::delayed(2.2408138403537663, 2.718417369457588, 1.46773487584226),
        Term::delayed(0.5368741781968901, 2.9387079602614214, 0.0),
    ];
    let den = vec![Term::delayed(0.1, 2.5534460074888066, 0.804606455988819)];
    let l = Fotf::new(num, den).unwrap();
    let grid = LogGrid::new(1e-2, 1e3, 100).unwrap();
    let m = l.margins(&grid);
    for c in &m.phase_crossovers {
        let wrapped = fractrack_fotf::principal_deg(l.at_omega(c.omega).arg().to_degrees() + 180.0);
        let (_, dlog) = l.at_omega_with_log_derivative(c.omega);
        assert!(
            wrapped.abs() <= 1e-8 + 2e-12 * c.omega * dlog.im.abs().to_degrees(),
            "{wrapped} at {}",
            c.omega
        );
    }
    assert_eq!(m.phase_crossovers.len(), 117);
}
