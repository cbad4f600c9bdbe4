//! Every number an error echoes is written by one rule (`fractrack_sim::number`): the shortest
//! text that reads back to the same `f64`, plain between 1e-4 and 1e15, with an exponent
//! outside, `nan`/`inf` as TOML spells them — never 309 digits for `1e308`.

use fractrack_sim::scenario::Scenario;

fn build_error(toml: &str) -> String {
    let s = Scenario::from_toml_str(toml, "t.toml").expect("parses");
    match s.build() {
        Ok(_) => panic!("builds: {toml}"),
        Err(e) => e.to_string(),
    }
}

const LINE: &str = "[trajectory]\nkind = \"line\"\n[simulation]\nduration = 0.5\n";

#[test]
fn a_huge_filter_coefficient_is_named_and_short() {
    let e = build_error(&format!(
        "{LINE}[controller]\nkind = \"fuzzy-fopidf\"\nn = 1e308\n"
    ));
    assert!(e.contains("controller.n = 1e308"), "{e}");
    assert!(!e.contains("000000"), "{e}");
}

#[test]
fn rejected_values_are_echoed_as_written() {
    for (value, text) in [
        ("-1e308", "-1e308"),
        ("-5e-324", "-5e-324"),
        ("-0.0", "-0"),
        ("nan", "nan"),
        ("inf", "inf"),
        ("-0.1", "-0.1"),
        ("-123456.0", "-123456"),
    ] {
        let e = build_error(&format!(
            "{LINE}[controller]\nkind = \"pid\"\n[robot]\nmass = {value}\n"
        ));
        assert!(
            e.contains(&format!("robot.mass = {text}: ")),
            "{value}: {e}"
        );
    }
}

#[test]
fn control_and_fractional_errors_use_the_same_rule() {
    let e = build_error(&format!(
        "{LINE}[controller]\nkind = \"pid\"\nkp = -1e300\n"
    ));
    assert!(e.contains("-1e300"), "{e}");
    assert!(!e.contains("000000"), "{e}");
    let e = build_error(&format!(
        "{LINE}[controller]\nkind = \"fopid\"\nlambda = 5e-324\nmu = 2.0\n"
    ));
    assert!(e.contains("2"), "{e}");
    assert!(!e.contains("000000"), "{e}");
}
