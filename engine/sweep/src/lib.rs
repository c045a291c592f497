//! forcelab parameter sweeps: a sweep file (TOML) names a base scene and axes over its keys;
//! this crate reads it with located errors ([`load_sweep`]), expands the axes into
//! [`Variant`]s with stable ids (grid or zip; an axis may set a group of keys together, or
//! choose among base scenes), resolves each variant into a scene text that runs alone
//! ([`Sweep::resolve`]), slices them for job arrays ([`Shard`]), decides what `--resume` may
//! skip ([`is_complete`]), and writes the results ([`write_outputs`]): `sweep.csv`,
//! `sweep.parquet` and the record `sweep.json` ([`SweepRecord`]) from one typed [`Table`],
//! and `sweep.png` as `[plot]` asks ([`PlotSpec`]). [`merge_records`] joins shards' records.
//! [`run_sweep`] runs the variants on a pool of workers with a caller's [`VariantRunner`]
//! (`forcelab sweep` starts `forcelab run` processes; the Python package `python -m forcelab
//! run`). The format is documented in `scenes/SWEEPS.md`.

#![forbid(unsafe_code)]

mod axes;
mod base_scene;
mod csv;
mod error;
mod file;
mod merge;
mod parquet;
mod plot;
mod record;
mod resolve;
mod resume;
mod row;
mod run;
mod shard;
mod table;

#[cfg(test)]
mod tests;

pub use axes::{format_value, Axis, Combine, Variant, MAX_VARIANTS};
pub use csv::write_csv;
pub use error::SweepError;
pub use file::{load_sweep, parse_sweep, Sweep};
pub use merge::{merge_records, record_files, MergeError};
pub use parquet::write_parquet;
pub use plot::{PlotKind, PlotSpec, MAX_PANELS};
pub use record::{
    write_outputs, Counts, Outputs, RecordAxis, RecordRow, SweepRecord, RECORD_FORMAT,
};
pub use resolve::scene_with;
pub use resume::{is_complete, sha256_hex};
pub use row::SweepRow;
pub use run::{
    run_sweep, Finished, SweepObserver, SweepReport, SweepRun, VariantRunner, OUTCOME_FILE,
    POLL_INTERVAL,
};
pub use shard::Shard;
pub use table::{Cells, Column, Table, WALL_COLUMNS};
