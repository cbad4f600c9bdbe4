//! What the numbers show: the best controller per trajectory and metric, the paper's claims
//! checked against the results ([`crate::claims`], the same claims as the study report's),
//! and the peak torques against an actuator's capability.
//!
//! Every statement here is computed from the runs; the wording follows the numbers whichever
//! way they go.

pub use crate::claims::{ClaimCheck, PAPER_RISE_TIME_LIMIT, Verdict, check_claims};
use crate::model::{ActuatorReference, Comparison, controller_label};
use crate::table::{TABLE_COLUMNS, best_controllers, format_value, rank_value};
use fractrack_results::metric::{self, Metric};

/// The best controllers of one trajectory for one metric.
#[derive(Debug, Clone, PartialEq)]
pub struct BestEntry {
    /// trajectory name
    pub trajectory: String,
    /// the metric
    pub metric: Metric,
    /// the best controllers (several on a tie; none when no run has a value)
    pub controllers: Vec<String>,
    /// the best value, SI
    pub value: Option<f64>,
}

/// One run's peak torque against the actuator reference.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueRow {
    /// trajectory name
    pub trajectory: String,
    /// controller name
    pub controller: String,
    /// the run's peak wheel torque, N·m
    pub peak_torque: Option<f64>,
    /// peak / continuous reference torque
    pub ratio_continuous: Option<f64>,
    /// peak / stall torque, if a stall torque is known
    pub ratio_stall: Option<f64>,
}

/// Peak torques against an actuator.
#[derive(Debug, Clone, PartialEq)]
pub struct TorqueFinding {
    /// the reference used
    pub actuator: ActuatorReference,
    /// one row per run, input order
    pub rows: Vec<TorqueRow>,
    /// statements computed from the rows
    pub statements: Vec<String>,
}

/// Everything the report states about the results.
#[derive(Debug, Clone, PartialEq)]
pub struct Findings {
    /// best per trajectory (in trajectory order) and table metric (in column order)
    pub best: Vec<BestEntry>,
    /// short statements summarising the comparison
    pub summary: Vec<String>,
    /// the paper's claims, checked
    pub claims: Vec<ClaimCheck>,
    /// controllers by mean IAE rank over the trajectories, best first: (name, mean rank)
    pub iae_ranking: Vec<(String, f64)>,
    /// runs that did not complete: (trajectory, controller, reason)
    pub incomplete: Vec<(String, String, String)>,
    /// peak torques against the actuator, if a reference was given
    pub torque: Option<TorqueFinding>,
}

fn label_list(names: &[String]) -> String {
    let labels: Vec<&str> = names.iter().map(|n| controller_label(n)).collect();
    join_and(&labels)
}

/// `a`, `a and b`, `a, b and c`.
pub(crate) fn join_and(items: &[&str]) -> String {
    match items {
        [] => "none".to_string(),
        [a] => (*a).to_string(),
        [init @ .., last] => format!("{} and {}", init.join(", "), last),
    }
}

/// The best controllers per trajectory and table metric.
pub fn best_table(c: &Comparison) -> Vec<BestEntry> {
    let mut out = Vec::new();
    for traj in c.trajectories() {
        for col in TABLE_COLUMNS {
            let controllers: Vec<String> = best_controllers(c, traj, col.key)
                .into_iter()
                .map(str::to_string)
                .collect();
            let value = controllers
                .first()
                .and_then(|ctrl| c.run(traj, ctrl))
                .and_then(|r| rank_value(r, col.key));
            out.push(BestEntry {
                trajectory: traj.to_string(),
                metric: col,
                controllers,
                value,
            });
        }
    }
    out
}

/// Ranks of each controller by `key` per trajectory (1 = best, ties share the lower rank;
/// unrankable values rank after all rankable ones), averaged over the trajectories the
/// controller ran on; best first, ties in controller order.
pub fn mean_ranking(c: &Comparison, key: &str) -> Vec<(String, f64)> {
    let controllers = c.controllers();
    let mut sums = vec![(0.0f64, 0usize); controllers.len()];
    for traj in c.trajectories() {
        let runs: Vec<_> = c.runs_of(traj).collect();
        let values: Vec<Option<f64>> = runs.iter().map(|r| rank_value(r, key)).collect();
        for (i, r) in runs.iter().enumerate() {
            let rank = match values[i] {
                Some(v) => 1 + values.iter().filter(|w| w.is_some_and(|w| w < v)).count(),
                None => 1 + values.iter().filter(|w| w.is_some()).count(),
            };
            if let Some(ci) = controllers.iter().position(|c| *c == r.controller) {
                sums[ci].0 += rank as f64;
                sums[ci].1 += 1;
            }
        }
    }
    let mut out: Vec<(String, f64)> = controllers
        .iter()
        .zip(&sums)
        .filter(|(_, (_, n))| *n > 0)
        .map(|(c, (s, n))| (c.to_string(), s / *n as f64))
        .collect();
    out.sort_by(|a, b| a.1.total_cmp(&b.1));
    out
}

/// Peak torques against an actuator reference.
pub fn torque_finding(c: &Comparison, actuator: &ActuatorReference) -> TorqueFinding {
    let rows: Vec<TorqueRow> = c
        .runs
        .iter()
        .map(|r| {
            let peak = Some(r.metrics.peak_torque).filter(|v| v.is_finite());
            TorqueRow {
                trajectory: r.trajectory.clone(),
                controller: r.controller.clone(),
                peak_torque: peak,
                ratio_continuous: peak.map(|p| p / actuator.continuous_torque),
                ratio_stall: peak.zip(actuator.stall_torque).map(|(p, s)| p / s),
            }
        })
        .collect();
    let with_peak: Vec<&TorqueRow> = rows.iter().filter(|r| r.peak_torque.is_some()).collect();
    let above = with_peak
        .iter()
        .filter(|r| r.ratio_continuous.is_some_and(|q| q > 1.0))
        .count();
    let mut statements = vec![format!(
        "{above} of {} runs have a peak wheel torque above the {} N·m that the reference ({}) \
         sustains.",
        with_peak.len(),
        format_value(actuator.continuous_torque),
        actuator.name
    )];
    if let Some(stall) = actuator.stall_torque {
        let above_stall = with_peak
            .iter()
            .filter(|r| r.ratio_stall.is_some_and(|q| q > 1.0))
            .count();
        statements.push(format!(
            "{above_stall} of {} runs exceed the stall torque of {} N·m.",
            with_peak.len(),
            format_value(stall)
        ));
    }
    let max = with_peak.iter().copied().max_by(|a, b| {
        a.peak_torque
            .unwrap_or(0.0)
            .total_cmp(&b.peak_torque.unwrap_or(0.0))
    });
    if let Some(m) = max {
        let p = m.peak_torque.unwrap_or(0.0);
        statements.push(format!(
            "The largest peak is {} N·m ({} on {}), {}× the reference torque.",
            format_value(p),
            controller_label(&m.controller),
            m.trajectory,
            format_value(p / actuator.continuous_torque)
        ));
    }
    for ctrl in c.controllers() {
        let peaks: Vec<f64> = rows
            .iter()
            .filter(|r| r.controller == ctrl)
            .filter_map(|r| r.peak_torque)
            .collect();
        if let Some(mx) = peaks.iter().copied().reduce(f64::max) {
            statements.push(format!(
                "{}: peak torques up to {} N·m over its {} run(s).",
                controller_label(ctrl),
                format_value(mx),
                peaks.len()
            ));
        }
    }
    TorqueFinding {
        actuator: actuator.clone(),
        rows,
        statements,
    }
}

/// Everything the report states, computed from the runs.
pub fn analyse(c: &Comparison, actuator: Option<&ActuatorReference>) -> Findings {
    let best = best_table(c);
    let mut summary = Vec::new();
    for traj in c.trajectories() {
        // group the metrics by their winners, in column order of first appearance
        let mut groups: Vec<(String, Vec<String>)> = Vec::new();
        for b in best
            .iter()
            .filter(|b| b.trajectory == traj && b.metric != metric::PEAK_TORQUE)
        {
            let col = b.metric;
            let who = match b.controllers.len() {
                0 => "no controller has".to_string(),
                1 => format!("{} has", label_list(&b.controllers)),
                _ => format!("{} have", label_list(&b.controllers)),
            };
            let what = format!(
                "{}{}",
                col.label,
                b.value.map_or(String::new(), |v| format!(
                    " ({} {})",
                    format_value(v),
                    col.unit
                ))
            );
            match groups.iter_mut().find(|(w, _)| *w == who) {
                Some((_, list)) => list.push(what),
                None => groups.push((who, vec![what])),
            }
        }
        let parts: Vec<String> = groups
            .iter()
            .map(|(who, list)| {
                let list: Vec<&str> = list.iter().map(String::as_str).collect();
                format!("{who} the lowest {}", join_and(&list))
            })
            .collect();
        summary.push(format!("{traj}: {}.", parts.join("; ")));
    }
    let iae_ranking = mean_ranking(c, "iae");
    if let Some((first, rank)) = iae_ranking.first() {
        summary.push(format!(
            "Over all trajectories, {} has the best mean IAE rank ({:.2}).",
            controller_label(first),
            rank
        ));
    }
    let incomplete: Vec<(String, String, String)> = c
        .runs
        .iter()
        .filter_map(|r| {
            r.incomplete
                .as_ref()
                .map(|why| (r.trajectory.clone(), r.controller.clone(), why.clone()))
        })
        .collect();
    if !incomplete.is_empty() {
        summary.push(format!(
            "{} run(s) did not complete and are not ranked.",
            incomplete.len()
        ));
    }
    Findings {
        best,
        summary,
        claims: check_claims(c),
        iae_ranking,
        incomplete,
        torque: actuator.map(|a| torque_finding(c, a)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Metrics, RunData, Series, Setup};

    const TRAJ: [&str; 5] = ["line", "l-shape", "sinusoid", "circle", "lemniscate"];
    const CTRL: [&str; 4] = ["pid", "fopid", "fuzzy-pid", "fuzzy-fopidf"];

    /// `score(traj, ctrl)` gives the IAE; every other metric is derived from it.
    fn comparison(
        score: impl Fn(usize, usize) -> f64,
        rise: impl Fn(usize) -> Option<f64>,
    ) -> Comparison {
        let mut runs = Vec::new();
        for (ti, t) in TRAJ.iter().enumerate() {
            for (ci, c) in CTRL.iter().enumerate() {
                let s = score(ti, ci);
                runs.push(RunData {
                    trajectory: t.to_string(),
                    controller: c.to_string(),
                    series: Series::default(),
                    metrics: Metrics {
                        iae: s,
                        ise: s * s,
                        itae: 2.0 * s,
                        rmse: s / 10.0,
                        max_error_last_half: Some(s / 100.0),
                        convergence_time_5cm: Some(s),
                        rise_time: if *c == "fuzzy-fopidf" {
                            rise(ti)
                        } else {
                            Some(s)
                        },
                        peak_torque: 1.0 + ci as f64 + ti as f64,
                        ..Metrics::UNAVAILABLE
                    },
                    incomplete: None,
                });
            }
        }
        Comparison {
            setup: Setup::new("t"),
            runs,
        }
    }

    #[test]
    fn claims_hold_when_the_proposed_controller_wins() {
        // fuzzy-fopidf (ci = 3) lowest everywhere, rise time 2 s; fractional below integer
        // order and fuzzy below fixed gains
        let c = comparison(|_, ci| 10.0 - ci as f64, |_| Some(2.0));
        let claims = check_claims(&c);
        assert_eq!(claims.len(), crate::claims::PAPER_CLAIMS.len());
        for k in &claims {
            assert_eq!(k.verdict, Verdict::Holds, "{k:?}");
        }
        assert_eq!(
            claims[0].finding,
            "By trajectory: holds on 5 of 5 (line, l-shape, sinusoid, circle and lemniscate)."
        );
        // where a claim holds, its trajectories' findings are the evidence
        assert_eq!(claims[0].details.len(), 5, "{:?}", claims[0].details);
        assert!(
            claims[0].details[0].starts_with(
                "line: holds — 9 of 9 comparisons support the claim, 0 contradict it (one \
                 replicate"
            ),
            "{:?}",
            claims[0].details
        );
    }

    #[test]
    fn claims_fail_when_the_numbers_say_so() {
        // PID (ci = 0) lowest on line and circle, fuzzy-fopidf elsewhere; one rise time never,
        // one ≥ 5 s
        let c = comparison(
            |ti, ci| match (ti, ci) {
                (0 | 3, 0) => 1.0,
                (_, 3) => 2.0,
                _ => 5.0 + ci as f64,
            },
            |ti| match ti {
                1 => None,
                2 => Some(7.5),
                _ => Some(1.0),
            },
        );
        let claims = check_claims(&c);
        assert_eq!(claims[0].verdict, Verdict::Fails);
        assert_eq!(
            claims[0].finding,
            "By trajectory: holds on 3 of 5 (l-shape, sinusoid and lemniscate); does not hold \
             on 2 of 5 (line and circle)."
        );
        assert!(
            claims[0]
                .details
                .iter()
                .any(|d| d == "line: IAE: PID − Fuzzy-FOPIDF = −1.000 m·s — contradicts"),
            "{:?}",
            claims[0].details
        );
        let rise = &claims[4];
        assert_eq!(rise.verdict, Verdict::Fails);
        assert!(
            rise.finding
                .contains("does not hold on 2 of 5 (l-shape and sinusoid)"),
            "{}",
            rise.finding
        );
        assert!(
            rise.details
                .iter()
                .any(|d| d.starts_with("l-shape: does not hold") && d.contains("no value")),
            "{:?}",
            rise.details
        );
        assert!(
            rise.details
                .iter()
                .any(|d| d.contains("7.500 s in its one run (≥ 5.000 s)")),
            "{:?}",
            rise.details
        );
    }

    #[test]
    fn ranking_and_claims_without_the_proposed_controller() {
        let mut c = comparison(|_, ci| 1.0 + ci as f64, |_| Some(1.0));
        c.runs.retain(|r| r.controller != "fuzzy-fopidf");
        let claims = check_claims(&c);
        for k in [0, 1, 4] {
            assert_eq!(claims[k].verdict, Verdict::Undecided, "{:?}", claims[k]);
            assert!(
                claims[k].details[0].ends_with("no Fuzzy-FOPIDF to compare"),
                "{:?}",
                claims[k].details
            );
        }
        // FOPID (2) is worse than PID (1): the one fractional-order pair left contradicts
        assert_eq!(claims[2].verdict, Verdict::Fails, "{:?}", claims[2]);
        let ranking = mean_ranking(&c, "iae");
        assert_eq!(ranking[0], ("pid".to_string(), 1.0));
        assert_eq!(ranking[2], ("fuzzy-pid".to_string(), 3.0));
    }

    #[test]
    fn torque_against_actuator() {
        let c = comparison(|_, ci| 1.0 + ci as f64, |_| Some(1.0));
        let a = ActuatorReference {
            name: "test drive".into(),
            continuous_torque: 4.0,
            stall_torque: Some(7.5),
            source: "synthetic".into(),
        };
        let f = torque_finding(&c, &a);
        // peaks are 1 + ci + ti in 1..=8: above 4 → 20 − (#≤4) ; ≤4: (ti+ci ≤ 3)
        let le4 = (0..5)
            .flat_map(|t| (0..4).map(move |c| (t, c)))
            .filter(|(t, c)| t + c <= 3)
            .count();
        assert!(
            f.statements[0].starts_with(&format!("{} of 20 runs", 20 - le4)),
            "{}",
            f.statements[0]
        );
        assert!(
            f.statements[1].starts_with("1 of 20 runs exceed the stall"),
            "{}",
            f.statements[1]
        );
        assert!(
            f.statements[2].contains("8.000 N·m (Fuzzy-FOPIDF on lemniscate)"),
            "{}",
            f.statements[2]
        );
    }

    #[test]
    fn summary_names_the_best() {
        let c = comparison(
            |ti, ci| {
                if ti == 0 && ci == 1 {
                    0.5
                } else {
                    2.0 + ci as f64
                }
            },
            |_| Some(1.0),
        );
        let f = analyse(&c, None);
        assert!(
            f.summary[0].starts_with("line: FOPID has the lowest IAE (0.5000 m·s)"),
            "{}",
            f.summary[0]
        );
        assert!(
            f.summary[1]
                .starts_with("l-shape: PID has the lowest IAE (2.000 m·s), RMSE (0.2000 m)"),
            "{}",
            f.summary[1]
        );
        assert!(f.torque.is_none());
        // a tie takes the plural
        let tie = analyse(&comparison(|_, _| 1.0, |_| Some(1.0)), None);
        assert!(
            tie.summary[0]
                .starts_with("line: PID, FOPID, Fuzzy-PID and Fuzzy-FOPIDF have the lowest IAE"),
            "{}",
            tie.summary[0]
        );
    }
}
