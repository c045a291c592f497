//! What one variant gave: the row that `sweep.csv`, the table and the record are made from.

use crate::axes::Variant;

/// What one variant gave.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepRow {
    /// The variant.
    pub variant: Variant,
    /// `ok`, `error`, `crashed`, `timeout`, `interrupted` (from its `summary.json`), or
    /// `invalid` (its scene was refused; it did not run).
    pub status: String,
    /// What went wrong, in words; empty when nothing did.
    pub error: String,
    /// Wall-clock time of the variant's `forcelab run` process, s (`None` when it did not
    /// run: its scene was refused).
    pub run_wall_s: Option<f64>,
    /// The variant's `summary.json` (an empty map when it has none).
    pub summary: serde_json::Map<String, serde_json::Value>,
}
