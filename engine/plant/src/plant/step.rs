//! The physics step: its substeps (more around impacts), the joint efforts applied exactly as
//! torques (or forces) on each joint's two bodies, the hardening springs' segments of the
//! coming step, the kinematic objects' next poses, then Rapier's step.

use super::Plant;
use crate::objects::Mount;
use crate::springs::spring_segment;
use forcelab_model::JointKind;

impl Plant {
    /// Sets the joint efforts (N·m or N, model dof order) applied, exactly, from the next step on.
    pub fn set_joint_efforts(&mut self, efforts: &[f64]) {
        for (dst, src) in self.efforts.iter_mut().zip(efforts) {
            *dst = *src;
        }
    }

    /// Advances the world by one physics step with the efforts last set.
    pub fn step(&mut self) {
        self.choose_substeps();
        self.apply_efforts();
        self.harden_springs();
        self.drive_moving_objects();
        self.world.step();
        self.steps += 1;
    }

    /// For each object with a hardening spring, puts the segment of the coming step in force:
    /// the one of the compression predicted at its end, x + dt·ẋ (the force law is continuous,
    /// so a wrong guess near x_h costs little; a late switch at impact would let the body sink
    /// one step into the hard segment). No-op for linear springs.
    fn harden_springs(&mut self) {
        let dt_s = self.dt_s();
        for object in &self.objects {
            let (Mount::Compliant(mount), Some(joint)) = (&object.config.mount, object.joint)
            else {
                continue;
            };
            let Some((axis, law)) = mount.hardening else {
                continue;
            };
            let Some((mb, _)) = self.world.multibody_joints.get_mut(joint.handle) else {
                continue;
            };
            let dof = joint.first_dof + mount.free_axes[..axis].iter().filter(|f| **f).count();
            let q = mb
                .link(joint.link_id)
                .map_or(0.0, |l| l.joint().coords()[axis]);
            let qd = mb.generalized_velocity().get(dof).copied().unwrap_or(0.0);
            let (k, rest) = spring_segment(
                mount.stiffness[axis],
                joint.rest[axis],
                Some(law),
                -(q + dt_s * qd),
            );
            if let Some(link) = mb.link_mut(joint.link_id) {
                link.joint.set_spring(axis, k, rest);
            }
        }
    }

    /// Applies each joint effort as equal and opposite torques (or forces at one point) on the
    /// joint's two bodies: the multibody projects them onto exactly that joint's coordinate.
    fn apply_efforts(&mut self) {
        for handle in &self.bodies {
            if let Some(rb) = self.world.bodies.get_mut(*handle) {
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        for (act, effort) in self.actuated.iter().zip(&self.efforts) {
            let Some(child) = self.world.bodies.get(act.child) else {
                continue;
            };
            let axis = child.rotation() * act.axis_child;
            let origin = child.translation();
            let pairs = [(act.child, *effort), (act.parent, -*effort)];
            for (handle, value) in pairs {
                if let Some(rb) = self.world.bodies.get_mut(handle) {
                    match act.kind {
                        JointKind::Prismatic => rb.add_force_at_point(axis * value, origin, false),
                        _ => rb.add_torque(axis * value, false),
                    }
                }
            }
        }
    }
}
