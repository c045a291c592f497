//! The URDF loader on arbitrary text: a model or an error naming file and line, never a panic.
#![no_main]

use forcelab_model::{parse_urdf, LoadOptions};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = parse_urdf(text, Path::new("fuzz/robot.urdf"), &LoadOptions::default());
    }
});
