//! The groups of a study as the report shows them: the cells that differ only in their
//! controller, each controller with its label, its figures' name and its scenario's facts
//! (from [`StudyResults`], built once per cell by the study crate).

use std::collections::BTreeMap;
use std::path::Path;

use fractrack_results::metric::{self, Metric};
use fractrack_results::study::{
    CONTROLLER_AXIS, StudyResults, TRAJECTORY_AXIS, is_controller_file,
};

use crate::model::controller_label;

/// The metrics the report keeps per run, besides the study's `rank_by`: the paper's accuracy
/// measures (its claims, [`crate::claims::PAPER_CLAIMS`]), the rise time, and the torques
/// (peak, and the effort for the RMS). A front-end hands them to the study crate's
/// `results::collect`.
pub const STUDY_REPORT_METRICS: [Metric; 9] = [
    metric::IAE,
    metric::ISE,
    metric::ITAE,
    metric::RMSE,
    metric::MAX_ERROR_LAST_HALF,
    metric::CONVERGENCE_TIME_5CM,
    metric::RISE_TIME,
    metric::PEAK_TORQUE,
    metric::CONTROL_EFFORT,
];

/// One controller of a group.
#[derive(Debug, Clone)]
pub(crate) struct GroupController {
    /// its cell
    pub cell: usize,
    /// the controller axis's value as the tables write it (a kind or a file path)
    pub axis: String,
    /// what the report calls it
    pub label: String,
    /// the name its figures use (file-safe; the paper's kind when that is unique in the
    /// group, so that the paper's controllers keep their colours)
    pub id: String,
    /// the controller kind (`pid`, `fopid`, `fuzzy-pid`, `fuzzy-fopidf`), if two-loop
    pub kind: Option<String>,
    /// whether its gains are scheduled (nothing scheduled to draw otherwise)
    pub fuzzy: bool,
    /// the per-wheel torque limit of its scenario: the lower of `controller.torque_limit` and
    /// the drive's standstill torque `limits.torque_max`, N·m
    pub torque_limit: Option<f64>,
    /// the run's duration, s (steps × dt)
    pub duration: Option<f64>,
}

/// A group: the cells that differ only in their controller (docs/studies.md §2).
#[derive(Debug, Clone)]
pub(crate) struct Group {
    /// the group's index (ranking.csv's order)
    pub index: usize,
    /// its grid values except the controller's and those the whole grid shares (keys with
    /// one value), as `key = value`
    pub keys: Vec<(String, String)>,
    /// the trajectory kind its runs follow
    pub trajectory: String,
    /// its controllers, in the grid's order
    pub controllers: Vec<GroupController>,
}

impl Group {
    /// What the report calls the group: the trajectory alone when that is the only key that
    /// varies (or none does), else `key = value, …`.
    pub(crate) fn title(&self) -> String {
        match self.keys.as_slice() {
            [] => self.trajectory.clone(),
            [(k, v)] if k == TRAJECTORY_AXIS => v.clone(),
            keys => keys
                .iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect::<Vec<_>>()
                .join(", "),
        }
    }

    /// A file-safe name, unique in the study: `g<index>` and the group's values.
    pub(crate) fn slug(&self) -> String {
        let mut s = format!("g{}", self.index);
        for (_, v) in &self.keys {
            s.push('-');
            s.extend(v.chars().map(safe_char));
        }
        s.chars().take(64).collect()
    }

    /// The smallest torque limit of the group's controllers, if any sets one.
    pub(crate) fn torque_limit(&self) -> Option<f64> {
        self.controllers
            .iter()
            .filter_map(|c| c.torque_limit)
            .reduce(f64::min)
    }
}

/// A character as a file name may hold it (A-Z a-z 0-9 . _ -, else `_`).
fn safe_char(c: char) -> char {
    if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
        c
    } else {
        '_'
    }
}

/// A name fit for a file name: [`safe_char`]s, at most 64, not starting with `.`.
pub(crate) fn file_safe(name: &str) -> String {
    let s: String = name.chars().map(safe_char).take(64).collect();
    let s = s.trim_start_matches('.');
    if s.is_empty() {
        "controller".to_owned()
    } else {
        s.to_owned()
    }
}

/// A grid value as the report shows it: a path (the filled-in study makes them absolute) by
/// its folder and file name.
pub(crate) fn short_value(text: &str) -> String {
    let p = Path::new(text);
    if !p.is_absolute() {
        return text.to_owned();
    }
    let name = |q: &Path| q.file_name().map(|f| f.to_string_lossy().into_owned());
    match (p.parent().and_then(name), name(p)) {
        (Some(d), Some(f)) => format!("{d}/{f}"),
        (None, Some(f)) => f,
        _ => text.to_owned(),
    }
}

/// The groups of a study, each with its controllers' kinds, limits and durations.
pub(crate) fn groups(results: &StudyResults) -> Vec<Group> {
    let study = &results.study;
    let ctrl_axis = study.grid.iter().position(|g| g.key == CONTROLLER_AXIS);
    let mut groups: BTreeMap<usize, Group> = BTreeMap::new();
    for (c, cell) in results.cells.iter().enumerate() {
        let (g, ci) = (cell.group, cell.controller);
        let two_loop = cell.two_loop.as_ref();
        let trajectory = cell.trajectory.clone();
        let axis = results
            .controller_names
            .get(ci)
            .cloned()
            .unwrap_or_default();
        let name = if ctrl_axis.is_some() && is_controller_file(&axis) {
            Path::new(&axis)
                .file_stem()
                .map_or(axis.clone(), |s| s.to_string_lossy().into_owned())
        } else {
            axis.clone()
        };
        let group = groups.entry(g).or_insert_with(|| Group {
            index: g,
            keys: study
                .grid
                .iter()
                .zip(&cell.values)
                .filter(|(k, _)| k.key != CONTROLLER_AXIS && k.values.len() > 1)
                .map(|(k, v)| (k.key.clone(), short_value(v)))
                .collect(),
            trajectory,
            controllers: Vec::new(),
        });
        group.controllers.push(GroupController {
            cell: c,
            axis,
            label: controller_label(&name).to_owned(),
            id: file_safe(&name),
            kind: two_loop.map(|t| t.kind.clone()),
            fuzzy: two_loop.is_some_and(|t| t.fuzzy),
            torque_limit: two_loop.and_then(|t| t.torque_limit),
            duration: cell.duration,
        });
    }
    let mut out: Vec<Group> = groups.into_values().collect();
    for g in &mut out {
        // two controller files with the same stem: name them by their folder too
        let labels: Vec<String> = g.controllers.iter().map(|c| c.label.clone()).collect();
        for c in &mut g.controllers {
            if labels.iter().filter(|l| **l == c.label).count() > 1 {
                let p = Path::new(&c.axis);
                let parent = p
                    .parent()
                    .and_then(Path::file_name)
                    .map(|f| f.to_string_lossy().into_owned());
                let stem = p
                    .file_stem()
                    .map_or(c.axis.clone(), |f| f.to_string_lossy().into_owned());
                c.label = match parent {
                    Some(d) => format!("{d}/{stem}"),
                    None => stem,
                };
                c.id = file_safe(&c.label);
            }
        }
        // the paper's kind as the figures' name where it is unique (fixed colours)
        let kinds: Vec<Option<String>> = g.controllers.iter().map(|c| c.kind.clone()).collect();
        let mut ids: Vec<String> = Vec::new();
        for c in &mut g.controllers {
            if let Some(k) = &c.kind {
                if kinds.iter().filter(|x| x.as_ref() == Some(k)).count() == 1 {
                    c.id = k.clone();
                }
            }
            while ids.contains(&c.id) {
                c.id = format!("{}_", c.id.chars().take(62).collect::<String>());
            }
            ids.push(c.id.clone());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_shown_by_their_file_name() {
        assert_eq!(short_value("/a/b/warehouse.csv"), "b/warehouse.csv");
        assert_eq!(short_value("/warehouse.csv"), "warehouse.csv");
        assert_eq!(short_value("lemniscate"), "lemniscate");
    }

    #[test]
    fn file_safe_names() {
        assert_eq!(file_safe("pid"), "pid");
        assert_eq!(file_safe("tuned pid"), "tuned_pid");
        assert_eq!(file_safe(".x"), "x");
        assert_eq!(file_safe(""), "controller");
        assert_eq!(file_safe("."), "controller");
    }
}
