//! The objective of a tracker candidate (docs/realistic.md §2.2): the path protocol's
//! cross-track error.
//!
//! Each training scenario runs with the candidate's `[tracker]` table over the fixed inner
//! loop (`[tune] inner`, a `[controller]` table, on the full robot) or alone on the lagged
//! unicycle (a base with `[robot] model = "lagged-unicycle"`, which has no inner loop), with
//! the path protocol of docs/trackers.md §3: the run stops when the goal is reached (0.25 m,
//! 0.25 rad), settles 2 s, and is cut at `floor(4·length/0.5/0.05) + 400` control periods.
//! Its score is
//!
//! ```text
//! s = rms_cte                       if the goal was reached         (m)
//! s = 1 m + min(rms_cte, 1 m)       if the period limit came first
//! s = 2 m                           if the run diverged or could not be built
//! ```
//!
//! and `J` is the mean of `s` over the scenarios. `rms_cte` is the root-mean-square distance
//! from the robot to the path polyline, sampled once per control period (the settling
//! included). The rule orders the outcomes: any run that reaches its goal with a cross-track
//! error below 1 m beats any that does not, and any run that completes beats one that
//! diverges, while among runs that miss the goal the smaller error still scores better, so
//! that CMA-ES sees a slope out of a region of failures.

use fractrack_results::path_metric::PathMetrics;
use fractrack_sim::scenario::{PlantModel, Scenario};
use fractrack_sim::study::Run;
use fractrack_study::scenario_api;

use crate::error::TuneError;
use crate::objective::{NamedScenario, RunScore};

/// The score of a run that diverged or could not be built, m.
pub const FAILED_SCORE: f64 = 2.0;

/// What a run that misses its goal adds to its (capped) cross-track error, m.
pub const NOT_REACHED_PENALTY: f64 = 1.0;

/// The score of a completed run with path metrics `m` (module docs), m.
pub fn path_score(m: &PathMetrics) -> f64 {
    if m.success {
        m.rms_cte
    } else {
        NOT_REACHED_PENALTY + m.rms_cte.min(NOT_REACHED_PENALTY)
    }
}

/// `J` of tracker tables over a list of scenarios.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackerObjective {
    /// the scenarios, in file order (their `[controller]` left out)
    pub scenarios: Vec<NamedScenario>,
    /// the inner loop every tracker runs over (`None` on the lagged unicycle)
    pub inner: Option<toml::Table>,
}

impl TrackerObjective {
    /// The scenario `s` with `tracker` as its `[tracker]` (and the inner loop as its
    /// `[controller]`).
    pub fn scenario(
        &self,
        s: &NamedScenario,
        tracker: &toml::Table,
    ) -> Result<Scenario, TuneError> {
        let mut t = s.table.clone();
        if let Some(inner) = &self.inner {
            t.insert("controller".to_owned(), toml::Value::Table(inner.clone()));
        }
        t.insert("tracker".to_owned(), toml::Value::Table(tracker.clone()));
        scenario_api::parse(&scenario_api::to_text(&t), &s.name).map_err(|source| {
            TuneError::Scenario {
                what: format!("scenario \"{}\" with tracker", s.name),
                source: Box::new(source),
            }
        })
    }

    /// The score of each scenario with `tracker` (errors only for a table whose scenario does
    /// not parse; a build failure or a divergence scores [`FAILED_SCORE`]).
    pub fn scores(&self, tracker: &toml::Table) -> Result<Vec<RunScore>, TuneError> {
        self.scenarios
            .iter()
            .map(|s| {
                let scenario = self.scenario(s, tracker)?;
                Ok(run(&s.name, &scenario))
            })
            .collect()
    }

    /// `J`: the mean of the scores (m).
    pub fn j(&self, tracker: &toml::Table) -> Result<f64, TuneError> {
        Ok(crate::objective::mean(&self.scores(tracker)?))
    }
}

/// One run's path metrics, or why it has none (`diverged: …`, `failed: …`).
fn metrics(scenario: &Scenario) -> Result<PathMetrics, String> {
    if scenario.robot.model == PlantModel::LaggedUnicycle {
        let built = scenario
            .build_tracker_run()
            .map_err(|e| format!("failed: {e}"))?;
        let out = built.run.run().map_err(|e| format!("failed: {e}"))?;
        if let Some((t, fault)) = out.fault {
            return Err(format!(
                "diverged: the tracker failed at t = {t} s: {fault}"
            ));
        }
        return out
            .metrics
            .ok_or_else(|| "failed: the run has no path metrics".to_owned());
    }
    full_robot_metrics(scenario)
}

/// The path metrics of a tracker run on the full robot, through the one executor.
fn full_robot_metrics(scenario: &Scenario) -> Result<PathMetrics, String> {
    let built = scenario.build().map_err(|e| format!("failed: {e}"))?;
    let out = Run::of(&built)
        .execute()
        .map_err(|e| format!("failed: {e}"))?;
    if let Some(reason) = out.termination.incomplete() {
        return Err(format!("diverged: {reason}"));
    }
    out.path.ok_or_else(|| {
        "failed: the run has no path metrics (a tracker under simulation.protocol = \
         \"duration\"?)"
            .to_owned()
    })
}

fn run(name: &str, scenario: &Scenario) -> RunScore {
    match metrics(scenario) {
        Ok(m) => {
            let score = path_score(&m);
            if !score.is_finite() {
                return failed(name, format!("failed: score {score}"));
            }
            RunScore {
                scenario: name.to_owned(),
                score,
                mean_error: m.rms_cte,
                effort: f64::NAN,
                status: if m.success {
                    "ok".to_owned()
                } else {
                    "goal not reached".to_owned()
                },
            }
        }
        Err(status) => failed(name, status),
    }
}

fn failed(name: &str, status: String) -> RunScore {
    RunScore {
        scenario: name.to_owned(),
        score: FAILED_SCORE,
        mean_error: f64::NAN,
        effort: f64::NAN,
        status,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(rms_cte: f64, success: bool) -> PathMetrics {
        PathMetrics {
            rms_cte,
            max_cte: rms_cte,
            time: 1.0,
            success,
            final_xy_error: 0.0,
            final_yaw_error: 0.0,
            start_overshoot: 0.0,
            goal_overshoot: 0.0,
            goal_rotation_reversals: 0,
        }
    }

    #[test]
    fn the_score_orders_reached_missed_and_failed() {
        assert_eq!(path_score(&m(0.05, true)), 0.05);
        assert_eq!(path_score(&m(0.05, false)), 1.05);
        assert_eq!(path_score(&m(7.0, false)), 2.0);
        // any reached run below 1 m beats any missed one; every missed one is at most a failure
        assert!(path_score(&m(0.99, true)) < path_score(&m(0.0, false)));
        assert!(path_score(&m(f64::MAX, false)) <= FAILED_SCORE);
    }
}
