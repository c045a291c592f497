//! Running a sweep: each selected variant's resolved scene written into `runs/<id>/`, the
//! variants run by a caller's [`VariantRunner`] (each its own process, so that a crashing
//! plugin ends only its variant) on a pool of worker threads, their rows filled from what each
//! run left, and the sweep's outputs written. `forcelab sweep` runs each variant as
//! `forcelab run`; the Python package's `forcelab.sweep` as `python -m forcelab run`.

use crate::axes::Variant;
use crate::error::SweepError;
use crate::file::Sweep;
use crate::record::{write_outputs, Outputs, SweepRecord};
use crate::resume::is_complete;
use crate::row::SweepRow;
use crate::shard::Shard;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Duration;

/// How often the pool asks its observer whether to stop.
pub const POLL_INTERVAL: Duration = Duration::from_millis(50);

/// The file beside a variant's outputs that keeps its row's status, error and wall time for
/// `--resume` (`summary.json` alone does not say that a run refused its input).
pub const OUTCOME_FILE: &str = "sweep_row.json";

/// How a variant's run ended, as its process reported it.
#[derive(Debug, Clone, PartialEq)]
pub struct Finished {
    /// The exit code (`forcelab run`'s statuses: 0 ok, 1 error, 2 bad input, 3 crashed,
    /// 4 timeout, 128 + n interrupted); `None` when the process was ended by a signal or never
    /// started.
    pub code: Option<i32>,
    /// What it wrote to standard error (its last line becomes the row's error when its
    /// `summary.json` gives none).
    pub stderr: String,
    /// Its wall-clock time, s.
    pub wall_s: f64,
}

/// Runs one variant: its resolved scene file, the directory its outputs go to.
pub trait VariantRunner: Sync {
    /// Runs the scene at `scene` with its outputs in `dir`, and waits for it.
    fn run(&self, scene: &Path, dir: &Path) -> Finished;
}

/// What a running sweep tells its caller, and asks it.
pub trait SweepObserver {
    /// Variant `row` finished: `done` of `total` so far, `failed` of them not `ok`.
    fn finished(&mut self, row: &SweepRow, done: usize, failed: usize, total: usize);
    /// A warning (a row whose `sweep_row.json` could not be written).
    fn warning(&mut self, message: &str);
    /// Asked every [`POLL_INTERVAL`] and after each variant: `true` starts no new variant
    /// (those running finish; those not started get status `interrupted`).
    fn should_stop(&mut self) -> bool;
}

/// What a sweep run takes besides its file.
#[derive(Debug, Clone)]
pub struct SweepRun {
    /// The output directory (`sweep.csv`, `runs/<id>/`).
    pub out: PathBuf,
    /// Worker threads (at least 1; never more than the variants to run).
    pub jobs: usize,
    /// Only this shard's variants.
    pub shard: Option<Shard>,
    /// Skip variants whose outputs are complete and whose resolved scene is unchanged.
    pub resume: bool,
}

/// What a finished sweep run reports.
#[derive(Debug, Clone)]
pub struct SweepReport {
    /// The record written to `sweep.json` (its rows and counts).
    pub record: SweepRecord,
    /// Where the outputs went (and whether `sweep.png` was drawn).
    pub outputs: Outputs,
    /// Variants run (not invalid, not skipped by `resume`).
    pub ran: usize,
    /// Variants `resume` skipped.
    pub skipped: usize,
}

impl SweepRun {
    /// The default output directory of `sweep`: `out/<sweep file name without .toml>`.
    pub fn default_out(sweep: &Sweep) -> PathBuf {
        let stem = sweep
            .file
            .file_stem()
            .map(PathBuf::from)
            .unwrap_or_default();
        Path::new("out").join(stem)
    }

    /// The default worker count: the cores this process may use (1 when unknown).
    pub fn default_jobs() -> usize {
        std::thread::available_parallelism().map_or(1, usize::from)
    }
}

/// One variant to run: its index among the selected rows, scene and output directory.
struct Job {
    row: usize,
    scene: PathBuf,
    dir: PathBuf,
}

/// Runs the selected variants of `sweep` with `runner` and writes `sweep.csv`,
/// `sweep.parquet`, `sweep.json` (`sweep.shard-K-of-N.*` for a shard) and `sweep.png`.
pub fn run_sweep(
    sweep: &Sweep,
    settings: &SweepRun,
    runner: &dyn VariantRunner,
    observer: &mut dyn SweepObserver,
) -> Result<SweepReport, SweepError> {
    let selected: Vec<&Variant> = match settings.shard {
        Some(shard) => shard.select(&sweep.variants),
        None => sweep.variants.iter().collect(),
    };
    let mut rows = Vec::with_capacity(selected.len());
    let mut jobs = Vec::new();
    let mut skipped = 0usize;
    for variant in selected {
        let dir = settings.out.join("runs").join(&variant.id);
        std::fs::create_dir_all(&dir).map_err(|e| io_error(&dir, &e))?;
        let (row, job, resumed) = prepare(sweep, variant, &dir, settings.resume)?;
        skipped += usize::from(resumed);
        if let Some(job) = job {
            jobs.push(Job {
                row: rows.len(),
                ..job
            });
        }
        rows.push(row);
    }
    let ran = jobs.len();
    run_pool(&jobs, &mut rows, settings.jobs, runner, observer);
    let record = SweepRecord::new(sweep, settings.shard, &rows);
    let stem = match settings.shard {
        Some(s) => format!("sweep.shard-{}-of-{}", s.index, s.count),
        None => "sweep".to_string(),
    };
    let outputs = write_outputs(&settings.out, &stem, &record).map_err(|e| SweepError::Io {
        path: settings.out.clone(),
        message: format!("cannot write the sweep's outputs: {e}"),
    })?;
    Ok(SweepReport {
        record,
        outputs,
        ran,
        skipped,
    })
}

fn io_error(path: &Path, e: &std::io::Error) -> SweepError {
    SweepError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    }
}

/// Writes the variant's resolved scene into `dir`; returns its row (final when it is
/// invalid or skipped), the job to run, if any, and whether `resume` skipped it.
fn prepare(
    sweep: &Sweep,
    variant: &Variant,
    dir: &Path,
    resume: bool,
) -> Result<(SweepRow, Option<Job>, bool), SweepError> {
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
fn write_scene(path: &Path, text: &str) -> Result<(), SweepError> {
    std::fs::write(path, text).map_err(|e| io_error(path, &e))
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

/// Runs `jobs` on `workers` threads, filling their rows as they finish.
fn run_pool(
    jobs: &[Job],
    rows: &mut [SweepRow],
    workers: usize,
    runner: &dyn VariantRunner,
    observer: &mut dyn SweepObserver,
) {
    let workers = workers.clamp(1, jobs.len().max(1));
    let stop = AtomicBool::new(false);
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<(usize, Finished)>();
    let (mut done, mut failed) = (0usize, 0usize);
    std::thread::scope(|scope| {
        for _ in 0..workers {
            let tx = tx.clone();
            let (next, stop) = (&next, &stop);
            scope.spawn(move || {
                while !stop.load(Ordering::Relaxed) {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    let Some(job) = jobs.get(index) else {
                        break;
                    };
                    if tx.send((index, runner.run(&job.scene, &job.dir))).is_err() {
                        break;
                    }
                }
            });
        }
        drop(tx);
        loop {
            let (index, finished) = match rx.recv_timeout(POLL_INTERVAL) {
                Ok(received) => received,
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if observer.should_stop() {
                        stop.store(true, Ordering::Relaxed);
                    }
                    continue;
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            };
            let Some(job) = jobs.get(index) else {
                continue;
            };
            let row = &mut rows[job.row];
            fill_row(row, &job.dir, &finished);
            if let Err(e) = write_outcome(&job.dir, row) {
                observer.warning(&format!(
                    "{e} (--resume will read the row from summary.json)"
                ));
            }
            done += 1;
            failed += usize::from(row.status != "ok");
            observer.finished(row, done, failed, jobs.len());
            if observer.should_stop() {
                stop.store(true, Ordering::Relaxed);
            }
        }
    });
    for job in jobs {
        let row = &mut rows[job.row];
        if row.status.is_empty() {
            row.status = "interrupted".into();
            row.error = "not run: the sweep was interrupted".into();
        }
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
            Some(3) | None => "crashed",
            Some(4) => "timeout",
            Some(129..=143) => "interrupted",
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

/// Writes the row's status, error and `run_wall_s` to `dir/sweep_row.json`.
fn write_outcome(dir: &Path, row: &SweepRow) -> Result<(), SweepError> {
    let outcome = serde_json::json!({
        "id": row.variant.id,
        "status": row.status,
        "error": row.error,
        "run_wall_s": row.run_wall_s,
    });
    let path = dir.join(OUTCOME_FILE);
    std::fs::write(&path, format!("{outcome:#}\n")).map_err(|e| io_error(&path, &e))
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
