//! Values between Python and forcelab: TOML values of scenes, controller parameter values,
//! and JSON documents (`summary.json`, `manifest.json`).

use forcelab_sdk::ParamValue;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// A Python value as a TOML value: bool, int, float, str, list/tuple, dict.
pub fn toml_of_python(value: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if value.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(value.extract()?));
    }
    if value.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(value.extract()?));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            table.insert(k.extract::<String>()?, toml_of_python(&v)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let items = value
            .try_iter()?
            .map(|v| toml_of_python(&v?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    if value.is_instance_of::<PyFloat>() || value.hasattr("__float__")? {
        let x: f64 = value.extract()?;
        if !x.is_finite() {
            return Err(PyValueError::new_err(format!(
                "{x} is not a finite number (a scene holds finite numbers)"
            )));
        }
        return Ok(toml::Value::Float(x));
    }
    Err(PyTypeError::new_err(format!(
        "cannot put a {} in a scene (bool, int, float, str, list or dict)",
        value.get_type().name()?
    )))
}

/// A TOML value as a Python value.
pub fn python_of_toml<'py>(py: Python<'py>, value: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => x.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(items) => {
            let list = PyList::empty(py);
            for v in items {
                list.append(python_of_toml(py, v)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, v) in t {
                d.set_item(k, python_of_toml(py, v)?)?;
            }
            d.into_any()
        }
    })
}

/// A Python value as a controller parameter value: number, bool, str, or a list of numbers.
pub fn param_of_python(value: &Bound<'_, PyAny>) -> PyResult<ParamValue> {
    if value.is_instance_of::<PyBool>() {
        return Ok(ParamValue::Bool(value.extract()?));
    }
    if value.is_instance_of::<PyString>() {
        return Ok(ParamValue::Text(value.extract()?));
    }
    if let Ok(x) = value.extract::<f64>() {
        return Ok(ParamValue::Number(x));
    }
    if let Ok(xs) = value.extract::<Vec<f64>>() {
        return Ok(ParamValue::Numbers(xs));
    }
    Err(PyTypeError::new_err(format!(
        "a parameter value is a number, bool, str or list of numbers, not a {}",
        value.get_type().name()?
    )))
}

/// A controller parameter value as a Python value.
pub fn python_of_param<'py>(py: Python<'py>, value: &ParamValue) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        ParamValue::Number(x) => x.into_pyobject(py)?.into_any(),
        ParamValue::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        ParamValue::Text(s) => s.into_pyobject(py)?.into_any(),
        ParamValue::Numbers(xs) => PyList::new(py, xs)?.into_any(),
    })
}
