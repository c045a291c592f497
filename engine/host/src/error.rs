//! What can go wrong at the plugin boundary ([`HostError`]), and the names of the ABI's status
//! codes.

use crate::fmu::FmuError;
use std::path::PathBuf;
use thiserror::Error;

/// What can go wrong at the plugin boundary.
#[derive(Debug, Error)]
pub enum HostError {
    /// No file for the plugin name was found.
    #[error("plugin `{name}` not found; searched:\n{}", list(.searched))]
    NotFound {
        /// The name the scene gave.
        name: String,
        /// Every path tried, in order.
        searched: Vec<PathBuf>,
    },
    /// The dynamic loader refused the file.
    #[error("cannot load plugin {}: {message}", .path.display())]
    LoadFailed {
        /// The library path.
        path: PathBuf,
        /// The loader's message.
        message: String,
    },
    /// The library lacks the descriptor symbol.
    #[error("plugin {} does not export `{symbol}` ({hint})", .path.display())]
    MissingSymbol {
        /// The library path.
        path: PathBuf,
        /// The symbol looked for.
        symbol: String,
        /// What is likely wrong: a C++ name mangled (no `extern "C"`), or no export at all.
        hint: String,
    },
    /// The plugin was built for another ABI version.
    #[error("plugin {} was built for controller ABI {found_major}.{found_minor}; this forcelab provides ABI {host_major}.{host_minor} (same major, minor ≤ {host_minor} needed)", .path.display())]
    AbiMismatch {
        /// The library path.
        path: PathBuf,
        /// Major version in the descriptor.
        found_major: u16,
        /// Minor version in the descriptor.
        found_minor: u16,
        /// The host's major version.
        host_major: u16,
        /// The host's minor version.
        host_minor: u16,
    },
    /// The descriptor function returned NULL.
    #[error("plugin {}: `forcelab_controller_descriptor()` returned NULL; it must return a pointer to a static fl_descriptor (forcelab_controller.h)", .path.display())]
    NullDescriptor {
        /// The library path.
        path: PathBuf,
    },
    /// The descriptor is smaller than ABI 1.0's, or lacks an entry point.
    #[error("plugin {}: bad descriptor (struct_size {found}, ABI 1.0 needs {expected}{})", .path.display(), .missing.map(|m| format!("; entry point `{m}` is null")).unwrap_or_default())]
    BadDescriptor {
        /// The library path.
        path: PathBuf,
        /// The size found (0 for a null descriptor).
        found: u32,
        /// The minimum size.
        expected: u32,
        /// The first null entry point, if that is the problem.
        missing: Option<&'static str>,
    },
    /// The plugin's declared parameter table (ABI 1.2) is malformed.
    #[error("plugin {}: declared parameter {index} `{name}`: {problem} (forcelab_controller.h, fl_param_decl)", .path.display())]
    BadDeclaration {
        /// The library path.
        path: PathBuf,
        /// Position in the table.
        index: usize,
        /// Its name as declared.
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// A string handed to the plugin contains a NUL byte.
    #[error("{what} `{value}` contains a NUL byte")]
    NulInString {
        /// What the string is.
        what: &'static str,
        /// The offending value (lossy).
        value: String,
    },
    /// create failed.
    #[error("controller `{plugin}` failed to create ({status}): {}", if .message.is_empty() { "it gave no message (create writes one into its message buffer on failure)" } else { .message.as_str() })]
    CreateFailed {
        /// Plugin name.
        plugin: String,
        /// Status name.
        status: &'static str,
        /// The plugin's message.
        message: String,
    },
    /// A declared log channel breaks the header's rules (a name of `[A-Za-z0-9_]+`, a unit
    /// of printable ASCII without `,` or `"`, no name twice).
    #[error("controller `{plugin}` declares log channel {index} `{name}` (unit `{unit}`): {reason}; a channel name is made of [A-Za-z0-9_], its unit of printable ASCII without `,` or `\"` (forcelab_controller.h, fl_channel)")]
    BadChannel {
        /// Plugin name.
        plugin: String,
        /// The channel's position among the declared ones (0-based).
        index: usize,
        /// Its name as declared.
        name: String,
        /// Its unit as declared.
        unit: String,
        /// What is wrong with it.
        reason: String,
    },
    /// An FMU could not be unpacked, read, mapped or loaded.
    #[error(transparent)]
    Fmu(#[from] FmuError),
    /// A parameter change between ticks was refused: not declared, not fitting its
    /// declaration, not changeable, or refused by the controller. The controller is as it was.
    #[error("parameter `{name}` of controller `{controller}` not changed: {reason}")]
    ParamRefused {
        /// Plugin name.
        controller: String,
        /// The parameter.
        name: String,
        /// Why.
        reason: String,
    },
    /// A call returned Error or Fatal.
    #[error("controller `{plugin}` returned {status} in {call} at tick {tick} (t = {time_s:.6} s): {message}")]
    CallFailed {
        /// Plugin name.
        plugin: String,
        /// Which entry point.
        call: &'static str,
        /// Status name.
        status: &'static str,
        /// Tick of the call.
        tick: u64,
        /// Simulated time of the call, s.
        time_s: f64,
        /// The plugin's message.
        message: String,
    },
}

fn list(paths: &[PathBuf]) -> String {
    paths
        .iter()
        .map(|p| format!("  {}", p.display()))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Human name of a status code.
pub fn status_name(status: i32) -> &'static str {
    use forcelab_sdk::abi::*;
    match status {
        FL_OK => "OK",
        FL_WARNING => "Warning",
        FL_DISCARD => "Discard",
        FL_ERROR => "Error",
        FL_FATAL => "Fatal",
        _ => "an unknown status",
    }
}
