//! The one error type of this crate.

use std::path::PathBuf;

/// Everything that can go wrong while reading a log or drawing a figure.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The log file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The underlying I/O error.
        source: std::io::Error,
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
    /// The drawing backend failed (e.g. the output directory does not exist).
    #[error("cannot draw {}: {message}", path.display())]
    Draw {
        /// The output path.
        path: PathBuf,
        /// The backend's message.
        message: String,
    },
}
