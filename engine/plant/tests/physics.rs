//! Physical checks of the plant on small hand-built models with known answers.

use forcelab_model::{Geometry, Inertial, Joint, JointKind, Link, RobotModel, Shape};
use forcelab_plant::{EnvironmentConfig, Plant, PlantConfig, SensorJointConfig};
use nalgebra::{Isometry3, Matrix3, Unit, Vector3};

const G: f64 = 9.81;

fn link(
    name: &str,
    mass_kg: f64,
    com_m: Vector3<f64>,
    inertia: f64,
    parent: Option<usize>,
) -> Link {
    Link {
        name: name.into(),
        inertial: (mass_kg > 0.0).then(|| Inertial {
            mass_kg,
            com_m,
            inertia_kg_m2: Matrix3::identity() * inertia,
        }),
        visuals: vec![],
        collisions: vec![],
        parent_joint: parent,
    }
}

fn joint(
    name: &str,
    kind: JointKind,
    parent: usize,
    child: usize,
    origin: Vector3<f64>,
    axis: Vector3<f64>,
    dof: Option<usize>,
) -> Joint {
    Joint {
        name: name.into(),
        kind,
        parent,
        child,
        origin: Isometry3::translation(origin.x, origin.y, origin.z),
        axis: Unit::new_normalize(axis),
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        effort_limit: f64::INFINITY,
        velocity_limit: f64::INFINITY,
        damping: 0.0,
        friction: 0.0,
        dof,
        mimic: None,
    }
}

/// A pendulum: revolute joint about y at the origin, point-like mass at (l, 0, 0).
fn pendulum(mass_kg: f64, length_m: f64, inertia: f64) -> RobotModel {
    RobotModel {
        name: "pendulum".into(),
        source: "inline".into(),
        links: vec![
            link("base", 0.0, Vector3::zeros(), 0.0, None),
            link(
                "arm",
                mass_kg,
                Vector3::new(length_m, 0.0, 0.0),
                inertia,
                Some(0),
            ),
        ],
        joints: vec![joint(
            "j",
            JointKind::Continuous,
            0,
            1,
            Vector3::zeros(),
            Vector3::y(),
            Some(0),
        )],
        dof: 1,
        gravity_m_s2: Vector3::new(0.0, 0.0, -G),
    }
}

fn config(dof: usize, dt_s: f64, gravity: Vector3<f64>) -> PlantConfig {
    PlantConfig {
        dt_s,
        substeps: forcelab_plant::DEFAULT_SUBSTEPS,
        solver_iterations: forcelab_plant::DEFAULT_SOLVER_ITERATIONS,
        coriolis: forcelab_plant::Coriolis::Explicit,
        springs: forcelab_plant::SpringIntegration::Auto,
        impact: None,
        gravity_m_s2: gravity,
        initial_q: vec![0.0; dof],
        initial_qd: vec![0.0; dof],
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
fn pendulum_conserves_energy_in_free_motion() {
    let model = pendulum(1.0, 0.5, 1e-3);
    let plant_cfg = config(1, 1e-4, Vector3::new(0.0, 0.0, -G));
    let mut plant = Plant::new(&model, &plant_cfg).expect("plant");
    let e0 = plant.kinetic_energy_j() + plant.potential_energy_j();
    let swing = 1.0 * G * 0.5; // energy exchanged over a swing, J
    let mut worst = 0.0_f64;
    for _ in 0..20_000 {
        plant.step();
        let e = plant.kinetic_energy_j() + plant.potential_energy_j();
        worst = worst.max((e - e0).abs());
    }
    // Tolerance: 0.5 % of the energy exchanged in a swing, over 2 s (about 1.4 periods).
    assert!(worst < 5e-3 * swing, "energy drift {worst} J of {swing} J");
    let mut q = [0.0];
    plant.joint_positions(&mut q);
    assert!(
        q[0].abs() > 0.1,
        "the pendulum must have moved: q = {}",
        q[0]
    );
}

#[test]
fn joint_torque_is_applied_exactly() {
    // No gravity: alpha = tau / I_axis exactly, I_axis = I + m l^2.
    let (m, l, i) = (2.0, 0.3, 0.01);
    let model = pendulum(m, l, i);
    let dt = 1e-4;
    let mut plant = Plant::new(&model, &config(1, dt, Vector3::zeros())).expect("plant");
    let tau = 1.7;
    plant.set_joint_efforts(&[tau]);
    plant.step();
    let mut qd = [0.0];
    plant.joint_velocities(&mut qd);
    let expected = tau / (i + m * l * l) * dt;
    assert!(
        (qd[0] - expected).abs() < 1e-9 * expected.abs(),
        "qd {} vs {}",
        qd[0],
        expected
    );
}

#[test]
fn positive_joint_coordinate_turns_about_the_urdf_axis() {
    let model = pendulum(1.0, 0.5, 1e-3);
    let mut cfg = config(1, 1e-4, Vector3::zeros());
    cfg.initial_q = vec![0.3];
    let plant = Plant::new(&model, &cfg).expect("plant");
    let pose = plant.link_pose(1).expect("pose");
    let expected = Isometry3::rotation(Vector3::y() * 0.3);
    assert!(
        pose.rotation.angle_to(&expected.rotation) < 1e-9,
        "{pose:?}"
    );
    let mut q = [0.0];
    plant.joint_positions(&mut q);
    assert!((q[0] - 0.3).abs() < 1e-12);
}

/// base → (fixed, made compliant) sensor → tool of mass m hanging below.
fn hanging_tool(tool_kg: f64) -> RobotModel {
    let mut tool = link(
        "tool",
        tool_kg,
        Vector3::new(0.0, 0.0, -0.02),
        1e-4,
        Some(0),
    );
    tool.collisions.push(Geometry {
        origin: Isometry3::translation(0.0, 0.0, -0.05),
        shape: Shape::Sphere { radius_m: 0.01 },
        rgba: None,
    });
    RobotModel {
        name: "hanging".into(),
        source: "inline".into(),
        links: vec![link("base", 0.0, Vector3::zeros(), 0.0, None), tool],
        joints: vec![joint(
            "gauge",
            JointKind::Fixed,
            0,
            1,
            Vector3::zeros(),
            Vector3::x(),
            None,
        )],
        dof: 0,
        gravity_m_s2: Vector3::new(0.0, 0.0, -G),
    }
}

fn lord_sensor() -> SensorJointConfig {
    SensorJointConfig {
        joint: "gauge".into(),
        stiffness: [9.1e6, 9.1e6, 1.8e7, 1.1e4, 1.1e4, 1.6e4],
        damping: [90.0, 90.0, 130.0, 0.075, 0.075, 0.05],
    }
}

#[test]
fn sensor_reads_the_weight_of_a_hanging_tool() {
    let m = 0.57;
    let mut cfg = config(0, 1e-4, Vector3::new(0.0, 0.0, -G));
    cfg.sensor = Some(lord_sensor());
    let mut plant = Plant::new(&hanging_tool(m), &cfg).expect("plant");
    for _ in 0..5_000 {
        plant.step();
    }
    let w = plant.sensor_wrench().expect("sensor").to_array();
    // The base holds the tool up: +z force m g, 4 significant digits.
    assert!(
        (w[2] - m * G).abs() < 1e-4 * m * G,
        "fz = {} vs {}",
        w[2],
        m * G
    );
    assert!(w[0].abs() < 1e-6 && w[1].abs() < 1e-6, "{w:?}");
}

/// base → prismatic slider along z (1 kg) → (fixed, made compliant) sensor → 0.57 kg tool.
fn slider_with_tool() -> RobotModel {
    let mut slider = link("slider", 1.0, Vector3::zeros(), 1e-3, Some(0));
    slider.parent_joint = Some(0);
    let mut tool = hanging_tool(0.57).links.remove(1);
    tool.parent_joint = Some(1);
    let z = joint(
        "z",
        JointKind::Prismatic,
        0,
        1,
        Vector3::zeros(),
        Vector3::z(),
        Some(0),
    );
    let gauge = joint(
        "gauge",
        JointKind::Fixed,
        1,
        2,
        Vector3::zeros(),
        Vector3::x(),
        None,
    );
    RobotModel {
        name: "slider".into(),
        source: "inline".into(),
        links: vec![link("base", 0.0, Vector3::zeros(), 0.0, None), slider, tool],
        joints: vec![z, gauge],
        dof: 1,
        gravity_m_s2: Vector3::new(0.0, 0.0, -G),
    }
}

#[test]
fn static_press_sensor_force_equals_environment_spring_force() {
    // A prismatic "robot" along z pushes a tool on a sensor into a compliant surface.
    let model = slider_with_tool();
    let dt = 1e-4;
    let mut cfg = config(1, dt, Vector3::new(0.0, 0.0, -G));
    cfg.sensor = Some(lord_sensor());
    cfg.contact_links = vec!["tool".into()];
    let k = 5e6;
    cfg.environment = Some(EnvironmentConfig {
        surface_point_m: Vector3::new(0.0, 0.0, -0.0601),
        surface_normal: Vector3::z(),
        size_m: Vector3::new(0.2, 0.2, 0.05),
        d0_m: 0.0,
        stiffness_n_m: k,
        damping_n_s_m: 2000.0,
        mass_kg: 0.1,
        friction: 0.3,
        hardening: None,
    });
    let mut plant = Plant::new(&model, &cfg).expect("plant");
    // Push down with 20 N; gravity adds the weight of slider and tool (1.57 kg).
    plant.set_joint_efforts(&[-20.0]);
    for _ in 0..(2.0 / dt) as usize {
        plant.step();
    }
    let contact = plant.contact();
    assert!(contact.in_contact);
    let spring = k * contact.env_deflection_m;
    let w = plant.sensor_wrench().expect("sensor").to_array();
    // The sensor pushes the tool down with 20 N + ... minus the tool's own weight carried above it.
    let sensor_push = -w[2] + 0.57 * G;
    // Tolerances: the robot side balances to 0.2 %; Rapier's contact solver (4 substeps) leaves
    // the environment side with a residual of about 1.5 % (measured), so the spring gets 2.5 %.
    let load = 20.0 + 1.57 * G;
    assert!(
        (contact.normal_force_n - load).abs() < 2e-3 * load,
        "contact {contact:?}"
    );
    assert!(
        (sensor_push - load).abs() < 2e-3 * load,
        "sensor {sensor_push} vs {load}"
    );
    assert!(
        (spring - load).abs() < 2.5e-2 * load,
        "spring {spring} vs {load}"
    );
}

#[test]
fn axisymmetric_inertia_is_kept_about_the_right_axis() {
    // A disc about x: Ixx = 0.01, Iyy = Izz = 0.002 (the smallest moment doubled, which glam's
    // eigen solver in parry mishandles). Spinning about x under a unit torque must give
    // alpha = 1 / Ixx (a swapped decomposition gives 1 / Iyy).
    let mut model = pendulum(1.0, 0.0, 0.0);
    model.joints[0].axis = Unit::new_normalize(Vector3::x());
    if let Some(i) = model.links[1].inertial.as_mut() {
        i.inertia_kg_m2 = Matrix3::from_diagonal(&Vector3::new(0.01, 0.002, 0.002));
    }
    let dt = 1e-4;
    let mut plant = Plant::new(&model, &config(1, dt, Vector3::zeros())).expect("plant");
    plant.set_joint_efforts(&[1.0]);
    plant.step();
    let mut qd = [0.0];
    plant.joint_velocities(&mut qd);
    let expected = 1.0 / 0.01 * dt;
    assert!(
        (qd[0] - expected).abs() < 1e-9 * expected,
        "qd {} vs {}",
        qd[0],
        expected
    );
}

#[test]
fn sensor_measures_the_tools_inertia_when_accelerating() {
    // Volpe & Khosla §6.2 "Inertial effects": a sensor accelerating upward with a reads
    // m_tool·(g + a), not the weight. A prismatic slider (1 kg) carries the sensor and the 0.57 kg
    // tool; a constant upward force F gives a = F/1.57 − g exactly.
    let model = slider_with_tool();
    let mut cfg = config(1, 1e-4, Vector3::new(0.0, 0.0, -G));
    cfg.sensor = Some(lord_sensor());
    let mut plant = Plant::new(&model, &cfg).expect("plant");
    let force = 40.0;
    plant.set_joint_efforts(&[force]);
    for _ in 0..3_000 {
        plant.step();
    }
    let a = force / 1.57 - G;
    let w = plant.sensor_wrench().expect("sensor").to_array();
    // Tolerance 0.5 %: the 900 Hz sensor mode rings a little around the mean (damped).
    let expected = 0.57 * (G + a);
    assert!(
        (w[2] - expected).abs() < 5e-3 * expected,
        "fz {} vs m(g+a) = {expected}",
        w[2]
    );
    assert!(
        (w[2] - 0.57 * G).abs() > 5.0,
        "the reading must differ from the weight"
    );
}

#[test]
fn link_velocity_is_the_velocity_of_the_link_frame_origin() {
    // A pendulum turning at 2 rad/s about y (no gravity, no damping) with a massless `tip`
    // frame fixed 0.5 m out along x. After one step (Rapier writes body velocities in a step),
    // the tip moves at ω × r with r its position (the joint sits at the origin), to within the
    // one-substep pose lag of Rapier's body velocities (≤ |ω|²·|r|·dt = 2e-4 m/s); the joint's
    // own frame origin does not move (to the same bound: the body's centre of mass is 0.5 m
    // out), and both turn at (0, 2, 0) rad/s (to 1e-9).
    let mut model = pendulum(1.0, 0.5, 1e-3);
    model
        .links
        .push(link("tip", 0.0, Vector3::zeros(), 0.0, Some(1)));
    model.joints.push(joint(
        "tip_mount",
        JointKind::Fixed,
        1,
        2,
        Vector3::new(0.5, 0.0, 0.0),
        Vector3::x(),
        None,
    ));
    let mut cfg = config(1, 1e-4, Vector3::zeros());
    cfg.initial_qd = vec![2.0];
    let mut plant = Plant::new(&model, &cfg).expect("plant");
    plant.step();
    let (v_tip, w_tip) = plant.link_velocity(2).expect("tip velocity");
    let (v_arm, w_arm) = plant.link_velocity(1).expect("arm velocity");
    let r = plant.link_pose(2).expect("tip pose").translation.vector;
    assert!((r.norm() - 0.5).abs() < 1e-12 && r.z < 0.0, "{r}");
    let expected = Vector3::new(0.0, 2.0, 0.0).cross(&r);
    assert!(
        (v_tip - expected).norm() < 4.0 * 0.5 * 1e-4,
        "{v_tip} vs {expected}"
    );
    assert!((v_tip.norm() - 1.0).abs() < 1e-6, "{v_tip}");
    assert!(v_arm.norm() < 4.0 * 0.5 * 1e-4, "{v_arm}");
    for w in [w_tip, w_arm] {
        assert!((w - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-9, "{w}");
    }
    assert!(plant.link_velocity(7).is_none());
}
