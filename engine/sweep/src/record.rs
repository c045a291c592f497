//! The record of a sweep's results, `sweep.json` (or `sweep.shard-K-of-N.json`): the sweep
//! file's hash, its axes and plot, and one row per variant with its summary. Everything the
//! merge of shards needs, without the run directories.

use crate::axes::{Axis, Combine, Target};
use crate::csv::{write_atomic, write_table_csv};
use crate::file::Sweep;
use crate::parquet::write_parquet;
use crate::plot::PlotSpec;
use crate::row::SweepRow;
use crate::shard::Shard;
use crate::table::Table;
use crate::Variant;
use serde::{Deserialize, Serialize};
use std::io;
use std::path::{Path, PathBuf};

/// The `format` of every record this version writes.
pub const RECORD_FORMAT: &str = "forcelab-sweep-record/1";

/// One axis in a record: its name and shown values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordAxis {
    /// The axis's name (its column in `sweep.csv`).
    pub name: String,
    /// Its values, in order, as shown.
    pub values: Vec<toml::Value>,
}

/// One variant's row in a record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordRow {
    /// The variant's position among all the sweep's variants.
    pub index: usize,
    /// Its id.
    pub id: String,
    /// The position of each axis's value.
    pub positions: Vec<usize>,
    /// Its status (see `sweep.csv`).
    pub status: String,
    /// Its error; empty when none.
    pub error: String,
    /// The wall-clock time of its run, s.
    pub run_wall_s: Option<f64>,
    /// Its `summary.json`.
    pub summary: serde_json::Map<String, serde_json::Value>,
}

/// How many variants ended how.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Counts {
    /// Variants in this record.
    pub variants: usize,
    /// Ended `ok`.
    pub ok: usize,
    /// Refused as bad input (`invalid`).
    pub invalid: usize,
    /// Any other status (`error`, `crashed`, `timeout`, `interrupted`).
    pub failed: usize,
}

/// `sweep.json` / `sweep.shard-K-of-N.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRecord {
    /// [`RECORD_FORMAT`].
    pub format: String,
    /// The sweep file, as given to `forcelab sweep`.
    pub sweep_file: PathBuf,
    /// The SHA-256 of the sweep file's text: shards of one sweep share it.
    pub sweep_sha256: String,
    /// `grid` or `zip`.
    pub combine: String,
    /// The axes.
    pub axes: Vec<RecordAxis>,
    /// `[plot]`, if the sweep file has it.
    pub plot: Option<PlotSpec>,
    /// The number of variants of the whole sweep.
    pub variant_count: usize,
    /// `K/N` for a shard; `null` for a whole sweep (or a merge).
    pub shard: Option<String>,
    /// How the variants here ended.
    pub counts: Counts,
    /// The SHA-256 of `sweep.csv` without its wall-clock columns
    /// ([`crate::table::WALL_COLUMNS`]): equal for equal results however they were run.
    pub results_sha256: String,
    /// The ids of the sweep's variants that no record had (a merge that lacks shards).
    #[serde(default)]
    pub missing: Vec<String>,
    /// One row per variant, in variant order.
    pub rows: Vec<RecordRow>,
}

impl SweepRecord {
    /// The record of `rows` (in variant order) of `sweep`, run whole or as `shard`.
    pub fn new(sweep: &Sweep, shard: Option<Shard>, rows: &[SweepRow]) -> Self {
        let axes = sweep
            .axes
            .iter()
            .map(|a| RecordAxis {
                name: a.key.clone(),
                values: a.values.clone(),
            })
            .collect();
        let mut record = Self {
            format: RECORD_FORMAT.into(),
            sweep_file: sweep.file.clone(),
            sweep_sha256: sweep.sha256.clone(),
            combine: combine_name(sweep.combine).into(),
            axes,
            plot: sweep.plot.clone(),
            variant_count: sweep.variants.len(),
            shard: shard.map(|s| s.to_string()),
            counts: Counts::default(),
            results_sha256: String::new(),
            missing: Vec::new(),
            rows: rows.iter().map(record_row).collect(),
        };
        record.seal(&sweep.axes, rows);
        record
    }

    /// Fills the counts and the results hash from the rows.
    pub(crate) fn seal(&mut self, axes: &[Axis], rows: &[SweepRow]) {
        let count = |s: &str| rows.iter().filter(|r| r.status == s).count();
        let (ok, invalid) = (count("ok"), count("invalid"));
        self.counts = Counts {
            variants: rows.len(),
            ok,
            invalid,
            failed: rows.len() - ok - invalid,
        };
        self.results_sha256 = Table::new(axes, rows).results_sha256();
    }

    /// The axes, rebuilt from the record (their values and names only).
    pub fn axes(&self) -> Vec<Axis> {
        self.axes
            .iter()
            .map(|a| Axis {
                key: a.name.clone(),
                values: a.values.clone(),
                target: Target::Key,
                key_span: 0..0,
            })
            .collect()
    }

    /// How the axes combine.
    pub fn combine(&self) -> Result<Combine, String> {
        match self.combine.as_str() {
            "grid" => Ok(Combine::Grid),
            "zip" => Ok(Combine::Zip),
            other => Err(format!("unknown combine `{other}`")),
        }
    }

    /// The rows as [`SweepRow`]s (with their variants' shown values).
    pub fn sweep_rows(&self) -> Vec<SweepRow> {
        self.rows
            .iter()
            .map(|r| SweepRow {
                variant: Variant {
                    index: r.index,
                    id: r.id.clone(),
                    values: self
                        .axes
                        .iter()
                        .zip(&r.positions)
                        .filter_map(|(a, p)| a.values.get(*p).cloned())
                        .collect(),
                    positions: r.positions.clone(),
                },
                status: r.status.clone(),
                error: r.error.clone(),
                run_wall_s: r.run_wall_s,
                summary: r.summary.clone(),
            })
            .collect()
    }

    /// Reads a record written by [`write_outputs`].
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = forcelab_files::read_text(path, forcelab_files::Cap::LOG)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        let record: Self = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a sweep record: {e}", path.display()))?;
        if record.format != RECORD_FORMAT {
            return Err(format!(
                "{}: format `{}`, expected `{RECORD_FORMAT}`",
                path.display(),
                record.format
            ));
        }
        Ok(record)
    }
}

/// `grid` or `zip`.
fn combine_name(c: Combine) -> &'static str {
    match c {
        Combine::Grid => "grid",
        Combine::Zip => "zip",
    }
}

/// A row as recorded.
fn record_row(r: &SweepRow) -> RecordRow {
    RecordRow {
        index: r.variant.index,
        id: r.variant.id.clone(),
        positions: r.variant.positions.clone(),
        status: r.status.clone(),
        error: r.error.clone(),
        run_wall_s: r.run_wall_s,
        summary: r.summary.clone(),
    }
}

/// The files [`write_outputs`] wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs {
    /// `<stem>.csv`.
    pub csv: PathBuf,
    /// `<stem>.parquet`.
    pub parquet: PathBuf,
    /// `<stem>.json`, the record.
    pub record: PathBuf,
    /// `sweep.png`, for a whole sweep with `[plot]`; or why it could not be drawn.
    pub plot: Option<Result<PathBuf, String>>,
}

/// Writes `record`'s table as `DIR/<stem>.csv` and `.parquet`, the record as `.json`, and,
/// for a whole sweep (not a shard) with `[plot]`, `DIR/sweep.png`; `stem` is `sweep` or
/// `sweep.shard-K-of-N`. A plot that cannot be drawn (a metric no variant has) is reported
/// in [`Outputs::plot`], not as an error: the tables are still written.
pub fn write_outputs(dir: &Path, stem: &str, record: &SweepRecord) -> io::Result<Outputs> {
    let axes = record.axes();
    let rows = record.sweep_rows();
    let table = Table::new(&axes, &rows);
    let out = Outputs {
        csv: dir.join(format!("{stem}.csv")),
        parquet: dir.join(format!("{stem}.parquet")),
        record: dir.join(format!("{stem}.json")),
        plot: None,
    };
    write_table_csv(&out.csv, &table)?;
    write_parquet(&out.parquet, &table)?;
    let json = serde_json::to_string_pretty(record).map_err(io::Error::other)?;
    write_atomic(&out.record, format!("{json}\n").as_bytes())?;
    let plot = match (&record.plot, &record.shard) {
        (Some(spec), None) => {
            let png = dir.join("sweep.png");
            let title = record
                .sweep_file
                .file_name()
                .map(|f| f.to_string_lossy().into_owned())
                .unwrap_or_default();
            let drawn = spec.figure(&title, &axes, &rows).and_then(|fig| {
                forcelab_plot::grid_figure(&fig, &png, &plot_options(&fig))
                    .map_err(|e| e.to_string())
            });
            Some(drawn.map(|()| png))
        }
        _ => None,
    };
    Ok(Outputs { plot, ..out })
}

/// The image size: 560 × 420 px per panel, within the plotter's limits.
fn plot_options(fig: &forcelab_plot::GridFigure) -> forcelab_plot::PlotOptions {
    let columns = fig.columns.max(1) as u32;
    let rows = fig.panels.len().div_ceil(fig.columns.max(1)) as u32;
    forcelab_plot::PlotOptions {
        width_px: (columns * 560).clamp(600, 8000),
        height_px: (rows * 420 + 60).clamp(480, 8000),
        title: None,
        ..forcelab_plot::PlotOptions::default()
    }
}
