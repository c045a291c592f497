//! The results of a sweep as typed columns, one row per variant: what `sweep.csv`,
//! `sweep.parquet` and `sweep.png` are made from.

use crate::axes::{format_value, Axis};
use crate::row::SweepRow;
use std::collections::{BTreeMap, BTreeSet};

/// The columns that hold wall-clock times, which differ from run to run: left out of
/// [`Table::results_sha256`].
pub const WALL_COLUMNS: [&str; 8] = [
    "run_wall_s",
    "wall_time_s",
    "real_time_factor",
    "controller_step_wall_s.mean_s",
    "controller_step_wall_s.p50_s",
    "controller_step_wall_s.p90_s",
    "controller_step_wall_s.p99_s",
    "controller_step_wall_s.max_s",
];

/// One column's cells, typed; `None` is an empty cell (a missing or null value).
#[derive(Debug, Clone, PartialEq)]
pub enum Cells {
    /// Text.
    Text(Vec<Option<String>>),
    /// Whole numbers.
    Integer(Vec<Option<i64>>),
    /// Real numbers.
    Number(Vec<Option<f64>>),
    /// Booleans.
    Bool(Vec<Option<bool>>),
}

impl Cells {
    /// Cell `row` as written in `sweep.csv`: numbers in their shortest round-trip form,
    /// empty for `None`.
    pub fn text(&self, row: usize) -> String {
        let cell = match self {
            Cells::Text(c) => c.get(row).cloned().flatten(),
            Cells::Integer(c) => c.get(row).copied().flatten().map(|v| v.to_string()),
            Cells::Number(c) => c.get(row).copied().flatten().map(|v| v.to_string()),
            Cells::Bool(c) => c.get(row).copied().flatten().map(|v| v.to_string()),
        };
        cell.unwrap_or_default()
    }

    /// Cell `row` as a number, where it is one.
    pub fn number(&self, row: usize) -> Option<f64> {
        match self {
            Cells::Integer(c) => c.get(row).copied().flatten().map(|v| v as f64),
            Cells::Number(c) => c.get(row).copied().flatten(),
            Cells::Bool(c) => c
                .get(row)
                .copied()
                .flatten()
                .map(|b| f64::from(u8::from(b))),
            Cells::Text(_) => None,
        }
    }
}

/// A named column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The column name (an axis name ends in its unit, as summary keys do).
    pub name: String,
    /// Its cells, one per row.
    pub cells: Cells,
}

/// The table: `id`, one column per axis, `status`, `error`, `run_wall_s`, then every scalar
/// key of the runs' `summary.json`, sorted by name.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The columns, in order.
    pub columns: Vec<Column>,
    /// The number of rows.
    pub rows: usize,
}

impl Table {
    /// The table of `rows` (in variant order) of a sweep with `axes`.
    pub fn new(axes: &[Axis], rows: &[SweepRow]) -> Self {
        let mut columns = vec![text_column("id", rows, |r| Some(r.variant.id.clone()))];
        for (i, axis) in axes.iter().enumerate() {
            let values: Vec<Option<serde_json::Value>> = rows
                .iter()
                .map(|r| r.variant.values.get(i).map(toml_to_json))
                .collect();
            columns.push(typed_column(&axis.key, &values));
        }
        columns.push(text_column("status", rows, |r| Some(r.status.clone())));
        columns.push(text_column("error", rows, |r| Some(r.error.clone())));
        let wall = rows.iter().map(|r| r.run_wall_s).collect();
        columns.push(Column {
            name: "run_wall_s".into(),
            cells: Cells::Number(wall),
        });
        let scalars: Vec<Scalars> = rows.iter().map(|r| summary_scalars(&r.summary)).collect();
        let keys: BTreeSet<&str> = scalars
            .iter()
            .flat_map(|s| s.keys())
            .map(String::as_str)
            .collect();
        for key in keys {
            let values: Vec<Option<serde_json::Value>> =
                scalars.iter().map(|s| s.get(key).cloned()).collect();
            columns.push(typed_column(key, &values));
        }
        Self {
            columns,
            rows: rows.len(),
        }
    }

    /// The column named `name`, if there is one.
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The table as CSV text: a header line, then one line per row; cells holding a comma,
    /// quote or line break are quoted (quotes doubled). Columns named in `leave_out` are
    /// left out.
    pub fn to_csv(&self, leave_out: &[&str]) -> String {
        let kept: Vec<&Column> = self
            .columns
            .iter()
            .filter(|c| !leave_out.contains(&c.name.as_str()))
            .collect();
        let mut out = String::new();
        push_line(&mut out, kept.iter().map(|c| c.name.clone()));
        for row in 0..self.rows {
            push_line(&mut out, kept.iter().map(|c| c.cells.text(row)));
        }
        out
    }

    /// The SHA-256 of the CSV text without the wall-clock columns ([`WALL_COLUMNS`]): equal
    /// for two runs of one sweep that gave the same results, however they were run (jobs,
    /// shards, resumes).
    pub fn results_sha256(&self) -> String {
        crate::resume::sha256_hex(self.to_csv(&WALL_COLUMNS).as_bytes())
    }
}

/// A run's scalar summary values by column name.
pub(crate) type Scalars = BTreeMap<String, serde_json::Value>;

/// The scalar values of a run's `summary.json` by column name, `status` and `error` left out
/// (they have their own columns): a nested object's keys joined to its own with `.`
/// (`processor.feasible`), an array of objects with a `name` by that name
/// (`processor.processors.MC3200.max_utilisation`); other arrays are left out.
pub(crate) fn summary_scalars(summary: &serde_json::Map<String, serde_json::Value>) -> Scalars {
    let mut out = BTreeMap::new();
    for (key, value) in summary {
        if key != "status" && key != "error" {
            flatten_into(key, value, &mut out);
        }
    }
    out
}

/// Adds the scalars of `value` under the column name `prefix` (see [`summary_scalars`]).
fn flatten_into(prefix: &str, value: &serde_json::Value, out: &mut Scalars) {
    use serde_json::Value;
    match value {
        Value::Object(map) => {
            for (key, v) in map {
                flatten_into(&format!("{prefix}.{key}"), v, out);
            }
        }
        Value::Array(items) => {
            for item in items {
                let (Some(fields), Some(name)) =
                    (item.as_object(), item.get("name").and_then(Value::as_str))
                else {
                    continue;
                };
                for (key, v) in fields.iter().filter(|(k, _)| k.as_str() != "name") {
                    flatten_into(&format!("{prefix}.{name}.{key}"), v, out);
                }
            }
        }
        scalar => {
            out.insert(prefix.to_string(), scalar.clone());
        }
    }
}

/// A text column filled by `cell`.
fn text_column(
    name: &str,
    rows: &[SweepRow],
    cell: impl Fn(&SweepRow) -> Option<String>,
) -> Column {
    Column {
        name: name.into(),
        cells: Cells::Text(rows.iter().map(cell).collect()),
    }
}

/// A column of JSON values, typed by what they all are: integers, numbers (integers among
/// them widened), booleans, or else text (numbers written as in `sweep.csv`). Null is empty.
fn typed_column(name: &str, values: &[Option<serde_json::Value>]) -> Column {
    use serde_json::Value;
    let present = || values.iter().flatten().filter(|v| !v.is_null());
    let cells = if present().all(|v| v.is_i64()) {
        Cells::Integer(cells_of(values, Value::as_i64))
    } else if present().all(Value::is_number) {
        Cells::Number(cells_of(values, Value::as_f64))
    } else if present().all(Value::is_boolean) {
        Cells::Bool(cells_of(values, Value::as_bool))
    } else {
        Cells::Text(cells_of(values, json_text))
    };
    Column {
        name: name.into(),
        cells,
    }
}

/// Each value through `get` (`None` stays `None`).
fn cells_of<T>(
    values: &[Option<serde_json::Value>],
    get: impl Fn(&serde_json::Value) -> Option<T>,
) -> Vec<Option<T>> {
    values.iter().map(|v| v.as_ref().and_then(&get)).collect()
}

/// A JSON value as a text cell (`None` for null).
fn json_text(v: &serde_json::Value) -> Option<String> {
    match v {
        serde_json::Value::Null => None,
        serde_json::Value::String(s) => Some(s.clone()),
        serde_json::Value::Number(n) => Some(match n.as_f64() {
            Some(f) if !n.is_i64() && !n.is_u64() => f.to_string(),
            _ => n.to_string(),
        }),
        other => Some(other.to_string()),
    }
}

/// An axis value as JSON: numbers and booleans as themselves, anything else as the text
/// `sweep.csv` shows (arrays joined by `;`).
pub(crate) fn toml_to_json(v: &toml::Value) -> serde_json::Value {
    match v {
        toml::Value::Integer(i) => serde_json::Value::from(*i),
        toml::Value::Float(f) => serde_json::Number::from_f64(*f)
            .map(serde_json::Value::Number)
            .unwrap_or_else(|| serde_json::Value::String(f.to_string())),
        toml::Value::Boolean(b) => serde_json::Value::Bool(*b),
        other => serde_json::Value::String(format_value(other)),
    }
}

/// One CSV line.
fn push_line(out: &mut String, cells: impl Iterator<Item = String>) {
    let quoted: Vec<String> = cells
        .map(|c| {
            if c.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c
            }
        })
        .collect();
    out.push_str(&quoted.join(","));
    out.push('\n');
}
