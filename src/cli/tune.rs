//! `fractrack tune TUNE.toml --out DIR [--threads N] [--force]` (docs/realistic.md §2): tunes
//! each controller of the tuning file with CMA-ES under the same budget and seed, and writes
//! the tuned `[controller]` tables, the convergence curve (CSV and SVG), the training and
//! held-out scores and a summary into `DIR`. The result depends on the file only, not on the
//! number of threads.

use std::fs;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use fractrack_tune::objective::mean;
use fractrack_tune::tune_file::TuneFile;

/// Options of `fractrack tune`.
#[derive(Debug, clap::Args)]
pub struct TuneArgs {
    /// The tuning file (TOML: [tune], [controller], [bounds]).
    pub file: PathBuf,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// Worker threads (default: RAYON_NUM_THREADS, else one per core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Replace (or remove) files in the output directory that fractrack did not write (by
    /// default such a file is an error).
    #[arg(long)]
    pub force: bool,
}

pub fn execute(args: TuneArgs) -> anyhow::Result<()> {
    let file = TuneFile::from_file(&args.file)?;
    fs::create_dir_all(&args.out)
        .with_context(|| format!("cannot create {}", args.out.display()))?;
    fractrack_results::manifest::guard(&args.out, args.force);
    // one writer of the directory at a time (a study running there is refused the same way)
    let _lock = fractrack_results::lock::DirLock::acquire(&args.out)?;
    // every output can be written, before any evaluation
    fractrack_tune::output::check_destinations(&args.out, &file)?;
    let pool = super::study::pool(args.threads)?;
    let started = Instant::now();
    let command = format!(
        "fractrack tune {} --out {}",
        args.file.display(),
        args.out.display()
    );
    let mut early_write = Ok(());
    let tuned = pool.install(|| {
        fractrack_tune::tune(&file, |t| {
            // each table as soon as it is done (a long tuning leaves the finished ones)
            if early_write.is_ok() {
                early_write =
                    fractrack_tune::output::write_table(&args.out, &file, t, Some(&command));
            }
            super::output::note(&format!(
                "{}: J = {:.6} m on training, {:.6} m held out ({} evaluations, {}; {:.1} s)",
                t.name,
                mean(&t.training),
                mean(&t.held_out),
                t.minimum.evaluations,
                t.minimum.stop,
                started.elapsed().as_secs_f64()
            ));
        })
    })?;
    early_write?;
    fractrack_tune::output::write_as(&args.out, &file, &tuned, Some(&command))?;
    super::output::stdout(&format!(
        "tuned {} candidates in {:.1} s → {}\n",
        tuned.len(),
        started.elapsed().as_secs_f64(),
        args.out.display()
    ))?;
    Ok(())
}
