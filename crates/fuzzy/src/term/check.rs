//! Validation of a term's parameters: each kind's requirements, on its parameters as the
//! kinds' table names and orders them (see `kind.rs`).

use crate::term::TermKind;
use crate::term::kind::Parameters;

/// A failed requirement: (parameter name, value, requirement).
type Invalid = (&'static str, f64, &'static str);

/// A requirement on one parameter, given its name and value.
type Requirement = fn(&'static str, f64) -> Result<(), Invalid>;

impl TermKind {
    /// Checks the parameters; on failure returns (parameter name, value, requirement).
    pub fn check(&self) -> Result<(), (&'static str, f64, &'static str)> {
        match self {
            TermKind::Discrete { points } => {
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
            TermKind::Linear { coefficients } => {
                for &c in coefficients {
                    finite("coefficient", c)?;
                }
                Ok(())
            }
            TermKind::Function { .. } => Ok(()),
            kind => match kind.fixed_parameters() {
                Some(p) => kind.check_fixed(&p),
                None => Ok(()),
            },
        }
    }

    /// The requirements on the parameters `p` of a kind with a fixed number of them, checked
    /// in fuzzylite's order.
    fn check_fixed(&self, p: &Parameters) -> Result<(), Invalid> {
        use TermKind as K;
        match self {
            K::Triangle { .. } | K::Trapezoid { .. } | K::Rectangle { .. } => {
                all(p, not_nan)?;
                increasing(p)
            }
            K::PiShape { .. } => {
                all(p, not_nan)?;
                increasing(p)?;
                all(p, finite)
            }
            K::Gaussian { .. } | K::Spike { .. } | K::Cosine { .. } => each(p, &[finite, nonzero]),
            K::GaussianProduct { .. } => each(p, &[finite, nonzero, finite, nonzero]),
            K::Bell { .. } => each(p, &[finite, nonzero, finite]),
            K::Sigmoid { .. }
            | K::SigmoidDifference { .. }
            | K::SigmoidProduct { .. }
            | K::Ramp { .. }
            | K::Concave { .. } => all(p, finite),
            K::SShape { .. } | K::ZShape { .. } => {
                all(p, finite)?;
                let ((_, start), (name, end)) = (p.get(0), p.get(1));
                if end <= start {
                    Err((name, end, "must be greater than start"))
                } else {
                    Ok(())
                }
            }
            K::Binary { .. } | K::Constant { .. } => all(p, not_nan),
            K::Discrete { .. } | K::Linear { .. } | K::Function { .. } => Ok(()),
        }
    }
}

fn not_nan(name: &'static str, v: f64) -> Result<(), Invalid> {
    if v.is_nan() {
        Err((name, v, "must not be NaN"))
    } else {
        Ok(())
    }
}

fn finite(name: &'static str, v: f64) -> Result<(), Invalid> {
    if v.is_finite() {
        Ok(())
    } else {
        Err((name, v, "must be finite"))
    }
}

fn nonzero(name: &'static str, v: f64) -> Result<(), Invalid> {
    finite(name, v)?;
    if v == 0.0 {
        Err((name, v, "must not be 0"))
    } else {
        Ok(())
    }
}

/// `requirement` on every parameter, in order.
fn all(p: &Parameters, requirement: Requirement) -> Result<(), Invalid> {
    for (&name, &v) in p.names().iter().zip(p.values()) {
        requirement(name, v)?;
    }
    Ok(())
}

/// `requirements[k]` on parameter `k`, in order (one requirement per parameter).
fn each(p: &Parameters, requirements: &[Requirement]) -> Result<(), Invalid> {
    debug_assert_eq!(requirements.len(), p.names().len(), "{:?}", p.names());
    for ((&name, &v), requirement) in p.names().iter().zip(p.values()).zip(requirements) {
        requirement(name, v)?;
    }
    Ok(())
}

/// Each parameter at least the one before.
fn increasing(p: &Parameters) -> Result<(), Invalid> {
    let (names, vals) = (p.names(), p.values());
    for k in 1..vals.len() {
        if vals[k] < vals[k - 1] {
            return Err((names[k], vals[k], "parameters must be in increasing order"));
        }
    }
    Ok(())
}
