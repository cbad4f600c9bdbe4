//! The robot's limits (`[limits]`, `[sensing]`, docs/realistic.md §1) as study axes: grid and
//! random keys set them by dotted path like any other scenario key, and a bad value is named.

use std::path::{Path, PathBuf};

use fractrack_study::StudyError;
use fractrack_study::plan::Plan;
use fractrack_study::study_file::StudyFile;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

fn plan(text: &str) -> Result<Plan, StudyError> {
    let path = fixtures().join("inline-limits-study.toml");
    Plan::new(StudyFile::parse(text, &path)?)
}

#[test]
fn limits_and_sensing_are_grid_and_random_axes() {
    let p = plan(
        "[study]\nbase = \"base.toml\"\nreplicates = 2\n\
         [grid]\n\"limits.profile\" = [\"pioneer-3dx\"]\n\
         \"sensing.measurement\" = [\"truth\", \"odometry\"]\n\"sensing.counts_per_rev\" = [2000]\n\
         [random]\n\"limits.torque_max\" = { dist = \"uniform\", low = 2.0, high = 4.0 }\n\
         \"limits.v_max\" = { dist = \"uniform\", low = 0.5, high = 1.2 }\n",
    )
    .unwrap();
    assert_eq!(p.cells().len(), 2);
    for i in 0..p.len() {
        let run = p.run(i).unwrap();
        let s = run.parse().unwrap();
        let tau = s.limits.torque_max.unwrap();
        assert!((2.0..=4.0).contains(&tau), "{tau}");
        // the profile fills what the axes leave, the axes override it
        assert_eq!(s.limits.no_load_speed, Some(1.6));
        assert_ne!(s.limits.torque_max, Some(3.0));
        assert!(s.limits.v_max.unwrap() <= 1.2);
        assert_eq!(s.sensing.counts_per_rev, Some(2000));
        let built = s.build().unwrap();
        built.run(&mut []).unwrap();
    }
    let odometry = p.run(2).unwrap().parse().unwrap();
    assert_eq!(
        odometry.sensing.measurement,
        fractrack_sim::scenario::MeasurementKind::Odometry
    );
}

#[test]
fn bad_limit_values_are_named() {
    let e = plan("[study]\nbase = \"base.toml\"\n[grid]\n\"limits.a_max\" = [1.0, -1.0]\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("limits.a_max = -1"), "{e}");
    let e = plan("[study]\nbase = \"base.toml\"\n[grid]\n\"limits.amax\" = [1.0]\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("amax"), "{e}");
    let e = plan("[study]\nbase = \"base.toml\"\n[grid]\n\"sensing.measurement\" = [\"gps\"]\n")
        .unwrap_err()
        .to_string();
    assert!(e.contains("gps"), "{e}");
}
