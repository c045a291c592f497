//! One run: scene → plant + controller → multi-rate loop → recorder → outputs.
//!
//! Clock: the control period T is an exact multiple of the physics step (`steps_per_tick`);
//! tick k happens at t = k·T, right before the physics steps of its period. The command of
//! tick k is held (zero-order hold) over those steps. Scene events take effect at the first
//! physics step at or after their time.

use crate::actuation::Actuation;
use crate::budget::ProcessorAccount;
use crate::error::RunError;
use crate::force_metrics::force_metrics;
use crate::host::{
    ControllerInstance, InstanceSetup, PluginLibrary, PluginSearch, StepOutcome, TickInputs,
};
use crate::layout::{Layout, MEASURED_AXIS_VELOCITY};
use crate::metrics::{scene_latency_s, scene_windows, VelocityProbe};
use crate::outputs::{sha256_bytes, sha256_file, write_json, Manifest, Summary};
use crate::recorder::CsvRecorder;
use crate::regime_metrics::{regime_channel, RegimeSwitch};
use crate::sensing::Sensing;
use crate::setup::{prepare, spring_hardening, Prepared};
use crate::truth::TruthTracker;
use forcelab_plant::Plant;
use forcelab_scene::{EventAction, Profile, Scene};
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

/// Receives progress while a run goes (a progress bar, a frame sampler...).
pub trait RunObserver {
    /// Simulated time reached, s, out of the scene's duration (once per control tick).
    fn progress(&mut self, _sim_time_s: f64, _duration_s: f64) {}
    /// Called after every physics step; keep it cheap.
    fn after_step(&mut self, _view: &StepView<'_>) {}
    /// Checked after every control tick: `true` ends the run there (its outputs are still
    /// written; `summary.json` says `"stopped_early": true`).
    fn should_stop(&self) -> bool {
        false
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

/// Runs a scene to the end or to its first error. Whatever happens after the output directory
/// exists, `summary.json` is written, and a run that started keeps the log it wrote so far.
pub fn run_scene(
    scene: &Scene,
    options: &RunOptions,
    observer: &mut dyn RunObserver,
) -> Result<RunReport, RunError> {
    let out_dir = output_dir(scene, options);
    std::fs::create_dir_all(&out_dir).map_err(|e| RunError::io(&out_dir, e))?;
    let mut summary = Summary::default();
    let result = Simulation::start(scene, options, &out_dir).and_then(|mut sim| {
        let outcome = sim.run(observer);
        sim.finish(&mut summary);
        outcome
    });
    summary.status = if result.is_ok() { "ok" } else { "error" }.into();
    summary.error = result.as_ref().err().map(|e| e.to_string());
    write_json(&out_dir.join("summary.json"), &summary)?;
    result.map(|()| RunReport { out_dir, summary })
}

/// The state of a run in progress.
struct Simulation<'a> {
    scene: &'a Scene,
    prepared: Prepared,
    plant: Plant,
    controller: ControllerInstance,
    layout: Layout,
    recorder: CsvRecorder,
    log_path: PathBuf,
    sensing: Sensing,
    actuation: Actuation,
    processor: Option<ProcessorAccount>,
    row: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    refs: Vec<f64>,
    profiles: Vec<Profile>,
    next_event: usize,
    truth: TruthTracker,
    ticks: u64,
    warnings: u64,
    discards: u64,
    messages: Vec<String>,
    force_ref: Option<usize>,
    force_series: Vec<(f64, f64)>,
    wall: Instant,
    wall_time_s: f64,
    stopped_early: bool,
    q_true: Vec<f64>,
    tool: Option<ToolTruth>,
    /// Index of the plugin's regime flag among its channels (`regime`, else `SHybrid`).
    regime_channel: Option<usize>,
    regime: RegimeSwitch,
}

/// The tool link's true velocity along the surface's inward normal, and the velocity-lag probe
/// when the plugin logs its measured velocity (`ctl_MezXVel_m_s`).
struct ToolTruth {
    link: usize,
    inward: nalgebra::Vector3<f64>,
    measured_column: Option<usize>,
    probe: VelocityProbe,
}

impl<'a> Simulation<'a> {
    fn start(scene: &'a Scene, options: &RunOptions, out_dir: &Path) -> Result<Self, RunError> {
        let prepared = prepare(scene)?;
        let plant =
            Plant::new(&prepared.model, &prepared.plant).map_err(|source| RunError::Plant {
                file: scene.path.clone(),
                source,
            })?;
        let search = options
            .search
            .clone()
            .unwrap_or_else(|| PluginSearch::standard(&scene.dir));
        let (controller, plugin) = open_controller(scene, &prepared, &search)?;
        let layout = Layout::new(
            &prepared.model,
            &prepared.references,
            controller.channels(),
            prepared.robot.command_kind,
        );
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
            channels: layout.channels.clone(),
        };
        write_json(&out_dir.join("manifest.json"), &manifest)?;
        let log_path = out_dir.join("log.csv");
        let recorder = CsvRecorder::create(&log_path, &layout.channels)
            .map_err(|e| RunError::io(&log_path, e))?;
        let n = layout.n;
        let n_ticks = tick_count(scene);
        let sensing = Sensing::new(scene, &prepared)?;
        let actuation = Actuation::new(scene, &prepared.model)?;
        let processor = scene
            .processor
            .as_ref()
            .map(|p| {
                ProcessorAccount::new(
                    scene,
                    p,
                    controller.routines(),
                    sensing.models_force_sensor(),
                )
            })
            .transpose()?;
        Ok(Self {
            sensing,
            actuation,
            processor,
            row: vec![0.0; layout.width()],
            q: vec![0.0; n],
            qd: vec![0.0; n],
            refs: vec![0.0; prepared.references.len()],
            profiles: scene.references.iter().map(|r| r.profile.clone()).collect(),
            force_ref: prepared.references.iter().position(|r| r == "force_n"),
            force_series: Vec::with_capacity(n_ticks as usize),
            next_event: 0,
            truth: TruthTracker::default(),
            ticks: 0,
            warnings: 0,
            discards: 0,
            messages: Vec::new(),
            wall: Instant::now(),
            wall_time_s: 0.0,
            stopped_early: false,
            q_true: vec![0.0; n],
            tool: tool_truth(&prepared, &plant, &layout),
            regime_channel: regime_channel(controller.channels()),
            regime: RegimeSwitch::default(),
            scene,
            prepared,
            plant,
            controller,
            layout,
            recorder,
            log_path,
        })
    }

    /// The loop over control ticks; on error the log written so far is flushed.
    fn run(&mut self, observer: &mut dyn RunObserver) -> Result<(), RunError> {
        self.wall = Instant::now();
        let n_ticks = tick_count(self.scene);
        let mut result = Ok(());
        for tick in 0..n_ticks {
            result = self.tick(tick, observer);
            if result.is_err() {
                break;
            }
            observer.progress(
                self.plant.steps() as f64 * self.plant.dt_s(),
                self.scene.duration_s,
            );
            if observer.should_stop() {
                self.stopped_early = true;
                break;
            }
        }
        self.wall_time_s = self.wall.elapsed().as_secs_f64();
        let flushed = self
            .recorder
            .flush()
            .map_err(|e| RunError::io(&self.log_path, e));
        result.and(flushed)
    }

    fn tick(&mut self, tick: u64, observer: &mut dyn RunObserver) -> Result<(), RunError> {
        let time_s = tick as f64 * self.scene.timing.control_period_s;
        let first_step = self.plant.steps();
        for (value, profile) in self.refs.iter_mut().zip(&self.profiles) {
            *value = profile.value_at(time_s);
        }
        let m = self.sensing.measure(time_s, &self.plant);
        let inputs = TickInputs {
            tick,
            time_s,
            q: m.q,
            wrench: m.wrench,
            wrench_age_s: m.wrench_age_s,
            gauges: m.gauges,
            qd_est: m.qd_est,
            references: &self.refs,
        };
        let started = Instant::now();
        let outcome = self.controller.step(&inputs);
        let wall_s = started.elapsed().as_secs_f64();
        self.q.copy_from_slice(m.q);
        let (wrench, wrench_age_s) = (m.wrench, m.wrench_age_s);
        self.note(tick, outcome?);
        self.check_commands(tick, time_s)?;
        let services = self.controller.take_service_charges();
        if let Some(p) = self.processor.as_mut() {
            p.tick(services, self.sensing.models_force_sensor());
        }
        self.actuation
            .command(first_step, self.controller.commands(), wall_s)?;
        self.ticks += 1;
        let mut force_measured_n = f64::NAN;
        for s in 0..self.scene.timing.steps_per_tick {
            self.apply_due_events()?;
            self.actuation
                .before_step(self.plant.steps(), &mut self.plant);
            if s == 0 {
                // The row's `true_in_contact` covers the period that just ended.
                force_measured_n = self.record(time_s, wrench, wrench_age_s)?;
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

    fn note(&mut self, tick: u64, outcome: StepOutcome) {
        let message = match outcome {
            StepOutcome::Ok => return,
            StepOutcome::Warning(m) => {
                self.warnings += 1;
                m
            }
            StepOutcome::Discard(m) => {
                self.discards += 1;
                m
            }
        };
        if self.messages.len() < 20 {
            self.messages.push(format!("tick {tick}: {message}"));
        }
    }

    fn check_commands(&self, tick: u64, time_s: f64) -> Result<(), RunError> {
        match self
            .controller
            .commands()
            .iter()
            .position(|c| !c.is_finite())
        {
            None => Ok(()),
            Some(i) => Err(RunError::NonFiniteCommand {
                channel: self.layout.command_name(i).to_string(),
                value: self.controller.commands()[i],
                tick,
                time_s,
            }),
        }
    }

    /// Writes the row of this tick; returns the measured normal force.
    fn record(
        &mut self,
        time_s: f64,
        wrench: Option<[f64; 6]>,
        wrench_age_s: f64,
    ) -> Result<f64, RunError> {
        let l = &self.layout;
        let n = l.n;
        self.row[0] = time_s;
        self.row[l.q..l.q + n].copy_from_slice(&self.q);
        self.row[l.tau_cmd..l.tau_cmd + n].copy_from_slice(self.controller.commands());
        self.row[l.tau_applied..l.tau_applied + n].copy_from_slice(self.actuation.applied());
        let w = wrench.unwrap_or([f64::NAN; 6]);
        self.row[l.wrench..l.wrench + 6].copy_from_slice(&w);
        self.row[l.wrench + 6] = wrench_age_s;
        let measured = self.measured_normal_force(wrench);
        self.row[l.force_measured] = measured;
        self.row[l.refs..l.refs + self.refs.len()].copy_from_slice(&self.refs);
        let values = self.controller.channel_values();
        self.row[l.plugin..l.plugin + values.len()].copy_from_slice(values);
        if let Some(c) = self.regime_channel {
            let value = values.get(c).copied().unwrap_or(f64::NAN);
            self.regime.tick(time_s, self.truth.first_contact_s, value);
        }
        self.plant.joint_velocities(&mut self.qd);
        self.row[l.truth..l.truth + n].copy_from_slice(&self.qd);
        let contact = self.plant.contact();
        let tail = l.truth + n;
        self.row[tail] = contact.normal_force_n;
        self.row[tail + 1] = contact.env_deflection_m;
        self.row[tail + 2] = f64::from(u8::from(self.truth.contact_in_tick));
        self.row[tail + 3] = self.plant.kinetic_energy_j();
        self.row[tail + 4] = self.tool_velocity();
        self.probe_velocity();
        if let Some(r) = self.force_ref {
            self.force_series.push((self.refs[r], measured));
        }
        self.recorder
            .write_row(&self.row)
            .map_err(|e| RunError::io(&self.log_path, e))?;
        Ok(measured)
    }

    /// True velocity of the tool link origin along the inward normal, m/s (NaN without both).
    fn tool_velocity(&self) -> f64 {
        self.tool
            .as_ref()
            .and_then(|t| Some(self.plant.link_velocity(t.link)?.0.dot(&t.inward)))
            .unwrap_or(f64::NAN)
    }

    /// Adds the row just filled to the velocity-lag window once contact was made.
    fn probe_velocity(&mut self) {
        let Some(tool) = self.tool.as_mut() else {
            return;
        };
        let Some(column) = tool.measured_column else {
            return;
        };
        if self.truth.first_contact_s.is_none() {
            return;
        }
        let tail = self.layout.truth + self.layout.n;
        let sample = [self.row[column], self.row[tail + 4], self.row[tail]];
        self.plant.joint_positions(&mut self.q_true);
        tool.probe
            .record(sample, &tool.inward, &self.q_true, &self.qd);
    }

    /// The measured force along the surface's inward normal (the force the robot applies to
    /// the environment, as the sensor sees it); without an environment, the sensor's x axis.
    fn measured_normal_force(&self, wrench: Option<[f64; 6]>) -> f64 {
        let Some(w) = wrench else { return f64::NAN };
        let force = nalgebra::Vector3::new(w[0], w[1], w[2]);
        let frame = self
            .prepared
            .sensor_link
            .and_then(|l| self.plant.link_pose(l));
        match (self.plant.environment(), frame) {
            (Some(env), Some(pose)) => -(pose.rotation * force).dot(&env.surface_normal),
            _ => w[0],
        }
    }

    fn apply_due_events(&mut self) -> Result<(), RunError> {
        let t = self.plant.steps() as f64 * self.plant.dt_s();
        while let Some(event) = self.scene.events.get(self.next_event) {
            if event.at_s > t + 1e-12 {
                break;
            }
            self.next_event += 1;
            match &event.action {
                EventAction::MoveSurface { delta_m } => self.plant.move_surface(*delta_m),
                EventAction::SetEnvironment {
                    preset,
                    stiffness_n_m,
                    damping_n_s_m,
                    hardening,
                } => {
                    let base = preset.map(|p| p.material());
                    let current = self
                        .plant
                        .environment()
                        .map(|e| (e.stiffness_n_m, e.damping_n_s_m));
                    if let Some((k0, c0)) = current {
                        let k = stiffness_n_m
                            .or(base.map(|m| m.stiffness_n_m))
                            .unwrap_or(k0);
                        let c = damping_n_s_m
                            .or(base.map(|m| m.damping_n_s_m))
                            .unwrap_or(c0);
                        self.plant.set_surface_material(k, c);
                    }
                    // The event's hardening, else the new preset's (none for a linear one),
                    // else the current one.
                    let new_hardening = match (hardening, base) {
                        (Some(h), _) => Some(Some(*h)),
                        (None, Some(m)) => Some(m.hardening),
                        (None, None) => None,
                    };
                    if let Some(h) = new_hardening {
                        self.plant
                            .set_surface_hardening(h.map(spring_hardening))
                            .map_err(|source| RunError::Plant {
                                file: self.scene.path.clone(),
                                source,
                            })?;
                    }
                }
                EventAction::SetReference { name, profile } => {
                    if let Some(i) = self.prepared.references.iter().position(|r| r == name) {
                        self.profiles[i] = profile.clone();
                    }
                }
            }
        }
        Ok(())
    }

    fn check_blow_up(&mut self, time_s: f64) -> Result<(), RunError> {
        self.plant.joint_velocities(&mut self.qd);
        let limit = self.scene.safety.max_joint_speed_rad_s;
        if let Some(i) = self
            .qd
            .iter()
            .position(|v| !v.is_finite() || v.abs() > limit)
        {
            return Err(RunError::BlowUp {
                time_s,
                what: format!(
                    "joint `{}` velocity {} exceeds safety.max_joint_speed_rad_s = {limit}",
                    self.prepared.robot.joint_names[i], self.qd[i]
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
            torque_saturations: self.actuation.saturations(),
            force_sensor_saturations: self.sensing.force_saturations(),
            processor: self.processor.as_ref().map(ProcessorAccount::report),
            stopped_early: self.stopped_early,
            peak_contact_force_n: self.truth.peak_contact_force_n,
            contact_losses: self.truth.contact_losses,
            first_contact_time_s: self.truth.first_contact_s,
            final_force_error_n: final_error(&self.force_series),
            controller_warnings: self.warnings,
            controller_discards: self.discards,
            controller_messages: self.messages.clone(),
            model_warnings: self.prepared.warnings.clone(),
            ..Summary::default()
        };
        self.velocity_lag(summary);
        summary.regime = self.regime.figures(self.truth.first_contact_s);
        if self.force_ref.is_some() {
            let period_s = self.scene.timing.control_period_s;
            let first_contact = self.truth.first_contact_s;
            summary.force = force_metrics(&self.force_series, period_s, first_contact);
        }
    }

    /// The velocity-lag figures, when the plugin logs `ctl_MezXVel_m_s` and contact was made.
    fn velocity_lag(&self, summary: &mut Summary) {
        let Some(tool) = self.tool.as_ref().filter(|t| t.measured_column.is_some()) else {
            return;
        };
        if self.truth.first_contact_s.is_none() {
            return;
        }
        let windows = scene_windows(self.scene, self.prepared.model.dof);
        let period_s = self.scene.timing.control_period_s;
        let lag = tool
            .probe
            .analyse(&windows, period_s, scene_latency_s(self.scene));
        summary.velocity_lag_s = lag.lag_s;
        summary.oscillation_hz = lag.oscillation_hz;
        summary.velocity_phase_deg = lag.phase_deg;
        summary.velocity_window_n = Some(lag.window_n);
        summary.velocity_lag_expected_s = Some(lag.expected_s);
        summary.velocity_loop_delay_expected_s = lag.loop_delay_expected_s;
        summary.velocity_lag_paper_s = Some(lag.paper_s);
    }
}

/// The tool-velocity truth of a run with a tool link and an environment.
fn tool_truth(prepared: &Prepared, plant: &Plant, layout: &Layout) -> Option<ToolTruth> {
    let link = prepared.robot.tool_link?;
    let inward = -plant.environment()?.surface_normal.try_normalize(1e-12)?;
    Some(ToolTruth {
        link,
        inward,
        measured_column: layout.plugin_column(MEASURED_AXIS_VELOCITY),
        probe: VelocityProbe::new(&prepared.model, link),
    })
}

/// Number of control ticks covering the scene's duration.
fn tick_count(scene: &Scene) -> u64 {
    let ratio = scene.duration_s / scene.timing.control_period_s;
    (ratio - 1e-9).ceil().max(0.0) as u64
}

/// Mean of (reference − measured) over the last 20 % of the samples.
fn final_error(series: &[(f64, f64)]) -> Option<f64> {
    let start = series.len() - series.len() / 5;
    let tail = &series[start.min(series.len())..];
    let tail: Vec<f64> = tail
        .iter()
        .filter(|(_, m)| m.is_finite())
        .map(|(r, m)| r - m)
        .collect();
    (!tail.is_empty()).then(|| tail.iter().sum::<f64>() / tail.len() as f64)
}

/// Which plugin a run uses.
struct PluginIdentity {
    path: PathBuf,
    name: String,
    version: String,
}

/// Finds, opens and checks the scene's plugin and creates its instance.
fn open_controller(
    scene: &Scene,
    prepared: &Prepared,
    search: &PluginSearch,
) -> Result<(ControllerInstance, PluginIdentity), RunError> {
    let path = search.resolve(&scene.controller.plugin)?;
    let library = PluginLibrary::open(&path)?;
    let (name, version) = library.name_and_version();
    let instance = ControllerInstance::create(
        library,
        InstanceSetup {
            robot: &prepared.robot,
            nominal_model: prepared.nominal.clone(),
            params: &scene.controller.params,
            references: &prepared.references,
            control_period_s: scene.timing.control_period_s,
            seed: scene.seed,
        },
    )?;
    Ok((
        instance,
        PluginIdentity {
            path,
            name,
            version,
        },
    ))
}

/// Validates everything a run needs without running it: the scene against the robot, the
/// plant, the plugin (found, ABI checked) and its parameters (the instance is created and
/// destroyed). Returns a one-line description.
pub fn check_scene(scene: &Scene) -> Result<String, RunError> {
    let prepared = prepare(scene)?;
    Plant::new(&prepared.model, &prepared.plant).map_err(|source| RunError::Plant {
        file: scene.path.clone(),
        source,
    })?;
    let (instance, plugin) =
        open_controller(scene, &prepared, &PluginSearch::standard(&scene.dir))?;
    Ok(format!(
        "robot `{}` with {} joints, controller {} {} from {} declaring {} channels, {} ticks of {} physics steps",
        prepared.model.name,
        prepared.model.dof,
        plugin.name,
        plugin.version,
        plugin.path.display(),
        instance.channels().len(),
        tick_count(scene),
        scene.timing.steps_per_tick
    ))
}
