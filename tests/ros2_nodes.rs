//! The ROS 2 nodes as separate processes (docs/interop.md §3–§4): the lockstep run equals
//! `fractrack run` bit for bit; malformed and wrongly typed messages are counted and dropped;
//! stale `/odom` gives zero commands; a peer that disappears leaves the other running; SIGINT
//! and SIGTERM end a node with exit status 0.
//!
//! Nothing may be sent to a multicast group on a real interface, so every case runs inside a
//! network namespace of its own with only the loopback (`unshare -rn`, multicast routed to
//! `lo`): this harness starts itself again in one per case (`FRACTRACK_NETNS_CASE`). Where
//! `unshare -rn` is not permitted the cases are skipped, and the harness says so.
//!
//!     cargo test --test ros2_nodes

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use fractrack_ros2::transport::{Network, Profile, RawMessage, Transport, take_all, write};
use fractrack_ros2msg::geometry_msgs::TwistStamped;
use fractrack_ros2msg::nav_msgs::{Odometry, Path as PathMsg};
use fractrack_ros2msg::rosgraph_msgs::Clock;
use fractrack_ros2msg::sensor_msgs::JointState;
use fractrack_ros2msg::tf2_msgs::TfMessage;
use fractrack_ros2msg::{Message, decode_cdr, encode_cdr};

const NETNS: &str = "ip link set lo up && ip link set lo multicast on && \
                     ip route add 224.0.0.0/4 dev lo && exec \"$0\" \"$@\"";

type Case = fn(&Path) -> Result<(), String>;

const CASES: [(&str, Case); 7] = [
    ("lockstep_run_equals_fractrack_run", lockstep_equals_run),
    (
        "tracker_lockstep_run_equals_fractrack_run",
        tracker_lockstep_equals_run,
    ),
    (
        "path_protocol_lockstep_run_equals_fractrack_run",
        path_protocol_lockstep_equals_run,
    ),
    (
        "lagged_unicycle_lockstep_run_equals_fractrack_run",
        lagged_lockstep_equals_run,
    ),
    (
        "tracker_fault_fails_the_lockstep_run_as_fractrack_run",
        tracker_fault_equals_run,
    ),
    (
        "malformed_stale_and_vanished_peer",
        malformed_stale_vanished,
    ),
    ("robot_outlives_a_killed_controller", killed_controller),
];

fn main() {
    if let Ok(name) = std::env::var("FRACTRACK_NETNS_CASE") {
        let dir = tempfile::tempdir().expect("a temporary directory");
        let case = CASES
            .iter()
            .find(|(n, _)| *n == name)
            .expect("a known case");
        match (case.1)(dir.path()) {
            Ok(()) => std::process::exit(0),
            Err(e) => {
                eprintln!("{name}: {e}");
                std::process::exit(1);
            }
        }
    }
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let exe = std::env::current_exe().expect("the test's own path");
    let ok = Command::new("unshare")
        .args(["-rn", "sh", "-c", NETNS, "true"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    let selected: Vec<_> = CASES
        .iter()
        .filter(|(n, _)| filter.is_empty() || filter.iter().any(|f| n.contains(f.as_str())))
        .collect();
    if !ok {
        println!(
            "ros2 node tests: skipped: `unshare -rn` is not permitted here; these tests run \
             the nodes in a network namespace of their own, so that nothing is sent to a \
             multicast group on a real interface"
        );
        println!(
            "test result: ok. 0 passed; 0 failed; {} ignored",
            selected.len()
        );
        return;
    }
    let (mut passed, mut failed) = (0, 0);
    for (name, _) in selected {
        let out = Command::new("unshare")
            .args(["-rn", "sh", "-c", NETNS])
            .arg(&exe)
            .env("FRACTRACK_NETNS_CASE", name)
            .output()
            .expect("unshare runs");
        if out.status.success() {
            println!("test {name} ... ok");
            passed += 1;
        } else {
            println!("test {name} ... FAILED");
            println!("{}", String::from_utf8_lossy(&out.stdout));
            println!("{}", String::from_utf8_lossy(&out.stderr));
            failed += 1;
        }
    }
    println!(
        "\ntest result: {}. {passed} passed; {failed} failed; 0 ignored",
        if failed == 0 { "ok" } else { "FAILED" }
    );
    if failed > 0 {
        std::process::exit(1);
    }
}

fn fractrack() -> Command {
    Command::new(env!("CARGO_BIN_EXE_fractrack"))
}

const SCENARIO: &str = "[trajectory]\nkind = \"circle\"\n\n[controller]\nkind = \"fuzzy-fopidf\"\n\n\
[limits]\nv_max = 1.2\nomega_max = 5.0\na_max = 3.0\nalpha_max = 20.0\n\n\
[simulation]\ndt = 0.001\nduration = 0.5\n";

/// The node's configuration: the scenario's tables, the limits through a diff_drive file.
const NODE: &str = "control_period = 0.001\ndiff_drive = \"dd.yaml\"\n\
[controller]\nkind = \"fuzzy-fopidf\"\n[limits]\nv_max = 5.0\n";
const DIFF_DRIVE: &str = "diff_drive_controller:\n  ros__parameters:\n    wheel_separation: 0.33\n    \
wheel_radius: 0.0975\n    linear:\n      x:\n        max_velocity: 1.2\n        max_acceleration: 3.0\n    \
angular.z.max_velocity: 5.0\n    angular.z.max_acceleration: 20.0\n";

fn write_inputs(dir: &Path) -> Result<(PathBuf, PathBuf), String> {
    let sc = dir.join("scenario.toml");
    let node = dir.join("node.toml");
    for (p, text) in [
        (&sc, SCENARIO),
        (&node, NODE),
        (&dir.join("dd.yaml"), DIFF_DRIVE),
    ] {
        std::fs::write(p, text).map_err(|e| e.to_string())?;
    }
    Ok((sc, node))
}

fn spawn(cmd: &mut Command) -> Result<Child, String> {
    cmd.stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())
}

fn signal(child: &Child, sig: &str) {
    let _ = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status();
}

/// Waits at most `limit` for `child`; kills it past that.
fn wait(child: &mut Child, limit: Duration) -> Result<(ExitStatus, String), String> {
    let t0 = Instant::now();
    loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            let mut err = String::new();
            if let Some(e) = child.stderr.as_mut() {
                let _ = e.read_to_string(&mut err);
            }
            return Ok((s, err));
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            let mut err = String::new();
            if let Some(e) = child.stderr.as_mut() {
                let _ = e.read_to_string(&mut err);
            }
            return Err(format!("still running after {limit:?}; stderr: {err}"));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn files(dir: &Path) -> Result<Vec<(PathBuf, Vec<u8>)>, String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_owned()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).map_err(|e| format!("{}: {e}", d.display()))? {
            let p = e.map_err(|e| e.to_string())?.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).map_err(|e| e.to_string())?.to_owned();
                out.push((rel, std::fs::read(&p).map_err(|e| e.to_string())?));
            }
        }
    }
    out.sort();
    Ok(out)
}

/// `sim-node --lockstep` with `node` as two processes writes the bytes `fractrack run`
/// writes: time series, metrics, filled-in scenario and figures.
fn lockstep_equals_run(dir: &Path) -> Result<(), String> {
    let (sc, node_cfg) = write_inputs(dir)?;
    lockstep_compare(dir, &sc, &node_cfg, "501 of 501 periods commanded", None).map(drop)
}

/// A tracker scenario: Regulated Pure Pursuit at 20 Hz over the PID inner loop on the circle,
/// 3 s (61 tracker periods of 50 control steps), with command limits.
const TRACKER_SCENARIO: &str = "[trajectory]\nkind = \"circle\"\n\n[controller]\nkind = \"pid\"\n\n\
[tracker]\nkind = \"rpp\"\nperiod = 0.05\n\n\
[limits]\nv_max = 0.6\nomega_max = 2.0\na_max = 2.5\nalpha_max = 3.2\n\n\
[simulation]\ndt = 0.001\nduration = 3.0\nprotocol = \"duration\"\n";

/// The node's configuration for it: the scenario's `[tracker]` and `[limits]`.
const TRACKER_NODE: &str = "[tracker]\nkind = \"rpp\"\nperiod = 0.05\n\
[limits]\nv_max = 0.6\nomega_max = 2.0\na_max = 2.5\nalpha_max = 3.2\n";

/// The tracker scenario as two processes writes the bytes `fractrack run` writes; then,
/// against the same node process, a simulator started again on another path (the sinusoid)
/// writes that scenario's bytes (the node forgets the first path).
fn tracker_lockstep_equals_run(dir: &Path) -> Result<(), String> {
    let sc = dir.join("tracker.toml");
    let again = dir.join("tracker-sinusoid.toml");
    let node = dir.join("tracker_node.toml");
    std::fs::write(&sc, TRACKER_SCENARIO).map_err(|e| e.to_string())?;
    std::fs::write(
        &again,
        TRACKER_SCENARIO.replace("kind = \"circle\"", "kind = \"sinusoid\""),
    )
    .map_err(|e| e.to_string())?;
    std::fs::write(&node, TRACKER_NODE).map_err(|e| e.to_string())?;
    lockstep_compare_runs(
        dir,
        &[&sc, &again],
        &node,
        "61 of 61 periods commanded",
        None,
    )
    .map(drop)
}

/// A tracker scenario under the path protocol (the default with a tracker): RPP at 20 Hz over
/// the PID inner loop on a 2 m line, to the goal and 2 s of settling.
const PATH_SCENARIO: &str = "[trajectory]\nkind = \"line\"\n\n[controller]\nkind = \"pid\"\n\n\
[tracker]\nkind = \"rpp\"\nperiod = 0.05\n\n\
[limits]\nv_max = 0.6\nomega_max = 2.0\na_max = 2.5\nalpha_max = 3.2\n\n\
[simulation]\ndt = 0.001\nduration = 4.0\n";

/// The path protocol as two processes writes the bytes `fractrack run` writes (the path
/// metrics in `metrics.json` included); the run ends where the in-process run ends, at the
/// goal and 2 s of settling (40 periods that ask for no command), long before its limit.
fn path_protocol_lockstep_equals_run(dir: &Path) -> Result<(), String> {
    let sc = dir.join("path.toml");
    let node = dir.join("tracker_node.toml");
    std::fs::write(&sc, PATH_SCENARIO).map_err(|e| e.to_string())?;
    std::fs::write(&node, TRACKER_NODE).map_err(|e| e.to_string())?;
    let asked = lockstep_compare_asked(dir, &sc, &node)?;
    path_run_checks(dir, asked, 40)
}

/// The lagged unicycle (Nav2's benchmark plant, `legged`: delay, lag, deadbands, noise) on
/// `s_curve` under RPP at 20 Hz, the path protocol.
const LAGGED_SCENARIO: &str = "[robot]\nmodel = \"lagged-unicycle\"\n\
[robot.response]\npreset = \"legged\"\n\n\
[trajectory]\nkind = \"s_curve\"\n\n\
[tracker]\nkind = \"rpp\"\nperiod = 0.05\n\n\
[limits]\nv_max = 0.6\nomega_max = 2.0\na_max = 2.5\nalpha_max = 3.2\n\n\
[disturbances]\nseed = 7\n";

/// The lagged unicycle as two processes writes the bytes `fractrack run` writes.
fn lagged_lockstep_equals_run(dir: &Path) -> Result<(), String> {
    let sc = dir.join("lagged.toml");
    let node = dir.join("tracker_node.toml");
    std::fs::write(&sc, LAGGED_SCENARIO).map_err(|e| e.to_string())?;
    std::fs::write(&node, TRACKER_NODE).map_err(|e| e.to_string())?;
    let asked = lockstep_compare_asked(dir, &sc, &node)?;
    path_run_checks(dir, asked, 40)
}

/// A path-protocol run's files: the metrics say it succeeded, and the time series has a row
/// per period that asked for a command plus `settle` settling rows (the lagged unicycle), or
/// a closed-loop row per control step to the end of the settling (the full robot).
fn path_run_checks(dir: &Path, asked: u64, settle: u64) -> Result<(), String> {
    let metrics =
        std::fs::read_to_string(dir.join("run").join("metrics.json")).map_err(|e| e.to_string())?;
    if !metrics.contains("\"success\": true") {
        return Err(format!("the run did not reach its goal: {metrics}"));
    }
    if !metrics.contains("\"rms_cte\"") {
        return Err(format!("no path metrics: {metrics}"));
    }
    let series = std::fs::read_to_string(dir.join("run").join("timeseries.csv"))
        .map_err(|e| e.to_string())?;
    let rows = series.lines().count() as u64 - 1;
    let lagged = series.starts_with("t,x,y,yaw,v,w,cmd_v,cmd_w,cte");
    // the full robot: one row per 1 ms step over the tracking periods, the goal's and the
    // settling ones but the last (50 steps each), and the last sample
    let expected = if lagged {
        asked + settle
    } else {
        (asked + settle) * 50 + 1
    };
    if rows != expected {
        return Err(format!(
            "{rows} rows for {asked} commanded periods and {settle} settling ones (expected \
             {expected})"
        ));
    }
    Ok(())
}

/// [`lockstep_compare`] for a run whose length the protocol decides: every period that asked
/// for a command got one; returns how many did.
fn lockstep_compare_asked(dir: &Path, sc: &Path, node_cfg: &Path) -> Result<u64, String> {
    let err = lockstep_compare(dir, sc, node_cfg, "periods commanded by /cmd_vel", None)?;
    let line = err
        .lines()
        .find(|l| l.contains("periods commanded by /cmd_vel"))
        .ok_or("no count of the periods commanded")?;
    let words: Vec<&str> = line.split_whitespace().collect();
    let n = |i: usize| -> Result<u64, String> {
        words
            .get(i)
            .and_then(|w| w.parse().ok())
            .ok_or_else(|| format!("cannot read the counts in {line:?}"))
    };
    let (commanded, asked) = (n(1)?, n(3)?);
    if commanded != asked || asked == 0 {
        return Err(format!("not every period was commanded: {line}"));
    }
    Ok(asked)
}

/// MPPI whose goal critic's cost overflows once the goal is near: a tracker step that faults
/// (`the tracker computed a non-finite trajectory cost`), deterministically (seeded noise).
const FAULT_TRACKER: &str = "[tracker]\nkind = \"mppi\"\nperiod = 0.05\nbatch_size = 64\n\
time_steps = 20\n[tracker.GoalCritic]\ncost_weight = 1e200\ncost_power = 2\n\
threshold_to_consider = FAULT_THRESHOLD\n";

/// A tracker fault: `fractrack run` ends the run failed at the faulting step; the two nodes in
/// lockstep end it the same way, the node reporting the fault on /diagnostics and the robot
/// taking the report: the same files (written up to the fault, metrics.json marking the run
/// incomplete), the same exit status and the same words.
fn tracker_fault_equals_run(dir: &Path) -> Result<(), String> {
    // the goal critic is scored once the local path is at most 1 m long: at t = 1.8 s here
    let tracker = FAULT_TRACKER.replace("FAULT_THRESHOLD", "1.0");
    let sc = dir.join("fault.toml");
    let node = dir.join("fault_node.toml");
    let scenario = format!(
        "[trajectory]\nkind = \"line\"\n\n[controller]\nkind = \"pid\"\n\n{tracker}\n\
         [limits]\nv_max = 0.6\nomega_max = 2.0\na_max = 2.5\nalpha_max = 3.2\n\n\
         [disturbances]\nseed = 5\n\n\
         [simulation]\ndt = 0.001\nduration = 3.0\nprotocol = \"duration\"\n"
    );
    let node_cfg = format!(
        "seed = 5\n{tracker}[limits]\nv_max = 0.6\nomega_max = 2.0\na_max = 2.5\nalpha_max = 3.2\n"
    );
    std::fs::write(&sc, scenario).map_err(|e| e.to_string())?;
    std::fs::write(&node, node_cfg).map_err(|e| e.to_string())?;
    lockstep_compare(
        dir,
        &sc,
        &node,
        "37 of 37 periods commanded",
        Some("the tracker failed at t = 1.8 s: the tracker computed a non-finite trajectory cost"),
    )
    .map(drop)
}

/// Runs `sc` in process and as `sim-node --lockstep` with `node` on `node_cfg`; the two
/// output directories must hold the same files, byte for byte, and the simulated robot must
/// say `commanded` (every period's command came from the node). With `failed`, both runs
/// must fail with the same exit status, and both say `failed` (the fault and its time); the
/// node says it too. Returns the robot's stderr.
fn lockstep_compare(
    dir: &Path,
    sc: &Path,
    node_cfg: &Path,
    commanded: &str,
    failed: Option<&str>,
) -> Result<String, String> {
    lockstep_compare_runs(dir, &[sc], node_cfg, commanded, failed)
}

/// [`lockstep_compare`] with one sim-node run per scenario of `scenarios`, one after the
/// other, against the same node process: each must equal `fractrack run` of its scenario (the
/// node serves a simulator started again as a fresh node would, and forgets the previous
/// one's path); returns the last robot's stderr. The node must say that each run after the
/// first is a new one.
fn lockstep_compare_runs(
    dir: &Path,
    scenarios: &[&Path],
    node_cfg: &Path,
    commanded: &str,
    failed: Option<&str>,
) -> Result<String, String> {
    let mut runs = Vec::with_capacity(scenarios.len());
    for (k, sc) in scenarios.iter().enumerate() {
        let run = fractrack()
            .args(["run"])
            .arg(sc)
            .arg("--out")
            .arg(dir.join(in_process_dir(k)))
            .output()
            .map_err(|e| e.to_string())?;
        let run_err = String::from_utf8_lossy(&run.stderr).into_owned();
        match failed {
            None if !run.status.success() => return Err(format!("fractrack run: {run_err}")),
            Some(words) if run.status.success() || !run_err.contains(words) => {
                return Err(format!(
                    "fractrack run was to fail saying {words:?}: {}: {run_err}",
                    run.status
                ));
            }
            _ => {}
        }
        runs.push(run);
    }
    let mut node = spawn(fractrack().arg("node").arg(node_cfg))?;
    let mut sim_results = Vec::with_capacity(scenarios.len());
    for (k, sc) in scenarios.iter().enumerate() {
        let mut sim = spawn(
            fractrack()
                .arg("sim-node")
                .arg(sc)
                .arg("--out")
                .arg(dir.join(format!("nodes{k}")))
                .arg("--lockstep"),
        )?;
        sim_results.push(wait(&mut sim, Duration::from_secs(240)));
    }
    signal(&node, "-INT");
    let (node_status, node_err) = wait(&mut node, Duration::from_secs(30))?;
    let mut sim_err = String::new();
    for (k, (sim_result, run)) in sim_results.into_iter().zip(&runs).enumerate() {
        sim_err = compare_sim_node(dir, run, k, sim_result, commanded, failed, &node_err)?;
    }
    let restarts = node_err.matches("a new simulated run").count();
    if restarts + 1 != scenarios.len() {
        return Err(format!(
            "the node saw {restarts} new runs after the first of {}: {node_err}",
            scenarios.len()
        ));
    }
    if !node_status.success() {
        return Err(format!("node after SIGINT: {node_status}: {node_err}"));
    }
    Ok(sim_err)
}

/// Where `fractrack run` of the `k`-th scenario writes: `run`, then `run1`, `run2`, …
fn in_process_dir(k: usize) -> String {
    if k == 0 {
        "run".to_owned()
    } else {
        format!("run{k}")
    }
}

/// The `k`-th sim-node run against the node, beside `fractrack run`'s (see
/// [`lockstep_compare_runs`]); returns the robot's stderr.
fn compare_sim_node(
    dir: &Path,
    run: &std::process::Output,
    k: usize,
    sim_result: Result<(ExitStatus, String), String>,
    commanded: &str,
    failed: Option<&str>,
    node_err: &str,
) -> Result<String, String> {
    let (sim_status, sim_err) = sim_result.map_err(|e| format!("sim-node run {k}: {e}"))?;
    match failed {
        None if !sim_status.success() => {
            return Err(format!("sim-node run {k}: {sim_status}: {sim_err}"));
        }
        Some(words)
            if sim_status.code() != run.status.code()
                || !sim_err.contains(words)
                || !node_err.contains(words)
                || !node_err.contains("/diagnostics") =>
        {
            return Err(format!(
                "sim-node and node were to fail as fractrack run ({}) saying {words:?}: \
                 sim-node {sim_status}: {sim_err}\nnode: {node_err}",
                run.status
            ));
        }
        _ => {}
    }
    if !sim_err.contains(commanded) {
        return Err(format!(
            "sim-node run {k} did not get every command: {sim_err}"
        ));
    }
    let (a, b) = (
        files(&dir.join(in_process_dir(k)))?,
        files(&dir.join(format!("nodes{k}")))?,
    );
    let names = |v: &[(PathBuf, Vec<u8>)]| v.iter().map(|(p, _)| p.clone()).collect::<Vec<_>>();
    if names(&a) != names(&b) {
        return Err(format!("files differ: {:?} vs {:?}", names(&a), names(&b)));
    }
    for ((p, x), (_, y)) in a.iter().zip(&b) {
        if x != y {
            return Err(format!("{} of sim-node run {k} differs", p.display()));
        }
    }
    if !a.iter().any(|(p, _)| p.ends_with("timeseries.csv")) {
        return Err("no timeseries.csv".into());
    }
    Ok(sim_err)
}

fn odometry(stamp_ns: i64) -> Odometry {
    let mut o = Odometry::default();
    o.header.stamp =
        fractrack_ros2msg::builtin_interfaces::Time::from_nanoseconds(stamp_ns).unwrap_or_default();
    o.header.frame_id = "odom".into();
    o.child_frame_id = "base_link".into();
    o.pose.pose.position.x = 0.2;
    o
}

fn wall_ns() -> i64 {
    fractrack_ros2::node::wall_ns()
}

/// Garbage on `/odom` (a truncated payload, a `Clock` where an `Odometry` belongs) and on
/// `/plan` is counted, not fatal; commands are zero without a reference and once `/odom` is
/// stale; a vanished `/odom` publisher is reported; SIGTERM ends the node with 0.
fn malformed_stale_vanished(dir: &Path) -> Result<(), String> {
    let (_, node_cfg) = write_inputs(dir)?;
    std::fs::write(
        dir.join("dd.yaml"),
        "dd:\n  ros__parameters:\n    cmd_vel_timeout: 0.3\n",
    )
    .map_err(|e| e.to_string())?;
    let mut node = spawn(fractrack().arg("node").arg(&node_cfg))?;
    let t = Transport::new(0, Network::Loopback).map_err(|e| e.to_string())?;
    let mut cmd = t
        .reader("/cmd_vel", TwistStamped::TYPE_NAME, Profile::Default)
        .map_err(|e| e.to_string())?;
    let mut received = Vec::new();
    let mut commands = |received: &mut Vec<RawMessage>| -> Vec<TwistStamped> {
        received.clear();
        let _ = take_all(&mut cmd, "/cmd_vel", received);
        received
            .iter()
            .filter_map(|m| decode_cdr::<TwistStamped>(&m.0).ok())
            .collect()
    };
    {
        let odom = t
            .writer("/odom", Odometry::TYPE_NAME, Profile::Default)
            .map_err(|e| e.to_string())?;
        let plan = t
            .writer("/plan", PathMsg::TYPE_NAME, Profile::Latched)
            .map_err(|e| e.to_string())?;
        // discovery: wait for the node's zero commands (no odom, no plan yet)
        let t0 = Instant::now();
        while commands(&mut received).is_empty() {
            if t0.elapsed() > Duration::from_secs(30) {
                return Err("no /cmd_vel from the node".into());
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let mut injected = 0;
        let clock = encode_cdr(&Clock::default()).map_err(|e| e.to_string())?;
        for bad in [vec![0, 1, 0, 0, 7, 7, 7], clock, vec![0, 1, 0, 0]] {
            write(&odom, "/odom", RawMessage(bad)).map_err(|e| e.to_string())?;
            injected += 1;
        }
        // an untimed one-pose plan: decodes, but is no timed path
        let untimed = PathMsg {
            poses: vec![Default::default()],
            ..Default::default()
        };
        write(
            &plan,
            "/plan",
            RawMessage(encode_cdr(&untimed).map_err(|e| e.to_string())?),
        )
        .map_err(|e| e.to_string())?;
        injected += 1;
        // fresh odometry, still no plan: zero commands
        for _ in 0..20 {
            let m = encode_cdr(&odometry(wall_ns())).map_err(|e| e.to_string())?;
            write(&odom, "/odom", RawMessage(m)).map_err(|e| e.to_string())?;
            std::thread::sleep(Duration::from_millis(10));
        }
        let got = commands(&mut received);
        if got.is_empty() || got.iter().any(|c| c.twist.linear.x != 0.0) {
            return Err(format!(
                "without a plan: {} commands, not all zero",
                got.len()
            ));
        }
        // a timed plan: commands follow
        let start = wall_ns() as f64 * 1e-9;
        let line = fractrack_control::trajectory::Line::new();
        let mut p = fractrack_ros2::plan::path_of(&line, 30.0);
        for pose in &mut p.poses {
            let t = pose.header.stamp.nanoseconds() as f64 * 1e-9 + start;
            pose.header.stamp = fractrack_ros2::plan::time_of(fractrack_ros2::plan::stamp_ns(t));
        }
        write(
            &plan,
            "/plan",
            RawMessage(encode_cdr(&p).map_err(|e| e.to_string())?),
        )
        .map_err(|e| e.to_string())?;
        let mut moving = 0;
        let t0 = Instant::now();
        while t0.elapsed() < Duration::from_secs(20) && moving < 20 {
            let m = encode_cdr(&odometry(wall_ns())).map_err(|e| e.to_string())?;
            write(&odom, "/odom", RawMessage(m)).map_err(|e| e.to_string())?;
            std::thread::sleep(Duration::from_millis(10));
            moving += commands(&mut received)
                .iter()
                .filter(|c| c.twist.linear.x != 0.0)
                .count();
        }
        if moving < 20 {
            return Err(format!(
                "with a plan and fresh /odom: {moving} non-zero commands"
            ));
        }
        // the odometry stops (and its writer goes away at the end of this block)
        let _ = injected;
    }
    std::thread::sleep(Duration::from_millis(1500));
    commands(&mut received);
    // the reader keeps the last 10: look every 5 ms for 0.3 s
    let mut late = Vec::new();
    for _ in 0..60 {
        std::thread::sleep(Duration::from_millis(5));
        late.extend(commands(&mut received));
    }
    if late.len() < 50
        || late
            .iter()
            .any(|c| c.twist.linear.x != 0.0 || c.twist.angular.z != 0.0)
    {
        return Err(format!(
            "after /odom stopped: {} commands, not all zero",
            late.len()
        ));
    }
    if node.try_wait().map_err(|e| e.to_string())?.is_some() {
        return Err("the node exited when its peer went away".into());
    }
    signal(&node, "-TERM");
    let (status, err) = wait(&mut node, Duration::from_secs(30))?;
    if !status.success() {
        return Err(format!("node after SIGTERM: {status}: {err}"));
    }
    for needle in [
        "dropped a malformed message on /",
        "no /odom for",
        "4 malformed messages dropped",
    ] {
        if !err.contains(needle) {
            return Err(format!("the node did not say {needle:?}: {err}"));
        }
    }
    Ok(())
}

/// A lockstep robot whose controller is killed keeps running and waiting (its `/clock`
/// stands still); a controller started again lets it finish, and it writes its directory.
/// A subscriber of `/tf` and `/joint_states` (which the robot writes only while one is
/// discovered) gets them, stamped with the run's time.
fn killed_controller(dir: &Path) -> Result<(), String> {
    let (sc, node_cfg) = write_inputs(dir)?;
    let t = Transport::new(0, Network::Loopback).map_err(|e| e.to_string())?;
    let mut clock = t
        .reader("/clock", Clock::TYPE_NAME, Profile::Clock)
        .map_err(|e| e.to_string())?;
    let mut tf = t
        .reader("/tf", TfMessage::TYPE_NAME, Profile::Default)
        .map_err(|e| e.to_string())?;
    let mut joints = t
        .reader("/joint_states", JointState::TYPE_NAME, Profile::Default)
        .map_err(|e| e.to_string())?;
    let mut inbox = Vec::new();
    let mut latest = |inbox: &mut Vec<RawMessage>, last: &mut i64| {
        inbox.clear();
        let _ = take_all(&mut clock, "/clock", inbox);
        for m in inbox.iter() {
            if let Ok(c) = decode_cdr::<Clock>(&m.0) {
                *last = (*last).max(c.clock.nanoseconds());
            }
        }
    };
    let mut sim = spawn(
        fractrack()
            .arg("sim-node")
            .arg(&sc)
            .arg("--out")
            .arg(dir.join("nodes"))
            .arg("--lockstep")
            .arg("--no-figures"),
    )?;
    let mut node = spawn(fractrack().arg("node").arg(&node_cfg))?;
    let mut now = -1;
    let t0 = Instant::now();
    while now < 50_000_000 {
        if t0.elapsed() > Duration::from_secs(60) {
            return Err(format!(
                "the lockstep clock did not reach 0.05 s ({now} ns)"
            ));
        }
        latest(&mut inbox, &mut now);
        std::thread::sleep(Duration::from_millis(1));
    }
    let _ = node.kill();
    let _ = node.wait();
    std::thread::sleep(Duration::from_millis(300));
    latest(&mut inbox, &mut now);
    let stopped_at = now;
    std::thread::sleep(Duration::from_millis(1500));
    latest(&mut inbox, &mut now);
    if now != stopped_at {
        return Err(format!(
            "the clock went on without a controller: {stopped_at} → {now} ns"
        ));
    }
    if sim.try_wait().map_err(|e| e.to_string())?.is_some() {
        let (s, err) = wait(&mut sim, Duration::from_secs(1))?;
        return Err(format!("the robot stopped with its controller: {s}: {err}"));
    }
    let mut node = spawn(fractrack().arg("node").arg(&node_cfg))?;
    let (status, err) = wait(&mut sim, Duration::from_secs(240))?;
    signal(&node, "-INT");
    let _ = wait(&mut node, Duration::from_secs(30));
    if !status.success() || !dir.join("nodes").join("timeseries.csv").is_file() {
        return Err(format!(
            "sim-node after a restarted controller: {status}: {err}"
        ));
    }
    // the last samples of the 0.5 s run (the readers keep the last 10)
    let mut got = Vec::new();
    take_all(&mut tf, "/tf", &mut got).map_err(|e| e.to_string())?;
    let tf_last = got
        .iter()
        .filter_map(|m| decode_cdr::<TfMessage>(&m.0).ok())
        .filter_map(|m| m.transforms.first().map(|t| t.header.stamp.nanoseconds()))
        .max();
    got.clear();
    take_all(&mut joints, "/joint_states", &mut got).map_err(|e| e.to_string())?;
    let joints_last = got
        .iter()
        .filter_map(|m| decode_cdr::<JointState>(&m.0).ok())
        .map(|m| m.header.stamp.nanoseconds())
        .max();
    for (topic, last) in [("/tf", tf_last), ("/joint_states", joints_last)] {
        match last {
            Some(ns) if ns > 50_000_000 && ns <= 500_000_000 => {}
            _ => {
                return Err(format!(
                    "{topic}: a subscriber got no sample of the run's end (latest stamp {last:?} ns)"
                ));
            }
        }
    }
    Ok(())
}
