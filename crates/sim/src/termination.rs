//! How a run ended ([`Termination`]), and the cancel flag that can end it early.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::SimError;
use crate::observer::Observer;
use crate::sample::Sample;

/// Samples between two looks at a cancel flag (1 s of simulated time at dt = 1 ms).
pub const CANCEL_CHECK_EVERY: usize = 1000;

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Termination {
    /// every control step was computed
    Finished,
    /// the run stopped early at `time` (a non-finite state, a position error beyond the
    /// divergence bound, an adaptive step that collapsed): its outputs are those of what was
    /// computed, and `reason` says what happened, e.g.
    /// `position error 1.235e2 m > 100 m at t = 3.456 s`
    Diverged {
        /// the simulated time of the sample that stopped it, s
        time: f64,
        /// what happened (the error's text)
        reason: String,
    },
    /// a cancel flag stopped the run at `time`, before its end: no file of it is written
    Interrupted {
        /// the simulated time of the sample at which the flag was seen, s
        time: f64,
    },
}

impl Termination {
    /// Why the run stopped early, for a diverged run (what `metrics.json` calls
    /// `incomplete`).
    pub fn incomplete(&self) -> Option<&str> {
        match self {
            Termination::Diverged { reason, .. } => Some(reason),
            _ => None,
        }
    }

    /// Whether every step was computed.
    pub fn is_finished(&self) -> bool {
        *self == Termination::Finished
    }
}

/// An observer that stops the run ([`SimError::Interrupted`]) once its flag is set; plug it
/// in with `ObserverMode::Every(CANCEL_CHECK_EVERY)`.
#[derive(Debug, Clone, Copy)]
pub struct CancelCheck<'a>(pub &'a AtomicBool);

impl Observer for CancelCheck<'_> {
    fn observe(&mut self, s: &Sample) -> Result<(), SimError> {
        if self.0.load(Ordering::Relaxed) {
            Err(SimError::Interrupted { time: s.t })
        } else {
            Ok(())
        }
    }
}
