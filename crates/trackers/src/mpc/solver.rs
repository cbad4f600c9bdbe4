//! The call to Clarabel (docs/trackers/mpc.md, "The solver"): the solver is set up once on the QP's
//! structure, and every period its values (`q`, `A`, `b`; `P` is constant) are overwritten in
//! place with Clarabel's data updating before it solves again.
//!
//! Settings ([`settings`]): gap (absolute and relative) and feasibility tolerances 1e-8, no
//! presolve (which would forbid data updates), no zero dropping, silent; for speed, no
//! iterative refinement, no equilibration and a step fraction of 0.999. Only `Solved` counts: any other status
//! (`PrimalInfeasible`, `AlmostSolved`, `MaxIterations`, …) is a
//! [`TrackerFault::Solver`] naming it.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT,
};

use crate::error::{TrackerError, TrackerFault};
use crate::mpc::qp::{Csc, Qp};

/// The tolerance the QP is solved to (Clarabel's `tol_gap_abs`, `tol_gap_rel`, `tol_feas`).
pub const TOLERANCE: f64 = 1e-8;

/// The name faults carry.
pub const SOLVER: &str = "Clarabel";

/// Clarabel set up on a QP's structure.
pub struct QpSolver {
    solver: DefaultSolver<f64>,
}

impl core::fmt::Debug for QpSolver {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("QpSolver").finish_non_exhaustive()
    }
}

fn csc(c: &Csc) -> CscMatrix<f64> {
    CscMatrix::new(
        c.m,
        c.n,
        c.colptr.clone(),
        c.rowval.clone(),
        c.nzval.clone(),
    )
}

/// Clarabel's largest step to the boundary of the cone, as a fraction of the step that
/// reaches it (Clarabel's default 0.99; docs/trackers/mpc.md, "The solver").
pub const MAX_STEP_FRACTION: f64 = 0.999;

/// The settings the MPC solves with (module docs; docs/trackers/mpc.md, "The solver").
///
/// Besides the tolerances, three of Clarabel's defaults are changed for speed, each measured
/// (benches/README.md, "Trackers: mpc"): no iterative refinement of the KKT solves (the
/// interior-point iterations correct an inexact Newton direction themselves, and termination
/// is decided on the residuals of the unregularised problem, so `Solved` still means 1e-8),
/// no equilibration (it would be computed once, on the placeholder values of [`Qp::new`]:
/// the measured iterations drop from 8 to 7), and a step fraction of [`MAX_STEP_FRACTION`]
/// (7 to 6 iterations).
pub fn settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        tol_gap_abs: TOLERANCE,
        tol_gap_rel: TOLERANCE,
        tol_feas: TOLERANCE,
        iterative_refinement_enable: false,
        equilibrate_enable: false,
        max_step_fraction: MAX_STEP_FRACTION,
        ..DefaultSettings::default()
    }
}

/// A status's name, as Clarabel spells the variant.
pub const fn status_name(s: SolverStatus) -> &'static str {
    match s {
        SolverStatus::Unsolved => "Unsolved",
        SolverStatus::Solved => "Solved",
        SolverStatus::PrimalInfeasible => "PrimalInfeasible",
        SolverStatus::DualInfeasible => "DualInfeasible",
        SolverStatus::AlmostSolved => "AlmostSolved",
        SolverStatus::AlmostPrimalInfeasible => "AlmostPrimalInfeasible",
        SolverStatus::AlmostDualInfeasible => "AlmostDualInfeasible",
        SolverStatus::MaxIterations => "MaxIterations",
        SolverStatus::MaxTime => "MaxTime",
        SolverStatus::NumericalError => "NumericalError",
        SolverStatus::InsufficientProgress => "InsufficientProgress",
        SolverStatus::CallbackTerminated => "CallbackTerminated",
    }
}

impl QpSolver {
    /// Clarabel set up on `qp` (its current values).
    ///
    /// # Errors
    /// Clarabel refusing the problem (never for a QP from [`Qp::new`]): reported under the key
    /// `horizon`.
    pub fn new(qp: &Qp) -> Result<Self, TrackerError> {
        let cones = [
            ZeroConeT(qp.equalities()),
            NonnegativeConeT(qp.inequalities()),
        ];
        let solver = DefaultSolver::new(&csc(&qp.p), &qp.q, &csc(&qp.a), &qp.b, &cones, settings())
            .map_err(|_| TrackerError::Parameter {
                key: "horizon",
                value: qp.weights().horizon as f64,
                expected: "the QP could not be set up by Clarabel",
            })?;
        if !solver.is_data_update_allowed() {
            return Err(TrackerError::Parameter {
                key: "horizon",
                value: qp.weights().horizon as f64,
                expected: "Clarabel does not allow the QP's data to be updated",
            });
        }
        Ok(Self { solver })
    }

    /// Overwrites the values with `qp`'s and solves: the minimiser.
    ///
    /// # Errors
    /// [`TrackerFault::Solver`] with Clarabel's status when it is not `Solved` (or a data update
    /// refused: status `DataUpdateRefused`).
    pub fn solve(&mut self, qp: &Qp) -> Result<&[f64], TrackerFault> {
        let refused = |_| TrackerFault::Solver {
            solver: SOLVER,
            status: "DataUpdateRefused",
        };
        self.solver.update_q(&qp.q).map_err(refused)?;
        self.solver.update_A(&qp.a.nzval).map_err(refused)?;
        self.solver.update_b(&qp.b).map_err(refused)?;
        self.solver.solve();
        match self.solver.solution.status {
            SolverStatus::Solved => Ok(&self.solver.solution.x),
            other => Err(TrackerFault::Solver {
                solver: SOLVER,
                status: status_name(other),
            }),
        }
    }

    /// The iterations of the last solve.
    pub fn iterations(&self) -> u32 {
        self.solver.solution.iterations
    }
}
