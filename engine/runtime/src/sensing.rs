//! What the controller's sensors give at a tick (Volpe & Khosla §5–6): resolver angles, the
//! strain-gauge F/T sensor on its own 416 Hz clock converted by the host's `sgtoft`, or the
//! beam rig's gauge bridge electronics (Chiu & Lee: low-pass at the physics rate, ADC at the
//! tick), and the host's velocity service (eq. 27). Each detail is off (ideal) unless the
//! scene's `[sensors]` asks for it.

use crate::error::mismatch;
use crate::error::RunError;
use crate::setup::Prepared;
use forcelab_devices::force_torque::{
    world_from_sensor, ForceTorqueConfig, FtDelivery, FtSensor, Sgtoft, SgtoftConfig,
};
use forcelab_devices::resolver::Resolver;
use forcelab_devices::strain_gauge::{StrainGauge, StrainGaugeConfig};
use forcelab_host::Measurement;
use forcelab_model::{Dynamics, RobotModel, Wrench};
use forcelab_plant::Plant;
use forcelab_scene::Scene;
use forcelab_sdk::DifferencingVelocity;
use nalgebra::{Isometry3, Vector3};

/// The F/T sensor model and the host's conversion.
struct FtChain {
    sensor: FtSensor,
    delivery: FtDelivery,
    sgtoft: Sgtoft,
    nominal: RobotModel,
    dynamics: Dynamics,
    sensor_link: usize,
    gravity: Vector3<f64>,
    /// Ticks whose delivered sample was flagged saturated.
    saturated_ticks: u64,
}

/// The beam rig's gauge bridge: one force component of the sensor joint's wrench through the
/// electronics.
struct GaugeChain {
    electronics: StrainGauge,
    /// The wrench component the bridge reads (0, 1, 2: the sensor frame's x, y, z force).
    axis: usize,
}

/// The sensing chain of a run.
pub struct Sensing {
    resolvers: Vec<Resolver>,
    ft: Option<FtChain>,
    gauge: Option<GaugeChain>,
    velocity: Option<DifferencingVelocity>,
    q_true: Vec<f64>,
    q: Vec<f64>,
}

impl Sensing {
    /// Builds the sensors the scene asks for.
    pub fn new(scene: &Scene, prepared: &Prepared) -> Result<Self, RunError> {
        let n = prepared.model.dof;
        let spec = &scene.sensors;
        let resolvers = match spec.resolvers {
            None => Vec::new(),
            Some(config) => (0..n)
                .map(|i| Resolver::new(config, scene.seed, &format!("resolver_{i}")))
                .collect::<Result<_, _>>()?,
        };
        let ft = match &spec.force_torque {
            Some(ft) => Some(ft_chain(scene, prepared, ft)?),
            None => None,
        };
        let gauge = match &spec.strain_gauge {
            Some(g) => Some(gauge_chain(scene, prepared, g)?),
            None => None,
        };
        let velocity = spec.velocity.as_ref().map(|v| {
            let windows: Vec<usize> = (0..n)
                .map(|i| v.windows.get(i).or(v.windows.last()).copied().unwrap_or(1))
                .collect();
            DifferencingVelocity::new(&windows, scene.timing.control_period_s)
        });
        Ok(Self {
            resolvers,
            ft,
            gauge,
            velocity,
            q_true: vec![0.0; n],
            q: vec![0.0; n],
        })
    }

    /// Whether the strain-gauge model is on (the processor model then counts its interrupts).
    pub fn models_force_sensor(&self) -> bool {
        self.ft.is_some()
    }

    /// Force-sensor readings clipped so far: ADC conversions of the `[sensors.strain_gauge]`
    /// electronics that saturated, or ticks whose delivered `[sensors.force_torque]` sample was
    /// flagged saturated; `None` with the ideal joint wrench.
    pub fn force_saturations(&self) -> Option<u64> {
        match (&self.ft, &self.gauge) {
            (Some(ft), _) => Some(ft.saturated_ticks),
            (None, Some(g)) => Some(g.electronics.saturations()),
            (None, None) => None,
        }
    }

    /// Runs the sensor's own clock, or the gauge electronics' analog filter, after a physics
    /// step ending at `time_s`.
    pub fn after_step(&mut self, time_s: f64, plant: &Plant) {
        let Some(w) = plant.sensor_wrench() else {
            return;
        };
        if let Some(ft) = self.ft.as_mut() {
            ft.sensor.update(time_s, &w);
        }
        if let Some(g) = self.gauge.as_mut() {
            g.electronics.step(g.bridge_force_n(&w));
        }
    }

    /// The measurements of tick `tick` at `time_s`, with the tick's reference values.
    pub fn measure<'a>(
        &'a mut self,
        tick: u64,
        time_s: f64,
        plant: &Plant,
        references: &'a [f64],
    ) -> Measurement<'a> {
        plant.joint_positions(&mut self.q_true);
        if self.resolvers.is_empty() {
            self.q.copy_from_slice(&self.q_true);
        } else {
            for ((q, t), r) in self.q.iter_mut().zip(&self.q_true).zip(&mut self.resolvers) {
                *q = r.measure(*t);
            }
        }
        let (wrench, wrench_age_s, gauges) = match (self.ft.as_mut(), self.gauge.as_mut()) {
            (Some(ft), _) => ft.read(time_s, &self.q),
            (None, Some(g)) => (g.read(plant), 0.0, None),
            (None, None) => (plant.sensor_wrench(), 0.0, None),
        };
        let qd_est = self.velocity.as_mut().map(|v| v.update(&self.q));
        Measurement {
            tick,
            time_s,
            q: &self.q,
            wrench,
            wrench_age_s,
            gauges,
            qd_est,
            references,
        }
    }
}

impl FtChain {
    /// The delivered sample, converted from the measured pose: (wrench, age, gauges).
    fn read(&mut self, time_s: f64, q: &[f64]) -> (Option<Wrench>, f64, Option<[f64; 8]>) {
        let Some(delivered) = self.delivery.at_tick(time_s, &mut self.sensor) else {
            return (None, 0.0, None);
        };
        let rotation = world_from_sensor(&self.nominal, &mut self.dynamics, q, self.sensor_link);
        let gauges = delivered.sample.gauges;
        let wrench = self.sgtoft.convert(&gauges, &rotation, &self.gravity);
        self.saturated_ticks += u64::from(delivered.sample.saturated);
        (Some(wrench), delivered.age_s, Some(gauges))
    }
}

impl GaugeChain {
    /// The ADC conversion at the tick: the bridge's axis holds the reading, the other five
    /// components (not measured) are 0. Before the first physics step the analog filter is
    /// settled on the sensor joint's wrench (the rig was powered long before t = 0).
    fn read(&mut self, plant: &Plant) -> Option<Wrench> {
        if !self.electronics.is_settled() {
            let w = plant.sensor_wrench()?;
            self.electronics.settle(self.bridge_force_n(&w));
        }
        let mut wrench = Wrench::ZERO;
        if let Some(force_n) = wrench.force_n.get_mut(self.axis) {
            *force_n = self.electronics.convert().value_n;
        }
        Some(wrench)
    }

    /// The force component the bridge reads from the sensor joint's wrench, N.
    fn bridge_force_n(&self, wrench_in_sensor: &Wrench) -> f64 {
        let force = wrench_in_sensor.force_n.get(self.axis);
        force.copied().unwrap_or(f64::NAN)
    }
}

/// The sensor joint's child link, which a sensor model at `key_path` needs.
fn sensor_link(scene: &Scene, prepared: &Prepared, key_path: &str) -> Result<usize, RunError> {
    prepared.sensor_link.ok_or_else(|| {
        mismatch(
            scene,
            key_path,
            "needs a compliant sensor joint (`robot.sensor`)",
        )
    })
}

fn gauge_chain(
    scene: &Scene,
    prepared: &Prepared,
    config: &StrainGaugeConfig,
) -> Result<GaugeChain, RunError> {
    sensor_link(scene, prepared, "sensors.strain_gauge")?;
    let electronics = StrainGauge::new(
        *config,
        scene.timing.physics_dt_s,
        scene.seed,
        "strain_gauge",
    )?;
    Ok(GaugeChain {
        electronics,
        axis: config.axis,
    })
}

fn ft_chain(
    scene: &Scene,
    prepared: &Prepared,
    config: &ForceTorqueConfig,
) -> Result<FtChain, RunError> {
    let sensor_link = sensor_link(scene, prepared, "sensors.force_torque")?;
    let bias = config.sensor.gauge_bias;
    let sensor = FtSensor::new(config.sensor.clone(), scene.seed, "force_torque")?;
    let delivery = FtDelivery::new(config.delivery)?;
    let nominal = prepared.nominal.clone();
    let sensor_from_tool = sensor_from_tool(&nominal, sensor_link, config.tool_frame.as_deref())
        .ok_or_else(|| {
            mismatch(
                scene,
                "sensors.force_torque.tool_frame",
                "names a link the robot does not have",
            )
        })?;
    let sgtoft = Sgtoft::new(
        sensor.nominal_calibration(),
        SgtoftConfig {
            tool: config.tool_load(),
            sensor_from_tool,
            bias,
        },
    )?;
    Ok(FtChain {
        sensor,
        delivery,
        sgtoft,
        dynamics: Dynamics::new(&nominal),
        gravity: nominal.gravity_m_s2,
        nominal,
        sensor_link,
        saturated_ticks: 0,
    })
}

/// Pose of the tool link's frame in the sensor frame (rigidly attached: any q will do).
fn sensor_from_tool(
    model: &RobotModel,
    sensor_link: usize,
    tool: Option<&str>,
) -> Option<Isometry3<f64>> {
    let Some(tool) = tool else {
        return Some(Isometry3::identity());
    };
    let link = model.link_index(tool)?;
    let mut dynamics = Dynamics::new(model);
    let poses = dynamics.link_poses(model, &vec![0.0; model.dof]);
    Some(poses[sensor_link].inverse() * poses[link])
}
