//! Linguistic terms: membership functions `μ: ℝ → [0, h]` (with height `h`, usually 1) and
//! the output terms of Takagi–Sugeno systems (constant, linear, function).
//!
//! Every shape follows fuzzylite's definition (parameter names and order as in FLL files):
//!
//! | kind | parameters | μ(x) |
//! |------|------------|------|
//! | `Triangle` | a b c | 0 outside \[a,c\], rises linearly to 1 at b, falls to 0 at c; a = −∞ or c = +∞ gives a shoulder |
//! | `Trapezoid` | a b c d | 0 outside \[a,d\], 1 on \[b,c\], linear in between; ±∞ ends give shoulders |
//! | `Rectangle` | start end | 1 on \[start,end\], else 0 |
//! | `Gaussian` | mean σ | exp(−(x−mean)²/(2σ²)) |
//! | `GaussianProduct` | meanA σA meanB σB | left Gaussian below meanA × right Gaussian above meanB, 1 between |
//! | `Bell` | center width slope | 1/(1+\|(x−center)/width\|^(2·slope)) |
//! | `Sigmoid` | inflection slope | 1/(1+exp(−slope·(x−inflection))) |
//! | `SigmoidDifference` | left rising falling right | \|s(rising,left) − s(falling,right)\| |
//! | `SigmoidProduct` | left rising falling right | s(rising,left) · s(falling,right) |
//! | `Ramp` | start end | 0 before start, 1 after end, linear between (decreasing if end < start) |
//! | `SShape` | start end | smooth quadratic spline from 0 at start to 1 at end |
//! | `ZShape` | start end | 1 − SShape |
//! | `PiShape` | a b c d | SShape(a,b) rising, 1 on \[b,c\], ZShape(c,d) falling |
//! | `Spike` | center width | exp(−\|10·(x−center)/width\|) |
//! | `Cosine` | center width | (1+cos(2π(x−center)/width))/2 on [center−width/2, center+width/2] |
//! | `Concave` | inflection end | (end−i)/(2·end−i−x) below end (increasing when i ≤ end), mirrored when i > end |
//! | `Binary` | start direction | 1 on the side of start towards direction, else 0 |
//! | `Discrete` | x1 y1 x2 y2 … | linear interpolation of the points, end values held outside |
//! | `Constant` | value | value (Takagi–Sugeno) |
//! | `Linear` | c1 … cn \[k\] | Σ cᵢ·inputᵢ + k (Takagi–Sugeno) |
//! | `Function` | formula | formula over `x` and the variables (e.g. `sin(inputX)/inputX`) |
//!
//! Shaped terms are multiplied by their height; `Constant`, `Linear` and `Function` are not.

use alloc::string::{String, ToString};
use alloc::vec::Vec;

use crate::error::FuzzyError;
use crate::formula::{Formula, Vars};

/// A named term of a variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    /// The term's name, an identifier used in rules.
    pub name: String,
    /// Height `h`: the shape is scaled by it (fuzzylite's optional last parameter; 1 by default).
    pub height: f64,
    /// The shape and its parameters.
    pub kind: TermKind,
}

/// The shape of a term and its parameters (see the [module docs](self) for the formulas).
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

    /// Calls `f` with the shape's characteristic abscissae: vertices and jumps of piecewise
    /// linear shapes; centres, inflections and ends of curved ones (between consecutive
    /// points a curved shape is smooth and monotonic). Non-finite points are skipped.
    pub fn breakpoints(&self, f: &mut dyn FnMut(f64)) {
        let mut g = |x: f64| {
            if x.is_finite() {
                f(x)
            }
        };
        match *self {
            TermKind::Triangle { a, b, c } => {
                g(a);
                g(b);
                g(c)
            }
            TermKind::Trapezoid { a, b, c, d }
            | TermKind::PiShape {
                bottom_left: a,
                top_left: b,
                top_right: c,
                bottom_right: d,
            } => {
                g(a);
                g(b);
                g(c);
                g(d);
                if matches!(self, TermKind::PiShape { .. }) {
                    g(0.5 * (a + b));
                    g(0.5 * (c + d));
                }
            }
            TermKind::Rectangle { start, end }
            | TermKind::Ramp { start, end }
            | TermKind::Concave {
                inflection: start,
                end,
            } => {
                g(start);
                g(end)
            }
            TermKind::SShape { start, end } | TermKind::ZShape { start, end } => {
                g(start);
                g(0.5 * (start + end));
                g(end)
            }
            TermKind::Gaussian { mean, .. } => g(mean),
            TermKind::GaussianProduct { mean_a, mean_b, .. } => {
                g(mean_a);
                g(mean_b)
            }
            TermKind::Bell { center, .. } | TermKind::Spike { center, .. } => g(center),
            TermKind::Cosine { center, width } => {
                g(center - 0.5 * width);
                g(center);
                g(center + 0.5 * width)
            }
            TermKind::Sigmoid { inflection, .. } => g(inflection),
            TermKind::SigmoidDifference { left, right, .. }
            | TermKind::SigmoidProduct { left, right, .. } => {
                g(left);
                g(right);
                g(0.5 * (left + right))
            }
            TermKind::Binary { start, .. } => g(start),
            TermKind::Discrete { ref points } => {
                for &(x, _) in points {
                    g(x)
                }
            }
            TermKind::Constant { .. } | TermKind::Linear { .. } | TermKind::Function { .. } => {}
        }
    }

    /// An upper bound on the number of points [`TermKind::breakpoints`] produces.
    pub fn breakpoint_count(&self) -> usize {
        match self {
            TermKind::Discrete { points } => points.len(),
            _ => 6,
        }
    }

    /// The support `[lo, hi]` outside which the shape is 0 (±∞ when unbounded).
    pub fn support(&self) -> (f64, f64) {
        let inf = f64::INFINITY;
        match *self {
            TermKind::Triangle { a, c, .. } => (a, c),
            TermKind::Trapezoid { a, d, .. } => (a, d),
            TermKind::Rectangle { start, end } => (start, end),
            // with the parameters out of order, the shape is nonzero beyond the bottom ends
            TermKind::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => (
                bottom_left.min(top_left),
                bottom_right.max(top_right).max(top_left),
            ),
            TermKind::Cosine { center, width } => (center - 0.5 * width, center + 0.5 * width),
            TermKind::Ramp { start, end } => {
                if start < end {
                    (start, inf)
                } else if start > end {
                    (-inf, start)
                } else {
                    (inf, -inf)
                }
            }
            TermKind::SShape { start, .. } => (start, inf),
            // 1 up to `start` even when `start > end`
            TermKind::ZShape { start, end } => (-inf, end.max(start)),
            _ => (-inf, inf),
        }
    }

    /// fuzzylite's class name, e.g. `"Triangle"`.
    pub fn fuzzylite_name(&self) -> &'static str {
        match self {
            TermKind::Triangle { .. } => "Triangle",
            TermKind::Trapezoid { .. } => "Trapezoid",
            TermKind::Rectangle { .. } => "Rectangle",
            TermKind::Gaussian { .. } => "Gaussian",
            TermKind::GaussianProduct { .. } => "GaussianProduct",
            TermKind::Bell { .. } => "Bell",
            TermKind::Sigmoid { .. } => "Sigmoid",
            TermKind::SigmoidDifference { .. } => "SigmoidDifference",
            TermKind::SigmoidProduct { .. } => "SigmoidProduct",
            TermKind::Ramp { .. } => "Ramp",
            TermKind::SShape { .. } => "SShape",
            TermKind::ZShape { .. } => "ZShape",
            TermKind::PiShape { .. } => "PiShape",
            TermKind::Spike { .. } => "Spike",
            TermKind::Cosine { .. } => "Cosine",
            TermKind::Concave { .. } => "Concave",
            TermKind::Binary { .. } => "Binary",
            TermKind::Discrete { .. } => "Discrete",
            TermKind::Constant { .. } => "Constant",
            TermKind::Linear { .. } => "Linear",
            TermKind::Function { .. } => "Function",
        }
    }

    /// The numeric parameters in fuzzylite's order (without height). `Discrete` gives
    /// `x1 y1 x2 y2 …`; `Function` gives none (see [`Formula::text`]).
    pub fn parameters(&self) -> Vec<f64> {
        match *self {
            TermKind::Triangle { a, b, c } => alloc::vec![a, b, c],
            TermKind::Trapezoid { a, b, c, d } => alloc::vec![a, b, c, d],
            TermKind::Rectangle { start, end }
            | TermKind::Ramp { start, end }
            | TermKind::SShape { start, end }
            | TermKind::ZShape { start, end } => alloc::vec![start, end],
            TermKind::Gaussian { mean, sd } => alloc::vec![mean, sd],
            TermKind::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => alloc::vec![mean_a, sd_a, mean_b, sd_b],
            TermKind::Bell {
                center,
                width,
                slope,
            } => alloc::vec![center, width, slope],
            TermKind::Sigmoid { inflection, slope } => alloc::vec![inflection, slope],
            TermKind::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            }
            | TermKind::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => alloc::vec![left, rising, falling, right],
            TermKind::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => alloc::vec![bottom_left, top_left, top_right, bottom_right],
            TermKind::Spike { center, width } | TermKind::Cosine { center, width } => {
                alloc::vec![center, width]
            }
            TermKind::Concave { inflection, end } => alloc::vec![inflection, end],
            TermKind::Binary { start, direction } => alloc::vec![start, direction],
            TermKind::Discrete { ref points } => points.iter().flat_map(|&(x, y)| [x, y]).collect(),
            TermKind::Constant { value } => alloc::vec![value],
            TermKind::Linear { ref coefficients } => coefficients.clone(),
            TermKind::Function { .. } => Vec::new(),
        }
    }

    /// Checks the parameters; on failure returns (parameter name, value, requirement).
    pub fn check(&self) -> Result<(), (&'static str, f64, &'static str)> {
        fn not_nan(name: &'static str, v: f64) -> Result<(), (&'static str, f64, &'static str)> {
            if v.is_nan() {
                Err((name, v, "must not be NaN"))
            } else {
                Ok(())
            }
        }
        fn finite(name: &'static str, v: f64) -> Result<(), (&'static str, f64, &'static str)> {
            if v.is_finite() {
                Ok(())
            } else {
                Err((name, v, "must be finite"))
            }
        }
        fn nonzero(name: &'static str, v: f64) -> Result<(), (&'static str, f64, &'static str)> {
            finite(name, v)?;
            if v == 0.0 {
                Err((name, v, "must not be 0"))
            } else {
                Ok(())
            }
        }
        fn order(
            names: &[&'static str],
            vals: &[f64],
        ) -> Result<(), (&'static str, f64, &'static str)> {
            for (n, v) in names.iter().zip(vals) {
                not_nan(n, *v)?;
            }
            for k in 1..vals.len() {
                if vals[k] < vals[k - 1] {
                    return Err((names[k], vals[k], "parameters must be in increasing order"));
                }
            }
            Ok(())
        }
        match *self {
            TermKind::Triangle { a, b, c } => order(&["a", "b", "c"], &[a, b, c]),
            TermKind::Trapezoid { a, b, c, d } => order(&["a", "b", "c", "d"], &[a, b, c, d]),
            TermKind::Rectangle { start, end } => order(&["start", "end"], &[start, end]),
            TermKind::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => {
                order(
                    &["bottom_left", "top_left", "top_right", "bottom_right"],
                    &[bottom_left, top_left, top_right, bottom_right],
                )?;
                for (n, v) in [
                    ("bottom_left", bottom_left),
                    ("top_left", top_left),
                    ("top_right", top_right),
                    ("bottom_right", bottom_right),
                ] {
                    finite(n, v)?;
                }
                Ok(())
            }
            TermKind::Gaussian { mean, sd } => {
                finite("mean", mean)?;
                nonzero("sd", sd)
            }
            TermKind::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => {
                finite("mean_a", mean_a)?;
                nonzero("sd_a", sd_a)?;
                finite("mean_b", mean_b)?;
                nonzero("sd_b", sd_b)
            }
            TermKind::Bell {
                center,
                width,
                slope,
            } => {
                finite("center", center)?;
                nonzero("width", width)?;
                finite("slope", slope)
            }
            TermKind::Sigmoid { inflection, slope } => {
                finite("inflection", inflection)?;
                finite("slope", slope)
            }
            TermKind::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            }
            | TermKind::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => {
                finite("left", left)?;
                finite("rising", rising)?;
                finite("falling", falling)?;
                finite("right", right)
            }
            TermKind::Ramp { start, end } => {
                finite("start", start)?;
                finite("end", end)
            }
            TermKind::SShape { start, end } | TermKind::ZShape { start, end } => {
                finite("start", start)?;
                finite("end", end)?;
                if end <= start {
                    Err(("end", end, "must be greater than start"))
                } else {
                    Ok(())
                }
            }
            TermKind::Spike { center, width } | TermKind::Cosine { center, width } => {
                finite("center", center)?;
                nonzero("width", width)
            }
            TermKind::Concave { inflection, end } => {
                finite("inflection", inflection)?;
                finite("end", end)
            }
            TermKind::Binary { start, direction } => {
                not_nan("start", start)?;
                not_nan("direction", direction)
            }
            TermKind::Discrete { ref points } => {
                if points.is_empty() {
                    return Err(("points", 0.0, "need at least one point"));
                }
                for k in 0..points.len() {
                    finite("x", points[k].0)?;
                    finite("y", points[k].1)?;
                    if k > 0 && points[k].0 < points[k - 1].0 {
                        return Err(("x", points[k].0, "points must be sorted by x"));
                    }
                }
                Ok(())
            }
            TermKind::Constant { value } => not_nan("value", value),
            TermKind::Linear { ref coefficients } => {
                for &c in coefficients {
                    finite("coefficient", c)?;
                }
                Ok(())
            }
            TermKind::Function { .. } => Ok(()),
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

impl Term {
    /// A term of height 1.
    ///
    /// # Example
    /// ```
    /// use fractrack_fuzzy::{Term, TermKind, Vars};
    /// let t = Term::new("Z", TermKind::Triangle { a: -1.0, b: 0.0, c: 1.0 });
    /// assert_eq!(t.membership(0.5, Vars::EMPTY), 0.5);
    /// ```
    pub fn new(name: impl Into<String>, kind: TermKind) -> Term {
        Term {
            name: name.into(),
            height: 1.0,
            kind,
        }
    }

    /// Sets the height (builder style).
    pub fn with_height(mut self, height: f64) -> Term {
        self.height = height;
        self
    }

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

    /// The value `z` a Tsukamoto output takes for activation degree `w`: the inverse
    /// `μ⁻¹(w)` of a monotonic shape (`Ramp`, `Sigmoid`, `SShape`, `ZShape`, `Concave`, scaled
    /// by the height), as fuzzylite 7/8 define it (a sigmoid at `w = h` gives ±∞). Other
    /// shapes are not invertible; fuzzylite 6's fallback `μ(w)` is used for them.
    /// `min`/`max` (the output range) are unused and kept for future shapes.
    pub fn tsukamoto(&self, w: f64, min: f64, max: f64, vars: Vars<'_>) -> f64 {
        let _ = (min, max);
        let h = self.height;
        match self.kind {
            TermKind::Ramp { start, end } => start + (end - start) * w / h,
            TermKind::Sigmoid { inflection, slope } => inflection + libm::log(h / w - 1.0) / -slope,
            TermKind::SShape { start, end } => {
                if w <= h / 2.0 {
                    start + (end - start) * libm::sqrt(w / (2.0 * h))
                } else {
                    end - (end - start) * libm::sqrt((h - w) / (2.0 * h))
                }
            }
            TermKind::ZShape { start, end } => {
                if w <= h / 2.0 {
                    end - (end - start) * libm::sqrt(w / (2.0 * h))
                } else {
                    start + (end - start) * libm::sqrt((h - w) / (2.0 * h))
                }
            }
            TermKind::Concave { inflection, end } => {
                // increasing: w = h(e − i)/(2e − i − x); decreasing: w = h(i − e)/(i − 2e + x)
                (inflection - end) * h / w + 2.0 * end - inflection
            }
            _ => self.membership(w, vars),
        }
    }

    /// Builds a term from fuzzylite's notation: class name and numeric parameters (an extra
    /// trailing parameter is the height, except for `Discrete`, `Linear` and `Constant`).
    /// `Function` terms are built with [`TermKind::Function`] and [`Formula::parse`].
    ///
    /// # Example
    /// ```
    /// use fractrack_fuzzy::{Term, TermKind};
    /// let t = Term::from_fuzzylite("low", "Triangle", &[0.0, 0.25, 0.5, 0.8]).unwrap();
    /// assert_eq!(t.kind, TermKind::Triangle { a: 0.0, b: 0.25, c: 0.5 });
    /// assert_eq!(t.height, 0.8);
    /// ```
    pub fn from_fuzzylite(name: &str, class: &str, p: &[f64]) -> Result<Term, FuzzyError> {
        let count = |n: usize, expected: &'static str| -> Result<f64, FuzzyError> {
            if p.len() == n {
                Ok(1.0)
            } else if p.len() == n + 1 {
                Ok(p[n])
            } else {
                Err(FuzzyError::ParameterCount {
                    kind: class.to_string(),
                    expected,
                    found: p.len(),
                })
            }
        };
        let (kind, height) = match class {
            "Triangle" => (
                TermKind::Triangle {
                    a: *p.first().unwrap_or(&0.0),
                    b: *p.get(1).unwrap_or(&0.0),
                    c: *p.get(2).unwrap_or(&0.0),
                },
                count(3, "3, or 4 with height")?,
            ),
            "Trapezoid" => {
                let h = count(4, "4, or 5 with height")?;
                (
                    TermKind::Trapezoid {
                        a: p[0],
                        b: p[1],
                        c: p[2],
                        d: p[3],
                    },
                    h,
                )
            }
            "Rectangle" | "Ramp" | "SShape" | "ZShape" | "Spike" | "Cosine" | "Concave"
            | "Binary" | "Gaussian" | "Sigmoid" => {
                let h = count(2, "2, or 3 with height")?;
                let (x, y) = (p[0], p[1]);
                let k = match class {
                    "Rectangle" => TermKind::Rectangle { start: x, end: y },
                    "Ramp" => TermKind::Ramp { start: x, end: y },
                    "SShape" => TermKind::SShape { start: x, end: y },
                    "ZShape" => TermKind::ZShape { start: x, end: y },
                    "Spike" => TermKind::Spike {
                        center: x,
                        width: y,
                    },
                    "Cosine" => TermKind::Cosine {
                        center: x,
                        width: y,
                    },
                    "Concave" => TermKind::Concave {
                        inflection: x,
                        end: y,
                    },
                    "Binary" => TermKind::Binary {
                        start: x,
                        direction: y,
                    },
                    "Gaussian" => TermKind::Gaussian { mean: x, sd: y },
                    _ => TermKind::Sigmoid {
                        inflection: x,
                        slope: y,
                    },
                };
                (k, h)
            }
            "Bell" => {
                let h = count(3, "3, or 4 with height")?;
                (
                    TermKind::Bell {
                        center: p[0],
                        width: p[1],
                        slope: p[2],
                    },
                    h,
                )
            }
            "GaussianProduct" | "SigmoidDifference" | "SigmoidProduct" | "PiShape" => {
                let h = count(4, "4, or 5 with height")?;
                let k = match class {
                    "GaussianProduct" => TermKind::GaussianProduct {
                        mean_a: p[0],
                        sd_a: p[1],
                        mean_b: p[2],
                        sd_b: p[3],
                    },
                    "SigmoidDifference" => TermKind::SigmoidDifference {
                        left: p[0],
                        rising: p[1],
                        falling: p[2],
                        right: p[3],
                    },
                    "SigmoidProduct" => TermKind::SigmoidProduct {
                        left: p[0],
                        rising: p[1],
                        falling: p[2],
                        right: p[3],
                    },
                    _ => TermKind::PiShape {
                        bottom_left: p[0],
                        top_left: p[1],
                        top_right: p[2],
                        bottom_right: p[3],
                    },
                };
                (k, h)
            }
            "Discrete" => {
                if p.is_empty() || p.len() % 2 != 0 {
                    return Err(FuzzyError::ParameterCount {
                        kind: class.to_string(),
                        expected: "an even number (x y pairs), at least 2",
                        found: p.len(),
                    });
                }
                let points = p.chunks_exact(2).map(|c| (c[0], c[1])).collect();
                (TermKind::Discrete { points }, 1.0)
            }
            "Constant" => {
                count(1, "1")?;
                if p.len() != 1 {
                    return Err(FuzzyError::ParameterCount {
                        kind: class.to_string(),
                        expected: "1",
                        found: p.len(),
                    });
                }
                (TermKind::Constant { value: p[0] }, 1.0)
            }
            "Linear" => (
                TermKind::Linear {
                    coefficients: p.to_vec(),
                },
                1.0,
            ),
            _ => {
                return Err(FuzzyError::UnknownName {
                    what: "term kind",
                    name: class.to_string(),
                });
            }
        };
        Ok(Term {
            name: name.to_string(),
            height,
            kind,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        assert!(
            (mu(TermKind::Gaussian { mean: 1.0, sd: 2.0 }, 3.0) - libm::exp(-0.5)).abs() < 1e-15
        );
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
}
