//! Errors raised while building or running the plant.

use thiserror::Error;

/// What can go wrong when the plant is built from a model and a configuration.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum PlantError {
    /// The configuration names a joint the model does not have.
    #[error("robot has no joint named `{0}`")]
    UnknownJoint(String),
    /// The configuration names a link the model does not have.
    #[error("robot has no link named `{0}`")]
    UnknownLink(String),
    /// The sensor joint must be a fixed joint of the URDF (the plant makes it compliant).
    #[error("sensor joint `{0}` must be a fixed joint in the URDF (it is {1})")]
    SensorJointNotFixed(String, String),
    /// A moving link carries no mass at all: its dynamics would be singular.
    #[error("link `{0}` is moved by joint `{1}` but has no mass in the plant body it belongs to")]
    MasslessBody(String, String),
    /// A value in the configuration has the wrong length.
    #[error("{what}: expected {expected} values, got {got}")]
    WrongLength {
        /// Which value.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A configuration value is outside its valid range.
    #[error("{0}")]
    InvalidValue(String),
    /// A contact link has geometry the contact model cannot use.
    #[error("contact link `{0}`: {1}")]
    UnsupportedContactShape(String, String),
    /// Rapier refused to build the multibody.
    #[error("Rapier rejected the multibody joint `{0}`")]
    MultibodyRejected(String),
}
