//! `[robot]`, `[environment]`, `[controller]`, `[output]` and `[safety]`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use toml::de::DeValue;

use forcelab_plant::{SensorJointConfig, SpringHardening};
use forcelab_sdk::{CommandKind, ParamValue};

use crate::error::quote;
use crate::model::{
    ControllerSpec, EnvironmentSpec, FmuMapping, Material, OutputSpec, Preset, PythonClass,
    RobotSpec, Safety,
};
use crate::ranges;
use crate::reader::{Bounds, Ctx, Field, Result, Table};

/// Reads `[robot]`.
pub(crate) fn read_robot(mut t: Table<'_>) -> Result<RobotSpec> {
    let robot = RobotSpec {
        urdf: t.req("urdf")?.resolved_path()?,
        package_paths: t.opt_with("package_paths", paths)?.unwrap_or_default(),
        initial_q: t
            .opt_with("initial_q", |f| joint_values(f, ranges::INITIAL_Q))?
            .unwrap_or_default(),
        initial_qd: t
            .opt_with("initial_qd", |f| joint_values(f, ranges::INITIAL_QD))?
            .unwrap_or_default(),
        tool_link: t.opt_with("tool_link", |f| Ok(f.nonempty_text()?.to_string()))?,
        contact_links: t
            .opt_with("contact_links", Field::texts)?
            .unwrap_or_default(),
        gravity_m_s2: t
            .opt_with("gravity_m_s2", |f| f.fixed(ranges::GRAVITY_M_S2))?
            .unwrap_or([0.0, 0.0, -9.81]),
        balance_inertia: t
            .opt_with("balance_inertia", Field::boolean)?
            .unwrap_or(false),
        clamp_initial_q: t
            .opt_with("clamp_initial_q", Field::boolean)?
            .unwrap_or(false),
        joint_dynamics: t
            .opt_with("joint_dynamics", Field::boolean)?
            .unwrap_or(true),
        sensor: t.opt_with("sensor", |f| read_sensor(f.table()?))?,
    };
    t.finish()?;
    Ok(robot)
}

/// An array of paths, each resolved against the scene directory.
fn paths(field: &Field<'_>) -> Result<Vec<PathBuf>> {
    field.items()?.iter().map(Field::resolved_path).collect()
}

/// A table of joint name → number within `bounds`.
fn joint_values(field: &Field<'_>, bounds: Bounds) -> Result<BTreeMap<String, f64>> {
    let table = field.table()?;
    table
        .entries()
        .into_iter()
        .map(|(key, value)| Ok((key.to_string(), value.number_in(bounds)?)))
        .collect()
}

/// Reads `[robot.sensor]` into the plant's sensor joint: each of its six stiffnesses and
/// dampings from a translational (x y z) and a rotational (x y z) key, the plant's default
/// where a key is absent.
fn read_sensor(mut t: Table<'_>) -> Result<SensorJointConfig> {
    let mut axes = |mut values: [f64; 6], keys: [(&'static str, Bounds); 2]| -> Result<[f64; 6]> {
        for ((key, bounds), part) in keys.into_iter().zip(values.chunks_exact_mut(3)) {
            if let Some(given) = t.opt_with(key, |f| f.fixed::<3>(bounds))? {
                part.copy_from_slice(&given);
            }
        }
        Ok(values)
    };
    let stiffness = axes(
        SensorJointConfig::DEFAULT_STIFFNESS,
        [
            ("stiffness_n_m", ranges::SENSOR_STIFFNESS_N_M),
            ("stiffness_nm_rad", ranges::SENSOR_STIFFNESS_NM_RAD),
        ],
    )?;
    let damping = axes(
        SensorJointConfig::DEFAULT_DAMPING,
        [
            ("damping_n_s_m", ranges::SENSOR_DAMPING_N_S_M),
            ("damping_nm_s_rad", ranges::SENSOR_DAMPING_NM_S_RAD),
        ],
    )?;
    let sensor = SensorJointConfig {
        joint: t.req("joint")?.nonempty_text()?.to_string(),
        stiffness,
        damping,
    };
    t.finish()?;
    Ok(sensor)
}

/// A preset name.
pub(crate) fn preset(field: &Field<'_>) -> Result<Preset> {
    let name = field.text()?;
    Preset::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = Preset::ALL.iter().map(|p| p.name()).collect();
        field.error(format!(
            "unknown preset `{}`; expected one of {}",
            quote(name),
            names.join(", ")
        ))
    })
}

/// An environment stiffness in N/m ([`ranges::ENV_STIFFNESS_N_M`]).
pub(crate) fn stiffness(field: &Field<'_>) -> Result<f64> {
    field.number_in(ranges::ENV_STIFFNESS_N_M)
}

/// An environment damping in N·s/m ([`ranges::ENV_DAMPING_N_S_M`]).
pub(crate) fn damping(field: &Field<'_>) -> Result<f64> {
    field.number_in(ranges::ENV_DAMPING_N_S_M)
}

/// `hardening_depth_m` (m, [`ranges::HARDENING_DEPTH_M`]) and `hardened_stiffness_n_m` (N/m,
/// as [`stiffness`]) of table `t`: both or neither.
pub(crate) fn hardening(t: &mut Table<'_>) -> Result<Option<SpringHardening>> {
    let depth = t.opt("hardening_depth_m");
    let stiff = t.opt("hardened_stiffness_n_m");
    let depth_m = |f: &Field<'_>| f.number_in(ranges::HARDENING_DEPTH_M);
    match (depth, stiff) {
        (None, None) => Ok(None),
        (Some(d), Some(k)) => Ok(Some(SpringHardening {
            depth_m: depth_m(&d)?,
            stiffness_n_m: stiffness(&k)?,
        })),
        (Some(d), None) => {
            depth_m(&d)?;
            Err(d.error(
                "`hardening_depth_m` needs `hardened_stiffness_n_m` too (give both or neither)",
            ))
        }
        (None, Some(k)) => {
            stiffness(&k)?;
            Err(k.error(
                "`hardened_stiffness_n_m` needs `hardening_depth_m` too (give both or neither)",
            ))
        }
    }
}

/// Reads `[environment]`.
pub(crate) fn read_environment(mut t: Table<'_>) -> Result<EnvironmentSpec> {
    let preset = t.req("preset").and_then(|f| preset(&f))?;
    let base = preset.material();
    let material = Material {
        stiffness_n_m: t
            .opt_with("stiffness_n_m", stiffness)?
            .unwrap_or(base.stiffness_n_m),
        damping_n_s_m: t
            .opt_with("damping_n_s_m", damping)?
            .unwrap_or(base.damping_n_s_m),
        mass_kg: t.number_in_or("mass_kg", ranges::ENV_MASS_KG, base.mass_kg)?,
        hardening: hardening(&mut t)?.or(base.hardening),
    };
    let env = EnvironmentSpec {
        preset,
        material,
        friction: t.number_in_or("friction", ranges::FRICTION, 0.3)?,
        surface_point_m: t.req("surface_point_m")?.fixed(ranges::SURFACE_POINT_M)?,
        surface_normal: t
            .opt_with("surface_normal", unit_vector)?
            .unwrap_or([0.0, 0.0, 1.0]),
        size_m: t
            .opt_with("size_m", |f| f.fixed(ranges::SIZE_M))?
            .unwrap_or([0.2, 0.2, 0.05]),
        d0_m: t.number_in_or("d0_m", ranges::OFFSET_M, 0.0)?,
    };
    t.finish()?;
    Ok(env)
}

/// A non-zero 3-vector, normalised.
fn unit_vector(field: &Field<'_>) -> Result<[f64; 3]> {
    let v: [f64; 3] = field.fixed(ranges::SURFACE_NORMAL)?;
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm > 0.0 && norm.is_finite() {
        Ok(v.map(|x| x / norm))
    } else {
        Err(field.error("must be a non-zero vector"))
    }
}

/// Reads `[controller]`.
pub(crate) fn read_controller(ctx: &Ctx<'_>, mut t: Table<'_>) -> Result<ControllerSpec> {
    let python_field = t.opt("python");
    let plugin =
        match (&python_field, t.opt("plugin")) {
            (None, Some(f)) => plugin_location(ctx, f.nonempty_text()?),
            (Some(f), Some(_)) => return Err(f.error(
                "`controller.plugin` and `controller.python` both name the controller; keep one",
            )),
            (Some(_), None) => String::new(),
            (None, None) => plugin_location(ctx, t.req("plugin")?.nonempty_text()?),
        };
    let python = python_field.as_ref().map(python_class).transpose()?;
    let spec = ControllerSpec {
        plugin,
        python,
        command: t
            .opt_with("command", command_kind)?
            .unwrap_or(CommandKind::JointTorque),
        params: t
            .opt_with("params", |f| params(ctx, f))?
            .unwrap_or_default(),
        max_step_ms: t.opt_with("max_step_ms", |f| f.number_in(MAX_STEP_MS))?,
        fmu: FmuMapping::default(),
    };
    let is_fmu = spec.plugin.ends_with(".fmu");
    let fmu = t.opt_with("fmu", |f| {
        if is_fmu {
            read_fmu(f.table()?)
        } else {
            Err(f.error(
                "`[controller.fmu]` maps the variables of an FMU, but `controller.plugin` names \
                 no `.fmu` file",
            ))
        }
    })?;
    t.finish()?;
    Ok(ControllerSpec {
        fmu: fmu.unwrap_or_default(),
        ..spec
    })
}

/// `controller.python`: `module:Class`, each part a (dotted) Python identifier.
fn python_class(field: &Field<'_>) -> Result<PythonClass> {
    let text = field.nonempty_text()?;
    let identifier = |s: &str| {
        let mut chars = s.chars();
        chars.next().is_some_and(|c| c.is_alphabetic() || c == '_')
            && chars.all(|c| c.is_alphanumeric() || c == '_')
    };
    match text.split_once(':') {
        Some((module, class)) if module.split('.').all(identifier) && identifier(class) => {
            Ok(PythonClass {
                module: module.to_string(),
                class: class.to_string(),
            })
        }
        _ => Err(field.error(
            "must be `module:Class` (a Python module, dotted, and a class in it; the module is \
             looked up from the scene's directory)",
        )),
    }
}

/// Reads `[controller.fmu]`.
fn read_fmu(mut t: Table<'_>) -> Result<FmuMapping> {
    let names = |f: &Field<'_>| -> Result<BTreeMap<String, String>> {
        let table = f.table()?;
        table
            .entries()
            .into_iter()
            .map(|(key, value)| Ok((key.to_string(), variable(&value)?)))
            .collect()
    };
    let mapping = FmuMapping {
        q: t.opt_with("q", names)?.unwrap_or_default(),
        wrench: t.opt_with("wrench", |f| {
            let items = f.items()?;
            let found = items.len();
            let vars: Vec<String> = items.iter().map(variable).collect::<Result<_>>()?;
            vars.try_into().map_err(|_| {
                f.error(format!(
                    "expected 6 variable names (fx, fy, fz, tx, ty, tz), found {found}"
                ))
            })
        })?,
        wrench_valid: t.opt_with("wrench_valid", variable)?,
        references: t.opt_with("references", names)?.unwrap_or_default(),
        commands: t.opt_with("commands", names)?.unwrap_or_default(),
        log: t.opt_with("log", |f| f.items()?.iter().map(variable).collect())?,
        logging: t.bool_or("logging", false)?,
    };
    t.finish()?;
    Ok(mapping)
}

/// An FMU variable name: a non-empty string.
fn variable(field: &Field<'_>) -> Result<String> {
    Ok(field.nonempty_text()?.to_string())
}

/// `controller.max_step_ms`: more than 0, at most a minute.
const MAX_STEP_MS: Bounds = Bounds::POSITIVE.at_most(60_000.0);

/// A plugin name stays as written; a path (a separator or a library extension) is resolved.
fn plugin_location(ctx: &Ctx<'_>, plugin: &str) -> String {
    if plugin_is_path(plugin) {
        ctx.resolve(plugin).to_string_lossy().into_owned()
    } else {
        plugin.to_string()
    }
}

/// Whether a `controller.plugin` value is a path rather than a name to search for: it has a
/// path separator or ends in a library extension (`.so`, `.dylib`, `.dll`) or `.fmu`.
pub fn plugin_is_path(plugin: &str) -> bool {
    plugin.contains(['/', '\\'])
        || [".so", ".dylib", ".dll", ".fmu"]
            .iter()
            .any(|ext| plugin.ends_with(ext))
}

/// `torque` or `rate`.
fn command_kind(field: &Field<'_>) -> Result<CommandKind> {
    match field.text()? {
        "torque" => Ok(CommandKind::JointTorque),
        "rate" => Ok(CommandKind::JointRate),
        other => Err(field.error(format!(
            "unknown command `{}`; expected one of torque, rate",
            quote(other)
        ))),
    }
}

/// `[controller.params]`: free-form numbers, booleans, strings and arrays of numbers.
fn params(ctx: &Ctx<'_>, field: &Field<'_>) -> Result<BTreeMap<String, ParamValue>> {
    let table = field.table()?;
    table
        .entries()
        .into_iter()
        .map(|(key, value)| Ok((key.to_string(), param(ctx, key, &value)?)))
        .collect()
}

/// One parameter; strings of `*_path` keys are resolved against the scene directory.
fn param(ctx: &Ctx<'_>, key: &str, field: &Field<'_>) -> Result<ParamValue> {
    match field.raw() {
        DeValue::Integer(_) | DeValue::Float(_) => field.number().map(ParamValue::Number),
        DeValue::Boolean(b) => Ok(ParamValue::Bool(*b)),
        DeValue::String(s) if key.ends_with("_path") => Ok(ParamValue::Text(
            ctx.resolve(s).to_string_lossy().into_owned(),
        )),
        DeValue::String(s) => Ok(ParamValue::Text(s.to_string())),
        DeValue::Array(_) => field.numbers(Bounds::ANY).map(ParamValue::Numbers),
        DeValue::Datetime(_) | DeValue::Table(_) => {
            Err(field.error("expected a number, boolean, string or array of numbers"))
        }
    }
}

/// Reads `[output]` (absent → no directory).
pub(crate) fn read_output(mut t: Table<'_>) -> Result<OutputSpec> {
    let dir = t.opt_with("dir", |f| Ok(PathBuf::from(f.nonempty_text()?)))?;
    let plot_channels = t.opt_with("plot_channels", |f| f.texts())?;
    t.finish()?;
    Ok(OutputSpec { dir, plot_channels })
}

/// Reads `[safety]`.
pub(crate) fn read_safety(mut t: Table<'_>) -> Result<Safety> {
    let defaults = Safety::default();
    let safety = Safety {
        max_kinetic_energy_j: t.number_in_or(
            "max_kinetic_energy_j",
            ranges::MAX_KINETIC_ENERGY_J,
            defaults.max_kinetic_energy_j,
        )?,
        max_joint_speed_rad_s: t.number_in_or(
            "max_joint_speed_rad_s",
            ranges::MAX_JOINT_SPEED_RAD_S,
            defaults.max_joint_speed_rad_s,
        )?,
        max_wall_s: t.opt_with("max_wall_s", |f| f.number_in(Bounds::POSITIVE))?,
    };
    t.finish()?;
    Ok(safety)
}
