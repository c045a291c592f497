//! Python controllers: an object of a `forcelab.Controller` subclass driven as a
//! [`ControllerBackend`], called into Python (with the GIL) at every control tick.

use crate::values::python_of_param;
use forcelab_runtime::{ControllerBackend, GivenController, HostError, Measurement, StepOutcome};
use forcelab_scene::Scene as EngineScene;
use forcelab_sdk::{Channel, ChannelRole, ParamValue};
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
    references: Vec<String>,
    /// The Python exception that ended the run, for the caller to chain.
    pub failure: Arc<Mutex<Option<PyErr>>>,
}

fn role_of(name: &str) -> PyResult<ChannelRole> {
    Ok(match name {
        "" | "none" => ChannelRole::None,
        "regime" => ChannelRole::Regime,
        "axis_force" => ChannelRole::AxisForce,
        "filtered_force" => ChannelRole::FilteredForce,
        "axis_velocity" => ChannelRole::AxisVelocity,
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown channel role `{other}` (none, regime, axis_force, filtered_force, axis_velocity)"
            )))
        }
    })
}

/// One declared channel: `{"name", "unit", "role"}` or `(name, unit[, role])`.
fn channel_of(item: &Bound<'_, PyAny>) -> PyResult<Channel> {
    let (name, unit, role): (String, String, String) = if let Ok(d) = item.cast::<PyDict>() {
        let get = |k: &str| -> PyResult<Option<String>> {
            d.get_item(k)?.map(|v| v.extract::<String>()).transpose()
        };
        (
            get("name")?.ok_or_else(|| PyValueError::new_err("a channel needs a `name`"))?,
            get("unit")?.unwrap_or_default(),
            get("role")?.unwrap_or_default(),
        )
    } else {
        let t: Vec<String> = item.extract()?;
        match t.as_slice() {
            [n, u] => (n.clone(), u.clone(), String::new()),
            [n, u, r] => (n.clone(), u.clone(), r.clone()),
            _ => {
                return Err(PyTypeError::new_err(
                    "a channel is (name, unit) or (name, unit, role)",
                ))
            }
        }
    };
    let valid_name =
        !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !valid_name {
        return Err(PyValueError::new_err(format!(
            "channel name `{name}`: a channel name is made of [A-Za-z0-9_]"
        )));
    }
    Ok(Channel {
        name,
        unit,
        role: role_of(&role)?,
    })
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
        let declared = object.call_method0("declare")?;
        let mut channels = Vec::new();
        if !declared.is_none() {
            let d = declared.cast::<PyDict>().map_err(|_| {
                PyTypeError::new_err("declare() returns a dict (`channels`, `params`) or None")
            })?;
            if let Some(list) = d.get_item("channels")? {
                for item in list.try_iter()? {
                    channels.push(channel_of(&item?)?);
                }
            }
        }
        let prepared =
            forcelab_runtime::prepare(scene).map_err(|e| crate::errors::run_error(&e))?;
        let config = PyDict::new(py);
        let params = PyDict::new(py);
        for (k, v) in &scene.controller.params {
            params.set_item(k, python_of_param(py, v)?)?;
        }
        config.set_item("params", params)?;
        config.set_item("joints", prepared.robot.joint_names.clone())?;
        config.set_item("references", prepared.references.clone())?;
        config.set_item("control_period_s", scene.timing.control_period_s)?;
        config.set_item("duration_s", scene.duration_s)?;
        config.set_item("seed", scene.seed)?;
        object.call_method1("init", (config,))?;
        Ok(Self {
            object: object.unbind(),
            name,
            version,
            channels,
            references: prepared.references,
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
