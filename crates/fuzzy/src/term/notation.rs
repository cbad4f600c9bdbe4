//! fuzzylite's notation of a term: its class name and numeric parameters, in the order of
//! the kinds' table (see `kind.rs`).

use alloc::string::ToString;
use alloc::vec::Vec;

use crate::error::FuzzyError;
use crate::term::{Term, TermKind};

impl TermKind {
    /// The numeric parameters in fuzzylite's order (without height). `Discrete` gives
    /// `x1 y1 x2 y2 …`; `Function` gives none (see [`Formula::text`](crate::Formula::text)).
    pub fn parameters(&self) -> Vec<f64> {
        match self {
            TermKind::Discrete { points } => points.iter().flat_map(|&(x, y)| [x, y]).collect(),
            TermKind::Linear { coefficients } => coefficients.clone(),
            TermKind::Function { .. } => Vec::new(),
            kind => kind
                .fixed_parameters()
                .map_or_else(Vec::new, |p| p.values().to_vec()),
        }
    }
}

/// fuzzylite's accepted numbers of parameters for a kind of `n`, with an optional trailing
/// height when `height`.
fn expected_count(n: usize, height: bool) -> &'static str {
    match (n, height) {
        (1, true) => "1, or 2 with height",
        (2, true) => "2, or 3 with height",
        (3, true) => "3, or 4 with height",
        (4, true) => "4, or 5 with height",
        (1, false) => "1",
        (2, false) => "2",
        (3, false) => "3",
        (4, false) => "4",
        _ => "as many as the kind has",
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
        let count_error = |expected| FuzzyError::ParameterCount {
            kind: class.to_string(),
            expected,
            found: p.len(),
        };
        let (kind, height) = match class {
            "Discrete" => {
                if p.is_empty() || p.len() % 2 != 0 {
                    return Err(count_error("an even number (x y pairs), at least 2"));
                }
                let points = p.chunks_exact(2).map(|c| (c[0], c[1])).collect();
                (TermKind::Discrete { points }, 1.0)
            }
            "Linear" => (
                TermKind::Linear {
                    coefficients: p.to_vec(),
                },
                1.0,
            ),
            _ => {
                let Some((kind, n)) = TermKind::from_fixed(class, p) else {
                    return Err(FuzzyError::UnknownName {
                        what: "term kind",
                        name: class.to_string(),
                    });
                };
                // shapes take an optional height after their parameters; `Constant` does not
                let with_height = !kind.is_takagi_sugeno();
                let height = match p.get(n) {
                    None if p.len() == n => 1.0,
                    Some(&h) if with_height && p.len() == n + 1 => h,
                    _ => return Err(count_error(expected_count(n, with_height))),
                };
                (kind, height)
            }
        };
        Ok(Term {
            name: name.to_string(),
            height,
            kind,
        })
    }
}
