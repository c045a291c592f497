//! The `log.csv` reader of `forcelab plot` on arbitrary text: a log or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = forcelab_plot::Log::parse(text, "fuzz/log.csv");
    }
});
