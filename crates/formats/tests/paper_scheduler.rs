//! The shipped paper scheduler (`fis/fuzzy-fopidf.fll` and `.fis`) against the independent
//! reference values of `tools/fuzzy_reference.py` (fixture `tests/data/fuzzy_fopidf_reference.json`):
//! the exact centroid (rational arithmetic), pyfuzzylite's `Centroid 1000` and MATLAB's
//! 101-point rule, each to 1e-9.

use std::path::Path;

use fractrack_formats::{Engine, read_path};
use fractrack_fuzzy::{Defuzzifier, FuzzySystem, IntegralRule, Integration};

fn load(name: &str) -> Engine {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fis")
        .join(name);
    read_path(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn with_integration(mut e: Engine, integration: Integration, resolution: usize) -> Engine {
    for v in &mut e.outputs {
        v.defuzzifier = Defuzzifier::Integral {
            rule: IntegralRule::Centroid,
            resolution,
            integration,
        };
    }
    e
}

fn fixture() -> serde_json::Value {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzzy_fopidf_reference.json");
    let text = std::fs::read_to_string(path).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// Largest |engine − reference| over the fixture for one reference column.
fn worst(engine: Engine, column: &str) -> f64 {
    let doc = fixture();
    let points = doc["points"].as_array().unwrap();
    assert!(points.len() > 400);
    let outputs: Vec<String> = engine.outputs.iter().map(|v| v.name.clone()).collect();
    assert_eq!(outputs, ["k_p", "k_i", "k_d"]);
    let mut system = engine.build().unwrap();
    let mut y = [0.0; 3];
    let mut worst = 0.0f64;
    for p in points {
        let x = [p["e_v"].as_f64().unwrap(), p["e_omega"].as_f64().unwrap()];
        let status = system.evaluate(&x, &mut y).unwrap();
        assert!(status.all_fired(), "no rule fired at {x:?}");
        for (j, name) in outputs.iter().enumerate() {
            let want = p[column][name].as_f64().unwrap();
            worst = worst.max((y[j] - want).abs());
        }
    }
    worst
}

#[test]
fn exact_centroid_matches_the_rational_reference() {
    for file in ["fuzzy-fopidf.fll", "fuzzy-fopidf.fis"] {
        let e = with_integration(load(file), Integration::Exact, 1000);
        let w = worst(e, "exact");
        assert!(w <= 1e-9, "{file}: exact centroid off by {w:e}");
    }
}

#[test]
fn file_default_is_the_exact_centroid() {
    // reading a file gives the exact centroid whatever resolution it states
    for file in ["fuzzy-fopidf.fll", "fuzzy-fopidf.fis"] {
        let w = worst(load(file), "exact");
        assert!(w <= 1e-9, "{file}: default centroid off by {w:e}");
    }
}

#[test]
fn fuzzylite_midpoint_rule_matches_pyfuzzylite() {
    for file in ["fuzzy-fopidf.fll", "fuzzy-fopidf.fis"] {
        let e = with_integration(load(file), Integration::Midpoint, 1000);
        let w = worst(e, "fuzzylite1000");
        assert!(w <= 1e-9, "{file}: midpoint-1000 centroid off by {w:e}");
    }
}

#[test]
fn matlab_101_point_rule_matches() {
    for file in ["fuzzy-fopidf.fll", "fuzzy-fopidf.fis"] {
        let e = with_integration(load(file), Integration::Endpoints, 101);
        let w = worst(e, "matlab101");
        assert!(w <= 1e-9, "{file}: 101-point centroid off by {w:e}");
    }
}

#[test]
fn gains_stay_in_the_stated_intervals() {
    // docs/control.md: with the default ranges K_P ∈ [1.667, 18.333] (the centroid never reaches
    // the range's ends), K_I ∈ [0.25, 2.75], K_D ∈ [0.0583, 0.6417]
    let doc = fixture();
    let mut system = load("fuzzy-fopidf.fll").build().unwrap();
    let mut y = [0.0; 3];
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in doc["points"].as_array().unwrap() {
        let x = [p["e_v"].as_f64().unwrap(), p["e_omega"].as_f64().unwrap()];
        system.evaluate(&x, &mut y).unwrap();
        for j in 0..3 {
            lo[j] = lo[j].min(y[j]);
            hi[j] = hi[j].max(y[j]);
        }
    }
    let widths = [20.0, 3.0, 0.7];
    for j in 0..3 {
        assert!(
            (lo[j] - widths[j] / 12.0).abs() < 1e-12,
            "output {j} minimum {}",
            lo[j]
        );
        assert!(
            (hi[j] - widths[j] * 11.0 / 12.0).abs() < 1e-12,
            "output {j} maximum {}",
            hi[j]
        );
    }
}
