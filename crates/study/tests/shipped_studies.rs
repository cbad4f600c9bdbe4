//! The studies shipped under `studies/` plan without error (every cell's scenario parsed and
//! built), with the run counts their comments promise.

use std::path::Path;

use fractrack_sim::metrics::MetricsAccumulator;
use fractrack_study::plan::Plan;
use fractrack_study::study_file::StudyFile;

/// The metric keys as the simulator serializes them.
fn metric_keys() -> Vec<String> {
    let mut m = MetricsAccumulator::new(0.5, 1).unwrap();
    for e in [0.1, 0.0] {
        m.push(e, 0.0, fractrack_control::WheelTorques::new(0.0, 0.0));
    }
    let v = serde_json::to_value(m.finish().unwrap()).unwrap();
    v.as_object().unwrap().keys().cloned().collect()
}

fn plan(name: &str) -> Plan {
    let keys = metric_keys();
    let keys: Vec<&str> = keys.iter().map(String::as_str).collect();
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../studies")
        .join(name);
    let study = StudyFile::from_file(&path, &keys).unwrap_or_else(|e| panic!("{e}"));
    Plan::new(study).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn shipped_studies_plan() {
    let p = plan("paper.toml");
    assert_eq!((p.cells().len(), p.len(), p.groups()), (20, 20, 5));
    let p = plan("robustness.toml");
    assert_eq!((p.cells().len(), p.len(), p.groups()), (4, 400, 1));
    p.run(399).unwrap().parse().unwrap();
    let p = plan("torque-limit.toml");
    assert_eq!((p.cells().len(), p.len(), p.groups()), (16, 16, 4));
}
