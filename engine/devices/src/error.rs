//! The error type of every device constructor and fallible device call, and [`Bounds::check`],
//! which turns a value outside its bounds into one.

use crate::bounds::{number_text, Bounds};
use thiserror::Error;

/// What went wrong in a device model; every message names the device, the value and the limit.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum DeviceError {
    /// A configuration value is out of its admissible range.
    #[error("{device}: {parameter} = {} is invalid: {reason}", number_text(*.value))]
    InvalidParameter {
        /// The device or routine being configured.
        device: &'static str,
        /// The offending field.
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// The admissible range or the reason it is rejected (`must be > 0 and ≤ 1000`).
        reason: String,
    },
    /// A routine name that is not in the processor's cost table.
    #[error("unknown routine `{name}`; the cost table has: {known}")]
    UnknownRoutine {
        /// The name asked for.
        name: String,
        /// The table's names, comma separated.
        known: String,
    },
    /// A slice of the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    LengthMismatch {
        /// What the slice is.
        what: &'static str,
        /// The required length.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// A link or joint the device needs is missing from the robot model.
    #[error("robot model `{robot}` has no link `{link}`")]
    MissingLink {
        /// Robot name.
        robot: String,
        /// The link asked for.
        link: String,
    },
    /// A matrix that must be invertible is not.
    #[error("{what} is singular or ill-conditioned")]
    Singular {
        /// Which matrix.
        what: &'static str,
    },
    /// The command-delay queue has no room for another pending command.
    #[error(
        "command delay: {pending} commands already pending (capacity {capacity}) at step {step}"
    )]
    QueueFull {
        /// Commands waiting.
        pending: usize,
        /// Queue capacity (latency steps + 1).
        capacity: usize,
        /// The step of the rejected push.
        step: u64,
    },
}

impl DeviceError {
    /// Shorthand for [`DeviceError::InvalidParameter`].
    pub(crate) fn invalid(
        device: &'static str,
        parameter: &'static str,
        value: f64,
        reason: impl Into<String>,
    ) -> Self {
        Self::InvalidParameter {
            device,
            parameter,
            value,
            reason: reason.into(),
        }
    }
}

impl Bounds {
    /// `value` if it lies inside, else [`DeviceError::InvalidParameter`] for `device`'s
    /// `parameter` (the scene key of the same name).
    pub fn check(
        self,
        device: &'static str,
        parameter: &'static str,
        value: f64,
    ) -> Result<f64, DeviceError> {
        if self.contains(value) {
            Ok(value)
        } else {
            Err(DeviceError::InvalidParameter {
                device,
                parameter,
                value,
                reason: self.describe(),
            })
        }
    }
}

/// Checks that `value` is finite and ≥ 0.
pub(crate) fn non_negative(
    device: &'static str,
    parameter: &'static str,
    value: f64,
) -> Result<f64, DeviceError> {
    Bounds::NON_NEGATIVE.check(device, parameter, value)
}

/// Checks that `value` is finite and > 0.
pub(crate) fn positive(
    device: &'static str,
    parameter: &'static str,
    value: f64,
) -> Result<f64, DeviceError> {
    Bounds::POSITIVE.check(device, parameter, value)
}
