//! `forcelab`: run, check and inspect force-control co-simulation scenes.

// The clap doc comments are the `--help` text, where `<scene name>` is plain text.
#![allow(rustdoc::invalid_html_tags)]

#[macro_use]
mod output;
mod bench;
mod commands;
mod plot_cmd;
mod progress;
mod still;
mod video;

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
    /// Run a scene: writes log.csv, summary.json and manifest.json (and a video on request).
    ///
    /// With --video or --frames, frames are sampled from simulated time at the frame rate and
    /// rendered off-screen on a separate thread. Without a graphics adapter the run still
    /// completes and writes its outputs; the command then reports the video error and exits
    /// with a non-zero status.
    Run {
        /// The scene file (TOML).
        scene: PathBuf,
        /// Output directory (default: the scene's output.dir, else out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
        /// Film the run into this H.264 MP4 file (settings from the scene's [video] table).
        #[arg(long, value_name = "PATH", conflicts_with = "frames")]
        video: Option<PathBuf>,
        /// Film the run as numbered PNG files (frame_000000.png, ...) in this directory.
        #[arg(long, value_name = "DIR")]
        frames: Option<PathBuf>,
        /// Video frames per second (overrides video.fps; default 30).
        #[arg(long, value_name = "F", value_parser = video::parse_fps)]
        fps: Option<f64>,
        /// Image size, e.g. 1280x720 (overrides video.width_px / video.height_px).
        #[arg(long, value_name = "WxH", value_parser = video::parse_size)]
        size: Option<(u32, u32)>,
        /// Simulated seconds per video second (overrides video.speed; 0.05 = 20× slow motion).
        #[arg(long, value_name = "S", value_parser = video::parse_positive)]
        speed: Option<f64>,
        /// Encode the MP4 with the `ffmpeg` program (libx264, smaller files) when it is on
        /// PATH; without it, or without this flag, the built-in encoder is used.
        #[arg(long)]
        ffmpeg: bool,
    },
    /// Run a scene headless up to a simulated instant and write one PNG image of it.
    Render {
        /// The scene file (TOML).
        scene: PathBuf,
        /// The PNG file to write.
        png: PathBuf,
        /// Simulated time of the image: 1.5s, 1.5 or 1500ms (the first physics step at or
        /// after it).
        #[arg(long, value_name = "T", value_parser = video::parse_time)]
        at: f64,
        /// Image size, e.g. 1280x720 (overrides the scene's [video] table).
        #[arg(long, value_name = "WxH", value_parser = video::parse_size)]
        size: Option<(u32, u32)>,
        /// Keep the run's outputs in this directory (default: a temporary one, removed).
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
    /// Benchmarks (timings of this machine; nothing is asserted).
    Bench {
        #[command(subcommand)]
        what: BenchTarget,
    },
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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scene,
            out,
            quiet,
            video,
            frames,
            fps,
            size,
            speed,
            ffmpeg,
        } => {
            let video = commands::VideoArgs {
                video,
                frames,
                ffmpeg,
                overrides: video::VideoOverrides { size, fps, speed },
            };
            commands::run(&scene, out, quiet, video)
        }
        Command::Render {
            scene,
            png,
            at,
            size,
            out,
            quiet,
        } => still::render_still(&still::StillRequest {
            scene,
            at_s: at,
            png,
            out,
            size,
            quiet,
        }),
        Command::Check { scene } => commands::check(&scene),
        Command::Plot { log, channels, out } => plot_cmd::plot(&log, channels, out),
        Command::Bench {
            what: BenchTarget::Routines { json },
        } => bench::routines(json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
