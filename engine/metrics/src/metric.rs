//! What a metric is ([`Metric`]) and what it sees: the run it is set up for ([`MetricSetup`]),
//! the row of every control tick ([`RowView`]: named values, no column offsets) and what is
//! known at the end ([`RunEnd`]).

use crate::layout::{Column, Columns, Layout, Row};
use crate::summary::Summary;
use crate::truth::{ToolAxis, TruthTracker};
use forcelab_model::RobotModel;
use forcelab_scene::Scene;
use forcelab_sdk::{Channel, ChannelRole};

/// A figure (or a few) of `summary.json`, computed from the rows of a run.
pub trait Metric {
    /// Takes the row of a control tick, just filled (before it is written to `log.csv`).
    fn tick(&mut self, _row: &RowView<'_>) {}
    /// Writes the metric's keys into `summary`, given what is known at the end of the run.
    fn finish(&self, end: &RunEnd<'_>, summary: &mut Summary);
}

/// What a metric may look at when it is set up for a run (allocate here, not per tick).
pub struct MetricSetup<'a> {
    /// The scene being run.
    pub scene: &'a Scene,
    /// The robot as simulated (the true model).
    pub model: &'a RobotModel,
    /// The columns of `log.csv`.
    pub layout: &'a Layout,
    /// The channels the plugin declared, in column order, with their roles.
    pub plugin_channels: &'a [Channel],
    /// The eq. 27 windows (one per joint) behind the plugin's axis-velocity channel
    /// (`fl_instance_info.velocity_windows`), empty when the plugin did not say.
    pub velocity_windows: &'a [f64],
    /// The tool link and the surface's inward normal, with a tool link and an environment.
    pub tool: Option<&'a ToolAxis>,
    /// Number of control ticks of the run.
    pub ticks: usize,
    /// Every object of the world by name, with its world pose at the start.
    pub objects: &'a [(String, nalgebra::Isometry3<f64>)],
}

impl MetricSetup<'_> {
    /// The column of the reference channel `name` (`ref_<name>`), if the scene has it.
    pub fn reference(&self, name: &str) -> Option<Column> {
        self.layout.reference(name)
    }

    /// The column of the plugin channel declared with `role`, if any.
    pub fn plugin_column_with_role(&self, role: ChannelRole) -> Option<Column> {
        let index = self.plugin_channels.iter().position(|c| c.role == role)?;
        self.layout.columns.plugin.column(index)
    }

    /// Control period, s.
    pub fn period_s(&self) -> f64 {
        self.scene.timing.control_period_s
    }
}

/// The row of the tick just filled, with named access to its values and the truth that goes
/// with it.
pub struct RowView<'a> {
    columns: &'a Columns,
    row: &'a Row,
    first_contact_s: Option<f64>,
    q_true: &'a [f64],
}

impl<'a> RowView<'a> {
    /// A view of `row` (laid out by `columns`), with the first true contact so far and the
    /// true joint positions at the tick.
    pub fn new(
        columns: &'a Columns,
        row: &'a Row,
        first_contact_s: Option<f64>,
        q_true: &'a [f64],
    ) -> Self {
        Self {
            columns,
            row,
            first_contact_s,
            q_true,
        }
    }

    /// Tick time, s.
    pub fn time_s(&self) -> f64 {
        self.row.get(self.columns.time_s)
    }

    /// Measured force along the surface's inward normal, N (NaN without a sample).
    pub fn force_measured_n(&self) -> f64 {
        self.row.get(self.columns.force_measured_n)
    }

    /// The value in `column` (a reference or plugin channel found by name at setup).
    pub fn value(&self, column: Column) -> f64 {
        self.row.get(column)
    }

    /// True normal contact force, N.
    pub fn true_contact_force_n(&self) -> f64 {
        self.row.get(self.columns.truth.contact_force_n)
    }

    /// True velocity of the tool link along the surface's inward normal, m/s (NaN without).
    pub fn true_tool_velocity_m_s(&self) -> f64 {
        self.row.get(self.columns.truth.tool_velocity_m_s)
    }

    /// True joint velocities, rad/s or m/s.
    pub fn true_qd(&self) -> &[f64] {
        self.row.group(self.columns.truth.qd)
    }

    /// The measured wrench as logged (`ft_fx_n` … `ft_tz_nm`, sensor frame; NaN without a
    /// sample).
    pub fn wrench(&self) -> &[f64] {
        self.row.group(self.columns.wrench)
    }

    /// True joint positions, rad or m (not a column of the log).
    pub fn true_q(&self) -> &[f64] {
        self.q_true
    }

    /// Time of the first true contact so far, s (`None` before it).
    pub fn first_contact_s(&self) -> Option<f64> {
        self.first_contact_s
    }
}

/// What is known when a run ends.
pub struct RunEnd<'a> {
    /// Ground truth at physics-step resolution over the whole run.
    pub truth: &'a TruthTracker,
}

impl RunEnd<'_> {
    /// Time of the first true contact of the run, s.
    pub fn first_contact_s(&self) -> Option<f64> {
        self.truth.first_contact_s
    }
}
