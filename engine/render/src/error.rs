//! [`RenderError`]: everything that can go wrong while building, rendering or encoding.

use std::path::PathBuf;

/// Errors of the renderer and the video sinks.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No graphics adapter could be found on any backend tried.
    #[error("no graphics adapter found (tried {tried}); {hint}")]
    NoAdapter {
        /// Backends tried and what each answered.
        tried: String,
        /// What to install to get a software adapter.
        hint: String,
    },
    /// The device could not be created or a GPU operation failed.
    #[error("graphics device error: {0}")]
    Device(String),
    /// A mesh file could not be read or parsed.
    #[error("mesh {}: {message}", path.display())]
    Mesh {
        /// The mesh file.
        path: PathBuf,
        /// What is wrong with it.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{}: {error}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The underlying error (in the message, not a `source()`: the text is not repeated).
        error: std::io::Error,
    },
    /// Video or image encoding failed.
    #[error("encoding error: {0}")]
    Encode(String),
    /// The caller passed inconsistent data (wrong pose count, wrong buffer size, ...).
    #[error("invalid input: {0}")]
    Input(String),
}

impl RenderError {
    /// An [`RenderError::Io`] for `path`.
    pub(crate) fn io(path: impl Into<PathBuf>, error: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            error,
        }
    }

    /// A [`RenderError::Mesh`] for `path`.
    pub(crate) fn mesh(path: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        Self::Mesh {
            path: path.into(),
            message: message.into(),
        }
    }
}
