//! Planning a study against the real scenario parser: order, seeds, common random numbers,
//! the axes, and every mistake named before any run.

use std::path::{Path, PathBuf};

use fractrack_study::StudyError;
use fractrack_study::plan::Plan;
use fractrack_study::seed::replicate_seed;
use fractrack_study::study_file::StudyFile;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

/// A study file written next to the fixtures (so `base` paths are relative to them).
fn plan(text: &str) -> Result<Plan, StudyError> {
    let path = fixtures().join("inline-study.toml");
    Plan::new(StudyFile::parse(text, &path)?)
}

fn err(text: &str) -> String {
    plan(text).unwrap_err().to_string()
}

#[test]
fn run_order_seeds_and_common_random_numbers() {
    let p = plan(
        "[study]\nseed = 7\nreplicates = 3\nbase = \"base.toml\"\n\
         [grid]\ntrajectory = [\"line\", \"circle\"]\ncontroller = [\"pid\", \"fuzzy-fopidf\"]\n\
         [random]\n\"disturbances.mismatch.mass\" = { dist = \"uniform\", low = 0.9, high = 1.1 }\n\
         \"robot.initial.y\" = { dist = \"normal\", mean = 0.0, sd = 0.02 }\n",
    )
    .unwrap();
    assert_eq!(p.len(), 12);
    assert_eq!(p.cells().len(), 4);
    // cell 1 = (line, fuzzy-fopidf): the last key varies fastest
    assert_eq!(
        p.cells()[1].values,
        [
            toml::Value::String("line".into()),
            toml::Value::String("fuzzy-fopidf".into())
        ]
    );
    let r4 = p.run(4).unwrap();
    assert_eq!(
        (r4.cell, r4.replicate, r4.seed),
        (1, 1, replicate_seed(7, 1))
    );
    assert!(p.run(12).is_none());
    for r in 0..3 {
        let draws: Vec<_> = (0..4).map(|c| p.run(c * 3 + r).unwrap().draws).collect();
        assert!(
            draws.iter().all(|d| *d == draws[0]),
            "replicate {r}: {draws:?}"
        );
    }
    assert_ne!(p.run(0).unwrap().draws, p.run(1).unwrap().draws);
    // the run's scenario carries the draws and parses; the base fixes the seed
    let run = p.run(4).unwrap();
    let t = run.scenario.clone().unwrap();
    assert_eq!(t["disturbances"]["mismatch"]["mass"], run.draws[0]);
    assert_eq!(t["robot"]["initial"]["y"], run.draws[1]);
    assert_eq!(t["disturbances"]["seed"].as_integer(), Some(5));
    assert_eq!(t["controller"]["kind"].as_str(), Some("fuzzy-fopidf"));
    run.parse().unwrap().build().unwrap();
    // the trajectory axis put back the trajectory's own duration
    assert!(t["simulation"].get("duration").is_none());
    assert_eq!(p.group_of(1), (0, 1));
    assert_eq!(p.group_of(2), (1, 0));
    assert_eq!(p.groups(), 2);
}

#[test]
fn run_seed_goes_to_the_scenario_when_the_base_has_none() {
    let p = plan("[study]\nseed = 3\nreplicates = 2\nbase = \"base_unseeded.toml\"\n").unwrap();
    let run = p.run(1).unwrap();
    let t = run.scenario.clone().unwrap();
    assert_eq!(
        t["disturbances"]["seed"].as_integer(),
        Some(replicate_seed(3, 1) as i64)
    );
    // a study without axes ranks the base's controller alone
    assert_eq!(p.groups(), 1);
}

#[test]
fn controller_file_and_grid_keys() {
    let p = plan(
        "[study]\nbase = \"base.toml\"\n[grid]\ncontroller = [\"tuned_pid.toml\", \"pid\"]\n\
         \"controller.torque_limit\" = [3.0, 10.0]\n",
    )
    .unwrap();
    let c0 = &p.cells()[0].scenario;
    assert_eq!(c0["controller"]["kp"].as_float(), Some(12.0));
    assert_eq!(c0["controller"]["torque_limit"].as_float(), Some(3.0));
    assert_eq!(
        p.cells()[3].scenario["controller"]["torque_limit"].as_float(),
        Some(10.0)
    );
    // the controller file is kept as written, and resolved against the study file for the runs
    let v = &p.study().grid[0].values[0];
    assert_eq!(v.as_str(), Some("tuned_pid.toml"));
    let resolved = p.study().resolve("controller", v);
    let resolved = resolved.as_str().unwrap();
    assert!(
        Path::new(resolved).is_absolute() && resolved.ends_with("fixtures/tuned_pid.toml"),
        "{resolved}"
    );
    // the base's duration stays without a trajectory axis
    assert_eq!(c0["simulation"]["duration"].as_float(), Some(0.2));
}

#[test]
fn mistakes_are_named_before_any_run() {
    let cases = [
        (
            "[grid]\ncontroller = [\"pid\"]\n",
            "missing [grid] trajectory",
        ),
        (
            "[grid]\ntrajectory = [\"line\"]\n",
            "missing [grid] controller",
        ),
        (
            "[study]\nbase = \"base.toml\"\n[grid]\n\"controller.torque_limt\" = [3.0]\n",
            "[grid] controller.torque_limt = 3.0 (cell 0: controller.torque_limt = 3.0)",
        ),
        (
            "[study]\nbase = \"base.toml\"\n[grid]\n\"controller.torque_limit\" = [\"x\"]\n",
            "[grid] controller.torque_limit = \"x\"",
        ),
        (
            "[study]\nbase = \"base.toml\"\n[grid]\n\"robot.mass\" = [5.0, -1.0]\n",
            "[grid] cell 1 (robot.mass = -1.0): robot.mass = -1",
        ),
        (
            "[study]\nbase = \"base.toml\"\n[grid]\ntrajectory = [\"line\", \"spiral\"]\n",
            "[grid] trajectory = \"spiral\" (cell 1: trajectory = \"spiral\")",
        ),
        (
            "[study]\nbase = \"base.toml\"\n[grid]\ncontroller = [\"missing.toml\"]\n",
            "missing.toml",
        ),
        (
            "[study]\nbase = \"base.toml\"\n[random]\n\"sensing.measurement\" = { dist = \"uniform\", low = 1.0, high = 5.0 }\n",
            "[random] sensing.measurement = { dist = \"uniform\", low = 1.0, high = 5.0 }: a draw of 1.0 in cell 0",
        ),
        (
            "[study]\nbase = \"base.toml\"\n[random]\n\"robot.mass.x\" = { dist = \"uniform\", low = 1.0, high = 5.0 }\n",
            "a draw of 1.0 in cell 0 (no grid): `robot.mass` is float in the scenario, not a table",
        ),
        ("[study]\nbase = \"nowhere.toml\"\n", "[study] base = \""),
    ];
    for (text, want) in cases {
        let e = err(text);
        assert!(e.contains(want), "{text}\n  gave {e}\n  want …{want}…");
    }
}

#[test]
fn a_bad_draw_fails_its_run_not_the_study() {
    // a normal mass around −5 kg: every draw is invalid, but the key and type are fine
    let p = plan(
        "[study]\nbase = \"base.toml\"\nreplicates = 2\n[random]\n\
         \"robot.mass\" = { dist = \"normal\", mean = -5.0, sd = 0.1 }\n",
    )
    .unwrap();
    let run = p.run(0).unwrap();
    let e = run.parse().unwrap().build().unwrap_err().to_string();
    assert!(e.starts_with("robot.mass = -"), "{e}");
}

#[test]
fn a_csv_trajectory_value_is_a_waypoint_file() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("path.csv"), "t,x,y\n0,0,0\n2,1,0\n4,1,1\n").unwrap();
    let path = dir.path().join("s.toml");
    let text = "[grid]\ntrajectory = [\"line\", \"path.csv\"]\ncontroller = [\"pid\"]\n";
    let p = Plan::new(StudyFile::parse(text, &path).unwrap()).unwrap();
    let t = p.cells()[1].scenario["trajectory"].as_table().unwrap();
    assert_eq!(t["kind"].as_str(), Some("waypoints"));
    let file = t["file"].as_str().unwrap();
    assert!(
        Path::new(file).is_absolute() && file.ends_with("path.csv"),
        "{file}"
    );
    let s = p.run(1).unwrap().parse().unwrap().build().unwrap();
    assert_eq!(s.steps(), 4000); // the last waypoint's time at dt = 1 ms
    let text = "[grid]\ntrajectory = [\"missing.csv\"]\ncontroller = [\"pid\"]\n";
    let e = Plan::new(StudyFile::parse(text, &path).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.contains("missing.csv"), "{e}");
}
