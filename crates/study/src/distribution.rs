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
