//! Reading the plant's ground truth: joint positions and velocities (of the `<mimic>`
//! followers too), the sensor wrench, contact truth, energy, link and surface poses.

use super::{coordinate_axis, ContactTruth, Environment, Plant};
use crate::config::EnvironmentConfig;
use crate::convert::{pose_from_glam, vec_from_glam, vec_to_glam};
use forcelab_model::Wrench;
use nalgebra::{Isometry3, Vector3};
use rapier3d_f64::prelude::*;

impl Plant {
    fn robot_multibody(&self) -> Option<&Multibody> {
        let handle = self.robot_joint?;
        self.world.multibody_joints.get(handle).map(|(mb, _)| mb)
    }

    /// Joint positions in model dof order, rad or m (ground truth).
    pub fn joint_positions(&self, out: &mut [f64]) {
        let Some(mb) = self.robot_multibody() else {
            return;
        };
        for (act, q) in self.actuated.iter().zip(out.iter_mut()) {
            if let Some(link) = mb.link(act.link_id) {
                *q = link.joint().coords()[coordinate_axis(act.kind)];
            }
        }
    }

    /// Positions of the `<mimic>` followers, in the order of
    /// [`RobotModel::mimic_followers`](forcelab_model::RobotModel::mimic_followers), rad or m
    /// (ground truth: the coupling holds them at `multiplier · q_leader + offset` to within the
    /// constraint solver's drift).
    pub fn mimic_positions(&self, out: &mut [f64]) {
        let Some(mb) = self.robot_multibody() else {
            return;
        };
        for (f, q) in self.followers.iter().zip(out.iter_mut()) {
            if let Some(link) = mb.link(f.link_id) {
                *q = link.joint().coords()[coordinate_axis(f.kind)];
            }
        }
    }

    /// Velocities of the `<mimic>` followers, in the order of [`Plant::mimic_positions`],
    /// rad/s or m/s (ground truth).
    pub fn mimic_velocities(&self, out: &mut [f64]) {
        let Some(mb) = self.robot_multibody() else {
            return;
        };
        let v = mb.generalized_velocity();
        for (f, qd) in self.followers.iter().zip(out.iter_mut()) {
            *qd = v.get(f.dof).copied().unwrap_or(f64::NAN);
        }
    }

    /// Joint velocities in model dof order, rad/s or m/s (ground truth).
    pub fn joint_velocities(&self, out: &mut [f64]) {
        let Some(mb) = self.robot_multibody() else {
            return;
        };
        let v = mb.generalized_velocity();
        for (act, qd) in self.actuated.iter().zip(out.iter_mut()) {
            *qd = v.get(act.dof).copied().unwrap_or(f64::NAN);
        }
    }

    /// The wrench transmitted through the compliant sensor joint, in the sensor frame about
    /// its origin: the robot side acting on the tool side (`None` without a sensor joint).
    pub fn sensor_wrench(&self) -> Option<Wrench> {
        let sensor = self.sensor.as_ref()?;
        self.robot_multibody().map(|mb| sensor.wrench_in_sensor(mb))
    }

    /// Ground truth of the contact between the contact links and the world's objects: in
    /// contact with any, the sum of the normal forces, the environment's compression.
    pub fn contact(&self) -> ContactTruth {
        // A fold from +0 (an empty `sum` of f64 is −0).
        let impulse = self
            .objects
            .iter()
            .fold(0.0, |sum, o| sum + self.robot_impulse(o.collider));
        ContactTruth {
            in_contact: impulse > 0.0,
            normal_force_n: impulse / self.dt_s(),
            env_deflection_m: self
                .environment
                .as_ref()
                .map_or(0.0, |env| -self.env_coordinate_m(env)),
        }
    }

    fn env_coordinate_m(&self, env: &Environment) -> f64 {
        self.objects
            .get(env.object)
            .and_then(|o| o.joint)
            .and_then(|j| {
                let (mb, _) = self.world.multibody_joints.get(j.handle)?;
                mb.link(j.link_id)
            })
            .map_or(0.0, |link| link.joint().coords()[0])
    }

    /// Kinetic energy of every moving body (the robot's and the objects' dynamic bodies), J.
    pub fn kinetic_energy_j(&self) -> f64 {
        let objects = self.objects.iter().map(|o| o.body);
        self.bodies
            .iter()
            .copied()
            .chain(objects)
            .filter_map(|h| self.world.bodies.get(h))
            .filter(|rb| !rb.is_kinematic())
            .map(|rb| rb.kinetic_energy())
            .sum()
    }

    /// Gravitational potential energy of the robot's bodies relative to the base origin, J.
    pub fn potential_energy_j(&self) -> f64 {
        let g = self.world.gravity;
        self.bodies
            .iter()
            .filter_map(|h| self.world.bodies.get(*h))
            .filter(|rb| rb.is_dynamic())
            .map(|rb| -rb.mass() * g.dot(rb.center_of_mass()))
            .sum()
    }

    /// World pose of a model link's frame (ground truth).
    pub fn link_pose(&self, link: usize) -> Option<Isometry3<f64>> {
        let body = *self.bodies.get(*self.assembly.link_body.get(link)?)?;
        let rb = self.world.bodies.get(body)?;
        Some(pose_from_glam(rb.position()) * self.assembly.link_offset[link])
    }

    /// Velocity of a model link's frame origin, world frame (ground truth): (linear velocity of
    /// that point, m/s; angular velocity, rad/s), from the Rapier body carrying the link.
    /// `None` for an unknown link. Links merged into the fixed base read zero. Rapier writes
    /// body velocities during a step, at the pose of its last substep (an O(|ω|²·r·dt) offset
    /// from the velocity at the final pose), and before the first step this reads zero even
    /// with initial joint velocities.
    pub fn link_velocity(&self, link: usize) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let body = *self.bodies.get(*self.assembly.link_body.get(link)?)?;
        let rb = self.world.bodies.get(body)?;
        let origin = pose_from_glam(rb.position()) * self.assembly.link_offset[link];
        let point = vec_to_glam(&origin.translation.vector);
        Some((
            vec_from_glam(rb.velocity_at_point(point)),
            vec_from_glam(rb.angvel()),
        ))
    }

    /// World pose of the surface body (x axis along the outward normal, origin on the surface).
    pub fn surface_pose(&self) -> Option<Isometry3<f64>> {
        self.object_pose(self.environment.as_ref()?.object)
    }

    /// The environment's configuration as currently in force.
    pub fn environment(&self) -> Option<&EnvironmentConfig> {
        self.environment.as_ref().map(|e| &e.config)
    }
}
