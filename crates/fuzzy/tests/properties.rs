//! Property tests: range of Mamdani outputs, exact vs finely sampled centroids, the paper's
//! antisymmetry, rule text round trips.

mod common;

use fractrack_fuzzy::*;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// A random piecewise-linear term within [lo, hi] (possibly reaching beyond it).
fn pl_term(lo: f64, hi: f64) -> impl Strategy<Value = TermKind> {
    let span = hi - lo;
    let p = move || (0.0..1.0f64).prop_map(move |u| lo - 0.2 * span + 1.4 * span * u);
    prop_oneof![
        (p(), p(), p()).prop_map(|(a, b, c)| {
            let mut v = [a, b, c];
            v.sort_by(f64::total_cmp);
            TermKind::Triangle {
                a: v[0],
                b: v[1],
                c: v[2],
            }
        }),
        (p(), p(), p(), p()).prop_map(|(a, b, c, d)| {
            let mut v = [a, b, c, d];
            v.sort_by(f64::total_cmp);
            TermKind::Trapezoid {
                a: v[0],
                b: v[1],
                c: v[2],
                d: v[3],
            }
        }),
        (p(), p()).prop_map(|(a, b)| TermKind::Rectangle {
            start: a.min(b),
            end: a.max(b)
        }),
        (p(), p()).prop_map(|(a, b)| TermKind::Ramp { start: a, end: b }),
        proptest::collection::vec((p(), 0.0..1.0f64), 2..6).prop_map(|mut pts| {
            pts.sort_by(|x, y| x.0.total_cmp(&y.0));
            TermKind::Discrete { points: pts }
        }),
    ]
}

/// A random curved term within [lo, hi].
fn curved_term(lo: f64, hi: f64) -> impl Strategy<Value = TermKind> {
    let span = hi - lo;
    let c = move || (0.0..1.0f64).prop_map(move |u| lo + span * u);
    let w = move || (0.05..0.5f64).prop_map(move |u| span * u);
    prop_oneof![
        (c(), w()).prop_map(|(mean, sd)| TermKind::Gaussian { mean, sd }),
        (c(), w(), 1.0..4.0f64).prop_map(|(center, width, slope)| TermKind::Bell {
            center,
            width,
            slope
        }),
        (c(), w()).prop_map(|(center, width)| TermKind::Cosine {
            center,
            width: 2.0 * width
        }),
        (c(), w()).prop_map(|(a, d)| TermKind::SShape {
            start: a - d,
            end: a + d
        }),
        (c(), w()).prop_map(|(center, width)| TermKind::Spike { center, width }),
        (c(), -3.0..3.0f64).prop_map(move |(inflection, s)| TermKind::Sigmoid {
            inflection,
            slope: s * 10.0 / span
        }),
    ]
}

/// One-input system: rules `if x is any then y is T_k with w_k`, one per output term.
fn engine(
    terms: Vec<TermKind>,
    weights: Vec<f64>,
    implication: TNorm,
    aggregation: SNorm,
    integration: Integration,
    resolution: usize,
) -> Engine {
    let mut e = Engine::new("random");
    e.inputs
        .push(InputVariable::new("x", 0.0, 1.0).with_term(Term::new(
            "t",
            TermKind::Triangle {
                a: 0.0,
                b: 0.5,
                c: 1.0,
            },
        )));
    let mut y = OutputVariable::new("y", -2.0, 3.0)
        .with_aggregation(Some(aggregation))
        .with_defuzzifier(Defuzzifier::Integral {
            rule: IntegralRule::Centroid,
            resolution,
            integration,
        });
    for (k, t) in terms.into_iter().enumerate() {
        y.terms.push(Term::new(format!("T{k}"), t));
    }
    e.outputs.push(y);
    let mut b = RuleBlock::new("", None, None, Some(implication));
    for (k, w) in weights.iter().enumerate() {
        let mut r = Rule::parse(
            &format!("if x is any then y is T{k}"),
            &e.inputs,
            &e.outputs,
        )
        .unwrap();
        r.weight = *w;
        b.rules.push(r);
    }
    e.rule_blocks.push(b);
    e
}

fn with_defuzzifier(mut e: Engine, d: Defuzzifier) -> Engine {
    e.outputs[0].defuzzifier = d;
    e
}

fn centroid(e: Engine) -> f64 {
    let mut s = e.build().unwrap();
    let mut y = [0.0];
    s.evaluate(&[0.3], &mut y).unwrap();
    y[0]
}

fn system_parts(
    term: impl Strategy<Value = TermKind>,
) -> impl Strategy<Value = (Vec<TermKind>, Vec<f64>)> {
    proptest::collection::vec(term, 1..5).prop_flat_map(|ts| {
        let n = ts.len();
        (Just(ts), proptest::collection::vec(0.05..1.0f64, n))
    })
}

/// Approximate area of the aggregated set (min implication, max aggregation), to skip cases
/// whose centroid is ill-conditioned.
fn area(e: &Engine) -> f64 {
    let y = &e.outputs[0];
    let n = 4000;
    let mut a = 0.0;
    for i in 0..n {
        let x = y.min + (i as f64 + 0.5) * (y.max - y.min) / n as f64;
        let mut m: f64 = 0.0;
        for (t, r) in y.terms.iter().zip(&e.rule_blocks[0].rules) {
            m = m.max(t.membership(x, Vars::EMPTY).min(r.weight));
        }
        a += m * (y.max - y.min) / n as f64;
    }
    a
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: RngSeed::Fixed(20_260_212), ..ProptestConfig::default() })]

    #[test]
    fn exact_centroid_equals_fine_sampling_piecewise_linear(
        (terms, weights) in system_parts(pl_term(-2.0, 3.0)),
        imp in prop_oneof![Just(TNorm::Minimum), Just(TNorm::AlgebraicProduct)],
        agg in prop_oneof![Just(SNorm::Maximum), Just(SNorm::AlgebraicSum), Just(SNorm::UnboundedSum), Just(SNorm::EinsteinSum)],
    ) {
        let e = engine(terms.clone(), weights.clone(), imp, agg, Integration::Exact, 1000);
        prop_assume!(area(&e) > 1e-3);
        let exact = centroid(e);
        let fine = centroid(engine(terms, weights, imp, agg, Integration::Midpoint, 200_000));
        // midpoint rule: O(h) near jumps (rectangles), h = 2.5e-5
        prop_assert!((exact - fine).abs() < 2e-4, "exact {exact} fine {fine}");
    }

    #[test]
    fn exact_centroid_equals_fine_sampling_curved(
        (terms, weights) in system_parts(curved_term(-2.0, 3.0)),
        imp in prop_oneof![Just(TNorm::Minimum), Just(TNorm::AlgebraicProduct)],
    ) {
        let e = engine(terms.clone(), weights.clone(), imp, SNorm::Maximum, Integration::Exact, 1000);
        prop_assume!(area(&e) > 1e-3);
        let exact = centroid(e);
        let fine = centroid(engine(terms, weights, imp, SNorm::Maximum, Integration::Midpoint, 200_000));
        // the midpoint rule's own error with h = 2.5e-5 reaches ~5e-8 on the sharpest spikes;
        // the adaptive quadrature is checked to 1e-12 on closed forms in tests/semantics.rs
        prop_assert!((exact - fine).abs() < 2e-7, "exact {exact} fine {fine}");
    }

    #[test]
    fn exact_bisector_equals_fine_sampling(
        (terms, weights) in system_parts(prop_oneof![pl_term(-2.0, 3.0), curved_term(-2.0, 3.0)]),
        imp in prop_oneof![Just(TNorm::Minimum), Just(TNorm::AlgebraicProduct)],
        agg in prop_oneof![Just(SNorm::Maximum), Just(SNorm::AlgebraicSum)],
    ) {
        let e = engine(terms, weights, imp, agg, Integration::Exact, 1000);
        prop_assume!(area(&e) > 1e-3);
        let exact = centroid(with_defuzzifier(
            e.clone(),
            Defuzzifier::Integral { rule: IntegralRule::Bisector, resolution: 1000, integration: Integration::Exact },
        ));
        let fine = centroid(with_defuzzifier(
            e,
            Defuzzifier::Integral { rule: IntegralRule::Bisector, resolution: 200_000, integration: Integration::Midpoint },
        ));
        prop_assert!((exact - fine).abs() < 1e-4, "exact {exact} fine {fine}");
        prop_assert!((-2.0..=3.0).contains(&exact));
    }

    #[test]
    fn mamdani_centroid_within_output_range(
        (terms, weights) in system_parts(pl_term(-2.0, 3.0)),
        imp in prop_oneof![Just(TNorm::Minimum), Just(TNorm::AlgebraicProduct), Just(TNorm::EinsteinProduct)],
        agg in prop_oneof![Just(SNorm::Maximum), Just(SNorm::AlgebraicSum), Just(SNorm::BoundedSum)],
    ) {
        let e = engine(terms, weights, imp, agg, Integration::Exact, 1000);
        let c = centroid(e);
        // NaN only when the aggregated set has no area
        prop_assert!(c.is_nan() || (-2.0 - 1e-12..=3.0 + 1e-12).contains(&c), "{c}");
    }

    #[test]
    fn paper_scheduler_is_antisymmetric(ev in -1.5..1.5f64, ew in -3.0..3.0f64) {
        let mut s = common::paper_system(Integration::Exact, 1000);
        let (mut y, mut z) = ([0.0; 3], [0.0; 3]);
        s.evaluate(&[ev, ew], &mut y).unwrap();
        s.evaluate(&[-ev, -ew], &mut z).unwrap();
        for (j, (lo, hi)) in [(0.0, 20.0), (0.0, 3.0), (0.0, 0.7)].into_iter().enumerate() {
            prop_assert!((z[j] - (lo + hi - y[j])).abs() < 1e-12 * hi, "{j}: {} {}", y[j], z[j]);
            prop_assert!(y[j] > lo && y[j] < hi);
        }
    }

    #[test]
    fn rule_text_round_trips(
        props in proptest::collection::vec((0usize..2, 0usize..3, proptest::collection::vec(0usize..5, 0..3)), 1..5),
        ops in proptest::collection::vec(any::<bool>(), 4),
        parens in any::<bool>(),
        weight in prop_oneof![Just(1.0), 0.0..1.0f64],
    ) {
        let e = common::paper_engine(Integration::Exact, 1000);
        let hedges = ["not", "very", "somewhat", "seldom", "extremely"];
        let names = ["e_v", "e_omega"];
        let mut text = String::from("if ");
        for (k, (v, t, hs)) in props.iter().enumerate() {
            if k > 0 {
                text.push_str(if ops[k - 1] { " and " } else { " or " });
            }
            if parens && k == 1 { text.push('('); }
            text.push_str(names[*v]);
            text.push_str(" is ");
            for h in hs { text.push_str(hedges[*h]); text.push(' '); }
            text.push_str(common::NAMES[*t]);
        }
        if parens && props.len() > 1 { text.push(')'); }
        text.push_str(" then k_p is very Z and k_i is N");
        if weight != 1.0 { text.push_str(&format!(" with {weight}")); }
        let r = Rule::parse(&text, &e.inputs, &e.outputs).unwrap();
        let again = Rule::parse(&r.to_text(&e.inputs, &e.outputs), &e.inputs, &e.outputs).unwrap();
        prop_assert_eq!(r, again);
    }
}
