//! Readers never panic, and their errors say where and what.

use std::path::Path;

use fractrack_formats::{Format, FormatError, parse, parse_named, read_path, write};
use proptest::prelude::*;

fn shipped_texts() -> Vec<(Format, String)> {
    let fll = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fis/fuzzy-fopidf.fll");
    let engine = read_path(&fll).unwrap();
    Format::ALL
        .into_iter()
        .map(|f| (f, write(&engine, f).unwrap()))
        .collect()
}

/// Characters that matter to the three grammars, plus some that do not.
fn garble_char() -> impl Strategy<Value = char> {
    prop::sample::select(
        " \n\t:=[](),;.-+*/#%'\"|01259eEinfaNIFTHENisandorwith_xyzé∞"
            .chars()
            .collect::<Vec<_>>(),
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(text in prop::collection::vec(garble_char(), 0..400)) {
        let text: String = text.into_iter().collect();
        for f in Format::ALL {
            let _ = parse(&text, f);
        }
    }

    #[test]
    fn garbled_files_never_panic(
        which in 0usize..3,
        cuts in prop::collection::vec((0.0f64..1.0, 0usize..40, prop::collection::vec(garble_char(), 0..6)), 1..6),
    ) {
        let texts = shipped_texts();
        let (format, original) = &texts[which];
        let mut chars: Vec<char> = original.chars().collect();
        for (at, len, insert) in cuts {
            let start = ((chars.len() as f64) * at) as usize;
            let end = (start + len).min(chars.len());
            chars.splice(start..end, insert);
        }
        let text: String = chars.into_iter().collect();
        for f in Format::ALL {
            let _ = parse(&text, f);
        }
        // a successful read must write and read back
        if let Ok(e) = parse(&text, *format) {
            for f in Format::ALL {
                if let Ok(t) = write(&e, f) {
                    prop_assert!(parse(&t, f).is_ok(), "{f} text did not read back:\n{t}");
                }
            }
        }
    }
}

fn syntax_at(err: FormatError) -> (usize, usize, String) {
    match err {
        FormatError::Syntax {
            line,
            column,
            expected,
            ..
        } => (line, column, expected),
        other => panic!("expected a syntax error, got {other}"),
    }
}

#[test]
fn fll_errors_locate_the_problem() {
    let text = "Engine: e\nInputVariable: x\n  range: 0 one\n";
    let err = parse_named(text, Format::Fll, "sys.fll").unwrap_err();
    let msg = err.to_string();
    assert!(msg.starts_with("sys.fll:3:12:"), "{msg}");
    let (line, column, expected) = syntax_at(err);
    assert_eq!((line, column), (3, 12));
    assert_eq!(expected, "a number");

    let text = "Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Triangel 0 1 2\n";
    let (line, column, expected) = syntax_at(parse(text, Format::Fll).unwrap_err());
    assert_eq!((line, column), (4, 11));
    assert_eq!(expected, "a term class");

    let text = "Engine: e\n  conjunction: Minimum\n";
    let (line, _, expected) = syntax_at(parse(text, Format::Fll).unwrap_err());
    assert_eq!(line, 2);
    assert!(expected.contains("Engine section"), "{expected}");

    // a rule naming an unknown term: the engine's error, with the rule's line
    let text = "Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Triangle 0 0.5 1\n\
                OutputVariable: y\n  range: 0 1\n  term: b Triangle 0 0.5 1\n\
                RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n\
                  rule: if x is c then y is b\n";
    match parse(text, Format::Fll).unwrap_err() {
        FormatError::Engine { line, .. } => assert_eq!(line, 11),
        other => panic!("{other}"),
    }
}

#[test]
fn fis_errors_locate_the_problem() {
    let text = "[System]\nName='s'\nType='mamdani'\n\n[Input1]\nName='x'\nRange=[0 1]\n\
                NumMFs=1\nMF1='a':'trimff',[0 0.5 1]\n";
    let (line, column, expected) = syntax_at(parse(text, Format::Fis).unwrap_err());
    assert_eq!((line, column), (9, 9));
    assert!(expected.contains("trimf"), "{expected}");

    let text = "[System]\nName='s'\n\n[Input1]\nName='x'\nRange=[0 1]\nMF1='a':'trimf',[0 0.5 1]\n\
                \n[Output1]\nName='y'\nRange=[0 1]\nMF1='b':'trimf',[0 0.5 1]\n\n[Rules]\n1, 1 (1) : 3\n";
    let (line, column, expected) = syntax_at(parse(text, Format::Fis).unwrap_err());
    assert_eq!((line, column), (15, 12));
    assert!(expected.contains("connective"), "{expected}");

    // a rule code beyond the variable's terms
    let text = text.replace("1, 1 (1) : 3", "2, 1 (1) : 1");
    match parse(&text, Format::Fis).unwrap_err() {
        FormatError::Invalid { line, message, .. } => {
            assert_eq!(line, 15);
            assert!(message.contains("only 1 terms"), "{message}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn fcl_errors_locate_the_problem() {
    let text = "FUNCTION_BLOCK f\nVAR_INPUT\n  x : REAL;\nEND_VAR\nFUZZIFY x\n  \
                TERM a := (0, 1) (0.5 1);\nEND_FUZZIFY\nEND_FUNCTION_BLOCK\n";
    let (line, _, expected) = syntax_at(parse(text, Format::Fcl).unwrap_err());
    assert_eq!(line, 6);
    assert!(expected.contains("comma"), "{expected}");

    let text =
        "FUNCTION_BLOCK f\nVAR_INPUT\n  x : REAL;\nEND_VAR\nFUZZIFY x\n  RANGE := (0 .. 1);\n";
    match parse(text, Format::Fcl).unwrap_err() {
        FormatError::Invalid { line, message, .. } => {
            assert_eq!(line, 5);
            assert!(message.contains("END_FUZZIFY"), "{message}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn fcl_reads_the_standards_notation() {
    // IEC 61131-7 style: point lists, capital keywords, ACCU in the rule block, no RANGE
    let text = "FUNCTION_BLOCK dimmer\n\
        VAR_INPUT ambient : REAL; END_VAR\n\
        VAR_OUTPUT power : REAL; END_VAR\n\
        FUZZIFY ambient\n\
          TERM dark := (0, 1) (0.25, 1) (0.5, 0);\n\
          TERM bright := (0.5, 0) (0.75, 1) (1, 1);\n\
        END_FUZZIFY\n\
        DEFUZZIFY power\n\
          TERM low := (0, 0) (0.25, 1) (0.5, 0);\n\
          TERM high := (0.5, 0) (0.75, 1) (1, 0);\n\
          METHOD : COG;\n\
          DEFAULT := 0;\n\
        END_DEFUZZIFY\n\
        RULEBLOCK rules\n\
          AND : MIN; ACT : MIN; ACCU : MAX;\n\
          (* two rules *)\n\
          RULE 1 : IF ambient IS dark THEN power IS high;\n\
          RULE 2 : IF ambient IS NOT dark AND ambient IS bright THEN power IS low WITH 0.5;\n\
        END_RULEBLOCK\n\
        END_FUNCTION_BLOCK\n";
    let e = parse(text, Format::Fcl).unwrap();
    assert_eq!((e.inputs[0].min, e.inputs[0].max), (0.0, 1.0));
    assert_eq!(
        e.outputs[0].aggregation,
        Some(fractrack_fuzzy::SNorm::Maximum)
    );
    assert_eq!(e.outputs[0].default_value, 0.0);
    assert_eq!(e.rule_blocks[0].rules.len(), 2);
    assert_eq!(e.rule_blocks[0].rules[1].weight, 0.5);
    assert_eq!(
        e.rule_text(0, 1).unwrap(),
        "if ambient is not dark and ambient is bright then power is low with 0.5"
    );
    let fcl = write(&e, Format::Fcl).unwrap();
    assert!(
        fcl.contains("TERM dark := (0, 1) (0.25, 1) (0.5, 0);"),
        "{fcl}"
    );
    assert_eq!(
        write(&parse(&fcl, Format::Fcl).unwrap(), Format::Fcl).unwrap(),
        fcl
    );
}

#[test]
fn fis_reads_matlab_conventions() {
    // hedge fractions, NOT, don't care, OR connective, padded parameters, pi expressions
    let text = "[System]\nName='m'\nType='mamdani'\nAndMethod='prod'\nOrMethod='probor'\n\
        ImpMethod='prod'\nAggMethod='sum'\nDefuzzMethod='bisector'\n\n\
        [Input1]\nName='a'\nRange=[-pi pi]\nNumMFs=2\nMF1='lo':'gaussmf',[1 -1 0 0]\nMF2='hi':'gbellmf',[1 2 1]\n\n\
        [Input2]\nName='b'\nRange=[0 1]\nNumMFs=1\nMF1='mid':'trimf',[0 0.5 1]\n\n\
        [Output1]\nName='y'\nRange=[0 1]\nNumMFs=2\nMF1='s':'smf',[0.2 0.8]\nMF2='z':'zmf',[0.2 0.8]\n\n\
        [Rules]\n-1.2 0, 1 (0.5) : 1\n2 1.05, -2 (1) : 2\n";
    let e = parse(text, Format::Fis).unwrap();
    assert_eq!(e.inputs[0].min, -std::f64::consts::PI);
    assert_eq!(
        e.inputs[0].terms[0].kind,
        fractrack_fuzzy::TermKind::Gaussian {
            mean: -1.0,
            sd: 1.0
        }
    );
    assert_eq!(
        e.inputs[0].terms[1].kind,
        fractrack_fuzzy::TermKind::Bell {
            center: 1.0,
            width: 1.0,
            slope: 2.0
        }
    );
    assert_eq!(
        e.rule_text(0, 0).unwrap(),
        "if a is not very lo then y is s with 0.5"
    );
    assert_eq!(
        e.rule_text(0, 1).unwrap(),
        "if a is hi or b is somewhat mid then y is not z"
    );
    assert_eq!(
        e.outputs[0].aggregation,
        Some(fractrack_fuzzy::SNorm::UnboundedSum)
    );
    let fis = write(&e, Format::Fis).unwrap();
    assert!(fis.contains("-1.2 0, 1 (0.5) : 1"), "{fis}");
    assert!(fis.contains("2 1.05, -2 (1) : 2"), "{fis}");
    assert!(fis.contains("MF2='hi':'gbellmf',[1 2 1]"), "{fis}");
}

#[test]
fn unknown_extension_is_an_error() {
    let err = read_path(Path::new("system.txt")).unwrap_err();
    assert!(matches!(err, FormatError::UnknownExtension { .. }), "{err}");
    let err = read_path(Path::new("/nonexistent/system.fll")).unwrap_err();
    assert!(err.to_string().contains("/nonexistent/system.fll"), "{err}");
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    let deep = format!("{}x is a{}", "(".repeat(100_000), ")".repeat(100_000));
    let fll = format!(
        "Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Triangle 0 0.5 1\n\
         OutputVariable: y\n  range: 0 1\n  term: b Triangle 0 0.5 1\n\
         RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n  rule: if {deep} then y is b\n"
    );
    let (line, _, expected) = syntax_at(parse(&fll, Format::Fll).unwrap_err());
    assert_eq!(line, 11);
    assert!(expected.contains("nested"), "{expected}");
    let formula = format!("{}x{}", "(".repeat(100_000), ")".repeat(100_000));
    let fll = format!("Engine: e\nInputVariable: x\n  range: 0 1\n  term: a Function {formula}\n");
    assert!(parse(&fll, Format::Fll).is_err());
    let fcl = format!(
        "FUNCTION_BLOCK f\nVAR_INPUT x : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
         FUZZIFY x\n TERM a := Triangle 0 0.5 1;\nEND_FUZZIFY\n\
         DEFUZZIFY y\n TERM b := Triangle 0 0.5 1;\nEND_DEFUZZIFY\n\
         RULEBLOCK r\n AND : MIN;\n ACT : MIN;\n RULE 1 : IF {deep} THEN y IS b;\nEND_RULEBLOCK\n"
    );
    assert!(parse(&fcl, Format::Fcl).is_err());
    let fis = format!(
        "[System]\nName='s'\n[Input1]\nName='x'\nRange=[{formula} 1]\nMF1='a':'trimf',[0 0.5 1]\n"
    );
    assert!(parse(&fis, Format::Fis).is_err());
}

#[test]
fn long_sign_and_power_chains_in_formulas_are_errors_not_stack_overflows() {
    for formula in [
        format!("{}e_v", "-".repeat(40_300)),
        format!("e_v{}", "^e_v".repeat(40_000)),
    ] {
        let fll =
            format!("Engine: e\nInputVariable: e_v\n  range: 0 1\n  term: Z Function {formula}\n");
        let err = parse_named(&fll, Format::Fll, "f.fll").unwrap_err();
        let msg = err.to_string();
        assert!(msg.starts_with("f.fll:4: "), "{msg:.300}");
        assert!(msg.contains("nested deeper than"), "{msg:.300}");
        assert!(
            msg.len() < 600,
            "the message quotes the whole formula: {msg:.300}"
        );
        let fis = format!(
            "[System]\nName='s'\n[Input1]\nName='e_v'\nRange=[0 1]\nMF1='Z':'function',[{formula}]\n"
        );
        assert!(parse(&fis, Format::Fis).is_err());
        let fcl = format!(
            "FUNCTION_BLOCK f\nVAR_INPUT e_v : REAL; END_VAR\nFUZZIFY e_v\n TERM Z := Function {formula};\nEND_FUZZIFY\n"
        );
        assert!(parse(&fcl, Format::Fcl).is_err());
    }
}

/// The shipped FLL with one more rule: `if e_v is NG and … (n propositions) then k_p is NG`.
fn fll_with_chain(n: usize) -> String {
    let fll = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fis/fuzzy-fopidf.fll");
    let mut text = std::fs::read_to_string(fll).unwrap();
    let chain = vec!["e_v is NG"; n].join(" and ");
    text.push_str(&format!("  rule: if {chain} then k_p is NG\n"));
    text
}

#[test]
fn long_and_chains_are_an_error_naming_the_line() {
    let text = fll_with_chain(100_000);
    let line = text.lines().count();
    let err = parse_named(&text, Format::Fll, "chain.fll").unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.starts_with(&format!("chain.fll:{line}: ")),
        "{msg:.300}"
    );
    assert!(msg.contains("deeper than 1000 operators"), "{msg:.300}");
    assert!(msg.len() < 800, "{msg:.300}");
}

#[test]
fn the_deepest_accepted_chain_writes_and_reads_back_in_every_format() {
    let e = parse(
        &fll_with_chain(fractrack_fuzzy::MAX_ANTECEDENT_DEPTH + 1),
        Format::Fll,
    )
    .unwrap();
    for f in Format::ALL {
        match write(&e, f) {
            Ok(t) => {
                let back = parse(&t, f).unwrap();
                assert_eq!(back.rule_blocks[0].rules.len(), 26, "{f}");
            }
            // FIS names each input at most once a rule
            Err(err) => assert_eq!(f, Format::Fis, "{err}"),
        }
    }
    // FIS: a rule line with more inputs than a rule may combine
    let n = fractrack_fuzzy::MAX_ANTECEDENT_DEPTH + 2;
    let mut fis = format!("[System]\nName='s'\nNumInputs={n}\nNumOutputs=1\nNumRules=1\n");
    for k in 1..=n {
        fis.push_str(&format!(
            "[Input{k}]\nName='x{k}'\nRange=[0 1]\nNumMFs=1\nMF1='a':'trimf',[0 0.5 1]\n"
        ));
    }
    fis.push_str(
        "[Output1]\nName='y'\nRange=[0 1]\nNumMFs=1\nMF1='b':'trimf',[0 0.5 1]\n[Rules]\n",
    );
    fis.push_str(&format!("{}, 1 (1) : 1\n", vec!["1"; n].join(" ")));
    let err = parse(&fis, Format::Fis).unwrap_err();
    assert!(
        err.to_string().contains("at most 1001 propositions"),
        "{err}"
    );
}

#[test]
fn resolutions_beyond_the_maximum_are_syntax_errors() {
    let fll = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fis/fuzzy-fopidf.fll");
    let text = std::fs::read_to_string(fll).unwrap().replacen(
        "Centroid 1000",
        "Centroid 1000000000000",
        1,
    );
    let line = text
        .lines()
        .position(|l| l.contains("Centroid 1000000000000"))
        .unwrap()
        + 1;
    let (l, _, expected) = syntax_at(parse(&text, Format::Fll).unwrap_err());
    assert_eq!(l, line);
    assert!(expected.contains("from 1 to 10000000"), "{expected}");
    let fcl = "FUNCTION_BLOCK f\nVAR_OUTPUT y : REAL; END_VAR\nDEFUZZIFY y\n  METHOD : COA 18446744073709551615;\nEND_DEFUZZIFY\n";
    let (l, _, expected) = syntax_at(parse(fcl, Format::Fcl).unwrap_err());
    assert_eq!(l, 4);
    assert!(expected.contains("from 1 to 10000000"), "{expected}");
}

#[test]
fn engine_errors_print_once_without_line_0_and_name_the_rule_block() {
    use std::error::Error;
    let fll = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fis/fuzzy-fopidf.fll");
    let text = std::fs::read_to_string(fll).unwrap();
    let nan = text.replace("term: Z Triangle -0.5 0 0.5", "term: Z Triangle -0.5 0 nan");
    let err = parse_named(&nan, Format::Fll, "tri_nan.fll").unwrap_err();
    assert!(err.source().is_none(), "the engine error would print twice");
    assert_eq!(
        err.to_string(),
        "tri_nan.fll: FLL: variable `e_v`, term `Z`: invalid parameter `c` = nan: must not be NaN"
    );
    let bad = text.replacen("rule: if e_v is NG and", "rule: if e_v is NG andd", 1);
    let err = parse_named(&bad, Format::Fll, "bad.fll").unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("rule block `table_1`"), "{msg}");
    let fcl = write(&parse(&text, Format::Fll).unwrap(), Format::Fcl)
        .unwrap()
        .replacen("IF e_v IS NG AND", "IF e_v IS NG ANDD", 1)
        .replacen("if e_v is NG and", "if e_v is NG andd", 1);
    let msg = parse(&fcl, Format::Fcl).unwrap_err().to_string();
    assert!(msg.contains("rule block `table_1`"), "{msg}");
    let err = read_path(Path::new("/nonexistent/system.fll")).unwrap_err();
    assert!(err.source().is_none());
    assert_eq!(err.to_string().matches("No such file").count(), 1, "{err}");
}

#[test]
fn a_leading_byte_order_mark_is_skipped() {
    for (f, t) in shipped_texts() {
        let with_bom = format!("\u{feff}{t}");
        // compared as FLL text: the NaN defaults make an `Engine` unequal to itself
        let a = write(&parse(&with_bom, f).unwrap(), Format::Fll).unwrap();
        let b = write(&parse(&t, f).unwrap(), Format::Fll).unwrap();
        assert_eq!(a, b, "{f}");
    }
    // errors on the first line keep their column
    let err = parse("\u{feff}Engine e\n", Format::Fll).unwrap_err();
    let (line, column, _) = syntax_at(err);
    assert_eq!((line, column), (1, 1));
}

#[test]
fn duplicates_are_reported_as_duplicates() {
    let fll = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fis/fuzzy-fopidf.fll");
    let text = std::fs::read_to_string(fll).unwrap();
    // two inputs called e_v (the second was e_omega): not "unknown variable `e_omega`"
    let two = text.replace("InputVariable: e_omega", "InputVariable: e_v");
    let msg = parse_named(&two, Format::Fll, "two.fll")
        .unwrap_err()
        .to_string();
    assert_eq!(msg, "two.fll: FLL: duplicate variable name `e_v`");
    // an output named like an input
    let clash = text.replace("OutputVariable: k_d", "OutputVariable: e_v");
    let msg = parse(&clash, Format::Fll).unwrap_err().to_string();
    assert!(msg.contains("duplicate variable name `e_v`"), "{msg}");
    let fcl = write(&parse(&text, Format::Fll).unwrap(), Format::Fcl)
        .unwrap()
        .replace("e_omega", "e_v");
    let msg = parse(&fcl, Format::Fcl).unwrap_err().to_string();
    assert!(msg.contains("duplicate variable name `e_v`"), "{msg}");
    // a duplicated term (N became a second NG): not "no term `N`"
    let dup = text.replacen(
        "term: N Triangle -1 -0.5 0",
        "term: NG Triangle -1 -0.5 0",
        1,
    );
    let err = parse(&dup, Format::Fll).unwrap_err();
    let FormatError::Engine { error, line, .. } = &err else {
        panic!("{err}")
    };
    assert!(*line > 0, "{err}");
    match error {
        fractrack_fuzzy::FuzzyError::DuplicateTerm {
            variable,
            duplicate,
            term,
            ..
        } => assert_eq!(
            (variable.as_str(), duplicate.as_str(), term.as_str()),
            ("e_v", "NG", "N")
        ),
        other => panic!("{other}"),
    }
    assert!(
        err.to_string().contains("duplicate terms named `NG`"),
        "{err}"
    );
}

fn shipped_fis() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fis/fuzzy-fopidf.fis"),
    )
    .unwrap()
}

#[test]
fn every_line_truncation_of_a_fis_file_is_an_error() {
    let text = shipped_fis();
    let lines: Vec<&str> = text.lines().collect();
    assert!(parse(&text, Format::Fis).is_ok());
    for k in 0..lines.len() {
        let cut = lines[..k].join("\n");
        if cut.trim() == text.trim() {
            continue;
        }
        assert!(
            parse(&cut, Format::Fis).is_err(),
            "the first {k} lines read as a system:\n{cut}"
        );
    }
}

#[test]
fn fis_counts_numbering_and_type_are_checked() {
    let text = shipped_fis();
    let line_of =
        |t: &str, needle: &str| t.lines().position(|l| l.starts_with(needle)).unwrap() + 1;
    let cases = [
        ("NumInputs=2", "NumInputs=-1", "NumInputs", "`-1`"),
        (
            "NumInputs=2",
            "NumInputs=3",
            "NumInputs=3",
            "only 2 [InputK] sections",
        ),
        (
            "NumOutputs=3",
            "NumOutputs=4",
            "NumOutputs=4",
            "only 3 [OutputK] sections",
        ),
        (
            "NumRules=25",
            "NumRules=26",
            "NumRules=26",
            "only 25 rule lines",
        ),
        ("[Input2]", "[Input99]", "[Input99]", "[Input2]"),
        ("[Output1]", "[Output0]", "[Output0]", "[Output1]"),
        ("Type='mamdani'", "Type='zz'", "Type='zz'", "'zz'"),
        (
            "MF3='Z':'trimf',[-0.5 0 0.5]",
            "MFx='Z':'trimf',[-0.5 0 0.5]",
            "MFx='Z'",
            "MFk",
        ),
    ];
    for (from, to, at, want) in cases {
        let bad = text.replacen(from, to, 1);
        assert_ne!(bad, text, "{from}");
        let line = line_of(&bad, at);
        let err = parse_named(&bad, Format::Fis, "s.fis").unwrap_err();
        let msg = err.to_string();
        assert!(msg.starts_with(&format!("s.fis:{line}:")), "{to}: {msg}");
        assert!(msg.contains(want), "{to}: {msg}");
    }
    // NumMFs against the MFk lines
    let bad = text.replacen("MF5='PG':'trapmf',[0.5 1 Inf Inf]\n", "", 1);
    let msg = parse(&bad, Format::Fis).unwrap_err().to_string();
    assert!(
        msg.contains("variable `e_v`: NumMFs=5, but the section has only 4 MFk lines"),
        "{msg}"
    );
    // the file cut in half
    let half: String = text.chars().take(text.len() / 2).collect();
    assert!(parse(&half, Format::Fis).is_err());
    // a system without rules that says so is fine
    let start = text.find("[Rules]").unwrap();
    let no_rules = text[..start].replacen("NumRules=25", "NumRules=0", 1);
    assert!(parse(&no_rules, Format::Fis).is_ok());
    // more than declared, or MFk out of order, is read as fuzzylite reads it (real files of
    // the fuzzylite corpus do both: AllTerms.fis, slcp1.fis)
    for (from, to) in [
        ("NumRules=25", "NumRules=24"),
        ("NumMFs=5", "NumMFs=4"),
        (
            "MF3='Z':'trimf',[-0.5 0 0.5]",
            "MF2='Z':'trimf',[-0.5 0 0.5]",
        ),
    ] {
        let lenient = text.replacen(from, to, 1);
        // (compared as FLL text: the engines hold NaN defaults, which are not == themselves)
        let as_fll = |t: &str| write(&parse(t, Format::Fis).unwrap(), Format::Fll).unwrap();
        assert_eq!(as_fll(&lenient), as_fll(&text), "{to}");
    }
}

#[test]
fn an_unterminated_fcl_comment_is_an_error_where_it_opens() {
    let e = parse(&shipped_fis(), Format::Fis).unwrap();
    let fcl = write(&e, Format::Fcl).unwrap();
    let k = fcl.lines().position(|l| l.starts_with("FUZZIFY")).unwrap();
    let mut lines: Vec<String> = fcl.lines().map(str::to_string).collect();
    lines[k + 1] = format!("  (* opened, never closed {}", lines[k + 1]);
    let bad = lines.join("\n");
    let (line, column, expected) = syntax_at(parse(&bad, Format::Fcl).unwrap_err());
    assert_eq!((line, column), (k + 2, 3));
    assert!(expected.contains("*)"), "{expected}");
}
