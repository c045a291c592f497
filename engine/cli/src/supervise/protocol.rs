//! What the supervised child and its parent say to each other.
//!
//! Child → parent: one line per [`Report`] on the child's stdout, [`PREFIX`] then the report
//! as JSON (`{"event":"tick","ticks":120,"time_s":0.12}`); every other byte of its stdout is
//! the command's own output, which the parent passes through. Parent → child: one line per
//! order on the child's stdin, `stop SIGINT` ([`stop_order`]); the end of that stream means
//! the parent has gone.

use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The start of a report line: ASCII unit separator (never in text output), then a name.
pub const PREFIX: &[u8] = b"\x1fforcelab-child ";

/// A line the child sends.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Report {
    /// The scene is loaded; the run's setup begins (URDF, plant, plugin).
    Start(Start),
    /// The plugin's instance is created and `log.csv` has its header: the ticks begin.
    Running {
        /// The plugin's name from its descriptor.
        plugin: String,
        /// The plugin library.
        plugin_path: PathBuf,
    },
    /// Progress: at the first tick, then at the first tick [`super::watch::REPORT_INTERVAL`]
    /// or more after the last report, at the last tick, and when the run is asked to stop.
    Tick {
        /// Control ticks completed.
        ticks: u64,
        /// Simulated time reached, s.
        time_s: f64,
    },
    /// The run is over and `summary.json` written (or failed to be); plot and video follow.
    Finished {
        /// The summary's status (`ok`, `error`, `timeout`, `interrupted`).
        status: String,
    },
    /// Everything is written: the child exits with `exit_code` next.
    Done {
        /// The exit status the child is about to end with.
        exit_code: u8,
    },
}

/// What the child says before the setup: enough for the parent to supervise the run and to
/// write its outputs if the child dies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Start {
    /// The scene file.
    pub scene: PathBuf,
    /// The plugin's name from its descriptor, else the scene's `controller.plugin`.
    pub plugin: String,
    /// The library that name resolves to, when it does.
    pub plugin_path: Option<PathBuf>,
    /// The run's output directory (none for `check`).
    pub out_dir: Option<PathBuf>,
    /// Whether `out_dir` is a temporary directory (of `render`), removed after the run.
    pub scratch: bool,
    /// Control period, s.
    pub control_period_s: f64,
    /// Physics steps per control tick.
    pub steps_per_tick: u32,
    /// How long one step may take before the parent kills the child, s
    /// ([`forcelab_runtime::StepDeadline`]: `controller.max_step_ms`, else the default).
    pub step_deadline_s: f64,
    /// Where that deadline comes from, in words.
    pub step_deadline_source: String,
    /// The scene's `safety.max_wall_s`.
    pub max_wall_s: Option<f64>,
}

impl Report {
    /// The report's line: [`PREFIX`], JSON, newline.
    pub fn line(&self) -> Vec<u8> {
        let mut line = PREFIX.to_vec();
        // Serialising these plain structs cannot fail (no maps with non-string keys).
        if serde_json::to_writer(&mut line, self).is_err() {
            line.truncate(PREFIX.len());
        }
        line.push(b'\n');
        line
    }
}

/// Splits one line of the child's stdout into the output before a report and the report
/// (none: the whole line is output, including a line that only looks like a report).
pub fn split_line(line: &[u8]) -> (&[u8], Option<Report>) {
    let Some(at) = line.windows(PREFIX.len()).position(|w| w == PREFIX) else {
        return (line, None);
    };
    let json = line[at + PREFIX.len()..].trim_ascii_end();
    match serde_json::from_slice(json) {
        Ok(report) => (&line[..at], Some(report)),
        Err(_) => (line, None),
    }
}

/// The order that asks the child to stop at the next tick, as `signal` would.
pub fn stop_order(signal: &str) -> String {
    format!("stop {signal}\n")
}

/// The signal named by an order line, if it is a stop order.
pub fn parse_order(line: &str) -> Option<&str> {
    line.trim().strip_prefix("stop ").map(str::trim)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reports_survive_the_round_trip_and_output_passes_through() {
        let reports = [
            Report::Start(Start {
                scene: "a b/scene.toml".into(),
                plugin: "test_faults".into(),
                plugin_path: Some("/x/libtest_faults.so".into()),
                out_dir: None,
                scratch: false,
                control_period_s: 1e-3,
                steps_per_tick: 10,
                step_deadline_s: 0.05,
                step_deadline_source: "controller.max_step_ms = 50 ms".into(),
                max_wall_s: None,
            }),
            Report::Tick {
                ticks: 12,
                time_s: 0.012,
            },
            Report::Finished {
                status: "ok".into(),
            },
            Report::Done { exit_code: 130 },
        ];
        for report in reports {
            let line = report.line();
            assert_eq!(split_line(&line), (&b""[..], Some(report.clone())));
            // A plugin's unterminated output in front of a report stays output.
            let mut glued = b"partial".to_vec();
            glued.extend_from_slice(&line);
            assert_eq!(split_line(&glued), (&b"partial"[..], Some(report)));
        }
        let text = b"arm_press: 2.000 s simulated\n";
        assert_eq!(split_line(text), (&text[..], None));
        let fake = b"\x1fforcelab-child {not json}\n";
        assert_eq!(split_line(fake), (&fake[..], None));
    }

    #[test]
    fn orders_name_a_signal() {
        assert_eq!(parse_order(&stop_order("SIGTERM")), Some("SIGTERM"));
        assert_eq!(parse_order("hello\n"), None);
    }
}
