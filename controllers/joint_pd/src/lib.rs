//! joint_pd: a forcelab controller plugin on the `forcelab new-controller` template.
//!
// <law>
//! Joint PD with gravity compensation (Volpe & Khosla eq. 23 without the integral term),
//! `τ = K_p (q_ref − q) − K_d q̇_est + g(q)`, with `q̇_est` by n-cycle differencing (eq. 27).
//!
//! Parameters: [`PARAMS`] (`kp_nm_rad`, `kd_nm_s_rad`, `gravity_compensation`,
//! `velocity_window`, with their units, defaults and ranges). Reference: channel `q_<joint>`
//! (rad) where the scene defines it, else the position measured at tick 0. Log channels:
//! `q_err_<joint>` (rad).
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
use forcelab_sdk::{DifferencingVelocity, Model, Params};

/// The parameters `joint_pd` accepts (ABI 1.2 declarations): the host checks the scene against
/// them and fills in the defaults.
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::per_joint(c"kp_nm_rad", c"N*m/rad", 200.0, c"K_p, stiffness per joint")
        .at_least(0.0),
    ParamSpec::per_joint(
        c"kd_nm_s_rad",
        c"N*m*s/rad",
        20.0,
        c"K_d, damping per joint",
    )
    .at_least(0.0),
    ParamSpec::flag(
        c"gravity_compensation",
        true,
        c"add g(q) (needs the host's model services)",
    ),
    ParamSpec::per_joint(
        c"velocity_window",
        c"cycles",
        1.0,
        c"n of eq. 27 per joint, a whole number",
    )
    .range(1.0, 10_000.0),
];

/// The joint PD controller.
pub struct JointPd {
    kp_nm_rad: Vec<f64>,
    kd_nm_s_rad: Vec<f64>,
    model: Option<Model>,
    velocity: DifferencingVelocity,
    /// Per joint: index of its reference channel, if the scene has one.
    reference: Vec<Option<usize>>,
    channel_names: Vec<String>,
    /// Position held where a joint has no reference, measured at the first step.
    hold: Vec<f64>,
    /// Whether `hold` is measured yet (false after create and reset).
    holding: bool,
    gravity_nm: Vec<f64>,
}

/// `velocity_window` per joint: whole numbers (the range is declared in [`PARAMS`]).
fn windows(params: &mut Params, n: usize) -> Result<Vec<usize>, ControllerError> {
    params
        .get_joints("velocity_window", n)?
        .iter()
        .map(|&w| {
            if w.fract() == 0.0 {
                Ok(w as usize)
            } else {
                Err(ControllerError::new(format!(
                    "parameter `velocity_window`: expected whole numbers of cycles, found {w}"
                )))
            }
        })
        .collect()
}

fn gravity_model(ctx: &mut CreateContext<'_>) -> Result<Option<Model>, ControllerError> {
    if !ctx.params().get_bool("gravity_compensation")? {
        return Ok(None);
    }
    ctx.model().map(Some).ok_or_else(|| {
        ControllerError::new(
            "gravity_compensation = true needs the host's model services, which this host does not offer; set gravity_compensation = false",
        )
    })
}
// </law>

impl Controller for JointPd {
    const PARAMS: Option<&'static [ParamSpec]> = Some(PARAMS);

    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        if ctx.robot().command_kind != CommandKind::JointTorque {
            return Err(ControllerError::new(
                "joint_pd commands joint torques, but the scene's actuators take joint rates",
            ));
        }
        // <law>
        let joints = ctx.robot().joint_names.clone();
        let n = joints.len();
        let kp_nm_rad = ctx.params().get_joints("kp_nm_rad", n)?;
        let kd_nm_s_rad = ctx.params().get_joints("kd_nm_s_rad", n)?;
        let model = gravity_model(ctx)?;
        let windows = windows(ctx.params(), n)?;
        ctx.params().finish()?;
        Ok(Self {
            kp_nm_rad,
            kd_nm_s_rad,
            model,
            velocity: DifferencingVelocity::new(&windows, ctx.control_period_s()),
            reference: joints
                .iter()
                .map(|j| ctx.reference_index(&format!("q_{j}")))
                .collect(),
            channel_names: joints
                .iter()
                .map(|j| format!("q_err_{}", Channel::sanitize(j)))
                .collect(),
            hold: vec![0.0; n],
            holding: false,
            gravity_nm: vec![0.0; n],
        })
        // </law>
    }

    fn channels(&self) -> Vec<Channel> {
        // <law>
        self.channel_names
            .iter()
            .map(|name| Channel::new(name.clone(), "rad"))
            .collect()
        // </law>
    }

    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        // <law>
        let q = input.q();
        if !self.holding {
            self.hold.copy_from_slice(q);
            self.holding = true;
        }
        match self.model {
            Some(model) => model.gravity(q, &mut self.gravity_nm)?,
            None => self.gravity_nm.fill(0.0),
        }
        let qd = self.velocity.update(q);
        let references = input.references();
        for j in 0..q.len() {
            let q_ref = self.reference[j].map_or(self.hold[j], |r| references[r]);
            let error_rad = q_ref - q[j];
            output.commands()[j] =
                self.kp_nm_rad[j] * error_rad - self.kd_nm_s_rad[j] * qd[j] + self.gravity_nm[j];
            output.channels()[j] = error_rad;
        }
        Ok(StepStatus::Ok)
        // </law>
    }

    fn reset(&mut self) -> Result<(), ControllerError> {
        // <law>
        self.holding = false;
        self.velocity.reset();
        Ok(())
        // </law>
    }
}

export_controller!(JointPd);

// <law>
/// Unit tests without a host: create and step called directly.
#[cfg(test)]
mod tests {
    use forcelab_sdk::{ParamValue, RobotInfo};

    use super::*;

    fn create(
        values: Vec<(&str, ParamValue)>,
        references: &[&str],
    ) -> Result<JointPd, ControllerError> {
        let robot = RobotInfo::with_joints(&["a", "b"]);
        let mut params = Params::new(
            "joint_pd",
            values.into_iter().map(|(k, v)| (k.to_owned(), v)),
        )
        .with_specs(PARAMS);
        let refs: Vec<String> = references.iter().map(|s| (*s).to_owned()).collect();
        JointPd::create(&mut CreateContext::new(0.5, 0, &robot, &mut params, &refs))
    }

    fn no_gravity() -> (&'static str, ParamValue) {
        ("gravity_compensation", ParamValue::Bool(false))
    }

    fn step(pd: &mut JointPd, tick: u64, q: &[f64; 2], refs: &[f64]) -> ([f64; 2], [f64; 2]) {
        let (mut tau, mut err) = ([0.0; 2], [0.0; 2]);
        let input = StepInput::new(tick, tick as f64 * 0.5, q, None, refs);
        let status = pd.step(&input, &mut StepOutput::new(&mut tau, &mut err));
        assert_eq!(status, Ok(StepStatus::Ok));
        (tau, err)
    }

    #[test]
    fn holds_the_start_position_with_pd_torques() {
        let mut pd = create(
            vec![
                no_gravity(),
                ("kp_nm_rad", ParamValue::Numbers(vec![10.0, 100.0])),
                ("kd_nm_s_rad", ParamValue::Number(2.0)),
            ],
            &[],
        )
        .unwrap();
        assert_eq!(pd.channels()[1], Channel::new("q_err_b", "rad"));
        assert_eq!(step(&mut pd, 0, &[1.0, 2.0], &[]), ([0.0, 0.0], [0.0, 0.0]));
        // q moved by +0.5 in 0.5 s: velocity 1 rad/s.
        let (tau, err) = step(&mut pd, 1, &[1.5, 2.5], &[]);
        assert_eq!(err, [-0.5, -0.5]);
        assert_eq!(tau, [10.0 * -0.5 - 2.0, 100.0 * -0.5 - 2.0]);
    }

    #[test]
    fn follows_reference_channels_where_the_scene_has_them() {
        let mut pd = create(vec![no_gravity()], &["x", "q_b"]).unwrap();
        let (tau, err) = step(&mut pd, 0, &[1.0, 2.0], &[0.0, 2.25]);
        assert_eq!(err, [0.0, 0.25]);
        assert_eq!(tau, [0.0, 200.0 * 0.25]);
    }

    #[test]
    fn rejects_bad_parameters() {
        let msg = |v| {
            create(v, &[])
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default()
        };
        assert!(
            msg(vec![no_gravity(), ("kpp", ParamValue::Number(1.0))]).starts_with(
                "unknown parameter `kpp` for controller joint_pd (known: kp_nm_rad, kd_nm_s_rad, gravity_compensation, velocity_window)"
            )
        );
        assert!(msg(vec![]).contains("needs the host's model services"));
        assert!(msg(vec![
            no_gravity(),
            ("velocity_window", ParamValue::Number(1.5))
        ])
        .contains("`velocity_window`: expected whole numbers"));
        assert!(msg(vec![
            no_gravity(),
            ("velocity_window", ParamValue::Number(0.0))
        ])
        .contains("`velocity_window`: expected a value in [1, 10000], found 0"));
        assert!(msg(vec![
            no_gravity(),
            ("kd_nm_s_rad", ParamValue::Number(-1.0))
        ])
        .contains("`kd_nm_s_rad`: expected a value >= 0, found -1"));
    }
}
// </law>
