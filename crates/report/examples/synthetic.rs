//! Renders a full report from synthetic data (no simulation): 5 trajectories × 4 controllers,
//! sampled like the paper's runs, and prints how long the rendering took.
//!
//! ```text
//! cargo run --release -p fractrack-report --example synthetic -- [OUT_DIR] [DT]
//! ```
//! Defaults: `OUT_DIR = synthetic-report`, `DT = 0.001` s (10 001 to 50 001 samples per run).

use std::path::PathBuf;
use std::time::Instant;

use fractrack_report::{format_table, synthetic, write_report};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let out = PathBuf::from(
        args.next()
            .unwrap_or_else(|| "synthetic-report".to_string()),
    );
    let dt: f64 = match args.next() {
        Some(s) => s.parse().map_err(|e| format!("DT {s:?}: {e}"))?,
        None => 0.001,
    };
    if !(dt.is_finite() && dt > 0.0) {
        return Err(format!("DT must be a positive number of seconds, got {dt}").into());
    }
    let t0 = Instant::now();
    let cmp = synthetic::comparison_sampled(dt);
    let t1 = Instant::now();
    print!("{}", format_table(&cmp));
    let t2 = Instant::now();
    let files = write_report(&cmp, &out)?;
    let t3 = Instant::now();
    let samples: usize = cmp.runs.iter().map(|r| r.series.len()).sum();
    println!(
        "{} runs, {samples} samples in all; synthetic data {:.3} s, table {:.3} s, \
         report ({} figures as SVG + PNG, metrics.csv, report.html) {:.3} s → {}",
        cmp.runs.len(),
        (t1 - t0).as_secs_f64(),
        (t2 - t1).as_secs_f64(),
        files.figures.len(),
        (t3 - t2).as_secs_f64(),
        files.html.display()
    );
    Ok(())
}
