//! The pictures of the paper's scheduler (`fis/fuzzy-fopidf.fll`): membership functions,
//! the three control surfaces, operating points and their saturation.

use std::path::PathBuf;

use fractrack_fuzzy::{Engine, FuzzySystem};
use fractrack_report::{
    FuzzyFigureKind, FuzzyPlotOptions, OperatingPoints, fuzzy_figures, saturation, surfaces_over,
    write_fuzzy_figures,
};

fn scheduler() -> Engine {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fis/fuzzy-fopidf.fll");
    fractrack_formats::read_path(&path).expect("the shipped scheduler reads")
}

fn opts() -> FuzzyPlotOptions {
    FuzzyPlotOptions {
        grid: 41,
        png: false,
        ..Default::default()
    }
}

#[test]
fn one_figure_per_variable_and_three_surfaces() {
    let e = scheduler();
    let figs = fuzzy_figures(&e, None, &opts()).unwrap();
    let stems: Vec<&str> = figs.iter().map(|f| f.stem.as_str()).collect();
    assert_eq!(
        stems,
        [
            "fuzzy_fopidf-mf-e_v",
            "fuzzy_fopidf-mf-e_omega",
            "fuzzy_fopidf-mf-k_p",
            "fuzzy_fopidf-mf-k_i",
            "fuzzy_fopidf-mf-k_d",
            "fuzzy_fopidf-surface-k_p-e_v-e_omega",
            "fuzzy_fopidf-surface-k_i-e_v-e_omega",
            "fuzzy_fopidf-surface-k_d-e_v-e_omega",
        ]
    );
    // every term is named in its figure, the universe and unit in the title
    let ev = &figs[0];
    for t in ["NG", "N", "Z", "P", "PG"] {
        assert!(
            ev.svg.contains(&format!(">\n{t}\n</text>")),
            "term {t} not labelled"
        );
    }
    assert!(ev.title.contains("[-1, 1] m/s"), "{}", ev.title);
    // two inputs only: nothing is held
    assert!(!figs[5].title.contains("held"), "{}", figs[5].title);
    assert!(figs[5].caption.contains("Centroid"), "{}", figs[5].caption);
    for f in &figs {
        assert!(
            f.svg.starts_with("<svg") || f.svg.contains("<svg"),
            "{}",
            f.stem
        );
        assert!(!f.svg.contains("NaN"), "{} has NaN coordinates", f.stem);
    }
}

#[test]
fn surface_is_the_system_evaluated() {
    let e = scheduler();
    let s = &surfaces_over(&e, 0, 1, 21).unwrap();
    assert_eq!(s.len(), 3);
    let mut sys = e.clone().build().unwrap();
    let mut out = [0.0; 3];
    for (i, j) in [(0usize, 0usize), (3, 17), (10, 10), (20, 20), (20, 0)] {
        let (x, y) = (s[0].xs[i], s[0].ys[j]);
        sys.reset();
        sys.evaluate(&[x, y], &mut out).unwrap();
        for k in 0..3 {
            assert_eq!(s[k].z[j * 21 + i], out[k], "output {k} at ({x}, {y})");
        }
    }
    // Table I's centre: Z/Z/Z, the Table III gains
    assert!((s[0].z[10 * 21 + 10] - 10.0).abs() < 1e-9);
    // the shoulders keep K_P within [1.667, 18.333] (docs/control.md §2.2)
    let (lo, hi) = s[0]
        .z
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
            (l.min(*v), h.max(*v))
        });
    assert!(
        (lo - 5.0 / 3.0).abs() < 1e-6 && (hi - 55.0 / 3.0).abs() < 1e-6,
        "{lo} {hi}"
    );
}

#[test]
fn three_inputs_state_the_held_value() {
    let mut e = scheduler();
    let mut third = e.inputs[0].clone();
    third.name = "e_z".into();
    third.min = 0.0;
    third.max = 4.0;
    e.inputs.push(third);
    let figs = fuzzy_figures(&e, None, &opts()).unwrap();
    let surfaces: Vec<_> = figs
        .iter()
        .filter(|f| matches!(f.kind, FuzzyFigureKind::Surface { .. }))
        .collect();
    assert_eq!(surfaces.len(), 3 * 3, "three pairs × three outputs");
    assert!(
        surfaces[0].title.contains("e_z = 2 held at mid-range"),
        "{}",
        surfaces[0].title
    );
}

#[test]
fn operating_points_and_saturation_in_caption() {
    let e = scheduler();
    // 10 samples: 2 beyond e_v's range, 1 at e_omega's end, 1 both
    let mut points = vec![(0.1, 0.2); 6];
    points.extend([(1.5, 0.0), (-1.0, 0.5), (0.0, 2.0), (-3.0, -4.0)]);
    let overlay = OperatingPoints {
        label: "test runs".into(),
        // the other order than the engine's: the surface follows the overlay's axes
        x_input: "e_omega".into(),
        y_input: "e_v".into(),
        points: points.iter().map(|(a, b)| (*b, *a)).collect(),
    };
    let sat = saturation(&points, (-1.0, 1.0), (-2.0, 2.0));
    assert_eq!(sat.samples, 10);
    assert!((sat.x - 0.3).abs() < 1e-12);
    assert!((sat.y - 0.2).abs() < 1e-12);
    assert!((sat.either - 0.4).abs() < 1e-12);
    let figs = fuzzy_figures(&e, Some(&overlay), &opts()).unwrap();
    let kp = figs
        .iter()
        .find(|f| f.stem == "fuzzy_fopidf-surface-k_p-e_omega-e_v")
        .expect("surface over the overlay's axes");
    assert!(kp.caption.contains("10 samples"), "{}", kp.caption);
    assert!(kp.caption.contains("e_omega 20.0 %"), "{}", kp.caption);
    assert!(kp.caption.contains("e_v 30.0 %"), "{}", kp.caption);
    assert!(kp.caption.contains("either 40.0 %"), "{}", kp.caption);
    assert!(kp.svg.contains("<circle"));

    let bad = OperatingPoints {
        x_input: "e_x".into(),
        ..overlay
    };
    let err = fuzzy_figures(&e, Some(&bad), &opts()).unwrap_err();
    assert!(err.to_string().contains("e_x"), "{err}");
}

#[test]
fn files_are_written() {
    let e = scheduler();
    let dir = tempfile::tempdir().unwrap();
    let (figs, files) = write_fuzzy_figures(
        &e,
        None,
        dir.path(),
        &FuzzyPlotOptions {
            grid: 21,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(figs.len(), files.len());
    for f in &files {
        assert!(std::fs::metadata(&f.svg).unwrap().len() > 1000);
        let png = std::fs::read(f.png.as_ref().unwrap()).unwrap();
        assert_eq!(&png[1..4], b"PNG");
    }
}

#[test]
fn an_infinite_range_is_an_error_naming_the_variable() {
    let mut e = scheduler();
    e.inputs[1].max = f64::INFINITY;
    let err = fuzzy_figures(&e, None, &opts()).unwrap_err().to_string();
    assert!(err.contains("e_omega") && err.contains("inf"), "{err}");
}
