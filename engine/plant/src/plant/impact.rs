//! The substeps of each step: more around the impacts of the robot's contact links
//! ([`ImpactSubsteps`]), the plant's own at every other step.

use super::Plant;
use crate::config::ImpactSubsteps;
use rapier3d_f64::prelude::*;

/// How many steps ahead a closing contact point counts as an impact to come: the narrow phase's
/// points are those of the last step's start, one step behind the state the coming step starts
/// from.
const LOOKAHEAD_STEPS: f64 = 2.0;

/// The impact refinement of a run and where it stands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ImpactRefinement {
    /// The configuration, its substeps at least `base_substeps`.
    config: ImpactSubsteps,
    /// The plant's substeps at every other step.
    base_substeps: usize,
    /// `config.window_s` in steps.
    window_steps: u64,
    /// Refined steps still due after the last contact onset.
    steps_left: u64,
    /// Whether a contact link carried a contact impulse in the last step.
    touching: bool,
    /// Steps run with `config.substeps`.
    refined_steps: u64,
}

impl ImpactRefinement {
    /// Refinement `config` of a plant with `base_substeps` substeps at steps of `dt_s`.
    pub(super) fn new(config: ImpactSubsteps, base_substeps: usize, dt_s: f64) -> Self {
        Self {
            config: ImpactSubsteps {
                substeps: config.substeps.max(base_substeps),
                ..config
            },
            base_substeps,
            // window_s ≥ 0 and finite (checked with the configuration).
            window_steps: (config.window_s / dt_s).round() as u64,
            steps_left: 0,
            touching: false,
            refined_steps: 0,
        }
    }

    /// The substeps of the coming step, given whether a contact link touched in the last step
    /// and whether a contact point is closing in on one.
    fn substeps(&mut self, touching: bool, closing: bool) -> usize {
        if touching && !self.touching {
            self.steps_left = self.window_steps;
        }
        self.touching = touching;
        let refine = closing || self.steps_left > 0;
        self.steps_left = self.steps_left.saturating_sub(1);
        if refine {
            self.refined_steps += 1;
            self.config.substeps
        } else {
            self.base_substeps
        }
    }
}

impl Plant {
    /// Sets the substeps of the coming step (no-op without an impact refinement).
    pub(super) fn choose_substeps(&mut self) {
        let Some(mut refinement) = self.impact else {
            return;
        };
        let (touching, closing) = self.contact_outlook();
        let substeps = refinement.substeps(touching, closing);
        self.world.integration_parameters.num_solver_iterations = substeps;
        self.impact = Some(refinement);
    }

    /// Whether a contact link carried a contact impulse in the last step, and whether a point of
    /// its contact manifolds that carried none, at a gap, closes fast enough to touch within
    /// [`LOOKAHEAD_STEPS`] steps (its gap plus the normal relative velocity at the point times
    /// that time below zero).
    fn contact_outlook(&self) -> (bool, bool) {
        let horizon_s = LOOKAHEAD_STEPS * self.dt_s();
        let (mut touching, mut closing) = (false, false);
        for tool in &self.tool_colliders {
            for pair in self.world.narrow_phase.contact_pairs_with(*tool) {
                touching |= pair.total_impulse_magnitude() > 0.0;
                let Some(c1) = self.world.colliders.get(pair.collider1) else {
                    continue;
                };
                for manifold in pair.manifolds() {
                    closing |= manifold.points.iter().any(|p| {
                        // The velocities only for the points at a gap that took no impulse.
                        p.data.impulse == 0.0 && p.dist > 0.0 && {
                            let at = c1.position().transform_point(p.local_p1);
                            p.dist + self.normal_velocity(manifold, at) * horizon_s <= 0.0
                        }
                    });
                }
            }
        }
        (touching, closing)
    }

    /// The rate at which a manifold's gap opens at world point `at`: the velocity of its second
    /// body relative to its first along the manifold's normal, m/s (negative when closing).
    fn normal_velocity(&self, manifold: &ContactManifold, at: Vector) -> f64 {
        let velocity = |body: Option<RigidBodyHandle>| {
            body.and_then(|h| self.world.bodies.get(h))
                .map_or(Vector::ZERO, |rb| rb.velocity_at_point(at))
        };
        let relative = velocity(manifold.data.rigid_body2) - velocity(manifold.data.rigid_body1);
        relative.dot(manifold.data.normal)
    }

    /// Steps run with the impact substeps so far (`None` without an impact refinement).
    pub fn impact_refined_steps(&self) -> Option<u64> {
        self.impact.map(|r| r.refined_steps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refinement(window_steps: u64) -> ImpactRefinement {
        let config = ImpactSubsteps {
            substeps: 8,
            window_s: window_steps as f64 * 1e-4,
        };
        ImpactRefinement::new(config, 2, 1e-4)
    }

    #[test]
    fn an_onset_refines_the_window_and_a_closing_point_its_steps() {
        let mut r = refinement(3);
        assert_eq!(r.substeps(false, false), 2, "free motion");
        assert_eq!(r.substeps(false, true), 8, "closing in");
        // The onset step and the two after it: a window of three.
        let held: Vec<_> = (0..5).map(|_| r.substeps(true, false)).collect();
        assert_eq!(held, [8, 8, 8, 2, 2], "a steady contact after the window");
        assert_eq!(r.substeps(false, false), 2, "contact lost");
        assert_eq!(r.substeps(true, false), 8, "a new onset refines again");
        assert_eq!(r.refined_steps, 5);
    }

    #[test]
    fn fewer_impact_substeps_than_the_plant_s_change_nothing() {
        let config = ImpactSubsteps {
            substeps: 1,
            window_s: 1e-3,
        };
        let mut r = ImpactRefinement::new(config, 4, 1e-4);
        assert_eq!(r.substeps(false, true), 4);
        assert_eq!(r.substeps(true, false), 4);
    }

    #[test]
    fn a_zero_window_refines_only_the_closing_steps() {
        let mut r = refinement(0);
        assert_eq!(r.substeps(false, true), 8);
        assert_eq!(r.substeps(true, false), 2);
        assert_eq!(r.refined_steps, 1);
    }
}
