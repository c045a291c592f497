//! Runs from Python: `forcelab.run` (a whole run, the GIL released while Rust works) and
//! `forcelab.Simulation` (a run advanced by its caller), on the runtime's library API.

use crate::controller::{scene_controller, PyController};
use crate::errors::{run_error, RunError};
use crate::scene::{scene_arg, Scene};
use crate::values::param_of_python;
use forcelab_film::{VideoRecorder, VideoTarget};
use forcelab_runtime::{
    run_scene_with, Interruption, Manifest, PluginSearch, RunObserver, RunOptions,
    Simulation as EngineSimulation,
};
use forcelab_scene::{Scene as EngineScene, VideoSpec};
use pyo3::exceptions::{PyKeyError, PyKeyboardInterrupt};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// How often a run checks for Ctrl-C and reports progress to Python.
const PYTHON_CHECK_PERIOD: Duration = Duration::from_millis(50);

/// Where plugin names are looked up from Python: `FORCELAB_PLUGIN_PATH` (':'-separated),
/// the scene's directory, then `target/release` of the first directory above the scene that
/// holds a `Cargo.toml` (the checkout's own build). The Python interpreter's directory, which
/// `PluginSearch::standard` would add for a binary, holds no plugins.
pub fn plugin_search(scene: &EngineScene) -> PluginSearch {
    plugin_search_from(&[scene.dir.as_path()])
}

/// The search of [`plugin_search`] for scenes in each of `scene_dirs`.
pub fn plugin_search_from(scene_dirs: &[&Path]) -> PluginSearch {
    let mut dirs: Vec<PathBuf> = std::env::var_os("FORCELAB_PLUGIN_PATH")
        .map(|v| std::env::split_paths(&v).collect())
        .unwrap_or_default();
    for scene_dir in scene_dirs {
        dirs.push(scene_dir.to_path_buf());
        let dir = std::fs::canonicalize(scene_dir).unwrap_or_else(|_| scene_dir.to_path_buf());
        if let Some(root) = dir
            .ancestors()
            .find(|a| a.join("Cargo.toml").is_file() && a.join("target").join("release").is_dir())
        {
            dirs.push(root.join("target").join("release"));
        }
    }
    dirs.dedup();
    PluginSearch { dirs }
}

/// The directories `forcelab.run` searches for the scene's plugin, in order.
#[pyfunction]
pub fn plugin_search_dirs(scene: &Bound<'_, PyAny>) -> PyResult<Vec<PathBuf>> {
    Ok(plugin_search(&scene_arg(scene)?.scene).dirs)
}

fn options(scene: &EngineScene, out: Option<PathBuf>) -> RunOptions {
    RunOptions {
        out_dir: out,
        search: Some(plugin_search(scene)),
    }
}

/// The observer of a run from Python: progress to a Python callable and Ctrl-C, each looked
/// at every [`PYTHON_CHECK_PERIOD`] with the GIL taken for that moment.
struct PyObserver {
    progress: Option<Py<PyAny>>,
    /// Films the run (`video=`).
    video: Option<VideoRecorder>,
    last_check: Instant,
    /// The `KeyboardInterrupt` that stops the run, re-raised once its outputs are written.
    interrupt: Option<PyErr>,
    started: bool,
    warnings: Vec<String>,
}

impl PyObserver {
    fn new(progress: Option<Py<PyAny>>) -> Self {
        Self {
            progress,
            video: None,
            last_check: Instant::now(),
            interrupt: None,
            started: false,
            warnings: Vec::new(),
        }
    }
}

impl RunObserver for PyObserver {
    fn started(&mut self, _manifest: &Manifest) {
        self.started = true;
    }

    fn warning(&mut self, message: &str) {
        self.warnings.push(message.to_string());
    }

    fn after_step(&mut self, view: &forcelab_runtime::StepView<'_>) {
        if let Some(video) = &mut self.video {
            video.after_step(view);
        }
    }

    fn progress(&mut self, sim_time_s: f64, duration_s: f64) {
        let end = sim_time_s >= duration_s;
        if !end && self.last_check.elapsed() < PYTHON_CHECK_PERIOD {
            return;
        }
        self.last_check = Instant::now();
        Python::attach(|py| {
            if let Err(e) = py.check_signals() {
                self.interrupt = Some(e);
            }
            if let Some(callback) = &self.progress {
                // A progress display that fails must not end the run.
                let _ = callback.call1(py, (sim_time_s, duration_s));
            }
        });
    }

    fn should_stop(&self) -> bool {
        self.interrupt.is_some()
    }

    fn interruption(&self) -> Option<Interruption> {
        self.interrupt
            .as_ref()
            .map(|_| Interruption::Signal("KeyboardInterrupt (SIGINT)".into()))
    }
}

/// The error of a run that could not start, with the Python controller's exception (if it
/// raised one) as its cause.
fn start_error(py: Python<'_>, e: &forcelab_runtime::RunError, cause: Option<PyErr>) -> PyErr {
    let err = run_error(e);
    if let Some(cause) = cause {
        err.set_cause(py, Some(cause));
    }
    err
}

fn take(slot: &Arc<Mutex<Option<PyErr>>>) -> Option<PyErr> {
    slot.lock().ok().and_then(|mut s| s.take())
}

pub(crate) fn warn_all(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    if warnings.is_empty() {
        return Ok(());
    }
    let warn = py.import("warnings")?.getattr("warn")?;
    for w in warnings {
        warn.call1((
            w.as_str(),
            py.get_type::<pyo3::exceptions::PyUserWarning>(),
            2,
        ))?;
    }
    Ok(())
}

/// The run's Python controller, declared and initialised: the one given, else the one the
/// scene names with `controller.python`; `None` for the scene's plugin.
fn python_controller(
    py: Python<'_>,
    given: Option<Bound<'_, PyAny>>,
    scene: &EngineScene,
) -> PyResult<Option<PyController>> {
    let object = match given {
        Some(c) => Some(c),
        None => scene_controller(py, scene)?,
    };
    object.map(|c| PyController::new(py, c, scene)).transpose()
}

/// Where `video=` goes (an `.mp4` file, else a directory of PNG frames) and how it is filmed:
/// the scene's `[video]` table, or its defaults.
fn video_of(scene: &EngineScene, path: PathBuf) -> PyResult<(VideoTarget, VideoSpec)> {
    let spec = scene.video.clone().unwrap_or_default();
    spec.check_frames(scene.duration_s)
        .map_err(|e| PyErr::new::<RunError, _>(format!("video: {e}")))?;
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|e| {
            PyErr::new::<RunError, _>(format!("video: cannot create {}: {e}", parent.display()))
        })?;
    }
    let target = VideoTarget {
        path,
        prefer_ffmpeg: false,
    };
    Ok((target, spec))
}

/// Runs a scene to its end: `(out_dir, video)`, the video's path when one was made. Raises
/// the `forcelab.Error` subclass of a run that could not start; a run that started and
/// stopped at an error returns (its `summary.json` says why). The GIL is released while Rust
/// runs. A video that could not be made is a warning (the run's outputs are written).
#[pyfunction]
#[pyo3(signature = (scene, out=None, controller=None, progress=None, video=None))]
pub fn run(
    py: Python<'_>,
    scene: &Bound<'_, PyAny>,
    out: Option<PathBuf>,
    controller: Option<Bound<'_, PyAny>>,
    progress: Option<Py<PyAny>>,
    video: Option<PathBuf>,
) -> PyResult<(PathBuf, Option<PathBuf>)> {
    let scene = scene_arg(scene)?.scene;
    let options = options(&scene, out);
    let out_dir = forcelab_runtime::output_dir(&scene, &options);
    let video = video.map(|path| video_of(&scene, path)).transpose()?;
    let controller = python_controller(py, controller, &scene)?;
    let failure = controller.as_ref().map(|c| c.failure.clone());
    let (result, mut observer, filmed) = py.detach(move || {
        let mut observer = PyObserver::new(progress);
        observer.video = video.map(|(target, spec)| VideoRecorder::new(&scene, spec, target));
        let given = controller.map(PyController::into_given);
        let result = run_scene_with(&scene, &options, given, &mut observer);
        let filmed = observer.video.take().map(VideoRecorder::finish);
        (result, observer, filmed)
    });
    let video_path = match filmed {
        Some(Ok(report)) => Some(report.stats.path),
        Some(Err(e)) => {
            observer.warnings.push(format!(
                "no video (the run's log, summary and plot are written): {e}"
            ));
            None
        }
        None => None,
    };
    let cause = failure.as_ref().and_then(take);
    warn_all(py, &observer.warnings)?;
    if let Some(interrupt) = observer.interrupt {
        return Err(interrupt);
    }
    // Ctrl-C while the Python controller ran: its step raised `KeyboardInterrupt`, which
    // ended the run (status `error`, the traceback in summary.json); raise it again.
    if let Some(cause) = cause.as_ref() {
        if cause.is_instance_of::<PyKeyboardInterrupt>(py) {
            return Err(cause.clone_ref(py));
        }
    }
    match result {
        Ok(report) => Ok((report.out_dir, video_path)),
        // The run started and stopped at an error: its outputs say how it ended.
        Err(_) if observer.started && out_dir.join("summary.json").is_file() => {
            Ok((out_dir, video_path))
        }
        Err(e) => Err(start_error(py, &e, cause)),
    }
}

/// A run advanced by its caller (`forcelab.Simulation`): one control tick at a time or up to
/// a time, its channels read and its references and parameters set between ticks. It holds
/// the GIL while it steps (its controller is not `Send`).
#[pyclass(unsendable, module = "forcelab", name = "Simulation")]
pub struct Simulation {
    sim: Option<EngineSimulation>,
    out_dir: PathBuf,
    failure: Option<Arc<Mutex<Option<PyErr>>>>,
}

impl Simulation {
    fn live(&self) -> PyResult<&EngineSimulation> {
        self.sim
            .as_ref()
            .ok_or_else(|| PyErr::new::<RunError, _>("the simulation is finished"))
    }

    fn live_mut(&mut self) -> PyResult<&mut EngineSimulation> {
        self.sim
            .as_mut()
            .ok_or_else(|| PyErr::new::<RunError, _>("the simulation is finished"))
    }

    /// A run's error as a Python error, with the controller's exception as its cause.
    fn error(&self, py: Python<'_>, e: &forcelab_runtime::RunError) -> PyErr {
        start_error(py, e, self.failure.as_ref().and_then(take))
    }

    fn result<'py>(py: Python<'py>, out_dir: &Path) -> PyResult<Bound<'py, PyAny>> {
        py.import("forcelab")?
            .getattr("Result")?
            .call1((out_dir.to_path_buf(),))
    }
}

#[pymethods]
impl Simulation {
    /// Opens `scene` (a `Scene` or a path) with its plugin, or with `controller` (a
    /// `forcelab.Controller`) instead: the output directory made, `manifest.json` and the
    /// header of `log.csv` written.
    #[new]
    #[pyo3(signature = (scene, out=None, controller=None))]
    fn new(
        py: Python<'_>,
        scene: &Bound<'_, PyAny>,
        out: Option<PathBuf>,
        controller: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let scene: Scene = scene_arg(scene)?;
        let scene = scene.scene;
        let options = options(&scene, out);
        let controller = python_controller(py, controller, &scene)?;
        let failure = controller.as_ref().map(|c| c.failure.clone());
        let given = controller.map(PyController::into_given);
        match EngineSimulation::open_with(scene, &options, given) {
            Ok(sim) => {
                warn_all(py, &sim.manifest().warnings)?;
                Ok(Self {
                    out_dir: sim.out_dir().to_path_buf(),
                    sim: Some(sim),
                    failure,
                })
            }
            Err(e) => Err(start_error(py, &e, failure.as_ref().and_then(take))),
        }
    }

    /// Advances one control tick; `False` (nothing done) at the run's end. A run that stops at
    /// an error raises it (`finish()` still writes the outputs).
    fn step(&mut self, py: Python<'_>) -> PyResult<bool> {
        let stepped = self.live_mut()?.step();
        stepped.map_err(|e| self.error(py, &e))
    }

    /// Advances control ticks until the simulated time reaches `t_s` (s) or the run its end;
    /// `False` when it was at its end before `t_s`. Ctrl-C raises `KeyboardInterrupt` between
    /// ticks (the run can go on or be finished).
    fn run_until(&mut self, py: Python<'_>, t_s: f64) -> PyResult<bool> {
        let mut last_check = Instant::now();
        loop {
            let sim = self.live_mut()?;
            let period_s = sim.scene().timing.control_period_s;
            if sim.time_s() >= t_s - 1e-9 * period_s {
                return Ok(true);
            }
            match sim.step() {
                Ok(true) => {}
                Ok(false) => return Ok(false),
                Err(e) => return Err(self.error(py, &e)),
            }
            if last_check.elapsed() >= PYTHON_CHECK_PERIOD {
                last_check = Instant::now();
                py.check_signals()?;
            }
        }
    }

    /// Advances to the end of the run (or its first error).
    fn run_to_end(&mut self, py: Python<'_>) -> PyResult<()> {
        self.run_until(py, f64::INFINITY).map(|_| ())
    }

    /// Simulated time reached, s (the end of the last tick's period).
    #[getter]
    fn time_s(&self) -> PyResult<f64> {
        Ok(self.live()?.time_s())
    }

    /// Control ticks run.
    #[getter]
    fn ticks(&self) -> PyResult<u64> {
        Ok(self.live()?.ticks())
    }

    /// Control ticks of the whole run.
    #[getter]
    fn tick_count(&self) -> PyResult<u64> {
        Ok(self.live()?.tick_count())
    }

    /// Whether the run is at its end (every tick run, or stopped at an error).
    #[getter]
    fn is_finished(&self) -> bool {
        self.sim.as_ref().is_none_or(EngineSimulation::is_finished)
    }

    /// The last tick's values by `log.csv` column name (all 0 before the first tick).
    #[getter]
    fn channels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let sim = self.live()?;
        let d = PyDict::new(py);
        for (name, value) in sim.channel_names().zip(sim.row()) {
            d.set_item(name, *value)?;
        }
        Ok(d)
    }

    /// The column names of `log.csv`, in order.
    #[getter]
    fn channel_names(&self) -> PyResult<Vec<String>> {
        Ok(self.live()?.channel_names().map(str::to_string).collect())
    }

    /// The last tick's value of column `name`; `KeyError` for a name that is not a column.
    fn channel(&self, name: &str) -> PyResult<f64> {
        self.live()?
            .channel(name)
            .ok_or_else(|| PyKeyError::new_err(name.to_string()))
    }

    /// Holds reference channel `name` at `value` from the next tick on.
    fn set_reference(&mut self, py: Python<'_>, name: &str, value: f64) -> PyResult<()> {
        let set = self.live_mut()?.set_reference(name, value);
        set.map_err(|e| self.error(py, &e))
    }

    /// Changes the controller's declared parameter `name` to `value` (number, bool, str or
    /// list of numbers) from the next tick on; a refusal raises `PluginError` and changes
    /// nothing.
    fn set_param(&mut self, py: Python<'_>, name: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let value = param_of_python(value)?;
        let set = self.live_mut()?.set_param(name, value);
        set.map_err(|e| self.error(py, &e))
    }

    /// Where the outputs go.
    #[getter]
    fn out_dir(&self) -> PathBuf {
        self.out_dir.clone()
    }

    /// Ends the run where it is: `log.csv` flushed, `summary.json` and `plot.png` written;
    /// returns the `forcelab.Result`.
    fn finish<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let sim = self
            .sim
            .take()
            .ok_or_else(|| PyErr::new::<RunError, _>("the simulation is already finished"))?;
        let report = sim.finish().map_err(|e| run_error(&e))?;
        Self::result(py, &report.out_dir)
    }

    fn __enter__(slf: Py<Self>) -> Py<Self> {
        slf
    }

    /// Finishes the run (when not finished yet) on leaving a `with` block.
    fn __exit__(
        &mut self,
        py: Python<'_>,
        _exc_type: Option<Bound<'_, PyAny>>,
        _exc: Option<Bound<'_, PyAny>>,
        _tb: Option<Bound<'_, PyAny>>,
    ) -> PyResult<bool> {
        if self.sim.is_some() {
            self.finish(py)?;
        }
        Ok(false)
    }

    fn __repr__(&self) -> String {
        match &self.sim {
            Some(s) => format!(
                "Simulation(scene={:?}, time_s={}, ticks={}/{})",
                s.scene().name,
                s.time_s(),
                s.ticks(),
                s.tick_count()
            ),
            None => format!("Simulation(finished, out_dir={:?})", self.out_dir),
        }
    }
}
