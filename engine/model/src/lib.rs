//! forcelab robot model: URDF loading, kinematics and rigid-body dynamics on nalgebra.
//!
//! - [`robot`]: the data model ([`RobotModel`], [`Link`], [`Joint`], ...).
//! - [`urdf`]: the loader ([`load_urdf`], [`parse_urdf`]), strict about what the physics needs
//!   and lenient, with a located warning, where published files are only untidy (rounding noise
//!   in an inertia, a welded link's unphysical inertia in a physical merged body, a massless
//!   link between two joints, a `<mimic>` on a fixed joint; see the [`urdf`] module docs).
//! - [`kinematics`]: joint transforms and forward kinematics.
//! - [`dynamics`]: the allocation-free [`Dynamics`] workspace (Jacobians, CRBA, RNEA, energies).
//! - [`wrench`]: [`Wrench`], the typed force and torque that crosses crates.
//! - [`error`]: [`ModelError`], with file, line and element in every message.

#![forbid(unsafe_code)]

pub mod dynamics;
pub mod error;
pub mod kinematics;
pub mod robot;
mod spatial;
pub mod urdf;
pub mod wrench;

pub use dynamics::Dynamics;
pub use error::{Location, ModelError};
pub use robot::*;
pub use urdf::{load_urdf, parse_urdf, LoadOptions, LoadedModel, SkippedCollision};
pub use wrench::Wrench;
