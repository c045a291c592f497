//! The forcelab runtime: runs a validated scene ([`run_scene`], [`check_scene`]) and writes
//! `log.csv`, [`Summary`] (`summary.json`) and [`Manifest`] (`manifest.json`). The controller
//! host is `forcelab-host`, the summary's figures `forcelab-metrics`; this crate is setup, the
//! scheduler, the recorder and the outputs. Its modules, in the order of the data flow:
//!
//! - `setup`: scene + URDF → true and nominal models, plant configuration, robot description.
//! - `objects`: the scene's `[[objects]]` as the plant's (world poses, meshes, masses).
//! - `object_truth`: each object's contact with the robot and pose, for `log.csv` and the
//!   summary's `contacts` table.
//! - `nominal`: the scene's `[model_error]` applied to the controller's nominal model.
//! - `stiffness`: the warnings for springs too stiff for the physics step.
//! - `preflight`: what `check` and `run` both refuse before the first step (the plant, the
//!   devices).
//! - `sensing`, `actuation`, `budget`: the implementation details between plant and
//!   controller (sensor models, latency and amplifiers, processor budget).
//! - `references`, `events`: the reference channels and the scene's timed events.
//! - `controller_setup`: the scene's plugin or FMU opened and created, or a program's own
//!   controller ([`GivenController`]).
//! - `simulation`: [`Simulation`], the multi-rate loop (physics steps, control ticks) as a
//!   library: open, advance, read, set, finish; a scheduler over the parts.
//! - `observer`, `options`: what a caller sees while a run goes, and gives it.
//! - `run`: [`run_scene`] (a whole run) and [`check_scene`].
//! - `recorder`: the rows of `log.csv` and the CSV writer.
//! - `outputs`: `manifest.json`, and writing JSON files whole.
//! - `run_plot`: `plot.png` of a run, from its `log.csv` and `manifest.json`.
//! - `log_repair`: a dead run's `log.csv` cut to its last whole row ([`repair_log`]) and
//!   counted, for the `summary.json` its supervisor writes.
//! - `error`: [`RunError`].

#![forbid(unsafe_code)]

mod actuation;
mod budget;
mod controller_setup;
mod error;
mod events;
mod log_repair;
mod nominal;
mod object_truth;
mod objects;
mod observer;
mod options;
mod outputs;
mod preflight;
mod recorder;
mod references;
mod run;
mod run_plot;
mod sensing;
mod setup;
mod simulation;
mod stiffness;

pub use error::RunError;
pub use forcelab_host::{
    inspect_plugin, ControllerBackend, DeclaredParam, HostError, Measurement,
    PluginDescriptorReport, PluginLibrary, PluginReport, PluginSearch, StepOutcome,
    StepTimeFigures,
};
pub use forcelab_metrics::{
    Channel, ForceMetrics, ProcessorReport, ProcessorUse, RegimeFigures, RunStatus, Summary,
};
pub use log_repair::{count_rows, repair_log};
pub use observer::{Interruption, Quiet, RunObserver, StepView};
pub use options::{
    output_dir, GivenController, RunOptions, RunReport, StepDeadline, DEFAULT_STEP_DEADLINE_MIN_S,
    DEFAULT_STEP_DEADLINE_PERIODS,
};
pub use outputs::{write_json, Manifest};
pub use run::{check_scene, run_scene, run_scene_with, SceneCheck};
pub use run_plot::{plot_log, plot_run};
pub use setup::{prepare, Prepared};
pub use simulation::Simulation;
pub use stiffness::MIN_STEPS_PER_PERIOD;
