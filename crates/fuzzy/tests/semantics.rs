//! Evaluation semantics (fuzzylite's): fallbacks, locks, activation methods, weighted
//! defuzzifiers, Tsukamoto, chained rules, hedges, functions, and validation errors.

use fractrack_fuzzy::*;

fn ramp(name: &str, start: f64, end: f64) -> Term {
    Term::new(name, TermKind::Ramp { start, end })
}

fn constant(name: &str, value: f64) -> Term {
    Term::new(name, TermKind::Constant { value })
}

/// x ∈ [0, 1] with `low` (1 at 0) and `high` (1 at 1); TS output y with constants.
fn ts_engine(activation: Activation) -> Engine {
    let mut e = Engine::new("ts");
    e.inputs.push(
        InputVariable::new("x", 0.0, 1.0)
            .with_term(ramp("low", 1.0, 0.0))
            .with_term(ramp("high", 0.0, 1.0)),
    );
    e.outputs.push(
        OutputVariable::new("y", 0.0, 10.0)
            .with_aggregation(None)
            .with_defuzzifier(Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno))
            .with_term(constant("a", 1.0))
            .with_term(constant("b", 5.0))
            .with_term(constant("c", 9.0)),
    );
    let mut b = RuleBlock::new("", Some(TNorm::Minimum), Some(SNorm::Maximum), None);
    b.activation = activation;
    e.rule_blocks.push(b);
    for r in [
        "if x is low then y is a",
        "if x is high then y is c",
        "if x is any then y is b with 0.5",
    ] {
        e.add_rule(0, r).unwrap();
    }
    e
}

fn eval1(e: Engine, x: f64) -> (f64, OutputStatus) {
    let mut s = e.build().unwrap();
    let mut y = [0.0];
    let st = s.evaluate(&[x], &mut y).unwrap().status()[0];
    (y[0], st)
}

#[test]
fn weighted_average_and_sum() {
    // x = 0.25: low 0.75, high 0.25, any 0.5
    let (y, st) = eval1(ts_engine(Activation::General), 0.25);
    assert_eq!(st, OutputStatus::Defuzzified);
    let want = (0.75 * 1.0 + 0.25 * 9.0 + 0.5 * 5.0) / 1.5;
    assert!((y - want).abs() < 1e-12, "{y} {want}");
    let mut e = ts_engine(Activation::General);
    e.outputs[0].defuzzifier = Defuzzifier::WeightedSum(WeightedKind::Automatic);
    let (y, _) = eval1(e, 0.25);
    assert!((y - (0.75 + 2.25 + 2.5)).abs() < 1e-12);
}

#[test]
fn activation_methods_select_rules() {
    let x = 0.25; // degrees: a 0.75, c 0.25, b 0.5
    let avg = |pairs: &[(f64, f64)]| {
        pairs.iter().map(|(w, z)| w * z).sum::<f64>() / pairs.iter().map(|p| p.0).sum::<f64>()
    };
    let cases = [
        (
            Activation::First {
                count: 2,
                threshold: 0.0,
            },
            avg(&[(0.75, 1.0), (0.25, 9.0)]),
        ),
        (
            Activation::First {
                count: 2,
                threshold: 0.3,
            },
            avg(&[(0.75, 1.0), (0.5, 5.0)]),
        ),
        (
            Activation::Last {
                count: 1,
                threshold: 0.0,
            },
            5.0,
        ),
        (
            Activation::Highest { count: 2 },
            avg(&[(0.75, 1.0), (0.5, 5.0)]),
        ),
        (Activation::Lowest { count: 1 }, 9.0),
        (
            Activation::Threshold {
                comparison: Comparison::GreaterThanOrEqualTo,
                value: 0.5,
            },
            avg(&[(0.75, 1.0), (0.5, 5.0)]),
        ),
        (
            Activation::Proportional,
            avg(&[(0.75, 1.0), (0.25, 9.0), (0.5, 5.0)]),
        ),
    ];
    for (act, want) in cases {
        let (y, _) = eval1(ts_engine(act), x);
        assert!((y - want).abs() < 1e-12, "{act:?}: {y} vs {want}");
    }
}

#[test]
fn no_rule_fired_gives_default_or_previous() {
    let mut e = ts_engine(Activation::General);
    e.rule_blocks[0].rules.pop(); // drop the `any` rule
    e.inputs[0].terms[1] = ramp("high", 0.5, 1.0);
    e.inputs[0].terms[0] = ramp("low", 0.3, 0.0);
    e.outputs[0].default_value = 7.0;
    let mut s = e.clone().build().unwrap();
    let mut y = [0.0];
    let ev = s.evaluate(&[0.4], &mut y).unwrap();
    assert!(ev.fell_back(0) && !ev.all_fired());
    assert_eq!(ev.status()[0], OutputStatus::Default);
    assert_eq!(y[0], 7.0);
    // lock-previous keeps the last finite value
    e.outputs[0].lock_previous = true;
    let mut s = e.build().unwrap();
    s.evaluate(&[0.9], &mut y).unwrap();
    assert_eq!(y[0], 9.0);
    let ev = s.evaluate(&[0.4], &mut y).unwrap();
    assert_eq!(ev.status()[0], OutputStatus::Previous);
    assert_eq!(y[0], 9.0);
    s.reset();
    s.evaluate(&[0.4], &mut y).unwrap();
    assert_eq!(y[0], 7.0);
}

#[test]
fn undeclared_default_is_nan_and_reported() {
    let mut e = ts_engine(Activation::General);
    e.rule_blocks[0].rules.truncate(1);
    let (y, st) = eval1(e, 1.0);
    assert!(y.is_nan());
    assert_eq!(st, OutputStatus::Default);
}

#[test]
fn lock_range_clamps_inputs_and_outputs() {
    let mut e = ts_engine(Activation::General);
    let (y_out, _) = eval1(e.clone(), 2.0); // high = 1 beyond the range, low = 0
    assert!((y_out - (9.0 + 2.5) / 1.5).abs() < 1e-12);
    e.outputs[0].terms[2] = constant("c", 30.0);
    e.outputs[0].lock_range = true;
    let (y, _) = eval1(e.clone(), 1.0);
    assert_eq!(y, 10.0);
    e.inputs[0].terms[1] = ramp("high", 0.0, 2.0);
    let (y_free, _) = eval1(e.clone(), 2.0);
    e.inputs[0].lock_range = true;
    let (y_locked, _) = eval1(e, 2.0);
    assert_eq!(y_free, 10.0);
    // clamped to x = 1: high = 0.5, low = 0, any 0.5 → (15 + 2.5) / 1 = 17.5 → locked 10
    assert_eq!(y_locked, 10.0);
}

#[test]
fn tsukamoto_inverts_ramps() {
    let mut e = Engine::new("tsukamoto");
    e.inputs.push(
        InputVariable::new("x", 0.0, 1.0)
            .with_term(ramp("low", 1.0, 0.0))
            .with_term(ramp("high", 0.0, 1.0)),
    );
    e.outputs.push(
        OutputVariable::new("z", 0.0, 1.0)
            .with_aggregation(None)
            .with_defuzzifier(Defuzzifier::WeightedAverage(WeightedKind::Automatic))
            .with_term(ramp("up", 0.2, 0.6))
            .with_term(ramp("down", 1.0, 0.5)),
    );
    e.rule_blocks.push(RuleBlock::new("", None, None, None));
    e.add_rule(0, "if x is high then z is up").unwrap();
    e.add_rule(0, "if x is low then z is down").unwrap();
    let (z, _) = eval1(e, 0.25);
    // up⁻¹(0.25) = 0.3, down⁻¹(0.75) = 0.625
    let want = (0.25 * 0.3 + 0.75 * 0.625) / 1.0;
    assert!((z - want).abs() < 1e-12, "{z}");
}

fn chained() -> Engine {
    let tri = |n: &str, a, b, c| Term::new(n, TermKind::Triangle { a, b, c });
    let mut e = Engine::new("chained");
    e.inputs
        .push(InputVariable::new("x", 0.0, 1.0).with_term(ramp("high", 0.0, 1.0)));
    e.outputs
        .push(OutputVariable::new("p", 0.0, 1.0).with_term(tri("hi", 0.5, 1.0, 1.5)));
    e.outputs
        .push(OutputVariable::new("q", 0.0, 1.0).with_term(tri("lo", -0.5, 0.0, 0.5)));
    e.rule_blocks.push(RuleBlock::mamdani(""));
    e.add_rule(0, "if x is high then p is hi").unwrap();
    e.add_rule(0, "if p is very hi then q is lo").unwrap();
    e
}

#[test]
fn chained_rules_read_accumulated_output_degrees() {
    let mut s = chained().build().unwrap();
    let mut y = [0.0; 2];
    s.evaluate(&[0.0], &mut y).unwrap();
    assert!(y[0].is_nan() && y[1].is_nan()); // nothing fired
    s.evaluate(&[0.5], &mut y).unwrap();
    // q's rule fires with 0.25 (very 0.5): clipped triangle 0..0.5 at 0.25, from 0 to 0.375
    let (a, m) = {
        // area and moment of min(tri(-0.5,0,0.5), 0.25) over [0, 0.5]
        let (mut a, mut m) = (0.0, 0.0);
        let n = 100_000;
        for i in 0..n {
            let x = (i as f64 + 0.5) * 0.5 / n as f64;
            let f = (1.0 - 2.0 * x).min(0.25);
            a += f;
            m += f * x;
        }
        (a, m)
    };
    assert!((y[1] - m / a).abs() < 1e-9, "{}", y[1]);
}

#[test]
fn consequent_hedges_apply_cumulatively_like_fuzzylite() {
    let mut e = ts_engine(Activation::General);
    e.outputs.push(
        OutputVariable::new("y2", 0.0, 10.0)
            .with_aggregation(None)
            .with_defuzzifier(Defuzzifier::WeightedSum(WeightedKind::TakagiSugeno))
            .with_term(constant("one", 1.0)),
    );
    e.outputs[0].defuzzifier = Defuzzifier::WeightedSum(WeightedKind::TakagiSugeno);
    e.rule_blocks[0].rules.clear();
    e.add_rule(0, "if x is high then y is very a and y2 is one")
        .unwrap();
    let mut s = e.build().unwrap();
    let mut y = [0.0; 2];
    s.evaluate(&[0.5], &mut y).unwrap();
    assert!((y[0] - 0.25).abs() < 1e-15);
    assert!(
        (y[1] - 0.25).abs() < 1e-15,
        "y2 receives very(0.5), as fuzzylite: {}",
        y[1]
    );
}

#[test]
fn function_terms_read_inputs_and_earlier_outputs() {
    let mut e = Engine::new("f");
    e.inputs.push(InputVariable::new("u", 0.0, 10.0));
    e.outputs.push(
        OutputVariable::new("a", -10.0, 10.0)
            .with_aggregation(None)
            .with_defuzzifier(Defuzzifier::WeightedAverage(WeightedKind::Automatic))
            .with_term(Term::new(
                "f",
                TermKind::Function {
                    formula: Formula::parse("sin(u)/u").unwrap(),
                },
            )),
    );
    e.outputs.push(
        OutputVariable::new("b", -10.0, 10.0)
            .with_aggregation(None)
            .with_defuzzifier(Defuzzifier::WeightedAverage(WeightedKind::Automatic))
            .with_term(Term::new(
                "g",
                TermKind::Function {
                    formula: Formula::parse("fabs(a - 1) + x").unwrap(),
                },
            )),
    );
    e.rule_blocks.push(RuleBlock::new("", None, None, None));
    e.add_rule(0, "if u is any then a is f and b is g").unwrap();
    let mut s = e.build().unwrap();
    let mut y = [0.0; 2];
    s.evaluate(&[2.0], &mut y).unwrap();
    let a = 2.0f64.sin() / 2.0;
    assert!((y[0] - a).abs() < 1e-15);
    assert!((y[1] - ((a - 1.0).abs() + 1.0)).abs() < 1e-15);
}

#[test]
fn linear_terms_combine_inputs() {
    let mut e = Engine::new("lin");
    e.inputs.push(InputVariable::new("u", 0.0, 10.0));
    e.inputs.push(InputVariable::new("v", 0.0, 10.0));
    e.outputs.push(
        OutputVariable::new("y", -100.0, 100.0)
            .with_aggregation(None)
            .with_defuzzifier(Defuzzifier::WeightedAverage(WeightedKind::TakagiSugeno))
            .with_term(Term::new(
                "l",
                TermKind::Linear {
                    coefficients: vec![2.0, -3.0, 1.0],
                },
            )),
    );
    e.rule_blocks.push(RuleBlock::new("", None, None, None));
    e.add_rule(0, "if u is any then y is l").unwrap();
    let mut s = e.clone().build().unwrap();
    let mut y = [0.0];
    s.evaluate(&[4.0, 1.0], &mut y).unwrap();
    assert_eq!(y[0], 2.0 * 4.0 - 3.0 + 1.0);
    e.outputs[0].terms[0].kind = TermKind::Linear {
        coefficients: vec![1.0],
    };
    assert!(matches!(
        e.build(),
        Err(FuzzyError::LinearCoefficients {
            inputs: 2,
            found: 1,
            ..
        })
    ));
}

#[test]
fn validation_errors_name_the_culprit() {
    let e = ts_engine(Activation::General);
    let err = Rule::parse("if x is medium then y is a", &e.inputs, &e.outputs).unwrap_err();
    assert_eq!(
        err,
        FuzzyError::UnknownTerm {
            rule: "if x is medium then y is a".into(),
            variable: "x".into(),
            term: "medium".into()
        }
    );
    assert!(matches!(
        Rule::parse("if z is low then y is a", &e.inputs, &e.outputs),
        Err(FuzzyError::UnknownVariable { ref variable, .. }) if variable == "z"
    ));
    assert!(matches!(
        Rule::parse("if x is low y is a", &e.inputs, &e.outputs),
        Err(FuzzyError::RuleSyntax { .. })
    ));
    let mut bad = e.clone();
    bad.rule_blocks[0].conjunction = None;
    bad.add_rule(0, "if x is low and x is high then y is a")
        .unwrap();
    assert!(matches!(
        bad.build(),
        Err(FuzzyError::MissingOperator {
            operator: "conjunction",
            ..
        })
    ));
    let mut bad = e.clone();
    bad.inputs[0].min = 2.0;
    assert!(
        matches!(bad.build(), Err(FuzzyError::InvalidRange { ref variable, .. }) if variable == "x")
    );
    let mut bad = e.clone();
    bad.inputs[0].terms[0].kind = TermKind::Triangle {
        a: 0.0,
        b: f64::NAN,
        c: 1.0,
    };
    let err = bad.build().unwrap_err();
    assert!(
        matches!(err, FuzzyError::InvalidParameter { ref variable, ref term, parameter: "b", .. } if variable == "x" && term == "low"),
        "{err}"
    );
    let mut bad = e.clone();
    bad.outputs[0].defuzzifier = Defuzzifier::centroid(100);
    assert!(matches!(
        bad.build(),
        Err(FuzzyError::MissingOperator {
            operator: "implication",
            ..
        })
    ));
    let mut bad = e;
    bad.rule_blocks[0].rules[0].weight = -1.0;
    assert!(matches!(bad.build(), Err(FuzzyError::InvalidWeight { .. })));
}

#[test]
fn disabled_blocks_inputs_and_outputs() {
    let mut e = ts_engine(Activation::General);
    e.inputs[0].enabled = false; // propositions about x are 0: only `any` fires
    let (y, _) = eval1(e.clone(), 0.25);
    assert_eq!(y, 5.0);
    e.rule_blocks[0].enabled = false;
    let (y, st) = eval1(e.clone(), 0.25);
    assert!(y.is_nan() && st == OutputStatus::Default);
    e.outputs[0].enabled = false;
    let (_, st) = eval1(e, 0.25);
    assert_eq!(st, OutputStatus::Disabled);
}

#[test]
fn sampled_maximum_defuzzifiers_and_bisector() {
    let tri = |n: &str, a, b, c| Term::new(n, TermKind::Triangle { a, b, c });
    let mut e = Engine::new("m");
    e.inputs.push(InputVariable::new("x", 0.0, 1.0));
    e.outputs.push(
        OutputVariable::new("y", 0.0, 10.0)
            .with_term(tri("a", 0.0, 2.0, 4.0))
            .with_term(Term::new(
                "b",
                TermKind::Trapezoid {
                    a: 5.0,
                    b: 6.0,
                    c: 8.0,
                    d: 9.0,
                },
            )),
    );
    e.rule_blocks.push(RuleBlock::mamdani(""));
    e.add_rule(0, "if x is any then y is a with 0.5").unwrap();
    e.add_rule(0, "if x is any then y is b with 0.8").unwrap();
    let run = |d: Defuzzifier| {
        let mut e = e.clone();
        e.outputs[0].defuzzifier = d;
        eval1(e, 0.5).0
    };
    let i = Integration::Midpoint;
    // plateau of b at 0.8: [5.8, 8.2]
    let som = run(Defuzzifier::Integral {
        rule: IntegralRule::SmallestOfMaximum,
        resolution: 10_000,
        integration: i,
    });
    let lom = run(Defuzzifier::Integral {
        rule: IntegralRule::LargestOfMaximum,
        resolution: 10_000,
        integration: i,
    });
    let mom = run(Defuzzifier::Integral {
        rule: IntegralRule::MeanOfMaximum,
        resolution: 10_000,
        integration: i,
    });
    assert!(
        (som - 5.8).abs() < 2e-3 && (lom - 8.2).abs() < 2e-3 && (mom - 7.0).abs() < 2e-3,
        "{som} {lom} {mom}"
    );
    let bis = run(Defuzzifier::Integral {
        rule: IntegralRule::Bisector,
        resolution: 100_000,
        integration: i,
    });
    // the half-area abscissa by fine sampling
    let (mut total, mut xs) = (0.0, vec![]);
    let n = 1_000_000;
    for k in 0..n {
        let x = (k as f64 + 0.5) * 10.0 / n as f64;
        let fa = (1.0 - (x - 2.0).abs() / 2.0).clamp(0.0, 0.5);
        let fb = if !(5.0..=9.0).contains(&x) {
            0.0
        } else if x < 6.0 {
            x - 5.0
        } else if x <= 8.0 {
            1.0
        } else {
            9.0 - x
        };
        let f = fa.max(fb.min(0.8));
        total += f;
        xs.push((x, total));
    }
    let half = xs.iter().find(|p| p.1 >= total / 2.0).unwrap().0;
    assert!((bis - half).abs() < 1e-3, "{bis} {half}");
}

/// Centroid of one activated term over [min, max] with the exact (adaptive) integration.
fn single_term_centroid(kind: TermKind, degree: f64, min: f64, max: f64) -> f64 {
    let mut e = Engine::new("one");
    e.inputs.push(InputVariable::new("x", 0.0, 1.0));
    e.outputs
        .push(OutputVariable::new("y", min, max).with_term(Term::new("t", kind)));
    e.rule_blocks.push(RuleBlock::mamdani(""));
    e.add_rule(0, &format!("if x is any then y is t with {degree}"))
        .unwrap();
    eval1(e, 0.5).0
}

#[test]
fn curved_exact_centroids_match_closed_forms_to_1e12() {
    // half Gaussian: ∫x·e^(−x²/2) / ∫e^(−x²/2) over [0, ∞) = √(2/π) (tail beyond 12: e^−72)
    let c = single_term_centroid(TermKind::Gaussian { mean: 0.0, sd: 1.0 }, 1.0, 0.0, 12.0);
    assert!(
        (c - (2.0 / std::f64::consts::PI).sqrt()).abs() < 1e-12,
        "{c}"
    );
    // spike e^(−10x) on [0, 8]: centroid 1/10 − 8e^(−80)/(1 − e^(−80)) ≈ 0.1
    let c = single_term_centroid(
        TermKind::Spike {
            center: 0.0,
            width: 1.0,
        },
        1.0,
        0.0,
        8.0,
    );
    assert!((c - 0.1).abs() < 1e-12, "{c}");
    // spike clipped at w = 1/2: μ = 1/2 on [0, ln2/10], then e^(−10x)
    let x0 = std::f64::consts::LN_2 / 10.0;
    let (a1, m1) = (0.5 * x0, 0.25 * x0 * x0);
    let (a2, m2) = (0.05, 0.5 * (x0 + 0.1) / 10.0); // ∫_{x0}^∞ e^(−10x) = e^(−10 x0)/10, moment (x0 + 1/10)·that
    let want = (m1 + m2) / (a1 + a2);
    let c = single_term_centroid(
        TermKind::Spike {
            center: 0.0,
            width: 1.0,
        },
        0.5,
        0.0,
        8.0,
    );
    assert!((c - want).abs() < 1e-12, "{c} vs {want}");
    // a symmetric bell clipped at 0.3 on a symmetric range: the centre
    let c = single_term_centroid(
        TermKind::Bell {
            center: 1.0,
            width: 0.5,
            slope: 2.5,
        },
        0.3,
        -1.0,
        3.0,
    );
    assert!((c - 1.0).abs() < 1e-12, "{c}");
}

#[test]
fn systems_are_send_and_sync() {
    fn check<T: Send + Sync + Clone>() {}
    check::<System>();
    check::<Engine>();
}

#[test]
fn firing_threshold_zero_fires_tiny_degrees_fuzzylite_does_not() {
    let mut e = ts_engine(Activation::General);
    e.rule_blocks[0].rules.truncate(2);
    // x = 1 − 5e-7: low = 5e-7, high ≈ 1; keep only the `low` rule
    e.rule_blocks[0].rules.remove(1);
    let (y, st) = eval1(e.clone(), 1.0 - 5e-7);
    assert_eq!((y, st), (1.0, OutputStatus::Defuzzified));
    e.firing_threshold = FUZZYLITE_EPSILON;
    let (y, st) = eval1(e, 1.0 - 5e-7);
    assert!(y.is_nan() && st == OutputStatus::Default);
}

#[test]
fn resolutions_beyond_the_maximum_are_refused_at_build() {
    let e = |resolution, integration| {
        let mut e = Engine::new("r");
        e.inputs
            .push(InputVariable::new("x", 0.0, 1.0).with_term(ramp("high", 0.0, 1.0)));
        e.outputs.push(
            OutputVariable::new("y", 0.0, 1.0)
                .with_defuzzifier(Defuzzifier::Integral {
                    rule: IntegralRule::Centroid,
                    resolution,
                    integration,
                })
                .with_term(ramp("up", 0.0, 1.0)),
        );
        e.rule_blocks.push(RuleBlock::mamdani(""));
        e.add_rule(0, "if x is high then y is up").unwrap();
        e
    };
    for integration in [
        Integration::Exact,
        Integration::Midpoint,
        Integration::Endpoints,
    ] {
        for r in [MAX_RESOLUTION + 1, 1_000_000_000_000, usize::MAX] {
            let err = e(r, integration).build().unwrap_err();
            assert_eq!(
                err,
                FuzzyError::InvalidResolution {
                    variable: "y".into(),
                    resolution: r,
                    min: if integration == Integration::Endpoints {
                        2
                    } else {
                        1
                    },
                    max: MAX_RESOLUTION,
                }
            );
            assert!(err.to_string().contains(&r.to_string()), "{err}");
        }
        assert!(e(MAX_RESOLUTION, integration).build().is_ok());
    }
    let err = e(1, Integration::Endpoints).build().unwrap_err();
    assert!(
        matches!(
            err,
            FuzzyError::InvalidResolution {
                resolution: 1,
                min: 2,
                ..
            }
        ),
        "{err}"
    );
}
