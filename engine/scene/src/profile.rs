//! Reference profiles: their values over time and how they are read from a table.

use std::f64::consts::TAU;

use crate::ranges::{FREQUENCY_HZ, PHASE_RAD, REFERENCE_TIME_S, REFERENCE_VALUE};
use crate::reader::{number_text, Bounds, Field, Result, Table};

/// A scalar signal of time.
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    /// Always `value`.
    Constant {
        /// The value.
        value: f64,
    },
    /// `before` until `at_s`, `after` from `at_s` on.
    Step {
        /// Value before the step.
        before: f64,
        /// Value from the step on.
        after: f64,
        /// Step time, s.
        at_s: f64,
    },
    /// `from` until `start_s`, linear to `to` at `end_s`, then `to`.
    Ramp {
        /// Value up to `start_s`.
        from: f64,
        /// Value from `end_s` on.
        to: f64,
        /// Ramp start, s.
        start_s: f64,
        /// Ramp end, s (> `start_s`).
        end_s: f64,
    },
    /// Piecewise-linear through `(t_s, value)` points (strictly increasing t), holding the end values.
    Table {
        /// The points, at least one.
        points: Vec<(f64, f64)>,
    },
    /// `offset + amplitude · sin(2π · frequency_hz · t + phase_rad)`.
    Sine {
        /// Mean value.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Frequency, Hz (≥ 0).
        frequency_hz: f64,
        /// Phase at t = 0, rad.
        phase_rad: f64,
    },
}

impl Profile {
    /// The profile's value at time `t_s` (seconds from the start of the scene).
    pub fn value_at(&self, t_s: f64) -> f64 {
        match self {
            Profile::Constant { value } => *value,
            Profile::Step {
                before,
                after,
                at_s,
            } => {
                if t_s < *at_s {
                    *before
                } else {
                    *after
                }
            }
            Profile::Ramp {
                from,
                to,
                start_s,
                end_s,
            } => lerp((*start_s, *from), (*end_s, *to), t_s),
            Profile::Table { points } => table_value(points, t_s),
            Profile::Sine {
                offset,
                amplitude,
                frequency_hz,
                phase_rad,
            } => offset + amplitude * (TAU * frequency_hz * t_s + phase_rad).sin(),
        }
    }
}

/// Linear interpolation between `a` and `b`, holding `a.1` before `a.0` and `b.1` after `b.0`.
fn lerp(a: (f64, f64), b: (f64, f64), t: f64) -> f64 {
    if t <= a.0 {
        a.1
    } else if t >= b.0 {
        b.1
    } else {
        a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
    }
}

/// Piecewise-linear value of `points` at `t`, holding the end values.
fn table_value(points: &[(f64, f64)], t: f64) -> f64 {
    let after = points.partition_point(|p| p.0 <= t);
    let before = after.checked_sub(1).and_then(|i| points.get(i));
    match (before, points.get(after)) {
        (Some(a), Some(b)) => lerp(*a, *b, t),
        (Some(a), None) => a.1,
        (None, Some(b)) => b.1,
        (None, None) => 0.0,
    }
}

/// The profile kinds as written in scene files.
const KINDS: &str = "constant, step, ramp, table, sine";

/// Reads `profile = "…"` and that profile's keys from `table`.
///
/// In a `set_reference` event, `event_at_s` is the event's time: the event's `at_s` key is then
/// also the time of a `step` profile (the two would otherwise share one key).
pub(crate) fn read_profile(table: &mut Table<'_>, event_at_s: Option<f64>) -> Result<Profile> {
    let kind_field = table.req("profile")?;
    let number = |t: &mut Table<'_>, key| t.req(key)?.number_in(REFERENCE_VALUE);
    let time = |t: &mut Table<'_>, key| t.req(key)?.number_in(REFERENCE_TIME_S);
    match kind_field.text()? {
        "constant" => Ok(Profile::Constant {
            value: number(table, "value")?,
        }),
        "step" => Ok(Profile::Step {
            before: number(table, "before")?,
            after: number(table, "after")?,
            at_s: match event_at_s {
                Some(at_s) => at_s,
                None => time(table, "at_s")?,
            },
        }),
        "ramp" => read_ramp(table),
        "table" => Ok(Profile::Table {
            points: read_points(&table.req("points")?)?,
        }),
        "sine" => Ok(Profile::Sine {
            offset: number(table, "offset")?,
            amplitude: number(table, "amplitude")?,
            frequency_hz: table.req("frequency_hz")?.number_in(FREQUENCY_HZ)?,
            phase_rad: table.number_in_or("phase_rad", PHASE_RAD, 0.0)?,
        }),
        other => Err(kind_field.error(format!(
            "unknown profile `{}`; expected one of {KINDS}",
            crate::error::quote(other)
        ))),
    }
}

fn read_ramp(table: &mut Table<'_>) -> Result<Profile> {
    let from = table.req("from")?.number_in(REFERENCE_VALUE)?;
    let to = table.req("to")?.number_in(REFERENCE_VALUE)?;
    let start_s = table.req("start_s")?.number_in(REFERENCE_TIME_S)?;
    let end_field = table.req("end_s")?;
    let end_s = end_field.number_in(REFERENCE_TIME_S)?;
    if end_s <= start_s {
        return Err(end_field.error(format!(
            "{end_s} is out of range: must be > start_s = {start_s}"
        )));
    }
    Ok(Profile::Ramp {
        from,
        to,
        start_s,
        end_s,
    })
}

/// `[[t, v], …]` with at least one point, t ≥ 0 and strictly increasing (t within
/// [`REFERENCE_TIME_S`], v within [`REFERENCE_VALUE`]).
fn read_points(field: &Field<'_>) -> Result<Vec<(f64, f64)>> {
    let items = field.items()?;
    if items.is_empty() {
        return Err(field.error("a table profile needs at least one [t, value] point"));
    }
    let mut points: Vec<(f64, f64)> = Vec::with_capacity(items.len());
    for item in &items {
        let [t, v] = item.fixed::<2>(Bounds::ANY)?;
        match points.last() {
            _ if t < 0.0 => return Err(item.error(format!("t = {t} must be ≥ 0"))),
            _ if !REFERENCE_TIME_S.contains(t) => {
                return Err(item.error(format!(
                    "t = {} is out of range: {}",
                    number_text(t),
                    REFERENCE_TIME_S.describe()
                )))
            }
            _ if !REFERENCE_VALUE.contains(v) => {
                return Err(item.error(format!(
                    "value {} is out of range: {}",
                    number_text(v),
                    REFERENCE_VALUE.describe()
                )))
            }
            Some(&(prev, _)) if t <= prev => {
                return Err(item.error(format!(
                    "t = {t} must be greater than the previous point's t = {prev}"
                )))
            }
            _ => points.push((t, v)),
        }
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn constant_is_constant() {
        let p = Profile::Constant { value: 2.5 };
        assert_eq!(p.value_at(0.0), 2.5);
        assert_eq!(p.value_at(100.0), 2.5);
    }

    #[test]
    fn step_switches_at_its_time() {
        let p = Profile::Step {
            before: 1.0,
            after: 3.0,
            at_s: 0.5,
        };
        assert_eq!(p.value_at(0.0), 1.0);
        assert_eq!(p.value_at(0.4999), 1.0);
        assert_eq!(p.value_at(0.5), 3.0);
        assert_eq!(p.value_at(9.0), 3.0);
    }

    #[test]
    fn ramp_holds_and_interpolates() {
        let p = Profile::Ramp {
            from: 0.35,
            to: 0.40,
            start_s: 0.2,
            end_s: 1.0,
        };
        assert_eq!(p.value_at(0.0), 0.35);
        assert_eq!(p.value_at(0.2), 0.35);
        assert!(close(p.value_at(0.6), 0.375));
        assert!(close(p.value_at(0.4), 0.3625));
        assert_eq!(p.value_at(1.0), 0.40);
        assert_eq!(p.value_at(5.0), 0.40);
    }

    #[test]
    fn table_interpolates_and_holds_ends() {
        let p = Profile::Table {
            points: vec![(1.0, 10.0), (2.0, 20.0), (4.0, 0.0)],
        };
        assert_eq!(p.value_at(0.0), 10.0);
        assert_eq!(p.value_at(1.0), 10.0);
        assert!(close(p.value_at(1.5), 15.0));
        assert_eq!(p.value_at(2.0), 20.0);
        assert!(close(p.value_at(3.0), 10.0));
        assert_eq!(p.value_at(4.0), 0.0);
        assert_eq!(p.value_at(10.0), 0.0);
        let single = Profile::Table {
            points: vec![(1.0, 7.0)],
        };
        assert_eq!(single.value_at(0.0), 7.0);
        assert_eq!(single.value_at(2.0), 7.0);
    }

    #[test]
    fn sine_has_offset_amplitude_frequency_phase() {
        let p = Profile::Sine {
            offset: 1.0,
            amplitude: 2.0,
            frequency_hz: 0.5,
            phase_rad: 0.0,
        };
        assert!(close(p.value_at(0.0), 1.0));
        assert!(close(p.value_at(0.5), 3.0)); // quarter period
        assert!(close(p.value_at(1.5), -1.0));
        let shifted = Profile::Sine {
            offset: 1.0,
            amplitude: 2.0,
            frequency_hz: 0.5,
            phase_rad: std::f64::consts::FRAC_PI_2,
        };
        assert!(close(shifted.value_at(0.0), 3.0));
    }
}
