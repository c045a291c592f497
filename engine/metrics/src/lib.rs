//! The figures of `summary.json`, computed from the rows of a run: one [`Metric`] per file,
//! each fed the row of every control tick through a [`RowView`] and asked for its keys once at
//! the end. This crate also owns what the runtime and the metrics share: the row of a tick
//! (`layout`), its columns (each a [`Channel`], the SDK's type), ground truth at physics-step
//! resolution (`truth`) and the summary's schema (`summary`).
//!
//! - `layout`: the columns of `log.csv` and the [`Row`] of a tick.
//! - `truth`: contact state changes, bounces and peaks; the tool's true velocity axis.
//! - `metric`: the [`Metric`] trait, [`MetricSetup`], [`RowView`], [`RunEnd`].
//! - one file per metric: `channel_values` (the first non-finite plugin value), `contact`
//!   (peak force, losses, first contact), `force` (force tracking), `regime` (Chiu & Lee's
//!   regime switch), `velocity_lag` (Volpe & Khosla's velocity lag), `task` (the scores of a
//!   scene's `[task]`).
//! - `standard`: [`standard_metrics`], the one place a metric is registered.
//! - `summary`: [`Summary`], [`RunStatus`] and the figure groups.
//!
//! A new metric is one file here and one line in [`standard_metrics`].

#![forbid(unsafe_code)]

pub mod channel_values;
pub mod contact;
pub mod force;
pub mod layout;
pub mod metric;
pub mod regime;
pub mod standard;
pub mod summary;
pub mod task;
pub mod truth;
pub mod velocity_lag;

/// A column of `log.csv` with its unit: the SDK's channel type (role `None` for the engine's own
/// columns).
pub use forcelab_sdk::Channel;
pub use layout::{Column, Columns, Group, Layout, LoggedObject, Row, TruthColumns, POSE_COLUMNS};
pub use metric::{Metric, MetricSetup, RowView, RunEnd};
pub use standard::standard_metrics;
pub use summary::{
    ForceMetrics, ObjectContactFigures, ParamChange, ProcessorReport, ProcessorUse, RegimeFigures,
    RunStatus, Summary,
};
pub use truth::{ToolAxis, TruthTracker};
