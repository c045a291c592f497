//! What the parent makes of the child's end: nothing when the child finished as it said it
//! would; otherwise the error (what happened, the plugin, the last tick reported), the run's
//! outputs made whole (`log.csv` cut to its last complete row, `summary.json` with the
//! status and the error, `plot.png` drawn from what exists) and the exit status.

use super::exit::{signal_meaning, signal_name, ExitClass};
use super::parent::{End, Kill, SIGNAL_GRACE, STEP_GRACE, WALL_GRACE};
use crate::jobs::Job;
use anyhow::{Context, Result};
use forcelab_runtime::{count_rows, plot_run, repair_log};
use forcelab_runtime::{write_json, Summary};
use std::os::unix::process::ExitStatusExt;
use std::path::Path;
use std::process::ExitCode;

/// The exit status of the job whose child ended as `end` says, after the outputs are made
/// whole and the error printed when it did not end as it said it would.
pub fn conclude(job: &Job, end: &End) -> ExitCode {
    if let Some(code) = announced_exit(end) {
        return ExitCode::from(code);
    }
    let (class, what) = what_happened(end);
    let outputs = end
        .seen
        .start
        .as_ref()
        .and_then(|s| s.out_dir.clone().map(|dir| (dir, s.scratch)));
    // The log made whole first: its rows say how far the run got (every finished tick's row
    // reached the file before the next step began).
    let log = match &outputs {
        Some((dir, false)) if dir.is_dir() => repaired_rows(dir),
        _ => None,
    };
    let mut error = format!("{what} {}", when(end, log));
    if let (Some(signal), None) = (end.forwarded, &end.killed) {
        error.push_str(&format!(
            ", after {} had asked it to stop",
            signal_name(signal)
        ));
    }
    let mut message = format!(
        "{} of {} {}: {error}",
        job.name(),
        job.scene().display(),
        class.status()
    );
    match &outputs {
        Some((dir, true)) => {
            // The temporary outputs of `render`: nothing in them is asked for.
            let _ = std::fs::remove_dir_all(dir);
        }
        Some((dir, false)) if dir.is_dir() => {
            keep_outputs(dir, end, class, &error, log);
            message.push_str(&format!("; what was written is in {}", dir.display()));
        }
        _ => {}
    }
    eprintln!("error: {message}");
    class.into()
}

/// The exit status the child announced, when it then exited with it (and was not killed).
fn announced_exit(end: &End) -> Option<u8> {
    let done = end.seen.done.filter(|_| end.killed.is_none())?;
    (end.status.code() == Some(i32::from(done))).then_some(done)
}

/// The class of an abnormal end, and what happened.
fn what_happened(end: &End) -> (ExitClass, String) {
    match &end.killed {
        Some(Kill::Step { waited_s, deadline }) => (
            ExitClass::Timeout,
            format!(
                "{} did not return from step: no tick reported for {waited_s:.2} s \
                 ({deadline} + {} s grace); killed with SIGKILL",
                plugin(end),
                STEP_GRACE.as_secs_f64()
            ),
        ),
        Some(Kill::Setup { waited_s, limit_s }) => (
            ExitClass::Timeout,
            format!(
                "{} did not finish the run's setup (its create, or the URDF and plant before \
                 it) within {limit_s} s + {} s grace: nothing reported for {waited_s:.2} s; \
                 killed with SIGKILL",
                plugin(end),
                STEP_GRACE.as_secs_f64()
            ),
        ),
        Some(Kill::SignalGrace { signal }) => (
            ExitClass::Interrupted(*signal),
            format!(
                "interrupted by {}: {} did not reach the end of its tick within {} s \
                 (a step that does not return); killed with SIGKILL",
                signal_name(*signal),
                plugin(end),
                SIGNAL_GRACE.as_secs_f64()
            ),
        ),
        Some(Kill::Wall { limit }) => (
            ExitClass::Timeout,
            format!(
                "the run did not stop within {} s of its wall-clock limit {limit}; killed with SIGKILL",
                WALL_GRACE.as_secs_f64()
            ),
        ),
        Some(Kill::SecondSignal { first, second }) => (
            ExitClass::Interrupted(*first),
            format!(
                "interrupted by {}, then killed with SIGKILL at a second signal ({})",
                signal_name(*first),
                signal_name(*second)
            ),
        ),
        None => (ExitClass::Crashed, crash(end)),
    }
}

/// What ended a child that died by itself.
fn crash(end: &End) -> String {
    let status = &end.status;
    if let Some(signal) = status.signal() {
        let name = signal_name(signal);
        let core = if status.core_dumped() {
            ", core dumped"
        } else {
            ""
        };
        let said = end
            .last_words
            .as_ref()
            .map(|w| format!(" (it said: {w})"))
            .unwrap_or_default();
        return format!(
            "the simulation process was killed by {name} ({}{core}) in {}{said}",
            signal_meaning(&name),
            plugin(end)
        );
    }
    let code = status
        .code()
        .map_or_else(|| status.to_string(), |c| format!("status {c}"));
    match end.seen.done {
        Some(announced) => format!(
            "the simulation process exited with {code} after announcing {announced} (in {})",
            plugin(end)
        ),
        None => format!(
            "the simulation process exited with {code} before the run finished: an exit() \
             from inside {}",
            plugin(end)
        ),
    }
}

/// `controller `name` (path)` as far as it is known.
fn plugin(end: &End) -> String {
    if let Some((name, path)) = &end.seen.running {
        return format!("controller `{name}` ({})", path.display());
    }
    match &end.seen.start {
        Some(start) => match &start.plugin_path {
            Some(path) => format!("controller `{}` ({})", start.plugin, path.display()),
            None => format!("controller `{}`", start.plugin),
        },
        None => "the simulation process (before it had loaded its scene)".into(),
    }
}

/// When: after the last row of `log.csv` (`rows`, when there is a log), else as far as the
/// child reported.
fn when(end: &End, rows: Option<u64>) -> String {
    let seen = &end.seen;
    if seen.finished.is_some() {
        return "after the run had ended (its summary was written)".into();
    }
    if let (Some(rows @ 1..), Some(_), Some(start)) = (rows, &seen.running, &seen.start) {
        return format!(
            "after tick {} (t = {:.6} s), the last row of log.csv",
            rows - 1,
            rows as f64 * start.control_period_s
        );
    }
    match (seen.last_tick, &seen.running, &seen.start) {
        (Some((ticks, time_s)), _, _) => format!(
            "after tick {} (t = {time_s:.6} s), the last tick it reported",
            ticks.saturating_sub(1)
        ),
        (None, Some(_), _) => "before tick 0 was over".into(),
        (None, None, Some(_)) => {
            "while setting the run up (URDF, plant, loading the plugin and creating its instance)"
                .into()
        }
        (None, None, None) => "while loading the scene".into(),
    }
}

/// Makes the outputs in `dir` whole after an abnormal end; what cannot be done is warned
/// about (the error of the run is what the command reports).
fn keep_outputs(dir: &Path, end: &End, class: ExitClass, error: &str, rows: Option<u64>) {
    if let Err(e) = write_summary(dir, end, class, error, rows) {
        eprintln!("warning: {e:#}");
    }
    if rows.is_some() {
        if let Err(e) = plot_run(dir) {
            eprintln!("warning: no plot.png: {e:#}");
        }
    }
}

/// `log.csv` in `dir` made whole ([`repair_log`]) and its rows counted; `None` without a log
/// (or when it cannot be repaired, which is warned about).
fn repaired_rows(dir: &Path) -> Option<u64> {
    let path = dir.join("log.csv");
    match repair_log(dir).and_then(|exists| exists.then(|| count_rows(&path)).transpose()) {
        Ok(rows) => rows,
        Err(e) => {
            eprintln!("warning: cannot repair {}: {e:#}", path.display());
            None
        }
    }
}

/// `summary.json`: the child's, when it had written it, with the status and error of this
/// end; otherwise what the parent knows: status, error, the ticks the log's `rows` hold
/// (else the last reported) and their simulated time, wall time; every other key empty.
fn write_summary(
    dir: &Path,
    end: &End,
    class: ExitClass,
    error: &str,
    rows: Option<u64>,
) -> Result<()> {
    let path = dir.join("summary.json");
    if end.seen.finished.is_some() {
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let mut summary: serde_json::Value = serde_json::from_str(&text)
            .with_context(|| format!("{} is not JSON", path.display()))?;
        summary["status"] = class.status().as_str().into();
        summary["error"] = error.into();
        return Ok(write_json(&path, &summary)?);
    }
    let reported = end.seen.last_tick.unwrap_or((0, 0.0));
    let (ticks, sim_time_s) = match (rows, &end.seen.start) {
        (Some(rows), Some(start)) => (rows, rows as f64 * start.control_period_s),
        _ => reported,
    };
    let steps_per_tick = end.seen.start.as_ref().map_or(0, |s| s.steps_per_tick);
    let wall_time_s = end.ticks_wall_s.unwrap_or(0.0);
    let summary = Summary {
        status: class.status(),
        error: Some(error.to_string()),
        sim_time_s,
        physics_steps: ticks * u64::from(steps_per_tick),
        control_ticks: ticks,
        wall_time_s,
        real_time_factor: if wall_time_s > 0.0 {
            sim_time_s / wall_time_s
        } else {
            0.0
        },
        stopped_early: matches!(class, ExitClass::Interrupted(_)),
        ..Summary::default()
    };
    Ok(write_json(&path, &summary)?)
}
