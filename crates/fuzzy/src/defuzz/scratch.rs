//! [`Scratch`]: the exact integrator's preallocated buffers.

use alloc::vec::Vec;

use crate::defuzz::Activated;
use crate::defuzz::buffer::Buf;
use crate::defuzz::line::Line;
use crate::defuzz::quadrature::{MAX_DEPTH, Pending};

/// Preallocated buffers for the integrators (sized at build time from the rules; never
/// grown; a clone keeps their capacity, see [`Buf`]).
#[derive(Debug, Clone)]
pub(crate) struct Scratch {
    pub(crate) merged: Buf<Activated>,
    pub(crate) points: Buf<f64>,
    pub(crate) lines: Buf<Line>,
    pub(crate) cuts: Buf<f64>,
    pub(crate) stack: Buf<Pending>,
    /// one 0 per term of the largest tabulated output (the dense merge of
    /// [`tabulated`](crate::defuzz::tabulated))
    pub(crate) degrees: Vec<f64>,
}

/// Largest buffer (in values) the exact integrator of one output may need: 4 194 304 values,
/// 32 MiB of `f64`. [`Engine::validate`](crate::Engine::validate) refuses an exact centroid or
/// bisector whose activations would need more ; the table of straight
/// pieces (a fast path) is skipped beyond it.
pub(crate) const MAX_SCRATCH: usize = 1 << 22;

impl Scratch {
    pub(crate) fn reset_lost(&mut self) {
        self.merged.lost = false;
        self.points.lost = false;
        self.lines.lost = false;
        self.cuts.lost = false;
        self.stack.lost = false;
    }

    /// Whether a buffer overflowed since [`Scratch::reset_lost`] (never, when sized by
    /// the compile step; checked anyway so that a wrong bound gives NaN, not a wrong value).
    pub(crate) fn lost(&self) -> bool {
        self.merged.lost || self.points.lost || self.lines.lost || self.cuts.lost || self.stack.lost
    }

    /// Buffers for up to `acts` activations (after merging), `points` breakpoints and `cuts`
    /// cuts of one piece, and a dense array of `terms` degrees (the bounds [`crate::compile`] computes from the rules).
    pub(crate) fn new(acts: usize, points: usize, cuts: usize, terms: usize) -> Scratch {
        Scratch {
            merged: Buf::with_capacity(acts),
            points: Buf::with_capacity(points),
            lines: Buf::with_capacity(acts),
            cuts: Buf::with_capacity(cuts),
            stack: Buf::with_capacity(MAX_DEPTH as usize + 4),
            degrees: alloc::vec![0.0; terms],
        }
    }
}
