//! `<mimic>` couplings in the plant (`tests/fixtures/mimic/arm_gripper.urdf`: a shoulder
//! carrying two fingers, `finger_right_joint` mimicking `finger_left_joint`): the coupling
//! holds while the arm swings under gravity, energy is kept, and the follower's reaction
//! reaches the leader as the model's reduced dynamics say.

use forcelab_model::{parse_urdf, Dynamics, LoadOptions, RobotModel};
use forcelab_plant::{Plant, PlantConfig};
use nalgebra::{DMatrix, DVector, Vector3};
use std::path::PathBuf;

fn fixture() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/mimic/arm_gripper.urdf")
}

/// The fixture, with its `<mimic>` attributes replaced by `multiplier` and `offset`.
fn model(multiplier: f64, offset: f64) -> RobotModel {
    let text = std::fs::read_to_string(fixture())
        .expect("fixture")
        .replace(
            r#"multiplier="1" offset="0""#,
            &format!(r#"multiplier="{multiplier}" offset="{offset}""#),
        );
    let loaded = parse_urdf(&text, &fixture(), &LoadOptions::default()).expect("loads");
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    loaded.model
}

fn config(q: [f64; 2], dt_s: f64) -> PlantConfig {
    PlantConfig {
        dt_s,
        substeps: forcelab_plant::DEFAULT_SUBSTEPS,
        solver_iterations: forcelab_plant::DEFAULT_SOLVER_ITERATIONS,
        coriolis: forcelab_plant::Coriolis::Explicit,
        springs: forcelab_plant::SpringIntegration::Auto,
        impact: None,
        gravity_m_s2: Vector3::new(0.0, 0.0, -9.81),
        initial_q: q.to_vec(),
        initial_qd: vec![0.0; 2],
        joint_dynamics: false,
        damping_scale: 1.0,
        friction_scale: 1.0,
        sensor: None,
        contact_links: vec![],
        environment: None,
        objects: Vec::new(),
        attachments: Vec::new(),
    }
}

#[test]
fn the_follower_tracks_its_leader_while_the_arm_swings_under_gravity() {
    // A symmetric gripper (the fixture as written) and a geared one (q_r = 2·q_l − 15 mm)
    // whose fingers' weights load the leader; neither reaches a joint limit (a limit stop
    // would take energy out).
    for (m, o) in [(1.0, 0.0), (2.0, -0.015)] {
        swing(m, o);
    }
}

fn swing(m: f64, o: f64) {
    let model = model(m, o);
    assert_eq!(model.dof, 2);
    let dt_s = 1e-4;
    // Released at 1.2 rad, the arm swings through hanging (π/2) to about 1.94 rad, inside its
    // ±2 rad limits; the fingers ride at 20 mm with gravity and the swing loading their axes.
    let mut plant = Plant::new(&model, &config([1.2, 0.02], dt_s)).expect("plant");
    assert_eq!(plant.dof(), 2);
    let energy = |p: &Plant| p.kinetic_energy_j() + p.potential_energy_j();
    // Rapier fills in the bodies' mass properties at the first step: the energy is read from
    // there on (the arm has barely moved, 1e-7 rad).
    plant.step();
    let e0 = energy(&plant);
    let swing_j = e0 - energy_at_rest(&model);
    let (mut q, mut follower) = ([0.0; 2], [0.0; 1]);
    let (mut worst, mut drift, mut q_min, mut q_max) = (0.0f64, 0.0f64, f64::MAX, f64::MIN);
    let (mut f_min, mut f_max) = (f64::MAX, f64::MIN);
    for _ in 0..5000 {
        plant.step();
        plant.joint_positions(&mut q);
        plant.mimic_positions(&mut follower);
        worst = worst.max((follower[0] - (m * q[1] + o)).abs());
        drift = drift.max((energy(&plant) - e0).abs());
        (q_min, q_max) = (q_min.min(q[0]), q_max.max(q[0]));
        (f_min, f_max) = (f_min.min(follower[0]), f_max.max(follower[0]));
    }
    println!(
        "q_f = {m}·q_l + {o}, arm swing 0.5 s: shoulder {q_min:.3}..{q_max:.3} rad, follower {f_min:.5}..{f_max:.5} m, max |q_f − (m·q_l + o)| = {worst:.3e} m, max |ΔE| = {drift:.3e} J of swing energy {swing_j:.3} J",
    );
    assert!(
        q_max > 1.8 && q_min < 1.25,
        "the arm must swing: {q_min}..{q_max}"
    );
    assert!(
        f_max - f_min > 1e-3,
        "the fingers must slide: {f_min}..{f_max}"
    );
    assert!(worst < 1e-6, "the coupling drifts by {worst:.3e} m");
    assert!(
        drift < 1e-3 * swing_j,
        "energy drift {drift:.3e} J of {swing_j:.3e} J"
    );
}

/// Potential energy of the fixture hanging at rest (shoulder at π/2, fingers at 20 mm), J.
fn energy_at_rest(model: &RobotModel) -> f64 {
    let mut plant =
        Plant::new(model, &config([std::f64::consts::FRAC_PI_2, 0.02], 1e-4)).expect("plant");
    plant.step();
    plant.potential_energy_j()
}

#[test]
fn the_followers_reaction_reaches_the_leader_as_the_reduced_dynamics_say() {
    // With q_r = 0.5·q_l + 0.01 the two fingers' weights no longer cancel on the leader's
    // coordinate: from rest, q̈ = −M_r⁻¹·g_r with the reduced M_r = GᵀMG, g_r = Gᵀg. A plant
    // that held the follower without loading the leader would accelerate the leader as if
    // the follower were massless.
    let model = model(0.5, 0.01);
    let q0 = [0.3, 0.02];
    let dt_s = 1e-5;
    let mut plant = Plant::new(&model, &config(q0, dt_s)).unwrap();
    plant.step();
    let mut qd = [0.0; 2];
    plant.joint_velocities(&mut qd);
    let mut dynamics = Dynamics::new(&model);
    let mut mass = DMatrix::zeros(2, 2);
    dynamics.mass_matrix(&model, &q0, &mut mass);
    let mut g = [0.0; 2];
    dynamics.gravity_torques(&model, &q0, &mut g);
    let qdd = -mass.lu().solve(&DVector::from_column_slice(&g)).unwrap();
    for d in 0..2 {
        let measured = qd[d] / dt_s;
        let relative = (measured - qdd[d]).abs() / qdd[d].abs();
        println!(
            "dof {d}: q̈ plant {measured:.6}, reduced model {:.6}, relative difference {relative:.1e}",
            qdd[d]
        );
        assert!(
            (measured - qdd[d]).abs() < 1e-6 * qdd[d].abs().max(1.0),
            "dof {d}: plant {measured} vs model {}",
            qdd[d]
        );
    }
    let mut follower_qd = [0.0; 1];
    plant.mimic_velocities(&mut follower_qd);
    assert!(
        (follower_qd[0] - 0.5 * qd[1]).abs() < 1e-9,
        "{follower_qd:?} vs {qd:?}"
    );
}
