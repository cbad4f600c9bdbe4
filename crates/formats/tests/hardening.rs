//! Inputs that look legal but are wrong are errors naming the line (and the value).

use fractrack_formats::{Format, parse_named};

const FIS: &str = include_str!("../../../fis/fuzzy-fopidf.fis");

const FCL: &str = "FUNCTION_BLOCK t
VAR_INPUT
  e : REAL;
END_VAR
VAR_OUTPUT
  u : REAL;
END_VAR
FUZZIFY e
  TERM lo := (0, 1) (1, 0);
  TERM hi := (0, 0) (1, 1);
END_FUZZIFY
DEFUZZIFY u
  TERM lo := (0, 1) (1, 0);
  TERM hi := (0, 0) (1, 1);
  METHOD : COG;
  DEFAULT := 0;
END_DEFUZZIFY
RULEBLOCK r
  AND : MIN;
  ACT : MIN;
  RULE 1 : IF e IS lo THEN u IS lo;
  RULE 2 : IF e IS hi THEN u IS hi;
END_RULEBLOCK
END_FUNCTION_BLOCK
";

fn err(text: &str, format: Format) -> String {
    match parse_named(text, format, "t") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn the_fixtures_read() {
    parse_named(FIS, Format::Fis, "t").unwrap();
    parse_named(FCL, Format::Fcl, "t").unwrap();
}

#[test]
fn fcl_cut_before_its_ruleblock_is_an_error() {
    let cut = &FCL[..FCL.find("RULEBLOCK").unwrap()];
    let e = err(cut, Format::Fcl);
    assert!(e.contains("END_FUNCTION_BLOCK"), "{e}");
    assert!(e.starts_with("t:1:"), "{e}");
}

#[test]
fn rule_weights_above_one_are_errors() {
    let fis = FIS.replacen("1 1, 1 1 5 (1) : 1", "1 1, 1 1 5 (2) : 1", 1);
    let e = err(&fis, Format::Fis);
    assert!(e.starts_with("t:65:12:") && e.contains("`2`"), "{e}");
    assert!(e.contains("[0, 1]"), "{e}");
    let fcl = FCL.replace("THEN u IS hi;", "THEN u IS hi WITH 2.0;");
    let e = err(&fcl, Format::Fcl);
    assert!(e.starts_with("t:22:") && e.contains("weight 2"), "{e}");
}

#[test]
fn membership_points_outside_the_unit_interval_are_errors() {
    let fcl = FCL.replacen("TERM lo := (0, 1) (1, 0);", "TERM lo := (0, -1) (1, 0);", 1);
    let e = err(&fcl, Format::Fcl);
    assert!(e.starts_with("t:9:") && e.contains("`-1`"), "{e}");
}

#[test]
fn an_unclosed_quote_is_an_error_not_part_of_a_name() {
    let fis = FIS.replacen("Name='e_v'", "Name='ev", 1);
    let e = err(&fis, Format::Fis);
    assert!(e.starts_with("t:15:6:") && e.contains("closing"), "{e}");
    let fis = FIS.replacen("MF2='N':'trimf'", "MF2='N:'trimf'", 1);
    err(&fis, Format::Fis);
}

#[test]
fn a_fis_name_that_the_writer_must_change_is_written_as_it_reads_back() {
    // fuzz/fis_round_trip's input: a rule block whose name began with a quote was written with
    // a leading space that the reader trims, so writing what was read changed the text again
    let text = std::str::from_utf8(include_bytes!("data/fuzz-fis-round-trip-block-name.fis"))
        .unwrap()
        .to_owned();
    let engine = parse_named(&text, Format::Fis, "t.fis").unwrap();
    let once = fractrack_formats::write(&engine, Format::Fis).unwrap();
    let again = parse_named(&once, Format::Fis, "t.fis").unwrap();
    assert_eq!(fractrack_formats::write(&again, Format::Fis).unwrap(), once);
    assert!(once.contains("# RuleBlock \u{0}mamdani\n"), "{once}");
}
