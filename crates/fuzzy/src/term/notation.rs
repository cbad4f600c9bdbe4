//! fuzzylite's notation of a term: its class name and numeric parameters.

use alloc::string::ToString;
use alloc::vec::Vec;

use crate::error::FuzzyError;
use crate::term::{Term, TermKind};

impl TermKind {
    /// fuzzylite's class name, e.g. `"Triangle"`.
    pub fn fuzzylite_name(&self) -> &'static str {
        match self {
            TermKind::Triangle { .. } => "Triangle",
            TermKind::Trapezoid { .. } => "Trapezoid",
            TermKind::Rectangle { .. } => "Rectangle",
            TermKind::Gaussian { .. } => "Gaussian",
            TermKind::GaussianProduct { .. } => "GaussianProduct",
            TermKind::Bell { .. } => "Bell",
            TermKind::Sigmoid { .. } => "Sigmoid",
            TermKind::SigmoidDifference { .. } => "SigmoidDifference",
            TermKind::SigmoidProduct { .. } => "SigmoidProduct",
            TermKind::Ramp { .. } => "Ramp",
            TermKind::SShape { .. } => "SShape",
            TermKind::ZShape { .. } => "ZShape",
            TermKind::PiShape { .. } => "PiShape",
            TermKind::Spike { .. } => "Spike",
            TermKind::Cosine { .. } => "Cosine",
            TermKind::Concave { .. } => "Concave",
            TermKind::Binary { .. } => "Binary",
            TermKind::Discrete { .. } => "Discrete",
            TermKind::Constant { .. } => "Constant",
            TermKind::Linear { .. } => "Linear",
            TermKind::Function { .. } => "Function",
        }
    }

    /// The numeric parameters in fuzzylite's order (without height). `Discrete` gives
    /// `x1 y1 x2 y2 …`; `Function` gives none (see [`Formula::text`](crate::Formula::text)).
    pub fn parameters(&self) -> Vec<f64> {
        match *self {
            TermKind::Triangle { a, b, c } => alloc::vec![a, b, c],
            TermKind::Trapezoid { a, b, c, d } => alloc::vec![a, b, c, d],
            TermKind::Rectangle { start, end }
            | TermKind::Ramp { start, end }
            | TermKind::SShape { start, end }
            | TermKind::ZShape { start, end } => alloc::vec![start, end],
            TermKind::Gaussian { mean, sd } => alloc::vec![mean, sd],
            TermKind::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => alloc::vec![mean_a, sd_a, mean_b, sd_b],
            TermKind::Bell {
                center,
                width,
                slope,
            } => alloc::vec![center, width, slope],
            TermKind::Sigmoid { inflection, slope } => alloc::vec![inflection, slope],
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
            } => alloc::vec![left, rising, falling, right],
            TermKind::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => alloc::vec![bottom_left, top_left, top_right, bottom_right],
            TermKind::Spike { center, width } | TermKind::Cosine { center, width } => {
                alloc::vec![center, width]
            }
            TermKind::Concave { inflection, end } => alloc::vec![inflection, end],
            TermKind::Binary { start, direction } => alloc::vec![start, direction],
            TermKind::Discrete { ref points } => points.iter().flat_map(|&(x, y)| [x, y]).collect(),
            TermKind::Constant { value } => alloc::vec![value],
            TermKind::Linear { ref coefficients } => coefficients.clone(),
            TermKind::Function { .. } => Vec::new(),
        }
    }
}

impl Term {
    /// Builds a term from fuzzylite's notation: class name and numeric parameters (an extra
    /// trailing parameter is the height, except for `Discrete`, `Linear` and `Constant`).
    /// `Function` terms are built with [`TermKind::Function`] and [`Formula::parse`](crate::Formula::parse).
    ///
    /// # Example
    /// ```
    /// use fractrack_fuzzy::{Term, TermKind};
    /// let t = Term::from_fuzzylite("low", "Triangle", &[0.0, 0.25, 0.5, 0.8]).unwrap();
    /// assert_eq!(t.kind, TermKind::Triangle { a: 0.0, b: 0.25, c: 0.5 });
    /// assert_eq!(t.height, 0.8);
    /// ```
    pub fn from_fuzzylite(name: &str, class: &str, p: &[f64]) -> Result<Term, FuzzyError> {
        let count = |n: usize, expected: &'static str| -> Result<f64, FuzzyError> {
            if p.len() == n {
                Ok(1.0)
            } else if p.len() == n + 1 {
                Ok(p[n])
            } else {
                Err(FuzzyError::ParameterCount {
                    kind: class.to_string(),
                    expected,
                    found: p.len(),
                })
            }
        };
        let (kind, height) = match class {
            "Triangle" => (
                TermKind::Triangle {
                    a: *p.first().unwrap_or(&0.0),
                    b: *p.get(1).unwrap_or(&0.0),
                    c: *p.get(2).unwrap_or(&0.0),
                },
                count(3, "3, or 4 with height")?,
            ),
            "Trapezoid" => {
                let h = count(4, "4, or 5 with height")?;
                (
                    TermKind::Trapezoid {
                        a: p[0],
                        b: p[1],
                        c: p[2],
                        d: p[3],
                    },
                    h,
                )
            }
            "Rectangle" | "Ramp" | "SShape" | "ZShape" | "Spike" | "Cosine" | "Concave"
            | "Binary" | "Gaussian" | "Sigmoid" => {
                let h = count(2, "2, or 3 with height")?;
                let (x, y) = (p[0], p[1]);
                let k = match class {
                    "Rectangle" => TermKind::Rectangle { start: x, end: y },
                    "Ramp" => TermKind::Ramp { start: x, end: y },
                    "SShape" => TermKind::SShape { start: x, end: y },
                    "ZShape" => TermKind::ZShape { start: x, end: y },
                    "Spike" => TermKind::Spike {
                        center: x,
                        width: y,
                    },
                    "Cosine" => TermKind::Cosine {
                        center: x,
                        width: y,
                    },
                    "Concave" => TermKind::Concave {
                        inflection: x,
                        end: y,
                    },
                    "Binary" => TermKind::Binary {
                        start: x,
                        direction: y,
                    },
                    "Gaussian" => TermKind::Gaussian { mean: x, sd: y },
                    _ => TermKind::Sigmoid {
                        inflection: x,
                        slope: y,
                    },
                };
                (k, h)
            }
            "Bell" => {
                let h = count(3, "3, or 4 with height")?;
                (
                    TermKind::Bell {
                        center: p[0],
                        width: p[1],
                        slope: p[2],
                    },
                    h,
                )
            }
            "GaussianProduct" | "SigmoidDifference" | "SigmoidProduct" | "PiShape" => {
                let h = count(4, "4, or 5 with height")?;
                let k = match class {
                    "GaussianProduct" => TermKind::GaussianProduct {
                        mean_a: p[0],
                        sd_a: p[1],
                        mean_b: p[2],
                        sd_b: p[3],
                    },
                    "SigmoidDifference" => TermKind::SigmoidDifference {
                        left: p[0],
                        rising: p[1],
                        falling: p[2],
                        right: p[3],
                    },
                    "SigmoidProduct" => TermKind::SigmoidProduct {
                        left: p[0],
                        rising: p[1],
                        falling: p[2],
                        right: p[3],
                    },
                    _ => TermKind::PiShape {
                        bottom_left: p[0],
                        top_left: p[1],
                        top_right: p[2],
                        bottom_right: p[3],
                    },
                };
                (k, h)
            }
            "Discrete" => {
                if p.is_empty() || p.len() % 2 != 0 {
                    return Err(FuzzyError::ParameterCount {
                        kind: class.to_string(),
                        expected: "an even number (x y pairs), at least 2",
                        found: p.len(),
                    });
                }
                let points = p.chunks_exact(2).map(|c| (c[0], c[1])).collect();
                (TermKind::Discrete { points }, 1.0)
            }
            "Constant" => {
                count(1, "1")?;
                if p.len() != 1 {
                    return Err(FuzzyError::ParameterCount {
                        kind: class.to_string(),
                        expected: "1",
                        found: p.len(),
                    });
                }
                (TermKind::Constant { value: p[0] }, 1.0)
            }
            "Linear" => (
                TermKind::Linear {
                    coefficients: p.to_vec(),
                },
                1.0,
            ),
            _ => {
                return Err(FuzzyError::UnknownName {
                    what: "term kind",
                    name: class.to_string(),
                });
            }
        };
        Ok(Term {
            name: name.to_string(),
            height,
            kind,
        })
    }
}
