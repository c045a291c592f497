//! The Lord 15/50 gauge model: a plausible eight-gauge geometry, its true gauge matrix G (8×6)
//! and the calibration matrix C (6×8) with C·G = I, in the sensor's English units.
//!
//! # Geometry
//! The gauge frame has z along the sensor axis (the Lord convention). Four radial beams leave the
//! hub at azimuths ψₖ = 0°, 90°, 180°, 270°, radial unit rₖ = (cos ψₖ, sin ψₖ, 0) and tangential
//! unit tₖ = (−sin ψₖ, cos ψₖ, 0); each beam's load acts at the effective radius
//! [`BEAM_RADIUS_IN`]. A wrench (F, T) at the hub centre loads beam k with
//! - tangential force f_t = F·tₖ/2 + T_z/(4R) (Σ tₖtₖᵀ = 2·I, so the beams share F and T_z),
//! - axial force f_z = F_z/4 − (T·tₖ)/(2R) (the bending moments T_x, T_y),
//! - radial force f_r = F·rₖ/2 (carried in tension, seen only through Poisson coupling).
//!
//! Beam k carries two gauges: gauge 2k senses its axial bending, gauge 2k+1 its tangential
//! bending, each with sensitivity [`GAUGE_SENSITIVITY`] gauge units per lbf plus a small
//! misalignment cross-sensitivity [`MISALIGNMENT`] to the other bending direction and
//! [`POISSON_COUPLING`] to the radial load. The coupling pattern is the same on every beam, so the
//! layout keeps its 90° symmetry (F_x and F_y rows have equal norms). G has full column rank (6)
//! with two redundant readings (one per gauge family); C is its least-squares left inverse
//! C = (GᵀG)⁻¹Gᵀ, the matrix a factory calibration would produce. With R = 0.75 in and the
//! torques scaled by 1/R, the singular values of G span a ratio of about 2.5 (see the tests): the
//! inversion is well conditioned.

use crate::error::DeviceError;
use nalgebra::{SMatrix, SVector, UnitQuaternion, Vector3};

/// Newtons per pound-force.
pub const N_PER_LBF: f64 = 4.448_221_615_260_5;
/// Metres per inch.
pub const M_PER_IN: f64 = 0.0254;
/// Newton-metres per pound-force inch.
pub const NM_PER_LBF_IN: f64 = N_PER_LBF * M_PER_IN;
/// Effective radius at which each beam's load acts, in.
pub const BEAM_RADIUS_IN: f64 = 0.75;
/// Gauge output per lbf of beam load, gauge units/lbf (a rated load gives about one unit).
pub const GAUGE_SENSITIVITY: f64 = 1.0 / 40.0;
/// Cross-sensitivity of a gauge to the other bending direction of its beam (a 1.7° misalignment).
pub const MISALIGNMENT: f64 = 0.03;
/// Sensitivity of a gauge to its beam's radial (tension) load.
pub const POISSON_COUPLING: f64 = 0.02;

/// Gauge matrix: gauge units per (lbf, lbf·in), wrench order [Fx Fy Fz Tx Ty Tz].
pub type GaugeMatrix = SMatrix<f64, 8, 6>;
/// Calibration matrix: (lbf, lbf·in) per gauge unit.
pub type CalibrationMatrix = SMatrix<f64, 6, 8>;

/// What the host knows about a sensor: its calibration matrix, ADC scale and mounting.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Calibration matrix C, gauge units → (lbf, lbf·in) in the gauge frame.
    pub matrix: CalibrationMatrix,
    /// ADC counts per gauge unit.
    pub counts_per_gauge_unit: f64,
    /// Orientation of the gauge frame (z = sensor axis) in the plant's sensor frame.
    pub mounting: UnitQuaternion<f64>,
}

impl Calibration {
    /// The exact calibration of the default geometry with the given scale and mounting.
    pub fn lord_15_50(
        counts_per_gauge_unit: f64,
        mounting: UnitQuaternion<f64>,
    ) -> Result<Self, DeviceError> {
        Ok(Self {
            matrix: calibration_matrix(&gauge_matrix())?,
            counts_per_gauge_unit,
            mounting,
        })
    }
}

/// Default mounting: the gauge z axis along the plant sensor frame's +x (the tool axis), gauge y
/// along sensor y, gauge x along sensor −z (a +90° rotation about y).
pub fn default_mounting() -> UnitQuaternion<f64> {
    UnitQuaternion::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2)
}

/// The true gauge matrix G of the four-beam geometry described in the module docs.
pub fn gauge_matrix() -> GaugeMatrix {
    let mut g = GaugeMatrix::zeros();
    for k in 0..4 {
        let psi = f64::from(k) * std::f64::consts::FRAC_PI_2;
        let (s, c) = psi.sin_cos();
        let beam = beam_loads(Vector3::new(c, s, 0.0), Vector3::new(-s, c, 0.0));
        let axial = beam.row(1) + beam.row(0) * MISALIGNMENT + beam.row(2) * POISSON_COUPLING;
        let tangential = beam.row(0) + beam.row(1) * MISALIGNMENT + beam.row(2) * POISSON_COUPLING;
        let k = k as usize;
        g.set_row(2 * k, &(axial * GAUGE_SENSITIVITY));
        g.set_row(2 * k + 1, &(tangential * GAUGE_SENSITIVITY));
    }
    g
}

/// Beam loads (rows: tangential, axial, radial, lbf) per unit hub wrench (lbf, lbf·in).
fn beam_loads(r: Vector3<f64>, t: Vector3<f64>) -> SMatrix<f64, 3, 6> {
    let rad = BEAM_RADIUS_IN;
    SMatrix::<f64, 3, 6>::from_row_slice(&[
        t.x / 2.0,
        t.y / 2.0,
        0.0,
        0.0,
        0.0,
        1.0 / (4.0 * rad),
        0.0,
        0.0,
        0.25,
        -t.x / (2.0 * rad),
        -t.y / (2.0 * rad),
        0.0,
        r.x / 2.0,
        r.y / 2.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ])
}

/// The least-squares left inverse C = (GᵀG)⁻¹Gᵀ, so that C·G = I.
pub fn calibration_matrix(g: &GaugeMatrix) -> Result<CalibrationMatrix, DeviceError> {
    let gram = g.transpose() * g;
    let inv = gram.try_inverse().ok_or(DeviceError::Singular {
        what: "gauge matrix GᵀG",
    })?;
    Ok(inv * g.transpose())
}

/// Diagonal scale from (lbf, lbf·in) to (N, N·m).
pub fn english_to_si() -> SVector<f64, 6> {
    SVector::<f64, 6>::from_column_slice(&[
        N_PER_LBF,
        N_PER_LBF,
        N_PER_LBF,
        NM_PER_LBF_IN,
        NM_PER_LBF_IN,
        NM_PER_LBF_IN,
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn c_times_g_is_identity() {
        let g = gauge_matrix();
        let c = calibration_matrix(&g).expect("invertible");
        let err = (c * g - SMatrix::<f64, 6, 6>::identity()).abs().max();
        assert!(err < 1e-12, "max |C·G − I| = {err}");
    }

    #[test]
    fn geometry_is_well_conditioned() {
        // Torque columns scaled by 1/R so forces and torques are commensurate.
        let mut g = gauge_matrix();
        for col in 3..6 {
            g.column_mut(col).scale_mut(1.0 / BEAM_RADIUS_IN);
        }
        let sv = g.singular_values();
        let cond = sv.max() / sv.min();
        assert!(cond < 3.0, "condition number {cond}");
    }

    #[test]
    fn force_rows_x_and_y_have_equal_norms() {
        let c = calibration_matrix(&gauge_matrix()).expect("invertible");
        let (nx, ny) = (c.row(0).norm(), c.row(1).norm());
        assert!((nx - ny).abs() < 1e-12 * nx, "{nx} vs {ny}");
    }
}
