//! The recorder: channels declared up front (name, unit), then one CSV row per control tick,
//! streamed to disk. Each value is written in Rust's shortest round-trip digits, plain
//! (`0.25`) or, for magnitudes below 1e-6 or from 1e21 on, with an exponent (`4.2e-39`), so the
//! same run gives the same bytes and a number never takes 40 digits. Rows are written whole: a
//! row is formatted in full before it goes to the file.
//!
//! Every row is the operating system's as soon as it is written (a shared map of the file,
//! [`CrashSafeFile`], no system call per row): a plugin that crashes, aborts, exits or is
//! killed in a step loses no row of a tick it returned from. The file is synced to the disk
//! (`fdatasync`, by a thread of its own) every 0.25 s of wall time
//! ([`forcelab_host::crash_safe_file::SYNC_INTERVAL`]) and at every end of a run, so a power
//! cut loses at most that much.

use crate::error::RunError;
use forcelab_host::CrashSafeFile;
use forcelab_metrics::{Channel, Layout, Row};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Room that cutting a log back after a full disk frees for the files written after it
/// (`summary.json`, about 1.5 KiB), bytes: the rows of the log's last 64 KiB are dropped.
const CUT_BACK_RESERVE_BYTES: u64 = 1 << 16;

/// Smallest magnitude written without an exponent (as ECMAScript's `Number::toString`).
const PLAIN_MIN: f64 = 1e-6;
/// Magnitude from which numbers are written with an exponent.
const PLAIN_MAX: f64 = 1e21;

/// Appends `v` to `out` in Rust's shortest round-trip digits: plain for
/// 1e-6 ≤ |v| < 1e21 and zero (`0.25`, `-0.000001`), with an exponent otherwise (`4.2e-39`,
/// `1e21`); `NaN`, `inf`, `-inf` as such.
pub fn push_number(out: &mut Vec<u8>, v: f64) {
    let magnitude = v.abs();
    let plain = v == 0.0 || !v.is_finite() || (PLAIN_MIN..PLAIN_MAX).contains(&magnitude);
    // Writing to a Vec cannot fail: the results carry nothing.
    let _ = if plain {
        write!(out, "{v}")
    } else {
        write!(out, "{v:e}")
    };
}

/// Streams rows of a fixed set of channels to a CSV file, through a
/// [`CrashSafeFile`] (every row the kernel's as soon as it is written). After a write error
/// (a full disk) the file is cut back to whole rows, [`CUT_BACK_RESERVE_BYTES`] short of
/// those it held (so that the run's summary fits), so it never ends in a torn row, and later
/// writes fail.
pub struct CsvRecorder {
    /// The file; `None` once a write failed.
    out: Option<CrashSafeFile>,
    width: usize,
    /// The row being formatted (reused: no allocation per row once it has grown).
    line: Vec<u8>,
    /// Bytes of the header line.
    header_bytes: u64,
}

impl CsvRecorder {
    /// Creates the file and writes the header line.
    pub fn create(path: &Path, channels: &[Channel]) -> std::io::Result<Self> {
        let header: Vec<&str> = channels.iter().map(|c| c.name.as_str()).collect();
        let mut recorder = Self {
            out: Some(CrashSafeFile::create(path)?),
            width: channels.len(),
            line: Vec::with_capacity(32 * channels.len()),
            header_bytes: 0,
        };
        recorder.line.extend_from_slice(header.join(",").as_bytes());
        recorder.line.push(b'\n');
        recorder.write_line()?;
        recorder.header_bytes = recorder.line.len() as u64;
        Ok(recorder)
    }

    /// Appends one row; `row` must have one value per channel.
    pub fn write_row(&mut self, row: &[f64]) -> std::io::Result<()> {
        debug_assert_eq!(row.len(), self.width);
        self.line.clear();
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                self.line.push(b',');
            }
            push_number(&mut self.line, *v);
        }
        self.line.push(b'\n');
        self.write_line()
    }

    /// Syncs what is written to the disk.
    #[cfg(test)]
    pub fn sync(&mut self) -> std::io::Result<()> {
        let Some(out) = self.out.as_ref() else {
            return Err(closed());
        };
        out.sync()
    }

    /// Syncs and ends the file at its last row (the end of a run).
    pub fn close(&mut self) -> std::io::Result<()> {
        let Some(out) = self.out.as_mut() else {
            return Err(closed());
        };
        out.sync()?;
        out.trim()
    }

    /// Bytes of whole lines in the file.
    #[cfg(test)]
    fn file_bytes(&self) -> u64 {
        self.out.as_ref().map_or(0, CrashSafeFile::len)
    }

    /// Appends the formatted line to the file.
    fn write_line(&mut self) -> std::io::Result<()> {
        let Some(out) = self.out.as_mut() else {
            return Err(closed());
        };
        match out.write_all(&self.line) {
            Ok(()) => Ok(()),
            Err(e) => Err(self.cut_back(e)),
        }
    }

    /// After write error `e`: cuts the file back to the end of the last whole line
    /// [`CUT_BACK_RESERVE_BYTES`] before the whole lines it held (the header at least),
    /// closes it and returns `e`.
    fn cut_back(&mut self, e: std::io::Error) -> std::io::Error {
        if let Some(mut out) = self.out.take() {
            let limit = out.len().saturating_sub(CUT_BACK_RESERVE_BYTES);
            let keep = if limit <= self.header_bytes {
                self.header_bytes
            } else {
                line_end_before(out.written(), limit).max(self.header_bytes)
            };
            // Best effort: `e` is the error to report; a failed cut leaves the zeros of the
            // last chunk after whole lines, which readers (and the supervisor) trim.
            let _ = out.cut(keep);
        }
        e
    }
}

/// The end of the last line that ends at or before byte `limit` of `bytes` (0 if none).
fn line_end_before(bytes: &[u8], limit: u64) -> u64 {
    let limit = usize::try_from(limit)
        .unwrap_or(usize::MAX)
        .min(bytes.len());
    bytes[..limit]
        .iter()
        .rposition(|b| *b == b'\n')
        .map_or(0, |i| i as u64 + 1)
}

/// The error of a write to a log closed after an earlier write error.
fn closed() -> std::io::Error {
    std::io::Error::other("the log was closed after an earlier write error")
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

    /// Appends the row as it stands (the kernel's at once; synced to the disk in the
    /// background).
    pub fn write_row(&mut self) -> Result<(), RunError> {
        self.csv
            .write_row(self.row.values())
            .map_err(|e| RunError::io(&self.path, e))
    }

    /// Syncs the file to the disk and ends it at its last row (the end of a run).
    pub fn flush(&mut self) -> Result<(), RunError> {
        self.csv.close().map_err(|e| RunError::io(&self.path, e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        rec.close().expect("close");
        let text = std::fs::read_to_string(&path).expect("read");
        assert_eq!(text, "time_s,x_m\n0,0.1\n0.3333333333333333,-2.5e-7\n");
    }

    #[test]
    fn a_full_disk_leaves_whole_rows() {
        // /dev/full accepts opening and fails every write with ENOSPC.
        let full = Path::new("/dev/full");
        if !full.exists() {
            return;
        }
        let e = CsvRecorder::create(full, &[Channel::new("time_s", "s")])
            .err()
            .expect("no space");
        assert_eq!(e.kind(), std::io::ErrorKind::StorageFull);
        // On a file: a failed write closes the log, and later writes say so.
        let dir = std::env::temp_dir().join(format!("forcelab-full-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp dir");
        let path = dir.join("log.csv");
        let mut rec = CsvRecorder::create(&path, &[Channel::new("x", "")]).expect("create");
        rec.write_row(&[1.0]).expect("row");
        rec.sync().expect("sync");
        let e = rec.cut_back(std::io::Error::other("disk full"));
        assert_eq!(e.to_string(), "disk full");
        assert!(rec.write_row(&[2.0]).is_err());
        // Less than the reserve written: the header alone is kept.
        assert_eq!(std::fs::read_to_string(&path).expect("read"), "x\n");
        // A long log: cut to whole rows, at least the reserve short of what the file held.
        let mut rec = CsvRecorder::create(&path, &[Channel::new("x", "")]).expect("create");
        for i in 0..40_000 {
            rec.write_row(&[f64::from(i) + 0.5]).expect("row");
        }
        let held = rec.file_bytes();
        assert!(held > CUT_BACK_RESERVE_BYTES * 2, "written: {held}");
        let _ = rec.cut_back(std::io::Error::other("disk full"));
        let text = std::fs::read_to_string(&path).expect("read");
        let kept = text.len() as u64;
        assert!(
            text.ends_with('\n') && text.starts_with("x\n0.5\n1.5\n"),
            "{kept}"
        );
        assert!(
            (held - CUT_BACK_RESERVE_BYTES - 10..=held - CUT_BACK_RESERVE_BYTES).contains(&kept)
        );
        let rows: Vec<&str> = text.lines().skip(1).collect();
        for (i, row) in rows.iter().enumerate() {
            assert_eq!(*row, format!("{}", i as f64 + 0.5));
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn numbers_take_the_shortest_round_trip_form() {
        let cases = [
            (0.0, "0"),
            (-0.0, "-0"),
            (0.25, "0.25"),
            (123456.0, "123456"),
            (1e21, "1e21"),
            (4.2e-39, "4.2e-39"),
            (0.001, "0.001"),
            (0.000001, "0.000001"),
            (-9.9e-7, "-9.9e-7"),
            (1234500000.0, "1234500000"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
            (f64::MAX, "1.7976931348623157e308"),
        ];
        for (v, text) in cases {
            let mut out = b"x,".to_vec();
            push_number(&mut out, v);
            assert_eq!(String::from_utf8_lossy(&out[2..]), text, "{v:?}");
            let back: f64 = text.parse().expect("parses");
            assert!(back == v || (back.is_nan() && v.is_nan()));
            assert_eq!(back.to_bits() == v.to_bits(), !v.is_nan() || back.is_nan());
        }
    }
}
