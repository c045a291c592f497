//! From a validated scene to what the run needs: the true and nominal robot models, the plant
//! configuration and the controller's view of the robot. Checks everything the scene names
//! against the robot, reporting the scene key and line.

use crate::error::{mismatch, RunError};
use forcelab_model::{parse_urdf, JointKind, LoadOptions, LoadedModel, ModelError, RobotModel};
use forcelab_plant::{EnvironmentConfig, PlantConfig, SensorJointConfig};
use forcelab_scene::Scene;
use forcelab_sdk::{CommandKind, RobotInfo};
use nalgebra::Vector3;
use std::collections::BTreeMap;

/// Everything derived from the scene before the run starts.
#[derive(Debug, Clone)]
pub struct Prepared {
    /// The robot as simulated.
    pub model: RobotModel,
    /// The robot as the controller's model services and the host's conversions know it: the
    /// true model with the scene's `[model_error]` applied (see `scenes/README.md`).
    pub nominal: RobotModel,
    /// Hex SHA-256 of the URDF's bytes, from the one read that the model was parsed from.
    pub urdf_sha256: String,
    /// Warnings from the URDF loader.
    pub warnings: Vec<String>,
    /// Warnings about the scene, each located at its key: springs too stiff for the physics
    /// step (see `MIN_STEPS_PER_PERIOD`).
    pub scene_warnings: Vec<String>,
    /// The plant's configuration.
    pub plant: PlantConfig,
    /// The controller's view of the robot.
    pub robot: RobotInfo,
    /// Reference channel names, in input order.
    pub references: Vec<String>,
    /// Index of the sensor joint's child link (the sensor frame), if any.
    pub sensor_link: Option<usize>,
}

impl Prepared {
    /// Every warning found before the run: the URDF loader's, then the scene's (stiff springs),
    /// each once.
    pub fn all_warnings(&self) -> Vec<String> {
        self.warnings
            .iter()
            .chain(&self.scene_warnings)
            .cloned()
            .collect()
    }
}

/// Reads the URDF once (parsed and hashed from the same bytes) and checks and converts the
/// scene.
pub fn prepare(scene: &Scene) -> Result<Prepared, RunError> {
    let rate = scene.controller.command == CommandKind::JointRate;
    if !rate && scene.actuators.rate_servo.is_some() {
        return Err(mismatch(
            scene,
            "actuators.rate_servo",
            "`[actuators.rate_servo]` is used only with `controller.command = \"rate\"`",
        ));
    }
    let opts = LoadOptions {
        package_paths: scene.robot.package_paths.clone(),
        balance_inertia: scene.robot.balance_inertia,
    };
    let path = &scene.robot.urdf;
    // A URDF that cannot be read (missing, a directory, a device) is cited at the key that
    // named it.
    let text = forcelab_files::read_text(path, forcelab_files::Cap::URDF).map_err(|error| {
        let e = ModelError::Io {
            file: path.clone(),
            error,
        };
        mismatch(scene, "robot.urdf", e.to_string())
    })?;
    let loaded = parse_urdf(&text, path, &opts)?;
    check_contact_collisions(scene, &loaded)?;
    let mut model = loaded.model;
    model.gravity_m_s2 = Vector3::from(scene.robot.gravity_m_s2);
    let mut scene_warnings = Vec::new();
    let plant = plant_config(scene, &model, &mut scene_warnings)?;
    let sensor_link = scene
        .robot
        .sensor
        .as_ref()
        .and_then(|s| model.joint_index(&s.joint))
        .map(|j| model.joints[j].child);
    let tool_link = tool_link(scene, &model)?;
    let robot = describe(&model, tool_link, sensor_link, scene.controller.command);
    let nominal = crate::nominal::nominal_model(scene, &model)?;
    scene_warnings.extend(crate::stiffness::stiffness_warnings(
        scene,
        &model,
        &plant.initial_q,
        &plant.objects,
    ));
    Ok(Prepared {
        nominal,
        scene_warnings,
        references: scene.references.iter().map(|r| r.name.clone()).collect(),
        urdf_sha256: crate::outputs::sha256_bytes(text.as_bytes()),
        warnings: loaded.warnings,
        model,
        plant,
        robot,
        sensor_link,
    })
}

/// Each of `robot.contact_links` kept every `<collision>` of its URDF: the loader skips a
/// malformed one with a warning, but a contact link's contact depends on it. The error is at the
/// scene key and names the URDF file and line.
fn check_contact_collisions(scene: &Scene, loaded: &LoadedModel) -> Result<(), RunError> {
    for (i, link) in scene.robot.contact_links.iter().enumerate() {
        if let Err(e) = loaded.check_contact_links(std::slice::from_ref(link)) {
            return Err(mismatch(
                scene,
                &format!("robot.contact_links[{i}]"),
                e.to_string(),
            ));
        }
    }
    Ok(())
}

fn joint_list(model: &RobotModel) -> String {
    model
        .moving_joints()
        .map(|j| j.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Per-dof vector from a joint-name map; unknown names are errors.
fn per_dof(
    scene: &Scene,
    model: &RobotModel,
    table: &str,
    values: &BTreeMap<String, f64>,
) -> Result<Vec<f64>, RunError> {
    let mut out = vec![0.0; model.dof];
    for (name, value) in values {
        if let Some(message) = follower_key(model, name) {
            return Err(mismatch(scene, &format!("{table}.{name}"), message));
        }
        let dof = model
            .joint_index(name)
            .and_then(|j| model.joints[j].dof)
            .ok_or_else(|| {
                mismatch(
                    scene,
                    &format!("{table}.{name}"),
                    format!(
                        "the robot has no moving joint `{name}` (moving joints: {})",
                        joint_list(model)
                    ),
                )
            })?;
        out[dof] = *value;
    }
    Ok(out)
}

/// Why a per-joint scene key cannot name joint `name`, when it is a `<mimic>` follower.
fn follower_key(model: &RobotModel, name: &str) -> Option<String> {
    let joint = &model.joints[model.joint_index(name)?];
    let mimic = joint.mimic?;
    let leader = &model.joints[mimic.leader].name;
    Some(format!(
        "joint `{name}` is a <mimic> follower of `{leader}` (q = {} · q_{leader} + {}), not one of the controller's joints: set `{leader}` instead, `{name}` follows it",
        mimic.multiplier, mimic.offset
    ))
}

/// Checks that every `<mimic>` follower starts within its own URDF limits at
/// `multiplier · q_leader + offset` (the error is at the leader's key; `robot.clamp_initial_q`
/// clamps the controller's joints only, so this stays an error).
fn check_followers(scene: &Scene, model: &RobotModel, q: &[f64]) -> Result<(), RunError> {
    for joint in model.mimic_followers() {
        let Some(m) = joint.mimic else { continue };
        let value = m.multiplier * q[m.leader_dof] + m.offset;
        if (joint.lower..=joint.upper).contains(&value) {
            continue;
        }
        let leader = &model.joints[m.leader].name;
        let unit = if joint.kind == JointKind::Prismatic {
            "m"
        } else {
            "rad"
        };
        return Err(mismatch(
            scene,
            &format!("robot.initial_q.{leader}"),
            format!(
                "joint `{leader}` at {} {unit} puts its <mimic> follower `{}` at {value} {unit} (q = {} · q_{leader} + {}), outside that joint's URDF limits [{}, {}] {unit}",
                q[m.leader_dof], joint.name, m.multiplier, m.offset, joint.lower, joint.upper
            ),
        ));
    }
    Ok(())
}

/// `robot.initial_q` per dof. A joint the scene gives no start starts at 0 clamped into its
/// URDF limits (as Pinocchio's and MuJoCo's neutral poses do), with one warning, at
/// `robot.initial_q`, listing the joints moved and where they start. A start the scene gives
/// must be within the limits: beyond them the plant's limit constraint would throw the joint
/// back at the first physics step. With `robot.clamp_initial_q` such a start is clamped into
/// the limits too, with a warning at its key. Warnings go to `warnings`.
fn initial_q(
    scene: &Scene,
    model: &RobotModel,
    warnings: &mut Vec<String>,
) -> Result<Vec<f64>, RunError> {
    let mut q = per_dof(scene, model, "robot.initial_q", &scene.robot.initial_q)?;
    let mut moved = Vec::new();
    for joint in model.moving_joints() {
        let Some(value) = joint.dof.and_then(|i| q.get_mut(i)) else {
            continue;
        };
        if (joint.lower..=joint.upper).contains(value) {
            continue;
        }
        let unit = if joint.kind == JointKind::Prismatic {
            "m"
        } else {
            "rad"
        };
        // max/min: the limits are ordered (the loader checks), and this cannot panic.
        let clamped = value.max(joint.lower).min(joint.upper);
        if !scene.robot.initial_q.contains_key(&joint.name) {
            *value = clamped;
            moved.push(format!("`{}` at {clamped} {unit}", joint.name));
            continue;
        }
        let key = format!("robot.initial_q.{}", joint.name);
        let outside = format!(
            "joint `{}` starts at {value} {unit}, outside its URDF limits [{}, {}] {unit}",
            joint.name, joint.lower, joint.upper
        );
        if !scene.robot.clamp_initial_q {
            let hint = "; set `robot.clamp_initial_q = true` to clamp it into them";
            return Err(mismatch(scene, &key, format!("{outside}{hint}")));
        }
        *value = clamped;
        let e = scene.error_at(&key, format!("{outside}; clamped to {value} {unit}"));
        warnings.push(e.to_string());
    }
    if !moved.is_empty() {
        let message = format!(
            "no start given for {} joint(s) whose 0 is outside their URDF limits; they start at 0 clamped into them: {}",
            moved.len(),
            moved.join(", ")
        );
        warnings.push(scene.error_at("robot.initial_q", message).to_string());
    }
    check_followers(scene, model, &q)?;
    Ok(q)
}

fn plant_config(
    scene: &Scene,
    model: &RobotModel,
    warnings: &mut Vec<String>,
) -> Result<PlantConfig, RunError> {
    let robot = &scene.robot;
    for (i, link) in robot.contact_links.iter().enumerate() {
        if model.link_index(link).is_none() {
            return Err(mismatch(
                scene,
                &format!("robot.contact_links[{i}]"),
                format!("the robot has no link `{link}`"),
            ));
        }
    }
    if let Some(sensor) = &robot.sensor {
        check_sensor_joint(scene, model, sensor)?;
    }
    Ok(PlantConfig {
        dt_s: scene.timing.physics_dt_s,
        substeps: scene.timing.substeps,
        solver_iterations: scene.timing.solver_iterations,
        coriolis: scene.timing.coriolis,
        springs: scene.timing.springs,
        impact: scene.timing.impact,
        gravity_m_s2: Vector3::from(robot.gravity_m_s2),
        initial_q: initial_q(scene, model, warnings)?,
        initial_qd: per_dof(scene, model, "robot.initial_qd", &robot.initial_qd)?,
        joint_dynamics: robot.joint_dynamics,
        damping_scale: scene.actuators.damping_scale,
        friction_scale: scene.actuators.friction_scale,
        sensor: robot.sensor.clone(),
        contact_links: robot.contact_links.clone(),
        environment: scene.environment.as_ref().map(|e| EnvironmentConfig {
            surface_point_m: Vector3::from(e.surface_point_m),
            surface_normal: Vector3::from(e.surface_normal),
            size_m: Vector3::from(e.size_m),
            d0_m: e.d0_m,
            stiffness_n_m: e.material.stiffness_n_m,
            damping_n_s_m: e.material.damping_n_s_m,
            mass_kg: e.material.mass_kg,
            friction: e.friction,
            hardening: e.material.hardening,
        }),
        objects: crate::objects::plant_objects(scene)?,
        attachments: crate::objects::plant_attachments(scene, model)?,
    })
}

/// The scene's sensor joint must be a fixed joint of the URDF.
fn check_sensor_joint(
    scene: &Scene,
    model: &RobotModel,
    s: &SensorJointConfig,
) -> Result<(), RunError> {
    match model.joint_index(&s.joint).map(|j| model.joints[j].kind) {
        Some(JointKind::Fixed) => {}
        Some(kind) => {
            return Err(mismatch(
                scene,
                "robot.sensor.joint",
                format!(
                    "`{}` is a {kind:?} joint; the sensor must be a fixed joint of the URDF",
                    s.joint
                ),
            ))
        }
        None => {
            return Err(mismatch(
                scene,
                "robot.sensor.joint",
                format!("the robot has no joint `{}`", s.joint),
            ))
        }
    }
    Ok(())
}

fn tool_link(scene: &Scene, model: &RobotModel) -> Result<Option<usize>, RunError> {
    match &scene.robot.tool_link {
        None => Ok(None),
        Some(name) => model.link_index(name).map(Some).ok_or_else(|| {
            mismatch(
                scene,
                "robot.tool_link",
                format!("the robot has no link `{name}`"),
            )
        }),
    }
}

fn describe(
    model: &RobotModel,
    tool_link: Option<usize>,
    sensor_link: Option<usize>,
    command_kind: CommandKind,
) -> RobotInfo {
    let joints: Vec<_> = model.moving_joints().collect();
    RobotInfo {
        joint_names: joints.iter().map(|j| j.name.clone()).collect(),
        q_min: joints.iter().map(|j| j.lower).collect(),
        q_max: joints.iter().map(|j| j.upper).collect(),
        effort_max: joints.iter().map(|j| j.effort_limit).collect(),
        velocity_max: joints.iter().map(|j| j.velocity_limit).collect(),
        link_names: model.links.iter().map(|l| l.name.clone()).collect(),
        tool_link,
        sensor_link,
        urdf_path: model.source.display().to_string(),
        command_kind,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// The beam rig (`beam_joint` limited to [−2, 0.6] rad) starting at `q`, with `extra` keys
    /// in `[robot]`; the scene sits in `scenes/` so that the URDF path resolves.
    fn beam_scene(q: f64, extra: &str) -> Scene {
        let text = format!(
            "name = \"x\"\nduration_s = 0.1\n[timing]\ncontrol_rate_hz = 100.0\n[robot]\n\
             urdf = \"../robots/beam_rig/beam_rig.urdf\"\n{extra}\n[robot.initial_q]\n\
             beam_joint = {q}\n[controller]\nplugin = \"p\"\n"
        );
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/x.toml");
        forcelab_scene::parse_scene(&text, &path).unwrap_or_else(|e| panic!("{e}"))
    }

    /// The `<mimic>` fixture with its follower's offset set to `offset_m`, in a scene starting
    /// the leading finger at `finger_m` with the extra `[robot.initial_q]` line `extra`.
    fn gripper_scene(label: &str, offset_m: f64, finger_m: f64, extra: &str) -> Scene {
        let fixture = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../tests/fixtures/mimic/arm_gripper.urdf");
        let urdf = std::fs::read_to_string(fixture).unwrap().replace(
            r#"multiplier="1" offset="0""#,
            &format!(r#"multiplier="1" offset="{offset_m}""#),
        );
        let dir = std::env::temp_dir().join(format!(
            "forcelab-runtime-mimic-{}-{label}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("arm_gripper.urdf"), urdf).unwrap();
        let text = format!(
            "name = \"x\"\nduration_s = 0.1\n[timing]\ncontrol_rate_hz = 100.0\n[robot]\n\
             urdf = \"arm_gripper.urdf\"\n[robot.initial_q]\nfinger_left_joint = {finger_m}\n\
             {extra}\n[controller]\nplugin = \"p\"\n"
        );
        forcelab_scene::parse_scene(&text, &dir.join("x.toml")).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn a_mimic_follower_is_not_one_of_the_controllers_joints() {
        let prepared = prepare(&gripper_scene("ok", 0.0, 0.01, "")).expect("loads");
        assert_eq!(
            prepared.robot.joint_names,
            ["shoulder", "finger_left_joint"]
        );
        assert_eq!(prepared.plant.initial_q, [0.0, 0.01]);
        let warnings = prepared.all_warnings();
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(
            warnings[0].contains("\"finger_right_joint\" mimics \"finger_left_joint\""),
            "{warnings:?}"
        );

        let e = prepare(&gripper_scene(
            "key",
            0.0,
            0.01,
            "finger_right_joint = 0.01",
        ))
        .expect_err("a follower's key");
        let message = e.to_string();
        assert!(
            message.contains("x.toml:9:")
                && message
                    .contains("`finger_right_joint` is a <mimic> follower of `finger_left_joint`"),
            "{message}"
        );
    }

    #[test]
    fn a_follower_started_outside_its_limits_is_an_error_at_its_leaders_key() {
        // q_r = q_l + 20 mm: the leader at 30 mm (inside [0, 0.04]) puts the follower at 50 mm.
        let scene = gripper_scene("outside", 0.02, 0.03, "");
        let message = prepare(&scene).expect_err("follower outside").to_string();
        assert!(message.contains("x.toml:8:"), "{message}");
        assert!(
            message.contains("`finger_right_joint` at 0.05 m") && message.contains("[0, 0.04] m"),
            "{message}"
        );
        prepare(&gripper_scene("inside", 0.02, 0.015, "")).expect("follower at 35 mm");
    }

    /// `tests/fixtures/urdf/start_and_contact.urdf` (j1 in [-3.07, -0.07], j2 in [0.1, 1], j3
    /// in [-1, 1]; malformed collisions on `l2` and `tool`) with `robot` the extra `[robot]`
    /// lines and `q` the `[robot.initial_q]` ones; the scene sits in `scenes/`.
    fn arm_scene(robot: &str, q: &str) -> Scene {
        let text = format!(
            "name = \"x\"\nduration_s = 0.1\n[timing]\ncontrol_rate_hz = 100.0\n[robot]\n\
             urdf = \"../tests/fixtures/urdf/start_and_contact.urdf\"\n{robot}\n\
             [robot.initial_q]\n{q}\n[controller]\nplugin = \"p\"\n"
        );
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/x.toml");
        forcelab_scene::parse_scene(&text, &path).unwrap_or_else(|e| panic!("{e}"))
    }

    #[test]
    fn joints_without_a_start_begin_at_zero_clamped_into_their_limits_with_one_warning() {
        let prepared = prepare(&arm_scene("", "")).expect("loads by default");
        assert_eq!(prepared.plant.initial_q, [-0.07, 0.1, 0.0]);
        let warnings = prepared.all_warnings();
        let start: Vec<&String> = warnings
            .iter()
            .filter(|w| w.contains("start at 0 clamped"))
            .collect();
        assert_eq!(
            start.len(),
            1,
            "one warning for all joints moved: {warnings:?}"
        );
        assert!(
            start[0].contains("x.toml:")
                && start[0].contains("`robot.initial_q`")
                && start[0].contains("`j1` at -0.07 rad, `j2` at 0.1 rad")
                && !start[0].contains("`j3`"),
            "{}",
            start[0]
        );
        // A start the scene gives is kept; only the joints without one are moved.
        let prepared = prepare(&arm_scene("", "j1 = -1.0")).expect("loads");
        assert_eq!(prepared.plant.initial_q, [-1.0, 0.1, 0.0]);
        let warnings = prepared.all_warnings().join("\n");
        assert!(warnings.contains("for 1 joint(s)") && warnings.contains("`j2` at 0.1 rad"));
        assert!(!warnings.contains("`j1` at"), "{warnings}");
        // Every joint given within its limits: no such warning.
        let prepared = prepare(&arm_scene("", "j1 = -1.0\nj2 = 0.5")).expect("loads");
        let warnings = prepared.all_warnings().join("\n");
        assert!(!warnings.contains("clamped"), "{warnings}");
    }

    #[test]
    fn a_given_start_outside_the_limits_stays_an_error_unless_clamped_on_request() {
        let message = prepare(&arm_scene("", "j2 = 0.0"))
            .expect_err("given outside")
            .to_string();
        assert!(message.contains("x.toml:9:"), "{message}");
        assert!(
            message.contains("joint `j2` starts at 0 rad, outside its URDF limits [0.1, 1] rad")
                && message.contains("robot.clamp_initial_q = true"),
            "{message}"
        );
        let prepared = prepare(&arm_scene("clamp_initial_q = true", "j2 = 0.0")).expect("clamped");
        assert_eq!(prepared.plant.initial_q, [-0.07, 0.1, 0.0]);
        let warnings = prepared.all_warnings().join("\n");
        assert!(
            warnings.contains("`robot.initial_q.j2`") && warnings.contains("clamped to 0.1 rad"),
            "{warnings}"
        );
    }

    #[test]
    fn a_contact_link_that_lost_its_collision_is_an_error_at_its_key_and_urdf_line() {
        // Not a contact link: the malformed <collision> (and <visual>) are skipped with warnings.
        let prepared = prepare(&arm_scene("contact_links = [\"l1\"]", "")).expect("loads");
        let warnings = prepared.all_warnings().join("\n");
        assert!(
            warnings.contains("start_and_contact.urdf:17:")
                && warnings.contains("start_and_contact.urdf:28:")
                && warnings.contains("that <visual> on line 23 is skipped"),
            "{warnings}"
        );
        let message = prepare(&arm_scene("contact_links = [\"tool\"]", ""))
            .expect_err("the contact link lost its collision")
            .to_string();
        assert!(
            message.contains("x.toml:7:"),
            "the scene key's line: {message}"
        );
        assert!(
            message.contains("start_and_contact.urdf:28:")
                && message.contains("link \"tool\" is one of the scene's contact links")
                && message.contains("rpy is not 3 numbers"),
            "{message}"
        );
        // The second contact link is named by its own index.
        let message = prepare(&arm_scene("contact_links = [\"l1\", \"l2\"]", ""))
            .expect_err("l2 lost its collision")
            .to_string();
        assert!(
            message.contains("start_and_contact.urdf:17:") && message.contains("link \"l2\""),
            "{message}"
        );
    }

    #[test]
    fn an_initial_q_outside_the_limits_is_an_error_or_clamped_on_request() {
        let e = prepare(&beam_scene(7.0, "")).expect_err("outside the limits");
        let message = e.to_string();
        assert!(message.contains("x.toml:9:14:"), "{message}");
        assert!(message.contains("[-2, 0.6] rad"), "{message}");
        assert!(
            message.contains("robot.clamp_initial_q = true"),
            "{message}"
        );
        let prepared = prepare(&beam_scene(7.0, "clamp_initial_q = true")).expect("clamped");
        assert_eq!(prepared.plant.initial_q, [0.6]);
        let warnings = prepared.all_warnings().join("\n");
        assert!(warnings.contains("clamped to 0.6 rad"), "{warnings}");
        assert!(
            warnings.contains("`robot.initial_q.beam_joint`"),
            "{warnings}"
        );
    }
}
