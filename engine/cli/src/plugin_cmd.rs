//! `forcelab plugin info LIB` and `forcelab plugin check LIB [SCENE]`: what a plugin declares,
//! and whether it survives a few hundred ticks.
//!
//! Both run the plugin the way `forcelab run` does — in a supervised child process (this binary,
//! `forcelab run`), so a plugin that crashes, hangs or exits is reported, not fatal — on the
//! given scene, or on a synthetic one: the DD Arm II (URDF built into this binary) with its F/T
//! sensor joint, pressing the aluminium block, at 300 Hz. `info` also reads the descriptor
//! in this process (loading the library runs its initialisers, nothing else).

use anyhow::{bail, Context, Result};
use clap::{Args, Subcommand};
use forcelab_runtime::{inspect_plugin, PluginDescriptorReport, PluginSearch};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// The DD Arm II, for the synthetic scene.
const DD_ARM_II_URDF: &str = include_str!("../../../robots/dd_arm_ii/dd_arm_ii.urdf");

/// Control rate of the synthetic scene, Hz.
const SYNTHETIC_RATE_HZ: f64 = 300.0;

/// What `forcelab plugin` does.
#[derive(Debug, Subcommand)]
pub enum PluginCommand {
    /// Print what a plugin declares: name, version, ABI, parameters (kind, unit, default,
    /// range, doc), log channels with their roles, processor routines.
    Info(InfoArgs),
    /// Load a plugin and run it for a few hundred ticks in a supervised child process; report
    /// errors, crashes, hangs, non-finite channel values, Warnings/Discards and the step time
    /// percentiles. Exit status 0: no problem found; 1: a problem; 2: bad arguments.
    Check(CheckArgs),
}

/// `forcelab plugin info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The plugin: a path, or a name searched like a scene's `controller.plugin`.
    pub lib: String,
    /// Create it on this scene instead of the synthetic DD Arm II one (for plugins that need
    /// parameters or references the synthetic scene lacks).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Print JSON (manifest.json's `plugin` object) instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `forcelab plugin check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The plugin: a path, or a name searched like a scene's `controller.plugin`.
    pub lib: String,
    /// Run on this scene (its plugin replaced by LIB) instead of the synthetic one.
    pub scene: Option<PathBuf>,
    /// Control ticks to run.
    #[arg(long, default_value_t = 500)]
    pub ticks: u32,
    /// Wall-clock limit of the run, s (a hang past it is reported).
    #[arg(long, default_value_t = 60.0)]
    pub timeout: f64,
    /// Keep the run's outputs (log.csv, summary.json, manifest.json, plot.png) here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Dispatches `forcelab plugin ...`.
pub fn plugin(command: &PluginCommand) -> ExitCode {
    let result = match command {
        PluginCommand::Info(args) => info(args),
        PluginCommand::Check(args) => check(args),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}

/// The plugin's path: a path as given, else a name searched from the current directory.
fn resolve(lib: &str) -> Result<PathBuf> {
    let cwd = std::env::current_dir().context("cannot read the current directory")?;
    let path = PluginSearch::standard(&cwd).resolve(lib)?;
    std::fs::canonicalize(&path).with_context(|| format!("cannot resolve {}", path.display()))
}

/// A directory of its own under the system's temp dir, removed on drop unless kept.
struct Workspace {
    dir: PathBuf,
    keep: bool,
}

impl Workspace {
    fn new(kept: Option<&Path>) -> Result<Self> {
        let (dir, keep) = match kept {
            Some(d) => (d.to_path_buf(), true),
            None => (
                std::env::temp_dir().join(format!("forcelab-plugin-{}", std::process::id())),
                false,
            ),
        };
        std::fs::create_dir_all(&dir)
            .with_context(|| format!("cannot create {}", dir.display()))?;
        Ok(Self { dir, keep })
    }
}

impl Drop for Workspace {
    fn drop(&mut self) {
        if !self.keep {
            // Best effort: a temp dir left behind is harmless.
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

/// What `forcelab run` runs for a check: the given scene itself, with `--plugin LIB` (and
/// `--ticks`), so that every error cites the user's file and line; or the synthetic DD Arm II
/// press written into `ws` (cut to `ticks` when given).
struct RunTarget {
    scene: PathBuf,
    args: Vec<std::ffi::OsString>,
}

fn run_target(
    ws: &Workspace,
    lib: &Path,
    scene: Option<&Path>,
    ticks: Option<u32>,
) -> Result<RunTarget> {
    if let Some(scene) = scene {
        let mut args = vec!["--plugin".into(), lib.as_os_str().to_owned()];
        if let Some(ticks) = ticks {
            args.extend(["--ticks".into(), ticks.to_string().into()]);
        }
        return Ok(RunTarget {
            scene: scene.to_path_buf(),
            args,
        });
    }
    let lib_value = toml::Value::String(lib.to_string_lossy().into_owned());
    let urdf = ws.dir.join("dd_arm_ii.urdf");
    std::fs::write(&urdf, DD_ARM_II_URDF)
        .with_context(|| format!("cannot write {}", urdf.display()))?;
    let path = ws.dir.join("scene.toml");
    let text = synthetic_scene(&lib_value, ticks.unwrap_or(1));
    std::fs::write(&path, text).with_context(|| format!("cannot write {}", path.display()))?;
    Ok(RunTarget {
        scene: path,
        args: Vec::new(),
    })
}

/// The synthetic scene: the DD Arm II, tool down, with its F/T sensor joint, over the
/// aluminium block 10 mm below the tool, references for joints 2 and 3 and a 10 N force.
fn synthetic_scene(lib: &toml::Value, ticks: u32) -> String {
    let duration_s = f64::from(ticks) / SYNTHETIC_RATE_HZ;
    format!(
        r#"# forcelab plugin check: the synthetic scene.
name = "plugin_check"
duration_s = {duration_s}
seed = 1

[timing]
control_rate_hz = {SYNTHETIC_RATE_HZ:?}

[robot]
urdf = "dd_arm_ii.urdf"
tool_link = "tcp"
contact_links = ["end_effector"]

[robot.initial_q]
j2 = 0.35
j3 = -1.92

[robot.sensor]
joint = "tool_mount"

[environment]
preset = "aluminium"
surface_point_m = [0.564, 0.0, 0.141]
surface_normal = [0.0, 0.0, 1.0]
size_m = [0.2, 0.2, 0.05]

[controller]
plugin = {lib}

[references.q_j2]
profile = "constant"
value = 0.35

[references.q_j3]
profile = "constant"
value = -1.92

[references.force_n]
profile = "constant"
value = 10.0
"#
    )
}

/// Runs `forcelab run SCENE --out DIR` as a child process; returns its exit status and
/// stderr.
fn run_scene(target: &RunTarget, out: &Path, timeout_s: f64) -> Result<(Option<i32>, String)> {
    let exe = std::env::current_exe().context("cannot find the forcelab executable")?;
    let output = Command::new(exe)
        .arg("run")
        .arg(&target.scene)
        .args(&target.args)
        .arg("--out")
        .arg(out)
        .arg("--quiet")
        .arg("--timeout")
        .arg(timeout_s.to_string())
        .output()
        .context("cannot start forcelab run")?;
    Ok((
        output.status.code(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    ))
}

/// A JSON file of the run, `None` when it was not written.
fn read_json(path: &Path) -> Option<Value> {
    let text = forcelab_files::read_text(path, forcelab_files::Cap::MANIFEST).ok()?;
    serde_json::from_str(&text).ok()
}

fn info(args: &InfoArgs) -> Result<ExitCode> {
    let path = resolve(&args.lib)?;
    let descriptor = inspect_plugin(&path)?;
    let ws = Workspace::new(None)?;
    let target = run_target(&ws, &path, args.scene.as_deref(), Some(1))?;
    let out = ws.dir.join("out");
    let (_, stderr) = run_scene(&target, &out, 30.0)?;
    let plugin = read_json(&out.join("manifest.json")).and_then(|m| m.get("plugin").cloned());
    if args.json {
        let value = match plugin {
            Some(p) => p,
            None => serde_json::to_value(&descriptor)?,
        };
        println!("{}", serde_json::to_string_pretty(&value)?);
        return Ok(ExitCode::SUCCESS);
    }
    print!("{}", descriptor_text(&descriptor));
    match plugin {
        Some(p) => print!("{}", instance_text(&p)),
        None => println!(
            "channels: unknown: create failed on the {} scene:\n  {}\n  (give one it runs on with --scene)",
            if args.scene.is_some() { "given" } else { "synthetic" },
            last_error_line(&stderr)
        ),
    }
    Ok(ExitCode::SUCCESS)
}

/// The last `error:` line of a run's stderr (or its last line).
fn last_error_line(stderr: &str) -> String {
    stderr
        .lines()
        .rev()
        .find(|l| l.starts_with("error"))
        .or_else(|| stderr.lines().last())
        .unwrap_or("(no message)")
        .to_string()
}

fn descriptor_text(d: &PluginDescriptorReport) -> String {
    let mut s = format!(
        "{} {}  (controller ABI {}, descriptor {} bytes)\n{}\n",
        d.name,
        d.version,
        d.abi,
        d.descriptor_size,
        d.path.display()
    );
    match &d.params {
        None => s.push_str(
            "parameters: not declared (ABI 1.0/1.1 or a null table): the scene's are passed on unchecked\n",
        ),
        Some(params) if params.is_empty() => s.push_str("parameters: none (any scene parameter is an error)\n"),
        Some(params) => {
            s.push_str(if d.set_param {
                "parameters (a program may change them between ticks: set_param, ABI 1.3):\n"
            } else {
                "parameters (fixed for the run: no set_param):\n"
            });
            for p in params {
                let default = match (&p.default, p.required) {
                    (_, true) => "required".to_string(),
                    (Some(v), false) => format!("default {v}"),
                    (None, false) => "optional, no default".to_string(),
                };
                let unit = if p.unit.is_empty() { String::new() } else { format!(" [{}]", p.unit) };
                let range = if p.range.is_empty() { String::new() } else { format!(", {}", p.range) };
                s.push_str(&format!(
                    "  {}{unit}  {} ({default}{range})\n      {}\n",
                    p.name, p.kind, p.doc
                ));
            }
        }
    }
    s
}

fn instance_text(plugin: &Value) -> String {
    let list = |key: &str| {
        plugin
            .get(key)
            .and_then(Value::as_array)
            .cloned()
            .unwrap_or_default()
    };
    let text = |v: &Value, key: &str| v.get(key).and_then(Value::as_str).unwrap_or("").to_string();
    let channels = list("channels");
    let mut s = format!(
        "channels ({}), log.csv columns ctl_<name>_<unit>:\n",
        channels.len()
    );
    for c in &channels {
        let role = text(c, "role");
        let role = if role == "none" {
            String::new()
        } else {
            format!("  role {role}")
        };
        s.push_str(&format!(
            "  {} [{}]{role}\n",
            text(c, "name"),
            text(c, "unit")
        ));
    }
    let routines: Vec<String> = list("routines")
        .iter()
        .filter_map(|r| r.as_str().map(str::to_string))
        .collect();
    s.push_str(&format!(
        "routines: {}\n",
        if routines.is_empty() {
            "none declared".to_string()
        } else {
            routines.join(", ")
        }
    ));
    let windows = list("velocity_windows");
    if !windows.is_empty() {
        let w: Vec<String> = windows.iter().map(Value::to_string).collect();
        s.push_str(&format!("velocity windows (eq. 27): {}\n", w.join(", ")));
    }
    s
}

/// What `plugin check` found in a run's outputs.
#[derive(Debug, Default)]
struct Findings {
    problems: Vec<String>,
    notes: Vec<String>,
}

fn check(args: &CheckArgs) -> Result<ExitCode> {
    if args.ticks == 0 {
        bail!("--ticks must be at least 1");
    }
    let path = resolve(&args.lib)?;
    let ws = Workspace::new(args.out.as_deref())?;
    let target = run_target(&ws, &path, args.scene.as_deref(), Some(args.ticks))?;
    let out = ws.dir.join("out");
    let (code, stderr) = run_scene(&target, &out, args.timeout)?;
    let summary = read_json(&out.join("summary.json"));
    let findings = findings(code, &stderr, summary.as_ref(), args.ticks);
    println!(
        "plugin check: {} on {} ({} ticks)",
        path.display(),
        args.scene
            .as_ref()
            .map_or("the synthetic DD Arm II press".to_string(), |s| s
                .display()
                .to_string()),
        args.ticks
    );
    for n in &findings.notes {
        println!("  {n}");
    }
    for p in &findings.problems {
        println!("  PROBLEM: {p}");
    }
    if args.out.is_some() {
        println!("  outputs: {}", out.display());
    }
    if findings.problems.is_empty() {
        println!("result: no problem found");
        Ok(ExitCode::SUCCESS)
    } else {
        println!("result: {} problem(s)", findings.problems.len());
        Ok(ExitCode::from(1))
    }
}

fn findings(code: Option<i32>, stderr: &str, summary: Option<&Value>, ticks: u32) -> Findings {
    let mut f = Findings::default();
    let Some(s) = summary else {
        f.problems.push(format!(
            "the run wrote no summary.json (exit status {code:?}): {}",
            last_error_line(stderr)
        ));
        return f;
    };
    let field = |k: &str| s.get(k).cloned().unwrap_or(Value::Null);
    let status = field("status").as_str().unwrap_or("?").to_string();
    let ran = field("control_ticks").as_u64().unwrap_or(0);
    if status == "ok" {
        f.notes
            .push(format!("ran {ran} of {ticks} ticks, status ok"));
    } else {
        let error = field("error").as_str().unwrap_or("").to_string();
        f.problems.push(format!(
            "status {status} after {ran} of {ticks} ticks: {error}"
        ));
    }
    let messages: Vec<String> = field("controller_messages")
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|m| m.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    for m in messages.iter().filter(|m| m.contains("non-finite")) {
        f.problems.push(m.clone());
    }
    for (count, first, what) in [
        ("controller_warnings", "controller_first_warning", "Warning"),
        ("controller_discards", "controller_first_discard", "Discard"),
    ] {
        let n = field(count).as_u64().unwrap_or(0);
        if n > 0 {
            let first = field(first).as_str().unwrap_or("").to_string();
            f.notes
                .push(format!("{n} ticks answered {what}; the first: {first}"));
        }
    }
    if let Some(t) = s.get("controller_step_wall_s").filter(|t| !t.is_null()) {
        let us = |k: &str| {
            t.get(k)
                .and_then(Value::as_f64)
                .map_or(f64::NAN, |x| x * 1e6)
        };
        f.notes.push(format!(
            "step time: mean {:.2} µs, p50 {:.2} µs, p90 {:.2} µs, p99 {:.2} µs, max {:.2} µs",
            us("mean_s"),
            us("p50_s"),
            us("p90_s"),
            us("p99_s"),
            us("max_s")
        ));
    }
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_synthetic_scene_is_a_valid_scene() {
        let dir = std::env::temp_dir().join(format!("forcelab-synthetic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("dd_arm_ii.urdf"), DD_ARM_II_URDF).unwrap();
        let text = synthetic_scene(&toml::Value::String("/x/libfoo.so".into()), 300);
        let scene = forcelab_scene::parse_scene(&text, &dir.join("scene.toml")).unwrap();
        assert_eq!(scene.controller.plugin, "/x/libfoo.so");
        assert!((scene.duration_s - 1.0).abs() < 1e-12);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_crash_and_a_nan_are_problems_and_timings_are_notes() {
        let summary = serde_json::json!({
            "status": "crashed", "error": "the simulation process was killed by SIGSEGV",
            "control_ticks": 12,
            "controller_messages": ["tick 3: log channel `x` is NaN (its first non-finite value)"],
            "controller_warnings": 2, "controller_first_warning": "tick 1: slow",
            "controller_step_wall_s": {"mean_s": 1e-6, "p50_s": 1e-6, "p90_s": 2e-6, "p99_s": 3e-6, "max_s": 4e-6}
        });
        let f = findings(Some(3), "", Some(&summary), 500);
        assert_eq!(f.problems.len(), 2, "{:?}", f.problems);
        assert!(f.problems[0].contains("status crashed after 12 of 500"));
        assert!(
            f.notes.iter().any(|n| n.contains("p99 3.00 µs")),
            "{:?}",
            f.notes
        );
        assert!(f
            .notes
            .iter()
            .any(|n| n.contains("2 ticks answered Warning")));
        let none = findings(Some(3), "error: boom\n", None, 5);
        assert!(
            none.problems[0].contains("error: boom"),
            "{:?}",
            none.problems
        );
    }
}
