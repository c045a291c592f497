//! From URDF links to plant bodies: links joined by fixed joints become one rigid body, with the
//! mass properties of its links combined exactly (parallel-axis theorem, no geometry involved).

use forcelab_model::{JointKind, RobotModel};
use nalgebra::{Isometry3, Matrix3, Vector3};

/// Mass properties of one plant body, in the body frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMass {
    /// Total mass, kg.
    pub mass_kg: f64,
    /// Centre of mass in the body frame, m.
    pub com_m: Vector3<f64>,
    /// Inertia about the centre of mass, body axes, kg·m².
    pub inertia_kg_m2: Matrix3<f64>,
}

/// One rigid body of the plant.
#[derive(Debug, Clone, PartialEq)]
pub struct BodySpec {
    /// The model link whose frame is the body frame.
    pub root_link: usize,
    /// The model joint that connects this body to its parent body (`None` for the base).
    pub joint: Option<usize>,
    /// Combined mass of the links of this body (`None` if none of them has mass).
    pub mass: Option<BodyMass>,
}

/// The partition of the model's links into plant bodies.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembly {
    /// Bodies; index 0 is the fixed base.
    pub bodies: Vec<BodySpec>,
    /// For each model link, the body it belongs to.
    pub link_body: Vec<usize>,
    /// For each model link, the pose of its frame in its body's frame.
    pub link_offset: Vec<Isometry3<f64>>,
}

impl Assembly {
    /// Groups links into bodies. A joint starts a new body when it moves or when it is the
    /// (fixed in the URDF, compliant in the plant) sensor joint `sensor_joint`.
    pub fn new(model: &RobotModel, sensor_joint: Option<usize>) -> Self {
        let n = model.links.len();
        let mut bodies = vec![BodySpec {
            root_link: 0,
            joint: None,
            mass: None,
        }];
        let mut link_body = vec![0; n];
        let mut link_offset = vec![Isometry3::identity(); n];
        for (j, joint) in model.joints.iter().enumerate() {
            let starts_body = joint.kind != JointKind::Fixed || Some(j) == sensor_joint;
            if starts_body {
                link_body[joint.child] = bodies.len();
                bodies.push(BodySpec {
                    root_link: joint.child,
                    joint: Some(j),
                    mass: None,
                });
            } else {
                link_body[joint.child] = link_body[joint.parent];
                link_offset[joint.child] = link_offset[joint.parent] * joint.origin;
            }
        }
        let mut assembly = Self {
            bodies,
            link_body,
            link_offset,
        };
        assembly.combine_masses(model);
        assembly
    }

    /// Sums the links' inertials into each body, about the body's centre of mass.
    fn combine_masses(&mut self, model: &RobotModel) {
        let mut sums = vec![MassSum::default(); self.bodies.len()];
        for (l, link) in model.links.iter().enumerate() {
            if let Some(inertial) = &link.inertial {
                let offset = &self.link_offset[l];
                let rot = offset.rotation.to_rotation_matrix();
                let com = offset * nalgebra::Point3::from(inertial.com_m);
                let inertia = rot.matrix() * inertial.inertia_kg_m2 * rot.matrix().transpose();
                sums[self.link_body[l]].add(inertial.mass_kg, com.coords, inertia);
            }
        }
        for (body, sum) in self.bodies.iter_mut().zip(sums) {
            body.mass = sum.finish();
        }
    }
}

/// Running sum of point masses with their own rotational inertia, about the body origin.
#[derive(Debug, Clone, Copy, Default)]
struct MassSum {
    mass_kg: f64,
    first_moment: Vector3<f64>,
    inertia_origin: Matrix3<f64>,
}

impl MassSum {
    fn add(&mut self, mass_kg: f64, com_m: Vector3<f64>, inertia_com: Matrix3<f64>) {
        self.mass_kg += mass_kg;
        self.first_moment += com_m * mass_kg;
        self.inertia_origin += inertia_com + parallel_axis(mass_kg, &com_m);
    }

    fn finish(self) -> Option<BodyMass> {
        if self.mass_kg <= 0.0 {
            return None;
        }
        let com_m = self.first_moment / self.mass_kg;
        Some(BodyMass {
            mass_kg: self.mass_kg,
            com_m,
            inertia_kg_m2: self.inertia_origin - parallel_axis(self.mass_kg, &com_m),
        })
    }
}

/// Inertia of a point mass `m` at `d` about the origin: m(|d|²E − d dᵀ).
fn parallel_axis(mass_kg: f64, d: &Vector3<f64>) -> Matrix3<f64> {
    (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * mass_kg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parallel_axis_of_two_point_masses_is_exact() {
        let mut sum = MassSum::default();
        sum.add(1.0, Vector3::new(1.0, 0.0, 0.0), Matrix3::zeros());
        sum.add(1.0, Vector3::new(-1.0, 0.0, 0.0), Matrix3::zeros());
        let m = sum.finish().expect("has mass");
        assert_eq!(m.mass_kg, 2.0);
        assert!(m.com_m.norm() < 1e-15);
        // Two unit masses at ±1 on x: Iyy = Izz = 2, Ixx = 0.
        assert!(
            (m.inertia_kg_m2 - Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0))).norm() < 1e-12
        );
    }

    #[test]
    fn massless_sum_gives_none() {
        assert!(MassSum::default().finish().is_none());
    }
}
