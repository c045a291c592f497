//! FMI 3.0 co-simulation FMUs as controllers: the `.fmu` archive is unpacked into a temporary
//! directory, `modelDescription.xml` is read, the scene's `[controller.fmu]` mapping is checked
//! against its variables, and the FMU's binary is driven through `fmi3DoStep` once per control
//! period. Only scalar Float64 variables are mapped (no `<Dimension>` arrays).

mod archive;
mod binding;
mod instance;
mod mapping;
pub mod model_description;

pub use instance::{FmuInstance, FmuSetup};

use std::path::PathBuf;
use thiserror::Error;

/// What can go wrong with an FMU before its first step.
#[derive(Debug, Error)]
pub enum FmuError {
    /// The archive cannot be read, or holds an entry that would leave its directory.
    #[error("FMU {}: {message}", .fmu.display())]
    Archive {
        /// The `.fmu` file.
        fmu: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// `modelDescription.xml` is missing, malformed, or describes an FMU forcelab cannot run.
    #[error("FMU {}: modelDescription.xml{}: {message}", .fmu.display(), .line.map(|l| format!(":{l}")).unwrap_or_default())]
    ModelDescription {
        /// The `.fmu` file.
        fmu: PathBuf,
        /// 1-based line in `modelDescription.xml`, where one applies.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// The FMU's binary for this platform is missing, cannot be loaded, or lacks a function.
    #[error("FMU {}: {message}", .fmu.display())]
    Binary {
        /// The `.fmu` file.
        fmu: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The scene's mapping or parameters do not fit the FMU's variables (located in the scene).
    #[error(transparent)]
    Scene(#[from] forcelab_scene::SceneError),
}
