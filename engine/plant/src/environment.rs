//! The environment: a block on a compliant prismatic joint along the surface normal.
//!
//! The surface body (mass `m`) is held by a spring `k` and damper `c` to a fixed anchor: a
//! lumped model of a surface and its fixture (Volpe & Khosla's "environment" spring, Chiu &
//! Lee's `k_e, b_e, m_e`). The spring is preloaded by the body's weight so that the surface rests
//! exactly at its configured location.

use crate::config::EnvironmentConfig;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
