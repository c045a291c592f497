//! Cartesian kinematics and the two torque resolutions of Volpe & Khosla §3–4, shared by the
//! `impedance` and `position_control` plugins (`position_control` includes this file with
//! `#[path]`, so both plugins run the very same arithmetic).
//!
//! - [`Services`]: the model services a law needs (the host's [`Model`], or a fake in tests).
//! - [`Tool`]: the measured tool pose `x_m = F(θ_m)` (eq. 17), Jacobian `J(θ_m)` (eq. 19) and
//!   twist `ẋ_m = J θ̇_m` (eq. 18).
//! - [`Resolution`]: how a Cartesian command becomes joint torques, either through the Jacobian
//!   transpose, `τ = Jᵀ w + g` (eq. 22, 25), or by computed torque through the inverse Jacobian,
//!   `u = J⁻¹(ẍ − J̇θ̇)` (eq. 15) and `τ = D u + h + g` (eq. 13).

use forcelab_sdk::{ControllerError, Model};
use nalgebra::{Matrix3, Matrix4, Matrix6, Matrix6xX, Rotation3, Vector3, Vector6, LU};

/// Smallest accepted ratio of the smallest to the largest LU pivot of the 6×6 Jacobian; below
/// it the Jacobian counts as singular.
pub const SINGULAR_PIVOT_RATIO: f64 = 1e-6;

/// The model services the laws use.
pub trait Services {
    /// World pose of link `link` at `q`, column-major 4×4.
    fn link_pose(&self, q: &[f64], link: usize) -> Result<[f64; 16], ControllerError>;
    /// Geometric Jacobian of link `link`'s origin, 6×n column-major (vx vy vz wx wy wz).
    fn jacobian(&self, q: &[f64], link: usize, out: &mut [f64]) -> Result<(), ControllerError>;
    /// `J̇ θ̇` of link `link`'s origin.
    fn jdot_qdot(&self, q: &[f64], qd: &[f64], link: usize) -> Result<[f64; 6], ControllerError>;
    /// Gravity torques g(θ), eq. 9.
    fn gravity(&self, q: &[f64], out: &mut [f64]) -> Result<(), ControllerError>;
    /// Inverse dynamics `D(θ) θ̈ + h(θ, θ̇) + g(θ)`, eq. 13.
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ControllerError>;
}

impl Services for Model {
    fn link_pose(&self, q: &[f64], link: usize) -> Result<[f64; 16], ControllerError> {
        Model::link_pose(self, q, link)
    }
    fn jacobian(&self, q: &[f64], link: usize, out: &mut [f64]) -> Result<(), ControllerError> {
        Model::jacobian(self, q, link, out)
    }
    fn jdot_qdot(&self, q: &[f64], qd: &[f64], link: usize) -> Result<[f64; 6], ControllerError> {
        Model::jdot_qdot(self, q, qd, link)
    }
    fn gravity(&self, q: &[f64], out: &mut [f64]) -> Result<(), ControllerError> {
        Model::gravity(self, q, out)
    }
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ControllerError> {
        Model::inverse_dynamics(self, q, qd, qdd, out)
    }
}

/// A rigid pose in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Origin of the frame, m.
    pub position: Vector3<f64>,
    /// Orientation of the frame.
    pub rotation: Matrix3<f64>,
}

impl Pose {
    /// From a column-major 4×4 homogeneous matrix.
    pub fn from_matrix(m: &[f64; 16]) -> Self {
        let m = Matrix4::from_column_slice(m);
        Self {
            position: Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]),
            rotation: m.fixed_view::<3, 3>(0, 0).into_owned(),
        }
    }

    /// `Δx = x_c − x_m` (eq. 11) of `commanded` relative to `self`: the position difference,
    /// then the orientation error `R_c R_mᵀ` as a rotation vector (axis × angle, rad, world).
    pub fn error_to(&self, commanded: &Pose) -> Vector6<f64> {
        let p = commanded.position - self.position;
        let r =
            Rotation3::from_matrix(&(commanded.rotation * self.rotation.transpose())).scaled_axis();
        Vector6::new(p.x, p.y, p.z, r.x, r.y, r.z)
    }
}

/// The tool measured at one tick: eq. 17–19.
#[derive(Debug, Clone, PartialEq)]
pub struct Tool {
    /// `x_m = F(θ_m)`, eq. 17.
    pub pose: Pose,
    /// `J(θ_m)`, 6×n, eq. 19.
    pub jacobian: Matrix6xX<f64>,
    /// `ẋ_m = J θ̇_m` (linear m/s, angular rad/s), eq. 18.
    pub twist: Vector6<f64>,
}

impl Tool {
    /// Measures link `link` at `q` moving at `qd`; `buffer` holds 6·n entries.
    pub fn measure(
        s: &impl Services,
        link: usize,
        q: &[f64],
        qd: &[f64],
        buffer: &mut [f64],
    ) -> Result<Self, ControllerError> {
        let pose = Pose::from_matrix(&s.link_pose(q, link)?);
        s.jacobian(q, link, buffer)?;
        let jacobian = Matrix6xX::from_column_slice(buffer);
        let twist = &jacobian * nalgebra::DVector::from_column_slice(qd);
        Ok(Self {
            pose,
            jacobian,
            twist: Vector6::from_column_slice(twist.as_slice()),
        })
    }

    /// `u = J⁻¹(ẍ − J̇θ̇)` (eq. 8, 15) by LU of the square Jacobian; a singular Jacobian (a
    /// pivot ratio under [`SINGULAR_PIVOT_RATIO`]) is an error naming the configuration.
    pub fn joint_acceleration(
        &self,
        acceleration: &Vector6<f64>,
        jdot_qdot: &Vector6<f64>,
        q: &[f64],
    ) -> Result<Vector6<f64>, ControllerError> {
        let singular = |why: &str| {
            ControllerError::new(format!(
                "the 6×6 tool Jacobian is singular at q = {q:.4?} rad ({why}): J⁻¹ (eq. 15) does not exist; move the arm away from the singularity (e.g. j5 ≠ 0 so that j4 and j6 are not aligned) or use a Jacobian-transpose law (impedance steady_state, position cartesian_pd)"
            ))
        };
        if self.jacobian.ncols() != 6 {
            return Err(ControllerError::new(format!(
                "J⁻¹ (eq. 15) needs a square 6×6 Jacobian, but the robot has {} joints",
                self.jacobian.ncols()
            )));
        }
        let lu = LU::new(Matrix6::from_column_slice(self.jacobian.as_slice()));
        let pivots = lu.u().diagonal().map(f64::abs);
        let ratio = pivots.min() / pivots.max();
        if ratio.is_nan() || ratio < SINGULAR_PIVOT_RATIO {
            return Err(singular(&format!("LU pivot ratio {ratio:.1e}")));
        }
        lu.solve(&(acceleration - jdot_qdot))
            .ok_or_else(|| singular("LU solve failed"))
    }
}

/// What a resolution needs of the tick: the tool link, the measured joints and the tool.
#[derive(Debug, Clone, Copy)]
pub struct State<'a> {
    /// Index of the tool link in the model services.
    pub link: usize,
    /// Measured joint positions θ_m.
    pub q: &'a [f64],
    /// Joint velocity estimate θ̇_m (eq. 27).
    pub qd: &'a [f64],
    /// The tool at this tick.
    pub tool: &'a Tool,
}

/// How a Cartesian command becomes joint torques.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Resolution {
    /// `τ = Jᵀ (Λ ∘ a + f) + g` (eq. 22; with `Λ = 1` and `f = 0` eq. 25): a wrench through the
    /// Jacobian transpose, the acceleration-like command scaled by the diagonal gains `Λ`.
    Transpose {
        /// The diagonal `Λ` of `Λ M⁻¹` (kg, kg·m²); ones for a plain wrench.
        lambda: Vector6<f64>,
        /// Whether `g(θ)` is added (eq. 9).
        gravity: bool,
    },
    /// `τ = D J⁻¹(a − J̇θ̇) + h + g + Jᵀ f` (eq. 13–15, 20): computed torque with the inverse
    /// Jacobian.
    ComputedTorque,
}

impl Resolution {
    /// Joint torques into `tau` for the Cartesian command `a` (an acceleration for
    /// [`ComputedTorque`](Self::ComputedTorque), scaled by `Λ` for
    /// [`Transpose`](Self::Transpose)) and the wrench `f` fed through `Jᵀ` (eq. 14).
    pub fn torques(
        &self,
        s: &impl Services,
        x: &State<'_>,
        a: &Vector6<f64>,
        f: &Vector6<f64>,
        tau: &mut [f64],
    ) -> Result<(), ControllerError> {
        match self {
            Self::Transpose { lambda, gravity } => {
                if *gravity {
                    s.gravity(x.q, tau)?;
                } else {
                    tau.fill(0.0);
                }
                add_transpose(x.tool, &(lambda.component_mul(a) + f), tau);
            }
            Self::ComputedTorque => {
                let jdqd = Vector6::from(s.jdot_qdot(x.q, x.qd, x.link)?);
                let u = x.tool.joint_acceleration(a, &jdqd, x.q)?;
                s.inverse_dynamics(x.q, x.qd, u.as_slice(), tau)?;
                add_transpose(x.tool, f, tau);
            }
        }
        Ok(())
    }
}

/// `τ += Jᵀ w` for a wrench `w` (force N, moment N·m).
pub fn add_transpose(tool: &Tool, w: &Vector6<f64>, tau: &mut [f64]) {
    for (t, column) in tau.iter_mut().zip(tool.jacobian.column_iter()) {
        *t += column.dot(w);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pose_error_is_position_then_rotation_vector() {
        let measured = Pose {
            position: Vector3::new(0.0, 0.0, 0.1),
            rotation: Matrix3::identity(),
        };
        let commanded = Pose {
            position: Vector3::zeros(),
            rotation: *Rotation3::from_axis_angle(&Vector3::z_axis(), 0.1).matrix(),
        };
        let e = measured.error_to(&commanded);
        let expected = Vector6::new(0.0, 0.0, -0.1, 0.0, 0.0, 0.1);
        assert!((e - expected).norm() < 1e-12, "{e}");
    }

    #[test]
    fn pose_reads_column_major() {
        let mut m = [0.0; 16];
        m[0] = 1.0;
        m[6] = 1.0; // R(2,1) = 1
        m[9] = -1.0; // R(1,2) = −1
        m[15] = 1.0;
        m[12..15].copy_from_slice(&[0.5, 0.0, 0.2]);
        let p = Pose::from_matrix(&m);
        assert_eq!(p.position, Vector3::new(0.5, 0.0, 0.2));
        assert_eq!(p.rotation * Vector3::y(), Vector3::z());
    }

    fn tool(columns: &[[f64; 6]]) -> Tool {
        let flat: Vec<f64> = columns.iter().flatten().copied().collect();
        Tool {
            pose: Pose {
                position: Vector3::zeros(),
                rotation: Matrix3::identity(),
            },
            jacobian: Matrix6xX::from_column_slice(&flat),
            twist: Vector6::zeros(),
        }
    }

    #[test]
    fn inverse_jacobian_solves_and_refuses_singular_ones() {
        let mut columns = [[0.0; 6]; 6];
        for (i, c) in columns.iter_mut().enumerate() {
            c[i] = (i + 1) as f64;
        }
        let q = [0.0; 6];
        let a = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        let jdqd = Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        let u = tool(&columns).joint_acceleration(&a, &jdqd, &q);
        assert_eq!(u, Ok(Vector6::new(0.0, 1.0, 1.0, 1.0, 1.0, 1.0)));
        columns[5] = columns[3]; // j4 ∥ j6, as at the DD Arm II's j5 = 0
        let err = tool(&columns).joint_acceleration(&a, &jdqd, &q);
        let msg = err.map_err(|e| e.to_string()).err().unwrap_or_default();
        assert!(msg.contains("singular at q = [0.0000"), "{msg}");
        let err = tool(&columns[..5]).joint_acceleration(&a, &jdqd, &q[..5]);
        assert!(err.is_err_and(|e| e.message().contains("5 joints")));
    }

    #[test]
    fn transpose_adds_jt_w() {
        let t = tool(&[
            [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
            [6.0, 5.0, 4.0, 3.0, 2.0, 1.0],
        ]);
        let mut tau = [1.0, 1.0];
        add_transpose(&t, &Vector6::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0), &mut tau);
        assert_eq!(tau, [8.0, 8.0]);
    }
}
