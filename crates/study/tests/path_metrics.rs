//! The path metrics as study columns (docs/studies.md §2–3): present only when the study's
//! runs are tracker runs; `rank_by = "rms_cte"` with an unsuccessful run ranked last and the
//! success rate in `ranking.csv`; the files independent of the thread count and of sharding.

use std::fs;
use std::path::{Path, PathBuf};

use fractrack_results::metric::METRICS;
use fractrack_results::study::Status;
use fractrack_results::study_metric::STUDY_METRICS;
use fractrack_study::execute::execute;
use fractrack_study::output::{self, Writer};
use fractrack_study::plan::{Plan, RunSpec};
use fractrack_study::record::RunRecord;
use fractrack_study::runner::run_metrics;
use fractrack_study::shard::Shard;
use fractrack_study::study_file::StudyFile;
use fractrack_study::study_run::StudyRun;

fn plan(dir: &Path, text: &str) -> Result<Plan, String> {
    StudyFile::parse(text, &dir.join("s.toml"))
        .map_err(|e| e.to_string())
        .and_then(|s| Plan::new(s).map_err(|e| e.to_string()))
}

const TWO_TRACKERS: &str = "[study]\nreplicates = 4\nrank_by = \"rms_cte\"\n\
     [grid]\ntrajectory = [\"line\"]\n\
     controller = [{ tracker = \"pure-pursuit\", controller = \"pid\" }, \
     { tracker = \"lqr\", controller = \"pid\" }]\n";

/// A made-up tracker run: pure-pursuit (cell 0) has the lower rms_cte but misses its goal in
/// replicate 0; lqr (cell 1) always reaches it.
fn fake(spec: &RunSpec) -> RunRecord {
    let r = spec.replicate as f64;
    let mut metrics = vec![Some(1.0 + r); METRICS.len()];
    let (rms, success) = if spec.cell == 0 {
        (0.01 + 0.001 * r, spec.replicate != 0)
    } else {
        (0.05 + 0.001 * r, true)
    };
    metrics.extend([
        Some(rms),
        Some(2.0 * rms),
        Some(10.0 + r),
        Some(if success { 1.0 } else { 0.0 }),
        Some(0.1),
        Some(0.2),
        Some(0.0),
        Some(0.3),
        Some(1.0),
    ]);
    RunRecord {
        run: spec.run,
        status: Status::Ok,
        metrics,
        message: String::new(),
        scheduler_idle: false,
        gain_warnings: Vec::new(),
    }
}

fn files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                fs::read(&p).unwrap(),
            )
        })
        .collect();
    out.sort();
    out
}

fn text(dir: &Path, name: &str) -> String {
    fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn the_columns_are_there_only_for_tracker_runs() {
    let t = tempfile::tempdir().unwrap();
    let p = plan(t.path(), TWO_TRACKERS).unwrap();
    assert!(p.has_path_metrics());
    assert_eq!(p.metric_columns(), &STUDY_METRICS[..]);
    let plain = plan(
        t.path(),
        "[grid]\ntrajectory = [\"line\"]\ncontroller = [\"pid\", \"fopid\"]\n",
    )
    .unwrap();
    assert!(!plain.has_path_metrics());
    assert_eq!(plain.metric_columns(), &METRICS[..]);
    // a path metric cannot rank a study without trackers; the error names the key
    let e = plan(
        t.path(),
        "[study]\nrank_by = \"rms_cte\"\n[grid]\ntrajectory = [\"line\"]\ncontroller = [\"pid\"]\n",
    )
    .unwrap_err();
    assert!(
        e.contains("[study] rank_by = \"rms_cte\": a path metric ranks only a study of tracker"),
        "{e}"
    );
    // `success` is a rate, not a rank key; an unknown key lists the allowed ones
    let e = plan(
        t.path(),
        &TWO_TRACKERS.replace("\"rms_cte\"", "\"success\""),
    )
    .unwrap_err();
    assert!(e.contains("success is a rate, not a rank key"), "{e}");
    let e = plan(t.path(), &TWO_TRACKERS.replace("\"rms_cte\"", "\"foo\"")).unwrap_err();
    assert!(
        e.contains("rank_by = \"foo\"") && e.contains("rms_cte, max_cte"),
        "{e}"
    );
}

#[test]
fn an_unsuccessful_run_ranks_last_and_the_success_rate_is_stated() {
    let t = tempfile::tempdir().unwrap();
    let p = plan(t.path(), TWO_TRACKERS).unwrap();
    let d = t.path().join("out");
    let mut w = Writer::open(&p, &d, None, false).unwrap();
    execute(&p, &mut w, |s| Ok(Some(fake(s))), |_| {}).unwrap();
    drop(w);
    output::finalize(&p, &d).unwrap();
    let runs = text(&d, "runs.csv");
    let header = runs.lines().next().unwrap();
    assert!(
        header.ends_with(
            "peak_torque,rms_cte,max_cte,time,success,final_xy_error,final_yaw_error,\
             start_overshoot,goal_overshoot,goal_rotation_reversals"
        ),
        "{header}"
    );
    assert!(
        runs.lines()
            .nth(1)
            .unwrap()
            .ends_with(",0.01,0.02,10,0,0.1,0.2,0,0.3,1")
    );
    let summary = text(&d, "summary.csv");
    // success's mean is the success rate (3 of 4)
    let success = summary
        .lines()
        .find(|l| l.starts_with("line,pure-pursuit+pid,success,"))
        .unwrap();
    assert!(
        success.starts_with("line,pure-pursuit+pid,success,4,0,0.75,"),
        "{success}"
    );
    assert_eq!(summary.lines().count(), 1 + 2 * STUDY_METRICS.len());
    let ranking = text(&d, "ranking.csv");
    let lines: Vec<&str> = ranking.lines().collect();
    assert_eq!(
        lines[0],
        "trajectory,controller,mean_rank,p_best,mean_diff_vs_best,diff_ci95_low,\
         diff_ci95_high,wilcoxon_p,wilcoxon_p_holm,success_rate"
    );
    // pure-pursuit is best in replicates 1–3 and last in replicate 0 (it missed its goal):
    // mean rank (2 + 1 + 1 + 1)/4; its rms_cte of replicate 0 is left out of the pairs
    let pp: Vec<&str> = lines[1].split(',').collect();
    let lqr: Vec<&str> = lines[2].split(',').collect();
    assert_eq!(&pp[..4], ["line", "pure-pursuit+pid", "1.25", "0.75"]);
    assert_eq!(pp[9], "0.75");
    assert_eq!(&lqr[..4], ["line", "lqr+pid", "1.75", "0.25"]);
    assert_eq!(lqr[9], "1");
    // lqr's paired difference against the best over replicates 1–3: 0.04 each
    let diff: f64 = lqr[4].parse().unwrap();
    assert!((diff - 0.04).abs() < 1e-12, "{diff}");
}

#[test]
fn a_study_without_trackers_writes_what_it_did() {
    let t = tempfile::tempdir().unwrap();
    let p = plan(
        t.path(),
        "[study]\nreplicates = 2\n[grid]\ntrajectory = [\"line\"]\ncontroller = [\"pid\"]\n",
    )
    .unwrap();
    let d = t.path().join("out");
    let mut w = Writer::open(&p, &d, None, false).unwrap();
    // a record with more metrics than the study's columns is cut to them
    execute(&p, &mut w, |s| Ok(Some(fake(s))), |_| {}).unwrap();
    drop(w);
    output::finalize(&p, &d).unwrap();
    let runs = text(&d, "runs.csv");
    assert!(runs.lines().next().unwrap().ends_with(
        ",status,iae,ise,itae,rmse,max_error,\
         max_error_last_half,final_error,convergence_time_5cm,convergence_time_1cm,rise_time,\
         heading_iae,control_effort,peak_torque"
    ));
    assert!(!text(&d, "ranking.csv").contains("success_rate"));
    assert!(!text(&d, "summary.csv").contains("rms_cte"));
}

fn real_study(dir: &Path) -> Plan {
    fs::write(
        dir.join("base.toml"),
        "[trajectory]\nkind = \"line\"\n[simulation]\nduration = 0.5\n\
         [disturbances]\nseed = 3\n",
    )
    .unwrap();
    plan(
        dir,
        "[study]\nreplicates = 2\nrank_by = \"rms_cte\"\ntimeseries = \"none\"\nbase = \"base.toml\"\n\
         [grid]\ncontroller = [{ tracker = \"pure-pursuit\", controller = \"pid\" }, \
         { tracker = \"lqr\", controller = \"pid\" }]\n\
         [random]\n\"robot.initial.y\" = { dist = \"uniform\", low = -0.02, high = 0.02 }\n",
    )
    .unwrap()
}

fn run_real(p: &Plan, d: &Path, threads: usize, shard: Option<Shard>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        StudyRun::new(p, d).shard(shard).execute().unwrap();
    });
}

#[test]
fn a_tiny_tracker_study_is_the_same_on_1_and_2_threads_and_sharded() {
    let t = tempfile::tempdir().unwrap();
    let p = real_study(t.path());
    let one: PathBuf = t.path().join("one");
    run_real(&p, &one, 1, None);
    let want = files(&one);
    let two = t.path().join("two");
    run_real(&p, &two, 2, None);
    assert_eq!(files(&two), want, "1 thread vs 2");
    let shards: Vec<PathBuf> = ["0/2", "1/2"]
        .iter()
        .map(|s| {
            let d = t.path().join(s.replace('/', "-"));
            run_real(&p, &d, 1, Some(Shard::parse(s).unwrap()));
            d
        })
        .collect();
    let merged = t.path().join("merged");
    StudyRun::new(&p, &merged).merge(&shards).unwrap();
    assert_eq!(files(&merged), want, "sharded and merged");
    // the values are the runs' own path metrics, and they are there
    let runs = text(&one, "runs.csv");
    let row1: Vec<&str> = runs.lines().nth(2).unwrap().split(',').collect();
    let rec = run_metrics(&p.run(1).unwrap());
    assert_eq!(rec.status, Status::Ok, "{}", rec.message);
    assert_eq!(rec.metrics.len(), STUDY_METRICS.len());
    let rms_col = row1.len() - 9;
    assert_eq!(
        row1[rms_col].parse::<f64>().unwrap(),
        rec.metrics[13].unwrap()
    );
    assert!(rec.metrics[13].unwrap() > 0.0);
    assert!(
        text(&one, "ranking.csv")
            .lines()
            .nth(1)
            .unwrap()
            .split(',')
            .count()
            == 9
    );
}

#[test]
fn lagged_unicycle_cells_run_as_fractrack_run_runs_them() {
    let t = tempfile::tempdir().unwrap();
    fs::write(
        t.path().join("lagged.toml"),
        "[robot]\nmodel = \"lagged-unicycle\"\n[robot.response]\npreset = \"d0.25_tau0.20\"\n\
         [trajectory]\nkind = \"s_curve\"\n[tracker]\nkind = \"pure-pursuit\"\n\
         [disturbances]\nseed = 4\n",
    )
    .unwrap();
    let p = plan(
        t.path(),
        "[study]\nreplicates = 2\nrank_by = \"rms_cte\"\ntimeseries = \"none\"\n\
         base = \"lagged.toml\"\n\
         [grid]\ncontroller = [{ tracker = \"pure-pursuit\" }, { tracker = \"rpp\" }]\n\
         [random]\n\"robot.initial.y\" = { dist = \"uniform\", low = -0.05, high = 0.05 }\n",
    )
    .unwrap();
    assert!(p.has_path_metrics());
    let d = t.path().join("out");
    run_real(&p, &d, 2, None);
    let runs = text(&d, "runs.csv");
    assert_eq!(runs.lines().count(), 1 + 4);
    for line in runs.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let status = f.len() - 1 - STUDY_METRICS.len();
        assert_eq!(f[status], "ok", "{line}");
        // no run metrics on the lagged unicycle; the path metrics all there
        assert!(
            f[status + 1..status + 14].iter().all(|v| v.is_empty()),
            "{line}"
        );
        assert!(f[status + 14..].iter().all(|v| !v.is_empty()), "{line}");
        assert_eq!(f[status + 14 + 3], "1", "success: {line}");
    }
    // run 3 alone with its files: metrics.json holds the row's path metrics
    let one = t.path().join("run3");
    let rec = fractrack_study::runner::run_full(
        &p.run(3).unwrap(),
        &one,
        &fractrack_study::runner::TimeseriesOptions::default(),
    )
    .unwrap();
    let json = fractrack_results::path_metric::read_path_metrics(&text(&one, "metrics.json"))
        .unwrap()
        .unwrap();
    assert_eq!(rec.metrics[13], Some(json.rms_cte));
    let row3: Vec<&str> = runs.lines().nth(4).unwrap().split(',').collect();
    let rms: f64 = row3[row3.len() - 9].parse().unwrap();
    assert_eq!(rms, json.rms_cte);
    assert!(one.join("timeseries.csv").is_file() && one.join("scenario.toml").is_file());
}
