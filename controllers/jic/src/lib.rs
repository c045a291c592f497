//! jic: the Jump Impact Controller of Chiu & Lee on the beam rig's rate servo. The mathematics
//! is in `controllers/jic_core` (its README).
//!
//! At create it solves the two-regime JLQ design (`BeamRig::seed()`, `Design::seed()` with the
//! parameters below). Each tick it low-pass filters the gauge force (`wrench[1]`, times
//! `force_sign`), takes the regime as `force_filtered > threshold_n`, builds the state estimate
//! x̂ = [x_r, x_s, ẋ_r, ẋ_s, x_e, ẋ_e, z, ξ] from the beam angle (a simple observer: x_r = x_s =
//! q − expected_surface_rad, velocities by one-tick differencing, x_e = ẋ_e = 0, z = x_s in
//! contact and 0 when free, ξ the integral of force − f_ref), computes the regime's law
//! u = −(K_r x̂ + k_r) (N) and commands the rate ω_c = u·L / gain, gain = K_t·N·η·K_p.
//!
//! Parameters: `sigma` (1e-11), `f_d_n` (4), `free_push_n` (0), `filter_tau_s` (0.02),
//! `threshold_n` (0.1), `expected_surface_rad` (0), `lever_m` (0.40),
//! `servo_gain_nm_per_rad_s` (1.35·3.7234), `force_sign` (1), `max_rate_rad_s` (3).
//! Channels: `regime` (0 free, 1 contact), `force_filtered` (N), `u_force` (N).

use forcelab_sdk::{
    export_controller, Channel, CommandKind, Controller, ControllerError, CreateContext, StepInput,
    StepOutput, StepStatus,
};
use jic_core::rig::{BeamRig, Design};
use jic_core::{solve, SolveOptions};
use nalgebra::{DMatrix, DVector};

/// The JIC plugin state.
pub struct Jic {
    gains: [DMatrix<f64>; 2],
    feedforward: [f64; 2],
    f_ref: [f64; 2],
    filter_tau_s: f64,
    threshold_n: f64,
    surface_rad: f64,
    rate_per_n: f64,
    force_sign: f64,
    max_rate: f64,
    period_s: f64,
    filtered: f64,
    xi: f64,
    last_q: Option<f64>,
}

fn positive(name: &str, v: f64) -> Result<f64, ControllerError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ControllerError::new(format!(
            "parameter `{name}` must be finite and > 0, found {v}"
        )))
    }
}

impl Controller for Jic {
    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        if ctx.robot().command_kind != CommandKind::JointRate {
            return Err(ControllerError::new(
                "jic commands joint rates: set `controller.command = \"rate\"` and a rate servo",
            ));
        }
        if ctx.robot().joint_names.len() != 1 {
            return Err(ControllerError::new("jic drives a one-joint beam rig"));
        }
        let period_s = ctx.control_period_s();
        let p = ctx.params();
        let mut design = Design::seed();
        design.sigma = positive("sigma", p.number_or("sigma", design.sigma)?)?;
        design.f_d = p.number_or("f_d_n", design.f_d)?;
        design.f_push = p.number_or("free_push_n", 0.0)?;
        let filter_tau_s = positive("filter_tau_s", p.number_or("filter_tau_s", 0.02)?)?;
        let threshold_n = p.number_or("threshold_n", 0.1)?;
        let surface_rad = p.number_or("expected_surface_rad", 0.0)?;
        let lever_m = positive("lever_m", p.number_or("lever_m", 0.40)?)?;
        let gain = positive(
            "servo_gain_nm_per_rad_s",
            p.number_or("servo_gain_nm_per_rad_s", 0.06 * 30.0 * 0.75 * 3.7234)?,
        )?;
        let force_sign = p.number_or("force_sign", 1.0)?;
        let max_rate = positive("max_rate_rad_s", p.number_or("max_rate_rad_s", 3.0)?)?;
        p.finish()?;
        let problem = BeamRig::seed()
            .problem(&design)
            .map_err(|e| ControllerError::new(format!("JLQ design: {e}")))?;
        let sol = solve(&problem, &SolveOptions::default())
            .map_err(|e| ControllerError::new(format!("JLQ solve: {e}")))?;
        Ok(Self {
            gains: [sol.gains[0].clone(), sol.gains[1].clone()],
            feedforward: [sol.feedforward[0][0], sol.feedforward[1][0]],
            f_ref: [design.f_push, design.f_d],
            filter_tau_s,
            threshold_n,
            surface_rad,
            rate_per_n: lever_m / gain,
            force_sign,
            max_rate,
            period_s,
            filtered: 0.0,
            xi: 0.0,
            last_q: None,
        })
    }

    fn channels(&self) -> Vec<Channel> {
        vec![
            Channel::new("regime", ""),
            Channel::new("force_filtered", "N"),
            Channel::new("u_force", "N"),
        ]
    }

    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        let dt = self.period_s;
        let q = input.q()[0] - self.surface_rad;
        let measured = input.wrench().map_or(0.0, |w| self.force_sign * w[1]);
        let a = dt / (self.filter_tau_s + dt);
        self.filtered += a * (measured - self.filtered);
        let regime = usize::from(self.filtered > self.threshold_n);
        let qd = self.last_q.map_or(0.0, |l| (q - l) / dt);
        self.last_q = Some(q);
        let force = if regime == 1 { self.filtered } else { 0.0 };
        self.xi += (force - self.f_ref[regime]) * dt;
        let z = if regime == 1 { q } else { 0.0 };
        let x = DVector::from_column_slice(&[q, q, qd, qd, 0.0, 0.0, z, self.xi]);
        let u = -((&self.gains[regime] * x)[0] + self.feedforward[regime]);
        let rate = (u * self.rate_per_n).clamp(-self.max_rate, self.max_rate);
        output.commands()[0] = rate;
        let ch = output.channels();
        ch[0] = regime as f64;
        ch[1] = self.filtered;
        ch[2] = u;
        Ok(StepStatus::Ok)
    }

    fn reset(&mut self) -> Result<(), ControllerError> {
        self.filtered = 0.0;
        self.xi = 0.0;
        self.last_q = None;
        Ok(())
    }
}

export_controller!(Jic);

#[cfg(test)]
mod tests {
    use forcelab_sdk::{ParamValue, Params, RobotInfo};

    use super::*;

    fn create(kind: CommandKind, values: Vec<(&str, ParamValue)>) -> Result<Jic, ControllerError> {
        let mut robot = RobotInfo::with_joints(&["beam_joint"]);
        robot.command_kind = kind;
        let mut params = Params::new("jic", values.into_iter().map(|(k, v)| (k.to_owned(), v)));
        Jic::create(&mut CreateContext::new(0.018, 0, &robot, &mut params, &[]))
    }

    fn step(jic: &mut Jic, tick: u64, q: f64, wrench: Option<&[f64; 6]>) -> (f64, [f64; 3]) {
        let (mut cmd, mut ch) = ([0.0], [0.0; 3]);
        let qs = [q];
        let input = StepInput::new(tick, tick as f64 * 0.018, &qs, wrench, &[]);
        assert_eq!(
            jic.step(&input, &mut StepOutput::new(&mut cmd, &mut ch)),
            Ok(StepStatus::Ok)
        );
        (cmd[0], ch)
    }

    #[test]
    fn free_regime_drives_towards_the_surface_and_contact_switches_regime() {
        let mut jic = create(CommandKind::JointRate, vec![]).unwrap();
        let (rate, ch) = step(&mut jic, 0, -std::f64::consts::FRAC_PI_2, None);
        assert!(rate > 0.0, "rate {rate}");
        assert_eq!(ch[0], 0.0);
        let w = [0.0, 5.0, 0.0, 0.0, 0.0, 0.0];
        let mut last = ch;
        for k in 1..20 {
            last = step(&mut jic, k, 0.0, Some(&w)).1;
        }
        assert_eq!(last[0], 1.0);
        assert!((last[1] - 5.0).abs() < 0.1, "filtered {}", last[1]);
    }

    #[test]
    fn rejects_torque_command_and_bad_parameters() {
        assert!(create(CommandKind::JointTorque, vec![]).is_err());
        assert!(create(
            CommandKind::JointRate,
            vec![("lever_m", ParamValue::Number(0.0))]
        )
        .is_err());
        assert!(create(
            CommandKind::JointRate,
            vec![("kp", ParamValue::Number(1.0))]
        )
        .is_err());
    }
}
