//! The statistics of a whole study, streamed from its runs in run order
//! (docs/studies.md §3–4): `summary.csv`'s rows per cell and metric, `ranking.csv`'s rows
//! per group and controller, and each cell's representative run.
//!
//! Memory: the runs arrive in run order, so exactly one cell is open at a time, and it holds
//! its runs' metrics (replicates × metrics numbers) until it is complete; a group holds one
//! `rank_by` value per run of the group until its last cell is complete. With the
//! `controller` key last in the grid (the usual layout) a group's cells are consecutive and
//! one group is open at a time; otherwise every group is open until the grid's last cells,
//! at one `Option<f64>` per run. What is kept after a cell or group closes is its rows only.

use std::collections::BTreeMap;

use crate::plan::Plan;
use crate::record::{RunRecord, opt_text, value_text};
use crate::study_file::CONTROLLER_AXIS;
use fractrack_results::stats::ranking::rank_group;
use fractrack_results::stats::summary::SummaryAccumulator;
use fractrack_results::study::{RankingRow, Status, SummaryRow};
use fractrack_results::study_metric;

/// The open cell: its index, one accumulator per metric, and its `(run, rank_by value)`s.
struct OpenCell {
    index: usize,
    metrics: Vec<SummaryAccumulator>,
    rank_values: Vec<(u64, f64)>,
}

struct OpenGroup {
    values: Vec<Vec<Option<f64>>>,
    /// per controller, the replicates whose run is `ok` and reached its goal (tracker
    /// studies)
    successes: Vec<u64>,
    missing: u64,
}

/// Consumes the runs of a plan, in run order, and keeps the study's rows.
pub struct StudyStats<'p> {
    plan: &'p Plan,
    metrics: usize,
    rank_by: usize,
    /// `success`'s index in the records of a tracker study
    success: Option<usize>,
    next: u64,
    cell: Option<OpenCell>,
    groups: BTreeMap<usize, OpenGroup>,
    summary: Vec<SummaryRow>,
    ranking: Vec<RankingRow>,
    representative: Vec<Option<u64>>,
}

impl<'p> StudyStats<'p> {
    /// For the runs of `plan` (the records' metrics in the order of
    /// [`Plan::metric_columns`]).
    pub fn new(plan: &'p Plan) -> Self {
        let columns = plan.metric_columns();
        let rank_by = columns
            .iter()
            .position(|m| *m == plan.study().rank_by)
            .unwrap_or(0);
        let success = columns.iter().position(|m| *m == study_metric::SUCCESS);
        Self {
            plan,
            metrics: columns.len(),
            rank_by,
            success,
            next: 0,
            cell: None,
            groups: BTreeMap::new(),
            summary: Vec::new(),
            ranking: Vec::new(),
            representative: vec![None; plan.cells().len()],
        }
    }

    /// Adds the next run. Runs must come in run order, each once: a record out of order is
    /// refused (`Err` with the run expected).
    pub fn push(&mut self, r: &RunRecord) -> Result<(), u64> {
        if r.run != self.next {
            return Err(self.next);
        }
        self.next += 1;
        let reps = self.plan.study().replicates;
        let cell = (r.run / reps) as usize;
        let replicate = (r.run % reps) as usize;
        let ok = r.status == Status::Ok;
        let metrics = self.metrics;
        let open = self.cell.get_or_insert_with(|| OpenCell {
            index: cell,
            metrics: vec![SummaryAccumulator::new(); metrics],
            rank_values: Vec::new(),
        });
        debug_assert_eq!(open.index, cell);
        for (m, a) in open.metrics.iter_mut().enumerate() {
            a.push(ok, r.metrics.get(m).copied().flatten());
        }
        // in a tracker study, a run that did not reach its goal ranks after every run that
        // did, as a non-finite value does (docs/studies.md §3)
        let succeeded = self
            .success
            .map(|i| ok && r.metrics.get(i).copied().flatten() == Some(1.0));
        let value = r
            .metrics
            .get(self.rank_by)
            .copied()
            .flatten()
            .filter(|v| ok && v.is_finite() && succeeded != Some(false));
        if let Some(v) = value {
            open.rank_values.push((r.run, v));
        }
        let (group, controller) = self.plan.group_of(cell);
        let per_group = self.controllers();
        let g = self.groups.entry(group).or_insert_with(|| OpenGroup {
            values: vec![vec![None; reps as usize]; per_group],
            successes: vec![0; per_group],
            missing: per_group as u64 * reps,
        });
        g.values[controller][replicate] = value;
        if succeeded == Some(true) {
            g.successes[controller] += 1;
        }
        g.missing -= 1;
        if replicate as u64 + 1 == reps {
            self.close_cell();
        }
        if self.groups.get(&group).is_some_and(|g| g.missing == 0)
            && let Some(g) = self.groups.remove(&group)
        {
            self.close_group(group, g);
        }
        Ok(())
    }

    fn controllers(&self) -> usize {
        let s = self.plan.study();
        s.grid_index(CONTROLLER_AXIS)
            .map_or(1, |j| s.grid[j].values.len())
    }

    fn close_cell(&mut self) {
        let Some(OpenCell {
            index: cell,
            metrics,
            mut rank_values,
        }) = self.cell.take()
        else {
            return;
        };
        for (metric, a) in metrics.iter().enumerate() {
            self.summary.push(SummaryRow {
                cell,
                metric,
                n_failed: a.n_failed(),
                summary: a.summary(),
            });
        }
        // the run whose rank_by value is the median (lower middle), ties by run order
        rank_values.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        if !rank_values.is_empty() {
            self.representative[cell] = Some(rank_values[(rank_values.len() - 1) / 2].0);
        }
    }

    fn close_group(&mut self, group: usize, g: OpenGroup) {
        let names = self.controller_names();
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let reps = self.plan.study().replicates as f64;
        for (controller, rank) in rank_group(&names, &g.values).into_iter().enumerate() {
            let success_rate = self
                .success
                .map(|_| g.successes.get(controller).copied().unwrap_or(0) as f64 / reps);
            self.ranking.push(RankingRow {
                group,
                controller,
                rank,
                success_rate,
            });
        }
    }

    /// The controllers' names: the axis's values, or the base's controller kind.
    pub fn controller_names(&self) -> Vec<String> {
        let s = self.plan.study();
        match s.grid_index(CONTROLLER_AXIS) {
            Some(j) => s.grid[j].values.iter().map(value_text).collect(),
            None => vec![
                self.plan.cells()[0]
                    .scenario
                    .get("controller")
                    .and_then(|c| c.get("kind"))
                    .map(value_text)
                    .unwrap_or_default(),
            ],
        }
    }

    /// Whether every run has been pushed.
    pub fn is_complete(&self) -> bool {
        self.next == self.plan.len()
    }

    /// `summary.csv`'s rows so far (cells in run order, metrics in key order).
    pub fn summary(&self) -> &[SummaryRow] {
        &self.summary
    }

    /// `ranking.csv`'s rows, groups in run order, controllers in the grid's order.
    pub fn ranking(&self) -> Vec<RankingRow> {
        let mut rows = self.ranking.clone();
        rows.sort_by_key(|r| (r.group, r.controller));
        rows
    }

    /// Each cell's representative run (`None` when no run of the cell is `ok` with a finite
    /// `rank_by` value).
    pub fn representative(&self) -> &[Option<u64>] {
        &self.representative
    }

    /// A `summary.csv` row as text (see [`crate::columns::summary_header`]).
    pub fn summary_text(&self, row: &SummaryRow) -> Vec<String> {
        let s = &row.summary;
        let mut out: Vec<String> = self.plan.cells()[row.cell]
            .values
            .iter()
            .map(value_text)
            .collect();
        out.push(
            self.plan
                .metric_columns()
                .get(row.metric)
                .map_or(String::new(), |m| m.key.to_owned()),
        );
        out.push(s.n.to_string());
        out.push(row.n_failed.to_string());
        for v in [
            s.mean,
            s.sd,
            s.median,
            s.p05,
            s.p95,
            s.ci95_low,
            s.ci95_high,
        ] {
            out.push(opt_text(v));
        }
        out
    }

    /// A `ranking.csv` row as text (see [`crate::columns::ranking_header`]).
    pub fn ranking_text(&self, row: &RankingRow) -> Vec<String> {
        let study = self.plan.study();
        // the group's first cell carries its grid values
        let cell = (0..self.plan.cells().len())
            .find(|&c| self.plan.group_of(c).0 == row.group)
            .unwrap_or(0);
        let mut out: Vec<String> = study
            .grid
            .iter()
            .zip(&self.plan.cells()[cell].values)
            .filter(|(g, _)| g.key != CONTROLLER_AXIS)
            .map(|(_, v)| value_text(v))
            .collect();
        out.push(
            self.controller_names()
                .get(row.controller)
                .cloned()
                .unwrap_or_default(),
        );
        let r = &row.rank;
        out.push(opt_text(Some(r.mean_rank)));
        out.push(opt_text(Some(r.p_best)));
        for v in [
            r.mean_diff_vs_best,
            r.diff_ci95_low,
            r.diff_ci95_high,
            r.wilcoxon_p,
            r.wilcoxon_p_holm,
        ] {
            out.push(opt_text(v));
        }
        if self.plan.has_path_metrics() {
            out.push(opt_text(row.success_rate));
        }
        out
    }
}
