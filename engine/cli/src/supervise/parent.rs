//! The supervising process: starts the child (`forcelab __child <the same arguments>`), reads
//! its reports, passes its other output through, forwards SIGINT/SIGTERM/SIGHUP to it, and
//! kills it when a watchdog fires or a second signal comes. It returns an [`End`]; what is
//! made of it is [`super::report`]'s.
//!
//! The child's stderr is forcelab's own when that is a terminal (its progress bar draws
//! there). Otherwise (a log, CI, a script) it passes through the parent, which keeps its last
//! [`TAIL_BYTES`] to quote the runtime's last words after a crash ([`last_words`]).

use super::exit::{signal_name, STOP_SIGNALS};
use super::protocol::{split_line, stop_order, Report, Start};
use super::watch::REPORT_INTERVAL;
use super::CHILD_COMMAND;
use anyhow::{Context, Result};
use std::io::{BufRead, BufReader, IsTerminal, Read, Write};
use std::path::PathBuf;
use std::process::{Child, ChildStderr, ChildStdin, ChildStdout, Command, ExitStatus, Stdio};
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How long past the step deadline (`controller.max_step_ms` or the default, and the report
/// interval) a step may go without a tick report before the parent kills the child.
pub const STEP_GRACE: Duration = Duration::from_secs(1);

/// How long after a stop signal (forwarded to the child) the child is given to reach the end
/// of its tick and write its outputs before the parent kills it: a step that does not return
/// cannot obey. Two seconds is a thousand times a 1 kHz tick and short enough for a person at
/// Ctrl-C (a second Ctrl-C ends it at once).
pub const SIGNAL_GRACE: Duration = Duration::from_secs(2);

/// How long past a wall-clock limit (`--timeout`, `safety.max_wall_s`) a child that has not
/// stopped by itself is given before it is killed.
pub const WALL_GRACE: Duration = Duration::from_secs(2);

/// How often the parent looks at the child and its watchdogs while nothing is reported.
const POLL: Duration = Duration::from_millis(10);

/// How long the parent waits, once the child has exited, for the rest of its output.
const DRAIN: Duration = Duration::from_millis(500);

/// How much of the child's stderr the parent keeps.
const TAIL_BYTES: usize = 8192;

/// The starts of the lines in which a dying process says why: Rust's runtime (a foreign
/// exception, a stack overflow, a failed allocation, a panic), the C++ runtime (an uncaught
/// exception).
const LAST_WORDS: [&str; 6] = [
    "fatal runtime error:",
    "memory allocation of ",
    "has overflowed its stack",
    "terminate called",
    "what():",
    "panicked at",
];

/// What the parent hears.
enum Event {
    /// A report of the child's.
    Report(Report),
    /// The child's stdout ended.
    Closed,
    /// The child's stderr (when it passes through the parent) ended.
    StderrClosed,
    /// The parent received a stop signal.
    Signal(i32),
}

/// What the child reported.
#[derive(Debug, Default)]
pub struct Seen {
    /// Its start report.
    pub start: Option<Start>,
    /// The plugin's name and library, once its instance was created.
    pub running: Option<(String, PathBuf)>,
    /// When the ticks began.
    pub running_at: Option<Instant>,
    /// The last tick report: ticks completed and simulated time reached, s.
    pub last_tick: Option<(u64, f64)>,
    /// When the last report came.
    pub last_report_at: Option<Instant>,
    /// The summary's status, once the run was over.
    pub finished: Option<String>,
    /// The exit status it announced, once everything was written.
    pub done: Option<u8>,
}

impl Seen {
    /// Takes in `report`, heard at `now`.
    fn note(&mut self, report: Report, now: Instant) {
        self.last_report_at = Some(now);
        match report {
            Report::Start(start) => self.start = Some(start),
            Report::Running {
                plugin,
                plugin_path,
            } => {
                self.running = Some((plugin, plugin_path));
                self.running_at = Some(now);
            }
            Report::Tick { ticks, time_s } => self.last_tick = Some((ticks, time_s)),
            Report::Finished { status } => self.finished = Some(status),
            Report::Done { exit_code } => self.done = Some(exit_code),
        }
    }
}

/// The shortest time the run's setup (URDF, plant, the plugin's `create`) may take before the
/// parent kills a child that has not started its ticks: the larger of this and the step
/// deadline, + [`STEP_GRACE`].
pub const SETUP_DEADLINE_MIN: Duration = Duration::from_secs(30);

/// Why the parent killed the child.
#[derive(Debug, Clone, PartialEq)]
pub enum Kill {
    /// The run's setup (the plugin's `create` among it) did not end within its deadline.
    Setup {
        /// Time since the start report, s.
        waited_s: f64,
        /// The deadline, s (without the grace).
        limit_s: f64,
    },
    /// No tick was reported for longer than the step deadline allows.
    Step {
        /// Time since the last report, s.
        waited_s: f64,
        /// The deadline, in words (`controller.max_step_ms = 50 ms`, or the default's).
        deadline: String,
    },
    /// A stop signal was forwarded and the child had not ended [`SIGNAL_GRACE`] later.
    SignalGrace {
        /// The signal.
        signal: i32,
    },
    /// The run went past its wall-clock limit and [`WALL_GRACE`].
    Wall {
        /// Which limit (`--timeout 5 s`).
        limit: String,
    },
    /// A second stop signal came.
    SecondSignal {
        /// The first one, forwarded to the child.
        first: i32,
        /// The second.
        second: i32,
    },
}

/// How the child ended.
#[derive(Debug)]
pub struct End {
    /// Its exit status.
    pub status: ExitStatus,
    /// What it reported.
    pub seen: Seen,
    /// Why the parent killed it, if it did.
    pub killed: Option<Kill>,
    /// The first stop signal the parent received (and forwarded).
    pub forwarded: Option<i32>,
    /// Wall-clock time of its ticks, s (from the start of the ticks to its end).
    pub ticks_wall_s: Option<f64>,
    /// What the runtime said as it died, from the kept stderr ([`last_words`]).
    pub last_words: Option<String>,
}

/// A running child and what the parent knows of it.
pub struct Supervisor {
    child: Child,
    stdin: Option<ChildStdin>,
    events: Receiver<Event>,
    spawned: Instant,
    timeout_s: Option<f64>,
    seen: Seen,
    forwarded: Option<i32>,
    /// When the first stop signal was forwarded.
    forwarded_at: Option<Instant>,
    /// Whether the child's stdout has ended.
    closed: bool,
    /// Whether the child's stderr has ended (or does not pass through).
    stderr_closed: bool,
    /// The end of the child's stderr, when it passes through.
    tail: Option<Arc<Mutex<Vec<u8>>>>,
}

impl Supervisor {
    /// Takes over SIGINT, SIGTERM and SIGHUP, then starts the child with this process's
    /// arguments after [`CHILD_COMMAND`]; `timeout_s` is the job's `--timeout`.
    pub fn spawn(timeout_s: Option<f64>) -> Result<Self> {
        let (sender, events) = channel();
        listen_for_signals(sender.clone())?;
        let exe = std::env::current_exe().context("cannot find the forcelab binary")?;
        let terminal = std::io::stderr().is_terminal();
        let mut child = Command::new(&exe)
            .arg(CHILD_COMMAND)
            .args(std::env::args_os().skip(1))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(if terminal {
                Stdio::inherit()
            } else {
                Stdio::piped()
            })
            .spawn()
            .with_context(|| format!("cannot start {}", exe.display()))?;
        let stdout = child
            .stdout
            .take()
            .context("the child's stdout is not a pipe")?;
        let tail = child.stderr.take().map(|stderr| {
            let tail = Arc::new(Mutex::new(Vec::with_capacity(2 * TAIL_BYTES)));
            let kept = tail.clone();
            let sender = sender.clone();
            std::thread::spawn(move || keep_tail(stderr, &kept, &sender));
            tail
        });
        std::thread::spawn(move || pass_through(stdout, sender));
        Ok(Self {
            stdin: child.stdin.take(),
            child,
            events,
            spawned: Instant::now(),
            timeout_s,
            seen: Seen::default(),
            forwarded: None,
            forwarded_at: None,
            closed: false,
            stderr_closed: tail.is_none(),
            tail,
        })
    }

    /// Supervises the child to its end.
    pub fn wait(mut self) -> Result<End> {
        loop {
            if let Some(kill) = self.overdue(Instant::now()) {
                return self.kill(kill);
            }
            let poll = if self.closed && self.stderr_closed {
                Duration::from_millis(1)
            } else {
                POLL
            };
            match self.events.recv_timeout(poll) {
                Ok(Event::Report(report)) => self.seen.note(report, Instant::now()),
                Ok(Event::Signal(signal)) => {
                    if let Some(kill) = self.on_signal(signal) {
                        return self.kill(kill);
                    }
                }
                Ok(Event::Closed) | Err(RecvTimeoutError::Disconnected) => self.closed = true,
                Ok(Event::StderrClosed) => self.stderr_closed = true,
                Err(RecvTimeoutError::Timeout) => {}
            }
            let exited = self.child.try_wait();
            match exited {
                Ok(Some(status)) => return Ok(self.ended(status, None)),
                Ok(None) => {}
                Err(e) => {
                    let killed = self.child.kill();
                    return Err(e).context(format!(
                        "cannot watch the simulation process (killed: {killed:?})"
                    ));
                }
            }
        }
    }

    /// The first stop signal is forwarded; a second one kills.
    fn on_signal(&mut self, signal: i32) -> Option<Kill> {
        if let Some(first) = self.forwarded {
            return Some(Kill::SecondSignal {
                first,
                second: signal,
            });
        }
        self.forwarded = Some(signal);
        self.forwarded_at = Some(Instant::now());
        if let Some(stdin) = self.stdin.as_mut() {
            // A child that cannot take the order any more is ending anyway.
            let _ = stdin
                .write_all(stop_order(&signal_name(signal)).as_bytes())
                .and_then(|()| stdin.flush());
        }
        None
    }

    /// The watchdog that has fired at `now`, if one has: none once the run is over.
    fn overdue(&self, now: Instant) -> Option<Kill> {
        let seen = &self.seen;
        if seen.finished.is_some() {
            return None;
        }
        if let (Some(signal), Some(at)) = (self.forwarded, self.forwarded_at) {
            if now.saturating_duration_since(at) > SIGNAL_GRACE {
                return Some(Kill::SignalGrace { signal });
            }
        }
        if let (Some(start), Some(_), Some(last)) =
            (&seen.start, seen.running_at, seen.last_report_at)
        {
            let deadline =
                Duration::try_from_secs_f64(start.step_deadline_s).unwrap_or(Duration::MAX);
            let allowed = REPORT_INTERVAL
                .saturating_add(deadline)
                .saturating_add(STEP_GRACE);
            let waited = now.saturating_duration_since(last);
            if waited > allowed {
                return Some(Kill::Step {
                    waited_s: waited.as_secs_f64(),
                    deadline: start.step_deadline_source.clone(),
                });
            }
        }
        if let (Some(start), None, Some(last)) = (&seen.start, seen.running_at, seen.last_report_at)
        {
            let limit = Duration::try_from_secs_f64(start.step_deadline_s)
                .unwrap_or(Duration::MAX)
                .max(SETUP_DEADLINE_MIN);
            let waited = now.saturating_duration_since(last);
            if waited > limit.saturating_add(STEP_GRACE) {
                return Some(Kill::Setup {
                    waited_s: waited.as_secs_f64(),
                    limit_s: limit.as_secs_f64(),
                });
            }
        }
        if let Some(limit_s) = self.timeout_s {
            if now.saturating_duration_since(self.spawned)
                > Duration::from_secs_f64(limit_s) + WALL_GRACE
            {
                return Some(Kill::Wall {
                    limit: format!("--timeout {limit_s} s"),
                });
            }
        }
        let max_wall_s = seen.start.as_ref().and_then(|s| s.max_wall_s);
        if let (Some(max_wall_s), Some(running_at)) = (max_wall_s, seen.running_at) {
            if now.saturating_duration_since(running_at)
                > Duration::from_secs_f64(max_wall_s) + WALL_GRACE
            {
                return Some(Kill::Wall {
                    limit: format!("safety.max_wall_s = {max_wall_s} s"),
                });
            }
        }
        None
    }

    /// Kills the child (SIGKILL) and waits for it; a child that has already exited by itself
    /// ends as it did.
    fn kill(mut self, kill: Kill) -> Result<End> {
        if let Ok(Some(status)) = self.child.try_wait() {
            return Ok(self.ended(status, None));
        }
        // It may exit by itself in between: the wait below tells how it ended all the same.
        let _ = self.child.kill();
        let status = self
            .child
            .wait()
            .context("cannot wait for the killed simulation process")?;
        Ok(self.ended(status, Some(kill)))
    }

    /// Takes in what the child still had to say, and ends.
    fn ended(mut self, status: ExitStatus, killed: Option<Kill>) -> End {
        let deadline = Instant::now() + DRAIN;
        while !(self.closed && self.stderr_closed) {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.events.recv_timeout(left) {
                Ok(Event::Report(report)) => self.seen.note(report, Instant::now()),
                Ok(Event::Signal(_)) => {}
                Ok(Event::StderrClosed) => self.stderr_closed = true,
                Ok(Event::Closed) => self.closed = true,
                Err(_) => break,
            }
        }
        let last_words = self.tail.as_ref().and_then(|tail| match tail.lock() {
            Ok(bytes) => last_words(&bytes),
            Err(poisoned) => last_words(&poisoned.into_inner()),
        });
        End {
            status,
            ticks_wall_s: self.seen.running_at.map(|t| t.elapsed().as_secs_f64()),
            seen: self.seen,
            killed,
            forwarded: self.forwarded,
            last_words,
        }
    }
}

/// Receives SIGINT, SIGTERM and SIGHUP on a thread of its own, as events.
fn listen_for_signals(sender: Sender<Event>) -> Result<()> {
    let mut signals = signal_hook::iterator::Signals::new(STOP_SIGNALS)
        .context("cannot install the signal handlers")?;
    std::thread::spawn(move || {
        for signal in signals.forever() {
            if sender.send(Event::Signal(signal)).is_err() {
                break;
            }
        }
    });
    Ok(())
}

/// Passes the child's stderr through to this process's, keeping its last [`TAIL_BYTES`].
fn keep_tail(mut stderr: ChildStderr, tail: &Mutex<Vec<u8>>, sender: &Sender<Event>) {
    let mut buf = [0u8; 4096];
    loop {
        let n = match stderr.read(&mut buf) {
            Ok(0) | Err(_) => break,
            Ok(n) => n,
        };
        let mut err = std::io::stderr().lock();
        // forcelab's stderr gone loses only text; the tail below still keeps it.
        let _ = err.write_all(&buf[..n]).and_then(|()| err.flush());
        if let Ok(mut kept) = tail.lock() {
            kept.extend_from_slice(&buf[..n]);
            let excess = kept.len().saturating_sub(TAIL_BYTES);
            kept.drain(..excess);
        }
    }
    // The receiver has gone only when the parent has stopped listening: nothing to tell.
    let _ = sender.send(Event::StderrClosed);
}

/// The lines of a dying process's stderr `tail` that say why ([`LAST_WORDS`]), the last two
/// of them, joined.
pub fn last_words(tail: &[u8]) -> Option<String> {
    let text = String::from_utf8_lossy(tail);
    let lines: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|line| LAST_WORDS.iter().any(|w| line.contains(w)))
        .collect();
    let start = lines.len().saturating_sub(2);
    (!lines.is_empty()).then(|| lines[start..].join(" / "))
}

/// Reads the child's stdout: reports become events, everything else goes to this process's
/// stdout as it comes.
fn pass_through(stdout: ChildStdout, sender: Sender<Event>) {
    let mut reader = BufReader::new(stdout);
    let mut line = Vec::new();
    loop {
        line.clear();
        match reader.read_until(b'\n', &mut line) {
            Ok(0) | Err(_) => break,
            Ok(_) => {}
        }
        let (text, report) = split_line(&line);
        if !text.is_empty() {
            let mut out = std::io::stdout().lock();
            // A reader of forcelab's stdout that has gone (`| head -1`) loses only text; any
            // other failure makes the command's exit status non-zero.
            crate::output::note(out.write_all(text).and_then(|()| out.flush()));
        }
        if let Some(report) = report {
            if sender.send(Event::Report(report)).is_err() {
                return;
            }
        }
    }
    // The receiver has gone only when the parent has stopped listening: nothing to tell.
    let _ = sender.send(Event::Closed);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn last_words_are_the_runtimes_not_a_backtrace() {
        let tail = b"step 3\nfatal runtime error: Rust cannot catch foreign exceptions, aborting\n   0: std::rt\n             at x.rs:1\n";
        assert_eq!(
            last_words(tail).as_deref(),
            Some("fatal runtime error: Rust cannot catch foreign exceptions, aborting")
        );
        let cpp = b"terminate called after throwing an instance of 'std::runtime_error'\n  what():  boom\n";
        assert_eq!(
            last_words(cpp).as_deref(),
            Some("terminate called after throwing an instance of 'std::runtime_error' / what():  boom")
        );
        assert_eq!(last_words(b"all is well\n"), None);
    }
}
