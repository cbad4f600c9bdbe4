//! The crate's error type: every parameter is checked when an operator is built, and a bad
//! one is reported with its name and value, so that the step loop itself cannot fail.

use crate::number::number;

/// A configuration error of a fractional operator, the FOPIDF law or the integer-order PID.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum FracError {
    /// A fractional order outside (0, 1] or not finite.
    #[error("order `{name}` = {} must lie in (0, 1]", number(*.value))]
    InvalidOrder {
        /// name of the order (`lambda`, `mu`, `lambda_f`, `order`)
        name: &'static str,
        /// the rejected value
        value: f64,
    },
    /// A real parameter that must be finite and strictly positive (N, dt, horizon, band edge).
    #[error("parameter `{name}` = {} must be finite and > 0", number(*.value))]
    NotPositive {
        /// name of the parameter
        name: &'static str,
        /// the rejected value
        value: f64,
    },
    /// A real parameter that must be finite (gains, input-independent constants).
    #[error("parameter `{name}` = {} must be finite", number(*.value))]
    NotFinite {
        /// name of the parameter
        name: &'static str,
        /// the rejected value
        value: f64,
    },
    /// Two parameters in the wrong order (e.g. Oustaloup band `low` ≥ `high`, horizon < dt).
    #[error(
        "parameter `{name}` = {} must be greater than `{other}` = {}",
        number(*.value),
        number(*.other_value)
    )]
    NotGreater {
        /// name of the parameter that must be the larger
        name: &'static str,
        /// its value
        value: f64,
        /// name of the parameter it is compared with
        other: &'static str,
        /// that parameter's value
        other_value: f64,
    },
    /// An integer parameter outside its allowed range (Oustaloup order, GL memory length).
    #[error("parameter `{name}` = {value} must lie in [{min}, {max}]")]
    InvalidCount {
        /// name of the parameter
        name: &'static str,
        /// the rejected value
        value: usize,
        /// smallest allowed value
        min: usize,
        /// largest allowed value
        max: usize,
    },
    /// The parameters are valid but the method's coefficients overflow double precision
    /// (e.g. an extreme sampling period or filter coefficient).
    #[error(
        "method `{method}` cannot represent this operator at dt = {} s (coefficients overflow)",
        number(*.dt)
    )]
    Unrepresentable {
        /// the method
        method: &'static str,
        /// the sampling period, s
        dt: f64,
    },
    /// The discretised operator is unstable at this sampling period: its step response grows
    /// without bound (an Oustaloup filter loop whose band's upper edge is too fast for dt).
    #[error(
        "method `{method}` is unstable for this operator at dt = {} s (its step response \
         grows past {} within {steps} steps): lower the band's upper edge \
         `oustaloup_high` well below 1/dt, sample faster, or use the default method `soe`",
        number(*.dt),
        number(*.bound)
    )]
    Unstable {
        /// the method
        method: &'static str,
        /// the sampling period, s
        dt: f64,
        /// the bound the step response passed
        bound: f64,
        /// the steps it took
        steps: usize,
    },
    /// The method needs a cargo feature that this build does not have.
    #[error("method `{method}` needs the `{feature}` cargo feature of fractrack-fractional")]
    Unavailable {
        /// the method that was asked for
        method: &'static str,
        /// the missing feature
        feature: &'static str,
    },
}

/// Checks that a fractional order lies in (0, 1].
pub(crate) fn check_order(name: &'static str, value: f64) -> Result<f64, FracError> {
    if value.is_finite() && value > 0.0 && value <= 1.0 {
        Ok(value)
    } else {
        Err(FracError::InvalidOrder { name, value })
    }
}

/// Checks that a parameter is finite and > 0.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<f64, FracError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(FracError::NotPositive { name, value })
    }
}

/// Checks that a parameter is finite.
pub(crate) fn check_finite(name: &'static str, value: f64) -> Result<f64, FracError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FracError::NotFinite { name, value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_outside_the_unit_interval_are_rejected() {
        assert!(check_order("mu", 1.0).is_ok());
        assert!(check_order("mu", 1e-9).is_ok());
        for v in [0.0, -0.5, 1.0000001, f64::NAN, f64::INFINITY] {
            let err = check_order("mu", v).unwrap_err();
            assert!(matches!(err, FracError::InvalidOrder { name: "mu", .. }));
        }
    }

    #[test]
    fn positive_and_finite_checks_name_the_parameter() {
        assert_eq!(
            check_positive("n", 0.0),
            Err(FracError::NotPositive {
                name: "n",
                value: 0.0
            })
        );
        assert!(check_positive("n", f64::INFINITY).is_err());
        assert!(check_finite("kp", f64::NAN).is_err());
        assert_eq!(check_finite("kp", -3.0), Ok(-3.0));
    }
}
