//! The forcelab plant: a Rapier (double precision, reduced coordinates) world built from a
//! [`forcelab_model::RobotModel`].
//!
//! - [`assembly`]: URDF links merged into rigid bodies across fixed joints, inertias exactly as
//!   written, multibody joints built from the joint origins and axes.
//! - [`springs`]: the hardening spring law the environment and compliant mounts share.
//! - [`sensor`]: the compliant 6-axis F/T joint and the wrench transmitted through it.
//! - [`environment`]: the surface body on a compliant prismatic spring-damper joint (linear, or
//!   hardening beyond a compression).
//! - [`objects`]: the world's objects beside the robot: shapes, mounts (fixed, compliant, free,
//!   moving), friction and which pairs touch; `[environment]` is one of them.
//! - [`plant`]: the [`Plant`] itself, one file per concern: building the Rapier world from the
//!   model, stepping (joint efforts applied exactly), changing the surface between steps,
//!   reading state and ground truth.
//!
//! The plant knows nothing of scene files or controllers: it is configured by [`PlantConfig`].

#![forbid(unsafe_code)]

pub mod assembly;
pub mod config;
mod convert;
pub mod environment;
pub mod error;
pub mod objects;
pub mod plant;
pub mod sensor;
pub mod springs;

pub use config::{
    Coriolis, EnvironmentConfig, ImpactSubsteps, PlantConfig, SensorJointConfig, SpringIntegration,
    DEFAULT_SOLVER_ITERATIONS, DEFAULT_SUBSTEPS,
};
pub use error::PlantError;
pub use objects::{
    Attachment, CompliantMount, Mount, ObjectConfig, ObjectShape, Touches, Trajectory,
    ENVIRONMENT_OBJECT, MAX_OBJECTS,
};
pub use plant::{
    shape_mass, ContactTruth, ObjectContact, Plant, SpringChoice, EXPLICIT_SPRING_LIMIT,
};
pub use springs::SpringHardening;
