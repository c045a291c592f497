//! Task-space building blocks shared by forcelab's Cartesian controllers (the `impedance` and
//! `position_control` plugins), so that they run the same arithmetic: impedance with
//! `use_force = false` gives the position controllers' torques exactly.
//!
//! - [`cartesian`]: tool pose, Jacobian and the torque resolutions (Jᵀ, J⁻¹ with LU, computed
//!   torque) through the host's model services (Volpe & Khosla eq. 7, 8, 13–15).
//! - [`settings`]: per-axis Cartesian gains from scene parameters.
//! - [`signals`]: setpoints from reference channels, measured velocity (eq. 27 or the host's
//!   service) and the log channels.
//! - [`setup`]: the create-time checks (torque commands, tool frame, model services).
//! - [`fake`]: a fake six-joint model for unit tests of controllers built on these blocks.
#![forbid(unsafe_code)]

pub mod cartesian;
pub mod fake;
pub mod settings;
pub mod setup;
pub mod signals;
