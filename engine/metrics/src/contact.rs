//! The ground-truth contact figures of `summary.json`: `peak_contact_force_n`,
//! `contact_losses` and `first_contact_time_s`. They are followed at physics-step resolution
//! by the run's [`crate::truth::TruthTracker`] (which also gives the log its
//! `true_in_contact` column); this metric reports them.

use crate::metric::{Metric, MetricSetup, RunEnd};
use crate::summary::Summary;

/// Reports the truth tracker's contact figures.
#[derive(Debug, Clone, Copy, Default)]
pub struct ContactFigures;

impl ContactFigures {
    /// Every run has these figures.
    pub fn for_run(_setup: &MetricSetup<'_>) -> Option<Box<dyn Metric>> {
        Some(Box::new(Self))
    }
}

impl Metric for ContactFigures {
    fn finish(&self, end: &RunEnd<'_>, summary: &mut Summary) {
        summary.peak_contact_force_n = end.truth.peak_contact_force_n;
        summary.contact_losses = end.truth.contact_losses;
        summary.first_contact_time_s = end.truth.first_contact_s;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::truth::TruthTracker;
    use forcelab_plant::ContactTruth;

    #[test]
    fn reports_the_trackers_figures() {
        let mut truth = TruthTracker::default();
        let touch = ContactTruth {
            in_contact: true,
            normal_force_n: 7.5,
            env_deflection_m: 0.0,
        };
        truth.update(&touch, 0.25);
        let mut summary = Summary::default();
        ContactFigures.finish(&RunEnd { truth: &truth }, &mut summary);
        assert_eq!(summary.peak_contact_force_n, 7.5);
        assert_eq!(summary.contact_losses, 0);
        assert_eq!(summary.first_contact_time_s, Some(0.25));
    }
}
