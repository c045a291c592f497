//! Printing to stdout without panicking when the reader has gone (`forcelab run … | head -1`),
//! and without losing a failed write unnoticed (`forcelab check scene.toml > /dev/full`).

use std::sync::OnceLock;

/// The first write error of standard output other than a closed pipe.
static STDOUT_ERROR: OnceLock<String> = OnceLock::new();

/// `println!` that survives a closed pipe and records any other write error
/// ([`stdout_error`]).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let written = writeln!(std::io::stdout(), $($arg)*)
            .and_then(|()| std::io::stdout().flush());
        $crate::output::note(written);
    }};
}

/// Records the error of a write to standard output, unless it is a closed pipe (a reader that
/// has gone, such as `head -1`, wants no more).
pub fn note(written: std::io::Result<()>) {
    if let Err(e) = written {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            // Only the first error counts; a later one has the same cause.
            let _ = STDOUT_ERROR.set(e.to_string());
        }
    }
}

/// The first write error of standard output, if any (the command's exit status is then not 0).
pub fn stdout_error() -> Option<&'static str> {
    STDOUT_ERROR.get().map(String::as_str)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_closed_pipe_is_no_error_and_a_full_disk_is() {
        note(Err(std::io::Error::from(std::io::ErrorKind::BrokenPipe)));
        assert_eq!(stdout_error(), None);
        note(Err(std::io::Error::from_raw_os_error(28)));
        assert!(stdout_error().is_some_and(|e| e.contains("No space left")));
    }
}
