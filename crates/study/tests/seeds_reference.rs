//! SplitMix64, replicate seeds and the `[random]` draws against `tools/study_reference.py`
//! (Python integers masked to 64 bits): integers bit for bit; the draws, which go through
//! `ln`, `exp` and `cos`, to 1e-15 relative.

use fractrack_study::distribution::Distribution;
use fractrack_study::seed::{SplitMix64, mix, replicate_seed};
use serde_json::Value;

fn fixture() -> Value {
    serde_json::from_str(include_str!("fixtures/study_reference.json")).unwrap()
}

fn u(v: &Value) -> u64 {
    v.as_str().unwrap().parse().unwrap()
}

#[test]
fn splitmix64_matches() {
    let s = &fixture()["seeds"];
    for c in s["mix"].as_array().unwrap() {
        assert_eq!(mix(u(&c["x"])), u(&c["mix"]), "mix({})", c["x"]);
    }
    let mut g = SplitMix64::new(0);
    for want in s["splitmix64_seed0"].as_array().unwrap() {
        assert_eq!(g.next_u64(), u(want));
    }
    let mut g = SplitMix64::new(0);
    for want in s["uniform_seed0"].as_array().unwrap() {
        assert_eq!(g.next_f64(), want.as_f64().unwrap());
    }
    for c in s["replicate_seeds"].as_array().unwrap() {
        let seed = u(&c["seed"]);
        for (r, want) in c["seeds"].as_array().unwrap().iter().enumerate() {
            assert_eq!(replicate_seed(seed, r as u64), u(want), "seed {seed} r {r}");
        }
    }
}

fn distribution(spec: &Value) -> Distribution {
    let f = |k: &str| spec[k].as_f64().unwrap();
    match spec["dist"].as_str().unwrap() {
        "uniform" => Distribution::Uniform {
            low: f("low"),
            high: f("high"),
        },
        "normal" => Distribution::Normal {
            mean: f("mean"),
            sd: f("sd"),
        },
        "loguniform" => Distribution::LogUniform {
            low: f("low"),
            high: f("high"),
        },
        "choice" => Distribution::Choice {
            values: spec["values"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| toml::Value::Float(v.as_f64().unwrap()))
                .collect(),
        },
        other => panic!("{other}"),
    }
}

#[test]
fn draws_match() {
    let d = &fixture()["seeds"]["draws"];
    let master = d["master_seed"].as_u64().unwrap();
    let dists: Vec<Distribution> = d["keys"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| distribution(&k[1]))
        .collect();
    for rep in d["replicates"].as_array().unwrap() {
        let r = rep["replicate"].as_u64().unwrap();
        let s = replicate_seed(master, r);
        assert_eq!(s, u(&rep["seed"]));
        let mut g = SplitMix64::new(s);
        for (dist, want) in dists.iter().zip(rep["values"].as_array().unwrap()) {
            let got = match dist.draw(&mut g) {
                toml::Value::Float(x) => x,
                other => panic!("{other:?}"),
            };
            let want = want.as_f64().unwrap();
            assert!(
                (got - want).abs() <= 1e-15 * want.abs(),
                "r {r} {dist:?}: {got} vs {want}"
            );
        }
    }
}
