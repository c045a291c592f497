//! The URDF corpus of issue 14 (`tests/fixtures/urdf_corpus/`): one small file per class of
//! URDF as published (zero-mass frames, a massless root, CAD inertias, `effort="0"`,
//! `package:///`, malformed or self-referencing meshes, mimic joints, xacro wrappers, fuzzer
//! finds), each with its expected outcome in `expected.toml`: it loads (with no warning), it
//! loads with warnings containing the given texts, or it is an error containing them. A file
//! may have several entries (with different load options). Every `.urdf` of the directory must
//! have an entry, so a new file cannot go unchecked.

use forcelab_model::{load_urdf, LoadOptions};
use std::path::{Path, PathBuf};

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures/urdf_corpus")
}

/// One `[[case]]` of the manifest.
struct Case {
    file: String,
    outcome: String,
    contains: Vec<String>,
    options: LoadOptions,
}

fn strings(table: &toml::Table, key: &str) -> Vec<String> {
    table
        .get(key)
        .and_then(toml::Value::as_array)
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str().map(str::to_owned))
                .collect()
        })
        .unwrap_or_default()
}

fn cases(dir: &Path) -> Vec<Case> {
    let text = std::fs::read_to_string(dir.join("expected.toml")).expect("expected.toml");
    let manifest: toml::Table = text.parse().expect("expected.toml is TOML");
    let entries = manifest["case"].as_array().expect("[[case]] entries");
    entries
        .iter()
        .map(|entry| {
            let t = entry.as_table().expect("a [[case]] is a table");
            let known = [
                "file",
                "outcome",
                "contains",
                "package_paths",
                "balance_inertia",
            ];
            if let Some(k) = t.keys().find(|k| !known.contains(&k.as_str())) {
                panic!("a [[case]] has the unknown key {k}: {t:?}");
            }
            let get = |k: &str| {
                t.get(k)
                    .and_then(toml::Value::as_str)
                    .unwrap_or_else(|| panic!("a [[case]] lacks the string {k}: {t:?}"))
                    .to_owned()
            };
            let options = LoadOptions {
                package_paths: strings(t, "package_paths")
                    .iter()
                    .map(|p| dir.join(p))
                    .collect(),
                balance_inertia: t.get("balance_inertia").and_then(toml::Value::as_bool)
                    == Some(true),
            };
            Case {
                file: get("file"),
                outcome: get("outcome"),
                contains: strings(t, "contains"),
                options,
            }
        })
        .collect()
}

/// What went wrong with `case`, if anything.
fn check(dir: &Path, case: &Case) -> Option<String> {
    let lacking = |text: &str| -> Option<String> {
        let missing: Vec<&String> = case
            .contains
            .iter()
            .filter(|c| !text.contains(*c))
            .collect();
        (!missing.is_empty()).then(|| format!("lacks {missing:?} in {text:?}"))
    };
    match (
        load_urdf(&dir.join(&case.file), &case.options),
        case.outcome.as_str(),
    ) {
        (Ok(loaded), "loads") if loaded.warnings.is_empty() => None,
        (Ok(loaded), "warns") if !loaded.warnings.is_empty() => {
            lacking(&loaded.warnings.join("\n"))
        }
        (Err(e), "error") => lacking(&e.to_string()),
        (Ok(loaded), expected) => Some(format!(
            "expected {expected}, loaded with warnings {:?}",
            loaded.warnings
        )),
        (Err(e), expected) => Some(format!("expected {expected}, got the error {e}")),
    }
}

#[test]
fn every_corpus_urdf_has_its_expected_outcome() {
    let dir = corpus_dir();
    let cases = cases(&dir);
    let failures: Vec<String> = cases
        .iter()
        .filter_map(|case| check(&dir, case).map(|why| format!("{}: {why}", case.file)))
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    // Every file has an entry, every entry a file; errors and warnings name a line.
    let mut files: Vec<String> = std::fs::read_dir(&dir)
        .expect("the corpus directory")
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".urdf"))
        .collect();
    files.sort();
    let mut listed: Vec<String> = cases.iter().map(|c| c.file.clone()).collect();
    listed.sort();
    listed.dedup();
    assert_eq!(files, listed, "expected.toml and the corpus differ");
    for case in cases.iter().filter(|c| c.outcome != "loads") {
        let located = format!("{}:", case.file);
        assert!(
            case.contains.iter().any(|c| c.starts_with(&located)),
            "{}: its expected text names no line",
            case.file
        );
    }
    assert!(cases.len() >= 20, "{} cases", cases.len());
}
