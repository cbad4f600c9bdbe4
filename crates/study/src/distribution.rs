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
//! Every draw is finite: a distribution that can draw a non-finite value is refused when the
//! study file is read ([`Distribution::check_finite`]), e.g. a `uniform` whose `high − low`
//! overflows, a `normal` whose `sd` is so large that `mean ± 8.6·sd` overflows, a
//! `loguniform` whose `high` is so near `f64::MAX` that `exp` of its logarithm overflows.
//!
//! On an integer scenario key (`sensing.counts_per_rev`, `simulation.output_every`,
//! `controller.gl_memory`, `simulation.integrator.substeps`, …) a `uniform`, `normal` or
//! `loguniform` draw is rounded to the nearest integer, halves away from zero
//! ([`to_integer`]), and that integer is the run's value (and its `runs.csv` field). Which
//! keys are integers the scenario parser decides ([`crate::plan::Plan`] asks it); a `choice`
//! is used as written, so its values must have the key's type.

use crate::seed::SplitMix64;
use fractrack_sim::number;
use fractrack_sim::scenario::toml_text;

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

/// The largest uniform number the draw generator gives ([`SplitMix64::next_f64`]): `1 − 2⁻⁵³`.
pub const U_MAX: f64 = 1.0 - 1.0 / (1u64 << 53) as f64;

impl Distribution {
    /// Reads a `[random]` value, `{ dist = …, … }`; the error message names what is wrong.
    pub fn from_toml(v: &toml::Value) -> Result<Distribution, String> {
        let Some(t) = v.as_table() else {
            return Err(
                "must be a table { dist = \"uniform\" | \"normal\" | \"loguniform\" | \"choice\", … }"
                    .to_owned(),
            );
        };
        let dist = match t.get("dist") {
            Some(toml::Value::String(s)) => s.as_str(),
            Some(other) => return Err(format!("dist = {}: must be a string", toml_text(other))),
            None => return Err("missing `dist`".to_owned()),
        };
        let allowed: &[&str] = match dist {
            "uniform" | "loguniform" => &["dist", "low", "high"],
            "normal" => &["dist", "mean", "sd"],
            "choice" => &["dist", "values"],
            other => {
                return Err(format!(
                    "unknown dist \"{other}\" (expected uniform, normal, loguniform, choice)"
                ));
            }
        };
        if let Some(k) = t.keys().find(|k| !allowed.contains(&k.as_str())) {
            return Err(format!(
                "unknown key `{k}` for dist \"{dist}\" (expected {})",
                allowed[1..].join(", ")
            ));
        }
        let parameter = |k: &str| -> Result<f64, String> {
            let x = match t.get(k) {
                Some(toml::Value::Float(x)) => *x,
                Some(toml::Value::Integer(i)) => *i as f64,
                Some(other) => return Err(format!("{k} = {}: must be a number", toml_text(other))),
                None => return Err(format!("missing `{k}` for dist \"{dist}\"")),
            };
            if x.is_finite() {
                Ok(x)
            } else {
                Err(format!("{k} = {}: must be finite", number(x)))
            }
        };
        match dist {
            "uniform" | "loguniform" => {
                let (low, high) = (parameter("low")?, parameter("high")?);
                if low >= high {
                    return Err(format!(
                        "low = {} ≥ high = {}: need low < high",
                        number(low),
                        number(high)
                    ));
                }
                if dist == "loguniform" {
                    if low <= 0.0 {
                        return Err(format!("low = {}: a loguniform needs 0 < low", number(low)));
                    }
                    Ok(Distribution::LogUniform { low, high })
                } else {
                    Ok(Distribution::Uniform { low, high })
                }
            }
            "normal" => {
                let (mean, sd) = (parameter("mean")?, parameter("sd")?);
                if sd < 0.0 {
                    return Err(format!("sd = {}: must be ≥ 0", number(sd)));
                }
                Ok(Distribution::Normal { mean, sd })
            }
            _ => match t.get("values") {
                Some(toml::Value::Array(values)) if !values.is_empty() => {
                    Ok(Distribution::Choice {
                        values: values.clone(),
                    })
                }
                Some(other) => Err(format!(
                    "values = {}: must be a non-empty list",
                    toml_text(other)
                )),
                None => Err("missing `values` for dist \"choice\"".to_owned()),
            },
        }
    }

    /// The draw of a `uniform`, `normal` or `loguniform` from the uniforms `u1` (and `u2`, the
    /// normal's second); `None` for a `choice`.
    fn continuous(&self, u1: f64, u2: f64) -> Option<f64> {
        match self {
            Self::Uniform { low, high } => Some(low + (high - low) * u1),
            Self::Normal { mean, sd } => {
                let radius = (-2.0 * (1.0 - u1).ln()).sqrt();
                Some(mean + sd * radius * (core::f64::consts::TAU * u2).cos())
            }
            Self::LogUniform { low, high } => {
                let (a, b) = (low.ln(), high.ln());
                Some((a + (b - a) * u1).exp())
            }
            Self::Choice { .. } => None,
        }
    }

    /// Whether every draw is finite: each draw is monotone in its uniforms, so the draws at
    /// the generator's extremes (`u = 0` and [`U_MAX`], and `cos(2πu₂) = ±1` for a normal)
    /// bound them all. The error says which draw is not finite and what to change.
    pub fn check_finite(&self) -> Result<(), String> {
        for (u1, u2) in [(0.0, 0.0), (0.0, 0.5), (U_MAX, 0.0), (U_MAX, 0.5)] {
            let Some(x) = self.continuous(u1, u2) else {
                return Ok(());
            };
            if !x.is_finite() {
                return Err(match self {
                    Self::Uniform { .. } => format!(
                        "high − low overflows: the draws low + (high − low)·u would be {} \
                         (every run would fail); narrow the range",
                        fractrack_sim::number(x)
                    ),
                    Self::Normal { .. } => format!(
                        "the draws mean + sd·√(−2 ln(1 − u₁))·cos(2πu₂) reach {} (mean ± \
                         8.6·sd overflows; every run would fail); lower sd",
                        fractrack_sim::number(x)
                    ),
                    _ => format!(
                        "the draws exp(U(ln low, ln high)) reach {} (every run would fail); \
                         lower high",
                        fractrack_sim::number(x)
                    ),
                });
            }
        }
        Ok(())
    }

    /// Draws one value (consuming the table's number of uniforms from `rng`).
    pub fn draw(&self, rng: &mut SplitMix64) -> toml::Value {
        match self {
            Self::Uniform { .. } | Self::LogUniform { .. } => {
                let u = rng.next_f64();
                toml::Value::Float(self.continuous(u, 0.0).unwrap_or(f64::NAN))
            }
            Self::Normal { .. } => {
                let (u1, u2) = (rng.next_f64(), rng.next_f64());
                toml::Value::Float(self.continuous(u1, u2).unwrap_or(f64::NAN))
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
    fn draws_that_cannot_be_finite_are_refused() {
        let uniform = |low, high| Distribution::Uniform { low, high };
        let e = uniform(-1.7e308, 1.7e308).check_finite().unwrap_err();
        assert!(e.starts_with("high − low overflows"), "{e}");
        assert!(uniform(-8e307, 8e307).check_finite().is_ok());
        assert!(uniform(0.9, 1.1).check_finite().is_ok());
        let normal = |mean, sd| Distribution::Normal { mean, sd };
        let e = normal(0.0, 1e308).check_finite().unwrap_err();
        assert!(e.contains("lower sd"), "{e}");
        assert!(normal(1.79e308, 1e307).check_finite().is_err());
        assert!(normal(1e308, 1e306).check_finite().is_ok());
        assert!(normal(0.0, 1e307).check_finite().is_ok());
        assert!(normal(0.0, 0.0).check_finite().is_ok());
        let log = |low, high| Distribution::LogUniform { low, high };
        // exp(ln high) with high ≤ f64::MAX stays finite: a loguniform always draws finite
        assert!(log(5e-324, f64::MAX).check_finite().is_ok());
        assert!(log(250.0, 1000.0).check_finite().is_ok());
        let choice = Distribution::Choice {
            values: vec![toml::Value::Float(1.0)],
        };
        assert!(choice.check_finite().is_ok());
        // the extremes bound every draw: the largest uniform gives a draw below high
        let d = uniform(-8e307, 8e307);
        let top = d.continuous(U_MAX, 0.0).unwrap();
        assert!(top.is_finite() && top < 8e307, "{top}");
    }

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
