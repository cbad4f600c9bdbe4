//! The paper's claims, stated once as data ([`PAPER_CLAIMS`]), and checked by one function
//! on a *case*: a trajectory of `fractrack paper` (one run per controller) or a group of a
//! study (docs/studies.md §3, the replicates of each controller). Both reports use them:
//! `fractrack paper`'s per trajectory ([`check_claims`]), the study's per group. A claim
//! that one controller is better than another by a metric is a set of paired comparisons
//! over the replicates.
//!
//! A comparison of `better` against `worse` by a metric takes the differences
//! `d_r = x_worse,r − x_better,r` over the replicates where both runs are `ok` with a finite
//! value. The claim's comparisons in the case are one family judged by the one rule of
//! [`fractrack_results::stats::verdict`] (docs/studies.md §3): a comparison **supports** the
//! claim when the data supports a positive mean difference, **contradicts** it when the data
//! supports a negative one, and otherwise cannot tell them apart. Where nothing is drawn —
//! a case of a single replicate (`fractrack paper`'s trajectories), or identical replicates —
//! there is no test: the sign of the (deterministic) difference decides, and the report says
//! so. A claim **holds** in a case when
//! every comparison supports it, **does not hold** when one contradicts it, and is **not
//! shown by this data** otherwise.

use fractrack_results::stats::verdict::{self, Evidence};

use crate::analysis::join_and;
use crate::model::{Comparison, PROPOSED_CONTROLLER, controller_label};
use crate::study_report::groups::Group;
use crate::study_text::{estimate, p_words, percent, quantity};
use fractrack_results::metric::Metric;
use fractrack_results::study::RunTable;

/// The paper's threshold for the rise time of its controller, s (`Tr < 5 s`).
pub const PAPER_RISE_TIME_LIMIT: f64 = 5.0;

/// Whether a claim holds in the results.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// the results agree with the claim
    Holds,
    /// the results contradict the claim
    Fails,
    /// the results cannot decide (the comparisons cannot tell the controllers apart, or a
    /// controller was not run)
    Undecided,
}

impl Verdict {
    /// `holds`, `does not hold`, `not shown by this data`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Holds => "holds",
            Self::Fails => "does not hold",
            Self::Undecided => "not shown by this data",
        }
    }

    /// Holds when all of `n > 0` parts support the claim, fails when one contradicts it.
    fn of(supports: usize, contradicts: usize, n: usize) -> Self {
        if n > 0 && supports == n {
            Self::Holds
        } else if contradicts > 0 {
            Self::Fails
        } else {
            Self::Undecided
        }
    }
}

/// The significance level of the report's statements (the one rule's).
pub use fractrack_results::stats::verdict::ALPHA;

/// How a claim is checked.
#[derive(Debug, Clone, Copy)]
pub enum Rule {
    /// `controller` has a lower value of every metric than each other paper controller
    Lowest {
        /// the controller kind
        controller: &'static str,
        /// the metrics' keys
        metrics: &'static [&'static str],
    },
    /// in each pair `(better, worse)` the first has the lower value of every metric
    Beats {
        /// `(better, worse)` controller kinds
        pairs: &'static [(&'static str, &'static str)],
        /// the metrics' keys
        metrics: &'static [&'static str],
    },
    /// the controller's metric is below `limit` in at least 95 % of its runs
    Below {
        /// the controller kind
        controller: &'static str,
        /// the metric's key
        metric: &'static str,
        /// the bound, in the metric's unit
        limit: f64,
    },
}

/// One claim of the paper and how it is checked.
#[derive(Debug, Clone, Copy)]
pub struct PaperClaim {
    /// the claim in words
    pub claim: &'static str,
    /// where the paper makes it
    pub source: &'static str,
    /// the check
    pub rule: Rule,
}

/// The paper's four controllers, as scenario files name them (`Preset::name` of
/// `fractrack_control`).
pub const PAPER_CONTROLLERS: [&str; 4] = ["pid", "fopid", "fuzzy-pid", "fuzzy-fopidf"];

/// The paper's claims about its controllers.
pub const PAPER_CLAIMS: [PaperClaim; 5] = [
    PaperClaim {
        claim: "Fuzzy-FOPIDF tracks best: the lowest IAE, ISE and ITAE of the four controllers",
        source: "abstract, §5 and conclusion: \"better trajectory tracking compared to the \
                 Fuzzy-PID, PID and FOPID controllers with relatively smaller errors\"",
        rule: Rule::Lowest {
            controller: PROPOSED_CONTROLLER,
            metrics: &["iae", "ise", "itae"],
        },
    },
    PaperClaim {
        claim: "Fuzzy-FOPIDF is also best by the other accuracy measures: the lowest RMSE, max \
                error in the last half, convergence time (5 cm) and rise time of the four \
                controllers",
        source: "abstract: \"better performance in terms of convergence, stability, speed and \
                 tracking accuracy are obtained with the proposed controller\"",
        rule: Rule::Lowest {
            controller: PROPOSED_CONTROLLER,
            metrics: &[
                "rmse",
                "max_error_last_half",
                "convergence_time_5cm",
                "rise_time",
            ],
        },
    },
    PaperClaim {
        claim: "Fractional order beats integer order: FOPID better than PID, Fuzzy-FOPIDF \
                better than Fuzzy-PID (IAE)",
        source: "the premise of the FOPID and Fuzzy-FOPIDF designs (§1, §3)",
        rule: Rule::Beats {
            pairs: &[("fopid", "pid"), ("fuzzy-fopidf", "fuzzy-pid")],
            metrics: &["iae"],
        },
    },
    PaperClaim {
        claim: "Fuzzy gain scheduling beats fixed gains: Fuzzy-PID better than PID, \
                Fuzzy-FOPIDF better than FOPID (IAE)",
        source: "the premise of the fuzzy scheduler (§3: \"the FLC is used to dynamically \
                 determine the K_p, K_i and K_d parameters\")",
        rule: Rule::Beats {
            pairs: &[("fuzzy-pid", "pid"), ("fuzzy-fopidf", "fopid")],
            metrics: &["iae"],
        },
    },
    PaperClaim {
        claim: "Fuzzy-FOPIDF has a rise time Tr < 5 s",
        source: "§5: \"Our controller has a better response time (Tr < 5 s)\"",
        rule: Rule::Below {
            controller: PROPOSED_CONTROLLER,
            metric: "rise_time",
            limit: PAPER_RISE_TIME_LIMIT,
        },
    },
];

/// The runs a claim is checked on: a trajectory of a comparison or a group of a study, with
/// one or more replicates of each controller.
pub(crate) trait Case {
    /// The case's controller of a paper kind, if exactly one has it: (label, index).
    fn controller(&self, kind: &str) -> Option<(&str, usize)>;
    /// The replicates of each controller.
    fn replicates(&self) -> u64;
    /// The value of `metric` in replicate `r` of controller `index`, if that run is `ok` (or
    /// complete) and the value finite.
    fn value(&self, index: usize, r: u64, metric: &str) -> Option<f64>;
}

/// A group of a study: its controllers are cells of the run table.
pub(crate) struct GroupCase<'a> {
    /// the group
    pub group: &'a Group,
    /// the study's runs
    pub runs: &'a RunTable,
    /// the study's replicates
    pub replicates: u64,
}

impl Case for GroupCase<'_> {
    fn controller(&self, kind: &str) -> Option<(&str, usize)> {
        let mut it = self
            .group
            .controllers
            .iter()
            .filter(|c| c.kind.as_deref() == Some(kind));
        let first = it.next()?;
        it.next()
            .is_none()
            .then_some((first.label.as_str(), first.cell))
    }

    fn replicates(&self) -> u64 {
        self.replicates
    }

    fn value(&self, cell: usize, r: u64, metric: &str) -> Option<f64> {
        let m = Metric::named(metric)?;
        self.runs.present(cell as u64 * self.replicates + r, m)
    }
}

/// A trajectory of `fractrack paper`'s comparison: one run per controller, one replicate.
pub(crate) struct TrajectoryCase<'a> {
    /// the comparison
    pub comparison: &'a Comparison,
    /// the trajectory
    pub trajectory: &'a str,
}

impl Case for TrajectoryCase<'_> {
    fn controller(&self, kind: &str) -> Option<(&str, usize)> {
        let c = self.comparison;
        let mut it = c
            .runs
            .iter()
            .enumerate()
            .filter(|(_, r)| r.trajectory == self.trajectory && r.controller == kind);
        let (i, first) = it.next()?;
        it.next()
            .is_none()
            .then_some((controller_label(&first.controller), i))
    }

    fn replicates(&self) -> u64 {
        1
    }

    fn value(&self, index: usize, _: u64, metric: &str) -> Option<f64> {
        let r = self.comparison.runs.get(index)?;
        if r.incomplete.is_some() {
            return None;
        }
        r.metrics.get(metric).filter(|v| v.is_finite())
    }
}

/// A claim checked in one case.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimInCase {
    /// holds, does not hold, or not shown
    pub verdict: Verdict,
    /// one sentence drawn from the numbers
    pub finding: String,
    /// the evidence, one line per comparison
    pub details: Vec<String>,
}

/// Whether the case has each of the paper's four controllers exactly once.
pub(crate) fn has_paper_controllers(case: &impl Case) -> bool {
    PAPER_CONTROLLERS
        .iter()
        .all(|k| case.controller(k).is_some())
}

/// The paired values `(x_better, x_worse)` of a metric over the replicates, as the one
/// rule's [`Evidence`]: `d = x_worse − x_better`.
pub(crate) struct Paired {
    /// the differences (in replicate order), their interval and p-values
    pub evidence: Evidence,
}

impl Paired {
    /// `worse − better` of `metric` for the controllers `better` and `worse` of a case.
    pub(crate) fn of(case: &impl Case, better: usize, worse: usize, metric: &str) -> Self {
        let pairs: Vec<(f64, f64)> = (0..case.replicates())
            .filter_map(|r| {
                Some((
                    case.value(better, r, metric)?,
                    case.value(worse, r, metric)?,
                ))
            })
            .collect();
        Self {
            evidence: Evidence::of(&pairs),
        }
    }

    /// The differences, in replicate order.
    pub(crate) fn d(&self) -> &[f64] {
        &self.evidence.d
    }

    /// The share of the pairs in which `better` is strictly lower.
    pub(crate) fn better_share(&self) -> Option<f64> {
        let d = self.d();
        (!d.is_empty()).then(|| d.iter().filter(|x| **x > 0.0).count() as f64 / d.len() as f64)
    }
}

/// Supports (+1), contradicts (−1) or cannot tell (0): the data supports the difference, or
/// nothing was drawn (a case of one replicate, `single`, or identical replicates) and the
/// sign of the difference decides.
fn direction(p: &Paired, v: &verdict::Verdict, single: bool) -> i8 {
    use verdict::Verdict as V;
    match v {
        V::Supported { .. } | V::Deterministic { .. } => p.evidence.sign(),
        V::TooFew { .. } if single => p.evidence.sign(),
        _ => 0,
    }
}

/// Checks `claim` in one case.
pub(crate) fn check(claim: &PaperClaim, case: &impl Case) -> ClaimInCase {
    let undecided = |why: String| ClaimInCase {
        verdict: Verdict::Undecided,
        finding: why,
        details: Vec::new(),
    };
    let missing = |kind: &str| undecided(format!("no {} to compare", controller_label(kind)));
    let replicates = case.replicates();
    type Entrant<'c> = (&'c str, usize);
    let comparisons: Vec<(Entrant<'_>, Entrant<'_>, &'static str)> = match claim.rule {
        Rule::Lowest {
            controller,
            metrics,
        } => {
            let Some(best) = case.controller(controller) else {
                return missing(controller);
            };
            let mut v = Vec::new();
            for m in metrics {
                for other in PAPER_CONTROLLERS.iter().filter(|k| **k != controller) {
                    if let Some(o) = case.controller(other) {
                        v.push((best, o, *m));
                    }
                }
            }
            v
        }
        Rule::Beats { pairs, metrics } => {
            let mut v = Vec::new();
            for m in metrics {
                for (b, w) in pairs {
                    if let (Some(b), Some(w)) = (case.controller(b), case.controller(w)) {
                        v.push((b, w, *m));
                    }
                }
            }
            v
        }
        Rule::Below {
            controller,
            metric,
            limit,
        } => {
            let Some(c) = case.controller(controller) else {
                return missing(controller);
            };
            return below(case, c, metric, limit);
        }
    };
    let paired: Vec<Paired> = comparisons
        .iter()
        .map(|(b, w, m)| Paired::of(case, b.1, w.1, m))
        .collect();
    let single = replicates == 1;
    let verdicts = verdict::judge(
        &paired
            .iter()
            .map(|p| p.evidence.clone())
            .collect::<Vec<_>>(),
    );
    let mut supports = 0;
    let mut contradicts = 0;
    let mut deterministic = false;
    let mut details = Vec::new();
    for (((b, _), (w, _), m), (p, v)) in comparisons.iter().zip(paired.iter().zip(&verdicts)) {
        let dir = direction(p, v, single);
        match dir {
            1 => supports += 1,
            -1 => contradicts += 1,
            _ => {}
        }
        let metric = Metric::named(m);
        let (label, unit) = metric.map_or((*m, ""), |x| (x.label, x.unit));
        let word = match dir {
            1 => "supports",
            -1 => "contradicts",
            _ => "cannot tell",
        };
        let e = &p.evidence;
        let numbers = match (e.d.len(), e.interval.mean, v) {
            (0, _, _) | (_, None, _) => "no replicate where both ran".to_owned(),
            (1, Some(x), _) => format!("{w} − {b} = {}", quantity(x, unit)),
            (n, _, verdict::Verdict::Deterministic { difference }) => {
                deterministic = true;
                format!(
                    "{w} − {b} = {} in each of {n} replicates: {}",
                    quantity(*difference, unit),
                    v.reason()
                )
            }
            (n, Some(x), _) => format!(
                "{w} − {b} = {}, {}; {b} lower in {} of {n} replicates{}",
                estimate(x, e.interval.low, e.interval.high, unit),
                p_words(e, v),
                percent(p.better_share().unwrap_or(0.0)),
                match v {
                    verdict::Verdict::TooFew { .. } | verdict::Verdict::Identical => {
                        format!(" ({})", v.reason())
                    }
                    _ => String::new(),
                }
            ),
        };
        details.push(format!("{label}: {numbers} — {word}"));
    }
    let n = comparisons.len();
    let rest = n - supports - contradicts;
    let finding = format!(
        "{supports} of {n} comparisons support the claim, {contradicts} {} it{}{}",
        if contradicts == 1 {
            "contradicts"
        } else {
            "contradict"
        },
        if rest > 0 {
            format!(
                ", {rest} cannot tell the controllers apart{}",
                if single { "" } else { " with this data" }
            )
        } else {
            String::new()
        },
        if single {
            " (one replicate: each comparison is the sign of one difference, without a test)"
        } else if deterministic {
            " (identical replicates: a deterministic difference decides by its sign, without a \
             test; 95 % intervals and signed-rank p-values Holm-adjusted over the claim's \
             comparisons otherwise)"
        } else {
            " (95 % intervals; Wilcoxon p-values Holm-adjusted over the claim's comparisons)"
        }
    );
    ClaimInCase {
        verdict: Verdict::of(supports, contradicts, n),
        finding,
        details,
    }
}

/// `metric < limit` in at least 95 % of the controller's runs (failed runs count against).
fn below(case: &impl Case, (name, index): (&str, usize), metric: &str, limit: f64) -> ClaimInCase {
    let replicates = case.replicates();
    let unit = Metric::named(metric).map_or("", |m| m.unit);
    let label = Metric::named(metric).map_or(metric, |m| m.label);
    let values: Vec<Option<f64>> = (0..replicates)
        .map(|r| case.value(index, r, metric))
        .collect();
    let under = values
        .iter()
        .filter(|v| v.is_some_and(|x| x < limit))
        .count();
    let never = values.iter().filter(|v| v.is_none()).count();
    let share = under as f64 / replicates.max(1) as f64;
    let verdict = if share >= 0.95 {
        Verdict::Holds
    } else if share < 0.5 {
        Verdict::Fails
    } else {
        Verdict::Undecided
    };
    let finding = if replicates == 1 {
        match values[0] {
            Some(x) => format!(
                "{name} {label} = {} in its one run ({} {})",
                quantity(x, unit),
                if x < limit { "<" } else { "≥" },
                quantity(limit, unit)
            ),
            None => format!("{name} {label}: no value in its one run (never, or the run not ok)"),
        }
    } else {
        format!(
            "{name} has {label} < {} in {} of its {replicates} runs ({}){}; the claim needs at least 95 %",
            quantity(limit, unit),
            under,
            percent(share),
            if never > 0 {
                format!(", {never} without a value (never, or the run not ok)")
            } else {
                String::new()
            }
        )
    };
    ClaimInCase {
        verdict,
        finding,
        details: Vec::new(),
    }
}

/// Where a claim holds, does not hold and is not shown, over the cases it was checked in:
/// `holds on 3 of 5 (a, b and c); does not hold on 2 of 5 (d and e)`, each verdict and
/// each list of names written by the caller (HTML or text).
pub(crate) fn tally(
    checked: &[(String, Verdict)],
    verdict: impl Fn(Verdict) -> String,
    names: impl Fn(&str) -> String,
) -> String {
    let mut parts = Vec::new();
    for v in [Verdict::Holds, Verdict::Fails, Verdict::Undecided] {
        let of: Vec<&str> = checked
            .iter()
            .filter(|(_, w)| *w == v)
            .map(|(n, _)| n.as_str())
            .collect();
        if !of.is_empty() {
            parts.push(format!(
                "{} on {} of {} ({})",
                verdict(v),
                of.len(),
                checked.len(),
                names(&join_and(&of))
            ));
        }
    }
    parts.join("; ")
}

/// One of the paper's claims, checked on every trajectory of a comparison.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimCheck {
    /// the claim as the paper makes it
    pub claim: String,
    /// whether it holds here: on every trajectory, or not on one
    pub verdict: Verdict,
    /// one sentence stating where it holds
    pub finding: String,
    /// the evidence: per trajectory its finding and the comparisons that do not support the
    /// claim
    pub details: Vec<String>,
}

/// The paper's claims ([`PAPER_CLAIMS`]) checked on each trajectory of the results, each
/// trajectory a case of one replicate: a claim holds when it holds on every trajectory and
/// does not hold when it does not on one.
pub fn check_claims(c: &Comparison) -> Vec<ClaimCheck> {
    let trajectories = c.trajectories();
    PAPER_CLAIMS
        .iter()
        .map(|claim| {
            let mut details = Vec::new();
            let mut checked = Vec::new();
            for traj in &trajectories {
                let k = check(
                    claim,
                    &TrajectoryCase {
                        comparison: c,
                        trajectory: traj,
                    },
                );
                details.push(format!("{traj}: {} — {}", k.verdict.as_str(), k.finding));
                // the comparisons that do not support the claim (all do where it holds)
                details.extend(
                    k.details
                        .iter()
                        .filter(|d| !d.ends_with("— supports"))
                        .map(|d| format!("{traj}: {d}")),
                );
                checked.push((traj.to_string(), k.verdict));
            }
            let holds = checked.iter().filter(|(_, v)| *v == Verdict::Holds).count();
            let fails = checked.iter().filter(|(_, v)| *v == Verdict::Fails).count();
            ClaimCheck {
                claim: claim.claim.to_string(),
                verdict: Verdict::of(holds, fails, checked.len()),
                finding: format!(
                    "By trajectory: {}.",
                    tally(&checked, |v| v.as_str().to_string(), str::to_string)
                ),
                details,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study_report::groups::GroupController;

    fn ctrl(cell: usize, kind: &str) -> GroupController {
        GroupController {
            cell,
            axis: kind.to_owned(),
            label: controller_label(kind).to_owned(),
            id: kind.to_owned(),
            kind: Some(kind.to_owned()),
            fuzzy: kind.starts_with("fuzzy"),
            torque_limit: None,
            duration: Some(1.0),
        }
    }

    fn case<'a>(group: &'a Group, runs: &'a RunTable, replicates: u64) -> GroupCase<'a> {
        GroupCase {
            group,
            runs,
            replicates,
        }
    }

    fn group() -> Group {
        Group {
            index: 0,
            keys: Vec::new(),
            trajectory: "circle".to_owned(),
            controllers: PAPER_CONTROLLERS
                .iter()
                .enumerate()
                .map(|(i, k)| ctrl(i, k))
                .collect(),
        }
    }

    /// IAE of the four controllers (cells 0…3) over `reps` replicates from `f(cell, r)`.
    fn table(reps: u64, f: impl Fn(usize, u64) -> Option<f64>) -> RunTable {
        let v: Vec<Option<f64>> = (0..4)
            .flat_map(|c| (0..reps).map(move |r| (c, r)))
            .map(|(c, r)| f(c, r))
            .collect();
        let mut t = RunTable::new(&[fractrack_results::metric::IAE]);
        for x in v {
            let status = if x.is_some() {
                fractrack_results::study::Status::Ok
            } else {
                fractrack_results::study::Status::Failed
            };
            let mut metrics = [None; fractrack_results::metric::METRICS.len()];
            metrics[0] = x;
            t.push(status, &metrics);
        }
        t
    }

    #[test]
    fn a_clear_difference_supports_or_contradicts_and_noise_cannot_tell() {
        let g = group();
        // fopid better than pid by 0.1 in every replicate, fuzzy-fopidf vs fuzzy-pid: noise
        let runs = table(20, |c, r| {
            let wobble = if r % 2 == 0 { 0.01 } else { -0.01 } * (r as f64 + 1.0);
            Some(match c {
                0 => 1.1 + 0.001 * r as f64,
                1 => 1.0 + 0.001 * r as f64,
                2 => 1.0,
                _ => 1.0 + wobble,
            })
        });
        let fractional = check(&PAPER_CLAIMS[2], &case(&g, &runs, 20));
        assert_eq!(fractional.verdict, Verdict::Undecided, "{fractional:?}");
        assert!(
            fractional.details[0].ends_with("— supports"),
            "{:?}",
            fractional.details
        );
        assert!(
            fractional.details[1].ends_with("— cannot tell"),
            "{:?}",
            fractional.details
        );
        assert!(
            fractional.details[0]
                .starts_with("IAE: PID − FOPID = 0.100 m·s, 95 % CI [0.100, 0.100]")
                || fractional.details[0].starts_with("IAE: PID − FOPID = 0.10"),
            "{:?}",
            fractional.details
        );
        // fuzzy-pid (1.0) worse than... pid 1.1: fuzzy scheduling supported for fuzzy-pid vs pid
        let fuzzy = check(&PAPER_CLAIMS[3], &case(&g, &runs, 20));
        assert!(
            fuzzy.details[0].ends_with("— supports"),
            "{:?}",
            fuzzy.details
        );
        // the lowest-IAE claim: fuzzy-fopidf is not lower than fopid or fuzzy-pid
        let lowest = check(&PAPER_CLAIMS[0], &case(&g, &runs, 20));
        assert_ne!(lowest.verdict, Verdict::Holds);
        // pid better than fopid contradicts "fopid better than pid"
        let reversed = table(20, |c, r| {
            Some(if c == 1 { 1.2 } else { 1.0 } + 0.001 * r as f64)
        });
        let f = check(&PAPER_CLAIMS[2], &case(&g, &reversed, 20));
        assert_eq!(f.verdict, Verdict::Fails);
        assert!(f.details[0].ends_with("— contradicts"), "{:?}", f.details);
    }

    #[test]
    fn one_replicate_is_decided_by_the_sign_and_failed_runs_are_left_out() {
        let g = group();
        let runs = table(1, |c, _| Some([2.0, 1.5, 1.2, 1.0][c]));
        let c = check(&PAPER_CLAIMS[2], &case(&g, &runs, 1));
        assert_eq!(c.verdict, Verdict::Holds);
        assert!(c.finding.contains("one replicate"), "{}", c.finding);
        assert_eq!(c.details[0], "IAE: PID − FOPID = 0.5000 m·s — supports");
        // fopid failed in its one run: nothing to compare
        let failed = table(1, |c, _| (c != 1).then_some(1.0));
        let f = check(&PAPER_CLAIMS[2], &case(&g, &failed, 1));
        assert_eq!(f.verdict, Verdict::Undecided);
        assert!(
            f.details[0].contains("no replicate where both ran"),
            "{:?}",
            f.details
        );
        let p = Paired::of(&case(&g, &failed, 1), 0, 1, "iae");
        assert!(p.d().is_empty() && p.better_share().is_none());
    }
}
