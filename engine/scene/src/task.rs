//! `[task]`: what a run of one of the bundled tasks beyond the papers is scored on, and the
//! object it is scored against. The runtime computes the task's metrics (top-level keys of
//! `summary.json`, `engine/runtime/SCHEMA.md`).

use crate::error::quote;
use crate::objects::ObjectSpec;
use crate::reader::{Bounds, Result, Table};

/// The kinds of task, as written.
const KINDS: &str = "surface_following, peg_in_hole, push_block or stiffness_step";

/// `[task]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TaskSpec {
    /// `kind`.
    pub kind: TaskKind,
    /// `object`: the object scored against (the surface, the hole, the block, the second
    /// surface).
    pub object: String,
    /// `force_n`: the normal force the tool should hold, N (surface_following, stiffness_step;
    /// default 10).
    pub force_n: f64,
    /// `start_s`: the scoring window's start, s (default 0).
    pub start_s: f64,
    /// `end_s`: its end, s (default the scene's duration).
    pub end_s: f64,
    /// `target_depth_m`: the insertion depth counted as inserted, m (peg_in_hole; default
    /// 0.01).
    pub target_depth_m: f64,
    /// `settle_band_rel`: the band around `force_n` a force settles into, relative
    /// (stiffness_step; default 0.1).
    pub settle_band_rel: f64,
    /// `tool_point_m`: the point of the tool scored, in the frame of `robot.tool_link`, m
    /// (default its origin; peg_in_hole: the peg's tip, surface_following: the path's point).
    pub tool_point_m: [f64; 3],
}

/// What a task scores.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TaskKind {
    /// Hold a normal force on a curved surface while sliding across it.
    SurfaceFollowing,
    /// Insert a peg into a chamfered hole.
    PegInHole,
    /// Push a free block across a table to a wall.
    PushBlock,
    /// Slide from one surface onto a softer one beside it.
    StiffnessStep,
}

impl TaskKind {
    /// The name written in scenes.
    pub fn name(self) -> &'static str {
        match self {
            Self::SurfaceFollowing => "surface_following",
            Self::PegInHole => "peg_in_hole",
            Self::PushBlock => "push_block",
            Self::StiffnessStep => "stiffness_step",
        }
    }
}

/// Reads `[task]`; its `object` must be one of `objects`.
pub(crate) fn read_task(
    mut t: Table<'_>,
    objects: &[ObjectSpec],
    duration_s: f64,
) -> Result<TaskSpec> {
    let kind_field = t.req("kind")?;
    let kind = match kind_field.text()? {
        "surface_following" => TaskKind::SurfaceFollowing,
        "peg_in_hole" => TaskKind::PegInHole,
        "push_block" => TaskKind::PushBlock,
        "stiffness_step" => TaskKind::StiffnessStep,
        other => {
            return Err(
                kind_field.error(format!("unknown task `{}`; expected {KINDS}", quote(other)))
            )
        }
    };
    let object_field = t.req("object")?;
    let object = object_field.nonempty_text()?.to_string();
    if !objects.iter().any(|o| o.name == object) {
        let names: Vec<&str> = objects.iter().map(|o| o.name.as_str()).collect();
        return Err(object_field.error(format!(
            "no object named `{}` (objects: {})",
            quote(&object),
            names.join(", ")
        )));
    }
    let window = Bounds::NON_NEGATIVE.at_most(duration_s);
    let start_s = t.number_in_or("start_s", window, 0.0)?;
    let end_field = t.opt("end_s");
    let end_s = match &end_field {
        Some(f) => f.number_in(window)?,
        None => duration_s,
    };
    if end_s <= start_s {
        let message = format!("the window ends ({end_s} s) before it starts ({start_s} s)");
        return Err(match &end_field {
            Some(f) => f.error(message),
            None => t.error("end_s", message),
        });
    }
    let task = TaskSpec {
        kind,
        object,
        force_n: t.number_in_or("force_n", Bounds::POSITIVE.at_most(1e4), 10.0)?,
        start_s,
        end_s,
        target_depth_m: t.number_in_or("target_depth_m", Bounds::POSITIVE.at_most(10.0), 0.01)?,
        settle_band_rel: t.number_in_or("settle_band_rel", Bounds::POSITIVE.at_most(1.0), 0.1)?,
        tool_point_m: t
            .opt_with("tool_point_m", |f| f.fixed(Bounds::within(10.0)))?
            .unwrap_or([0.0; 3]),
    };
    t.finish()?;
    Ok(task)
}
