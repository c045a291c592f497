//! `forcelab sweep merge`: joins the records of a sweep's shards into the record of the whole
//! sweep, refusing records of different sweeps and naming the variants no shard had.

use crate::axes::expand;
use crate::record::SweepRecord;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Why shards cannot be merged.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MergeError {
    /// A directory holds no record.
    #[error("{}: no sweep record (sweep.json or sweep.shard-K-of-N.json): is this a sweep's --out directory?", dir.display())]
    NoRecords {
        /// The directory.
        dir: PathBuf,
    },
    /// A directory or record cannot be read.
    #[error("{0}")]
    Unreadable(String),
    /// Two records are of different sweep files.
    #[error("{} and {} are of different sweeps (sweep file SHA-256 {} and {}): merge only the shards of one sweep", first.display(), other.display(), short(first_sha), short(other_sha))]
    DifferentSweeps {
        /// The first record read.
        first: PathBuf,
        /// Its sweep hash.
        first_sha: String,
        /// The record that differs.
        other: PathBuf,
        /// Its sweep hash.
        other_sha: String,
    },
    /// Two records disagree on a variant's id (they cannot be of one sweep).
    #[error("{}: variant {index} is `{id}` here but `{other_id}` in another record", path.display())]
    Inconsistent {
        /// The record.
        path: PathBuf,
        /// The variant's index.
        index: usize,
        /// Its id there.
        id: String,
        /// Its id in an earlier record.
        other_id: String,
    },
}

/// The first 12 hex digits of a hash.
fn short(sha: &str) -> &str {
    sha.get(..12).unwrap_or(sha)
}

/// The record files in `dir`: `sweep.shard-K-of-N.json`, sorted, then `sweep.json`.
pub fn record_files(dir: &Path) -> Result<Vec<PathBuf>, MergeError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| MergeError::Unreadable(format!("{}: {e}", dir.display())))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().and_then(|n| n.to_str()).is_some_and(|n| {
                n == "sweep.json" || (n.starts_with("sweep.shard-") && n.ends_with(".json"))
            })
        })
        .collect();
    // The shards first, so that their rows win over those of an earlier merge's sweep.json in
    // the same directory (a shard rerun after that merge): plain name order would put
    // sweep.json before sweep.shard-*.
    files.sort_by_key(|p| (p.file_name().is_some_and(|n| n == "sweep.json"), p.clone()));
    if files.is_empty() {
        return Err(MergeError::NoRecords {
            dir: dir.to_path_buf(),
        });
    }
    Ok(files)
}

/// The whole sweep's record from the records at `paths` (of one sweep file): rows in
/// variant order, a variant several records have taken once (from the first path that has
/// it), [`SweepRecord::missing`] listing those none has.
pub fn merge_records(paths: &[PathBuf]) -> Result<SweepRecord, MergeError> {
    let mut records = Vec::with_capacity(paths.len());
    for path in paths {
        records.push((
            path,
            SweepRecord::read(path).map_err(MergeError::Unreadable)?,
        ));
    }
    let Some(((first_path, first), rest)) = records.split_first() else {
        return Err(MergeError::Unreadable("no records to merge".into()));
    };
    for (path, record) in rest {
        if record.sweep_sha256 != first.sweep_sha256 {
            return Err(MergeError::DifferentSweeps {
                first: (*first_path).clone(),
                first_sha: first.sweep_sha256.clone(),
                other: (*path).clone(),
                other_sha: record.sweep_sha256.clone(),
            });
        }
    }
    let mut by_index = BTreeMap::new();
    for (path, record) in &records {
        for row in &record.rows {
            match by_index.get(&row.index) {
                None => {
                    by_index.insert(row.index, row.clone());
                }
                Some(seen) if seen.id != row.id => {
                    return Err(MergeError::Inconsistent {
                        path: (*path).clone(),
                        index: row.index,
                        id: row.id.clone(),
                        other_id: seen.id.clone(),
                    })
                }
                Some(_) => {}
            }
        }
    }
    let mut merged = first.clone();
    merged.shard = None;
    merged.rows = by_index.into_values().collect();
    merged.missing = missing(&merged)?;
    let axes = merged.axes();
    let rows = merged.sweep_rows();
    merged.seal(&axes, &rows);
    Ok(merged)
}

/// The ids of the sweep's variants that `merged` has no row for.
fn missing(merged: &SweepRecord) -> Result<Vec<String>, MergeError> {
    let combine = merged.combine().map_err(MergeError::Unreadable)?;
    let all = expand(&merged.axes(), combine)
        .map_err(|(_, m)| MergeError::Unreadable(format!("the record's axes: {m}")))?;
    let have: std::collections::BTreeSet<usize> = merged.rows.iter().map(|r| r.index).collect();
    Ok(all
        .into_iter()
        .filter(|v| !have.contains(&v.index))
        .map(|v| v.id)
        .collect())
}
