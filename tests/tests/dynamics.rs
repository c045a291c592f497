//! The model's inverse dynamics against the plant: the RNEA torques
//! τ = `Dynamics::inverse_dynamics(q, q̇, q̈_des)` of the DD Arm II (`robots/dd_arm_ii`),
//! applied to a plant built from the same URDF (no sensor, no environment, no joint friction or
//! damping, dt = 1e-4 s) for one step, must give (q̇⁺ − q̇)/dt = q̈_des on all six joints, at
//! rest and moving. This ties `forcelab-model` (what controllers use through the model
//! services) to `forcelab-plant` (what the robot does) on a real six-joint robot; the
//! hand-checked single-joint cases are in `engine/plant/tests/physics.rs`.

use forcelab_model::{load_urdf, Dynamics, LoadOptions, RobotModel};
use forcelab_plant::{Plant, PlantConfig};
use forcelab_tests::repo_path;

const DT_S: f64 = 1e-4;

fn dd_arm() -> RobotModel {
    let path = repo_path("robots/dd_arm_ii/dd_arm_ii.urdf");
    load_urdf(&path, &LoadOptions::default())
        .unwrap_or_else(|e| panic!("{e}"))
        .model
}

/// A plant of `model` alone (no sensor, environment, contact, joint friction or damping) at
/// `DT_S` and the default substeps, starting at `(q, q̇)`.
fn bare_plant(
    model: &RobotModel,
    (q, qd): (Vec<f64>, Vec<f64>),
    gravity_m_s2: nalgebra::Vector3<f64>,
    coriolis: forcelab_plant::Coriolis,
) -> Plant {
    let config = PlantConfig {
        dt_s: DT_S,
        substeps: forcelab_plant::DEFAULT_SUBSTEPS,
        solver_iterations: forcelab_plant::DEFAULT_SOLVER_ITERATIONS,
        coriolis,
        springs: forcelab_plant::SpringIntegration::Auto,
        impact: None,
        gravity_m_s2,
        initial_q: q,
        initial_qd: qd,
        joint_dynamics: false,
        damping_scale: 1.0,
        friction_scale: 1.0,
        sensor: None,
        contact_links: vec![],
        environment: None,
        objects: Vec::new(),
        attachments: Vec::new(),
    };
    Plant::new(model, &config).unwrap_or_else(|e| panic!("plant: {e}"))
}

/// One step from (q, q̇) under the RNEA torques of q̈_des; returns (q̇⁺ − q̇)/dt.
fn plant_acceleration(model: &RobotModel, q: &[f64; 6], qd: &[f64; 6], qdd: &[f64; 6]) -> [f64; 6] {
    let mut dynamics = Dynamics::new(model);
    let mut tau = [0.0; 6];
    dynamics.inverse_dynamics(model, q, qd, qdd, &mut tau);
    let mut plant = bare_plant(
        model,
        (q.to_vec(), qd.to_vec()),
        model.gravity_m_s2,
        forcelab_plant::Coriolis::Explicit,
    );
    let mut before = [0.0; 6];
    plant.joint_velocities(&mut before);
    assert_eq!(&before, qd, "the plant must start at the given velocities");
    plant.set_joint_efforts(&tau);
    plant.step();
    let mut after = [0.0; 6];
    plant.joint_velocities(&mut after);
    std::array::from_fn(|i| (after[i] - before[i]) / DT_S)
}

struct Case {
    name: &'static str,
    q: [f64; 6],
    qd: [f64; 6],
    qdd: [f64; 6],
}

/// Poses inside the joint limits (no limit constraint may act), accelerations of a few rad/s².
fn cases() -> Vec<Case> {
    let bent = [0.4, -0.6, 1.1, 0.8, -0.9, 1.3];
    vec![
        Case {
            name: "tool-down pose, at rest",
            q: [0.0, 0.35, -1.92, 0.0, 0.0, 0.0],
            qd: [0.0; 6],
            qdd: [0.5, -1.0, 1.5, -2.0, 2.5, -3.0],
        },
        Case {
            name: "bent pose, at rest",
            q: bent,
            qd: [0.0; 6],
            qdd: [-2.0, 1.0, -1.0, 3.0, -2.0, 4.0],
        },
        Case {
            name: "bent pose, moving",
            q: bent,
            qd: [0.5, -0.4, 0.8, 1.0, -1.2, 1.5],
            qdd: [-2.0, 1.0, -1.0, 3.0, -2.0, 4.0],
        },
        Case {
            name: "other pose, fast, q̈ = 0 (τ = h + g only)",
            q: [-1.0, 0.9, -0.5, -2.0, 1.2, -0.7],
            qd: [1.5, 1.0, -2.0, 3.0, 2.0, -3.0],
            qdd: [0.0; 6],
        },
    ]
}

/// max_i |a_i − q̈_i| / (max_i |q̈_i| + 1 rad/s²): relative to the commanded accelerations, with
/// a 1 rad/s² floor so that the q̈ = 0 case is measured too.
fn scaled_error(a: &[f64; 6], qdd: &[f64; 6]) -> f64 {
    let scale = qdd.iter().fold(0.0_f64, |m, v| m.max(v.abs())) + 1.0;
    a.iter()
        .zip(qdd)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// max_i |M⁻¹h(q, q̇)|_i: the size of the Coriolis/centripetal acceleration at (q, q̇), rad/s².
fn coriolis_acceleration(model: &RobotModel, q: &[f64; 6], qd: &[f64; 6]) -> f64 {
    let mut dynamics = Dynamics::new(model);
    let mut h = [0.0; 6];
    dynamics.coriolis_torques(model, q, qd, &mut h);
    let mut m = nalgebra::DMatrix::zeros(6, 6);
    dynamics.mass_matrix(model, q, &mut m);
    let a = m
        .lu()
        .solve(&nalgebra::DVector::from_column_slice(&h))
        .expect("the mass matrix is invertible");
    a.amax()
}

#[test]
fn rnea_torques_give_the_commanded_accelerations_in_the_plant() {
    let model = dd_arm();
    assert_eq!(model.dof, 6);
    let mut failures = Vec::new();
    for case in cases() {
        let a = plant_acceleration(&model, &case.q, &case.qd, &case.qdd);
        let error = scaled_error(&a, &case.qdd);
        let at_rest = case.qd.iter().all(|v| *v == 0.0);
        // Tolerances (measured with dt = 1e-4 s on a plant with correct inertias):
        // - at rest the one step is exact up to O(dt²) position change: measured ≤ 1e-7; 1e-4.
        // - moving, the plant's semi-implicit step evaluates the velocity-dependent terms at the
        //   new positions, an O(dt·|q̇|²) difference from the RNEA's h(q, q̇): measured 6.5e-4
        //   ("bent, moving") and 8.7e-3 ("fast"), both exactly ×10 smaller at dt = 1e-5; 2e-2.
        //   The Coriolis acceleration itself is printed; it is far above that in the fast case,
        //   so a missing or doubled h term fails.
        let tolerance = if at_rest { 1e-4 } else { 2e-2 };
        let coriolis = coriolis_acceleration(&model, &case.q, &case.qd);
        println!(
            "{}: scaled error {error:.3e} (tolerance {tolerance:.0e}); |M⁻¹h|∞ = {coriolis:.3} rad/s²; a = {a:.5?}",
            case.name
        );
        if error.is_nan() || error >= tolerance {
            failures.push(format!(
                "{}: plant acceleration {a:?} vs commanded {:?}: scaled error {error:.3e} > {tolerance:.0e}",
                case.name, case.qdd
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn rnea_hold_torques_keep_a_moving_arm_at_constant_velocity() {
    // τ = h(q, q̇) + g(q) recomputed every step from the plant's own state: q̇ must stay constant.
    let model = dd_arm();
    let q0 = [0.3, -0.5, 1.0, 0.5, -0.7, 0.9];
    let qd0 = [0.2, -0.3, 0.4, 0.6, -0.5, 0.8];
    let mut plant = bare_plant(
        &model,
        (q0.to_vec(), qd0.to_vec()),
        model.gravity_m_s2,
        forcelab_plant::Coriolis::Explicit,
    );
    let mut dynamics = Dynamics::new(&model);
    let (mut q, mut qd, mut tau) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let steps = 2000; // 0.2 s
    for _ in 0..steps {
        plant.joint_positions(&mut q);
        plant.joint_velocities(&mut qd);
        dynamics.inverse_dynamics(&model, &q, &qd, &[0.0; 6], &mut tau);
        plant.set_joint_efforts(&tau);
        plant.step();
    }
    plant.joint_velocities(&mut qd);
    let drift = forcelab_tests::max_abs_diff(&qd, &qd0);
    println!("velocity drift after {steps} steps: {drift:.3e} rad/s, q̇ = {qd:.6?}");
    // Tolerance: the O(dt) step error accumulates to a measured 3.1e-4 rad/s over 0.2 s (×100
    // smaller at dt = 1e-5); 1e-3 rad/s. A wrong inertia of the wrist body drifts 6e-3.
    assert!(
        drift < 1e-3,
        "q̇ drifted by {drift:.3e} rad/s: {qd:?} vs {qd0:?}"
    );
}

#[test]
fn plant_keeps_the_axial_inertia_of_an_axisymmetric_link() {
    // The smallest form of what the DD Arm II wrist needs: one link turning about x, its inertia
    // diag(Ixx, Iyy, Iyy) with Ixx > Iyy (a disc or a rod along the axis, like `link6`), COM on
    // the axis. τ = 1 N·m for one step must give α = τ / Ixx.
    let dd = dd_arm();
    let mut link6 = dd.links[dd.link_index("link6").expect("link6")].clone();
    link6.parent_joint = Some(0);
    let mut base = dd.links[0].clone();
    base.inertial = None;
    let mut joint = dd.joints[dd.joint_index("j6").expect("j6")].clone();
    (joint.parent, joint.child, joint.dof) = (0, 1, Some(0));
    let ixx = link6
        .inertial
        .as_ref()
        .expect("link6 has an inertial")
        .inertia_kg_m2[(0, 0)];
    let model = RobotModel {
        name: "wrist".into(),
        source: dd.source.clone(),
        links: vec![base, link6],
        joints: vec![joint],
        dof: 1,
        gravity_m_s2: nalgebra::Vector3::zeros(),
    };
    let mut plant = bare_plant(
        &model,
        (vec![0.0], vec![0.0]),
        nalgebra::Vector3::zeros(),
        forcelab_plant::Coriolis::Explicit,
    );
    plant.set_joint_efforts(&[1.0]);
    plant.step();
    let mut qd = [0.0];
    plant.joint_velocities(&mut qd);
    let inertia = DT_S / qd[0];
    // Tolerance 1e-9 relative: no gravity, no motion before the step, the torque is exact.
    assert!(
        ((inertia - ixx) / ixx).abs() < 1e-9,
        "the plant turns link6 about its axis with inertia {inertia:.6e} kg·m², the URDF says Ixx = {ixx:.6e} (Iyy = Izz = {:.6e})",
        model.links[1].inertial.as_ref().map_or(f64::NAN, |i| i.inertia_kg_m2[(1, 1)])
    );
}

/// 0.3 s of free fall of the DD Arm II (zero torque, no joint limits) at the default step and
/// substeps with `coriolis`; returns the final joint positions.
fn plant_free_fall(
    model: &RobotModel,
    q0: &[f64; 6],
    coriolis: forcelab_plant::Coriolis,
) -> [f64; 6] {
    let mut plant = bare_plant(
        model,
        (q0.to_vec(), vec![0.0; 6]),
        model.gravity_m_s2,
        coriolis,
    );
    plant.set_joint_efforts(&[0.0; 6]);
    for _ in 0..FALL_STEPS {
        plant.step();
    }
    let mut q = [0.0; 6];
    plant.joint_positions(&mut q);
    q
}

/// Steps of [`plant_free_fall`] (0.3 s).
const FALL_STEPS: usize = 3000;

/// The same fall by classical RK4 on `forcelab-model`'s dynamics (CRBA mass matrix, RNEA bias),
/// at a tenth of the plant's step.
fn rk4_free_fall(model: &RobotModel, q0: &[f64; 6]) -> [f64; 6] {
    let mut dynamics = Dynamics::new(model);
    let mut qdd = |q: &[f64; 6], qd: &[f64; 6]| -> [f64; 6] {
        let mut mass = nalgebra::DMatrix::zeros(6, 6);
        dynamics.mass_matrix(model, q, &mut mass);
        let mut bias = [0.0; 6];
        dynamics.inverse_dynamics(model, q, qd, &[0.0; 6], &mut bias);
        let rhs = nalgebra::DVector::from_iterator(6, bias.iter().map(|b| -b));
        let x = mass.cholesky().expect("positive definite").solve(&rhs);
        std::array::from_fn(|i| x[i])
    };
    let h = DT_S / 10.0;
    let add = |a: &[f64; 6], b: &[f64; 6], s: f64| -> [f64; 6] {
        std::array::from_fn(|i| a[i] + s * b[i])
    };
    let (mut q, mut qd) = (*q0, [0.0; 6]);
    for _ in 0..FALL_STEPS * 10 {
        let (k1q, k1v) = (qd, qdd(&q, &qd));
        let (q2, v2) = (add(&q, &k1q, h / 2.0), add(&qd, &k1v, h / 2.0));
        let (k2q, k2v) = (v2, qdd(&q2, &v2));
        let (q3, v3) = (add(&q, &k2q, h / 2.0), add(&qd, &k2v, h / 2.0));
        let (k3q, k3v) = (v3, qdd(&q3, &v3));
        let (q4, v4) = (add(&q, &k3q, h), add(&qd, &k3v, h));
        let (k4q, k4v) = (v4, qdd(&q4, &v4));
        q = std::array::from_fn(|i| {
            q[i] + h / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i])
        });
        qd = std::array::from_fn(|i| {
            qd[i] + h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i])
        });
    }
    q
}

#[test]
fn midpoint_free_motion_is_far_closer_to_rk4_than_explicit() {
    let mut model = dd_arm();
    model.gravity_m_s2 = nalgebra::Vector3::new(0.0, 0.0, -9.81);
    for joint in &mut model.joints {
        joint.lower = f64::NEG_INFINITY;
        joint.upper = f64::INFINITY;
    }
    let q0 = [0.1, 0.35, -1.92, 0.2, 0.3, 0.1];
    let reference = rk4_free_fall(&model, &q0);
    let error = |c| forcelab_tests::max_abs_diff(&plant_free_fall(&model, &q0, c), &reference);
    let explicit = error(forcelab_plant::Coriolis::Explicit);
    let midpoint = error(forcelab_plant::Coriolis::Midpoint);
    println!(
        "0.3 s free fall against RK4: explicit {explicit:.3e} rad, midpoint {midpoint:.3e} rad"
    );
    // Measured over 1 s (bench/second_order): 5.8e-3 rad explicit, 3.8e-7 rad midpoint.
    assert!(
        midpoint < 1e-5 && midpoint < 0.01 * explicit,
        "midpoint {midpoint:.3e} rad against explicit {explicit:.3e} rad"
    );
}
