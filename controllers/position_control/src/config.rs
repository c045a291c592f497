//! The scene parameters of `position_control`, read and checked at create. Each mode reads
//! only its own parameters, so a parameter of another mode is rejected as unknown.

use forcelab_sdk::{ControllerError, Params};
use nalgebra::{Vector3, Vector6};

use crate::cartesian::Resolution;
use crate::settings::{axes, gains, mode, positive_axes, six, vector3, windows};

/// The position control method (Volpe & Khosla §4).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// `"joint_pid"`: eq. 23 (+ g when `gravity_compensation`).
    JointPid,
    /// `"computed_torque"`: eq. 24 in eq. 13.
    ComputedTorque,
    /// `"cartesian_pd"`: eq. 25, first-order impedance.
    CartesianPd,
    /// `"resolved_acceleration"`: eq. 26 in eq. 15 and 13.
    ResolvedAcceleration,
}

/// The `mode` strings.
const MODES: [(&str, Mode); 4] = [
    ("joint_pid", Mode::JointPid),
    ("computed_torque", Mode::ComputedTorque),
    ("cartesian_pd", Mode::CartesianPd),
    ("resolved_acceleration", Mode::ResolvedAcceleration),
];

/// How a joint-space command `u` becomes torques.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointResolution {
    /// `τ = u (+ g)`: eq. 23.
    Direct {
        /// Whether `g(θ)` is added (eq. 9).
        gravity: bool,
    },
    /// `τ = D u + h + g`: eq. 13 with `u` of eq. 24.
    ComputedTorque,
}

/// Where the law works and how its command becomes torques.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Space {
    /// Joint space: `u = w_ff θ̈_c + K_ω Δθ̇ + K_θ Δθ + K_i ∫Δθ dt`.
    Joint(JointResolution),
    /// Cartesian space: `w = w_ff ẍ_c + ẍ_a + K_v Δẋ + K_p Δx`.
    Cartesian(Resolution),
}

/// Joint gains (per joint): N·m/rad, N·m·s/rad, N·m/(rad·s) for eq. 23, 1/s², 1/s for eq. 24.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointGains {
    /// `K_θ`.
    pub kp: Vec<f64>,
    /// `K_ω`.
    pub kv: Vec<f64>,
    /// `K_i` (eq. 23 only; zeros otherwise).
    pub ki: Vec<f64>,
}

/// Cartesian gains (x y z, then rotations): N/m and N·s/m (N·m/rad, N·m·s/rad) for eq. 25,
/// 1/s² and 1/s for eq. 26.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CartesianGains {
    /// `K_p`.
    pub kp: Vector6<f64>,
    /// `K_v`.
    pub kv: Vector6<f64>,
}

/// Everything `position_control` reads from `[controller.params]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// The method.
    pub mode: Mode,
    /// Joint gains (joint modes; empty otherwise).
    pub joint: JointGains,
    /// Cartesian gains (Cartesian modes; zeros otherwise).
    pub cartesian: CartesianGains,
    /// Whether eq. 13 adds `g` (joint_pid, cartesian_pd: `gravity_compensation`; always in the
    /// computed-torque modes).
    pub gravity: bool,
    /// `w_ff`: 1 when the reference acceleration is fed forward (`acceleration_feedforward`
    /// of computed_torque and resolved_acceleration), else 0.
    pub feedforward: f64,
    /// `ẍ_a = −M_a⁻¹ f_a`: the acceleration of the artificial force `artificial_force_n` on
    /// the mass `artificial_mass_kg` (resolved_acceleration; zero otherwise), m/s².
    pub artificial: Vector6<f64>,
    /// n of eq. 27 per joint, for the plugin's own velocity estimate.
    pub velocity_window: Vec<usize>,
}

fn joint_gains(p: &mut Params, mode: Mode, n: usize) -> Result<JointGains, ControllerError> {
    Ok(match mode {
        Mode::JointPid => JointGains {
            kp: gains(p, "kp_nm_rad", n, 200.0)?,
            kv: gains(p, "kv_nm_s_rad", n, 20.0)?,
            ki: gains(p, "ki_nm_rad_s", n, 0.0)?,
        },
        Mode::ComputedTorque => JointGains {
            kp: gains(p, "kp_1_s2", n, 400.0)?,
            kv: gains(p, "kv_1_s", n, 40.0)?,
            ki: vec![0.0; n],
        },
        _ => JointGains::default(),
    })
}

fn cartesian_gains(p: &mut Params, mode: Mode) -> Result<CartesianGains, ControllerError> {
    Ok(match mode {
        Mode::CartesianPd => CartesianGains {
            kp: six(
                axes(p, "kp_n_m", 20000.0)?,
                axes(p, "kp_rot_nm_rad", 300.0)?,
            ),
            kv: six(
                axes(p, "kv_n_s_m", 400.0)?,
                axes(p, "kv_rot_nm_s_rad", 5.0)?,
            ),
        },
        Mode::ResolvedAcceleration => CartesianGains {
            kp: six(axes(p, "kp_1_s2", 400.0)?, axes(p, "kp_rot_1_s2", 400.0)?),
            kv: six(axes(p, "kv_1_s", 40.0)?, axes(p, "kv_rot_1_s", 40.0)?),
        },
        _ => CartesianGains {
            kp: Vector6::zeros(),
            kv: Vector6::zeros(),
        },
    })
}

fn artificial(p: &mut Params, mode: Mode) -> Result<Vector6<f64>, ControllerError> {
    if mode != Mode::ResolvedAcceleration {
        return Ok(Vector6::zeros());
    }
    let force = vector3(p, "artificial_force_n", Vector3::zeros())?;
    let mass = positive_axes(p, "artificial_mass_kg", 1.0)?;
    Ok(six(-force.component_div(&mass), Vector3::zeros()))
}

impl Config {
    /// Reads every parameter (not calling [`Params::finish`]) for a robot of `n` joints.
    pub fn read(p: &mut Params, n: usize) -> Result<Self, ControllerError> {
        let mode = mode(p, &MODES, "joint_pid")?;
        let dynamic = matches!(mode, Mode::ComputedTorque | Mode::ResolvedAcceleration);
        let gravity = dynamic || p.bool_or("gravity_compensation", true)?;
        let feedforward = dynamic && p.bool_or("acceleration_feedforward", true)?;
        Ok(Self {
            mode,
            joint: joint_gains(p, mode, n)?,
            cartesian: cartesian_gains(p, mode)?,
            gravity,
            feedforward: f64::from(u8::from(feedforward)),
            artificial: artificial(p, mode)?,
            velocity_window: windows(p, n)?,
        })
    }

    /// The space of the law and its resolution into torques.
    pub fn space(&self) -> Space {
        match self.mode {
            Mode::JointPid => Space::Joint(JointResolution::Direct {
                gravity: self.gravity,
            }),
            Mode::ComputedTorque => Space::Joint(JointResolution::ComputedTorque),
            Mode::CartesianPd => Space::Cartesian(Resolution::Transpose {
                lambda: Vector6::repeat(1.0),
                gravity: self.gravity,
            }),
            Mode::ResolvedAcceleration => Space::Cartesian(Resolution::ComputedTorque),
        }
    }

    /// The routines of the processor model's cost table (Fig. 3) this configuration runs.
    pub fn routines(&self) -> Vec<String> {
        let integral = self.joint.ki.iter().any(|k| *k > 0.0);
        let names: &[&str] = match (self.mode, self.gravity) {
            (Mode::JointPid, true) if integral => &["pid", "gravcomp"],
            (Mode::JointPid, false) if integral => &["pid"],
            (Mode::JointPid, true) => &["pdg"],
            (Mode::JointPid, false) => &["pd"],
            (Mode::ComputedTorque, _) => &["pd", "invdynamics"],
            (Mode::CartesianPd, true) => &["xg"],
            (Mode::CartesianPd, false) => &["x"],
            (Mode::ResolvedAcceleration, _) => &["xfct"],
        };
        names.iter().map(|s| (*s).to_owned()).collect()
    }
}
