//! The base scene of a sweep: its document as read, setting a dotted key in it, and its text
//! with relative paths made absolute against its directory.

use crate::error::SweepError;
use forcelab_scene::{parse_scene, SceneError};
use std::path::{Path, PathBuf};
use toml::{Table, Value};

/// The base scene, parsed, and the directory its relative paths are resolved against.
#[derive(Debug, Clone)]
pub(crate) struct Resolver {
    base_path: PathBuf,
    base: Table,
    base_dir: PathBuf,
}

impl Resolver {
    /// Reads the base scene at `path`; it must be a valid scene.
    pub(crate) fn load(path: &Path) -> Result<Self, SweepError> {
        let text = forcelab_files::read_text(path, forcelab_files::Cap::SCENE).map_err(|e| {
            SweepError::Io {
                path: path.to_path_buf(),
                message: e.to_string(),
            }
        })?;
        parse_scene(&text, path).map_err(SweepError::BaseScene)?;
        let base: Table = text.parse().map_err(|e: toml::de::Error| SweepError::Io {
            path: path.to_path_buf(),
            message: e.message().to_string(),
        })?;
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let base_dir = std::fs::canonicalize(&dir).map_err(|e| SweepError::Io {
            path: dir.clone(),
            message: format!("cannot resolve the base scene's directory: {e}"),
        })?;
        Ok(Self {
            base_path: path.to_path_buf(),
            base,
            base_dir,
        })
    }

    /// The base scene's document.
    pub(crate) fn base(&self) -> &Table {
        &self.base
    }

    /// The base scene file.
    pub(crate) fn base_path(&self) -> &Path {
        &self.base_path
    }

    /// The text of `doc` with its relative paths made absolute.
    pub(crate) fn text(&self, doc: &Table) -> String {
        let mut doc = doc.clone();
        absolute_paths(&mut doc, &self.base_dir);
        doc.to_string()
    }

    /// Validates `doc` as a scene read from `path`.
    pub(crate) fn validate(&self, doc: &Table, path: &Path) -> Result<(), SceneError> {
        parse_scene(&self.text(doc), path).map(|_| ())
    }
}

/// The value at dotted `key` in `doc`, if any.
pub(crate) fn get_key<'a>(doc: &'a Table, key: &str) -> Option<&'a Value> {
    let mut parts = key.split('.');
    let mut value = doc.get(parts.next()?)?;
    for part in parts {
        value = value.as_table()?.get(part)?;
    }
    Some(value)
}

/// Sets dotted `key` in `doc` to `value`, making the tables on the way.
pub(crate) fn set_key(doc: &mut Table, key: &str, value: Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    let Some((last, tables)) = parts.split_last() else {
        return Err("an empty key".into());
    };
    let mut table = doc;
    for (i, part) in tables.iter().enumerate() {
        let entry = table
            .entry((*part).to_string())
            .or_insert_with(|| Value::Table(Table::new()));
        table = entry.as_table_mut().ok_or_else(|| {
            format!(
                "`{}` is a value, not a table, in the base scene",
                parts[..=i].join(".")
            )
        })?;
    }
    table.insert((*last).to_string(), value);
    Ok(())
}

/// Makes the scene's relative paths absolute against `dir`: `robot.urdf`,
/// `robot.package_paths`, a `controller.plugin` given as a path, and string
/// `controller.params` whose key ends in `_path`.
fn absolute_paths(doc: &mut Table, dir: &Path) {
    let absolute = |s: &str| -> String {
        if Path::new(s).is_absolute() {
            s.to_string()
        } else {
            normalized(&dir.join(s)).to_string_lossy().into_owned()
        }
    };
    let fix = |v: &mut Value| {
        if let Value::String(s) = v {
            *s = absolute(s);
        }
    };
    if let Some(robot) = doc.get_mut("robot").and_then(Value::as_table_mut) {
        if let Some(urdf) = robot.get_mut("urdf") {
            fix(urdf);
        }
        if let Some(Value::Array(items)) = robot.get_mut("package_paths") {
            items.iter_mut().for_each(fix);
        }
    }
    let Some(controller) = doc.get_mut("controller").and_then(Value::as_table_mut) else {
        return;
    };
    if let Some(plugin @ Value::String(_)) = controller.get_mut("plugin") {
        let is_path = plugin.as_str().is_some_and(forcelab_scene::plugin_is_path);
        if is_path {
            fix(plugin);
        }
    }
    if let Some(params) = controller.get_mut("params").and_then(Value::as_table_mut) {
        for (key, value) in params.iter_mut() {
            if key.ends_with("_path") {
                fix(value);
            }
        }
    }
}

/// `path` with `.` and `..` components removed lexically (`path` is absolute, under a
/// canonical directory).
fn normalized(path: &Path) -> PathBuf {
    use std::path::Component;
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}
