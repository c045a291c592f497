//! The exit statuses of `run`, `render` and `check`, one per way a run can end (the table is
//! `jobs::EXIT_STATUS_HELP` and README.md's), and the names of signals.

use forcelab_runtime::{HostError, RunError, RunStatus};
use signal_hook::consts::signal::{SIGHUP, SIGINT, SIGTERM};
use std::process::ExitCode;

/// How a job ended, as its exit status says.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExitClass {
    /// 0.
    Ok,
    /// 1: the run stopped at an error, or something else failed (a video).
    Error,
    /// 2: the scene, its URDF or the plugin cannot be used, or bad arguments (clap's own
    /// usage errors are 2 as well).
    BadInput,
    /// 3: the simulation process died.
    Crashed,
    /// 4: a watchdog ended the run.
    Timeout,
    /// 128 + the signal's number: a signal stopped the run.
    Interrupted(i32),
}

impl ExitClass {
    /// The exit status.
    pub fn code(self) -> u8 {
        match self {
            Self::Ok => 0,
            Self::Error => 1,
            Self::BadInput => 2,
            Self::Crashed => 3,
            Self::Timeout => 4,
            Self::Interrupted(signal) => u8::try_from(128 + signal).unwrap_or(u8::MAX),
        }
    }

    /// The status `summary.json` gives such an end.
    pub fn status(self) -> RunStatus {
        match self {
            Self::Ok => RunStatus::Ok,
            Self::Error | Self::BadInput => RunStatus::Error,
            Self::Crashed => RunStatus::Crashed,
            Self::Timeout => RunStatus::Timeout,
            Self::Interrupted(_) => RunStatus::Interrupted,
        }
    }

    /// The class of a job's error: the first error in its chain that says.
    pub fn of_error(error: &anyhow::Error) -> Self {
        error
            .chain()
            .find_map(|cause| {
                if let Some(e) = cause.downcast_ref::<RunError>() {
                    Some(Self::of_run_error(e))
                } else if let Some(e) = cause.downcast_ref::<HostError>() {
                    Some(Self::of_host_error(e))
                } else if cause.downcast_ref::<forcelab_scene::SceneError>().is_some()
                    || cause.downcast_ref::<forcelab_model::ModelError>().is_some()
                {
                    Some(Self::BadInput)
                } else {
                    None
                }
            })
            .unwrap_or(Self::Error)
    }

    /// The class of a run's error.
    fn of_run_error(error: &RunError) -> Self {
        match error {
            RunError::Scene(_) | RunError::Model(_) | RunError::Plant { .. } => Self::BadInput,
            RunError::Host(e) => Self::of_host_error(e),
            RunError::Timeout { .. } => Self::Timeout,
            RunError::Interrupted { signal, .. } => {
                Self::Interrupted(signal_number(signal).unwrap_or(SIGHUP))
            }
            _ => Self::Error,
        }
    }

    /// A plugin that cannot be found, loaded or created is bad input; a failing call is an
    /// error.
    fn of_host_error(error: &HostError) -> Self {
        match error {
            HostError::CallFailed { .. } => Self::Error,
            _ => Self::BadInput,
        }
    }
}

impl From<ExitClass> for ExitCode {
    fn from(class: ExitClass) -> Self {
        ExitCode::from(class.code())
    }
}

/// The signals that stop a run at the next tick.
pub const STOP_SIGNALS: [i32; 3] = [SIGINT, SIGTERM, SIGHUP];

/// The name of a signal (`SIGSEGV`), or `signal N`.
pub fn signal_name(signal: i32) -> String {
    signal_hook::low_level::signal_name(signal)
        .map_or_else(|| format!("signal {signal}"), str::to_string)
}

/// The number of a stop signal's name.
pub fn signal_number(name: &str) -> Option<i32> {
    STOP_SIGNALS
        .into_iter()
        .find(|s| signal_hook::low_level::signal_name(*s) == Some(name))
}

/// What a signal that killed a process usually means.
pub fn signal_meaning(name: &str) -> &'static str {
    match name {
        "SIGSEGV" => "invalid memory access",
        "SIGBUS" => "bad memory access",
        "SIGABRT" => {
            "aborted: a failed assertion, an uncaught C++ exception, a stack overflow or a failed allocation"
        }
        "SIGILL" => "illegal instruction, as Rust's `intrinsics::abort` raises",
        "SIGFPE" => "arithmetic fault",
        "SIGKILL" => "killed: by the kernel's out-of-memory killer, or by another process",
        "SIGTRAP" => "trace or breakpoint trap",
        "SIGSYS" => "bad system call",
        "SIGPIPE" => "broken pipe",
        "SIGXCPU" | "SIGXFSZ" => "a resource limit",
        _ => "a signal",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_have_their_documented_statuses() {
        let codes: Vec<u8> = [
            ExitClass::Ok,
            ExitClass::Error,
            ExitClass::BadInput,
            ExitClass::Crashed,
            ExitClass::Timeout,
            ExitClass::Interrupted(SIGHUP),
            ExitClass::Interrupted(SIGINT),
            ExitClass::Interrupted(SIGTERM),
        ]
        .iter()
        .map(|c| c.code())
        .collect();
        assert_eq!(codes, [0, 1, 2, 3, 4, 129, 130, 143]);
        assert_eq!(ExitClass::Crashed.status(), "crashed");
    }

    #[test]
    fn errors_are_classed_by_what_they_are() {
        let class = |e: RunError| ExitClass::of_error(&anyhow::Error::new(e).context("run"));
        let timeout = RunError::Timeout {
            tick: 1,
            time_s: 0.0,
            what: String::new(),
        };
        assert_eq!(class(timeout), ExitClass::Timeout);
        let interrupted = RunError::Interrupted {
            signal: "SIGTERM".into(),
            ticks: 1,
            time_s: 0.0,
        };
        assert_eq!(class(interrupted), ExitClass::Interrupted(SIGTERM));
        let missing = HostError::NotFound {
            name: "x".into(),
            searched: vec![],
        };
        assert_eq!(class(RunError::Host(missing)), ExitClass::BadInput);
        let blowup = RunError::BlowUp {
            time_s: 0.0,
            what: String::new(),
        };
        assert_eq!(class(blowup), ExitClass::Error);
        assert_eq!(
            ExitClass::of_error(&anyhow::anyhow!("other")),
            ExitClass::Error
        );
    }

    #[test]
    fn signals_have_names() {
        assert_eq!(signal_name(signal_hook::consts::SIGSEGV), "SIGSEGV");
        assert_eq!(signal_number("SIGINT"), Some(SIGINT));
        assert_eq!(signal_number("SIGSEGV"), None);
    }
}
