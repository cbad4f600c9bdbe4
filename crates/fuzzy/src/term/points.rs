//! Characteristic points and supports of terms: where the integrators cut the output range.

use crate::term::TermKind;

impl TermKind {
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
}
