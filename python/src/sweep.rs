//! `forcelab.sweep`: a sweep file's variants, each run as its own `python -m forcelab run`
//! process (so a crashing plugin ends only its variant) on `forcelab-sweep`'s worker pool,
//! writing what `forcelab sweep` writes. The GIL is released while the pool runs.

use crate::errors::{RunError, SceneError};
use forcelab_runtime::{RunStatus, Summary};
use forcelab_sweep::{Finished, SweepObserver, SweepRow, SweepRun, VariantRunner};
use pyo3::prelude::*;
use std::os::unix::process::ExitStatusExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How often a variant with a `timeout` is looked at.
const WAIT_INTERVAL: Duration = Duration::from_millis(10);

/// Runs a variant as `PYTHON -m forcelab run SCENE --out DIR --quiet`, killed after `timeout`,
/// with `FORCELAB_PLUGIN_PATH` set to where plugins are looked up for the base scenes (a
/// variant's resolved scene lies in the output directory, away from the base's checkout).
struct PythonRunner {
    python: PathBuf,
    timeout_s: Option<f64>,
    plugin_path: std::ffi::OsString,
}

/// A signal's name (`SIGSEGV`), or its number.
fn signal_name(signal: i32) -> String {
    signal_hook::low_level::signal_name(signal)
        .map_or_else(|| format!("signal {signal}"), str::to_string)
}

/// The outputs of a variant whose process died without writing `summary.json` (a plugin
/// that crashed the interpreter, or a kill at `timeout`), made whole as `forcelab run`'s
/// supervisor makes them: `log.csv` cut after its last complete row, `summary.json` with
/// `status`, `error` and the ticks those rows hold, `plot.png` drawn from them. Returns the
/// error.
fn keep_outputs(scene: &Path, dir: &Path, status: RunStatus, what: &str, wall_s: f64) -> String {
    let log = dir.join("log.csv");
    let rows = forcelab_runtime::repair_log(dir)
        .and_then(|exists| {
            exists
                .then(|| forcelab_runtime::count_rows(&log))
                .transpose()
        })
        .ok()
        .flatten();
    let timing = forcelab_scene::load_scene(scene).ok().map(|s| s.timing);
    let (period_s, steps) = timing.map_or((0.0, 0), |t| (t.control_period_s, t.steps_per_tick));
    let ticks = rows.unwrap_or(0);
    let when = match rows {
        Some(0) | None => "before its first tick".to_string(),
        Some(n) => format!(
            "after tick {} (t = {:.6} s), the last row of log.csv",
            n - 1,
            (n - 1) as f64 * period_s
        ),
    };
    let error = format!("{what} {when}");
    let sim_time_s = ticks as f64 * period_s;
    let summary = Summary {
        status,
        error: Some(error.clone()),
        sim_time_s,
        physics_steps: ticks * u64::from(steps),
        control_ticks: ticks,
        wall_time_s: wall_s,
        real_time_factor: if wall_s > 0.0 {
            sim_time_s / wall_s
        } else {
            0.0
        },
        ..Summary::default()
    };
    // What cannot be written leaves the row's status and error, from the exit, in sweep.csv.
    let _ = forcelab_runtime::write_json(&dir.join("summary.json"), &summary);
    if ticks > 0 {
        let _ = forcelab_runtime::plot_run(dir);
    }
    error
}

/// How a variant's process ended: its exit code, the signal that killed it, its stderr.
struct Exit {
    code: Option<i32>,
    signal: Option<i32>,
    stderr: String,
}

impl PythonRunner {
    fn wait(&self, mut child: std::process::Child, start: Instant) -> Exit {
        let limit = self.timeout_s.map(Duration::from_secs_f64);
        let mut timed_out = false;
        loop {
            match child.try_wait() {
                Ok(Some(_)) => break,
                Ok(None) if limit.is_some_and(|l| start.elapsed() > l) => {
                    // A child that cannot be killed has exited already.
                    let _ = child.kill();
                    timed_out = true;
                    break;
                }
                Ok(None) => std::thread::sleep(WAIT_INTERVAL),
                Err(e) => {
                    return Exit {
                        code: None,
                        signal: None,
                        stderr: format!("cannot wait for the run: {e}"),
                    }
                }
            }
        }
        match child.wait_with_output() {
            Ok(_) if timed_out => Exit {
                code: Some(4),
                signal: None,
                stderr: format!(
                    "the run reached its wall-clock limit of {} s and was killed",
                    self.timeout_s.unwrap_or_default()
                ),
            },
            Ok(o) => Exit {
                code: o.status.code(),
                signal: o.status.signal(),
                stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
            },
            Err(e) => Exit {
                code: None,
                signal: None,
                stderr: format!("cannot wait for the run: {e}"),
            },
        }
    }
}

impl VariantRunner for PythonRunner {
    fn run(&self, scene: &Path, dir: &Path) -> Finished {
        let start = Instant::now();
        let spawned = Command::new(&self.python)
            .env("FORCELAB_PLUGIN_PATH", &self.plugin_path)
            .args(["-m", "forcelab", "run"])
            .arg(scene)
            .arg("--out")
            .arg(dir)
            .arg("--quiet")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn();
        let Exit {
            code,
            signal,
            mut stderr,
        } = match spawned {
            Ok(child) => self.wait(child, start),
            Err(e) => {
                return Finished {
                    code: None,
                    stderr: format!("cannot start {}: {e}", self.python.display()),
                    wall_s: start.elapsed().as_secs_f64(),
                }
            }
        };
        let wall_s = start.elapsed().as_secs_f64();
        let ended = match (code, signal) {
            _ if dir.join("summary.json").is_file() => None,
            (None, Some(signal)) => Some((
                RunStatus::Crashed,
                format!(
                    "the variant's Python process died of {}",
                    signal_name(signal)
                ),
            )),
            (Some(4), _) => Some((RunStatus::Timeout, stderr.trim().to_string())),
            _ => None,
        };
        if let Some((status, what)) = ended {
            stderr.push('\n');
            stderr.push_str(&keep_outputs(scene, dir, status, &what, wall_s));
        }
        Finished {
            code,
            stderr,
            wall_s,
        }
    }
}

/// Progress to a Python callable `f(done, total)` and Ctrl-C, looked at with the GIL taken
/// for that moment.
struct PyObserver {
    progress: Option<Py<PyAny>>,
    interrupt: Option<PyErr>,
    warnings: Vec<String>,
}

impl SweepObserver for PyObserver {
    fn finished(&mut self, _row: &SweepRow, done: usize, _failed: usize, total: usize) {
        if let Some(callback) = &self.progress {
            // A progress display that fails must not end the sweep.
            Python::attach(|py| {
                let _ = callback.call1(py, (done, total));
            });
        }
    }

    fn warning(&mut self, message: &str) {
        self.warnings.push(message.to_string());
    }

    fn should_stop(&mut self) -> bool {
        if self.interrupt.is_none() {
            self.interrupt = Python::attach(|py| py.check_signals().err());
        }
        self.interrupt.is_some()
    }
}

/// Runs the sweep file at `sweep` (every variant, or shard `shard` = (k, n)) with `jobs`
/// workers, each variant by `python`; returns the output directory. Ctrl-C stops starting
/// variants, writes the outputs, then raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (sweep, python, out=None, jobs=None, resume=false, timeout_s=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep(
    py: Python<'_>,
    sweep: PathBuf,
    python: PathBuf,
    out: Option<PathBuf>,
    jobs: Option<usize>,
    resume: bool,
    timeout_s: Option<f64>,
    progress: Option<Py<PyAny>>,
) -> PyResult<PathBuf> {
    let file = forcelab_sweep::load_sweep(&sweep)
        .map_err(|e| PyErr::new::<SceneError, _>(e.to_string()))?;
    let settings = SweepRun {
        out: out.unwrap_or_else(|| SweepRun::default_out(&file)),
        jobs: jobs.unwrap_or_else(SweepRun::default_jobs),
        shard: None,
        resume,
    };
    let base_dirs: Vec<&Path> = file.base_paths.iter().filter_map(|p| p.parent()).collect();
    let search = crate::sim::plugin_search_from(&base_dirs);
    let plugin_path = std::env::join_paths(&search.dirs)
        .map_err(|e| PyErr::new::<RunError, _>(format!("FORCELAB_PLUGIN_PATH: {e}")))?;
    let runner = PythonRunner {
        python,
        timeout_s,
        plugin_path,
    };
    let (result, observer) = py.detach(move || {
        let mut observer = PyObserver {
            progress,
            interrupt: None,
            warnings: Vec::new(),
        };
        let result = forcelab_sweep::run_sweep(&file, &settings, &runner, &mut observer)
            .map(|_| settings.out.clone());
        (result, observer)
    });
    crate::sim::warn_all(py, &observer.warnings)?;
    if let Some(interrupt) = observer.interrupt {
        return Err(interrupt);
    }
    result.map_err(|e| PyErr::new::<RunError, _>(e.to_string()))
}
