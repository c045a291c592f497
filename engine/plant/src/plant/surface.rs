//! Changing the environment between steps: moving the surface's anchor, its material
//! (stiffness and damping) and its hardening.

use super::Plant;
use crate::config::check_hardening;
use crate::convert::pose_to_glam;
use crate::environment::{anchor_pose, spring_rest_m};
use crate::error::PlantError;
use crate::objects::Mount;
use crate::springs::SpringHardening;

impl Plant {
    /// Moves the surface (its anchor) by `delta_m` along the outward normal, instantly.
    pub fn move_surface(&mut self, delta_m: f64) {
        let Some(env) = self.environment.as_mut() else {
            return;
        };
        env.config.d0_m += delta_m;
        let frame = anchor_pose(&env.config);
        let Some(object) = self.objects.get_mut(env.object) else {
            return;
        };
        object.config.pose = frame;
        let Some(joint) = object.joint else { return };
        if let Some((mb, _)) = self.world.multibody_joints.get_mut(joint.handle) {
            if let Some(link) = mb.link_mut(0) {
                link.joint.data.local_frame1 = pose_to_glam(&frame);
            }
            mb.forward_kinematics(&self.world.bodies, false);
            mb.update_rigid_bodies(&mut self.world.bodies, false);
        }
    }

    /// Changes the surface's hardening (`None`: a linear spring), from the next step on.
    pub fn set_surface_hardening(
        &mut self,
        hardening: Option<SpringHardening>,
    ) -> Result<(), PlantError> {
        check_hardening(hardening.as_ref())?;
        let Some(env) = self.environment.as_mut() else {
            return Ok(());
        };
        env.config.hardening = hardening;
        let (k, c, object) = (
            env.config.stiffness_n_m,
            env.config.damping_n_s_m,
            env.object,
        );
        if let Some(Mount::Compliant(mount)) =
            self.objects.get_mut(object).map(|o| &mut o.config.mount)
        {
            mount.hardening = hardening.map(|h| (0, h));
        }
        // Back to the first segment; the next step picks the one of its compression.
        self.set_surface_material(k, c);
        Ok(())
    }

    /// Changes the surface's stiffness (N/m, k₁ of a hardening spring) and damping (N·s/m),
    /// and chooses its spring treatment again.
    pub fn set_surface_material(&mut self, stiffness_n_m: f64, damping_n_s_m: f64) {
        self.apply_surface_material(stiffness_n_m, damping_n_s_m);
        self.choose_spring_treatment();
    }

    /// Sets the surface's stiffness and damping on its object and its joint.
    pub(super) fn apply_surface_material(&mut self, stiffness_n_m: f64, damping_n_s_m: f64) {
        let gravity = self.gravity();
        let Some(env) = self.environment.as_mut() else {
            return;
        };
        env.config.stiffness_n_m = stiffness_n_m;
        env.config.damping_n_s_m = damping_n_s_m;
        let rest = spring_rest_m(&env.config, &gravity);
        let Some(object) = self.objects.get_mut(env.object) else {
            return;
        };
        if let Mount::Compliant(mount) = &mut object.config.mount {
            mount.stiffness[0] = stiffness_n_m;
            mount.damping[0] = damping_n_s_m;
        }
        let Some(joint) = object.joint.as_mut() else {
            return;
        };
        joint.rest[0] = rest;
        if let Some((mb, _)) = self.world.multibody_joints.get_mut(joint.handle) {
            if let Some(link) = mb.link_mut(joint.link_id) {
                link.joint.set_spring(0, stiffness_n_m, rest);
            }
            if let Some(d) = mb.damping_mut().get_mut(joint.first_dof) {
                *d = damping_n_s_m;
            }
        }
    }
}
