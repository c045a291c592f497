//! The controller a run drives, a C-ABI plugin or an FMU, behind one interface: nothing
//! downstream (the run loop, the devices, the recorder, the metrics) knows which it is.

use crate::error::HostError;
use crate::fmu::FmuInstance;
use crate::instance::{PluginChannel, PluginInstance, StepOutcome};
use crate::measurement::Measurement;
use crate::model_services::ServiceUse;

/// A live controller: a plugin instance or an FMU instance.
pub struct ControllerInstance {
    backend: Backend,
}

enum Backend {
    Plugin(PluginInstance),
    Fmu(FmuInstance),
}

impl From<PluginInstance> for ControllerInstance {
    fn from(instance: PluginInstance) -> Self {
        Self {
            backend: Backend::Plugin(instance),
        }
    }
}

impl From<FmuInstance> for ControllerInstance {
    fn from(instance: FmuInstance) -> Self {
        Self {
            backend: Backend::Fmu(instance),
        }
    }
}

impl ControllerInstance {
    /// The log channels it declared (an FMU's: its logged outputs).
    pub fn channels(&self) -> &[PluginChannel] {
        match &self.backend {
            Backend::Plugin(p) => p.channels(),
            Backend::Fmu(f) => f.channels(),
        }
    }

    /// The cost-table routines it declared it runs every tick (none for an FMU).
    pub fn routines(&self) -> &[String] {
        match &self.backend {
            Backend::Plugin(p) => p.routines(),
            Backend::Fmu(_) => &[],
        }
    }

    /// The eq. 27 windows behind its axis-velocity channel (ABI 1.2; none for an FMU).
    pub fn velocity_windows(&self) -> &[f64] {
        match &self.backend {
            Backend::Plugin(p) => p.velocity_windows(),
            Backend::Fmu(_) => &[],
        }
    }

    /// The model-service routines it used since the last call, cleared (none for an FMU).
    pub fn take_service_charges(&self) -> ServiceUse {
        match &self.backend {
            Backend::Plugin(p) => p.take_service_charges(),
            Backend::Fmu(_) => ServiceUse::default(),
        }
    }

    /// The commands of the last step (held ones after a Discard).
    pub fn commands(&self) -> &[f64] {
        match &self.backend {
            Backend::Plugin(p) => p.commands(),
            Backend::Fmu(f) => f.commands(),
        }
    }

    /// The channel values of the last step.
    pub fn channel_values(&self) -> &[f64] {
        match &self.backend {
            Backend::Plugin(p) => p.channel_values(),
            Backend::Fmu(f) => f.channel_values(),
        }
    }

    /// Runs one control tick on its measurements.
    pub fn step(&mut self, input: &Measurement<'_>) -> Result<StepOutcome, HostError> {
        match &mut self.backend {
            Backend::Plugin(p) => p.step(input),
            Backend::Fmu(f) => f.step(input),
        }
    }
}
