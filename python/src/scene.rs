//! `forcelab.Scene`: a scene file, with values set by the dotted keys of sweep files
//! (`scene["controller.params.kp_nm_rad"] = 3.0`), each checked as it is set.

use crate::errors::{scene_error, SceneError};
use crate::values::{python_of_toml, toml_of_python};
use forcelab_scene::Scene as EngineScene;
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

/// A validated scene: the file it was read from, the values set on it since, and the scene
/// they give.
#[pyclass(module = "forcelab", name = "Scene")]
#[derive(Clone)]
pub struct Scene {
    /// The scene file.
    path: PathBuf,
    /// The dotted keys set on it, in order (a key set again keeps its first place).
    settings: Vec<(String, toml::Value)>,
    /// The scene: the file as read when nothing is set, else the file with `settings`
    /// (relative paths made absolute), read as if from `path`.
    pub(crate) scene: EngineScene,
}

impl Scene {
    /// Reads the scene at `path`.
    pub(crate) fn load(path: &Path) -> PyResult<Self> {
        let scene = forcelab_scene::load_scene(path).map_err(|e| scene_error(&e))?;
        Ok(Self {
            path: path.to_path_buf(),
            settings: Vec::new(),
            scene,
        })
    }

    /// The scene of `path` with `settings`, validated.
    fn resolved(path: &Path, settings: &[(String, toml::Value)]) -> PyResult<EngineScene> {
        if settings.is_empty() {
            return forcelab_scene::load_scene(path).map_err(|e| scene_error(&e));
        }
        let pairs: Vec<(&str, toml::Value)> = settings
            .iter()
            .map(|(k, v)| (k.as_str(), v.clone()))
            .collect();
        let text = forcelab_sweep::scene_with(path, &pairs)
            .map_err(|e| PyErr::new::<SceneError, _>(e.to_string()))?;
        forcelab_scene::parse_scene(&text, path).map_err(|e| scene_error(&e))
    }

    /// The scene's document (its current text, parsed).
    fn document(&self) -> PyResult<toml::Table> {
        self.scene
            .text
            .parse()
            .map_err(|e: toml::de::Error| PyErr::new::<SceneError, _>(e.message().to_string()))
    }
}

/// `scene` as a `Scene` object, or the scene read from the path `scene` is.
pub(crate) fn scene_arg(scene: &Bound<'_, PyAny>) -> PyResult<Scene> {
    if let Ok(s) = scene.cast::<Scene>() {
        return Ok(s.borrow().clone());
    }
    let path: PathBuf = scene.extract()?;
    Scene::load(&path)
}

#[pymethods]
impl Scene {
    /// Reads and validates the scene file at `path`.
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        Self::load(&path)
    }

    /// The scene file it was read from.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The scene's `name`.
    #[getter]
    fn name(&self) -> String {
        self.scene.name.clone()
    }

    /// The scene's duration, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.scene.duration_s
    }

    /// The control period, s.
    #[getter]
    fn control_period_s(&self) -> f64 {
        self.scene.timing.control_period_s
    }

    /// The dotted keys set on this scene and their values, in order.
    #[getter]
    fn overrides<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let d = pyo3::types::PyDict::new(py);
        for (k, v) in &self.settings {
            d.set_item(k, python_of_toml(py, v)?)?;
        }
        Ok(d)
    }

    /// The value at dotted `key` (`"controller.params.kp_nm_rad"`); `KeyError` if unset.
    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let doc = self.document()?;
        let mut parts = key.split('.');
        let mut value = parts.next().and_then(|p| doc.get(p));
        for part in parts {
            value = value.and_then(|v| v.as_table()).and_then(|t| t.get(part));
        }
        match value {
            Some(v) => python_of_toml(py, v),
            None => Err(PyKeyError::new_err(key.to_string())),
        }
    }

    /// Sets dotted `key` to `value`, as a sweep axis does; the scene is validated at once
    /// and a `SceneError` (located at the key) leaves it as it was.
    fn __setitem__(&mut self, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let value = toml_of_python(value)?;
        let mut settings = self.settings.clone();
        match settings.iter_mut().find(|(k, _)| k == key) {
            Some(entry) => entry.1 = value,
            None => settings.push((key.to_string(), value)),
        }
        self.scene = Self::resolved(&self.path, &settings)?;
        self.settings = settings;
        Ok(())
    }

    /// Whether dotted `key` has a value.
    fn __contains__(&self, py: Python<'_>, key: &str) -> bool {
        self.__getitem__(py, key).is_ok()
    }

    /// The scene's text as TOML: the file with the values set and its relative paths made
    /// absolute, so that it runs from any directory.
    fn to_toml(&self) -> PyResult<String> {
        if !self.settings.is_empty() {
            return Ok(self.scene.text.clone());
        }
        forcelab_sweep::scene_with(&self.path, &[])
            .map_err(|e| PyErr::new::<SceneError, _>(e.to_string()))
    }

    /// A copy, to change apart from this one.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scene(name={:?}, path={:?}, overrides={})",
            self.scene.name,
            self.path.display().to_string(),
            self.settings.len()
        )
    }
}
