//! A `[tracker]`'s keys as study axes (docs/trackers.md §6): ordinary scenario keys, set by
//! dotted path like any other, on the full robot.

use std::path::{Path, PathBuf};

use fractrack_sim::scenario::TrackerKind;
use fractrack_study::plan::Plan;
use fractrack_study::study_file::StudyFile;
use fractrack_trackers::TrackerParams;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures")
}

#[test]
fn tracker_keys_are_grid_and_random_axes() {
    let text = "[study]\nbase = \"base.toml\"\nreplicates = 2\n\
                [grid]\n\"tracker.kind\" = [\"lyapunov\"]\n\"tracker.period\" = [0.01]\n\
                \"tracker.ky\" = [10.0, 20.0]\n\
                [random]\n\"tracker.kx\" = { dist = \"uniform\", low = 1.0, high = 2.0 }\n";
    let path = fixtures().join("inline-tracker-study.toml");
    let p = Plan::new(StudyFile::parse(text, &path).unwrap()).unwrap();
    assert_eq!(p.cells().len(), 2);
    let mut kys = Vec::new();
    for i in 0..p.len() {
        let s = p.run(i).unwrap().parse().unwrap();
        let t = s.tracker.as_ref().unwrap();
        assert_eq!(t.period, Some(0.01));
        let TrackerKind::Tracker(TrackerParams::Lyapunov(g)) = &t.kind else {
            panic!("{t:?}")
        };
        assert!((1.0..=2.0).contains(&g.kx), "{}", g.kx);
        kys.push(g.ky);
        // it builds and runs on the base's robot (0.2 s, the tracker every 10 steps)
        let built = s.build().unwrap();
        built.run(&mut []).unwrap();
    }
    kys.sort_by(f64::total_cmp);
    assert_eq!(kys, [10.0, 10.0, 20.0, 20.0]);
}
