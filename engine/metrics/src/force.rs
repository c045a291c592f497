//! Force-tracking figures of `summary.json`: how the measured normal force follows the scene's
//! `force_n` reference from the first true contact on (Volpe & Khosla §7, Fig. 13–15).
//!
//! Pure functions on the per-tick series of (reference, measured) pairs (`ref_force_n`,
//! `force_measured_n`), sample k at t = k·T. Samples with a non-finite value are skipped.
//!
//! # What is computed
//! - The window: the ticks at or after `first_contact_time_s`.
//! - The last reference step: the last tick of the window whose reference differs from the
//!   previous tick's (a run of such ticks, a ramp, is one step from its first tick); without
//!   one, the step from 0 N to the reference at first contact (the contact itself is the
//!   step). It goes from r₀ to r₁ at t₀, size d = r₁ − r₀.
//! - `rise_time_s`: from the first sample after t₀ at which (f − r₀)/d ≥ 0.1 to the first
//!   later one at which it is ≥ 0.9 (null if the force never gets there).
//! - `overshoot_rel`: max over t ≥ t₀ of (f − r₀)/d − 1, at least 0.
//! - `settle_time_s`: from t₀ to the end of the last tick outside r₁ ± 0.05·|d| (null if the
//!   last sample is still outside).
//! - `steady_state_error_rel`: mean of (r − f)/r over the last 20 % of the run's ticks (those
//!   in the window, with r ≠ 0).
//! - `final_force_n`: mean measured force over the same ticks.
//! - `rms_force_error_n`: root mean square of r − f over the window.
//! - `final_force_error_n`: mean of r − f over the last 20 % of the run's ticks (all of them,
//!   not only those in the window).
//!
//! "The last 20 %" is the same tail for both ([`final_tail_start`]).
//!
//! [`ForceTracking`] is the [`Metric`]: it runs when the scene has a `force_n` reference.

use crate::layout::Column;
use crate::metric::{Metric, MetricSetup, RowView, RunEnd};
use crate::summary::{ForceMetrics, Summary};

/// Fraction of the run at its end over which the steady state is taken.
pub const FINAL_FRACTION: f64 = 0.2;

/// Settling band, relative to the step size.
pub const SETTLE_BAND: f64 = 0.05;

/// A reference step: from `from` to `to` at tick `tick`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step {
    /// Tick of the step.
    pub tick: usize,
    /// Reference before, N.
    pub from: f64,
    /// Reference after, N.
    pub to: f64,
}

/// The force-tracking metric: collects (reference `force_n`, measured normal force) per tick
/// in a buffer sized for the run, and computes the figures at the end.
pub struct ForceTracking {
    reference: Column,
    period_s: f64,
    series: Vec<(f64, f64)>,
}

impl ForceTracking {
    /// The metric, for a scene with a `force_n` reference.
    pub fn for_run(setup: &MetricSetup<'_>) -> Option<Box<dyn Metric>> {
        Some(Box::new(Self {
            reference: setup.reference("force_n")?,
            period_s: setup.period_s(),
            series: Vec::with_capacity(setup.ticks),
        }))
    }
}

impl Metric for ForceTracking {
    fn tick(&mut self, row: &RowView<'_>) {
        self.series
            .push((row.value(self.reference), row.force_measured_n()));
    }

    fn finish(&self, end: &RunEnd<'_>, summary: &mut Summary) {
        summary.final_force_error_n = final_force_error_n(&self.series);
        summary.force = force_metrics(&self.series, self.period_s, end.first_contact_s());
    }
}

/// The figures for `series` (reference, measured) sampled every `period_s`, from the first
/// contact at `first_contact_s` on; all `None` without a contact or a usable sample.
pub fn force_metrics(
    series: &[(f64, f64)],
    period_s: f64,
    first_contact_s: Option<f64>,
) -> ForceMetrics {
    let Some(start) = first_contact_s.and_then(|t| window_start(series.len(), period_s, t)) else {
        return ForceMetrics::default();
    };
    let step = last_step(series, start);
    let tail = &series[final_tail_start(series.len()).max(start)..];
    ForceMetrics {
        rise_time_s: step.and_then(|s| rise_time(series, s, period_s)),
        overshoot_rel: step.and_then(|s| overshoot(series, s)),
        steady_state_error_rel: steady_state_error_rel(tail),
        rms_force_error_n: rms_error(&series[start..]),
        settle_time_s: step.and_then(|s| settle_time(series, s, period_s)),
        final_force_n: mean(tail.iter().map(|(_, f)| *f)),
    }
}

/// First sample of the last [`FINAL_FRACTION`] of a series of `len` samples: `len` minus
/// ⌊`len`·0.2⌋, which equals `len − len / 5` for every length.
pub fn final_tail_start(len: usize) -> usize {
    len - ((len as f64 * FINAL_FRACTION).floor() as usize).min(len)
}

/// Mean of (reference − measured) over the last [`FINAL_FRACTION`] of `series`, skipping
/// samples with a non-finite measurement (a non-finite reference is kept); `None` without one.
pub fn final_force_error_n(series: &[(f64, f64)]) -> Option<f64> {
    let tail = &series[final_tail_start(series.len())..];
    let errors = || {
        tail.iter()
            .filter(|(_, f)| f.is_finite())
            .map(|(r, f)| r - f)
    };
    let n = errors().count();
    (n > 0).then(|| errors().sum::<f64>() / n as f64)
}

/// First tick at or after `t_s` (s), if the series reaches it.
fn window_start(len: usize, period_s: f64, t_s: f64) -> Option<usize> {
    if !(period_s > 0.0 && t_s.is_finite()) {
        return None;
    }
    let k = (t_s / period_s - 1e-9).ceil().max(0.0) as usize;
    (k < len).then_some(k)
}

/// The last reference change at or after `start`, else the step 0 → reference at `start`. A
/// run of changes on consecutive ticks (a ramp) is one step, from its first tick, from the
/// value before it to the value after it.
pub fn last_step(series: &[(f64, f64)], start: usize) -> Option<Step> {
    let first = start.max(1);
    let changes = |k: usize| series[k].0 != series[k - 1].0;
    let step = match (first..series.len()).rev().find(|&k| changes(k)) {
        Some(last) => {
            let begin = (first..=last).rev().take_while(|&k| changes(k)).last()?;
            Step {
                tick: begin,
                from: series[begin - 1].0,
                to: series[last].0,
            }
        }
        None => Step {
            tick: start,
            from: 0.0,
            to: series.get(start)?.0,
        },
    };
    (step.from.is_finite() && step.to.is_finite() && step.to != step.from).then_some(step)
}

/// Normalised response (f − r₀)/d of the samples from the step on, with their tick.
fn normalised(series: &[(f64, f64)], step: Step) -> impl Iterator<Item = (usize, f64)> + '_ {
    let size = step.to - step.from;
    series[step.tick..]
        .iter()
        .enumerate()
        .filter(|(_, (_, f))| f.is_finite())
        .map(move |(i, (_, f))| (step.tick + i, (f - step.from) / size))
}

/// 10 → 90 % rise time of the response to `step`, s.
pub fn rise_time(series: &[(f64, f64)], step: Step, period_s: f64) -> Option<f64> {
    let response: Vec<(usize, f64)> = normalised(series, step).collect();
    let first = response.iter().position(|(_, y)| *y >= 0.1)?;
    let t90 = response[first..].iter().find(|(_, y)| *y >= 0.9)?.0;
    Some((t90 - response[first].0) as f64 * period_s)
}

/// Overshoot beyond the target of `step`, relative to its size (≥ 0).
pub fn overshoot(series: &[(f64, f64)], step: Step) -> Option<f64> {
    let peak = normalised(series, step).map(|(_, y)| y).reduce(f64::max)?;
    Some((peak - 1.0).max(0.0))
}

/// Time from `step` to the end of the last tick outside its target ± 5 % of its size, s.
pub fn settle_time(series: &[(f64, f64)], step: Step, period_s: f64) -> Option<f64> {
    let outside = |y: f64| (y - 1.0).abs() > SETTLE_BAND;
    let samples: Vec<(usize, f64)> = normalised(series, step).collect();
    let (_, last) = *samples.last()?;
    if outside(last) {
        return None;
    }
    let settled_from = samples
        .iter()
        .rev()
        .find(|(_, y)| outside(*y))
        .map_or(step.tick, |(k, _)| k + 1);
    Some((settled_from - step.tick) as f64 * period_s)
}

/// Mean of (r − f)/r over `tail`, skipping r = 0.
pub fn steady_state_error_rel(tail: &[(f64, f64)]) -> Option<f64> {
    mean(
        tail.iter()
            .filter(|(r, _)| *r != 0.0)
            .map(|(r, f)| (r - f) / r),
    )
}

/// RMS of r − f over `window`, N.
pub fn rms_error(window: &[(f64, f64)]) -> Option<f64> {
    mean(window.iter().map(|(r, f)| (r - f).powi(2))).map(f64::sqrt)
}

/// Mean of the finite values, `None` without one.
fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values
        .filter(|v| v.is_finite())
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 0.01;

    /// Reference `r0` until tick `at`, then `r1`; measured given by `f(k)`.
    fn series(n: usize, at: usize, r0: f64, r1: f64, f: impl Fn(usize) -> f64) -> Vec<(f64, f64)> {
        (0..n)
            .map(|k| (if k < at { r0 } else { r1 }, f(k)))
            .collect()
    }

    #[test]
    fn a_ramp_rises_in_eighty_percent_of_its_length() {
        // 10 → 20 N at tick 100, the force ramps over 50 ticks: rise 40 ticks, no overshoot,
        // settles when it passes 19.5 N (tick 148), zero final error.
        let s = series(400, 100, 10.0, 20.0, |k| {
            10.0 + 10.0 * ((k as f64 - 100.0) / 50.0).clamp(0.0, 1.0)
        });
        let m = force_metrics(&s, T, Some(0.5));
        assert!((m.rise_time_s.expect("rise") - 0.40).abs() < 1e-9, "{m:?}");
        assert_eq!(m.overshoot_rel, Some(0.0));
        assert!(
            (m.settle_time_s.expect("settle") - 0.48).abs() < 1e-9,
            "{m:?}"
        );
        assert!(m.steady_state_error_rel.expect("sse").abs() < 1e-12);
        assert!((m.final_force_n.expect("final") - 20.0).abs() < 1e-12);
    }

    #[test]
    fn overshoot_and_settling_of_a_decaying_oscillation() {
        // 0 → 10 N at first contact (constant reference): f = 10(1 − e^{−3t} cos 20t).
        let s = series(300, 0, 10.0, 10.0, |k| {
            let t = k as f64 * T;
            10.0 * (1.0 - (-3.0 * t).exp() * (20.0 * t).cos())
        });
        let m = force_metrics(&s, T, Some(0.0));
        let peak = s.iter().map(|(_, f)| *f).fold(0.0, f64::max);
        let over = m.overshoot_rel.expect("overshoot");
        assert!(
            (over - (peak - 10.0) / 10.0).abs() < 1e-12 && over > 0.3,
            "{over}"
        );
        // Settled within ±0.5 N when e^{−3t} < 0.05 at the latest: t ≤ 1.0 s.
        let settle = m.settle_time_s.expect("settle");
        assert!(settle > 0.3 && settle <= 1.0, "{settle}");
        assert!(m.rise_time_s.expect("rise") < 0.1);
    }

    #[test]
    fn a_constant_offset_is_a_steady_state_error() {
        // Tracks 8 N of a 10 N reference: 20 % error, 2 N RMS, never settles or reaches 90 %.
        let s = series(200, 0, 10.0, 10.0, |k| if k < 20 { 0.0 } else { 8.0 });
        let m = force_metrics(&s, T, Some(0.2));
        assert!((m.steady_state_error_rel.expect("sse") - 0.2).abs() < 1e-12);
        assert!((m.rms_force_error_n.expect("rms") - 2.0).abs() < 1e-12);
        assert_eq!(m.rise_time_s, None);
        assert_eq!(m.settle_time_s, None);
        assert!((m.final_force_n.expect("final") - 8.0).abs() < 1e-12);
    }

    #[test]
    fn no_contact_or_no_samples_gives_nothing() {
        let s = series(100, 50, 10.0, 20.0, |_| 0.0);
        assert_eq!(force_metrics(&s, T, None), ForceMetrics::default());
        assert_eq!(force_metrics(&s, T, Some(5.0)), ForceMetrics::default());
        assert_eq!(force_metrics(&[], T, Some(0.0)), ForceMetrics::default());
        let nan = series(100, 0, 10.0, 10.0, |_| f64::NAN);
        let m = force_metrics(&nan, T, Some(0.0));
        assert_eq!((m.final_force_n, m.rise_time_s), (None, None));
    }

    #[test]
    fn finds_the_last_step_after_contact() {
        let s = series(100, 60, 10.0, 20.0, |_| 0.0);
        let step = last_step(&s, 10).expect("step");
        assert_eq!((step.tick, step.from, step.to), (60, 10.0, 20.0));
        // A step before contact does not count: the contact is the step.
        let step = last_step(&s, 70).expect("step");
        assert_eq!((step.tick, step.from, step.to), (70, 0.0, 20.0));
        // A ramp 10 → 20 N over ticks 30..40 is one step.
        let ramp: Vec<(f64, f64)> = (0..100)
            .map(|k| (10.0 + (k.clamp(29, 39) - 29) as f64, 0.0))
            .collect();
        let step = last_step(&ramp, 10).expect("step");
        assert_eq!((step.tick, step.from, step.to), (30, 10.0, 20.0));
    }

    #[test]
    fn the_final_tail_is_the_last_fifth_for_every_length() {
        for len in 0..200_000usize {
            assert_eq!(final_tail_start(len), len - len / 5, "{len}");
        }
    }

    #[test]
    fn final_error_is_the_mean_over_the_last_fifth() {
        // 10 samples: the last 2 count; a NaN measurement is skipped.
        let mut s = series(10, 0, 10.0, 10.0, |k| k as f64);
        assert_eq!(final_force_error_n(&s), Some(10.0 - 8.5));
        s[9].1 = f64::NAN;
        assert_eq!(final_force_error_n(&s), Some(2.0));
        assert_eq!(final_force_error_n(&s[..4]), None);
        assert_eq!(final_force_error_n(&[]), None);
    }
}
