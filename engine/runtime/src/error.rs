//! Errors of a run, from scene loading to the last tick.

use forcelab_host::HostError;
use forcelab_metrics::RunStatus;
use std::path::PathBuf;
use thiserror::Error;

/// Why a run could not start, or why it stopped.
#[derive(Debug, Error)]
pub enum RunError {
    /// The scene file is malformed or invalid, or names something the robot does not have
    /// (located at the key either way).
    #[error(transparent)]
    Scene(#[from] forcelab_scene::SceneError),
    /// The URDF is malformed or invalid.
    #[error(transparent)]
    Model(#[from] forcelab_model::ModelError),
    /// The plant could not be built.
    #[error("{}: cannot build the plant: {error}", .file.display())]
    Plant {
        /// The scene file.
        file: PathBuf,
        /// The plant's error (in the message, not a `source()`, so a chain does not repeat it).
        error: forcelab_plant::PlantError,
    },
    /// The plugin could not be loaded or failed.
    #[error(transparent)]
    Host(#[from] HostError),
    /// A file could not be written or read.
    #[error("{}: {error}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error (in the message, not a `source()`, so a chain does not repeat it).
        error: std::io::Error,
    },
    /// The controller produced a NaN or infinite command.
    #[error("controller command `{channel}` is {value} at tick {tick} (t = {time_s:.6} s): the run stops there")]
    NonFiniteCommand {
        /// The command channel.
        channel: String,
        /// The value (NaN or ±inf).
        value: f64,
        /// Control tick.
        tick: u64,
        /// Simulated time, s.
        time_s: f64,
    },
    /// The simulation blew up.
    #[error("simulation blow-up at t = {time_s:.6} s: {what}")]
    BlowUp {
        /// Simulated time, s.
        time_s: f64,
        /// What exceeded its bound.
        what: String,
    },
    /// A device model failed at run time (its configuration was checked with the scene).
    #[error("device model: {0}")]
    Device(#[from] forcelab_devices::DeviceError),
    /// A watchdog ended the run: a controller step slower than `controller.max_step_ms`, or
    /// the run over its wall-clock limit (`safety.max_wall_s`, or the caller's).
    #[error("timeout at tick {tick} (t = {time_s:.6} s): {what}")]
    Timeout {
        /// Control tick at which the limit was found exceeded.
        tick: u64,
        /// Simulated time of that tick, s.
        time_s: f64,
        /// Which limit, and by how much.
        what: String,
    },
    /// A program set a reference channel the scene does not have
    /// ([`crate::Simulation::set_reference`]).
    #[error("the scene has no reference channel `{name}` (its references: {known})")]
    UnknownReference {
        /// The name asked for.
        name: String,
        /// The scene's reference names, comma-separated (`none` without any).
        known: String,
    },
    /// A change asked of a run that is at its end (or stopped at an error).
    #[error("cannot {what}: the run is at its end")]
    Finished {
        /// What was asked.
        what: String,
    },
    /// A signal stopped the run at the end of a tick.
    #[error("interrupted by {signal} after {ticks} control ticks (t = {time_s:.6} s simulated)")]
    Interrupted {
        /// The signal's name (`SIGINT`, `SIGTERM`, `SIGHUP`), or what else asked the run to stop.
        signal: String,
        /// Control ticks completed.
        ticks: u64,
        /// Simulated time reached, s.
        time_s: f64,
    },
}

impl RunError {
    /// The status `summary.json` records for a run that stopped at this error: `timeout`,
    /// `interrupted`, else `error`.
    pub fn status(&self) -> RunStatus {
        match self {
            Self::Timeout { .. } => RunStatus::Timeout,
            Self::Interrupted { .. } => RunStatus::Interrupted,
            _ => RunStatus::Error,
        }
    }

    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, error: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            error,
        }
    }
}

/// The first error of a run; an error that came after it (flushing the log, writing the
/// summary) is reported with it, not dropped.
pub(crate) fn first_error(
    first: Result<(), RunError>,
    later: Result<(), RunError>,
) -> Result<(), RunError> {
    match first {
        Ok(()) => later,
        Err(first) => Err(with_later(first, later)),
    }
}

/// `first`, with the error met after it (if any) in its message.
pub(crate) fn with_later(first: RunError, later: Result<(), RunError>) -> RunError {
    match later {
        Ok(()) => first,
        Err(RunError::Io { path, error }) => RunError::Io {
            path,
            error: std::io::Error::new(error.kind(), format!("{error} (after: {first})")),
        },
        Err(later) => RunError::Io {
            path: PathBuf::new(),
            error: std::io::Error::other(format!("{first}; then: {later}")),
        },
    }
}

/// The scene error at `key_path` (its line and column as the scene reader found them).
pub(crate) fn mismatch(
    scene: &forcelab_scene::Scene,
    key_path: &str,
    message: impl Into<String>,
) -> RunError {
    RunError::Scene(scene.error_at(key_path, message))
}
