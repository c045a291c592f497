//! forcelab parameter sweeps: a sweep file (TOML) names a base scene and axes over its keys;
//! this crate reads it with located errors ([`load_sweep`]), expands the axes into
//! [`Variant`]s with stable ids (grid or zip), resolves each variant into a scene text that
//! runs alone ([`Sweep::resolve`]), slices them for job arrays ([`Shard`]), decides what
//! `--resume` may skip ([`is_complete`]) and writes `sweep.csv` ([`write_csv`]). Running the
//! variants is the command line's business (`forcelab sweep`). The format is documented in
//! `scenes/SWEEPS.md`.

#![forbid(unsafe_code)]

mod axes;
mod csv;
mod error;
mod file;
mod resolve;
mod resume;
mod shard;

#[cfg(test)]
mod tests;

pub use axes::{format_value, Axis, Combine, Variant};
pub use csv::{write_csv, SweepRow};
pub use error::SweepError;
pub use file::{load_sweep, parse_sweep, Sweep, MAX_VARIANTS};
pub use resume::{is_complete, sha256_hex};
pub use shard::Shard;
