//! The report in a real browser: headless Chromium loads `report.html`, no console message or
//! uncaught error may appear, every animation must start on its own and advance (and stay
//! still when reduced motion is asked for), its magnified view must follow the robots, and
//! every figure must render to a non-blank screenshot.
//!
//! Ignored by default (it needs Chromium: `apt-get install chromium`, or `CHROMIUM=path`):
//!
//! ```text
//! cargo test --test browser -- --ignored --nocapture
//! FRACTRACK_BROWSER_REPORT=paper-out/report.html cargo test --test browser -- --ignored --nocapture
//! ```
//!
//! Without `FRACTRACK_BROWSER_REPORT` it checks a report generated from the synthetic
//! comparison with the paper's scheduler pictures and the animations. The screenshots are kept
//! in `FRACTRACK_BROWSER_SHOTS` (default: `target/tmp/browser-shots`, cargo's directory for
//! integration tests' files, replaced at each run; printed).

use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium() -> PathBuf {
    std::env::var_os("CHROMIUM").map_or_else(|| PathBuf::from("/usr/bin/chromium"), PathBuf::from)
}

/// Runs headless Chromium on `url` with `args`; returns (stdout, stderr).
fn run_chromium(url: &str, args: &[&str]) -> (String, String) {
    let profile = tempfile::tempdir().expect("profile dir");
    let out = Command::new(chromium())
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(args)
        .arg(url)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", chromium().display()));
    (
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Console messages and uncaught errors in Chromium's log.
fn console_messages(stderr: &str) -> Vec<String> {
    stderr
        .lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught"))
        .map(str::to_string)
        .collect()
}

fn file_url(path: &Path) -> String {
    format!(
        "file://{}",
        path.canonicalize().expect("path exists").display()
    )
}

/// The fraction of pixels that are not white, and the number of distinct colours.
fn ink(png_path: &Path) -> (f64, usize) {
    let decoder = png::Decoder::new(std::fs::File::open(png_path).expect("screenshot written"));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("PNG frame");
    let channels = info.color_type.samples();
    let px = &buf[..info.buffer_size()];
    let mut colours = std::collections::HashSet::new();
    let mut inked = 0usize;
    let n = px.len() / channels;
    for p in px.chunks(channels) {
        if p[..3].iter().any(|c| *c < 245) {
            inked += 1;
        }
        if colours.len() < 10_000 {
            colours.insert([p[0], p[1], p[2]]);
        }
    }
    (inked as f64 / n.max(1) as f64, colours.len())
}

/// Every top-level `<svg …>…</svg>` of a page with its width and height attributes, but the
/// animations' magnified views (drawn by their script only, checked in the DOM).
fn svgs(html: &str) -> Vec<(String, u32, u32)> {
    let mut out = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find("<svg") {
        rest = &rest[i..];
        let Some(end) = rest.find("</svg>") else {
            break;
        };
        let svg = &rest[..end + 6];
        if svg.starts_with("<svg class=\"zoom\"") {
            rest = &rest[end + 6..];
            continue;
        }
        let attr = |name: &str| -> Option<u32> {
            let head = &svg[..svg.find('>')?];
            let k = head.find(&format!(" {name}=\""))? + name.len() + 3;
            head[k..]
                .split('"')
                .next()?
                .parse::<f64>()
                .ok()
                .map(|v| v.ceil() as u32)
        };
        out.push((
            svg.to_string(),
            attr("width").unwrap_or(900),
            attr("height").unwrap_or(600),
        ));
        rest = &rest[end + 6..];
    }
    out
}

/// Every animation's (shown frame, frames) in a dumped DOM.
fn animation_frames(dom: &str) -> Vec<(usize, usize)> {
    let mut frames = Vec::new();
    for part in dom.split("class=\"ftanim\"").skip(1) {
        let head = &part[..part.find('>').unwrap_or(part.len())];
        let get = |k: &str| -> usize {
            let i = head
                .find(&format!("{k}=\""))
                .unwrap_or_else(|| panic!("no {k}"))
                + k.len()
                + 2;
            head[i..].split('"').next().unwrap().parse().unwrap()
        };
        frames.push((get("data-frame"), get("data-frames")));
    }
    frames
}

/// A synthetic report with the scheduler's pictures and the animations.
fn sample_report(dir: &Path) -> PathBuf {
    use fractrack_report::*;
    // the synthetic runs carry headings (the direction of motion) and scheduler inputs
    let c = synthetic::comparison_sampled(0.01);
    let engine = fractrack_formats::read_path(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fis/fuzzy-fopidf.fll"
    )))
    .expect("the shipped scheduler");
    let opts = ReportOptions {
        figures: FigureOptions {
            png: false,
            ..Default::default()
        },
        pictures: Some(Pictures {
            scheduler: Some(engine),
            ..Default::default()
        }),
        ..Default::default()
    };
    write_report_with(&c, dir, &opts)
        .expect("report written")
        .html
}

#[test]
#[ignore = "needs Chromium (apt-get install chromium)"]
fn report_renders_in_headless_chromium() {
    let work = tempfile::tempdir().unwrap();
    let report = match std::env::var_os("FRACTRACK_BROWSER_REPORT") {
        Some(p) => PathBuf::from(p),
        None => sample_report(work.path()),
    };
    // under the build's own directory for test files (cargo's CARGO_TARGET_TMPDIR), never a
    // fixed path in the system's temporary directory that another user could plant
    let shots = std::env::var_os("FRACTRACK_BROWSER_SHOTS").map_or_else(
        || PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("browser-shots"),
        PathBuf::from,
    );
    if std::env::var_os("FRACTRACK_BROWSER_SHOTS").is_none() {
        // the last run's shots only
        let _ = std::fs::remove_dir_all(&shots);
    }
    std::fs::create_dir_all(&shots).unwrap();
    let html = std::fs::read_to_string(&report).unwrap();

    // 1. load, the animations start on their own: after 4 s of virtual time every one has
    //    advanced, and its magnified view follows the robots (its view box moved from the
    //    markup's, its scale bar labelled)
    let (dom, log) = run_chromium(
        &file_url(&report),
        &["--virtual-time-budget=4000", "--dump-dom"],
    );
    let console = console_messages(&log);
    assert!(
        console.is_empty(),
        "console output:\n{}",
        console.join("\n")
    );
    assert!(dom.contains("</html>"), "no DOM dumped; log:\n{log}");
    let anims = html.matches("class=\"ftanim\"").count();
    let frames = animation_frames(&dom);
    assert_eq!(frames.len(), anims, "every animation is in the DOM");
    for (k, (frame, total)) in frames.iter().enumerate() {
        assert!(
            *frame > 0 && frame < total,
            "animation {k} did not start on its own: frame {frame} of {total}"
        );
    }
    println!("animations after 4 s of virtual time: {frames:?} (frame, frames)");
    let zooms: Vec<&str> = dom
        .split("<svg class=\"zoom\" viewBox=\"")
        .skip(1)
        .map(|p| p.split('"').next().unwrap_or(""))
        .collect();
    assert_eq!(zooms.len(), anims, "one magnified view per animation");
    for (k, vb) in zooms.iter().enumerate() {
        assert_ne!(*vb, "-5 -5 10 10", "magnified view {k} did not move");
    }
    let bars: Vec<&str> = dom
        .split("class=\"zbartext\"")
        .skip(1)
        .filter_map(|p| p.split_once('>')?.1.split("</text>").next())
        .collect();
    assert_eq!(bars.len(), anims);
    assert!(
        bars.iter().all(|b| b.ends_with(" mm") || b.ends_with(" m")),
        "every magnified view's scale bar is labelled: {bars:?}"
    );

    // 1b. a reader who asks for reduced motion gets still animations (until play is pressed)
    let (dom, log) = run_chromium(
        &file_url(&report),
        &[
            "--force-prefers-reduced-motion",
            "--virtual-time-budget=2000",
            "--dump-dom",
        ],
    );
    assert!(console_messages(&log).is_empty(), "{log}");
    let still = animation_frames(&dom);
    assert_eq!(still.len(), anims);
    assert!(
        still.iter().all(|(frame, _)| *frame == 0),
        "with reduced motion the animations must not play on their own: {still:?}"
    );

    // 1c. with every folded section open, the page fits a 1280 px window (wide tables scroll
    //     inside their own container): a copy with a probe that records the page's width
    let probe = work.path().join("probe.html");
    std::fs::write(
        &probe,
        html.replacen(
            "</body>",
            "<script>document.querySelectorAll('details').forEach(function(d){d.open=true;});\
             window.addEventListener('load',function(){document.body.setAttribute('data-width',\
             document.documentElement.scrollWidth+' '+document.documentElement.clientWidth);});\
             </script></body>",
            1,
        ),
    )
    .unwrap();
    let (dom, _) = run_chromium(
        &file_url(&probe),
        &[
            "--window-size=1280,900",
            "--virtual-time-budget=1000",
            "--dump-dom",
        ],
    );
    let widths = dom
        .split("data-width=\"")
        .nth(1)
        .and_then(|p| p.split('"').next())
        .expect("the probe ran");
    let (scroll, client) = widths.split_once(' ').unwrap();
    let (scroll, client): (u32, u32) = (scroll.parse().unwrap(), client.parse().unwrap());
    assert!(
        scroll <= client,
        "the page is {scroll} px wide in a {client} px window"
    );

    // 2. the page's first screen
    let top = shots.join("report-top.png");
    let (_, log) = run_chromium(
        &file_url(&report),
        &[
            &format!("--screenshot={}", top.display()),
            "--window-size=1200,1600",
        ],
    );
    assert!(console_messages(&log).is_empty(), "{log}");
    let (share, colours) = ink(&top);
    assert!(
        share > 0.02 && colours > 8,
        "report top blank: {share} {colours}"
    );

    // 3. every figure alone, a non-blank screenshot
    let figures = svgs(&html);
    assert!(!figures.is_empty());
    for (k, (svg, w, h)) in figures.iter().enumerate() {
        let page = work.path().join(format!("figure-{k:02}.html"));
        std::fs::write(
            &page,
            format!("<!DOCTYPE html><html><head><meta charset=\"utf-8\"></head><body style=\"margin:0\">{svg}</body></html>"),
        )
        .unwrap();
        let png = shots.join(format!("figure-{k:02}.png"));
        let (_, log) = run_chromium(
            &file_url(&page),
            &[
                &format!("--screenshot={}", png.display()),
                &format!("--window-size={w},{h}"),
            ],
        );
        assert!(console_messages(&log).is_empty(), "figure {k}: {log}");
        let (share, colours) = ink(&png);
        assert!(
            share > 0.01 && colours > 4,
            "figure {k} is blank: ink {share}, {colours} colours"
        );
    }

    // 4. an animation part-way through, as its standalone page shows it (next to the report)
    let standalone = report
        .parent()
        .map(|d| d.join("animations"))
        .and_then(|d| std::fs::read_dir(d).ok())
        .and_then(|mut it| it.find_map(|e| e.ok().map(|e| e.path())));
    if let Some(page) = standalone {
        let png = shots.join("animation-playing.png");
        let (_, log) = run_chromium(
            &format!("{}?autoplay", file_url(&page)),
            &[
                "--virtual-time-budget=4000",
                &format!("--screenshot={}", png.display()),
                "--window-size=800,900",
            ],
        );
        assert!(console_messages(&log).is_empty(), "{log}");
        let (share, colours) = ink(&png);
        assert!(share > 0.01 && colours > 8, "{} blank", page.display());
    }
    println!(
        "{} figures rendered; screenshots in {}",
        figures.len(),
        shots.display()
    );
}
