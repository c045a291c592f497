//! A checked walk over the spanned TOML tree: typed getters that fail with located errors,
//! and tables that reject the keys nobody asked for.

use std::cell::RefCell;
use std::ops::Range;
use std::path::{Path, PathBuf};

use forcelab_devices::DeviceError;

use toml::de::{DeInteger, DeTable, DeValue};
use toml::Spanned;

pub(crate) use forcelab_devices::bounds::number_text;
pub(crate) use forcelab_devices::Bounds;

use crate::error::SceneError;
use crate::locations::Locations;

/// Result of this crate.
pub(crate) type Result<T> = std::result::Result<T, SceneError>;

/// What every getter needs to locate an error and to resolve a path.
pub(crate) struct Ctx<'a> {
    /// The whole scene text (spans are byte offsets into it).
    pub text: &'a str,
    /// The scene file, for messages.
    pub file: &'a Path,
    /// The scene's directory, for relative paths.
    pub dir: &'a Path,
    /// Where every key read so far is (kept in the scene for later errors).
    pub locations: RefCell<Locations>,
}

impl Ctx<'_> {
    /// An error at byte `offset` for `key_path`.
    pub fn error(&self, offset: usize, key_path: &str, message: String) -> SceneError {
        SceneError::at(self.file, self.text, offset, key_path, message)
    }

    /// `path` resolved against the scene directory (absolute paths stay as they are).
    pub fn resolve(&self, path: &str) -> PathBuf {
        self.dir.join(path)
    }
}

/// `a string`, `an integer`, … for messages.
fn kind_of(value: &DeValue<'_>) -> &'static str {
    match value {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a datetime",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

/// The value of a TOML integer; TOML requires an error for one beyond the 64-bit signed range.
fn integer_value(i: &DeInteger<'_>) -> std::result::Result<i64, String> {
    let digits: String = i.as_str().chars().filter(|c| *c != '_').collect();
    i64::from_str_radix(&digits, i.radix()).map_err(|_| {
        format!(
            "integer {} is beyond the range of a TOML integer ({} … {})",
            crate::error::quote(i.as_str()),
            i64::MIN,
            i64::MAX
        )
    })
}

/// `key_path` of `key` inside the table at `parent` (`""` for the document root).
fn child_path(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// One value of the document with its location and key path.
pub(crate) struct Field<'a> {
    ctx: &'a Ctx<'a>,
    value: &'a DeValue<'a>,
    span: Range<usize>,
    /// Dotted key path of this value.
    pub path: String,
}

impl<'a> Field<'a> {
    fn new(ctx: &'a Ctx<'a>, value: &'a Spanned<DeValue<'a>>, path: String) -> Self {
        ctx.locations.borrow_mut().insert(&path, value.span().start);
        Field {
            ctx,
            value: value.get_ref(),
            span: value.span(),
            path,
        }
    }

    /// An error located at this value.
    pub fn error(&self, message: impl Into<String>) -> SceneError {
        self.ctx.error(self.span.start, &self.path, message.into())
    }

    fn type_error(&self, expected: &str) -> SceneError {
        self.error(format!(
            "expected {expected}, found {}",
            kind_of(self.value)
        ))
    }

    /// A finite number (integers are accepted, within the TOML integer range).
    pub fn number(&self) -> Result<f64> {
        let parsed = match self.value {
            DeValue::Integer(i) => Some(integer_value(i).map_err(|m| {
                self.error(format!(
                    "{m}; write a float (`1.8e19`) for a number that large"
                ))
            })? as f64),
            DeValue::Float(f) => f.as_str().replace('_', "").parse::<f64>().ok(),
            _ => return Err(self.type_error("a number")),
        };
        match parsed {
            Some(v) if v.is_finite() => Ok(v),
            _ => Err(self.error("expected a finite number")),
        }
    }

    /// A finite number within `bounds`.
    pub fn number_in(&self, bounds: Bounds) -> Result<f64> {
        let v = self.number()?;
        if bounds.contains(v) {
            Ok(v)
        } else {
            Err(self.error(format!(
                "{} is out of range: {}",
                number_text(v),
                bounds.describe()
            )))
        }
    }

    /// A non-negative integer (at most 2^63 − 1, the TOML integer range).
    pub fn u64(&self) -> Result<u64> {
        let DeValue::Integer(i) = self.value else {
            return Err(self.type_error("an integer"));
        };
        let v = integer_value(i).map_err(|m| self.error(m))?;
        u64::try_from(v).map_err(|_| {
            self.error(format!(
                "{v} is out of range: must be ≥ 0 and ≤ {}",
                i64::MAX
            ))
        })
    }

    /// A boolean.
    pub fn boolean(&self) -> Result<bool> {
        self.value
            .as_bool()
            .ok_or_else(|| self.type_error("a boolean"))
    }

    /// A string.
    pub fn text(&self) -> Result<&'a str> {
        match self.value {
            DeValue::String(s) => Ok(s.as_ref()),
            _ => Err(self.type_error("a string")),
        }
    }

    /// A string that is not empty.
    pub fn nonempty_text(&self) -> Result<&'a str> {
        let s = self.text()?;
        if s.is_empty() {
            Err(self.error("must not be empty"))
        } else {
            Ok(s)
        }
    }

    /// A non-empty string read as a path relative to the scene directory.
    pub fn resolved_path(&self) -> Result<PathBuf> {
        Ok(self.ctx.resolve(self.nonempty_text()?))
    }

    /// The elements of an array, each with its `path[i]`.
    pub fn items(&self) -> Result<Vec<Field<'a>>> {
        let DeValue::Array(array) = self.value else {
            return Err(self.type_error("an array"));
        };
        Ok(array
            .iter()
            .enumerate()
            .map(|(i, v)| Field::new(self.ctx, v, format!("{}[{i}]", self.path)))
            .collect())
    }

    /// An array of numbers within `bounds`.
    pub fn numbers(&self, bounds: Bounds) -> Result<Vec<f64>> {
        self.items()?.iter().map(|f| f.number_in(bounds)).collect()
    }

    /// An array of exactly `N` numbers within `bounds`.
    pub fn fixed<const N: usize>(&self, bounds: Bounds) -> Result<[f64; N]> {
        let values = self.numbers(bounds)?;
        let len = values.len();
        values.try_into().map_err(|_| {
            self.error(format!(
                "expected an array of {N} numbers, found {len} element(s)"
            ))
        })
    }

    /// An array of strings.
    pub fn texts(&self) -> Result<Vec<String>> {
        self.items()?
            .iter()
            .map(|f| f.text().map(str::to_string))
            .collect()
    }

    /// A table.
    pub fn table(&self) -> Result<Table<'a>> {
        match self.value {
            DeValue::Table(map) => Ok(Table::new(
                self.ctx,
                map,
                self.span.clone(),
                self.path.clone(),
            )),
            _ => Err(self.type_error("a table")),
        }
    }

    /// The underlying TOML value (for free-form params).
    pub fn raw(&self) -> &'a DeValue<'a> {
        self.value
    }
}

/// A table being read: every key asked for is remembered, and `finish` rejects the rest.
pub(crate) struct Table<'a> {
    ctx: &'a Ctx<'a>,
    map: &'a DeTable<'a>,
    span: Range<usize>,
    path: String,
    asked: Vec<&'static str>,
}

impl<'a> Table<'a> {
    /// A table at `span` with dotted key path `path`.
    pub fn new(ctx: &'a Ctx<'a>, map: &'a DeTable<'a>, span: Range<usize>, path: String) -> Self {
        Table {
            ctx,
            map,
            span,
            path,
            asked: Vec::new(),
        }
    }

    /// The key path of `key` in this table.
    pub fn path_of(&self, key: &str) -> String {
        child_path(&self.path, key)
    }

    /// An error located at the table itself (its header) for `key`.
    pub fn error(&self, key: &str, message: String) -> SceneError {
        self.ctx.error(self.span.start, &self.path_of(key), message)
    }

    /// The value of `key`, if present.
    pub fn opt(&mut self, key: &'static str) -> Option<Field<'a>> {
        if !self.asked.contains(&key) {
            self.asked.push(key);
        }
        let value = self.map.get(key)?;
        Some(Field::new(self.ctx, value, self.path_of(key)))
    }

    /// The value of `key`; missing is an error.
    pub fn req(&mut self, key: &'static str) -> Result<Field<'a>> {
        self.opt(key)
            .ok_or_else(|| self.error(key, format!("missing required key `{key}`")))
    }

    /// `read` applied to the value of `key`, if present.
    pub fn opt_with<T>(
        &mut self,
        key: &'static str,
        read: impl FnOnce(&Field<'a>) -> Result<T>,
    ) -> Result<Option<T>> {
        self.opt(key).as_ref().map(read).transpose()
    }

    /// The number at `key` (any finite number), else `default`.
    pub fn number_or(&mut self, key: &'static str, default: f64) -> Result<f64> {
        Ok(self.opt_with(key, Field::number)?.unwrap_or(default))
    }

    /// The number at `key` within `bounds`, else `default`.
    pub fn number_in_or(&mut self, key: &'static str, bounds: Bounds, default: f64) -> Result<f64> {
        Ok(self
            .opt_with(key, |f| f.number_in(bounds))?
            .unwrap_or(default))
    }

    /// The non-negative integer at `key` (saturated to `u32`; the config's `validate` checks
    /// its range), else `default`.
    pub fn count_or(&mut self, key: &'static str, default: u32) -> Result<u32> {
        let value = self.opt_with(key, Field::u64)?;
        Ok(value.map_or(default, |v| u32::try_from(v).unwrap_or(u32::MAX)))
    }

    /// The boolean at `key`, else `default`.
    pub fn bool_or(&mut self, key: &'static str, default: bool) -> Result<bool> {
        Ok(self.opt_with(key, Field::boolean)?.unwrap_or(default))
    }

    /// Rejects unknown keys, then runs the config's own `validate` (its only range checks):
    /// a failure is reported at the key it names.
    pub fn finish_with<T>(
        self,
        config: T,
        validate: impl FnOnce(&T) -> std::result::Result<(), DeviceError>,
    ) -> Result<T> {
        self.finish()?;
        validate(&config).map_err(|e| self.device_error(e))?;
        Ok(config)
    }

    /// A device config's error located at the key it names (a
    /// [`DeviceError::InvalidParameter`]'s parameter is the scene key), else at the table.
    pub fn device_error(&self, e: DeviceError) -> SceneError {
        if let DeviceError::InvalidParameter {
            parameter,
            value,
            reason,
            ..
        } = &e
        {
            if let Some(v) = self.map.get(*parameter) {
                let message = format!("{} is out of range: {reason}", number_text(*value));
                return self
                    .ctx
                    .error(v.span().start, &self.path_of(parameter), message);
            }
        }
        self.ctx.error(self.span.start, &self.path, e.to_string())
    }

    /// All entries, for tables whose keys are free-form (they all count as asked for).
    pub fn entries(&self) -> Vec<(&'a str, Field<'a>)> {
        self.map
            .iter()
            .map(|(k, v)| {
                let name: &'a str = k.get_ref().as_ref();
                (name, Field::new(self.ctx, v, self.path_of(name)))
            })
            .collect()
    }

    /// Rejects the first (in file order) key that was never asked for.
    pub fn finish(&self) -> Result<()> {
        let unknown = self
            .map
            .keys()
            .filter(|k| !self.asked.contains(&k.get_ref().as_ref()))
            .min_by_key(|k| k.span().start);
        let Some(key) = unknown else {
            return Ok(());
        };
        let name = key.get_ref().as_ref();
        let allowed: Vec<String> = self.asked.iter().map(|k| format!("`{k}`")).collect();
        Err(self.ctx.error(
            key.span().start,
            &self.path_of(name),
            format!(
                "unknown key `{}`; allowed keys: {}",
                crate::error::quote(name),
                allowed.join(", ")
            ),
        ))
    }
}
