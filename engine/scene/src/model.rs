//! The typed, validated scene.

use std::collections::BTreeMap;
use std::path::PathBuf;

use forcelab_plant::{SensorJointConfig, SpringHardening};
use forcelab_sdk::{CommandKind, ParamValue};

use crate::profile::Profile;

/// A validated scene: everything a run needs, with paths resolved against the scene directory.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The scene file as given.
    pub path: PathBuf,
    /// The scene file's directory (`.` for a bare file name).
    pub dir: PathBuf,
    /// The file's text exactly as read (the runtime hashes it).
    pub text: String,
    /// Scene name.
    pub name: String,
    /// Free-text description (default empty).
    pub description: String,
    /// Simulated time in seconds, in (0, 3600].
    pub duration_s: f64,
    /// Seed for everything random in the run (default 0).
    pub seed: u64,
    /// Control and physics rates.
    pub timing: Timing,
    /// The robot.
    pub robot: RobotSpec,
    /// The contact environment, if any.
    pub environment: Option<EnvironmentSpec>,
    /// `[[objects]]`: the world's bodies beside the robot, in scene order.
    pub objects: Vec<crate::ObjectSpec>,
    /// The controller plugin and its parameters.
    pub controller: ControllerSpec,
    /// Named reference channels, sorted by name.
    pub references: Vec<Reference>,
    /// Timed events, sorted by time (stable: equal times keep file order).
    pub events: Vec<Event>,
    /// Where results go.
    pub output: OutputSpec,
    /// Limits that abort a run.
    pub safety: Safety,
    /// Sensor models (`[sensors]`); ideal where absent.
    pub sensors: crate::SensorsSpec,
    /// Actuator model (`[actuators]`).
    pub actuators: crate::ActuatorSpec,
    /// Processor budget model (`[processor]`), if requested.
    pub processor: Option<forcelab_devices::processor::ProcessorConfig>,
    /// Nominal-model errors (`[model_error]`), if any.
    pub model_error: Option<crate::ModelErrorSpec>,
    /// How `forcelab run --video` / `forcelab render` film the run (`[video]`), if given.
    pub video: Option<crate::VideoSpec>,
    /// The task scored (`[task]`), if any.
    pub task: Option<crate::TaskSpec>,
    /// Where each key read is in `text`, for errors found after reading ([`Scene::error_at`]).
    pub locations: crate::Locations,
}

/// How the plant integrates free motion and its velocity-product forces (`timing.coriolis`).
pub use forcelab_plant::Coriolis;

/// Control rate and the physics step that divides it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Controller rate in Hz.
    pub control_rate_hz: f64,
    /// Controller period `1 / control_rate_hz` in seconds.
    pub control_period_s: f64,
    /// Physics step in seconds, exactly `control_period_s / steps_per_tick`.
    pub physics_dt_s: f64,
    /// Physics steps per controller tick.
    pub steps_per_tick: u32,
    /// Rapier substeps per physics step (`timing.substeps`; its `num_solver_iterations`;
    /// default [`forcelab_plant::DEFAULT_SUBSTEPS`]).
    pub substeps: usize,
    /// More substeps around the impacts of the robot's contact links
    /// (`timing.impact_substeps`, `timing.impact_window_s`; `None`: off, the default).
    pub impact: Option<forcelab_plant::ImpactSubsteps>,
    /// Gauss–Seidel iterations of the constraint solver per substep
    /// (`timing.solver_iterations`; Rapier's `num_internal_pgs_iterations`; default
    /// [`forcelab_plant::DEFAULT_SOLVER_ITERATIONS`]).
    pub solver_iterations: usize,
    /// How the plant integrates the velocity-product forces (`timing.coriolis`).
    pub coriolis: Coriolis,
    /// How the plant integrates the compliant joints' springs (`timing.springs`).
    pub springs: forcelab_plant::SpringIntegration,
    /// Compute latency: when the command of a tick is applied.
    pub latency: forcelab_devices::latency::LatencySpec,
}

/// The robot: its URDF, initial state and the optional compliant F/T sensor joint.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotSpec {
    /// The URDF file, resolved against the scene directory.
    pub urdf: PathBuf,
    /// Directories searched for `package://` URIs, resolved against the scene directory.
    pub package_paths: Vec<PathBuf>,
    /// Initial joint positions by joint name (rad or m); missing joints start at 0 clamped into
    /// their URDF limits (with one warning listing those moved).
    pub initial_q: BTreeMap<String, f64>,
    /// Initial joint velocities by joint name (rad/s or m/s); missing joints start at 0.
    pub initial_qd: BTreeMap<String, f64>,
    /// The tool link, if named.
    pub tool_link: Option<String>,
    /// Links whose collision geometry touches the environment.
    pub contact_links: Vec<String>,
    /// Gravity in the world frame, m/s².
    pub gravity_m_s2: [f64; 3],
    /// Whether the plant applies URDF `<dynamics>` damping and friction.
    pub joint_dynamics: bool,
    /// Repair URDF inertias that violate the triangle inequality beyond the loader's tolerance
    /// (MuJoCo's `balanceinertia`); off: they are errors on a link moved by a moving joint (a
    /// welded link's is judged with the merged body it becomes).
    pub balance_inertia: bool,
    /// Clamp the initial joint positions the scene gives outside the URDF limits into them
    /// (with a warning); off: such a start is an error.
    pub clamp_initial_q: bool,
    /// The fixed joint made into a compliant 6-axis force/torque sensor, if any (the plant's
    /// configuration of it, read straight from `[robot.sensor]`).
    pub sensor: Option<SensorJointConfig>,
}

/// A named environment material.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Preset {
    /// Aluminium block: k 5e6 N/m, c 100 N·s/m, m 0.1 kg.
    Aluminium,
    /// Bubble sheet: k 500 N/m, c 3 N·s/m, m 0.01 kg, hardening to the aluminium block's
    /// 2e6 N/m beyond 3 mm of compression (sheet §3.5: 3 mm of a 4 mm layer).
    BubbleSheet,
    /// Soft spring: k 7.5 N/m, c 0.05 N·s/m, m 0.005 kg.
    SoftSpring,
    /// Rubber pad: k 5e4 N/m, c 50 N·s/m, m 0.05 kg.
    RubberPad,
}

impl Preset {
    /// Every preset, in documentation order.
    pub const ALL: [Preset; 4] = [
        Preset::Aluminium,
        Preset::BubbleSheet,
        Preset::SoftSpring,
        Preset::RubberPad,
    ];

    /// The preset's material values.
    pub fn material(self) -> Material {
        let (stiffness_n_m, damping_n_s_m, mass_kg) = match self {
            Preset::Aluminium => (5e6, 100.0, 0.1),
            Preset::BubbleSheet => (500.0, 3.0, 0.01),
            Preset::SoftSpring => (7.5, 0.05, 0.005),
            Preset::RubberPad => (5e4, 50.0, 0.05),
        };
        Material {
            stiffness_n_m,
            damping_n_s_m,
            mass_kg,
            hardening: self.hardening(),
        }
    }

    /// The preset's spring hardening, if its spring hardens.
    pub fn hardening(self) -> Option<SpringHardening> {
        match self {
            Preset::BubbleSheet => Some(SpringHardening {
                depth_m: 0.003,
                stiffness_n_m: 2.0e6,
            }),
            Preset::Aluminium | Preset::SoftSpring | Preset::RubberPad => None,
        }
    }

    /// The name used in scene files (`aluminium`, `bubble_sheet`, …).
    pub fn name(self) -> &'static str {
        match self {
            Preset::Aluminium => "aluminium",
            Preset::BubbleSheet => "bubble_sheet",
            Preset::SoftSpring => "soft_spring",
            Preset::RubberPad => "rubber_pad",
        }
    }

    /// The preset called `name` in scene files.
    pub fn from_name(name: &str) -> Option<Preset> {
        Preset::ALL.into_iter().find(|p| p.name() == name)
    }
}

/// Contact material of the environment: a spring-damper surface with a moving mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Normal stiffness, N/m.
    pub stiffness_n_m: f64,
    /// Normal damping, N·s/m.
    pub damping_n_s_m: f64,
    /// Effective surface mass, kg.
    pub mass_kg: f64,
    /// Piecewise-linear hardening of the spring (`None`: linear).
    pub hardening: Option<SpringHardening>,
}

/// The block the tool touches.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentSpec {
    /// The preset named in the scene.
    pub preset: Preset,
    /// The preset's values with the scene's overrides applied.
    pub material: Material,
    /// Coulomb friction coefficient tool/surface.
    pub friction: f64,
    /// A point on the nominal surface, world frame, m.
    pub surface_point_m: [f64; 3],
    /// Outward surface normal, unit length.
    pub surface_normal: [f64; 3],
    /// Block size: tangent 1, tangent 2, thickness, m.
    pub size_m: [f64; 3],
    /// Surface offset along the normal (actual − expected), m.
    pub d0_m: f64,
}

/// Which controller plugin to load and what it is given.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerSpec {
    /// A plugin name (searched by the runtime) or a path (relative ones resolved against the
    /// scene directory); empty when `python` names the controller.
    pub plugin: String,
    /// `controller.python`: a Python controller class, `module:Class` (the module looked up
    /// from the scene's directory), run by the Python package `forcelab`; exclusive with `plugin`.
    pub python: Option<PythonClass>,
    /// What the controller commands.
    pub command: CommandKind,
    /// Free-form parameters handed to the plugin.
    pub params: BTreeMap<String, ParamValue>,
    /// Longest wall-clock time one `step` call may take, ms (`controller.max_step_ms`): a
    /// slower step ends the run with status `timeout`; none without the key.
    pub max_step_ms: Option<f64>,
    /// `[controller.fmu]`: how an FMU's variables map to forcelab's signals (only with a
    /// `plugin` ending in `.fmu`; all defaults when the table is absent).
    pub fmu: FmuMapping,
}

/// `controller.python = "module:Class"`: a `forcelab.Controller` subclass.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PythonClass {
    /// The module, dotted (`my_controllers.force`).
    pub module: String,
    /// The class in it.
    pub class: String,
}

/// `[controller.fmu]`: the FMU variable each signal is read from or written to, by name. An
/// absent key takes its default; the runtime checks the names against `modelDescription.xml`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FmuMapping {
    /// Joint name → input variable of its measured position (default `q_<joint>`, mapped when
    /// the FMU has it).
    pub q: BTreeMap<String, String>,
    /// The input variables of the wrench `[fx, fy, fz, tx, ty, tz]` (N, N·m) (default those
    /// six names, each mapped when the FMU has it).
    pub wrench: Option<[String; 6]>,
    /// Input variable set to 1 when the wrench is fresh and valid, else 0 (default
    /// `wrench_valid`, mapped when the FMU has it).
    pub wrench_valid: Option<String>,
    /// Reference channel name → input variable (default `ref_<name>`, mapped when the FMU
    /// has it).
    pub references: BTreeMap<String, String>,
    /// Joint name → output variable of its command (default `tau_<joint>`, or `rate_<joint>`
    /// with `controller.command = "rate"`; every joint needs one).
    pub commands: BTreeMap<String, String>,
    /// Output variables logged as plugin channels (default every Float64 output that is no
    /// command).
    pub log: Option<Vec<String>>,
    /// `loggingOn` of `fmi3InstantiateCoSimulation` (default false).
    pub logging: bool,
}

/// A named reference channel the controller reads.
#[derive(Debug, Clone, PartialEq)]
pub struct Reference {
    /// Channel name, `[A-Za-z0-9_]+`.
    pub name: String,
    /// Its value over time.
    pub profile: Profile,
}

/// Something that happens at a given time.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// When, in seconds from the start, in [0, duration_s].
    pub at_s: f64,
    /// What happens.
    pub action: EventAction,
}

/// What an event does.
#[derive(Debug, Clone, PartialEq)]
pub enum EventAction {
    /// Moves the environment surface along its normal by `delta_m` metres.
    MoveSurface {
        /// Displacement along the outward normal, m.
        delta_m: f64,
    },
    /// Changes the environment material; `None` fields keep their values.
    SetEnvironment {
        /// A new preset (its values, then the overrides below).
        preset: Option<Preset>,
        /// New stiffness, N/m.
        stiffness_n_m: Option<f64>,
        /// New damping, N·s/m.
        damping_n_s_m: Option<f64>,
        /// New hardening (`hardening_depth_m` with `hardened_stiffness_n_m`); `None` keeps the
        /// preset's when a preset is given, else the current one.
        hardening: Option<SpringHardening>,
    },
    /// Gives a `moving` object a new path, from where it is at the event: the path's times
    /// count from the event, its displacements from the object's position then.
    SetObjectMotion {
        /// The object (a `moving` one of `[[objects]]`).
        object: String,
        /// Its new path.
        path: forcelab_plant::Trajectory,
    },
    /// Replaces the profile of a reference channel.
    SetReference {
        /// The reference channel (defined in the scene).
        name: String,
        /// Its new profile (times are absolute scene times).
        profile: Profile,
    },
}

/// Where results go.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct OutputSpec {
    /// Output directory as written (the runtime resolves it against its working directory).
    pub dir: Option<PathBuf>,
    /// `log.csv` columns for the plugin panels of `plot.png` (`output.plot_channels`; one panel
    /// per unit; `[]` for none); `None` for the default (the plugin's channels).
    pub plot_channels: Option<Vec<String>>,
}

/// Limits that abort a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Safety {
    /// Maximum kinetic energy of the robot, J.
    pub max_kinetic_energy_j: f64,
    /// Maximum speed of any joint, rad/s (or m/s).
    pub max_joint_speed_rad_s: f64,
    /// Longest wall-clock time of the run loop, s (`safety.max_wall_s`): past it the run ends
    /// with status `timeout`; none without the key.
    pub max_wall_s: Option<f64>,
}

impl Default for Safety {
    fn default() -> Self {
        Safety {
            max_kinetic_energy_j: 1e4,
            max_joint_speed_rad_s: 50.0,
            max_wall_s: None,
        }
    }
}
