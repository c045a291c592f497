//! forcelab's errors as Python exceptions: `forcelab.Error` and its subclasses, each carrying
//! the message `forcelab run` prints (file:line:column, key) and, for a scene error, its parts
//! as attributes (`file`, `line`, `column`, `key`).

use forcelab_runtime::RunError as EngineRunError;
use forcelab_scene::SceneError as SceneFileError;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

pyo3::create_exception!(
    forcelab,
    Error,
    PyException,
    "Every error forcelab raises: its message is the located one `forcelab run` prints."
);
pyo3::create_exception!(
    forcelab,
    SceneError,
    Error,
    "A scene file (or a value set on a `Scene`) is malformed or invalid; `file`, `line`, \
     `column` and `key` locate it."
);
pyo3::create_exception!(
    forcelab,
    UrdfError,
    Error,
    "The scene's URDF is malformed or invalid."
);
pyo3::create_exception!(
    forcelab,
    PluginError,
    Error,
    "The controller could not be found, loaded or created, or refused a call."
);
pyo3::create_exception!(
    forcelab,
    RunError,
    Error,
    "A run could not start or stopped (plant, devices, outputs, timeouts, a finished run)."
);

/// A Python exception of class `E` with `message`, and the attributes of `located` if any.
fn with_location<E: pyo3::PyTypeInfo>(message: String, located: Option<&SceneFileError>) -> PyErr {
    let err = PyErr::new::<E, _>(message);
    if let Some(l) = located {
        Python::attach(|py| {
            let value = err.value(py);
            // Setting attributes on a fresh exception instance does not fail; if it ever
            // did, the message still carries the location.
            let _ = value.setattr("file", l.file.to_string_lossy().into_owned());
            let _ = value.setattr("line", l.line);
            let _ = value.setattr("column", l.column);
            let _ = value.setattr("key", l.key_path.clone());
            let _ = value.setattr("reason", l.message.clone());
        });
    }
    err
}

/// A scene error as `forcelab.SceneError` (`forcelab.PluginError` where it is the plugin that
/// could not be found at `controller.plugin`).
pub fn scene_error(e: &SceneFileError) -> PyErr {
    if e.key_path == "controller.plugin" {
        with_location::<PluginError>(e.to_string(), Some(e))
    } else {
        with_location::<SceneError>(e.to_string(), Some(e))
    }
}

/// A run's error as the matching `forcelab.Error` subclass.
pub fn run_error(e: &EngineRunError) -> PyErr {
    match e {
        EngineRunError::Scene(s) => scene_error(s),
        EngineRunError::Model(_) => PyErr::new::<UrdfError, _>(e.to_string()),
        EngineRunError::Host(_) => PyErr::new::<PluginError, _>(e.to_string()),
        _ => PyErr::new::<RunError, _>(e.to_string()),
    }
}
