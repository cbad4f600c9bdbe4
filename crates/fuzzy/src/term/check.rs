//! Validation of a term's parameters.

use crate::term::TermKind;

impl TermKind {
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
