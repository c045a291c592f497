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
