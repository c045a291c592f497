//! Reading a forcelab `log.csv` into columns.

use crate::error::quote;
use crate::PlotError;
use std::path::{Path, PathBuf};

/// Most column names listed in a missing-column message.
const LISTED_COLUMNS: usize = 40;

/// Name of the time column every forcelab log starts with.
pub const TIME: &str = "time_s";

/// A whole log, column by column. Unparsable cells are errors; empty cells and `NaN` are gaps.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    path: PathBuf,
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Log {
    /// Reads and parses a log file: a regular file (a FIFO, device or directory is refused
    /// before reading) of at most [`forcelab_files::Cap::LOG`] (1 GiB).
    pub fn read(path: impl AsRef<Path>) -> Result<Log, PlotError> {
        let path = path.as_ref();
        let text = forcelab_files::read_text(path, forcelab_files::Cap::LOG).map_err(|error| {
            PlotError::Read {
                path: path.to_path_buf(),
                error,
            }
        })?;
        Log::parse(&text, path)
    }

    /// Parses CSV text; `origin` names the source in errors.
    pub fn parse(text: &str, origin: impl AsRef<Path>) -> Result<Log, PlotError> {
        let path = origin.as_ref().to_path_buf();
        let malformed = |line: usize, message: String| PlotError::Malformed {
            path: path.clone(),
            line,
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let (_, header) = lines
            .next()
            .ok_or_else(|| malformed(1, "empty file, no header line".into()))?;
        let names = parse_header(header).map_err(|m| malformed(1, m))?;
        let mut columns = vec![Vec::new(); names.len()];
        for (index, line) in lines {
            parse_row(line, &names, &mut columns).map_err(|m| malformed(index + 1, m))?;
        }
        Ok(Log {
            path,
            names,
            columns,
        })
    }

    /// The file this log came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Column names, in file order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }

    /// The values of a column, one per row, or `None` if there is no such column.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let i = self.names.iter().position(|n| n == name)?;
        Some(&self.columns[i])
    }

    /// The values of a column, or a [`PlotError::MissingColumn`] naming the file and column.
    pub fn require(&self, name: &str) -> Result<&[f64], PlotError> {
        self.name(name).map(|n| self.column(n).unwrap_or(&[]))
    }

    /// The log's own copy of a column name, or a [`PlotError::MissingColumn`].
    pub(crate) fn name(&self, name: &str) -> Result<&str, PlotError> {
        self.names()
            .find(|n| *n == name)
            .ok_or_else(|| PlotError::MissingColumn {
                path: self.path.clone(),
                column: quote(name),
                available: self.listed_names(),
            })
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// The column names for a message: the first [`LISTED_COLUMNS`], then how many more.
    fn listed_names(&self) -> String {
        let mut listed: Vec<String> = self
            .names
            .iter()
            .take(LISTED_COLUMNS)
            .map(|n| quote(n))
            .collect();
        if self.names.len() > LISTED_COLUMNS {
            listed.push(format!("and {} more", self.names.len() - LISTED_COLUMNS));
        }
        listed.join(", ")
    }
}

fn parse_header(header: &str) -> Result<Vec<String>, String> {
    let names: Vec<String> = header.split(',').map(|n| n.trim().to_string()).collect();
    if let Some(i) = names.iter().position(String::is_empty) {
        return Err(format!("header column {} has no name", i + 1));
    }
    for (i, name) in names.iter().enumerate() {
        if name.parse::<f64>().is_ok() {
            return Err(format!(
                "header looks like data (`{}` in column {})",
                quote(name),
                i + 1
            ));
        }
        if names[..i].contains(name) {
            return Err(format!("column `{}` appears twice", quote(name)));
        }
    }
    Ok(names)
}

fn parse_row(line: &str, names: &[String], columns: &mut [Vec<f64>]) -> Result<(), String> {
    let cells: Vec<&str> = line.split(',').collect();
    if cells.len() != names.len() {
        return Err(format!(
            "{} fields, the header has {}",
            cells.len(),
            names.len()
        ));
    }
    for ((cell, name), column) in cells.iter().zip(names).zip(columns.iter_mut()) {
        column.push(parse_cell(cell.trim()).ok_or_else(|| {
            format!(
                "`{}` in column `{}` is not a number",
                quote(cell),
                quote(name)
            )
        })?);
    }
    Ok(())
}

fn parse_cell(cell: &str) -> Option<f64> {
    if cell.is_empty() {
        return Some(f64::NAN);
    }
    cell.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_columns_and_nan() {
        let log = Log::parse("time_s,a_n\n0,1\n0.1,NaN\n0.2,\n0.3,-2e1\n", "x.csv").unwrap();
        assert_eq!(log.rows(), 4);
        assert_eq!(log.names().collect::<Vec<_>>(), ["time_s", "a_n"]);
        let a = log.column("a_n").unwrap();
        assert_eq!(a[0], 1.0);
        assert!(a[1].is_nan() && a[2].is_nan());
        assert_eq!(a[3], -20.0);
        assert!(log.column("b").is_none());
    }

    #[test]
    fn crlf_and_trailing_blank_lines() {
        let log = Log::parse("time_s,a\r\n0,1\r\n\r\n", "x.csv").unwrap();
        assert_eq!(log.column("a").unwrap(), [1.0]);
    }

    #[test]
    fn missing_column_names_file_and_column() {
        let log = Log::parse("time_s,a\n0,1\n", "run/log.csv").unwrap();
        let err = log.require("force_measured_n").unwrap_err();
        assert!(
            matches!(err, PlotError::MissingColumn { ref column, .. } if column == "force_measured_n")
        );
        let text = err.to_string();
        assert!(
            text.contains("run/log.csv") && text.contains("force_measured_n"),
            "{text}"
        );
    }

    #[test]
    fn malformed_rows_are_errors_with_line_numbers() {
        for (text, line) in [
            ("time_s,a\n0,1\n0.1\n", 3),
            ("time_s,a\n0,abc\n", 2),
            ("time_s,,b\n", 1),
            ("time_s,a,a\n", 1),
            ("0,1\n0,2\n", 1),
            ("", 1),
        ] {
            match Log::parse(text, "bad.csv") {
                Err(PlotError::Malformed { line: l, path, .. }) => {
                    assert_eq!(l, line, "{text:?}");
                    assert_eq!(path, Path::new("bad.csv"));
                }
                other => panic!("{text:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn unreadable_file_is_a_read_error() {
        let err = Log::read("/nonexistent/forcelab/log.csv").unwrap_err();
        assert!(matches!(err, PlotError::Read { .. }));
        assert!(err.to_string().contains("/nonexistent/forcelab/log.csv"));
    }
}
