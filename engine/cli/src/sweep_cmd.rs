//! `forcelab sweep`: runs every variant of a sweep file, each as its own supervised
//! `forcelab run` process, in a pool of `--jobs` workers, and writes `sweep.csv`,
//! `sweep.parquet`, `sweep.json` and `sweep.png`; `forcelab sweep merge` joins shards' outputs.

use anyhow::{Context, Result};
use clap::{Args, Subcommand};
use forcelab_sweep::{
    load_sweep, merge_records, record_files, write_outputs, Finished, Outputs, Shard, Sweep,
    SweepObserver, SweepRow, SweepRun, VariantRunner,
};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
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
    let settings = SweepRun {
        out: args
            .out
            .clone()
            .unwrap_or_else(|| SweepRun::default_out(sweep)),
        jobs: args
            .jobs
            .map_or_else(SweepRun::default_jobs, NonZeroUsize::get),
        shard: args.shard,
        resume: args.resume,
    };
    let runner = ProcessRunner {
        exe: std::env::current_exe().context("cannot find the forcelab binary")?,
        timeout: args.timeout,
    };
    let stop = Arc::new(AtomicBool::new(false));
    for signal in signal_hook::consts::TERM_SIGNALS {
        // The children get the terminal's signal too and stop with status `interrupted`;
        // this process stops starting new ones and writes sweep.csv.
        signal_hook::flag::register(*signal, Arc::clone(&stop))
            .context("cannot install the signal handlers")?;
    }
    let mut observer = Progress {
        bar: None,
        quiet: args.quiet,
        stop,
    };
    let report = forcelab_sweep::run_sweep(sweep, &settings, &runner, &mut observer)?;
    if let Some(bar) = &observer.bar {
        bar.finish_and_clear();
    }
    let plotted = report_plot(&report.outputs);
    let c = &report.record.counts;
    say!(
        "{}: {} variants: {} ran, {} skipped; {} ok, {} invalid, {} failed; {}",
        sweep.file.display(),
        c.variants,
        report.ran,
        report.skipped,
        c.ok,
        c.invalid,
        c.failed,
        report.outputs.csv.display()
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

/// Runs each variant as `forcelab run SCENE --out DIR --quiet` (supervised, so a crashing
/// plugin ends only its variant).
struct ProcessRunner {
    exe: PathBuf,
    timeout: Option<f64>,
}

impl VariantRunner for ProcessRunner {
    fn run(&self, scene: &Path, dir: &Path) -> Finished {
        let start = Instant::now();
        let mut command = Command::new(&self.exe);
        command
            .arg("run")
            .arg(scene)
            .arg("--out")
            .arg(dir)
            .arg("--quiet")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped());
        if let Some(t) = self.timeout {
            command.arg("--timeout").arg(t.to_string());
        }
        let (code, stderr) = match command.output() {
            Ok(o) => (
                o.status.code(),
                String::from_utf8_lossy(&o.stderr).into_owned(),
            ),
            Err(e) => (None, format!("cannot start {}: {e}", self.exe.display())),
        };
        Finished {
            code,
            stderr,
            wall_s: start.elapsed().as_secs_f64(),
        }
    }
}

/// The sweep's bar (on a terminal only, made at the first finished variant) and the signal
/// flag.
struct Progress {
    bar: Option<ProgressBar>,
    quiet: bool,
    stop: Arc<AtomicBool>,
}

impl SweepObserver for Progress {
    fn finished(&mut self, _row: &SweepRow, done: usize, failed: usize, total: usize) {
        if self.quiet || !std::io::stderr().is_terminal() {
            return;
        }
        let bar = self.bar.get_or_insert_with(|| {
            let bar = ProgressBar::new(total as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "{bar:40} {pos}/{len} variants  {msg}  {elapsed} [{eta} left]",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            bar
        });
        bar.set_message(format!("{done} finished, {failed} failed"));
        bar.set_position(done as u64);
    }

    fn warning(&mut self, message: &str) {
        eprintln!("warning: {message}");
    }

    fn should_stop(&mut self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}
