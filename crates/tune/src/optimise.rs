//! The one optimiser: CMA-ES ([`cmaes`] crate) over the unit cube, seeded, each generation's
//! points evaluated in parallel on rayon's pool, stopped before the budget would be exceeded.
//!
//! # Why CMA-ES and this crate
//!
//! The objective (a simulated tracking error) has no gradient, is non-separable (the gains of
//! one loop interact, and with the orders) and is mildly noisy in its parameters where the
//! drive saturates; CMA-ES is the standard derivative-free method for such problems of 3–8
//! dimensions and needs no tuning of its own beyond the initial step. `cmaes` 0.2 (on
//! crates.io, MIT/Apache-2.0; it brings `nalgebra`, `statrs` and a second `rand` into the
//! tree) is a documented implementation of the algorithm of Hansen's tutorial, with negative
//! weights, that (i) takes a seed for its only random generator (ChaCha12), (ii)
//! samples a whole generation from that generator on the calling thread and then evaluates the
//! points with rayon, collecting the values in sample order, and (iii) updates its state
//! sequentially (`parallel_update = false`, the default, which this module keeps). So a run is
//! a pure function of the seed, whatever the number of threads. argmin's particle swarm
//! and Nelder–Mead were the alternatives: Nelder–Mead is sequential (one point per step, no
//! parallel evaluation) and stalls on non-smooth objectives in more than a few dimensions;
//! argmin's particle swarm needs its `rayon` feature and a generic math backend for parallel
//! evaluation, and a swarm of the same size adapts no search distribution, so it needs more
//! evaluations than CMA-ES for the same accuracy on problems of this size.
//!
//! # Bounds
//!
//! CMA-ES works unbounded. The search runs in `u ∈ ℝⁿ` and each coordinate is folded into
//! `[0, 1]` by the periodic reflection `r(u) = 1 − |(u mod 2) − 1|` (a triangle wave: the
//! identity on `[0, 1]`, mirrored at both ends), then mapped to its parameter's bounds
//! `low + (high − low)·r(u)` ([`crate::space::Space::point`]). Every point the optimiser
//! proposes is therefore feasible and no evaluation is wasted on a penalty.
//!
//! # Budget
//!
//! Every controller gets the same population `λ` (default 8, CMA-ES's default
//! `4 + ⌊3 ln n⌋` for the largest dimension tuned, 5) and the same budget `B` of objective
//! evaluations: generations run while `evaluations + λ ≤ B`, so exactly `λ·⌊B/λ⌋` evaluations
//! are made unless CMA-ES stops earlier on one of its own criteria (its step size or the
//! spread of its values below their tolerances), which is reported.

use cmaes::{CMAESOptions, DVector, TerminationReason};

/// The largest population `λ` a tuning may ask for: CMA-ES keeps `λ` points of the search
/// space per generation and its weights per point, so `λ` is memory; a thousand is far beyond
/// the default `4 + ⌊3 ln n⌋` of these 3–8 dimensions and the large populations that help on
/// multimodal problems.
pub const MAX_POPULATION: usize = 1_000;

/// The largest budget of objective evaluations per controller a tuning may ask for: each
/// evaluation simulates every training scenario, so a million is days of CPU.
pub const MAX_BUDGET: usize = 1_000_000;

use crate::error::TuneError;
use fractrack_study::FileError;

/// What the optimiser is told.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimiserOptions {
    /// the number of objective evaluations allowed (≥ `population`)
    pub budget: usize,
    /// points per generation λ (≥ 2)
    pub population: usize,
    /// the initial step size σ₀ in unit-cube coordinates (> 0)
    pub sigma0: f64,
    /// the seed of CMA-ES's generator
    pub seed: u64,
}

impl Default for OptimiserOptions {
    /// Budget 400, λ = 8, σ₀ = 0.3, seed 0.
    fn default() -> Self {
        Self {
            budget: 400,
            population: 8,
            sigma0: 0.3,
            seed: 0,
        }
    }
}

impl OptimiserOptions {
    /// Checks the options once; errors name the `[tune]` key.
    pub fn validate(&self) -> Result<(), TuneError> {
        let bad = |key: &str, value: String, message: &str| {
            TuneError::from(FileError::Key {
                origin: "tune options".to_owned(),
                key: format!("[tune] {key}"),
                value,
                message: message.to_owned(),
            })
        };
        if self.population < 2 {
            return Err(bad(
                "population",
                self.population.to_string(),
                "must be at least 2",
            ));
        }
        if self.population > MAX_POPULATION {
            return Err(bad(
                "population",
                self.population.to_string(),
                &format!(
                    "must be at most {MAX_POPULATION} (the largest population a tuning may use)"
                ),
            ));
        }
        if self.budget > MAX_BUDGET {
            return Err(bad(
                "budget",
                self.budget.to_string(),
                &format!(
                    "must be at most {MAX_BUDGET} (the most objective evaluations per controller \
                     a tuning may use)"
                ),
            ));
        }
        if self.budget < self.population {
            return Err(bad(
                "budget",
                self.budget.to_string(),
                &format!(
                    "must be at least the population ({}): one generation",
                    self.population
                ),
            ));
        }
        if !(self.sigma0 > 0.0 && self.sigma0.is_finite()) {
            return Err(bad(
                "sigma0",
                self.sigma0.to_string(),
                "must be positive and finite",
            ));
        }
        Ok(())
    }
}

/// One point of the convergence curve: after a generation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Progress {
    /// objective evaluations so far
    pub evaluations: usize,
    /// the best value so far
    pub best: f64,
    /// the best value of this generation
    pub generation_best: f64,
}

/// What a minimisation found.
#[derive(Debug, Clone, PartialEq)]
pub struct Minimum {
    /// the best point, in unit-cube coordinates (each in `[0, 1]`)
    pub unit: Vec<f64>,
    /// its value
    pub value: f64,
    /// the objective evaluations made (≤ the budget)
    pub evaluations: usize,
    /// generations run
    pub generations: usize,
    /// why it stopped: `budget`, or CMA-ES's own criteria (`TolFun`, …)
    pub stop: String,
    /// the best value after each generation
    pub history: Vec<Progress>,
}

/// The periodic reflection of `u` into `[0, 1]` (the module docs).
pub fn reflect(u: f64) -> f64 {
    if !u.is_finite() {
        return 0.5;
    }
    let r = u.rem_euclid(2.0);
    1.0 - (r - 1.0).abs()
}

/// Minimises `f` over `[0, 1]ⁿ` (`n = start.len()`, at least 1) from `start` with CMA-ES
/// (the module docs). `f` sees reflected coordinates; a NaN value counts as `+∞`. Runs on the
/// current rayon pool.
pub fn minimise<F>(f: F, start: &[f64], options: &OptimiserOptions) -> Result<Minimum, TuneError>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    options.validate()?;
    if start.is_empty() {
        return Err(TuneError::from(FileError::Key {
            origin: "tune options".to_owned(),
            key: "parameters".to_owned(),
            value: "[]".to_owned(),
            message: "nothing to tune".to_owned(),
        }));
    }
    let folded = |u: &DVector<f64>| -> f64 {
        let x: Vec<f64> = u.iter().map(|&v| reflect(v)).collect();
        let v = f(&x);
        if v.is_nan() { f64::INFINITY } else { v }
    };
    let mut cma = CMAESOptions::new(start.to_vec(), options.sigma0)
        .population_size(options.population)
        .seed(options.seed)
        .build(folded)
        .map_err(|e| {
            TuneError::from(FileError::Key {
                origin: "tune options".to_owned(),
                key: "[tune] population, sigma0".to_owned(),
                value: format!("{}, {}", options.population, options.sigma0),
                message: format!("CMA-ES refuses them: {e:?}"),
            })
        })?;
    let mut history = Vec::new();
    let mut stop = "budget".to_owned();
    let mut generations = 0;
    while cma.function_evals() + options.population <= options.budget {
        let end = cma.next_parallel();
        generations += 1;
        let best = cma
            .overall_best_individual()
            .map_or(f64::INFINITY, |i| i.value);
        let generation_best = cma
            .current_best_individual()
            .map_or(f64::INFINITY, |i| i.value);
        history.push(Progress {
            evaluations: cma.function_evals(),
            best,
            generation_best,
        });
        if let Some(data) = end {
            let reasons: Vec<String> = data
                .reasons
                .iter()
                .filter(|r| **r != TerminationReason::MaxFunctionEvals)
                .map(|r| format!("{r:?}"))
                .collect();
            if !reasons.is_empty() {
                stop = reasons.join("+");
                break;
            }
        }
    }
    let (unit, value) = match cma.overall_best_individual() {
        Some(i) => (i.point.iter().map(|&v| reflect(v)).collect(), i.value),
        None => (start.iter().map(|&v| reflect(v)).collect(), f64::INFINITY),
    };
    Ok(Minimum {
        unit,
        value,
        evaluations: cma.function_evals(),
        generations,
        stop,
        history,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_folds_into_the_unit_interval() {
        for (u, r) in [
            (0.25, 0.25),
            (1.0, 1.0),
            (1.25, 0.75),
            (2.1, 0.1),
            (-0.3, 0.3),
            (-1.2, 0.8),
        ] {
            assert!((reflect(u) - r).abs() < 1e-12, "{u} → {}", reflect(u));
        }
        assert_eq!(reflect(f64::NAN), 0.5);
    }

    #[test]
    fn options_are_checked() {
        let o = OptimiserOptions {
            budget: 5,
            ..Default::default()
        };
        let e = o.validate().unwrap_err().to_string();
        assert!(e.contains("[tune] budget = 5"), "{e}");
        let o = OptimiserOptions {
            sigma0: 0.0,
            ..Default::default()
        };
        assert!(o.validate().unwrap_err().to_string().contains("sigma0"));
    }
}
