//! {{name}}: a forcelab controller plugin on the `forcelab new-controller` template.
//!
// <law>
//! Joint PD with gravity compensation from the host's model services, holding the pose
//! measured at the first step (tick 0): `tau = kp * (q_hold - q) - kd * qd + g(q)`, with qd by
//! one-step differencing. Parameters ([`PARAMS`]): `kp_nm_rad`, `kd_nm_s_rad` (a number for
//! every joint or one per joint, at least 0), `gravity_compensation` (bool). Log channel:
//! `q_err_max` (rad), the largest joint error `|q_hold - q|` (CSV column `ctl_q_err_max_rad`).
// </law>
//!
//! The control law is the code between the `<law>` and `</law>` comments. The rest is the
//! template's frame, the same in every Rust plugin `forcelab new-controller` writes and in
//! forcelab's example plugin `controllers/joint_pd`, which is this template with a law of its
//! own. `PARAMS` is checked by the host against the scene before create: create reads values
//! without defaults or range checks of its own.

#![forbid(unsafe_code)]

use forcelab_sdk::{
    export_controller, Channel, CommandKind, Controller, ControllerError, CreateContext, ParamSpec,
    StepInput, StepOutput, StepStatus,
};
// <law>
use forcelab_sdk::Model;

/// The parameters (ABI 1.2 declarations): the host checks the scene against them, prints them
/// in `forcelab plugin info` and passes the default of each one the scene leaves out.
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::per_joint(c"kp_nm_rad", c"N*m/rad", 50.0, c"joint stiffness").at_least(0.0),
    ParamSpec::per_joint(c"kd_nm_s_rad", c"N*m*s/rad", 1.0, c"joint damping").at_least(0.0),
    ParamSpec::flag(
        c"gravity_compensation",
        true,
        c"add g(q) from the model services",
    ),
];

/// The controller: gains, the model services and the state of one run.
pub struct JointPd {
    kp_nm_rad: Vec<f64>,
    kd_nm_s_rad: Vec<f64>,
    /// The model services, when gravity compensation is on.
    model: Option<Model>,
    period_s: f64,
    /// The pose to hold, measured at the first step (None after create and reset).
    hold: Option<Vec<f64>>,
    q_prev: Vec<f64>,
    gravity_nm: Vec<f64>,
}
// </law>

impl Controller for JointPd {
    const PARAMS: Option<&'static [ParamSpec]> = Some(PARAMS);

    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        if ctx.robot().command_kind != CommandKind::JointTorque {
            return Err(ControllerError::new(
                "{{name}} commands joint torques, but the scene's actuators take joint rates",
            ));
        }
        // <law>
        let n = ctx.robot().n_joints();
        let kp_nm_rad = ctx.params().get_joints("kp_nm_rad", n)?;
        let kd_nm_s_rad = ctx.params().get_joints("kd_nm_s_rad", n)?;
        let model = if ctx.params().get_bool("gravity_compensation")? {
            Some(ctx.model().ok_or_else(|| {
                ControllerError::new("gravity_compensation = true needs the host's model services")
            })?)
        } else {
            None
        };
        Ok(Self {
            kp_nm_rad,
            kd_nm_s_rad,
            model,
            period_s: ctx.control_period_s(),
            hold: None,
            q_prev: vec![0.0; n],
            gravity_nm: vec![0.0; n],
        })
        // </law>
    }

    fn channels(&self) -> Vec<Channel> {
        // <law>
        vec![Channel::new("q_err_max", "rad")]
        // </law>
    }

    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        // <law>
        let q = input.q();
        if self.hold.is_none() {
            self.hold = Some(q.to_vec());
            self.q_prev.copy_from_slice(q);
        }
        let hold = self.hold.as_deref().unwrap_or(q);
        if let Some(model) = &self.model {
            model.gravity(q, &mut self.gravity_nm)?;
        }
        let mut err_max: f64 = 0.0;
        for (j, tau) in output.commands().iter_mut().enumerate() {
            let err = hold[j] - q[j];
            let qd = (q[j] - self.q_prev[j]) / self.period_s;
            *tau = self.kp_nm_rad[j] * err - self.kd_nm_s_rad[j] * qd + self.gravity_nm[j];
            err_max = err_max.max(err.abs());
        }
        self.q_prev.copy_from_slice(q);
        output.channels()[0] = err_max;
        Ok(StepStatus::Ok)
        // </law>
    }

    fn reset(&mut self) -> Result<(), ControllerError> {
        // <law>
        self.hold = None;
        Ok(())
        // </law>
    }
}

export_controller!(JointPd);

// <law>
/// Unit tests without a host (`cargo test`): create and step called directly.
#[cfg(test)]
mod tests {
    use forcelab_sdk::{ParamValue, Params, RobotInfo};

    use super::*;

    /// A two-joint instance without gravity compensation (no host, no model services).
    fn create(kp_nm_rad: f64, kd_nm_s_rad: f64) -> JointPd {
        let robot = RobotInfo::with_joints(&["a", "b"]);
        let values = [
            ("kp_nm_rad", ParamValue::Number(kp_nm_rad)),
            ("kd_nm_s_rad", ParamValue::Number(kd_nm_s_rad)),
            ("gravity_compensation", ParamValue::Bool(false)),
        ];
        let mut params = Params::new(
            "{{name}}",
            values.into_iter().map(|(k, v)| (k.to_owned(), v)),
        )
        .with_specs(PARAMS);
        JointPd::create(&mut CreateContext::new(0.5, 0, &robot, &mut params, &[])).expect("create")
    }

    #[test]
    fn pulls_back_towards_the_first_pose() {
        let mut pd = create(10.0, 2.0);
        let (mut tau, mut err_max) = ([0.0; 2], [0.0]);
        for (tick, q) in [[1.0, 2.0], [1.5, 1.75]].iter().enumerate() {
            let input = StepInput::new(tick as u64, tick as f64 * 0.5, q, None, &[]);
            let status = pd.step(&input, &mut StepOutput::new(&mut tau, &mut err_max));
            assert_eq!(status, Ok(StepStatus::Ok));
        }
        // Moved by (+0.5, -0.25) rad in 0.5 s: qd = (1, -0.5) rad/s.
        assert_eq!(tau, [10.0 * -0.5 - 2.0 * 1.0, 10.0 * 0.25 + 2.0 * 0.5]);
        assert_eq!(err_max, [0.5]);
    }
}
// </law>
