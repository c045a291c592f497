//! `[timing]`: the control rate and a physics step that divides its period.

use forcelab_plant::{
    ImpactSubsteps, SpringIntegration, DEFAULT_SOLVER_ITERATIONS, DEFAULT_SUBSTEPS,
};

use crate::model::{Coriolis, Timing};
use crate::ranges::{
    CONTROL_RATE_HZ, IMPACT_WINDOW_S, MAX_PHYSICS_STEPS, MIN_PHYSICS_DT_S, SOLVER_ITERATIONS,
    SUBSTEPS,
};
use crate::reader::{number_text, Bounds, Field, Result, Table};

/// The largest default physics step, s.
const MAX_DEFAULT_DT_S: f64 = 1e-4;
/// Relative tolerance on `T / dt` being an integer.
const RATIO_TOLERANCE: f64 = 1e-9;
/// Most physics steps per control tick accepted.
const MAX_STEPS_PER_TICK: f64 = 1e6;

/// `timing.substeps`: a whole number in [`SUBSTEPS`], default the plant's
/// [`DEFAULT_SUBSTEPS`].
fn read_substeps(table: &mut Table<'_>) -> Result<usize> {
    read_count(
        table,
        "substeps",
        SUBSTEPS,
        DEFAULT_SUBSTEPS,
        "Rapier substeps per physics step",
    )
}

/// `timing.solver_iterations`: a whole number in [`SOLVER_ITERATIONS`], default the plant's
/// [`DEFAULT_SOLVER_ITERATIONS`].
fn read_solver_iterations(table: &mut Table<'_>) -> Result<usize> {
    read_count(
        table,
        "solver_iterations",
        SOLVER_ITERATIONS,
        DEFAULT_SOLVER_ITERATIONS,
        "constraint-solver iterations per substep",
    )
}

/// `timing.impact_substeps` (a whole number in [`SUBSTEPS`]) with `timing.impact_window_s` (in
/// [`IMPACT_WINDOW_S`], default [`ImpactSubsteps::DEFAULT_WINDOW_S`]); `None` without the
/// first, and the second alone is an error.
fn read_impact(table: &mut Table<'_>) -> Result<Option<ImpactSubsteps>> {
    let Some(field) = table.opt("impact_substeps") else {
        return match table.opt("impact_window_s") {
            Some(window) => Err(window.error(
                "impact_window_s is used only with impact_substeps (the substeps of the steps \
                 around an impact)",
            )),
            None => Ok(None),
        };
    };
    let n = field.u64()?;
    let (lo, hi) = SUBSTEPS;
    if !(lo..=hi).contains(&n) {
        return Err(field.error(format!(
            "{n} impact_substeps: must be a whole number from {lo} to {hi} (the substeps of the \
             steps around an impact; off when absent)"
        )));
    }
    let window_s = table.number_in_or(
        "impact_window_s",
        IMPACT_WINDOW_S,
        ImpactSubsteps::DEFAULT_WINDOW_S,
    )?;
    Ok(Some(ImpactSubsteps {
        // `hi` fits a usize.
        substeps: n as usize,
        window_s,
    }))
}

/// An optional whole number `key` in `lo..=hi`, `default` when absent; `what` names it in the
/// error.
fn read_count(
    table: &mut Table<'_>,
    key: &'static str,
    (lo, hi): (u64, u64),
    default: usize,
    what: &str,
) -> Result<usize> {
    let Some(field) = table.opt(key) else {
        return Ok(default);
    };
    let n = field.u64()?;
    if !(lo..=hi).contains(&n) {
        return Err(field.error(format!(
            "{n} {key}: must be a whole number from {lo} to {hi} ({what}; default {default})"
        )));
    }
    // `hi` fits a usize.
    Ok(n as usize)
}

/// One of two named treatments at `key` (`what` in the error): `(default, other)`, each with
/// its scene-file spelling; the default when the key is absent.
fn read_treatment<T: Copy>(
    table: &mut Table<'_>,
    key: &'static str,
    what: &str,
    (default, others): ((&str, T), &[(&str, T)]),
) -> Result<T> {
    let Some(field) = table.opt(key) else {
        return Ok(default.1);
    };
    let name = field.text()?;
    if let Some((_, value)) = std::iter::once(&default)
        .chain(others)
        .find(|(spelling, _)| *spelling == name)
    {
        return Ok(*value);
    }
    let mut expected = format!("\"{}\" (the default)", default.0);
    for (i, (spelling, _)) in others.iter().enumerate() {
        let joint = if i + 1 == others.len() { " or" } else { "," };
        expected.push_str(&format!("{joint} \"{spelling}\""));
    }
    Err(field.error(format!(
        "unknown {what} `{}`; expected {expected}",
        crate::error::quote(name)
    )))
}

/// Reads and checks `[timing]` for a scene of `duration_s` (read from `duration`): at least
/// one control period long, and at most [`MAX_PHYSICS_STEPS`] physics steps.
pub(crate) fn read_timing(
    mut table: Table<'_>,
    duration: &Field<'_>,
    duration_s: f64,
) -> Result<Timing> {
    let rate_field = table.req("control_rate_hz")?;
    let control_rate_hz = rate_field.number_in(CONTROL_RATE_HZ)?;
    let control_period_s = 1.0 / control_rate_hz;
    let ticks = tick_count(duration_s, control_period_s);
    if duration_s / control_period_s < 1.0 - RATIO_TOLERANCE {
        return Err(duration.error(format!(
            "{} s is shorter than one control period (1/control_rate_hz = {} s): the run would \
             have no control tick; make duration_s at least {} s",
            number_text(duration_s),
            number_text(control_period_s),
            number_text(control_period_s)
        )));
    }
    let dt_field = table.opt("physics_dt_s");
    let steps = match &dt_field {
        Some(field) => steps_for_dt(field, control_period_s)?,
        None => default_steps(control_period_s),
    };
    let total = ticks.saturating_mul(u64::from(steps));
    if total > MAX_PHYSICS_STEPS {
        let at = dt_field.as_ref().unwrap_or(&rate_field);
        return Err(at.error(format!(
            "the run would take {total} physics steps ({ticks} control ticks of {steps}), more \
             than the {MAX_PHYSICS_STEPS} a run may take: shorten duration_s or lengthen the \
             physics step"
        )));
    }
    let substeps = read_substeps(&mut table)?;
    let impact = read_impact(&mut table)?;
    let solver_iterations = read_solver_iterations(&mut table)?;
    let coriolis = read_treatment(
        &mut table,
        "coriolis",
        "coriolis treatment",
        (
            (Coriolis::Explicit.name(), Coriolis::Explicit),
            &[
                (Coriolis::Midpoint.name(), Coriolis::Midpoint),
                (Coriolis::SemiImplicit.name(), Coriolis::SemiImplicit),
            ],
        ),
    )?;
    let springs = read_treatment(
        &mut table,
        "springs",
        "spring treatment",
        (
            (SpringIntegration::Auto.name(), SpringIntegration::Auto),
            &[(
                SpringIntegration::Implicit.name(),
                SpringIntegration::Implicit,
            )],
        ),
    )?;
    let latency = crate::realism::read_latency(&mut table, control_period_s)?;
    table.finish()?;
    Ok(Timing {
        control_rate_hz,
        control_period_s,
        physics_dt_s: control_period_s / f64::from(steps),
        steps_per_tick: steps,
        substeps,
        impact,
        solver_iterations,
        coriolis,
        springs,
        latency,
    })
}

/// Control ticks of a run of `duration_s` at `period_s`: tick k at k·T for every k·T before
/// the end (to within 1e-9 of a period), the same count as the runtime's loop.
pub fn tick_count(duration_s: f64, period_s: f64) -> u64 {
    let ratio = duration_s / period_s;
    // ratio ≤ 3600 s × 1e5 Hz: the cast is exact.
    (ratio - RATIO_TOLERANCE).ceil().max(0.0) as u64
}

/// Steps of the largest dt ≤ 1e-4 s that divides `period_s`.
pub(crate) fn default_steps(period_s: f64) -> u32 {
    let n = (period_s / MAX_DEFAULT_DT_S - RATIO_TOLERANCE)
        .ceil()
        .max(1.0);
    // 1e-5 s ≤ period_s ≤ 1 s (rate 1 Hz … 100 kHz) keeps this ≤ 10 000.
    n as u32
}

/// Steps per tick for the given `physics_dt_s`, which must divide `period_s`.
fn steps_for_dt(field: &Field<'_>, period_s: f64) -> Result<u32> {
    let dt = field.number_in(Bounds::between(MIN_PHYSICS_DT_S, period_s))?;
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
