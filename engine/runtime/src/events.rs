//! The scene's timed events: each takes effect at the first physics step at or after its time
//! (moving the surface, changing its material, replacing a reference's profile).

use crate::error::RunError;
use crate::references::References;
use forcelab_plant::Plant;
use forcelab_scene::{Event, EventAction, Scene};

/// Slack of the event-time ≤ step-time comparison, s.
const TIME_SLACK_S: f64 = 1e-12;

/// Where a run is in the scene's (time-sorted) event list.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EventCursor {
    next: usize,
}

impl EventCursor {
    /// Applies the events due at the plant's current time, in order.
    pub fn apply_due(
        &mut self,
        scene: &Scene,
        plant: &mut Plant,
        references: &mut References,
    ) -> Result<(), RunError> {
        let t = plant.steps() as f64 * plant.dt_s();
        while let Some(event) = scene.events.get(self.next) {
            if event.at_s > t + TIME_SLACK_S {
                break;
            }
            self.next += 1;
            apply(scene, event, plant, references)?;
        }
        Ok(())
    }
}

fn apply(
    scene: &Scene,
    event: &Event,
    plant: &mut Plant,
    references: &mut References,
) -> Result<(), RunError> {
    match &event.action {
        EventAction::MoveSurface { delta_m } => plant.move_surface(*delta_m),
        EventAction::SetEnvironment {
            preset,
            stiffness_n_m,
            damping_n_s_m,
            hardening,
        } => {
            let base = preset.map(|p| p.material());
            let current = plant
                .environment()
                .map(|e| (e.stiffness_n_m, e.damping_n_s_m));
            if let Some((k0, c0)) = current {
                let k = stiffness_n_m
                    .or(base.map(|m| m.stiffness_n_m))
                    .unwrap_or(k0);
                let c = damping_n_s_m
                    .or(base.map(|m| m.damping_n_s_m))
                    .unwrap_or(c0);
                plant.set_surface_material(k, c);
            }
            // The event's hardening, else the new preset's (none for a linear one), else the
            // current one.
            let new_hardening = match (hardening, base) {
                (Some(h), _) => Some(Some(*h)),
                (None, Some(m)) => Some(m.hardening),
                (None, None) => None,
            };
            if let Some(h) = new_hardening {
                plant
                    .set_surface_hardening(h)
                    .map_err(|error| RunError::Plant {
                        file: scene.path.clone(),
                        error,
                    })?;
            }
        }
        EventAction::SetReference { name, profile } => references.set_profile(name, profile),
        EventAction::SetObjectMotion { object, path } => plant
            .set_object_motion(object, path.clone())
            .map_err(|error| RunError::Plant {
                file: scene.path.clone(),
                error,
            })?,
    }
    Ok(())
}
