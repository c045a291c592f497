//! `summary.json`: how a run ended ([`RunStatus`]) and what came out ([`Summary`]), with the
//! figure groups the metrics fill; documented key by key in `engine/runtime/SCHEMA.md`.

use std::collections::BTreeMap;

use serde::Serialize;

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
    pub controller_step_wall_s: Option<forcelab_host::StepTimeFigures>,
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
    pub processor: Option<ProcessorReport>,
    /// Lag of the plugin's channel of role `axis_velocity` (`explicit_force`'s
    /// `ctl_MezXVel_m_s`) behind `true_tool_vel_m_s`, s (cross-correlation peak over 0…50 ms
    /// after first contact; null without that channel, a tool link, an environment or a
    /// contact). See `engine/runtime/SCHEMA.md`.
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
    /// Physics steps run with `timing.impact_substeps` (around impacts), null when that is off.
    pub impact_refined_steps: Option<u64>,
    /// The declared parameters a program changed between ticks
    /// (`Simulation::set_param`), in order; absent when none was.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub param_changes: Vec<ParamChange>,
    /// Per object of the world (`environment` for `[environment]`'s), its contact with the
    /// robot's contact links; absent without objects.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub contacts: BTreeMap<String, ObjectContactFigures>,
    /// The scene's task metrics (`[task]`), as top-level keys; absent without a task.
    #[serde(flatten)]
    pub task: BTreeMap<String, Option<f64>>,
}

/// One object's contact with the robot over a run (`summary.json` `contacts.<object>`).
#[derive(Debug, Clone, Copy, Serialize, PartialEq, Default)]
pub struct ObjectContactFigures {
    /// Largest normal force between the robot's contact links and the object, N.
    pub peak_force_n: f64,
    /// Time of the first contact, s (null: never touched).
    pub first_contact_time_s: Option<f64>,
    /// Separations after the first contact lasting at least 0.5 ms (as `contact_losses`).
    pub contact_losses: u32,
}

/// One parameter change between ticks, as `summary.json` lists it.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ParamChange {
    /// The first tick that ran with the new value.
    pub tick: u64,
    /// That tick's time, s.
    pub time_s: f64,
    /// The declared parameter.
    pub name: String,
    /// Its new value (a number, boolean, string or array of numbers).
    pub value: serde_json::Value,
}

/// The force-tracking figures (computed by [`crate::force`], whose docs define each).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct ForceMetrics {
    /// 10 → 90 % rise time of the last reference step, s.
    pub rise_time_s: Option<f64>,
    /// Overshoot beyond the last step's target, relative to the step size.
    pub overshoot_rel: Option<f64>,
    /// Mean (r − f)/r over the last 20 % of the run.
    pub steady_state_error_rel: Option<f64>,
    /// RMS of r − f from first contact on, N.
    pub rms_force_error_n: Option<f64>,
    /// Time from the last step until the force stays within ±5 % of the step, s.
    pub settle_time_s: Option<f64>,
    /// Mean measured force over the last 20 % of the run, N.
    pub final_force_n: Option<f64>,
}

/// The regime-switch figures (computed by [`crate::regime`], whose docs define them).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct RegimeFigures {
    /// Time of the first tick at or after first contact in the contact regime, s.
    pub regime_switch_time_s: Option<f64>,
    /// `regime_switch_time_s − first_contact_time_s`, s.
    pub intermediate_period_s: Option<f64>,
}

/// One processor in the summary.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ProcessorUse {
    /// Processor name.
    pub name: String,
    /// Mean busy fraction of the control period.
    pub mean_utilisation: f64,
    /// Largest busy fraction over the ticks.
    pub max_utilisation: f64,
}

/// `summary.json` → `processor`.
#[derive(Debug, Clone, Serialize, PartialEq)]
pub struct ProcessorReport {
    /// The processor set.
    pub model: String,
    /// Whether the F/T interrupt load was counted.
    pub force_sensing: bool,
    /// The routines charged at the last tick.
    pub routines: Vec<String>,
    /// The calibrated per-tick work of the 68020 main loop (not given by the paper), µs.
    pub main_loop_overhead_us_calibrated: f64,
    /// Per processor.
    pub processors: Vec<ProcessorUse>,
    /// Ticks at which a processor was saturated.
    pub saturated_ticks: u64,
    /// No tick saturated a processor.
    pub feasible: bool,
    /// Highest control rate at which the heaviest tick still fits, Hz.
    pub max_feasible_rate_hz: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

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
            final_force_n regime_switch_time_s intermediate_period_s impact_refined_steps";
        assert_eq!(keys, expected.split_whitespace().collect::<Vec<_>>());
    }
}
