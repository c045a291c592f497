//! The plant: one robot multibody with its compliant sensor joint and its environment, in a
//! Rapier world. This file holds the [`Plant`] and the handles it keeps; its methods are spread
//! over the files of what they do:
//!
//! - `build`: building the Rapier world from the model ([`Plant::new`]): bodies, multibody
//!   joints, `<mimic>` couplings, contact colliders, the environment, the initial state;
//! - `rapier_parts`: the Rapier form of one model piece: integration parameters, exact mass
//!   properties, axis and free joints, contact shapes;
//! - `step`: the physics step ([`Plant::step`]), applying the joint efforts as torques;
//! - `impact`: the substeps of each step, more around the impacts of the contact links;
//! - `objects`: the world's objects: bodies, colliders and collision groups, compliant joints,
//!   kinematic trajectories, contact with the robot;
//! - `spring_treatment`: explicit or implicit springs, per multibody;
//! - `surface`: changing the environment between steps (move it, its material, its hardening);
//! - `state`: reading ground truth: joint positions and velocities, poses, the sensor wrench,
//!   contact truth, energy.

use crate::assembly::Assembly;
use crate::config::{EnvironmentConfig, SpringIntegration};
use crate::convert::vec_from_glam;
use crate::objects::ObjectConfig;
use crate::sensor::SensorJoint;
use forcelab_model::JointKind;
use nalgebra::Vector3;
use rapier3d_f64::prelude::*;

mod build;
mod impact;
mod objects;
mod rapier_parts;
mod spring_treatment;
mod state;
mod step;
mod surface;

pub use objects::ObjectContact;
pub use rapier_parts::shape_mass;
pub use spring_treatment::{SpringChoice, EXPLICIT_SPRING_LIMIT};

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

/// `[environment]`: its configuration as in force, and its object.
#[derive(Debug, Clone)]
struct Environment {
    config: EnvironmentConfig,
    /// Index of its object in `Plant::objects`.
    object: usize,
}

/// The multibody joint of a compliant object.
#[derive(Debug, Clone, Copy)]
struct ObjectJoint {
    handle: MultibodyJointHandle,
    link_id: usize,
    /// The multibody coordinate of its first free axis.
    first_dof: usize,
    /// Rest coordinate of each axis's spring (the weight preload), m or rad.
    rest: [f64; 6],
}

/// One object in the Rapier world.
#[derive(Debug, Clone)]
struct ObjectBody {
    config: ObjectConfig,
    body: RigidBodyHandle,
    collider: ColliderHandle,
    joint: Option<ObjectJoint>,
    /// When a moving object's path started, s (0, or the time it was last given one).
    path_start_s: f64,
}

/// A Rapier world holding one robot (fixed base, reduced coordinates) and the objects beside it
/// (`[environment]`'s surface among them).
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
    objects: Vec<ObjectBody>,
    tool_colliders: Vec<ColliderHandle>,
    spring_integration: SpringIntegration,
    spring_choices: Vec<SpringChoice>,
    /// More substeps around impacts, and where that stands (`None`: off).
    impact: Option<impact::ImpactRefinement>,
    steps: u64,
}

impl Plant {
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

    /// Gravity of the world, m/s².
    fn gravity(&self) -> Vector3<f64> {
        vec_from_glam(self.world.gravity)
    }
}
