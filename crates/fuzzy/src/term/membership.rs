//! Membership: the value of a term's shape at a point.

use crate::formula::Vars;
use crate::term::{Term, TermKind};

#[inline]
fn sigmoid(x: f64, slope: f64, inflection: f64) -> f64 {
    1.0 / (1.0 + libm::exp(-slope * (x - inflection)))
}

#[inline]
fn sshape(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        0.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        2.0 * t * t
    } else if x < end {
        let t = (x - end) / (end - start);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

#[inline]
fn zshape(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        1.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        1.0 - 2.0 * t * t
    } else if x < end {
        let t = (x - end) / (end - start);
        2.0 * t * t
    } else {
        0.0
    }
}

impl TermKind {
    /// The membership of `x` without the height factor. `vars` feeds `Linear` and `Function`.
    /// NaN in, NaN out.
    pub fn shape(&self, x: f64, vars: Vars<'_>) -> f64 {
        if x.is_nan() {
            return f64::NAN;
        }
        match *self {
            TermKind::Triangle { a, b, c } => {
                if x < a || x > c {
                    0.0
                } else if x == b {
                    1.0
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        (x - a) / (b - a)
                    }
                } else if c == f64::INFINITY {
                    1.0
                } else {
                    (c - x) / (c - b)
                }
            }
            TermKind::Trapezoid { a, b, c, d } => {
                if x < a || x > d {
                    0.0
                } else if x < b {
                    if a == f64::NEG_INFINITY {
                        1.0
                    } else {
                        (x - a) / (b - a)
                    }
                } else if x <= c {
                    1.0
                } else if x < d {
                    if d == f64::INFINITY {
                        1.0
                    } else {
                        (d - x) / (d - c)
                    }
                } else if d == f64::INFINITY {
                    1.0
                } else {
                    0.0
                }
            }
            TermKind::Rectangle { start, end } => {
                if start <= x && x <= end {
                    1.0
                } else {
                    0.0
                }
            }
            TermKind::Gaussian { mean, sd } => {
                let t = x - mean;
                libm::exp(-(t * t) / (2.0 * sd * sd))
            }
            TermKind::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => {
                let a = if x < mean_a {
                    let t = x - mean_a;
                    libm::exp(-(t * t) / (2.0 * sd_a * sd_a))
                } else {
                    1.0
                };
                let b = if x > mean_b {
                    let t = x - mean_b;
                    libm::exp(-(t * t) / (2.0 * sd_b * sd_b))
                } else {
                    1.0
                };
                a * b
            }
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
            TermKind::Ramp { start, end } => {
                if start == end {
                    0.0
                } else if start < end {
                    if x <= start {
                        0.0
                    } else if x >= end {
                        1.0
                    } else {
                        (x - start) / (end - start)
                    }
                } else if x >= start {
                    0.0
                } else if x <= end {
                    1.0
                } else {
                    (start - x) / (start - end)
                }
            }
            TermKind::SShape { start, end } => sshape(x, start, end),
            TermKind::ZShape { start, end } => zshape(x, start, end),
            TermKind::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => {
                if x <= top_left {
                    sshape(x, bottom_left, top_left)
                } else if x <= top_right {
                    1.0
                } else {
                    zshape(x, top_right, bottom_right)
                }
            }
            TermKind::Spike { center, width } => {
                libm::exp(-libm::fabs(10.0 / width * (x - center)))
            }
            TermKind::Cosine { center, width } => {
                if x < center - 0.5 * width || x > center + 0.5 * width {
                    0.0
                } else {
                    0.5 * (1.0 + libm::cos(2.0 / width * core::f64::consts::PI * (x - center)))
                }
            }
            TermKind::Concave { inflection, end } => {
                if inflection <= end {
                    if x < end {
                        (end - inflection) / (2.0 * end - inflection - x)
                    } else {
                        1.0
                    }
                } else if x > end {
                    (inflection - end) / (inflection - 2.0 * end + x)
                } else {
                    1.0
                }
            }
            TermKind::Binary { start, direction } => {
                if (direction > start && x >= start) || (direction < start && x <= start) {
                    1.0
                } else {
                    0.0
                }
            }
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

fn discrete(points: &[(f64, f64)], x: f64) -> f64 {
    let (Some(first), Some(last)) = (points.first(), points.last()) else {
        return f64::NAN;
    };
    if x <= first.0 {
        return first.1;
    }
    if x >= last.0 {
        return last.1;
    }
    // first index with points[k].0 >= x; 1 ≤ k < len here
    let k = points.partition_point(|p| p.0 < x);
    match (points.get(k.wrapping_sub(1)), points.get(k)) {
        (Some(&(x0, y0)), Some(&(x1, y1))) => {
            if x1 == x0 {
                y1
            } else {
                y0 + (y1 - y0) * (x - x0) / (x1 - x0)
            }
        }
        _ => f64::NAN,
    }
}

fn linear(coefficients: &[f64], inputs: &[f64]) -> f64 {
    let mut s = 0.0;
    for (c, v) in coefficients.iter().zip(inputs) {
        s += c * v;
    }
    if coefficients.len() > inputs.len() {
        if let Some(k) = coefficients.last() {
            s += k;
        }
    }
    s
}
