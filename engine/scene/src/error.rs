//! The one error type of this crate, located by file, line, column and key path.

use std::fmt;
use std::path::{Path, PathBuf};

/// A scene that could not be read or is invalid, located in its file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneError {
    /// The scene file, as given to `load_scene`/`parse_scene`.
    pub file: PathBuf,
    /// 1-based line of the offending key or value; 0 for I/O errors.
    pub line: usize,
    /// 1-based column (in characters) of the offending key or value; 0 for I/O errors.
    pub column: usize,
    /// Dotted key path such as `references.q_j2.end_s` or `events[1].at_s`; empty when none applies.
    pub key_path: String,
    /// What is wrong, in words.
    pub message: String,
}

impl SceneError {
    /// An error with no position in the file (I/O).
    pub(crate) fn io(file: &Path, message: String) -> Self {
        Self {
            file: file.to_path_buf(),
            line: 0,
            column: 0,
            key_path: String::new(),
            message,
        }
    }

    /// An error at byte `offset` of `text`.
    pub(crate) fn at(
        file: &Path,
        text: &str,
        offset: usize,
        key_path: &str,
        message: String,
    ) -> Self {
        let (line, column) = line_column(text, offset);
        Self {
            file: file.to_path_buf(),
            line,
            column,
            key_path: key_path.to_string(),
            message,
        }
    }
}

impl SceneError {
    /// An error at byte `offset` of `text`, or with no position when `offset` is `None`.
    pub(crate) fn located(
        file: &Path,
        text: &str,
        offset: Option<usize>,
        key_path: &str,
        message: String,
    ) -> Self {
        let mut e = Self::at(file, text, offset.unwrap_or(0), key_path, message);
        if offset.is_none() {
            (e.line, e.column) = (0, 0);
        }
        e
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}:{}", self.line, self.column)?;
        }
        if !self.key_path.is_empty() {
            write!(f, ": `{}`", self.key_path)?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for SceneError {}

/// Longest text quoted from a scene in a message, characters.
const QUOTE_MAX_CHARS: usize = 60;

/// `text` as a message quotes it: whole when short, else its first characters and its length
/// (a megabyte-long key gives a one-line message).
pub(crate) fn quote(text: &str) -> String {
    match text.char_indices().nth(QUOTE_MAX_CHARS) {
        None => text.to_string(),
        Some((end, _)) => format!("{}… ({} bytes)", &text[..end], text.len()),
    }
}

/// 1-based line and character column of byte `offset` in `text` (clamped to the text): how
/// every located error of a TOML file (a scene, a sweep) names its place.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before[line_start..].chars().count() + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_counts_from_one() {
        let text = "a = 1\nbé = 2\n";
        assert_eq!(line_column(text, 0), (1, 1));
        assert_eq!(line_column(text, 4), (1, 5));
        assert_eq!(line_column(text, 6), (2, 1));
        // 'é' is two bytes but one column.
        assert_eq!(line_column(text, 9), (2, 3));
        // Inside a multi-byte character and past the end are clamped.
        assert_eq!(line_column(text, 8), (2, 2));
        assert_eq!(line_column(text, 1000), (3, 1));
    }

    #[test]
    fn display_with_and_without_position() {
        let mut e = SceneError::at(
            Path::new("scenes/demo/x.toml"),
            "a\nb\n",
            2,
            "controller.params.kp",
            "expected a number, found a string".into(),
        );
        assert_eq!(
            e.to_string(),
            "scenes/demo/x.toml:2:1: `controller.params.kp`: expected a number, found a string"
        );
        e.key_path.clear();
        assert_eq!(
            e.to_string(),
            "scenes/demo/x.toml:2:1: expected a number, found a string"
        );
        let io = SceneError::io(Path::new("x.toml"), "not found".into());
        assert_eq!(io.line, 0);
        assert_eq!(io.to_string(), "x.toml: not found");
    }
}
