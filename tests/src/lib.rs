//! End-to-end tests of forcelab: shared helpers for the test files in `tests/tests/`.
//!
//! - locating the repository, the cargo profile directory (`target/release`), the `forcelab`
//!   binary and the plugin libraries ([`repo_root`], [`profile_dir`], [`require_plugins`]);
//! - unique temporary directories that hold generated scenes and run outputs ([`TempDir`]);
//! - running a scene through the library ([`run_scene_file`]) or the binary ([`forcelab`]);
//! - reading `log.csv` columns by name ([`Csv`]);
//! - building the PI force law FMU of `tests/fixtures/fmu/` ([`fmu::build_pi_force_fmu`]).
//!
//! The tests need the release build of the whole workspace (the plugins are `cdylib`s that no
//! test depends on): `cargo build --release --workspace && cargo test --release --workspace`.

#![forbid(unsafe_code)]

pub mod fmu;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicUsize, Ordering};

/// The command that builds everything the tests load from disk.
pub const BUILD_COMMAND: &str =
    "cargo build --release --workspace && cargo test --release --workspace";

/// The plugins the tests load by name.
pub const PLUGINS: [&str; 5] = [
    "joint_pd",
    "torque_playback",
    "c_joint_pd",
    "cpp_joint_pd",
    "test_faults",
];

/// The repository root (the parent of this crate's directory).
pub fn repo_root() -> PathBuf {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent()
        .map_or_else(|| here.to_path_buf(), Path::to_path_buf)
}

/// A file of the repository, by its path relative to the root.
pub fn repo_path(relative: &str) -> PathBuf {
    repo_root().join(relative)
}

/// A file of `tests/fixtures/`.
pub fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fixtures")
        .join(name)
}

/// The cargo profile directory the running test executable was built into
/// (`target/release` for `target/release/deps/<test>-<hash>`).
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe()
        .unwrap_or_else(|e| panic!("cannot locate the test executable: {e}"));
    let deps = exe
        .parent()
        .unwrap_or_else(|| panic!("test executable {} has no directory", exe.display()));
    let dir = if deps.file_name().is_some_and(|n| n == "deps") {
        deps.parent().unwrap_or(deps)
    } else {
        deps
    };
    dir.to_path_buf()
}

/// The platform's file name of plugin `name` (`lib<name>.so` on Linux).
pub fn plugin_file(name: &str) -> String {
    format!(
        "{}{name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// Panics with the build command unless every plugin of [`PLUGINS`] and the `forcelab` binary
/// are in [`profile_dir`].
pub fn require_plugins() {
    let dir = profile_dir();
    let mut missing: Vec<String> = PLUGINS
        .iter()
        .map(|p| dir.join(plugin_file(p)))
        .chain(std::iter::once(binary_path()))
        .filter(|p| !p.is_file())
        .map(|p| p.display().to_string())
        .collect();
    if !missing.is_empty() {
        missing.sort();
        panic!(
            "missing build outputs: {}; these tests load the plugins and the binary from disk: run `{BUILD_COMMAND}`",
            missing.join(", ")
        );
    }
}

/// The `forcelab` binary of this profile.
pub fn binary_path() -> PathBuf {
    profile_dir().join(format!("forcelab{}", std::env::consts::EXE_SUFFIX))
}

/// Runs the `forcelab` binary with `args` (working directory: the repository root).
pub fn forcelab(args: &[&std::ffi::OsStr]) -> Output {
    require_plugins();
    Command::new(binary_path())
        .args(args)
        .current_dir(repo_root())
        .env_remove("FORCELAB_PLUGIN_PATH")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", binary_path().display()))
}

/// `forcelab run SCENE --out OUT --quiet`; returns (exit code, stdout, stderr).
pub fn forcelab_run(scene: &Path, out: &Path) -> (Option<i32>, String, String) {
    let output = forcelab(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--quiet".as_ref(),
    ]);
    text_of(&output)
}

/// `forcelab check SCENE`; returns (exit code, stdout, stderr).
pub fn forcelab_check(scene: &Path) -> (Option<i32>, String, String) {
    text_of(&forcelab(&["check".as_ref(), scene.as_os_str()]))
}

fn text_of(output: &Output) -> (Option<i32>, String, String) {
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

/// Loads and runs a scene file through the library into `out`.
pub fn run_scene_file(
    scene: &Path,
    out: &Path,
) -> Result<forcelab_runtime::RunReport, forcelab_runtime::RunError> {
    require_plugins();
    let scene = forcelab_scene::load_scene(scene)?;
    let options = forcelab_runtime::RunOptions {
        out_dir: Some(out.to_path_buf()),
        search: None,
    };
    forcelab_runtime::run_scene(&scene, &options, &mut forcelab_runtime::Quiet)
}

/// Runs a copy of the bundled scene `scene` (relative to the repository) with `timing_keys`
/// (TOML lines) added to its `[timing]`, written to `dir` as `name.toml` (its robot and table
/// paths made absolute), through the library into `dir/name`; returns that directory.
pub fn run_bundled_variant(dir: &TempDir, scene: &str, name: &str, timing_keys: &str) -> PathBuf {
    let path = repo_path(scene);
    let text = std::fs::read_to_string(&path).expect("scene");
    let scene_dir = path.parent().expect("scene dir");
    let text = text
        .replace(
            "\"../../robots/",
            &format!("\"{}/", toml_path(&repo_path("robots")).trim_matches('"')),
        )
        .replace(
            "\"rate_table.csv\"",
            &toml_path(&scene_dir.join("rate_table.csv")),
        )
        .replacen("[timing]", &format!("[timing]\n{timing_keys}"), 1);
    let file = dir.write(&format!("{name}.toml"), &text);
    let out = dir.join(name);
    run_scene_file(&file, &out).unwrap_or_else(|e| panic!("{scene} {name}: {e}"));
    out
}

/// The mean true contact force over the last 0.5 s of a run's log, N (the press's held force).
pub fn held_force_n(out: &Path) -> f64 {
    let log = Csv::log(out);
    let (t, f) = (log.col("time_s"), log.col("true_contact_force_n"));
    let end = t.last().copied().unwrap_or(0.0);
    let held: Vec<f64> = t
        .iter()
        .zip(&f)
        .filter(|(t, _)| **t >= end - 0.5)
        .map(|(_, f)| *f)
        .collect();
    held.iter().sum::<f64>() / held.len() as f64
}

/// Reads `summary.json` of a run.
pub fn read_summary(out: &Path) -> serde_json::Value {
    read_json(out, "summary.json")
}

/// Reads `manifest.json` of a run.
pub fn read_manifest(out: &Path) -> serde_json::Value {
    read_json(out, "manifest.json")
}

/// Reads the JSON file `name` of a run's output folder.
fn read_json(out: &Path, name: &str) -> serde_json::Value {
    let path = out.join(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{} is not JSON: {e}", path.display()))
}

/// A TOML basic string holding `path` (quotes and backslashes escaped).
pub fn toml_path(path: &Path) -> String {
    let text = path.display().to_string();
    format!("\"{}\"", text.replace('\\', "\\\\").replace('"', "\\\""))
}

/// A unique temporary directory, removed on drop unless the test panicked or
/// `FORCELAB_KEEP_TEST_OUTPUT` is set (then its path is printed).
#[derive(Debug)]
pub struct TempDir {
    path: PathBuf,
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

impl TempDir {
    /// Creates `<tmp>/forcelab-tests-<pid>-<n>-<label>`.
    pub fn new(label: &str) -> Self {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let path =
            std::env::temp_dir().join(format!("forcelab-tests-{}-{n}-{label}", std::process::id()));
        if path.exists() {
            let _ = std::fs::remove_dir_all(&path);
        }
        std::fs::create_dir_all(&path)
            .unwrap_or_else(|e| panic!("cannot create {}: {e}", path.display()));
        Self { path }
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// A path inside the directory.
    pub fn join(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    /// Writes `text` to `name` inside the directory and returns its path.
    pub fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.join(name);
        std::fs::write(&path, text)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        if std::thread::panicking() || std::env::var_os("FORCELAB_KEEP_TEST_OUTPUT").is_some() {
            eprintln!("test output kept in {}", self.path.display());
        } else {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }
}

/// A `log.csv` read into memory: a header and rows of numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Csv {
    /// The file it came from.
    pub path: PathBuf,
    /// Column names.
    pub header: Vec<String>,
    /// Rows, one value per column.
    pub rows: Vec<Vec<f64>>,
}

impl Csv {
    /// Reads a CSV of numbers with a header line.
    pub fn read(path: &Path) -> Self {
        let text = std::fs::read_to_string(path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        let mut lines = text.lines();
        let header: Vec<String> = lines
            .next()
            .unwrap_or_else(|| panic!("{} is empty", path.display()))
            .split(',')
            .map(str::to_owned)
            .collect();
        let rows = lines
            .enumerate()
            .map(|(i, line)| {
                let row: Vec<f64> = line
                    .split(',')
                    .map(|v| {
                        v.parse().unwrap_or_else(|e| {
                            panic!("{}:{}: `{v}` is not a number: {e}", path.display(), i + 2)
                        })
                    })
                    .collect();
                assert_eq!(
                    row.len(),
                    header.len(),
                    "{}:{}: wrong number of values",
                    path.display(),
                    i + 2
                );
                row
            })
            .collect();
        Self {
            path: path.to_path_buf(),
            header,
            rows,
        }
    }

    /// Reads `log.csv` of the run in `out`.
    pub fn log(out: &Path) -> Self {
        Self::read(&out.join("log.csv"))
    }

    /// Index of column `name`; panics with the list of columns if there is none.
    pub fn index(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| {
                panic!(
                    "{} has no column `{name}`; columns: {}",
                    self.path.display(),
                    self.header.join(", ")
                )
            })
    }

    /// The values of column `name`.
    pub fn col(&self, name: &str) -> Vec<f64> {
        let i = self.index(name);
        self.rows.iter().map(|r| r[i]).collect()
    }

    /// Names of the columns that start with `prefix`, in order.
    pub fn names_with_prefix(&self, prefix: &str) -> Vec<String> {
        self.header
            .iter()
            .filter(|h| h.starts_with(prefix))
            .cloned()
            .collect()
    }
}

/// The largest absolute value of `a[i] − b[i]`.
pub fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "series of different lengths");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The beam rig (`robots/beam_rig/beam_rig.urdf`, one revolute joint `beam_joint` about z, the
/// swing horizontal so gravity puts no torque on it) in free space: no sensor, no environment.
/// `controller` is the `[controller]` table and anything after it (params, references...).
pub fn beam_scene(name: &str, duration_s: f64, initial_q: f64, controller: &str) -> String {
    format!(
        r#"name = "{name}"
duration_s = {duration_s:?}
seed = 3

[timing]
control_rate_hz = 1000.0

[robot]
urdf = {urdf}

[robot.initial_q]
beam_joint = {initial_q:?}

{controller}
"#,
        urdf = toml_path(&repo_path("robots/beam_rig/beam_rig.urdf")),
    )
}

/// The DD Arm II (`robots/dd_arm_ii`) in free space (no environment) with the compliant
/// strain-gauge joint `tool_mount`, holding `initial_q` (joint name, rad) under `joint_pd`
/// with gravity compensation at `rate_hz`; `extra` is appended (realism sections...).
pub fn dd_arm_hold_scene(
    name: &str,
    duration_s: f64,
    rate_hz: f64,
    initial_q: &[(&str, f64)],
    extra: &str,
) -> String {
    let q: String = initial_q
        .iter()
        .map(|(j, v)| format!("{j} = {v:?}\n"))
        .collect();
    format!(
        r#"name = "{name}"
duration_s = {duration_s:?}
seed = 5

[timing]
control_rate_hz = {rate_hz:?}

[robot]
urdf = {urdf}
tool_link = "tcp"

[robot.initial_q]
{q}
[robot.sensor]
joint = "tool_mount"

[controller]
plugin = "joint_pd"

[controller.params]
kp_nm_rad = [2000.0, 4000.0, 2000.0, 50.0, 50.0, 10.0]
kd_nm_s_rad = [150.0, 250.0, 100.0, 2.0, 2.0, 0.3]
velocity_window = [5, 5, 5, 3, 3, 3]

{extra}
"#,
        urdf = toml_path(&repo_path("robots/dd_arm_ii/dd_arm_ii.urdf")),
    )
}

/// Parses scene `text` (written to `dir` as `name.toml`) and runs it into `dir/name` with
/// `observer`.
pub fn run_scene_text(
    dir: &TempDir,
    name: &str,
    text: &str,
    observer: &mut dyn forcelab_runtime::RunObserver,
) -> Result<forcelab_runtime::RunReport, forcelab_runtime::RunError> {
    require_plugins();
    let path = dir.write(&format!("{name}.toml"), text);
    let scene = forcelab_scene::load_scene(&path)?;
    let options = forcelab_runtime::RunOptions {
        out_dir: Some(dir.join(name)),
        search: None,
    };
    forcelab_runtime::run_scene(&scene, &options, observer)
}

/// Mean and (sample) standard deviation of `x`.
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0).max(1.0);
    (mean, var.sqrt())
}
