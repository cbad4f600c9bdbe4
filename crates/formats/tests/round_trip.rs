//! Property: writing a system and reading it back gives the same system (FLL: equal engine;
//! FIS and FCL: equal variables, rules and behaviour), for random systems.

use fractrack_formats::{Format, parse, write};
use fractrack_fuzzy::{
    Conclusion, Defuzzifier, Engine, Expression, FuzzySystem, Hedge, InputVariable, IntegralRule,
    Integration, OutputVariable, Proposition, Rule, RuleBlock, SNorm, TNorm, Term, TermKind,
    VariableRef, WeightedKind,
};
use proptest::prelude::*;

/// A membership term over [0, 1] with random parameters (sorted where the kind needs it).
fn fuzzy_term() -> impl Strategy<Value = TermKind> {
    let p = || -0.5f64..1.5;
    prop_oneof![
        prop::array::uniform3(p()).prop_map(|mut v| {
            v.sort_by(f64::total_cmp);
            TermKind::Triangle {
                a: v[0],
                b: v[1],
                c: v[2],
            }
        }),
        prop::array::uniform4(p()).prop_map(|mut v| {
            v.sort_by(f64::total_cmp);
            TermKind::Trapezoid {
                a: v[0],
                b: v[1],
                c: v[2],
                d: v[3],
            }
        }),
        (p(), 0.01f64..1.0).prop_map(|(mean, sd)| TermKind::Gaussian { mean, sd }),
        (p(), 0.05f64..1.0, 0.5f64..4.0).prop_map(|(center, width, slope)| TermKind::Bell {
            center,
            width,
            slope
        }),
        (p(), -20.0f64..20.0)
            .prop_map(|(inflection, slope)| TermKind::Sigmoid { inflection, slope }),
        (p(), p()).prop_map(|(start, end)| TermKind::Ramp { start, end }),
        prop::array::uniform2(p()).prop_map(|mut v| {
            v.sort_by(f64::total_cmp);
            TermKind::SShape {
                start: v[0],
                end: v[1],
            }
        }),
        prop::collection::vec((p(), 0.0f64..1.0), 2..5).prop_map(|mut pts| {
            pts.sort_by(|a, b| a.0.total_cmp(&b.0));
            TermKind::Discrete { points: pts }
        }),
    ]
}

fn hedges() -> impl Strategy<Value = Vec<Hedge>> {
    prop_oneof![
        Just(vec![]),
        Just(vec![Hedge::Not]),
        Just(vec![Hedge::Very]),
        Just(vec![Hedge::Not, Hedge::Somewhat]),
        Just(vec![Hedge::Extremely]),
        Just(vec![Hedge::Seldom]),
        Just(vec![Hedge::Very, Hedge::Very]),
    ]
}

/// (connective is and, [(input, term, hedges)], [(output, term, negated)], weight)
type RuleSpec = (
    bool,
    Vec<(usize, usize, Vec<Hedge>)>,
    Vec<(usize, usize, bool)>,
    f64,
);

#[derive(Debug, Clone)]
struct Spec {
    inputs: Vec<Vec<(TermKind, f64)>>,
    outputs: Vec<Vec<(TermKind, f64)>>,
    rules: Vec<RuleSpec>,
    and: TNorm,
    or: SNorm,
    imp: TNorm,
    agg: SNorm,
    sugeno: bool,
}

fn spec() -> impl Strategy<Value = Spec> {
    let var = || prop::collection::vec((fuzzy_term(), prop_oneof![Just(1.0), 0.1f64..1.0]), 1..4);
    (
        prop::collection::vec(var(), 1..4),
        prop::collection::vec(var(), 1..3),
        prop::collection::vec(
            (
                any::<bool>(),
                prop::collection::vec((0usize..3, 0usize..3, hedges()), 1..4),
                prop::collection::vec((0usize..2, 0usize..3, any::<bool>()), 1..3),
                prop_oneof![Just(1.0), 0.0f64..1.0],
            ),
            1..6,
        ),
        prop::sample::select(TNorm::ALL.to_vec()),
        prop::sample::select(SNorm::ALL.to_vec()),
        prop::sample::select(TNorm::ALL.to_vec()),
        prop::sample::select(SNorm::ALL.to_vec()),
        any::<bool>(),
    )
        .prop_map(|(inputs, outputs, rules, and, or, imp, agg, sugeno)| Spec {
            inputs,
            outputs,
            rules,
            and,
            or,
            imp,
            agg,
            sugeno,
        })
}

fn build(s: &Spec) -> Engine {
    let mut e = Engine::new("random");
    for (i, terms) in s.inputs.iter().enumerate() {
        let mut v = InputVariable::new(format!("in{i}"), 0.0, 1.0);
        for (k, (kind, h)) in terms.iter().enumerate() {
            v.terms
                .push(Term::new(format!("t{k}"), kind.clone()).with_height(*h));
        }
        e.inputs.push(v);
    }
    for (j, terms) in s.outputs.iter().enumerate() {
        let mut v = OutputVariable::new(format!("out{j}"), 0.0, 1.0);
        for (k, (kind, h)) in terms.iter().enumerate() {
            if s.sugeno {
                let value = kind.parameters().first().copied().unwrap_or(0.5);
                v.terms
                    .push(Term::new(format!("t{k}"), TermKind::Constant { value }));
            } else {
                v.terms
                    .push(Term::new(format!("t{k}"), kind.clone()).with_height(*h));
            }
        }
        if s.sugeno {
            v.defuzzifier = Defuzzifier::WeightedAverage(WeightedKind::Automatic);
            v.aggregation = None;
        } else {
            v.defuzzifier = Defuzzifier::Integral {
                rule: IntegralRule::Centroid,
                resolution: 1000,
                integration: Integration::Exact,
            };
            v.aggregation = Some(s.agg);
        }
        e.outputs.push(v);
    }
    let mut b = RuleBlock::new(
        "rules",
        Some(s.and),
        Some(s.or),
        if s.sugeno { None } else { Some(s.imp) },
    );
    for (and, props, concl, w) in &s.rules {
        let mut seen = vec![false; e.inputs.len()];
        let mut parts = Vec::new();
        for (i, t, h) in props {
            let i = i % e.inputs.len();
            if std::mem::replace(&mut seen[i], true) {
                continue; // FIS names each input once a rule
            }
            let t = t % e.inputs[i].terms.len();
            parts.push(Expression::Proposition(Proposition {
                variable: VariableRef::Input(i),
                hedges: h.clone(),
                term: Some(t),
            }));
        }
        let mut it = parts.into_iter();
        let mut ante = it.next().unwrap();
        for p in it {
            ante = if *and {
                Expression::And(Box::new(ante), Box::new(p))
            } else {
                Expression::Or(Box::new(ante), Box::new(p))
            };
        }
        let mut seen = vec![false; e.outputs.len()];
        let mut cons = Vec::new();
        for (j, t, neg) in concl {
            let j = j % e.outputs.len();
            if std::mem::replace(&mut seen[j], true) {
                continue;
            }
            let t = t % e.outputs[j].terms.len();
            let hedges = if *neg && !s.sugeno {
                vec![Hedge::Not]
            } else {
                vec![]
            };
            cons.push(Conclusion {
                output: j,
                hedges,
                term: t,
            });
        }
        let mut r = Rule::new(ante, cons);
        r.weight = *w;
        b.rules.push(r);
    }
    e.rule_blocks.push(b);
    e
}

fn evaluate(e: &Engine) -> Vec<f64> {
    let mut s = e.clone().build().unwrap();
    let mut out = Vec::new();
    let mut y = vec![0.0; e.outputs.len()];
    for k in 0..5 {
        let x: Vec<f64> = (0..e.inputs.len())
            .map(|i| ((k * 3 + i * 2) % 7) as f64 / 6.0 * 1.2 - 0.1)
            .collect();
        s.evaluate(&x, &mut y).unwrap();
        out.extend_from_slice(&y);
    }
    out
}

fn same(a: &[f64], b: &[f64]) -> bool {
    a.iter().zip(b).all(|(p, q)| {
        p == q || (p.is_nan() && q.is_nan()) || (p - q).abs() <= 1e-9 * (1.0 + p.abs())
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 150, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn write_then_read_gives_the_same_system(s in spec()) {
        let e = build(&s);
        prop_assume!(e.validate().is_ok());
        let reference = evaluate(&e);
        for f in Format::ALL {
            let text = match write(&e, f) {
                Ok(t) => t,
                // the one refusal random systems can meet (see fis.rs)
                Err(err) if f == Format::Fis && err.to_string().contains("cumulatively") => continue,
                Err(err) => panic!("{f}: {err}"),
            };
            let back = parse(&text, f).unwrap_or_else(|err| panic!("{f}: {err}\n{text}"));
            prop_assert_eq!(format!("{:?}", back.inputs), format!("{:?}", e.inputs), "{}", f);
            for (a, b) in back.outputs.iter().zip(&e.outputs) {
                prop_assert_eq!(format!("{:?}", a.terms), format!("{:?}", b.terms));
                prop_assert_eq!(a.aggregation, b.aggregation);
                prop_assert_eq!(a.defuzzifier, b.defuzzifier);
            }
            // FIS lists the propositions by input index (AND and OR commute)
            if f != Format::Fis {
                prop_assert_eq!(&back.rule_blocks[0].rules, &e.rule_blocks[0].rules);
            }
            if f == Format::Fll {
                prop_assert_eq!(format!("{back:?}"), format!("{e:?}"));
            }
            prop_assert_eq!(write(&back, f).unwrap(), text.clone(), "{} not idempotent", f);
            prop_assert!(same(&evaluate(&back), &reference), "{} evaluates differently", f);
        }
    }
}
