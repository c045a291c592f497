//! The physics step: the joint efforts applied exactly as torques (or forces) on each joint's
//! two bodies, the hardening spring's segment of the coming step, then Rapier's step.

use super::Plant;
use crate::environment::spring_segment;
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
        self.apply_efforts();
        self.harden_environment();
        self.world.step();
        self.steps += 1;
    }

    /// With a hardening environment, puts the spring segment of the coming step in force: the
    /// one of the compression predicted at its end, x + dt·ẋ (the force law is continuous, so a
    /// wrong guess near x_h costs little; a late switch at impact would let the body sink one
    /// step into the hard segment). No-op for a linear spring.
    fn harden_environment(&mut self) {
        let gravity = self.gravity();
        let dt_s = self.dt_s();
        let Some(env) = self.environment.as_ref() else {
            return;
        };
        if env.config.hardening.is_none() {
            return;
        }
        let Some((mb, _)) = self.world.multibody_joints.get_mut(env.joint) else {
            return;
        };
        let q = mb.link(env.link_id).map_or(0.0, |l| l.joint().coords()[0]);
        let qd = mb
            .generalized_velocity()
            .get(env.dof)
            .copied()
            .unwrap_or(0.0);
        let (stiffness, rest) = spring_segment(&env.config, &gravity, -(q + dt_s * qd));
        if let Some(link) = mb.link_mut(env.link_id) {
            link.joint.set_spring(0, stiffness, rest);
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
