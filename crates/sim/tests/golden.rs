//! Golden `metrics.json` of one short closed-loop run, compared exactly (see
//! `golden/circle-pid-1s.toml` for how to regenerate it).

use std::path::Path;

use fractrack_results::metric::METRICS;
use fractrack_sim::scenario::Scenario;
use fractrack_sim::study::{METRICS_FILE, Run};

#[test]
fn golden_metrics_json() {
    let golden = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let scenario = Scenario::from_file(&golden.join("circle-pid-1s.toml")).unwrap();
    let built = scenario.build().unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = Run::of(&built).into_dir(dir.path()).execute().unwrap();
    assert!(out.termination.is_finished());
    let got = std::fs::read_to_string(dir.path().join(METRICS_FILE)).unwrap();
    let path = golden.join("circle-pid-1s.metrics.json");
    if std::env::var_os("FRACTRACK_BLESS").is_some() {
        std::fs::write(&path, &got).unwrap();
    }
    let want = std::fs::read_to_string(&path).unwrap();
    assert_eq!(
        got, want,
        "metrics.json changed; if intended, regenerate with FRACTRACK_BLESS=1"
    );
    // the schema: the table's metric keys in its order
    let v: serde_json::Value = serde_json::from_str(&got).unwrap();
    let run = &v["runs"][0];
    assert_eq!(run["trajectory"], "circle");
    assert_eq!(run["controller"], "pid");
    assert!(run.get("incomplete").is_none());
    let order: Vec<usize> = METRICS
        .iter()
        .map(|m| got.find(&format!("\"{}\"", m.key)).unwrap())
        .collect();
    assert!(order.windows(2).all(|w| w[0] < w[1]), "key order");
    assert_eq!(run["metrics"].as_object().unwrap().len(), METRICS.len());
}
