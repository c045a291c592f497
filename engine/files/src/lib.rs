//! forcelab's one way to read an input file (scene, URDF, mesh, table, log): the path must name
//! a regular file (a FIFO, device, socket or directory is refused at once, before anything is
//! opened, so nothing blocks or reads forever), and at most a stated number of bytes is read
//! ([`Cap`]: 64 MiB for a scene or URDF, 256 MiB for a mesh, 1 GiB for a log).
//!
//! A [`FileError`] says what is wrong with the file but not its path: the caller's error names
//! the path once (`robots/x.urdf: cannot read the URDF file: it is a directory, not a regular
//! file`). It has no `source()`, so a chain of errors never repeats its text.

#![forbid(unsafe_code)]

use std::fmt;
use std::fs::{File, Metadata};
use std::io::Read;
use std::path::Path;

/// One mebibyte, bytes.
const MIB: u64 = 1 << 20;

/// What kind of input a file is, and the most bytes forcelab reads of it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cap {
    /// The kind of file, for messages: `a scene file`, `a URDF file`.
    pub what: &'static str,
    /// The largest size read, bytes.
    pub max_bytes: u64,
}

impl Cap {
    /// A scene file (TOML): 64 MiB.
    pub const SCENE: Cap = Cap::new("a scene file", 64 * MIB);
    /// A URDF file: 64 MiB.
    pub const URDF: Cap = Cap::new("a URDF file", 64 * MIB);
    /// A mesh file (STL, OBJ): 256 MiB.
    pub const MESH: Cap = Cap::new("a mesh file", 256 * MIB);
    /// A table a plugin reads (a `*_path` parameter, e.g. `table_path`): 64 MiB.
    pub const TABLE: Cap = Cap::new("a table file", 64 * MIB);
    /// A run's `log.csv` given to `forcelab plot`: 1 GiB.
    pub const LOG: Cap = Cap::new("a log file", 1024 * MIB);
    /// A run's `manifest.json`: 16 MiB.
    pub const MANIFEST: Cap = Cap::new("a manifest file", 16 * MIB);

    /// A cap of `max_bytes` for files of kind `what`.
    pub const fn new(what: &'static str, max_bytes: u64) -> Cap {
        Cap { what, max_bytes }
    }
}

/// Why a file could not be read. The message does not name the path (the caller does).
#[derive(Debug)]
pub enum FileError {
    /// The operating system's error (no such file, permission denied, ...).
    Io(std::io::Error),
    /// The path names something other than a regular file.
    NotRegular {
        /// What it is: `a directory`, `a FIFO (named pipe)`, `a character device`, ...
        kind: &'static str,
    },
    /// The file is larger than its [`Cap`].
    TooLarge {
        /// The cap that was exceeded.
        cap: Cap,
        /// The file's size, bytes, where the file system reports it (else more than the cap).
        size: Option<u64>,
    },
    /// The file is not UTF-8 text.
    NotUtf8 {
        /// Length of the valid prefix, bytes (the offset of the first bad byte).
        valid_up_to: usize,
    },
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileError::Io(e) => write!(f, "{e}"),
            FileError::NotRegular { kind } => write!(f, "it is {kind}, not a regular file"),
            FileError::TooLarge { cap, size } => {
                let limit = bytes(cap.max_bytes);
                match size {
                    Some(size) => write!(
                        f,
                        "it has {}; forcelab reads at most {limit} of {}",
                        bytes(*size),
                        cap.what
                    ),
                    None => write!(
                        f,
                        "it is longer than the {limit} forcelab reads of {}",
                        cap.what
                    ),
                }
            }
            FileError::NotUtf8 { valid_up_to } => {
                write!(f, "it is not UTF-8 text (bad byte at offset {valid_up_to})")
            }
        }
    }
}

/// No `source()`: the message already holds everything (see the crate docs).
impl std::error::Error for FileError {}

/// `1.5 GiB`, `64 MiB`, `12 kiB`, `80 bytes`.
fn bytes(n: u64) -> String {
    let units = [(1 << 30, "GiB"), (MIB, "MiB"), (1 << 10, "kiB")];
    for (size, unit) in units {
        if n >= size {
            let whole = n / size;
            return if whole * size == n {
                format!("{whole} {unit}")
            } else {
                format!("{:.1} {unit}", n as f64 / size as f64)
            };
        }
    }
    format!("{n} bytes")
}

/// What a file type is, in words, if it is not a regular file.
fn irregular_kind(file_type: std::fs::FileType) -> Option<&'static str> {
    if file_type.is_file() {
        return None;
    }
    if file_type.is_dir() {
        return Some("a directory");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return Some("a FIFO (named pipe)");
        }
        if file_type.is_char_device() {
            return Some("a character device");
        }
        if file_type.is_block_device() {
            return Some("a block device");
        }
        if file_type.is_socket() {
            return Some("a socket");
        }
    }
    Some("not a regular file")
}

/// The metadata of `path` (symbolic links followed) if it names a regular file; anything else
/// is an error, found without opening the file.
pub fn regular_file(path: &Path) -> Result<Metadata, FileError> {
    let meta = std::fs::metadata(path).map_err(FileError::Io)?;
    match irregular_kind(meta.file_type()) {
        None => Ok(meta),
        Some(kind) => Err(FileError::NotRegular { kind }),
    }
}

/// The bytes of the regular file at `path`, at most `cap.max_bytes` of them (a larger file is
/// an error, found from its size before reading when the file system reports it).
pub fn read_bytes(path: &Path, cap: Cap) -> Result<Vec<u8>, FileError> {
    let meta = regular_file(path)?;
    let too_large = |size| FileError::TooLarge { cap, size };
    if meta.len() > cap.max_bytes {
        return Err(too_large(Some(meta.len())));
    }
    let file = File::open(path).map_err(FileError::Io)?;
    // The path may have changed between the two looks: check what was opened.
    let opened = file.metadata().map_err(FileError::Io)?;
    if let Some(kind) = irregular_kind(opened.file_type()) {
        return Err(FileError::NotRegular { kind });
    }
    // A size of 0 is what some special files report (/proc): read up to the cap regardless.
    let capacity = usize::try_from(opened.len().min(cap.max_bytes)).unwrap_or(0);
    let mut data = Vec::with_capacity(capacity);
    file.take(cap.max_bytes.saturating_add(1))
        .read_to_end(&mut data)
        .map_err(FileError::Io)?;
    if data.len() as u64 > cap.max_bytes {
        return Err(too_large(None));
    }
    Ok(data)
}

/// The UTF-8 text of the regular file at `path`, read as by [`read_bytes`].
pub fn read_text(path: &Path, cap: Cap) -> Result<String, FileError> {
    String::from_utf8(read_bytes(path, cap)?).map_err(|e| FileError::NotUtf8 {
        valid_up_to: e.utf8_error().valid_up_to(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn temp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("forcelab-files-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    #[test]
    fn reads_a_small_file() {
        let path = temp("small.txt");
        std::fs::write(&path, "héllo").unwrap();
        assert_eq!(read_text(&path, Cap::SCENE).unwrap(), "héllo");
        assert_eq!(read_bytes(&path, Cap::new("x", 6)).unwrap().len(), 6);
    }

    #[test]
    fn a_directory_is_refused_by_name() {
        let e = read_bytes(&std::env::temp_dir(), Cap::SCENE).unwrap_err();
        assert_eq!(e.to_string(), "it is a directory, not a regular file");
    }

    #[cfg(unix)]
    #[test]
    fn devices_are_refused_before_reading() {
        let e = read_bytes(Path::new("/dev/zero"), Cap::URDF).unwrap_err();
        assert_eq!(
            e.to_string(),
            "it is a character device, not a regular file"
        );
        assert!(regular_file(Path::new("/dev/null")).is_err());
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_is_refused_without_blocking() {
        let path = temp("fifo");
        let _ = std::fs::remove_file(&path);
        let made = std::process::Command::new("mkfifo").arg(&path).status();
        if !made.is_ok_and(|s| s.success()) {
            return; // no mkfifo on this machine
        }
        let e = read_text(&path, Cap::LOG).unwrap_err();
        assert_eq!(
            e.to_string(),
            "it is a FIFO (named pipe), not a regular file"
        );
    }

    #[test]
    fn a_file_over_its_cap_is_refused_with_both_sizes() {
        let path = temp("big.txt");
        std::fs::write(&path, vec![b'a'; 3000]).unwrap();
        let e = read_bytes(&path, Cap::new("a test file", 2048)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "it has 2.9 kiB; forcelab reads at most 2 kiB of a test file"
        );
        let huge = FileError::TooLarge {
            cap: Cap::SCENE,
            size: Some(1 << 30),
        };
        assert_eq!(
            huge.to_string(),
            "it has 1 GiB; forcelab reads at most 64 MiB of a scene file"
        );
    }

    #[test]
    fn a_missing_file_is_the_os_error_once() {
        let e = read_text(Path::new("/nonexistent/forcelab/x"), Cap::SCENE).unwrap_err();
        assert_eq!(e.to_string(), "No such file or directory (os error 2)");
        assert!(std::error::Error::source(&e).is_none());
    }

    #[test]
    fn invalid_utf8_names_the_offset() {
        let path = temp("latin1.txt");
        std::fs::write(&path, b"ab\xe9").unwrap();
        let e = read_text(&path, Cap::SCENE).unwrap_err();
        assert_eq!(e.to_string(), "it is not UTF-8 text (bad byte at offset 2)");
    }
}
