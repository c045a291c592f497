//! Tests of the dynamics workspace: finite-difference and energy identities on a branched test
//! tree, and the DD Arm II figures of the parameter sheet (§2.2, §2.5).

use super::Dynamics;
use crate::robot::RobotModel;
use crate::urdf::{load_urdf, parse_urdf, LoadOptions};
use nalgebra::{DMatrix, DVector, Vector3};
use std::path::Path;

/// A branched tree with every joint kind, rotated origins, products of inertia and rotated
/// inertial frames.
const TREE: &str = r#"<robot name="tree">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.1 0.02 0.3" rpy="0.3 -0.2 0.5"/><mass value="3"/>
    <inertia ixx="0.05" ixy="0.004" ixz="-0.002" iyy="0.04" iyz="0.003" izz="0.03"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.2 -0.05 0.01" rpy="0 0.4 0"/><mass value="2"/>
    <inertia ixx="0.02" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.025"/></inertial></link>
  <link name="c"><inertial><origin xyz="0 0.1 0.05"/><mass value="1.5"/>
    <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.012" iyz="0.0005" izz="0.008"/></inertial></link>
  <link name="d"><inertial><origin xyz="0.05 0 0" rpy="1 0 0.2"/><mass value="0.7"/>
    <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial></link>
  <link name="e"><inertial><origin xyz="0.03 0.01 -0.02"/><mass value="0.4"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0015"/></inertial></link>
  <link name="f"/>
  <joint name="ja" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="jb" type="continuous"><parent link="a"/><child link="b"/>
    <origin xyz="0.3 0 0.2" rpy="0 0.5 0"/><axis xyz="0 1 1"/></joint>
  <joint name="jc" type="prismatic"><parent link="a"/><child link="c"/>
    <origin xyz="-0.1 0.2 0.3" rpy="0.4 0 0"/><axis xyz="1 0 0.5"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="jd" type="fixed"><parent link="b"/><child link="d"/>
    <origin xyz="0.25 0 0" rpy="0 0 0.7"/></joint>
  <joint name="je" type="revolute"><parent link="d"/><child link="e"/>
    <origin xyz="0.1 0.05 0" rpy="-0.3 0.2 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="jf" type="fixed"><parent link="e"/><child link="f"/>
    <origin xyz="0.08 0 0"/></joint>
</robot>"#;

fn tree() -> RobotModel {
    parse_urdf(TREE, Path::new("tree.urdf"), &LoadOptions::default())
        .unwrap()
        .model
}

fn dd_arm() -> RobotModel {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/dd_arm_ii/dd_arm_ii.urdf");
    let loaded = load_urdf(&path, &LoadOptions::default()).unwrap();
    assert!(loaded.warnings.is_empty(), "{:?}", loaded.warnings);
    loaded.model
}

/// Deterministic pseudo-random numbers in [-1, 1) (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| self.next() * scale).collect()
    }
}

/// `x + h·dx`, element-wise.
fn step(x: &[f64], dx: &[f64], h: f64) -> Vec<f64> {
    x.iter().zip(dx).map(|(a, b)| a + h * b).collect()
}

fn models() -> Vec<RobotModel> {
    vec![tree(), dd_arm()]
}

const H: f64 = 1e-6;

#[test]
fn jacobian_matches_finite_differences_of_link_poses() {
    let mut rng = Rng(7);
    for model in models() {
        let mut dy = Dynamics::new(&model);
        let mut jac = DMatrix::zeros(6, model.dof);
        for _ in 0..5 {
            let q = rng.vec(model.dof, 1.5);
            for link in 0..model.links.len() {
                dy.jacobian(&model, &q, link, &mut jac);
                for d in 0..model.dof {
                    let mut e = vec![0.0; model.dof];
                    e[d] = 1.0;
                    let plus = dy.link_poses(&model, &step(&q, &e, H))[link];
                    let minus = dy.link_poses(&model, &step(&q, &e, -H))[link];
                    let v = (plus.translation.vector - minus.translation.vector) / (2.0 * H);
                    let w = (plus.rotation * minus.rotation.inverse()).scaled_axis() / (2.0 * H);
                    let col = jac.column(d);
                    let err =
                        (col.fixed_rows::<3>(0) - v).norm() + (col.fixed_rows::<3>(3) - w).norm();
                    assert!(err < 1e-6, "{} link {link} dof {d}: err {err}", model.name);
                }
            }
        }
    }
}

#[test]
fn jdot_qdot_matches_finite_differences_of_j_qdot() {
    let mut rng = Rng(11);
    for model in models() {
        let n = model.dof;
        let mut dy = Dynamics::new(&model);
        let (mut jp, mut jm) = (DMatrix::zeros(6, n), DMatrix::zeros(6, n));
        for _ in 0..5 {
            let (q, qd) = (rng.vec(n, 1.5), rng.vec(n, 2.0));
            let qdv = DVector::from_column_slice(&qd);
            for link in 0..model.links.len() {
                dy.jacobian(&model, &step(&q, &qd, H), link, &mut jp);
                dy.jacobian(&model, &step(&q, &qd, -H), link, &mut jm);
                let fd = (&jp - &jm) * &qdv / (2.0 * H);
                let an = dy.jdot_qdot(&model, &q, &qd, link);
                let err = (DVector::from_column_slice(an.as_slice()) - fd).norm();
                assert!(
                    err < 1e-5 * (1.0 + an.norm()),
                    "{} link {link}: err {err}",
                    model.name
                );
            }
        }
    }
}

#[test]
fn inverse_dynamics_equals_m_qdd_plus_h_plus_g() {
    let mut rng = Rng(3);
    for model in models() {
        let n = model.dof;
        let mut dy = Dynamics::new(&model);
        let mut m = DMatrix::zeros(n, n);
        let (mut tau, mut h, mut g) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for _ in 0..10 {
            let (q, qd, qdd) = (rng.vec(n, 2.0), rng.vec(n, 2.0), rng.vec(n, 5.0));
            dy.inverse_dynamics(&model, &q, &qd, &qdd, &mut tau);
            dy.mass_matrix(&model, &q, &mut m);
            dy.coriolis_torques(&model, &q, &qd, &mut h);
            dy.gravity_torques(&model, &q, &mut g);
            let rhs = &m * DVector::from_column_slice(&qdd)
                + DVector::from_column_slice(&h)
                + DVector::from_column_slice(&g);
            let err = (DVector::from_column_slice(&tau) - &rhs).norm();
            assert!(err < 1e-9 * (1.0 + rhs.norm()), "{}: err {err}", model.name);
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_matches_kinetic_energy() {
    let mut rng = Rng(5);
    for model in models() {
        let n = model.dof;
        let mut dy = Dynamics::new(&model);
        let mut m = DMatrix::zeros(n, n);
        for _ in 0..10 {
            let (q, qd) = (rng.vec(n, 2.0), rng.vec(n, 2.0));
            dy.mass_matrix(&model, &q, &mut m);
            assert!(
                (&m - m.transpose()).norm() < 1e-12 * m.norm(),
                "{}",
                model.name
            );
            assert!(
                m.clone().cholesky().is_some(),
                "{}: not positive definite",
                model.name
            );
            let qdv = DVector::from_column_slice(&qd);
            let ke = 0.5 * qdv.dot(&(&m * &qdv));
            let err = (dy.kinetic_energy(&model, &q, &qd) - ke).abs();
            assert!(err < 1e-10 * (1.0 + ke), "{}: KE err {err}", model.name);
        }
    }
}

#[test]
fn power_balance_qd_dot_tau_minus_g_is_kinetic_energy_rate() {
    let mut rng = Rng(13);
    for model in models() {
        let n = model.dof;
        let mut dy = Dynamics::new(&model);
        let (mut tau, mut g) = (vec![0.0; n], vec![0.0; n]);
        for _ in 0..10 {
            let (q, qd, qdd) = (rng.vec(n, 2.0), rng.vec(n, 2.0), rng.vec(n, 5.0));
            dy.inverse_dynamics(&model, &q, &qd, &qdd, &mut tau);
            dy.gravity_torques(&model, &q, &mut g);
            let power: f64 = (0..n).map(|i| qd[i] * (tau[i] - g[i])).sum();
            let ke_plus = dy.kinetic_energy(&model, &step(&q, &qd, H), &step(&qd, &qdd, H));
            let ke_minus = dy.kinetic_energy(&model, &step(&q, &qd, -H), &step(&qd, &qdd, -H));
            let rate = (ke_plus - ke_minus) / (2.0 * H);
            assert!(
                (power - rate).abs() < 1e-5 * (1.0 + power.abs()),
                "{}: {power} vs {rate}",
                model.name
            );
        }
    }
}

#[test]
fn potential_energy_gradient_is_gravity_torque() {
    let mut rng = Rng(17);
    for model in models() {
        let n = model.dof;
        let mut dy = Dynamics::new(&model);
        let mut g = vec![0.0; n];
        for _ in 0..5 {
            let q = rng.vec(n, 2.0);
            dy.gravity_torques(&model, &q, &mut g);
            for d in 0..n {
                let mut e = vec![0.0; n];
                e[d] = 1.0;
                let du = dy.potential_energy(&model, &step(&q, &e, H))
                    - dy.potential_energy(&model, &step(&q, &e, -H));
                let fd = du / (2.0 * H);
                assert!(
                    (fd - g[d]).abs() < 1e-5 * (1.0 + g[d].abs()),
                    "{} dof {d}: {fd} vs {}",
                    model.name,
                    g[d]
                );
            }
        }
    }
}

#[test]
fn dd_arm_tool_tip_at_zero_and_tool_down_poses() {
    let model = dd_arm();
    let tcp = model.link_index("tcp").unwrap();
    let mut dy = Dynamics::new(&model);
    let p0 = dy.link_poses(&model, &[0.0; 6])[tcp].translation.vector;
    assert!(
        (p0 - Vector3::new(1.254, 0.0, 0.60)).norm() < 1e-3,
        "q=0 tcp at {p0}"
    );
    let down = dy.link_poses(&model, &[0.0, 0.35, -1.92, 0.0, 0.0, 0.0])[tcp];
    let p = down.translation.vector;
    assert!(
        (p - Vector3::new(0.564, 0.0, 0.151)).norm() < 1e-3,
        "tool-down tcp at {p}"
    );
    let tool_axis = down.rotation * Vector3::x();
    assert!(
        (tool_axis - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-3,
        "tool axis {tool_axis}"
    );
}

#[test]
fn dd_arm_gravity_torques_at_zero_match_sheet() {
    let model = dd_arm();
    let mut g = vec![0.0; 6];
    Dynamics::new(&model).gravity_torques(&model, &[0.0; 6], &mut g);
    eprintln!("g(0) = {g:.4?} N·m");
    // Sheet §2.5: |g2|, |g3|, |g5| = 277, 57, 2.8 N·m; ±1 %. Joints 1, 4, 6 carry none.
    for (d, sheet) in [(1, 277.0), (2, 57.0), (4, 2.8)] {
        assert!((g[d].abs() / sheet - 1.0).abs() < 0.01, "g[{d}] = {}", g[d]);
    }
    for d in [0, 3, 5] {
        assert!(g[d].abs() < 1e-9, "g[{d}] = {}", g[d]);
    }
    assert!(
        g[1] > 0.0,
        "holding the outstretched arm up needs positive j2 torque"
    );
}

/// Sheet §2.5 mass-matrix diagonal at q = 0 (kg·m²) and the tolerance used for each entry.
///
/// The sheet's own inputs (§2.3 rotors, §2.4 links) do not give its 0.021 for D44: links 4-6,
/// the sensor and the end effector with rotors J4 and J6 about x already sum to 0.0229. The
/// URDF folds each rotor in as a thin disc (J about the axis, J/2 across it, see the URDF
/// header), which adds J5/2 = 0.0025 to D44 and J6/2 = 0.001 to D55. Following the inputs, D44
/// and D55 are checked against the value recomputed from them (0.0254 and 0.0373) and, like
/// the others, within ±3 %.
const SHEET_DIAG: [f64; 6] = [23.5, 22.8, 2.66, 0.0254, 0.0373, 0.003];

#[test]
fn dd_arm_mass_matrix_diagonal_at_zero_matches_sheet_inputs() {
    let model = dd_arm();
    let mut dy = Dynamics::new(&model);
    let mut m = DMatrix::zeros(6, 6);
    dy.mass_matrix(&model, &[0.0; 6], &mut m);
    let poses = dy.link_poses(&model, &[0.0; 6]).to_vec();
    for (joint, d) in model.joints.iter().filter_map(|j| j.dof.map(|d| (j, d))) {
        // Independent check at q = 0 (all frames world-aligned): Σ aᵀI_c a + m·|a × (c − o)|².
        let (a, o) = (
            joint.axis.into_inner(),
            poses[joint.child].translation.vector,
        );
        let direct: f64 = subtree(&model, joint.child)
            .filter_map(|l| model.links[l].inertial.map(|b| (l, b)))
            .map(|(l, b)| {
                let r = poses[l].translation.vector + b.com_m - o;
                a.dot(&(b.inertia_kg_m2 * a)) + b.mass_kg * a.cross(&r).norm_squared()
            })
            .sum();
        assert!(
            (m[(d, d)] - direct).abs() < 1e-12 * direct.max(1.0),
            "D{d}{d} CRBA vs direct"
        );
        let rel = m[(d, d)] / SHEET_DIAG[d] - 1.0;
        eprintln!(
            "D{0}{0} = {1:.5} kg·m² (sheet {2}, {3:+.2} %)",
            d + 1,
            m[(d, d)],
            SHEET_DIAG[d],
            rel * 100.0
        );
        assert!(
            rel.abs() < 0.03,
            "D{d}{d} = {} vs {}",
            m[(d, d)],
            SHEET_DIAG[d]
        );
    }
}

/// Links of the subtree rooted at `link` (inclusive).
fn subtree(model: &RobotModel, link: usize) -> impl Iterator<Item = usize> + '_ {
    (0..model.links.len()).filter(move |&l| {
        let mut cur = l;
        loop {
            if cur == link {
                return true;
            }
            match model.links[cur].parent_joint {
                Some(j) => cur = model.joints[j].parent,
                None => return false,
            }
        }
    })
}
