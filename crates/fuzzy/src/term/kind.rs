//! The kinds of terms and their classification.

use alloc::vec::Vec;

use crate::formula::Formula;

/// The shape of a term and its parameters (see the [module docs](crate::term) for the formulas).
#[derive(Debug, Clone, PartialEq)]
#[allow(missing_docs)] // field names are fuzzylite's parameter names, documented in the table
pub enum TermKind {
    Triangle {
        a: f64,
        b: f64,
        c: f64,
    },
    Trapezoid {
        a: f64,
        b: f64,
        c: f64,
        d: f64,
    },
    Rectangle {
        start: f64,
        end: f64,
    },
    Gaussian {
        mean: f64,
        sd: f64,
    },
    GaussianProduct {
        mean_a: f64,
        sd_a: f64,
        mean_b: f64,
        sd_b: f64,
    },
    Bell {
        center: f64,
        width: f64,
        slope: f64,
    },
    Sigmoid {
        inflection: f64,
        slope: f64,
    },
    SigmoidDifference {
        left: f64,
        rising: f64,
        falling: f64,
        right: f64,
    },
    SigmoidProduct {
        left: f64,
        rising: f64,
        falling: f64,
        right: f64,
    },
    Ramp {
        start: f64,
        end: f64,
    },
    SShape {
        start: f64,
        end: f64,
    },
    ZShape {
        start: f64,
        end: f64,
    },
    PiShape {
        bottom_left: f64,
        top_left: f64,
        top_right: f64,
        bottom_right: f64,
    },
    Spike {
        center: f64,
        width: f64,
    },
    Cosine {
        center: f64,
        width: f64,
    },
    Concave {
        inflection: f64,
        end: f64,
    },
    Binary {
        start: f64,
        direction: f64,
    },
    /// Points `(x, y)` sorted by `x`.
    Discrete {
        points: Vec<(f64, f64)>,
    },
    Constant {
        value: f64,
    },
    /// One coefficient per input variable, optionally followed by a constant.
    Linear {
        coefficients: Vec<f64>,
    },
    Function {
        formula: Formula,
    },
}

impl TermKind {
    /// Whether the kind is a Takagi–Sugeno output kind (`Constant`, `Linear`, `Function`),
    /// which fuzzylite's `Automatic` weighted defuzzifiers treat as Takagi–Sugeno.
    pub fn is_takagi_sugeno(&self) -> bool {
        matches!(
            self,
            TermKind::Constant { .. } | TermKind::Linear { .. } | TermKind::Function { .. }
        )
    }

    /// Whether the shape is monotonic (invertible for Tsukamoto inference).
    pub fn is_monotonic(&self) -> bool {
        matches!(
            self,
            TermKind::Ramp { .. }
                | TermKind::Sigmoid { .. }
                | TermKind::SShape { .. }
                | TermKind::ZShape { .. }
                | TermKind::Concave { .. }
        )
    }

    /// Whether the shape is piecewise linear between the points of [`TermKind::breakpoints`]
    /// (jumps allowed at those points), so that integrals over it have a closed form.
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(
            self,
            TermKind::Triangle { .. }
                | TermKind::Trapezoid { .. }
                | TermKind::Rectangle { .. }
                | TermKind::Ramp { .. }
                | TermKind::Binary { .. }
                | TermKind::Discrete { .. }
                | TermKind::Constant { .. }
        )
    }
}
