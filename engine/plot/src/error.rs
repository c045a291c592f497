//! The one error type of this crate.

use std::path::PathBuf;

/// Everything that can go wrong while reading a log or drawing a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The log file could not be read (missing, not a regular file, larger than
    /// [`forcelab_files::Cap::LOG`], not UTF-8).
    #[error("cannot read {}: {error}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        error: forcelab_files::FileError,
    },
    /// The log is not a well-formed forcelab CSV.
    #[error("{}: line {line}: {message}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A column the figure needs is not in the log.
    #[error("{}: no column `{column}` (columns: {available})", path.display())]
    MissingColumn {
        /// The file.
        path: PathBuf,
        /// The column asked for.
        column: String,
        /// The columns that exist, comma-separated.
        available: String,
    },
    /// The log has nothing to draw (no rows, or no plottable column).
    #[error("{}: nothing to plot: {reason}", path.display())]
    NoData {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The output name does not end in `.png` or `.svg`.
    #[error("{}: unsupported output format (use .png or .svg)", path.display())]
    UnsupportedFormat {
        /// The output path.
        path: PathBuf,
    },
    /// The requested image size is unusable.
    #[error("image size {width_px}x{height_px} px is out of range ({min}..={max} px per side)")]
    BadSize {
        /// Requested width.
        width_px: u32,
        /// Requested height.
        height_px: u32,
        /// Smallest side allowed.
        min: u32,
        /// Largest side allowed.
        max: u32,
    },
    /// The drawing backend failed.
    #[error("cannot draw {}: {message}", path.display())]
    Draw {
        /// The output path.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
    /// The image could not be written (e.g. the output directory does not exist).
    #[error("cannot write {}: {message}", path.display())]
    Write {
        /// The output path.
        path: PathBuf,
        /// The operating system's (or the PNG encoder's) message.
        message: String,
    },
}

/// Longest text quoted from a log in a message, characters.
const QUOTE_MAX_CHARS: usize = 60;

/// `text` as quoted in a message: whole when short, else its first characters and the length
/// (a 1 GB cell gives a one-line message).
pub(crate) fn quote(text: &str) -> String {
    match text.char_indices().nth(QUOTE_MAX_CHARS) {
        None => text.to_string(),
        Some((end, _)) => format!("{}… ({} bytes)", &text[..end], text.len()),
    }
}
