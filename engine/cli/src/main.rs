//! `forcelab`: run, check and inspect force-control co-simulation scenes.

#![forbid(unsafe_code)]
// The clap doc comments are the `--help` text, where `<scene name>` is plain text.
#![allow(rustdoc::invalid_html_tags)]

#[macro_use]
mod output;
mod bench;
mod bench_sweep;
mod commands;
mod jobs;
mod new_controller;
mod plot_cmd;
mod plugin_cmd;
mod progress;
mod still;
mod supervise;
mod sweep_cmd;
mod video;

use clap::{Parser, Subcommand};
use jobs::Job;
use std::path::PathBuf;
use std::process::ExitCode;

/// forcelab: a Rapier co-simulator for robot force and impact control.
#[derive(Debug, Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scene: writes log.csv, summary.json and manifest.json (and a video on request).
    ///
    /// With --video or --frames, frames are sampled from simulated time at the frame rate and
    /// rendered off-screen on a separate thread. Without a graphics adapter the run still
    /// completes and writes its outputs; the command then reports the video error and exits
    /// with a non-zero status.
    ///
    /// The simulation runs in a supervised child process: whatever the plugin does (a
    /// segfault, an abort, an exit, a hang), this process writes summary.json with the status
    /// and what happened, keeps log.csv up to its last whole row and draws plot.png.
    /// SIGINT, SIGTERM and SIGHUP stop the run at the next tick; a second one kills it.
    #[command(after_long_help = jobs::EXIT_STATUS_HELP)]
    Run(jobs::RunArgs),
    /// Run a scene headless up to a simulated instant and write one PNG image of it.
    #[command(after_long_help = jobs::EXIT_STATUS_HELP)]
    Render(jobs::RenderArgs),
    /// Validate a scene, its URDF and its plugin without running it.
    ///
    /// The plugin is loaded, and its instance created and destroyed, in a supervised child
    /// process: a plugin that crashes there gets exit status 3, not a dead forcelab.
    #[command(after_long_help = jobs::EXIT_STATUS_HELP)]
    Check(jobs::CheckArgs),
    /// Run every variant of a sweep file (a base scene and axes over its keys) and write
    /// sweep.csv and sweep.parquet (one row per variant), sweep.json and sweep.png.
    ///
    /// Each variant's resolved scene is written to DIR/runs/<id>/scene.toml, where its
    /// outputs go; it re-runs alone with `forcelab run`. Variants run in parallel (--jobs),
    /// each as its own supervised `forcelab run` process: one that crashes, hangs or
    /// errors gets its status and error in its row, and the others go on. `forcelab sweep
    /// merge DIR...` joins the outputs of its shards (--shard K/N).
    #[command(after_long_help = sweep_cmd::SWEEP_EXIT_HELP)]
    Sweep(sweep_cmd::SweepArgs),
    /// Plot columns of a finished run's log.csv (PNG or SVG by the extension of --out).
    Plot {
        /// The log file.
        log: PathBuf,
        /// Columns to plot, comma-separated (default: the paper-style figure).
        #[arg(long, value_delimiter = ',')]
        channels: Option<Vec<String>>,
        /// Output file (default: plot.png, or channels.png with --channels, beside the log).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Inspect a controller plugin (`info`) or try it for a few hundred ticks (`check`).
    Plugin {
        #[command(subcommand)]
        what: plugin_cmd::PluginCommand,
    },
    /// Benchmarks (timings of this machine; nothing is asserted).
    Bench {
        #[command(subcommand)]
        what: BenchTarget,
    },
    /// Create a controller plugin project (Rust, C or C++) that builds and runs as generated:
    /// the plugin (a joint PD holding the DD Arm II), its build files, a scene and a README.
    NewController(new_controller::NewControllerArgs),
    /// The supervised child process of `run`, `render` and `check` (internal: started by
    /// forcelab itself, it reports its progress on stdout and takes orders on stdin).
    #[command(name = supervise::CHILD_COMMAND, hide = true)]
    Child {
        #[command(subcommand)]
        job: ChildJob,
    },
}

/// What a supervised child runs: the same arguments as the parent's command.
#[derive(Debug, Subcommand)]
enum ChildJob {
    /// `forcelab run`.
    Run(jobs::RunArgs),
    /// `forcelab render`.
    Render(jobs::RenderArgs),
    /// `forcelab check`.
    Check(jobs::CheckArgs),
}

impl From<ChildJob> for Job {
    fn from(job: ChildJob) -> Self {
        match job {
            ChildJob::Run(a) => Job::Run(a),
            ChildJob::Render(a) => Job::Render(a),
            ChildJob::Check(a) => Job::Check(a),
        }
    }
}

/// What `forcelab bench` times.
#[derive(Debug, Subcommand)]
enum BenchTarget {
    /// Time the host implementations of the paper's Fig. 3 routines on the DD Arm II and
    /// compare them with the MC3200 times.
    Routines {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Time `forcelab sweep`: a beam-rig sweep with --jobs 1 and --jobs 2 (the speed-up),
    /// the sweep's own overhead beyond its runs, and a merge of its two shards.
    Sweep(bench_sweep::SweepBenchArgs),
}

fn main() -> ExitCode {
    let code = command(Cli::parse().command);
    match output::stdout_error() {
        Some(e) if code == ExitCode::SUCCESS => {
            eprintln!("error: cannot write to standard output: {e}");
            ExitCode::FAILURE
        }
        _ => code,
    }
}

/// Does the command; its exit status.
fn command(command: Command) -> ExitCode {
    match command {
        Command::Run(args) => supervise::main(Job::Run(args)),
        Command::Render(args) => supervise::main(Job::Render(args)),
        Command::Check(args) => supervise::main(Job::Check(args)),
        Command::Sweep(args) => sweep_cmd::sweep(&args),
        Command::Child { job } => supervise::child_main(job.into()),
        Command::Plugin { what } => plugin_cmd::plugin(&what),
        Command::NewController(args) => new_controller::main(&args),
        Command::Plot { log, channels, out } => exit_status(plot_cmd::plot(&log, channels, out)),
        Command::Bench {
            what: BenchTarget::Routines { json },
        } => exit_status(bench::routines(json)),
        Command::Bench {
            what: BenchTarget::Sweep(args),
        } => exit_status(bench_sweep::sweep(&args)),
    }
}

/// Prints the error of a command that does not run a simulation; exit status 1 with one.
fn exit_status(result: anyhow::Result<()>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
