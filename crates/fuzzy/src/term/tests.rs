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

/// Every kind with a fixed number of parameters, built from fuzzylite's notation, gives back
/// its class name and its parameters in the same order, takes a height after them (but
/// `Constant`) and refuses one parameter too few.
#[test]
fn the_notation_round_trips_for_every_fixed_kind() {
    use crate::error::FuzzyError;
    let classes = [
        ("Triangle", 3),
        ("Trapezoid", 4),
        ("Rectangle", 2),
        ("Gaussian", 2),
        ("GaussianProduct", 4),
        ("Bell", 3),
        ("Sigmoid", 2),
        ("SigmoidDifference", 4),
        ("SigmoidProduct", 4),
        ("Ramp", 2),
        ("SShape", 2),
        ("ZShape", 2),
        ("PiShape", 4),
        ("Spike", 2),
        ("Cosine", 2),
        ("Concave", 2),
        ("Binary", 2),
        ("Constant", 1),
    ];
    let p = [0.5, 1.0, 2.0, 4.0, 0.75];
    for (class, n) in classes {
        let t = Term::from_fuzzylite("t", class, &p[..n]).unwrap();
        assert_eq!(t.kind.fuzzylite_name(), class);
        assert_eq!(t.kind.parameters(), p[..n]);
        assert_eq!((t.height, t.kind.check()), (1.0, Ok(())), "{class}");
        let with_height = Term::from_fuzzylite("t", class, &p[..=n]);
        match with_height {
            Ok(t) => assert_eq!((class != "Constant", t.height), (true, p[n])),
            Err(e) => assert_eq!(class, "Constant", "{e}"),
        }
        let Err(FuzzyError::ParameterCount { expected, .. }) =
            Term::from_fuzzylite("t", class, &p[..n - 1])
        else {
            panic!("{class} with {} parameters", n - 1);
        };
        let want = match n {
            1 => "1",
            2 => "2, or 3 with height",
            3 => "3, or 4 with height",
            _ => "4, or 5 with height",
        };
        assert_eq!(expected, want);
    }
}

/// The validation names the parameters as the kinds' fields.
#[test]
fn check_names_the_parameter() {
    let g = TermKind::Gaussian { mean: 0.0, sd: 0.0 };
    assert_eq!(g.check(), Err(("sd", 0.0, "must not be 0")));
    let pi = TermKind::PiShape {
        bottom_left: 0.0,
        top_left: 1.0,
        top_right: 0.5,
        bottom_right: 2.0,
    };
    let order = "parameters must be in increasing order";
    assert_eq!(pi.check(), Err(("top_right", 0.5, order)));
    let s = TermKind::SShape {
        start: 1.0,
        end: 1.0,
    };
    assert_eq!(s.check(), Err(("end", 1.0, "must be greater than start")));
    let b = TermKind::Bell {
        center: 0.0,
        width: 1.0,
        slope: f64::INFINITY,
    };
    assert_eq!(b.check(), Err(("slope", f64::INFINITY, "must be finite")));
}
