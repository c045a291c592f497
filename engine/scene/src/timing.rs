//! `[timing]`: the control rate and a physics step that divides its period.

use crate::model::Timing;
use crate::reader::{Bounds, Field, Result, Table};

/// The largest default physics step, s.
const MAX_DEFAULT_DT_S: f64 = 1e-4;
/// Relative tolerance on `T / dt` being an integer.
const RATIO_TOLERANCE: f64 = 1e-9;
/// Most physics steps per control tick accepted.
const MAX_STEPS_PER_TICK: f64 = 1e6;

/// Reads and checks `[timing]`.
pub(crate) fn read_timing(mut table: Table<'_>) -> Result<Timing> {
    let control_rate_hz = table
        .req("control_rate_hz")?
        .number_in(Bounds::POSITIVE.at_most(1e5))?;
    let control_period_s = 1.0 / control_rate_hz;
    let steps = match table.opt("physics_dt_s") {
        Some(field) => steps_for_dt(&field, control_period_s)?,
        None => default_steps(control_period_s),
    };
    let latency = crate::realism::read_latency(&mut table, control_period_s)?;
    table.finish()?;
    Ok(Timing {
        control_rate_hz,
        control_period_s,
        physics_dt_s: control_period_s / f64::from(steps),
        steps_per_tick: steps,
        latency,
    })
}

/// Steps of the largest dt ≤ 1e-4 s that divides `period_s`.
pub(crate) fn default_steps(period_s: f64) -> u32 {
    let n = (period_s / MAX_DEFAULT_DT_S - RATIO_TOLERANCE)
        .ceil()
        .max(1.0);
    // period_s ≥ 1e-5 s (rate ≤ 1e5 Hz) keeps this small; the cast saturates regardless.
    n as u32
}

/// Steps per tick for the given `physics_dt_s`, which must divide `period_s`.
fn steps_for_dt(field: &Field<'_>, period_s: f64) -> Result<u32> {
    let dt = field.number_in(Bounds::POSITIVE.at_most(period_s))?;
    let ratio = period_s / dt;
    let steps = ratio.round();
    if steps > MAX_STEPS_PER_TICK {
        return Err(field.error(format!(
            "{dt} s is too small: T/dt = {ratio} exceeds {MAX_STEPS_PER_TICK} steps per control period"
        )));
    }
    if (ratio - steps).abs() > RATIO_TOLERANCE * ratio {
        let nearest = period_s / steps.max(1.0);
        return Err(field.error(format!(
            "{dt} s does not divide the control period T = {period_s} s (T/dt = {ratio}); \
             nearest valid physics_dt_s = T/{steps} = {nearest:e} s"
        )));
    }
    Ok(steps as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_dt_for_300_hz_is_34_steps() {
        let n = default_steps(1.0 / 300.0);
        assert_eq!(n, 34);
        let dt = 1.0 / 300.0 / f64::from(n);
        assert!((dt - 98.0392e-6).abs() < 1e-10, "{dt}");
    }

    #[test]
    fn default_dt_for_1000_hz_is_10_steps() {
        assert_eq!(default_steps(1e-3), 10);
    }

    #[test]
    fn default_dt_for_fast_rates_is_one_step() {
        assert_eq!(default_steps(1e-4), 1);
        assert_eq!(default_steps(1e-5), 1);
    }
}
