//! A fake six-joint model for the unit tests of `impedance` and `position_control` (the
//! latter includes this file with `#[path]`).

use forcelab_sdk::ControllerError;
use nalgebra::{Matrix6, Vector6};

use crate::cartesian::Services;

/// A fake arm: `x = A q` (identity orientation), `J = A`, `J̇θ̇ = b`, `D = 2 I`, `h = 0.1 θ̇`,
/// `g = (1, 2, …, 6)`.
pub struct Fake {
    /// `A`.
    pub a: Matrix6<f64>,
}

/// `b = J̇θ̇`.
pub const JDQD: [f64; 6] = [0.5, -0.5, 0.0, 0.1, 0.0, 0.0];

/// `g`.
pub fn gravity() -> Vector6<f64> {
    Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0)
}

impl Fake {
    /// The fake; `singular` makes columns 4 and 6 of `A` equal (j4 ∥ j6).
    pub fn new(singular: bool) -> Self {
        let mut a = Matrix6::from_diagonal(&Vector6::new(1.0, 2.0, 1.5, 1.0, 0.5, 1.0));
        a[(0, 1)] = 0.3;
        a[(2, 0)] = -0.2;
        if singular {
            let column = a.column(3).into_owned();
            a.set_column(5, &column);
        }
        Self { a }
    }
}

impl Services for Fake {
    fn link_pose(&self, q: &[f64], _: usize) -> Result<[f64; 16], ControllerError> {
        let x = self.a * Vector6::from_column_slice(q);
        let mut m = [0.0; 16];
        for i in [0, 5, 10, 15] {
            m[i] = 1.0;
        }
        m[12..15].copy_from_slice(&x.as_slice()[..3]);
        Ok(m)
    }
    fn jacobian(&self, _: &[f64], _: usize, out: &mut [f64]) -> Result<(), ControllerError> {
        out.copy_from_slice(self.a.as_slice());
        Ok(())
    }
    fn jdot_qdot(&self, _: &[f64], _: &[f64], _: usize) -> Result<[f64; 6], ControllerError> {
        Ok(JDQD)
    }
    fn gravity(&self, _: &[f64], out: &mut [f64]) -> Result<(), ControllerError> {
        out.copy_from_slice(gravity().as_slice());
        Ok(())
    }
    fn inverse_dynamics(
        &self,
        _: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ControllerError> {
        for (i, o) in out.iter_mut().enumerate() {
            *o = 2.0 * qdd[i] + 0.1 * qd[i] + gravity()[i];
        }
        Ok(())
    }
}
