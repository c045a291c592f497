//! The scene parameters of `impedance`, read and checked at create.

use forcelab_sdk::{ControllerError, ParamSpec, Params};
use nalgebra::Vector6;

use crate::cartesian::Resolution;
use crate::settings::{axes, mode, optional_axes, six, windows, VELOCITY_WINDOW};

/// The parameters `impedance` accepts (ABI 1.2 declarations). The triples take a number for all
/// three world axes or three numbers (x y z; rotations about x y z).
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::text(
        c"mode",
        c"dynamics",
        c"\"dynamics\" (eq. 20) or \"steady_state\" (eq. 22)",
    ),
    ParamSpec::number_or_array(c"m_kg", c"kg", 1.0, c"diagonal M, translation").above(0.0),
    ParamSpec::number_or_array(c"m_rot_kg_m2", c"kg*m^2", 0.1, c"diagonal M, rotation").above(0.0),
    ParamSpec::number_or_array(c"c_n_s_m", c"N*s/m", 40.0, c"diagonal C, translation")
        .at_least(0.0),
    ParamSpec::number_or_array(
        c"c_rot_nm_s_rad",
        c"N*m*s/rad",
        2.0,
        c"diagonal C, rotation",
    )
    .at_least(0.0),
    ParamSpec::number_or_array(c"k_n_m", c"N/m", 400.0, c"diagonal K, translation").at_least(0.0),
    ParamSpec::number_or_array(c"k_rot_nm_rad", c"N*m/rad", 40.0, c"diagonal K, rotation")
        .at_least(0.0),
    ParamSpec::number_or_array(
        c"lambda_kg",
        c"kg",
        f64::NAN,
        c"diagonal Lambda, translation (steady_state only; default M)",
    )
    .above(0.0),
    ParamSpec::number_or_array(
        c"lambda_rot_kg_m2",
        c"kg*m^2",
        f64::NAN,
        c"diagonal Lambda, rotation (steady_state only; default M)",
    )
    .above(0.0),
    ParamSpec::flag(
        c"use_force",
        true,
        c"f_m from the F/T sensor (needs [robot.sensor]); false: f_m = 0",
    ),
    VELOCITY_WINDOW,
];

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

/// Λ of the steady-state law from `lambda_kg` and `lambda_rot_kg_m2` (default `M`); in dynamics
/// mode, which has no Λ, setting either is an error.
fn lambda(p: &mut Params, mode: Mode, m: &Vector6<f64>) -> Result<Vector6<f64>, ControllerError> {
    let linear = optional_axes(p, "lambda_kg")?;
    let angular = optional_axes(p, "lambda_rot_kg_m2")?;
    if mode == Mode::Dynamics {
        if let Some(name) = [("lambda_kg", linear), ("lambda_rot_kg_m2", angular)]
            .iter()
            .find_map(|(name, v)| v.map(|_| *name))
        {
            return Err(ControllerError::new(format!(
                "parameter `{name}`: only for mode = \"steady_state\" (dynamics mode has no Lambda)"
            )));
        }
    }
    Ok(six(
        linear.unwrap_or_else(|| m.fixed_rows::<3>(0).into_owned()),
        angular.unwrap_or_else(|| m.fixed_rows::<3>(3).into_owned()),
    ))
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
        )?;
        let m = six(axes(p, "m_kg")?, axes(p, "m_rot_kg_m2")?);
        let c = six(axes(p, "c_n_s_m")?, axes(p, "c_rot_nm_s_rad")?);
        let k = six(axes(p, "k_n_m")?, axes(p, "k_rot_nm_rad")?);
        Ok(Self {
            mode,
            m,
            c,
            k,
            lambda: lambda(p, mode, &m)?,
            use_force: p.get_bool("use_force")?,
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
