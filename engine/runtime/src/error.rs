//! Errors of a run, from scene loading to the last tick.

use crate::host::HostError;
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
    #[error("{}: cannot build the plant: {source}", .file.display())]
    Plant {
        /// The scene file.
        file: PathBuf,
        /// The plant's error.
        source: forcelab_plant::PlantError,
    },
    /// The plugin could not be loaded or failed.
    #[error(transparent)]
    Host(#[from] HostError),
    /// A file could not be written or read.
    #[error("{}: {source}", .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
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
}

impl RunError {
    /// An I/O error on `path`.
    pub fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
