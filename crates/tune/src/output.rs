//! The files of a tuning (docs/realistic.md §2), each through the one atomic writer:
//!
//! - `DIR/<controller>.toml`: the tuned `[controller]` table (kind, the shared keys, the tuned
//!   parameters), with comments saying where it came from; a scenario takes it as its
//!   `[controller]`, a study's `controller` axis takes the file's path;
//! - `DIR/<tracker>.toml` for each tracker candidate: the tuned `[tracker]` table (kind,
//!   `period`, `speed`, the fixed and the tuned keys), with comments naming the command, the
//!   inner loop it was tuned over and its training and held-out `J`; a scenario takes it as
//!   its `[tracker]`;
//! - `DIR/convergence.csv`: `controller,generation,evaluations,best_j,generation_best_j` (m),
//!   one row per CMA-ES generation;
//! - `DIR/convergence.svg`: the best `J` against evaluations, one line per controller;
//! - `DIR/scores.csv`: `controller,parameters,set,scenario,score,mean_error,effort,status`:
//!   each training and held-out scenario's score, for the tuned (`parameters = tuned`) and the
//!   paper's (`paper`) parameters, and each set's mean (`scenario = mean`); a tracker's rows
//!   say `default` for its starting parameters (the kind's defaults), and its `mean_error` is
//!   the run's `rms_cte` (m), its `effort` empty;
//! - `DIR/summary.csv`: `controller,budget,population,seed,evaluations,generations,stop,
//!   j_training,j_held_out,j_training_paper,j_held_out_paper`, then the tuned values as
//!   `key=value` pairs in the last column, `parameters`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use fractrack_report::{controller_color, ensure_font};
use fractrack_results::escape::{csv_field, one_line};
use fractrack_results::writer::{AtomicFile, write_file};
use plotters::prelude::*;

use crate::error::TuneError;
use crate::objective::{RunScore, mean};
use crate::tune_file::TuneFile;
use crate::{Section, Tuned};

/// Shortest text that reads back to the same `f64`.
fn num(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v}")
    }
}

/// The files [`write`] writes into `dir` for the controllers of `file`, in order.
pub fn destinations(dir: &Path, file: &TuneFile) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = file
        .spaces
        .iter()
        .map(|s| dir.join(format!("{}.toml", s.preset.name())))
        .chain(
            file.trackers
                .iter()
                .map(|s| dir.join(format!("{}.toml", s.kind))),
        )
        .collect();
    for name in [
        "convergence.csv",
        "scores.csv",
        "summary.csv",
        "convergence.svg",
    ] {
        out.push(dir.join(name));
    }
    out
}

/// Before any evaluation: every file [`write`] will write into `dir` can be written — not a
/// directory, not a file fractrack did not write (in a guarded directory without `--force`),
/// and its directory takes a new file. Each is checked as the writer itself starts a file (a
/// temporary created and removed), so that a tuning does not find out after all its work.
pub fn check_destinations(dir: &Path, file: &TuneFile) -> Result<(), TuneError> {
    for dest in destinations(dir, file) {
        drop(AtomicFile::create(&dest)?);
    }
    Ok(())
}

/// The text of `DIR/<controller>.toml` (or `DIR/<tracker>.toml`: [`tracker_toml`]).
pub fn controller_toml(t: &Tuned, file: &TuneFile) -> String {
    if t.section == Section::Tracker {
        return tracker_toml(t, file, None);
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# {} tuned by `fractrack tune` ({}): CMA-ES, seed {}, {} of {} evaluations \
         (population {}), stopped by: {}",
        t.name,
        one_line(&file.name),
        file.optimiser.seed,
        t.minimum.evaluations,
        file.optimiser.budget,
        file.optimiser.population,
        one_line(&t.minimum.stop)
    );
    let _ = writeln!(
        s,
        "# J on the training scenarios ({}): {} m; on the held-out ({}): {} m",
        one_line(&file.training.join(", ")),
        num(mean(&t.training)),
        one_line(&file.held_out.join(", ")),
        num(mean(&t.held_out))
    );
    let mut doc = toml::Table::new();
    doc.insert("controller".to_owned(), toml::Value::Table(t.table.clone()));
    s.push_str(&toml::to_string(&doc).unwrap_or_default());
    s
}

/// The text of `DIR/<tracker>.toml`: the command that produced it (`command`, else
/// `fractrack tune <file name>`), the optimiser's line, the inner loop, the objective and the
/// training and held-out `J`, then the `[tracker]` table.
pub fn tracker_toml(t: &Tuned, file: &TuneFile, command: Option<&str>) -> String {
    let mut s = String::new();
    let file_name = file
        .path
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let command = command.map_or_else(|| format!("fractrack tune {file_name}"), str::to_owned);
    let _ = writeln!(s, "# produced by: {}", one_line(&command));
    let _ = writeln!(
        s,
        "# {} tuned by `fractrack tune` ({}): CMA-ES, seed {}, {} of {} evaluations \
         (population {}), stopped by: {}",
        t.name,
        one_line(&file.name),
        file.optimiser.seed,
        t.minimum.evaluations,
        file.optimiser.budget,
        file.optimiser.population,
        one_line(&t.minimum.stop)
    );
    match &file.inner_path {
        Some(p) => {
            let shown = p.strip_prefix(file.dir()).unwrap_or(p);
            let _ = writeln!(
                s,
                "# over the inner loop {} (held fixed; relative to the tuning file)",
                one_line(&shown.display().to_string())
            );
        }
        None => {
            let _ = writeln!(s, "# on the lagged unicycle (no inner loop)");
        }
    }
    let _ = writeln!(
        s,
        "# J = mean over the scenarios of rms_cte (m) under the path protocol; a run that \
         misses its goal scores 1 m + min(rms_cte, 1 m), a failed one 2 m"
    );
    let _ = writeln!(
        s,
        "# J on the training scenarios ({}): {} m; on the held-out ({}): {} m",
        one_line(&file.training.join(", ")),
        num(mean(&t.training)),
        one_line(&file.held_out.join(", ")),
        num(mean(&t.held_out))
    );
    let _ = writeln!(
        s,
        "# the kind's defaults: {} m on the training scenarios, {} m held out",
        num(mean(&t.start_training)),
        num(mean(&t.start_held_out))
    );
    let mut doc = toml::Table::new();
    doc.insert("tracker".to_owned(), toml::Value::Table(t.table.clone()));
    s.push_str(&toml::to_string(&doc).unwrap_or_default());
    s
}

fn score_rows(out: &mut String, controller: &str, parameters: &str, set: &str, runs: &[RunScore]) {
    for r in runs {
        let _ = writeln!(
            out,
            "{controller},{parameters},{set},{},{},{},{},{}",
            csv_field(&r.scenario),
            num(r.score),
            num(r.mean_error),
            num(r.effort),
            csv_field(&r.status)
        );
    }
    if !runs.is_empty() {
        let _ = writeln!(
            out,
            "{controller},{parameters},{set},mean,{},,,",
            num(mean(runs))
        );
    }
}

/// Writes one candidate's table, `DIR/<name>.toml`, as [`write_as`] does: the CLI writes each
/// as soon as its tuning is done, so that a long tuning leaves the finished tables behind.
pub fn write_table(
    dir: &Path,
    file: &TuneFile,
    t: &Tuned,
    command: Option<&str>,
) -> Result<(), TuneError> {
    let text = match t.section {
        Section::Controller => controller_toml(t, file),
        Section::Tracker => tracker_toml(t, file, command),
    };
    write_file(&dir.join(format!("{}.toml", t.name)), text.as_bytes())?;
    Ok(())
}

/// Writes every file into `dir` (which must exist).
pub fn write(dir: &Path, file: &TuneFile, tuned: &[Tuned]) -> Result<(), TuneError> {
    write_as(dir, file, tuned, None)
}

/// [`write`], the tracker tables' header naming `command` as the command that produced them.
pub fn write_as(
    dir: &Path,
    file: &TuneFile,
    tuned: &[Tuned],
    command: Option<&str>,
) -> Result<(), TuneError> {
    let mut conv = String::from("controller,generation,evaluations,best_j,generation_best_j\n");
    let mut scores =
        String::from("controller,parameters,set,scenario,score,mean_error,effort,status\n");
    let mut summary = String::from(
        "controller,budget,population,seed,evaluations,generations,stop,j_training,j_held_out,\
         j_training_paper,j_held_out_paper,parameters\n",
    );
    for t in tuned {
        let name = t.name;
        write_table(dir, file, t, command)?;
        let start = match t.section {
            Section::Controller => "paper",
            Section::Tracker => "default",
        };
        for (g, p) in t.minimum.history.iter().enumerate() {
            let _ = writeln!(
                conv,
                "{name},{},{},{},{}",
                g + 1,
                p.evaluations,
                num(p.best),
                num(p.generation_best)
            );
        }
        score_rows(&mut scores, name, "tuned", "training", &t.training);
        score_rows(&mut scores, name, "tuned", "held-out", &t.held_out);
        score_rows(&mut scores, name, start, "training", &t.start_training);
        score_rows(&mut scores, name, start, "held-out", &t.start_held_out);
        let params: Vec<String> = t
            .keys
            .iter()
            .zip(&t.values)
            .map(|(k, v)| format!("{k}={v}"))
            .collect();
        let _ = writeln!(
            summary,
            "{name},{},{},{},{},{},{},{},{},{},{},{}",
            file.optimiser.budget,
            file.optimiser.population,
            file.optimiser.seed,
            t.minimum.evaluations,
            t.minimum.generations,
            csv_field(&t.minimum.stop),
            num(mean(&t.training)),
            num(mean(&t.held_out)),
            num(mean(&t.start_training)),
            num(mean(&t.start_held_out)),
            params.join(" ")
        );
    }
    write_file(&dir.join("convergence.csv"), conv.as_bytes())?;
    write_file(&dir.join("scores.csv"), scores.as_bytes())?;
    write_file(&dir.join("summary.csv"), summary.as_bytes())?;
    let svg = convergence_svg(file, tuned)?;
    write_file(&dir.join("convergence.svg"), svg.as_bytes())?;
    Ok(())
}

/// The convergence figure: best `J` (m, log axis) against objective evaluations.
pub fn convergence_svg(file: &TuneFile, tuned: &[Tuned]) -> Result<String, TuneError> {
    let fig_err = |message: String| TuneError::Figure {
        figure: "convergence.svg".to_owned(),
        message,
    };
    ensure_font().map_err(|e| fig_err(e.to_string()))?;
    let points: Vec<(f64, f64)> = tuned
        .iter()
        .flat_map(|t| t.minimum.history.iter())
        .map(|p| (p.evaluations as f64, p.best))
        .filter(|(_, j)| j.is_finite() && *j > 0.0)
        .collect();
    let x_max = points.iter().map(|p| p.0).fold(1.0, f64::max);
    let (lo, hi) = points.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), p| {
        (lo.min(p.1), hi.max(p.1))
    });
    let (lo, hi) = if lo.is_finite() && hi > 0.0 {
        (lo / 1.2, hi * 1.2)
    } else {
        (1e-3, 1.0)
    };
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 520)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| fig_err(e.to_string()))?;
        let title = format!(
            "{}: best J on the training scenarios (CMA-ES, seed {}, budget {})",
            one_line(&file.name),
            file.optimiser.seed,
            file.optimiser.budget
        );
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(76)
            .build_cartesian_2d(0.0..x_max, (lo..hi).log_scale())
            .map_err(|e| fig_err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("objective evaluations")
            .y_desc("best J (m)")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(|e| fig_err(e.to_string()))?;
        for (i, t) in tuned.iter().enumerate() {
            let color = controller_color(t.name, i);
            let line: Vec<(f64, f64)> = t
                .minimum
                .history
                .iter()
                .filter(|p| p.best.is_finite() && p.best > 0.0)
                .map(|p| (p.evaluations as f64, p.best))
                .collect();
            chart
                .draw_series(LineSeries::new(line, color.stroke_width(2)))
                .map_err(|e| fig_err(e.to_string()))?
                .label(format!("{} (J = {:.4} m)", t.name, t.minimum.value))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| fig_err(e.to_string()))?;
        root.present().map_err(|e| fig_err(e.to_string()))?;
    }
    Ok(svg)
}
