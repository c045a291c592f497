//! Safe wrapper of the host's model services (`fl_model`).

use crate::abi::{FlModel, FlStatus, FL_OK};
use crate::ControllerError;

/// The model services on the controller's nominal model: kinematics and rigid-body dynamics,
/// independent of the physics engine. World frame = the robot's base frame.
///
/// Obtained from [`CreateContext::model`](crate::CreateContext::model); valid for the life of the
/// instance (the host keeps the services alive until destroy), so a controller may keep a copy.
/// Every call checks the slice lengths and maps a non-OK status to a [`ControllerError`].
#[derive(Debug, Clone, Copy)]
pub struct Model {
    raw: FlModel,
    n_joints: usize,
    n_links: usize,
}

impl Model {
    /// Wraps the host's services.
    ///
    /// # Safety
    /// `raw.ctx` and the function pointers must follow the ABI contract (callable with buffers
    /// of the stated lengths for `n_joints` joints and `n_links` links) until the instance is
    /// destroyed.
    pub(crate) unsafe fn from_raw(raw: FlModel, n_joints: usize, n_links: usize) -> Self {
        Self {
            raw,
            n_joints,
            n_links,
        }
    }

    /// Number of joints (length of q, q̇, q̈ and τ).
    pub fn n_joints(&self) -> usize {
        self.n_joints
    }

    /// Number of links (valid link indices are `0..n_links`).
    pub fn n_links(&self) -> usize {
        self.n_links
    }

    fn check_len(
        &self,
        service: &str,
        what: &str,
        len: usize,
        expected: usize,
    ) -> Result<(), ControllerError> {
        if len == expected {
            Ok(())
        } else {
            Err(ControllerError::new(format!(
                "model service `{service}`: `{what}` has {len} entries, expected {expected}"
            )))
        }
    }

    fn check_q(&self, service: &str, what: &str, v: &[f64]) -> Result<(), ControllerError> {
        self.check_len(service, what, v.len(), self.n_joints)
    }

    fn check_link(&self, service: &str, link: usize) -> Result<(), ControllerError> {
        if link < self.n_links {
            Ok(())
        } else {
            Err(ControllerError::new(format!(
                "model service `{service}`: link index {link} out of range (the model has {} links)",
                self.n_links
            )))
        }
    }

    fn check_status(service: &str, status: FlStatus) -> Result<(), ControllerError> {
        if status == FL_OK {
            Ok(())
        } else {
            Err(ControllerError::new(format!(
                "model service `{service}` failed (status {status})"
            )))
        }
    }

    /// World pose of link frame `link` as a column-major 4×4 homogeneous matrix.
    pub fn link_pose(&self, q: &[f64], link: usize) -> Result<[f64; 16], ControllerError> {
        self.check_q("link_pose", "q", q)?;
        self.check_link("link_pose", link)?;
        let mut pose = [0.0; 16];
        // SAFETY: q has n_joints entries and pose 16, as the ABI states; link is in range; the
        // host keeps ctx and the service valid until destroy (contract of `from_raw`).
        let status =
            unsafe { (self.raw.link_pose)(self.raw.ctx, q.as_ptr(), link, pose.as_mut_ptr()) };
        Self::check_status("link_pose", status)?;
        Ok(pose)
    }

    /// Geometric Jacobian of the origin of link frame `link` into `out` (6×n, column-major,
    /// rows vx vy vz wx wy wz).
    pub fn jacobian(&self, q: &[f64], link: usize, out: &mut [f64]) -> Result<(), ControllerError> {
        self.check_q("jacobian", "q", q)?;
        self.check_link("jacobian", link)?;
        self.check_len("jacobian", "out", out.len(), 6 * self.n_joints)?;
        // SAFETY: q has n_joints entries and out 6·n_joints; link is in range; services valid
        // until destroy (contract of `from_raw`).
        let status =
            unsafe { (self.raw.jacobian)(self.raw.ctx, q.as_ptr(), link, out.as_mut_ptr()) };
        Self::check_status("jacobian", status)
    }

    /// J̇·q̇ of the origin of link frame `link` (vx vy vz wx wy wz rows).
    pub fn jdot_qdot(
        &self,
        q: &[f64],
        qd: &[f64],
        link: usize,
    ) -> Result<[f64; 6], ControllerError> {
        self.check_q("jdot_qdot", "q", q)?;
        self.check_q("jdot_qdot", "qd", qd)?;
        self.check_link("jdot_qdot", link)?;
        let mut out = [0.0; 6];
        // SAFETY: q and qd have n_joints entries, out 6; link is in range; services valid until
        // destroy (contract of `from_raw`).
        let status = unsafe {
            (self.raw.jdot_qdot)(
                self.raw.ctx,
                q.as_ptr(),
                qd.as_ptr(),
                link,
                out.as_mut_ptr(),
            )
        };
        Self::check_status("jdot_qdot", status)?;
        Ok(out)
    }

    /// Joint-space mass matrix M(q) into `out` (n×n, column-major).
    pub fn mass_matrix(&self, q: &[f64], out: &mut [f64]) -> Result<(), ControllerError> {
        self.check_q("mass_matrix", "q", q)?;
        self.check_len(
            "mass_matrix",
            "out",
            out.len(),
            self.n_joints * self.n_joints,
        )?;
        // SAFETY: q has n_joints entries and out n_joints²; services valid until destroy
        // (contract of `from_raw`).
        let status = unsafe { (self.raw.mass_matrix)(self.raw.ctx, q.as_ptr(), out.as_mut_ptr()) };
        Self::check_status("mass_matrix", status)
    }

    /// Gravity torques g(q) into `out`, N·m or N.
    pub fn gravity(&self, q: &[f64], out: &mut [f64]) -> Result<(), ControllerError> {
        self.check_q("gravity", "q", q)?;
        self.check_q("gravity", "out", out)?;
        // SAFETY: q and out have n_joints entries; services valid until destroy (contract of
        // `from_raw`).
        let status = unsafe { (self.raw.gravity)(self.raw.ctx, q.as_ptr(), out.as_mut_ptr()) };
        Self::check_status("gravity", status)
    }

    /// Coriolis and centrifugal torques h(q, q̇) into `out`, N·m or N.
    pub fn coriolis(&self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ControllerError> {
        self.check_q("coriolis", "q", q)?;
        self.check_q("coriolis", "qd", qd)?;
        self.check_q("coriolis", "out", out)?;
        // SAFETY: q, qd and out have n_joints entries; services valid until destroy (contract of
        // `from_raw`).
        let status =
            unsafe { (self.raw.coriolis)(self.raw.ctx, q.as_ptr(), qd.as_ptr(), out.as_mut_ptr()) };
        Self::check_status("coriolis", status)
    }

    /// Inverse dynamics τ = M(q)q̈ + h(q, q̇) + g(q) into `out`, N·m or N.
    pub fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ControllerError> {
        self.check_q("inverse_dynamics", "q", q)?;
        self.check_q("inverse_dynamics", "qd", qd)?;
        self.check_q("inverse_dynamics", "qdd", qdd)?;
        self.check_q("inverse_dynamics", "out", out)?;
        // SAFETY: q, qd, qdd and out have n_joints entries; services valid until destroy
        // (contract of `from_raw`).
        let status = unsafe {
            (self.raw.inverse_dynamics)(
                self.raw.ctx,
                q.as_ptr(),
                qd.as_ptr(),
                qdd.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        Self::check_status("inverse_dynamics", status)
    }
}

#[cfg(test)]
mod tests {
    use std::ffi::c_void;

    use super::*;

    unsafe extern "C" fn pose(
        _: *mut c_void,
        q: *const f64,
        link: usize,
        out: *mut f64,
    ) -> FlStatus {
        // SAFETY: the wrapper passes 1 joint and a 16-entry pose.
        unsafe {
            out.write_bytes(0, 16);
            *out.add(12) = *q + link as f64; // x translation
        }
        FL_OK
    }
    fn model() -> Model {
        let raw = FlModel {
            link_pose: pose,
            ..FlModel::UNAVAILABLE
        };
        // SAFETY: the services above follow the contract for 1 joint and 2 links.
        unsafe { Model::from_raw(raw, 1, 2) }
    }

    #[test]
    fn calls_services_and_checks_lengths_links_and_statuses() {
        let m = model();
        assert_eq!(m.link_pose(&[0.5], 1).map(|p| p[12]), Ok(1.5));
        let err = |r: Result<(), ControllerError>| r.map_err(|e| e.to_string());
        assert_eq!(
            m.link_pose(&[0.5], 2).map_err(|e| e.to_string()),
            Err(
                "model service `link_pose`: link index 2 out of range (the model has 2 links)"
                    .into()
            )
        );
        assert_eq!(
            err(m.gravity(&[0.0, 1.0], &mut [0.0])),
            Err("model service `gravity`: `q` has 2 entries, expected 1".into())
        );
        assert_eq!(
            err(m.jacobian(&[0.0], 0, &mut [0.0; 5])),
            Err("model service `jacobian`: `out` has 5 entries, expected 6".into())
        );
        assert_eq!(
            err(m.mass_matrix(&[0.0], &mut [0.0])),
            Err("model service `mass_matrix` failed (status 3)".into())
        );
        assert!(m.jdot_qdot(&[0.0], &[0.0], 0).is_err());
        assert!(m.coriolis(&[0.0], &[0.0], &mut [0.0]).is_err());
        assert!(m
            .inverse_dynamics(&[0.0], &[0.0], &[0.0], &mut [0.0])
            .is_err());
    }
}
