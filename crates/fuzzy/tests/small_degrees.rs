//! The exact centroid stays exact when the rules fire weakly.
//!
//! A clipped term is its level `w` on its flat top. Its sloped line, stored by its value at a
//! piece's end (up to 1) and its slope, carries a rounding of about `ε` there, which is
//! large against a small `w`: taking the line's value at the kink as the flat top moved the
//! centroid by `ε/w` of the span (10⁻¹² of the span at `w = 10⁻⁵`, 10⁻⁵ at `w = 10⁻¹²`).
//! These oracles are closed forms: the centroid of one clipped triangle (a trapezoid), and
//! the centre of symmetric sets (two opposed triangles, nested triangles), at degrees from
//! 0.5 down to 10⁻¹², over output ranges from millimetres to kilometres, through every path
//! of the integrator (one term, two opposed terms, two terms on the same side, more than
//! two, maximum and sum aggregation).

use fractrack_fuzzy::*;

/// Largest deviation allowed, relative to the larger of the output's span and its ends.
/// Measured: at most 4.4e-16 (the test prints it with `--nocapture`).
const BOUND: f64 = 1e-14;

const DEGREES: [f64; 6] = [0.5, 1e-3, 1.8218471865782963e-5, 1e-8, 1e-10, 1e-12];

/// `(scale, offset)` of the output axis: `y = offset + scale · u` for the shapes in `u`.
const AXES: [(f64, f64); 5] = [
    (1.0, 0.0),
    (1e-3, 0.0),
    (1e-3, 0.25),
    (1e3, -400.0),
    (0.15, 7.0),
];

fn exact() -> Defuzzifier {
    Defuzzifier::integral(IntegralRule::Centroid, 100, Integration::Exact)
}

/// An engine with one input `xk ∈ [0, 1]` per term, each with a ramp `up` (`μ = x`), and
/// output `y` over `offset + scale·[lo, hi]` with the triangles `tris` (in `u`), rule `k`
/// "if xk is up then y is tk"; `agg` the aggregation.
fn engine(
    tris: &[[f64; 3]],
    (lo, hi): (f64, f64),
    (scale, offset): (f64, f64),
    agg: SNorm,
) -> Engine {
    let y = |u: f64| offset + scale * u;
    let mut e = Engine::new("small");
    let mut out = OutputVariable::new("y", y(lo), y(hi))
        .with_defuzzifier(exact())
        .with_aggregation(Some(agg));
    for (k, t) in tris.iter().enumerate() {
        e.inputs.push(
            InputVariable::new(format!("x{k}"), 0.0, 1.0).with_term(Term::new(
                "up",
                TermKind::Ramp {
                    start: 0.0,
                    end: 1.0,
                },
            )),
        );
        out = out.with_term(Term::new(
            format!("t{k}"),
            TermKind::Triangle {
                a: y(t[0]),
                b: y(t[1]),
                c: y(t[2]),
            },
        ));
    }
    e.outputs.push(out);
    e.rule_blocks.push(RuleBlock::mamdani("rules"));
    for k in 0..tris.len() {
        e.add_rule(0, &format!("if x{k} is up then y is t{k}"))
            .expect("rule parses");
    }
    e
}

fn centroid(e: Engine, degrees: &[f64]) -> f64 {
    let mut s = e.build().expect("the engine builds");
    let mut y = [0.0];
    s.evaluate(degrees, &mut y).expect("it evaluates");
    y[0]
}

/// The output's scale the deviation is measured against.
fn scale_of(e: &Engine) -> f64 {
    let v = &e.outputs[0];
    (v.max - v.min).max(v.min.abs()).max(v.max.abs())
}

/// The centroid of the triangle `(p, q, r)` clipped at `w`, in closed form: the trapezoid
/// with feet `p`, `r` and shoulders `p + w(q − p)`, `r − w(r − q)`, as a rectangle of
/// height `w` on `[s₁, s₂]` and two right triangles of height `w`.
fn clipped_triangle_centroid(p: f64, q: f64, r: f64, w: f64) -> f64 {
    let (s1, s2) = (p + w * (q - p), r - w * (r - q));
    let (a1, a2, a3) = (0.5 * w * (s1 - p), w * (s2 - s1), 0.5 * w * (r - s2));
    let (m1, m2, m3) = (
        p + 2.0 * (s1 - p) / 3.0,
        0.5 * (s1 + s2),
        s2 + (r - s2) / 3.0,
    );
    (a1 * m1 + a2 * m2 + a3 * m3) / (a1 + a2 + a3)
}

fn check(worst: &mut f64, what: &str, got: f64, want: f64, scale: f64) {
    let d = (got - want).abs() / scale;
    assert!(
        d <= BOUND,
        "{what}: {got:e} against {want:e}, {d:e} of the scale"
    );
    *worst = worst.max(d);
}

#[test]
fn one_clipped_triangle_is_its_closed_form_at_any_degree() {
    let mut worst: f64 = 0.0;
    for tri in [[0.0, 0.25, 0.5], [0.1, 0.7, 0.8], [-0.3, -0.25, 0.6]] {
        for axis in AXES {
            for agg in [SNorm::Maximum, SNorm::UnboundedSum] {
                for w in DEGREES {
                    let e = engine(&[tri], (-0.5, 1.5), axis, agg);
                    let scale = scale_of(&e);
                    let Term {
                        kind: TermKind::Triangle { a, b, c },
                        ..
                    } = e.outputs[0].terms[0]
                    else {
                        unreachable!("the term is a triangle")
                    };
                    let want = clipped_triangle_centroid(a, b, c, w);
                    let got = centroid(e, &[w]);
                    check(
                        &mut worst,
                        &format!("{tri:?} {axis:?} {agg:?} w={w:e}"),
                        got,
                        want,
                        scale,
                    );
                }
            }
        }
    }
    println!("one clipped triangle: worst {worst:e} of the scale");
}

#[test]
fn symmetric_sets_have_their_centre_at_any_degree() {
    // two opposed triangles (a partition), two on the same side of their common peak, three
    // nested: each symmetric about `centre` when the degrees are paired symmetrically
    let cases: [(&str, &[[f64; 3]], f64); 3] = [
        ("opposed", &[[0.0, 0.25, 0.5], [0.25, 0.5, 0.75]], 0.375),
        ("same side", &[[0.0, 0.5, 1.0], [0.25, 0.5, 0.75]], 0.5),
        (
            "nested",
            &[[0.0, 0.5, 1.0], [0.125, 0.5, 0.875], [0.25, 0.5, 0.75]],
            0.5,
        ),
    ];
    let mut worst: f64 = 0.0;
    for (name, tris, centre) in cases {
        for axis in AXES {
            for agg in [SNorm::Maximum, SNorm::UnboundedSum] {
                for w in DEGREES {
                    // opposed: equal degrees keep the mirror symmetry; nested and same
                    // side are symmetric for any degrees
                    let degrees: Vec<f64> = (0..tris.len())
                        .map(|k| {
                            if name == "opposed" {
                                w
                            } else {
                                w * (1.0 + k as f64) / 3.0
                            }
                        })
                        .collect();
                    let e = engine(tris, (-0.5, 1.5), axis, agg);
                    let scale = scale_of(&e);
                    let want = axis.1 + axis.0 * centre;
                    let got = centroid(e, &degrees);
                    check(
                        &mut worst,
                        &format!("{name} {axis:?} {agg:?} {degrees:?}"),
                        got,
                        want,
                        scale,
                    );
                }
            }
        }
    }
    println!("symmetric sets: worst {worst:e} of the scale");
}
