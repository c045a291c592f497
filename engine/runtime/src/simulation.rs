//! A run as a library: [`Simulation`] opens a scene, advances it one control tick at a time (or
//! up to a time), lets its caller read the channels and set references between ticks, and
//! finishes with the outputs `forcelab run` writes. `forcelab run` and [`crate::run_scene`]
//! use this loop themselves, so a run advanced tick by tick writes the same `log.csv`.
//!
//! Clock: the control period T is an exact multiple of the physics step (`steps_per_tick`);
//! tick k happens at t = k·T, right before the physics steps of its period. The command of
//! tick k is held (zero-order hold) over those steps. Scene events take effect at the first
//! physics step at or after their time.
//!
//! [`Simulation`] is only the scheduler: each job is a part with one interface (sensing, the
//! controller, actuation, the processor budget, references and events, the log row, ground
//! truth, the metrics of `forcelab-metrics`).

use crate::actuation::Actuation;
use crate::budget::ProcessorAccount;
use crate::controller_setup::{given_controller, open_controller, PluginIdentity};
use crate::error::{first_error, with_later, RunError};
use crate::events::EventCursor;
use crate::object_truth::ObjectTruth;
use crate::observer::{Interruption, Quiet, RunObserver, StepView};
use crate::options::{output_dir, GivenController, RunOptions, RunReport, StepDeadline};
use crate::outputs::{remove_stale_outputs, sha256_bytes, write_json, Manifest, SpringTreatment};
use crate::preflight::{build_devices, build_plant, Devices};
use crate::recorder::RunLog;
use crate::references::References;
use crate::run_plot::plot_run;
use crate::sensing::Sensing;
use crate::setup::{prepare, Prepared};
use forcelab_host::{ControllerInstance, HostError, Measurement, PluginSearch};
use forcelab_metrics::{
    standard_metrics, Layout, Metric, MetricSetup, ParamChange, RowView, RunEnd, RunStatus,
    Summary, ToolAxis, TruthTracker,
};
use forcelab_model::Wrench;
use forcelab_plant::Plant;
use forcelab_scene::{Profile, Scene};
use forcelab_sdk::abi::{ABI_MAJOR, ABI_MINOR};
use forcelab_sdk::ParamValue;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A run in progress, advanced by its caller: the loop of `forcelab run`, one control tick at a
/// time. Here a program's own joint PD (a [`crate::ControllerBackend`]) drives the beam rig of
/// `scenes/demo/beam_tap.toml` instead of the scene's plugin:
///
/// ```
/// use forcelab_runtime::{
///     ControllerBackend, GivenController, HostError, Measurement, Channel, RunOptions,
///     Simulation, StepOutcome,
/// };
///
/// /// Joint PD on the reference `q_beam_joint`, the velocity by differencing.
/// struct Pd {
///     last_q_rad: f64,
///     period_s: f64,
/// }
///
/// impl ControllerBackend for Pd {
///     fn channels(&self) -> &[Channel] {
///         &[]
///     }
///     fn step(
///         &mut self,
///         input: &Measurement<'_>,
///         commands: &mut [f64],
///         _channels: &mut [f64],
///     ) -> Result<StepOutcome, HostError> {
///         let (q_rad, reference_rad) = (input.q[0], input.references[0]);
///         let qd_rad_s = (q_rad - self.last_q_rad) / self.period_s;
///         self.last_q_rad = q_rad;
///         commands[0] = 20.0 * (reference_rad - q_rad) - 1.0 * qd_rad_s;
///         Ok(StepOutcome::Ok)
///     }
/// }
///
/// # fn main() -> Result<(), Box<dyn std::error::Error>> {
/// let scene = forcelab_scene::load_scene("../../scenes/demo/beam_tap.toml".as_ref())?;
/// let pd = Pd { last_q_rad: -0.5, period_s: scene.timing.control_period_s };
/// let controller = GivenController {
///     name: "doc_pd".into(),
///     version: "1".into(),
///     backend: Box::new(pd),
/// };
/// let out_dir = std::env::temp_dir().join(format!("forcelab-doc-{}", std::process::id()));
/// let options = RunOptions { out_dir: Some(out_dir.clone()), ..RunOptions::default() };
/// let mut sim = Simulation::open_with(scene, &options, Some(controller))?;
///
/// sim.run_until(0.5)?; // half way up the ramp, in free motion
/// assert_eq!(sim.channel("true_contact_force_n"), Some(0.0));
/// let q_rad = sim.channel("q_beam_joint_rad").ok_or("no such column")?;
/// assert!((q_rad - -0.225).abs() < 0.05, "the beam follows its ramp: {q_rad} rad");
///
/// sim.run_until(1.5)?; // pressed against the block
/// assert!(sim.channel("true_contact_force_n") > Some(0.0));
/// sim.set_reference("q_beam_joint", -0.5)?; // back off for the rest of the run
/// while sim.step()? {}
/// assert_eq!(sim.channel("true_contact_force_n"), Some(0.0));
///
/// let report = sim.finish()?; // log.csv, summary.json, manifest.json as `forcelab run`'s
/// assert_eq!(report.summary.status, "ok");
/// assert!(report.summary.peak_contact_force_n > 0.0);
/// assert!(out_dir.join("log.csv").exists());
/// # std::fs::remove_dir_all(&out_dir)?;
/// # Ok(())
/// # }
/// ```
pub struct Simulation {
    scene: Scene,
    out_dir: PathBuf,
    prepared: Prepared,
    plant: Plant,
    controller: ControllerInstance,
    sensing: Sensing,
    actuation: Actuation,
    processor: Option<ProcessorAccount>,
    references: References,
    events: EventCursor,
    log: RunLog,
    manifest: Manifest,
    truth: TruthTracker,
    /// Per object of the world, its contact with the robot and its pose.
    object_truth: ObjectTruth,
    tool: Option<ToolAxis>,
    metrics: Vec<Box<dyn Metric>>,
    ticks: u64,
    n_ticks: u64,
    wall_time_s: f64,
    stopped_early: bool,
    /// How the run ended when it stopped at an error: the status and message for
    /// `summary.json` (the error itself went to the caller).
    ended: Option<(RunStatus, String)>,
    /// The parameters changed between ticks, for `summary.json`.
    param_changes: Vec<ParamChange>,
    /// True joint positions and velocities (scratch, filled from the plant).
    q_true: Vec<f64>,
    qd_true: Vec<f64>,
    /// True positions of the `<mimic>` followers.
    mimic_q_true: Vec<f64>,
}

impl Simulation {
    /// Opens `scene` with the scene's plugin: the output directory is made (and emptied of an
    /// earlier run's files), the plugin created, `manifest.json` and the header of `log.csv`
    /// written. A failure once the directory exists still writes `summary.json`.
    pub fn open(scene: Scene, options: &RunOptions) -> Result<Self, RunError> {
        Self::open_with(scene, options, None)
    }

    /// [`Simulation::open`], with `controller` (when given) instead of the scene's plugin.
    pub fn open_with(
        scene: Scene,
        options: &RunOptions,
        controller: Option<GivenController>,
    ) -> Result<Self, RunError> {
        let out_dir = make_out_dir(&scene, options)?;
        Self::open_in(scene, out_dir, options, controller)
    }

    /// Opens `scene` in `out_dir`, which exists and holds no earlier run's files
    /// ([`make_out_dir`]); a failure writes `summary.json` there.
    pub(crate) fn open_in(
        scene: Scene,
        out_dir: PathBuf,
        options: &RunOptions,
        controller: Option<GivenController>,
    ) -> Result<Self, RunError> {
        let search = options
            .search
            .clone()
            .unwrap_or_else(|| PluginSearch::standard(&scene.dir));
        match Self::start(&scene, &search, controller, &out_dir) {
            Ok(parts) => Ok(parts.into_simulation(scene, out_dir)),
            Err(error) => {
                let written = write_json(&out_dir.join("summary.json"), &failed_start(&error));
                Err(with_later(error, written))
            }
        }
    }

    /// Builds every part and writes `manifest.json` and the log's header.
    fn start(
        scene: &Scene,
        search: &PluginSearch,
        given: Option<GivenController>,
        out_dir: &Path,
    ) -> Result<Parts, RunError> {
        let mut prepared = prepare(scene)?;
        let plant = build_plant(scene, &mut prepared)?;
        let (mut controller, plugin) = match given {
            Some(given) => given_controller(scene, &prepared, given),
            None => open_controller(scene, &prepared, search)?,
        };
        let n_ticks = tick_count(scene);
        controller.reserve_ticks(usize::try_from(n_ticks).unwrap_or(0));
        let devices = build_devices(scene, &prepared, &controller)?;
        let layout = Layout::new(
            &prepared.model,
            &prepared.references,
            controller.channels(),
            prepared.robot.command_kind,
            &ObjectTruth::logged(&plant),
        );
        check_plot_channels(scene, &layout)?;
        let manifest = manifest(scene, &prepared, plugin, &layout, &plant);
        write_json(&out_dir.join("manifest.json"), &manifest)?;
        let log = RunLog::create(out_dir.join("log.csv"), layout)?;
        let tool = ToolAxis::new(prepared.robot.tool_link, &plant);
        let objects: Vec<(String, nalgebra::Isometry3<f64>)> = (0..plant.object_count())
            .filter_map(|k| Some((plant.object(k)?.name.clone(), plant.object_pose(k)?)))
            .collect();
        let metrics = standard_metrics(&MetricSetup {
            scene,
            model: &prepared.model,
            layout: &log.layout,
            plugin_channels: controller.channels(),
            velocity_windows: controller.velocity_windows(),
            tool: tool.as_ref(),
            ticks: usize::try_from(n_ticks).unwrap_or(0),
            objects: &objects,
        });
        Ok(Parts {
            prepared,
            plant,
            controller,
            devices,
            log,
            manifest,
            tool,
            metrics,
            n_ticks,
        })
    }

    /// Advances one control tick; `false` (and nothing done) when the run is at its end, or
    /// stopped at an error earlier.
    pub fn step(&mut self) -> Result<bool, RunError> {
        self.step_observed(&mut Quiet)
    }

    /// [`Simulation::step`], reporting to `observer` (every physics step, the progress) and
    /// asking it whether to stop after the tick: a stop it asks for ends the run there
    /// (`false`, or the interruption's error).
    pub fn step_observed(&mut self, observer: &mut dyn RunObserver) -> Result<bool, RunError> {
        if self.is_finished() {
            return Ok(false);
        }
        let started = Instant::now();
        let tick = self.ticks;
        let mut result = self.tick(tick, observer);
        self.wall_time_s += started.elapsed().as_secs_f64();
        result = result.and_then(|()| self.check_wall_time(tick));
        if result.is_ok() {
            observer.progress(self.time_s(), self.scene.duration_s);
            if observer.should_stop() {
                self.stopped_early = true;
                result = observer
                    .interruption()
                    .map_or(Ok(()), |cause| Err(self.interrupted(tick, cause)));
            }
        }
        match result {
            Ok(()) => Ok(!self.stopped_early),
            Err(error) => {
                self.ended = Some((error.status(), error.to_string()));
                Err(error)
            }
        }
    }

    /// Advances control ticks until the simulated time reaches `t_s` (s) or the run its end;
    /// `false` when it was at its end before `t_s`.
    pub fn run_until(&mut self, t_s: f64) -> Result<bool, RunError> {
        let period_s = self.scene.timing.control_period_s;
        while self.time_s() < t_s - 1e-9 * period_s {
            if !self.step()? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Whether the run is at its end: every tick of the scene's duration run, stopped by its
    /// observer, or stopped at an error.
    pub fn is_finished(&self) -> bool {
        self.ticks >= self.n_ticks || self.stopped_early || self.ended.is_some()
    }

    /// Simulated time reached, s: the end of the last tick's period.
    pub fn time_s(&self) -> f64 {
        self.plant.steps() as f64 * self.plant.dt_s()
    }

    /// Control ticks run.
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Control ticks of the whole run (the scene's duration).
    pub fn tick_count(&self) -> u64 {
        self.n_ticks
    }

    /// The value of column `name` of `log.csv` in the last tick's row (what the controller
    /// measured, what it commanded and logged, and the ground truth at the tick); `None` for
    /// a name that is not a column. Before the first tick every value is 0.
    pub fn channel(&self, name: &str) -> Option<f64> {
        let i = self
            .log
            .layout
            .channels
            .iter()
            .position(|c| c.name == name)?;
        self.log.row.values().get(i).copied()
    }

    /// The names of the columns of `log.csv`, in order (the names [`Simulation::channel`]
    /// takes).
    pub fn channel_names(&self) -> impl Iterator<Item = &str> {
        self.log.layout.channels.iter().map(|c| c.name.as_str())
    }

    /// The last tick's row: one value per column of `log.csv`, in
    /// [`Simulation::channel_names`] order.
    pub fn row(&self) -> &[f64] {
        self.log.row.values()
    }

    /// Holds the reference channel `name` at `value` from the next tick on (as a
    /// `set_reference` event with a constant profile would; a later event replaces it).
    pub fn set_reference(&mut self, name: &str, value: f64) -> Result<(), RunError> {
        if !self.prepared.references.iter().any(|r| r == name) {
            return Err(RunError::UnknownReference {
                name: name.to_string(),
                known: if self.prepared.references.is_empty() {
                    "none".into()
                } else {
                    self.prepared.references.join(", ")
                },
            });
        }
        self.references
            .set_profile(name, &Profile::Constant { value });
        Ok(())
    }

    /// Changes the controller's declared parameter `name` to `value` from the next tick on
    /// (ABI 1.3 `set_param`), checked against its declaration as the scene's value was, and
    /// listed in `summary.json`'s `param_changes`. A refusal
    /// ([`HostError::ParamRefused`](forcelab_host::HostError::ParamRefused): not declared, out
    /// of range, not changeable, or refused by the controller) changes nothing and the run
    /// goes on; a Fatal answer ends the run there, as a Fatal step would.
    pub fn set_param(&mut self, name: &str, value: ParamValue) -> Result<(), RunError> {
        if self.is_finished() {
            return Err(RunError::Finished {
                what: format!("set parameter `{name}`"),
            });
        }
        let tick = self.ticks;
        let time_s = tick as f64 * self.scene.timing.control_period_s;
        match self.controller.set_param(name, &value, tick, time_s) {
            Ok(()) => {
                self.param_changes.push(ParamChange {
                    tick,
                    time_s,
                    name: name.to_string(),
                    value: forcelab_host::json_of(&value),
                });
                Ok(())
            }
            Err(e @ HostError::ParamRefused { .. }) => Err(e.into()),
            Err(e) => {
                let error = RunError::from(e);
                self.ended = Some((error.status(), error.to_string()));
                Err(error)
            }
        }
    }

    /// The scene being run.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The plant, read-only (ground truth: nothing of it reaches the controller).
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// `manifest.json` as written.
    pub fn manifest(&self) -> &Manifest {
        &self.manifest
    }

    /// Where the outputs go.
    pub fn out_dir(&self) -> &Path {
        &self.out_dir
    }

    /// Ends the run where it is: the log flushed, `summary.json` written (with the error the
    /// run stopped at, if it did), `plot.png` drawn from the log (a plot that cannot be drawn
    /// is [`RunReport::plot_error`], not an error). The run's own error was returned by the step that met it;
    /// this returns only an error of writing the outputs.
    pub fn finish(self) -> Result<RunReport, RunError> {
        self.finish_observed(&mut Quiet)
    }

    /// [`Simulation::finish`], telling `observer` the summary once it is written (or failed
    /// to be), after a warning when `plot.png` could not be drawn.
    pub fn finish_observed(
        mut self,
        observer: &mut dyn RunObserver,
    ) -> Result<RunReport, RunError> {
        let flushed = self.log.flush();
        let mut summary = self.summary();
        if let (Err(error), None) = (&flushed, &self.ended) {
            summary.status = error.status();
            summary.error = Some(error.to_string());
        }
        let written = write_json(&self.out_dir.join("summary.json"), &summary);
        let plot_error = plot_run(&self.out_dir).err().map(|e| e.to_string());
        if let Some(e) = &plot_error {
            observer.warning(&format!("no plot.png: {e}"));
        }
        observer.finished(&summary);
        first_error(flushed, written).map(|()| RunReport {
            out_dir: self.out_dir,
            summary,
            plot_error,
        })
    }

    /// One control tick: measure, step the controller, charge and command, then the physics
    /// steps of the period (the tick's row is written at the first of them).
    fn tick(&mut self, tick: u64, observer: &mut dyn RunObserver) -> Result<(), RunError> {
        let time_s = tick as f64 * self.scene.timing.control_period_s;
        let first_step = self.plant.steps();
        self.references.update(time_s);
        let m = self
            .sensing
            .measure(tick, time_s, &self.plant, self.references.values());
        let stepped = self.controller.step(&m);
        let wall_s = self.controller.last_step_wall_s();
        record_measurement(&mut self.log, &m);
        let wrench = m.wrench;
        self.check_step_time(tick, time_s, wall_s)?;
        stepped?;
        self.check_commands(tick, time_s)?;
        let services = self.controller.take_service_charges();
        if let Some(p) = self.processor.as_mut() {
            p.tick(services, self.sensing.models_force_sensor())?;
        }
        self.actuation
            .command(first_step, self.controller.commands(), wall_s)?;
        self.ticks += 1;
        let mut force_measured_n = f64::NAN;
        for s in 0..self.scene.timing.steps_per_tick {
            self.events
                .apply_due(&self.scene, &mut self.plant, &mut self.references)?;
            self.actuation
                .before_step(self.plant.steps(), &mut self.plant);
            if s == 0 {
                // The row's `true_in_contact` covers the period that just ended.
                force_measured_n = self.record(wrench)?;
                self.truth.begin_tick();
                self.object_truth.begin_tick();
            }
            self.plant.step();
            let t = self.plant.steps() as f64 * self.plant.dt_s();
            self.sensing.after_step(t, &self.plant);
            self.truth.update(&self.plant.contact(), t);
            self.object_truth.update(&self.plant, t);
            self.check_blow_up(t)?;
            observer.after_step(&StepView {
                time_s: t,
                plant: &self.plant,
                model: &self.prepared.model,
                force_measured_n,
            });
        }
        Ok(())
    }

    /// `controller.max_step_ms`: a step that took longer ends the run at its tick.
    fn check_step_time(&self, tick: u64, time_s: f64, wall_s: f64) -> Result<(), RunError> {
        let Some(max_ms) = self.scene.controller.max_step_ms else {
            return Ok(());
        };
        let took_ms = wall_s * 1e3;
        if took_ms <= max_ms {
            return Ok(());
        }
        Err(RunError::Timeout {
            tick,
            time_s,
            what: format!(
                "controller `{}` ({}) took {took_ms:.1} ms in step, over controller.max_step_ms = {max_ms} ms",
                self.manifest.plugin_name,
                self.manifest.plugin_path.display()
            ),
        })
    }

    /// `safety.max_wall_s`: checked after every tick against the wall-clock time spent in
    /// the run's ticks.
    fn check_wall_time(&self, tick: u64) -> Result<(), RunError> {
        let Some(max_s) = self.scene.safety.max_wall_s else {
            return Ok(());
        };
        let elapsed_s = self.wall_time_s;
        if elapsed_s <= max_s {
            return Ok(());
        }
        Err(RunError::Timeout {
            tick,
            time_s: tick as f64 * self.scene.timing.control_period_s,
            what: format!(
                "the run loop has taken {elapsed_s:.3} s of wall-clock time, over safety.max_wall_s = {max_s} s"
            ),
        })
    }

    /// The error of a run its observer interrupted after `tick`.
    fn interrupted(&self, tick: u64, cause: Interruption) -> RunError {
        match cause {
            Interruption::Signal(signal) => RunError::Interrupted {
                signal,
                ticks: self.ticks,
                time_s: self.time_s(),
            },
            Interruption::Timeout(what) => RunError::Timeout {
                tick,
                time_s: tick as f64 * self.scene.timing.control_period_s,
                what,
            },
        }
    }

    fn check_commands(&self, tick: u64, time_s: f64) -> Result<(), RunError> {
        let commands = self.controller.commands();
        match commands.iter().position(|c| !c.is_finite()) {
            None => Ok(()),
            Some(i) => Err(RunError::NonFiniteCommand {
                channel: self.log.layout.command_name(i).to_string(),
                value: commands[i],
                tick,
                time_s,
            }),
        }
    }

    /// Completes the row of this tick (commands, plugin channels, ground truth), shows it to
    /// the metrics and writes it; returns the measured normal force.
    fn record(&mut self, wrench: Option<Wrench>) -> Result<f64, RunError> {
        let c = self.log.layout.columns;
        let measured = measured_normal_force(&self.plant, self.prepared.sensor_link, wrench);
        self.plant.joint_velocities(&mut self.qd_true);
        self.plant.joint_positions(&mut self.q_true);
        let contact = self.plant.contact();
        let tool_velocity_m_s = self
            .tool
            .as_ref()
            .map_or(f64::NAN, |t| t.velocity_m_s(&self.plant));
        let row = &mut self.log.row;
        row.set_group(c.command, self.controller.commands());
        row.set_group(c.applied, self.actuation.applied());
        row.set(c.force_measured_n, measured);
        row.set_group(c.plugin, self.controller.channel_values());
        row.set_group(c.truth.qd, &self.qd_true);
        row.set(c.truth.contact_force_n, contact.normal_force_n);
        row.set(c.truth.env_deflection_m, contact.env_deflection_m);
        let in_contact = f64::from(u8::from(self.truth.contact_in_tick));
        row.set(c.truth.in_contact, in_contact);
        row.set(c.truth.kinetic_energy_j, self.plant.kinetic_energy_j());
        row.set(c.truth.tool_velocity_m_s, tool_velocity_m_s);
        self.plant.mimic_positions(&mut self.mimic_q_true);
        row.set_group(c.truth.mimic_q, &self.mimic_q_true);
        self.object_truth.record(&self.plant, &c.truth, row);
        let view = RowView::new(&c, row, self.truth.first_contact_s, &self.q_true);
        for metric in &mut self.metrics {
            metric.tick(&view);
        }
        self.log.write_row()?;
        Ok(measured)
    }

    fn check_blow_up(&mut self, time_s: f64) -> Result<(), RunError> {
        self.plant.joint_velocities(&mut self.qd_true);
        let limit = self.scene.safety.max_joint_speed_rad_s;
        if let Some(i) = self
            .qd_true
            .iter()
            .position(|v| !v.is_finite() || v.abs() > limit)
        {
            let joint = self
                .prepared
                .robot
                .joint_names
                .get(i)
                .map_or("?", String::as_str);
            return Err(RunError::BlowUp {
                time_s,
                what: format!(
                    "joint `{joint}` velocity {} exceeds safety.max_joint_speed_rad_s = {limit}",
                    self.qd_true[i]
                ),
            });
        }
        let energy = self.plant.kinetic_energy_j();
        let max = self.scene.safety.max_kinetic_energy_j;
        if !energy.is_finite() || energy > max {
            return Err(RunError::BlowUp {
                time_s,
                what: format!(
                    "kinetic energy {energy} J exceeds safety.max_kinetic_energy_j = {max} J"
                ),
            });
        }
        Ok(())
    }

    /// The summary: the scheduler's counters and the parts' reports, then every metric's keys.
    fn summary(&self) -> Summary {
        let sim_time_s = self.time_s();
        let notes = self.controller.notes();
        let (status, error) = self
            .ended
            .clone()
            .map_or((RunStatus::Ok, None), |(s, e)| (s, Some(e)));
        let mut summary = Summary {
            status,
            error,
            sim_time_s,
            physics_steps: self.plant.steps(),
            impact_refined_steps: self.plant.impact_refined_steps(),
            control_ticks: self.ticks,
            wall_time_s: self.wall_time_s,
            real_time_factor: if self.wall_time_s > 0.0 {
                sim_time_s / self.wall_time_s
            } else {
                0.0
            },
            controller_step_wall_s: self.controller.step_times().figures(),
            torque_saturations: self.actuation.saturations(),
            force_sensor_saturations: self.sensing.force_saturations(),
            processor: self.processor.as_ref().map(ProcessorAccount::report),
            stopped_early: self.stopped_early,
            model_warnings: self.prepared.warnings.clone(),
            warnings: self.manifest.warnings.clone(),
            controller_warnings: notes.warnings,
            controller_discards: notes.discards,
            controller_first_warning: notes.first_warning.clone(),
            controller_first_discard: notes.first_discard.clone(),
            controller_messages: notes.messages.clone(),
            param_changes: self.param_changes.clone(),
            contacts: self.object_truth.figures(&self.plant),
            ..Summary::default()
        };
        let end = RunEnd { truth: &self.truth };
        for metric in &self.metrics {
            metric.finish(&end, &mut summary);
        }
        summary
    }
}

/// The output directory of a run ([`output_dir`]), made, with what an earlier run left of the
/// files a run writes removed.
pub(crate) fn make_out_dir(scene: &Scene, options: &RunOptions) -> Result<PathBuf, RunError> {
    let out_dir = output_dir(scene, options);
    std::fs::create_dir_all(&out_dir).map_err(|e| RunError::io(&out_dir, e))?;
    remove_stale_outputs(&out_dir)?;
    Ok(out_dir)
}

/// The summary of a run that could not start: its status and error, nothing run.
pub(crate) fn failed_start(error: &RunError) -> Summary {
    Summary {
        status: error.status(),
        error: Some(error.to_string()),
        ..Summary::default()
    }
}

/// Number of control ticks covering the scene's duration.
pub(crate) fn tick_count(scene: &Scene) -> u64 {
    forcelab_scene::tick_count(scene.duration_s, scene.timing.control_period_s)
}

/// Writes the measured columns of a tick's row: time, joint positions, wrench and its age,
/// references (what the controller got).
fn record_measurement(log: &mut RunLog, m: &Measurement<'_>) {
    let c = log.layout.columns;
    let row = &mut log.row;
    row.set(c.time_s, m.time_s);
    row.set_group(c.q, m.q);
    let wrench = m.wrench.map_or([f64::NAN; 6], |w| w.to_array());
    row.set_group(c.wrench, &wrench);
    row.set(c.wrench_age_s, m.wrench_age_s);
    row.set_group(c.references, m.references);
}

/// The measured force along the surface's inward normal (the force the robot applies to the
/// environment, as the sensor sees it); without an environment, the sensor's x axis; NaN
/// without a wrench.
fn measured_normal_force(plant: &Plant, sensor_link: Option<usize>, wrench: Option<Wrench>) -> f64 {
    let Some(w) = wrench else { return f64::NAN };
    let world_from_sensor = sensor_link.and_then(|l| plant.link_pose(l));
    match (plant.environment(), world_from_sensor) {
        (Some(env), Some(pose)) => -(pose.rotation * w.force_n).dot(&env.surface_normal),
        _ => w.force_n.x,
    }
}

/// The parts of a run, built before it has its scene and directory.
struct Parts {
    prepared: Prepared,
    plant: Plant,
    controller: ControllerInstance,
    devices: Devices,
    log: RunLog,
    manifest: Manifest,
    tool: Option<ToolAxis>,
    metrics: Vec<Box<dyn Metric>>,
    n_ticks: u64,
}

impl Parts {
    fn into_simulation(self, scene: Scene, out_dir: PathBuf) -> Simulation {
        let n = self.prepared.model.dof;
        let n_mimic = self.prepared.model.mimic_followers().count();
        Simulation {
            references: References::new(&scene),
            events: EventCursor::default(),
            truth: TruthTracker::default(),
            object_truth: ObjectTruth::new(&self.plant),
            ticks: 0,
            n_ticks: self.n_ticks,
            wall_time_s: 0.0,
            stopped_early: false,
            ended: None,
            q_true: vec![0.0; n],
            qd_true: vec![0.0; n],
            mimic_q_true: vec![0.0; n_mimic],
            param_changes: Vec::new(),
            scene,
            out_dir,
            prepared: self.prepared,
            plant: self.plant,
            controller: self.controller,
            sensing: self.devices.sensing,
            actuation: self.devices.actuation,
            processor: self.devices.processor,
            log: self.log,
            manifest: self.manifest,
            tool: self.tool,
            metrics: self.metrics,
        }
    }
}

/// `manifest.json` of a run.
fn manifest(
    scene: &Scene,
    prepared: &Prepared,
    plugin: PluginIdentity,
    layout: &Layout,
    plant: &Plant,
) -> Manifest {
    Manifest {
        forcelab_version: env!("CARGO_PKG_VERSION").into(),
        controller_abi: format!("{ABI_MAJOR}.{ABI_MINOR}"),
        scene_path: scene.path.clone(),
        scene_sha256: sha256_bytes(scene.text.as_bytes()),
        seed: scene.seed,
        urdf_path: scene.robot.urdf.clone(),
        urdf_sha256: prepared.urdf_sha256.clone(),
        plugin_sha256: plugin.sha256,
        plugin_path: plugin.path,
        plugin_name: plugin.name,
        plugin_version: plugin.version,
        control_rate_hz: scene.timing.control_rate_hz,
        physics_dt_s: scene.timing.physics_dt_s,
        steps_per_tick: scene.timing.steps_per_tick,
        substeps: scene.timing.substeps,
        impact_substeps: scene.timing.impact.map(|i| i.substeps),
        impact_window_s: scene.timing.impact.map(|i| i.window_s),
        solver_iterations: scene.timing.solver_iterations,
        coriolis: scene.timing.coriolis.name(),
        springs: scene.timing.springs.name(),
        spring_treatment: plant
            .spring_choices()
            .iter()
            .map(|c| SpringTreatment {
                name: c.name.clone(),
                treatment: if c.explicit { "explicit" } else { "implicit" },
                h_omega: c.h_omega,
            })
            .collect(),
        step_deadline_s: StepDeadline::of(scene).seconds,
        step_deadline_source: StepDeadline::of(scene).source(),
        channels: layout.channels.clone(),
        plugin: plugin.report,
        plot_channels: scene.output.plot_channels.clone(),
        warnings: prepared.all_warnings(),
    }
}

/// Every `[output] plot_channels` entry must be a column of `log.csv`.
fn check_plot_channels(scene: &Scene, layout: &Layout) -> Result<(), RunError> {
    let Some(names) = &scene.output.plot_channels else {
        return Ok(());
    };
    match names
        .iter()
        .position(|n| !layout.channels.iter().any(|c| c.name == *n))
    {
        None => Ok(()),
        Some(i) => {
            let plugin: Vec<&str> = layout
                .group_channels(layout.columns.plugin)
                .iter()
                .map(|c| c.name.as_str())
                .collect();
            Err(scene
                .error_at(
                    &format!("output.plot_channels[{i}]"),
                    format!(
                        "`{}` is not a column of log.csv (the plugin's columns: {})",
                        names[i],
                        if plugin.is_empty() {
                            "none".to_string()
                        } else {
                            plugin.join(", ")
                        }
                    ),
                )
                .into())
        }
    }
}
