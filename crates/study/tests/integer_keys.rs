//! `[random]` on an integer scenario key (docs/studies.md §1): a `uniform`, `normal` or
//! `loguniform` draw is rounded to the nearest integer (halves away from zero) and that
//! integer is the run's value; a `choice` is used as written, so a float there is an error
//! naming the key. Which keys are integers, the scenario parser decides.

use fractrack_study::plan::Plan;
use fractrack_study::study_file::StudyFile;

const BASE: &str = "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"pid\"\n\
                    [simulation]\nduration = 0.2\n\
                    [sensing]\nmeasurement = \"odometry\"\ncounts_per_rev = 1000\n";

fn plan(random: &str, replicates: u32) -> Result<Plan, String> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("base.toml"), BASE).unwrap();
    let text =
        format!("[study]\nreplicates = {replicates}\nbase = \"base.toml\"\n[random]\n{random}\n");
    let study = StudyFile::parse(&text, &dir.path().join("s.toml")).map_err(|e| e.to_string())?;
    Plan::new(study).map_err(|e| e.to_string())
}

fn draws(plan: &Plan) -> Vec<toml::Value> {
    (0..plan.len())
        .map(|k| plan.run(k).unwrap().draws[0].clone())
        .collect()
}

#[test]
fn continuous_draws_on_an_integer_key_are_rounded() {
    for dist in [
        "{ dist = \"loguniform\", low = 100.0, high = 10000.0 }",
        "{ dist = \"uniform\", low = 99.5, high = 200.5 }",
        "{ dist = \"normal\", mean = 1024.0, sd = 30.0 }",
    ] {
        let p = plan(&format!("\"sensing.counts_per_rev\" = {dist}"), 20).unwrap();
        let d = draws(&p);
        assert!(
            d.iter().all(|v| v.as_integer().is_some_and(|i| i >= 1)),
            "{dist}: {d:?}"
        );
        // every run builds and runs with its rounded value
        for k in [0, 7] {
            let spec = p.run(k).unwrap();
            let s = spec.parse().unwrap();
            assert_eq!(
                s.sensing.counts_per_rev.map(|c| c as i64),
                spec.draws[0].as_integer(),
                "{dist}"
            );
            s.build().unwrap();
        }
    }
}

#[test]
fn the_rounding_is_that_of_the_uniform_draw() {
    // the same uniforms as a float key: a float key keeps the draw, an integer key rounds it
    let float = plan(
        "\"robot.mass\" = { dist = \"uniform\", low = 99.5, high = 200.5 }",
        30,
    )
    .unwrap();
    let int = plan(
        "\"sensing.counts_per_rev\" = { dist = \"uniform\", low = 99.5, high = 200.5 }",
        30,
    )
    .unwrap();
    for (f, i) in draws(&float).iter().zip(draws(&int)) {
        assert_eq!(
            f.as_float().unwrap().round() as i64,
            i.as_integer().unwrap()
        );
    }
}

#[test]
fn other_integer_keys_follow_the_same_rule() {
    for key in [
        "simulation.output_every",
        "simulation.integrator.substeps",
        "disturbances.seed",
    ] {
        let p = plan(
            &format!("\"{key}\" = {{ dist = \"uniform\", low = 1.0, high = 4.0 }}"),
            8,
        )
        .unwrap();
        assert!(
            draws(&p)
                .iter()
                .all(|v| v.as_integer().is_some_and(|i| (1..=4).contains(&i))),
            "{key}"
        );
    }
}

#[test]
fn a_choice_is_used_as_written() {
    let p = plan(
        "\"sensing.counts_per_rev\" = { dist = \"choice\", values = [512, 4096] }",
        6,
    )
    .unwrap();
    assert!(
        draws(&p)
            .iter()
            .all(|v| matches!(v.as_integer(), Some(512 | 4096)))
    );
    let e = plan(
        "\"sensing.counts_per_rev\" = { dist = \"choice\", values = [512.0, 4096.0] }",
        2,
    )
    .unwrap_err();
    assert!(
        e.contains("[random] sensing.counts_per_rev") && e.contains("512.0"),
        "{e}"
    );
}

#[test]
fn a_float_key_keeps_its_draws_and_a_non_number_key_is_refused() {
    let p = plan(
        "\"robot.mass\" = { dist = \"uniform\", low = 4.0, high = 6.0 }",
        4,
    )
    .unwrap();
    assert!(draws(&p).iter().all(|v| v.as_float().is_some()));
    let e = plan(
        "\"sensing.measurement\" = { dist = \"uniform\", low = 1.0, high = 2.0 }",
        2,
    )
    .unwrap_err();
    assert!(e.contains("[random] sensing.measurement"), "{e}");
}
