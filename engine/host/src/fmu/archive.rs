//! Unpacking a `.fmu` (a zip archive) into a fresh temporary directory, removed on drop.

use super::FmuError;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Most bytes an FMU may unpack to, all entries together: 1 GiB (a guard against zip bombs).
pub const MAX_UNPACKED_BYTES: u64 = 1 << 30;

/// An unpacked FMU: its directory exists until this is dropped.
#[derive(Debug)]
pub struct Unpacked {
    dir: PathBuf,
}

impl Unpacked {
    /// Unpacks `fmu` into a new directory under the system's temporary directory. An entry
    /// whose name is absolute or climbs out with `..`, a symbolic link, or more than
    /// [`MAX_UNPACKED_BYTES`] in all is refused (and nothing is left behind).
    pub fn extract(fmu: &Path) -> Result<Self, FmuError> {
        let unpacked = Self {
            dir: fresh_dir().map_err(|e| {
                archive_error(fmu, format!("cannot create a temporary directory: {e}"))
            })?,
        };
        unpack(fmu, &unpacked.dir)?;
        Ok(unpacked)
    }

    /// The directory the FMU was unpacked into.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

impl Drop for Unpacked {
    fn drop(&mut self) {
        // Best effort: a temporary directory left behind is no reason to fail a run.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn archive_error(fmu: &Path, message: String) -> FmuError {
    FmuError::Archive {
        fmu: fmu.to_path_buf(),
        message,
    }
}

/// A directory no other run uses: `forcelab-fmu-<pid>-<n>` in the temporary directory.
fn fresh_dir() -> std::io::Result<PathBuf> {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let base = std::env::temp_dir();
    loop {
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir = base.join(format!("forcelab-fmu-{}-{n}", std::process::id()));
        match std::fs::create_dir(&dir) {
            Ok(()) => return Ok(dir),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
}

/// Writes every entry of the archive `fmu` under `dir`.
fn unpack(fmu: &Path, dir: &Path) -> Result<(), FmuError> {
    let fail = |message: String| archive_error(fmu, message);
    let file = std::fs::File::open(fmu).map_err(|e| fail(format!("cannot open: {e}")))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| fail(format!("is not a zip archive (an FMU is one): {e}")))?;
    let mut budget = MAX_UNPACKED_BYTES;
    for i in 0..zip.len() {
        let mut entry = zip
            .by_index(i)
            .map_err(|e| fail(format!("cannot read entry {i}: {e}")))?;
        let name = entry.name().to_string();
        let relative = safe_relative_path(&name).ok_or_else(|| {
            fail(format!(
                "entry `{name}` would be written outside the FMU's directory (an absolute path or `..`): refused"
            ))
        })?;
        if entry.is_symlink() {
            return Err(fail(format!("entry `{name}` is a symbolic link: refused")));
        }
        let target = dir.join(&relative);
        let io = |e: std::io::Error| fail(format!("cannot unpack `{name}`: {e}"));
        if entry.is_dir() {
            std::fs::create_dir_all(&target).map_err(io)?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(io)?;
        }
        let mut out = std::fs::File::create(&target).map_err(io)?;
        let copied = std::io::copy(&mut (&mut entry).take(budget + 1), &mut out).map_err(io)?;
        if copied > budget {
            return Err(fail(format!(
                "unpacks to more than {MAX_UNPACKED_BYTES} bytes: refused"
            )));
        }
        budget -= copied;
    }
    Ok(())
}

/// `name` as a relative path of normal components only; `None` for an absolute path, a drive
/// or root prefix, or a `..` anywhere (`.` components are dropped).
pub fn safe_relative_path(name: &str) -> Option<PathBuf> {
    use std::path::Component;
    if name.contains('\\') {
        // A Windows separator in a zip entry name: refuse rather than guess.
        return None;
    }
    let mut out = PathBuf::new();
    for c in Path::new(name).components() {
        match c {
            Component::Normal(part) => out.push(part),
            Component::CurDir => {}
            Component::ParentDir | Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    (!out.as_os_str().is_empty()).then_some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn zip_with(path: &Path, entries: &[(&str, &[u8])]) {
        let mut w = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
        for (name, data) in entries {
            w.start_file(*name, zip::write::SimpleFileOptions::default())
                .unwrap();
            w.write_all(data).unwrap();
        }
        w.finish().unwrap();
    }

    fn temp(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("forcelab-archive-{}-{name}", std::process::id()))
    }

    #[test]
    fn entry_names_that_leave_the_directory_are_refused() {
        for bad in [
            "../x",
            "a/../../x",
            "/etc/passwd",
            "a/..",
            "a\\..\\x",
            "",
            ".",
        ] {
            assert_eq!(safe_relative_path(bad), None, "{bad}");
        }
        assert_eq!(
            safe_relative_path("./binaries/x86_64-linux/m.so"),
            Some(PathBuf::from("binaries/x86_64-linux/m.so"))
        );
        assert_eq!(
            safe_relative_path("modelDescription.xml"),
            Some(PathBuf::from("modelDescription.xml"))
        );
    }

    #[test]
    fn an_archive_is_unpacked_and_removed_on_drop() {
        let fmu = temp("ok.fmu");
        zip_with(
            &fmu,
            &[
                ("modelDescription.xml", b"<x/>"),
                ("resources/a/b.txt", b"hello"),
            ],
        );
        let unpacked = Unpacked::extract(&fmu).unwrap();
        let dir = unpacked.dir().to_path_buf();
        assert_eq!(
            std::fs::read_to_string(dir.join("resources/a/b.txt")).unwrap(),
            "hello"
        );
        drop(unpacked);
        assert!(!dir.exists());
        std::fs::remove_file(&fmu).unwrap();
    }

    #[test]
    fn a_traversing_entry_is_refused_and_nothing_escapes() {
        let fmu = temp("evil.fmu");
        let marker = format!("forcelab-escaped-{}.txt", std::process::id());
        let name = format!("../{marker}");
        zip_with(
            &fmu,
            &[("modelDescription.xml", b"<x/>"), (&name, b"gotcha")],
        );
        let e = Unpacked::extract(&fmu).unwrap_err();
        let text = e.to_string();
        assert!(text.contains(&format!("entry `{name}`")), "{text}");
        assert!(text.contains("outside the FMU's directory"), "{text}");
        assert!(
            text.starts_with(&format!("FMU {}", fmu.display())),
            "{text}"
        );
        assert!(!std::env::temp_dir().join(&marker).exists());
        std::fs::remove_file(&fmu).unwrap();
    }

    #[test]
    fn a_file_that_is_no_zip_says_so() {
        let fmu = temp("text.fmu");
        std::fs::write(&fmu, "not a zip").unwrap();
        let text = Unpacked::extract(&fmu).unwrap_err().to_string();
        assert!(text.contains("is not a zip archive"), "{text}");
        std::fs::remove_file(&fmu).unwrap();
    }
}
