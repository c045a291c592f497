//! `forcelab sweep`: runs every variant of a sweep file, each as its own supervised
//! `forcelab run` process, in a pool of `--jobs` workers, and writes `sweep.csv`,
//! `sweep.parquet`, `sweep.json` and `sweep.png`; `forcelab sweep merge` joins shards' outputs.

use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use forcelab_sweep::{
    is_complete, load_sweep, merge_records, record_files, write_outputs, Outputs, Shard, Sweep,
    SweepRecord, SweepRow, Variant,
};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{mpsc, Arc};
use std::time::Instant;

/// `forcelab sweep`.
#[derive(Debug, Clone, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    /// `merge`: join the outputs of a sweep's shards.
    #[command(subcommand)]
    pub action: Option<SweepAction>,
    /// The sweep file (TOML; see scenes/SWEEPS.md).
    #[arg(required = true)]
    pub sweep: Option<PathBuf>,
    /// Output directory (default: out/<sweep file name without .toml>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Variants run at once (default: the number of cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<NonZeroUsize>,
    /// Skip variants whose outputs are complete and whose resolved scene is unchanged.
    #[arg(long)]
    pub resume: bool,
    /// Run only shard K of N: the variants whose index mod N is K-1 (for job arrays).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// Bound each variant's wall-clock time, s (passed to each `forcelab run --timeout`).
    #[arg(long, value_name = "SECONDS", value_parser = crate::video::parse_positive)]
    pub timeout: Option<f64>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// What `forcelab sweep` does besides running a sweep.
#[derive(Debug, Clone, Subcommand)]
pub enum SweepAction {
    /// Join the outputs of a sweep's shards (--shard K/N) into one sweep.csv, sweep.parquet,
    /// sweep.json and sweep.png.
    ///
    /// Each DIR is a sweep's --out directory holding shard records
    /// (sweep.shard-K-of-N.json, or sweep.json); shards may share one directory. Records of
    /// different sweep files are refused; variants no shard has are listed.
    #[command(after_long_help = MERGE_EXIT_HELP)]
    Merge {
        /// The shards' output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where the merged outputs go (default: the first DIR).
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// The exit statuses of `forcelab sweep merge`.
pub const MERGE_EXIT_HELP: &str = "\
Exit status:
  0  every variant of the sweep is there and ended ok
  1  some variant is missing (no shard had it) or did not end ok, or an output could not be
     written
  2  the directories hold no sweep record, an unreadable one, or records of different sweeps";

/// The exit statuses of `forcelab sweep` (shown by `--help`).
pub const SWEEP_EXIT_HELP: &str = "\
Exit status:
  0  every variant ran with status ok
  1  some variant did not (its row in sweep.csv has the status and the error), or the
     outputs could not be written
  2  bad input: the sweep file or its base scene (nothing ran)";

/// One variant to run: its index among the selected rows, scene and output directory.
struct Job {
    row: usize,
    scene: PathBuf,
    dir: PathBuf,
}

/// What a finished `forcelab run` left.
struct Finished {
    row: usize,
    dir: PathBuf,
    code: Option<i32>,
    stderr: String,
    wall_s: f64,
}

/// `forcelab sweep` and `forcelab sweep merge`.
pub fn sweep(args: &SweepArgs) -> ExitCode {
    if let Some(SweepAction::Merge { dirs, out }) = &args.action {
        return merge(dirs, out.as_deref());
    }
    let Some(file) = &args.sweep else {
        eprintln!("error: no sweep file");
        return ExitCode::from(2);
    };
    let sweep = match load_sweep(file) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    match run_sweep(&sweep, args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Runs the selected variants; `Ok(true)` when all of them ended `ok`.
fn run_sweep(sweep: &Sweep, args: &SweepArgs) -> Result<bool> {
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = sweep
            .file
            .file_stem()
            .map(PathBuf::from)
            .unwrap_or_default();
        Path::new("out").join(stem)
    });
    let selected: Vec<&Variant> = match args.shard {
        Some(shard) => shard.select(&sweep.variants),
        None => sweep.variants.iter().collect(),
    };
    let mut rows = Vec::with_capacity(selected.len());
    let mut jobs = Vec::new();
    let mut skipped = 0usize;
    for variant in selected {
        let dir = out.join("runs").join(&variant.id);
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        let (row, job, resumed) = prepare(sweep, variant, &dir, args.resume)?;
        skipped += usize::from(resumed);
        if let Some(job) = job {
            jobs.push(Job {
                row: rows.len(),
                ..job
            });
        }
        rows.push(row);
    }
    let total = jobs.len();
    run_pool(jobs, &mut rows, args)?;
    let record = SweepRecord::new(sweep, args.shard, &rows);
    let stem = match args.shard {
        Some(s) => format!("sweep.shard-{}-of-{}", s.index, s.count),
        None => "sweep".to_string(),
    };
    let outputs = write_outputs(&out, &stem, &record)
        .with_context(|| format!("cannot write the sweep's outputs in {}", out.display()))?;
    let plotted = report_plot(&outputs);
    let c = &record.counts;
    say!(
        "{}: {} variants: {} ran, {} skipped; {} ok, {} invalid, {} failed; {}",
        sweep.file.display(),
        c.variants,
        total,
        skipped,
        c.ok,
        c.invalid,
        c.failed,
        outputs.csv.display()
    );
    Ok(c.ok == c.variants && plotted)
}

/// Says where `sweep.png` went, or why it could not be drawn; false for the latter.
fn report_plot(outputs: &Outputs) -> bool {
    match &outputs.plot {
        Some(Err(e)) => {
            eprintln!("error: sweep.png not drawn: {e}");
            false
        }
        Some(Ok(png)) => {
            say!("plot in {}", png.display());
            true
        }
        None => true,
    }
}

/// `forcelab sweep merge DIR... [--out DIR]`.
fn merge(dirs: &[PathBuf], out: Option<&Path>) -> ExitCode {
    let mut files = Vec::new();
    for dir in dirs {
        match record_files(dir) {
            Ok(f) => files.extend(f),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        }
    }
    let merged = match merge_records(&files) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let Some(out) = out.or(dirs.first().map(PathBuf::as_path)) else {
        return ExitCode::from(2);
    };
    let outputs =
        match std::fs::create_dir_all(out).and_then(|()| write_outputs(out, "sweep", &merged)) {
            Ok(o) => o,
            Err(e) => {
                eprintln!(
                    "error: cannot write the merged outputs in {}: {e}",
                    out.display()
                );
                return ExitCode::FAILURE;
            }
        };
    let plotted = report_plot(&outputs);
    for id in merged.missing.iter().take(20) {
        eprintln!("missing: {id} (no shard has it)");
    }
    if merged.missing.len() > 20 {
        eprintln!(
            "missing: … {} more (sweep.json lists them all)",
            merged.missing.len() - 20
        );
    }
    let c = &merged.counts;
    say!(
        "merged {} records: {} of {} variants; {} ok, {} invalid, {} failed, {} missing; {} (results {})",
        files.len(),
        c.variants,
        merged.variant_count,
        c.ok,
        c.invalid,
        c.failed,
        merged.missing.len(),
        outputs.csv.display(),
        &merged.results_sha256[..12.min(merged.results_sha256.len())]
    );
    if c.ok == merged.variant_count && merged.missing.is_empty() && plotted {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

/// Writes the variant's resolved scene into `dir`; returns its row (final when it is
/// invalid or skipped), the job to run, if any, and whether `--resume` skipped it.
fn prepare(
    sweep: &Sweep,
    variant: &Variant,
    dir: &Path,
    resume: bool,
) -> Result<(SweepRow, Option<Job>, bool)> {
    let scene = dir.join("scene.toml");
    let mut row = SweepRow {
        variant: variant.clone(),
        status: String::new(),
        error: String::new(),
        run_wall_s: None,
        summary: serde_json::Map::new(),
    };
    let text = match sweep.resolve(variant, &scene) {
        Ok(text) => text,
        Err(e) => {
            // The refused text is still written, so that `forcelab check` can show why.
            if let Ok(text) = sweep.resolve_unchecked(variant) {
                write_scene(&scene, &text)?;
            }
            remove_outputs(dir);
            row.status = "invalid".into();
            row.error = e.to_string();
            return Ok((row, None, false));
        }
    };
    if resume && is_complete(dir, &text) {
        read_summary(dir, &mut row);
        read_outcome(dir, &mut row);
        return Ok((row, None, true));
    }
    write_scene(&scene, &text)?;
    // A row left by an earlier run must not outlive the run that replaces it (absent is what
    // is wanted; one that cannot be removed is rewritten when this run ends).
    let _ = std::fs::remove_file(dir.join(OUTCOME_FILE));
    let job = Job {
        row: 0,
        scene,
        dir: dir.to_path_buf(),
    };
    Ok((row, Some(job), false))
}

/// Writes `text` to `path`.
fn write_scene(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// Removes the outputs an earlier run left in `dir` (the variant is now invalid).
fn remove_outputs(dir: &Path) {
    for name in [
        "log.csv",
        "summary.json",
        "manifest.json",
        "plot.png",
        OUTCOME_FILE,
    ] {
        // A file that is not there is what is wanted; one that cannot be removed leaves a
        // stale output beside the `invalid` row, which sweep.csv still states.
        let _ = std::fs::remove_file(dir.join(name));
    }
}

/// Runs `jobs` on `--jobs` worker threads, filling their rows as they finish.
fn run_pool(jobs: Vec<Job>, rows: &mut [SweepRow], args: &SweepArgs) -> Result<()> {
    let workers = args
        .jobs
        .map(NonZeroUsize::get)
        .or_else(|| {
            std::thread::available_parallelism()
                .ok()
                .map(NonZeroUsize::get)
        })
        .unwrap_or(1)
        .min(jobs.len().max(1));
    let exe = std::env::current_exe().context("cannot find the forcelab binary")?;
    let stop = Arc::new(AtomicBool::new(false));
    for signal in signal_hook::consts::TERM_SIGNALS {
        // The children get the terminal's signal too and stop with status `interrupted`;
        // this process stops starting new ones and writes sweep.csv.
        signal_hook::flag::register(*signal, Arc::clone(&stop))
            .context("cannot install the signal handlers")?;
    }
    let bar = progress_bar(jobs.len(), args.quiet);
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<Finished>();
    let (mut done, mut failed) = (0usize, 0usize);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            let tx = tx.clone();
            let (jobs, next, stop, exe) = (&jobs, &next, &stop, &exe);
            scope.spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let Some(job) = jobs.get(next.fetch_add(1, Ordering::Relaxed)) else {
                        break;
                    };
                    if tx.send(run_one(exe, job, args.timeout)).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        for finished in rx {
            let row = &mut rows[finished.row];
            fill_row(row, &finished.dir, &finished);
            if let Err(e) = write_outcome(&finished.dir, row) {
                eprintln!("warning: {e:#} (--resume will read the row from summary.json)");
            }
            done += 1;
            failed += usize::from(row.status != "ok");
            if let Some(bar) = &bar {
                bar.set_message(format!("{done} finished, {failed} failed"));
                bar.inc(1);
            }
        }
    });
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    for job in &jobs {
        let row = &mut rows[job.row];
        if row.status.is_empty() {
            row.status = "interrupted".into();
            row.error = "not run: the sweep was interrupted".into();
        }
    }
    Ok(())
}

/// The sweep's bar, on a terminal only.
fn progress_bar(len: usize, quiet: bool) -> Option<ProgressBar> {
    (!quiet && std::io::stderr().is_terminal()).then(|| {
        let bar = ProgressBar::new(len as u64);
        bar.set_style(
            ProgressStyle::with_template(
                "{bar:40} {pos}/{len} variants  {msg}  {elapsed} [{eta} left]",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        bar.set_message("0 finished, 0 failed");
        bar
    })
}

/// Runs `forcelab run SCENE --out DIR --quiet` for `job` and waits for it.
fn run_one(exe: &Path, job: &Job, timeout: Option<f64>) -> Finished {
    let start = Instant::now();
    let mut command = Command::new(exe);
    command
        .arg("run")
        .arg(&job.scene)
        .arg("--out")
        .arg(&job.dir)
        .arg("--quiet")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    if let Some(t) = timeout {
        command.arg("--timeout").arg(t.to_string());
    }
    let (code, stderr) = match command.output() {
        Ok(o) => (
            o.status.code(),
            String::from_utf8_lossy(&o.stderr).into_owned(),
        ),
        Err(e) => (None, format!("cannot start {}: {e}", exe.display())),
    };
    Finished {
        row: job.row,
        dir: job.dir.clone(),
        code,
        stderr,
        wall_s: start.elapsed().as_secs_f64(),
    }
}

/// The row of a finished variant, from its `summary.json` or, without one, its exit status
/// and last words.
fn fill_row(row: &mut SweepRow, dir: &Path, finished: &Finished) {
    row.run_wall_s = Some(finished.wall_s);
    read_summary(dir, row);
    let last_words = || {
        finished
            .stderr
            .lines()
            .rev()
            .find(|l| !l.trim().is_empty())
            .map(|l| l.trim().trim_start_matches("error: ").to_string())
            .unwrap_or_default()
    };
    if row.status.is_empty() {
        row.status = match finished.code {
            Some(2) => "invalid",
            Some(3) => "crashed",
            Some(4) => "timeout",
            _ => "error",
        }
        .into();
        row.error = last_words();
    } else if row.status != "ok" && row.error.is_empty() {
        row.error = last_words();
    }
    if finished.code == Some(2) {
        // Bad input found by the run rather than the scene reader (a joint outside its URDF
        // limits, parameters the plugin refused): the variant is invalid too.
        row.status = "invalid".into();
    }
}

/// Fills the row's status, error and summary from `dir/summary.json`, if it is there.
fn read_summary(dir: &Path, row: &mut SweepRow) {
    let Ok(bytes) = std::fs::read(dir.join("summary.json")) else {
        return;
    };
    let Ok(serde_json::Value::Object(summary)) = serde_json::from_slice(&bytes) else {
        return;
    };
    let text = |key: &str| {
        summary
            .get(key)
            .and_then(|v| v.as_str())
            .unwrap_or_default()
    };
    row.status = text("status").to_string();
    row.error = text("error").to_string();
    row.summary = summary;
}

/// The file beside a variant's outputs that keeps its row's status, error and wall time for
/// `--resume` (`summary.json` alone does not say that a run refused its input).
const OUTCOME_FILE: &str = "sweep_row.json";

/// Writes the row's status, error and `run_wall_s` to `dir/sweep_row.json`.
fn write_outcome(dir: &Path, row: &SweepRow) -> Result<()> {
    let outcome = serde_json::json!({
        "id": row.variant.id,
        "status": row.status,
        "error": row.error,
        "run_wall_s": row.run_wall_s,
    });
    let path = dir.join(OUTCOME_FILE);
    std::fs::write(&path, format!("{outcome:#}\n"))
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Reads back what [`write_outcome`] wrote, if it is there.
fn read_outcome(dir: &Path, row: &mut SweepRow) {
    let Ok(bytes) = std::fs::read(dir.join(OUTCOME_FILE)) else {
        return;
    };
    let Ok(outcome) = serde_json::from_slice::<serde_json::Value>(&bytes) else {
        return;
    };
    if let Some(status) = outcome.get("status").and_then(|v| v.as_str()) {
        row.status = status.to_string();
    }
    if let Some(error) = outcome.get("error").and_then(|v| v.as_str()) {
        row.error = error.to_string();
    }
    row.run_wall_s = outcome
        .get("run_wall_s")
        .and_then(serde_json::Value::as_f64);
}
