//! The paper's 20 closed-loop runs (5 trajectories × 4 controllers, all defaults), one after
//! the other, with a few metrics and the wall time of each run.
//!
//! `cargo run --release -p fractrack-sim --example paper_runs`

use std::time::Instant;

use fractrack_control::Preset;
use fractrack_sim::study::{PAPER_TRAJECTORIES, Run, paper_scenario};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!(
        "{:<11} {:<13} {:>9} {:>9} {:>10} {:>9} {:>9} {:>9} {:>8}",
        "trajectory", "controller", "IAE", "RMSE", "max_last½", "conv5cm", "rise", "peak_τ", "ms"
    );
    let mut total = 0.0;
    let opt = |v: Option<f64>| v.map_or("never".to_owned(), |v| format!("{v:.3}"));
    for traj in PAPER_TRAJECTORIES {
        for preset in Preset::ALL {
            let built = paper_scenario(traj, preset)?.build()?;
            let start = Instant::now();
            let out = Run::of(&built).execute()?;
            let ms = start.elapsed().as_secs_f64() * 1e3;
            total += ms;
            let m = out.metrics.ok_or("no metrics")?;
            println!(
                "{:<11} {:<13} {:>9.4} {:>9.4} {:>10} {:>9} {:>9} {:>9.3} {:>8.1}{}",
                traj,
                preset.name(),
                m.iae,
                m.rmse,
                opt(m.max_error_last_half),
                opt(m.convergence_time_5cm),
                opt(m.rise_time),
                m.peak_torque,
                ms,
                out.termination
                    .incomplete()
                    .map_or(String::new(), |w| format!("  INCOMPLETE: {w}"))
            );
        }
    }
    println!("total simulation time of the 20 runs, one after the other: {total:.0} ms");
    Ok(())
}
