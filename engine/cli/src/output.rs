//! Printing to stdout without panicking when the reader has gone (`forcelab run … | head -1`).

/// `println!` that ignores write errors such as a closed pipe.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}
