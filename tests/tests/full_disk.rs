//! A run whose disk fills up (a 256 KiB tmpfs): the run ends with a non-zero exit status and an
//! error naming `log.csv` and the reason, `log.csv` keeps only whole rows (it is cut back to whole
//! rows, 64 KiB short of what it held, which frees room), and `summary.json` is written whole with `status = "error"`.
//! Needs root to mount the tmpfs, as CI has; elsewhere it says it was skipped.

use forcelab_tests::{forcelab_run, read_summary, repo_path, Csv, TempDir};
use std::path::{Path, PathBuf};
use std::process::Command;

/// A tmpfs of a given size mounted on a temporary directory, unmounted on drop.
struct Tmpfs {
    _dir: TempDir,
    path: PathBuf,
}

impl Tmpfs {
    /// Mounts `bytes` of tmpfs; `None` where mounting is not allowed.
    fn mount(bytes: usize) -> Option<Self> {
        let dir = TempDir::new("full_disk");
        let path = dir.join("mnt");
        std::fs::create_dir_all(&path).ok()?;
        let status = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={bytes}"), "tmpfs"])
            .arg(&path)
            .status()
            .ok()?;
        status.success().then_some(Self { _dir: dir, path })
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.path).status();
    }
}

fn assert_whole_rows(out: &Path) -> usize {
    // `Csv::read` panics on a row that is not whole (too few values or a cut number).
    let log = Csv::log(out);
    log.rows.len()
}

#[test]
fn a_full_disk_ends_the_run_with_whole_rows_and_an_error() {
    let Some(disk) = Tmpfs::mount(256 * 1024) else {
        eprintln!("skipped: cannot mount a tmpfs here (needs root)");
        return;
    };
    let out = disk.path.join("out");
    // About 920 bytes a row: the 751 rows of the 2.5 s press do not fit in 256 KiB.
    let (code, _, stderr) = forcelab_run(&repo_path("scenes/demo/arm_press.toml"), &out);
    assert!(matches!(code, Some(c) if c != 0), "exit {code:?}: {stderr}");
    assert!(
        stderr.contains("log.csv") && stderr.contains("No space left on device"),
        "the error names the file and the reason: {stderr}"
    );
    let rows = assert_whole_rows(&out);
    assert!((10..751).contains(&rows), "{rows} whole rows kept");
    let summary = read_summary(&out);
    assert_eq!(summary["status"], "error", "{summary}");
    let error = summary["error"].as_str().unwrap_or_default();
    assert!(error.contains("No space left on device"), "{error}");
}
