//! Supervised runs: `run`, `render` and `check` do their simulation in a child process (this
//! binary, `forcelab __child <the same arguments>`) and survive whatever its plugin does.
//!
//! - [`protocol`]: the child's reports on its stdout, the parent's orders on its stdin.
//! - [`watch`]: the simulating process's observer (signals, `--timeout`, reports).
//! - [`child`]: the job itself, in the child or in-process.
//! - [`parent`]: starting and watching the child (signals forwarded, watchdogs).
//! - [`report`]: an abnormal end made whole (error, `log.csv`, `summary.json`, `plot.png`).
//! - [`exit`]: the exit statuses.
//!
//! `--in-process` or `FORCELAB_IN_PROCESS=1` does the job in this process (for a debugger).

pub mod child;
pub mod exit;
pub mod parent;
pub mod protocol;
pub mod report;
pub mod watch;

use crate::jobs::Job;
use exit::ExitClass;
use protocol::Report;
use std::process::ExitCode;
use watch::{follow_parent, install_signal_handlers, Reporter, StopRequest, Watch};

/// The hidden subcommand of the child.
pub const CHILD_COMMAND: &str = "__child";

/// The environment variable that asks for `--in-process` (any value but empty or `0`).
pub const IN_PROCESS_ENV: &str = "FORCELAB_IN_PROCESS";

/// Does `job`: in a supervised child, or in this process when asked.
pub fn main(job: Job) -> ExitCode {
    let in_process_env =
        std::env::var_os(IN_PROCESS_ENV).is_some_and(|v| !v.is_empty() && v != "0");
    if job.supervision().in_process || in_process_env {
        return in_process(job);
    }
    match parent::Supervisor::spawn(job.supervision().timeout).and_then(parent::Supervisor::wait) {
        Ok(end) => report::conclude(&job, &end),
        Err(e) => {
            eprintln!("error: {} of {}: {e:#}", job.name(), job.scene().display());
            ExitClass::Error.into()
        }
    }
}

/// The child's side: does `job` under its parent's eye and announces its exit status.
pub fn child_main(job: Job) -> ExitCode {
    let stop = StopRequest::default();
    if let Err(e) = install_signal_handlers(&stop, false) {
        eprintln!("warning: signals will not stop the run: {e}");
    }
    follow_parent(stop.clone());
    let mut watch = Watch::new(stop, job.supervision().timeout, Some(Reporter));
    let class = child::execute(job, &mut watch);
    watch.send(&Report::Done {
        exit_code: class.code(),
    });
    class.into()
}

/// `--in-process`: the job in this process; a second stop signal ends it at once.
fn in_process(job: Job) -> ExitCode {
    let stop = StopRequest::default();
    if let Err(e) = install_signal_handlers(&stop, true) {
        eprintln!("warning: signals will not stop the run: {e}");
    }
    let mut watch = Watch::new(stop, job.supervision().timeout, None);
    child::execute(job, &mut watch).into()
}
