//! `sweep.csv`: one row per variant.

use crate::axes::Axis;
use crate::row::SweepRow;
use crate::table::Table;
use std::io;
use std::path::Path;

/// Writes `sweep.csv` to `path` (atomically: a temporary file, then a rename): the columns
/// `id`, one per axis (its name, which ends in its unit), `status`, `error`, `run_wall_s`,
/// then every scalar key of the summaries, sorted (numbers in their shortest round-trip
/// form; an empty cell where a variant lacks the key or it is null).
pub fn write_csv(path: &Path, axes: &[Axis], rows: &[SweepRow]) -> io::Result<()> {
    write_table_csv(path, &Table::new(axes, rows))
}

/// Writes `table` as CSV to `path`, atomically.
pub fn write_table_csv(path: &Path, table: &Table) -> io::Result<()> {
    write_atomic(path, table.to_csv(&[]).as_bytes())
}

/// Writes `bytes` to a temporary file beside `path`, then renames it to `path`.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path)
}
