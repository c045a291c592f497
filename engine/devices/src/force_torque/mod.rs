//! The Lord 15/50 wrist force/torque sensor (Volpe & Khosla §5.5, §6.2, Fig. 5–6) and the host's
//! conversion of its strain gauges to a wrench (`sgtoft`, §5.3, eq. 28–33).
//!
//! Sign convention (the plant's): the wrench is what the robot side applies to the tool side, in
//! N and N·m about the gauge centre; a tool hanging still reads +m·g upward, and pressing along
//! the tool's +x reads fx > 0.

mod calibration;
mod config;
mod delivery;
mod sensor;
mod sgtoft;

pub use calibration::{
    calibration_matrix, default_mounting, gauge_matrix, Calibration, CalibrationMatrix,
    GaugeMatrix, BEAM_RADIUS_IN, GAUGE_SENSITIVITY, MISALIGNMENT, M_PER_IN, NM_PER_LBF_IN,
    N_PER_LBF, POISSON_COUPLING,
};
pub use config::ForceTorqueConfig;
pub use delivery::{Delivered, Delivery, FtDelivery};
pub use sensor::{FtSensor, FtSensorConfig, GaugeSample};
pub use sgtoft::{world_from_sensor, Sgtoft, SgtoftConfig, ToolLoad};

#[cfg(test)]
mod tests;
