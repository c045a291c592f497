//! A run's `log.csv` made whole after its process died: cut after its last complete row (the
//! header from `manifest.json` when not even that was written) and its rows counted, for the
//! `summary.json` a supervisor writes in the dead run's place (`forcelab run`'s parent, the
//! Python package's sweep runner).

use crate::error::RunError;
use std::fs::OpenOptions;
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::Path;

/// The rows of a whole `log.csv` at `path`: its lines after the header.
pub fn count_rows(path: &Path) -> Result<u64, RunError> {
    let mut file = std::fs::File::open(path).map_err(|e| RunError::io(path, e))?;
    let mut buf = vec![0u8; 1 << 16];
    let mut lines = 0u64;
    loop {
        let n = file.read(&mut buf).map_err(|e| RunError::io(path, e))?;
        if n == 0 {
            break;
        }
        lines += buf[..n].iter().filter(|&&b| b == b'\n').count() as u64;
    }
    Ok(lines.saturating_sub(1))
}

/// Cuts `log.csv` in `dir` after its last newline, so that a row being written when the child
/// died goes; a log without a whole header line gets the header from `manifest.json`.
/// Returns whether there is a `log.csv`.
pub fn repair_log(dir: &Path) -> Result<bool, RunError> {
    let path = dir.join("log.csv");
    let mut file = match OpenOptions::new().read(true).write(true).open(&path) {
        Ok(file) => file,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(RunError::io(&path, e)),
    };
    let io = |e| RunError::io(&path, e);
    let len = file.metadata().map_err(io)?.len();
    let keep = end_of_last_line(&mut file, len).map_err(io)?;
    if keep < len {
        file.set_len(keep).map_err(io)?;
    }
    if keep == 0 {
        if let Some(header) = manifest_header(dir) {
            file.seek(SeekFrom::Start(0)).map_err(io)?;
            file.write_all(header.as_bytes()).map_err(io)?;
        }
    }
    file.sync_all().map_err(io)?;
    Ok(true)
}

/// The offset just past the last `\n` of the first `len` bytes of `file` (0 if none), read
/// backwards in blocks.
fn end_of_last_line(file: &mut std::fs::File, len: u64) -> std::io::Result<u64> {
    const BLOCK: u64 = 1 << 16;
    let mut buf = vec![0u8; BLOCK as usize];
    let mut end = len;
    while end > 0 {
        let start = end.saturating_sub(BLOCK);
        let chunk = &mut buf[..usize::try_from(end - start).unwrap_or(0)];
        file.seek(SeekFrom::Start(start))?;
        file.read_exact(chunk)?;
        if let Some(i) = chunk.iter().rposition(|&b| b == b'\n') {
            return Ok(start + i as u64 + 1);
        }
        end = start;
    }
    Ok(0)
}

/// The header line of `log.csv` from the channels of `manifest.json` in `dir`, if it is there.
fn manifest_header(dir: &Path) -> Option<String> {
    // Without a readable manifest the log stays empty: nothing else says what its columns are.
    let text = std::fs::read_to_string(dir.join("manifest.json")).ok()?;
    let manifest: serde_json::Value = serde_json::from_str(&text).ok()?;
    let names: Vec<&str> = manifest
        .get("channels")?
        .as_array()?
        .iter()
        .filter_map(|c| c.get("name")?.as_str())
        .collect();
    (!names.is_empty()).then(|| names.join(",") + "\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> std::path::PathBuf {
        let dir =
            std::env::temp_dir().join(format!("forcelab-repair-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn a_torn_row_goes_and_whole_rows_stay() {
        let dir = dir("torn");
        let log = dir.join("log.csv");
        std::fs::write(&log, "time_s,x_m\n0,1\n0.001,2\n0.002,3.1").unwrap();
        assert!(repair_log(&dir).unwrap());
        assert_eq!(
            std::fs::read_to_string(&log).unwrap(),
            "time_s,x_m\n0,1\n0.001,2\n"
        );
        // Whole already: unchanged.
        assert!(repair_log(&dir).unwrap());
        assert_eq!(
            std::fs::read_to_string(&log).unwrap(),
            "time_s,x_m\n0,1\n0.001,2\n"
        );
        assert_eq!(count_rows(&log).unwrap(), 2);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_log_without_its_header_gets_the_manifests() {
        let dir = dir("header");
        let log = dir.join("log.csv");
        std::fs::write(&log, "time_s,x").unwrap();
        std::fs::write(
            dir.join("manifest.json"),
            r#"{"channels":[{"name":"time_s","unit":"s"},{"name":"x_m","unit":"m"}]}"#,
        )
        .unwrap();
        assert!(repair_log(&dir).unwrap());
        assert_eq!(std::fs::read_to_string(&log).unwrap(), "time_s,x_m\n");
        std::fs::remove_file(&log).unwrap();
        assert!(!repair_log(&dir).unwrap(), "no log, nothing made up");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn the_last_line_is_found_across_blocks() {
        let dir = dir("blocks");
        let log = dir.join("log.csv");
        let mut text = "h\n".to_string();
        text.push_str(&"7".repeat(200_000));
        std::fs::write(&log, &text).unwrap();
        assert!(repair_log(&dir).unwrap());
        assert_eq!(std::fs::read_to_string(&log).unwrap(), "h\n");
        assert_eq!(count_rows(&log).unwrap(), 0);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
