//! The delay between computing a command at a control tick and applying it to the plant
//! (Fig. 4: the MC3200 computes, the 68020 transfers, the 320s apply).

use crate::bounds::Bounds;
use crate::error::{non_negative, positive, DeviceError};

/// Device name in errors.
const DEVICE: &str = "latency";
/// Tolerance, in steps, for rounding ties upward despite floating-point error.
const ROUND_EPS: f64 = 1e-9;

/// When the command computed at a tick is applied (the latency keys of a scene's `[timing]`,
/// at most one of them); `Default` is at once.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum LatencySpec {
    /// At once (no latency key).
    #[default]
    None,
    /// `latency_s`: a fixed time, s, 0…T.
    Fixed {
        /// Latency, s.
        seconds: f64,
    },
    /// `latency_fraction`: a fraction of the control period, 0…1.
    FractionOfPeriod {
        /// Fraction of the period (1 = one full period).
        fraction: f64,
    },
    /// `latency_wall_time_scale`: the controller's measured wall time per tick, times `scale`
    /// (≥ 0), capped at one period.
    MeasuredWallTime {
        /// Scale on the measured time (processor speed ratio).
        scale: f64,
    },
}

impl LatencySpec {
    /// Checks the value against its range for control period `period_s`; the parameter named
    /// in an error is the scene key.
    pub fn validate(&self, period_s: f64) -> Result<(), DeviceError> {
        match *self {
            Self::None => Ok(()),
            Self::Fixed { seconds } => Bounds::NON_NEGATIVE
                .at_most(period_s)
                .check(DEVICE, "latency_s", seconds)
                .map(drop),
            Self::FractionOfPeriod { fraction } => Bounds::UNIT
                .check(DEVICE, "latency_fraction", fraction)
                .map(drop),
            Self::MeasuredWallTime { scale } => Bounds::NON_NEGATIVE
                .at_most(1e6)
                .check(DEVICE, "latency_wall_time_scale", scale)
                .map(drop),
        }
    }

    /// The latency in physics steps of `dt_s`: the nearest whole number of steps to the latency
    /// time, ties (to within 1e-9 step) rounded up; 0 for [`LatencySpec::None`].
    pub fn steps(
        &self,
        dt_s: f64,
        period_s: f64,
        measured_wall_s: f64,
    ) -> Result<usize, DeviceError> {
        positive(DEVICE, "dt_s", dt_s)?;
        let seconds = match *self {
            Self::None => 0.0,
            Self::Fixed { seconds } => non_negative(DEVICE, "latency_s", seconds)?,
            Self::FractionOfPeriod { fraction } => {
                non_negative(DEVICE, "latency_fraction", fraction)?
                    * positive(DEVICE, "period_s", period_s)?
            }
            Self::MeasuredWallTime { scale } => {
                non_negative(DEVICE, "latency_wall_time_scale", scale)?
                    * non_negative(DEVICE, "measured_wall_s", measured_wall_s)?
            }
        };
        Ok((seconds / dt_s + 0.5 + ROUND_EPS).floor() as usize)
    }

    /// The latency a command actually waits, s (whole physics steps of `dt_s`); `None` for a
    /// wall-time latency, which varies per tick.
    pub fn applied_s(&self, dt_s: f64, period_s: f64) -> Option<f64> {
        match self {
            Self::MeasuredWallTime { .. } => None,
            fixed => fixed
                .steps(dt_s, period_s, 0.0)
                .ok()
                .map(|steps| steps as f64 * dt_s),
        }
    }

    /// The most steps a command can wait: the fixed latency, or one period (`steps_per_tick`)
    /// for a wall-time latency, which is capped there.
    pub fn max_steps(
        &self,
        dt_s: f64,
        period_s: f64,
        steps_per_tick: u32,
    ) -> Result<usize, DeviceError> {
        match self {
            Self::MeasuredWallTime { .. } => Ok(steps_per_tick as usize),
            fixed => fixed.steps(dt_s, period_s, 0.0),
        }
    }
}

/// Holds commands until their apply step: a command pushed at step k is applied from step
/// k + L on, with zero-order hold until the next one; zeros before the first.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandDelay {
    n: usize,
    latency: u64,
    /// Ring of pending commands, `capacity` slots of `n` values.
    pending: Vec<f64>,
    /// Apply step of each ring slot.
    due: Vec<u64>,
    head: usize,
    len: usize,
    applied: Vec<f64>,
}

impl CommandDelay {
    /// A delay of `latency_steps` for `n_joints` commands; room for latency + 1 pending pushes
    /// (one push per step at most, with [`CommandDelay::current`] called every step).
    pub fn new(n_joints: usize, latency_steps: usize) -> Self {
        let capacity = latency_steps + 1;
        Self {
            n: n_joints,
            latency: latency_steps as u64,
            pending: vec![0.0; capacity * n_joints],
            due: vec![0; capacity],
            head: 0,
            len: 0,
            applied: vec![0.0; n_joints],
        }
    }

    /// The latency, steps.
    pub fn latency_steps(&self) -> usize {
        self.latency as usize
    }

    /// Queues `commands` computed at step `step_index`, to apply from `step_index + L`.
    pub fn push(&mut self, step_index: u64, commands: &[f64]) -> Result<(), DeviceError> {
        self.push_delayed(step_index, self.latency, commands)
    }

    /// Queues `commands` computed at step `step_index` with this push's own latency (steps, at
    /// most the constructed one): for a latency measured tick by tick.
    pub fn push_delayed(
        &mut self,
        step_index: u64,
        latency_steps: u64,
        commands: &[f64],
    ) -> Result<(), DeviceError> {
        if commands.len() != self.n {
            return Err(DeviceError::LengthMismatch {
                what: "command delay push",
                expected: self.n,
                got: commands.len(),
            });
        }
        let capacity = self.due.len();
        if self.len == capacity {
            return Err(DeviceError::QueueFull {
                pending: self.len,
                capacity,
                step: step_index,
            });
        }
        let slot = (self.head + self.len) % capacity;
        self.pending[slot * self.n..(slot + 1) * self.n].copy_from_slice(commands);
        self.due[slot] = step_index + latency_steps.min(self.latency);
        self.len += 1;
        Ok(())
    }

    /// The commands in force at `step_index` (non-decreasing between calls): the most recent
    /// push whose apply step has come, held; zeros before any.
    pub fn current(&mut self, step_index: u64) -> &[f64] {
        let capacity = self.due.len();
        while self.len > 0 && self.due[self.head] <= step_index {
            let h = self.head;
            self.applied
                .copy_from_slice(&self.pending[h * self.n..(h + 1) * self.n]);
            self.head = (h + 1) % capacity;
            self.len -= 1;
        }
        &self.applied
    }

    /// Drops every pending command and returns to zeros.
    pub fn reset(&mut self) {
        self.len = 0;
        self.head = 0;
        self.applied.fill(0.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn command_appears_exactly_at_the_stated_step() {
        let mut d = CommandDelay::new(2, 3);
        d.push(10, &[1.0, 2.0]).expect("room");
        for s in 10..13 {
            assert_eq!(d.current(s), &[0.0, 0.0], "step {s}");
        }
        assert_eq!(d.current(13), &[1.0, 2.0]);
        assert_eq!(d.current(20), &[1.0, 2.0], "held");
    }

    #[test]
    fn pushes_every_step_fit_and_keep_order() {
        let mut d = CommandDelay::new(1, 2);
        for s in 0..50u64 {
            d.push(s, &[s as f64]).expect("room");
            let expect = if s >= 2 { (s - 2) as f64 } else { 0.0 };
            assert_eq!(d.current(s), &[expect]);
        }
    }

    #[test]
    fn zero_latency_applies_at_once_and_errors_are_reported() {
        let mut d = CommandDelay::new(1, 0);
        d.push(5, &[3.0]).expect("room");
        assert_eq!(d.current(5), &[3.0]);
        assert!(matches!(
            d.push(6, &[1.0, 2.0]),
            Err(DeviceError::LengthMismatch { .. })
        ));
        d.push(6, &[1.0]).expect("room");
        assert!(matches!(
            d.push(6, &[1.0]),
            Err(DeviceError::QueueFull { .. })
        ));
    }

    #[test]
    fn spec_rounds_to_the_nearest_step() {
        let dt = 1e-3;
        let fixed = |s| {
            LatencySpec::Fixed { seconds: s }
                .steps(dt, 0.0, 0.0)
                .expect("valid")
        };
        assert_eq!(fixed(0.0), 0);
        assert_eq!(fixed(0.0014), 1);
        assert_eq!(fixed(0.0015), 2, "ties go up");
        assert_eq!(fixed(0.0016), 2);
        let frac = LatencySpec::FractionOfPeriod { fraction: 0.5 };
        assert_eq!(
            frac.steps(1.0 / 3000.0, 1.0 / 300.0, 0.0).expect("valid"),
            5
        );
        let wall = LatencySpec::MeasuredWallTime { scale: 100.0 };
        assert_eq!(wall.steps(1e-4, 0.0, 2.6e-6).expect("valid"), 3);
        let err = LatencySpec::Fixed { seconds: -1.0 }.steps(dt, 0.0, 0.0);
        assert!(err
            .expect_err("negative")
            .to_string()
            .contains("latency_s = -1"));
    }
}
