//! What a caller sees while a run goes: [`RunObserver`] (progress, every physics step, when to
//! stop and why) and the read-only [`StepView`] of the plant after a physics step.

use forcelab_metrics::Summary;
use forcelab_plant::Plant;

use crate::outputs::Manifest;

/// What an observer sees after each physics step: read-only ground truth, for outputs such as
/// video frames. Nothing of it reaches the controller.
pub struct StepView<'p> {
    /// Simulated time at the end of the step, s.
    pub time_s: f64,
    /// The plant after the step.
    pub plant: &'p Plant,
    /// The robot model (link names, visual geometry).
    pub model: &'p forcelab_model::RobotModel,
    /// The measured normal force of the last control tick, N (NaN without a sensor).
    pub force_measured_n: f64,
}

/// Why an observer stopped a run before its end with a status other than `ok`
/// ([`RunObserver::interruption`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Interruption {
    /// A signal asked the run to stop: its name (`SIGINT`, `SIGTERM`, `SIGHUP`), or what else
    /// asked. The run ends with [`crate::RunError::Interrupted`], status `interrupted`.
    Signal(String),
    /// A wall-clock limit of the caller's was reached: which (e.g. `--timeout 5 s`). The run
    /// ends with [`crate::RunError::Timeout`], status `timeout`.
    Timeout(String),
}

/// Receives progress while a run goes (a progress bar, a frame sampler...).
pub trait RunObserver {
    /// Called once the run has started, before tick 0: the plugin's instance is created,
    /// `manifest.json` is written and `log.csv` has its header.
    fn started(&mut self, _manifest: &Manifest) {}
    /// A warning about the run: before it starts, the URDF loader's and the scene's (a spring
    /// too stiff for the physics step), each naming its file and line; at its end, a
    /// `plot.png` that could not be drawn.
    fn warning(&mut self, _message: &str) {}
    /// Simulated time reached, s, out of the scene's duration (once per control tick).
    fn progress(&mut self, _sim_time_s: f64, _duration_s: f64) {}
    /// Called after every physics step; keep it cheap.
    fn after_step(&mut self, _view: &StepView<'_>) {}
    /// Checked after every control tick: `true` ends the run there (its outputs are still
    /// written; `summary.json` says `"stopped_early": true`).
    fn should_stop(&self) -> bool {
        false
    }
    /// Called once at the end of every run, after `summary.json` is written (or failed to be),
    /// with the summary.
    fn finished(&mut self, _summary: &Summary) {}
    /// Asked when [`RunObserver::should_stop`] said `true`: why, if the stop is an interruption
    /// (a signal, a caller's time limit) rather than the end the caller wanted (`None`, the
    /// default: status `ok` with `"stopped_early": true`).
    fn interruption(&self) -> Option<Interruption> {
        None
    }
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl RunObserver for Quiet {}
