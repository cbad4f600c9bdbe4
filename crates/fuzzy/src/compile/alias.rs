//! Outputs that are affine images of an earlier output: one centroid, mapped.
//!
//! Let `f(y) = α + β·y` (`β ≠ 0`; `β < 0` mirrors the range, `y ↦ lo + hi − y` up to
//! scale). If output `j`'s range is `f` of output `i`'s range, and every rule that concludes
//! `i is A` also concludes `j is B` with `μ_B(f(y)) = μ_A(y)` for all `y` (and the other way
//! round, conclusion for conclusion in the same order, no hedges that could make the two
//! degrees differ), then both outputs receive the same activation degrees on corresponding
//! terms in every evaluation, so their aggregated sets satisfy `μ_j(f(y)) = μ_i(y)`. With
//! the substitution `z = f(y)`, `dz = |β|·dy`,
//!
//! ```text
//! ∫z·μ_j(z)dz / ∫μ_j(z)dz = ∫f(y)·μ_i(y)|β|dy / ∫μ_i(y)|β|dy = f(∫y·μ_i / ∫μ_i),
//! ```
//!
//! so the centroid of `j` is `f` of the centroid of `i`: computed once and mapped, which is
//! mathematically the same number and numerically within a few ulps of the direct
//! computation (a test holds them to 1e-13 of the output's span). The paper's scheduler has
//! two such images (`K_I = 0.15·K_P`, `K_D = 0.7 − 0.035·K_P`), so two of its three
//! integrals are one multiply-add each.
//!
//! Detected at build time, only where it is certain: both outputs enabled with the exact
//! centroid and the same aggregation (maximum or sum), piecewise-linear terms of the kinds
//! whose image is a term of the same kind (triangle, trapezoid, rectangle, ramp, with equal
//! heights), term parameters equal to their image up to the rounding of a decimal file (16
//! ulps of the larger of the value and the span). Defaults, `lock_previous` and
//! `lock_range` stay the output's own: only the integral is shared, and only when the
//! source output was defuzzified in the same evaluation.

use alloc::vec::Vec;

use crate::model::defuzzifier::{Defuzzifier, IntegralRule, Integration};
use crate::model::engine::Engine;
use crate::model::variable::OutputVariable;
use crate::norm::SNorm;
use crate::term::{Term, TermKind};

/// Output `j`'s centroid is `offset + scale · (centroid of output source)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Alias {
    pub source: usize,
    pub offset: f64,
    pub scale: f64,
}

/// Per output, the earlier output whose centroid it is an affine image of, if any.
pub(crate) fn aliases(engine: &Engine) -> Vec<Option<Alias>> {
    let mut out: Vec<Option<Alias>> = Vec::with_capacity(engine.outputs.len());
    for j in 0..engine.outputs.len() {
        let found = (0..j)
            .filter(|&i| out.get(i).is_some_and(Option::is_none))
            .find_map(|i| alias(engine, i, j));
        out.push(found);
    }
    out
}

fn eligible(v: &OutputVariable) -> bool {
    v.enabled
        && matches!(
            v.defuzzifier,
            Defuzzifier::Integral {
                rule: IntegralRule::Centroid,
                integration: Integration::Exact,
                ..
            }
        )
        && matches!(
            v.aggregation,
            None | Some(SNorm::Maximum | SNorm::UnboundedSum)
        )
}

/// Whether output `j` is an affine image of output `i` (`i < j`), and the map.
fn alias(engine: &Engine, i: usize, j: usize) -> Option<Alias> {
    let (vi, vj) = (engine.outputs.get(i)?, engine.outputs.get(j)?);
    if !eligible(vi) || !eligible(vj) || vi.aggregation != vj.aggregation {
        return None;
    }
    let (si, sj) = (vi.max - vi.min, vj.max - vj.min);
    if !(si > 0.0 && sj > 0.0 && si.is_finite() && sj.is_finite()) {
        return None;
    }
    // the pairs (term of i, term of j) the rules conclude together, rule by rule
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    for r in engine.rule_blocks.iter().flat_map(|b| &b.rules) {
        let on = |k: usize| r.consequent.iter().filter(move |c| c.output == k);
        if on(i).count() != on(j).count() {
            return None;
        }
        if on(i).count() == 0 {
            continue;
        }
        // hedges apply cumulatively over a rule's conclusions: any of them could make the
        // degrees of the two differ
        if r.consequent.iter().any(|c| !c.hedges.is_empty()) {
            return None;
        }
        pairs.extend(on(i).zip(on(j)).map(|(a, b)| (a.term, b.term)));
    }
    if pairs.is_empty() {
        return None;
    }
    let beta = sj / si;
    [
        Alias {
            source: i,
            offset: vj.min - beta * vi.min,
            scale: beta,
        },
        Alias {
            source: i,
            offset: vj.max + beta * vi.min,
            scale: -beta,
        },
    ]
    .into_iter()
    .find(|al| {
        let f = |y: f64| al.offset + al.scale * y;
        let (lo, hi) = if al.scale > 0.0 {
            (f(vi.min), f(vi.max))
        } else {
            (f(vi.max), f(vi.min))
        };
        close(lo, vj.min, sj)
            && close(hi, vj.max, sj)
            && pairs.iter().all(|&(a, b)| {
                matches!(
                    (vi.terms.get(a), vj.terms.get(b)),
                    (Some(ta), Some(tb)) if image(ta, tb, al, sj)
                )
            })
    })
}

/// `x` and `y` equal up to the rounding of decimal parameters (16 ulps of the larger of
/// them and `span`), or the same infinity.
fn close(x: f64, y: f64, span: f64) -> bool {
    if x.is_infinite() || y.is_infinite() {
        return x == y;
    }
    (x - y).abs() <= 16.0 * f64::EPSILON * x.abs().max(y.abs()).max(span)
}

/// Whether term `b` is the image of term `a` under `al`: `μ_b(f(y)) = μ_a(y)`.
fn image(a: &Term, b: &Term, al: &Alias, span: f64) -> bool {
    if a.height != b.height {
        return false;
    }
    let f = |y: f64| al.offset + al.scale * y;
    let c = |x: f64, y: f64| close(f(x), y, span);
    let flip = al.scale < 0.0;
    match (&a.kind, &b.kind) {
        (TermKind::Triangle { a: p, b: q, c: r }, TermKind::Triangle { a: u, b: v, c: w }) => {
            let (p, r) = if flip { (r, p) } else { (p, r) };
            c(*p, *u) && c(*q, *v) && c(*r, *w)
        }
        (
            TermKind::Trapezoid {
                a: p,
                b: q,
                c: r,
                d: s,
            },
            TermKind::Trapezoid { a, b, c: cc, d },
        ) => {
            let (p, q, r, s) = if flip { (s, r, q, p) } else { (p, q, r, s) };
            c(*p, *a) && c(*q, *b) && c(*r, *cc) && c(*s, *d)
        }
        (TermKind::Rectangle { start: p, end: q }, TermKind::Rectangle { start: u, end: v }) => {
            let (p, q) = if flip { (q, p) } else { (p, q) };
            c(*p, *u) && c(*q, *v)
        }
        // a ramp's orientation is the order of its ends: mapped as they are
        (TermKind::Ramp { start: p, end: q }, TermKind::Ramp { start: u, end: v }) => {
            c(*p, *u) && c(*q, *v)
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use crate::model::defuzzifier::{Defuzzifier, IntegralRule, Integration};
    use crate::model::engine::Engine;
    use crate::model::rule_block::RuleBlock;
    use crate::model::variable::{InputVariable, OutputVariable};
    use crate::norm::{Hedge, SNorm};
    use crate::system::{FuzzySystem, System};
    use crate::term::{Term, TermKind};
    use alloc::format;
    use proptest::prelude::*;

    /// The output ranges of `fis/fuzzy-fopidf.fll`.
    const PAPER: [(f64, f64); 3] = [(0.0, 20.0), (0.0, 3.0), (0.0, 0.7)];

    const NAMES: [&str; 4] = ["t0", "t1", "t2", "t3"];

    /// A system of two inputs and three outputs: `y0` with the terms `kinds` over `[lo, hi]`,
    /// `y1 = α + β·y0` and `y2` its mirror over `[lo2, hi2]` (term `k` of `y2` the mirror
    /// image of term `k` of `y0`), and a 4×4 rule table concluding on all three with the
    /// same term index `table[r][c]`.
    fn system(
        kinds: &[TermKind],
        (lo, hi): (f64, f64),
        (alpha, beta): (f64, f64),
        (lo2, hi2): (f64, f64),
        table: &[[usize; 4]; 4],
        agg: SNorm,
    ) -> Engine {
        let map = |k: &TermKind, f: &dyn Fn(f64) -> f64, flip: bool| match *k {
            TermKind::Triangle { a, b, c } if flip => TermKind::Triangle {
                a: f(c),
                b: f(b),
                c: f(a),
            },
            TermKind::Triangle { a, b, c } => TermKind::Triangle {
                a: f(a),
                b: f(b),
                c: f(c),
            },
            TermKind::Trapezoid { a, b, c, d } if flip => TermKind::Trapezoid {
                a: f(d),
                b: f(c),
                c: f(b),
                d: f(a),
            },
            TermKind::Trapezoid { a, b, c, d } => TermKind::Trapezoid {
                a: f(a),
                b: f(b),
                c: f(c),
                d: f(d),
            },
            TermKind::Ramp { start, end } => TermKind::Ramp {
                start: f(start),
                end: f(end),
            },
            ref other => other.clone(),
        };
        let exact = Defuzzifier::integral(IntegralRule::Centroid, 100, Integration::Exact);
        let mut e = Engine::new("affine");
        for name in ["x", "z"] {
            let mut v = InputVariable::new(name, 0.0, 1.0);
            for (k, n) in NAMES.iter().enumerate() {
                let p = k as f64 / 3.0;
                let kind = TermKind::Triangle {
                    a: p - 1.0 / 3.0,
                    b: p,
                    c: p + 1.0 / 3.0,
                };
                v.terms.push(Term::new(*n, kind));
            }
            e.inputs.push(v);
        }
        let gamma = (hi2 - lo2) / (hi - lo);
        type Map<'a> = &'a dyn Fn(f64) -> f64;
        let outputs: [(f64, f64, Map<'_>, bool); 3] = [
            (lo, hi, &|y| y, false),
            (
                alpha + beta * lo,
                alpha + beta * hi,
                &|y| alpha + beta * y,
                false,
            ),
            (lo2, hi2, &|y| hi2 - gamma * (y - lo), true),
        ];
        for (j, (min, max, f, flip)) in outputs.into_iter().enumerate() {
            // defaults and lock_previous are each output's own
            let mut v = OutputVariable::new(format!("y{j}"), min, max)
                .with_defuzzifier(exact)
                .with_aggregation(Some(agg))
                .with_default(j as f64 - 1.0);
            v.lock_previous = j == 2;
            for (k, kind) in kinds.iter().enumerate() {
                v.terms.push(Term::new(NAMES[k], map(kind, f, flip)));
            }
            e.outputs.push(v);
        }
        e.rule_blocks.push(RuleBlock::mamdani("table"));
        for (r, row) in table.iter().enumerate() {
            for (c, &t) in row.iter().enumerate() {
                let t = NAMES[t % kinds.len()];
                let rule = format!(
                    "if x is {} and z is {} then y0 is {t} and y1 is {t} and y2 is {t}",
                    NAMES[r], NAMES[c]
                );
                e.add_rule(0, &rule).expect("rule parses");
            }
        }
        e
    }

    fn paper_like() -> Engine {
        let tri = |p: f64| TermKind::Triangle {
            a: p - 5.0,
            b: p,
            c: p + 5.0,
        };
        let kinds = [tri(0.0), tri(5.0), tri(10.0), tri(15.0)];
        let table = [[0, 0, 1, 2], [0, 1, 2, 3], [1, 2, 3, 3], [2, 3, 3, 3]];
        system(
            &kinds,
            (0.0, 20.0),
            (0.0, 0.15),
            (0.0, 0.7),
            &table,
            SNorm::Maximum,
        )
    }

    #[test]
    fn images_and_mirror_images_are_found() {
        let s = paper_like().build().unwrap();
        let a = s.aliases();
        assert_eq!(a[0], None);
        let (a1, a2) = (a[1].unwrap(), a[2].unwrap());
        assert_eq!((a1.source, a2.source), (0, 0));
        assert!(
            (a1.scale - 0.15).abs() < 1e-15 && a1.offset.abs() < 1e-15,
            "{a1:?}"
        );
        assert!((a2.scale + 0.035).abs() < 1e-15 && (a2.offset - 0.7).abs() < 1e-15);
    }

    #[test]
    fn the_paper_schedulers_gains_are_images_of_k_p() {
        let e = crate::testing::paper_engine(PAPER);
        let s = e.build().unwrap();
        assert!(s.aliases()[0].is_none());
        assert!(s.aliases()[1].is_some_and(|a| a.source == 0 && a.scale > 0.0));
        assert!(s.aliases()[2].is_some_and(|a| a.source == 0 && a.scale < 0.0));
    }

    #[test]
    fn what_is_not_an_image_is_computed_directly() {
        // a vertex off by 1e-9 of the span
        let mut e = paper_like();
        if let TermKind::Triangle { b, .. } = &mut e.outputs[1].terms[2].kind {
            *b += 20.0 * 0.15 * 1e-9;
        }
        let s = e.build().unwrap();
        assert!(s.aliases()[1].is_none() && s.aliases()[2].is_some());
        // another height, another aggregation, another defuzzifier, a hedge, a disabled
        // output, a rule that concludes on one but not the other
        let mut e = paper_like();
        e.outputs[1].terms[0].height = 0.5;
        assert!(e.build().unwrap().aliases()[1].is_none());
        let mut e = paper_like();
        e.outputs[2].aggregation = Some(SNorm::UnboundedSum);
        assert!(e.build().unwrap().aliases()[2].is_none());
        let mut e = paper_like();
        e.outputs[2].defuzzifier =
            Defuzzifier::integral(IntegralRule::Bisector, 100, Integration::Exact);
        assert!(e.build().unwrap().aliases()[2].is_none());
        let mut e = paper_like();
        e.rule_blocks[0].rules[5].consequent[0]
            .hedges
            .push(Hedge::Very);
        let s = e.build().unwrap();
        assert!(s.aliases()[1].is_none() && s.aliases()[2].is_none());
        let mut e = paper_like();
        e.outputs[0].enabled = false;
        let s = e.build().unwrap();
        assert!(s.aliases()[1].is_none() && s.aliases()[2].is_some_and(|a| a.source == 1));
        let mut e = paper_like();
        e.rule_blocks[0].rules[3].consequent.truncate(2);
        let s = e.build().unwrap();
        assert!(s.aliases()[1].is_some() && s.aliases()[2].is_none());
    }

    /// Largest difference, relative to the larger of the output's span and its ends,
    /// between the mapped and the directly computed outputs at `x` (where no rule fires,
    /// both fall back alike).
    fn deviation(mapped: &mut System, direct: &mut System, x: [f64; 2]) -> f64 {
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        let sa = mapped.evaluate(&x, &mut a).unwrap().status().to_vec();
        let sb = direct.evaluate(&x, &mut b).unwrap().status().to_vec();
        assert_eq!(sa, sb, "at {x:?}");
        let mut worst: f64 = 0.0;
        for (j, v) in direct.engine().outputs.iter().enumerate() {
            if a[j].is_nan() || b[j].is_nan() {
                assert!(a[j].is_nan() && b[j].is_nan(), "at {x:?}: {a:?} vs {b:?}");
                continue;
            }
            let scale = (v.max - v.min).max(v.min.abs()).max(v.max.abs());
            worst = worst.max((a[j] - b[j]).abs() / scale);
        }
        worst
    }

    /// The bound the mapped centroid is held to, relative to the output's scale.
    const BOUND: f64 = 1e-13;

    fn vertex() -> impl Strategy<Value = f64> {
        prop_oneof![(-4i32..=12).prop_map(|k| f64::from(k) / 8.0), -0.5f64..1.5]
    }

    fn kind() -> impl Strategy<Value = TermKind> {
        let sorted = |n: usize| {
            prop::collection::vec(vertex(), n).prop_map(|mut v| {
                v.sort_by(f64::total_cmp);
                v
            })
        };
        prop_oneof![
            3 => sorted(3).prop_map(|v| TermKind::Triangle { a: v[0], b: v[1], c: v[2] }),
            2 => sorted(4).prop_map(|v| TermKind::Trapezoid { a: v[0], b: v[1], c: v[2], d: v[3] }),
            1 => (vertex(), vertex()).prop_map(|(start, end)| TermKind::Ramp { start, end }),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn a_mapped_centroid_is_the_direct_one_to_1e_13(
            kinds in prop::collection::vec(kind(), 1..=4),
            table in proptest::array::uniform4(proptest::array::uniform4(0usize..4)),
            alpha in -50.0f64..50.0,
            beta in prop_oneof![0.001f64..1000.0, Just(0.15)],
            (lo2, len2) in (-10.0f64..10.0, 0.01f64..30.0),
            agg in prop_oneof![Just(SNorm::Maximum), Just(SNorm::UnboundedSum)],
            xs in prop::collection::vec((-0.6f64..1.6, -0.6f64..1.6), 20),
        ) {
            let e = system(&kinds, (-0.5, 1.5), (alpha, beta), (lo2, lo2 + len2), &table, agg);
            let mut mapped = e.clone().build().unwrap();
            prop_assert!(mapped.aliases()[1].is_some() && mapped.aliases()[2].is_some());
            let mut direct = System::unaliased(e);
            let mut worst: f64 = 0.0;
            for (x, z) in xs {
                worst = worst.max(deviation(&mut mapped, &mut direct, [x, z]));
            }
            prop_assert!(worst <= BOUND, "{}", worst);
        }
    }

    #[test]
    fn the_paper_schedulers_mapped_gains_on_a_dense_grid() {
        let e = crate::testing::paper_engine(PAPER);
        let mut mapped = e.clone().build().unwrap();
        let mut direct = System::unaliased(e);
        let mut worst: f64 = 0.0;
        for i in -120..=120 {
            for j in -120..=120 {
                let x = [f64::from(i) / 96.0, f64::from(j) / 48.0];
                worst = worst.max(deviation(&mut mapped, &mut direct, x));
            }
        }
        assert!(worst <= BOUND, "{worst}");
    }
}
