//! Cartesian quantities from the model services: poses, `ẋ = J q̇`, `τ = Jᵀ f`, and the
//! first-order impedance (Cartesian PD) of Volpe & Khosla eq. 25.

use nalgebra::{Vector3, Vector6};

use crate::config::PositionGains;

pub use task_space::cartesian::{Pose, Services};

/// `ẋ = J q̇` (6-vector: linear m/s, angular rad/s) for a 6×n column-major Jacobian.
pub fn twist(jacobian: &[f64], qd: &[f64]) -> Vector6<f64> {
    let mut v = Vector6::zeros();
    for (column, qd_j) in jacobian.chunks_exact(6).zip(qd) {
        for (r, x) in column.iter().enumerate() {
            v[r] += x * qd_j;
        }
    }
    v
}

/// `τ = Jᵀ w` for a wrench `w` (force N, moment N·m) written into `tau`.
pub fn joint_torques(jacobian: &[f64], wrench: &Vector6<f64>, tau: &mut [f64]) {
    for (t, column) in tau.iter_mut().zip(jacobian.chunks_exact(6)) {
        *t = column.iter().zip(wrench.iter()).map(|(j, w)| j * w).sum();
    }
}

/// Eq. 25 without the Jacobian: the wrench `K_v Δẋ + K_p Δx` of the first-order impedance,
/// with `Δx = x_c − x_m` ([`Pose::error_to`]: orientation error as a rotation vector) and
/// `Δẋ = ẋ_c − ẋ_m` (commanded angular velocity zero).
pub fn impedance_wrench(
    g: &PositionGains,
    commanded: &Pose,
    velocity_c: &Vector3<f64>,
    measured: &Pose,
    twist_m: &Vector6<f64>,
) -> Vector6<f64> {
    let error = measured.error_to(commanded);
    let force = g.kp_n_m * error.fixed_rows::<3>(0)
        + g.kd_n_s_m * (velocity_c - twist_m.fixed_rows::<3>(0));
    let moment =
        g.kp_nm_rad * error.fixed_rows::<3>(3) - g.kd_nm_s_rad * twist_m.fixed_rows::<3>(3);
    Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Rotation3};

    #[test]
    fn twist_and_torques_are_transposes() {
        // Two joints: column 0 = (1..6), column 1 = (6..1).
        let j: Vec<f64> = (1..=6).chain((1..=6).rev()).map(f64::from).collect();
        let v = twist(&j, &[1.0, 2.0]);
        assert_eq!(v, Vector6::new(13.0, 12.0, 11.0, 10.0, 9.0, 8.0));
        let mut tau = [0.0; 2];
        joint_torques(&j, &Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0), &mut tau);
        assert_eq!(tau, [7.0, 7.0]);
    }

    #[test]
    fn impedance_pulls_towards_the_setpoint_and_damps() {
        let g = PositionGains {
            kp_n_m: 100.0,
            kd_n_s_m: 10.0,
            kp_nm_rad: 5.0,
            kd_nm_s_rad: 1.0,
        };
        let measured = Pose {
            position: Vector3::new(0.0, 0.0, 0.1),
            rotation: Matrix3::identity(),
        };
        let commanded = Pose {
            position: Vector3::zeros(),
            rotation: *Rotation3::from_axis_angle(&Vector3::z_axis(), 0.1).matrix(),
        };
        let twist = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 2.0);
        let w = impedance_wrench(
            &g,
            &commanded,
            &Vector3::new(0.0, 0.0, -0.5),
            &measured,
            &twist,
        );
        let expected = Vector6::new(0.0, 0.0, -10.0 - 5.0, 0.0, 0.0, 0.5 - 2.0);
        assert!((w - expected).norm() < 1e-12, "{w}");
    }
}
