//! The streamed study statistics against the direct statistics of the same values, with the
//! controller axis last (groups one after the other) and first (groups interleaved).

use std::path::Path;

use fractrack_results::metric::METRICS;
use fractrack_results::stats::ranking::rank_group;
use fractrack_results::stats::summary::Summary;
use fractrack_results::study::Status;
use fractrack_study::aggregate::StudyStats;
use fractrack_study::plan::Plan;
use fractrack_study::record::{RunRecord, parse_runs_row, runs_row};
use fractrack_study::study_file::StudyFile;

fn plan(grid: &str, replicates: u64) -> Plan {
    let text = format!("[study]\nreplicates = {replicates}\nbase = \"base.toml\"\n[grid]\n{grid}");
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/inline.toml");
    Plan::new(StudyFile::parse(&text, &path).unwrap()).unwrap()
}

/// A made-up outcome of run k: failed every 7th, "never" ise every 5th.
fn record(k: u64) -> RunRecord {
    let status = if k % 7 == 3 {
        Status::Failed
    } else {
        Status::Ok
    };
    let iae = ((k * 37) % 11) as f64 * 0.1 + 1.0;
    // iae and ise (the first two of METRICS), the other metrics never
    let mut metrics = vec![None; METRICS.len()];
    if status != Status::Failed {
        metrics[0] = Some(iae);
        metrics[1] = (!k.is_multiple_of(5)).then_some(iae * iae);
    }
    RunRecord {
        run: k,
        status,
        metrics,
        message: String::new(),
        scheduler_idle: false,
        gain_warnings: Vec::new(),
    }
}

fn check(plan: &Plan) {
    let mut s = StudyStats::new(plan);
    for k in 0..plan.len() {
        s.push(&record(k)).unwrap();
    }
    assert!(s.is_complete());
    let reps = plan.study().replicates;
    // summaries: the cell's ok finite values, directly
    assert_eq!(s.summary().len(), plan.cells().len() * METRICS.len());
    for row in s.summary() {
        let runs = (row.cell as u64 * reps)..((row.cell as u64 + 1) * reps);
        let values: Vec<f64> = runs
            .clone()
            .map(record)
            .filter(|r| r.status == Status::Ok)
            .filter_map(|r| r.metrics[row.metric])
            .collect();
        assert_eq!(row.summary, Summary::of(&values));
        let failed = runs.map(record).filter(|r| r.status != Status::Ok).count();
        assert_eq!(row.n_failed, failed);
    }
    // rankings: each group's matrix, directly
    let names = s.controller_names();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let ranking = s.ranking();
    assert_eq!(ranking.len(), plan.groups() * names.len());
    for g in 0..plan.groups() {
        let mut values = vec![vec![None; reps as usize]; names.len()];
        for c in 0..plan.cells().len() {
            let (group, ctrl) = plan.group_of(c);
            if group == g {
                for r in 0..reps {
                    let rec = record(c as u64 * reps + r);
                    values[ctrl][r as usize] = rec.metrics[0].filter(|_| rec.status == Status::Ok);
                }
            }
        }
        let want = rank_group(&names, &values);
        for (i, w) in want.into_iter().enumerate() {
            let row = &ranking[g * names.len() + i];
            assert_eq!((row.group, row.controller), (g, i));
            assert_eq!(row.rank, w);
        }
    }
    // representatives: lower middle of the cell's ok values
    for (c, rep) in s.representative().iter().enumerate() {
        let mut v: Vec<(f64, u64)> = (c as u64 * reps..(c as u64 + 1) * reps)
            .map(record)
            .filter(|r| r.status == Status::Ok)
            .map(|r| (r.metrics[0].unwrap(), r.run))
            .collect();
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        assert_eq!(*rep, v.get((v.len().max(1) - 1) / 2).map(|x| x.1));
    }
}

#[test]
fn controller_last_and_first() {
    check(&plan(
        "trajectory = [\"line\", \"circle\"]\ncontroller = [\"pid\", \"fopid\", \"fuzzy-pid\"]\n",
        9,
    ));
    check(&plan(
        "controller = [\"pid\", \"fopid\"]\ntrajectory = [\"line\", \"circle\", \"sinusoid\"]\n",
        4,
    ));
    check(&plan("\"controller.torque_limit\" = [3.0, 10.0]\n", 6));
}

#[test]
fn out_of_order_is_refused() {
    let p = plan("controller = [\"pid\"]\n", 3);
    let mut s = StudyStats::new(&p);
    assert_eq!(s.push(&record(1)), Err(0));
    s.push(&record(0)).unwrap();
    assert_eq!(s.push(&record(0)), Err(1));
}

#[test]
fn rows_read_back_exactly_and_refuse_another_study() {
    let p = plan(
        "trajectory = [\"line\"]\ncontroller = [\"pid\", \"fopid\"]\n",
        3,
    );
    for k in 0..p.len() {
        let spec = p.run(k).unwrap();
        let rec = record(k);
        let row = runs_row(&p, &spec, &rec);
        assert_eq!(parse_runs_row(&p, &row).unwrap(), rec);
        let mut other = row.clone();
        other[3] = "circle".into();
        let e = parse_runs_row(&p, &other).unwrap_err();
        assert!(e.contains("the row says"), "{e}");
    }
}
