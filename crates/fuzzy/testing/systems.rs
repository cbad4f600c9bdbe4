//! Systems the unit tests share.

use alloc::format;

use crate::model::defuzzifier::{Defuzzifier, IntegralRule, Integration};
use crate::model::engine::Engine;
use crate::model::rule_block::RuleBlock;
use crate::model::variable::{InputVariable, OutputVariable};
use crate::term::{Term, TermKind};

/// The paper's gain scheduler (Table I, as `fis/fuzzy-fopidf.fll`): five terms per
/// variable evenly spaced over the range, shoulders on the inputs' outer terms.
pub(crate) fn paper_engine(outputs: [(f64, f64); 3]) -> Engine {
    const NAMES: [&str; 5] = ["NG", "N", "Z", "P", "PG"];
    let five = |min: f64, max: f64, shoulders: bool| {
        let h = (max - min) / 4.0;
        (0..5).map(move |k| {
            let p = min + k as f64 * h;
            let (inf, name) = (f64::INFINITY, NAMES[k]);
            Term::new(
                name,
                match (shoulders, k) {
                    (true, 0) => TermKind::Trapezoid {
                        a: -inf,
                        b: -inf,
                        c: p,
                        d: p + h,
                    },
                    (true, 4) => TermKind::Trapezoid {
                        a: p - h,
                        b: p,
                        c: inf,
                        d: inf,
                    },
                    _ => TermKind::Triangle {
                        a: p - h,
                        b: p,
                        c: p + h,
                    },
                },
            )
        })
    };
    let mut e = Engine::new("fuzzy_fopidf");
    for (name, min, max) in [("e_v", -1.0, 1.0), ("e_omega", -2.0, 2.0)] {
        let mut v = InputVariable::new(name, min, max);
        v.terms.extend(five(min, max, true));
        e.inputs.push(v);
    }
    for (name, (min, max)) in ["k_p", "k_i", "k_d"].into_iter().zip(outputs) {
        let mut v = OutputVariable::new(name, min, max).with_defuzzifier(Defuzzifier::integral(
            IntegralRule::Centroid,
            1000,
            Integration::Exact,
        ));
        v.terms.extend(five(min, max, false));
        e.outputs.push(v);
    }
    e.rule_blocks.push(RuleBlock::mamdani("table1"));
    for (a, ta) in NAMES.iter().enumerate() {
        for (b, tb) in NAMES.iter().enumerate() {
            // Table I: K_P and K_I grow with e_v + e_omega, K_D falls
            let p = (a + b).saturating_sub(2).min(4);
            let (tp, td) = (NAMES[p], NAMES[4 - p]);
            let rule = format!(
                "if e_v is {ta} and e_omega is {tb} then k_p is {tp} and k_i is {tp} \
                 and k_d is {td}"
            );
            e.add_rule(0, &rule).expect("rule parses");
        }
    }
    e
}
