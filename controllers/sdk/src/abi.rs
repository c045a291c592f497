//! The C ABI, version 1.3: `#[repr(C)]` mirrors of `controllers/include/forcelab_controller.h`.
//!
//! These types are the single Rust source of truth for the boundary; the host and the SDK both
//! use them. A test in the C example plugin checks sizes and field offsets against the header.

use std::ffi::{c_char, c_void};

/// ABI major version: a host and a plugin must agree on it exactly.
pub const ABI_MAJOR: u16 = 1;
/// ABI minor version: a host accepts plugins built against this minor or an older one.
pub const ABI_MINOR: u16 = 3;
/// Name of the one symbol a plugin exports.
pub const DESCRIPTOR_SYMBOL: &str = "forcelab_controller_descriptor";

/// Status code of an ABI call (FMI style).
pub type FlStatus = i32;
/// The call succeeded.
pub const FL_OK: FlStatus = 0;
/// The call succeeded; its message is worth logging.
pub const FL_WARNING: FlStatus = 1;
/// The result of this tick is not usable: the host holds the previous command.
pub const FL_DISCARD: FlStatus = 2;
/// The run stops; the instance may still be destroyed.
pub const FL_ERROR: FlStatus = 3;
/// The run stops; the instance is not called again.
pub const FL_FATAL: FlStatus = 4;

/// Parameter kind: a number (integers included), in `number`.
pub const FL_PARAM_NUMBER: u32 = 0;
/// Parameter kind: a boolean, as 0.0 or 1.0 in `number`.
pub const FL_PARAM_BOOL: u32 = 1;
/// Parameter kind: a string, in `text`.
pub const FL_PARAM_STRING: u32 = 2;
/// Parameter kind: an array of numbers, in `array` / `array_len`.
pub const FL_PARAM_NUMBER_ARRAY: u32 = 3;
/// ABI 1.2, declarations only: a number or one per joint (arrives as a number or an array).
pub const FL_PARAM_PER_JOINT: u32 = 4;
/// ABI 1.2, declarations only: a number or an array of any length the plugin checks (arrives as
/// a number or an array).
pub const FL_PARAM_NUMBER_OR_ARRAY: u32 = 5;

/// ABI 1.2 declaration flag: the scene must set the parameter.
pub const FL_PARAM_REQUIRED: u32 = 1;
/// ABI 1.2 declaration flag: the value must be > `min` (else ≥).
pub const FL_PARAM_MIN_EXCLUSIVE: u32 = 2;
/// ABI 1.2 declaration flag: the value must be < `max` (else ≤).
pub const FL_PARAM_MAX_EXCLUSIVE: u32 = 4;

/// ABI 1.2 channel role: just logged.
pub const FL_ROLE_NONE: u32 = 0;
/// ABI 1.2 channel role: regime flag, 1 in contact / force control, 0 free / position.
pub const FL_ROLE_REGIME: u32 = 1;
/// ABI 1.2 channel role: measured force along the force axis, N.
pub const FL_ROLE_AXIS_FORCE: u32 = 2;
/// ABI 1.2 channel role: the force the law acts on after filtering, N.
pub const FL_ROLE_FILTERED_FORCE: u32 = 3;
/// ABI 1.2 channel role: measured velocity along the force axis, m/s.
pub const FL_ROLE_AXIS_VELOCITY: u32 = 4;
/// Number of channel roles this ABI knows (`0..FL_ROLE_COUNT`).
pub const FL_ROLE_COUNT: u32 = 5;

/// Commands are joint torques, N·m (revolute) or N (prismatic).
pub const FL_COMMAND_JOINT_TORQUE: u32 = 0;
/// Commands are joint rates for a rate servo, rad/s or m/s.
pub const FL_COMMAND_JOINT_RATE: u32 = 1;

/// One typed parameter from the scene's `[controller.params]` table.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FlParam {
    /// Key, NUL-terminated.
    pub name: *const c_char,
    /// One of the `FL_PARAM_*` kinds.
    pub kind: u32,
    /// Value of a number or boolean parameter.
    pub number: f64,
    /// Value of a string parameter, else null.
    pub text: *const c_char,
    /// Values of an array parameter, else null.
    pub array: *const f64,
    /// Length of `array`.
    pub array_len: usize,
}

/// The robot as the controller may know it: actuated joints in command order.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FlRobot {
    /// `size_of::<FlRobot>()` as the host was built.
    pub struct_size: u32,
    /// One of the `FL_COMMAND_*` kinds.
    pub command_kind: u32,
    /// Number of actuated joints.
    pub n_joints: usize,
    /// `n_joints` joint names.
    pub joint_names: *const *const c_char,
    /// Lower joint limits, rad or m (−∞ where unlimited).
    pub q_min: *const f64,
    /// Upper joint limits, rad or m (+∞ where unlimited).
    pub q_max: *const f64,
    /// Effort limits, N·m or N.
    pub effort_max: *const f64,
    /// Velocity limits, rad/s or m/s.
    pub velocity_max: *const f64,
    /// Number of links of the nominal model.
    pub n_links: usize,
    /// `n_links` link names.
    pub link_names: *const *const c_char,
    /// Index of the tool frame, −1 if none.
    pub tool_link: i32,
    /// Index of the F/T sensor frame, −1 if none.
    pub sensor_link: i32,
    /// Path of the URDF the nominal model was loaded from.
    pub urdf_path: *const c_char,
}

/// Model services on the controller's nominal model (see the header for the conventions).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FlModel {
    /// `size_of::<FlModel>()` as the host was built.
    pub struct_size: u32,
    /// Host context passed back to every service.
    pub ctx: *mut c_void,
    /// World pose of a link frame as a column-major 4×4 homogeneous matrix.
    pub link_pose: unsafe extern "C" fn(*mut c_void, *const f64, usize, *mut f64) -> FlStatus,
    /// Geometric Jacobian (6×n, column-major, rows vx vy vz wx wy wz) of a link frame origin.
    pub jacobian: unsafe extern "C" fn(*mut c_void, *const f64, usize, *mut f64) -> FlStatus,
    /// J̇·q̇ of a link frame origin (6 values).
    pub jdot_qdot:
        unsafe extern "C" fn(*mut c_void, *const f64, *const f64, usize, *mut f64) -> FlStatus,
    /// Joint-space mass matrix (n×n, column-major).
    pub mass_matrix: unsafe extern "C" fn(*mut c_void, *const f64, *mut f64) -> FlStatus,
    /// Gravity torques g(q).
    pub gravity: unsafe extern "C" fn(*mut c_void, *const f64, *mut f64) -> FlStatus,
    /// Coriolis and centrifugal torques h(q, q̇).
    pub coriolis: unsafe extern "C" fn(*mut c_void, *const f64, *const f64, *mut f64) -> FlStatus,
    /// Inverse dynamics (RNEA) τ = M(q)q̈ + h(q, q̇) + g(q).
    pub inverse_dynamics:
        unsafe extern "C" fn(*mut c_void, *const f64, *const f64, *const f64, *mut f64) -> FlStatus,
}

impl FlModel {
    /// A table whose every service fails with `FL_ERROR`, `struct_size` set and a null
    /// context: the base of a fake host in tests, which overrides the services it needs
    /// (`FlModel { gravity: my_gravity, ..FlModel::UNAVAILABLE }`).
    pub const UNAVAILABLE: FlModel = FlModel {
        struct_size: size_of::<FlModel>() as u32,
        ctx: std::ptr::null_mut(),
        link_pose: unavailable::link,
        jacobian: unavailable::link,
        jdot_qdot: unavailable::link_with_rate,
        mass_matrix: unavailable::at_q,
        gravity: unavailable::at_q,
        coriolis: unavailable::with_rate,
        inverse_dynamics: unavailable::with_acceleration,
    };
}

/// The failing services of [`FlModel::UNAVAILABLE`], one per signature.
mod unavailable {
    use super::{FlStatus, FL_ERROR};
    use std::ffi::c_void;

    pub(super) unsafe extern "C" fn link(
        _: *mut c_void,
        _: *const f64,
        _: usize,
        _: *mut f64,
    ) -> FlStatus {
        FL_ERROR
    }
    pub(super) unsafe extern "C" fn link_with_rate(
        _: *mut c_void,
        _: *const f64,
        _: *const f64,
        _: usize,
        _: *mut f64,
    ) -> FlStatus {
        FL_ERROR
    }
    pub(super) unsafe extern "C" fn at_q(_: *mut c_void, _: *const f64, _: *mut f64) -> FlStatus {
        FL_ERROR
    }
    pub(super) unsafe extern "C" fn with_rate(
        _: *mut c_void,
        _: *const f64,
        _: *const f64,
        _: *mut f64,
    ) -> FlStatus {
        FL_ERROR
    }
    pub(super) unsafe extern "C" fn with_acceleration(
        _: *mut c_void,
        _: *const f64,
        _: *const f64,
        _: *const f64,
        _: *mut f64,
    ) -> FlStatus {
        FL_ERROR
    }
}

/// Arguments of `create`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FlCreateArgs {
    /// `size_of::<FlCreateArgs>()` as the host was built.
    pub struct_size: u32,
    /// The host's ABI major version.
    pub abi_major: u16,
    /// The host's ABI minor version.
    pub abi_minor: u16,
    /// Time between two step calls, s.
    pub control_period_s: f64,
    /// The scene's seed.
    pub seed: u64,
    /// The robot description.
    pub robot: *const FlRobot,
    /// The scene's controller parameters.
    pub params: *const FlParam,
    /// Number of parameters.
    pub n_params: usize,
    /// Names of the scene's reference channels.
    pub reference_names: *const *const c_char,
    /// Number of reference channels.
    pub n_references: usize,
    /// Model services, valid until destroy.
    pub model: *const FlModel,
}

/// A log channel declared by the plugin: one CSV column.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FlChannel {
    /// Channel name, `[A-Za-z0-9_]+`.
    pub name: *const c_char,
    /// Unit, e.g. `"N"`, `"m/s"`, `""`.
    pub unit: *const c_char,
}

/// ABI 1.2: one declared parameter of the plugin's static table.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FlParamDecl {
    /// Name, `[A-Za-z0-9_]+`.
    pub name: *const c_char,
    /// One of `FL_PARAM_NUMBER`, `_BOOL`, `_STRING`, `_NUMBER_ARRAY`, `_PER_JOINT`,
    /// `_NUMBER_OR_ARRAY`.
    pub kind: u32,
    /// `FL_PARAM_REQUIRED` | `FL_PARAM_MIN_EXCLUSIVE` | `FL_PARAM_MAX_EXCLUSIVE`.
    pub flags: u32,
    /// Unit of a number or array, e.g. `"N/m"`.
    pub unit: *const c_char,
    /// One-line description.
    pub doc: *const c_char,
    /// Lower bound of a number (each element of an array), −∞ for none.
    pub min: f64,
    /// Upper bound, +∞ for none.
    pub max: f64,
    /// Default of a number, per-joint value or boolean (NaN: none).
    pub default_number: f64,
    /// Default of a string, else null.
    pub default_text: *const c_char,
    /// Default of an array, else null.
    pub default_array: *const f64,
    /// Length of `default_array`.
    pub default_array_len: usize,
}

/// What `create` tells the host about the new instance.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FlInstanceInfo {
    /// `size_of::<FlInstanceInfo>()` as the host was built.
    pub struct_size: u32,
    /// Declared channels, owned by the instance.
    pub channels: *const FlChannel,
    /// Number of declared channels.
    pub n_channels: usize,
    /// ABI 1.1: names of the cost-table routines run per tick, owned by the instance.
    pub routines: *const *const c_char,
    /// ABI 1.1: number of routines.
    pub n_routines: usize,
    /// ABI 1.2: `n_channels` roles (`FL_ROLE_*`) parallel to `channels`, or null.
    pub channel_roles: *const u32,
    /// ABI 1.2: the eq. 27 windows (n_joints values, samples) of the joint velocities behind
    /// the axis-velocity channel, or null.
    pub velocity_windows: *const f64,
}

impl FlInstanceInfo {
    /// What a host hands `create`: `struct_size` set, nothing declared yet.
    pub const EMPTY: FlInstanceInfo = FlInstanceInfo {
        struct_size: size_of::<FlInstanceInfo>() as u32,
        channels: std::ptr::null(),
        n_channels: 0,
        routines: std::ptr::null(),
        n_routines: 0,
        channel_roles: std::ptr::null(),
        velocity_windows: std::ptr::null(),
    };
}

/// Inputs of one control tick.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FlInputs {
    /// `size_of::<FlInputs>()` as the host was built.
    pub struct_size: u32,
    /// 0 when the robot has no F/T sensor.
    pub wrench_valid: u32,
    /// Tick counter from 0.
    pub tick: u64,
    /// `tick · control_period_s`, s.
    pub time_s: f64,
    /// Measured joint positions.
    pub q: *const f64,
    /// Number of joints.
    pub n_joints: usize,
    /// Measured wrench in the sensor frame (fx fy fz N, tx ty tz N·m), robot side on tool side.
    pub wrench: [f64; 6],
    /// Reference channel values.
    pub references: *const f64,
    /// Number of reference channels.
    pub n_references: usize,
    /// ABI 1.1: the host's eq. 27 velocity estimate (n_joints values), or null.
    pub qd_est: *const f64,
    /// ABI 1.1: age of the F/T sample behind `wrench`, s.
    pub wrench_age_s: f64,
    /// ABI 1.1: 1 when `gauges` is valid.
    pub gauges_valid: u32,
    /// ABI 1.1: 0.
    pub reserved: u32,
    /// ABI 1.1: raw strain-gauge values of that sample, ADC counts.
    pub gauges: [f64; 8],
}

/// Outputs of one control tick (host-owned buffers).
#[repr(C)]
#[derive(Debug)]
pub struct FlOutputs {
    /// Commands, pre-filled with the previous command.
    pub commands: *mut f64,
    /// Number of commands (= joints).
    pub n_commands: usize,
    /// Declared log channel values.
    pub channels: *mut f64,
    /// Number of channels.
    pub n_channels: usize,
}

/// `create` entry point.
pub type FlCreateFn = unsafe extern "C" fn(
    *const FlCreateArgs,
    *mut *mut c_void,
    *mut FlInstanceInfo,
    *mut c_char,
    usize,
) -> FlStatus;
/// `step` entry point.
pub type FlStepFn = unsafe extern "C" fn(*mut c_void, *const FlInputs, *mut FlOutputs) -> FlStatus;
/// `reset` entry point.
pub type FlResetFn = unsafe extern "C" fn(*mut c_void) -> FlStatus;
/// `destroy` entry point.
pub type FlDestroyFn = unsafe extern "C" fn(*mut c_void);
/// `message` entry point.
pub type FlMessageFn = unsafe extern "C" fn(*mut c_void) -> *const c_char;
/// `set_param` entry point (ABI 1.3): one declared parameter changed between two ticks.
pub type FlSetParamFn = unsafe extern "C" fn(*mut c_void, *const FlParam) -> FlStatus;

/// The plugin's entry table.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct FlDescriptor {
    /// `size_of::<FlDescriptor>()` as the plugin was built.
    pub struct_size: u32,
    /// ABI major version the plugin was built against.
    pub abi_major: u16,
    /// ABI minor version the plugin was built against.
    pub abi_minor: u16,
    /// Plugin name.
    pub name: *const c_char,
    /// Plugin version.
    pub version: *const c_char,
    /// Creates an instance.
    pub create: FlCreateFn,
    /// Runs one control tick.
    pub step: FlStepFn,
    /// Returns the instance to its just-created state.
    pub reset: FlResetFn,
    /// Frees the instance.
    pub destroy: FlDestroyFn,
    /// The last message of the instance.
    pub message: FlMessageFn,
    /// ABI 1.2: the declared parameters (static), or null when undeclared.
    pub params: *const FlParamDecl,
    /// ABI 1.2: number of declared parameters.
    pub n_params: usize,
    /// ABI 1.3: changes one declared parameter between two ticks (already checked by the host
    /// against its declaration), or null when no parameter can change during a run.
    pub set_param: Option<FlSetParamFn>,
}

/// Signature of the exported `forcelab_controller_descriptor` symbol.
pub type FlDescriptorFn = unsafe extern "C" fn() -> *const FlDescriptor;
