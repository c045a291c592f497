//! The forcelab runtime: runs a validated scene.
//!
//! - [`setup`]: scene + URDF → true and nominal models, plant configuration, robot description.
//! - [`nominal`]: the scene's `[model_error]` applied to the controller's nominal model.
//! - [`host`]: the controller plugin host (the only `unsafe` in the engine).
//! - [`sensing`], [`actuation`], [`budget`]: the implementation details between plant and
//!   controller (sensor models, latency and amplifiers, processor budget).
//! - [`run`]: the multi-rate loop (physics steps, control ticks, events).
//! - [`layout`], [`recorder`]: the columns of `log.csv` and the CSV writer.
//! - [`truth`]: ground truth at physics-step resolution (contacts, bounces, peaks).
//! - [`metrics`]: analyses of the recorded columns after a run (velocity lag, oscillation).
//! - [`force_metrics`]: force-tracking figures (rise, overshoot, settling, steady state).
//! - [`regime_metrics`]: the controller's regime switch after first contact (Chiu & Lee).
//! - [`outputs`]: `summary.json` and `manifest.json`.

pub mod actuation;
pub mod budget;
pub mod error;
pub mod force_metrics;
pub mod host;
pub mod layout;
pub mod metrics;
pub mod nominal;
pub mod outputs;
pub mod recorder;
pub mod regime_metrics;
pub mod run;
pub mod sensing;
pub mod setup;
pub mod truth;

pub use error::RunError;
pub use outputs::{Manifest, Summary};
pub use run::{
    check_scene, output_dir, run_scene, Quiet, RunObserver, RunOptions, RunReport, StepView,
};
