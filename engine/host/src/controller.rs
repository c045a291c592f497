//! The controller a run drives, behind one interface: a backend ([`ControllerBackend`]: a C-ABI
//! plugin, an FMU, or one a program gives) and the step bookkeeping every backend shares
//! ([`ControllerInstance`]: the commands held on Discard, the step wall times, the notes).
//! Nothing downstream (the run loop, the devices, the recorder, the metrics) knows which
//! backend it is.

use crate::error::HostError;
use crate::fmu::FmuInstance;
use crate::instance::{PluginInstance, StepOutcome};
use crate::measurement::Measurement;
use crate::model_services::ServiceUse;
use crate::notes::ControllerNotes;
use crate::step_times::StepTimes;
use forcelab_sdk::{Channel, ParamValue};
use std::time::Instant;

/// A controller backend: what a plugin, an FMU or a program's own controller implements. The
/// shared bookkeeping around it is [`ControllerInstance`]'s.
pub trait ControllerBackend {
    /// The log channels it declares (in column order), with their roles.
    fn channels(&self) -> &[Channel];
    /// The cost-table routines it declares it runs every tick (none by default).
    fn routines(&self) -> &[String] {
        &[]
    }
    /// The eq. 27 windows behind its axis-velocity channel (none by default).
    fn velocity_windows(&self) -> &[f64] {
        &[]
    }
    /// The model-service routines it used since the last call, cleared (none by default).
    fn take_service_charges(&self) -> ServiceUse {
        ServiceUse::default()
    }
    /// Runs one control tick on `input`: writes one command per joint into `commands` (which
    /// holds the last tick's) and one value per declared channel into `channels`. After a
    /// `Discard` answer the caller restores the last tick's commands, whatever was written.
    fn step(
        &mut self,
        input: &Measurement<'_>,
        commands: &mut [f64],
        channels: &mut [f64],
    ) -> Result<StepOutcome, HostError>;
    /// Changes declared parameter `name` to `value` between two ticks, before tick `tick`
    /// (simulated time `time_s`). A refusal ([`HostError::ParamRefused`]) leaves the
    /// controller as it was; the default refuses every parameter.
    fn set_param(
        &mut self,
        name: &str,
        value: &ParamValue,
        tick: u64,
        time_s: f64,
    ) -> Result<(), HostError> {
        let _ = (value, tick, time_s);
        Err(HostError::ParamRefused {
            controller: "(this backend)".into(),
            name: name.to_string(),
            reason: "this controller takes no parameter changes during a run".into(),
        })
    }
}

impl ControllerBackend for PluginInstance {
    fn channels(&self) -> &[Channel] {
        PluginInstance::channels(self)
    }
    fn routines(&self) -> &[String] {
        PluginInstance::routines(self)
    }
    fn velocity_windows(&self) -> &[f64] {
        PluginInstance::velocity_windows(self)
    }
    fn take_service_charges(&self) -> ServiceUse {
        PluginInstance::take_service_charges(self)
    }
    fn step(
        &mut self,
        input: &Measurement<'_>,
        commands: &mut [f64],
        channels: &mut [f64],
    ) -> Result<StepOutcome, HostError> {
        PluginInstance::step(self, input, commands, channels)
    }
    fn set_param(
        &mut self,
        name: &str,
        value: &ParamValue,
        tick: u64,
        time_s: f64,
    ) -> Result<(), HostError> {
        PluginInstance::set_param(self, name, value, tick, time_s)
    }
}

impl ControllerBackend for FmuInstance {
    fn channels(&self) -> &[Channel] {
        FmuInstance::channels(self)
    }
    fn step(
        &mut self,
        input: &Measurement<'_>,
        commands: &mut [f64],
        channels: &mut [f64],
    ) -> Result<StepOutcome, HostError> {
        FmuInstance::step(self, input, commands, channels)
    }
}

/// A live controller: its backend and the bookkeeping of its steps.
pub struct ControllerInstance {
    backend: Box<dyn ControllerBackend>,
    commands: Vec<f64>,
    held: Vec<f64>,
    channel_values: Vec<f64>,
    step_times: StepTimes,
    notes: ControllerNotes,
    last_step_wall_s: f64,
}

impl ControllerInstance {
    /// `backend` commanding `n_commands` joints (its commands start at zero).
    pub fn new(backend: Box<dyn ControllerBackend>, n_commands: usize) -> Self {
        let n_channels = backend.channels().len();
        Self {
            backend,
            commands: vec![0.0; n_commands],
            held: vec![0.0; n_commands],
            channel_values: vec![0.0; n_channels],
            step_times: StepTimes::default(),
            notes: ControllerNotes::default(),
            last_step_wall_s: 0.0,
        }
    }

    /// Keeps room for `ticks` step times, so that no step allocates.
    pub fn reserve_ticks(&mut self, ticks: usize) {
        self.step_times = StepTimes::with_capacity(ticks);
    }

    /// The log channels it declared (an FMU's: its logged outputs).
    pub fn channels(&self) -> &[Channel] {
        self.backend.channels()
    }

    /// The cost-table routines it declared it runs every tick (none for an FMU).
    pub fn routines(&self) -> &[String] {
        self.backend.routines()
    }

    /// The eq. 27 windows behind its axis-velocity channel (ABI 1.2; none for an FMU).
    pub fn velocity_windows(&self) -> &[f64] {
        self.backend.velocity_windows()
    }

    /// The model-service routines it used since the last call, cleared (none for an FMU).
    pub fn take_service_charges(&self) -> ServiceUse {
        self.backend.take_service_charges()
    }

    /// The commands of the last step (held ones after a Discard).
    pub fn commands(&self) -> &[f64] {
        &self.commands
    }

    /// The channel values of the last step.
    pub fn channel_values(&self) -> &[f64] {
        &self.channel_values
    }

    /// Runs one control tick on its measurements: timed, the commands held on Discard, a
    /// Warning or Discard noted with its tick. An error is returned as the backend gave it.
    pub fn step(&mut self, input: &Measurement<'_>) -> Result<(), HostError> {
        self.held.copy_from_slice(&self.commands);
        let started = Instant::now();
        let outcome = self
            .backend
            .step(input, &mut self.commands, &mut self.channel_values);
        self.last_step_wall_s = started.elapsed().as_secs_f64();
        self.step_times.record(self.last_step_wall_s);
        let outcome = outcome?;
        if matches!(outcome, StepOutcome::Discard(_)) {
            self.commands.copy_from_slice(&self.held);
        }
        self.notes.note(input.tick, outcome);
        Ok(())
    }

    /// Changes declared parameter `name` to `value` before tick `tick` (at `time_s`); see
    /// [`ControllerBackend::set_param`].
    pub fn set_param(
        &mut self,
        name: &str,
        value: &ParamValue,
        tick: u64,
        time_s: f64,
    ) -> Result<(), HostError> {
        self.backend.set_param(name, value, tick, time_s)
    }

    /// Wall time of the last step call, s.
    pub fn last_step_wall_s(&self) -> f64 {
        self.last_step_wall_s
    }

    /// The wall times of every step so far.
    pub fn step_times(&self) -> &StepTimes {
        &self.step_times
    }

    /// The Warning and Discard answers so far.
    pub fn notes(&self) -> &ControllerNotes {
        &self.notes
    }
}
