//! How samples reach the controller (§6.2): streamed at the sensor's 416 Hz, where a slower
//! control clock never sees some samples and each is up to one sensor period old, or requested
//! at the tick, which the sensor's clock skew limits to 250 Hz.

use super::sensor::{FtSensor, GaugeSample};
use crate::bounds::Bounds;
use crate::error::DeviceError;

/// Slack on the request spacing, s, so that ticks exactly 1/max_rate apart are accepted.
const REQUEST_EPS_S: f64 = 1e-9;

/// The delivery mode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Delivery {
    /// The controller reads the latest complete clock sample.
    Stream,
    /// The controller requests a sample at each tick, at most `max_rate_hz` (250 in the paper).
    OnRequest {
        /// Maximum request rate, Hz.
        max_rate_hz: f64,
    },
}

impl Delivery {
    /// The request-rate limit of the paper's sensor, Hz (§6.2: the clock skew allows 250 Hz).
    pub const PAPER_MAX_REQUEST_RATE_HZ: f64 = 250.0;

    /// Checks the request rate (`max_request_rate_hz` in a scene): > 0 and ≤ 100 kHz.
    pub fn validate(&self) -> Result<(), DeviceError> {
        match *self {
            Self::Stream => Ok(()),
            Self::OnRequest { max_rate_hz } => Bounds::POSITIVE
                .at_most(1e5)
                .check("ft_delivery", "max_request_rate_hz", max_rate_hz)
                .map(drop),
        }
    }
}

/// A sample as the controller receives it at a tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delivered {
    /// The sample.
    pub sample: GaugeSample,
    /// Tick time minus sample time, s.
    pub age_s: f64,
    /// The sample differs from the one delivered at the previous tick.
    pub fresh: bool,
}

/// The controller side of the sensor link.
#[derive(Debug, Clone, PartialEq)]
pub struct FtDelivery {
    mode: Delivery,
    min_spacing_s: f64,
    last: Option<GaugeSample>,
}

impl FtDelivery {
    /// A delivery in `mode`.
    pub fn new(mode: Delivery) -> Result<Self, DeviceError> {
        mode.validate()?;
        let min_spacing_s = match mode {
            Delivery::Stream => 0.0,
            Delivery::OnRequest { max_rate_hz } => 1.0 / max_rate_hz,
        };
        Ok(Self {
            mode,
            min_spacing_s,
            last: None,
        })
    }

    /// The sample the controller gets at the tick at `time_s`: `Stream` gives the latest complete
    /// clock sample; `OnRequest` takes a sample now unless the previous request was less than
    /// 1/max_rate_hz ago, in which case the previous (older) sample is returned again.
    /// `None` until a first sample exists.
    pub fn at_tick(&mut self, time_s: f64, sensor: &mut FtSensor) -> Option<Delivered> {
        let sample = match self.mode {
            Delivery::Stream => *sensor.latest()?,
            Delivery::OnRequest { .. } => match self.last {
                Some(prev) if time_s - prev.time_s < self.min_spacing_s - REQUEST_EPS_S => prev,
                _ => sensor.sample_now(time_s),
            },
        };
        let fresh = self.last.is_none_or(|p| p != sample);
        self.last = Some(sample);
        Some(Delivered {
            sample,
            age_s: time_s - sample.time_s,
            fresh,
        })
    }
}
