use super::*;
use crate::processor::CostTable;
use forcelab_model::{load_urdf, LoadOptions};
use std::path::Path;

fn kernels() -> RoutineKernels {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/dd_arm_ii/dd_arm_ii.urdf");
    let model = load_urdf(&path, &LoadOptions::default())
        .expect("DD Arm II loads")
        .model;
    RoutineKernels::new(model, "tcp", "end_effector", KernelGains::default()).expect("6 dof")
}

fn pose() -> [f64; 6] {
    [0.1, 0.35, -1.2, 0.2, 0.6, -0.3]
}

#[test]
fn names_match_the_cost_table() {
    let table = CostTable::default();
    let table_names: Vec<&str> = table.names().collect();
    assert_eq!(all_routine_names(), table_names.as_slice());
    for r in Routine::ALL {
        assert_eq!(Routine::from_name(r.name()), Ok(r));
    }
    assert!(Routine::from_name("nope").is_err());
}

#[test]
fn every_routine_runs_and_gives_finite_torques() {
    let mut k = kernels();
    k.state_mut().q = pose();
    k.state_mut().qd = [0.1, -0.2, 0.3, 0.0, 0.1, 0.2];
    for r in Routine::ALL {
        let tau = *k.run(r);
        assert!(tau.iter().all(|t| t.is_finite()), "{}: {tau:?}", r.name());
    }
}

#[test]
fn xg_at_the_commanded_pose_is_gravity_compensation() {
    // With x_c = F(θ) and no motion, eq. 25 + 9 reduces to g(θ) (to 1e-9 N·m).
    let mut k = kernels();
    k.state_mut().q = pose();
    k.run(Routine::Fkj);
    let x = k.x_m;
    k.state_mut().x_c = x;
    let tau = *k.run(Routine::Xg);
    let g = *k.gravity();
    assert!(
        tau.iter().zip(&g).all(|(a, b)| (a - b).abs() < 1e-9),
        "{tau:?} vs {g:?}"
    );
    assert!(g[1].abs() > 50.0, "shoulder carries the arm: {g:?}");
}

#[test]
fn fkjij_inverts_the_jacobian() {
    let mut k = kernels();
    k.state_mut().q = pose();
    k.run(Routine::Fkjij);
    let (j, ji) = k.jacobians();
    let err = (j * ji - Matrix6::identity()).abs().max();
    assert!(err < 1e-9, "|J·J⁻¹ − I| = {err}");
}

#[test]
fn impct_at_rest_follows_eq_20() {
    // No pose error, no motion: eq. 20 is τ = D·J⁻¹(−ΛM⁻¹·f_m) + g + Jᵀf_m, checked against an
    // independent mass matrix to 1e-6 N·m; invdynamics with θ̈ = 0 equals g(θ) to 1e-9.
    let mut k = kernels();
    k.state_mut().q = pose();
    k.run(Routine::Fkj);
    let x = k.x_m;
    k.state_mut().x_c = x;
    k.run(Routine::Gravcomp);
    let g = nalgebra::Vector6::from_column_slice(k.gravity());
    k.run(Routine::Invdynamics);
    assert!(
        (nalgebra::Vector6::from_column_slice(k.torques()) - g)
            .abs()
            .max()
            < 1e-9
    );
    let tau = nalgebra::Vector6::from_column_slice(k.run(Routine::Impct));
    let mut dyn_ = Dynamics::new(k.model());
    let mut d = DMatrix::zeros(6, 6);
    dyn_.mass_matrix(k.model(), &pose(), &mut d);
    let d = Matrix6::from_fn(|i, j| d[(i, j)]);
    let (j, ji) = k.jacobians();
    let f = *k.measured_wrench();
    assert!(
        f.norm() > 1.0,
        "zero gauges read minus the tool weight: {f:?}"
    );
    let expect = d * ji * (-f * KernelGains::default().lambda_m_inv) + g + j.transpose() * f;
    assert!((tau - expect).abs().max() < 1e-6, "{tau:?} vs {expect:?}");
}

#[test]
fn to320s_clips_at_the_effort_limits() {
    let mut k = kernels();
    k.state_mut().q_c = [10.0; 6];
    k.run(Routine::Pd);
    let tau = *k.run(Routine::To320s);
    assert_eq!(tau[5], 15.0);
    assert_eq!(tau[0], 660.0);
    assert_eq!(k.saturated_joints(), 6);
}
