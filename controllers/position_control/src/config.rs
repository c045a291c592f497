//! The scene parameters of `position_control`, read and checked at create. Each mode reads
//! only its own parameters; the others are accepted (they are declared) and unused.

use forcelab_sdk::{ControllerError, ParamSpec, Params};
use nalgebra::{Vector3, Vector6};

use crate::cartesian::Resolution;
use crate::settings::{axes, mode, six, values, windows, VELOCITY_WINDOW};

/// A gain ≥ 0 taking a number or an array whose length the mode decides (x y z, or per joint).
const fn gain(
    name: &'static std::ffi::CStr,
    unit: &'static std::ffi::CStr,
    default: f64,
    doc: &'static std::ffi::CStr,
) -> ParamSpec {
    ParamSpec::number_or_array(name, unit, default, doc).at_least(0.0)
}

/// A joint gain ≥ 0, a number or one per joint.
const fn joint_gain(
    name: &'static std::ffi::CStr,
    unit: &'static std::ffi::CStr,
    default: f64,
    doc: &'static std::ffi::CStr,
) -> ParamSpec {
    ParamSpec::per_joint(name, unit, default, doc).at_least(0.0)
}

/// The parameters `position_control` accepts (ABI 1.2 declarations), by mode. Cartesian gains
/// take a number for x y z or three numbers.
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::text(
        c"mode",
        c"joint_pid",
        c"joint_pid, computed_torque, cartesian_pd or resolved_acceleration",
    ),
    joint_gain(
        c"kp_nm_rad",
        c"N*m/rad",
        200.0,
        c"joint_pid: K_theta per joint",
    ),
    joint_gain(
        c"kv_nm_s_rad",
        c"N*m*s/rad",
        20.0,
        c"joint_pid: K_omega per joint",
    ),
    joint_gain(
        c"ki_nm_rad_s",
        c"N*m/(rad*s)",
        0.0,
        c"joint_pid: K_i per joint",
    ),
    gain(
        c"kp_1_s2",
        c"1/s^2",
        400.0,
        c"computed_torque: K_theta per joint; resolved_acceleration: K_p x y z",
    ),
    gain(
        c"kv_1_s",
        c"1/s",
        40.0,
        c"computed_torque: K_omega per joint; resolved_acceleration: K_v x y z",
    ),
    gain(c"kp_n_m", c"N/m", 20000.0, c"cartesian_pd: K_p x y z"),
    gain(c"kv_n_s_m", c"N*s/m", 400.0, c"cartesian_pd: K_v x y z"),
    gain(
        c"kp_rot_nm_rad",
        c"N*m/rad",
        300.0,
        c"cartesian_pd: K_p, rotations",
    ),
    gain(
        c"kv_rot_nm_s_rad",
        c"N*m*s/rad",
        5.0,
        c"cartesian_pd: K_v, rotations",
    ),
    gain(
        c"kp_rot_1_s2",
        c"1/s^2",
        400.0,
        c"resolved_acceleration: K_p, rotations",
    ),
    gain(
        c"kv_rot_1_s",
        c"1/s",
        40.0,
        c"resolved_acceleration: K_v, rotations",
    ),
    ParamSpec::flag(
        c"gravity_compensation",
        true,
        c"joint_pid, cartesian_pd: add g(q) (always on in the computed-torque modes)",
    ),
    ParamSpec::flag(
        c"acceleration_feedforward",
        true,
        c"computed_torque, resolved_acceleration: feed the reference acceleration forward",
    ),
    ParamSpec::number_or_array(
        c"artificial_force_n",
        c"N",
        0.0,
        c"resolved_acceleration: artificial force f_a, x y z",
    ),
    ParamSpec::number_or_array(
        c"artificial_mass_kg",
        c"kg",
        1.0,
        c"resolved_acceleration: mass M_a of the artificial force, x y z",
    )
    .above(0.0),
    VELOCITY_WINDOW,
];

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
            kp: p.get_joints("kp_nm_rad", n)?,
            kv: p.get_joints("kv_nm_s_rad", n)?,
            ki: p.get_joints("ki_nm_rad_s", n)?,
        },
        Mode::ComputedTorque => JointGains {
            kp: values(p, "kp_1_s2", n)?,
            kv: values(p, "kv_1_s", n)?,
            ki: vec![0.0; n],
        },
        _ => JointGains::default(),
    })
}

fn cartesian_gains(p: &mut Params, mode: Mode) -> Result<CartesianGains, ControllerError> {
    Ok(match mode {
        Mode::CartesianPd => CartesianGains {
            kp: six(axes(p, "kp_n_m")?, axes(p, "kp_rot_nm_rad")?),
            kv: six(axes(p, "kv_n_s_m")?, axes(p, "kv_rot_nm_s_rad")?),
        },
        Mode::ResolvedAcceleration => CartesianGains {
            kp: six(axes(p, "kp_1_s2")?, axes(p, "kp_rot_1_s2")?),
            kv: six(axes(p, "kv_1_s")?, axes(p, "kv_rot_1_s")?),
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
    let force = axes(p, "artificial_force_n")?;
    let mass = axes(p, "artificial_mass_kg")?;
    Ok(six(-force.component_div(&mass), Vector3::zeros()))
}

impl Config {
    /// Reads every parameter (not calling [`Params::finish`]) for a robot of `n` joints.
    pub fn read(p: &mut Params, n: usize) -> Result<Self, ControllerError> {
        let mode = mode(p, &MODES)?;
        let dynamic = matches!(mode, Mode::ComputedTorque | Mode::ResolvedAcceleration);
        let gravity = dynamic || p.get_bool("gravity_compensation")?;
        let feedforward = dynamic && p.get_bool("acceleration_feedforward")?;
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
