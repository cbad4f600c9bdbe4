//! `/diagnostics`: how the controller node reports a tracker's fault, and how the simulated
//! robot reads the report back.
//!
//! A tracker step that cannot give a command ([`TrackerFault`]: MPC's solver not converging,
//! a non-finite command) ends an in-process run, failed, with the fault and its time
//! (`the tracker failed at t = 0.35 s: …`). A controller node cannot end the robot's run: it
//! sends a zero command for that period (the robot stops) and reports the fault. The report
//! is a `diagnostic_msgs/msg/DiagnosticArray` on `/diagnostics`, the topic ROS 2's
//! diagnostic tools (`rqt_robot_monitor`, the diagnostic aggregator) read, stamped as the
//! zero command it goes with and sent [`REPORT_LEAD`] before it, with one status:
//!
//! | field | value |
//! |---|---|
//! | `level` | `ERROR` (2) |
//! | `name` | `fractrack node: <kind> tracker` ([`STATUS_PREFIX`]) |
//! | `message` | the in-process run's words: `the tracker failed at t = 0.35 s: the Clarabel solver stopped with status MaxIterations` |
//! | `values` | `t` (the tracker's time, s, as Rust prints an `f64`: it parses back to the same bits), `fault` (`solver` or `non-finite`), then `solver` and `status`, or `what`; `faults` (how many so far) |
//!
//! fractrack's simulated robot in lockstep ([`crate::sim_node`]) takes the report stamped as
//! the period's command and ends the run as the in-process run ends: failed, at that period's
//! time, with that fault (and the same files, message and exit status as `fractrack run`).

use fractrack_ros2msg::diagnostic_msgs::{DiagnosticArray, DiagnosticStatus, KeyValue};
use fractrack_ros2msg::std_msgs::Header;
use fractrack_sim::SimError;
use fractrack_trackers::TrackerFault;

use crate::plan::time_of;

/// The ROS 2 topic.
pub const TOPIC: &str = "/diagnostics";

/// How long the controller node waits between a report and its command (2 ms), so that the
/// report's datagram leaves first. RustDDS rings each writer's doorbell on its own; two
/// doorbells its event loop takes in one wake-up have no promised order, while one rung
/// 2 ms before the other has been served already. On the loopback the two datagrams then
/// arrive in that order at the robot's one socket, whose event loop stores the report before
/// the command; the robot, which takes its commands before its reports, has the report with
/// its command. Only a fault pays the wait (it ends a lockstep run), and only in simulated
/// time: on the wall clock the robot takes the zero command as it comes.
pub const REPORT_LEAD: std::time::Duration = std::time::Duration::from_millis(2);

/// The start of the name of a status the controller node reports.
pub const STATUS_PREFIX: &str = "fractrack node: ";

/// The words of a fault at `t` (s), as an in-process run says them.
pub fn describe(t: f64, fault: TrackerFault) -> String {
    SimError::TrackerFailed { time: t, fault }.to_string()
}

/// The report of the `count`-th fault of the `kind` tracker, at its time `t` (s), going with
/// the command stamped `stamp_ns`.
pub fn report(
    stamp_ns: i64,
    kind: &str,
    t: f64,
    fault: TrackerFault,
    count: u64,
) -> DiagnosticArray {
    let kv = |key: &str, value: String| KeyValue {
        key: key.to_owned(),
        value,
    };
    let mut values = vec![kv("t", format!("{t}"))];
    match fault {
        TrackerFault::Solver { solver, status } => {
            values.push(kv("fault", "solver".to_owned()));
            values.push(kv("solver", solver.to_owned()));
            values.push(kv("status", status.to_owned()));
        }
        TrackerFault::NonFinite { what } => {
            values.push(kv("fault", "non-finite".to_owned()));
            values.push(kv("what", what.to_owned()));
        }
    }
    values.push(kv("faults", count.to_string()));
    DiagnosticArray {
        header: Header {
            stamp: time_of(stamp_ns),
            frame_id: String::new(),
        },
        status: vec![DiagnosticStatus {
            level: DiagnosticStatus::ERROR,
            name: format!("{STATUS_PREFIX}{kind} tracker"),
            message: describe(t, fault),
            hardware_id: String::new(),
            values,
        }],
    }
}

/// The names a [`TrackerFault`] of this build can carry (its fields are `&'static str`).
const KNOWN: &[&str] = &[
    "Clarabel",
    "DARE doubling",
    "Unsolved",
    "Solved",
    "PrimalInfeasible",
    "DualInfeasible",
    "AlmostSolved",
    "AlmostPrimalInfeasible",
    "AlmostDualInfeasible",
    "MaxIterations",
    "MaxTime",
    "NumericalError",
    "InsufficientProgress",
    "CallbackTerminated",
    "DataUpdateRefused",
    "ShortSolution",
    "BadData",
    "NotConverged",
    "linear velocity command",
    "angular velocity command",
    "trajectory cost",
];

/// `text` as a `&'static str`: one of [`KNOWN`], or else (a tracker of another build) kept
/// for good. The robot parses only the report stamped as the period it waits for, and its
/// run ends at the first fault it takes, so this keeps at most one string per run.
fn intern(text: &str) -> &'static str {
    match KNOWN.iter().find(|k| **k == text) {
        Some(k) => k,
        None => Box::leak(text.to_owned().into_boxed_str()),
    }
}

/// The fault a report of the controller node carries, with its stamp (ns), if it is one:
/// `Ok(None)` for a report of anyone else (another status name, not `ERROR`); an error
/// naming the key and value for one of the node's that does not make sense.
pub fn parse(m: &DiagnosticArray) -> Result<Option<(i64, TrackerFault)>, String> {
    let Some(s) = m
        .status
        .iter()
        .find(|s| s.level == DiagnosticStatus::ERROR && s.name.starts_with(STATUS_PREFIX))
    else {
        return Ok(None);
    };
    let get = |key: &str| {
        s.value(key)
            .ok_or_else(|| format!("status `{}`: no value `{key}`", s.name))
    };
    let fault = match get("fault")? {
        "solver" => TrackerFault::Solver {
            solver: intern(get("solver")?),
            status: intern(get("status")?),
        },
        "non-finite" => TrackerFault::NonFinite {
            what: intern(get("what")?),
        },
        other => {
            return Err(format!(
                "status `{}`: fault = {other:?}: expected \"solver\" or \"non-finite\"",
                s.name
            ));
        }
    };
    Ok(Some((m.header.stamp.nanoseconds(), fault)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_report_reads_back_as_its_fault() {
        for fault in [
            TrackerFault::Solver {
                solver: "Clarabel",
                status: "MaxIterations",
            },
            TrackerFault::NonFinite {
                what: "trajectory cost",
            },
        ] {
            let r = report(350_000_000, "mpc", 0.35, fault, 3);
            assert_eq!(parse(&r), Ok(Some((350_000_000, fault))));
            let s = &r.status[0];
            assert_eq!(s.level, DiagnosticStatus::ERROR);
            assert_eq!(s.name, "fractrack node: mpc tracker");
            assert!(
                s.message.starts_with("the tracker failed at t = 0.35 s: "),
                "{}",
                s.message
            );
            assert_eq!(s.value("t").map(str::parse::<f64>), Some(Ok(0.35)));
            assert_eq!(s.value("faults"), Some("3"));
            // through CDR and back
            let bytes = fractrack_ros2msg::encode_cdr(&r).unwrap();
            let back = fractrack_ros2msg::decode_cdr::<DiagnosticArray>(&bytes).unwrap();
            assert_eq!(back, r);
        }
    }

    #[test]
    fn other_reports_are_not_faults_and_bad_ones_are_named() {
        let mut r = report(
            0,
            "lqr",
            0.0,
            TrackerFault::Solver {
                solver: "DARE doubling",
                status: "NotConverged",
            },
            1,
        );
        r.status[0].level = DiagnosticStatus::WARN;
        assert_eq!(parse(&r), Ok(None));
        r.status[0].level = DiagnosticStatus::ERROR;
        r.status[0].name = "battery".to_owned();
        assert_eq!(parse(&r), Ok(None));
        r.status[0].name = "fractrack node: lqr tracker".to_owned();
        r.status[0].values.retain(|kv| kv.key != "status");
        let e = parse(&r).unwrap_err();
        assert!(e.contains("no value `status`"), "{e}");
        r.status[0].values[1].value = "late".to_owned();
        let e = parse(&r).unwrap_err();
        assert!(e.contains("fault = \"late\""), "{e}");
        assert_eq!(parse(&DiagnosticArray::default()), Ok(None));
    }

    #[test]
    fn names_are_interned_as_given() {
        assert_eq!(intern("MaxIterations"), "MaxIterations");
        assert_eq!(intern("SomethingNew"), "SomethingNew");
    }
}
