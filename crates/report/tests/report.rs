//! End-to-end tests of the report on synthetic data: files, self-containedness, escaping,
//! determinism of the figures. Small figures and short series keep them fast in debug builds.

use std::fs;
use std::path::Path;

use fractrack_report::{
    FigureKind, FigureOptions, ReportBuilder, ReportError, ReportOptions, controller_label,
    format_table, synthetic, write_report_with,
};

fn small_options() -> ReportOptions {
    ReportOptions {
        figures: FigureOptions {
            width: 400,
            panel_height: 140,
            max_points: 200,
            png: true,
            torque_reference: None,
        },
        ..Default::default()
    }
}

fn all_files(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.push((rel, fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn report_has_every_run_and_is_self_contained() {
    let mut cmp = synthetic::comparison(301);
    cmp.setup = cmp
        .setup
        .with("note <script>", "a & b <script>alert(1)</script>");
    let dir = tempfile::tempdir().unwrap();
    let files = write_report_with(&cmp, dir.path(), &small_options()).unwrap();
    let html = fs::read_to_string(&files.html).unwrap();

    for run in &cmp.runs {
        let row = format!(
            "<tr><td>{}</td><td>{}</td>",
            run.trajectory,
            controller_label(&run.controller)
        );
        assert!(html.contains(&row), "missing row {row}");
    }
    // no external resources of any kind; scripts only inline, one per animation
    for needle in ["http", "src=", "href=", "url(", "<link", "@import"] {
        assert!(!html.contains(needle), "report.html contains {needle:?}");
    }
    assert_eq!(html.matches("<script").count(), files.animations.len());
    assert_eq!(html.matches("<script>").count(), files.animations.len());
    assert_eq!(
        files.animations.len(),
        5,
        "the synthetic runs have headings"
    );
    // the user's text is escaped
    assert!(html.contains("a &amp; b &lt;script&gt;alert(1)&lt;/script&gt;"));
    assert!(html.contains("note &lt;script&gt;"));
    // figures are inline SVG with real text; each animation has its drawing and its
    // magnified view
    assert_eq!(
        html.matches("<svg").count(),
        files.figures.len() + 2 * files.animations.len()
    );
    assert!(html.contains("<text"));
    // the claims section and the actuator comparison are there
    assert!(html.contains("The paper's claims in these results"));
    assert!(html.contains("Pioneer 3-DX drive, per wheel"));
    // the synthetic data make Fuzzy-PID best on the sinusoid: the claim must fail there,
    // while the rise-time claim holds
    assert!(html.contains(
        "By trajectory: holds on 4 of 5 (line, l-shape, circle and lemniscate); does not hold \
         on 1 of 5 (sinusoid)."
    ));
    assert!(html.contains("<span class=\"fails\">does not hold</span>"));
    assert!(html.contains("<span class=\"holds\">holds</span>"));

    // 5 trajectories × (path, x, y, torque, gains)
    // 5 trajectories × (path, x, y, error, torque, gains)
    assert_eq!(files.figures.len(), 30);
    for traj in ["line", "l-shape", "sinusoid", "circle", "lemniscate"] {
        let kinds: Vec<FigureKind> = files
            .figures
            .iter()
            .filter(|f| f.trajectory == traj)
            .map(|f| f.kind)
            .collect();
        assert_eq!(
            kinds,
            [
                FigureKind::Path,
                FigureKind::X,
                FigureKind::Y,
                FigureKind::Error,
                FigureKind::Torque,
                FigureKind::Gains
            ]
        );
    }
    for f in &files.figures {
        let svg = fs::read_to_string(&f.svg).unwrap();
        assert!(svg.starts_with("<svg"), "{}", f.svg.display());
        assert!(svg.contains("<text"), "{}", f.svg.display());
        let png = fs::read(f.png.as_ref().unwrap()).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        // IHDR width
        let width = u32::from_be_bytes([png[16], png[17], png[18], png[19]]);
        assert_eq!(width, 400);
    }
    let csv = fs::read_to_string(&files.metrics_csv).unwrap();
    assert_eq!(csv.lines().count(), 21);
    // nothing but the outputs: no temporary files left behind
    let names: Vec<String> = all_files(dir.path()).into_iter().map(|(n, _)| n).collect();
    assert!(names.iter().all(|n| !n.contains(".tmp")), "{names:?}");
    // report.html, metrics.csv, 30 figures as SVG and PNG, 5 animation pages
    assert_eq!(names.len(), 2 + 2 * 30 + 5);
}

#[test]
fn output_is_deterministic() {
    // one trajectory (the one with a corner) keeps the debug-build PNG rendering short
    let mut cmp = synthetic::comparison(201);
    cmp.runs.retain(|r| r.trajectory == "l-shape");
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    write_report_with(&cmp, a.path(), &small_options()).unwrap();
    write_report_with(&cmp, b.path(), &small_options()).unwrap();
    let fa = all_files(a.path());
    let fb = all_files(b.path());
    assert_eq!(fa.len(), fb.len());
    for ((na, da), (nb, db)) in fa.iter().zip(&fb) {
        assert_eq!(na, nb);
        assert!(da == db, "{na} differs between two renderings");
    }
}

#[test]
fn table_lists_every_run() {
    let cmp = synthetic::comparison(101);
    let table = format_table(&cmp);
    let rows = table
        .lines()
        .filter(|l| {
            ["line ", "l-shape ", "sinusoid ", "circle ", "lemniscate "]
                .iter()
                .any(|t| l.starts_with(t))
        })
        .count();
    assert_eq!(rows, 20, "{table}");
    // every trajectory has exactly one best IAE in the synthetic data
    for traj in ["line", "l-shape", "sinusoid", "circle", "lemniscate"] {
        assert_eq!(
            fractrack_report::best_controllers(&cmp, traj, "iae").len(),
            1
        );
    }
}

#[test]
fn bad_input_is_rejected_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");

    let mut cmp = synthetic::comparison(11);
    cmp.runs[3].trajectory = "../escape".into();
    let err = write_report_with(&cmp, &out, &small_options()).unwrap_err();
    assert!(
        matches!(
            err,
            ReportError::InvalidName {
                field: "trajectory",
                ..
            }
        ),
        "{err}"
    );

    let mut cmp = synthetic::comparison(11);
    cmp.runs[1].controller = cmp.runs[0].controller.clone();
    let err = write_report_with(&cmp, &out, &small_options()).unwrap_err();
    assert!(matches!(err, ReportError::DuplicateRun { .. }), "{err}");

    let mut cmp = synthetic::comparison(11);
    cmp.runs[5]
        .series
        .get_mut(&fractrack_results::signal::TAU_L)
        .unwrap()
        .pop();
    let err = write_report_with(&cmp, &out, &small_options()).unwrap_err();
    assert!(
        matches!(
            err,
            ReportError::SeriesLength {
                field: "tau_l",
                len: 10,
                expected: 11,
                ..
            }
        ),
        "{err}"
    );

    let mut cmp = synthetic::comparison(11);
    cmp.runs.clear();
    assert!(matches!(
        write_report_with(&cmp, &out, &small_options()),
        Err(ReportError::NoRuns)
    ));

    let mut opts = small_options();
    opts.figures.max_points = 3;
    let err = write_report_with(&synthetic::comparison(11), &out, &opts).unwrap_err();
    assert!(
        matches!(
            err,
            ReportError::InvalidOption {
                option: "max_points",
                ..
            }
        ),
        "{err}"
    );
    assert!(!out.exists(), "nothing may be written for bad input");
}

#[test]
fn incomplete_and_non_finite_runs_are_reported_not_ranked() {
    let mut cmp = synthetic::comparison(101);
    // make PID on the circle diverge with excellent-looking partial metrics
    let run = cmp
        .runs
        .iter_mut()
        .find(|r| r.trajectory == "circle" && r.controller == "pid")
        .unwrap();
    run.incomplete = Some("position error above 100 m at t = 3.2 s".into());
    run.metrics.iae = 1e-9;
    run.series.get_mut(&fractrack_results::signal::X).unwrap()[50] = f64::NAN;
    let dir = tempfile::tempdir().unwrap();
    let mut opts = small_options();
    opts.figures.png = false;
    let files = write_report_with(&cmp, dir.path(), &opts).unwrap();
    assert!(files.figures.iter().all(|f| f.png.is_none()));
    assert_ne!(
        fractrack_report::best_controllers(&cmp, "circle", "iae"),
        vec!["pid"]
    );
    let html = fs::read_to_string(&files.html).unwrap();
    assert!(html.contains("position error above 100 m at t = 3.2 s"));
    assert!(html.contains("PID (incomplete)"));
    let table = format_table(&cmp);
    assert!(table.contains("PID !"), "{table}");
}

#[test]
fn metrics_deserialize_from_the_metrics_json_schema() {
    // one run object of `metrics.json` as issue 5 specifies it
    let json = r#"{"trajectory": "circle", "controller": "fuzzy-fopidf", "metrics": {
        "iae": 0.5, "ise": 0.1, "itae": 1.2, "rmse": 0.09, "max_error": 1.0,
        "max_error_last_half": 0.01, "final_error": 0.002, "convergence_time_5cm": 3.2,
        "convergence_time_1cm": null, "rise_time": 2.5, "heading_iae": 0.3,
        "control_effort": 12.0, "peak_torque": 4.5}}"#;
    let v: serde_json::Value = serde_json::from_str(json).unwrap();
    let m: fractrack_report::Metrics = serde_json::from_value(v["metrics"].clone()).unwrap();
    assert_eq!(m.iae, 0.5);
    assert_eq!(m.convergence_time_1cm, None);
    assert_eq!(m.peak_torque, 4.5);
    // every key of the schema is a metric of the table
    for metric in fractrack_report::METRICS {
        assert!(v["metrics"].get(metric.key).is_some(), "{}", metric.key);
    }
    // and a key that is not is refused, by name
    let bad = json.replace("\"rise_time\"", "\"rise_tmie\"");
    let v: serde_json::Value = serde_json::from_str(&bad).unwrap();
    let err = serde_json::from_value::<fractrack_report::Metrics>(v["metrics"].clone())
        .unwrap_err()
        .to_string();
    assert!(err.contains("\"rise_tmie\""), "{err}");
}

#[test]
fn degenerate_series_render_without_panicking() {
    use fractrack_report::{Comparison, Metrics, RunData, Series, Setup};
    use fractrack_results::signal as sig;
    let empty = RunData {
        trajectory: "line".into(),
        controller: "pid".into(),
        series: Series::default(),
        metrics: Metrics::UNAVAILABLE,
        incomplete: Some("diverged at t = 0 s".into()),
    };
    let single = RunData {
        trajectory: "line".into(),
        controller: "fopid".into(),
        series: Series::default()
            .with(sig::T, vec![0.0])
            .with(sig::X_D, vec![0.0])
            .with(sig::Y_D, vec![0.0])
            .with(sig::X, vec![f64::NAN])
            .with(sig::Y, vec![0.0])
            .with(sig::TAU_R, vec![f64::INFINITY])
            .with(sig::TAU_L, vec![0.0]),
        metrics: Metrics {
            iae: f64::NAN,
            ..Metrics::UNAVAILABLE
        },
        incomplete: None,
    };
    let cmp = Comparison {
        setup: Setup::default(),
        runs: vec![empty, single],
    };
    let dir = tempfile::tempdir().unwrap();
    let files = write_report_with(&cmp, dir.path(), &small_options()).unwrap();
    assert_eq!(files.figures.len(), 5);
    let html = fs::read_to_string(&files.html).unwrap();
    assert!(html.contains("No setup was recorded."));
    assert!(html.contains("diverged at t = 0 s"));
    let table = format_table(&cmp);
    assert!(table.contains("NaN "), "{table}");
    let csv = fs::read_to_string(&files.metrics_csv).unwrap();
    assert!(csv.contains("line,fopid,NaN,"), "{csv}");
}

#[test]
fn files_do_not_depend_on_the_threads_or_the_order_trajectories_are_added() {
    // three trajectories keep the debug-build PNG rendering short
    let mut cmp = synthetic::comparison(81);
    cmp.runs
        .retain(|r| ["line", "l-shape", "circle"].contains(&r.trajectory.as_str()));
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let one = tempfile::tempdir().unwrap();
    let three = tempfile::tempdir().unwrap();
    let built = tempfile::tempdir().unwrap();
    pool(1)
        .install(|| write_report_with(&cmp, one.path(), &small_options()))
        .unwrap();
    pool(3)
        .install(|| write_report_with(&cmp, three.path(), &small_options()))
        .unwrap();
    let (back, _) = pool(2).install(|| {
        let trajectories = cmp.trajectories();
        let report = ReportBuilder::new(built.path(), &small_options(), &trajectories).unwrap();
        // added last trajectory first, from the pool's threads
        rayon::scope(|s| {
            for traj in trajectories.iter().rev() {
                let (report, cmp) = (&report, &cmp);
                s.spawn(move |_| report.add(cmp.runs_of(traj).cloned().collect()));
            }
        });
        report.finish(cmp.setup.clone()).unwrap()
    });
    // (not `==`: the synthetic metrics hold NaN)
    let names = |c: &fractrack_report::Comparison| {
        c.runs
            .iter()
            .map(|r| (r.trajectory.clone(), r.controller.clone(), r.series.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(back.setup, cmp.setup);
    assert_eq!(names(&back), names(&cmp));
    let fa = all_files(one.path());
    for other in [three.path(), built.path()] {
        let fb = all_files(other);
        assert_eq!(
            fa.iter().map(|f| &f.0).collect::<Vec<_>>(),
            fb.iter().map(|f| &f.0).collect::<Vec<_>>()
        );
        for ((name, da), (_, db)) in fa.iter().zip(&fb) {
            assert!(da == db, "{name} differs");
        }
    }
}

#[test]
fn a_report_builder_names_the_trajectory_it_cannot_take() {
    let mut cmp = synthetic::comparison(20);
    cmp.runs
        .retain(|r| ["line", "circle"].contains(&r.trajectory.as_str()));
    let opts = ReportOptions {
        figures: FigureOptions {
            png: false,
            ..small_options().figures
        },
        pictures: None,
        ..Default::default()
    };
    let runs = |t: &str| cmp.runs_of(t).cloned().collect::<Vec<_>>();
    let dir = tempfile::tempdir().unwrap();
    let finish = |adds: &[&str]| {
        let report = ReportBuilder::new(dir.path(), &opts, &["line", "circle"]).unwrap();
        for t in adds {
            report.add(runs(t));
        }
        report.finish(cmp.setup.clone()).unwrap_err().to_string()
    };
    let missing = finish(&["line"]);
    assert!(
        missing.contains("\"circle\"") && missing.contains("never added"),
        "{missing}"
    );
    let twice = finish(&["line", "line", "circle"]);
    assert!(
        twice.contains("\"line\"") && twice.contains("twice"),
        "{twice}"
    );
    let mut sinusoid = synthetic::comparison(20);
    sinusoid.runs.retain(|r| r.trajectory == "sinusoid");
    let report = ReportBuilder::new(dir.path(), &opts, &["line", "circle"]).unwrap();
    report.add(runs("line"));
    report.add(runs("circle"));
    report.add(sinusoid.runs);
    let unknown = report.finish(cmp.setup.clone()).unwrap_err().to_string();
    assert!(
        unknown.contains("\"sinusoid\"") && unknown.contains("not one of"),
        "{unknown}"
    );
    let mut mixed = runs("line");
    mixed.extend(runs("circle"));
    let report = ReportBuilder::new(dir.path(), &opts, &["line", "circle"]).unwrap();
    report.add(mixed);
    let mixed = report.finish(cmp.setup.clone()).unwrap_err().to_string();
    assert!(mixed.contains("one trajectory"), "{mixed}");
}

#[test]
fn a_trajectory_s_figures_are_drawn_in_the_order_of_figure_kind_all() {
    // the report draws a trajectory's figures in parts by kind and puts them back in this order
    let mut cmp = synthetic::comparison(30);
    cmp.runs.retain(|r| r.trajectory == "circle");
    let figs = fractrack_report::render_svg_figures(&cmp, &small_options().figures).unwrap();
    let kinds: Vec<FigureKind> = figs.iter().map(|f| f.kind).collect();
    let in_order: Vec<FigureKind> = FigureKind::ALL
        .into_iter()
        .filter(|k| kinds.contains(k))
        .collect();
    assert_eq!(kinds, in_order);
    assert!(kinds.len() >= 5, "{kinds:?}");
}

/// The page of `c` as `render_html` writes it, without figures.
fn page(c: &fractrack_report::Comparison) -> String {
    let findings = fractrack_report::analyse(c, None);
    fractrack_report::render_html(c, &findings, &[])
}

#[test]
fn setup_values_show_inline_code_not_backticks() {
    let mut cmp = synthetic::comparison(50);
    cmp.setup = cmp.setup.with(
        "controllers",
        "operators `grunwald<letnikov>`, FIS `fuzzy.fis`",
    );
    let html = page(&cmp);
    assert!(
        html.contains(
            "<td>operators <code>grunwald&lt;letnikov&gt;</code>, FIS <code>fuzzy.fis</code></td>"
        ),
        "{html}"
    );
    // no backtick is left in the setup table
    let setup = &html[html.find("<h2>Setup</h2>").unwrap()..html.find("<h2>Metrics</h2>").unwrap()];
    assert!(!setup.contains('`'), "{setup}");
}

#[test]
fn metrics_tables_scroll_inside_their_own_container() {
    let html = page(&synthetic::comparison(50));
    assert!(html.contains("div.wide{overflow-x:auto"));
    let tables = html.matches("<div class=\"wide\"><table>").count();
    assert_eq!(
        tables, 2,
        "the table and all metrics, each in a scrolling container"
    );
    assert_eq!(
        html.matches("<div class=\"wide\"><table>").count(),
        html.matches("</table></div>").count()
    );
}

#[test]
fn nothing_is_marked_best_when_there_is_nothing_to_compare() {
    let mut one = synthetic::comparison(50);
    one.runs.retain(|r| r.controller == "pid");
    let table = format_table(&one);
    let rows: Vec<&str> = table.lines().filter(|l| l.contains("PID")).collect();
    assert!(!rows.is_empty());
    for row in rows {
        assert!(!row.contains('*'), "{table}");
    }
    assert!(!page(&one).contains("best\">"));
    // all equal: nothing marked either
    let mut tie = synthetic::comparison(50);
    let iae = tie.runs[0].metrics.iae;
    for r in &mut tie.runs {
        r.metrics.iae = iae;
    }
    for traj in ["line", "circle"] {
        assert!(fractrack_report::marked_best(&tie, traj, "iae").is_empty());
        assert_eq!(
            fractrack_report::best_controllers(&tie, traj, "iae").len(),
            4,
            "the lowest value is still every controller's"
        );
    }
    // four different values: one marked
    let four = synthetic::comparison(50);
    assert_eq!(fractrack_report::marked_best(&four, "line", "iae").len(), 1);
    assert!(page(&four).contains("class=\"num best\">"));
}
