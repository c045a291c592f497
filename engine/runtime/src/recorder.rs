//! The recorder: channels declared up front (name, unit), then one CSV row per control tick,
//! streamed to disk. Values are written in Rust's shortest round-trip decimal form, so the
//! same run gives the same bytes.

use crate::error::RunError;
use crate::layout::{Layout, Row};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A recorded channel: one CSV column.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Channel {
    /// Column name; by convention it ends in its unit (`_m`, `_rad`, `_n`, `_nm`, `_s`...).
    pub name: String,
    /// Unit in SI notation (`"N"`, `"rad/s"`, `""` for dimensionless).
    pub unit: String,
}

impl Channel {
    /// A channel called `name` in `unit`.
    pub fn new(name: impl Into<String>, unit: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            unit: unit.into(),
        }
    }
}

/// Column-name suffix for a unit, following the project's naming convention.
pub fn unit_suffix(unit: &str) -> String {
    match unit {
        "" => String::new(),
        "N" => "_n".into(),
        "N*m" | "N·m" | "Nm" => "_nm".into(),
        "rad/s" => "_rad_s".into(),
        "m/s" => "_m_s".into(),
        other => {
            let clean: String = other
                .chars()
                .map(|c| {
                    if c.is_ascii_alphanumeric() {
                        c.to_ascii_lowercase()
                    } else {
                        '_'
                    }
                })
                .collect();
            format!("_{clean}")
        }
    }
}

/// Streams rows of a fixed set of channels to a CSV file.
pub struct CsvRecorder {
    out: BufWriter<File>,
    width: usize,
}

impl CsvRecorder {
    /// Creates the file and writes the header line.
    pub fn create(path: &Path, channels: &[Channel]) -> std::io::Result<Self> {
        let mut out = BufWriter::new(File::create(path)?);
        let header: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
        writeln!(out, "{}", header.join(","))?;
        Ok(Self {
            out,
            width: channels.len(),
        })
    }

    /// Appends one row; `row` must have one value per channel.
    pub fn write_row(&mut self, row: &[f64]) -> std::io::Result<()> {
        debug_assert_eq!(row.len(), self.width);
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                self.out.write_all(b",")?;
            }
            write!(self.out, "{v}")?;
        }
        self.out.write_all(b"\n")
    }

    /// Flushes everything written so far to disk.
    pub fn flush(&mut self) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// `log.csv` of a run: its layout, the row of the current tick, and the file it streams to.
pub struct RunLog {
    /// The columns.
    pub layout: Layout,
    /// The row being filled.
    pub row: Row,
    csv: CsvRecorder,
    path: PathBuf,
}

impl RunLog {
    /// Creates `path` with the header line of `layout`.
    pub fn create(path: PathBuf, layout: Layout) -> Result<Self, RunError> {
        let csv =
            CsvRecorder::create(&path, &layout.channels).map_err(|e| RunError::io(&path, e))?;
        Ok(Self {
            row: Row::new(&layout),
            layout,
            csv,
            path,
        })
    }

    /// Appends the row as it stands.
    pub fn write_row(&mut self) -> Result<(), RunError> {
        self.csv
            .write_row(self.row.values())
            .map_err(|e| RunError::io(&self.path, e))
    }

    /// Flushes everything written so far to disk.
    pub fn flush(&mut self) -> Result<(), RunError> {
        self.csv.flush().map_err(|e| RunError::io(&self.path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suffixes_follow_the_naming_convention() {
        assert_eq!(unit_suffix("N"), "_n");
        assert_eq!(unit_suffix("rad/s"), "_rad_s");
        assert_eq!(unit_suffix(""), "");
        assert_eq!(unit_suffix("kg"), "_kg");
    }

    #[test]
    fn writes_header_and_rows() {
        let dir = std::env::temp_dir().join(format!("forcelab-rec-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp dir");
        let path = dir.join("log.csv");
        let mut rec = CsvRecorder::create(
            &path,
            &[Channel::new("time_s", "s"), Channel::new("x_m", "m")],
        )
        .expect("create");
        rec.write_row(&[0.0, 0.1]).expect("row");
        rec.write_row(&[1.0 / 3.0, -2.5e-7]).expect("row");
        rec.flush().expect("flush");
        let text = std::fs::read_to_string(&path).expect("read");
        assert_eq!(text, "time_s,x_m\n0,0.1\n0.3333333333333333,-0.00000025\n");
    }
}
