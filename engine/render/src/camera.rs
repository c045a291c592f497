//! [`CameraSpec`] and the view / projection matrices (right-handed, z up, wgpu depth 0..1).

use nalgebra::{Matrix4, Point3, Vector3};

/// A perspective camera looking from `eye_m` at `target_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraSpec {
    /// Eye position in the world, m.
    pub eye_m: [f64; 3],
    /// Point looked at, m.
    pub target_m: [f64; 3],
    /// Up direction (need not be unit).
    pub up: [f64; 3],
    /// Vertical field of view, degrees.
    pub fov_deg: f64,
}

impl Default for CameraSpec {
    /// A 3/4 view from the front right and above, framing a ~1.5 m robot at the origin.
    fn default() -> Self {
        Self {
            eye_m: [2.2, -2.3, 1.55],
            target_m: [0.3, 0.0, 0.2],
            up: [0.0, 0.0, 1.0],
            fov_deg: 40.0,
        }
    }
}

/// Near and far clip distances, m.
const NEAR_M: f32 = 0.05;
/// Far clip distance, m.
const FAR_M: f32 = 60.0;

impl CameraSpec {
    /// Projection × view for an image of `aspect` = width / height.
    pub fn view_proj(&self, aspect: f32) -> Matrix4<f32> {
        projection(self.fov_deg as f32, aspect) * self.view()
    }

    /// The world → camera transform.
    fn view(&self) -> Matrix4<f32> {
        let p = |v: [f64; 3]| Point3::new(v[0] as f32, v[1] as f32, v[2] as f32);
        let up = Vector3::new(self.up[0] as f32, self.up[1] as f32, self.up[2] as f32);
        Matrix4::look_at_rh(&p(self.eye_m), &p(self.target_m), &up)
    }

    /// Eye position as f32.
    pub(crate) fn eye(&self) -> [f32; 3] {
        self.eye_m.map(|v| v as f32)
    }
}

/// Right-handed perspective projection onto wgpu's clip space (z in 0..1).
fn projection(fov_deg: f32, aspect: f32) -> Matrix4<f32> {
    let f = 1.0 / (fov_deg.to_radians() * 0.5).tan();
    let depth = NEAR_M - FAR_M;
    Matrix4::new(
        f / aspect,
        0.0,
        0.0,
        0.0,
        0.0,
        f,
        0.0,
        0.0,
        0.0,
        0.0,
        FAR_M / depth,
        NEAR_M * FAR_M / depth,
        0.0,
        0.0,
        -1.0,
        0.0,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn target_projects_to_the_image_centre_within_depth_range() {
        let cam = CameraSpec::default();
        let t = cam.target_m;
        let clip = cam.view_proj(4.0 / 3.0)
            * nalgebra::Vector4::new(t[0] as f32, t[1] as f32, t[2] as f32, 1.0);
        let ndc = clip.xyz() / clip.w;
        assert!(ndc.x.abs() < 1e-5 && ndc.y.abs() < 1e-5, "{ndc:?}");
        assert!(ndc.z > 0.0 && ndc.z < 1.0, "{ndc:?}");
    }
}
