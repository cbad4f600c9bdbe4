//! The columns of the tables a study writes (docs/studies.md §2), one definition each: the
//! header of every file is made here, and so is its documentation.

use crate::plan::Plan;
use crate::study_file::{CONTROLLER_AXIS, StudyFile};
#[cfg(test)]
use fractrack_results::study::Status;

/// One fixed column: its header and what it holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// the header
    pub name: &'static str,
    /// what it holds, with its unit
    pub doc: &'static str,
}

/// `runs.csv` before the grid and random keys.
pub const RUNS_LEADING: [Column; 3] = [
    Column {
        name: "run",
        doc: "the run's number 0 … N−1: cell × replicates + replicate",
    },
    Column {
        name: "replicate",
        doc: "the replicate r, 0 … replicates−1",
    },
    Column {
        name: "seed",
        doc: "the replicate's seed s_r = mix(seed + r) (unsigned 64-bit)",
    },
];

/// `runs.csv` between the random keys and the metrics.
pub const RUNS_STATUS: Column = Column {
    name: "status",
    doc: "ok | diverged (stopped early; its metrics are those of what was computed) | failed (could not be built; see failures.csv)",
};

/// `failures.csv`, every column.
pub const FAILURES: [Column; 3] = [
    Column {
        name: "run",
        doc: "the run's number",
    },
    Column {
        name: "status",
        doc: "diverged | failed",
    },
    Column {
        name: "message",
        doc: "why: the scenario's error or the divergence",
    },
];

/// `warnings.csv`, every column ([`crate::warnings`]).
pub const WARNINGS: [Column; 2] = [
    Column {
        name: "run",
        doc: "the run's number",
    },
    Column {
        name: "warning",
        doc: "scheduler_idle: the gain scheduler never fired a rule during the run (its gains stayed constant)",
    },
];

/// `summary.csv` after the grid keys.
pub const SUMMARY_STATS: [Column; 10] = [
    Column {
        name: "metric",
        doc: "the metric's key (metrics.json), in metrics.json's order",
    },
    Column {
        name: "n",
        doc: "the cell's ok runs with a finite value of the metric",
    },
    Column {
        name: "n_failed",
        doc: "the cell's runs whose status is not ok",
    },
    Column {
        name: "mean",
        doc: "Σx/n, in the metric's unit",
    },
    Column {
        name: "sd",
        doc: "sample standard deviation (divisor n − 1); empty if n < 2",
    },
    Column {
        name: "median",
        doc: "50 % percentile, linear interpolation (numpy's default)",
    },
    Column {
        name: "p05",
        doc: "5 % percentile",
    },
    Column {
        name: "p95",
        doc: "95 % percentile",
    },
    Column {
        name: "ci95_low",
        doc: "mean − t₀.₉₇₅,ₙ₋₁·sd/√n; empty if n < 2",
    },
    Column {
        name: "ci95_high",
        doc: "mean + t₀.₉₇₅,ₙ₋₁·sd/√n; empty if n < 2",
    },
];

/// `ranking.csv` after the group's grid keys and the controller.
pub const RANKING_STATS: [Column; 7] = [
    Column {
        name: "mean_rank",
        doc: "mean over the replicates of the rank by rank_by (1 = best; ties averaged; failed runs last)",
    },
    Column {
        name: "p_best",
        doc: "share of replicates in which it was best (a shared best split evenly)",
    },
    Column {
        name: "mean_diff_vs_best",
        doc: "mean of the paired differences x − x_best over the replicates where both are ok and finite; 0 for the best",
    },
    Column {
        name: "diff_ci95_low",
        doc: "lower end of the difference's 95 % t-interval; empty for the best or fewer than 2 pairs",
    },
    Column {
        name: "diff_ci95_high",
        doc: "upper end of the difference's 95 % t-interval",
    },
    Column {
        name: "wilcoxon_p",
        doc: "two-sided Wilcoxon signed-rank p-value of the differences; empty for the best or without a non-zero difference",
    },
    Column {
        name: "wilcoxon_p_holm",
        doc: "wilcoxon_p adjusted by Holm's step-down method within the group",
    },
];

/// `ranking.csv`'s last column in a study of tracker runs.
pub const RANKING_SUCCESS_RATE: Column = Column {
    name: "success_rate",
    doc: "share of the group's replicates in which the entry's run is ok and reached its goal (tracker studies only)",
};

/// The header of the `controller` column of `ranking.csv`.
pub const RANKING_CONTROLLER: Column = Column {
    name: "controller",
    doc: "the controller (the grid's value, or the base scenario's kind without a controller axis)",
};

fn names(cols: &[Column]) -> impl Iterator<Item = String> + '_ {
    cols.iter().map(|c| c.name.to_owned())
}

/// `runs.csv`: `run, replicate, seed, <grid keys>, <random keys>, status, <metrics>`, the
/// metrics those of [`Plan::metric_columns`] (the path metrics last in a tracker study).
pub fn runs_header(plan: &Plan) -> Vec<String> {
    let study = plan.study();
    names(&RUNS_LEADING)
        .chain(study.grid.iter().map(|g| g.key.clone()))
        .chain(study.random.iter().map(|r| r.key.clone()))
        .chain(std::iter::once(RUNS_STATUS.name.to_owned()))
        .chain(plan.metric_columns().iter().map(|m| m.key.to_owned()))
        .collect()
}

/// `failures.csv`: `run, status, message`.
pub fn failures_header() -> Vec<String> {
    names(&FAILURES).collect()
}

/// `warnings.csv`: `run, warning`.
pub fn warnings_header() -> Vec<String> {
    names(&WARNINGS).collect()
}

/// `summary.csv`: `<grid keys>, metric, n, n_failed, mean, sd, median, p05, p95, ci95_low,
/// ci95_high`.
pub fn summary_header(study: &StudyFile) -> Vec<String> {
    study
        .grid
        .iter()
        .map(|g| g.key.clone())
        .chain(names(&SUMMARY_STATS))
        .collect()
}

/// `ranking.csv`: `<grid keys except controller>, controller, mean_rank, p_best,
/// mean_diff_vs_best, diff_ci95_low, diff_ci95_high, wilcoxon_p, wilcoxon_p_holm`, and
/// `success_rate` in a study of tracker runs.
pub fn ranking_header(plan: &Plan) -> Vec<String> {
    plan.study()
        .grid
        .iter()
        .filter(|g| g.key != CONTROLLER_AXIS)
        .map(|g| g.key.clone())
        .chain(std::iter::once(RANKING_CONTROLLER.name.to_owned()))
        .chain(names(&RANKING_STATS))
        .chain(
            plan.has_path_metrics()
                .then(|| RANKING_SUCCESS_RATE.name.to_owned()),
        )
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn headers() {
        let s = StudyFile::parse(
            "[grid]\ntrajectory = [\"line\"]\ncontroller = [\"pid\"]\n\"controller.torque_limit\" = [3.0]\n\
             [random]\n\"robot.mass\" = { dist = \"uniform\", low = 1.0, high = 2.0 }\n",
            Path::new("/tmp/s.toml"),
        )
        .unwrap();
        let p = Plan::new(s.clone()).unwrap();
        assert!(!p.has_path_metrics());
        assert_eq!(
            runs_header(&p).join(","),
            format!(
                "run,replicate,seed,trajectory,controller,controller.torque_limit,robot.mass,status,{}",
                fractrack_results::metric::metric_keys().replace(", ", ",")
            )
        );
        assert_eq!(
            summary_header(&s).join(","),
            "trajectory,controller,controller.torque_limit,metric,n,n_failed,mean,sd,median,p05,p95,ci95_low,ci95_high"
        );
        assert_eq!(
            ranking_header(&p).join(","),
            "trajectory,controller.torque_limit,controller,mean_rank,p_best,mean_diff_vs_best,diff_ci95_low,diff_ci95_high,wilcoxon_p,wilcoxon_p_holm"
        );
        assert_eq!(failures_header().join(","), "run,status,message");
        for st in [Status::Ok, Status::Diverged, Status::Failed] {
            assert_eq!(Status::parse(st.as_str()), Some(st));
        }
    }
}
