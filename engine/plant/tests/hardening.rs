//! The hardening environment spring (the bubble sheet bottoming out, sheet §3.5): a slider
//! presses its ball on the surface with a known static force, and the static compression
//! follows the piecewise-linear law k₁·x up to x_h, k₁·x_h + k₂·(x − x_h) beyond.

use forcelab_model::{Geometry, Inertial, Joint, JointKind, Link, RobotModel, Shape};
use forcelab_plant::{EnvironmentConfig, Plant, PlantConfig, SpringHardening};
use nalgebra::{Isometry3, Matrix3, Unit, Vector3};

const G: f64 = 9.81;
/// Slider (robot) mass, kg: its weight adds to the pushing effort.
const SLIDER_KG: f64 = 0.1;
/// Soft stiffness k₁, N/m (bubble sheet).
const K1: f64 = 500.0;
/// Hardening depth x_h, m.
const DEPTH_M: f64 = 0.003;
/// Hardened stiffness k₂, N/m (the aluminium block).
const K2: f64 = 2.0e6;
/// Ball radius at the slider's origin, m.
const BALL_M: f64 = 0.01;
const DT: f64 = 1e-4;

/// base → prismatic slider along z carrying a ball at its origin; joint damping settles it.
fn slider() -> RobotModel {
    let base = Link {
        name: "base".into(),
        inertial: None,
        visuals: vec![],
        collisions: vec![],
        parent_joint: None,
    };
    let ball = Link {
        name: "slider".into(),
        inertial: Some(Inertial {
            mass_kg: SLIDER_KG,
            com_m: Vector3::zeros(),
            inertia_kg_m2: Matrix3::identity() * 1e-5,
        }),
        visuals: vec![],
        collisions: vec![Geometry {
            origin: Isometry3::identity(),
            shape: Shape::Sphere { radius_m: BALL_M },
            rgba: None,
        }],
        parent_joint: Some(0),
    };
    let z = Joint {
        name: "z".into(),
        kind: JointKind::Prismatic,
        parent: 0,
        child: 1,
        origin: Isometry3::identity(),
        axis: Unit::new_normalize(Vector3::z()),
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        effort_limit: f64::INFINITY,
        velocity_limit: f64::INFINITY,
        damping: 20.0,
        friction: 0.0,
        dof: Some(0),
        mimic: None,
    };
    RobotModel {
        name: "slider".into(),
        source: "inline".into(),
        links: vec![base, ball],
        joints: vec![z],
        dof: 1,
        gravity_m_s2: Vector3::new(0.0, 0.0, -G),
    }
}

/// The surface just below the ball (0.1 mm gap), 0.2 kg so that its weight preload matters.
fn config(hardening: Option<SpringHardening>) -> PlantConfig {
    PlantConfig {
        dt_s: DT,
        substeps: forcelab_plant::DEFAULT_SUBSTEPS,
        solver_iterations: forcelab_plant::DEFAULT_SOLVER_ITERATIONS,
        coriolis: forcelab_plant::Coriolis::Explicit,
        springs: forcelab_plant::SpringIntegration::Auto,
        impact: None,
        gravity_m_s2: Vector3::new(0.0, 0.0, -G),
        initial_q: vec![0.0],
        initial_qd: vec![0.0],
        joint_dynamics: true,
        damping_scale: 1.0,
        friction_scale: 1.0,
        sensor: None,
        contact_links: vec!["slider".into()],
        environment: Some(EnvironmentConfig {
            surface_point_m: Vector3::new(0.0, 0.0, -BALL_M - 1e-4),
            surface_normal: Vector3::z(),
            size_m: Vector3::new(0.1, 0.1, 0.05),
            d0_m: 0.0,
            stiffness_n_m: K1,
            damping_n_s_m: 3.0,
            mass_kg: 0.2,
            friction: 0.0,
            hardening,
        }),
        objects: Vec::new(),
        attachments: Vec::new(),
    }
}

fn sheet() -> Option<SpringHardening> {
    Some(SpringHardening {
        depth_m: DEPTH_M,
        stiffness_n_m: K2,
    })
}

/// Presses with `force_n` in total (effort plus the slider's weight) for 1.5 s; returns the
/// plant and the compression after every step.
fn press(hardening: Option<SpringHardening>, force_n: f64) -> (Plant, Vec<f64>) {
    let mut plant = Plant::new(&slider(), &config(hardening)).expect("plant");
    plant.set_joint_efforts(&[-(force_n - SLIDER_KG * G)]);
    let deflections = (0..15_000)
        .map(|_| {
            plant.step();
            plant.contact().env_deflection_m
        })
        .collect();
    (plant, deflections)
}

/// The piecewise law: static compression under `force_n`, m.
fn law(force_n: f64) -> f64 {
    let f_h = K1 * DEPTH_M;
    if force_n <= f_h {
        force_n / K1
    } else {
        DEPTH_M + (force_n - f_h) / K2
    }
}

/// 1 N stays on the soft segment (2 mm), 10 N goes 4.25 µm into the hard one; both to 1 nm.
/// The 0.2 kg surface's weight (1.96 N) is preloaded: getting the hard segment's rest wrong by
/// that preload would be off by W/k₂ ≈ 1 µm.
#[test]
fn static_compression_follows_the_piecewise_law() {
    for force_n in [1.0, 10.0] {
        let (plant, x) = press(sheet(), force_n);
        let contact = plant.contact();
        let expected = law(force_n);
        let got = contact.env_deflection_m;
        println!(
            "{force_n} N: compression {got:.9e} m, law {expected:.9e} m, contact force {:.6} N",
            contact.normal_force_n
        );
        assert!(contact.in_contact);
        assert!(
            (got - expected).abs() < 1e-9,
            "{force_n} N: {got} vs {expected}"
        );
        assert!(
            (contact.normal_force_n - force_n).abs() < 1e-6 * force_n,
            "contact force {}",
            contact.normal_force_n
        );
        // Settled: the last 0.1 s moves by less than 1 nm.
        let tail = &x[x.len() - 1000..];
        let spread = tail.iter().fold(0.0_f64, |m, v| m.max((v - got).abs()));
        assert!(spread < 1e-9, "still moving by {spread} m");
    }
}

/// A linear environment is untouched: 10 N compresses it 20 mm, and a hardening one that never
/// reaches its depth follows exactly the same trajectory, step by step.
#[test]
fn linear_environment_is_unchanged() {
    let (plant, _) = press(None, 10.0);
    let got = plant.contact().env_deflection_m;
    assert!((got - 10.0 / K1).abs() < 1e-9, "{got}");
    let (_, linear) = press(None, 1.0);
    let (_, shallow) = press(sheet(), 1.0);
    assert!(linear.iter().fold(0.0_f64, |m, v| m.max(*v)) < DEPTH_M);
    assert_eq!(linear, shallow);
}

/// Hardening can be switched on and off while running; bad values are refused.
#[test]
fn hardening_is_set_while_running_and_checked() {
    let (mut plant, _) = press(None, 10.0);
    plant.set_surface_hardening(sheet()).expect("valid");
    for _ in 0..15_000 {
        plant.step();
    }
    let got = plant.contact().env_deflection_m;
    assert!((got - law(10.0)).abs() < 1e-9, "{got}");
    assert_eq!(
        plant.environment().and_then(|e| e.hardening),
        sheet(),
        "the configuration in force"
    );
    let bad = SpringHardening {
        depth_m: 0.0,
        stiffness_n_m: K2,
    };
    assert!(plant.set_surface_hardening(Some(bad)).is_err());
    let mut cfg = config(Some(SpringHardening {
        depth_m: DEPTH_M,
        stiffness_n_m: f64::NAN,
    }));
    assert!(Plant::new(&slider(), &cfg).is_err());
    cfg.environment = config(None).environment;
    assert!(Plant::new(&slider(), &cfg).is_ok());
}

/// The treatment of the environment's spring (`[timing] springs`): explicit while the substep
/// resolves it, implicit beyond, a hardening spring judged at its hard segment; implicit
/// everywhere on request. A spring too stiff for the substep still rests stably.
#[test]
fn the_spring_treatment_follows_the_stiffest_segment() {
    let treatment = |hardening, springs| {
        let mut cfg = config(hardening);
        cfg.springs = springs;
        let plant = Plant::new(&slider(), &cfg).expect("plant");
        let choice = plant.spring_choices()[0].clone();
        assert_eq!(choice.name, "environment");
        (choice.explicit, choice.h_omega)
    };
    let auto = forcelab_plant::SpringIntegration::Auto;
    // k₁ = 500 N/m on 0.2 kg: ω = 50 rad/s, h = 25 µs.
    let (explicit, h_omega) = treatment(None, auto);
    assert!(explicit);
    assert!((h_omega - 2.5e-5 * 50.0).abs() < 1e-9, "{h_omega}");
    // Hardened to 2e6 N/m: ω ≈ 3162 rad/s, h·ω ≈ 0.079, still resolved.
    assert!(treatment(sheet(), auto).0);
    // Hardened to 2e10 N/m: h·ω ≈ 7.9, implicit.
    let rock = Some(SpringHardening {
        depth_m: DEPTH_M,
        stiffness_n_m: 2.0e10,
    });
    let (explicit, h_omega) = treatment(rock, auto);
    assert!(!explicit && h_omega > 7.0, "{h_omega}");
    let implicit = forcelab_plant::SpringIntegration::Implicit;
    assert!(!treatment(None, implicit).0);
}

#[test]
fn a_spring_too_stiff_for_the_substep_is_implicit_and_stable() {
    let mut cfg = config(None);
    if let Some(env) = cfg.environment.as_mut() {
        env.stiffness_n_m = 2.0e10;
    }
    let mut plant = Plant::new(&slider(), &cfg).expect("plant");
    assert!(!plant.spring_choices()[0].explicit);
    plant.set_joint_efforts(&[-(5.0 - SLIDER_KG * G)]);
    for _ in 0..5_000 {
        plant.step();
    }
    let x = plant.contact().env_deflection_m;
    // 5 N plus the surface's own weight preload, on 2e10 N/m: a fraction of a nanometre.
    assert!(x.is_finite() && x.abs() < 1e-8, "deflection {x} m");
    // The event path chooses again: back to a soft surface, explicit.
    plant.set_surface_material(K1, 3.0);
    assert!(plant.spring_choices()[0].explicit);
}
