//! How every error message of the workspace writes a number it echoes: the shortest text that
//! reads back to the same `f64`, in a form a person can read at any magnitude.
//!
//! Rust's `{}` on an `f64` is shortest-round-trip but never uses an exponent (`1e308` prints
//! as a 1 and 308 zeros, `5e-324` as 323 zeros after the point); `{:e}` always does (`0.1`
//! prints as `1e-1`). [`number`] takes the plain form for `1e-4 ≤ |x| < 1e15` and zero, the
//! exponent form otherwise, and the TOML spellings `nan`, `inf`, `-inf` — so that a number
//! echoed from a scenario file can be pasted back into one:
//!
//! | value      | written    |
//! |------------|------------|
//! | `0.1`      | `0.1`      |
//! | `123456.0` | `123456`   |
//! | `-0.0`     | `-0`       |
//! | `1e308`    | `1e308`    |
//! | `5e-324`   | `5e-324`   |
//! | `1.5e-7`   | `1.5e-7`   |
//! | NaN        | `nan`      |
//! | −∞         | `-inf`     |

use core::fmt;

/// An `f64` as error messages write it ([`number`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number(pub f64);

/// `x` as error messages write it: shortest round-trip text, plain for `1e-4 ≤ |x| < 1e15`
/// and zero, with an exponent otherwise; `nan`, `inf`, `-inf` (see the module docs).
pub fn number(x: f64) -> Number {
    Number(x)
}

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x.is_nan() {
            f.write_str("nan")
        } else if x.is_infinite() {
            f.write_str(if x > 0.0 { "inf" } else { "-inf" })
        } else if x == 0.0 || (1e-4..1e15).contains(&x.abs()) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::format;
    use std::string::ToString;

    #[test]
    fn shortest_text_at_every_magnitude() {
        let cases = [
            (1e308, "1e308"),
            (5e-324, "5e-324"),
            (-0.0, "-0"),
            (0.0, "0"),
            (f64::NAN, "nan"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
            (0.1, "0.1"),
            (123456.0, "123456"),
            (1e-4, "0.0001"),
            (9.99e-5, "9.99e-5"),
            (1e15, "1e15"),
            (999999999999999.0, "999999999999999"),
            (-2.5e-7, "-2.5e-7"),
            (f64::MAX, "1.7976931348623157e308"),
        ];
        for (x, text) in cases {
            assert_eq!(number(x).to_string(), text, "{x:?}");
        }
    }

    #[test]
    fn reads_back_to_the_same_bits() {
        let mut x = 5e-324_f64;
        while x.is_finite() {
            for v in [x, -x, x * 1.000_000_1] {
                let text = format!("{}", number(v));
                assert_eq!(
                    text.parse::<f64>().unwrap().to_bits(),
                    v.to_bits(),
                    "{text}"
                );
            }
            x *= 7.3;
        }
    }
}
