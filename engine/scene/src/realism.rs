//! The implementation-realism sections (Volpe & Khosla §5–6): `[sensors]`, `[actuators]`,
//! `[processor]`, `[model_error]`, and the compute latency keys of `[timing]`. Every section is
//! optional; absent, the corresponding detail is ideal (exact joint angles, the sensor joint's
//! wrench as is, commands applied at once, the nominal model equal to the plant).

use std::collections::BTreeMap;

use toml::de::DeValue;

use forcelab_devices::actuator::{AmplifierConfig, RateServoConfig};
use forcelab_devices::force_torque::{Delivery, ForceTorqueConfig, FtSensorConfig};
use forcelab_devices::latency::LatencySpec;
use forcelab_devices::processor::{ProcessorConfig, ProcessorSet};
use forcelab_devices::resolver::ResolverConfig;
use forcelab_devices::strain_gauge::StrainGaugeConfig;
use forcelab_devices::DeviceError;

use crate::error::quote;
use crate::ranges;
use crate::reader::{Bounds, Field, Result, Table};

/// `[sensors]`: each detail's config is the device's own type (`forcelab_devices`), with its
/// defaults and its only range checks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SensorsSpec {
    /// `[sensors.force_torque]`: the strain-gauge sensor model; `None` = ideal joint wrench.
    pub force_torque: Option<ForceTorqueConfig>,
    /// `[sensors.strain_gauge]`: the beam rig's gauge bridge electronics; `None` = ideal joint
    /// wrench (at most one of this and `force_torque`).
    pub strain_gauge: Option<StrainGaugeConfig>,
    /// `[sensors.resolvers]`: joint angle quantisation; `None` = exact angles.
    pub resolvers: Option<ResolverConfig>,
    /// `[sensors.velocity]`: the host's eq. 27 velocity service; `None` = not offered.
    pub velocity: Option<VelocitySpec>,
}

/// `[sensors.velocity]`: n of eq. 27 per joint (a single value applies to all joints).
#[derive(Debug, Clone, PartialEq)]
pub struct VelocitySpec {
    /// Window n per joint, or one value for all.
    pub windows: Vec<usize>,
}

/// `[actuators]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorSpec {
    /// The torque amplifier of every joint: `lag_time_constant_s`, `ripple_fraction`,
    /// `ripple_cycles_per_rev`.
    pub amplifier: AmplifierConfig,
    /// Scale of the URDF Coulomb friction (1).
    pub friction_scale: f64,
    /// Scale of the URDF viscous damping (1).
    pub damping_scale: f64,
    /// `[actuators.rate_servo]`: the rate servo used when `controller.command = "rate"`;
    /// `None` = the defaults of [`RateServoConfig`] (the table is rejected with torque commands).
    pub rate_servo: Option<RateServoConfig>,
}

impl Default for ActuatorSpec {
    fn default() -> Self {
        Self {
            amplifier: AmplifierConfig::default(),
            friction_scale: 1.0,
            damping_scale: 1.0,
            rate_servo: None,
        }
    }
}

/// `[model_error]`: how the controller's nominal model differs from the plant.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelErrorSpec {
    /// Extra rotation (roll, pitch, yaw about the joint frame's x, y, z) of joint origins, rad.
    pub joint_origin_rpy_rad: BTreeMap<String, [f64; 3]>,
    /// Extra translation of joint origins, m.
    pub joint_origin_xyz_m: BTreeMap<String, [f64; 3]>,
    /// Scale of every link mass (1).
    pub mass_scale: f64,
    /// Scale of every link inertia tensor (1).
    pub inertia_scale: f64,
    /// Link masses replaced in the nominal model (e.g. the tool), kg.
    pub link_mass_kg: BTreeMap<String, f64>,
}

/// Reads `[sensors]`; `has_sensor_joint` says whether the scene has a `[robot.sensor]`.
pub(crate) fn read_sensors(mut t: Table<'_>, has_sensor_joint: bool) -> Result<SensorsSpec> {
    let force_torque = t.opt_with("force_torque", |f| read_force_torque(f.table()?))?;
    let gauge = t.opt("strain_gauge");
    let strain_gauge = gauge
        .as_ref()
        .map(|f| read_strain_gauge(f.table()?))
        .transpose()?;
    if let Some(f) = gauge.as_ref() {
        if force_torque.is_some() {
            return Err(f.error(
                "give at most one of `[sensors.force_torque]` (the Lord 15/50 wrist sensor) and \
                 `[sensors.strain_gauge]` (the beam rig's gauge electronics): both read the \
                 same sensor joint",
            ));
        }
        if !has_sensor_joint {
            return Err(f.error(
                "needs a compliant sensor joint: add `[robot.sensor]` (the joint whose wrench \
                 the gauge bridge reads)",
            ));
        }
    }
    let spec = SensorsSpec {
        force_torque,
        strain_gauge,
        resolvers: t.opt_with("resolvers", |f| read_resolvers(f.table()?))?,
        velocity: t.opt_with("velocity", |f| read_velocity(f.table()?))?,
    };
    t.finish()?;
    Ok(spec)
}

fn small_integer(field: &Field<'_>, min: u64, max: u64) -> Result<u64> {
    let v = field.u64()?;
    if (min..=max).contains(&v) {
        Ok(v)
    } else {
        Err(field.error(format!("{v} is out of range: must be ≥ {min} and ≤ {max}")))
    }
}

/// `delivery` and `max_request_rate_hz` of `[sensors.force_torque]`.
fn read_delivery(t: &mut Table<'_>) -> Result<Delivery> {
    let on_request = match t.opt("delivery") {
        None => false,
        Some(f) => match f.text()? {
            "stream" => false,
            "on_request" => true,
            other => {
                return Err(f.error(format!(
                    "unknown delivery `{}`; expected one of stream, on_request",
                    quote(other)
                )))
            }
        },
    };
    if !on_request {
        return Ok(Delivery::Stream);
    }
    Ok(Delivery::OnRequest {
        max_rate_hz: t.number_or("max_request_rate_hz", Delivery::PAPER_MAX_REQUEST_RATE_HZ)?,
    })
}

fn read_force_torque(mut t: Table<'_>) -> Result<ForceTorqueConfig> {
    let d = ForceTorqueConfig::default();
    let sensor = FtSensorConfig {
        sample_rate_hz: t.number_or("sample_rate_hz", d.sensor.sample_rate_hz)?,
        phase_s: t.opt_with("phase_s", Field::number)?,
        force_noise_n: t.number_or("force_noise_n", d.sensor.force_noise_n)?,
        torque_noise_nm: t.number_or("torque_noise_nm", d.sensor.torque_noise_nm)?,
        adc_bits: t.count_or("adc_bits", d.sensor.adc_bits)?,
        calibration_error: t.number_or("calibration_error", d.sensor.calibration_error)?,
        ..d.sensor
    };
    let config = ForceTorqueConfig {
        sensor,
        delivery: read_delivery(&mut t)?,
        weight_compensation: t.bool_or("weight_compensation", d.weight_compensation)?,
        tool_mass_kg: t.number_or("tool_mass_kg", d.tool_mass_kg)?,
        tool_length_m: t.number_or("tool_length_m", d.tool_length_m)?,
        tool_frame: t.opt_with("tool_frame", |f| Ok(f.nonempty_text()?.to_string()))?,
    };
    t.finish_with(config, ForceTorqueConfig::validate)
}

fn read_strain_gauge(mut t: Table<'_>) -> Result<StrainGaugeConfig> {
    let d = StrainGaugeConfig::default();
    let config = StrainGaugeConfig {
        lowpass_hz: t.number_or("lowpass_hz", d.lowpass_hz)?,
        lowpass_order: t.count_or("lowpass_order", d.lowpass_order)?,
        adc_bits: t.count_or("adc_bits", d.adc_bits)?,
        range_n: t.number_or("range_n", d.range_n)?,
        noise_n: t.number_or("noise_n", d.noise_n)?,
        axis: t.count_or("axis", d.axis as u32)? as usize,
    };
    t.finish_with(config, StrainGaugeConfig::validate)
}

fn read_resolvers(mut t: Table<'_>) -> Result<ResolverConfig> {
    let d = ResolverConfig::default();
    let config = ResolverConfig {
        bits: t.count_or("bits", d.bits)?,
        flicker_probability: t.number_or("flicker_probability", d.flicker_probability)?,
    };
    t.finish_with(config, ResolverConfig::validate)
}

fn read_velocity(mut t: Table<'_>) -> Result<VelocitySpec> {
    let field = t.req("window")?;
    let windows = match field.raw() {
        DeValue::Array(_) => field
            .items()?
            .iter()
            .map(|f| small_integer(f, 1, 1000).map(|v| v as usize))
            .collect::<Result<Vec<_>>>()?,
        _ => vec![small_integer(&field, 1, 1000)? as usize],
    };
    t.finish()?;
    Ok(VelocitySpec { windows })
}

/// Reads `[actuators]`.
pub(crate) fn read_actuators(mut t: Table<'_>) -> Result<ActuatorSpec> {
    let d = ActuatorSpec::default();
    let amplifier = AmplifierConfig {
        lag_time_constant_s: t.number_or("lag_time_constant_s", d.amplifier.lag_time_constant_s)?,
        ripple_fraction: t.number_or("ripple_fraction", d.amplifier.ripple_fraction)?,
        ripple_cycles_per_rev: t
            .number_or("ripple_cycles_per_rev", d.amplifier.ripple_cycles_per_rev)?,
    };
    let spec = ActuatorSpec {
        amplifier,
        friction_scale: t.number_in_or(
            "friction_scale",
            ranges::JOINT_LOSS_SCALE,
            d.friction_scale,
        )?,
        damping_scale: t.number_in_or(
            "damping_scale",
            ranges::JOINT_LOSS_SCALE,
            d.damping_scale,
        )?,
        rate_servo: t.opt_with("rate_servo", |f| read_rate_servo(f.table()?))?,
    };
    t.finish_with(spec, |s| s.amplifier.validate())
}

fn read_rate_servo(mut t: Table<'_>) -> Result<RateServoConfig> {
    let d = RateServoConfig::default();
    let config = RateServoConfig {
        kp_a_s_rad: t.number_or("kp_a_s_rad", d.kp_a_s_rad)?,
        ki_a_rad: t.number_or("ki_a_rad", d.ki_a_rad)?,
        kd_a_s2_rad: t.number_or("kd_a_s2_rad", d.kd_a_s2_rad)?,
        servo_rate_hz: t.number_or("servo_rate_hz", d.servo_rate_hz)?,
        current_limit_a: t.number_or("current_limit_a", d.current_limit_a)?,
        torque_constant_nm_a: t.number_or("torque_constant_nm_a", d.torque_constant_nm_a)?,
        gear_ratio: t.number_or("gear_ratio", d.gear_ratio)?,
        efficiency: t.number_or("efficiency", d.efficiency)?,
        max_rate_rad_s: t.number_or("max_rate_rad_s", d.max_rate_rad_s)?,
    };
    t.finish_with(config, RateServoConfig::validate)
}

/// The latency keys of `[timing]`, in the order of [`LatencySpec`]'s variants.
const LATENCY_KEYS: [&str; 3] = ["latency_s", "latency_fraction", "latency_wall_time_scale"];

/// Reads the latency keys of `[timing]` (at most one of them), checked by
/// [`LatencySpec::validate`] for the control period `period_s`.
pub(crate) fn read_latency(t: &mut Table<'_>, period_s: f64) -> Result<LatencySpec> {
    let given: Vec<(&str, Field<'_>)> = LATENCY_KEYS
        .into_iter()
        .filter_map(|key| t.opt(key).map(|f| (key, f)))
        .collect();
    if let Some((_, second)) = given.get(1) {
        return Err(second
            .error("give at most one of latency_s, latency_fraction, latency_wall_time_scale"));
    }
    let Some((key, f)) = given.first() else {
        return Ok(LatencySpec::None);
    };
    let value = f.number()?;
    let spec = match *key {
        "latency_s" => LatencySpec::Fixed { seconds: value },
        "latency_fraction" => LatencySpec::FractionOfPeriod { fraction: value },
        _ => LatencySpec::MeasuredWallTime { scale: value },
    };
    spec.validate(period_s).map_err(|e| t.device_error(e))?;
    Ok(spec)
}

/// Reads `[processor]`.
pub(crate) fn read_processor(mut t: Table<'_>) -> Result<ProcessorConfig> {
    let model = match t.opt("model") {
        None => ProcessorSet::default(),
        Some(f) => {
            let name = f.text()?;
            ProcessorSet::from_name(name).ok_or_else(|| {
                let known: Vec<&str> = ProcessorSet::ALL.iter().map(|s| s.name()).collect();
                f.error(format!(
                    "unknown processor model `{}`; expected {}",
                    quote(name),
                    known.join(", ")
                ))
            })?
        }
    };
    let routines = t.opt("routines");
    let config = ProcessorConfig {
        model,
        routines: routines
            .as_ref()
            .map(Field::texts)
            .transpose()?
            .unwrap_or_default(),
        force_sensing: t.opt_with("force_sensing", Field::boolean)?,
    };
    t.finish()?;
    match (config.validate(), routines) {
        (Err(DeviceError::UnknownRoutine { name, known }), Some(field)) => {
            let item = field
                .items()?
                .into_iter()
                .find(|i| i.text().ok() == Some(&name));
            let at = item.as_ref().unwrap_or(&field);
            Err(at.error(format!(
                "unknown routine `{}`; the cost table has: {known}",
                quote(&name)
            )))
        }
        (Err(e), _) => Err(t.device_error(e)),
        (Ok(()), _) => Ok(config),
    }
}

/// Reads `[model_error]`.
pub(crate) fn read_model_error(mut t: Table<'_>) -> Result<ModelErrorSpec> {
    let triples = |bounds: Bounds| {
        move |f: &Field<'_>| -> Result<BTreeMap<String, [f64; 3]>> {
            f.table()?
                .entries()
                .into_iter()
                .map(|(k, v)| Ok((k.to_string(), v.fixed(bounds)?)))
                .collect()
        }
    };
    let spec = ModelErrorSpec {
        joint_origin_rpy_rad: t
            .opt_with("joint_origin_rpy_rad", triples(ranges::ORIGIN_RPY_RAD))?
            .unwrap_or_default(),
        joint_origin_xyz_m: t
            .opt_with("joint_origin_xyz_m", triples(ranges::ORIGIN_XYZ_M))?
            .unwrap_or_default(),
        mass_scale: t.number_in_or("mass_scale", ranges::MODEL_SCALE, 1.0)?,
        inertia_scale: t.number_in_or("inertia_scale", ranges::MODEL_SCALE, 1.0)?,
        link_mass_kg: t
            .opt_with("link_mass_kg", |f| {
                f.table()?
                    .entries()
                    .into_iter()
                    .map(|(k, v)| Ok((k.to_string(), v.number_in(ranges::LINK_MASS_KG)?)))
                    .collect()
            })?
            .unwrap_or_default(),
    };
    t.finish()?;
    Ok(spec)
}
