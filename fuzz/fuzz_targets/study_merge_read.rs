//! What `study merge` and `--resume` read back from a shard directory, without the file
//! system: the shards' `K/N` (`Shard::parse`, `check_cover`) and `runs.csv` rows checked
//! against a fixed study's plan (`record::parse_runs_row`). The input's first line is a
//! comma-separated list of shards, the rest a `runs.csv` body. An error is fine; a panic is a
//! bug, and so is a row that reads but does not read back the same once written again.
#![no_main]

use std::sync::OnceLock;

use fractrack_study::plan::Plan;
use fractrack_study::record::{parse_runs_row, runs_row};
use fractrack_study::shard::{Shard, check_cover};
use fractrack_study::study_file::StudyFile;
use libfuzzer_sys::fuzz_target;

/// 2 trajectories × 2 masses × 2 replicates, one random key: 8 runs, no files needed.
const STUDY: &str = r#"
[study]
replicates = 2
[grid]
trajectory = ["line", "circle"]
controller = ["pid"]
"robot.mass" = [10.0, 12.5]
[random]
"robot.initial.y" = { dist = "normal", mean = 0.0, sd = 0.01 }
"#;

fn plan() -> &'static Plan {
    static PLAN: OnceLock<Plan> = OnceLock::new();
    PLAN.get_or_init(|| {
        let study = StudyFile::parse(STUDY, std::path::Path::new("/nonexistent/fuzz/s.toml"))
            .expect("the fixed study reads");
        Plan::new(study).expect("the fixed study plans")
    })
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let plan = plan();
    let (first, rest) = text.split_once('\n').unwrap_or((text, ""));
    let shards: Result<Vec<(String, Shard)>, _> = first
        .split(',')
        .map(|s| Shard::parse(s).map(|shard| (s.to_owned(), shard)))
        .collect();
    if let Ok(shards) = shards {
        if shards.len() <= 16 {
            let _ = check_cover(&shards, plan.len());
        }
        for (_, s) in &shards {
            let _ = s.count(plan.len());
            let _ = s.runs(plan.len()).take(16).count();
        }
    }
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(rest.as_bytes());
    for record in reader.records().take(64) {
        let Ok(record) = record else { break };
        let row: Vec<String> = record.iter().map(str::to_owned).collect();
        let Ok(r) = parse_runs_row(plan, &row) else {
            continue;
        };
        let spec = plan.run(r.run).expect("a row that reads is a run of the study");
        let again = parse_runs_row(plan, &runs_row(plan, &spec, &r))
            .expect("a row written from a record reads back");
        assert_eq!((again.run, again.status), (r.run, r.status));
        let bits = |m: &[Option<f64>]| m.iter().map(|x| x.map(f64::to_bits)).collect::<Vec<_>>();
        assert_eq!(bits(&again.metrics), bits(&r.metrics));
    }
});
