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

/// The value at dotted `key` in `doc`, if any. A part may end in `[i]` (an array element:
/// `objects.peg.pose.position_m[2]`), and after an array of tables the next parts name an item
/// by its `name` (`objects.<name>`; a name may hold dots).
pub(crate) fn get_key<'a>(doc: &'a Table, key: &str) -> Option<&'a Value> {
    let parts: Vec<&str> = key.split('.').collect();
    get_in_table(doc, &parts)
}

fn get_in_table<'a>(table: &'a Table, parts: &[&str]) -> Option<&'a Value> {
    let (first, rest) = parts.split_first()?;
    let (name, indices) = split_index(first).ok()?;
    let mut value = table.get(name)?;
    for i in indices {
        value = value.as_array()?.get(i)?;
    }
    if rest.is_empty() {
        return Some(value);
    }
    get_in_value(value, rest)
}

fn get_in_value<'a>(value: &'a Value, parts: &[&str]) -> Option<&'a Value> {
    match value {
        Value::Table(t) => get_in_table(t, parts),
        Value::Array(items) => {
            let (item, n) = named_item(items, parts)?;
            if n == parts.len() {
                Some(item)
            } else {
                get_in_value(item, &parts[n..])
            }
        }
        _ => None,
    }
}

/// The item of an array of tables whose `name` is the longest prefix of `parts` joined by
/// dots, and how many parts that name took.
fn named_item<'v>(items: &'v [Value], parts: &[&str]) -> Option<(&'v Value, usize)> {
    (1..=parts.len()).rev().find_map(|n| {
        let name = parts[..n].join(".");
        items
            .iter()
            .find(|item| item.get("name").and_then(Value::as_str) == Some(name.as_str()))
            .map(|item| (item, n))
    })
}

/// `position_m[2]` → (`position_m`, [2]); `a[1][0]` → (`a`, [1, 0]).
fn split_index(part: &str) -> Result<(&str, Vec<usize>), String> {
    let Some(open) = part.find('[') else {
        return Ok((part, Vec::new()));
    };
    let (name, mut rest) = part.split_at(open);
    let mut indices = Vec::new();
    while let Some(inner) = rest.strip_prefix('[') {
        let close = inner
            .find(']')
            .ok_or_else(|| format!("`{part}`: an unclosed `[`"))?;
        let index = inner[..close]
            .parse()
            .map_err(|_| format!("`{part}`: `{}` is not an index", &inner[..close]))?;
        indices.push(index);
        rest = &inner[close + 1..];
    }
    if rest.is_empty() && !name.is_empty() {
        Ok((name, indices))
    } else {
        Err(format!("`{part}` is not a key or `key[index]`"))
    }
}

/// Sets dotted `key` in `doc` to `value`, making the tables on the way (the key syntax of
/// [`get_key`]: array elements and named items must exist).
pub(crate) fn set_key(doc: &mut Table, key: &str, value: Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err("an empty key".into());
    }
    set_in_table(doc, &parts, value, key)
}

fn set_in_table(table: &mut Table, parts: &[&str], value: Value, key: &str) -> Result<(), String> {
    let Some((first, rest)) = parts.split_first() else {
        return Err("an empty key".into());
    };
    let (name, indices) = split_index(first)?;
    if rest.is_empty() && indices.is_empty() {
        table.insert(name.to_string(), value);
        return Ok(());
    }
    let mut slot = if indices.is_empty() {
        table
            .entry(name.to_string())
            .or_insert_with(|| Value::Table(Table::new()))
    } else {
        table
            .get_mut(name)
            .ok_or_else(|| format!("`{key}`: the base scene has no `{name}`"))?
    };
    for i in indices {
        let items = slot
            .as_array_mut()
            .ok_or_else(|| format!("`{key}`: `{name}` is not an array in the base scene"))?;
        let len = items.len();
        slot = items
            .get_mut(i)
            .ok_or_else(|| format!("`{key}`: `{name}` has {len} element(s), no [{i}]"))?;
    }
    if rest.is_empty() {
        *slot = value;
        return Ok(());
    }
    set_in_value(slot, rest, value, key)
}

fn set_in_value(slot: &mut Value, parts: &[&str], value: Value, key: &str) -> Result<(), String> {
    match slot {
        Value::Table(t) => set_in_table(t, parts, value, key),
        Value::Array(items) => {
            let n = named_item(items, parts).map(|(_, n)| n).ok_or_else(|| {
                format!("`{key}`: no item named `{}` in the base scene", parts[0])
            })?;
            let name = parts[..n].join(".");
            let item = items
                .iter_mut()
                .find(|item| item.get("name").and_then(Value::as_str) == Some(name.as_str()))
                .ok_or_else(|| format!("`{key}`: no item named `{name}`"))?;
            if n == parts.len() {
                return Err(format!("`{key}` names a whole item: give one of its keys"));
            }
            set_in_value(item, &parts[n..], value, key)
        }
        _ => Err(format!("`{key}`: a value, not a table, in the base scene")),
    }
}

/// Makes the scene's relative paths absolute against `dir`: `robot.urdf`,
/// `robot.package_paths`, each object's `geometry.file`, a `controller.plugin` given as a path,
/// and string `controller.params` whose key ends in `_path`.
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
    if let Some(Value::Array(objects)) = doc.get_mut("objects") {
        for object in objects {
            let file = object
                .get_mut("geometry")
                .and_then(Value::as_table_mut)
                .and_then(|g| g.get_mut("file"));
            if let Some(file) = file {
                fix(file);
            }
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

#[cfg(test)]
mod key_tests {
    use super::*;

    fn doc() -> Table {
        toml::from_str(
            r#"
            [robot]
            urdf = "r.urdf"
            [[objects]]
            name = "peg.v2"
            pose = { position_m = [0.1, 0.2, 0.3] }
            mount = { type = "compliant", stiffness_n_m = 1e5 }
            "#,
        )
        .unwrap_or_default()
    }

    #[test]
    fn named_items_and_indices_are_reached() {
        let mut d = doc();
        let z = "objects.peg.v2.pose.position_m[2]";
        assert_eq!(get_key(&d, z).and_then(Value::as_float), Some(0.3));
        set_key(&mut d, z, Value::Float(0.5)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(get_key(&d, z).and_then(Value::as_float), Some(0.5));
        let k = "objects.peg.v2.mount.stiffness_n_m";
        set_key(&mut d, k, Value::Float(2e5)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(get_key(&d, k).and_then(Value::as_float), Some(2e5));
        set_key(&mut d, "robot.sensor.joint", Value::String("j".into()))
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(get_key(&d, "robot.sensor.joint").is_some());
    }

    #[test]
    fn missing_items_and_elements_are_errors() {
        let mut d = doc();
        let v = || Value::Float(1.0);
        let e = set_key(&mut d, "objects.hole.pose.position_m[0]", v()).unwrap_err();
        assert!(e.contains("no item named `hole`"), "{e}");
        let e = set_key(&mut d, "objects.peg.v2.pose.position_m[3]", v()).unwrap_err();
        assert!(e.contains("has 3 element(s), no [3]"), "{e}");
        let e = set_key(&mut d, "objects.peg.v2.pose.position_m[x]", v()).unwrap_err();
        assert!(e.contains("not an index"), "{e}");
        assert!(get_key(&d, "objects.hole").is_none());
    }
}
