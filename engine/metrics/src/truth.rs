//! Ground-truth tracking at physics-step resolution: contact state changes, bounces and peaks;
//! and the axis of the true tool velocity. Nothing here reaches a controller.

use forcelab_plant::{ContactTruth, Plant};
use nalgebra::Vector3;

/// A separation shorter than this does not count as a contact loss (solver chatter), s.
pub const MIN_SEPARATION_S: f64 = 5e-4;

/// Follows the true contact state step by step.
#[derive(Debug, Clone, Default)]
pub struct TruthTracker {
    in_contact: bool,
    separated_since_s: Option<f64>,
    counted_separation: bool,
    /// Time of the first contact, s.
    pub first_contact_s: Option<f64>,
    /// Number of bounces: separations after first contact lasting at least [`MIN_SEPARATION_S`].
    pub contact_losses: u32,
    /// Largest normal contact force seen, N.
    pub peak_contact_force_n: f64,
    /// Whether the contact was made at any point during the last control tick.
    pub contact_in_tick: bool,
}

impl TruthTracker {
    /// Starts a new control tick window.
    pub fn begin_tick(&mut self) {
        self.contact_in_tick = false;
    }

    /// Takes the contact state after the physics step that ended at `time_s`.
    pub fn update(&mut self, contact: &ContactTruth, time_s: f64) {
        self.peak_contact_force_n = self.peak_contact_force_n.max(contact.normal_force_n);
        self.contact_in_tick |= contact.in_contact;
        if contact.in_contact {
            self.first_contact_s.get_or_insert(time_s);
            self.separated_since_s = None;
            self.counted_separation = false;
        } else if self.in_contact {
            self.separated_since_s = Some(time_s);
        }
        if let Some(since) = self.separated_since_s {
            if !self.counted_separation && time_s - since >= MIN_SEPARATION_S {
                self.contact_losses += 1;
                self.counted_separation = true;
            }
        }
        self.in_contact = contact.in_contact;
    }
}

/// The tool link and the surface's inward normal −n: the axis of the true tool velocity
/// (`true_tool_vel_m_s`), with a tool link and an environment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolAxis {
    /// Index of the tool link.
    pub link: usize,
    /// Unit inward normal of the surface (the direction of pushing).
    pub inward: Vector3<f64>,
}

impl ToolAxis {
    /// The axis of a run, if it has a tool link (`tool_link`, the robot's link index) and an
    /// environment with a usable normal.
    pub fn new(tool_link: Option<usize>, plant: &Plant) -> Option<Self> {
        let link = tool_link?;
        let inward = -plant.environment()?.surface_normal.try_normalize(1e-12)?;
        Some(Self { link, inward })
    }

    /// True velocity of the tool link origin along the inward normal, m/s (NaN when the plant
    /// has no velocity for the link).
    pub fn velocity_m_s(&self, plant: &Plant) -> f64 {
        plant
            .link_velocity(self.link)
            .map_or(f64::NAN, |(v, _)| v.dot(&self.inward))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(tracker: &mut TruthTracker, in_contact: bool, t: f64) {
        let c = ContactTruth {
            in_contact,
            normal_force_n: if in_contact { 5.0 } else { 0.0 },
            env_deflection_m: 0.0,
        };
        tracker.update(&c, t);
    }

    #[test]
    fn counts_a_bounce_but_not_chatter() {
        let mut t = TruthTracker::default();
        let dt = 1e-4;
        let mut time = 0.0;
        let mut run = |t: &mut TruthTracker, contact: bool, steps: usize| {
            for _ in 0..steps {
                time += dt;
                at(t, contact, time);
            }
        };
        run(&mut t, false, 10);
        run(&mut t, true, 10);
        run(&mut t, false, 2); // 0.2 ms: chatter
        run(&mut t, true, 10);
        assert_eq!(t.contact_losses, 0);
        run(&mut t, false, 50); // 5 ms in the air: a bounce
        run(&mut t, true, 10);
        assert_eq!(t.contact_losses, 1);
        assert_eq!(t.peak_contact_force_n, 5.0);
        assert!((t.first_contact_s.expect("contact") - 11.0 * dt).abs() < 1e-12);
    }
}
