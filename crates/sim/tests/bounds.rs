//! Bounded resources: a scenario that would take more work or memory than the documented budget
//! is refused before any work, naming the key and the estimated cost; what can be clamped is.

use fractrack_sim::scenario::Scenario;

fn build(text: &str) -> Result<fractrack_sim::scenario::BuiltScenario, String> {
    Scenario::from_toml_str(text, "<test>")
        .map_err(|e| e.to_string())?
        .build()
        .map_err(|e| e.to_string())
}

const CLOSED: &str = "[trajectory]\nkind = \"circle\"\n\n[controller]\nkind = \"fopid\"\n";

#[test]
fn gl_memory_beyond_the_run_is_clamped_to_the_run_length() {
    // 5e7 samples on a 0.5 s run once allocated 4.7 GB; clamped, it is the run's 501 samples
    let text = format!(
        "{CLOSED}method = \"gl-short\"\ngl_memory = 50000000\n\n[simulation]\nduration = 0.5\n"
    );
    let built = build(&text).unwrap();
    let summary = built.run(&mut []).unwrap();
    assert_eq!(summary.steps, 500);
}

#[test]
fn gl_memory_zero_names_the_key_as_written() {
    let text = format!("{CLOSED}method = \"gl-short\"\ngl_memory = 0\n");
    let e = build(&text).unwrap_err();
    assert!(e.contains("gl_memory = 0"), "{e}");
}

#[test]
fn substeps_beyond_the_work_budget_are_refused_naming_the_key_and_cost() {
    let text = "[controller]\nkind = \"open-loop\"\ntorques = [0.1, 0.08]\n\n[simulation]\n\
                duration = 0.01\n\n[simulation.integrator]\nkind = \"rk4\"\nsubsteps = 100000000\n";
    let e = build(text).unwrap_err();
    assert!(
        e.contains("simulation.integrator.substeps = 100000000"),
        "{e}"
    );
    assert!(e.contains("1.000e9 RK4 steps"), "{e}");
    assert!(e.contains("simulation.allow_expensive"), "{e}");
    // the explicit key lifts the budget (built, not run)
    let lifted = text.replace(
        "duration = 0.01\n",
        "duration = 0.01\nallow_expensive = true\n",
    );
    build(&lifted).unwrap();
}

#[test]
fn full_gl_memory_beyond_the_work_budget_is_refused_before_any_work() {
    // 40 000 s at 1 ms: 4e7 steps × 4e7 samples (it once aborted on allocation)
    let text = format!("{CLOSED}method = \"gl\"\n\n[simulation]\nduration = 40000.0\n");
    let e = build(&text).unwrap_err();
    assert!(e.contains("controller.method = \"gl\""), "{e}");
    assert!(e.contains("Grünwald–Letnikov terms"), "{e}");
    // a short full-memory run is within the budget
    let short = format!("{CLOSED}method = \"gl\"\n\n[simulation]\nduration = 0.2\n");
    build(&short).unwrap();
}

#[test]
fn toml_errors_escape_control_characters_and_cut_long_lines() {
    let text = format!(
        "[robot]\n\u{1b}]0;pwned\u{7}\u{0} = 1\nmass = {}x\n",
        "1".repeat(40_000)
    );
    let e = build(&text).unwrap_err();
    assert!(!e.chars().any(|c| c.is_control() && c != '\n'), "{e:?}");
    let long = format!("[robot]\nmass = 1{}zz\n", " ".repeat(40_000));
    let e = build(&long).unwrap_err();
    assert!(e.len() < 2_000, "{} bytes", e.len());
    assert!(e.contains("line 2"), "{e}");
    assert!(e.contains("line 2, column 40009"), "{e}");
    assert!(e.contains("zz"), "the cut keeps the error's column: {e}");
}

#[test]
fn an_unrepresentable_filter_names_its_key() {
    let text = format!("{CLOSED}n = 1e308\n");
    let e = build(&text).unwrap_err();
    assert!(e.contains("controller.n = 1e308,"), "{e}");
    assert!(e.contains("cannot represent"), "{e}");
}
