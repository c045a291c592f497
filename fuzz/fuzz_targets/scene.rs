//! The scene reader on arbitrary text: it returns a scene or a located error, never panics.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = forcelab_scene::parse_scene(text, Path::new("fuzz/scene.toml"));
    }
});
