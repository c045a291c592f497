//! [`Watch`]: the observer of the process that runs the simulation (the supervised child, or
//! forcelab itself with `--in-process`). It stops the run at the end of a tick when a signal
//! (or the parent) asks or `--timeout` has passed, and reports progress to the parent.

use super::exit::{signal_name, STOP_SIGNALS};
use super::protocol::{parse_order, Report, Start};
use forcelab_runtime::{Interruption, Manifest, RunObserver, Summary};
use signal_hook::consts::signal::SIGHUP;
use std::io::{BufRead, Write};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Longest wall time between two tick reports while ticks go.
pub const REPORT_INTERVAL: Duration = Duration::from_millis(20);

/// The stop request's value when the parent has gone (its pipe closed): not a signal number.
const PARENT_GONE: usize = usize::MAX;

/// Why the run is to stop: 0 none, a signal's number, or [`PARENT_GONE`]. Set by signal
/// handlers ([`signal_hook::flag`]) and by the thread that reads the parent's orders.
pub type StopRequest = Arc<AtomicUsize>;

/// Installs the handlers of SIGINT, SIGTERM and SIGHUP: each records itself in `stop`. With
/// `exit_on_second`, a second one of them ends the process at once with 128 + its number
/// (the in-process mode's second Ctrl-C; a supervised child leaves that to its parent).
pub fn install_signal_handlers(stop: &StopRequest, exit_on_second: bool) -> std::io::Result<()> {
    let armed = Arc::new(AtomicBool::new(false));
    for signal in STOP_SIGNALS {
        if exit_on_second {
            // Registered first, so it runs before the handler below arms it.
            signal_hook::flag::register_conditional_shutdown(signal, 128 + signal, armed.clone())?;
            signal_hook::flag::register(signal, armed.clone())?;
        }
        let value = usize::try_from(signal).unwrap_or(PARENT_GONE);
        signal_hook::flag::register_usize(signal, stop.clone(), value)?;
    }
    Ok(())
}

/// Reads the parent's orders from stdin on a thread of its own: a stop order records its
/// signal in `stop`; the end of stdin (the parent has gone) asks the run to stop too.
pub fn follow_parent(stop: StopRequest) {
    std::thread::spawn(move || {
        for line in std::io::stdin().lock().lines() {
            let Ok(line) = line else { break };
            if let Some(signal) = parse_order(&line).and_then(super::exit::signal_number) {
                let value = usize::try_from(signal).unwrap_or(PARENT_GONE);
                // Only the first reason counts: a later one does not overwrite it.
                let _ = stop.compare_exchange(0, value, Ordering::Relaxed, Ordering::Relaxed);
            }
        }
        let _ = stop.compare_exchange(0, PARENT_GONE, Ordering::Relaxed, Ordering::Relaxed);
    });
}

/// Writes reports to the parent on stdout.
#[derive(Debug, Clone, Copy, Default)]
pub struct Reporter;

impl Reporter {
    /// Sends `report` as one line (one write of stdout's line buffer).
    pub fn send(self, report: &Report) {
        let mut out = std::io::stdout().lock();
        // A parent that cannot read any more has gone: the stdin thread stops the run then,
        // so a failed report loses nothing.
        let _ = out.write_all(&report.line()).and_then(|()| out.flush());
    }
}

/// The observer of the simulating process (see the module doc).
pub struct Watch {
    /// Why to stop, if at all.
    stop: StopRequest,
    /// `--timeout`: when, and the limit as given, s.
    timeout: Option<(Instant, f64)>,
    /// The parent's reports (none in-process).
    reporter: Option<Reporter>,
    /// Control period, s (for the last tick's report).
    control_period_s: f64,
    /// Control ticks completed.
    ticks: u64,
    /// When the last tick report went.
    last_report: Option<Instant>,
}

impl Watch {
    /// A watch over `stop` and `--timeout timeout_s` (from now), reporting to the parent with
    /// `reporter`.
    pub fn new(stop: StopRequest, timeout_s: Option<f64>, reporter: Option<Reporter>) -> Self {
        let now = Instant::now();
        Self {
            stop,
            timeout: timeout_s.map(|s| (now + Duration::from_secs_f64(s), s)),
            reporter,
            control_period_s: 0.0,
            ticks: 0,
            last_report: None,
        }
    }

    /// Reports the run's start (the scene is loaded).
    pub fn start(&mut self, start: Start) {
        self.control_period_s = start.control_period_s;
        self.send(&Report::Start(start));
    }

    /// Sends a report, when there is a parent.
    pub fn send(&self, report: &Report) {
        if let Some(reporter) = self.reporter {
            reporter.send(report);
        }
    }

    /// Whether `--timeout` has passed.
    fn timed_out(&self) -> bool {
        self.timeout
            .is_some_and(|(deadline, _)| Instant::now() >= deadline)
    }
}

impl RunObserver for Watch {
    fn started(&mut self, manifest: &Manifest) {
        self.send(&Report::Running {
            plugin: manifest.plugin_name.clone(),
            plugin_path: manifest.plugin_path.clone(),
        });
    }

    fn progress(&mut self, sim_time_s: f64, duration_s: f64) {
        self.ticks += 1;
        let Some(reporter) = self.reporter else {
            return;
        };
        let now = Instant::now();
        let due = self
            .last_report
            .is_none_or(|at| now.duration_since(at) >= REPORT_INTERVAL);
        let last = sim_time_s + 0.5 * self.control_period_s >= duration_s;
        if due || last || self.should_stop() {
            self.last_report = Some(now);
            reporter.send(&Report::Tick {
                ticks: self.ticks,
                time_s: sim_time_s,
            });
        }
    }

    fn should_stop(&self) -> bool {
        self.stop.load(Ordering::Relaxed) != 0 || self.timed_out()
    }

    fn finished(&mut self, summary: &Summary) {
        self.send(&Report::Finished {
            status: summary.status.to_string(),
        });
    }

    fn interruption(&self) -> Option<Interruption> {
        match self.stop.load(Ordering::Relaxed) {
            0 => {}
            PARENT_GONE => {
                return Some(Interruption::Signal(
                    "the end of the supervising forcelab process (its pipe closed)".into(),
                ))
            }
            signal => {
                return Some(Interruption::Signal(signal_name(
                    i32::try_from(signal).unwrap_or(SIGHUP),
                )))
            }
        }
        let (_, limit_s) = self.timeout.filter(|_| self.timed_out())?;
        Some(Interruption::Timeout(format!(
            "the run reached its wall-clock limit --timeout {limit_s} s"
        )))
    }
}
