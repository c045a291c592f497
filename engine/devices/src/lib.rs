//! forcelab device models: the deterministic sensors, actuators, latency and processor budget
//! that sit between the plant and a controller, after Volpe & Khosla, *Computational
//! considerations in the implementation of force control strategies* (1994).
//!
//! - [`bounds`]: the admissible interval of a configuration value (every `validate()`).
//! - [`rng`]: one ChaCha stream per device, seeded from (scene seed, device name).
//! - [`force_torque`]: the Lord 15/50 wrist sensor (gauges, clock, delivery) and the host's
//!   `sgtoft` conversion with end-effector weight compensation (eq. 28–33).
//! - [`resolver`]: the 16-bit joint resolvers with last-bit flicker (§6.2).
//! - [`strain_gauge`]: the Chiu & Lee beam rig's gauge bridge electronics (a 20 Hz low-pass
//!   and a 12-bit ADC over ±10 N, parameter sheet §3.3).
//! - [`actuator`]: torque amplifiers with limit, lag and ripple, and the Chiu & Lee PID rate
//!   servo (a joint-rate command becomes a motor current).
//! - [`latency`]: the delay between computing a command and applying it.
//! - [`processor`]: the MC3200 / M68020 time budget of Fig. 3 and §5.5.
//! - [`routines`]: host implementations of the routines of Fig. 3 for benchmarking.
//!
//! Nothing here allocates in the per-step or per-tick functions; every random draw comes from a
//! device's own stream, so runs are byte-reproducible.

#![forbid(unsafe_code)]

pub mod actuator;
pub mod bounds;
pub mod error;
pub mod force_torque;
pub mod latency;
pub mod processor;
pub mod resolver;
pub mod rng;
pub mod routines;
pub mod strain_gauge;

pub use bounds::Bounds;
pub use error::DeviceError;
