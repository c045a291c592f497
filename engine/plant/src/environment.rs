//! The environment: a block on a compliant prismatic joint along the surface normal.
//!
//! The surface body (mass `m`) is held by a spring `k` and damper `c` to a fixed anchor: a
//! lumped model of a surface and its fixture (Volpe & Khosla's "environment" spring, Chiu &
//! Lee's `k_e, b_e, m_e`). The spring is preloaded by the body's weight so that the surface rests
//! exactly at its configured location.
//!
//! A hardening spring (a bubble sheet that bottoms out on its block) is piecewise linear in the
//! compression x = −q: k₁·x up to x_h, k₁·x_h + k₂·(x − x_h) beyond. Rapier's joint spring is
//! linear, −k·(q − rest), and implicit; the plant puts the segment of the coming step in force
//! before every step ([`crate::springs::spring_segment`]): stiffness k₂ and a rest coordinate shifted so that the
//! force is continuous at x_h, the weight preload included.

use crate::assembly::BodyMass;
use crate::config::EnvironmentConfig;
use crate::objects::{
    CompliantMount, Mount, ObjectConfig, ObjectShape, Touches, ENVIRONMENT_OBJECT,
};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};

/// Rotation whose x axis is `axis` (unit).
pub fn frame_with_x_along(axis: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(&Vector3::x(), axis).unwrap_or_else(|| {
        // axis = −x: any half-turn about an axis normal to x.
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::PI)
    })
}

/// Pose of the anchor frame: origin on the actual surface (nominal + d0 along the normal), x
/// axis along the outward normal. The surface body's frame coincides with it at rest.
pub fn anchor_pose(env: &EnvironmentConfig) -> Isometry3<f64> {
    let origin = env.surface_point_m + env.surface_normal * env.d0_m;
    Isometry3::from_parts(
        Translation3::from(origin),
        frame_with_x_along(&env.surface_normal),
    )
}

/// Spring rest coordinate that cancels the weight of the surface body along the normal:
/// at equilibrium `−k(q − rest) + m g·n = 0` with `q = 0`.
pub fn spring_rest_m(env: &EnvironmentConfig, gravity_m_s2: &Vector3<f64>) -> f64 {
    if env.stiffness_n_m > 0.0 {
        -env.mass_kg * gravity_m_s2.dot(&env.surface_normal) / env.stiffness_n_m
    } else {
        0.0
    }
}

/// `[environment]` as an object: the surface body on its prismatic spring along the outward
/// normal (the object frame's x), its box behind the surface (the frame's origin on it).
pub fn environment_object(env: &EnvironmentConfig) -> ObjectConfig {
    let half = env.size_m * 0.5;
    let mut free_axes = [false; 6];
    free_axes[0] = true;
    let mut stiffness = [0.0; 6];
    stiffness[0] = env.stiffness_n_m;
    let mut damping = [0.0; 6];
    damping[0] = env.damping_n_s_m;
    ObjectConfig {
        name: ENVIRONMENT_OBJECT.to_string(),
        pose: anchor_pose(env),
        parent: None,
        shape: ObjectShape::Box {
            half_extents_m: Vector3::new(half.z, half.x, half.y),
        },
        shape_origin: Isometry3::from_parts(
            Translation3::new(-half.z, 0.0, 0.0),
            UnitQuaternion::identity(),
        ),
        mount: Mount::Compliant(CompliantMount {
            free_axes,
            stiffness,
            damping,
            mass: BodyMass {
                mass_kg: env.mass_kg,
                com_m: Vector3::zeros(),
                inertia_kg_m2: Matrix3::from_diagonal_element(1e-6),
            },
            hardening: env.hardening.map(|h| (0, h)),
        }),
        friction: env.friction,
        restitution: 0.0,
        touches: Touches::all(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::springs::{spring_segment, SpringHardening};

    fn sheet(hardening: Option<SpringHardening>) -> EnvironmentConfig {
        EnvironmentConfig {
            surface_point_m: Vector3::zeros(),
            surface_normal: Vector3::z(),
            size_m: Vector3::new(0.2, 0.2, 0.05),
            d0_m: 0.0,
            stiffness_n_m: 500.0,
            damping_n_s_m: 3.0,
            mass_kg: 0.2,
            friction: 0.3,
            hardening,
        }
    }

    /// Spring force pushing the surface out (along +n) at compression x, the weight included.
    fn force(env: &EnvironmentConfig, g: &Vector3<f64>, x: f64) -> f64 {
        let (k, rest) = spring_segment(env.stiffness_n_m, spring_rest_m(env, g), env.hardening, x);
        -k * (-x - rest)
    }

    #[test]
    fn segments_follow_the_piecewise_law_with_the_weight_preload() {
        let g = Vector3::new(0.0, 0.0, -9.81);
        let weight = 0.2 * 9.81;
        let h = SpringHardening {
            depth_m: 0.003,
            stiffness_n_m: 2e6,
        };
        let env = sheet(Some(h));
        let law = |x: f64| {
            weight
                + if x <= 0.003 {
                    500.0 * x
                } else {
                    1.5 + 2e6 * (x - 0.003)
                }
        };
        for x in [-0.001, 0.0, 0.002, 0.003, 0.003 + 1e-9, 0.0031, 0.004] {
            let f = force(&env, &g, x);
            assert!(
                (f - law(x)).abs() < 1e-9 * law(x).abs().max(1.0),
                "x {x}: {f}"
            );
        }
        // Continuity at x_h, and the linear spring unchanged without hardening.
        let below = force(&env, &g, 0.003);
        let above = force(&env, &g, 0.003 * (1.0 + 1e-12));
        assert!((below - above).abs() < 1e-6, "{below} vs {above}");
        let linear = sheet(None);
        for x in [0.0, 0.002, 0.004, 0.02] {
            let rest = spring_rest_m(&linear, &g);
            assert_eq!(spring_segment(500.0, rest, None, x), (500.0, rest));
        }
    }

    #[test]
    fn x_axis_maps_to_normal() {
        for n in [
            Vector3::z(),
            -Vector3::x(),
            Vector3::new(1.0, 1.0, 0.0).normalize(),
        ] {
            let r = frame_with_x_along(&n);
            assert!((r * Vector3::x() - n).norm() < 1e-12, "{n:?}");
        }
    }

    #[test]
    fn the_environment_is_a_box_on_its_normal() {
        let env = EnvironmentConfig {
            surface_point_m: Vector3::new(0.5, 0.0, 0.1),
            surface_normal: Vector3::z(),
            size_m: Vector3::new(0.2, 0.3, 0.05),
            d0_m: 0.01,
            stiffness_n_m: 5e6,
            damping_n_s_m: 100.0,
            mass_kg: 0.1,
            friction: 0.3,
            hardening: None,
        };
        let object = environment_object(&env);
        // The surface frame's x is the normal; the box's top face is at its origin.
        let top = object.pose * object.shape_origin * nalgebra::Point3::new(0.025, 0.0, 0.0);
        assert!((top.coords - Vector3::new(0.5, 0.0, 0.11)).norm() < 1e-15);
        let Mount::Compliant(m) = &object.mount else {
            panic!("the environment is compliant");
        };
        assert_eq!(m.free_axes, [true, false, false, false, false, false]);
        assert_eq!(m.stiffness[0], 5e6);
    }
}
