//! The forcelab runtime: runs a validated scene ([`run_scene`], [`check_scene`]) and writes
//! `log.csv`, [`Summary`] (`summary.json`) and [`Manifest`] (`manifest.json`). The controller
//! host is `forcelab-host`, the summary's figures `forcelab-metrics`; this crate is setup, the
//! scheduler, the recorder and the outputs. Its modules, in the order of the data flow:
//!
//! - `setup`: scene + URDF → true and nominal models, plant configuration, robot description.
//! - `nominal`: the scene's `[model_error]` applied to the controller's nominal model.
//! - `stiffness`: the warnings for springs too stiff for the physics step.
//! - `preflight`: what `check` and `run` both refuse before the first step (the plant, the
//!   devices).
//! - `sensing`, `actuation`, `budget`: the implementation details between plant and
//!   controller (sensor models, latency and amplifiers, processor budget).
//! - `references`, `events`: the reference channels and the scene's timed events.
//! - `run`: the multi-rate loop (physics steps, control ticks), a scheduler over the parts.
//! - `recorder`: the rows of `log.csv` and the CSV writer.
//! - `outputs`: `manifest.json`, and writing JSON files whole.
//! - `error`: [`RunError`].

mod actuation;
mod budget;
mod error;
mod events;
mod nominal;
mod outputs;
mod preflight;
mod recorder;
mod references;
mod run;
mod sensing;
mod setup;
mod stiffness;

pub use error::RunError;
pub use forcelab_host::{
    inspect_plugin, ChannelReport, DeclaredParam, HostError, PluginDescriptorReport, PluginReport,
    PluginSearch, StepTimeFigures,
};
pub use forcelab_metrics::{
    Channel, ForceMetrics, ProcessorReport, ProcessorUse, RegimeFigures, RunStatus, Summary,
};
pub use outputs::{write_json, Manifest};
pub use run::{
    check_scene, output_dir, run_scene, Interruption, Quiet, RunObserver, RunOptions, RunReport,
    SceneCheck, StepView,
};
pub use setup::{prepare, Prepared};
pub use stiffness::MIN_STEPS_PER_PERIOD;
