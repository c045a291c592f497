//! What a controller gets at a tick: the contract between the run's sensing and the host.

use forcelab_model::Wrench;

/// One tick's measurements: what the controller gets (all measured, none of it ground truth),
/// from the sensors to the plugin host ([`crate::ControllerInstance::step`]) and the
/// log's measured columns.
#[derive(Debug, Clone, Copy)]
pub struct Measurement<'a> {
    /// Tick counter.
    pub tick: u64,
    /// Tick time, s.
    pub time_s: f64,
    /// Measured joint positions.
    pub q: &'a [f64],
    /// Measured (converted) wrench in the sensor frame (or `tool_frame`), `None` without a
    /// sensor or before its first sample.
    pub wrench: Option<Wrench>,
    /// Age of the sample behind `wrench`, s.
    pub wrench_age_s: f64,
    /// Raw gauges of that sample, when modelled.
    pub gauges: Option<[f64; 8]>,
    /// The host's velocity estimate (eq. 27), when enabled.
    pub qd_est: Option<&'a [f64]>,
    /// Reference channel values at the tick.
    pub references: &'a [f64],
}
