//! One run: scene → plant + controller → multi-rate loop → recorder → outputs.
//!
//! Clock: the control period T is an exact multiple of the physics step (`steps_per_tick`);
//! tick k happens at t = k·T, right before the physics steps of its period. The command of
//! tick k is held (zero-order hold) over those steps. Scene events take effect at the first
//! physics step at or after their time.
//!
//! [`Simulation`] is only the scheduler: each job is a part with one interface (sensing,
//! controller, actuation, processor budget, references and events, the log row, ground truth,
//! the metrics of `forcelab-metrics`, the controller's notes).

use crate::actuation::Actuation;
use crate::budget::ProcessorAccount;
use crate::error::RunError;
use crate::events::EventCursor;
use crate::outputs::{remove_stale_outputs, sha256_bytes, sha256_file, write_json, Manifest};
use crate::preflight::{build_devices, build_plant, Devices};
use crate::recorder::RunLog;
use crate::references::References;
use crate::sensing::Sensing;
use crate::setup::{prepare, Prepared};
use forcelab_host::ControllerNotes;
use forcelab_host::Measurement;
use forcelab_host::{
    ControllerInstance, FmuInstance, FmuSetup, InstanceSetup, PluginInstance, PluginLibrary,
    PluginSearch,
};
use forcelab_metrics::{
    standard_metrics, Layout, Metric, MetricSetup, RowView, RunEnd, RunStatus, Summary, ToolAxis,
    TruthTracker,
};
use forcelab_model::Wrench;
use forcelab_plant::Plant;
use forcelab_scene::Scene;
use forcelab_sdk::abi::{ABI_MAJOR, ABI_MINOR};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Options of a run that do not come from the scene.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output directory; overrides the scene's `output.dir`.
    pub out_dir: Option<PathBuf>,
    /// Where plugin names are looked up; default [`PluginSearch::standard`].
    pub search: Option<PluginSearch>,
}

/// What an observer sees after each physics step: read-only ground truth, for outputs such as
/// video frames. Nothing of it reaches the controller.
pub struct StepView<'p> {
    /// Simulated time at the end of the step, s.
    pub time_s: f64,
    /// The plant after the step.
    pub plant: &'p Plant,
    /// The robot model (link names, visual geometry).
    pub model: &'p forcelab_model::RobotModel,
    /// The measured normal force of the last control tick, N (NaN without a sensor).
    pub force_measured_n: f64,
}

/// Why an observer stopped a run before its end with a status other than `ok`
/// ([`RunObserver::interruption`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Interruption {
    /// A signal asked the run to stop: its name (`SIGINT`, `SIGTERM`, `SIGHUP`), or what else
    /// asked. The run ends with [`RunError::Interrupted`], status `interrupted`.
    Signal(String),
    /// A wall-clock limit of the caller's was reached: which (e.g. `--timeout 5 s`). The run
    /// ends with [`RunError::Timeout`], status `timeout`.
    Timeout(String),
}

/// Receives progress while a run goes (a progress bar, a frame sampler...).
pub trait RunObserver {
    /// Called once the run has started, before tick 0: the plugin's instance is created,
    /// `manifest.json` is written and `log.csv` has its header.
    fn started(&mut self, _manifest: &Manifest) {}
    /// A warning about the run, before it starts: the URDF loader's and the scene's (a spring
    /// too stiff for the physics step), each naming its file and line.
    fn warning(&mut self, _message: &str) {}
    /// Simulated time reached, s, out of the scene's duration (once per control tick).
    fn progress(&mut self, _sim_time_s: f64, _duration_s: f64) {}
    /// Called after every physics step; keep it cheap.
    fn after_step(&mut self, _view: &StepView<'_>) {}
    /// Checked after every control tick: `true` ends the run there (its outputs are still
    /// written; `summary.json` says `"stopped_early": true`).
    fn should_stop(&self) -> bool {
        false
    }
    /// Called once at the end of every run, after `summary.json` is written (or failed to be),
    /// with the summary.
    fn finished(&mut self, _summary: &Summary) {}
    /// Asked when [`RunObserver::should_stop`] said `true`: why, if the stop is an interruption
    /// (a signal, a caller's time limit) rather than the end the caller wanted (`None`, the
    /// default: status `ok` with `"stopped_early": true`).
    fn interruption(&self) -> Option<Interruption> {
        None
    }
}

/// An observer that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Quiet;

impl RunObserver for Quiet {}

/// What a finished run reports.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// Where the outputs are.
    pub out_dir: PathBuf,
    /// The summary as written to `summary.json`.
    pub summary: Summary,
}

/// The output directory of a run: the option, else the scene's `output.dir`, else
/// `out/<scene name>`.
pub fn output_dir(scene: &Scene, options: &RunOptions) -> PathBuf {
    options
        .out_dir
        .clone()
        .or_else(|| scene.output.dir.clone())
        .unwrap_or_else(|| PathBuf::from("out").join(&scene.name))
}

/// Runs a scene to the end or to its first error. The outputs an earlier run left in the
/// directory are removed first. Whatever happens after the output directory exists,
/// `summary.json` is written, and a run that started keeps the log it wrote so far. An
/// error while writing the outputs after a failed run is reported together with the run's.
pub fn run_scene(
    scene: &Scene,
    options: &RunOptions,
    observer: &mut dyn RunObserver,
) -> Result<RunReport, RunError> {
    let out_dir = output_dir(scene, options);
    std::fs::create_dir_all(&out_dir).map_err(|e| RunError::io(&out_dir, e))?;
    remove_stale_outputs(&out_dir)?;
    let mut summary = Summary::default();
    let result = Simulation::start(scene, options, &out_dir).and_then(|mut sim| {
        for warning in &sim.manifest.warnings {
            observer.warning(warning);
        }
        observer.started(&sim.manifest);
        let outcome = sim.run(observer);
        sim.finish(&mut summary);
        outcome
    });
    summary.status = result
        .as_ref()
        .err()
        .map_or(RunStatus::Ok, RunError::status);
    summary.error = result.as_ref().err().map(|e| e.to_string());
    let written = write_json(&out_dir.join("summary.json"), &summary);
    observer.finished(&summary);
    first_error(result, written).map(|()| RunReport { out_dir, summary })
}

/// The state of a run in progress: the parts, and the scheduler's own counters.
struct Simulation<'a> {
    scene: &'a Scene,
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
    tool: Option<ToolAxis>,
    metrics: Vec<Box<dyn Metric>>,
    notes: ControllerNotes,
    step_times: forcelab_host::StepTimes,
    ticks: u64,
    wall_time_s: f64,
    stopped_early: bool,
    /// True joint positions and velocities (scratch, filled from the plant).
    q_true: Vec<f64>,
    qd_true: Vec<f64>,
    /// True positions of the `<mimic>` followers.
    mimic_q_true: Vec<f64>,
}

impl<'a> Simulation<'a> {
    fn start(scene: &'a Scene, options: &RunOptions, out_dir: &Path) -> Result<Self, RunError> {
        let prepared = prepare(scene)?;
        let plant = build_plant(scene, &prepared)?;
        let search = options
            .search
            .clone()
            .unwrap_or_else(|| PluginSearch::standard(&scene.dir));
        let (controller, plugin) = open_controller(scene, &prepared, &search)?;
        let Devices {
            sensing,
            actuation,
            processor,
        } = build_devices(scene, &prepared, &controller)?;
        let layout = Layout::new(
            &prepared.model,
            &prepared.references,
            controller.channels(),
            prepared.robot.command_kind,
        );
        check_plot_channels(scene, &layout)?;
        let manifest = Manifest {
            forcelab_version: env!("CARGO_PKG_VERSION").into(),
            controller_abi: format!("{ABI_MAJOR}.{ABI_MINOR}"),
            scene_path: scene.path.clone(),
            scene_sha256: sha256_bytes(scene.text.as_bytes()),
            seed: scene.seed,
            urdf_path: scene.robot.urdf.clone(),
            urdf_sha256: sha256_file(&scene.robot.urdf)?,
            plugin_sha256: sha256_file(&plugin.path)?,
            plugin_path: plugin.path,
            plugin_name: plugin.name,
            plugin_version: plugin.version,
            control_rate_hz: scene.timing.control_rate_hz,
            physics_dt_s: scene.timing.physics_dt_s,
            steps_per_tick: scene.timing.steps_per_tick,
            substeps: scene.timing.substeps,
            solver_iterations: scene.timing.solver_iterations,
            coriolis: scene.timing.coriolis.name(),
            channels: layout.channels.clone(),
            plugin: plugin.report,
            plot_channels: scene.output.plot_channels.clone(),
            warnings: prepared.all_warnings(),
        };
        write_json(&out_dir.join("manifest.json"), &manifest)?;
        let log = RunLog::create(out_dir.join("log.csv"), layout)?;
        let tool = ToolAxis::new(prepared.robot.tool_link, &plant);
        let metrics = standard_metrics(&MetricSetup {
            scene,
            model: &prepared.model,
            layout: &log.layout,
            plugin_channels: controller.channels(),
            velocity_windows: controller.velocity_windows(),
            tool: tool.as_ref(),
            ticks: usize::try_from(tick_count(scene)).unwrap_or(0),
        });
        let n = prepared.model.dof;
        Ok(Self {
            references: References::new(scene),
            events: EventCursor::default(),
            truth: TruthTracker::default(),
            notes: ControllerNotes::default(),
            step_times: forcelab_host::StepTimes::with_capacity(
                usize::try_from(tick_count(scene)).unwrap_or(0),
            ),
            ticks: 0,
            wall_time_s: 0.0,
            stopped_early: false,
            q_true: vec![0.0; n],
            qd_true: vec![0.0; n],
            mimic_q_true: vec![0.0; prepared.model.mimic_followers().count()],
            scene,
            prepared,
            plant,
            controller,
            sensing,
            actuation,
            processor,
            log,
            manifest,
            tool,
            metrics,
        })
    }

    /// The loop over control ticks; on error the log written so far is flushed.
    fn run(&mut self, observer: &mut dyn RunObserver) -> Result<(), RunError> {
        let wall = Instant::now();
        let n_ticks = tick_count(self.scene);
        let mut result = Ok(());
        for tick in 0..n_ticks {
            result = self
                .tick(tick, observer)
                .and_then(|()| self.check_wall_time(tick, &wall));
            if result.is_err() {
                break;
            }
            observer.progress(self.sim_time_s(), self.scene.duration_s);
            if observer.should_stop() {
                self.stopped_early = true;
                result = observer
                    .interruption()
                    .map_or(Ok(()), |cause| Err(self.interrupted(tick, cause)));
                break;
            }
        }
        self.wall_time_s = wall.elapsed().as_secs_f64();
        let flushed = self.log.flush();
        first_error(result, flushed)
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
        let started = Instant::now();
        let outcome = self.controller.step(&m);
        let wall_s = started.elapsed().as_secs_f64();
        self.step_times.record(wall_s);
        record_measurement(&mut self.log, &m);
        let wrench = m.wrench;
        self.check_step_time(tick, time_s, wall_s)?;
        self.notes.note(tick, outcome?);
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
                .apply_due(self.scene, &mut self.plant, &mut self.references)?;
            self.actuation
                .before_step(self.plant.steps(), &mut self.plant);
            if s == 0 {
                // The row's `true_in_contact` covers the period that just ended.
                force_measured_n = self.record(wrench)?;
                self.truth.begin_tick();
            }
            self.plant.step();
            let t = self.plant.steps() as f64 * self.plant.dt_s();
            self.sensing.after_step(t, &self.plant);
            self.truth.update(&self.plant.contact(), t);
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

    /// Simulated time reached, s.
    fn sim_time_s(&self) -> f64 {
        self.plant.steps() as f64 * self.plant.dt_s()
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

    /// `safety.max_wall_s`: checked after every tick against the loop's wall-clock time.
    fn check_wall_time(&self, tick: u64, wall: &Instant) -> Result<(), RunError> {
        let Some(max_s) = self.scene.safety.max_wall_s else {
            return Ok(());
        };
        let elapsed_s = wall.elapsed().as_secs_f64();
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
                time_s: self.sim_time_s(),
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
    fn finish(&self, summary: &mut Summary) {
        let sim_time_s = self.plant.steps() as f64 * self.plant.dt_s();
        *summary = Summary {
            sim_time_s,
            physics_steps: self.plant.steps(),
            control_ticks: self.ticks,
            wall_time_s: self.wall_time_s,
            real_time_factor: if self.wall_time_s > 0.0 {
                sim_time_s / self.wall_time_s
            } else {
                0.0
            },
            controller_step_wall_s: self.step_times.figures(),
            torque_saturations: self.actuation.saturations(),
            force_sensor_saturations: self.sensing.force_saturations(),
            processor: self.processor.as_ref().map(ProcessorAccount::report),
            stopped_early: self.stopped_early,
            model_warnings: self.prepared.warnings.clone(),
            warnings: self.manifest.warnings.clone(),
            controller_warnings: self.notes.warnings,
            controller_discards: self.notes.discards,
            controller_first_warning: self.notes.first_warning.clone(),
            controller_first_discard: self.notes.first_discard.clone(),
            controller_messages: self.notes.messages.clone(),
            ..Summary::default()
        };
        let end = RunEnd { truth: &self.truth };
        for metric in &self.metrics {
            metric.finish(&end, summary);
        }
    }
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

/// The first error of a run; an error that came after it (flushing the log, writing the
/// summary) is reported with it, not dropped.
fn first_error(first: Result<(), RunError>, later: Result<(), RunError>) -> Result<(), RunError> {
    match (first, later) {
        (Ok(()), later) => later,
        (Err(first), Ok(())) => Err(first),
        (Err(first), Err(RunError::Io { path, error })) => Err(RunError::Io {
            path,
            error: std::io::Error::new(error.kind(), format!("{error} (after: {first})")),
        }),
        (Err(first), Err(later)) => Err(RunError::Io {
            path: PathBuf::new(),
            error: std::io::Error::other(format!("{first}; then: {later}")),
        }),
    }
}

/// Number of control ticks covering the scene's duration.
fn tick_count(scene: &Scene) -> u64 {
    forcelab_scene::tick_count(scene.duration_s, scene.timing.control_period_s)
}

/// Which plugin a run uses.
struct PluginIdentity {
    path: PathBuf,
    name: String,
    version: String,
    report: forcelab_host::PluginReport,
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

/// Finds, opens and checks the scene's plugin (a library, or an FMU for a path ending in
/// `.fmu`) and creates its instance.
fn open_controller(
    scene: &Scene,
    prepared: &Prepared,
    search: &PluginSearch,
) -> Result<(ControllerInstance, PluginIdentity), RunError> {
    let path = search.resolve(&scene.controller.plugin)?;
    let (descriptor, params, instance) = if is_fmu(&path) {
        let fmu = FmuInstance::open(FmuSetup {
            fmu: &path,
            scene,
            joints: &prepared.robot.joint_names,
            references: &prepared.references,
            control_period_s: scene.timing.control_period_s,
            stop_time_s: scene.duration_s,
        })?;
        let (name, version) = fmu.name_and_version();
        let descriptor = forcelab_host::PluginDescriptorReport {
            path: path.clone(),
            name,
            version,
            abi: "FMI 3.0".into(),
            descriptor_size: 0,
            params: None,
        };
        let params = scene.controller.params.clone();
        (descriptor, params, ControllerInstance::from(fmu))
    } else {
        let library = PluginLibrary::open(&path)?;
        let descriptor = forcelab_host::PluginDescriptorReport::of(&library);
        let params = forcelab_host::declared_params::checked_params(
            scene,
            library.declared_params(),
            &descriptor.name,
            prepared.robot.joint_names.len(),
        )?;
        let plugin = PluginInstance::create(
            library,
            InstanceSetup {
                robot: &prepared.robot,
                nominal_model: prepared.nominal.clone(),
                params: &params,
                references: &prepared.references,
                control_period_s: scene.timing.control_period_s,
                seed: scene.seed,
            },
        )?;
        (descriptor, params, ControllerInstance::from(plugin))
    };
    let report = forcelab_host::PluginReport::of(descriptor, &params, &instance);
    let (name, version) = (
        report.descriptor.name.clone(),
        report.descriptor.version.clone(),
    );
    Ok((
        instance,
        PluginIdentity {
            path,
            name,
            version,
            report,
        },
    ))
}

/// Whether the plugin file is an FMU (its extension is `.fmu`, in any case).
fn is_fmu(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"))
}

/// What `forcelab check` found: a one-line description of the run (its `Display`) and the
/// warnings (the URDF loader's, then the scene's, each naming its file and line).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneCheck {
    /// `robot `beam_rig` with 1 joints, controller joint_pd 0.1.0 from ..., 2000 ticks of 10
    /// physics steps`.
    pub summary: String,
    /// What may not go as expected, though the run would start.
    pub warnings: Vec<String>,
}

impl std::fmt::Display for SceneCheck {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.summary)
    }
}

/// Validates everything a run checks before its first step, without running it: the scene
/// against the robot (names, initial state within the joint limits and the safety bounds), the
/// plant, the plugin (found, ABI checked) and its parameters (the instance is created and
/// destroyed), and the sensor, actuator and processor models.
pub fn check_scene(scene: &Scene) -> Result<SceneCheck, RunError> {
    let prepared = prepare(scene)?;
    build_plant(scene, &prepared)?;
    let (instance, plugin) =
        open_controller(scene, &prepared, &PluginSearch::standard(&scene.dir))?;
    build_devices(scene, &prepared, &instance)?;
    let summary = format!(
        "robot `{}` with {} joints, controller {} {} from {} declaring {} channels, {} ticks of {} physics steps",
        prepared.model.name,
        prepared.model.dof,
        plugin.name,
        plugin.version,
        plugin.path.display(),
        instance.channels().len(),
        tick_count(scene),
        scene.timing.steps_per_tick
    );
    Ok(SceneCheck {
        summary,
        warnings: prepared.all_warnings(),
    })
}
