//! One tick of position control, on any [`Services`]: one law per space, its terms and its
//! resolution into torques chosen by the mode ([`Space`]).
//!
//! - Joint space: `u = w_ff θ̈_c + K_ω(θ̇_c − θ̇_m) + K_θ(θ_c − θ_m) + K_i ∫(θ_c − θ_m) dt`, then
//!   `τ = u (+ g)` (eq. 23) or `τ = D u + h + g` (eq. 24 in eq. 13).
//! - Cartesian space: `w = w_ff ẍ_c + ẍ_a + K_v Δẋ + K_p Δx`, then `τ = Jᵀ w + g` (eq. 25) or
//!   `τ = D J⁻¹(w − J̇θ̇) + h + g` (eq. 26 in eq. 15 and 13).
//!
//! References: `q_<joint>` (rad or m) per joint, else the position at tick 0; `x_m`, `y_m`,
//! `z_m` (orientation held) as in [`CartesianSetpoint`]. θ̇_c and θ̈_c are backward differences
//! of the joint references ([`Differences`]).

use forcelab_sdk::{ControllerError, StepInput, StepOutput, StepStatus};
use nalgebra::Vector3;

use crate::cartesian::{Pose, Services, State, Tool};
use crate::config::{Config, JointResolution, Space};
use crate::signals::{tool_channels, CartesianSetpoint, Differences, JointVelocity};

/// The joint setpoint: `q_<joint>` channels where the scene has them, else the position
/// measured at tick 0, with backward-difference velocity and acceleration.
#[derive(Debug, Clone)]
pub struct JointSetpoint {
    channels: Vec<Option<usize>>,
    q: Vec<f64>,
    held: bool,
    differences: Differences,
}

impl JointSetpoint {
    /// Over the scene's reference channels `names` for `joints`, at `period_s`.
    pub fn new(joints: &[String], names: &[String], period_s: f64) -> Self {
        Self {
            channels: joints
                .iter()
                .map(|j| names.iter().position(|n| *n == format!("q_{j}")))
                .collect(),
            q: vec![0.0; joints.len()],
            held: false,
            differences: Differences::new(joints.len(), period_s),
        }
    }

    /// Takes in `θ_c` of this tick (holding `measured` where no channel exists).
    pub fn update(&mut self, measured: &[f64], references: &[f64]) {
        if !self.held {
            self.q.copy_from_slice(measured);
            self.held = true;
        }
        for (q, r) in self.q.iter_mut().zip(&self.channels) {
            if let Some(v) = r.and_then(|i| references.get(i)) {
                *q = *v;
            }
        }
        self.differences.update(&self.q);
    }

    /// `θ_c`, `θ̇_c` and `θ̈_c` of the last update.
    pub fn values(&self) -> (&[f64], &[f64], &[f64]) {
        (
            &self.q,
            self.differences.velocity(),
            self.differences.acceleration(),
        )
    }

    /// Back to no samples.
    pub fn reset(&mut self) {
        self.held = false;
        self.differences.reset();
    }
}

/// The law's state, apart from the velocity estimate.
#[derive(Debug, Clone)]
pub struct Law {
    cfg: Config,
    tool_link: usize,
    period_s: f64,
    cartesian: CartesianSetpoint,
    joint: JointSetpoint,
    integral: Vec<f64>,
    u: Vec<f64>,
    jacobian: Vec<f64>,
}

impl Law {
    /// Joint-space torques into `tau`; returns the commanded tool position `F(θ_c)`.
    fn joint(
        &mut self,
        s: &impl Services,
        resolution: JointResolution,
        x: &State<'_>,
        references: &[f64],
        tau: &mut [f64],
    ) -> Result<Vector3<f64>, ControllerError> {
        self.joint.update(x.q, references);
        let (qc, qdc, qddc) = self.joint.values();
        let g = &self.cfg.joint;
        for j in 0..x.q.len() {
            let e = qc[j] - x.q[j];
            self.integral[j] += e * self.period_s;
            self.u[j] = self.cfg.feedforward * qddc[j]
                + g.kv[j] * (qdc[j] - x.qd[j])
                + g.kp[j] * e
                + g.ki[j] * self.integral[j];
        }
        match resolution {
            JointResolution::Direct { gravity } => {
                if gravity {
                    s.gravity(x.q, tau)?;
                } else {
                    tau.fill(0.0);
                }
                tau.iter_mut().zip(&self.u).for_each(|(t, u)| *t += u);
            }
            JointResolution::ComputedTorque => s.inverse_dynamics(x.q, x.qd, &self.u, tau)?,
        }
        Ok(Pose::from_matrix(&s.link_pose(qc, self.tool_link)?).position)
    }

    /// Cartesian torques into `tau`; returns the commanded tool position `x_c`.
    fn cartesian(
        &mut self,
        s: &impl Services,
        resolution: crate::cartesian::Resolution,
        x: &State<'_>,
        references: &[f64],
        tau: &mut [f64],
    ) -> Result<Vector3<f64>, ControllerError> {
        let target = self.cartesian.update(&x.tool.pose, references);
        let g = &self.cfg.cartesian;
        let feedback = g.kv.component_mul(&(target.velocity - x.tool.twist))
            + g.kp.component_mul(&x.tool.pose.error_to(&target.pose));
        let w = feedback + (self.cfg.feedforward * target.acceleration + self.cfg.artificial);
        resolution.torques(s, x, &w, &nalgebra::Vector6::zeros(), tau)?;
        Ok(target.pose.position)
    }
}

/// The controller's state: the velocity estimate and the [`Law`].
#[derive(Debug, Clone)]
pub struct Core {
    velocity: JointVelocity,
    law: Law,
}

impl Core {
    /// A controller for `joints` at `period_s` over the scene's reference channels `names`,
    /// with the tool at link `tool_link`.
    pub fn new(
        cfg: Config,
        joints: &[String],
        period_s: f64,
        tool_link: usize,
        names: &[String],
    ) -> Self {
        let n = joints.len();
        Self {
            velocity: JointVelocity::new(&cfg.velocity_window, period_s),
            law: Law {
                cartesian: CartesianSetpoint::new(names, period_s),
                joint: JointSetpoint::new(joints, names, period_s),
                integral: vec![0.0; n],
                u: vec![0.0; n],
                jacobian: vec![0.0; 6 * n],
                cfg,
                tool_link,
                period_s,
            },
        }
    }

    /// One control tick: torques into `output.commands()`, the tool channels into
    /// `output.channels()`.
    pub fn step(
        &mut self,
        s: &impl Services,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        let (q, qd) = (input.q(), self.velocity.update(input));
        let law = &mut self.law;
        let tool = Tool::measure(s, law.tool_link, q, qd, &mut law.jacobian)?;
        let state = State {
            link: law.tool_link,
            q,
            qd,
            tool: &tool,
        };
        let refs = input.references();
        let commanded = match law.cfg.space() {
            Space::Joint(r) => law.joint(s, r, &state, refs, output.commands())?,
            Space::Cartesian(r) => law.cartesian(s, r, &state, refs, output.commands())?,
        };
        let values = tool_channels(&tool, &commanded);
        output
            .channels()
            .iter_mut()
            .zip(values)
            .for_each(|(o, v)| *o = v);
        Ok(StepStatus::Ok)
    }

    /// Back to the just-created state.
    pub fn reset(&mut self) {
        self.velocity.reset();
        self.law.cartesian.reset();
        self.law.joint.reset();
        self.law.integral.fill(0.0);
    }
}
