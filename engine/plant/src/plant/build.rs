//! Building the Rapier world from the model: the assembly's bodies, one multibody joint per
//! moving (or sensor) joint, `<mimic>` couplings, the contact links' colliders, the world's
//! objects (`[environment]`'s surface first), and the initial state.

use super::impact::ImpactRefinement;
use super::objects::{object_bit, ROBOT_BIT};
use super::rapier_parts::{
    axis_joint, configure_integration, contact_collider, contact_shape, free_joint,
    mass_properties, object_shape,
};
use super::{coordinate_axis, Actuated, Environment, Follower, Plant};
use crate::assembly::Assembly;
use crate::config::{check_config, Coriolis, PlantConfig, SensorJointConfig};
use crate::convert::{pose_to_glam, vec_to_glam};
use crate::environment::environment_object;
use crate::error::PlantError;
use crate::objects::ObjectConfig;
use crate::sensor::SensorJoint;
use forcelab_model::{JointKind, RobotModel};
use nalgebra::{UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

impl Plant {
    /// Builds the plant. Inertias are taken from the model exactly; colliders carry no mass.
    pub fn new(model: &RobotModel, config: &PlantConfig) -> Result<Self, PlantError> {
        check_config(model, config)?;
        let sensor_joint = match &config.sensor {
            Some(s) => Some(sensor_joint_index(model, s)?),
            None => None,
        };
        let assembly = Assembly::new(model, sensor_joint);
        let mut world = PhysicsWorld::new();
        world.gravity = vec_to_glam(&config.gravity_m_s2);
        configure_integration(&mut world.integration_parameters, config);
        let bodies = insert_bodies(&mut world, model, &assembly)?;
        let mut plant = Self {
            world,
            assembly,
            bodies,
            robot_joint: None,
            actuated: Vec::new(),
            followers: Vec::new(),
            efforts: vec![0.0; model.dof],
            sensor: None,
            environment: None,
            objects: Vec::with_capacity(config.objects.len() + 1),
            tool_colliders: Vec::new(),
            spring_integration: config.springs,
            spring_choices: Vec::new(),
            impact: config
                .impact
                .map(|i| ImpactRefinement::new(i, config.substeps.max(1), config.dt_s)),
            steps: 0,
        };
        plant.insert_joints(model, config.sensor.as_ref())?;
        let objects = world_objects(config);
        plant.insert_tool_colliders(model, config, robot_filter(&objects))?;
        plant.insert_objects(&objects)?;
        if let Some(env) = &config.environment {
            plant.environment = Some(Environment {
                config: env.clone(),
                object: 0,
            });
            plant.apply_surface_material(env.stiffness_n_m, env.damping_n_s_m);
        }
        plant.set_initial_state(model, config);
        plant.set_coriolis_treatment(config.coriolis);
        plant.choose_spring_treatment();
        Ok(plant)
    }

    /// Sets the Coriolis treatment of the robot's and the compliant objects' multibodies.
    fn set_coriolis_treatment(&mut self, coriolis: Coriolis) {
        let robot = self.robot_joint;
        let objects = self
            .objects
            .iter()
            .filter_map(|o| o.joint.map(|j| j.handle));
        let handles: Vec<MultibodyJointHandle> = robot.into_iter().chain(objects).collect();
        for handle in handles {
            if let Some((mb, _)) = self.world.multibody_joints.get_mut(handle) {
                mb.set_implicit_coriolis(coriolis == Coriolis::SemiImplicit);
                mb.set_second_order(coriolis == Coriolis::Midpoint);
            }
        }
    }

    fn insert_joints(
        &mut self,
        model: &RobotModel,
        sensor: Option<&SensorJointConfig>,
    ) -> Result<(), PlantError> {
        let mut sensor_child = None;
        for (b, body) in self.assembly.bodies.iter().enumerate().skip(1) {
            let Some(j) = body.joint else { continue };
            let joint = &model.joints[j];
            let parent_body = self.assembly.link_body[joint.parent];
            let frame1 = self.assembly.link_offset[joint.parent] * joint.origin;
            let (generic, axis_rot) = match joint.kind {
                JointKind::Fixed => (free_joint(&frame1), UnitQuaternion::identity()),
                kind => axis_joint(kind, &frame1, joint),
            };
            let handle = self
                .world
                .multibody_joints
                .insert(self.bodies[parent_body], self.bodies[b], generic, true)
                .ok_or_else(|| PlantError::MultibodyRejected(joint.name.clone()))?;
            self.robot_joint = Some(handle);
            if joint.kind == JointKind::Fixed {
                sensor_child = Some(handle);
            } else if let Some(mimic) = joint.mimic {
                self.followers.push(Follower {
                    kind: joint.kind,
                    child: self.bodies[b],
                    leader: mimic.leader_dof,
                    multiplier: mimic.multiplier,
                    offset: mimic.offset,
                    damping: joint.damping,
                    friction: joint.friction,
                    link_id: 0,
                    dof: 0,
                });
            } else {
                self.actuated.push(Actuated {
                    kind: joint.kind,
                    parent: self.bodies[parent_body],
                    child: self.bodies[b],
                    axis_child: vec_to_glam(&(axis_rot * Vector3::x())),
                    link_id: 0,
                    dof: 0,
                });
            }
        }
        self.settle_dof_indices(sensor, sensor_child);
        Ok(())
    }

    /// Resolves the root type and reads each joint's link id and first dof in the multibody.
    fn settle_dof_indices(
        &mut self,
        sensor: Option<&SensorJointConfig>,
        sensor_child: Option<MultibodyJointHandle>,
    ) {
        let Some(handle) = self.robot_joint else {
            return;
        };
        let bodies = &self.world.bodies;
        if let Some((mb, _)) = self.world.multibody_joints.get_mut(handle) {
            mb.forward_kinematics(bodies, true);
            mb.damping_mut().fill(0.0);
        }
        let mbs = &self.world.multibody_joints;
        for act in &mut self.actuated {
            if let Some((mb, link_id)) = mbs.get(MultibodyJointHandle(act.child.0)) {
                act.link_id = link_id;
                act.dof = mb.link(link_id).map_or(0, |l| l.assembly_id());
            }
        }
        for f in &mut self.followers {
            if let Some((mb, link_id)) = mbs.get(MultibodyJointHandle(f.child.0)) {
                f.link_id = link_id;
                f.dof = mb.link(link_id).map_or(0, |l| l.assembly_id());
            }
        }
        if let (Some(cfg), Some(h)) = (sensor, sensor_child) {
            if let Some((mb, link_id)) = mbs.get(h) {
                self.sensor = Some(SensorJoint {
                    link_id,
                    first_dof: mb.link(link_id).map_or(0, |l| l.assembly_id()),
                    stiffness: cfg.stiffness,
                    damping: cfg.damping,
                });
            }
        }
        self.couple_followers(handle);
    }

    /// Adds one Rapier DoF coupling per `<mimic>` follower: the bilateral constraint
    /// `q_f − multiplier·q_leader − offset = 0` on the two coordinates, solved with the joints
    /// (its impulse acts on both, so the leader feels the follower like a gear or a tendon),
    /// with the solver's joint error correction pulling the position drift back.
    fn couple_followers(&mut self, handle: MultibodyJointHandle) {
        let Some((mb, _)) = self.world.multibody_joints.get_mut(handle) else {
            return;
        };
        for f in &self.followers {
            let Some(leader) = self.actuated.get(f.leader) else {
                continue;
            };
            mb.add_dof_coupling(MultibodyDofCoupling {
                link1: leader.link_id,
                dof1: 0,
                axis1: coordinate_axis(leader.kind),
                link2: f.link_id,
                dof2: 0,
                axis2: coordinate_axis(f.kind),
                coeff: f.multiplier,
                offset: f.offset,
            });
        }
    }

    /// The contact links' colliders: no mass, friction and restitution 0 (a pair takes the
    /// larger of its two, so the object's own), touching the objects of `filter`.
    fn insert_tool_colliders(
        &mut self,
        model: &RobotModel,
        config: &PlantConfig,
        filter: u32,
    ) -> Result<(), PlantError> {
        let groups = InteractionGroups::new(
            Group::from_bits_truncate(ROBOT_BIT),
            Group::from_bits_truncate(filter),
            InteractionTestMode::And,
        );
        for name in &config.contact_links {
            let l = model
                .link_index(name)
                .ok_or_else(|| PlantError::UnknownLink(name.clone()))?;
            for geom in &model.links[l].collisions {
                let shape = contact_shape(name, geom)?;
                let pose = self.assembly.link_offset[l] * geom.origin * shape.1;
                let collider = shape
                    .0
                    .position(pose_to_glam(&pose))
                    .density(0.0)
                    .friction(0.0)
                    .restitution(0.0)
                    .collision_groups(groups)
                    .build();
                let body = self.bodies[self.assembly.link_body[l]];
                let h =
                    self.world
                        .colliders
                        .insert_with_parent(collider, body, &mut self.world.bodies);
                self.tool_colliders.push(h);
            }
        }
        for a in &config.attachments {
            let l = model
                .link_index(&a.link)
                .ok_or_else(|| PlantError::UnknownLink(a.link.clone()))?;
            let pose = self.assembly.link_offset[l] * a.pose;
            let shape = object_shape(&a.name, &a.shape, true)?;
            let collider = contact_collider(shape, &pose, a.friction, a.restitution, groups);
            let body = self.bodies[self.assembly.link_body[l]];
            let h = self
                .world
                .colliders
                .insert_with_parent(collider, body, &mut self.world.bodies);
            self.tool_colliders.push(h);
        }
        Ok(())
    }

    fn set_initial_state(&mut self, model: &RobotModel, config: &PlantConfig) {
        let sensor = self.sensor;
        let joint_dynamics = config.joint_dynamics;
        let Some(handle) = self.robot_joint else {
            return;
        };
        let Some((mb, _)) = self.world.multibody_joints.get_mut(handle) else {
            return;
        };
        let n = mb.ndofs();
        let mut disp = vec![0.0; n];
        for (i, act) in self.actuated.iter().enumerate() {
            if let Some(d) = disp.get_mut(act.dof) {
                *d = config.initial_q.get(i).copied().unwrap_or(0.0);
            }
        }
        for f in &self.followers {
            if let Some(d) = disp.get_mut(f.dof) {
                let leader = config.initial_q.get(f.leader).copied().unwrap_or(0.0);
                *d = f.multiplier * leader + f.offset;
            }
        }
        mb.apply_displacements(&disp);
        let joints = model.moving_joints();
        for ((act, joint), qd0) in self.actuated.iter().zip(joints).zip(&config.initial_qd) {
            if let Some(v) = mb.generalized_velocity_mut().get_mut(act.dof) {
                *v = *qd0;
            }
            if joint_dynamics {
                mb.damping_mut()[act.dof] = joint.damping * config.damping_scale;
                mb.frictions_mut()[act.dof] = joint.friction * config.friction_scale;
            }
        }
        for f in &self.followers {
            let leader = config.initial_qd.get(f.leader).copied().unwrap_or(0.0);
            if let Some(v) = mb.generalized_velocity_mut().get_mut(f.dof) {
                *v = f.multiplier * leader;
            }
            if joint_dynamics {
                mb.damping_mut()[f.dof] = f.damping * config.damping_scale;
                mb.frictions_mut()[f.dof] = f.friction * config.friction_scale;
            }
        }
        if let Some(s) = sensor {
            if let Some(link) = mb.link_mut(s.link_id) {
                for axis in 0..6 {
                    link.joint.set_spring(axis, s.stiffness[axis], 0.0);
                }
            }
            for axis in 0..6 {
                mb.damping_mut()[s.first_dof + axis] = s.damping[axis];
            }
        }
        mb.forward_kinematics(&self.world.bodies, false);
        mb.update_rigid_bodies(&mut self.world.bodies, true);
    }
}

fn sensor_joint_index(model: &RobotModel, s: &SensorJointConfig) -> Result<usize, PlantError> {
    let j = model
        .joint_index(&s.joint)
        .ok_or_else(|| PlantError::UnknownJoint(s.joint.clone()))?;
    match model.joints[j].kind {
        JointKind::Fixed => Ok(j),
        kind => Err(PlantError::SensorJointNotFixed(
            s.joint.clone(),
            format!("{kind:?}").to_lowercase(),
        )),
    }
}

fn insert_bodies(
    world: &mut PhysicsWorld,
    model: &RobotModel,
    assembly: &Assembly,
) -> Result<Vec<RigidBodyHandle>, PlantError> {
    let mut handles = Vec::with_capacity(assembly.bodies.len());
    for (b, body) in assembly.bodies.iter().enumerate() {
        let builder = if b == 0 {
            RigidBodyBuilder::fixed()
        } else {
            let mass = body.mass.ok_or_else(|| massless(model, body.root_link))?;
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(mass_properties(&mass))
                .can_sleep(false)
        };
        handles.push(world.bodies.insert(builder));
    }
    Ok(handles)
}

fn massless(model: &RobotModel, link: usize) -> PlantError {
    let joint = model.links[link]
        .parent_joint
        .map_or_else(String::new, |j| model.joints[j].name.clone());
    PlantError::MasslessBody(model.links[link].name.clone(), joint)
}

/// The world's objects: `[environment]`'s surface first (object 0), then the scene's.
fn world_objects(config: &PlantConfig) -> Vec<ObjectConfig> {
    let environment = config.environment.as_ref().map(environment_object);
    environment
        .into_iter()
        .chain(config.objects.iter().cloned())
        .collect()
}

/// The objects the robot's contact links may touch, as collision-group bits.
fn robot_filter(objects: &[ObjectConfig]) -> u32 {
    objects
        .iter()
        .enumerate()
        .filter(|(_, o)| o.touches.robot)
        .fold(0, |bits, (k, _)| bits | object_bit(k))
}
