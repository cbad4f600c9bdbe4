//! The distributions of a study's `[random]` keys (docs/studies.md §1), each drawn from the
//! replicate's [`SplitMix64`] with a fixed number of uniform numbers `u ∈ [0, 1)`
//! ([`SplitMix64::next_f64`]):
//!
//! | `dist`       | parameters            | draw                                                   | uniforms |
//! |--------------|-----------------------|--------------------------------------------------------|----------|
//! | `uniform`    | `low < high`          | `low + (high − low)·u`                                 | 1        |
//! | `normal`     | `mean`, `sd ≥ 0`      | `mean + sd·√(−2 ln(1 − u₁))·cos(2π u₂)` (Box–Muller)   | 2        |
//! | `loguniform` | `0 < low < high`      | `exp(ln low + (ln high − ln low)·u)`                   | 1        |
//! | `choice`     | `values` (non-empty)  | `values[⌊u·len⌋]`                                      | 1        |
//!
//! On an integer scenario key (`sensing.counts_per_rev`, `simulation.output_every`,
//! `controller.gl_memory`, `simulation.integrator.substeps`, …) a `uniform`, `normal` or
//! `loguniform` draw is rounded to the nearest integer, halves away from zero
//! ([`to_integer`]), and that integer is the run's value (and its `runs.csv` field). Which
//! keys are integers the scenario parser decides ([`crate::plan::Plan`] asks it); a `choice`
//! is used as written, so its values must have the key's type.

use crate::seed::SplitMix64;

/// One `[random]` distribution.
#[derive(Debug, Clone, PartialEq)]
pub enum Distribution {
    /// uniform on `[low, high)`
    Uniform {
        /// lower bound
        low: f64,
        /// upper bound (`> low`)
        high: f64,
    },
    /// normal with mean and standard deviation
    Normal {
        /// mean
        mean: f64,
        /// standard deviation (`≥ 0`)
        sd: f64,
    },
    /// `exp` of a uniform on `[ln low, ln high)`
    LogUniform {
        /// lower bound (`> 0`)
        low: f64,
        /// upper bound (`> low`)
        high: f64,
    },
    /// one of the values, each with probability `1/len`
    Choice {
        /// the values (non-empty), any TOML values
        values: Vec<toml::Value>,
    },
}

impl Distribution {
    /// Draws one value (consuming the table's number of uniforms from `rng`).
    pub fn draw(&self, rng: &mut SplitMix64) -> toml::Value {
        match self {
            Self::Uniform { low, high } => toml::Value::Float(low + (high - low) * rng.next_f64()),
            Self::Normal { mean, sd } => {
                let (u1, u2) = (rng.next_f64(), rng.next_f64());
                let radius = (-2.0 * (1.0 - u1).ln()).sqrt();
                toml::Value::Float(mean + sd * radius * (core::f64::consts::TAU * u2).cos())
            }
            Self::LogUniform { low, high } => {
                let (a, b) = (low.ln(), high.ln());
                toml::Value::Float((a + (b - a) * rng.next_f64()).exp())
            }
            Self::Choice { values } => {
                let u = rng.next_f64();
                let i = (u * values.len() as f64) as usize;
                // u < 1, so i < len; an empty list (which a study file cannot give) draws NaN
                values
                    .get(i.min(values.len().saturating_sub(1)))
                    .cloned()
                    .unwrap_or(toml::Value::Float(f64::NAN))
            }
        }
    }
}

/// A drawn float rounded to the nearest integer, halves away from zero (`f64::round`), for an
/// integer scenario key; a value that is not a float, or whose rounding is not an `i64` (NaN,
/// ±inf, |x| ≥ 2⁶³), is returned as it is (the scenario parser then refuses it, naming the
/// key, and the run is `failed`).
pub fn to_integer(v: toml::Value) -> toml::Value {
    match v {
        toml::Value::Float(x) => {
            let r = x.round();
            // -2⁶³ ≤ r < 2⁶³ is exactly the range of i64 (2⁶³ itself is not an i64)
            if (-9_223_372_036_854_775_808.0..9_223_372_036_854_775_808.0).contains(&r) {
                toml::Value::Integer(r as i64)
            } else {
                toml::Value::Float(x)
            }
        }
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integer_rounding_is_to_nearest_halves_away_from_zero() {
        let f = toml::Value::Float;
        let i = toml::Value::Integer;
        assert_eq!(to_integer(f(2.5)), i(3));
        assert_eq!(to_integer(f(-2.5)), i(-3));
        assert_eq!(to_integer(f(1023.49)), i(1023));
        assert_eq!(to_integer(f(0.4)), i(0));
        assert_eq!(to_integer(f(9.3e18)), f(9.3e18));
        assert!(matches!(to_integer(f(f64::NAN)), toml::Value::Float(x) if x.is_nan()));
        assert_eq!(to_integer(i(7)), i(7));
    }
}
