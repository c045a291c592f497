//! forcelab scene files: TOML → a validated, typed [`Scene`].
//!
//! Every error names the file, the 1-based line and column of the offending key or value, and
//! its dotted key path (`references.q_j2.end_s`, `events[1].at_s`). Unknown keys are rejected
//! with the list of allowed ones. Relative paths are resolved against the scene's directory;
//! whether the files they name exist is left to the runtime. The format is documented in
//! `scenes/README.md`.

#![forbid(unsafe_code)]

mod error;
mod events;
mod locations;
mod model;
mod objects;
mod profile;
mod ranges;
mod reader;
mod realism;
mod sections;
mod task;
mod timing;
mod video;

#[cfg(test)]
mod tests;

use std::cell::RefCell;
use std::path::{Path, PathBuf};

use toml::de::DeTable;

pub use error::{line_column, SceneError};
/// The SDK's command kind and parameter value, which `controller.command` and
/// `[controller.params]` are read into (re-exported: one type each, the SDK's).
pub use forcelab_sdk::{CommandKind, ParamValue};
pub use locations::Locations;
pub use model::{
    ControllerSpec, Coriolis, EnvironmentSpec, Event, EventAction, FmuMapping, Material,
    OutputSpec, Preset, PythonClass, Reference, RobotSpec, Safety, Scene, Timing,
};
pub use objects::{CompliantSpec, GeometrySpec, MassSpec, MountSpec, ObjectSpec, PoseSpec};
pub use profile::Profile;
pub use ranges::{MAX_DURATION_S, MAX_PHYSICS_STEPS, VIDEO_MAX_FRAMES, VIDEO_SPEED};
pub use realism::{ActuatorSpec, ModelErrorSpec, SensorsSpec, VelocitySpec};
pub use sections::plugin_is_path;
pub use task::{TaskKind, TaskSpec};
pub use timing::tick_count;
pub use video::{VideoSpec, VIDEO_MAX_FPS, VIDEO_SIDE_PX};

use events::{read_events, read_references, EventRules};
use reader::{Ctx, Field, Table};
use sections::{read_controller, read_environment, read_output, read_robot, read_safety};
use timing::read_timing;

/// Reads and validates the scene file at `path`: a regular file (a FIFO, device or directory
/// is refused before reading) of at most [`forcelab_files::Cap::SCENE`] (64 MiB).
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let bytes = forcelab_files::read_bytes(path, forcelab_files::Cap::SCENE)
        .map_err(|e| SceneError::io(path, format!("cannot read the scene file: {e}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        let offset = e.utf8_error().valid_up_to();
        let text = String::from_utf8_lossy(e.as_bytes());
        SceneError::at(
            path,
            &text,
            offset,
            "",
            "the file is not valid UTF-8".into(),
        )
    })?;
    parse_scene(&text, path)
}

/// Validates the scene `text`; `path` is used in messages and to resolve relative paths.
pub fn parse_scene(text: &str, path: &Path) -> Result<Scene, SceneError> {
    let root = DeTable::parse(text).map_err(|e| syntax_error(path, text, &e))?;
    let dir = scene_dir(path);
    let ctx = Ctx {
        text,
        file: path,
        dir: &dir,
        locations: RefCell::new(Locations::default()),
    };
    let table = Table::new(&ctx, root.get_ref(), root.span(), String::new());
    let mut scene = read_scene(&ctx, table)?;
    scene.path = path.to_path_buf();
    scene.locations = ctx.locations.into_inner();
    scene.dir = dir;
    Ok(scene)
}

/// A TOML syntax error, quoting the offending text when it is short.
fn syntax_error(path: &Path, text: &str, e: &toml::de::Error) -> SceneError {
    let span = e.span().unwrap_or(0..0);
    let mut message = e.message().trim().replace('\n', "; ");
    let quoted = text
        .get(span.clone())
        .filter(|s| !s.trim().is_empty() && s.len() <= 40 && !s.contains('\n'));
    if let Some(quoted) = quoted {
        message = format!("{message}: `{quoted}`");
    }
    SceneError::at(path, text, span.start, "", message)
}

/// The directory of the scene file (`.` for a bare file name).
fn scene_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Reads the document root; `path` and `dir` are filled in by the caller.
fn read_scene(ctx: &Ctx<'_>, mut t: Table<'_>) -> Result<Scene, SceneError> {
    let name = scene_name(&t.req("name")?)?;
    let description = t
        .opt_with("description", |f| f.text().map(str::to_string))?
        .unwrap_or_default();
    let duration_field = t.req("duration_s")?;
    let duration_s = duration_field.number_in(ranges::DURATION_S)?;
    let seed = t.opt_with("seed", Field::u64)?.unwrap_or(0);
    let timing = read_timing(t.req("timing")?.table()?, &duration_field, duration_s)?;
    let robot = read_robot(t.req("robot")?.table()?)?;
    let environment = t.opt_with("environment", |f| read_environment(f.table()?))?;
    let objects = t
        .opt_with("objects", objects::read_objects)?
        .unwrap_or_default();
    check_environment_name(ctx, environment.is_some(), &objects)?;
    let controller = read_controller(ctx, t.req("controller")?.table()?)?;
    let references = t
        .opt_with("references", read_references)?
        .unwrap_or_default();
    let rules = EventRules {
        duration_s,
        has_environment: environment.is_some(),
        references: &references,
        objects: &objects,
    };
    let events = t
        .opt_with("events", |f| read_events(f, &rules))?
        .unwrap_or_default();
    let output = t
        .opt_with("output", |f| read_output(f.table()?))?
        .unwrap_or_default();
    let safety = t
        .opt_with("safety", |f| read_safety(f.table()?))?
        .unwrap_or_default();
    check_initial_speeds(ctx, &robot, &safety)?;
    let sensors = t
        .opt_with("sensors", |f| {
            realism::read_sensors(f.table()?, robot.sensor.is_some())
        })?
        .unwrap_or_default();
    let actuators = t
        .opt_with("actuators", |f| realism::read_actuators(f.table()?))?
        .unwrap_or_default();
    let processor = t.opt_with("processor", |f| realism::read_processor(f.table()?))?;
    let model_error = t.opt_with("model_error", |f| realism::read_model_error(f.table()?))?;
    let video = t.opt_with("video", |f| video::read_video(f.table()?, duration_s))?;
    let task = t.opt_with("task", |f| {
        task::read_task(f.table()?, &objects, duration_s)
    })?;
    t.finish()?;
    Ok(Scene {
        path: PathBuf::new(),
        dir: PathBuf::new(),
        text: ctx.text.to_string(),
        name,
        description,
        duration_s,
        seed,
        timing,
        robot,
        environment,
        objects,
        controller,
        references,
        events,
        output,
        safety,
        sensors,
        actuators,
        processor,
        model_error,
        video,
        task,
        locations: Locations::default(),
    })
}

/// `name`: a name, not a path, since `out/<name>` is the default output directory:
/// `[A-Za-z0-9_.-]+`, neither `.` nor containing `..`.
fn scene_name(field: &Field<'_>) -> Result<String, SceneError> {
    let name = field.nonempty_text()?;
    if name == "." || name.contains("..") {
        return Err(field.error(format!(
            "the scene name `{}` would leave the out/ directory: no `..` and not `.` (choose a \
             directory with `--out` or `output.dir`)",
            error::quote(name)
        )));
    }
    let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | '-');
    if let Some(bad) = name.chars().find(|c| !allowed(*c)) {
        let what = match bad {
            '/' | '\\' => "a path separator".to_string(),
            c if c.is_whitespace() || c.is_control() => format!("{:?}", c.to_string()),
            c => format!("`{c}`"),
        };
        return Err(field.error(format!(
            "the scene name `{}` contains {what}: a name is letters, digits, `_`, `.` and `-` \
             only (outputs go to out/<name>; choose a directory with `--out` or `output.dir`)",
            error::quote(name)
        )));
    }
    Ok(name.to_string())
}

/// With `[environment]`, no object may be called `environment` (its object's name).
fn check_environment_name(
    ctx: &Ctx<'_>,
    has_environment: bool,
    objects: &[ObjectSpec],
) -> Result<(), SceneError> {
    let name = forcelab_plant::ENVIRONMENT_OBJECT;
    let Some(k) = objects.iter().position(|o| o.name == name) else {
        return Ok(());
    };
    if !has_environment {
        return Ok(());
    }
    let key = format!("objects[{k}].name");
    let offset = ctx.locations.borrow().offset(&key).unwrap_or(0);
    Err(ctx.error(
        offset,
        &key,
        format!("`{name}` is the name of [environment]'s object: choose another"),
    ))
}

/// Each `robot.initial_qd` within `safety.max_joint_speed_rad_s`: a faster start would stop
/// the run at its first physics step.
fn check_initial_speeds(
    ctx: &Ctx<'_>,
    robot: &RobotSpec,
    safety: &Safety,
) -> Result<(), SceneError> {
    let limit = safety.max_joint_speed_rad_s;
    let Some((joint, qd)) = robot.initial_qd.iter().find(|(_, qd)| qd.abs() > limit) else {
        return Ok(());
    };
    let key = format!("robot.initial_qd.{joint}");
    let offset = ctx.locations.borrow().offset(&key).unwrap_or(0);
    Err(ctx.error(
        offset,
        &key,
        format!(
            "{} is faster than safety.max_joint_speed_rad_s = {}: the run would stop at its first \
             physics step",
            reader::number_text(*qd),
            reader::number_text(limit)
        ),
    ))
}

impl Scene {
    /// An error at `key_path` of this scene, located at the line and column the reader found
    /// it on (or its nearest enclosing key): for checks made after reading, such as a joint name
    /// the robot does not have.
    pub fn error_at(&self, key_path: &str, message: impl Into<String>) -> SceneError {
        let offset = self.locations.offset(key_path);
        SceneError::located(&self.path, &self.text, offset, key_path, message.into())
    }
}
