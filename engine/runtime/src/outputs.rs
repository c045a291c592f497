//! `summary.json` and `manifest.json`: their schemas (documented in `engine/runtime/SCHEMA.md`)
//! and writing them.

use crate::error::RunError;
use forcelab_sdk::Channel;
use serde::Serialize;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// One multibody's spring treatment in `manifest.json` (`spring_treatment`).
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct SpringTreatment {
    /// `robot`, or the compliant object's name.
    pub name: String,
    /// `"explicit"` or `"implicit"`.
    pub treatment: &'static str,
    /// The substep times its highest spring mode's angular frequency (explicit up to
    /// [`forcelab_plant::EXPLICIT_SPRING_LIMIT`] under `springs = "auto"`).
    pub h_omega: f64,
}

/// `manifest.json`: what exactly was run.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct Manifest {
    /// forcelab version.
    pub forcelab_version: String,
    /// Controller ABI version of this host.
    pub controller_abi: String,
    /// The scene file.
    pub scene_path: PathBuf,
    /// SHA-256 of the scene file's bytes.
    pub scene_sha256: String,
    /// The scene's seed.
    pub seed: u64,
    /// The URDF.
    pub urdf_path: PathBuf,
    /// SHA-256 of the URDF's bytes.
    pub urdf_sha256: String,
    /// The plugin library.
    pub plugin_path: PathBuf,
    /// SHA-256 of the plugin library.
    pub plugin_sha256: String,
    /// The plugin's name and version from its descriptor.
    pub plugin_name: String,
    /// The plugin's version.
    pub plugin_version: String,
    /// Control rate, Hz.
    pub control_rate_hz: f64,
    /// Physics step, s.
    pub physics_dt_s: f64,
    /// Physics steps per control tick.
    pub steps_per_tick: u32,
    /// Rapier substeps per physics step (`timing.substeps`).
    pub substeps: usize,
    /// Substeps of the steps around an impact (`timing.impact_substeps`; null: off).
    pub impact_substeps: Option<usize>,
    /// How long the steps after a contact onset keep them, s (`timing.impact_window_s`; null:
    /// off).
    pub impact_window_s: Option<f64>,
    /// Constraint-solver iterations per substep (`timing.solver_iterations`).
    pub solver_iterations: usize,
    /// How the velocity-product forces are integrated (`timing.coriolis`).
    pub coriolis: &'static str,
    /// How the compliant joints' springs are integrated (`timing.springs`).
    pub springs: &'static str,
    /// The treatment each multibody with springs got when the plant was built.
    pub spring_treatment: Vec<SpringTreatment>,
    /// How long one controller step may take before the supervising process kills the run,
    /// s: `controller.max_step_ms`, else the default (see `step_deadline_source`).
    pub step_deadline_s: f64,
    /// Where `step_deadline_s` comes from, in words.
    pub step_deadline_source: String,
    /// The columns of `log.csv` with their units (written as `{name, unit}`: a column has no
    /// role).
    #[serde(serialize_with = "names_and_units")]
    pub channels: Vec<Channel>,
    /// What the plugin declared: ABI, parameters (and those used), channels with roles,
    /// routines.
    pub plugin: forcelab_host::PluginReport,
    /// The scene's `[output] plot_channels` (null: the default plugin panels of plot.png).
    pub plot_channels: Option<Vec<String>>,
    /// Every warning found before the run (URDF loader, scene), each once.
    pub warnings: Vec<String>,
}

/// Writes channels as `{name, unit}` objects.
fn names_and_units<S: serde::Serializer>(
    channels: &[Channel],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    /// One column as written.
    #[derive(Serialize)]
    struct Column<'a> {
        name: &'a str,
        unit: &'a str,
    }
    serializer.collect_seq(channels.iter().map(|c| Column {
        name: &c.name,
        unit: &c.unit,
    }))
}

/// Hex SHA-256 of a file.
pub fn sha256_file(path: &Path) -> Result<String, RunError> {
    let bytes = std::fs::read(path).map_err(|e| RunError::io(path, e))?;
    Ok(sha256_bytes(&bytes))
}

/// Hex SHA-256 of bytes.
pub fn sha256_bytes(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The files a run writes in its output directory (`plot.png` drawn from `log.csv` at the end).
pub const RUN_OUTPUTS: [&str; 4] = ["log.csv", "summary.json", "manifest.json", "plot.png"];

/// Removes what an earlier run left in `out_dir` of the files a run writes ([`RUN_OUTPUTS`]),
/// so that no stale file survives beside new ones; a file that is not there is fine.
pub fn remove_stale_outputs(out_dir: &Path) -> Result<(), RunError> {
    for name in RUN_OUTPUTS {
        let path = out_dir.join(name);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(RunError::io(&path, e));
            }
            _ => {}
        }
    }
    Ok(())
}

/// Writes `value` as pretty JSON to `path` atomically: to `<path>.tmp`, synced, then renamed
/// over `path`, so that `path` is never empty or half written (a full disk included).
pub fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<(), RunError> {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| RunError::io(path, std::io::Error::other(e)))?;
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = std::path::PathBuf::from(tmp);
    let written = write_synced(&tmp, (text + "\n").as_bytes());
    let renamed = written.and_then(|()| std::fs::rename(&tmp, path));
    renamed.map_err(|e| {
        // The temporary file is no output: remove what may be left of it.
        let _ = std::fs::remove_file(&tmp);
        RunError::io(path, e)
    })
}

/// Writes `bytes` to a new `path` and syncs it to the disk.
fn write_synced(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let mut file = std::fs::File::create(path)?;
    file.write_all(bytes)?;
    file.sync_all()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_is_written_whole_and_stale_outputs_go() {
        let dir = std::env::temp_dir().join(format!("forcelab-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp dir");
        for name in ["log.csv", "plot.png", "keep.txt"] {
            std::fs::write(dir.join(name), "old").expect("write");
        }
        remove_stale_outputs(&dir).expect("removed");
        assert!(!dir.join("log.csv").exists() && !dir.join("plot.png").exists());
        assert!(
            dir.join("keep.txt").exists(),
            "files a run does not own stay"
        );
        let path = dir.join("summary.json");
        write_json(&path, &serde_json::json!({"status": "ok"})).expect("written");
        let text = std::fs::read_to_string(&path).expect("read");
        assert_eq!(text, "{\n  \"status\": \"ok\"\n}\n");
        assert!(!dir.join("summary.json.tmp").exists());
        // A directory in the way: the error names the file, nothing half written is left.
        let blocked = dir.join("blocked.json");
        std::fs::create_dir_all(&blocked).expect("dir");
        let e = write_json(&blocked, &1).expect_err("a directory is in the way");
        assert!(e.to_string().contains("blocked.json"), "{e}");
        assert!(!dir.join("blocked.json.tmp").exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
