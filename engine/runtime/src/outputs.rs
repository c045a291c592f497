//! `summary.json` and `manifest.json`: their schemas (documented in `engine/runtime/SCHEMA.md`)
//! and writing them.

use crate::error::RunError;
use crate::metrics::force::ForceMetrics;
use crate::metrics::regime::RegimeFigures;
use crate::recorder::Channel;
use serde::Serialize;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// How a run ended: `"ok"`, `"error"`, `"crashed"`, `"timeout"` or `"interrupted"` in
/// `summary.json`.
#[derive(Debug, Clone, Copy, Default, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum RunStatus {
    /// The run reached its end (or its observer stopped it) without an error.
    Ok,
    /// The run could not start, or stopped at an error (`error` says which).
    #[default]
    Error,
    /// The process running the simulation died (a signal, or an exit from inside the plugin);
    /// written by the supervising `forcelab` process, `error` names what happened.
    Crashed,
    /// A watchdog ended the run: a controller step slower than `controller.max_step_ms`, or
    /// the run over its wall-clock limit (`safety.max_wall_s`, `--timeout`).
    Timeout,
    /// A signal (SIGINT, SIGTERM, SIGHUP) stopped the run.
    Interrupted,
}

impl RunStatus {
    /// The status of a run that ended with `result`.
    pub fn of<T, E>(result: &Result<T, E>) -> Self {
        if result.is_ok() {
            Self::Ok
        } else {
            Self::Error
        }
    }

    /// The name written to `summary.json`.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Error => "error",
            Self::Crashed => "crashed",
            Self::Timeout => "timeout",
            Self::Interrupted => "interrupted",
        }
    }
}

impl std::fmt::Display for RunStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl PartialEq<str> for RunStatus {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

impl PartialEq<&str> for RunStatus {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

/// `summary.json`: how the run went and what came out. A stable schema; later versions only
/// add keys.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct Summary {
    /// `"ok"`, `"error"`, `"crashed"`, `"timeout"` or `"interrupted"`.
    pub status: RunStatus,
    /// What went wrong when `status` is not `"ok"`, else null.
    pub error: Option<String>,
    /// Simulated time reached, s.
    pub sim_time_s: f64,
    /// Physics steps taken.
    pub physics_steps: u64,
    /// Control ticks run.
    pub control_ticks: u64,
    /// Wall-clock time of the run loop, s.
    pub wall_time_s: f64,
    /// Simulated time per wall-clock time.
    pub real_time_factor: f64,
    /// Wall time of the plugin's step calls: count, mean and percentiles, s (null before the
    /// first tick). Machine-dependent, like `wall_time_s`.
    pub controller_step_wall_s: Option<crate::StepTimeFigures>,
    /// Joint-ticks at which the commanded effort exceeded the URDF effort limit.
    pub torque_saturations: u64,
    /// Force readings clipped at the sensor's range: ADC conversions (one per tick) of
    /// `[sensors.strain_gauge]` that saturated, or ticks whose delivered `[sensors.force_torque]`
    /// sample was flagged saturated; null with the ideal joint wrench.
    pub force_sensor_saturations: Option<u64>,
    /// Largest true normal contact force, N.
    pub peak_contact_force_n: f64,
    /// Contact losses (bounces) after first contact, from the true contact state.
    pub contact_losses: u32,
    /// Time of the first true contact, s (null if none).
    pub first_contact_time_s: Option<f64>,
    /// Mean of (reference `force_n` − measured normal force) over the last 20 % of the run, N
    /// (null without a `force_n` reference).
    pub final_force_error_n: Option<f64>,
    /// Steps the plugin answered with Warning.
    pub controller_warnings: u64,
    /// Steps the plugin answered with Discard.
    pub controller_discards: u64,
    /// The first Warning's message, `"tick K: ..."` (null if none).
    pub controller_first_warning: Option<String>,
    /// The first Discard's message, `"tick K: ..."` (null if none).
    pub controller_first_discard: Option<String>,
    /// The first plugin messages (at most 20), with their tick, then the first non-finite value
    /// of each plugin log channel that had one.
    pub controller_messages: Vec<String>,
    /// URDF loader warnings.
    pub model_warnings: Vec<String>,
    /// Every warning found before the run, each once: the URDF loader's, then the scene's
    /// (springs too stiff for the physics step); the same list as `manifest.json`'s.
    pub warnings: Vec<String>,
    /// The run was ended by its observer before the scene's duration (e.g. `forcelab render`).
    pub stopped_early: bool,
    /// The processor budget, when the scene has a `[processor]` table (else null).
    pub processor: Option<crate::budget::ProcessorReport>,
    /// Lag of the plugin's `ctl_MezXVel_m_s` behind `true_tool_vel_m_s`, s (cross-correlation
    /// peak over 0…50 ms after first contact; null without that channel, a tool link, an
    /// environment or a contact). See `engine/runtime/SCHEMA.md`.
    pub velocity_lag_s: Option<f64>,
    /// Dominant frequency of the true contact force after first contact, Hz (null as above).
    pub oscillation_hz: Option<f64>,
    /// 360 · `velocity_lag_s` · `oscillation_hz`, degrees.
    pub velocity_phase_deg: Option<f64>,
    /// Effective n of eq. 27 behind the measured velocity (joint windows weighted by their
    /// share of the true tool velocity along the normal).
    pub velocity_window_n: Option<f64>,
    /// n·T/2: the group delay of the n-cycle difference, s (what `velocity_lag_s` estimates).
    pub velocity_lag_expected_s: Option<f64>,
    /// n·T/2 + T/2 (zero-order hold) + the scene's compute latency: true velocity to applied
    /// damping torque, s (null with a wall-time latency).
    pub velocity_loop_delay_expected_s: Option<f64>,
    /// n·T: the paper's "three to five cycles" figure, s.
    pub velocity_lag_paper_s: Option<f64>,
    /// The force-tracking keys `rise_time_s`, `overshoot_rel`, `steady_state_error_rel`,
    /// `rms_force_error_n`, `settle_time_s`, `final_force_n` (null without a `force_n`
    /// reference or a contact); see `engine/runtime/SCHEMA.md`.
    #[serde(flatten)]
    pub force: ForceMetrics,
    /// The keys `regime_switch_time_s` and `intermediate_period_s`; see
    /// `engine/runtime/SCHEMA.md`.
    #[serde(flatten)]
    pub regime: RegimeFigures,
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
    pub substeps: u32,
    /// Constraint-solver iterations per substep (`timing.solver_iterations`).
    pub solver_iterations: u32,
    /// How the velocity-product forces are integrated (`timing.coriolis`).
    pub coriolis: &'static str,
    /// The columns of `log.csv` with their units.
    pub channels: Vec<Channel>,
    /// What the plugin declared: ABI, parameters (and those used), channels with roles,
    /// routines.
    pub plugin: crate::PluginReport,
    /// The scene's `[output] plot_channels` (null: the default plugin panels of plot.png).
    pub plot_channels: Option<Vec<String>>,
    /// Every warning found before the run (URDF loader, scene), each once.
    pub warnings: Vec<String>,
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

/// The files a run writes in its output directory, with the plot the CLI draws from the log.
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

    #[test]
    fn status_is_written_as_before() {
        let json = |status| serde_json::to_string(&status).unwrap_or_default();
        assert_eq!(json(RunStatus::Ok), "\"ok\"");
        assert_eq!(json(RunStatus::Error), "\"error\"");
        for status in [
            RunStatus::Crashed,
            RunStatus::Timeout,
            RunStatus::Interrupted,
        ] {
            assert_eq!(json(status), format!("\"{status}\""));
        }
        assert_eq!(json(RunStatus::Timeout), "\"timeout\"");
        assert_eq!(RunStatus::of(&Ok::<(), ()>(())), "ok");
        assert_eq!(RunStatus::of(&Err::<(), ()>(())), RunStatus::Error);
    }

    #[test]
    fn summary_keys_keep_their_order() {
        let text = serde_json::to_string(&Summary::default()).unwrap_or_default();
        // The default summary has no nested objects: every `"key":` is a top-level key.
        let keys: Vec<&str> = text
            .split('"')
            .collect::<Vec<_>>()
            .windows(2)
            .filter(|w| w[1].starts_with(':'))
            .map(|w| w[0])
            .collect();
        let expected = "status error sim_time_s physics_steps control_ticks wall_time_s \
            real_time_factor controller_step_wall_s torque_saturations force_sensor_saturations peak_contact_force_n \
            contact_losses first_contact_time_s final_force_error_n controller_warnings \
            controller_discards controller_first_warning controller_first_discard \
            controller_messages model_warnings warnings stopped_early processor \
            velocity_lag_s oscillation_hz velocity_phase_deg velocity_window_n \
            velocity_lag_expected_s velocity_loop_delay_expected_s velocity_lag_paper_s \
            rise_time_s overshoot_rel steady_state_error_rel rms_force_error_n settle_time_s \
            final_force_n regime_switch_time_s intermediate_period_s";
        assert_eq!(keys, expected.split_whitespace().collect::<Vec<_>>());
    }
}
