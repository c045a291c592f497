//! The one error type of this crate.

use std::path::PathBuf;

/// A sweep that cannot be used, found before any variant runs.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SweepError {
    /// A problem in the sweep file at a 1-based line and column, with the key path it
    /// concerns (`axis[1].key`, or the scene key an axis names).
    #[error("{}:{line}:{column}: {}{message}", file.display(), key_prefix(key_path))]
    At {
        /// The sweep file.
        file: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column (in characters).
        column: usize,
        /// Dotted key path; empty when none applies.
        key_path: String,
        /// What is wrong, in words.
        message: String,
    },
    /// A file that cannot be read.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why, in words.
        message: String,
    },
    /// The base scene itself is invalid (located in the scene file).
    #[error("the base scene is invalid: {0}")]
    BaseScene(forcelab_scene::SceneError),
}

/// "`key`: " or nothing.
fn key_prefix(key_path: &str) -> String {
    if key_path.is_empty() {
        String::new()
    } else {
        format!("`{key_path}`: ")
    }
}

impl SweepError {
    /// An error at byte `offset` of the sweep `text`.
    pub(crate) fn at(
        file: &std::path::Path,
        text: &str,
        offset: usize,
        key_path: &str,
        message: String,
    ) -> Self {
        let (line, column) = forcelab_scene::line_column(text, offset);
        Self::At {
            file: file.to_path_buf(),
            line,
            column,
            key_path: key_path.to_string(),
            message,
        }
    }
}
