//! The inverse of a monotonic term, for Tsukamoto outputs.

use crate::formula::Vars;
use crate::term::{Term, TermKind};

impl Term {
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
}
