//! One tick of the hybrid explicit force controller, on any [`Services`].
//!
//! `τ = Jᵀ(S·a·f + (I − S)·f_pos) + g(q)`: along the force axis `a` (selection `S = a aᵀ`,
//! translation only) the explicit force law `f` of [`crate::law`] while in force control, and
//! the first-order impedance `f_pos` (eq. 25) on the five other directions, and on the axis too
//! while in position control, where its setpoint moves towards the surface at
//! `approach_velocity_m_s`.

use forcelab_sdk::{
    ControllerError, DifferencingVelocity, ParamValue, StepInput, StepOutput, StepStatus,
};
use nalgebra::{Matrix3, Vector3, Vector6};

use crate::cartesian::{impedance_wrench, joint_torques, twist, Pose, Services};
use crate::config::{AxisFrame, Config};
use crate::law::{ForceLaw, Measured};
use crate::switch::{HybridSwitch, Transition};

/// Names and units of the log channels, in output order (the paper's legend, §6).
pub const CHANNELS: [(&str, &str); 8] = [
    ("RefForc", "N"),
    ("MezForc", "N"),
    ("Filter_Forc", "N"),
    ("Fdot", "N/s"),
    ("MezXVel", "m/s"),
    ("MezP", "m"),
    ("SHybrid", ""),
    ("force_cmd", "N"),
];

/// Link indices of the model services.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Links {
    /// `robot.tool_link`: the Jacobian's and the impedance's frame.
    pub tool: usize,
    /// `robot.sensor_link`: the frame of the measured wrench.
    pub sensor: usize,
}

/// Indices of the reference channels the controller follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct References {
    /// `force_n` (N).
    pub force: Option<usize>,
    /// `x_m`, `y_m`, `z_m` (m, world frame).
    pub position: [Option<usize>; 3],
}

impl References {
    /// The indices of the known channels among `names`.
    pub fn find(names: &[String]) -> Self {
        let index = |name: &str| names.iter().position(|n| n == name);
        Self {
            force: index("force_n"),
            position: [index("x_m"), index("y_m"), index("z_m")],
        }
    }
}

/// What the sensors say at one tick, in Cartesian terms.
struct Sensed {
    pose: Pose,
    twist: Vector6<f64>,
    /// The force axis in the world frame at this tick (fixed, or turned with the tool).
    axis: Vector3<f64>,
    f_m: f64,
}

/// The controller's state and buffers.
#[derive(Debug, Clone)]
pub struct Core {
    cfg: Config,
    /// The configuration create read, which reset restores (set_param changes `cfg`).
    created: Config,
    period_s: f64,
    links: Links,
    refs: References,
    law: ForceLaw,
    switch: HybridSwitch,
    velocity: DifferencingVelocity,
    jacobian: Vec<f64>,
    gravity: Vec<f64>,
    /// The tool pose held, measured at tick 0 (`None` before it).
    hold: Option<Pose>,
    /// Distance the position setpoint has moved along the (world-frame) axis, m.
    approach_m: f64,
    /// Displacement of the position setpoint along the turning axis (tool frame), m.
    approach_path_m: Vector3<f64>,
    /// The tool position of the last tick and the distance travelled along the turning axis
    /// since tick 0 (`MezP` with a tool-frame axis), m.
    travel: Option<(Vector3<f64>, f64)>,
    /// Time in force control since the last switch to it, s.
    t_force_s: f64,
    /// The last measured force in the world frame (held while no F/T sample exists), N.
    force_world_n: Vector3<f64>,
}

impl Core {
    /// The eq. 27 windows of its own joint-velocity differencing (one per joint, samples).
    pub fn velocity_windows(&self) -> Vec<f64> {
        self.cfg.velocity_window.iter().map(|w| *w as f64).collect()
    }

    /// A controller for `n` joints at `control_rate_hz`.
    pub fn new(cfg: Config, n: usize, period_s: f64, links: Links, refs: References) -> Self {
        let every = HybridSwitch::ratio(1.0 / period_s, cfg.switch.rate_hz);
        Self {
            law: ForceLaw::new(cfg.mode.filtering(), cfg.filter_a_rad_s, period_s),
            switch: HybridSwitch::new(
                cfg.switch.on_n,
                cfg.switch.off_n,
                cfg.switch.bidirectional,
                every,
            ),
            velocity: DifferencingVelocity::new(&cfg.velocity_window, period_s),
            jacobian: vec![0.0; 6 * n],
            gravity: vec![0.0; n],
            hold: None,
            approach_m: 0.0,
            approach_path_m: Vector3::zeros(),
            travel: None,
            t_force_s: 0.0,
            force_world_n: Vector3::zeros(),
            created: cfg.clone(),
            cfg,
            period_s,
            links,
            refs,
        }
    }

    /// Measured pose, twist `J q̇` and force along the axis.
    fn sense(
        &mut self,
        s: &impl Services,
        input: &StepInput<'_>,
    ) -> Result<Sensed, ControllerError> {
        let q = input.q();
        let own = self.velocity.update(q);
        let qd = input.qd_est().unwrap_or(own);
        let pose = Pose::from_matrix(&s.link_pose(q, self.links.tool)?);
        s.jacobian(q, self.links.tool, &mut self.jacobian)?;
        if let Some(w) = input.wrench() {
            let sensor = Pose::from_matrix(&s.link_pose(q, self.links.sensor)?);
            self.force_world_n = sensor.rotation * Vector3::new(w[0], w[1], w[2]);
        }
        let axis = match self.cfg.axis_frame {
            AxisFrame::World => self.cfg.force_axis,
            AxisFrame::Tool => pose.rotation * self.cfg.force_axis,
        };
        Ok(Sensed {
            pose,
            twist: twist(&self.jacobian, qd),
            axis,
            f_m: self.force_world_n.dot(&axis),
        })
    }

    /// The setpoint's displacement from the held position along the axis: `a·s` for a fixed
    /// axis, the sum of the steps taken along the turning one for a tool-frame axis.
    fn approach_offset(&self) -> Vector3<f64> {
        match self.cfg.axis_frame {
            AxisFrame::World => self.cfg.force_axis * self.approach_m,
            AxisFrame::Tool => self.approach_path_m,
        }
    }

    /// `MezP`: the tool position along a world-frame axis; along a tool-frame axis, the
    /// distance travelled along it since tick 0 (`Σ a_k·(x_k − x_{k−1})`).
    fn axial_position(&mut self, sensed: &Sensed) -> f64 {
        let x = sensed.pose.position;
        match self.cfg.axis_frame {
            AxisFrame::World => x.dot(&sensed.axis),
            AxisFrame::Tool => {
                let (last, s) = self.travel.unwrap_or((x, 0.0));
                let s = s + sensed.axis.dot(&(x - last));
                self.travel = Some((x, s));
                s
            }
        }
    }

    /// The commanded tool pose and velocity: the tick-0 pose, its position replaced by the
    /// `x_m`/`y_m`/`z_m` references where present, moved by the approach along the axis.
    fn setpoint(
        &self,
        hold: &Pose,
        references: &[f64],
        axis: &Vector3<f64>,
    ) -> (Pose, Vector3<f64>) {
        let mut position = hold.position;
        for (x, r) in position.iter_mut().zip(self.refs.position) {
            if let Some(v) = r.and_then(|i| references.get(i)) {
                *x = *v;
            }
        }
        let velocity = if self.switch.in_force() {
            Vector3::zeros()
        } else {
            axis * self.cfg.approach_velocity_m_s
        };
        let pose = Pose {
            position: position + self.approach_offset(),
            rotation: hold.rotation,
        };
        (pose, velocity)
    }

    /// Applies the hybrid switch of this tick.
    fn hybrid(&mut self, tick: u64, sensed: &Sensed, hold: &Pose, references: &[f64]) {
        match self.switch.update(tick, sensed.f_m) {
            Transition::ToForce => {
                self.law.restart();
                self.t_force_s = 0.0;
            }
            Transition::ToPosition => {
                // Resume the approach from where the tool is, not from the old setpoint.
                self.approach_m = 0.0;
                self.approach_path_m = Vector3::zeros();
                let (base, _) = self.setpoint(hold, references, &sensed.axis);
                let offset = sensed.pose.position - base.position;
                match self.cfg.axis_frame {
                    AxisFrame::World => self.approach_m = offset.dot(&self.cfg.force_axis),
                    AxisFrame::Tool => self.approach_path_m = offset,
                }
            }
            Transition::Stay => {}
        }
    }

    /// The Cartesian wrench of this tick and the force commanded along the axis.
    fn wrench(
        &mut self,
        sensed: &Sensed,
        m: &Measured,
        f_c: f64,
        hold: &Pose,
        references: &[f64],
    ) -> (Vector6<f64>, f64) {
        let axis = sensed.axis;
        let (commanded, velocity_c) = self.setpoint(hold, references, &axis);
        let mut w = impedance_wrench(
            &self.cfg.position,
            &commanded,
            &velocity_c,
            &sensed.pose,
            &sensed.twist,
        );
        let f_pos = Vector3::new(w[0], w[1], w[2]);
        if !self.switch.in_force() {
            let step_m = self.cfg.approach_velocity_m_s * self.period_s;
            match self.cfg.axis_frame {
                AxisFrame::World => self.approach_m += step_m,
                AxisFrame::Tool => self.approach_path_m += axis * step_m,
            }
            return (w, f_pos.dot(&axis));
        }
        let gains = self
            .cfg
            .mode
            .gains(&self.cfg.gains, self.cfg.feedforward, self.t_force_s);
        let xdot = sensed.twist.fixed_rows::<3>(0).dot(&axis);
        let f = self
            .law
            .command(&gains, m, f_c, xdot, self.cfg.gains.kv_n_s_m);
        self.t_force_s += self.period_s;
        let selection = axis * axis.transpose();
        let force = (Matrix3::identity() - selection) * f_pos + axis * f;
        w.fixed_rows_mut::<3>(0).copy_from(&force);
        (w, f)
    }

    /// One control tick: torques into `output.commands()`, channels into `output.channels()`.
    pub fn step(
        &mut self,
        s: &impl Services,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        let sensed = self.sense(s, input)?;
        let hold = *self.hold.get_or_insert(sensed.pose);
        let references = input.references();
        let f_c = self
            .refs
            .force
            .and_then(|i| references.get(i).copied())
            .unwrap_or(self.cfg.force_n);
        self.hybrid(input.tick(), &sensed, &hold, references);
        let m = self.law.measure(f_c, sensed.f_m);
        let (w, force_cmd) = self.wrench(&sensed, &m, f_c, &hold, references);
        s.gravity(input.q(), &mut self.gravity)?;
        let tau = output.commands();
        joint_torques(&self.jacobian, &w, tau);
        for (t, g) in tau.iter_mut().zip(&self.gravity) {
            *t += g;
        }
        let values = [
            f_c,
            sensed.f_m,
            m.filtered_n,
            m.fdot_n_s,
            sensed.twist.fixed_rows::<3>(0).dot(&sensed.axis),
            self.axial_position(&sensed),
            f64::from(u8::from(self.switch.in_force())),
            force_cmd,
        ];
        for (out, v) in output.channels().iter_mut().zip(values) {
            *out = v;
        }
        Ok(StepStatus::Ok)
    }

    /// Changes a gain or the reference force between ticks ([`Config::set`]); a change of
    /// `kfi_1_s` is bumpless ([`ForceLaw::change_integral_gain`]), as a controller's gain
    /// change on line is, so the command does not jump by `ΔK_fi·∫e dt`.
    pub fn set_param(&mut self, name: &str, value: &ParamValue) -> Result<(), ControllerError> {
        let old_ki = self.cfg.gains.kfi_1_s;
        self.cfg.set(name, value)?;
        if name == "kfi_1_s" {
            self.law
                .change_integral_gain(old_ki, self.cfg.gains.kfi_1_s);
        }
        Ok(())
    }

    /// Back to the just-created state.
    pub fn reset(&mut self) {
        self.cfg.clone_from(&self.created);
        self.law.reset();
        self.switch.reset();
        self.velocity.reset();
        self.hold = None;
        self.approach_m = 0.0;
        self.approach_path_m = Vector3::zeros();
        self.travel = None;
        self.t_force_s = 0.0;
        self.force_world_n = Vector3::zeros();
    }
}
