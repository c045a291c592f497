//! The regime-switch figures of `summary.json`: how long after the first true contact the
//! controller's own regime flag reports contact (Chiu & Lee's "intermediate period" between the
//! impact and the observer/controller switching to its contact regime).
//!
//! # What is computed
//! - The regime channel: the plugin channel declared with role `FL_ROLE_REGIME` (ABI 1.2; the
//!   `jic` plugin's `regime`: 0 free, 1 contact; `explicit_force`'s `SHybrid`: 1 force,
//!   0 position); without one, both figures are null.
//! - `regime_switch_time_s`: the time of the first control tick at or after
//!   `first_contact_time_s` (the first tick whose row follows the first contact) at which the
//!   channel is ≥ [`CONTACT_THRESHOLD`]. When the channel already reads ≥ 0.5 at that first
//!   tick (it switched before the true contact, e.g. on sensor ringing), that tick is the
//!   switch. Null without a contact or when the channel never reaches 0.5 after it.
//! - `intermediate_period_s`: `regime_switch_time_s − first_contact_time_s` (≥ 0; both are null
//!   together).
//!
//! Tracked incrementally, one comparison per tick ([`RegimeSwitch::tick`]), with no storage;
//! [`RegimeMetric`] is the [`Metric`], run when the plugin has a regime channel.

use crate::layout::Column;
use crate::metric::{Metric, MetricSetup, RowView, RunEnd};
use crate::summary::{RegimeFigures, Summary};

/// A regime value at or above this is the contact regime.
pub const CONTACT_THRESHOLD: f64 = 0.5;

/// Slack of the tick-time ≥ contact-time comparison, s (tick and step times are computed as
/// different products of integers and periods).
const TIME_SLACK_S: f64 = 1e-12;

/// Follows the regime channel tick by tick and keeps the first switch after first contact.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RegimeSwitch {
    switch_s: Option<f64>,
}

impl RegimeSwitch {
    /// Takes the tick at `time_s` (s) with regime value `value`, given the first true contact
    /// so far (`first_contact_s`, s; `None` before it).
    pub fn tick(&mut self, time_s: f64, first_contact_s: Option<f64>, value: f64) {
        if self.switch_s.is_some() {
            return;
        }
        let Some(contact_s) = first_contact_s else {
            return;
        };
        if time_s + TIME_SLACK_S >= contact_s && value >= CONTACT_THRESHOLD {
            self.switch_s = Some(time_s);
        }
    }

    /// The figures for a run whose first true contact was at `first_contact_s`.
    pub fn figures(&self, first_contact_s: Option<f64>) -> RegimeFigures {
        let (Some(contact_s), Some(switch_s)) = (first_contact_s, self.switch_s) else {
            return RegimeFigures::default();
        };
        RegimeFigures {
            regime_switch_time_s: Some(switch_s),
            intermediate_period_s: Some((switch_s - contact_s).max(0.0)),
        }
    }
}

/// The regime-switch metric: follows the plugin's regime channel in the rows.
pub struct RegimeMetric {
    channel: Column,
    switch: RegimeSwitch,
}

impl RegimeMetric {
    /// The metric, for a plugin with a channel of role `FL_ROLE_REGIME`.
    pub fn for_run(setup: &MetricSetup<'_>) -> Option<Box<dyn Metric>> {
        Some(Box::new(Self {
            channel: setup.plugin_column_with_role(forcelab_sdk::ChannelRole::Regime)?,
            switch: RegimeSwitch::default(),
        }))
    }
}

impl Metric for RegimeMetric {
    fn tick(&mut self, row: &RowView<'_>) {
        self.switch
            .tick(row.time_s(), row.first_contact_s(), row.value(self.channel));
    }

    fn finish(&self, end: &RunEnd<'_>, summary: &mut Summary) {
        summary.regime = self.switch.figures(end.first_contact_s());
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Runs ticks of period `period_s` with first contact at `contact_s` (seen from the first
    /// tick at or after it) and the regime values `values`.
    fn run(period_s: f64, contact_s: Option<f64>, values: &[f64]) -> RegimeFigures {
        let mut r = RegimeSwitch::default();
        for (k, v) in values.iter().enumerate() {
            let t = k as f64 * period_s;
            let seen = contact_s.filter(|c| *c <= t + 1e-12);
            r.tick(t, seen, *v);
        }
        r.figures(contact_s)
    }

    #[test]
    fn switch_after_contact_gives_the_intermediate_period() {
        // Contact at 25 ms inside the 18 ms tick grid: first tick after it is 36 ms; the flag
        // rises at tick 4 (72 ms).
        let f = run(0.018, Some(0.025), &[0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0]);
        assert_eq!(f.regime_switch_time_s, Some(4.0 * 0.018));
        let period = f.intermediate_period_s.expect("period");
        assert!((period - (0.072 - 0.025)).abs() < 1e-15, "{period}");
    }

    #[test]
    fn flag_already_set_at_the_first_contact_tick_counts_at_that_tick() {
        // Ringing sets the flag at tick 1, before the contact at 25 ms: the switch is the first
        // tick at or after contact (36 ms).
        let f = run(0.018, Some(0.025), &[0.0, 1.0, 1.0, 1.0]);
        assert_eq!(f.regime_switch_time_s, Some(2.0 * 0.018));
        assert!((f.intermediate_period_s.expect("period") - 0.011).abs() < 1e-15);
        // A contact exactly on a tick is seen at that tick: period 0.
        let f = run(0.01, Some(0.02), &[0.0, 0.0, 1.0]);
        assert_eq!(f.regime_switch_time_s, Some(0.02));
        assert_eq!(f.intermediate_period_s, Some(0.0));
    }

    #[test]
    fn null_without_contact_or_switch() {
        assert_eq!(run(0.01, None, &[1.0, 1.0]), RegimeFigures::default());
        assert_eq!(
            run(0.01, Some(0.005), &[0.0, 0.49, f64::NAN, 0.0]),
            RegimeFigures::default()
        );
        // A switch recorded but no contact reported to `figures`.
        let mut r = RegimeSwitch::default();
        r.tick(0.1, Some(0.05), 1.0);
        assert_eq!(r.figures(None), RegimeFigures::default());
    }

    #[test]
    fn threshold_is_inclusive_and_only_the_first_switch_counts() {
        let f = run(0.01, Some(0.01), &[0.0, 0.2, 0.5, 0.0, 1.0]);
        assert_eq!(f.regime_switch_time_s, Some(0.02));
    }
}
