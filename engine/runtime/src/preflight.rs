//! What `check` and `run` both do before the first physics step, so that `forcelab check`
//! refuses everything a run would refuse before it starts: the plant and its initial state
//! against the safety bounds, and the sensor, actuator and processor models.

use crate::actuation::Actuation;
use crate::budget::ProcessorAccount;
use crate::error::mismatch;
use crate::error::RunError;
use crate::sensing::Sensing;
use crate::setup::Prepared;
use forcelab_devices::bounds::number_text;
use forcelab_host::ControllerInstance;
use forcelab_model::Dynamics;
use forcelab_plant::Plant;
use forcelab_scene::Scene;

/// The plant, built and checked: its initial kinetic energy must be within
/// `safety.max_kinetic_energy_j` (a run would stop at its first step otherwise). Objects that
/// start overlapping the robot or each other are warnings in `prepared` naming both and the
/// depth.
pub(crate) fn build_plant(scene: &Scene, prepared: &mut Prepared) -> Result<Plant, RunError> {
    let plant = Plant::new(&prepared.model, &prepared.plant).map_err(|error| RunError::Plant {
        file: scene.path.clone(),
        error,
    })?;
    for (a, b, depth_m) in plant.initial_overlaps() {
        let key = scene.objects.iter().position(|o| o.name == b).map_or_else(
            || "environment".to_string(),
            |k| format!("objects[{k}].pose"),
        );
        prepared.scene_warnings.push(
            scene
                .error_at(
                    &key,
                    format!(
                        "`{a}` and `{b}` start interpenetrating by {:.3} mm: contact will \
                         push them apart at the first step",
                        depth_m * 1e3
                    ),
                )
                .to_string(),
        );
    }
    let energy_j = Dynamics::new(&prepared.model).kinetic_energy(
        &prepared.model,
        &prepared.plant.initial_q,
        &prepared.plant.initial_qd,
    );
    let max = scene.safety.max_kinetic_energy_j;
    if !energy_j.is_finite() || energy_j > max {
        return Err(mismatch(
            scene,
            "robot.initial_qd",
            format!(
                "the initial state has {} J of kinetic energy, more than \
                 safety.max_kinetic_energy_j = {} J: the run would stop at its first physics step",
                number_text(energy_j),
                number_text(max)
            ),
        ));
    }
    Ok(plant)
}

/// The models between the plant and the controller, as a run uses them.
pub(crate) struct Devices {
    /// Sensor models.
    pub sensing: Sensing,
    /// Latency and amplifiers (or the rate servo).
    pub actuation: Actuation,
    /// The processor budget, when the scene asks for one.
    pub processor: Option<ProcessorAccount>,
}

/// The sensor, actuator and processor models of `scene` for `controller`.
pub(crate) fn build_devices(
    scene: &Scene,
    prepared: &Prepared,
    controller: &ControllerInstance,
) -> Result<Devices, RunError> {
    let sensing = Sensing::new(scene, prepared)?;
    let actuation = Actuation::new(scene, &prepared.model)?;
    let processor = scene
        .processor
        .as_ref()
        .map(|p| {
            ProcessorAccount::new(
                p,
                scene.timing.control_rate_hz,
                controller.routines(),
                sensing.models_force_sensor(),
            )
        })
        .transpose()?;
    Ok(Devices {
        sensing,
        actuation,
        processor,
    })
}
