//! Membership: the value of a term's shape at a point (the formulas are in `shapes.rs`).

use crate::formula::Vars;
use crate::term::shapes::{
    binary, concave, cosine, discrete, gaussian, gaussian_product, linear, pi_shape, ramp,
    rectangle, sigmoid, sshape, trapezoid, triangle, zshape,
};
use crate::term::{Term, TermKind};

impl TermKind {
    /// The membership of `x` without the height factor. `vars` feeds `Linear` and `Function`.
    /// NaN in, NaN out.
    pub fn shape(&self, x: f64, vars: Vars<'_>) -> f64 {
        if x.is_nan() {
            return f64::NAN;
        }
        match *self {
            TermKind::Triangle { a, b, c } => triangle(x, a, b, c),
            TermKind::Trapezoid { a, b, c, d } => trapezoid(x, a, b, c, d),
            TermKind::Rectangle { start, end } => rectangle(x, start, end),
            TermKind::Gaussian { mean, sd } => gaussian(x, mean, sd),
            TermKind::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => gaussian_product(x, mean_a, sd_a, mean_b, sd_b),
            TermKind::Bell {
                center,
                width,
                slope,
            } => 1.0 / (1.0 + libm::pow(libm::fabs((x - center) / width), 2.0 * slope)),
            TermKind::Sigmoid { inflection, slope } => sigmoid(x, slope, inflection),
            TermKind::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            } => libm::fabs(sigmoid(x, rising, left) - sigmoid(x, falling, right)),
            TermKind::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => sigmoid(x, rising, left) * sigmoid(x, falling, right),
            TermKind::Ramp { start, end } => ramp(x, start, end),
            TermKind::SShape { start, end } => sshape(x, start, end),
            TermKind::ZShape { start, end } => zshape(x, start, end),
            TermKind::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => pi_shape(x, bottom_left, top_left, top_right, bottom_right),
            TermKind::Spike { center, width } => {
                libm::exp(-libm::fabs(10.0 / width * (x - center)))
            }
            TermKind::Cosine { center, width } => cosine(x, center, width),
            TermKind::Concave { inflection, end } => concave(x, inflection, end),
            TermKind::Binary { start, direction } => binary(x, start, direction),
            TermKind::Discrete { ref points } => discrete(points, x),
            TermKind::Constant { value } => value,
            TermKind::Linear { ref coefficients } => linear(coefficients, vars.inputs),
            TermKind::Function { ref formula } => formula.eval(x, vars),
        }
    }
}

impl Term {
    /// `μ(x)`: the shape times the height (`Constant`, `Linear`, `Function`: the value).
    #[inline]
    pub fn membership(&self, x: f64, vars: Vars<'_>) -> f64 {
        let v = self.kind.shape(x, vars);
        if self.kind.is_takagi_sugeno() {
            v
        } else {
            self.height * v
        }
    }
}
