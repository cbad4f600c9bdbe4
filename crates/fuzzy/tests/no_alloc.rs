//! Evaluation allocates nothing: a counting global allocator watches `evaluate`.

mod common;

mod counting;

use counting::allocations;
use fractrack_fuzzy::*;

fn assert_no_alloc(mut s: System, inputs: &[Vec<f64>]) {
    let mut out = vec![0.0; s.output_count()];
    // warm-up, then count
    let _ = s.evaluate(&inputs[0], &mut out);
    let n = allocations(|| {
        for x in inputs {
            let _ = s.evaluate(x, &mut out);
        }
        let _ = s.evaluate(&[f64::NAN; 8][..s.input_count()], &mut out);
    });
    assert_eq!(n, 0, "evaluate allocated");
}

fn grid2() -> Vec<Vec<f64>> {
    let mut v = vec![];
    for i in 0..21 {
        for j in 0..21 {
            v.push(vec![
                -1.5 + 3.0 * i as f64 / 20.0,
                -3.0 + 6.0 * j as f64 / 20.0,
            ]);
        }
    }
    v
}

#[test]
fn evaluation_is_allocation_free() {
    // the counter works: building allocates
    assert!(allocations(|| common::paper_system(Integration::Exact, 1000)) > 0);
    for integration in [
        Integration::Exact,
        Integration::Midpoint,
        Integration::Endpoints,
    ] {
        assert_no_alloc(common::paper_system(integration, 101), &grid2());
    }
    // curved terms, algebraic sum, Highest activation, Function terms, bisector
    let mut e = common::paper_engine(Integration::Exact, 1000);
    for v in &mut e.outputs {
        let (lo, hi) = (v.min, v.max);
        for (k, t) in v.terms.iter_mut().enumerate() {
            let c = lo + (hi - lo) * k as f64 / 4.0;
            t.kind = TermKind::Gaussian {
                mean: c,
                sd: (hi - lo) / 8.0,
            };
        }
    }
    e.outputs[1].aggregation = Some(SNorm::AlgebraicSum);
    e.outputs[2].defuzzifier = Defuzzifier::Integral {
        rule: IntegralRule::Bisector,
        resolution: 200,
        integration: Integration::Midpoint,
    };
    e.rule_blocks[0].activation = Activation::Highest { count: 3 };
    assert_no_alloc(e.build().unwrap(), &grid2());
    let mut e = Engine::new("f");
    e.inputs.push(InputVariable::new("u", 0.0, 10.0));
    e.outputs.push(
        OutputVariable::new("a", -10.0, 10.0)
            .with_aggregation(None)
            .with_defuzzifier(Defuzzifier::WeightedAverage(WeightedKind::Automatic))
            .with_term(Term::new(
                "f",
                TermKind::Function {
                    formula: Formula::parse("sin(u)/u + x^2").unwrap(),
                },
            )),
    );
    e.rule_blocks.push(RuleBlock::new("", None, None, None));
    e.add_rule(0, "if u is any then a is f").unwrap();
    assert_no_alloc(
        e.build().unwrap(),
        &(0..50).map(|i| vec![i as f64 / 5.0]).collect::<Vec<_>>(),
    );
}
