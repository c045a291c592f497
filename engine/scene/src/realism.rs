//! The implementation-realism sections (Volpe & Khosla §5–6): `[sensors]`, `[actuators]`,
//! `[processor]`, `[model_error]`, and the compute latency keys of `[timing]`. Every section is
//! optional; absent, the corresponding detail is ideal (exact joint angles, the sensor joint's
//! wrench as is, commands applied at once, the nominal model equal to the plant).

use std::collections::BTreeMap;

use toml::de::DeValue;

use crate::reader::{Bounds, Field, Result, Table};

/// `[sensors]`.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SensorsSpec {
    /// `[sensors.force_torque]`: the strain-gauge sensor model; `None` = ideal joint wrench.
    pub force_torque: Option<ForceTorqueSpec>,
    /// `[sensors.strain_gauge]`: the beam rig's gauge bridge electronics; `None` = ideal joint
    /// wrench (at most one of this and `force_torque`).
    pub strain_gauge: Option<StrainGaugeSpec>,
    /// `[sensors.resolvers]`: joint angle quantisation; `None` = exact angles.
    pub resolvers: Option<ResolverSpec>,
    /// `[sensors.velocity]`: the host's eq. 27 velocity service; `None` = not offered.
    pub velocity: Option<VelocitySpec>,
}

/// How F/T samples reach the controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FtDelivery {
    /// The latest complete sample of the free-running clock (the paper's choice at 300 Hz).
    Stream,
    /// A sample taken at each request, at most `max_rate_hz` (the paper's 250 Hz limit).
    OnRequest {
        /// Highest request rate the sensor answers, Hz.
        max_rate_hz: f64,
    },
}

/// `[sensors.force_torque]`: the Lord 15/50 model.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceTorqueSpec {
    /// Internal sample clock, Hz (416).
    pub sample_rate_hz: f64,
    /// Clock phase, s; `None` = drawn from the seed.
    pub phase_s: Option<f64>,
    /// Standard deviation of the force noise per axis after conversion, N (0.1).
    pub force_noise_n: f64,
    /// Standard deviation of the torque noise per axis after conversion, N·m (0.005).
    pub torque_noise_nm: f64,
    /// ADC resolution of each gauge, bits (16).
    pub adc_bits: u32,
    /// Delivery to the controller.
    pub delivery: FtDelivery,
    /// Subtract the end effector's weight (eq. 28–33) in the host's conversion.
    pub weight_compensation: bool,
    /// End-effector mass beyond the gauges used by the compensation, kg (0.57).
    pub tool_mass_kg: f64,
    /// End-effector length (centre of mass at half of it), m (0.041).
    pub tool_length_m: f64,
    /// Relative error of the host's calibration matrix against the true one (0).
    pub calibration_error: f64,
    /// Link whose frame the converted wrench is expressed in; `None` = the sensor frame.
    pub tool_frame: Option<String>,
}

impl Default for ForceTorqueSpec {
    fn default() -> Self {
        Self {
            sample_rate_hz: 416.0,
            phase_s: None,
            force_noise_n: 0.1,
            torque_noise_nm: 0.005,
            adc_bits: 16,
            delivery: FtDelivery::Stream,
            weight_compensation: true,
            tool_mass_kg: 0.57,
            tool_length_m: 0.041,
            calibration_error: 0.0,
            tool_frame: None,
        }
    }
}

/// `[sensors.strain_gauge]`: the Chiu & Lee beam rig's gauge bridge electronics (parameter
/// sheet §3.3): one component of the sensor joint's wrench through an analog low-pass at the
/// physics rate, noise, and an ADC sampled at the control tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrainGaugeSpec {
    /// `lowpass_hz`: cut-off (−3 dB) of the bridge amplifier's low-pass, Hz (20).
    pub lowpass_hz: f64,
    /// `lowpass_order`: 1 (single pole) or 2 (Butterworth) (2).
    pub lowpass_order: u32,
    /// `adc_bits`: ADC resolution, bits (12).
    pub adc_bits: u32,
    /// `range_n`: the ADC spans ±range, N (10: 4.9 mN per count with 12 bits).
    pub range_n: f64,
    /// `noise_n`: standard deviation of the Gaussian noise before the ADC, N (0).
    pub noise_n: f64,
    /// `axis`: the wrench component the bridge reads, 0/1/2 = the sensor frame's x/y/z force
    /// (1: the beam's swing direction).
    pub axis: usize,
}

impl Default for StrainGaugeSpec {
    fn default() -> Self {
        Self {
            lowpass_hz: 20.0,
            lowpass_order: 2,
            adc_bits: 12,
            range_n: 10.0,
            noise_n: 0.0,
            axis: 1,
        }
    }
}

/// `[sensors.resolvers]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ResolverSpec {
    /// Resolution, bits per turn (16).
    pub bits: u32,
    /// Probability that a reading is one count off (last-bit flicker), 0…1 (0).
    pub flicker_probability: f64,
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
    /// First-order amplifier lag, s (0 = none).
    pub lag_time_constant_s: f64,
    /// Torque ripple amplitude as a fraction of the command (0).
    pub ripple_fraction: f64,
    /// Ripple cycles per revolution of the joint (0).
    pub ripple_cycles_per_rev: f64,
    /// Scale of the URDF Coulomb friction (1).
    pub friction_scale: f64,
    /// Scale of the URDF viscous damping (1).
    pub damping_scale: f64,
    /// `[actuators.rate_servo]`: the rate servo used when `controller.command = "rate"`;
    /// `None` = the defaults of [`RateServoSpec`] (the table is rejected with torque commands).
    pub rate_servo: Option<RateServoSpec>,
}

impl Default for ActuatorSpec {
    fn default() -> Self {
        Self {
            lag_time_constant_s: 0.0,
            ripple_fraction: 0.0,
            ripple_cycles_per_rev: 0.0,
            friction_scale: 1.0,
            damping_scale: 1.0,
            rate_servo: None,
        }
    }
}

/// `[actuators.rate_servo]`: a digital PID rate servo (the Galil DMC1000 of Chiu & Lee) per
/// joint, i = K_p·e + K_i·∫e + K_d·ė on the rate error e, clipped at the current limit, giving
/// τ = K_t·N·η·i at the joint. Defaults: the parameter sheet §3.3 (beam rig motor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateServoSpec {
    /// `kp_a_s_rad`: rate gain K_p, A per rad/s (3.7234: 20 Hz on J = 0.040 kg·m²).
    pub kp_a_s_rad: f64,
    /// `ki_a_rad`: integral gain, A per rad (0, as in the paper).
    pub ki_a_rad: f64,
    /// `kd_a_s2_rad`: derivative gain, A per rad/s² (0, as in the paper).
    pub kd_a_s2_rad: f64,
    /// `servo_rate_hz`: servo sample rate, Hz (1000).
    pub servo_rate_hz: f64,
    /// `current_limit_a`: peak current, A (3).
    pub current_limit_a: f64,
    /// `torque_constant_nm_a`: motor K_t, N·m/A (0.06).
    pub torque_constant_nm_a: f64,
    /// `gear_ratio`: N (30).
    pub gear_ratio: f64,
    /// `efficiency`: gearhead η, 0…1 (0.75).
    pub efficiency: f64,
    /// `max_rate_rad_s`: speed-command limit, rad/s (3).
    pub max_rate_rad_s: f64,
}

impl RateServoSpec {
    /// Default K_p: J·2π·f / (K_t·N·η) with J = 0.040 kg·m² (sheet §3.3, the loaded beam) and
    /// f = 20 Hz, i.e. 0.040·125.66 / 1.35 = 3.7234 A·s/rad.
    pub const DEFAULT_KP_A_S_RAD: f64 = 0.040 * std::f64::consts::TAU * 20.0 / (0.06 * 30.0 * 0.75);
}

impl Default for RateServoSpec {
    fn default() -> Self {
        Self {
            kp_a_s_rad: Self::DEFAULT_KP_A_S_RAD,
            ki_a_rad: 0.0,
            kd_a_s2_rad: 0.0,
            servo_rate_hz: 1000.0,
            current_limit_a: 3.0,
            torque_constant_nm_a: 0.06,
            gear_ratio: 30.0,
            efficiency: 0.75,
            max_rate_rad_s: 3.0,
        }
    }
}

/// When the command computed at a tick is applied.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum LatencySpec {
    /// At once (default).
    #[default]
    None,
    /// After a fixed time, s.
    Fixed {
        /// Latency, s.
        seconds: f64,
    },
    /// After a fraction of the control period.
    FractionOfPeriod {
        /// Fraction of T, 0…1.
        fraction: f64,
    },
    /// After the plugin's measured wall time times a scale factor.
    MeasuredWallTime {
        /// Scale factor (e.g. to emulate a slower processor).
        scale: f64,
    },
}

/// `[processor]`: the hardware budget model.
#[derive(Debug, Clone, PartialEq)]
pub struct ProcessorSpec {
    /// The processor set: `"cmu_dd_arm_ii"` (MC3200 + Ironics M68020 of the paper).
    pub model: String,
    /// Routines charged every tick besides what the plugin declares and the services charge.
    pub routines: Vec<String>,
    /// Whether the F/T interrupt load applies; `None` = when a force sensor model is on.
    pub force_sensing: Option<bool>,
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

fn number_or(t: &mut Table<'_>, key: &'static str, bounds: Bounds, default: f64) -> Result<f64> {
    Ok(t.opt_with(key, |f| f.number_in(bounds))?.unwrap_or(default))
}

fn small_integer(field: &Field<'_>, min: u64, max: u64) -> Result<u64> {
    let v = field.u64()?;
    if (min..=max).contains(&v) {
        Ok(v)
    } else {
        Err(field.error(format!("{v} is out of range: must be ≥ {min} and ≤ {max}")))
    }
}

fn read_force_torque(mut t: Table<'_>) -> Result<ForceTorqueSpec> {
    let d = ForceTorqueSpec::default();
    let rate = number_or(
        &mut t,
        "sample_rate_hz",
        Bounds::POSITIVE.at_most(1e5),
        d.sample_rate_hz,
    )?;
    let delivery = match t.opt("delivery") {
        None => FtDelivery::Stream,
        Some(f) => match f.text()? {
            "stream" => FtDelivery::Stream,
            "on_request" => FtDelivery::OnRequest { max_rate_hz: 250.0 },
            other => {
                return Err(f.error(format!(
                    "unknown delivery `{other}`; expected one of stream, on_request"
                )))
            }
        },
    };
    let delivery = match delivery {
        FtDelivery::OnRequest { .. } => FtDelivery::OnRequest {
            max_rate_hz: number_or(&mut t, "max_request_rate_hz", Bounds::POSITIVE, 250.0)?,
        },
        stream => stream,
    };
    let spec = ForceTorqueSpec {
        sample_rate_hz: rate,
        phase_s: t.opt_with("phase_s", |f| {
            f.number_in(Bounds::NON_NEGATIVE.at_most(1.0 / rate))
        })?,
        force_noise_n: number_or(
            &mut t,
            "force_noise_n",
            Bounds::NON_NEGATIVE,
            d.force_noise_n,
        )?,
        torque_noise_nm: number_or(
            &mut t,
            "torque_noise_nm",
            Bounds::NON_NEGATIVE,
            d.torque_noise_nm,
        )?,
        adc_bits: t
            .opt_with("adc_bits", |f| small_integer(f, 4, 24))?
            .map_or(d.adc_bits, |v| v as u32),
        delivery,
        weight_compensation: t
            .opt_with("weight_compensation", Field::boolean)?
            .unwrap_or(true),
        tool_mass_kg: number_or(&mut t, "tool_mass_kg", Bounds::NON_NEGATIVE, d.tool_mass_kg)?,
        tool_length_m: number_or(
            &mut t,
            "tool_length_m",
            Bounds::NON_NEGATIVE,
            d.tool_length_m,
        )?,
        calibration_error: number_or(
            &mut t,
            "calibration_error",
            Bounds::NON_NEGATIVE.at_most(0.5),
            0.0,
        )?,
        tool_frame: t.opt_with("tool_frame", |f| Ok(f.nonempty_text()?.to_string()))?,
    };
    t.finish()?;
    Ok(spec)
}

fn read_strain_gauge(mut t: Table<'_>) -> Result<StrainGaugeSpec> {
    let d = StrainGaugeSpec::default();
    let spec = StrainGaugeSpec {
        lowpass_hz: number_or(
            &mut t,
            "lowpass_hz",
            Bounds::POSITIVE.at_most(1e5),
            d.lowpass_hz,
        )?,
        lowpass_order: t
            .opt_with("lowpass_order", |f| small_integer(f, 1, 2))?
            .map_or(d.lowpass_order, |v| v as u32),
        adc_bits: t
            .opt_with("adc_bits", |f| small_integer(f, 4, 24))?
            .map_or(d.adc_bits, |v| v as u32),
        range_n: number_or(&mut t, "range_n", Bounds::POSITIVE.at_most(1e6), d.range_n)?,
        noise_n: number_or(
            &mut t,
            "noise_n",
            Bounds::NON_NEGATIVE.at_most(1e6),
            d.noise_n,
        )?,
        axis: t
            .opt_with("axis", |f| small_integer(f, 0, 2))?
            .map_or(d.axis, |v| v as usize),
    };
    t.finish()?;
    Ok(spec)
}

fn read_resolvers(mut t: Table<'_>) -> Result<ResolverSpec> {
    let spec = ResolverSpec {
        bits: t
            .opt_with("bits", |f| small_integer(f, 4, 32))?
            .map_or(16, |v| v as u32),
        flicker_probability: number_or(
            &mut t,
            "flicker_probability",
            Bounds::NON_NEGATIVE.at_most(1.0),
            0.0,
        )?,
    };
    t.finish()?;
    Ok(spec)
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
    let spec = ActuatorSpec {
        lag_time_constant_s: number_or(
            &mut t,
            "lag_time_constant_s",
            Bounds::NON_NEGATIVE.at_most(10.0),
            0.0,
        )?,
        ripple_fraction: number_or(
            &mut t,
            "ripple_fraction",
            Bounds::NON_NEGATIVE.at_most(1.0),
            0.0,
        )?,
        ripple_cycles_per_rev: number_or(
            &mut t,
            "ripple_cycles_per_rev",
            Bounds::NON_NEGATIVE,
            0.0,
        )?,
        friction_scale: number_or(
            &mut t,
            "friction_scale",
            Bounds::NON_NEGATIVE,
            d.friction_scale,
        )?,
        damping_scale: number_or(
            &mut t,
            "damping_scale",
            Bounds::NON_NEGATIVE,
            d.damping_scale,
        )?,
        rate_servo: t.opt_with("rate_servo", |f| read_rate_servo(f.table()?))?,
    };
    t.finish()?;
    Ok(spec)
}

fn read_rate_servo(mut t: Table<'_>) -> Result<RateServoSpec> {
    let d = RateServoSpec::default();
    let spec = RateServoSpec {
        kp_a_s_rad: number_or(
            &mut t,
            "kp_a_s_rad",
            Bounds::POSITIVE.at_most(1e6),
            d.kp_a_s_rad,
        )?,
        ki_a_rad: number_or(&mut t, "ki_a_rad", Bounds::NON_NEGATIVE.at_most(1e9), 0.0)?,
        kd_a_s2_rad: number_or(
            &mut t,
            "kd_a_s2_rad",
            Bounds::NON_NEGATIVE.at_most(1e3),
            0.0,
        )?,
        servo_rate_hz: number_or(
            &mut t,
            "servo_rate_hz",
            Bounds::POSITIVE.at_most(1e6),
            d.servo_rate_hz,
        )?,
        current_limit_a: number_or(
            &mut t,
            "current_limit_a",
            Bounds::POSITIVE.at_most(1e4),
            d.current_limit_a,
        )?,
        torque_constant_nm_a: number_or(
            &mut t,
            "torque_constant_nm_a",
            Bounds::POSITIVE.at_most(1e3),
            d.torque_constant_nm_a,
        )?,
        gear_ratio: number_or(
            &mut t,
            "gear_ratio",
            Bounds::POSITIVE.at_most(1e5),
            d.gear_ratio,
        )?,
        efficiency: number_or(
            &mut t,
            "efficiency",
            Bounds::POSITIVE.at_most(1.0),
            d.efficiency,
        )?,
        max_rate_rad_s: number_or(
            &mut t,
            "max_rate_rad_s",
            Bounds::POSITIVE.at_most(1e4),
            d.max_rate_rad_s,
        )?,
    };
    t.finish()?;
    Ok(spec)
}

/// Reads the latency keys of `[timing]` (at most one of them).
pub(crate) fn read_latency(t: &mut Table<'_>, period_s: f64) -> Result<LatencySpec> {
    let given: Vec<(&str, Field<'_>)> =
        ["latency_s", "latency_fraction", "latency_wall_time_scale"]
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
    Ok(match *key {
        "latency_s" => LatencySpec::Fixed {
            seconds: f.number_in(Bounds::NON_NEGATIVE.at_most(period_s))?,
        },
        "latency_fraction" => LatencySpec::FractionOfPeriod {
            fraction: f.number_in(Bounds::NON_NEGATIVE.at_most(1.0))?,
        },
        _ => LatencySpec::MeasuredWallTime {
            scale: f.number_in(Bounds::NON_NEGATIVE)?,
        },
    })
}

/// Reads `[processor]`.
pub(crate) fn read_processor(mut t: Table<'_>) -> Result<ProcessorSpec> {
    let model = match t.opt("model") {
        None => "cmu_dd_arm_ii".to_string(),
        Some(f) => match f.text()? {
            "cmu_dd_arm_ii" => "cmu_dd_arm_ii".to_string(),
            other => {
                return Err(f.error(format!(
                    "unknown processor model `{other}`; expected cmu_dd_arm_ii"
                )))
            }
        },
    };
    let spec = ProcessorSpec {
        model,
        routines: t.opt_with("routines", Field::texts)?.unwrap_or_default(),
        force_sensing: t.opt_with("force_sensing", Field::boolean)?,
    };
    t.finish()?;
    Ok(spec)
}

/// Reads `[model_error]`.
pub(crate) fn read_model_error(mut t: Table<'_>) -> Result<ModelErrorSpec> {
    let triples = |f: &Field<'_>| -> Result<BTreeMap<String, [f64; 3]>> {
        f.table()?
            .entries()
            .into_iter()
            .map(|(k, v)| Ok((k.to_string(), v.fixed(Bounds::ANY)?)))
            .collect()
    };
    let spec = ModelErrorSpec {
        joint_origin_rpy_rad: t
            .opt_with("joint_origin_rpy_rad", triples)?
            .unwrap_or_default(),
        joint_origin_xyz_m: t
            .opt_with("joint_origin_xyz_m", triples)?
            .unwrap_or_default(),
        mass_scale: number_or(&mut t, "mass_scale", Bounds::POSITIVE, 1.0)?,
        inertia_scale: number_or(&mut t, "inertia_scale", Bounds::POSITIVE, 1.0)?,
        link_mass_kg: t
            .opt_with("link_mass_kg", |f| {
                f.table()?
                    .entries()
                    .into_iter()
                    .map(|(k, v)| Ok((k.to_string(), v.number_in(Bounds::POSITIVE)?)))
                    .collect()
            })?
            .unwrap_or_default(),
    };
    t.finish()?;
    Ok(spec)
}
