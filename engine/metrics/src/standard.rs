//! The metrics every run computes, registered in one place.

use crate::metric::{Metric, MetricSetup};
use crate::{channel_values, contact, force, regime, task, velocity_lag};

/// The metrics every run computes: the only place a metric is registered (one line each).
/// Each returns `None` when the run lacks what it needs (its keys then stay null).
pub fn standard_metrics(setup: &MetricSetup<'_>) -> Vec<Box<dyn Metric>> {
    [
        contact::ContactFigures::for_run(setup),
        channel_values::ChannelValues::for_run(setup),
        force::ForceTracking::for_run(setup),
        regime::RegimeMetric::for_run(setup),
        velocity_lag::VelocityLagMetric::for_run(setup),
        task::TaskMetric::for_run(setup),
    ]
    .into_iter()
    .flatten()
    .collect()
}
