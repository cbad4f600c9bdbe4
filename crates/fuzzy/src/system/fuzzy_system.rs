//! [`FuzzySystem`]: what evaluates inputs to outputs.

use crate::error::FuzzyError;
use crate::system::evaluation::Evaluation;

/// A fuzzy system that maps input values to output values.
pub trait FuzzySystem {
    /// Number of inputs `evaluate` expects.
    fn input_count(&self) -> usize;
    /// Number of outputs `evaluate` writes.
    fn output_count(&self) -> usize;
    /// Evaluates the system: `inputs[i]` is input variable `i`'s value, `outputs[j]` receives
    /// output variable `j`'s value. Allocation-free. A NaN input is an error.
    fn evaluate(
        &mut self,
        inputs: &[f64],
        outputs: &mut [f64],
    ) -> Result<Evaluation<'_>, FuzzyError>;
    /// Forgets the previous output values (for `lock_previous`), as when just built.
    fn reset(&mut self);
}
