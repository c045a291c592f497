//! Non-finite values in the plugin's log channels: the first NaN or infinity of each channel
//! becomes a message of `summary.json` (`controller_messages`, e.g. "tick 12: log channel
//! `ctl_fe_n` is NaN (its first non-finite value)"), so a plugin that logs garbage says so
//! instead of leaving holes in the plots. The channel values are still logged as they are.

use crate::layout::{Column, Layout};
use crate::metric::{Metric, MetricSetup, RowView, RunEnd};
use crate::summary::Summary;

/// Watches every plugin channel for its first non-finite value.
#[derive(Debug, Clone)]
pub struct ChannelValues {
    channels: Vec<Watched>,
    period_s: f64,
}

/// One plugin channel and its first non-finite value.
#[derive(Debug, Clone)]
struct Watched {
    column: Column,
    /// The column name (`ctl_<name>_<unit>`).
    name: String,
    /// The tick and value of the first non-finite value.
    first: Option<(u64, f64)>,
}

impl ChannelValues {
    /// For a plugin that declares channels.
    pub fn for_run(setup: &MetricSetup<'_>) -> Option<Box<dyn Metric>> {
        let metric = Self::new(setup.layout, setup.period_s());
        (!metric.channels.is_empty()).then(|| Box::new(metric) as Box<dyn Metric>)
    }

    /// The watch of every plugin channel of `layout`, at control period `period_s`.
    fn new(layout: &Layout, period_s: f64) -> Self {
        let plugin = layout.columns.plugin;
        let channels = (0..plugin.len)
            .filter_map(|i| {
                let column = plugin.column(i)?;
                let name = layout.channels.get(plugin.start + i)?.name.clone();
                Some(Watched {
                    column,
                    name,
                    first: None,
                })
            })
            .collect();
        Self { channels, period_s }
    }
}

impl Metric for ChannelValues {
    fn tick(&mut self, row: &RowView<'_>) {
        for watched in &mut self.channels {
            let value = row.value(watched.column);
            if watched.first.is_none() && !value.is_finite() {
                let tick = (row.time_s() / self.period_s).round() as u64;
                watched.first = Some((tick, value));
            }
        }
    }

    fn finish(&self, _end: &RunEnd<'_>, summary: &mut Summary) {
        for Watched { name, first, .. } in &self.channels {
            if let Some((tick, value)) = first {
                summary.controller_messages.push(format!(
                    "tick {tick}: log channel `{name}` is {value} (its first non-finite value)"
                ));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::test_support::two_joint_layout;
    use crate::layout::Row;
    use forcelab_sdk::{Channel, CommandKind};

    #[test]
    fn the_first_non_finite_value_of_each_channel_is_reported_once() {
        let channel = |name: &str| Channel::new(name, "N");
        let layout = two_joint_layout(&[], &[channel("a"), channel("b")], CommandKind::JointTorque);
        let mut metric = ChannelValues::new(&layout, 0.01);
        let mut row = Row::new(&layout);
        let values = [
            (1.0, 2.0),
            (f64::NAN, 3.0),
            (f64::INFINITY, f64::NEG_INFINITY),
        ];
        for (tick, (a, b)) in values.into_iter().enumerate() {
            row.set(layout.columns.time_s, tick as f64 * 0.01);
            row.set_group(layout.columns.plugin, &[a, b]);
            metric.tick(&RowView::new(&layout.columns, &row, None, &[]));
        }
        let mut summary = Summary::default();
        let truth = crate::truth::TruthTracker::default();
        metric.finish(&RunEnd { truth: &truth }, &mut summary);
        assert_eq!(
            summary.controller_messages,
            [
                "tick 1: log channel `ctl_a_n` is NaN (its first non-finite value)",
                "tick 2: log channel `ctl_b_n` is -inf (its first non-finite value)",
            ]
        );
    }
}
