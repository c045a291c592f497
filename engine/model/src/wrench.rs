//! A force and a torque: the typed wrench that crosses crates (plant → devices → runtime →
//! controller ABI). Which frame it is in and which point the torque is about are in the name of
//! the variable holding it (`wrench_in_sensor`: sensor frame, about its origin).

use nalgebra::Vector3;

/// A wrench: force (N) and torque (N·m) in one frame, the torque about that frame's origin.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force, N.
    pub force_n: Vector3<f64>,
    /// Torque about the frame origin, N·m.
    pub torque_nm: Vector3<f64>,
}

impl Wrench {
    /// No force, no torque.
    pub const ZERO: Wrench = Wrench {
        force_n: Vector3::new(0.0, 0.0, 0.0),
        torque_nm: Vector3::new(0.0, 0.0, 0.0),
    };

    /// The wrench of `[fx, fy, fz, tx, ty, tz]` (N, N·m): the layout of logs and of the C ABI.
    pub fn from_array(w: [f64; 6]) -> Self {
        Self {
            force_n: Vector3::new(w[0], w[1], w[2]),
            torque_nm: Vector3::new(w[3], w[4], w[5]),
        }
    }

    /// `[fx, fy, fz, tx, ty, tz]` (N, N·m).
    pub fn to_array(&self) -> [f64; 6] {
        let (f, t) = (&self.force_n, &self.torque_nm);
        [f.x, f.y, f.z, t.x, t.y, t.z]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn array_layout_is_force_then_torque() {
        let w = Wrench::from_array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(w.force_n, Vector3::new(1.0, 2.0, 3.0));
        assert_eq!(w.torque_nm.z, 6.0);
        assert_eq!(w.to_array(), [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(Wrench::ZERO.to_array(), [0.0; 6]);
    }
}
