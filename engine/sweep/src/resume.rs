//! What `--resume` may skip: a variant whose outputs are complete and whose resolved scene
//! has not changed.

use sha2::{Digest, Sha256};
use std::path::Path;

/// The SHA-256 of `bytes`, in lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Whether the run in `dir` is complete for the resolved scene `text`: its `scene.toml` has
/// the same SHA-256 as `text` (and so has the scene hash of `manifest.json` where there is
/// one), and `summary.json` holds a final status (anything but `interrupted`).
pub fn is_complete(dir: &Path, text: &str) -> bool {
    let hash = sha256_hex(text.as_bytes());
    let same_scene = std::fs::read(dir.join("scene.toml")).is_ok_and(|b| sha256_hex(&b) == hash);
    let manifest_agrees = match std::fs::read(dir.join("manifest.json")) {
        Err(_) => true,
        Ok(bytes) => serde_json::from_slice::<serde_json::Value>(&bytes)
            .ok()
            .and_then(|m| m.get("scene_sha256")?.as_str().map(|h| h == hash))
            .unwrap_or(false),
    };
    let finished = std::fs::read(dir.join("summary.json"))
        .ok()
        .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
        .and_then(|s| s.get("status")?.as_str().map(|s| s != "interrupted"))
        .unwrap_or(false);
    same_scene && manifest_agrees && finished
}
