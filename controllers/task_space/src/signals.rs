//! Signals shared by the `impedance` and `position_control` plugins (`position_control`
//! includes this file with `#[path]`): the joint velocity estimate (eq. 27), the feedforward
//! derivatives of reference channels, the Cartesian setpoint, the measured wrench in the world
//! frame, and the tool log channels.

use forcelab_sdk::{ControllerError, DifferencingVelocity, StepInput};
use nalgebra::{Vector3, Vector6};

use crate::cartesian::{Pose, Services, Tool};

/// θ̇_m: the host's `qd_est` (eq. 27) when the scene enables `[sensors.velocity]`, else this
/// plugin's own n-cycle differencing (eq. 27, `velocity_window`).
#[derive(Debug, Clone)]
pub struct JointVelocity {
    own: DifferencingVelocity,
    qd: Vec<f64>,
}

impl JointVelocity {
    /// An estimator with these windows (cycles per joint) at `period_s`.
    pub fn new(windows: &[usize], period_s: f64) -> Self {
        Self {
            own: DifferencingVelocity::new(windows, period_s),
            qd: vec![0.0; windows.len()],
        }
    }

    /// The estimate of this tick (the own estimator always runs, so that switching to it
    /// never starts cold).
    pub fn update(&mut self, input: &StepInput<'_>) -> &[f64] {
        let own = self.own.update(input.q());
        let qd = input.qd_est().unwrap_or(own);
        self.qd.copy_from_slice(qd);
        &self.qd
    }

    /// Forgets the past samples.
    pub fn reset(&mut self) {
        self.own.reset();
        self.qd.fill(0.0);
    }
}

/// Backward differences of a sampled signal, the feedforward velocity and acceleration of a
/// reference: `v_k = (r_k − r_{k−1}) / T` and `a_k = (v_k − v_{k−1}) / T`, both zero at the
/// first sample (so `a_1 = v_1 / T`). They lag the signal by half a period each.
#[derive(Debug, Clone)]
pub struct Differences {
    period_s: f64,
    last: Vec<f64>,
    velocity: Vec<f64>,
    acceleration: Vec<f64>,
    started: bool,
}

impl Differences {
    /// Differences of `n` signals sampled every `period_s`.
    pub fn new(n: usize, period_s: f64) -> Self {
        Self {
            period_s,
            last: vec![0.0; n],
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            started: false,
        }
    }

    /// Adds the samples of this tick.
    pub fn update(&mut self, values: &[f64]) {
        for (i, (&r, last)) in values.iter().zip(self.last.iter_mut()).enumerate() {
            let v = if self.started {
                (r - *last) / self.period_s
            } else {
                0.0
            };
            self.acceleration[i] = (v - self.velocity[i]) / self.period_s;
            self.velocity[i] = v;
            *last = r;
        }
        self.started = true;
    }

    /// `v_k` per signal.
    pub fn velocity(&self) -> &[f64] {
        &self.velocity
    }

    /// `a_k` per signal.
    pub fn acceleration(&self) -> &[f64] {
        &self.acceleration
    }

    /// Back to no samples.
    pub fn reset(&mut self) {
        self.velocity.fill(0.0);
        self.acceleration.fill(0.0);
        self.started = false;
    }
}

/// The commanded tool motion of one tick: `x_c`, `ẋ_c` and `ẍ_c` (angular parts zero: the
/// orientation is held).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// `x_c`.
    pub pose: Pose,
    /// `ẋ_c` (m/s, rad/s).
    pub velocity: Vector6<f64>,
    /// `ẍ_c` (m/s², rad/s²).
    pub acceleration: Vector6<f64>,
}

/// The Cartesian setpoint: the tool pose measured at tick 0, its position replaced by the
/// reference channels `x_m`, `y_m`, `z_m` (m, world) where the scene has them. `ẋ_c` comes
/// from the channels `xd_m_s`, `yd_m_s`, `zd_m_s` (m/s) where present, else from backward
/// differences of the position; `ẍ_c` is the backward difference of that `ẋ_c`
/// ([`Differences`]).
#[derive(Debug, Clone)]
pub struct CartesianSetpoint {
    position: [Option<usize>; 3],
    velocity: [Option<usize>; 3],
    hold: Option<Pose>,
    positions: Differences,
    velocities: Differences,
}

impl CartesianSetpoint {
    /// The setpoint over the scene's reference channels `names`, at `period_s`.
    pub fn new(names: &[String], period_s: f64) -> Self {
        let index = |name: &str| names.iter().position(|n| n == name);
        Self {
            position: [index("x_m"), index("y_m"), index("z_m")],
            velocity: [index("xd_m_s"), index("yd_m_s"), index("zd_m_s")],
            hold: None,
            positions: Differences::new(3, period_s),
            velocities: Differences::new(3, period_s),
        }
    }

    /// The target of this tick; `measured` is held as the setpoint at the first call.
    pub fn update(&mut self, measured: &Pose, references: &[f64]) -> Target {
        let hold = *self.hold.get_or_insert(*measured);
        let pick = |i: Option<usize>| i.and_then(|i| references.get(i).copied());
        let mut pose = hold;
        for (x, r) in pose.position.iter_mut().zip(self.position) {
            *x = pick(r).unwrap_or(*x);
        }
        self.positions.update(pose.position.as_slice());
        let mut v = Vector3::from_column_slice(self.positions.velocity());
        for (x, r) in v.iter_mut().zip(self.velocity) {
            *x = pick(r).unwrap_or(*x);
        }
        self.velocities.update(v.as_slice());
        let a = self.velocities.velocity();
        Target {
            pose,
            velocity: Vector6::new(v.x, v.y, v.z, 0.0, 0.0, 0.0),
            acceleration: Vector6::new(a[0], a[1], a[2], 0.0, 0.0, 0.0),
        }
    }

    /// Forgets the held pose and the differences.
    pub fn reset(&mut self) {
        self.hold = None;
        self.positions.reset();
        self.velocities.reset();
    }
}

/// The measured wrench `f_m` in the world frame, about the tool point: the sensor wrench
/// (the robot's push on the tool, sensor frame, about the sensor origin) rotated with the sensor
/// pose measured at θ_m, its moment carried to the tool origin. Holds the last value while the
/// sensor has no sample.
#[derive(Debug, Clone, Default)]
pub struct WorldWrench {
    last: Vector6<f64>,
}

impl WorldWrench {
    /// `f_m` of this tick (zero until the first sample).
    pub fn update(
        &mut self,
        s: &impl Services,
        sensor_link: usize,
        tool: &Tool,
        input: &StepInput<'_>,
    ) -> Result<Vector6<f64>, ControllerError> {
        if let Some(w) = input.wrench() {
            let sensor = Pose::from_matrix(&s.link_pose(input.q(), sensor_link)?);
            let force = sensor.rotation * Vector3::new(w[0], w[1], w[2]);
            let moment = sensor.rotation * Vector3::new(w[3], w[4], w[5])
                + (sensor.position - tool.pose.position).cross(&force);
            self.last = Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
        }
        Ok(self.last)
    }

    /// Back to zero.
    pub fn reset(&mut self) {
        self.last = Vector6::zeros();
    }
}

/// Names and units of the tool channels, in the order of [`tool_channels`]: the measured tool
/// position (the paper's `MezP`), the commanded one, the measured tool velocity (`MezXVel`) and
/// the norm of the position error `|x_c − x_m|`.
pub const TOOL_CHANNELS: [(&str, &str); 10] = [
    ("MezP_tool_x", "m"),
    ("MezP_tool_y", "m"),
    ("MezP_tool_z", "m"),
    ("RefP_tool_x", "m"),
    ("RefP_tool_y", "m"),
    ("RefP_tool_z", "m"),
    ("MezXVel_tool_x", "m/s"),
    ("MezXVel_tool_y", "m/s"),
    ("MezXVel_tool_z", "m/s"),
    ("pos_err", "m"),
];

/// The values of [`TOOL_CHANNELS`].
pub fn tool_channels(tool: &Tool, commanded: &Vector3<f64>) -> [f64; 10] {
    let p = tool.pose.position;
    let v = tool.twist;
    [
        p.x,
        p.y,
        p.z,
        commanded.x,
        commanded.y,
        commanded.z,
        v[0],
        v[1],
        v[2],
        (commanded - p).norm(),
    ]
}

#[cfg(test)]
mod tests {
    use nalgebra::Matrix3;

    use super::*;

    #[test]
    fn differences_give_velocity_and_acceleration_of_a_parabola() {
        let mut d = Differences::new(1, 0.5);
        d.update(&[0.0]);
        assert_eq!((d.velocity(), d.acceleration()), (&[0.0][..], &[0.0][..]));
        d.update(&[0.25]); // r = t²: v = 0.5, a = (0.5 − 0) / 0.5
        assert_eq!((d.velocity(), d.acceleration()), (&[0.5][..], &[1.0][..]));
        d.update(&[1.0]);
        assert_eq!((d.velocity(), d.acceleration()), (&[1.5][..], &[2.0][..]));
        d.reset();
        d.update(&[7.0]);
        assert_eq!(d.velocity(), &[0.0]);
    }

    #[test]
    fn setpoint_holds_the_first_pose_and_follows_channels() {
        let names: Vec<String> = ["z_m", "xd_m_s"].map(String::from).to_vec();
        let mut s = CartesianSetpoint::new(&names, 0.1);
        let first = Pose {
            position: Vector3::new(1.0, 2.0, 3.0),
            rotation: Matrix3::identity(),
        };
        let t0 = s.update(&first, &[0.5, 0.2]);
        assert_eq!(t0.pose.position, Vector3::new(1.0, 2.0, 0.5));
        assert_eq!(t0.velocity, Vector6::new(0.2, 0.0, 0.0, 0.0, 0.0, 0.0));
        let moved = Pose {
            position: Vector3::zeros(),
            ..first
        };
        let t1 = s.update(&moved, &[0.6, 0.2]);
        assert_eq!(t1.pose.position, Vector3::new(1.0, 2.0, 0.6));
        assert!((t1.velocity[2] - 1.0).abs() < 1e-12 && t1.velocity[0] == 0.2);
        assert!((t1.acceleration[2] - 10.0).abs() < 1e-9 && t1.acceleration[0] == 0.0);
    }
}
