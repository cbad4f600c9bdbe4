//! What the numbers show: the best controller per trajectory and metric, the paper's claims
//! checked against the results, and the peak torques against an actuator's capability.
//!
//! Every statement here is computed from the runs; the wording follows the numbers whichever
//! way they go.

use crate::model::{ActuatorReference, Comparison, PROPOSED_CONTROLLER, controller_label};
use crate::table::{TABLE_COLUMNS, best_controllers, format_value, rank_value};
use fractrack_sim::metrics::{self, Metric};

/// The paper's threshold for the rise time of its controller, s (`Tr < 5 s`).
pub const PAPER_RISE_TIME_LIMIT: f64 = 5.0;

/// Whether a claim holds in the results.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// the results agree with the claim
    Holds,
    /// the results contradict the claim
    Fails,
    /// the results cannot decide (e.g. the proposed controller was not run)
    Undecided,
}

impl Verdict {
    /// `holds`, `does not hold`, `cannot be decided`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Holds => "holds",
            Self::Fails => "does not hold",
            Self::Undecided => "cannot be decided",
        }
    }
}

/// One of the paper's claims, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimCheck {
    /// the claim as the paper makes it
    pub claim: String,
    /// whether it holds here
    pub verdict: Verdict,
    /// one sentence stating what the simulation shows
    pub finding: String,
    /// the evidence, one line per trajectory or metric
    pub details: Vec<String>,
}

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

/// The result of checking "the proposed controller is best on every trajectory" for one metric.
struct BestCheck {
    verdict: Verdict,
    /// `Fuzzy-FOPIDF has the lowest X on k of n trajectories (…)`
    summary: String,
    /// one line per trajectory
    details: Vec<String>,
    /// `trajectory (lowest: controllers)` for each trajectory where it is not best
    losses: Vec<String>,
}

fn best_everywhere(c: &Comparison, col: &Metric) -> BestCheck {
    let trajectories = c.trajectories();
    let key = col.key;
    let with_unit = |v: f64| format!("{} {}", format_value(v), col.unit);
    let mut wins: Vec<&str> = Vec::new();
    let mut details = Vec::new();
    let mut losses = Vec::new();
    for traj in &trajectories {
        let best = best_controllers(c, traj, key);
        let proposed = c.run(traj, PROPOSED_CONTROLLER);
        let best_value = best
            .first()
            .and_then(|b| c.run(traj, b))
            .and_then(|r| rank_value(r, key));
        let own = proposed.and_then(|r| r.metrics.get(key));
        let others: Vec<&str> = best
            .iter()
            .filter(|b| **b != PROPOSED_CONTROLLER)
            .map(|b| controller_label(b))
            .collect();
        let best_labels = join_and(&best.iter().map(|b| controller_label(b)).collect::<Vec<_>>());
        if best.contains(&PROPOSED_CONTROLLER) {
            wins.push(traj);
            let tie = if others.is_empty() {
                String::new()
            } else {
                format!(", tied with {}", join_and(&others))
            };
            let value = best_value.map_or(String::new(), |v| format!(" ({}{tie})", with_unit(v)));
            details.push(format!("{traj}: Fuzzy-FOPIDF lowest{value}"));
            continue;
        }
        let lowest = if best.is_empty() {
            "no controller has a value".to_string()
        } else {
            format!(
                "lowest {best_labels}{}",
                best_value.map_or(String::new(), |v| format!(" ({})", with_unit(v)))
            )
        };
        let own_text = match (proposed, own) {
            (None, _) => "Fuzzy-FOPIDF was not run".to_string(),
            (Some(r), _) if r.incomplete.is_some() => {
                "Fuzzy-FOPIDF's run is incomplete".to_string()
            }
            (Some(_), Some(v)) => match best_value {
                Some(b) if b > 0.0 && v.is_finite() => {
                    format!(
                        "Fuzzy-FOPIDF {} ({}× the lowest)",
                        with_unit(v),
                        format_value(v / b)
                    )
                }
                _ => format!("Fuzzy-FOPIDF {}", with_unit(v)),
            },
            (Some(_), None) => format!("Fuzzy-FOPIDF {}", col.none_text()),
        };
        details.push(format!("{traj}: {lowest}; {own_text}"));
        if proposed.is_some() {
            losses.push(if best.is_empty() {
                format!("{traj} (no value)")
            } else {
                format!("{traj} (lowest: {best_labels})")
            });
        }
    }
    let n = trajectories.len();
    let verdict = if n > 0 && wins.len() == n {
        Verdict::Holds
    } else if !losses.is_empty() {
        Verdict::Fails
    } else {
        Verdict::Undecided
    };
    let summary = format!(
        "Fuzzy-FOPIDF has the lowest {} on {} of {} trajectories{}",
        col.label,
        wins.len(),
        n,
        if wins.is_empty() {
            String::new()
        } else {
            format!(" ({})", join_and(&wins))
        }
    );
    BestCheck {
        verdict,
        summary,
        details,
        losses,
    }
}

fn proposed_present(c: &Comparison) -> bool {
    c.runs.iter().any(|r| r.controller == PROPOSED_CONTROLLER)
}

/// The paper's claims checked against the results.
pub fn check_claims(c: &Comparison) -> Vec<ClaimCheck> {
    let n = c.trajectories().len();
    let mut claims = Vec::new();
    if !proposed_present(c) {
        let finding = format!(
            "The comparison has no run of {} ({PROPOSED_CONTROLLER}); the paper's claims about it \
             cannot be checked.",
            controller_label(PROPOSED_CONTROLLER)
        );
        for claim in [
            "Fuzzy-FOPIDF tracks best on all five trajectories (lowest IAE)",
            "Fuzzy-FOPIDF is also best by the other accuracy measures",
            "Fuzzy-FOPIDF has a rise time Tr < 5 s",
        ] {
            claims.push(ClaimCheck {
                claim: claim.to_string(),
                verdict: Verdict::Undecided,
                finding: finding.clone(),
                details: Vec::new(),
            });
        }
        return claims;
    }

    // 1. Best on every trajectory by IAE.
    let iae = best_everywhere(c, &metrics::IAE);
    claims.push(ClaimCheck {
        claim: "Fuzzy-FOPIDF tracks best on all five trajectories (lowest IAE)".to_string(),
        verdict: iae.verdict,
        finding: format!(
            "The simulation shows: {}{}.",
            iae.summary,
            if n == 5 {
                String::new()
            } else {
                format!(" (this comparison has {n} trajectories, the paper five)")
            }
        ),
        details: iae.details,
    });

    // 2. Best by the other accuracy metrics.
    let mut verdicts = Vec::new();
    let mut details = Vec::new();
    let mut parts = Vec::new();
    for col in [
        metrics::RMSE,
        metrics::MAX_ERROR_LAST_HALF,
        metrics::CONVERGENCE_TIME_5CM,
        metrics::RISE_TIME,
    ] {
        let check = best_everywhere(c, &col);
        verdicts.push(check.verdict);
        let header = col.label;
        parts.push(
            check
                .summary
                .replacen("Fuzzy-FOPIDF has the lowest ", "", 1),
        );
        details.push(if check.losses.is_empty() {
            format!("{header}: lowest wherever it ran")
        } else {
            format!("{header}: not lowest on {}", check.losses.join(", "))
        });
    }
    claims.push(ClaimCheck {
        claim: "Fuzzy-FOPIDF is also best by the other accuracy measures (RMSE, error in the \
                last half, convergence, rise time) on every trajectory"
            .to_string(),
        verdict: if verdicts.iter().all(|v| *v == Verdict::Holds) {
            Verdict::Holds
        } else if verdicts.contains(&Verdict::Fails) {
            Verdict::Fails
        } else {
            Verdict::Undecided
        },
        finding: format!(
            "The simulation shows Fuzzy-FOPIDF lowest by {}.",
            parts.join("; by ")
        ),
        details,
    });

    // 3. Rise time under 5 s.
    let mut details = Vec::new();
    let mut under = 0usize;
    let mut runs = 0usize;
    for traj in c.trajectories() {
        let Some(r) = c.run(traj, PROPOSED_CONTROLLER) else {
            details.push(format!("{traj}: Fuzzy-FOPIDF was not run"));
            continue;
        };
        runs += 1;
        let tr = r.metrics.rise_time.filter(|v| v.is_finite());
        let ok = r.incomplete.is_none() && tr.is_some_and(|v| v < PAPER_RISE_TIME_LIMIT);
        if ok {
            under += 1;
        }
        details.push(match (tr, &r.incomplete) {
            (_, Some(why)) => format!("{traj}: run incomplete ({why})"),
            (Some(v), None) => format!(
                "{traj}: Tr = {} s ({} 5 s)",
                format_value(v),
                if v < PAPER_RISE_TIME_LIMIT {
                    "<"
                } else {
                    "≥"
                }
            ),
            (None, None) => {
                format!("{traj}: Tr never (the error does not decay to 10 % of its peak)")
            }
        });
    }
    let verdict = if runs == 0 {
        Verdict::Undecided
    } else if under == runs && runs == n {
        Verdict::Holds
    } else if under < runs {
        Verdict::Fails
    } else {
        Verdict::Undecided
    };
    claims.push(ClaimCheck {
        claim: "Fuzzy-FOPIDF has a rise time Tr < 5 s".to_string(),
        verdict,
        finding: format!(
            "The simulation shows Tr < 5 s for Fuzzy-FOPIDF on {under} of {runs} trajectories."
        ),
        details,
    });

    // 4. Ranking: Fuzzy-FOPIDF first.
    let ranking = mean_ranking(c, "iae");
    let first = ranking.first().map(|(c, _)| c.as_str());
    let top_rank = ranking.first().map(|(_, r)| *r);
    let proposed_rank = ranking
        .iter()
        .find(|(c, _)| c == PROPOSED_CONTROLLER)
        .map(|(_, r)| *r);
    let verdict = match (proposed_rank, top_rank) {
        (Some(p), Some(t)) if p <= t => Verdict::Holds,
        (Some(_), Some(_)) => Verdict::Fails,
        _ => Verdict::Undecided,
    };
    let order: Vec<String> = ranking
        .iter()
        .map(|(c, r)| format!("{} {:.2}", controller_label(c), r))
        .collect();
    claims.push(ClaimCheck {
        claim:
            "Ranking: Fuzzy-FOPIDF first overall, ahead of Fuzzy-PID, FOPID and PID (by mean IAE \
                rank over the trajectories)"
                .to_string(),
        verdict,
        finding: format!(
            "The simulation ranks {} first by mean IAE rank over the trajectories.",
            first.map_or("no controller".to_string(), |f| controller_label(f)
                .to_string())
        ),
        details: vec![format!("mean IAE rank (1 = best): {}", order.join(", "))],
    });
    claims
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
            .filter(|b| b.trajectory == traj && b.metric != metrics::PEAK_TORQUE)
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
        // fuzzy-fopidf (ci = 3) lowest everywhere, rise time 2 s
        let c = comparison(|_, ci| 10.0 - ci as f64, |_| Some(2.0));
        let claims = check_claims(&c);
        assert_eq!(claims.len(), 4);
        assert_eq!(claims[0].verdict, Verdict::Holds, "{:?}", claims[0]);
        assert!(
            claims[0].finding.contains("5 of 5"),
            "{}",
            claims[0].finding
        );
        assert_eq!(claims[1].verdict, Verdict::Holds, "{:?}", claims[1]);
        assert_eq!(claims[2].verdict, Verdict::Holds, "{:?}", claims[2]);
        assert_eq!(claims[3].verdict, Verdict::Holds, "{:?}", claims[3]);
        assert!(
            claims[3].finding.contains("Fuzzy-FOPIDF first"),
            "{}",
            claims[3].finding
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
        assert!(
            claims[0].finding.contains("3 of 5"),
            "{}",
            claims[0].finding
        );
        assert!(
            claims[0]
                .finding
                .contains("l-shape, sinusoid and lemniscate"),
            "{}",
            claims[0].finding
        );
        assert!(
            claims[0].details[0].contains(
                "line: lowest PID (1.000 m·s); Fuzzy-FOPIDF 2.000 m·s (2.000× the lowest)"
            ),
            "{:?}",
            claims[0].details
        );
        assert!(
            claims[0].details[1].starts_with("l-shape: Fuzzy-FOPIDF lowest (2.000 m·s)"),
            "{:?}",
            claims[0].details
        );
        assert!(
            claims[1].details[0].contains("not lowest on line (lowest: PID), circle (lowest: PID)"),
            "{:?}",
            claims[1].details
        );
        assert_eq!(claims[1].verdict, Verdict::Fails);
        assert_eq!(claims[2].verdict, Verdict::Fails);
        assert!(
            claims[2].finding.contains("3 of 5"),
            "{}",
            claims[2].finding
        );
        assert!(claims[2].details.iter().any(|d| d.contains("never")));
        assert!(
            claims[2]
                .details
                .iter()
                .any(|d| d.contains("7.500 s (≥ 5 s)"))
        );
    }

    #[test]
    fn ranking_and_claims_without_the_proposed_controller() {
        let mut c = comparison(|_, ci| 1.0 + ci as f64, |_| Some(1.0));
        c.runs.retain(|r| r.controller != "fuzzy-fopidf");
        let claims = check_claims(&c);
        assert!(claims.iter().all(|k| k.verdict == Verdict::Undecided));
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
