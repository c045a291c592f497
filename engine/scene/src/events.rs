//! `[references.NAME]` channels and `[[events]]`.

use crate::error::quote;
use crate::model::{Event, EventAction, Reference};
use crate::profile::read_profile;
use crate::reader::{Bounds, Field, Result, Table};
use crate::sections::{damping, hardening, preset, stiffness};

/// Reads `[references]`: one table per channel, sorted by name.
pub(crate) fn read_references(field: &Field<'_>) -> Result<Vec<Reference>> {
    let mut references = field
        .table()?
        .entries()
        .into_iter()
        .map(|(key, value)| read_reference(key, &value))
        .collect::<Result<Vec<_>>>()?;
    references.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(references)
}

/// Whether `name` is a valid channel name, `[A-Za-z0-9_]+`.
fn is_channel_name(name: &str) -> bool {
    !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn read_reference(name: &str, field: &Field<'_>) -> Result<Reference> {
    if !is_channel_name(name) {
        return Err(field.error(format!(
            "invalid reference name `{}`: use letters, digits and `_` only",
            quote(name)
        )));
    }
    let mut table = field.table()?;
    let profile = read_profile(&mut table, None)?;
    table.finish()?;
    Ok(Reference {
        name: name.to_string(),
        profile,
    })
}

/// What events are checked against.
pub(crate) struct EventRules<'r> {
    /// Events must happen within [0, duration_s].
    pub duration_s: f64,
    /// Environment events need an `[environment]`.
    pub has_environment: bool,
    /// `set_reference` must name one of these.
    pub references: &'r [Reference],
    /// `set_object_motion` must name a `moving` one of these.
    pub objects: &'r [crate::ObjectSpec],
}

/// Reads `[[events]]`, sorted by time (stable).
pub(crate) fn read_events(field: &Field<'_>, rules: &EventRules<'_>) -> Result<Vec<Event>> {
    let mut events = field
        .items()?
        .iter()
        .map(|item| read_event(item, rules))
        .collect::<Result<Vec<_>>>()?;
    events.sort_by(|a, b| a.at_s.total_cmp(&b.at_s));
    Ok(events)
}

/// The actions as written in scene files.
const ACTIONS: &str = "move_surface, set_environment, set_object_motion, set_reference";

fn read_event(item: &Field<'_>, rules: &EventRules<'_>) -> Result<Event> {
    let mut t = item.table()?;
    let at_s = t
        .req("at_s")?
        .number_in(Bounds::NON_NEGATIVE.at_most(rules.duration_s))?;
    let action_field = t.req("action")?;
    let action = match action_field.text()? {
        "move_surface" => {
            require_environment(&action_field, rules)?;
            EventAction::MoveSurface {
                delta_m: t.req("delta_m")?.number_in(crate::ranges::OFFSET_M)?,
            }
        }
        "set_environment" => {
            require_environment(&action_field, rules)?;
            read_set_environment(&mut t, &action_field)?
        }
        "set_reference" => read_set_reference(&mut t, at_s, rules)?,
        "set_object_motion" => read_set_object_motion(&mut t, &action_field, rules)?,
        other => {
            return Err(action_field.error(format!(
                "unknown action `{}`; expected one of {ACTIONS}",
                quote(other)
            )))
        }
    };
    t.finish()?;
    Ok(Event { at_s, action })
}

/// `set_object_motion`: `object` (a `moving` object) and its new path (`points`, or
/// `amplitude_m` with `frequency_hz` and `phase_rad`, as the mount's).
fn read_set_object_motion(
    t: &mut Table<'_>,
    action: &Field<'_>,
    rules: &EventRules<'_>,
) -> Result<EventAction> {
    let field = t.req("object")?;
    let name = field.nonempty_text()?;
    let moving = |o: &&crate::ObjectSpec| matches!(o.mount, crate::MountSpec::Moving(_));
    if !rules.objects.iter().filter(moving).any(|o| o.name == name) {
        let known: Vec<&str> = rules
            .objects
            .iter()
            .filter(moving)
            .map(|o| o.name.as_str())
            .collect();
        return Err(field.error(format!(
            "`{}` is not a moving object (moving objects: {})",
            quote(name),
            if known.is_empty() {
                "none".to_string()
            } else {
                known.join(", ")
            }
        )));
    }
    Ok(EventAction::SetObjectMotion {
        object: name.to_string(),
        path: crate::objects::read_trajectory(t, action)?,
    })
}

fn require_environment(action: &Field<'_>, rules: &EventRules<'_>) -> Result<()> {
    if rules.has_environment {
        Ok(())
    } else {
        Err(action.error("this action needs an [environment] table in the scene"))
    }
}

fn read_set_environment(t: &mut Table<'_>, action: &Field<'_>) -> Result<EventAction> {
    let preset = t.opt_with("preset", preset)?;
    let stiffness_n_m = t.opt_with("stiffness_n_m", stiffness)?;
    let damping_n_s_m = t.opt_with("damping_n_s_m", damping)?;
    let hardening = hardening(t)?;
    if preset.is_none() && stiffness_n_m.is_none() && damping_n_s_m.is_none() && hardening.is_none()
    {
        return Err(action.error(
            "set_environment needs at least one of `preset`, `stiffness_n_m`, `damping_n_s_m`, \
             `hardening_depth_m` with `hardened_stiffness_n_m`",
        ));
    }
    Ok(EventAction::SetEnvironment {
        preset,
        stiffness_n_m,
        damping_n_s_m,
        hardening,
    })
}

fn read_set_reference(t: &mut Table<'_>, at_s: f64, rules: &EventRules<'_>) -> Result<EventAction> {
    let field = t.req("reference")?;
    let name = field.text()?;
    if !rules.references.iter().any(|r| r.name == name) {
        let known: Vec<&str> = rules.references.iter().map(|r| r.name.as_str()).collect();
        let known = if known.is_empty() {
            "none are defined".to_string()
        } else {
            format!("defined: {}", known.join(", "))
        };
        return Err(field.error(format!("unknown reference `{}` ({known})", quote(name))));
    }
    Ok(EventAction::SetReference {
        name: name.to_string(),
        profile: read_profile(t, Some(at_s))?,
    })
}
