//! The examples in the docs are checked, not trusted: every TOML block of `README.md`,
//! `scenes/README.md` and `controllers/README.md` that is a whole scene (it has `name` and a
//! `[controller]`) passes `forcelab check`, placed where its relative paths expect it (two
//! folders below the repository root, as the bundled scenes are), and every sweep block of
//! `scenes/SWEEPS.md` runs its first shard with `forcelab sweep`.

use forcelab_tests::{forcelab, forcelab_check, repo_path, TempDir};
use std::ffi::OsStr;
use std::path::Path;

/// The TOML code blocks of the Markdown file at `relative` (from the repository root).
fn toml_blocks(relative: &str) -> Vec<String> {
    let text = std::fs::read_to_string(repo_path(relative)).expect("the Markdown file");
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        match (&mut current, line.trim_start()) {
            (None, "```toml") => current = Some(String::new()),
            (Some(block), l) if l.starts_with("```") => {
                blocks.push(std::mem::take(block));
                current = None;
            }
            (Some(block), _) => {
                block.push_str(line);
                block.push('\n');
            }
            (None, _) => {}
        }
    }
    blocks
}

/// Whether a block is a whole scene rather than a fragment of one.
fn is_scene(block: &str) -> bool {
    block.lines().any(|l| l.starts_with("name ="))
        && block.lines().any(|l| l.trim() == "[controller]")
}

/// A directory laid out like the repository: `robots/` and `scenes/demo/` linked to the
/// real ones, `scenes/readme/` for the blocks.
fn repository_like(label: &str) -> TempDir {
    let dir = TempDir::new(label);
    std::fs::create_dir_all(dir.join("scenes/readme")).expect("scenes/readme");
    std::fs::create_dir_all(dir.join("sweeps")).expect("sweeps");
    std::os::unix::fs::symlink(repo_path("robots"), dir.join("robots")).expect("robots link");
    std::os::unix::fs::symlink(repo_path("scenes/demo"), dir.join("scenes/demo"))
        .expect("scenes/demo link");
    dir
}

#[test]
fn every_scene_in_the_readmes_passes_check() {
    let dir = repository_like("readme-scenes");
    let mut checked = 0;
    for file in ["README.md", "scenes/README.md", "controllers/README.md"] {
        for (i, block) in toml_blocks(file).iter().enumerate() {
            if !is_scene(block) {
                continue;
            }
            let name = format!("scenes/readme/{}-{i}.toml", file.replace('/', "_"));
            let path = dir.write(&name, block);
            let (code, stdout, stderr) = forcelab_check(&path);
            assert_eq!(
                code,
                Some(0),
                "{file}, TOML block {i}:\n{block}\n{stdout}\n{stderr}"
            );
            checked += 1;
        }
    }
    assert!(checked >= 2, "{checked} scene blocks found");
}

#[test]
fn every_sweep_in_sweeps_md_runs() {
    let dir = repository_like("readme-sweeps");
    let mut ran = 0;
    for (i, block) in toml_blocks("scenes/SWEEPS.md").iter().enumerate() {
        if !block.contains("[[axis]]") || !block.lines().any(|l| l.starts_with("base =")) {
            continue;
        }
        let path = dir.write(&format!("sweeps/block-{i}.toml"), block);
        let out = dir.join(&format!("out-{i}"));
        let o = forcelab(&[
            OsStr::new("sweep"),
            path.as_os_str(),
            OsStr::new("--shard"),
            OsStr::new("1/1000"),
            OsStr::new("--out"),
            out.as_os_str(),
            OsStr::new("--quiet"),
        ]);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(0),
            "SWEEPS.md block {i}:\n{block}\n{stderr}"
        );
        assert!(Path::new(&out.join("sweep.shard-1-of-1000.csv")).is_file());
        ran += 1;
    }
    assert!(ran >= 1, "{ran} sweep blocks found");
}
