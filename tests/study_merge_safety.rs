//! `fractrack study merge` with `timeseries = "all"` copies each run's directory from its
//! shard into the merged one through the one atomic writer and the manifest (issue 13 §1): a
//! file there that fractrack did not write is refused, naming it, unless `--force`, and the
//! copies are recorded as fractrack's (a second merge replaces them without `--force`).

use std::path::Path;

use common::{bin, names, stderr, write};
use fractrack_results::manifest::MANIFEST_FILE;

mod common;

const BASE: &str = "[trajectory]\nkind = \"circle\"\n[controller]\nkind = \"pid\"\n\
                    [simulation]\nduration = 0.05\n";

const STUDY: &str = "[study]\nname = \"m\"\nseed = 1\nreplicates = 2\ntimeseries = \"all\"\n\
                     base = \"base.toml\"\n[grid]\ncontroller = [\"pid\"]\n";

fn fractrack(args: &[&str], dir: &Path) -> std::process::Output {
    bin().args(args).current_dir(dir).output().unwrap()
}

#[test]
fn merged_run_directories_go_through_the_manifest() {
    let t = tempfile::tempdir().unwrap();
    let d = t.path();
    write(d, "base.toml", BASE);
    write(d, "study.toml", STUDY);
    for k in 0..2 {
        let shard = format!("{k}/2");
        let out = format!("s{k}");
        let o = fractrack(
            &[
                "study",
                "study.toml",
                "--shard",
                &shard,
                "--out",
                &out,
                "--no-report",
            ],
            d,
        );
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let run0 = d.join("merged").join("runs").join("0");
    std::fs::create_dir_all(&run0).unwrap();
    write(&run0, "timeseries.csv", "the user's own");
    let merge = |extra: &[&str]| {
        let mut args = vec![
            "study",
            "merge",
            "s0",
            "s1",
            "--out",
            "merged",
            "--no-report",
        ];
        args.extend_from_slice(extra);
        fractrack(&args, d)
    };
    let o = merge(&[]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("timeseries.csv") && e.contains("fractrack did not write it"),
        "{e}"
    );
    assert_eq!(
        std::fs::read_to_string(run0.join("timeseries.csv")).unwrap(),
        "the user's own"
    );

    let o = merge(&["--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    for k in ["0", "1"] {
        let run = d.join("merged").join("runs").join(k);
        let from = d
            .join(if k == "0" { "s0" } else { "s1" })
            .join("runs")
            .join(k);
        for f in ["metrics.json", "scenario.toml", "timeseries.csv"] {
            assert_eq!(
                std::fs::read(run.join(f)).unwrap(),
                std::fs::read(from.join(f)).unwrap(),
                "run {k} {f}"
            );
        }
        let manifest = std::fs::read_to_string(run.join(MANIFEST_FILE)).unwrap();
        assert!(manifest.contains("file timeseries.csv\n"), "{manifest}");
        // no temporary left behind
        assert!(
            !names(&run).iter().any(|n| n.ends_with(".tmp")),
            "{:?}",
            names(&run)
        );
    }
    // the copies are fractrack's now: merging again needs no --force
    let o = merge(&[]);
    assert!(o.status.success(), "{}", stderr(&o));
}
