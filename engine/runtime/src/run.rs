//! A whole run in one call ([`run_scene`], what `forcelab run` does on a [`Simulation`]) and
//! the checks a run makes before its first step, without running it ([`check_scene`]).

use crate::controller_setup::open_controller;
use crate::error::{with_later, RunError};
use crate::observer::RunObserver;
use crate::options::{GivenController, RunOptions, RunReport};
use crate::preflight::{build_devices, build_plant};
use crate::setup::prepare;
use crate::simulation::{failed_start, make_out_dir, tick_count, Simulation};
use forcelab_host::PluginSearch;
use forcelab_scene::Scene;

/// Runs a scene to the end or to its first error: [`Simulation::open`], every tick, then
/// [`Simulation::finish`]. The outputs an earlier run left in the directory are removed first.
/// Whatever happens after the output directory exists, `summary.json` is written, and a run
/// that started keeps the log it wrote so far. An error while writing the outputs after a
/// failed run is reported together with the run's.
pub fn run_scene(
    scene: &Scene,
    options: &RunOptions,
    observer: &mut dyn RunObserver,
) -> Result<RunReport, RunError> {
    run_scene_with(scene, options, None, observer)
}

/// [`run_scene`] with `controller` (when given) instead of the scene's plugin, as
/// [`Simulation::open_with`] takes it.
pub fn run_scene_with(
    scene: &Scene,
    options: &RunOptions,
    controller: Option<GivenController>,
    observer: &mut dyn RunObserver,
) -> Result<RunReport, RunError> {
    let out_dir = make_out_dir(scene, options)?;
    let mut sim = match Simulation::open_in(scene.clone(), out_dir, options, controller) {
        Ok(sim) => sim,
        Err(error) => {
            observer.finished(&failed_start(&error));
            return Err(error);
        }
    };
    for warning in &sim.manifest().warnings {
        observer.warning(warning);
    }
    observer.started(sim.manifest());
    let result = advance_to_end(&mut sim, observer);
    match (result, sim.finish_observed(observer)) {
        (Ok(()), finished) => finished,
        (Err(error), Ok(_)) => Err(error),
        (Err(error), Err(later)) => Err(with_later(error, Err(later))),
    }
}

/// Steps `sim` until its end, its observer's stop or its first error.
fn advance_to_end(sim: &mut Simulation, observer: &mut dyn RunObserver) -> Result<(), RunError> {
    while sim.step_observed(observer)? {}
    Ok(())
}

/// What `forcelab check` found: a one-line description of the run (its `Display`) and the
/// warnings (the URDF loader's, then the scene's, each naming its file and line).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneCheck {
    /// `robot `beam_rig` with 1 joints, controller joint_pd 0.1.0 from ..., 2000 ticks of 10
    /// physics steps`.
    pub summary: String,
    /// What may not go as expected, though the run would start.
    pub warnings: Vec<String>,
}

impl std::fmt::Display for SceneCheck {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.summary)
    }
}

/// Validates everything a run checks before its first step, without running it: the scene
/// against the robot (names, initial state within the joint limits and the safety bounds), the
/// plant, the plugin (found, ABI checked) and its parameters (the instance is created and
/// destroyed), and the sensor, actuator and processor models.
pub fn check_scene(scene: &Scene) -> Result<SceneCheck, RunError> {
    let mut prepared = prepare(scene)?;
    build_plant(scene, &mut prepared)?;
    let (instance, plugin) =
        open_controller(scene, &prepared, &PluginSearch::standard(&scene.dir))?;
    build_devices(scene, &prepared, &instance)?;
    let summary = format!(
        "robot `{}` with {} joints, controller {} {} from {} declaring {} channels, {} ticks of {} physics steps",
        prepared.model.name,
        prepared.model.dof,
        plugin.name,
        plugin.version,
        plugin.path.display(),
        instance.channels().len(),
        tick_count(scene),
        scene.timing.steps_per_tick
    );
    Ok(SceneCheck {
        summary,
        warnings: prepared.all_warnings(),
    })
}
