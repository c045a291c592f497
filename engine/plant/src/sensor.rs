//! The compliant F/T sensor joint: a 6-DOF multibody joint with an implicit spring and damper on
//! every axis. The wrench it transmits is what the strain gauges of a real sensor measure.

use forcelab_model::Wrench;
use rapier3d_f64::dynamics::Multibody;

/// Where the sensor joint sits in the robot multibody, and its spring-damper constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorJoint {
    /// Multibody link id of the sensor's tool-side body.
    pub link_id: usize,
    /// Index of the joint's first generalized coordinate in the multibody.
    pub first_dof: usize,
    /// Stiffness per axis (x y z N/m, then x y z N·m/rad).
    pub stiffness: [f64; 6],
    /// Damping per axis (x y z N·s/m, then x y z N·m·s/rad).
    pub damping: [f64; 6],
}

impl SensorJoint {
    /// Wrench transmitted through the joint onto the tool side, in the sensor (joint) frame:
    /// `w_i = −(k_i·q_i + c_i·q̇_i)` from the post-step joint coordinates. Forces in N, torques
    /// in N·m about the joint origin. Positive fx means the robot pushes the tool along +x.
    pub fn wrench_in_sensor(&self, multibody: &Multibody) -> Wrench {
        let mut w = [0.0; 6];
        let Some(link) = multibody.link(self.link_id) else {
            return Wrench::ZERO;
        };
        let coords = link.joint().coords();
        let qd = multibody.generalized_velocity();
        for (axis, out) in w.iter_mut().enumerate() {
            let rate = qd.get(self.first_dof + axis).copied().unwrap_or(0.0);
            *out = -(self.stiffness[axis] * coords[axis] + self.damping[axis] * rate);
        }
        Wrench::from_array(w)
    }
}
