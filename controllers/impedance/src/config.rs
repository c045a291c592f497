//! The scene parameters of `impedance`, read and checked at create.

use forcelab_sdk::{ControllerError, Params};
use nalgebra::Vector6;

use crate::cartesian::Resolution;
use crate::settings::{axes, mode, positive_axes, positive_axes_or, six, windows};

/// Which form of second-order impedance control (Volpe & Khosla §3.2–3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// `mode = "dynamics"`: eq. 20, computed torque through the inverse Jacobian.
    Dynamics,
    /// `mode = "steady_state"`: eq. 22, the Jacobian transpose with the diagonal gains
    /// `Λ M⁻¹`, `Λ M⁻¹ C`, `Λ M⁻¹ K`.
    SteadyState,
}

impl Mode {
    /// The routine of the processor model's cost table (Fig. 3).
    pub fn routine(self) -> &'static str {
        match self {
            Self::Dynamics => "impct",
            Self::SteadyState => "imp",
        }
    }
}

/// Everything `impedance` reads from `[controller.params]`. The 6-vectors are diagonals, the
/// translational axes x y z (world) then the rotational ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// The form of the law.
    pub mode: Mode,
    /// `M`: `m_kg` (kg) and `m_rot_kg_m2` (kg·m²).
    pub m: Vector6<f64>,
    /// `C`: `c_n_s_m` (N·s/m) and `c_rot_nm_s_rad` (N·m·s/rad).
    pub c: Vector6<f64>,
    /// `K`: `k_n_m` (N/m) and `k_rot_nm_rad` (N·m/rad).
    pub k: Vector6<f64>,
    /// `Λ` of the steady-state law: `lambda_kg` (kg) and `lambda_rot_kg_m2` (kg·m²), default
    /// `M` (then `Λ M⁻¹ = I`); unused (and not accepted) in dynamics mode.
    pub lambda: Vector6<f64>,
    /// `use_force`: whether the measured force enters the law (else `f_m = 0`).
    pub use_force: bool,
    /// n of eq. 27 per joint, for the plugin's own velocity estimate.
    pub velocity_window: Vec<usize>,
}

impl Config {
    /// Reads every parameter (not calling [`Params::finish`]) for a robot of `n` joints.
    pub fn read(p: &mut Params, n: usize) -> Result<Self, ControllerError> {
        let mode = mode(
            p,
            &[
                ("dynamics", Mode::Dynamics),
                ("steady_state", Mode::SteadyState),
            ],
            "dynamics",
        )?;
        let m = six(
            positive_axes(p, "m_kg", 1.0)?,
            positive_axes(p, "m_rot_kg_m2", 0.1)?,
        );
        let c = six(axes(p, "c_n_s_m", 40.0)?, axes(p, "c_rot_nm_s_rad", 2.0)?);
        let k = six(axes(p, "k_n_m", 400.0)?, axes(p, "k_rot_nm_rad", 40.0)?);
        let lambda = match mode {
            Mode::Dynamics => m,
            Mode::SteadyState => six(
                positive_axes_or(p, "lambda_kg", m.fixed_rows::<3>(0).into_owned())?,
                positive_axes_or(p, "lambda_rot_kg_m2", m.fixed_rows::<3>(3).into_owned())?,
            ),
        };
        Ok(Self {
            mode,
            m,
            c,
            k,
            lambda,
            use_force: p.bool_or("use_force", true)?,
            velocity_window: windows(p, n)?,
        })
    }

    /// How the impedance acceleration becomes torques: computed torque (eq. 20) or the
    /// Jacobian transpose scaled by `Λ` (eq. 22), both with gravity.
    pub fn resolution(&self) -> Resolution {
        match self.mode {
            Mode::Dynamics => Resolution::ComputedTorque,
            Mode::SteadyState => Resolution::Transpose {
                lambda: self.lambda,
                gravity: true,
            },
        }
    }
}
