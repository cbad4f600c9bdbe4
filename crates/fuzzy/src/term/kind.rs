//! The kinds of terms, declared by one table that names each kind's numeric parameters once,
//! in fuzzylite's order; their classification.
//!
//! `term_kinds!` makes from that table the enum's variants (the fields in that order), the
//! class names (the variants' names), the parameters' names and values in that order
//! (`TermKind::fixed_parameters`, behind [`TermKind::parameters`] and [`TermKind::check`]) and
//! the construction from a list of parameters (`TermKind::from_fixed`, behind
//! [`Term::from_fuzzylite`](crate::Term::from_fuzzylite)). A new kind, or a change of order,
//! is written in the table only.

use alloc::vec::Vec;

use crate::formula::Formula;

/// Declares [`TermKind`] from its table: first the kinds with a fixed number of numeric
/// parameters, each with the names of its `f64` fields in fuzzylite's order, then (after `;`)
/// the other kinds with their typed fields.
macro_rules! term_kinds {
    (
        $(#[$attr:meta])*
        pub enum TermKind {
            $(
                $(#[$fixed_attr:meta])*
                $Fixed:ident { $($p:ident),+ $(,)? },
            )+
            ;
            $(
                $(#[$other_attr:meta])*
                $Other:ident { $($field:ident: $ty:ty),+ $(,)? },
            )+
        }
    ) => {
        $(#[$attr])*
        pub enum TermKind {
            $( $(#[$fixed_attr])* $Fixed { $($p: f64),+ }, )+
            $( $(#[$other_attr])* $Other { $($field: $ty),+ }, )+
        }

        impl TermKind {
            /// fuzzylite's class name, e.g. `"Triangle"`.
            pub fn fuzzylite_name(&self) -> &'static str {
                match self {
                    $( TermKind::$Fixed { .. } => stringify!($Fixed), )+
                    $( TermKind::$Other { .. } => stringify!($Other), )+
                }
            }

            /// The names and values of the numeric parameters in fuzzylite's order, for the
            /// kinds with a fixed number of them (`None` for the others).
            pub(crate) fn fixed_parameters(&self) -> Option<Parameters> {
                match *self {
                    $(
                        TermKind::$Fixed { $($p),+ } => {
                            Some(Parameters::new(&[$(stringify!($p)),+], [$($p),+]))
                        }
                    )+
                    _ => None,
                }
            }

            /// The kind of fuzzylite class `class`, of those with a fixed number `n` of numeric
            /// parameters, made from the first `n` values of `p` (0 for missing ones: the
            /// caller checks the count), and `n`; `None` for other classes.
            pub(crate) fn from_fixed(class: &str, p: &[f64]) -> Option<(TermKind, usize)> {
                let mut values = p.iter().copied();
                match class {
                    $(
                        stringify!($Fixed) => Some((
                            // (fields are evaluated in the order written: fuzzylite's)
                            TermKind::$Fixed { $($p: values.next().unwrap_or(0.0)),+ },
                            [$(stringify!($p)),+].len(),
                        )),
                    )+
                    _ => None,
                }
            }
        }
    };
}

term_kinds! {
    /// The shape of a term and its parameters (see the [module docs](crate::term) for the
    /// formulas).
    #[derive(Debug, Clone, PartialEq)]
    #[allow(missing_docs)] // field names are fuzzylite's parameter names, documented in the table
    pub enum TermKind {
        // a fixed number of numeric parameters, in fuzzylite's order
        Triangle { a, b, c },
        Trapezoid { a, b, c, d },
        Rectangle { start, end },
        Gaussian { mean, sd },
        GaussianProduct { mean_a, sd_a, mean_b, sd_b },
        Bell { center, width, slope },
        Sigmoid { inflection, slope },
        SigmoidDifference { left, rising, falling, right },
        SigmoidProduct { left, rising, falling, right },
        Ramp { start, end },
        SShape { start, end },
        ZShape { start, end },
        PiShape { bottom_left, top_left, top_right, bottom_right },
        Spike { center, width },
        Cosine { center, width },
        Concave { inflection, end },
        Binary { start, direction },
        Constant { value },
        ;
        // the others
        /// Points `(x, y)` sorted by `x`.
        Discrete { points: Vec<(f64, f64)> },
        /// One coefficient per input variable, optionally followed by a constant.
        Linear { coefficients: Vec<f64> },
        Function { formula: Formula },
    }
}

/// The most numeric parameters a kind with a fixed number of them has.
const MAX_PARAMETERS: usize = 4;

/// The numeric parameters of a kind with a fixed number of them: their names (the kind's
/// fields) and values, in fuzzylite's order.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Parameters {
    names: &'static [&'static str],
    /// the values, then zeros
    values: [f64; MAX_PARAMETERS],
}

impl Parameters {
    fn new<const N: usize>(names: &'static [&'static str; N], values: [f64; N]) -> Parameters {
        const { assert!(N <= MAX_PARAMETERS, "raise MAX_PARAMETERS") };
        let mut all = [0.0; MAX_PARAMETERS];
        all[..N].copy_from_slice(&values);
        Parameters { names, values: all }
    }

    /// The names, in fuzzylite's order.
    pub(crate) fn names(&self) -> &'static [&'static str] {
        self.names
    }

    /// The values, in fuzzylite's order.
    pub(crate) fn values(&self) -> &[f64] {
        &self.values[..self.names.len()]
    }

    /// The name and value of parameter `k` (in fuzzylite's order; `k` below their number).
    pub(crate) fn get(&self, k: usize) -> (&'static str, f64) {
        (self.names[k], self.values[k])
    }
}

impl TermKind {
    /// Whether the kind is a Takagi–Sugeno output kind (`Constant`, `Linear`, `Function`),
    /// which fuzzylite's `Automatic` weighted defuzzifiers treat as Takagi–Sugeno.
    pub fn is_takagi_sugeno(&self) -> bool {
        matches!(
            self,
            TermKind::Constant { .. } | TermKind::Linear { .. } | TermKind::Function { .. }
        )
    }

    /// Whether the shape is monotonic (invertible for Tsukamoto inference).
    pub fn is_monotonic(&self) -> bool {
        matches!(
            self,
            TermKind::Ramp { .. }
                | TermKind::Sigmoid { .. }
                | TermKind::SShape { .. }
                | TermKind::ZShape { .. }
                | TermKind::Concave { .. }
        )
    }

    /// Whether the shape is piecewise linear between the points of [`TermKind::breakpoints`]
    /// (jumps allowed at those points), so that integrals over it have a closed form.
    pub fn is_piecewise_linear(&self) -> bool {
        matches!(
            self,
            TermKind::Triangle { .. }
                | TermKind::Trapezoid { .. }
                | TermKind::Rectangle { .. }
                | TermKind::Ramp { .. }
                | TermKind::Binary { .. }
                | TermKind::Discrete { .. }
                | TermKind::Constant { .. }
        )
    }
}
