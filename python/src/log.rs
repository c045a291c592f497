//! `log.csv` read in Rust into columns: the names, and every value as `f64` in one buffer,
//! column after column, which Python views as numpy arrays without parsing the text.

use crate::errors::RunError;
use pyo3::prelude::*;
use pyo3::types::PyByteArray;
use std::path::PathBuf;

/// The columns of a log: names, and values column-major (`values[c * rows + r]`).
struct Columns {
    names: Vec<String>,
    rows: usize,
    values: Vec<f64>,
}

/// Parses the text of a `log.csv`: a header of column names, then one row of numbers per
/// tick (`NaN`, `inf`, `-inf` as such). A row cut short (a crashed run's last line without
/// its newline) is dropped.
fn parse(text: &str, path: &std::path::Path) -> Result<Columns, String> {
    let mut lines = text.split_inclusive('\n');
    let header = lines
        .next()
        .ok_or_else(|| format!("{}: empty log", path.display()))?;
    let names: Vec<String> = header
        .trim_end_matches(['\n', '\r'])
        .split(',')
        .map(str::to_string)
        .collect();
    let n = names.len();
    let mut rows_major: Vec<f64> = Vec::new();
    let mut rows = 0usize;
    for (i, line) in lines.enumerate() {
        if !line.ends_with('\n') {
            break;
        }
        let line = line.trim_end_matches(['\n', '\r']);
        if line.is_empty() {
            continue;
        }
        let start = rows_major.len();
        for field in line.split(',') {
            let v: f64 = field
                .parse()
                .map_err(|_| format!("{}:{}: `{field}` is not a number", path.display(), i + 2))?;
            rows_major.push(v);
        }
        if rows_major.len() - start != n {
            return Err(format!(
                "{}:{}: {} values for {n} columns",
                path.display(),
                i + 2,
                rows_major.len() - start
            ));
        }
        rows += 1;
    }
    let mut values = vec![0.0; n * rows];
    for r in 0..rows {
        for c in 0..n {
            values[c * rows + r] = rows_major[r * n + c];
        }
    }
    Ok(Columns {
        names,
        rows,
        values,
    })
}

/// Reads `path` (a `log.csv`): `(names, buffer, rows)`, the buffer holding every value as a
/// native-endian `f64`, column after column.
#[pyfunction]
pub fn read_log(py: Python<'_>, path: PathBuf) -> PyResult<(Vec<String>, Py<PyByteArray>, usize)> {
    let columns = py
        .detach(|| {
            let text =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            parse(&text, &path)
        })
        .map_err(PyErr::new::<RunError, _>)?;
    let bytes: Vec<u8> = columns
        .values
        .iter()
        .flat_map(|v| v.to_ne_bytes())
        .collect();
    Ok((
        columns.names,
        PyByteArray::new(py, &bytes).unbind(),
        columns.rows,
    ))
}
