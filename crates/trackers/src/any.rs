//! Every tracker kind behind one type: [`TrackerParams`] (a kind and its parameters, as a
//! scenario's `[tracker]` gives them) builds an [`AnyTracker`] (the tracker, dispatching
//! [`Tracker`] without a virtual call).
//!
//! Adding a kind is one variant in each enum and one arm in [`TrackerParams::build`],
//! [`TrackerParams::kind`] and the dispatch of [`AnyTracker`]; with the `serde` feature the
//! variant's `rename` is the parse arm (`kind = "lyapunov"` reads the [`LyapunovParams`] keys).

use alloc::boxed::Box;

use fractrack_control::Twist;

use crate::error::{TrackerError, TrackerFault};
use crate::lqr::{Lqr, LqrParams};
use crate::lyapunov::{Lyapunov, LyapunovParams};
#[cfg(feature = "mpc")]
use crate::mpc::{Mpc, MpcParams};
use crate::mppi::{Mppi, MppiParams};
use crate::pure_pursuit::{PurePursuit, PurePursuitParams};
use crate::rpp::{Rpp, RppParams};
use crate::tracker::{Tracker, TrackerContext, TrackerInput};

/// A tracker's kind and its parameters (externally tagged with the `serde` feature: `{
/// lyapunov = { kx = 1.5 } }`; the scenario reader turns `kind = "lyapunov"` beside the keys
/// into that form).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub enum TrackerParams {
    /// the paper's law on the time-indexed path reference ([`crate::lyapunov`])
    #[cfg_attr(feature = "serde", serde(rename = "lyapunov"))]
    Lyapunov(LyapunovParams),
    /// pure pursuit at a constant speed ([`crate::pure_pursuit`])
    #[cfg_attr(feature = "serde", serde(rename = "pure-pursuit"))]
    PurePursuit(PurePursuitParams),
    /// Nav2's Regulated Pure Pursuit ([`crate::rpp`])
    #[cfg_attr(feature = "serde", serde(rename = "rpp"))]
    Rpp(RppParams),
    /// Nav2's MPPI ([`crate::mppi`])
    #[cfg_attr(feature = "serde", serde(rename = "mppi"))]
    Mppi(MppiParams),
    /// discrete LQR on the path-error dynamics ([`crate::lqr`])
    #[cfg_attr(feature = "serde", serde(rename = "lqr"))]
    Lqr(LqrParams),
    /// linear time-varying MPC, its QP solved by Clarabel ([`crate::mpc`], feature `mpc`)
    #[cfg(feature = "mpc")]
    #[cfg_attr(feature = "serde", serde(rename = "mpc"))]
    Mpc(MpcParams),
}

impl Default for TrackerParams {
    /// The paper's law with its gains.
    fn default() -> Self {
        Self::Lyapunov(LyapunovParams::default())
    }
}

impl TrackerParams {
    /// The names of every kind, as scenario files spell them.
    #[cfg(feature = "mpc")]
    pub const KINDS: &'static [&'static str] =
        &["lyapunov", "pure-pursuit", "rpp", "lqr", "mpc", "mppi"];
    /// The names of every kind, as scenario files spell them (without the `mpc` feature).
    #[cfg(not(feature = "mpc"))]
    pub const KINDS: &'static [&'static str] = &["lyapunov", "pure-pursuit", "rpp", "lqr", "mppi"];

    /// The kind's name as scenario files spell it.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Lyapunov(_) => "lyapunov",
            Self::PurePursuit(_) => "pure-pursuit",
            Self::Rpp(_) => "rpp",
            Self::Mppi(_) => "mppi",
            Self::Lqr(_) => "lqr",
            #[cfg(feature = "mpc")]
            Self::Mpc(_) => "mpc",
        }
    }

    /// Checks the parameters and builds the tracker for `ctx` (allocating whatever it needs,
    /// once). The error names the key and the value.
    pub fn build(&self, ctx: &TrackerContext) -> Result<AnyTracker, TrackerError> {
        Ok(match self {
            Self::Lyapunov(p) => AnyTracker::Lyapunov(Lyapunov::new(*p, ctx)?),
            Self::PurePursuit(p) => AnyTracker::PurePursuit(PurePursuit::new(*p, ctx)?),
            Self::Rpp(p) => AnyTracker::Rpp(Box::new(Rpp::new(*p, ctx)?)),
            Self::Mppi(p) => AnyTracker::Mppi(Box::new(Mppi::new(p.clone(), ctx)?)),
            Self::Lqr(p) => AnyTracker::Lqr(Lqr::new(*p, ctx)?),
            #[cfg(feature = "mpc")]
            Self::Mpc(p) => AnyTracker::Mpc(Box::new(Mpc::new(*p, ctx)?)),
        })
    }
}

/// Any tracker, built.
#[derive(Debug, Clone)]
pub enum AnyTracker {
    /// `lyapunov`
    Lyapunov(Lyapunov),
    /// `pure-pursuit`
    PurePursuit(PurePursuit),
    /// `rpp` (boxed: its latency model and modulator are large beside the others)
    Rpp(Box<Rpp>),
    /// `mppi` (boxed: its sample buffers' handles are large beside the others)
    Mppi(Box<Mppi>),
    /// `lqr`
    Lqr(Lqr),
    /// `mpc` (boxed: the QP and the solver's workspace)
    #[cfg(feature = "mpc")]
    Mpc(Box<Mpc>),
}

macro_rules! dispatch {
    ($self:ident, $t:ident => $e:expr) => {
        match $self {
            AnyTracker::Lyapunov($t) => $e,
            AnyTracker::PurePursuit($t) => $e,
            AnyTracker::Rpp($t) => $e,
            AnyTracker::Mppi($t) => $e,
            AnyTracker::Lqr($t) => $e,
            #[cfg(feature = "mpc")]
            AnyTracker::Mpc($t) => $e,
        }
    };
}

impl Tracker for AnyTracker {
    fn command(&mut self, input: &TrackerInput<'_>) -> Result<Twist, TrackerFault> {
        dispatch!(self, t => t.command(input))
    }

    fn reset(&mut self) {
        dispatch!(self, t => t.reset())
    }

    fn history_capacity(&self) -> usize {
        dispatch!(self, t => t.history_capacity())
    }

    fn uses_window(&self) -> bool {
        dispatch!(self, t => t.uses_window())
    }

    fn follows_time_reference(&self) -> bool {
        dispatch!(self, t => t.follows_time_reference())
    }

    fn kind(&self) -> &'static str {
        dispatch!(self, t => t.kind())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(
        clippy::single_element_loop,
        reason = "one row per kind: each kind added adds its row"
    )]
    fn builds_and_names_each_kind() {
        let ctx = TrackerContext {
            period: 0.05,
            speed: 0.5,
            limits: Default::default(),
            response: None,
            seed: 0,
        };
        for (p, kind) in [
            (TrackerParams::default(), "lyapunov"),
            (
                TrackerParams::PurePursuit(PurePursuitParams::default()),
                "pure-pursuit",
            ),
            (TrackerParams::Rpp(RppParams::default()), "rpp"),
            (TrackerParams::Mppi(MppiParams::default()), "mppi"),
            (TrackerParams::Lqr(LqrParams::default()), "lqr"),
            #[cfg(feature = "mpc")]
            (TrackerParams::Mpc(MpcParams::default()), "mpc"),
        ] {
            assert_eq!(p.kind(), kind);
            assert!(TrackerParams::KINDS.contains(&kind));
            assert_eq!(p.build(&ctx).unwrap().kind(), kind);
        }
        let bad = TrackerParams::Lyapunov(LyapunovParams {
            kphi: f64::NAN,
            ..Default::default()
        });
        assert!(matches!(
            bad.build(&ctx),
            Err(TrackerError::Parameter { key: "kphi", .. })
        ));
    }
}
