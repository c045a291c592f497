//! `sweep.csv`: one row per variant.

use crate::axes::{format_value, Axis, Variant};
use std::collections::BTreeSet;
use std::io::{self, Write};
use std::path::Path;

/// What one variant gave.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The variant.
    pub variant: Variant,
    /// `ok`, `error`, `crashed`, `timeout`, `interrupted` (from its `summary.json`), or
    /// `invalid` (its scene was refused; it did not run).
    pub status: String,
    /// What went wrong, in words; empty when nothing did.
    pub error: String,
    /// Wall-clock time of the variant's `forcelab run` process, s (`None` when it did not
    /// run: its scene was refused).
    pub run_wall_s: Option<f64>,
    /// The variant's `summary.json` (an empty map when it has none).
    pub summary: serde_json::Map<String, serde_json::Value>,
}

/// Writes `sweep.csv` to `path` (atomically: a temporary file, then a rename): the columns
/// `id`, one per axis (its dotted key, which ends in its unit), `status`, `error`,
/// `run_wall_s`, then every scalar key of the summaries, sorted (numbers in their shortest
/// round-trip form; an empty cell where a variant lacks the key or it is null).
pub fn write_csv(path: &Path, axes: &[Axis], rows: &[SweepRow]) -> io::Result<()> {
    let skip = ["status", "error"];
    let keys: BTreeSet<&str> = rows
        .iter()
        .flat_map(|r| r.summary.iter())
        .filter(|(k, v)| scalar(v).is_some() && !skip.contains(&k.as_str()))
        .map(|(k, _)| k.as_str())
        .collect();
    let mut out = Vec::new();
    let mut header: Vec<String> = vec!["id".into()];
    header.extend(axes.iter().map(|a| a.key.clone()));
    header.extend(["status", "error", "run_wall_s"].map(String::from));
    header.extend(keys.iter().map(|k| (*k).to_string()));
    write_line(&mut out, &header)?;
    for row in rows {
        let mut cells = vec![row.variant.id.clone()];
        cells.extend(row.variant.values.iter().map(format_value));
        cells.push(row.status.clone());
        cells.push(row.error.clone());
        cells.push(row.run_wall_s.map(|w| w.to_string()).unwrap_or_default());
        cells.extend(
            keys.iter()
                .map(|k| row.summary.get(*k).and_then(scalar).unwrap_or_default()),
        );
        write_line(&mut out, &cells)?;
    }
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, &out)?;
    std::fs::rename(&tmp, path)
}

/// A scalar summary value as a cell (`None` for tables and arrays).
fn scalar(v: &serde_json::Value) -> Option<String> {
    match v {
        serde_json::Value::Null => Some(String::new()),
        serde_json::Value::Bool(b) => Some(b.to_string()),
        serde_json::Value::Number(n) => Some(n.to_string()),
        serde_json::Value::String(s) => Some(s.clone()),
        serde_json::Value::Array(_) | serde_json::Value::Object(_) => None,
    }
}

/// One CSV line, quoting cells that need it.
fn write_line(out: &mut Vec<u8>, cells: &[String]) -> io::Result<()> {
    let quoted: Vec<String> = cells
        .iter()
        .map(|c| {
            if c.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        })
        .collect();
    writeln!(out, "{}", quoted.join(","))
}
