//! Every input in `fuzz/corpus_regressions/<target>/` (inputs the fuzzers of `fuzz/` found, and
//! hand-written edge cases) goes through the same reader as its fuzz target: each must give a
//! value or an error, never a panic. A file that panics fails this test with its name.

use forcelab_model::{parse_urdf, LoadOptions};
use forcelab_tests::repo_path;
use std::panic::catch_unwind;
use std::path::{Path, PathBuf};

/// The files of `fuzz/corpus_regressions/<target>`, sorted.
fn corpus(target: &str) -> Vec<PathBuf> {
    let dir = repo_path(&format!("fuzz/corpus_regressions/{target}"));
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|entry| Some(entry.ok()?.path()))
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    assert!(!files.is_empty(), "{} has no inputs", dir.display());
    files
}

/// Runs `read` on each input of `target` (as text, when it is UTF-8, as the fuzz targets do).
fn walk(target: &str, read: fn(&str, &Path)) {
    for path in corpus(target) {
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let Ok(text) = String::from_utf8(bytes) else {
            continue;
        };
        let outcome = catch_unwind(|| read(&text, &path));
        assert!(
            outcome.is_ok(),
            "{} panics the {target} reader",
            path.display()
        );
    }
}

#[test]
fn scene_inputs_give_a_scene_or_an_error() {
    walk("scene", |text, path| {
        let _ = forcelab_scene::parse_scene(text, path);
    });
}

#[test]
fn urdf_inputs_give_a_model_or_an_error() {
    walk("urdf", |text, path| {
        let _ = parse_urdf(text, path, &LoadOptions::default());
    });
}

#[test]
fn csv_inputs_give_a_log_or_an_error() {
    walk("csv", |text, path| {
        let _ = forcelab_plot::Log::parse(text, path);
    });
}
