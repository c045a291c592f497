//! `forcelab._forcelab`: the extension module under the Python package `forcelab` (scenes,
//! runs, step-wise simulation, Python controllers, `log.csv` as columns), a thin layer over
//! `forcelab-runtime`'s library API. The Python package (`python/forcelab`) adds the
//! `Result` and `Controller` classes and the stubs.

#![forbid(unsafe_code)]

mod controller;
mod declare;
mod errors;
mod log;
mod model;
mod scene;
mod sim;
mod sweep;
mod values;

use pyo3::prelude::*;

/// The extension module.
#[pymodule]
fn _forcelab(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("Error", py.get_type::<errors::Error>())?;
    m.add("SceneError", py.get_type::<errors::SceneError>())?;
    m.add("UrdfError", py.get_type::<errors::UrdfError>())?;
    m.add("PluginError", py.get_type::<errors::PluginError>())?;
    m.add("RunError", py.get_type::<errors::RunError>())?;
    m.add_class::<scene::Scene>()?;
    m.add_class::<sim::Simulation>()?;
    m.add_class::<controller::Inputs>()?;
    m.add_class::<model::Model>()?;
    m.add_function(wrap_pyfunction!(sim::run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(sim::plugin_search_dirs, m)?)?;
    m.add_function(wrap_pyfunction!(log::read_log, m)?)?;
    Ok(())
}
