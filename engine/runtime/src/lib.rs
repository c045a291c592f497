//! The forcelab runtime: runs a validated scene ([`run_scene`], [`check_scene`]) and writes
//! `log.csv`, [`Summary`] (`summary.json`) and [`Manifest`] (`manifest.json`). Everything else
//! is internal; the modules, in the order of the data flow:
//!
//! - `setup`: scene + URDF → true and nominal models, plant configuration, robot description.
//! - `nominal`: the scene's `[model_error]` applied to the controller's nominal model.
//! - `host`: the controller plugin host (the only `unsafe` in the engine).
//! - `sensing`, `actuation`, `budget`: the implementation details between plant and
//!   controller (sensor models, latency and amplifiers, processor budget).
//! - `run`: the multi-rate loop (physics steps, control ticks), a scheduler over the parts.
//! - `references`, `events`: the reference channels and the scene's timed events.
//! - `layout`, `recorder`: the named column groups of `log.csv`, its rows and the CSV
//!   writer.
//! - `truth`: ground truth at physics-step resolution (contacts, bounces, peaks).
//! - `metrics`: the figures of `summary.json`, one `Metric` per file (contact,
//!   force tracking, regime switch, velocity lag).
//! - `notes`: the plugin's Warning/Discard answers and messages.
//! - `step_times`: the wall time of each plugin step, as percentiles.
//! - `plugin_report`: what the plugin declared, in words (`manifest.json`'s `plugin`,
//!   `forcelab plugin info`).
//! - `outputs`: `summary.json` and `manifest.json`.

mod actuation;
mod budget;
mod declared_params;
mod error;
mod events;
mod host;
mod layout;
mod metrics;
mod nominal;
mod notes;
mod outputs;
mod plugin_report;
mod preflight;
mod recorder;
mod references;
mod run;
mod sensing;
mod setup;
mod step_times;
mod truth;

pub use budget::{ProcessorReport, ProcessorUse};
pub use error::RunError;
pub use host::{HostError, PluginSearch};
pub use metrics::force::ForceMetrics;
pub use metrics::regime::RegimeFigures;
pub use outputs::{write_json, Manifest, RunStatus, Summary};
pub use plugin_report::{
    inspect_plugin, ChannelReport, DeclaredParam, PluginDescriptorReport, PluginReport,
};
pub use preflight::MIN_STEPS_PER_PERIOD;
pub use recorder::Channel;
pub use run::{
    check_scene, output_dir, run_scene, Interruption, Quiet, RunObserver, RunOptions, RunReport,
    SceneCheck, StepView,
};
pub use setup::{prepare, Prepared};
pub use step_times::StepTimeFigures;
