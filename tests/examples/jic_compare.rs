//! Issue 6: the beam rig's approach and impact under three controllers, three environments and
//! three surface offsets, as one markdown table.
//!
//! ```sh
//! cargo build --release -p forcelab -p jic -p explicit_force
//! cargo run --release -p forcelab-tests --example jic_compare -- [--out DIR] [--approach-m-s V]
//! ```
//!
//! Controllers (base scenes): the Jump Impact Controller (`scenes/jic/nominal_sim.toml`),
//! Volpe & Khosla's impact controller (`scenes/jic/compare/volpe_impact.toml`) and a PD approach
//! with a threshold switch to force control (`scenes/jic/compare/pd_threshold.toml`), all with
//! told that the surface is at q = 0. Each base scene is edited in memory into
//! 9 variants: environment aluminium (the base scene's block), `bubble_sheet` or `soft_spring`
//! (the presets' values, the base scene's overrides removed), and the block face rotated about
//! the beam pivot (z) by d0 ∈ {−10°, 0, +10°} (`surface_point_m` and `surface_normal`; + is
//! farther along the swing).
//!
//! The two explicit-force scenes approach at a constant speed. To compare at the same impact
//! speed, the JIC on aluminium at d0 = 0 runs first, and its tip speed at the last tick before
//! its first contact (`true_qd` × the `lever_m` of its scene) becomes their
//! `approach_velocity_m_s` (`--approach-m-s V` sets it instead); their duration is stretched
//! when needed so that contact at +10° is followed by at least 4 s of force control.
//!
//! Variants are written to `DIR/scenes/` with absolute paths, their outputs go to
//! `DIR/runs/<name>/`, the table to stdout and `DIR/table.md` (default DIR: `out/jic_compare`
//! in the repository). The plugins are loaded from the cargo profile directory
//! (`target/release/`), so build them first.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use serde_json::Value as Json;
use toml::{Table, Value};

/// Reference force, N: 4 N, and 1 N on the soft spring (4 N would compress its 7.5 N/m by
/// 0.53 m, past the beam's stop; `scenes/jic/soft_spring.toml`).
fn reference_n(environment: &str) -> f64 {
    if environment == "soft_spring" {
        1.0
    } else {
        4.0
    }
}

/// Least duration of a soft-spring run, s: the JIC's force loop on the spring has a 9 s time
/// constant (controllers/jic/README.md §12.1).
const SPRING_DURATION_S: f64 = 40.0;
/// Surface offsets, degrees (+: farther along the beam's travel).
const OFFSETS_DEG: [f64; 3] = [-10.0, 0.0, 10.0];
/// (label, file-name key, base scene relative to the repository); the first is the JIC.
const CONTROLLERS: [(&str, &str, &str); 3] = [
    ("JIC", "jic", "scenes/jic/nominal_sim.toml"),
    (
        "Volpe & Khosla impact",
        "volpe",
        "scenes/jic/compare/volpe_impact.toml",
    ),
    (
        "PD + threshold",
        "pd",
        "scenes/jic/compare/pd_threshold.toml",
    ),
];
/// `aluminium` keeps the base scene's block; the others take the presets' values.
const ENVIRONMENTS: [&str; 3] = ["aluminium", "bubble_sheet", "soft_spring"];
/// The beam's upper joint limit, rad (`robots/beam_rig/beam_rig.urdf`, beam_joint).
const BEAM_STOP_RAD: f64 = 0.6;
/// Force control after the latest expected contact, s (duration of stretched scenes).
const CONTACT_TIME_S: f64 = 4.0;

/// One run: the row it fills and its files.
struct Variant {
    controller: &'static str,
    environment: &'static str,
    d0_deg: f64,
    scene: PathBuf,
    out: PathBuf,
}

/// What `log.csv` says beyond the summary.
#[derive(Default)]
struct LogFacts {
    /// Falls of `true_in_contact` after the first contact, at tick resolution.
    drops: usize,
    /// Beam rate at the last tick before the first contact, rad/s.
    impact_rate_rad_s: Option<f64>,
    /// First time the beam is at its stop, s.
    stop_s: Option<f64>,
}

/// What one run gave.
struct Outcome {
    summary: Option<Json>,
    log: Option<LogFacts>,
    error: Option<String>,
}

fn main() -> Result<()> {
    let (out, approach) = parse_args()?;
    let start = Instant::now();
    let scenes = out.join("scenes");
    std::fs::create_dir_all(&scenes)
        .with_context(|| format!("cannot create {}", scenes.display()))?;
    let bases = CONTROLLERS
        .iter()
        .map(|(_, _, path)| Base::read(&forcelab_tests::repo_path(path)))
        .collect::<Result<Vec<_>>>()?;
    // The JIC's nominal case first: its impact speed sets the others' approach speed.
    let first = bases[0].variant(&out, 0, "aluminium", 0.0, None)?;
    let first_outcome = run_one(&first);
    let lever_m = bases[0].param("lever_m").unwrap_or(0.40);
    let measured = first_outcome
        .log
        .as_ref()
        .and_then(|l| l.impact_rate_rad_s)
        .map(|w| w.abs() * lever_m);
    let speed = approach.or(measured);
    let mut variants = Vec::new();
    for (i, base) in bases.iter().enumerate() {
        for environment in ENVIRONMENTS {
            for d0_deg in OFFSETS_DEG {
                variants.push(base.variant(&out, i, environment, d0_deg, speed)?);
            }
        }
    }
    let nominal = variants
        .iter()
        .position(|v| v.scene == first.scene)
        .context("the JIC's nominal variant is missing")?;
    let rest: Vec<&Variant> = variants
        .iter()
        .enumerate()
        .filter_map(|(i, v)| (i != nominal).then_some(v))
        .collect();
    let mut outcomes = run_all(&rest);
    outcomes.insert(nominal, first_outcome);
    let speed_note = match (approach, measured) {
        (Some(v), _) => format!("{v:.4} m/s (--approach-m-s)"),
        (None, Some(v)) => format!(
            "{v:.4} m/s, the JIC's tip speed before its first contact on aluminium at d0 = 0"
        ),
        (None, None) => "the scenes' own (the JIC's nominal run made no contact)".into(),
    };
    let wall_s = start.elapsed().as_secs_f64();
    let table = render(&variants, &outcomes, &speed_note, lever_m, wall_s);
    print!("{table}");
    let path = out.join("table.md");
    std::fs::write(&path, &table).with_context(|| format!("cannot write {}", path.display()))?;
    eprintln!("table written to {}", path.display());
    let failed = outcomes.iter().filter(|o| o.error.is_some()).count();
    if failed > 0 {
        bail!(
            "{failed} of {} runs failed (listed under the table)",
            outcomes.len()
        );
    }
    Ok(())
}

fn parse_args() -> Result<(PathBuf, Option<f64>)> {
    const USAGE: &str = "usage: jic_compare [--out DIR] [--approach-m-s V]";
    let mut args = std::env::args().skip(1);
    let mut out = forcelab_tests::repo_path("out/jic_compare");
    let mut approach = None;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out = PathBuf::from(args.next().context("--out needs a directory")?),
            "--approach-m-s" => {
                let v: f64 = args
                    .next()
                    .context("--approach-m-s needs a speed")?
                    .parse()
                    .context("--approach-m-s: not a number")?;
                if !(v.is_finite() && v > 0.0) {
                    bail!("--approach-m-s must be > 0, found {v}");
                }
                approach = Some(v);
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                std::process::exit(0);
            }
            other => bail!("unknown argument `{other}`; {USAGE}"),
        }
    }
    Ok((out, approach))
}

/// A base scene, parsed.
struct Base {
    path: PathBuf,
    scene: Table,
}

fn table_mut<'a>(t: &'a mut Table, key: &str) -> Result<&'a mut Table> {
    t.get_mut(key)
        .and_then(Value::as_table_mut)
        .ok_or_else(|| anyhow!("the scene has no [{key}] table"))
}

fn as_number(v: &Value) -> Option<f64> {
    v.as_float().or_else(|| v.as_integer().map(|i| i as f64))
}

fn vec3(env: &Table, key: &str) -> Result<[f64; 3]> {
    let numbers: Vec<f64> = env
        .get(key)
        .and_then(Value::as_array)
        .ok_or_else(|| anyhow!("`environment.{key}` is missing or not an array"))?
        .iter()
        .map(as_number)
        .collect::<Option<_>>()
        .ok_or_else(|| anyhow!("`environment.{key}` holds something other than numbers"))?;
    <[f64; 3]>::try_from(numbers).map_err(|_| anyhow!("`environment.{key}` is not 3 numbers"))
}

/// `m10`, `0`, `p10`: an offset in file names.
fn offset_label(d0_deg: f64) -> String {
    let sign = match d0_deg.partial_cmp(&0.0) {
        Some(std::cmp::Ordering::Less) => "m",
        Some(std::cmp::Ordering::Greater) => "p",
        _ => "",
    };
    format!("{sign}{:.0}", d0_deg.abs())
}

impl Base {
    fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let scene = toml::from_str(&text)
            .with_context(|| format!("{} is not valid TOML", path.display()))?;
        Ok(Self {
            path: path.to_path_buf(),
            scene,
        })
    }

    /// A number of `[controller.params]`.
    fn param(&self, key: &str) -> Option<f64> {
        let params = self.scene.get("controller")?.get("params")?;
        params.get(key).and_then(as_number)
    }

    /// Writes the variant of controller `index` into `out/scenes/`.
    fn variant(
        &self,
        out: &Path,
        index: usize,
        environment: &'static str,
        d0_deg: f64,
        approach_m_s: Option<f64>,
    ) -> Result<Variant> {
        let (controller, key, _) = CONTROLLERS[index];
        let name = format!("{key}_{environment}_d0_{}", offset_label(d0_deg));
        let scene = self
            .edit(&name, environment, d0_deg, approach_m_s)
            .with_context(|| format!("cannot make {name} from {}", self.path.display()))?;
        let path = out.join("scenes").join(format!("{name}.toml"));
        std::fs::write(&path, toml::to_string(&scene)?)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Variant {
            controller,
            environment,
            d0_deg,
            scene: path,
            out: out.join("runs").join(&name),
        })
    }

    /// The base scene with its name, environment, surface offset and (for a scene with an
    /// `approach_velocity_m_s`) approach speed replaced, and its relative paths made absolute.
    fn edit(
        &self,
        name: &str,
        preset: &str,
        d0_deg: f64,
        approach_m_s: Option<f64>,
    ) -> Result<Table> {
        let mut scene = self.scene.clone();
        scene.insert("name".into(), Value::String(name.into()));
        scene.remove("output");
        let dir = self
            .path
            .parent()
            .context("the base scene has no directory")?;
        absolute_paths(&mut scene, dir)?;
        let q0 = table_mut(&mut scene, "robot")?
            .get("initial_q")
            .and_then(|q| q.as_table()?.values().next().and_then(as_number))
            .unwrap_or(0.0);
        let env = table_mut(&mut scene, "environment")?;
        if preset == "aluminium" {
            if env.get("preset").and_then(Value::as_str) != Some("aluminium") {
                bail!("the base scene's block is not the aluminium preset");
            }
        } else {
            env.insert("preset".into(), Value::String(preset.into()));
            for key in ["stiffness_n_m", "damping_n_s_m", "mass_kg"] {
                env.remove(key);
            }
        }
        let (s, c) = d0_deg.to_radians().sin_cos();
        let mut radius_m = 0.0;
        for key in ["surface_point_m", "surface_normal"] {
            let v = vec3(env, key)?;
            if key == "surface_point_m" {
                radius_m = v[0].hypot(v[1]);
            }
            let rotated = [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]];
            let array = rotated.iter().map(|x| Value::Float(*x)).collect();
            env.insert(key.into(), Value::Array(array));
        }
        let f_d = reference_n(preset);
        let force = table_mut(table_mut(&mut scene, "references")?, "force_n")?;
        force.insert("value".into(), Value::Float(f_d));
        if preset == "soft_spring" {
            let duration = scene.get("duration_s").and_then(as_number).unwrap_or(0.0);
            scene.insert(
                "duration_s".into(),
                Value::Float(duration.max(SPRING_DURATION_S)),
            );
        }
        let params = table_mut(table_mut(&mut scene, "controller")?, "params")?;
        if params.contains_key("f_d_n") {
            params.insert("f_d_n".into(), Value::Float(f_d));
        }
        if let (Some(v), true) = (approach_m_s, params.contains_key("approach_velocity_m_s")) {
            params.insert("approach_velocity_m_s".into(), Value::Float(v));
            let arrival_s = (d0_deg.to_radians() - q0) * radius_m / v;
            let duration = scene.get("duration_s").and_then(as_number).unwrap_or(0.0);
            let needed = (arrival_s + CONTACT_TIME_S).ceil();
            if needed > duration {
                scene.insert("duration_s".into(), Value::Float(needed));
            }
        }
        Ok(scene)
    }
}

/// Relative paths of the scene (resolved against its directory by the loader) made absolute,
/// so that the variant can live anywhere: `robot.urdf`, `robot.package_paths`, a plugin given
/// as a path, and the `*_path` controller parameters.
fn absolute_paths(scene: &mut Table, dir: &Path) -> Result<()> {
    let fix = |v: &mut Value| {
        if let Value::String(s) = v {
            if Path::new(s.as_str()).is_relative() {
                *s = dir.join(s.as_str()).display().to_string();
            }
        }
    };
    let robot = table_mut(scene, "robot")?;
    if let Some(urdf) = robot.get_mut("urdf") {
        fix(urdf);
    }
    if let Some(Value::Array(paths)) = robot.get_mut("package_paths") {
        paths.iter_mut().for_each(fix);
    }
    let controller = table_mut(scene, "controller")?;
    if let Some(plugin) = controller.get_mut("plugin") {
        let is_path = plugin.as_str().is_some_and(|p| {
            p.contains(['/', '\\']) || [".so", ".dylib", ".dll"].iter().any(|e| p.ends_with(e))
        });
        if is_path {
            fix(plugin);
        }
    }
    if let Some(Value::Table(params)) = controller.get_mut("params") {
        params
            .iter_mut()
            .filter(|(key, _)| key.ends_with("_path"))
            .for_each(|(_, value)| fix(value));
    }
    Ok(())
}

/// Runs every variant, on as many threads as there are cores.
fn run_all(variants: &[&Variant]) -> Vec<Outcome> {
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Outcome>>> = Mutex::new(variants.iter().map(|_| None).collect());
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    std::thread::scope(|scope| {
        for _ in 0..threads.min(variants.len()) {
            scope.spawn(|| {
                let next = || {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    variants.get(i).map(|v| (i, v))
                };
                while let Some((i, v)) = next() {
                    let outcome = run_one(v);
                    if let Ok(mut r) = results.lock() {
                        r[i] = Some(outcome);
                    }
                }
            });
        }
    });
    let results = results.into_inner().unwrap_or_else(|e| e.into_inner());
    results
        .into_iter()
        .map(|o| {
            o.unwrap_or(Outcome {
                summary: None,
                log: None,
                error: Some("not run (a worker thread panicked)".into()),
            })
        })
        .collect()
}

fn run_one(v: &Variant) -> Outcome {
    // No stale summary from an earlier run may stand in for this one.
    let _ = std::fs::remove_dir_all(&v.out);
    let run = forcelab_scene::load_scene(&v.scene)
        .map_err(forcelab_runtime::RunError::from)
        .and_then(|scene| {
            let options = forcelab_runtime::RunOptions {
                out_dir: Some(v.out.clone()),
                search: None,
            };
            forcelab_runtime::run_scene(&scene, &options, &mut forcelab_runtime::Quiet)
        });
    let summary = read_json(&v.out.join("summary.json"));
    let error = match (&run, &summary) {
        (Err(e), _) => Some(e.to_string()),
        (Ok(_), Err(e)) => Some(format!("{e:#}")),
        _ => None,
    };
    eprintln!("{} {}", v.scene.display(), error.as_deref().unwrap_or("ok"));
    Outcome {
        summary: summary.ok(),
        log: read_log(&v.out.join("log.csv")).ok(),
        error,
    }
}

fn read_json(path: &Path) -> Result<Json> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    serde_json::from_str(&text).with_context(|| format!("{} is not JSON", path.display()))
}

fn read_log(path: &Path) -> Result<LogFacts> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().context("empty log")?.split(',').collect();
    let column = |pick: &dyn Fn(&str) -> bool| {
        header
            .iter()
            .position(|h| pick(h))
            .with_context(|| format!("{}: a column is missing", path.display()))
    };
    let time = column(&|h| h == "time_s")?;
    let contact = column(&|h| h == "true_in_contact")?;
    let q = column(&|h| h.starts_with("q_") && h.ends_with("_rad"))?;
    let qd = column(&|h| h.starts_with("true_qd_"))?;
    let mut facts = LogFacts::default();
    let (mut touched, mut last_contact, mut last_qd) = (false, false, 0.0);
    for line in lines {
        let row: Vec<f64> = line
            .split(',')
            .map(|v| v.parse().unwrap_or(f64::NAN))
            .collect();
        let value = |i: usize| row.get(i).copied().unwrap_or(f64::NAN);
        let now = value(contact) >= 0.5;
        if now && !touched {
            touched = true;
            facts.impact_rate_rad_s = Some(last_qd);
        }
        facts.drops += usize::from(last_contact && !now);
        if facts.stop_s.is_none() && value(q) >= BEAM_STOP_RAD - 1e-3 {
            facts.stop_s = Some(value(time));
        }
        (last_contact, last_qd) = (now, value(qd));
    }
    Ok(facts)
}

fn number(summary: &Json, key: &str) -> Option<f64> {
    summary.get(key).and_then(Json::as_f64)
}

fn fmt(x: Option<f64>, digits: usize) -> String {
    x.map_or_else(|| "–".into(), |v| format!("{v:.digits$}"))
}

/// One table row.
fn row(v: &Variant, o: &Outcome, lever_m: f64) -> String {
    let d0 = match offset_label(v.d0_deg).as_str() {
        "0" => "0".to_string(),
        _ => format!("{:+.0}", v.d0_deg),
    };
    let lead = format!("| {} | {} | {d0} |", v.controller, v.environment);
    let (Some(s), None) = (&o.summary, &o.error) else {
        return format!("{lead} run error |{}", " – |".repeat(9));
    };
    let first = number(s, "first_contact_time_s");
    let log = o.log.as_ref();
    let speed = log
        .and_then(|l| l.impact_rate_rad_s)
        .map(|w| w.abs() * lever_m);
    let final_n = number(s, "final_force_n");
    let error = match (final_n, number(s, "steady_state_error_rel")) {
        (Some(f), Some(rel)) => format!(
            "{:+.3} ({:+.1} %)",
            f - reference_n(v.environment),
            -100.0 * rel
        ),
        _ => "–".into(),
    };
    let losses = s
        .get("contact_losses")
        .and_then(Json::as_u64)
        .map(|n| n.to_string())
        .or_else(|| log.map(|l| format!("{} (log)", l.drops)))
        .unwrap_or_else(|| "–".into());
    let saturations = s
        .get("torque_saturations")
        .and_then(Json::as_u64)
        .map_or_else(|| "–".into(), |n| n.to_string());
    let stop = match log.map(|l| l.stop_s) {
        Some(Some(t)) => format!("yes ({t:.2} s)"),
        Some(None) => "no".into(),
        None => "–".into(),
    };
    let Some(first) = first else {
        return format!("{lead} never | – | – | – | – | – | – | {saturations} | {stop} |");
    };
    format!(
        "{lead} {first:.2} | {} | {} | {} | {} | {error} | {losses} | {saturations} | {stop} |",
        fmt(speed, 3),
        fmt(number(s, "peak_contact_force_n"), 1),
        fmt(number(s, "settle_time_s"), 3),
        fmt(final_n, 3),
    )
}

fn render(
    variants: &[Variant],
    outcomes: &[Outcome],
    speed_note: &str,
    lever_m: f64,
    wall_s: f64,
) -> String {
    let mut t = String::new();
    t.push_str(
        "| controller | environment | d0 (deg) | first contact (s) | impact speed (m/s) | peak contact force (N) | settle time (s) | final force (N) | force error, last 20 % (N, %) | contact losses | saturations | beam at its stop |\n",
    );
    t.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (v, o) in variants.iter().zip(outcomes) {
        let _ = writeln!(t, "{}", row(v, o, lever_m));
    }
    let _ = writeln!(
        t,
        "\nf_d = 4 N (1 N on the soft spring, runs of at least {SPRING_DURATION_S} s); every controller expects the face at q = 0. Approach speed of the \
         explicit-force runs: {speed_note}. Impact speed: tip speed at the last tick before first \
         contact (|q̇| × {lever_m} m). Peak: `peak_contact_force_n`, the largest true normal contact force \
         of the run (physics-step resolution; it includes the beam hitting its {BEAM_STOP_RAD} rad \
         stop). Settle: `settle_time_s`, from first contact to the last tick outside f_d ± 5 % (– \
         never settles). Final force and error: mean `force_measured_n` over the last 20 % of the \
         ticks after first contact, minus f_d (percent: −`steady_state_error_rel`). Contact losses: \
         `contact_losses`, separations ≥ 0.5 ms after first contact. Saturations: \
         `torque_saturations` (torque limit, or rate-command limit for the JIC). {} runs, {wall_s:.1} s wall.",
        outcomes.len()
    );
    let notes: Vec<String> = variants
        .iter()
        .zip(outcomes)
        .filter_map(|(v, o)| Some(format!("- {}: {}", v.scene.display(), o.error.as_ref()?)))
        .collect();
    if !notes.is_empty() {
        let _ = writeln!(t, "\nRun errors:\n{}", notes.join("\n"));
    }
    t
}
