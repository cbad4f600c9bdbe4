//! The combined axis (docs/studies.md §1): `[grid] controller` entries that are a tracker over
//! an inner loop, labelled `<tracker>+<controller>`, with their errors.

use fractrack_study::plan::Plan;
use fractrack_study::record::value_text;
use fractrack_study::study_file::StudyFile;

fn study(dir: &std::path::Path, grid: &str) -> Result<Plan, String> {
    let text = format!("[study]\nreplicates = 1\n[grid]\ntrajectory = [\"line\"]\n{grid}");
    let path = dir.join("s.toml");
    StudyFile::parse(&text, &path)
        .map_err(|e| e.to_string())
        .and_then(|s| Plan::new(s).map_err(|e| e.to_string()))
}

#[test]
fn entries_are_a_tracker_over_an_inner_loop() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("trackers")).unwrap();
    std::fs::write(
        dir.path().join("trackers/lqr.toml"),
        "# a tracker file\n[tracker]\nkind = \"lqr\"\nperiod = 0.05\nq_y = 2.0\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("pid.toml"),
        "[controller]\nkind = \"pid\"\nkp = 12.0\n",
    )
    .unwrap();
    let p = study(
        dir.path(),
        "controller = [{ tracker = \"trackers/lqr.toml\", controller = \"pid.toml\" }, \
         { tracker = \"pure-pursuit\", controller = \"fopid\" }, \"pid\"]\n",
    )
    .unwrap();
    assert_eq!(p.cells().len(), 3);
    let labels: Vec<String> = p.study().grid[1].values.iter().map(value_text).collect();
    assert_eq!(labels, ["lqr+pid", "pure-pursuit+fopid", "pid"]);
    let s0 = p.run(0).unwrap().parse().unwrap();
    let t = s0.tracker.as_ref().unwrap();
    assert_eq!(t.name(), "lqr");
    assert_eq!(s0.controller.as_ref().unwrap().name(), "pid");
    let s1 = p.run(1).unwrap().parse().unwrap();
    assert_eq!(s1.tracker.as_ref().unwrap().name(), "pure-pursuit");
    assert_eq!(s1.controller.as_ref().unwrap().name(), "fopid");
    // a plain entry: no tracker (the base has none)
    let s2 = p.run(2).unwrap().parse().unwrap();
    assert!(s2.tracker.is_none());
    // the cell with a tracker runs the path protocol on the full robot
    let built = s0.build().unwrap();
    assert!(built.filled_toml().unwrap().contains("protocol = \"path\""));
    // study.toml writes the entries back, and they read back the same
    let filled = p.study().filled_toml();
    let again = StudyFile::parse(&filled, &dir.path().join("s.toml")).unwrap();
    assert_eq!(again.grid[1].values, p.study().grid[1].values, "{filled}");
}

#[test]
fn a_bad_entry_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let e = study(
        dir.path(),
        "controller = [{ tracker = \"missing.toml\", controller = \"pid\" }]\n",
    )
    .unwrap_err();
    assert!(e.contains("missing.toml"), "{e}");
    let e = study(
        dir.path(),
        "controller = [{ tracker = \"rpp\", inner = \"pid\" }]\n",
    )
    .unwrap_err();
    assert!(e.contains("unknown key `inner`"), "{e}");
    let e = study(dir.path(), "controller = [{ controller = \"pid\" }]\n").unwrap_err();
    assert!(e.contains("needs `tracker`"), "{e}");
}

/// The files of a study directory (not its subdirectories), sorted by name.
fn files(dir: &std::path::Path) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

#[test]
fn a_small_tracker_study_does_not_depend_on_the_thread_count() {
    // two combined entries on a short line (3 s of the paper's line sampled as the path),
    // two replicates of the start: real runs under the path protocol
    let dir = tempfile::tempdir().unwrap();
    let text = "[study]\nreplicates = 2\ntimeseries = \"none\"\n[grid]\ntrajectory = [\"line\"]\n\
                \"simulation.duration\" = [3.0]\n\
                controller = [{ tracker = \"pure-pursuit\", controller = \"pid\" }, \
                { tracker = \"lqr\", controller = \"pid\" }]\n\
                [random]\n\"robot.initial.y\" = { dist = \"uniform\", low = -0.05, high = 0.05 }\n";
    let path = dir.path().join("s.toml");
    let plan = Plan::new(StudyFile::parse(text, &path).unwrap()).unwrap();
    let mut seen = Vec::new();
    for threads in [1, 2] {
        let out = dir.path().join(format!("out-{threads}"));
        std::fs::create_dir_all(&out).unwrap();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            fractrack_study::study_run::StudyRun::new(&plan, &out)
                .tables_only()
                .execute()
                .unwrap()
        });
        seen.push(files(&out));
    }
    assert_eq!(seen[0], seen[1]);
    let runs = &seen[0].iter().find(|(n, _)| n == "runs.csv").unwrap().1;
    assert_eq!(runs.lines().count(), 1 + 4, "{runs}");
    assert!(
        runs.contains("pure-pursuit+pid") && runs.contains("lqr+pid"),
        "{runs}"
    );
    assert!(runs.lines().skip(1).all(|l| l.contains(",ok,")), "{runs}");
    let ranking = &seen[0].iter().find(|(n, _)| n == "ranking.csv").unwrap().1;
    assert_eq!(ranking.lines().count(), 1 + 2, "{ranking}");
}
