//! Reference values of the shapes, the Tsukamoto inverse and the notation.

use crate::formula::Vars;
use crate::term::{Term, TermKind};

fn mu(k: TermKind, x: f64) -> f64 {
    Term::new("t", k).membership(x, Vars::EMPTY)
}

#[test]
fn triangle_and_shoulders() {
    let t = TermKind::Triangle {
        a: 0.0,
        b: 1.0,
        c: 3.0,
    };
    assert_eq!(mu(t.clone(), 0.5), 0.5);
    assert_eq!(mu(t.clone(), 2.0), 0.5);
    assert_eq!(mu(t.clone(), 3.5), 0.0);
    let left = TermKind::Trapezoid {
        a: f64::NEG_INFINITY,
        b: f64::NEG_INFINITY,
        c: -1.0,
        d: 0.0,
    };
    assert_eq!(mu(left.clone(), -100.0), 1.0);
    assert_eq!(mu(left, -0.25), 0.25);
    let shoulder = TermKind::Triangle {
        a: f64::NEG_INFINITY,
        b: -1.0,
        c: 0.0,
    };
    assert_eq!(mu(shoulder, -5.0), 1.0);
}

#[test]
fn curved_shapes_reference_values() {
    assert!((mu(TermKind::Gaussian { mean: 1.0, sd: 2.0 }, 3.0) - libm::exp(-0.5)).abs() < 1e-15);
    assert!(
        (mu(
            TermKind::Bell {
                center: 0.0,
                width: 2.0,
                slope: 1.0
            },
            2.0
        ) - 0.5)
            .abs()
            < 1e-15
    );
    assert!(
        (mu(
            TermKind::Sigmoid {
                inflection: 1.0,
                slope: 5.0
            },
            1.0
        ) - 0.5)
            .abs()
            < 1e-15
    );
    assert!(
        (mu(
            TermKind::SShape {
                start: 0.0,
                end: 2.0
            },
            1.0
        ) - 0.5)
            .abs()
            < 1e-15
    );
    assert!(
        (mu(
            TermKind::ZShape {
                start: 0.0,
                end: 2.0
            },
            0.5
        ) - 0.875)
            .abs()
            < 1e-15
    );
    assert!(
        (mu(
            TermKind::Cosine {
                center: 0.0,
                width: 2.0
            },
            0.5
        ) - 0.5)
            .abs()
            < 1e-15
    );
    assert!(
        (mu(
            TermKind::Concave {
                inflection: 0.0,
                end: 1.0
            },
            0.0
        ) - 0.5)
            .abs()
            < 1e-15
    );
    assert!(
        (mu(
            TermKind::Spike {
                center: 0.0,
                width: 10.0
            },
            1.0
        ) - libm::exp(-1.0))
        .abs()
            < 1e-15
    );
}

#[test]
fn discrete_interpolates_and_holds_ends() {
    let d = TermKind::Discrete {
        points: alloc::vec![(0.0, 0.2), (1.0, 1.0), (2.0, 0.0)],
    };
    assert_eq!(mu(d.clone(), -1.0), 0.2);
    assert!((mu(d.clone(), 0.5) - 0.6).abs() < 1e-15);
    assert_eq!(mu(d.clone(), 1.5), 0.5);
    assert_eq!(mu(d, 7.0), 0.0);
}

#[test]
fn tsukamoto_inverts_monotonic_terms() {
    let r = Term::new(
        "r",
        TermKind::Ramp {
            start: 0.2,
            end: 0.6,
        },
    );
    assert!((r.tsukamoto(0.5, 0.0, 1.0, Vars::EMPTY) - 0.4).abs() < 1e-15);
    let s = Term::new(
        "s",
        TermKind::Sigmoid {
            inflection: 0.5,
            slope: 10.0,
        },
    );
    let z = s.tsukamoto(0.3, 0.0, 1.0, Vars::EMPTY);
    assert!((s.membership(z, Vars::EMPTY) - 0.3).abs() < 1e-12);
    let ss = Term::new(
        "s",
        TermKind::SShape {
            start: 0.0,
            end: 1.0,
        },
    );
    let z = ss.tsukamoto(0.3, 0.0, 1.0, Vars::EMPTY);
    assert!((ss.membership(z, Vars::EMPTY) - 0.3).abs() < 1e-12);
}

#[test]
fn from_fuzzylite_counts() {
    assert!(Term::from_fuzzylite("a", "Triangle", &[0.0, 1.0]).is_err());
    assert!(Term::from_fuzzylite("a", "Nope", &[0.0]).is_err());
    let d = Term::from_fuzzylite("a", "Discrete", &[0.0, 1.0, 1.0, 0.0]).unwrap();
    assert_eq!(d.kind.parameters(), alloc::vec![0.0, 1.0, 1.0, 0.0]);
    assert!(Term::from_fuzzylite("a", "Discrete", &[0.0, 1.0, 1.0]).is_err());
}
