//! `inputs.model`: kinematics and dynamics of the controller's *nominal* model (the one a
//! plugin's model services compute on, with the scene's `[model_error]` applied), by
//! `forcelab-model`'s algorithms (Volpe & Khosla eqs. 7, 9, 13), as numpy arrays.

use forcelab_host::ServiceUse;
use forcelab_model::{Dynamics, RobotModel};
use nalgebra::DMatrix;
use pyo3::exceptions::{PyKeyError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::sync::Mutex;

/// The nominal model and its workspace.
struct Workspace {
    dynamics: Dynamics,
    jacobian: DMatrix<f64>,
    mass: DMatrix<f64>,
    tau: Vec<f64>,
}

/// The controller's nominal model: `jacobian(q)`, `gravity(q)`, `mass_matrix(q)`,
/// `link_pose(q)`, `inverse_dynamics(q, qd, qdd)` (RNEA) and `coriolis(q, qd)`, each on joint
/// vectors in the order of `config["joints"]`.
#[pyclass(module = "forcelab", name = "Model", frozen)]
pub struct Model {
    model: RobotModel,
    /// The scene's `robot.tool_link`, the default link of `jacobian` and `link_pose`.
    tool_link: Option<usize>,
    workspace: Mutex<Workspace>,
    /// The services used since the last tick, charged to the processor budget as a plugin's.
    used: Mutex<ServiceUse>,
}

impl Model {
    /// The nominal `model`, whose default link is `tool_link` (else its last link).
    pub fn new(model: RobotModel, tool_link: Option<&str>) -> Self {
        let n = model.dof;
        let tool_link = tool_link.and_then(|name| model.link_index(name));
        let workspace = Mutex::new(Workspace {
            dynamics: Dynamics::new(&model),
            jacobian: DMatrix::zeros(6, n),
            mass: DMatrix::zeros(n, n),
            tau: vec![0.0; n],
        });
        Self {
            model,
            tool_link,
            workspace,
            used: Mutex::new(ServiceUse::default()),
        }
    }

    /// The services used since the last call, cleared.
    pub fn take_use(&self) -> ServiceUse {
        self.used
            .lock()
            .map(|mut u| std::mem::take(&mut *u))
            .unwrap_or_default()
    }

    fn note(&self, mark: impl FnOnce(&mut ServiceUse)) {
        if let Ok(mut u) = self.used.lock() {
            mark(&mut u);
        }
    }

    fn vector(&self, name: &str, v: &[f64]) -> PyResult<()> {
        if v.len() != self.model.dof {
            return Err(PyValueError::new_err(format!(
                "{name} has {} values; the model has {} joints",
                v.len(),
                self.model.dof
            )));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(PyValueError::new_err(format!("{name} is not finite")));
        }
        Ok(())
    }

    fn link(&self, link: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
        let last = self.model.links.len().saturating_sub(1);
        let Some(link) = link.filter(|l| !l.is_none()) else {
            return Ok(self.tool_link.unwrap_or(last));
        };
        if let Ok(name) = link.extract::<String>() {
            return self
                .model
                .link_index(&name)
                .ok_or_else(|| PyKeyError::new_err(format!("no link `{name}` in the model")));
        }
        let index: usize = link.extract()?;
        if index > last {
            return Err(PyValueError::new_err(format!(
                "link {index}: the model has {} links",
                last + 1
            )));
        }
        Ok(index)
    }

    /// Checks `q` and resolves `link` for a kinematics service, noting its use.
    fn kinematics_input(&self, q: &[f64], link: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
        self.vector("q", q)?;
        let link = self.link(link)?;
        self.note(|u| u.kinematics = true);
        Ok(link)
    }

    fn with<T>(&self, f: impl FnOnce(&mut Workspace, &RobotModel) -> T) -> PyResult<T> {
        let mut w = self
            .workspace
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the model's workspace is poisoned"))?;
        Ok(f(&mut w, &self.model))
    }
}

/// `values` (row-major, `rows` × `cols`) as a numpy array (1-D when `rows` is 0).
fn array<'py>(py: Python<'py>, values: Vec<f64>, rows: usize) -> PyResult<Bound<'py, PyAny>> {
    let np = py.import("numpy")?;
    let a = np.call_method1("array", (values,))?;
    if rows == 0 {
        return Ok(a);
    }
    a.call_method1("reshape", (rows, -1))
}

/// `m` as row-major values.
fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

#[pymethods]
impl Model {
    /// Joints (degrees of freedom) of the model.
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof
    }

    /// Link names, by index.
    #[getter]
    fn link_names(&self) -> Vec<String> {
        self.model.links.iter().map(|l| l.name.clone()).collect()
    }

    /// Geometric Jacobian (6 × dof; rows vx vy vz wx wy wz in the root frame) of the origin of
    /// `link` (a name or index; default the scene's `robot.tool_link`, else the last link) at
    /// `q` (Volpe & Khosla eq. 13).
    #[pyo3(signature = (q, link=None))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: Vec<f64>,
        link: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let link = self.kinematics_input(&q, link)?;
        let values = self.with(|w, m| {
            w.dynamics.jacobian(m, &q, link, &mut w.jacobian);
            row_major(&w.jacobian)
        })?;
        array(py, values, 6)
    }

    /// Pose of `link`'s frame in the root frame at `q`, a 4 × 4 homogeneous transform (m).
    #[pyo3(signature = (q, link=None))]
    fn link_pose<'py>(
        &self,
        py: Python<'py>,
        q: Vec<f64>,
        link: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let link = self.kinematics_input(&q, link)?;
        let values = self.with(|w, m| {
            let pose = w.dynamics.link_poses(m, &q).get(link).copied()?;
            let h = pose.to_homogeneous();
            Some(row_major(&DMatrix::from_iterator(4, 4, h.iter().copied())))
        })?;
        let values = values.ok_or_else(|| PyValueError::new_err(format!("no link {link}")))?;
        array(py, values, 4)
    }

    /// Joint-space mass matrix D(q) (dof × dof; Volpe & Khosla eq. 7).
    fn mass_matrix<'py>(&self, py: Python<'py>, q: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
        self.vector("q", &q)?;
        let n = self.model.dof;
        self.note(|u| u.dynamics = true);
        let values = self.with(|w, m| {
            w.dynamics.mass_matrix(m, &q, &mut w.mass);
            row_major(&w.mass)
        })?;
        array(py, values, n)
    }

    /// Gravity torques g(q), N·m or N (Volpe & Khosla eq. 9).
    fn gravity<'py>(&self, py: Python<'py>, q: Vec<f64>) -> PyResult<Bound<'py, PyAny>> {
        self.vector("q", &q)?;
        self.note(|u| u.gravity = true);
        let values = self.with(|w, m| {
            w.dynamics.gravity_torques(m, &q, &mut w.tau);
            w.tau.clone()
        })?;
        array(py, values, 0)
    }

    /// Coriolis and centripetal torques h(q, qd) without gravity, N·m or N (eq. 7).
    fn coriolis<'py>(
        &self,
        py: Python<'py>,
        q: Vec<f64>,
        qd: Vec<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.vector("q", &q)?;
        self.vector("qd", &qd)?;
        self.note(|u| u.dynamics = true);
        let values = self.with(|w, m| {
            w.dynamics.coriolis_torques(m, &q, &qd, &mut w.tau);
            w.tau.clone()
        })?;
        array(py, values, 0)
    }

    /// Inverse dynamics τ = D(q)·qdd + h(q, qd) + g(q) by recursive Newton–Euler (eq. 7),
    /// N·m or N; no friction or damping.
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: Vec<f64>,
        qd: Vec<f64>,
        qdd: Vec<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        self.vector("q", &q)?;
        self.vector("qd", &qd)?;
        self.vector("qdd", &qdd)?;
        self.note(|u| u.dynamics = true);
        let values = self.with(|w, m| {
            w.dynamics.inverse_dynamics(m, &q, &qd, &qdd, &mut w.tau);
            w.tau.clone()
        })?;
        array(py, values, 0)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(robot={:?}, dof={}, links={})",
            self.model.name,
            self.model.dof,
            self.model.links.len()
        )
    }
}
