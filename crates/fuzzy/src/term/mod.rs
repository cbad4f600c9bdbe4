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

mod check;
mod inverse;
mod kind;
mod membership;
mod notation;
mod points;
mod shapes;
#[cfg(test)]
mod tests;

use alloc::string::String;

pub use kind::TermKind;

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
}
