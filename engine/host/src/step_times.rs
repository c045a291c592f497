//! The wall-clock time of each plugin `step` call, for `summary.json`'s
//! `controller_step_wall_s` (computation time, the budget Volpe & Khosla's §7 is about).
//! Samples go into a buffer sized before the run; percentiles are computed once at the end.

use serde::Serialize;

/// Percentiles of the plugin's step wall time over a run, s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepTimeFigures {
    /// Number of step calls timed.
    pub count: usize,
    /// Mean, s.
    pub mean_s: f64,
    /// Median, s.
    pub p50_s: f64,
    /// 90th percentile, s.
    pub p90_s: f64,
    /// 99th percentile, s.
    pub p99_s: f64,
    /// Longest, s.
    pub max_s: f64,
}

/// The recorded step times of a run.
#[derive(Debug, Clone, Default)]
pub struct StepTimes {
    samples_s: Vec<f32>,
}

impl StepTimes {
    /// A recorder with room for `ticks` samples (more are kept too, with a reallocation).
    pub fn with_capacity(ticks: usize) -> Self {
        Self {
            samples_s: Vec::with_capacity(ticks),
        }
    }

    /// Records one step's wall time, s.
    pub fn record(&mut self, wall_s: f64) {
        self.samples_s.push(wall_s as f32);
    }

    /// The figures (nearest-rank percentiles), `None` before the first step.
    pub fn figures(&self) -> Option<StepTimeFigures> {
        if self.samples_s.is_empty() {
            return None;
        }
        let mut sorted = self.samples_s.clone();
        sorted.sort_by(f32::total_cmp);
        let n = sorted.len();
        let at = |p: f64| f64::from(sorted[((p * n as f64).ceil() as usize).clamp(1, n) - 1]);
        let sum: f64 = sorted.iter().map(|x| f64::from(*x)).sum();
        Some(StepTimeFigures {
            count: n,
            mean_s: sum / n as f64,
            p50_s: at(0.50),
            p90_s: at(0.90),
            p99_s: at(0.99),
            max_s: at(1.0),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_rank_percentiles() {
        let mut t = StepTimes::with_capacity(100);
        assert_eq!(t.figures(), None);
        for k in 1..=100 {
            t.record(f64::from(k) * 1e-6);
        }
        let f = t.figures().expect("figures");
        assert_eq!(f.count, 100);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-9;
        assert!(close(f.p50_s, 50e-6) && close(f.p90_s, 90e-6), "{f:?}");
        assert!(close(f.p99_s, 99e-6) && close(f.max_s, 100e-6), "{f:?}");
        assert!(close(f.mean_s, 50.5e-6), "{f:?}");
    }
}
