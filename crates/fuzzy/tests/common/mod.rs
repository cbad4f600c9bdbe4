//! The paper's gain scheduler (docs/control.md §2.2, Table I) built through the API.
#![allow(dead_code)]

use fractrack_fuzzy::*;

/// Term names, negative big to positive big.
pub const NAMES: [&str; 5] = ["NG", "N", "Z", "P", "PG"];

/// Table I: row = term of e_v, column = term of e_omega, cell = (K_P, K_I, K_D) term indices.
pub const TABLE: [[(usize, usize, usize); 5]; 5] = [
    [(0, 0, 4), (0, 0, 4), (0, 0, 4), (1, 1, 3), (2, 2, 2)],
    [(0, 0, 4), (0, 0, 4), (1, 1, 3), (2, 2, 2), (3, 3, 1)],
    [(0, 0, 4), (1, 1, 3), (2, 2, 2), (3, 3, 1), (4, 4, 0)],
    [(1, 1, 3), (2, 2, 2), (3, 3, 1), (4, 4, 0), (4, 4, 0)],
    [(2, 2, 2), (3, 3, 1), (4, 4, 0), (4, 4, 0), (4, 4, 0)],
];

/// Five evenly spaced triangles over [min, max]; with `shoulders` the outer two are
/// trapezoids that stay at 1 beyond the range (inputs), otherwise triangles centred on the
/// range ends (outputs).
pub fn five_terms(min: f64, max: f64, shoulders: bool) -> Vec<Term> {
    let h = (max - min) / 4.0;
    (0..5)
        .map(|k| {
            let p = min + k as f64 * h;
            let kind = match (shoulders, k) {
                (true, 0) => TermKind::Trapezoid {
                    a: f64::NEG_INFINITY,
                    b: f64::NEG_INFINITY,
                    c: p,
                    d: p + h,
                },
                (true, 4) => TermKind::Trapezoid {
                    a: p - h,
                    b: p,
                    c: f64::INFINITY,
                    d: f64::INFINITY,
                },
                _ => TermKind::Triangle {
                    a: p - h,
                    b: p,
                    c: p + h,
                },
            };
            Term::new(NAMES[k], kind)
        })
        .collect()
}

/// The scheduler with the spec's default ranges and the given centroid integration.
pub fn paper_engine(integration: Integration, resolution: usize) -> Engine {
    let mut e = Engine::new("fuzzy_fopidf");
    for (name, min, max) in [("e_v", -1.0, 1.0), ("e_omega", -2.0, 2.0)] {
        let mut v = InputVariable::new(name, min, max);
        v.terms = five_terms(min, max, true);
        e.inputs.push(v);
    }
    for (name, min, max) in [("k_p", 0.0, 20.0), ("k_i", 0.0, 3.0), ("k_d", 0.0, 0.7)] {
        let mut v = OutputVariable::new(name, min, max).with_defuzzifier(Defuzzifier::Integral {
            rule: IntegralRule::Centroid,
            resolution,
            integration,
        });
        v.terms = five_terms(min, max, false);
        e.outputs.push(v);
    }
    let mut block = RuleBlock::mamdani("table1");
    for (a, row) in TABLE.iter().enumerate() {
        for (b, &(p, i, d)) in row.iter().enumerate() {
            block.rules.push(Rule::new(
                Expression::And(
                    Box::new(Expression::Proposition(Proposition {
                        variable: VariableRef::Input(0),
                        hedges: vec![],
                        term: Some(a),
                    })),
                    Box::new(Expression::Proposition(Proposition {
                        variable: VariableRef::Input(1),
                        hedges: vec![],
                        term: Some(b),
                    })),
                ),
                vec![
                    Conclusion {
                        output: 0,
                        hedges: vec![],
                        term: p,
                    },
                    Conclusion {
                        output: 1,
                        hedges: vec![],
                        term: i,
                    },
                    Conclusion {
                        output: 2,
                        hedges: vec![],
                        term: d,
                    },
                ],
            ));
        }
    }
    e.rule_blocks.push(block);
    e
}

pub fn paper_system(integration: Integration, resolution: usize) -> System {
    paper_engine(integration, resolution)
        .build()
        .expect("paper system builds")
}
