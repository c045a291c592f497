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

/// 1-based line and column (in characters) of byte `offset` of `text`.
pub(crate) fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before.get(line_start..).map_or(0, |s| s.chars().count()) + 1;
    (line, column)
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
        let (line, column) = line_column(text, offset);
        Self::At {
            file: file.to_path_buf(),
            line,
            column,
            key_path: key_path.to_string(),
            message,
        }
    }
}
