//! The velocity-lag figures of `summary.json`: how far the controller's measured Cartesian
//! velocity lags the true one, and at which frequency the contact oscillates (Volpe & Khosla
//! §6.1, Fig. 7: "the delay of the velocity signal is about 0.01 seconds, or a 45° phase lag
//! for the 12 Hz oscillation").
//!
//! The analysis functions are pure functions on slices. [`VelocityProbe`] collects the window
//! they run on during the run, in buffers allocated before it starts.
//!
//! # What is estimated
//! - `velocity_lag_s`: the lag L ≥ 0 (0…[`MAX_LAG_S`]) that maximises the cross-correlation
//!   `r(L) = mean over k of m̃[k]·ṽ[k − L]` of the measured velocity m (the plugin channel of
//!   role `FL_ROLE_AXIS_VELOCITY`, e.g. `explicit_force`'s `ctl_MezXVel_m_s`) and the true one
//!   v (`true_tool_vel_m_s`), both linearly detrended,
//!   refined by a parabola through the peak and its neighbours.
//! - `oscillation_hz`: the peak of the periodogram of the linearly detrended true contact
//!   force, over 1.5 cycles per window … Nyquist (Goertzel evaluation on a 4× oversampled grid,
//!   parabolic refinement).
//! - `velocity_phase_deg` = 360 · lag · f.
//! - `velocity_lag_expected_s` = n·T/2: the group delay of the n-cycle difference
//!   (p(t) − p(t − nT))/(nT) of eq. 27 (it is the mean velocity over [t − nT, t], centred at
//!   t − nT/2). n is the effective window (see [`effective_window`]). The F/T sample age, the
//!   resolver quantisation and the compute latency do not shift the measured velocity against
//!   the true one in the log: both are taken at the same tick.
//! - `velocity_loop_delay_expected_s` = n·T/2 + T/2 + latency: the delay from the true velocity
//!   to the damping torque acting on the plant: the estimator, the zero-order hold of the
//!   command over the period (T/2 on average), and the scene's `latency_s` /
//!   `latency_fraction` (null for `latency_wall_time_scale`, which varies per tick).
//! - `velocity_lag_paper_s` = n·T: the paper's "three to five cycles" figure.
//!
//! The window: the ticks from the first true contact on, at most [`MAX_WINDOW_TICKS`].
//!
//! [`VelocityLagMetric`] is the [`Metric`]: it runs when the plugin declares a channel of role
//! `FL_ROLE_AXIS_VELOCITY` and the run has a tool link and an environment.

use crate::layout::Column;
use crate::metric::{Metric, MetricSetup, RowView, RunEnd};
use crate::summary::Summary;
use forcelab_model::{Dynamics, RobotModel};
use forcelab_scene::Scene;
use nalgebra::{DMatrix, Vector3};

/// Largest lag searched, s.
pub const MAX_LAG_S: f64 = 0.05;

/// Longest analysis window, ticks.
pub const MAX_WINDOW_TICKS: usize = 4096;

/// The lag (s, in 0…`max_lag_s`) at which `truth` delayed best matches `measured`, both
/// sampled every `period_s`; `None` for fewer than 3 lags' worth of samples, non-finite values
/// or a flat signal.
pub fn cross_correlation_lag(
    measured: &[f64],
    truth: &[f64],
    period_s: f64,
    max_lag_s: f64,
) -> Option<f64> {
    let n = measured.len().min(truth.len());
    let max_lag = ((max_lag_s / period_s).floor() as usize).min(n.saturating_sub(2) / 2);
    if max_lag < 1 || !all_finite(&measured[..n]) || !all_finite(&truth[..n]) {
        return None;
    }
    let (m, t) = (detrended(&measured[..n]), detrended(&truth[..n]));
    let r = |lag: i64| -> f64 {
        let pairs = (0..n as i64)
            .filter(|k| (0..n as i64).contains(&(k - lag)))
            .map(|k| m[k as usize] * t[(k - lag) as usize]);
        let count = n as f64 - lag.unsigned_abs() as f64;
        pairs.sum::<f64>() / count
    };
    let values: Vec<f64> = (-1..=max_lag as i64 + 1).map(r).collect();
    let (best, peak) =
        values[1..=max_lag + 1]
            .iter()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |a, (i, v)| if *v > a.1 { (i, *v) } else { a },
            );
    if peak <= 0.0 {
        return None;
    }
    let offset = parabolic_offset(values[best], values[best + 1], values[best + 2]);
    Some(((best as f64 + offset).clamp(0.0, max_lag as f64)) * period_s)
}

/// The dominant frequency (Hz) of `signal` sampled every `period_s`, after removing a linear
/// trend; `None` for fewer than 8 samples, non-finite values or a straight line.
pub fn dominant_frequency(signal: &[f64], period_s: f64) -> Option<f64> {
    let n = signal.len();
    if n < 8 || !all_finite(signal) {
        return None;
    }
    let x = detrended(signal);
    let span_s = n as f64 * period_s;
    let df = 0.25 / span_s;
    let (first, last) = (
        (1.5 / span_s / df).ceil() as usize,
        (0.5 / period_s / df) as usize,
    );
    if first + 2 > last {
        return None;
    }
    let power: Vec<f64> = (first - 1..=last)
        .map(|i| goertzel_power(&x, i as f64 * df * period_s))
        .collect();
    let (best, peak) = power[1..power.len() - 1]
        .iter()
        .enumerate()
        .fold((0, 0.0), |a, (i, p)| if *p > a.1 { (i, *p) } else { a });
    if peak <= 0.0 {
        return None;
    }
    let offset = parabolic_offset(power[best], power[best + 1], power[best + 2]);
    Some((first as f64 + best as f64 + offset) * df)
}

/// |Σ x_k e^{−2πi·c·k}|² for `cycles_per_sample` c (Goertzel recursion).
fn goertzel_power(x: &[f64], cycles_per_sample: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * cycles_per_sample;
    let coeff = 2.0 * w.cos();
    let (mut s1, mut s2) = (0.0, 0.0);
    for v in x {
        let s0 = v + coeff * s1 - s2;
        s2 = s1;
        s1 = s0;
    }
    s1 * s1 + s2 * s2 - coeff * s1 * s2
}

/// Offset in −0.5…0.5 of the vertex of the parabola through (−1, a), (0, b), (1, c).
fn parabolic_offset(a: f64, b: f64, c: f64) -> f64 {
    let denominator = a - 2.0 * b + c;
    if denominator.abs() < f64::MIN_POSITIVE || !denominator.is_finite() {
        0.0
    } else {
        (0.5 * (a - c) / denominator).clamp(-0.5, 0.5)
    }
}

fn all_finite(x: &[f64]) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// `x` minus its least-squares straight line.
fn detrended(x: &[f64]) -> Vec<f64> {
    let n = x.len() as f64;
    let mean_k = (n - 1.0) / 2.0;
    let mean_x = x.iter().sum::<f64>() / n;
    let (sxy, sxx) = x.iter().enumerate().fold((0.0, 0.0), |(sxy, sxx), (k, v)| {
        let dk = k as f64 - mean_k;
        (sxy + dk * (v - mean_x), sxx + dk * dk)
    });
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    x.iter()
        .enumerate()
        .map(|(k, v)| v - mean_x - slope * (k as f64 - mean_k))
        .collect()
}

/// The effective n of eq. 27 for a Cartesian velocity made of joint terms: the mean of the
/// joints' windows weighted by each joint's share `weights[j]` (e.g. the energy of its term
/// J_aj·q̇_j along the axis). Equal weights when they are all zero or not finite.
pub fn effective_window(windows: &[f64], weights: &[f64]) -> f64 {
    let total: f64 = weights.iter().sum();
    if !(total.is_finite() && total > 0.0) {
        return windows.iter().sum::<f64>() / windows.len().max(1) as f64;
    }
    windows.iter().zip(weights).map(|(n, w)| n * w).sum::<f64>() / total
}

/// The velocity-lag figures of `summary.json` (see the module docs for each).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VelocityLag {
    /// Estimated lag of the measured velocity, s.
    pub lag_s: Option<f64>,
    /// Dominant frequency of the true contact force, Hz.
    pub oscillation_hz: Option<f64>,
    /// 360 · lag · f, degrees.
    pub phase_deg: Option<f64>,
    /// Effective eq. 27 window n.
    pub window_n: f64,
    /// n·T/2, s.
    pub expected_s: f64,
    /// n·T/2 + T/2 + latency, s (`None` with a wall-time latency).
    pub loop_delay_expected_s: Option<f64>,
    /// n·T, s.
    pub paper_s: f64,
}

/// Collects the analysis window during a run: per tick from the first contact on, the
/// measured and true axis velocities, the true contact force, and each joint's term of the
/// true axis velocity. Allocation-free after [`VelocityProbe::new`].
pub struct VelocityProbe {
    model: RobotModel,
    dynamics: Dynamics,
    jacobian: DMatrix<f64>,
    tool_link: usize,
    measured: Vec<f64>,
    truth: Vec<f64>,
    force: Vec<f64>,
    joint_energy: Vec<f64>,
}

impl VelocityProbe {
    /// A probe for the tool link `tool_link` of `model` (the true model).
    pub fn new(model: &RobotModel, tool_link: usize) -> Self {
        Self {
            dynamics: Dynamics::new(model),
            jacobian: DMatrix::zeros(6, model.dof),
            joint_energy: vec![0.0; model.dof],
            model: model.clone(),
            tool_link,
            measured: Vec::with_capacity(MAX_WINDOW_TICKS),
            truth: Vec::with_capacity(MAX_WINDOW_TICKS),
            force: Vec::with_capacity(MAX_WINDOW_TICKS),
        }
    }

    /// Adds a tick: measured and true velocity along `axis` (the inward normal), true contact
    /// force, and the true joint positions and velocities. Ignored once the window is full.
    pub fn record(
        &mut self,
        sample: [f64; 3],
        axis: &Vector3<f64>,
        q_true: &[f64],
        qd_true: &[f64],
    ) {
        if self.measured.len() >= MAX_WINDOW_TICKS {
            return;
        }
        let [measured, _tool_truth, force] = sample;
        self.dynamics
            .jacobian(&self.model, q_true, self.tool_link, &mut self.jacobian);
        // The true counterpart of J(q)·q̇_est: J(q_true)·q̇_true along the axis, the velocity of
        // the tool point as the rigid arm carries it. The tool link's own velocity would add the
        // sensor's ~900 Hz ringing, aliased at the control rate, which is not what eq. 27 sees.
        let mut rigid = 0.0;
        for (j, (energy, qd)) in self.joint_energy.iter_mut().zip(qd_true).enumerate() {
            let along = axis.x * self.jacobian[(0, j)]
                + axis.y * self.jacobian[(1, j)]
                + axis.z * self.jacobian[(2, j)];
            *energy += (along * qd).powi(2);
            rigid += along * qd;
        }
        self.measured.push(measured);
        self.truth.push(rigid);
        self.force.push(force);
    }

    /// The figures, for per-joint eq. 27 windows `windows`, control period `period_s` and a
    /// compute latency `latency_s` (`None`: varies per tick).
    pub fn analyse(&self, windows: &[f64], period_s: f64, latency_s: Option<f64>) -> VelocityLag {
        let window_n = effective_window(windows, &self.joint_energy);
        let oscillation_hz = dominant_frequency(&self.force, period_s);
        // The lag at the contact oscillation frequency (the paper's figure); cross-correlation
        // only without one (its peak is ill-defined for broadband, bouncing motion).
        let lag_s = oscillation_hz
            .and_then(|f| phase_lag_at(&self.measured, &self.truth, period_s, f))
            .or_else(|| cross_correlation_lag(&self.measured, &self.truth, period_s, MAX_LAG_S));
        let expected_s = window_n * period_s / 2.0;
        VelocityLag {
            lag_s,
            oscillation_hz,
            phase_deg: lag_s.zip(oscillation_hz).map(|(l, f)| 360.0 * l * f),
            window_n,
            expected_s,
            loop_delay_expected_s: latency_s.map(|l| expected_s + period_s / 2.0 + l),
            paper_s: window_n * period_s,
        }
    }
}

/// How long `measured` lags `truth` at the frequency `f_hz`, s: the phase of their
/// cross-spectrum at f (single-bin DFT of the detrended signals) divided by 2πf, in [0, 1/f).
pub fn phase_lag_at(measured: &[f64], truth: &[f64], period_s: f64, f_hz: f64) -> Option<f64> {
    let n = measured.len().min(truth.len());
    if n < 8 || f_hz <= 0.0 || !all_finite(&measured[..n]) || !all_finite(&truth[..n]) {
        return None;
    }
    let (m, t) = (detrended(&measured[..n]), detrended(&truth[..n]));
    let w = 2.0 * std::f64::consts::PI * f_hz * period_s;
    let bin = |x: &[f64]| {
        x.iter().enumerate().fold((0.0, 0.0), |(re, im), (k, v)| {
            let a = w * k as f64;
            (re + v * a.cos(), im - v * a.sin())
        })
    };
    let ((mr, mi), (tr, ti)) = (bin(&m), bin(&t));
    // arg(T · conj(M)): positive when the measured signal comes later.
    let phase = (ti * mr - tr * mi).atan2(tr * mr + ti * mi);
    let phase = phase.rem_euclid(2.0 * std::f64::consts::PI);
    Some(phase / (2.0 * std::f64::consts::PI * f_hz))
}

/// The eq. 27 window of each of `n` joints for the velocity the controller measures: the host's
/// `[sensors.velocity] window` when the scene enables that service (the plugin then receives
/// `qd_est` and, as the header asks, uses it), else the windows the plugin declared
/// (`fl_instance_info.velocity_windows`), else 1; a short list has its last value repeated.
pub fn velocity_windows(declared: &[f64], scene: &Scene, n: usize) -> Vec<f64> {
    let given: Vec<f64> = match scene.sensors.velocity.as_ref() {
        Some(v) => v.windows.iter().map(|w| *w as f64).collect(),
        None => declared.to_vec(),
    };
    (0..n)
        .map(|i| given.get(i).or(given.last()).copied().unwrap_or(1.0))
        .collect()
}

/// The scene's compute latency as applied (whole physics steps), s; `None` for a wall-time
/// latency, which varies per tick.
pub fn scene_latency_s(scene: &Scene) -> Option<f64> {
    let timing = &scene.timing;
    timing
        .latency
        .applied_s(timing.physics_dt_s, timing.control_period_s)
}

/// The velocity-lag metric: feeds the [`VelocityProbe`] the rows from the first true contact
/// on and analyses its window at the end.
pub struct VelocityLagMetric {
    measured: Column,
    inward: Vector3<f64>,
    probe: VelocityProbe,
    windows: Vec<f64>,
    period_s: f64,
    latency_s: Option<f64>,
}

impl VelocityLagMetric {
    /// The metric, for a run with a tool link, an environment and a plugin channel of role
    /// `FL_ROLE_AXIS_VELOCITY`.
    pub fn for_run(setup: &MetricSetup<'_>) -> Option<Box<dyn Metric>> {
        let tool = setup.tool?;
        let measured = setup.plugin_column_with_role(forcelab_sdk::ChannelRole::AxisVelocity)?;
        Some(Box::new(Self {
            measured,
            inward: tool.inward,
            probe: VelocityProbe::new(setup.model, tool.link),
            windows: velocity_windows(setup.velocity_windows, setup.scene, setup.model.dof),
            period_s: setup.period_s(),
            latency_s: scene_latency_s(setup.scene),
        }))
    }
}

impl Metric for VelocityLagMetric {
    fn tick(&mut self, row: &RowView<'_>) {
        if row.first_contact_s().is_none() {
            return;
        }
        let sample = [
            row.value(self.measured),
            row.true_tool_velocity_m_s(),
            row.true_contact_force_n(),
        ];
        self.probe
            .record(sample, &self.inward, row.true_q(), row.true_qd());
    }

    fn finish(&self, end: &RunEnd<'_>, summary: &mut Summary) {
        if end.first_contact_s().is_none() {
            return;
        }
        let lag = self
            .probe
            .analyse(&self.windows, self.period_s, self.latency_s);
        summary.velocity_lag_s = lag.lag_s;
        summary.oscillation_hz = lag.oscillation_hz;
        summary.velocity_phase_deg = lag.phase_deg;
        summary.velocity_window_n = Some(lag.window_n);
        summary.velocity_lag_expected_s = Some(lag.expected_s);
        summary.velocity_loop_delay_expected_s = lag.loop_delay_expected_s;
        summary.velocity_lag_paper_s = Some(lag.paper_s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phase_lag_of_a_delayed_sine_is_its_delay() {
        let (period, f, delay) = (1.0 / 300.0, 12.0, 0.0101);
        let truth: Vec<f64> = (0..900)
            .map(|k| (2.0 * std::f64::consts::PI * f * k as f64 * period).sin())
            .collect();
        let measured: Vec<f64> = (0..900)
            .map(|k| (2.0 * std::f64::consts::PI * f * (k as f64 * period - delay)).sin())
            .collect();
        let lag = phase_lag_at(&measured, &truth, period, f).expect("lag");
        assert!((lag - delay).abs() < 2e-4, "{lag}");
    }
    use std::f64::consts::PI;

    fn sine(n: usize, period_s: f64, f_hz: f64, delay_s: f64) -> Vec<f64> {
        (0..n)
            .map(|k| (2.0 * PI * f_hz * (k as f64 * period_s - delay_s)).sin())
            .collect()
    }

    #[test]
    fn finds_a_fractional_lag_of_a_sine() {
        // 12 Hz at 300 Hz, the measured signal 10.5 ms behind: found to 0.3 ms (the parabola's
        // bias on a 3.3 ms grid).
        let t = 1.0 / 300.0;
        let truth = sine(600, t, 12.0, 0.0);
        let measured = sine(600, t, 12.0, 0.0105);
        let lag = cross_correlation_lag(&measured, &truth, t, MAX_LAG_S).expect("lag");
        assert!((lag - 0.0105).abs() < 3e-4, "{lag}");
        let zero = cross_correlation_lag(&truth, &truth, t, MAX_LAG_S).expect("lag");
        assert!(zero.abs() < 1e-3, "{zero}");
    }

    #[test]
    fn finds_the_lag_of_a_moving_average() {
        // The n-cycle difference of a position is the moving mean of its velocity: lag n·T/2
        // (n = 5 at 300 Hz: 8.33 ms), to 0.5 ms, on a decaying 15 Hz oscillation.
        let (t, n, f) = (1.0 / 300.0, 5, 15.0);
        let p: Vec<f64> = (0..900)
            .map(|k| {
                let s = k as f64 * t;
                (-s).exp() * (2.0 * PI * f * s).sin()
            })
            .collect();
        let v_true: Vec<f64> = (0..900)
            .map(|k| {
                let s = k as f64 * t;
                (-s).exp() * (2.0 * PI * f * (2.0 * PI * f * s).cos() - (2.0 * PI * f * s).sin())
            })
            .collect();
        let v_meas: Vec<f64> = (0..900)
            .map(|k| {
                if k < n {
                    0.0
                } else {
                    (p[k] - p[k - n]) / (n as f64 * t)
                }
            })
            .collect();
        let lag = cross_correlation_lag(&v_meas, &v_true, t, MAX_LAG_S).expect("lag");
        assert!((lag - n as f64 * t / 2.0).abs() < 5e-4, "{lag}");
    }

    #[test]
    fn rejects_what_it_cannot_analyse() {
        let t = 0.01;
        assert_eq!(
            cross_correlation_lag(&[1.0, 2.0], &[1.0, 2.0], t, 0.05),
            None
        );
        assert_eq!(cross_correlation_lag(&[0.0; 50], &[0.0; 50], t, 0.05), None);
        let mut bad = sine(50, t, 3.0, 0.0);
        bad[7] = f64::NAN;
        assert_eq!(cross_correlation_lag(&bad, &bad, t, 0.05), None);
        assert_eq!(dominant_frequency(&bad, t), None);
        let line: Vec<f64> = (0..100).map(|k| 3.0 + 0.5 * k as f64).collect();
        assert_eq!(dominant_frequency(&line, t), None);
    }

    #[test]
    fn finds_the_frequency_of_a_decaying_oscillation_on_a_trend() {
        // 12.3 Hz decaying at 3 /s on a 20 N step plus a ramp, 2 s at 300 Hz: to 0.05 Hz.
        let t = 1.0 / 300.0;
        let x: Vec<f64> = (0..600)
            .map(|k| {
                let s = k as f64 * t;
                20.0 + 4.0 * s + 5.0 * (-3.0 * s).exp() * (2.0 * PI * 12.3 * s).sin()
            })
            .collect();
        let f = dominant_frequency(&x, t).expect("frequency");
        assert!((f - 12.3).abs() < 0.05, "{f}");
    }

    #[test]
    fn weights_the_windows() {
        assert_eq!(effective_window(&[5.0, 5.0, 3.0], &[1.0, 1.0, 0.0]), 5.0);
        assert_eq!(effective_window(&[5.0, 3.0], &[1.0, 3.0]), 3.5);
        assert_eq!(effective_window(&[5.0, 3.0], &[0.0, 0.0]), 4.0);
    }
}
