//! The controller host: loads a plugin library (checking its ABI) or an FMI 3.0 FMU, and
//! drives one instance behind one interface ([`ControllerInstance`]).
//!
//! This crate is the plugin boundary: the only place in the engine with `unsafe` code, each
//! block with a `// SAFETY:` line. Its modules, in the order of a run:
//!
//! - `library`: finding a plugin by name or path, opening it, checking its descriptor.
//! - `declared_params`: the scene's parameters checked against the plugin's declared table.
//! - `storage`, `instance`: one C-ABI instance (create, step, destroy).
//! - `fmu`: an FMU as a controller (archive, `modelDescription.xml`, mapping, binding).
//! - `model_services`: the nominal model's services a plugin may call.
//! - `controller`: a plugin or an FMU behind one interface.
//! - `measurement`: what a controller gets at a tick.
//! - `notes`, `step_times`: the step bookkeeping (Warning/Discard answers, step wall times).
//! - `plugin_report`: what the plugin declared, in words.
//! - `crash_safe_file`: the file a run's log goes to, whose bytes outlive a plugin that kills
//!   the process.
//! - `error`: [`HostError`].

pub mod controller;
pub mod crash_safe_file;
pub mod declared_params;
pub mod error;
pub mod fmu;
pub mod instance;
pub mod library;
pub mod measurement;
pub mod model_services;
pub mod notes;
pub mod plugin_report;
pub mod step_times;
mod storage;

pub use controller::{ControllerBackend, ControllerInstance};
pub use crash_safe_file::CrashSafeFile;
pub use error::{status_name, HostError};
pub use fmu::{FmuError, FmuInstance, FmuSetup};
pub use instance::{InstanceSetup, PluginInstance, StepOutcome};
pub use library::{PluginLibrary, PluginSearch};
pub use measurement::Measurement;
pub use model_services::ServiceUse;
pub use notes::ControllerNotes;
pub use plugin_report::{
    inspect_plugin, json_of, DeclaredParam, PluginDescriptorReport, PluginReport,
};
pub use step_times::{StepTimeFigures, StepTimes};
