//! The path protocol on the full robot (docs/trackers.md §3, §6): a tracker over the inner
//! loop runs to the goal, settles 2 s and stops; the §3 metrics are those of its samples at
//! the tracker's period (recomputed here from the recorded true poses); a closed path is not
//! "reached" at the start.

use fractrack_sim::observer::{ObserverMode, Recorder};
use fractrack_sim::scenario::Scenario;
use fractrack_sim::study::Run;
use fractrack_trackers::{CrossTrack, Path, path_sampling};

fn parse(text: &str) -> Scenario {
    Scenario::from_toml_str(text, "t.toml").unwrap()
}

fn scenario(kind: &str, tracker: &str) -> String {
    format!(
        "[trajectory]\nkind = \"{kind}\"\n[controller]\nkind = \"pid\"\n[tracker]\nkind = \"{tracker}\"\n"
    )
}

/// The path the scenario's tracker follows (today's trajectory sampled every 0.05 m).
fn path_of(s: &Scenario) -> Path {
    let spec = s.trajectory.as_ref().unwrap();
    let tr = spec.build_with(&s.limits.commands()).unwrap();
    let duration = s.simulation.duration.unwrap();
    path_sampling::sample_trajectory(&tr, duration, path_sampling::SAMPLING_SPACING).unwrap()
}

#[test]
fn a_line_reaches_the_goal_settles_and_its_metrics_are_its_samples() {
    let built = parse(&scenario("line", "pure-pursuit")).build().unwrap();
    let filled = built.scenario().clone();
    assert!(
        built.filled_toml().unwrap().contains("protocol = \"path\""),
        "the default with a tracker"
    );
    let mut rec = Recorder::default();
    let out = Run::of(&built)
        .observe(&mut rec, ObserverMode::Every(1))
        .execute()
        .unwrap();
    assert!(out.termination.is_finished());
    let m = out.path.unwrap();
    assert!(m.success, "{m:?}");
    // it stopped: 2 s after the goal, long before the executor's limit of steps
    let last = rec.samples.last().unwrap();
    assert!(last.last);
    assert!(
        (last.t - (m.time + 2.0)).abs() < 1e-9,
        "{} {}",
        last.t,
        m.time
    );
    assert!(rec.samples.len() < built.steps() + 1);
    // the samples at the tracker's period (every 50 steps of 1 ms): before the goal, and the
    // 40 after it (the goal's own instant is not sampled)
    let path = path_of(&filled);
    let mut cross = CrossTrack::new();
    let (mut sum, mut max, mut n) = (0.0f64, 0.0f64, 0usize);
    for s in rec.samples.iter().filter(|s| s.k % 50 == 0) {
        let at_goal = (s.t - m.time).abs() < 1e-9;
        if at_goal {
            continue;
        }
        let p = s.outputs.pose;
        let c = cross.update(&path, p.x, p.y).cte.abs();
        sum += c * c;
        max = max.max(c);
        n += 1;
        if s.t > m.time {
            // after the goal the command is 0, held by the inner loop
            let r = s.telemetry.unwrap().control.unwrap().reference;
            assert_eq!((r.v, r.omega), (0.0, 0.0));
        }
    }
    let rms = (sum / n as f64).sqrt();
    assert!(
        (m.rms_cte - rms).abs() <= 1e-12 * (1.0 + rms),
        "{} {rms}",
        m.rms_cte
    );
    assert_eq!(m.max_cte, max);
    let goal = path.last();
    let p = last.outputs.pose;
    assert!((m.final_xy_error - (p.x - goal.x).hypot(p.y - goal.y)).abs() < 1e-15);
    assert!(m.final_xy_error <= 0.25, "{m:?}");
    // the metrics.json of the run has the §3 keys at the top level
    let dir = tempfile::tempdir().unwrap();
    Run::of(&built).into_dir(dir.path()).execute().unwrap();
    let text = std::fs::read_to_string(dir.path().join("metrics.json")).unwrap();
    let read = fractrack_results::path_metric::read_path_metrics(&text)
        .unwrap()
        .unwrap();
    assert_eq!(read, m);
    assert!(
        text.contains("\"runs\"") && text.contains("\"iae\""),
        "{text}"
    );
}

#[test]
fn a_closed_path_is_not_reached_at_the_start() {
    // the lemniscate starts and ends at the origin, where the robot starts: without the
    // progress gate the goal would be reached at t = 0
    let s = parse(&scenario("lemniscate", "pure-pursuit"));
    let built = s.build().unwrap();
    let path = path_of(built.scenario());
    let (first, last) = (path.first(), path.last());
    assert!((first.x - last.x).hypot(first.y - last.y) < 0.25);
    let out = Run::of(&built).execute().unwrap();
    let m = out.path.unwrap();
    assert!(m.success && m.time > 10.0, "{m:?}");
}

#[test]
fn the_duration_protocol_keeps_todays_behaviour() {
    let text = format!(
        "{}[simulation]\nduration = 3.0\nprotocol = \"duration\"\n",
        scenario("line", "pure-pursuit")
    );
    let built = parse(&text).build().unwrap();
    assert_eq!(built.steps(), 3000);
    let out = Run::of(&built).execute().unwrap();
    assert!(out.path.is_none());
    assert_eq!(out.samples, 3001);
}

#[test]
fn the_paper_law_runs_every_step_by_default() {
    let built = parse(&scenario("line", "lyapunov")).build().unwrap();
    let filled = built.filled_toml().unwrap();
    assert!(filled.contains("period = 0.001"), "{filled}");
    // the lagged unicycle keeps Nav2's 20 Hz
    let lagged = parse(
        "[robot]\nmodel = \"lagged-unicycle\"\n[trajectory]\nkind = \"line\"\n[tracker]\nkind = \"lyapunov\"\n",
    )
    .build_tracker_run()
    .unwrap();
    assert_eq!(lagged.run.period, 0.05);
}
