//! Model services handed to plugins: kinematics and dynamics of the controller's *nominal*
//! model, computed by `forcelab-model` (nalgebra), independent of Rapier's solver.

use forcelab_model::{Dynamics, RobotModel};
use forcelab_sdk::abi::{FlModel, FlStatus, FL_ERROR, FL_OK};
use nalgebra::DMatrix;
use std::cell::RefCell;
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Scratch space reused by every call, so the services never allocate.
struct Scratch {
    dynamics: Dynamics,
    jacobian: DMatrix<f64>,
    mass: DMatrix<f64>,
}

/// Which services a plugin used, for the processor model's charges.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ServiceUse {
    /// Forward kinematics or Jacobian (`fkj`).
    pub kinematics: bool,
    /// Gravity torques (`gravcomp`).
    pub gravity: bool,
    /// Inverse dynamics, mass matrix or Coriolis terms (`invdynamics`).
    pub dynamics: bool,
}

impl ServiceUse {
    /// The cost-table routine of each service, in the order of [`ServiceUse::used`].
    pub const ROUTINES: [&'static str; 3] = ["fkj", "gravcomp", "invdynamics"];

    /// Whether each service of [`ServiceUse::ROUTINES`] was used.
    pub fn used(&self) -> [bool; 3] {
        [self.kinematics, self.gravity, self.dynamics]
    }

    /// The cost-table routines these uses stand for.
    pub fn routines(&self) -> impl Iterator<Item = &'static str> {
        Self::ROUTINES
            .into_iter()
            .zip(self.used())
            .filter_map(|(name, used)| used.then_some(name))
    }
}

/// The nominal model and its workspace. Boxed by the instance; `FlModel::ctx` points at it.
pub struct ModelServices {
    model: RobotModel,
    scratch: RefCell<Scratch>,
    used: std::cell::Cell<ServiceUse>,
}

impl ModelServices {
    /// Wraps a nominal model.
    pub fn new(model: RobotModel) -> Box<Self> {
        let n = model.dof;
        let scratch = RefCell::new(Scratch {
            dynamics: Dynamics::new(&model),
            jacobian: DMatrix::zeros(6, n),
            mass: DMatrix::zeros(n, n),
        });
        Box::new(Self {
            model,
            scratch,
            used: std::cell::Cell::new(ServiceUse::default()),
        })
    }

    /// The services used since the last call, and clears them.
    pub fn take_use(&self) -> ServiceUse {
        self.used.replace(ServiceUse::default())
    }

    fn note(&self, mark: impl FnOnce(&mut ServiceUse)) {
        let mut used = self.used.get();
        mark(&mut used);
        self.used.set(used);
    }

    /// The function table for this context. `self` must outlive every use of the table.
    pub fn table(&self) -> FlModel {
        FlModel {
            struct_size: std::mem::size_of::<FlModel>() as u32,
            ctx: (self as *const Self).cast_mut().cast::<c_void>(),
            link_pose,
            jacobian,
            jdot_qdot,
            mass_matrix,
            gravity,
            coriolis,
            inverse_dynamics,
        }
    }
}

/// Runs `f` on the context with panics and re-entrant calls turned into `FL_ERROR`.
///
/// # Safety
/// `ctx` must be the `ctx` of a table made by [`ModelServices::table`] whose services are alive.
unsafe fn with_services(
    ctx: *mut c_void,
    mark: fn(&mut ServiceUse),
    f: impl FnOnce(&RobotModel, &mut Scratch) -> bool,
) -> FlStatus {
    if ctx.is_null() {
        return FL_ERROR;
    }
    // SAFETY: per this function's contract, ctx points at a live ModelServices.
    let services = unsafe { &*ctx.cast::<ModelServices>() };
    services.note(mark);
    let result = catch_unwind(AssertUnwindSafe(|| {
        let Ok(mut scratch) = services.scratch.try_borrow_mut() else {
            return false;
        };
        f(&services.model, &mut scratch)
    }));
    match result {
        Ok(true) => FL_OK,
        _ => FL_ERROR,
    }
}

/// A `&[f64]` of `n` values from a plugin pointer, or `None` if null.
///
/// # Safety
/// A non-null `ptr` must point at `n` readable doubles for the duration of the call.
unsafe fn input<'a>(ptr: *const f64, n: usize) -> Option<&'a [f64]> {
    // SAFETY: caller contract; null is rejected.
    (!ptr.is_null()).then(|| unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A `&mut [f64]` of `n` values from a plugin pointer, or `None` if null.
///
/// # Safety
/// A non-null `ptr` must point at `n` writable doubles for the duration of the call.
unsafe fn output<'a>(ptr: *mut f64, n: usize) -> Option<&'a mut [f64]> {
    // SAFETY: caller contract; null is rejected.
    (!ptr.is_null()).then(|| unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

unsafe extern "C" fn link_pose(
    ctx: *mut c_void,
    q: *const f64,
    link: usize,
    out: *mut f64,
) -> FlStatus {
    // SAFETY: the ABI contract: q has n entries, out has 16; ctx comes from our table.
    unsafe {
        with_services(
            ctx,
            |u| u.kinematics = true,
            |m, s| {
                let (Some(q), Some(out)) = (input(q, m.dof), output(out, 16)) else {
                    return false;
                };
                let Some(pose) = s.dynamics.link_poses(m, q).get(link) else {
                    return false;
                };
                out.copy_from_slice(pose.to_homogeneous().as_slice());
                true
            },
        )
    }
}

unsafe extern "C" fn jacobian(
    ctx: *mut c_void,
    q: *const f64,
    link: usize,
    out: *mut f64,
) -> FlStatus {
    // SAFETY: the ABI contract: q has n entries, out has 6·n; ctx comes from our table.
    unsafe {
        with_services(
            ctx,
            |u| u.kinematics = true,
            |m, s| {
                let (Some(q), Some(out)) = (input(q, m.dof), output(out, 6 * m.dof)) else {
                    return false;
                };
                if link >= m.links.len() {
                    return false;
                }
                s.dynamics.jacobian(m, q, link, &mut s.jacobian);
                out.copy_from_slice(s.jacobian.as_slice());
                true
            },
        )
    }
}

unsafe extern "C" fn jdot_qdot(
    ctx: *mut c_void,
    q: *const f64,
    qd: *const f64,
    link: usize,
    out: *mut f64,
) -> FlStatus {
    // SAFETY: the ABI contract: q, qd have n entries, out has 6; ctx comes from our table.
    unsafe {
        with_services(
            ctx,
            |u| u.kinematics = true,
            |m, s| {
                let (Some(q), Some(qd), Some(out)) =
                    (input(q, m.dof), input(qd, m.dof), output(out, 6))
                else {
                    return false;
                };
                if link >= m.links.len() {
                    return false;
                }
                out.copy_from_slice(s.dynamics.jdot_qdot(m, q, qd, link).as_slice());
                true
            },
        )
    }
}

unsafe extern "C" fn mass_matrix(ctx: *mut c_void, q: *const f64, out: *mut f64) -> FlStatus {
    // SAFETY: the ABI contract: q has n entries, out has n·n; ctx comes from our table.
    unsafe {
        with_services(
            ctx,
            |u| u.dynamics = true,
            |m, s| {
                let (Some(q), Some(out)) = (input(q, m.dof), output(out, m.dof * m.dof)) else {
                    return false;
                };
                s.dynamics.mass_matrix(m, q, &mut s.mass);
                out.copy_from_slice(s.mass.as_slice());
                true
            },
        )
    }
}

unsafe extern "C" fn gravity(ctx: *mut c_void, q: *const f64, out: *mut f64) -> FlStatus {
    // SAFETY: the ABI contract: q and out have n entries; ctx comes from our table.
    unsafe {
        with_services(
            ctx,
            |u| u.gravity = true,
            |m, s| {
                let (Some(q), Some(out)) = (input(q, m.dof), output(out, m.dof)) else {
                    return false;
                };
                s.dynamics.gravity_torques(m, q, out);
                true
            },
        )
    }
}

unsafe extern "C" fn coriolis(
    ctx: *mut c_void,
    q: *const f64,
    qd: *const f64,
    out: *mut f64,
) -> FlStatus {
    // SAFETY: the ABI contract: q, qd and out have n entries; ctx comes from our table.
    unsafe {
        with_services(
            ctx,
            |u| u.dynamics = true,
            |m, s| {
                let (Some(q), Some(qd), Some(out)) =
                    (input(q, m.dof), input(qd, m.dof), output(out, m.dof))
                else {
                    return false;
                };
                s.dynamics.coriolis_torques(m, q, qd, out);
                true
            },
        )
    }
}

unsafe extern "C" fn inverse_dynamics(
    ctx: *mut c_void,
    q: *const f64,
    qd: *const f64,
    qdd: *const f64,
    out: *mut f64,
) -> FlStatus {
    // SAFETY: the ABI contract: q, qd, qdd and out have n entries; ctx comes from our table.
    unsafe {
        with_services(
            ctx,
            |u| u.dynamics = true,
            |m, s| {
                let n = m.dof;
                let (Some(q), Some(qd), Some(qdd), Some(out)) =
                    (input(q, n), input(qd, n), input(qdd, n), output(out, n))
                else {
                    return false;
                };
                s.dynamics.inverse_dynamics(m, q, qd, qdd, out);
                true
            },
        )
    }
}
