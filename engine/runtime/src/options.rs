//! What a run takes besides its scene ([`RunOptions`], a [`GivenController`]) and what a
//! finished run reports ([`RunReport`]).

use forcelab_host::{ControllerBackend, PluginSearch};
use forcelab_metrics::Summary;
use forcelab_scene::Scene;
use std::path::PathBuf;

/// Options of a run that do not come from the scene.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output directory; overrides the scene's `output.dir`.
    pub out_dir: Option<PathBuf>,
    /// Where plugin names are looked up; default [`PluginSearch::standard`].
    pub search: Option<PluginSearch>,
}

/// A controller a program gives a run instead of the scene's `controller.plugin` (a test
/// harness's, an optimiser's, a Python class's): its backend and how `manifest.json` names it.
/// It commands one value per joint, as a plugin does.
pub struct GivenController {
    /// Its name (`manifest.json`'s `plugin_name`).
    pub name: String,
    /// Its version (`plugin_version`).
    pub version: String,
    /// The controller.
    pub backend: Box<dyn ControllerBackend>,
}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// Where the outputs are.
    pub out_dir: PathBuf,
    /// The summary as written to `summary.json`.
    pub summary: Summary,
    /// Why `plot.png` could not be drawn (the run's other outputs are written), if it could not.
    pub plot_error: Option<String>,
}

/// The output directory of a run: the option, else the scene's `output.dir`, else
/// `out/<scene name>`.
pub fn output_dir(scene: &Scene, options: &RunOptions) -> PathBuf {
    options
        .out_dir
        .clone()
        .or_else(|| scene.output.dir.clone())
        .unwrap_or_else(|| PathBuf::from("out").join(&scene.name))
}

/// The shortest default step deadline, s (see [`StepDeadline::of`]).
pub const DEFAULT_STEP_DEADLINE_MIN_S: f64 = 10.0;

/// Control periods in the default step deadline (see [`StepDeadline::of`]).
pub const DEFAULT_STEP_DEADLINE_PERIODS: f64 = 1000.0;

/// How long one controller step may take before the supervising process kills a run that is
/// still inside it (`manifest.json`'s `step_deadline_s`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepDeadline {
    /// The deadline, s.
    pub seconds: f64,
    /// The scene's `controller.max_step_ms` it comes from, if it does (else it is the
    /// default).
    pub max_step_ms: Option<f64>,
}

impl StepDeadline {
    /// The scene's `controller.max_step_ms`, else the default: the larger of
    /// [`DEFAULT_STEP_DEADLINE_MIN_S`] (10 s) and [`DEFAULT_STEP_DEADLINE_PERIODS`] (1,000)
    /// control periods. Long enough that no working controller meets it (a step of 10 s is
    /// 10,000 times the papers' slowest 1 ms), short enough that a step that never returns is
    /// ended within seconds instead of never.
    pub fn of(scene: &Scene) -> Self {
        match scene.controller.max_step_ms {
            Some(ms) => Self {
                seconds: ms / 1e3,
                max_step_ms: Some(ms),
            },
            None => Self {
                seconds: DEFAULT_STEP_DEADLINE_MIN_S
                    .max(DEFAULT_STEP_DEADLINE_PERIODS * scene.timing.control_period_s),
                max_step_ms: None,
            },
        }
    }

    /// Where it comes from, in words: `controller.max_step_ms = 50 ms`, or the default's rule.
    pub fn source(&self) -> String {
        if let Some(ms) = self.max_step_ms {
            format!("controller.max_step_ms = {ms} ms")
        } else {
            format!(
                "the default step deadline {} s, the larger of {DEFAULT_STEP_DEADLINE_MIN_S} s \
                 and {DEFAULT_STEP_DEADLINE_PERIODS} control periods (set controller.max_step_ms)",
                self.seconds
            )
        }
    }
}
