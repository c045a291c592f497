//! A Python controller's `declare()`: its log channels (with roles) and its parameters (with
//! kinds, units, ranges and defaults), read into the types a plugin's ABI 1.2 declarations are
//! read into, so one checker serves both.

use forcelab_sdk::abi::{
    FL_PARAM_BOOL, FL_PARAM_NUMBER, FL_PARAM_NUMBER_ARRAY, FL_PARAM_NUMBER_OR_ARRAY,
    FL_PARAM_PER_JOINT, FL_PARAM_STRING,
};
use forcelab_sdk::{Channel, ChannelRole, DeclView, ParamKind};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// What `declare()` returned.
#[derive(Default)]
pub struct Declared {
    /// The channels it writes, in order.
    pub channels: Vec<Channel>,
    /// Its parameters; `None` when it declares none (the scene's table is passed as is).
    pub params: Option<Vec<DeclView>>,
    /// The eq. 27 differencing windows behind its `axis_velocity` channel (the velocity-lag
    /// metrics read them), one per axis.
    pub velocity_windows: Vec<f64>,
}

/// Reads `declare()`'s value: `None`, or a dict with `channels` and `params`.
pub fn declared(value: &Bound<'_, PyAny>) -> PyResult<Declared> {
    if value.is_none() {
        return Ok(Declared::default());
    }
    let d = value.cast::<PyDict>().map_err(|_| {
        PyTypeError::new_err("declare() returns a dict (`channels`, `params`) or None")
    })?;
    if let Some(key) = d
        .keys()
        .iter()
        .filter_map(|k| k.extract::<String>().ok())
        .find(|k| !["channels", "params", "velocity_windows"].contains(&k.as_str()))
    {
        return Err(PyValueError::new_err(format!(
            "declare(): unknown key `{key}` (channels, params, velocity_windows)"
        )));
    }
    let mut out = Declared::default();
    if let Some(list) = d.get_item("channels")? {
        for item in list.try_iter()? {
            out.channels.push(channel_of(&item?)?);
        }
    }
    if let Some(windows) = d.get_item("velocity_windows")? {
        out.velocity_windows = windows.extract()?;
        if out
            .velocity_windows
            .iter()
            .any(|w| !(w.is_finite() && *w >= 1.0))
        {
            return Err(PyValueError::new_err(
                "declare(): velocity_windows are sample counts, each at least 1",
            ));
        }
    }
    if let Some(list) = d.get_item("params")? {
        let mut params = Vec::new();
        for item in list.try_iter()? {
            let param = param_of(&item?)?;
            if params.iter().any(|p: &DeclView| p.name == param.name) {
                return Err(PyValueError::new_err(format!(
                    "declare(): parameter `{}` is declared twice",
                    param.name
                )));
            }
            params.push(param);
        }
        out.params = Some(params);
    }
    Ok(out)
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

/// A name made of `[A-Za-z0-9_]`, as the ABI requires of channel and parameter names.
fn check_name(what: &str, name: &str) -> PyResult<()> {
    let valid = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    if valid {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "{what} name `{name}`: a {what} name is made of [A-Za-z0-9_]"
        )))
    }
}

/// `d[key]` as a string, if present.
fn text(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Option<String>> {
    d.get_item(key)?.map(|v| v.extract::<String>()).transpose()
}

/// One declared channel: `{"name", "unit", "role"}` or `(name, unit[, role])`.
fn channel_of(item: &Bound<'_, PyAny>) -> PyResult<Channel> {
    let (name, unit, role): (String, String, String) = if let Ok(d) = item.cast::<PyDict>() {
        (
            text(d, "name")?.ok_or_else(|| PyValueError::new_err("a channel needs a `name`"))?,
            text(d, "unit")?.unwrap_or_default(),
            text(d, "role")?.unwrap_or_default(),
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
    check_name("channel", &name)?;
    Ok(Channel {
        name,
        unit,
        role: role_of(&role)?,
    })
}

/// The kind named `name` and its ABI code.
fn kind_of(name: &str) -> PyResult<(ParamKind, u32)> {
    Ok(match name {
        "number" => (ParamKind::Number, FL_PARAM_NUMBER),
        "bool" => (ParamKind::Bool, FL_PARAM_BOOL),
        "string" => (ParamKind::Text, FL_PARAM_STRING),
        "number_array" => (ParamKind::Numbers, FL_PARAM_NUMBER_ARRAY),
        "per_joint" => (ParamKind::PerJoint, FL_PARAM_PER_JOINT),
        "number_or_array" => (ParamKind::NumberOrArray, FL_PARAM_NUMBER_OR_ARRAY),
        other => {
            return Err(PyValueError::new_err(format!(
                "unknown parameter kind `{other}` (number, bool, string, number_array, per_joint, number_or_array)"
            )))
        }
    })
}

const PARAM_KEYS: [&str; 10] = [
    "name",
    "kind",
    "unit",
    "doc",
    "min",
    "max",
    "min_exclusive",
    "max_exclusive",
    "default",
    "required",
];

/// One declared parameter: `{"name", "kind", "unit", "doc", "min", "max", "min_exclusive",
/// "max_exclusive", "default", "required"}` (only `name` needed; `kind` defaults to `number`).
fn param_of(item: &Bound<'_, PyAny>) -> PyResult<DeclView> {
    let d = item
        .cast::<PyDict>()
        .map_err(|_| PyTypeError::new_err("a declared parameter is a dict with a `name`"))?;
    for key in d.keys().iter() {
        let key: String = key.extract()?;
        if !PARAM_KEYS.contains(&key.as_str()) {
            return Err(PyValueError::new_err(format!(
                "declared parameter: unknown key `{key}` ({})",
                PARAM_KEYS.join(", ")
            )));
        }
    }
    let name =
        text(d, "name")?.ok_or_else(|| PyValueError::new_err("a parameter needs a `name`"))?;
    check_name("parameter", &name)?;
    let (kind, kind_code) = kind_of(&text(d, "kind")?.unwrap_or_else(|| "number".into()))?;
    let number = |key: &str, absent: f64| -> PyResult<f64> {
        Ok(d.get_item(key)?
            .map(|v| v.extract())
            .transpose()?
            .unwrap_or(absent))
    };
    let flag = |key: &str| -> PyResult<bool> {
        Ok(d.get_item(key)?
            .map(|v| v.extract())
            .transpose()?
            .unwrap_or(false))
    };
    let mut view = DeclView {
        name: name.clone(),
        kind: Some(kind),
        kind_code,
        required: flag("required")?,
        unit: text(d, "unit")?.unwrap_or_default(),
        doc: text(d, "doc")?.unwrap_or_default(),
        min: number("min", f64::NEG_INFINITY)?,
        max: number("max", f64::INFINITY)?,
        min_exclusive: flag("min_exclusive")?,
        max_exclusive: flag("max_exclusive")?,
        default_number: f64::NAN,
        default_text: None,
        default_array: None,
    };
    if let Some(default) = d.get_item("default")?.filter(|v| !v.is_none()) {
        if view.required {
            return Err(PyValueError::new_err(format!(
                "parameter `{name}`: a required parameter has no default"
            )));
        }
        set_default(&mut view, &default)?;
    }
    Ok(view)
}

/// Stores `default` in `view` as its kind holds it.
fn set_default(view: &mut DeclView, default: &Bound<'_, PyAny>) -> PyResult<()> {
    let wrong = || {
        PyTypeError::new_err(format!(
            "parameter `{}`: its default is not {}",
            view.name,
            view.kind.map_or("?", ParamKind::describe)
        ))
    };
    match view.kind {
        Some(ParamKind::Bool) => {
            let b: bool = default.extract().map_err(|_| wrong())?;
            view.default_number = f64::from(u8::from(b));
        }
        Some(ParamKind::Text) => view.default_text = Some(default.extract().map_err(|_| wrong())?),
        Some(ParamKind::Numbers) => {
            view.default_array = Some(default.extract().map_err(|_| wrong())?);
        }
        Some(ParamKind::Number | ParamKind::PerJoint) => {
            view.default_number = default.extract().map_err(|_| wrong())?;
        }
        Some(ParamKind::NumberOrArray) | None => {
            if let Ok(x) = default.extract::<f64>() {
                view.default_number = x;
            } else {
                view.default_array = Some(default.extract().map_err(|_| wrong())?);
            }
        }
    }
    Ok(())
}
