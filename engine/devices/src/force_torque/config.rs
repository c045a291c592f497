//! `[sensors.force_torque]` of a scene: the wrist sensor, how its samples reach the controller,
//! and the settings of the host's `sgtoft` conversion — one config, read by the scene and
//! wired by the runtime as is.

use super::delivery::Delivery;
use super::sensor::FtSensorConfig;
use super::sgtoft::ToolLoad;
use crate::bounds::Bounds;
use crate::error::DeviceError;
use nalgebra::Vector3;

/// The Lord 15/50 model of a run; `Default` is the paper's sensor, streamed, with the paper's
/// end effector compensated.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceTorqueConfig {
    /// The sensor: clock, noise, ADC, calibration error (the scene keys of the same names).
    pub sensor: FtSensorConfig,
    /// `delivery` (`"stream"` or `"on_request"`) and `max_request_rate_hz` (250).
    pub delivery: Delivery,
    /// `weight_compensation`: subtract the end effector's weight (eq. 28–33) (true).
    pub weight_compensation: bool,
    /// `tool_mass_kg`: end-effector mass beyond the gauges used by the compensation, kg (0.57).
    pub tool_mass_kg: f64,
    /// `tool_length_m`: end-effector length, its centre of mass at half of it, m (0.041).
    pub tool_length_m: f64,
    /// `tool_frame`: the link whose frame the converted wrench is expressed in; `None` = the
    /// sensor frame.
    pub tool_frame: Option<String>,
}

impl Default for ForceTorqueConfig {
    fn default() -> Self {
        Self {
            sensor: FtSensorConfig::default(),
            delivery: Delivery::Stream,
            weight_compensation: true,
            tool_mass_kg: 0.57,
            tool_length_m: 0.041,
            tool_frame: None,
        }
    }
}

impl ForceTorqueConfig {
    /// Checks every field against its range (the sensor's, the delivery's and the tool's).
    pub fn validate(&self) -> Result<(), DeviceError> {
        self.sensor.validate()?;
        self.delivery.validate()?;
        Bounds::NON_NEGATIVE
            .at_most(1e3)
            .check("sgtoft", "tool_mass_kg", self.tool_mass_kg)?;
        Bounds::NON_NEGATIVE
            .at_most(10.0)
            .check("sgtoft", "tool_length_m", self.tool_length_m)?;
        Ok(())
    }

    /// The load `sgtoft` compensates: the tool's mass (0 without compensation) at half its
    /// length along the sensor's x axis.
    pub fn tool_load(&self) -> ToolLoad {
        ToolLoad {
            mass_kg: if self.weight_compensation {
                self.tool_mass_kg
            } else {
                0.0
            },
            com_m: Vector3::new(self.tool_length_m * 0.5, 0.0, 0.0),
        }
    }
}
