//! forcelab's dynamics of published arms (UR5, Franka Panda, KUKA iiwa; URDFs and meshes in
//! `tests/fixtures/published/`) against Pinocchio's, written by
//! `tests/scripts/published_reference.sh` into each robot's `reference.json`.
//!
//! Tolerance: every entry of a quantity (g, M, τ, a pose's translation and rotation, a
//! Jacobian) at one state agrees within `TOL · max(1, ‖reference‖∞)`, the largest magnitude of
//! that quantity at that state in its own SI unit. Relative to the largest entry rather than to
//! each entry, because small entries (a mass-matrix coupling of 1e-4 kg·m², a torque near zero)
//! are sums of large cancelling terms whose rounding scales with the large terms; absolute below
//! 1 (poses in m, rotations, Jacobians in m/rad), where the rounding of both libraries is
//! ~1e-15 of order-one values. 1e-9 is six orders above that rounding and far below any modelling
//! difference (a mis-rotated inertia or a wrong lever arm shows at 1e-3 and more).

use forcelab_model::{load_urdf, parse_urdf, Dynamics, LoadOptions, RobotModel};
use nalgebra::DMatrix;
use serde_json::Value;
use std::path::{Path, PathBuf};

const TOL: f64 = 1e-9;

/// (fixture directory, URDF file, published URDF file if the fixture's differs from it).
const ROBOTS: [(&str, &str, Option<&str>); 3] = [
    ("ur5", "ur5_robot.urdf", Some("ur5_robot.published.urdf")),
    ("panda", "panda.urdf", Some("panda.published.urdf")),
    ("kuka_iiwa", "model.urdf", None),
];

fn published_dir(robot: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../tests/fixtures/published")
        .join(robot)
}

fn load(robot: &str, file: &str) -> RobotModel {
    let dir = published_dir(robot);
    let opts = LoadOptions {
        package_paths: vec![dir.clone()],
        ..LoadOptions::default()
    };
    load_urdf(&dir.join(file), &opts)
        .unwrap_or_else(|e| panic!("{robot}: {e}"))
        .model
}

/// The model as Pinocchio's reference sees it: Pinocchio builds the URDF without `<mimic>`
/// couplings (the Panda's `panda_finger_joint2` is a joint of its own there), so the `<mimic>`
/// elements are taken out of the text here and every joint has a coordinate. forcelab's coupled
/// (reduced) services are tested in `engine/model/src/dynamics_tests.rs`.
fn load_without_mimic(robot: &str, file: &str) -> RobotModel {
    let dir = published_dir(robot);
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let unmimicked: Vec<&str> = text
        .lines()
        .map(|l| {
            if l.trim_start().starts_with("<mimic") {
                ""
            } else {
                l
            }
        })
        .collect();
    let opts = LoadOptions {
        package_paths: vec![dir.clone()],
        ..LoadOptions::default()
    };
    parse_urdf(&unmimicked.join("\n"), &path, &opts)
        .unwrap_or_else(|e| panic!("{robot}: {e}"))
        .model
}

fn reference(robot: &str) -> Value {
    let path = published_dir(robot).join("reference.json");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path:?}: {e}"))
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("a JSON array")
        .iter()
        .map(|x| x.as_f64().expect("a JSON number"))
        .collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .expect("a JSON array of arrays")
        .iter()
        .map(vector)
        .collect()
}

/// Largest error of one quantity over all states: absolute, and relative to ‖reference‖∞.
#[derive(Default, Clone, Copy)]
struct Worst {
    abs: f64,
    rel: f64,
}

impl Worst {
    /// Compares `ours` with `theirs` (same shape, row-major), panicking beyond the tolerance.
    fn check(&mut self, what: &str, ours: &[f64], theirs: &[f64]) {
        assert_eq!(ours.len(), theirs.len(), "{what}: length");
        let scale = theirs.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        for (k, (a, b)) in ours.iter().zip(theirs).enumerate() {
            let err = (a - b).abs();
            assert!(
                err <= TOL * scale.max(1.0),
                "{what}[{k}]: forcelab {a:e}, Pinocchio {b:e}, error {err:e} (scale {scale:e})"
            );
            self.abs = self.abs.max(err);
            self.rel = self.rel.max(err / scale.max(f64::MIN_POSITIVE));
        }
    }
}

/// For each reference joint (Pinocchio order), the forcelab dof index of the joint of that name.
fn dof_map(model: &RobotModel, names: &[Value]) -> Vec<usize> {
    assert_eq!(names.len(), model.dof, "number of moving joints");
    names
        .iter()
        .map(|n| {
            let name = n.as_str().expect("a joint name");
            let j = model
                .joint_index(name)
                .unwrap_or_else(|| panic!("no joint {name}"));
            model.joints[j]
                .dof
                .unwrap_or_else(|| panic!("{name} is fixed"))
        })
        .collect()
}

/// A reference vector (Pinocchio order) in forcelab's dof order.
fn to_forcelab(map: &[usize], v: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; v.len()];
    for (p, &d) in map.iter().enumerate() {
        out[d] = v[p];
    }
    out
}

/// Compares every quantity of one robot at every reference state; returns the worst errors of
/// g, M, τ, poses and Jacobians.
fn compare(robot: &str, file: &str) -> [Worst; 5] {
    let model = load_without_mimic(robot, file);
    let doc = reference(robot);
    assert_eq!(vector(&doc["gravity_m_s2"]), model.gravity_m_s2.as_slice());
    let map = dof_map(&model, doc["joint_names"].as_array().expect("joint_names"));
    let links: Vec<&str> = doc["links"]
        .as_array()
        .expect("links")
        .iter()
        .map(|l| l.as_str().expect("a link name"))
        .collect();
    assert_eq!(
        links.len(),
        model.links.len(),
        "{robot}: every link has a reference"
    );
    let n = model.dof;
    let mut dynamics = Dynamics::new(&model);
    let (mut tau, mut m, mut jac) = (vec![0.0; n], DMatrix::zeros(n, n), DMatrix::zeros(6, n));
    let mut worst = [Worst::default(); 5];
    let states = doc["states"].as_array().expect("states");
    assert_eq!(states.len(), 12);
    for (s, state) in states.iter().enumerate() {
        let at = |what: &str| format!("{robot} state {s} {what}");
        let q = to_forcelab(&map, &vector(&state["q"]));
        let qd = to_forcelab(&map, &vector(&state["qd"]));
        let qdd = to_forcelab(&map, &vector(&state["qdd"]));
        for joint in model.moving_joints() {
            let v = q[joint.dof.expect("a moving joint")];
            assert!(
                joint.lower < v && v < joint.upper,
                "{}: q outside limits",
                joint.name
            );
        }

        dynamics.gravity_torques(&model, &q, &mut tau);
        let g = to_forcelab(&map, &vector(&state["gravity_torques"]));
        worst[0].check(&at("g"), &tau, &g);

        dynamics.mass_matrix(&model, &q, &mut m);
        let reference = matrix(&state["mass_matrix"]);
        let mut theirs = DMatrix::zeros(n, n);
        for (r, row) in reference.iter().enumerate() {
            for (c, v) in row.iter().enumerate() {
                theirs[(map[r], map[c])] = *v;
            }
        }
        worst[1].check(&at("M"), m.as_slice(), theirs.as_slice());

        dynamics.inverse_dynamics(&model, &q, &qd, &qdd, &mut tau);
        let t = to_forcelab(&map, &vector(&state["inverse_dynamics"]));
        worst[2].check(&at("tau"), &tau, &t);

        let poses = dynamics.link_poses(&model, &q).to_vec();
        for name in &links {
            let l = model
                .link_index(name)
                .unwrap_or_else(|| panic!("no link {name}"));
            let pose = &state["link_poses"][*name];
            let rot = rotation_row_major(&poses[l]);
            let mut ours = poses[l].translation.vector.as_slice().to_vec();
            ours.extend(rot);
            let mut theirs = vector(&pose["translation_m"]);
            theirs.extend(matrix(&pose["rotation"]).concat());
            worst[3].check(&at(&format!("pose of {name}")), &ours, &theirs);

            dynamics.jacobian(&model, &q, l, &mut jac);
            let mut theirs = DMatrix::zeros(6, n);
            for (r, row) in matrix(&state["jacobians"][*name]).iter().enumerate() {
                for (c, v) in row.iter().enumerate() {
                    theirs[(r, map[c])] = *v;
                }
            }
            worst[4].check(
                &at(&format!("J of {name}")),
                jac.as_slice(),
                theirs.as_slice(),
            );
        }
    }
    worst
}

/// Row-major entries of a pose's rotation matrix.
fn rotation_row_major(pose: &nalgebra::Isometry3<f64>) -> Vec<f64> {
    let r = pose.rotation.to_rotation_matrix().into_inner();
    (0..3)
        .flat_map(|i| (0..3).map(move |j| r[(i, j)]))
        .collect()
}

#[test]
fn published_arms_match_pinocchio() {
    for (robot, file, _) in ROBOTS {
        let w = compare(robot, file);
        let names = ["g", "M", "tau", "poses", "J"];
        let line: Vec<String> = names
            .iter()
            .zip(w)
            .map(|(n, w)| format!("{n} abs {:.1e} rel {:.1e}", w.abs, w.rel))
            .collect();
        println!("{robot}: {}", line.join(", "));
        assert!(
            w.iter().all(|w| w.rel.is_finite()),
            "{robot}: errors are finite"
        );
    }
}

#[test]
fn fixtures_differ_from_the_published_urdf_only_in_visual_mesh_filenames() {
    for (robot, file, published) in ROBOTS {
        let Some(published) = published else { continue };
        let read =
            |f: &str| std::fs::read_to_string(published_dir(robot).join(f)).expect("fixture URDF");
        let (ours, theirs) = (read(file), read(published));
        assert_eq!(
            ours.lines().count(),
            theirs.lines().count(),
            "{robot}: line count"
        );
        let mut changed = 0;
        for (a, b) in ours.lines().zip(theirs.lines()) {
            if a != b {
                assert!(
                    b.contains("<mesh filename=")
                        && b.contains("/visual/")
                        && a.contains("/collision/"),
                    "{robot}: unexpected change {b:?} -> {a:?}"
                );
                changed += 1;
            }
        }
        assert!(
            changed > 0,
            "{robot}: the published URDF's visual meshes are redirected"
        );
    }
}

#[test]
fn published_arms_load_with_their_meshes() {
    for (robot, file, _) in ROBOTS {
        let model = load(robot, file);
        let meshes = model
            .links
            .iter()
            .flat_map(|l| l.visuals.iter().chain(&l.collisions))
            .filter(|g| matches!(g.shape, forcelab_model::Shape::Mesh { .. }))
            .count();
        assert!(meshes >= 2 * 7, "{robot}: {meshes} meshes");
    }
}
