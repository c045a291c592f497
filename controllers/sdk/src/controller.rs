//! The [`Controller`] trait and the types of one control tick.

use std::fmt;

use crate::abi::{FlStatus, FL_ERROR, FL_FATAL};
use crate::params::Params;
use crate::robot::RobotInfo;
use crate::Model;

/// A controller plugin: one instance per run, driven create → step* (→ reset → step*)*.
///
/// Implement it, then export the type with [`export_controller!`](crate::export_controller).
pub trait Controller: Sized {
    /// Builds the controller for one run from the scene's parameters.
    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError>;

    /// The parameters this controller accepts (ABI 1.2), in one static table: the host checks
    /// the scene against it before create, `forcelab plugin info` prints it, and
    /// [`Params::get_number`](crate::Params::get_number) and its siblings read from it.
    /// `None` (the default) leaves the parameters undeclared, as in ABI 1.1.
    const PARAMS: Option<&'static [crate::ParamSpec]> = None;

    /// Log channels this instance declares (called once, right after create).
    fn channels(&self) -> Vec<Channel> {
        Vec::new()
    }

    /// Routines of the processor model's cost table (e.g. `"xg"`, `"sgtoft"`; see
    /// `engine/devices`) this controller runs every tick (called once, right after create).
    fn routines(&self) -> Vec<String> {
        Vec::new()
    }

    /// The eq. 27 differencing windows (samples, one per joint) of the joint velocities behind
    /// the [`ChannelRole::AxisVelocity`] channel (called once, right after create); empty when
    /// the controller does not difference positions itself.
    fn velocity_windows(&self) -> Vec<f64> {
        Vec::new()
    }

    /// One control tick.
    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError>;

    /// Back to the just-created state.
    fn reset(&mut self) -> Result<(), ControllerError>;

    /// Changes declared parameter `name` to `value` between two ticks (ABI 1.3); the host has
    /// checked `value` against the declaration. An error leaves the controller as it was and
    /// the run goes on. The default refuses every parameter.
    fn set_param(&mut self, name: &str, value: &crate::ParamValue) -> Result<(), ControllerError> {
        let _ = value;
        Err(ControllerError::new(format!(
            "parameter `{name}` cannot be changed during a run"
        )))
    }
}

/// Outcome of a successful [`Controller::step`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum StepStatus {
    /// The commands are valid.
    Ok,
    /// The commands are valid; the message is worth logging (`FL_WARNING`).
    Warning(String),
    /// The commands of this tick are not usable: the host holds the previous ones (`FL_DISCARD`).
    Discard(String),
}

/// An error that stops the run: `FL_ERROR` ([`ControllerError::new`]) or `FL_FATAL`
/// ([`ControllerError::fatal`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ControllerError {
    message: String,
    fatal: bool,
}

impl ControllerError {
    /// An error (`FL_ERROR`): the run stops, the instance may still be destroyed.
    pub fn new(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            fatal: false,
        }
    }

    /// A fatal error (`FL_FATAL`): the run stops and the instance is not called again.
    pub fn fatal(message: impl Into<String>) -> Self {
        Self {
            message: message.into(),
            fatal: true,
        }
    }

    /// The message, without any prefix.
    pub fn message(&self) -> &str {
        &self.message
    }

    /// Whether this is a fatal error.
    pub fn is_fatal(&self) -> bool {
        self.fatal
    }

    /// The ABI status code of this error: `FL_ERROR` or `FL_FATAL`.
    pub fn status(&self) -> FlStatus {
        if self.fatal {
            FL_FATAL
        } else {
            FL_ERROR
        }
    }
}

impl fmt::Display for ControllerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ControllerError {}

/// A log channel: one CSV column, written every tick through [`StepOutput::channels`]. The
/// one channel type of forcelab: the host reads a plugin's declarations into it, and the
/// engine's own `log.csv` columns are channels too (role [`ChannelRole::None`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Channel {
    /// Column name, `[A-Za-z0-9_]+` (checked by the glue at create).
    pub name: String,
    /// SI unit, e.g. `"N"`, `"rad"`, `"m/s"`, or `""` for a plain number.
    pub unit: String,
    /// What the channel means to the host's metrics (ABI 1.2).
    pub role: ChannelRole,
}

/// What a log channel means to the host's metrics (ABI 1.2 `FL_ROLE_*`): the metrics find
/// their inputs by role, never by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChannelRole {
    /// Just logged.
    #[default]
    None,
    /// Regime flag: 1 in contact / force control, 0 free / position.
    Regime,
    /// Measured force along the force axis, N.
    AxisForce,
    /// The force the law acts on after filtering, N.
    FilteredForce,
    /// Measured velocity along the force axis, m/s (its joint windows:
    /// [`Controller::velocity_windows`]).
    AxisVelocity,
}

impl ChannelRole {
    /// The role of an ABI code, `None` for an unknown one.
    pub fn from_code(code: u32) -> Option<Self> {
        use crate::abi::*;
        match code {
            FL_ROLE_NONE => Some(Self::None),
            FL_ROLE_REGIME => Some(Self::Regime),
            FL_ROLE_AXIS_FORCE => Some(Self::AxisForce),
            FL_ROLE_FILTERED_FORCE => Some(Self::FilteredForce),
            FL_ROLE_AXIS_VELOCITY => Some(Self::AxisVelocity),
            _ => None,
        }
    }

    /// The ABI code (`FL_ROLE_*`).
    pub fn code(self) -> u32 {
        use crate::abi::*;
        match self {
            Self::None => FL_ROLE_NONE,
            Self::Regime => FL_ROLE_REGIME,
            Self::AxisForce => FL_ROLE_AXIS_FORCE,
            Self::FilteredForce => FL_ROLE_FILTERED_FORCE,
            Self::AxisVelocity => FL_ROLE_AXIS_VELOCITY,
        }
    }
}

impl Channel {
    /// A channel with this name and unit.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            unit: unit.into(),
            role: ChannelRole::None,
        }
    }

    /// The same channel with a role.
    pub fn with_role(mut self, role: ChannelRole) -> Self {
        self.role = role;
        self
    }

    /// `text` with every character outside `[A-Za-z0-9_]` replaced by `_`, so that a joint or
    /// link name can be part of a channel name.
    pub fn sanitize(text: &str) -> String {
        text.chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect()
    }

    /// Whether `name` is a valid channel name (`[A-Za-z0-9_]+`).
    pub fn is_valid_name(name: &str) -> bool {
        !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    }
}

/// What [`Controller::create`] may know about the run.
#[derive(Debug)]
pub struct CreateContext<'a> {
    control_period_s: f64,
    seed: u64,
    robot: &'a RobotInfo,
    params: &'a mut Params,
    reference_names: &'a [String],
    model: Option<Model>,
}

impl<'a> CreateContext<'a> {
    /// A context from its parts. The glue builds it from the host's arguments; build one
    /// yourself to unit-test a controller without a host (`model` is then `None`).
    pub fn new(
        control_period_s: f64,
        seed: u64,
        robot: &'a RobotInfo,
        params: &'a mut Params,
        reference_names: &'a [String],
    ) -> Self {
        Self {
            control_period_s,
            seed,
            robot,
            params,
            reference_names,
            model: None,
        }
    }

    /// The same context with these model services.
    pub(crate) fn with_model(mut self, model: Option<Model>) -> Self {
        self.model = model;
        self
    }

    /// Time between two step calls, s.
    pub fn control_period_s(&self) -> f64 {
        self.control_period_s
    }

    /// The scene's seed, for controllers that draw random numbers.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The robot: joints in command order, limits, links.
    pub fn robot(&self) -> &RobotInfo {
        self.robot
    }

    /// The scene's `[controller.params]`; call [`Params::finish`] once all are read.
    pub fn params(&mut self) -> &mut Params {
        self.params
    }

    /// Names of the scene's reference channels, in the order of [`StepInput::references`].
    pub fn reference_names(&self) -> &[String] {
        self.reference_names
    }

    /// Index of the reference channel `name` in [`StepInput::references`], if the scene has it.
    pub fn reference_index(&self, name: &str) -> Option<usize> {
        self.reference_names.iter().position(|n| n == name)
    }

    /// The model services on the controller's nominal model, if the host offers them.
    pub fn model(&self) -> Option<Model> {
        self.model
    }
}

/// Inputs of one control tick: what the sensors give, never ground truth.
#[derive(Debug, Clone, Copy)]
pub struct StepInput<'a> {
    tick: u64,
    time_s: f64,
    q: &'a [f64],
    wrench: Option<&'a [f64; 6]>,
    references: &'a [f64],
    qd_est: Option<&'a [f64]>,
    wrench_age_s: f64,
    gauges: Option<&'a [f64; 8]>,
}

impl<'a> StepInput<'a> {
    /// Inputs from their parts (the glue builds them; useful in unit tests).
    pub fn new(
        tick: u64,
        time_s: f64,
        q: &'a [f64],
        wrench: Option<&'a [f64; 6]>,
        references: &'a [f64],
    ) -> Self {
        Self {
            tick,
            time_s,
            q,
            wrench,
            references,
            qd_est: None,
            wrench_age_s: 0.0,
            gauges: None,
        }
    }

    /// The same inputs with the host's sensing services of ABI 1.1 (velocity estimate, F/T
    /// sample age, raw gauges).
    pub fn with_sensing(
        mut self,
        qd_est: Option<&'a [f64]>,
        wrench_age_s: f64,
        gauges: Option<&'a [f64; 8]>,
    ) -> Self {
        self.qd_est = qd_est;
        self.wrench_age_s = wrench_age_s;
        self.gauges = gauges;
        self
    }

    /// The host's velocity estimate by n-cycle differencing (Volpe & Khosla eq. 27), rad/s or
    /// m/s, when the scene enables `[sensors.velocity]`.
    pub fn qd_est(&self) -> Option<&'a [f64]> {
        self.qd_est
    }

    /// Age of the F/T sample behind [`wrench`](Self::wrench), s (0 for an ideal sensor).
    pub fn wrench_age_s(&self) -> f64 {
        self.wrench_age_s
    }

    /// The raw strain-gauge values (ADC counts) of the same sample, when the scene models the
    /// strain-gauge sensor.
    pub fn gauges(&self) -> Option<&'a [f64; 8]> {
        self.gauges
    }

    /// Tick counter: 0, 1, 2, ...
    pub fn tick(&self) -> u64 {
        self.tick
    }

    /// `tick · control_period_s`, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Measured joint positions, rad or m, in command order.
    pub fn q(&self) -> &'a [f64] {
        self.q
    }

    /// Measured wrench in the sensor frame (fx fy fz in N, tx ty tz in N·m), `None` without an
    /// F/T sensor.
    pub fn wrench(&self) -> Option<&'a [f64; 6]> {
        self.wrench
    }

    /// Values of the reference channels at [`time_s`](Self::time_s).
    pub fn references(&self) -> &'a [f64] {
        self.references
    }
}

/// Outputs of one control tick (host-owned buffers).
#[derive(Debug)]
pub struct StepOutput<'a> {
    commands: &'a mut [f64],
    channels: &'a mut [f64],
}

impl<'a> StepOutput<'a> {
    /// Outputs over these buffers (the glue builds them; useful in unit tests).
    pub fn new(commands: &'a mut [f64], channels: &'a mut [f64]) -> Self {
        Self { commands, channels }
    }

    /// Commands, one per joint, pre-filled with the previous command; their meaning is
    /// [`RobotInfo::command_kind`].
    pub fn commands(&mut self) -> &mut [f64] {
        self.commands
    }

    /// Values of the declared log channels, in the order of [`Controller::channels`].
    pub fn channels(&mut self) -> &mut [f64] {
        self.channels
    }
}
