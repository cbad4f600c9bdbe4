//! The trajectory animations: frame count, size bound, self-containedness and markup.

use fractrack_report::{
    AnimatedRun, Animation, AnimationInput, AnimationOptions, Comparison, RobotShape, animation,
    animation_input, animation_size_bound, standalone_animation_html, synthetic,
};

/// Every trajectory of a synthetic comparison (the synthetic runs head where they go).
fn animate_all(c: &Comparison, opts: &AnimationOptions) -> Vec<Animation> {
    c.trajectories()
        .into_iter()
        .map(|traj| {
            let input = animation_input(c, traj, RobotShape::default()).expect("headings");
            animation(&input, opts).unwrap()
        })
        .collect()
}

/// A small well-formedness check: every element opened is closed in order (void elements and
/// `/>` excepted), attributes are quoted, script bodies are skipped.
fn check_markup(html: &str) -> Result<usize, String> {
    const VOID: [&str; 6] = ["meta", "input", "br", "img", "link", "hr"];
    let mut stack: Vec<String> = Vec::new();
    let mut rest = html;
    let mut elements = 0;
    while let Some(i) = rest.find('<') {
        rest = &rest[i..];
        if let Some(r) = rest.strip_prefix("<!DOCTYPE") {
            rest = &r[r.find('>').ok_or("unterminated doctype")? + 1..];
            continue;
        }
        let end = rest.find('>').ok_or("unterminated tag")?;
        let tag = &rest[1..end];
        rest = &rest[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            let open = stack.pop().ok_or(format!("</{name}> closes nothing"))?;
            if open != name {
                return Err(format!("</{name}> closes <{open}>"));
            }
            continue;
        }
        elements += 1;
        let name: String = tag
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric())
            .collect();
        if name.is_empty() {
            return Err(format!("bad tag <{tag}>"));
        }
        if !tag.matches('"').count().is_multiple_of(2) {
            return Err(format!("unbalanced quotes in <{tag}>"));
        }
        if tag.ends_with('/') || VOID.contains(&name.as_str()) {
            continue;
        }
        if name == "script" {
            let close = rest.find("</script>").ok_or("unterminated script")?;
            rest = &rest[close + "</script>".len()..];
            continue;
        }
        stack.push(name);
    }
    if stack.is_empty() {
        Ok(elements)
    } else {
        Err(format!("unclosed: {stack:?}"))
    }
}

#[test]
fn a_paper_sized_report_stays_within_its_bound() {
    let c = synthetic::comparison_sampled(0.01);
    let opts = AnimationOptions::default();
    let anims = animate_all(&c, &opts);
    assert_eq!(anims.len(), 5);
    let mut total = 0;
    for (a, (traj, duration)) in anims.iter().zip(synthetic::TRAJECTORIES) {
        assert_eq!(a.trajectory, traj);
        // 25 frames per simulated second and both ends, at most 1000
        let expected = ((duration * 25.0 + 1e-9).floor() as usize + 1).min(1000);
        assert_eq!(a.frames, expected, "{traj}");
        assert!((a.frame_dt * (a.frames - 1) as f64 - duration).abs() < 1e-9);
        assert!(
            a.html.len() <= animation_size_bound(4, a.frames),
            "{traj}: {} > {}",
            a.html.len(),
            animation_size_bound(4, a.frames)
        );
        // the data holds one pose per run and frame
        assert_eq!(a.html.matches("class=\"robot\"").count(), 4);
        total += a.html.len();
    }
    assert!(total <= 2_000_000, "{total} bytes");
    assert!(total <= 5 * animation_size_bound(4, 1000));
}

#[test]
fn self_contained_and_well_formed() {
    let c = synthetic::comparison(400);
    for a in animate_all(&c, &AnimationOptions::default()) {
        for page in [a.html.clone(), standalone_animation_html(&a, "circle")] {
            for bad in [
                "http",
                "src=",
                "href=",
                "url(",
                "import",
                "fetch",
                "XMLHttpRequest",
            ] {
                assert!(!page.contains(bad), "{}: contains {bad}", a.trajectory);
            }
            let n = check_markup(&page).unwrap_or_else(|e| panic!("{}: {e}", a.trajectory));
            assert!(n > 20);
        }
        assert_eq!(a.html.matches("<script>").count(), 1);
        assert!(a.html.contains("id=\"ftanim-"));
    }
    assert!(check_markup("<div><span></div></span>").is_err());
    assert!(check_markup("<div><p></p>").is_err());
}

#[test]
fn decimation_follows_the_frame_options() {
    let t: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.01).collect();
    let x: Vec<f64> = t.clone();
    let z = vec![0.0; t.len()];
    let input = AnimationInput {
        trajectory: "line",
        t_ref: &t,
        x_ref: &x,
        y_ref: &z,
        runs: vec![AnimatedRun {
            controller: "pid",
            t: &t,
            x: &x,
            y: &z,
            phi: &z,
        }],
        robot: RobotShape::default(),
    };
    let a = animation(
        &input,
        &AnimationOptions {
            fps: 10.0,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(a.frames, 101);
    let b = animation(
        &input,
        &AnimationOptions {
            max_frames: 20,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(b.frames, 20);
    assert!(b.html.len() < a.html.len());
    // positions in whole millimetres: x = 10 m at the end
    assert!(a.html.contains(",10000,0,0]"), "last pose");
    let bad = AnimationOptions {
        fps: 0.0,
        ..Default::default()
    };
    assert!(
        animation(&input, &bad)
            .unwrap_err()
            .to_string()
            .contains("fps")
    );
    let mut short = input.clone();
    let half = &z[..10];
    short.runs[0].phi = half;
    let e = animation(&short, &AnimationOptions::default()).unwrap_err();
    assert!(e.to_string().contains("line/pid"), "{e}");
}

#[test]
fn a_magnified_view_follows_the_robots_and_the_speed_can_be_chosen() {
    let c = synthetic::comparison(400);
    for a in animate_all(&c, &AnimationOptions::default()) {
        let h = &a.html;
        // one magnified view, a dot and a trail per controller, a scale bar
        assert_eq!(
            h.matches("<svg class=\"zoom\"").count(),
            1,
            "{}",
            a.trajectory
        );
        assert_eq!(h.matches("class=\"zdot\"").count(), 4);
        assert_eq!(h.matches("class=\"ztrail\"").count(), 4);
        assert_eq!(h.matches("class=\"trail\"").count(), 4);
        assert!(h.contains("class=\"zbar\"") && h.contains("class=\"zbartext\""));
        assert!(h.contains("true distances"));
        // slow motion to fast
        for s in ["0.1", "0.25", "1", "10"] {
            assert!(h.contains(&format!("<option value=\"{s}\"")), "{s}×");
        }
        // plays on load unless reduced motion is asked for
        assert!(h.contains("prefers-reduced-motion: reduce"));
    }
    // the fixed part (markup, script, both views) stays within the bound's fixed share
    let two = AnimationOptions {
        max_frames: 2,
        ..Default::default()
    };
    for a in animate_all(&c, &two) {
        assert_eq!(a.frames, 2);
        let bound = animation_size_bound(4, 2);
        assert!(a.html.len() <= bound, "{} > {bound}", a.html.len());
        println!("{}: {} of {bound} bytes", a.trajectory, a.html.len());
    }
}
