//! `fractrack study STUDY.toml [--out DIR] [--shard K/N] [--resume] [--run K]` and
//! `fractrack study merge SHARD_DIR… --out DIR` (docs/studies.md).
//!
//! - A study plans every run first (every mistake of the file is an error naming the key and
//!   value, and nothing runs), then runs them in parallel (rayon; `--threads N` or
//!   `RAYON_NUM_THREADS`), writing `DIR/runs.csv` and `DIR/failures.csv` in run order as the
//!   runs finish (and `DIR/runs.parquet` once they are all in, when the time series are
//!   Parquet), then `DIR/summary.csv` and `DIR/ranking.csv`, and the time series that
//!   `[study] timeseries` asks for under `DIR/runs/K/` (what `fractrack run` writes:
//!   `timeseries.csv`, `metrics.json`, `scenario.toml`), then the report (`DIR/report.html`
//!   and `DIR/figures/`, docs/studies.md §2; `--no-report` leaves it out). It exits 0 when
//!   every run was attempted, whatever their status, and says on stderr how many failed or
//!   diverged.
//! - `--shard K/N` runs only the runs with `run mod N = K` into a shard directory (no
//!   statistics); `fractrack study merge` checks that the shards are of one study and cover
//!   every run once, and writes what the whole study would have, byte for byte.
//! - `--resume` keeps the runs already recorded in `DIR` and runs the rest.
//! - `--run K` re-runs run K alone into `DIR` as `fractrack run` would; its metrics are row K
//!   of `runs.csv` exactly.

use std::fs;
use std::path::{Path, PathBuf};

use anyhow::Context;
use fractrack_results::study::Status;
use fractrack_study::aggregate::StudyStats;
use fractrack_study::output;
use fractrack_study::plan::Plan;
use fractrack_study::shard::Shard;
use fractrack_study::study_file::StudyFile;
use fractrack_study::study_run::{Counts, StudyRun, StudyTermination};
use fractrack_study::warnings;

use super::common::{Progress, TimeseriesArgs};

/// Options of `fractrack study`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct StudyArgs {
    #[command(subcommand)]
    pub command: Option<StudyCommand>,
    /// The study file (TOML: [study], [grid], [random]).
    #[arg(required = true)]
    pub study: Option<PathBuf>,
    /// Output directory (default: `study-<name>` in the current directory).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only the runs with `run mod N = K` into a shard directory (`K/N`, 0 ≤ K < N).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Keep the runs already recorded in the output directory and run the rest.
    #[arg(long)]
    pub resume: bool,
    /// Re-run run K alone, with the full outputs of `fractrack run` (figures included).
    #[arg(long, value_name = "K", conflicts_with_all = ["shard", "resume"])]
    pub run: Option<u64>,
    /// With `--run K`: do not draw the figures (DIR/figures/).
    #[arg(long, requires = "run")]
    pub no_figures: bool,
    /// Worker threads (default: RAYON_NUM_THREADS, else one per core).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Replace (or remove) files in the output directory that fractrack did not write (by
    /// default such a file is an error).
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub timeseries: TimeseriesArgs,
    /// Do not write the report (`report.html` and `figures/`); the tables are written anyway.
    #[arg(long)]
    pub no_report: bool,
}

/// `fractrack study merge`.
#[derive(Debug, clap::Subcommand)]
pub enum StudyCommand {
    /// Merge shard directories of one study into the files of the whole study.
    Merge {
        /// The shard directories (written by `fractrack study … --shard K/N`).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// Replace (or remove) files in the output directory that fractrack did not write.
        #[arg(long)]
        force: bool,
        /// Do not write the report (`report.html` and `figures/`).
        #[arg(long)]
        no_report: bool,
        /// Plan the merge from this study file (its paths, on this machine) instead of the
        /// first shard's `study.toml`, whose paths are those of the machine that ran it; every
        /// shard must still be of the same study.
        #[arg(long, value_name = "STUDY.toml")]
        study: Option<PathBuf>,
    },
}

/// The worker threads (`--threads`, else `RAYON_NUM_THREADS`, at most one per core: said on
/// stderr when clamped).
pub fn pool(threads: Option<usize>) -> anyhow::Result<rayon::ThreadPool> {
    let p = fractrack_study::threads::worker_pool(threads)?;
    if let Some(n) = p.clamped_from {
        super::output::note(&format!(
            "{} {n}: this machine has {} cores; running on {} threads (the results do not \
             depend on the count)",
            p.requested_by, p.threads, p.threads
        ));
    }
    Ok(p.pool)
}

fn plan_of(path: &Path) -> anyhow::Result<Plan> {
    let study = StudyFile::from_file(path)?;
    Ok(Plan::new(study)?)
}

pub fn execute_cmd(args: StudyArgs) -> anyhow::Result<()> {
    if let Some(StudyCommand::Merge {
        shards,
        out,
        force,
        no_report,
        study,
    }) = args.command
    {
        let fresh = !out.exists();
        fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
        fractrack_results::manifest::guard(&out, force);
        let merging = Merging {
            shards: &shards,
            out: &out,
            study: study.as_deref(),
            threads: args.threads,
            report: !no_report,
        };
        let merged =
            prepare_report(&out, !no_report).and_then(|()| merge(&merging, &args.timeseries));
        if merged.is_err() && fresh {
            // a refused merge changes nothing: not even the directory it would have made
            super::common::remove_fresh_dir(&out);
        }
        return merged;
    }
    let Some(path) = args.study else {
        anyhow::bail!("missing the study file");
    };
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let plan = plan_of(&path)?;
    let out = args
        .out
        .unwrap_or_else(|| PathBuf::from(format!("study-{}", plan.study().name)));
    fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    fractrack_results::manifest::guard(&out, args.force);
    if let Some(k) = args.run {
        // one writer of the directory at a time, as for the whole study
        let _lock = fractrack_results::lock::DirLock::acquire(&out)?;
        let spec = plan.run(k).with_context(|| {
            format!(
                "--run {k}: the study has runs 0 … {}",
                plan.len().saturating_sub(1)
            )
        })?;
        if spec
            .parse()
            .is_ok_and(|s| fractrack_study::scenario_api::is_lagged(&s))
        {
            // a lagged-unicycle run: its tracker run, the files `fractrack run` writes for it
            let r = fractrack_study::runner::run_full(&spec, &out, &args.timeseries.options(None))?;
            if r.status == Status::Failed {
                anyhow::bail!("run {k} failed: {}", r.message);
            }
            super::output::stdout(&format!(
                "run {k} (cell {}, replicate {}, seed {}): {} → {}\n",
                spec.cell,
                spec.replicate,
                spec.seed,
                r.status.as_str(),
                out.display()
            ))?;
            if r.status != Status::Ok {
                anyhow::bail!("run {k} stopped: {}", r.message);
            }
            return Ok(());
        }
        let built = fractrack_study::runner::build(&spec, &args.timeseries.options(None))
            .map_err(|message| anyhow::anyhow!("run {k} failed: {message}"))?;
        let written = super::run::run_built(
            &built,
            &out,
            &format!("fractrack study {} --run {k}", path.display()),
            !args.no_figures,
        )?;
        super::output::stdout(&format!(
            "{}run {k} (cell {}, replicate {}, seed {}): {} → {}\nwrote {}\n",
            written.table,
            spec.cell,
            spec.replicate,
            spec.seed,
            if written.incomplete.is_some() {
                Status::Diverged
            } else {
                Status::Ok
            }
            .as_str(),
            out.display(),
            written.files.join(", ")
        ))?;
        written.warn(&format!("run {k}"))?;
        return Ok(());
    }
    prepare_report(&out, shard.is_none() && !args.no_report)?;
    let pool = pool(args.threads)?;
    let mut bar = Progress::default();
    let outcome = pool.install(|| {
        StudyRun::new(&plan, &out)
            .shard(shard)
            .resume(args.resume)
            .timeseries(args.timeseries.options(None))
            .cancel_on(super::interrupt::graceful())
            .observe(&mut bar)
            .execute()
    })?;
    if let Some(stats) = &outcome.stats {
        pool.install(|| report(&plan, stats, &out, !args.no_report))?;
    }
    if outcome.termination == StudyTermination::Interrupted {
        let (recorded, all) = outcome.recorded;
        let shard_arg = shard.map_or(String::new(), |s| format!(" --shard {s}"));
        return Err(super::interrupt::Interrupted(format!(
            "interrupted: {recorded} of the {all} runs{} are recorded in {}; \
             `fractrack study {}{shard_arg} --out {} --resume` runs the other {}",
            shard.map_or(String::new(), |s| format!(" of shard {s}")),
            fractrack_results::escape::shown(&out),
            super::common::shell_word(&path),
            super::common::shell_word(&out),
            all - recorded
        ))
        .into());
    }
    report_counts(shard, outcome.counts, &out);
    warn_idle_schedulers(&plan, &out)?;
    warn_gains(&out)?;
    Ok(())
}

/// The runs of `dir`'s `warnings.csv` whose gains look unsuited to the robot
/// ([`fractrack_sim::gain_check`]), counted by kind on stderr, with the tuned tables.
fn warn_gains(dir: &Path) -> anyhow::Result<()> {
    use fractrack_results::gain_warning::{DRIVE_SATURATED, OFF_PATH, thresholds_text};
    let (rows, _) = warnings::read(&dir.join(warnings::WARNINGS_CSV))?;
    let count = |kind: &str| rows.iter().filter(|(_, w)| w == kind).count();
    let (saturated, off) = (count(DRIVE_SATURATED), count(OFF_PATH));
    if saturated + off == 0 {
        return Ok(());
    }
    super::output::note(&format!(
        "warning: {saturated} runs spent most control steps at the torque limit \
         ({DRIVE_SATURATED}) and {off} ended far off the path ({OFF_PATH}) — warned when {}; \
         {} lists them; {}",
        thresholds_text(),
        dir.join(warnings::WARNINGS_CSV).display(),
        fractrack_sim::gain_check::advice("")
    ));
    Ok(())
}

/// The runs of `dir`'s `warnings.csv` whose gain scheduler never fired, on stderr, by cell
/// (at most [`CELLS_LISTED`] cells, a few run numbers each; `warnings.csv` lists them all).
fn warn_idle_schedulers(plan: &Plan, dir: &Path) -> anyhow::Result<()> {
    const CELLS_LISTED: usize = 5;
    const RUNS_LISTED: usize = 4;
    let (rows, _) = warnings::read(&dir.join(warnings::WARNINGS_CSV))?;
    let mut by_cell: Vec<(usize, Vec<u64>)> = Vec::new();
    for (run, w) in rows {
        if w != warnings::SCHEDULER_IDLE {
            continue;
        }
        let Some(spec) = plan.run(run) else { continue };
        match by_cell.last_mut() {
            Some((c, runs)) if *c == spec.cell => runs.push(run),
            _ => by_cell.push((spec.cell, vec![run])),
        }
    }
    if by_cell.is_empty() {
        return Ok(());
    }
    let total: usize = by_cell.iter().map(|(_, r)| r.len()).sum();
    let mut cells: Vec<String> = by_cell
        .iter()
        .take(CELLS_LISTED)
        .map(|(c, runs)| {
            let mut listed: Vec<String> =
                runs.iter().take(RUNS_LISTED).map(u64::to_string).collect();
            if runs.len() > RUNS_LISTED {
                listed.push("…".to_owned());
            }
            format!(
                "cell {c} ({}): {} of {} runs (run {})",
                plan.describe_cell(*c),
                runs.len(),
                plan.study().replicates,
                listed.join(", ")
            )
        })
        .collect();
    if by_cell.len() > CELLS_LISTED {
        cells.push(format!("and {} more cells", by_cell.len() - CELLS_LISTED));
    }
    super::output::note(&format!(
        "warning: in {total} runs the gain scheduler never fired a rule, so every gain stayed at \
         its output's default (or the fallback gains): they were fixed-gain runs — {}; {} lists \
         them, and their metrics.json (where a run directory is written) says \
         \"scheduler_idle\": true",
        cells.join("; "),
        dir.join(warnings::WARNINGS_CSV).display()
    ));
    Ok(())
}

/// Before any run: a report that fractrack did not write is in the way (an error naming it,
/// unless `--force`); without a report to write, an earlier one of fractrack's goes, so that
/// no page describes other runs than the directory's.
fn prepare_report(out: &Path, report: bool) -> anyhow::Result<()> {
    let page = out.join(fractrack_report::REPORT_FILE);
    if report {
        fractrack_results::manifest::ensure_replaceable(&page)?;
    } else {
        fractrack_results::manifest::remove_if_ours(&page)?;
    }
    Ok(())
}

/// With `report`, the report of a complete study directory whose statistics are `stats`.
fn report(plan: &Plan, stats: &StudyStats<'_>, out: &Path, report: bool) -> anyhow::Result<()> {
    if report {
        let results = fractrack_study::results::collect(
            plan,
            stats,
            out,
            &fractrack_report::STUDY_REPORT_METRICS,
        )
        .with_context(|| format!("cannot write the report under {}", out.display()))?;
        let files = fractrack_report::write_study_report(
            &results,
            out,
            &fractrack_report::StudyReportOptions::default(),
        )
        .with_context(|| format!("cannot write the report under {}", out.display()))?;
        super::output::note(&format!("report: {}", files.html.display()));
    }
    Ok(())
}

fn report_counts(shard: Option<Shard>, c: Counts, out: &Path) {
    let which = shard.map_or(String::new(), |s| format!(" of shard {s}"));
    super::output::note(&format!(
        "{} runs{which} run now: {} ok, {} diverged, {} failed (failures.csv) → {}",
        c.ok + c.diverged + c.failed,
        c.ok,
        c.diverged,
        c.failed,
        out.display()
    ));
}

/// What `fractrack study merge` merges, into where, planned from which file.
struct Merging<'a> {
    shards: &'a [PathBuf],
    out: &'a Path,
    /// `--study`: plan from this file rather than the first shard's `study.toml`
    study: Option<&'a Path>,
    threads: Option<usize>,
    report: bool,
}

fn merge(m: &Merging<'_>, ts: &TimeseriesArgs) -> anyhow::Result<()> {
    let (shards, out, threads, report) = (m.shards, m.out, m.threads, m.report);
    let first = shards
        .first()
        .context("merge needs at least one shard directory")?;
    let plan = match m.study {
        Some(path) => plan_of(path)?,
        None => {
            let text = output::read_study_toml(first)?;
            Plan::new(StudyFile::parse(&text, &first.join(output::STUDY_TOML))?)?
        }
    };
    let pool = pool(threads)?;
    let outcome = pool.install(|| {
        StudyRun::new(&plan, out)
            .timeseries(ts.options(None))
            .merge(shards)
    })?;
    if let Some(stats) = &outcome.stats {
        pool.install(|| self::report(&plan, stats, out, report))?;
    }
    // the directory is another process's to take only once the report is written
    drop(outcome);
    super::output::note(&format!(
        "merged {} shards: {} runs → {}",
        shards.len(),
        plan.len(),
        out.display()
    ));
    warn_idle_schedulers(&plan, out)?;
    Ok(())
}
