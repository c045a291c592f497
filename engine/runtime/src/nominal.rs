//! The controller's nominal model: a clone of the true model with the scene's `[model_error]`
//! applied (Volpe & Khosla §6: the nominal kinematics and mass properties the host computes
//! with are not those of the arm). The plant keeps the true model.
//!
//! What each key does to the clone, in this order:
//! - `joint_origin_rpy_rad.<joint> = [r, p, y]`: the joint's origin becomes
//!   `origin · R(r, p, y)`, an extra rotation about the joint frame's own x, y, z axes (URDF rpy
//!   convention, R = Rz(y)·Ry(p)·Rx(r)); the joint axis turns with the frame, and so does the
//!   whole subtree below it.
//! - `joint_origin_xyz_m.<joint> = [x, y, z]`: added to the origin's translation (parent frame).
//! - `mass_scale`, `inertia_scale`: multiply every link's mass and inertia tensor.
//! - `link_mass_kg.<link> = m`: that link's mass becomes m and its inertia tensor is scaled by
//!   m / (its mass after `mass_scale`), as if the link's density changed; its centre of mass
//!   stays.
//!
//! # The DH α₁ of the DD Arm II
//! In `robots/dd_arm_ii/dd_arm_ii.urdf`, joint `j1` turns about z and joint `j2` about −y of
//! its origin frame; α₁, the twist from axis 1 to axis 2 about their common normal x₁, is the
//! 90° between them. A roll of `j2`'s origin (about its x axis, which is x₁ at any j1) tilts
//! axis 2 and so changes α₁ by the roll: the paper's 1° error in α₁ is
//! `joint_origin_rpy_rad = { j2 = [0.01745, 0.0, 0.0] }`.

use crate::error::RunError;
use forcelab_model::RobotModel;
use forcelab_scene::{ModelErrorSpec, Scene};
use nalgebra::{Translation3, UnitQuaternion, Vector3};
use std::collections::BTreeMap;

/// The `[model_error]` table's name.
const TABLE: &str = "model_error";

/// The nominal model of `scene`: `model` itself without `[model_error]`, else a modified clone.
pub fn nominal_model(scene: &Scene, model: &RobotModel) -> Result<RobotModel, RunError> {
    match &scene.model_error {
        None => Ok(model.clone()),
        Some(spec) => apply_model_error(model, spec).map_err(|e| e.into_run_error(scene)),
    }
}

/// A name of `[model_error]` that the robot does not have.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownName {
    /// The key of `[model_error]` it appears under (`joint_origin_rpy_rad`, `link_mass_kg`...).
    pub key: &'static str,
    /// The name.
    pub name: String,
    /// What is wrong, with the names the robot has.
    pub message: String,
}

impl UnknownName {
    /// The scene error at the name (`model_error.<key>.<name>`), located where the scene
    /// reader found it.
    fn into_run_error(self, scene: &Scene) -> RunError {
        let key_path = format!("{TABLE}.{}.{}", self.key, self.name);
        RunError::Scene(scene.error_at(&key_path, self.message))
    }
}

/// Applies `spec` to a clone of `model` (see the module docs for what each key does).
pub fn apply_model_error(
    model: &RobotModel,
    spec: &ModelErrorSpec,
) -> Result<RobotModel, UnknownName> {
    let mut nominal = model.clone();
    rotate_origins(&mut nominal, &spec.joint_origin_rpy_rad)?;
    shift_origins(&mut nominal, &spec.joint_origin_xyz_m)?;
    scale_masses(&mut nominal, spec.mass_scale, spec.inertia_scale);
    replace_masses(&mut nominal, &spec.link_mass_kg)?;
    Ok(nominal)
}

fn joint_of(model: &RobotModel, key: &'static str, name: &str) -> Result<usize, UnknownName> {
    model.joint_index(name).ok_or_else(|| UnknownName {
        key,
        name: name.to_string(),
        message: format!(
            "the robot has no joint `{name}` (joints: {})",
            model
                .joints
                .iter()
                .map(|j| j.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    })
}

fn rotate_origins(
    model: &mut RobotModel,
    rpy: &BTreeMap<String, [f64; 3]>,
) -> Result<(), UnknownName> {
    for (name, [r, p, y]) in rpy {
        let j = joint_of(model, "joint_origin_rpy_rad", name)?;
        let origin = &mut model.joints[j].origin;
        origin.rotation *= UnitQuaternion::from_euler_angles(*r, *p, *y);
    }
    Ok(())
}

fn shift_origins(
    model: &mut RobotModel,
    xyz: &BTreeMap<String, [f64; 3]>,
) -> Result<(), UnknownName> {
    for (name, d) in xyz {
        let j = joint_of(model, "joint_origin_xyz_m", name)?;
        let origin = &mut model.joints[j].origin;
        origin.translation = Translation3::from(origin.translation.vector + Vector3::from(*d));
    }
    Ok(())
}

fn scale_masses(model: &mut RobotModel, mass_scale: f64, inertia_scale: f64) {
    for inertial in model.links.iter_mut().filter_map(|l| l.inertial.as_mut()) {
        inertial.mass_kg *= mass_scale;
        inertial.inertia_kg_m2 *= inertia_scale;
    }
}

fn replace_masses(
    model: &mut RobotModel,
    masses: &BTreeMap<String, f64>,
) -> Result<(), UnknownName> {
    for (name, mass_kg) in masses {
        let unknown = |message: String| UnknownName {
            key: "link_mass_kg",
            name: name.clone(),
            message,
        };
        let link = model.link_index(name).ok_or_else(|| {
            unknown(format!(
                "the robot has no link `{name}` (links: {})",
                model
                    .links
                    .iter()
                    .map(|l| l.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ))
        })?;
        let inertial = model.links[link].inertial.as_mut().ok_or_else(|| {
            unknown(format!(
                "link `{name}` is massless in the URDF (no <inertial>): there is no mass to replace"
            ))
        })?;
        inertial.inertia_kg_m2 *= mass_kg / inertial.mass_kg;
        inertial.mass_kg = *mass_kg;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use forcelab_model::{load_urdf, Dynamics, LoadOptions};
    use std::path::Path;

    fn dd_arm() -> RobotModel {
        let path =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../robots/dd_arm_ii/dd_arm_ii.urdf");
        load_urdf(&path, &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{e}"))
            .model
    }

    fn spec() -> ModelErrorSpec {
        ModelErrorSpec {
            joint_origin_rpy_rad: BTreeMap::new(),
            joint_origin_xyz_m: BTreeMap::new(),
            mass_scale: 1.0,
            inertia_scale: 1.0,
            link_mass_kg: BTreeMap::new(),
        }
    }

    fn axis_world(model: &RobotModel, joint: &str, q: &[f64]) -> Vector3<f64> {
        let j = &model.joints[model.joint_index(joint).expect("joint")];
        let mut dynamics = Dynamics::new(model);
        let poses = dynamics.link_poses(model, q);
        poses[j.child].rotation * j.axis.into_inner()
    }

    #[test]
    fn a_roll_of_j2_changes_alpha_1_by_the_roll() {
        // α₁ = angle between axis 1 and axis 2: 90° in the URDF, 90° ± 1° with the error, at
        // any j1 (to 1e-12 rad).
        let model = dd_arm();
        let mut s = spec();
        s.joint_origin_rpy_rad
            .insert("j2".into(), [1f64.to_radians(), 0.0, 0.0]);
        let nominal = apply_model_error(&model, &s).expect("applies");
        for q1 in [0.0, 0.7, -1.3] {
            let q = [q1, 0.2, -0.4, 0.1, 0.3, 0.0];
            let alpha = |m: &RobotModel| {
                axis_world(m, "j1", &q)
                    .angle(&axis_world(m, "j2", &q))
                    .to_degrees()
            };
            assert!((alpha(&model) - 90.0).abs() < 1e-9);
            assert!(((alpha(&nominal) - 90.0).abs() - 1.0).abs() < 1e-9);
        }
        // The true model is untouched.
        assert_eq!(model.joints[1].origin, dd_arm().joints[1].origin);
    }

    #[test]
    fn translations_and_masses_are_applied() {
        let model = dd_arm();
        let mut s = spec();
        s.joint_origin_xyz_m
            .insert("tcp".into(), [0.01, 0.0, -0.002]);
        s.mass_scale = 1.1;
        s.inertia_scale = 0.9;
        s.link_mass_kg.insert("end_effector".into(), 0.8);
        let nominal = apply_model_error(&model, &s).expect("applies");
        let tcp = model.joint_index("tcp").expect("tcp");
        let shift = nominal.joints[tcp].origin.translation.vector
            - model.joints[tcp].origin.translation.vector;
        assert!((shift - Vector3::new(0.01, 0.0, -0.002)).norm() < 1e-15);
        let inertial = |m: &RobotModel, name: &str| {
            m.links[m.link_index(name).expect("link")]
                .inertial
                .expect("inertial")
        };
        let (a, b) = (inertial(&model, "link2"), inertial(&nominal, "link2"));
        assert!((b.mass_kg - 1.1 * a.mass_kg).abs() < 1e-12);
        assert!((b.inertia_kg_m2 - a.inertia_kg_m2 * 0.9).norm() < 1e-12);
        let (a, b) = (
            inertial(&model, "end_effector"),
            inertial(&nominal, "end_effector"),
        );
        assert_eq!(b.mass_kg, 0.8);
        let expected = a.inertia_kg_m2 * 0.9 * (0.8 / (0.57 * 1.1));
        assert!((b.inertia_kg_m2 - expected).norm() < 1e-15);
        assert_eq!(b.com_m, a.com_m);
    }

    #[test]
    fn unknown_names_are_reported_with_their_key() {
        let model = dd_arm();
        let mut s = spec();
        s.joint_origin_rpy_rad.insert("j9".into(), [0.0; 3]);
        let e = apply_model_error(&model, &s).expect_err("j9");
        assert_eq!((e.key, e.name.as_str()), ("joint_origin_rpy_rad", "j9"));
        assert!(e.message.contains("j2"), "{}", e.message);
        let mut s = spec();
        s.link_mass_kg.insert("tcp".into(), 0.1);
        let e = apply_model_error(&model, &s).expect_err("tcp is massless");
        assert!(e.message.contains("massless"), "{}", e.message);
        let mut s = spec();
        s.joint_origin_xyz_m.insert("nope".into(), [0.0; 3]);
        assert_eq!(
            apply_model_error(&model, &s).expect_err("nope").key,
            "joint_origin_xyz_m"
        );
    }

    #[test]
    fn the_error_names_the_line_of_the_name() {
        let text = "name = \"x\"\nduration_s = 1.0\n[timing]\ncontrol_rate_hz = 100.0\n\
                    [robot]\nurdf = \"r.urdf\"\n[controller]\nplugin = \"p\"\n\
                    [model_error.link_mass_kg]\nlink2 = 3.0\nj9 = 1.0\n";
        let scene = forcelab_scene::parse_scene(text, Path::new("x.toml")).expect("scene");
        let e = nominal_model(&scene, &dd_arm()).expect_err("j9 is no link");
        let RunError::Scene(e) = e else {
            panic!("expected a scene error, got {e}");
        };
        assert_eq!(
            (e.line, e.key_path.as_str()),
            (11, "model_error.link_mass_kg.j9")
        );
        assert!(e.message.contains("no link `j9`"), "{}", e.message);
    }
}
