//! Python controllers: an object of a `forcelab.Controller` subclass driven as a
//! [`ControllerBackend`], called into Python (with the GIL) at every control tick.

use crate::declare::declared;
use crate::errors::scene_error;
use crate::model::Model;
use crate::values::python_of_param;
use forcelab_host::declared_params::{check_change, checked_params};
use forcelab_host::ServiceUse;
use forcelab_runtime::{ControllerBackend, GivenController, HostError, Measurement, StepOutcome};
use forcelab_scene::Scene as EngineScene;
use forcelab_sdk::{Channel, CommandKind, DeclView, ParamValue};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::sync::{Arc, Mutex};

/// What a Python controller gets at a tick (`step(inputs)`): all measured, none of it ground
/// truth, exactly what a plugin gets.
#[pyclass(module = "forcelab", name = "Inputs", frozen)]
pub struct Inputs {
    /// Control tick counter.
    #[pyo3(get)]
    tick: u64,
    /// Tick time, s.
    #[pyo3(get)]
    time_s: f64,
    /// Measured joint positions, rad (or m), one per joint.
    #[pyo3(get)]
    q: Vec<f64>,
    /// Measured wrench `[fx, fy, fz, tx, ty, tz]` (N, N·m) in the sensor frame; `None`
    /// without a sensor or before its first sample.
    #[pyo3(get)]
    wrench: Option<Vec<f64>>,
    /// Age of the sample behind `wrench`, s.
    #[pyo3(get)]
    wrench_age_s: f64,
    /// Raw strain gauges of that sample, when modelled.
    #[pyo3(get)]
    gauges: Option<Vec<f64>>,
    /// The host's joint velocity estimate, when enabled.
    #[pyo3(get)]
    qd_est: Option<Vec<f64>>,
    /// Reference channel values at the tick, by name.
    #[pyo3(get)]
    references: Py<PyDict>,
    /// The nominal model's kinematics and dynamics (`forcelab.Model`).
    #[pyo3(get)]
    model: Py<Model>,
}

#[pymethods]
impl Inputs {
    fn __repr__(&self) -> String {
        format!(
            "Inputs(tick={}, time_s={}, q={:?}, wrench={:?})",
            self.tick, self.time_s, self.q, self.wrench
        )
    }
}

/// A Python controller, declared and initialised, ready to be given to a run.
pub struct PyController {
    object: Py<PyAny>,
    name: String,
    version: String,
    channels: Vec<Channel>,
    /// The eq. 27 windows behind its axis-velocity channel, as it declares them.
    velocity_windows: Vec<f64>,
    /// The parameters it declares (`None`: none, and `set_param` is its own to check).
    params: Option<Vec<DeclView>>,
    n_joints: usize,
    references: Vec<String>,
    model: Py<Model>,
    /// The Python exception that ended the run, for the caller to chain.
    pub failure: Arc<Mutex<Option<PyErr>>>,
}

impl PyController {
    /// `object`'s declarations (`declare()`), then `init(config)` with the scene's
    /// parameters, joints, references and rates.
    pub fn new(py: Python<'_>, object: Bound<'_, PyAny>, scene: &EngineScene) -> PyResult<Self> {
        let class = object.get_type();
        let name: String = match object.getattr("name") {
            Ok(n) if !n.is_none() => n.extract()?,
            _ => class.name()?.extract()?,
        };
        let version: String = match object.getattr("version") {
            Ok(v) if !v.is_none() => v.str()?.extract()?,
            _ => "0".into(),
        };
        let declared = declared(&object.call_method0("declare")?)?;
        let prepared =
            forcelab_runtime::prepare(scene).map_err(|e| crate::errors::run_error(&e))?;
        let n_joints = prepared.robot.joint_names.len();
        let checked = checked_params(scene, declared.params.as_deref(), &name, n_joints)
            .map_err(|e| scene_error(&e))?;
        let model = Py::new(
            py,
            Model::new(prepared.nominal.clone(), scene.robot.tool_link.as_deref()),
        )?;
        let config = PyDict::new(py);
        let params = PyDict::new(py);
        for (k, v) in &checked {
            params.set_item(k, python_of_param(py, v)?)?;
        }
        config.set_item("params", params)?;
        config.set_item("joints", prepared.robot.joint_names.clone())?;
        config.set_item("references", prepared.references.clone())?;
        config.set_item("control_period_s", scene.timing.control_period_s)?;
        config.set_item("duration_s", scene.duration_s)?;
        config.set_item("seed", scene.seed)?;
        config.set_item("model", model.clone_ref(py))?;
        let robot = &prepared.robot;
        let link_name = |i: Option<usize>| i.and_then(|i| robot.link_names.get(i).cloned());
        config.set_item("tool_link", link_name(robot.tool_link))?;
        config.set_item("sensor_link", link_name(robot.sensor_link))?;
        config.set_item("q_min", robot.q_min.clone())?;
        config.set_item("q_max", robot.q_max.clone())?;
        config.set_item("effort_max", robot.effort_max.clone())?;
        config.set_item("velocity_max", robot.velocity_max.clone())?;
        let command = match robot.command_kind {
            CommandKind::JointTorque => "torque",
            CommandKind::JointRate => "rate",
        };
        config.set_item("command", command)?;
        object.call_method1("init", (config,))?;
        Ok(Self {
            object: object.unbind(),
            name,
            version,
            channels: declared.channels,
            velocity_windows: declared.velocity_windows,
            params: declared.params,
            n_joints,
            references: prepared.references,
            model,
            failure: Arc::new(Mutex::new(None)),
        })
    }

    /// The controller as a run takes it.
    pub fn into_given(self) -> GivenController {
        GivenController {
            name: self.name.clone(),
            version: self.version.clone(),
            backend: Box::new(self),
        }
    }

    /// The Python exception as the run's error: its traceback in the message.
    fn failed(&self, py: Python<'_>, err: PyErr, tick: u64, time_s: f64) -> HostError {
        let message = traceback_of(py, &err);
        if let Ok(mut slot) = self.failure.lock() {
            *slot = Some(err);
        }
        HostError::CallFailed {
            plugin: self.name.clone(),
            call: "step",
            status: "Error",
            tick,
            time_s,
            message,
        }
    }

    fn call_step(
        &self,
        py: Python<'_>,
        input: &Measurement<'_>,
        commands: &mut [f64],
        channels: &mut [f64],
    ) -> PyResult<()> {
        let references = PyDict::new(py);
        for (name, value) in self.references.iter().zip(input.references) {
            references.set_item(name, value)?;
        }
        let inputs = Inputs {
            tick: input.tick,
            time_s: input.time_s,
            q: input.q.to_vec(),
            wrench: input.wrench.map(|w| w.to_array().to_vec()),
            wrench_age_s: input.wrench_age_s,
            gauges: input.gauges.map(|g| g.to_vec()),
            qd_est: input.qd_est.map(<[f64]>::to_vec),
            references: references.unbind(),
            model: self.model.clone_ref(py),
        };
        let out = self.object.bind(py).call_method1("step", (inputs,))?;
        let (cmd, chans) = match out.cast::<PyTuple>() {
            Ok(t) if t.len() == 2 && t.get_item(0)?.extract::<f64>().is_err() => {
                (t.get_item(0)?, Some(t.get_item(1)?))
            }
            _ => (out, None),
        };
        let values: Vec<f64> = cmd.extract().map_err(|_| {
            PyTypeError::new_err("step() returns the commands (a sequence of floats, one per joint), or (commands, channels)")
        })?;
        if values.len() != commands.len() {
            return Err(PyValueError::new_err(format!(
                "step() returned {} commands for {} joints",
                values.len(),
                commands.len()
            )));
        }
        commands.copy_from_slice(&values);
        if let Some(chans) = chans {
            if let Ok(d) = chans.cast::<PyDict>() {
                for (i, c) in self.channels.iter().enumerate() {
                    if let Some(v) = d.get_item(&c.name)? {
                        channels[i] = v.extract()?;
                    }
                }
            } else {
                let values: Vec<f64> = chans.extract()?;
                if values.len() != channels.len() {
                    return Err(PyValueError::new_err(format!(
                        "step() returned {} channel values for {} declared channels",
                        values.len(),
                        channels.len()
                    )));
                }
                channels.copy_from_slice(&values);
            }
        }
        Ok(())
    }
}

/// `err` with its traceback, as Python prints it.
pub fn traceback_of(py: Python<'_>, err: &PyErr) -> String {
    let formatted = py.import("traceback").and_then(|tb| {
        tb.call_method1(
            "format_exception",
            (err.get_type(py), err.value(py), err.traceback(py)),
        )
    });
    match formatted.and_then(|lines| lines.extract::<Vec<String>>()) {
        Ok(lines) => lines.concat().trim_end().to_string(),
        Err(_) => err.to_string(),
    }
}

impl ControllerBackend for PyController {
    fn channels(&self) -> &[Channel] {
        &self.channels
    }

    fn velocity_windows(&self) -> &[f64] {
        &self.velocity_windows
    }

    fn take_service_charges(&self) -> ServiceUse {
        self.model.get().take_use()
    }

    fn step(
        &mut self,
        input: &Measurement<'_>,
        commands: &mut [f64],
        channels: &mut [f64],
    ) -> Result<StepOutcome, HostError> {
        Python::attach(|py| {
            self.call_step(py, input, commands, channels)
                .map(|()| StepOutcome::Ok)
                .map_err(|e| self.failed(py, e, input.tick, input.time_s))
        })
    }

    fn set_param(
        &mut self,
        name: &str,
        value: &ParamValue,
        _tick: u64,
        _time_s: f64,
    ) -> Result<(), HostError> {
        Python::attach(|py| {
            let refused = |reason: String| HostError::ParamRefused {
                controller: self.name.clone(),
                name: name.to_string(),
                reason,
            };
            if self.params.is_some() {
                check_change(
                    self.params.as_deref(),
                    name,
                    value,
                    &self.name,
                    self.n_joints,
                )
                .map_err(&refused)?;
            }
            let object = self.object.bind(py);
            if !object.hasattr("set_param").unwrap_or(false) {
                return Err(refused("the controller has no set_param method".into()));
            }
            let value = python_of_param(py, value).map_err(|e| refused(e.to_string()))?;
            object
                .call_method1("set_param", (name, value))
                .map(|_| ())
                .map_err(|e| refused(e.to_string()))
        })
    }
}

/// The controller a scene names with `controller.python = "module:Class"`: the module imported
/// (the scene's directory first on `sys.path`) and the class instantiated without arguments;
/// `None` when the scene names a plugin. A failure is a `SceneError` at `controller.python`
/// with the Python exception as its cause.
pub fn scene_controller<'py>(
    py: Python<'py>,
    scene: &EngineScene,
) -> PyResult<Option<Bound<'py, PyAny>>> {
    let Some(class) = &scene.controller.python else {
        return Ok(None);
    };
    let located = |what: String, cause: PyErr| {
        let err = scene_error(&scene.error_at("controller.python", what));
        err.set_cause(py, Some(cause));
        err
    };
    let dir = std::fs::canonicalize(&scene.dir).unwrap_or_else(|_| scene.dir.clone());
    let dir = dir.to_string_lossy().into_owned();
    let path = py.import("sys")?.getattr("path")?;
    if !path.contains(&dir)? {
        path.call_method1("insert", (0, &dir))?;
    }
    let module = py
        .import("importlib")?
        .call_method1("import_module", (&class.module,))
        .map_err(|e| {
            let what = format!(
                "cannot import module `{}` (looked up from {dir} and sys.path): {e}",
                class.module
            );
            located(what, e)
        })?;
    let object = module
        .getattr(class.class.as_str())
        .and_then(|c| c.call0())
        .map_err(|e| {
            let what = format!(
                "cannot make a `{}` of module `{}`: {e}",
                class.class, class.module
            );
            located(what, e)
        })?;
    Ok(Some(object))
}
