//! How a fuzzy output becomes a number: [`Defuzzifier`].
//!
//! The algorithms are in the crate-private `defuzz` module; this is the description an engine carries.

use alloc::string::ToString;

use crate::error::FuzzyError;

/// How an integral defuzzifier evaluates its integrals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Integration {
    /// Exact: closed form on piecewise-linear aggregated sets, adaptive Gauss–Kronrod
    /// (1e-12 relative) otherwise. The default for the centroid.
    Exact,
    /// fuzzylite's midpoint rule: `resolution` samples at `min + (i + ½)·dx`,
    /// `dx = (max − min)/resolution`.
    Midpoint,
    /// MATLAB's rule: `resolution` equally spaced samples including both ends (101 in MATLAB).
    Endpoints,
}

/// Whether a weighted defuzzifier treats its terms as Takagi–Sugeno or Tsukamoto.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum WeightedKind {
    /// Infer from the first activated term: `Constant`/`Linear`/`Function` → Takagi–Sugeno,
    /// otherwise Tsukamoto (fuzzylite's `Automatic`).
    Automatic,
    /// `z = term(w)`: the constant, the linear combination, the function.
    TakagiSugeno,
    /// `z = term⁻¹(w)` for monotonic terms (fuzzylite's `tsukamoto`).
    Tsukamoto,
}

impl WeightedKind {
    /// fuzzylite's name: `Automatic`, `TakagiSugeno`, `Tsukamoto`.
    pub fn name(self) -> &'static str {
        match self {
            WeightedKind::Automatic => "Automatic",
            WeightedKind::TakagiSugeno => "TakagiSugeno",
            WeightedKind::Tsukamoto => "Tsukamoto",
        }
    }

    /// Parses fuzzylite's name.
    pub fn from_name(name: &str) -> Option<WeightedKind> {
        [
            WeightedKind::Automatic,
            WeightedKind::TakagiSugeno,
            WeightedKind::Tsukamoto,
        ]
        .into_iter()
        .find(|k| k.name() == name)
    }
}

/// What an integral defuzzifier computes from the aggregated fuzzy set `μ` over the output
/// range.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum IntegralRule {
    /// `∫x·μ(x)dx / ∫μ(x)dx` over the output range.
    Centroid,
    /// The abscissa that splits the area in two halves: exact (the piecewise closed forms of
    /// the centroid, then the quadratic on the piece that holds half the area), or sampled
    /// like fuzzylite (the default of [`Defuzzifier::from_fuzzylite`]) or MATLAB.
    Bisector,
    /// Smallest abscissa of the maximum membership (sampled only).
    SmallestOfMaximum,
    /// Mean of the smallest and largest abscissae of the maximum, first plateau (sampled
    /// only).
    MeanOfMaximum,
    /// Largest abscissa of the maximum membership (sampled only).
    LargestOfMaximum,
}

impl IntegralRule {
    /// All five, in fuzzylite's order.
    pub const ALL: [IntegralRule; 5] = [
        IntegralRule::Centroid,
        IntegralRule::Bisector,
        IntegralRule::SmallestOfMaximum,
        IntegralRule::MeanOfMaximum,
        IntegralRule::LargestOfMaximum,
    ];

    /// fuzzylite's class name (`Centroid`, `Bisector`, `SmallestOfMaximum`, …).
    pub fn fuzzylite_name(self) -> &'static str {
        match self {
            IntegralRule::Centroid => "Centroid",
            IntegralRule::Bisector => "Bisector",
            IntegralRule::SmallestOfMaximum => "SmallestOfMaximum",
            IntegralRule::MeanOfMaximum => "MeanOfMaximum",
            IntegralRule::LargestOfMaximum => "LargestOfMaximum",
        }
    }

    /// The rule called `name` by fuzzylite.
    pub fn from_fuzzylite_name(name: &str) -> Option<IntegralRule> {
        IntegralRule::ALL
            .into_iter()
            .find(|r| r.fuzzylite_name() == name)
    }

    /// Whether the rule can be computed exactly ([`Integration::Exact`]): the centroid and
    /// the bisector.
    pub fn has_exact(self) -> bool {
        matches!(self, IntegralRule::Centroid | IntegralRule::Bisector)
    }
}

/// A defuzzifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Defuzzifier {
    /// An integral defuzzifier (Mamdani): `rule` over the output range.
    Integral {
        /// what is computed
        rule: IntegralRule,
        /// samples for the sampled integrations (fuzzylite's resolution; kept for writers
        /// with the exact one)
        resolution: usize,
        /// how to integrate or search (the maxima: sampled only, [`Integration::Midpoint`]
        /// or `Endpoints`)
        integration: Integration,
    },
    /// `Σ wᵢ·zᵢ / Σ wᵢ` over the activations (Takagi–Sugeno, Tsukamoto): each fired
    /// conclusion counts on its own, as in fuzzylite 6 (a term fired by two rules counts
    /// twice; the aggregation operator is not applied).
    WeightedAverage(WeightedKind),
    /// `Σ wᵢ·zᵢ` over the activations.
    WeightedSum(WeightedKind),
}

/// fuzzylite's default resolution of integral defuzzifiers.
pub const DEFAULT_RESOLUTION: usize = 1000;

/// Largest resolution (samples over the output range) of integral defuzzifiers: 10 000 000.
/// Sampled defuzzification costs one evaluation of the fuzzy output per sample, so this
/// bounds an evaluation's time (about a second per output); [`Engine::validate`](crate::Engine::validate) refuses
/// more, whatever the integration (the exact one keeps the resolution for writers).
pub const MAX_RESOLUTION: usize = 10_000_000;

impl Defuzzifier {
    /// The exact centroid; `resolution` is kept for writing files.
    pub fn centroid(resolution: usize) -> Defuzzifier {
        Defuzzifier::integral(IntegralRule::Centroid, resolution, Integration::Exact)
    }

    /// The integral defuzzifier `rule` with `resolution` and `integration`.
    pub fn integral(
        rule: IntegralRule,
        resolution: usize,
        integration: Integration,
    ) -> Defuzzifier {
        Defuzzifier::Integral {
            rule,
            resolution,
            integration,
        }
    }

    /// Builds a defuzzifier from fuzzylite's class name and resolution (integral ones) —
    /// centroid exact, the others sampled like fuzzylite — or weighted kind name (`None`
    /// means `Automatic`). `resolution` `None` means 1000.
    pub fn from_fuzzylite(
        class: &str,
        resolution: Option<usize>,
        kind: Option<&str>,
    ) -> Result<Defuzzifier, FuzzyError> {
        let resolution = resolution.unwrap_or(DEFAULT_RESOLUTION);
        let integration = Integration::Midpoint;
        let wk = match kind {
            None => WeightedKind::Automatic,
            Some(k) => WeightedKind::from_name(k).ok_or_else(|| FuzzyError::UnknownName {
                what: "weighted defuzzifier type",
                name: k.to_string(),
            })?,
        };
        Ok(match class {
            "Centroid" => Defuzzifier::centroid(resolution),
            "WeightedAverage" => Defuzzifier::WeightedAverage(wk),
            "WeightedSum" => Defuzzifier::WeightedSum(wk),
            _ => match IntegralRule::from_fuzzylite_name(class) {
                Some(rule) => Defuzzifier::integral(rule, resolution, integration),
                None => {
                    return Err(FuzzyError::UnknownName {
                        what: "defuzzifier",
                        name: class.to_string(),
                    });
                }
            },
        })
    }

    /// fuzzylite's class name.
    pub fn fuzzylite_name(&self) -> &'static str {
        match self {
            Defuzzifier::Integral { rule, .. } => rule.fuzzylite_name(),
            Defuzzifier::WeightedAverage(_) => "WeightedAverage",
            Defuzzifier::WeightedSum(_) => "WeightedSum",
        }
    }

    /// The rule of an integral defuzzifier, `None` for weighted ones.
    pub fn rule(&self) -> Option<IntegralRule> {
        match *self {
            Defuzzifier::Integral { rule, .. } => Some(rule),
            _ => None,
        }
    }

    /// The resolution of an integral defuzzifier, `None` for weighted ones.
    pub fn resolution(&self) -> Option<usize> {
        match *self {
            Defuzzifier::Integral { resolution, .. } => Some(resolution),
            _ => None,
        }
    }

    /// The integration of an integral defuzzifier, `None` for weighted ones.
    pub fn integration(&self) -> Option<Integration> {
        match *self {
            Defuzzifier::Integral { integration, .. } => Some(integration),
            _ => None,
        }
    }

    /// Whether the defuzzifier integrates over the range (Mamdani) rather than weighting.
    pub fn is_integral(&self) -> bool {
        matches!(self, Defuzzifier::Integral { .. })
    }

    /// Whether the defuzzifier is computed by the exact integrator (the centroid or the
    /// bisector with [`Integration::Exact`]).
    pub fn is_exact(&self) -> bool {
        matches!(
            self,
            Defuzzifier::Integral {
                rule,
                integration: Integration::Exact,
                ..
            } if rule.has_exact()
        )
    }
}
