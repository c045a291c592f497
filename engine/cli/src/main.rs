//! `forcelab`: run, check and inspect force-control co-simulation scenes.

mod commands;
mod plot_cmd;

use clap::{Parser, Subcommand};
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
    /// Run a scene: writes log.csv, summary.json and manifest.json.
    Run {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Output directory (default: the scene's output.dir, else out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Validate a scene, its URDF and its plugin without running it.
    Check {
        /// The scene file (TOML).
        scene: PathBuf,
    },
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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run { scene, out, quiet } => commands::run(&scene, out, quiet),
        Command::Check { scene } => commands::check(&scene),
        Command::Plot { log, channels, out } => plot_cmd::plot(&log, channels, out),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
