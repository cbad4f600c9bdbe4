//! The result of one evaluation: what happened to each output ([`OutputStatus`]).

/// What happened to an output in an evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OutputStatus {
    /// At least one rule fired: the value is the defuzzified fuzzy output (which may still
    /// be NaN, e.g. a centroid of an aggregated set of zero area).
    Defuzzified,
    /// No rule fired: the value is the output's declared default value.
    Default,
    /// No rule fired and `lock_previous` is set: the value is the previous finite value.
    Previous,
    /// The output is disabled: its value was not recomputed.
    Disabled,
}

/// The result of one evaluation: the status of each output.
#[derive(Debug, Clone, Copy)]
pub struct Evaluation<'a> {
    pub(crate) status: &'a [OutputStatus],
}

impl<'a> Evaluation<'a> {
    /// The status of each output, in order.
    pub fn status(&self) -> &'a [OutputStatus] {
        self.status
    }

    /// Whether every enabled output was defuzzified from fired rules.
    pub fn all_fired(&self) -> bool {
        self.status
            .iter()
            .all(|s| matches!(s, OutputStatus::Defuzzified | OutputStatus::Disabled))
    }

    /// Whether output `j` fell back to its default or previous value (no rule fired).
    pub fn fell_back(&self, j: usize) -> bool {
        matches!(
            self.status.get(j),
            Some(OutputStatus::Default | OutputStatus::Previous)
        )
    }
}
