//! The plant's own configuration: what the runtime derives from a validated scene, and the
//! checks the plant makes of it (lengths against the model, the step, the hardening).

use crate::error::PlantError;
use crate::objects::{Attachment, ObjectConfig};
use crate::springs::SpringHardening;
use forcelab_model::RobotModel;
use nalgebra::Vector3;

/// Everything the plant needs besides the robot model.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantConfig {
    /// Physics step, s.
    pub dt_s: f64,
    /// Rapier substeps per physics step (`IntegrationParameters::num_solver_iterations`; Rapier's
    /// default is 4). Cost grows linearly with it; the integration error falls about as 1/n
    /// (BENCHMARKS.md, "Substeps").
    pub substeps: usize,
    /// Gauss–Seidel iterations of the constraint solver per substep
    /// (`IntegrationParameters::num_internal_pgs_iterations`; Rapier's default is 1).
    pub solver_iterations: usize,
    /// How free motion and its velocity-product forces are integrated in each substep.
    pub coriolis: Coriolis,
    /// How the compliant joints' springs are integrated (BENCHMARKS.md, "Springs").
    pub springs: SpringIntegration,
    /// More substeps around the impacts of the robot's contact links (`None`: `substeps` at
    /// every step; BENCHMARKS.md, "Impact substeps").
    pub impact: Option<ImpactSubsteps>,
    /// Gravity in the world (= robot base) frame, m/s².
    pub gravity_m_s2: Vector3<f64>,
    /// Initial joint positions in the model's dof order, rad or m.
    pub initial_q: Vec<f64>,
    /// Initial joint velocities in the model's dof order, rad/s or m/s.
    pub initial_qd: Vec<f64>,
    /// Apply the URDF `<dynamics>` damping (viscous) and friction (Coulomb) in the joints.
    pub joint_dynamics: bool,
    /// Scale of the URDF viscous damping (1 = as written).
    pub damping_scale: f64,
    /// Scale of the URDF Coulomb friction (1 = as written).
    pub friction_scale: f64,
    /// The compliant F/T sensor joint, if the robot has one.
    pub sensor: Option<SensorJointConfig>,
    /// Links whose collision geometry may touch the environment.
    pub contact_links: Vec<String>,
    /// The compliant environment surface, if any (the world's object 0).
    pub environment: Option<EnvironmentConfig>,
    /// The scene's objects, after the environment's (parents before their children).
    pub objects: Vec<ObjectConfig>,
    /// Shapes the robot's links carry beside their URDF collisions (contact geometry).
    pub attachments: Vec<Attachment>,
}

/// How the plant integrates free motion in each substep: its velocity-product (Coriolis,
/// centrifugal and gyroscopic) forces and the staggering of the velocities (`timing.coriolis`;
/// BENCHMARKS.md, "Coriolis" and "Second-order free motion"), in the robot's and the compliant
/// objects' multibodies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coriolis {
    /// At the substep's start velocities, the acceleration solved with the mass matrix
    /// (semi-implicit Euler, as MuJoCo's `Euler`): first order, its energy drifting; the
    /// default.
    #[default]
    Explicit,
    /// Störmer–Verlet (leapfrog): the velocities staggered half a substep behind the positions
    /// (a half kick on the first substep) and the velocity-product forces evaluated at the
    /// midpoint velocity `v + h/2·a`: second order in free motion (the 1 s free fall of the DD
    /// Arm II 3.8e-7 rad from RK4 at the default step, against 5.8e-3), 10–20 % more per
    /// substep; through an impact no better than first order, the staggering moving the
    /// impact's phase within the step (BENCHMARKS.md, "Second-order free motion").
    Midpoint,
    /// Linearized in the velocities into the acceleration's matrix (Rapier's own treatment):
    /// more damping of fast rotations, about twice the explicit error, and a second,
    /// non-symmetric factorization per substep.
    SemiImplicit,
}

impl Coriolis {
    /// The scene-file spelling (`"explicit"`, `"midpoint"`, `"semi_implicit"`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Explicit => "explicit",
            Self::Midpoint => "midpoint",
            Self::SemiImplicit => "semi_implicit",
        }
    }
}

/// More substeps for the steps around each impact of the robot's contact links
/// (`timing.impact_substeps`, `timing.impact_window_s`): a step runs `substeps` of them (or
/// the plant's `substeps` if that is more) when a contact point of a contact link is closing so
/// fast that it would touch within two steps, and for `window_s` after each contact onset (the
/// first step with a contact impulse after one without: the rebound and the stick that follow
/// an impact); the plant's `substeps` at every other step. The impact and what follows it are
/// then resolved as finely as with `substeps` everywhere, the free motion before it and the
/// steady contact after it at the cost of fewer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactSubsteps {
    /// Substeps of a step around an impact (the plant's `substeps` if those are more).
    pub substeps: usize,
    /// How long the steps stay refined after each contact onset, s (≥ 0).
    pub window_s: f64,
}

impl ImpactSubsteps {
    /// The default of `window_s`, s: an impact's rebound and the stick that sets the force
    /// held after it take about 0.1 s on the DD Arm II press (BENCHMARKS.md, "Impact
    /// substeps").
    pub const DEFAULT_WINDOW_S: f64 = 0.1;
}

/// How the plant integrates the springs of its compliant joints (the sensor joint's six axes,
/// the compliant mounts, the environment's), per multibody (`timing.springs`). Damping is
/// integrated implicitly either way.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpringIntegration {
    /// Explicit (the force at the substep's start: symplectic Euler, no numerical damping) in
    /// each multibody whose spring modes the substep resolves, implicit in the others: the
    /// default. A multibody's springs are explicit when `h·ω̂ ≤ 1.5` (three quarters of
    /// symplectic Euler's stability limit), with `h` the substep and `ω̂` its highest
    /// spring-mode angular frequency (the largest eigenvalue of `M⁻¹·K`, a hardening spring at
    /// its hardest segment), found when the plant is built and when a stiffness changes.
    #[default]
    Auto,
    /// Implicit everywhere (backward Euler at the substep's end position: stable at any
    /// stiffness, with a numerical damping ratio of about `h·ω/2` on each spring mode): Rapier's
    /// own treatment, forcelab's before issue 28.
    Implicit,
}

impl SpringIntegration {
    /// The scene-file spelling (`"auto"`, `"implicit"`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Auto => "auto",
            Self::Implicit => "implicit",
        }
    }
}

/// Rapier's default substeps per physics step, forcelab's default too (`timing.substeps`: the
/// scene reader's default is this constant).
pub const DEFAULT_SUBSTEPS: usize = 4;

/// Rapier's default solver iterations per substep, forcelab's default too
/// (`timing.solver_iterations`: the scene reader's default is this constant).
pub const DEFAULT_SOLVER_ITERATIONS: usize = 1;

/// A URDF fixed joint turned into a compliant 6-axis spring-damper: the strain-gauge section
/// (the scene's `[robot.sensor]`, read straight into this type).
#[derive(Debug, Clone, PartialEq)]
pub struct SensorJointConfig {
    /// Name of the URDF fixed joint.
    pub joint: String,
    /// Stiffness along x, y, z of the joint frame (N/m), then about x, y, z (N·m/rad).
    pub stiffness: [f64; 6],
    /// Damping along x, y, z (N·s/m), then about x, y, z (N·m·s/rad).
    pub damping: [f64; 6],
}

impl SensorJointConfig {
    /// Default stiffness (Lord 15/50 / ATI Gamma stand-in): along x y z N/m, then about x y z
    /// N·m/rad (`robot.sensor.stiffness_n_m`, `stiffness_nm_rad`).
    pub const DEFAULT_STIFFNESS: [f64; 6] = [1.8e7, 9.1e6, 9.1e6, 1.6e4, 1.1e4, 1.1e4];
    /// Default damping: along x y z N·s/m, then about x y z N·m·s/rad
    /// (`robot.sensor.damping_n_s_m`, `damping_nm_s_rad`).
    pub const DEFAULT_DAMPING: [f64; 6] = [130.0, 90.0, 90.0, 0.05, 0.075, 0.075];
}

/// The environment: a block whose surface body rides on a compliant prismatic joint along the
/// surface normal (mass, stiffness, damping), touched by the robot through unilateral contact.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentConfig {
    /// A point of the nominal (expected) surface, world frame, m.
    pub surface_point_m: Vector3<f64>,
    /// Outward surface normal, world frame (unit).
    pub surface_normal: Vector3<f64>,
    /// Block size: two tangent extents and the thickness along the normal, m.
    pub size_m: Vector3<f64>,
    /// Offset of the actual surface from the nominal one along the normal, m.
    pub d0_m: f64,
    /// Surface stiffness, N/m.
    pub stiffness_n_m: f64,
    /// Surface damping, N·s/m.
    pub damping_n_s_m: f64,
    /// Moving mass of the surface, kg.
    pub mass_kg: f64,
    /// Coulomb friction coefficient between tool and surface.
    pub friction: f64,
    /// Piecewise-linear hardening of the spring beyond a compression (`None`: linear).
    pub hardening: Option<SpringHardening>,
}

/// Rejects configurations whose vectors do not match the model.
pub(crate) fn check_config(model: &RobotModel, config: &PlantConfig) -> Result<(), PlantError> {
    let lens = [
        ("initial_q", config.initial_q.len()),
        ("initial_qd", config.initial_qd.len()),
    ];
    for (what, got) in lens {
        if got != model.dof {
            return Err(PlantError::WrongLength {
                what,
                expected: model.dof,
                got,
            });
        }
    }
    if !(config.dt_s > 0.0 && config.dt_s.is_finite()) {
        return Err(PlantError::InvalidValue(format!(
            "physics step must be positive, got {} s",
            config.dt_s
        )));
    }
    if let Some(impact) = config.impact {
        if !(impact.window_s.is_finite() && impact.window_s >= 0.0) {
            return Err(PlantError::InvalidValue(format!(
                "impact substeps: the window must be a finite time ≥ 0, got {} s",
                impact.window_s
            )));
        }
    }
    check_hardening(
        config
            .environment
            .as_ref()
            .and_then(|e| e.hardening.as_ref()),
    )
}

/// Rejects a hardening whose depth or stiffness is not a positive finite number.
pub(crate) fn check_hardening(hardening: Option<&SpringHardening>) -> Result<(), PlantError> {
    let Some(h) = hardening else {
        return Ok(());
    };
    let positive = |v: f64| v > 0.0 && v.is_finite();
    if positive(h.depth_m) && positive(h.stiffness_n_m) {
        Ok(())
    } else {
        Err(PlantError::InvalidValue(format!(
            "environment hardening: depth ({} m) and stiffness ({} N/m) must be positive",
            h.depth_m, h.stiffness_n_m
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::{DEFAULT_SOLVER_ITERATIONS, DEFAULT_SUBSTEPS};
    use rapier3d_f64::prelude::IntegrationParameters;

    #[test]
    fn the_defaults_are_rapier_s() {
        let rapier = IntegrationParameters::default();
        assert_eq!(DEFAULT_SUBSTEPS, rapier.num_solver_iterations);
        assert_eq!(
            DEFAULT_SOLVER_ITERATIONS,
            rapier.num_internal_pgs_iterations
        );
    }
}
