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

/// [`TREE`] with `je` following `ja` (`q_je = −0.7·q_ja + 0.2`): the reduced dynamics on a
/// branched tree with the leader and the follower on different branches' depths.
fn tree_mimic() -> RobotModel {
    let text = TREE.replace(
        r#"<axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="jf""#,
        r#"<axis xyz="1 0 0"/><mimic joint="ja" multiplier="-0.7" offset="0.2"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="jf""#,
    );
    let loaded = parse_urdf(&text, Path::new("tree.urdf"), &LoadOptions::default()).unwrap();
    assert_eq!(loaded.warnings.len(), 1, "{:?}", loaded.warnings);
    loaded.model
}

#[test]
fn the_identities_hold_for_the_reduced_dynamics_of_a_mimic_tree() {
    // The finite-difference, energy and power identities of the tests above, on the reduced
    // coordinates (3 of the tree's 4 moving joints).
    let model = tree_mimic();
    assert_eq!(model.dof, 3);
    let mut dyns = Dynamics::new(&model);
    let mut rng = Rng(7);
    for _ in 0..5 {
        let (q, qd, qdd) = (rng.vec(3, 1.5), rng.vec(3, 2.0), rng.vec(3, 3.0));
        // Jacobian against finite differences of the tip pose.
        let tip = model.link_index("f").unwrap();
        let mut jac = DMatrix::zeros(6, 3);
        dyns.jacobian(&model, &q, tip, &mut jac);
        let h = 1e-6;
        for d in 0..3 {
            let mut dq = vec![0.0; 3];
            dq[d] = 1.0;
            let p1 = dyns.link_poses(&model, &step(&q, &dq, h))[tip];
            let p0 = dyns.link_poses(&model, &step(&q, &dq, -h))[tip];
            let v = (p1.translation.vector - p0.translation.vector) / (2.0 * h);
            let w = (p1.rotation * p0.rotation.inverse()).scaled_axis() / (2.0 * h);
            let err = (jac.fixed_view::<3, 1>(0, d) - v).norm()
                + (jac.fixed_view::<3, 1>(3, d) - w).norm();
            assert!(err < 1e-6, "dof {d}: err {err}");
        }
        // τ = M q̈ + h + g, and ½ q̇ᵀ M q̇ = kinetic energy.
        let mut m = DMatrix::zeros(3, 3);
        dyns.mass_matrix(&model, &q, &mut m);
        let (mut tau, mut c, mut g) = (vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]);
        dyns.inverse_dynamics(&model, &q, &qd, &qdd, &mut tau);
        dyns.coriolis_torques(&model, &q, &qd, &mut c);
        dyns.gravity_torques(&model, &q, &mut g);
        let rhs = &m * DVector::from_column_slice(&qdd)
            + DVector::from_column_slice(&c)
            + DVector::from_column_slice(&g);
        let err = (DVector::from_column_slice(&tau) - &rhs).norm();
        assert!(err < 1e-9 * (1.0 + rhs.norm()), "RNEA vs M: err {err}");
        let qd_v = DVector::from_column_slice(&qd);
        let ke = 0.5 * qd_v.dot(&(&m * &qd_v));
        let ke_direct = dyns.kinetic_energy(&model, &q, &qd);
        assert!(
            (ke - ke_direct).abs() < 1e-10 * (1.0 + ke),
            "{ke} vs {ke_direct}"
        );
        // g is the gradient of the potential energy in the reduced coordinates.
        for d in 0..3 {
            let mut dq = vec![0.0; 3];
            dq[d] = 1.0;
            let fd = (dyns.potential_energy(&model, &step(&q, &dq, h))
                - dyns.potential_energy(&model, &step(&q, &dq, -h)))
                / (2.0 * h);
            assert!((fd - g[d]).abs() < 1e-6, "g[{d}] = {} vs {fd}", g[d]);
        }
    }
}

#[test]
fn reduced_dynamics_are_the_projection_gt_m_g_of_the_full_ones() {
    // The same tree without the mimic, evaluated at q_full = G·q + o: M_r = Gᵀ M G,
    // J_r = J G, τ_r = Gᵀ τ(G q + o, G q̇, G q̈).
    let (reduced, full) = (tree_mimic(), tree());
    let je = full.joints[full.joint_index("je").unwrap()].dof.unwrap();
    let ja = full.joints[full.joint_index("ja").unwrap()].dof.unwrap();
    let mut g_map = DMatrix::<f64>::zeros(4, 3);
    for joint in reduced.moving_joints() {
        let (r, f) = (
            joint.dof.unwrap(),
            &full.joints[full.joint_index(&joint.name).unwrap()],
        );
        g_map[(f.dof.unwrap(), r)] = 1.0;
    }
    let ja_r = reduced.joints[reduced.joint_index("ja").unwrap()]
        .dof
        .unwrap();
    g_map[(je, ja_r)] = -0.7;
    let mut offset = DVector::zeros(4);
    offset[je] = 0.2;
    let (mut dr, mut df) = (Dynamics::new(&reduced), Dynamics::new(&full));
    let mut rng = Rng(11);
    let (q, qd, qdd) = (rng.vec(3, 1.5), rng.vec(3, 2.0), rng.vec(3, 3.0));
    let lift = |v: &[f64], o: &DVector<f64>| -> Vec<f64> {
        (&g_map * DVector::from_column_slice(v) + o)
            .iter()
            .copied()
            .collect()
    };
    let zero = DVector::zeros(4);
    let (qf, qdf, qddf) = (lift(&q, &offset), lift(&qd, &zero), lift(&qdd, &zero));
    assert!((qf[je] - (-0.7 * qf[ja] + 0.2)).abs() < 1e-15);
    let (mut mr, mut mf) = (DMatrix::zeros(3, 3), DMatrix::zeros(4, 4));
    dr.mass_matrix(&reduced, &q, &mut mr);
    df.mass_matrix(&full, &qf, &mut mf);
    let err = (&mr - g_map.transpose() * &mf * &g_map).norm();
    assert!(err < 1e-12, "M: err {err}");
    let tip_r = reduced.link_index("f").unwrap();
    let tip_f = full.link_index("f").unwrap();
    let (mut jr, mut jf) = (DMatrix::zeros(6, 3), DMatrix::zeros(6, 4));
    dr.jacobian(&reduced, &q, tip_r, &mut jr);
    df.jacobian(&full, &qf, tip_f, &mut jf);
    let err = (&jr - &jf * &g_map).norm();
    assert!(err < 1e-12, "J: err {err}");
    let (mut tr, mut tf) = (vec![0.0; 3], vec![0.0; 4]);
    dr.inverse_dynamics(&reduced, &q, &qd, &qdd, &mut tr);
    df.inverse_dynamics(&full, &qf, &qdf, &qddf, &mut tf);
    let err = (DVector::from_column_slice(&tr)
        - g_map.transpose() * DVector::from_column_slice(&tf))
    .norm();
    assert!(err < 1e-10, "tau: err {err}");
}

/// A two-link planar arm about y (COMs at c₁, c₂ along x, link 2 at l₁), `j2` following `j1`
/// with multiplier `k` and offset `o`.
fn planar_mimic(k: f64, o: f64) -> RobotModel {
    let text = format!(
        r#"<robot name="planar">
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.15 0 0"/><mass value="1"/>
    <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><mimic joint="j1" multiplier="{k}" offset="{o}"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/></joint>
  <joint name="jt" type="fixed"><parent link="l2"/><child link="tip"/>
    <origin xyz="0.3 0 0"/></joint>
</robot>"#
    );
    parse_urdf(&text, Path::new("planar.urdf"), &LoadOptions::default())
        .unwrap()
        .model
}

#[test]
fn planar_mimic_arm_matches_the_hand_computed_reduced_dynamics() {
    let (k, o) = (0.5, 0.3);
    let model = planar_mimic(k, o);
    assert_eq!(model.dof, 1);
    let (m1, m2, c1, c2, l1, l2, i1, i2) = (2.0, 1.0, 0.2, 0.15, 0.4, 0.3, 0.03, 0.02);
    let g0 = 9.81;
    let q1: f64 = 0.7;
    let q2 = k * q1 + o;
    // Full 2×2 inertia of the planar arm (about y), then Gᵀ M G with G = (1, k).
    let m11 = i1 + i2 + m1 * c1 * c1 + m2 * (l1 * l1 + c2 * c2 + 2.0 * l1 * c2 * q2.cos());
    let m12 = i2 + m2 * (c2 * c2 + l1 * c2 * q2.cos());
    let m22 = i2 + m2 * c2 * c2;
    let m_hand = m11 + 2.0 * k * m12 + k * k * m22;
    let mut dyns = Dynamics::new(&model);
    let mut m = DMatrix::zeros(1, 1);
    dyns.mass_matrix(&model, &[q1], &mut m);
    assert!(
        (m[(0, 0)] - m_hand).abs() < 1e-12,
        "{} vs {m_hand}",
        m[(0, 0)]
    );
    // Rotation about y takes x to (cos q, 0, −sin q): the COM heights are −c₁ sin q₁ and
    // −l₁ sin q₁ − c₂ sin(q₁+q₂); g_r = dV/dq₁ along q₂ = k q₁ + o.
    let s = q1 + q2;
    let g_hand = -g0 * (m1 * c1 * q1.cos() + m2 * l1 * q1.cos() + m2 * c2 * (1.0 + k) * s.cos());
    let mut g = [0.0];
    dyns.gravity_torques(&model, &[q1], &mut g);
    assert!((g[0] - g_hand).abs() < 1e-12, "{} vs {g_hand}", g[0]);
    // Tip Jacobian: d/dq₁ of l₁(cos q₁, 0, −sin q₁) + l₂(cos s, 0, −sin s), ω = (1+k)·ŷ.
    let tip = model.link_index("tip").unwrap();
    let mut jac = DMatrix::zeros(6, 1);
    dyns.jacobian(&model, &[q1], tip, &mut jac);
    let v = Vector3::new(
        -l1 * q1.sin() - (1.0 + k) * l2 * s.sin(),
        0.0,
        -l1 * q1.cos() - (1.0 + k) * l2 * s.cos(),
    );
    let err = (jac.fixed_view::<3, 1>(0, 0) - v).norm()
        + (jac.fixed_view::<3, 1>(3, 0) - Vector3::new(0.0, 1.0 + k, 0.0)).norm();
    assert!(err < 1e-12, "J err {err}: {jac}");
}
