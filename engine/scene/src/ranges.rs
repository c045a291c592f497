//! The physical range of every number key the scene reader checks itself (the device tables'
//! ranges are their configs' `validate()`), in one place, as documented in `scenes/README.md`.
//! A value beyond its range is an error at its key that gives the range.

use crate::reader::Bounds;

/// Longest scene, s.
pub const MAX_DURATION_S: f64 = 3600.0;
/// Most physics steps one run may take (control ticks × steps per tick).
pub const MAX_PHYSICS_STEPS: u64 = 1_000_000_000;

/// `duration_s`: > 0, ≤ 1 h (and at least one control period, checked with `[timing]`).
pub(crate) const DURATION_S: Bounds = Bounds::POSITIVE.at_most(MAX_DURATION_S);
/// `timing.control_rate_hz`: 1 Hz … 100 kHz.
pub(crate) const CONTROL_RATE_HZ: Bounds = Bounds::between(1.0, 1e5);
/// `timing.substeps`: Rapier substeps per physics step (its `num_solver_iterations`), 1 … 64.
pub(crate) const SUBSTEPS: (u64, u64) = (1, 64);
/// `timing.solver_iterations`: constraint-solver iterations per substep (Rapier's
/// `num_internal_pgs_iterations`), 1 … 64.
pub(crate) const SOLVER_ITERATIONS: (u64, u64) = (1, 64);
/// `timing.impact_window_s`: how long the steps after a contact onset keep the impact
/// substeps, 0 … 10 s.
pub(crate) const IMPACT_WINDOW_S: Bounds = Bounds::NON_NEGATIVE.at_most(10.0);
/// Shortest `timing.physics_dt_s`, s (0.1 µs; the longest is the control period).
pub(crate) const MIN_PHYSICS_DT_S: f64 = 1e-7;

/// `robot.gravity_m_s2`, each component: |g| ≤ 1000 m/s².
pub(crate) const GRAVITY_M_S2: Bounds = Bounds::within(1e3);
/// `robot.initial_q.*`: |q| ≤ 1000 rad or m (and within the joint's URDF limits, checked by
/// the runtime, which starts a joint without one at 0 clamped into its limits).
pub(crate) const INITIAL_Q: Bounds = Bounds::within(1e3);
/// `robot.initial_qd.*`: |q̇| ≤ 1000 rad/s or m/s (and ≤ `safety.max_joint_speed_rad_s`).
pub(crate) const INITIAL_QD: Bounds = Bounds::within(1e3);

/// `robot.sensor.stiffness_n_m`, each: 1 … 1e10 N/m.
pub(crate) const SENSOR_STIFFNESS_N_M: Bounds = Bounds::between(1.0, 1e10);
/// `robot.sensor.stiffness_nm_rad`, each: 1e-3 … 1e8 N·m/rad.
pub(crate) const SENSOR_STIFFNESS_NM_RAD: Bounds = Bounds::between(1e-3, 1e8);
/// `robot.sensor.damping_n_s_m`, each: 0 … 1e6 N·s/m.
pub(crate) const SENSOR_DAMPING_N_S_M: Bounds = Bounds::NON_NEGATIVE.at_most(1e6);
/// `robot.sensor.damping_nm_s_rad`, each: 0 … 1e5 N·m·s/rad.
pub(crate) const SENSOR_DAMPING_NM_S_RAD: Bounds = Bounds::NON_NEGATIVE.at_most(1e5);

/// Environment stiffness (`stiffness_n_m`, `hardened_stiffness_n_m`, also in
/// `set_environment` events): 1 … 1e8 N/m.
pub(crate) const ENV_STIFFNESS_N_M: Bounds = Bounds::between(1.0, 1e8);
/// Environment damping: 0 … 1e5 N·s/m.
pub(crate) const ENV_DAMPING_N_S_M: Bounds = Bounds::NON_NEGATIVE.at_most(1e5);
/// `environment.mass_kg`: 0.1 g … 1000 kg.
pub(crate) const ENV_MASS_KG: Bounds = Bounds::between(1e-4, 1e3);
/// `hardening_depth_m`: > 0, ≤ 1 m.
pub(crate) const HARDENING_DEPTH_M: Bounds = Bounds::POSITIVE.at_most(1.0);
/// `environment.friction`: 0 … 10.
pub(crate) const FRICTION: Bounds = Bounds::NON_NEGATIVE.at_most(10.0);
/// `environment.surface_point_m`, each: |x| ≤ 100 m.
pub(crate) const SURFACE_POINT_M: Bounds = Bounds::within(100.0);
/// `environment.surface_normal`, each: |n| ≤ 1000 (normalised on reading).
pub(crate) const SURFACE_NORMAL: Bounds = Bounds::within(1e3);
/// `environment.size_m`, each: 0.1 mm … 100 m.
pub(crate) const SIZE_M: Bounds = Bounds::between(1e-4, 100.0);
/// `environment.d0_m` and the `delta_m` of `move_surface`: |d| ≤ 10 m.
pub(crate) const OFFSET_M: Bounds = Bounds::within(10.0);

/// Reference values (`value`, `before`, `after`, `from`, `to`, `offset`, `amplitude`, table
/// values): |v| ≤ 1e6 (N, rad, m, … whatever the channel's unit).
pub(crate) const REFERENCE_VALUE: Bounds = Bounds::within(1e6);
/// Reference times (`at_s`, `start_s`, `end_s`, table times): 0 … 3600 s.
pub(crate) const REFERENCE_TIME_S: Bounds = Bounds::NON_NEGATIVE.at_most(MAX_DURATION_S);
/// `frequency_hz` of a sine: 0 … 100 kHz.
pub(crate) const FREQUENCY_HZ: Bounds = Bounds::NON_NEGATIVE.at_most(1e5);
/// `phase_rad` of a sine: |φ| ≤ 1000 rad.
pub(crate) const PHASE_RAD: Bounds = Bounds::within(1e3);

/// `safety.max_kinetic_energy_j`: > 0, ≤ 1e15 J.
pub(crate) const MAX_KINETIC_ENERGY_J: Bounds = Bounds::POSITIVE.at_most(1e15);
/// `safety.max_joint_speed_rad_s`: > 0, ≤ 1e12 rad/s (a bound that large is no bound).
pub(crate) const MAX_JOINT_SPEED_RAD_S: Bounds = Bounds::POSITIVE.at_most(1e12);

/// `actuators.friction_scale` and `actuators.damping_scale`: 0 … 1000.
pub(crate) const JOINT_LOSS_SCALE: Bounds = Bounds::NON_NEGATIVE.at_most(1e3);
/// `model_error.joint_origin_rpy_rad`, each: |angle| ≤ 2π.
pub(crate) const ORIGIN_RPY_RAD: Bounds = Bounds::within(std::f64::consts::TAU);
/// `model_error.joint_origin_xyz_m`, each: |x| ≤ 10 m.
pub(crate) const ORIGIN_XYZ_M: Bounds = Bounds::within(10.0);
/// `model_error.mass_scale` and `inertia_scale`: 1e-3 … 1e3.
pub(crate) const MODEL_SCALE: Bounds = Bounds::between(1e-3, 1e3);
/// `model_error.link_mass_kg.*`: > 0, ≤ 1e4 kg.
pub(crate) const LINK_MASS_KG: Bounds = Bounds::POSITIVE.at_most(1e4);

/// `video.speed` and `--speed`: 1e-4 (10 000× slow motion) … 1000 simulated s per video s.
pub const VIDEO_SPEED: Bounds = Bounds::between(1e-4, 1e3);
/// Most frames one video may have (⌊duration · fps / speed⌋ + 1): a million, 9 h at 30 fps.
pub const VIDEO_MAX_FRAMES: u64 = 1_000_000;
/// `video.camera_eye_m` and `camera_target_m`, each: |x| ≤ 10 km.
pub(crate) const CAMERA_POINT_M: Bounds = Bounds::within(1e4);
/// `video.camera_up`, each: |u| ≤ 1000 (need not be unit).
pub(crate) const CAMERA_UP: Bounds = Bounds::within(1e3);
/// `video.force_arrow_m_per_n`: > 0, ≤ 10 m/N.
pub(crate) const FORCE_ARROW_M_PER_N: Bounds = Bounds::POSITIVE.at_most(10.0);
