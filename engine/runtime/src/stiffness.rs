//! The warnings for springs too stiff for the physics step: the environment's (in its table
//! and in `set_environment` events) and the F/T sensor joint's, each located at its key.

use forcelab_devices::bounds::number_text;
use forcelab_model::{Dynamics, JointKind, RobotModel};
use forcelab_plant::{Mount, ObjectConfig};
use forcelab_scene::{EventAction, Scene};
use std::f64::consts::TAU;

/// Fewest physics steps per period of a spring's oscillation that integrate it stably; a
/// stiffer spring gets a warning naming the step it would need. An explicit (symplectic Euler)
/// step is unstable beyond ω·dt = 2, i.e. below π steps per period; 4 leaves a margin.
pub const MIN_STEPS_PER_PERIOD: f64 = 4.0;

/// One spring of the scene: its key, stiffness and the mass (or inertia) it carries.
struct Spring {
    key: String,
    stiffness: f64,
    load: f64,
    /// `N/m on 0.05 kg` or `N·m/rad on 2e-4 kg·m²`.
    units: (&'static str, &'static str),
    /// What the load is, for the message.
    what: &'static str,
}

/// The warnings of a scene whose springs oscillate in fewer than [`MIN_STEPS_PER_PERIOD`]
/// physics steps: each located at its key and naming the physics step it would need.
pub(crate) fn stiffness_warnings(
    scene: &Scene,
    model: &RobotModel,
    q0: &[f64],
    objects: &[ObjectConfig],
) -> Vec<String> {
    let mut springs = environment_springs(scene);
    springs.extend(sensor_springs(scene, model, q0));
    springs.extend(object_springs(scene, objects));
    springs
        .iter()
        .filter_map(|s| stiff_spring_warning(scene, s))
        .collect()
}

/// The environment surface on its spring(s), in the table and in `set_environment` events.
fn environment_springs(scene: &Scene) -> Vec<Spring> {
    let Some(env) = &scene.environment else {
        return Vec::new();
    };
    let mass_kg = env.material.mass_kg;
    let spring = |key: String, stiffness: f64| Spring {
        key,
        stiffness,
        load: mass_kg,
        units: ("N/m", "kg"),
        what: "the surface's",
    };
    let mut springs = vec![spring(
        "environment.stiffness_n_m".into(),
        env.material.stiffness_n_m,
    )];
    if let Some(h) = env.material.hardening {
        // The preset's own hardening is located at the preset.
        let key = if scene
            .locations
            .offset("environment.hardened_stiffness_n_m")
            .is_some_and(|o| Some(o) != scene.locations.offset("environment"))
        {
            "environment.hardened_stiffness_n_m"
        } else {
            "environment.preset"
        };
        springs.push(spring(key.into(), h.stiffness_n_m));
    }
    for (i, event) in scene.events.iter().enumerate() {
        if let EventAction::SetEnvironment {
            stiffness_n_m,
            hardening,
            ..
        } = &event.action
        {
            let events = stiffness_n_m
                .map(|k| (format!("events[{i}].stiffness_n_m"), k))
                .into_iter()
                .chain(hardening.map(|h| {
                    (
                        format!("events[{i}].hardened_stiffness_n_m"),
                        h.stiffness_n_m,
                    )
                }));
            springs.extend(events.map(|(key, k)| spring(key, k)));
        }
    }
    springs
}

/// Each compliant object on the springs of its linear axes (its mass; rotations are left to
/// the sensor's kind of check, their inertias being the object's own).
fn object_springs(scene: &Scene, objects: &[ObjectConfig]) -> Vec<Spring> {
    let mut springs = Vec::new();
    for object in objects {
        let Mount::Compliant(mount) = &object.mount else {
            continue;
        };
        let Some(k) = scene.objects.iter().position(|o| o.name == object.name) else {
            continue;
        };
        let linear = (0..3).filter(|a| mount.free_axes[*a]);
        let stiffest = linear.map(|a| mount.stiffness[a]).fold(0.0, f64::max);
        springs.push(Spring {
            key: format!("objects[{k}].mount"),
            stiffness: stiffest,
            load: mount.mass.mass_kg,
            units: ("N/m", "kg"),
            what: "the object's",
        });
    }
    springs
}

/// The tool side of the compliant sensor joint on its six springs: the mass and the inertia
/// about the joint's axes of the links rigidly attached beyond it.
fn sensor_springs(scene: &Scene, model: &RobotModel, q0: &[f64]) -> Vec<Spring> {
    let Some(sensor) = &scene.robot.sensor else {
        return Vec::new();
    };
    let Some(joint) = model.joint_index(&sensor.joint).map(|j| &model.joints[j]) else {
        return Vec::new();
    };
    let (mass_kg, inertia_kg_m2) = rigid_load(model, joint.child, q0);
    let linear = sensor.stiffness[..3]
        .iter()
        .enumerate()
        .map(|(axis, k)| Spring {
            key: format!("robot.sensor.stiffness_n_m[{axis}]"),
            stiffness: *k,
            load: mass_kg,
            units: ("N/m", "kg"),
            what: "the tool side's",
        });
    let angular = sensor.stiffness[3..]
        .iter()
        .zip(inertia_kg_m2)
        .enumerate()
        .map(|(axis, (k, inertia))| Spring {
            key: format!("robot.sensor.stiffness_nm_rad[{axis}]"),
            stiffness: *k,
            load: inertia,
            units: ("N·m/rad", "kg·m²"),
            what: "the tool side's",
        });
    linear.chain(angular).collect()
}

/// Mass, kg, and the inertia about the x, y, z axes of `link`'s frame, kg·m², of `link` and the
/// links attached to it through fixed joints, at the joint positions `q0`.
fn rigid_load(model: &RobotModel, link: usize, q0: &[f64]) -> (f64, [f64; 3]) {
    let poses = Dynamics::new(model).link_poses(model, q0).to_vec();
    let Some(frame) = poses.get(link).map(|p| p.inverse()) else {
        return (0.0, [0.0; 3]);
    };
    let mut stack = vec![link];
    let (mut mass, mut inertia) = (0.0, [0.0; 3]);
    while let Some(l) = stack.pop() {
        if let (Some(inertial), Some(pose)) = (&model.links[l].inertial, poses.get(l)) {
            let in_frame = frame * pose;
            let r = in_frame * nalgebra::Point3::from(inertial.com_m);
            let rot = in_frame.rotation.to_rotation_matrix();
            let i_com = rot.matrix() * inertial.inertia_kg_m2 * rot.matrix().transpose();
            mass += inertial.mass_kg;
            for (axis, value) in inertia.iter_mut().enumerate() {
                let d2 = r.coords.norm_squared() - r.coords[axis].powi(2);
                *value += i_com[(axis, axis)] + inertial.mass_kg * d2;
            }
        }
        stack.extend(
            model
                .joints
                .iter()
                .filter(|j| j.parent == l && j.kind == JointKind::Fixed)
                .map(|j| j.child),
        );
    }
    (mass, inertia)
}

/// `v` to 4 significant digits, as [`number_text`] writes it (`4.443e-4`, `0.0001`, `2e6`).
fn short(v: f64) -> String {
    let text = format!("{v:.3e}");
    text.parse::<f64>().map_or(text, number_text)
}

/// The warning for `spring` if its period is shorter than [`MIN_STEPS_PER_PERIOD`] steps.
fn stiff_spring_warning(scene: &Scene, spring: &Spring) -> Option<String> {
    if !(spring.load > 0.0 && spring.stiffness > 0.0) {
        return None;
    }
    let dt = scene.timing.physics_dt_s;
    let period_s = TAU * (spring.load / spring.stiffness).sqrt();
    let steps = period_s / dt;
    if steps >= MIN_STEPS_PER_PERIOD {
        return None;
    }
    let control_period_s = scene.timing.control_period_s;
    let needed = (control_period_s / (period_s / MIN_STEPS_PER_PERIOD)).ceil();
    let (k_unit, load_unit) = spring.units;
    let message = format!(
        "{} {k_unit} on {} {} {load_unit} oscillates with a period of {} s, {} physics steps \
         of {} s; integrating it stably needs at least {MIN_STEPS_PER_PERIOD} steps per period: \
         timing.physics_dt_s = {} s (T/{needed}) or less, or a softer spring",
        short(spring.stiffness),
        spring.what,
        short(spring.load),
        short(period_s),
        short(steps),
        short(dt),
        short(control_period_s / needed),
    );
    Some(scene.error_at(&spring.key, message).to_string())
}
