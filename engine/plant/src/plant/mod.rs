//! The plant: robot multibody, compliant sensor joint, environment, stepping and readout.

use crate::assembly::{Assembly, BodyMass};
use crate::config::{EnvironmentConfig, PlantConfig, SensorJointConfig, SpringHardening};
use crate::convert::{pose_from_glam, pose_to_glam, vec_from_glam, vec_to_glam};
use crate::environment::{anchor_pose, frame_with_x_along, spring_rest_m, spring_segment};
use crate::error::PlantError;
use crate::sensor::SensorJoint;
use forcelab_model::{Geometry, JointKind, RobotModel, Shape, Wrench};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d_f64::prelude::*;

/// Ground truth about the tool–environment contact after the last step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ContactTruth {
    /// Whether any contact point carried a positive normal impulse in the last step.
    pub in_contact: bool,
    /// Normal contact force on the surface, N (contact impulse / dt).
    pub normal_force_n: f64,
    /// Compression of the environment spring, m (positive when pressed in).
    pub env_deflection_m: f64,
}

/// One actuated degree of freedom: where its effort goes in Rapier.
#[derive(Debug, Clone, Copy)]
struct Actuated {
    kind: JointKind,
    parent: RigidBodyHandle,
    child: RigidBodyHandle,
    /// Joint axis in the child body frame.
    axis_child: Vector,
    /// Multibody link id of the child.
    link_id: usize,
    /// Generalized coordinate index of this dof in the robot multibody.
    dof: usize,
}

/// A `<mimic>` follower: a multibody joint held at `multiplier · q_leader + offset` by a
/// Rapier DoF coupling (a bilateral constraint on the two coordinates).
#[derive(Debug, Clone, Copy)]
struct Follower {
    kind: JointKind,
    child: RigidBodyHandle,
    /// Index of the leader in `Plant::actuated` (= its model dof).
    leader: usize,
    multiplier: f64,
    offset: f64,
    /// The follower's own URDF `<dynamics>`: damping, friction.
    damping: f64,
    friction: f64,
    link_id: usize,
    dof: usize,
}

/// The joint coordinate of a one-dof Rapier joint: its free axis (LinX = 0, AngX = 3).
fn coordinate_axis(kind: JointKind) -> usize {
    match kind {
        JointKind::Prismatic => 0,
        _ => 3,
    }
}

/// The surface body and its joint.
#[derive(Debug, Clone)]
struct Environment {
    config: EnvironmentConfig,
    joint: MultibodyJointHandle,
    body: RigidBodyHandle,
    collider: ColliderHandle,
    link_id: usize,
    dof: usize,
}

const TOOL_GROUP: Group = Group::GROUP_1;
const SURFACE_GROUP: Group = Group::GROUP_2;

/// A Rapier world holding one robot (fixed base, reduced coordinates) and its environment.
pub struct Plant {
    world: PhysicsWorld,
    assembly: Assembly,
    bodies: Vec<RigidBodyHandle>,
    /// Any multibody joint of the robot, to reach its multibody (`None` for a rigid robot).
    robot_joint: Option<MultibodyJointHandle>,
    actuated: Vec<Actuated>,
    followers: Vec<Follower>,
    efforts: Vec<f64>,
    sensor: Option<SensorJoint>,
    environment: Option<Environment>,
    tool_colliders: Vec<ColliderHandle>,
    steps: u64,
}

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
            tool_colliders: Vec::new(),
            steps: 0,
        };
        plant.insert_joints(model, config.sensor.as_ref())?;
        plant.insert_tool_colliders(model, config)?;
        if let Some(env) = &config.environment {
            plant.insert_environment(env)?;
        }
        plant.set_initial_state(model, config);
        plant.set_coriolis_treatment(config.semi_implicit_coriolis);
        Ok(plant)
    }

    /// Sets the Coriolis treatment of the robot's and the environment's multibodies.
    fn set_coriolis_treatment(&mut self, semi_implicit: bool) {
        let robot = self.robot_joint;
        let environment = self.environment.as_ref().map(|e| e.joint);
        for handle in [robot, environment].into_iter().flatten() {
            if let Some((mb, _)) = self.world.multibody_joints.get_mut(handle) {
                mb.set_implicit_coriolis(semi_implicit);
            }
        }
    }

    /// Number of actuated joints (the model's coordinates; `<mimic>` followers excluded).
    pub fn dof(&self) -> usize {
        self.actuated.len()
    }

    /// Physics step, s.
    pub fn dt_s(&self) -> f64 {
        self.world.integration_parameters.dt
    }

    /// Number of steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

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

    /// Gravity of the world, m/s².
    fn gravity(&self) -> Vector3<f64> {
        vec_from_glam(self.world.gravity)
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
    /// [`RobotModel::mimic_followers`], rad or m (ground truth: the coupling holds them at
    /// `multiplier · q_leader + offset` to within the constraint solver's drift).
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

    /// Ground truth of the contact between the contact links and the environment surface.
    pub fn contact(&self) -> ContactTruth {
        let Some(env) = &self.environment else {
            return ContactTruth::default();
        };
        let mut impulse = 0.0;
        for tool in &self.tool_colliders {
            if let Some(pair) = self.world.narrow_phase.contact_pair(*tool, env.collider) {
                impulse += pair.total_impulse_magnitude();
            }
        }
        ContactTruth {
            in_contact: impulse > 0.0,
            normal_force_n: impulse / self.dt_s(),
            env_deflection_m: -self.env_coordinate_m(env),
        }
    }

    fn env_coordinate_m(&self, env: &Environment) -> f64 {
        self.world
            .multibody_joints
            .get(env.joint)
            .and_then(|(mb, _)| mb.link(env.link_id))
            .map_or(0.0, |link| link.joint().coords()[0])
    }

    /// Kinetic energy of every moving body (robot and surface), J.
    pub fn kinetic_energy_j(&self) -> f64 {
        let surface = self.environment.as_ref().map(|e| e.body);
        self.bodies
            .iter()
            .copied()
            .chain(surface)
            .filter_map(|h| self.world.bodies.get(h))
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
        let env = self.environment.as_ref()?;
        let rb = self.world.bodies.get(env.body)?;
        Some(pose_from_glam(rb.position()))
    }

    /// The environment's configuration as currently in force.
    pub fn environment(&self) -> Option<&EnvironmentConfig> {
        self.environment.as_ref().map(|e| &e.config)
    }

    /// Moves the surface (its anchor) by `delta_m` along the outward normal, instantly.
    pub fn move_surface(&mut self, delta_m: f64) {
        let Some(env) = self.environment.as_mut() else {
            return;
        };
        env.config.d0_m += delta_m;
        let frame = anchor_pose(&env.config);
        if let Some((mb, _)) = self.world.multibody_joints.get_mut(env.joint) {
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
        if let Some(env) = self.environment.as_mut() {
            env.config.hardening = hardening;
        }
        let material = self
            .environment
            .as_ref()
            .map(|e| (e.config.stiffness_n_m, e.config.damping_n_s_m));
        if let Some((k, c)) = material {
            // Back to the first segment; the next step picks the one of its compression.
            self.set_surface_material(k, c);
        }
        Ok(())
    }

    /// Changes the surface's stiffness (N/m, k₁ of a hardening spring) and damping (N·s/m).
    pub fn set_surface_material(&mut self, stiffness_n_m: f64, damping_n_s_m: f64) {
        let gravity = self.gravity();
        let Some(env) = self.environment.as_mut() else {
            return;
        };
        env.config.stiffness_n_m = stiffness_n_m;
        env.config.damping_n_s_m = damping_n_s_m;
        let rest = spring_rest_m(&env.config, &gravity);
        if let Some((mb, _)) = self.world.multibody_joints.get_mut(env.joint) {
            if let Some(link) = mb.link_mut(env.link_id) {
                link.joint.set_spring(0, stiffness_n_m, rest);
            }
            if let Some(d) = mb.damping_mut().get_mut(env.dof) {
                *d = damping_n_s_m;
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

    fn insert_tool_colliders(
        &mut self,
        model: &RobotModel,
        config: &PlantConfig,
    ) -> Result<(), PlantError> {
        let groups = InteractionGroups::new(TOOL_GROUP, SURFACE_GROUP, InteractionTestMode::And);
        let friction = config.environment.as_ref().map_or(0.0, |e| e.friction);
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
                    .friction(friction)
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
        Ok(())
    }

    fn insert_environment(&mut self, env: &EnvironmentConfig) -> Result<(), PlantError> {
        let anchor = anchor_pose(env);
        let anchor_body = self
            .world
            .bodies
            .insert(RigidBodyBuilder::fixed().pose(pose_to_glam(&anchor)));
        let mprops = MassProperties::new(Vector::ZERO, env.mass_kg, Vector::splat(1e-6));
        let surface = self.world.bodies.insert(
            RigidBodyBuilder::dynamic()
                .pose(pose_to_glam(&anchor))
                .additional_mass_properties(mprops)
                .can_sleep(false),
        );
        let half = env.size_m * 0.5;
        let collider = ColliderBuilder::cuboid(half.z, half.x, half.y)
            .position(Pose::from_translation(Vector::new(-half.z, 0.0, 0.0)))
            .density(0.0)
            .friction(env.friction)
            .restitution(0.0)
            .collision_groups(InteractionGroups::new(
                SURFACE_GROUP,
                TOOL_GROUP,
                InteractionTestMode::And,
            ))
            .build();
        let collider =
            self.world
                .colliders
                .insert_with_parent(collider, surface, &mut self.world.bodies);
        let joint = GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
            .local_frame1(Pose::IDENTITY)
            .local_frame2(Pose::IDENTITY)
            .build();
        let handle = self
            .world
            .multibody_joints
            .insert(anchor_body, surface, joint, true)
            .ok_or_else(|| PlantError::MultibodyRejected("environment".into()))?;
        let (link_id, dof) = match self.world.multibody_joints.get_mut(handle) {
            Some((mb, link_id)) => {
                mb.forward_kinematics(&self.world.bodies, true);
                (link_id, mb.link(link_id).map_or(0, |l| l.assembly_id()))
            }
            None => return Err(PlantError::MultibodyRejected("environment".into())),
        };
        self.environment = Some(Environment {
            config: env.clone(),
            joint: handle,
            body: surface,
            collider,
            link_id,
            dof,
        });
        self.set_surface_material(env.stiffness_n_m, env.damping_n_s_m);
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

/// Rejects configurations whose vectors do not match the model.
fn check_config(model: &RobotModel, config: &PlantConfig) -> Result<(), PlantError> {
    let lens = [
        ("initial_q", config.initial_q.len()),
        ("initial_qd", config.initial_qd.len()),
    ];
    for (what, got) in lens {
        if got != model.dof {
            return Err(PlantError::WrongLength {
                what,
                expected: model.dof,
                got,
            });
        }
    }
    if !(config.dt_s > 0.0 && config.dt_s.is_finite()) {
        return Err(PlantError::InvalidValue(format!(
            "physics step must be positive, got {} s",
            config.dt_s
        )));
    }
    check_hardening(
        config
            .environment
            .as_ref()
            .and_then(|e| e.hardening.as_ref()),
    )
}

/// Rejects a hardening whose depth or stiffness is not a positive finite number.
fn check_hardening(hardening: Option<&SpringHardening>) -> Result<(), PlantError> {
    let Some(h) = hardening else {
        return Ok(());
    };
    let positive = |v: f64| v > 0.0 && v.is_finite();
    if positive(h.depth_m) && positive(h.stiffness_n_m) {
        Ok(())
    } else {
        Err(PlantError::InvalidValue(format!(
            "environment hardening: depth ({} m) and stiffness ({} N/m) must be positive",
            h.depth_m, h.stiffness_n_m
        )))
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

/// Natural frequency of Rapier's contact regularisation, Hz: far above every physical mode, so
/// the contact itself is rigid and all compliance comes from the sensor and environment joints.
/// Rapier's default (30 Hz, 60 Hz against fixed bodies) acts as a hidden ~kN/m spring that lets
/// a pressed tool creep into the surface; results converge from about 30 kHz on (measured on
/// the demo scenes: the beam's final angle and the arm's impact peak stop changing).
const CONTACT_NATURAL_FREQUENCY_HZ: f64 = 1e5;

fn configure_integration(params: &mut IntegrationParameters, config: &PlantConfig) {
    params.dt = config.dt_s;
    params.num_solver_iterations = config.substeps.max(1);
    params.num_internal_pgs_iterations = config.solver_iterations.max(1);
    params.contact_softness.natural_frequency = CONTACT_NATURAL_FREQUENCY_HZ;
    params.static_contact_softness.natural_frequency = CONTACT_NATURAL_FREQUENCY_HZ;
    // Penetration slop: the default (1 mm) is three orders of magnitude above a stiff sensor's
    // deflection; keep the allowed error well below the contact deflections we measure.
    params.normalized_allowed_linear_error = 1e-6;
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

/// Rapier mass properties with the principal axes computed by nalgebra's symmetric eigen
/// solver (parry's glam-based one mismatches eigenvalues and eigenvectors when two principal
/// moments are equal, the usual case of a rod or a disc, swapping Ixx and Iyy).
fn mass_properties(mass: &BodyMass) -> MassProperties {
    let eigen = nalgebra::SymmetricEigen::new(mass.inertia_kg_m2);
    let mut axes = eigen.eigenvectors;
    let mut moments = eigen.eigenvalues;
    if axes.determinant() < 0.0 {
        axes.swap_columns(1, 2);
        moments.swap_rows(1, 2);
    }
    let frame =
        UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(axes));
    let q = frame.quaternion();
    MassProperties::with_principal_inertia_frame(
        vec_to_glam(&mass.com_m),
        mass.mass_kg,
        Vector::new(moments.x.max(0.0), moments.y.max(0.0), moments.z.max(0.0)),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// A revolute or prismatic joint whose free axis (Rapier's x) is the URDF axis.
fn axis_joint(
    kind: JointKind,
    frame1: &Isometry3<f64>,
    joint: &forcelab_model::Joint,
) -> (GenericJoint, UnitQuaternion<f64>) {
    let axis_rot = frame_with_x_along(&joint.axis);
    let (mask, axis) = match kind {
        JointKind::Prismatic => (JointAxesMask::LOCKED_PRISMATIC_AXES, JointAxis::LinX),
        _ => (JointAxesMask::LOCKED_REVOLUTE_AXES, JointAxis::AngX),
    };
    let f1 = frame1 * Isometry3::from_parts(Translation3::identity(), axis_rot);
    let f2 = Isometry3::from_parts(Translation3::identity(), axis_rot);
    let mut builder = GenericJointBuilder::new(mask)
        .local_frame1(pose_to_glam(&f1))
        .local_frame2(pose_to_glam(&f2));
    if kind != JointKind::Continuous && joint.lower.is_finite() && joint.upper.is_finite() {
        builder = builder.limits(axis, [joint.lower, joint.upper]);
    }
    (builder.build(), axis_rot)
}

/// A joint with all six axes free (the sensor); springs are set once the multibody exists.
fn free_joint(frame1: &Isometry3<f64>) -> GenericJoint {
    GenericJointBuilder::new(JointAxesMask::empty())
        .local_frame1(pose_to_glam(frame1))
        .local_frame2(Pose::IDENTITY)
        .build()
}

/// A Rapier collider for a URDF collision shape, with the extra rotation that maps Rapier's
/// y-axis cylinder onto URDF's z-axis cylinder.
fn contact_shape(
    link: &str,
    geom: &Geometry,
) -> Result<(ColliderBuilder, Isometry3<f64>), PlantError> {
    let identity = Isometry3::identity();
    match &geom.shape {
        Shape::Sphere { radius_m } => Ok((ColliderBuilder::ball(*radius_m), identity)),
        Shape::Box { size_m } => Ok((
            ColliderBuilder::cuboid(size_m.x * 0.5, size_m.y * 0.5, size_m.z * 0.5),
            identity,
        )),
        Shape::Cylinder { radius_m, length_m } => Ok((
            ColliderBuilder::cylinder(length_m * 0.5, *radius_m),
            Isometry3::rotation(Vector3::x() * std::f64::consts::FRAC_PI_2),
        )),
        Shape::Mesh { path, .. } => Err(PlantError::UnsupportedContactShape(
            link.to_string(),
            format!(
                "mesh {} cannot be used for contact; give the link a box, cylinder or sphere collision",
                path.display()
            ),
        )),
    }
}
