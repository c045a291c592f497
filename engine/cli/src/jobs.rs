//! The jobs that run a simulation, `run`, `render` and `check`: their command-line arguments
//! ([`RunArgs`], [`RenderArgs`], [`CheckArgs`], each with the [`Supervision`] options) and
//! [`Job`], one of them. What a job does is in `supervise::child`; how it is supervised in
//! `supervise`.

use crate::video;
use clap::Args;
use std::path::{Path, PathBuf};

/// The exit statuses of `run`, `render` and `check` (shown by `--help`, and in README.md).
pub const EXIT_STATUS_HELP: &str = "\
Exit status:
  0        ok
  1        error: the run stopped at an error (a plugin's Error or Fatal status, a NaN command,
           a blow-up), or a video could not be made
  2        bad input: the scene, its URDF or the plugin cannot be used (malformed, out of
           range, not found, wrong ABI, refused its parameters), or bad arguments
  3        crashed: the simulation process died (a signal such as SIGSEGV or SIGABRT, or an
           exit() from inside the plugin); summary.json says \"crashed\" and what happened
  4        timeout: a step slower than controller.max_step_ms, or the run over
           safety.max_wall_s or --timeout
  129/130/143  interrupted by SIGHUP/SIGINT/SIGTERM (128 + the signal's number)

The simulation runs in a supervised child process (the same binary); --in-process or
FORCELAB_IN_PROCESS=1 runs it in this one instead (for a debugger).";

/// How a job's simulation is run: supervised (the default) or in this process, and its
/// wall-clock bound.
#[derive(Debug, Clone, Default, Args)]
pub struct Supervision {
    /// Run the simulation in this process, not in a supervised child: for debugging under
    /// gdb (also FORCELAB_IN_PROCESS=1). A crash of the plugin then ends forcelab itself.
    #[arg(long)]
    pub in_process: bool,
    /// Bound the run's wall-clock time, s: past it the run stops at the end of a tick with
    /// status `timeout` (exit 4), and a run that does not stop is killed 2 s later.
    #[arg(long, value_name = "SECONDS", value_parser = video::parse_positive)]
    pub timeout: Option<f64>,
}

/// `forcelab run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// Output directory (default: the scene's output.dir, else out/<scene name>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Film the run into this H.264 MP4 file (settings from the scene's [video] table).
    #[arg(long, value_name = "PATH", conflicts_with = "frames")]
    pub video: Option<PathBuf>,
    /// Film the run as numbered PNG files (frame_000000.png, ...) in this directory.
    #[arg(long, value_name = "DIR")]
    pub frames: Option<PathBuf>,
    /// Video frames per second (overrides video.fps; default 30).
    #[arg(long, value_name = "F", value_parser = video::parse_fps)]
    pub fps: Option<f64>,
    /// Image size, e.g. 1280x720 (overrides video.width_px / video.height_px).
    #[arg(long, value_name = "WxH", value_parser = video::parse_size)]
    pub size: Option<(u32, u32)>,
    /// Simulated seconds per video second (overrides video.speed; 0.05 = 20× slow motion).
    #[arg(long, value_name = "S", value_parser = video::parse_speed)]
    pub speed: Option<f64>,
    /// Encode the MP4 with the `ffmpeg` program (libx264, smaller files) when it is on
    /// PATH; without it, or without this flag, the built-in encoder is used.
    #[arg(long)]
    pub ffmpeg: bool,
    /// Run this controller plugin (a path, or a name searched as the scene's is) instead of
    /// the scene's controller.plugin; manifest.json names the plugin run.
    #[arg(long, value_name = "LIB")]
    pub plugin: Option<String>,
    /// Run only the first N control ticks (the scene's duration cut to N control periods).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub ticks: Option<u64>,
    /// How the simulation is run.
    #[command(flatten)]
    pub supervision: Supervision,
}

/// `forcelab render`.
#[derive(Debug, Clone, Args)]
pub struct RenderArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// The PNG file to write.
    pub png: PathBuf,
    /// Simulated time of the image: 1.5s, 1.5 or 1500ms (the first physics step at or
    /// after it).
    #[arg(long, value_name = "T", value_parser = video::parse_time)]
    pub at: f64,
    /// Image size, e.g. 1280x720 (overrides the scene's [video] table).
    #[arg(long, value_name = "WxH", value_parser = video::parse_size)]
    pub size: Option<(u32, u32)>,
    /// Keep the run's outputs in this directory (default: a temporary one, removed).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// How the simulation is run.
    #[command(flatten)]
    pub supervision: Supervision,
}

/// `forcelab check`.
#[derive(Debug, Clone, Args)]
pub struct CheckArgs {
    /// The scene file (TOML).
    pub scene: PathBuf,
    /// How the check is run.
    #[command(flatten)]
    pub supervision: Supervision,
}

/// One job that runs (or checks) a scene's simulation.
#[derive(Debug, Clone)]
pub enum Job {
    /// `forcelab run`.
    Run(RunArgs),
    /// `forcelab render`.
    Render(RenderArgs),
    /// `forcelab check`.
    Check(CheckArgs),
}

impl Job {
    /// The subcommand's name.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Run(_) => "run",
            Self::Render(_) => "render",
            Self::Check(_) => "check",
        }
    }

    /// The scene file.
    pub fn scene(&self) -> &Path {
        match self {
            Self::Run(a) => &a.scene,
            Self::Render(a) => &a.scene,
            Self::Check(a) => &a.scene,
        }
    }

    /// How it is to be run.
    pub fn supervision(&self) -> &Supervision {
        match self {
            Self::Run(a) => &a.supervision,
            Self::Render(a) => &a.supervision,
            Self::Check(a) => &a.supervision,
        }
    }
}
