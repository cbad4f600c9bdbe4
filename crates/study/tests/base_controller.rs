//! A base scenario without `[controller]`: the controller axis supplies it; without the axis
//! the error says what is missing and what would supply it.

use fractrack_study::plan::Plan;
use fractrack_study::study_file::StudyFile;

fn plan_in(dir: &std::path::Path, base: &str, study: &str) -> Result<Plan, String> {
    std::fs::write(dir.join("base.toml"), base).unwrap();
    let path = dir.join("study.toml");
    StudyFile::parse(study, &path)
        .and_then(Plan::new)
        .map_err(|e| e.to_string())
}

const BASE: &str = "# a base scenario without a controller\n[trajectory]\nkind = \"circle\"\n\
                    [simulation]\nduration = 1.0\n";

#[test]
fn the_controller_axis_supplies_the_base_controller() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("tuned.toml"),
        "[controller]\nkind = \"pid\"\nkp = 1.5\n",
    )
    .unwrap();
    let p = plan_in(
        dir.path(),
        BASE,
        "[study]\nbase = \"base.toml\"\n[grid]\ncontroller = [\"fopid\", \"tuned.toml\"]\n",
    )
    .unwrap();
    assert_eq!(p.cells().len(), 2);
    let kinds: Vec<_> = p
        .cells()
        .iter()
        .map(|c| {
            c.scenario["controller"]["kind"]
                .as_str()
                .unwrap()
                .to_owned()
        })
        .collect();
    assert_eq!(kinds, ["fopid", "pid"]);
    assert_eq!(
        p.cells()[1].scenario["controller"]["kp"].as_float(),
        Some(1.5)
    );
    // the base's other keys are kept
    assert_eq!(
        p.cells()[0].scenario["simulation"]["duration"].as_float(),
        Some(1.0)
    );
    p.run(0).unwrap().parse().unwrap().build().unwrap();
}

#[test]
fn without_the_axis_a_missing_controller_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let e = plan_in(
        dir.path(),
        BASE,
        "[study]\nbase = \"base.toml\"\n[grid]\n\"robot.mass\" = [15.0, 17.0]\n",
    )
    .unwrap_err();
    assert!(
        e.contains("missing key `controller`")
            && e.contains("no [controller] table")
            && e.contains("[grid] controller axis"),
        "{e}"
    );
    assert!(!e.contains("line 1, column 1"), "{e}");
    // another mistake of such a base keeps its line
    let e = plan_in(
        dir.path(),
        &format!("{BASE}\n[robot]\ncontact = \"linear\"\nmas = 3\n"),
        "[study]\nbase = \"base.toml\"\n[grid]\ncontroller = [\"pid\"]\n",
    )
    .unwrap_err();
    assert!(e.contains("line 9") && e.contains("mas"), "{e}");
}
