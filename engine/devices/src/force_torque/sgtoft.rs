//! The host-side conversion `sgtoft()` of Volpe & Khosla §5.3: bias subtraction, calibration
//! matrix, English → SI units (the last two folded into one matrix, as the paper did),
//! end-effector weight compensation (eq. 28–33) and the transform to the tool frame.

use super::calibration::{english_to_si, Calibration};
use super::sensor::GaugeSample;
use crate::error::{non_negative, DeviceError};
use forcelab_model::{Dynamics, RobotModel, Wrench};
use nalgebra::{Isometry3, SMatrix, SVector, UnitQuaternion, Vector3};

const DEVICE: &str = "sgtoft";

/// The end effector beyond the gauges: its mass and centre of mass in the sensor frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolLoad {
    /// Effective mass m_e, kg (0.57 in the paper).
    pub mass_kg: f64,
    /// Centre of mass in the plant's sensor frame, m: l_e·â with â the approach (tool) axis.
    pub com_m: Vector3<f64>,
}

impl Default for ToolLoad {
    /// The paper's end effector: m_e = 0.57 kg at l_e = 0.041 m along the tool axis (+x).
    /// (The DD Arm II URDF puts the COM at mid-length, 0.0205 m; pass that to match the plant.)
    fn default() -> Self {
        Self {
            mass_kg: 0.57,
            com_m: Vector3::new(0.041, 0.0, 0.0),
        }
    }
}

/// Host-side settings of the conversion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SgtoftConfig {
    /// The end-effector weight to compensate.
    pub tool: ToolLoad,
    /// Pose of the tool frame in the plant's sensor frame, sensor_from_tool (identity: report
    /// in the sensor frame).
    pub sensor_from_tool: Isometry3<f64>,
    /// Gauge bias, counts (replaced by [`Sgtoft::tare`]).
    pub bias: [f64; 8],
}

impl Default for SgtoftConfig {
    fn default() -> Self {
        Self {
            tool: ToolLoad::default(),
            sensor_from_tool: Isometry3::identity(),
            bias: [0.0; 8],
        }
    }
}

/// The conversion from gauge counts to the compensated wrench in the tool frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Sgtoft {
    /// Counts → (N, N·m) in the plant's sensor frame: mounting · units · C / counts-per-unit.
    to_si: SMatrix<f64, 6, 8>,
    /// Right inverse of `to_si`: the gauge counts that produce a given wrench.
    to_counts: SMatrix<f64, 8, 6>,
    config: SgtoftConfig,
}

impl Sgtoft {
    /// Builds the conversion from the host's nominal calibration.
    pub fn new(calibration: &Calibration, config: SgtoftConfig) -> Result<Self, DeviceError> {
        non_negative(DEVICE, "tool.mass_kg", config.tool.mass_kg)?;
        let rot = calibration.mounting.to_rotation_matrix().into_inner();
        let mut frame = SMatrix::<f64, 6, 6>::zeros();
        frame.fixed_view_mut::<3, 3>(0, 0).copy_from(&rot);
        frame.fixed_view_mut::<3, 3>(3, 3).copy_from(&rot);
        let units = SMatrix::<f64, 6, 6>::from_diagonal(&english_to_si());
        let to_si = frame * units * calibration.matrix / calibration.counts_per_gauge_unit;
        let gram = (to_si * to_si.transpose())
            .try_inverse()
            .ok_or(DeviceError::Singular {
                what: "calibration matrix C·Cᵀ",
            })?;
        Ok(Self {
            to_counts: to_si.transpose() * gram,
            to_si,
            config,
        })
    }

    /// Sets the bias from gauge samples taken at rest in a known pose: their mean minus the
    /// gauges the tool's weight produces there, so that the compensated wrench at that pose is 0.
    pub fn tare(
        &mut self,
        samples: &[GaugeSample],
        world_from_sensor: &UnitQuaternion<f64>,
        gravity_m_s2: &Vector3<f64>,
    ) -> Result<(), DeviceError> {
        if samples.is_empty() {
            return Err(DeviceError::LengthMismatch {
                what: "sgtoft tare samples",
                expected: 1,
                got: 0,
            });
        }
        let mut mean = SVector::<f64, 8>::zeros();
        for s in samples {
            mean += SVector::<f64, 8>::from_column_slice(&s.gauges);
        }
        mean /= samples.len() as f64;
        let weight = self.weight_wrench(&(world_from_sensor.inverse() * gravity_m_s2));
        let bias = mean - self.to_counts * weight;
        self.config.bias.copy_from_slice(bias.as_slice());
        Ok(())
    }

    /// The bias in use, counts.
    pub fn bias(&self) -> &[f64; 8] {
        &self.config.bias
    }

    /// Converts gauge counts to the compensated wrench [fx fy fz tx ty tz] (N, N·m) in the tool
    /// frame. `world_from_sensor` is the sensor frame's world rotation from the *measured*
    /// pose (FK of the nominal model at the measured q, see [`world_from_sensor`]), so
    /// kinematic errors show up as a weight residual.
    ///
    /// Weight compensation (eq. 28–33) in vector form: with g_s = Rᵀg the gravity in the sensor
    /// frame and c = l_e·â the tool's centre of mass, the tool at rest loads the gauges with
    /// f_w = −m_e·g_s and τ_w = m_e·c × (−g_s); both are removed. For g = (0, 0, −g) in world
    /// axes, c × (−g) = l_e·g·(a_y, −a_x, 0), so |τ_w| = l_e·m_e·g·sin θ with
    /// sin θ = √(a_x² + a_y²) (eq. 28, 31) and τ_x = |τ_w| sin φ, τ_y = −|τ_w| cos φ (eq. 29, 30)
    /// with cos φ = a_x/√(a_x² + a_y²) (eq. 33) and sin φ = a_y/√(a_x² + a_y²) (eq. 32 as printed
    /// lacks the a_y numerator). The paper's components are in world axes; here they are
    /// rotated into the sensor frame, and the force term f_w (5.6 N) is removed as well.
    pub fn convert(
        &self,
        gauges: &[f64; 8],
        world_from_sensor: &UnitQuaternion<f64>,
        gravity_m_s2: &Vector3<f64>,
    ) -> Wrench {
        let mut d = SVector::<f64, 8>::from_column_slice(gauges);
        d -= SVector::<f64, 8>::from_column_slice(&self.config.bias);
        let w = self.to_si * d - self.weight_wrench(&(world_from_sensor.inverse() * gravity_m_s2));
        self.in_tool_frame(&w)
    }

    /// The wrench the gauges carry from the tool's weight alone, sensor frame (eq. 28–30).
    fn weight_wrench(&self, gravity_sensor: &Vector3<f64>) -> SVector<f64, 6> {
        let ToolLoad { mass_kg, com_m } = self.config.tool;
        let f = -mass_kg * gravity_sensor;
        let t = com_m.cross(&f);
        SVector::<f64, 6>::from_column_slice(&[f.x, f.y, f.z, t.x, t.y, t.z])
    }

    /// Moves a sensor-frame wrench to the tool frame: f_t = Rᵀf, τ_t = Rᵀ(τ − p × f).
    fn in_tool_frame(&self, w: &SVector<f64, 6>) -> Wrench {
        let frame = &self.config.sensor_from_tool;
        let f = Vector3::new(w[0], w[1], w[2]);
        let t = Vector3::new(w[3], w[4], w[5]) - frame.translation.vector.cross(&f);
        let inv = frame.rotation.inverse();
        Wrench {
            force_n: inv * f,
            torque_nm: inv * t,
        }
    }
}

/// World rotation of `sensor_link` at joint positions `q` by FK of the (nominal) model.
/// Allocation-free; `sensor_link` must be a valid link index and `q` of length `model.dof`.
pub fn world_from_sensor(
    model: &RobotModel,
    dynamics: &mut Dynamics,
    q: &[f64],
    sensor_link: usize,
) -> UnitQuaternion<f64> {
    dynamics.link_poses(model, q)[sensor_link].rotation
}
