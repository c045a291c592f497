//! explicit_force: explicit force control in a hybrid position/force framework (Volpe &
//! Khosla, *Computational considerations in the implementation of force control strategies*,
//! §2 eq. 1–6, §4.2 eq. 25, §6.1 eq. 27, §6.4, §6.5 and Fig. 15).
//!
//! One controller for the whole family. Along the unit force axis `a` (`force_axis`, world
//! frame, default `[0, 0, −1]`: pushing down) the measured force `f_m = a·(R_s f_sensor)` (the
//! sensor wrench rotated to the world with the pose measured at q; positive when the robot
//! pushes along `a`) is controlled by one law,
//!
//! `f = w_ff·f_c + K_fp·e + K_fi·∫e dt + K_fd·ė − K_v·ẋ_m`,  `e = f_c − f_m`,
//!
//! whose terms and filtering the `mode` selects (see [`law::Mode`]): `proportional` (eq. 1),
//! `integral` (eq. 2, with `feedforward` as in Fig. 13), `pi` (eq. 3), `pd` (eq. 4), `pd_filtered`
//! (eq. 5, `a/(s+a)` on f_m), `lowpass2` (eq. 6) and `impact` (Fig. 15). The other five
//! directions, and the axis itself in position mode, follow the first-order impedance (eq. 25)
//! `Jᵀ(K_v Δẋ + K_p Δx)` around the tool pose measured at tick 0 (or the `x_m`, `y_m`, `z_m`
//! references); in position mode the setpoint approaches the surface along `a` at
//! `approach_velocity_m_s`. With `force_axis_frame = "tool"` the axis is written in the frame of
//! `robot.tool_link` and turns with the tool (measured at q every tick): `f_m`, the selection and
//! the approach use the turned axis, the approach setpoint advances along the current axis
//! (`Σ a_k·v·T`), and `MezP` is the distance travelled along it; this drives a robot whose tool
//! cannot move straight, e.g. the one-joint beam rig (set `kp_rot_nm_rad = kd_rot_nm_s_rad = 0`
//! there: it cannot hold its orientation while it swings). The default `"world"` keeps a fixed
//! axis. The switch to force control (§6.4) happens above `switch_on_n`, back
//! below `switch_off_n` when `bidirectional`, evaluated every `round(control rate / switch_rate_hz)`
//! ticks. Torques: `τ = Jᵀ(S a f + (I − S) f_pos) + g(q)` with the tool Jacobian and the model's
//! gravity. `ẋ_m = J q̇`, with q̇ from the host's velocity service when the scene enables
//! `[sensors.velocity]`, else from this plugin's own eq. 27 differencing (`velocity_window`).
//!
//! Declared routine for the processor model: `xfg` (hybrid control with force control and
//! gravity compensation, eq. 25 + 9 + 14 + 1–6), whatever the mode.
//!
//! Log channels (the paper's legend): `RefForc` (N), `MezForc` (N), `Filter_Forc` (N), `Fdot`
//! (N/s), `MezXVel` (m/s), `MezP` (m), `SHybrid` (1 force, 0 position), `force_cmd` (N, log
//! column `ctl_force_cmd_n`: the force commanded along the axis, by the force law or the
//! impedance). Parameters: [`config::PARAMS`] and `controllers/README.md`.

#![forbid(unsafe_code)]

pub mod cartesian;
pub mod config;
pub mod core;
pub mod filter;
pub mod law;
pub mod switch;

use forcelab_sdk::{
    export_controller, Channel, ChannelRole, Controller, ControllerError, CreateContext, Model,
    ParamSpec, ParamValue, StepInput, StepOutput, StepStatus,
};
use task_space::setup::{model_services, requirement, tool_link};
const PLUGIN: &str = "explicit_force";

use crate::config::Config;
use crate::core::{Core, Links, References, CHANNELS};

/// The explicit force controller: the host's model services and the [`Core`] they drive.
pub struct ExplicitForce {
    model: Model,
    core: Core,
}

/// The links and the services the controller cannot run without.
fn requirements(ctx: &CreateContext<'_>) -> Result<(Links, Model), ControllerError> {
    let tool = tool_link(ctx, PLUGIN)?;
    let sensor = ctx.robot().sensor_link.ok_or_else(|| {
        requirement(
            PLUGIN,
            "a force/torque sensor: add `[robot.sensor]` with its joint to the scene",
        )
    })?;
    let model = model_services(ctx, PLUGIN, "link_pose, jacobian, gravity")?;
    Ok((Links { tool, sensor }, model))
}

impl Controller for ExplicitForce {
    const PARAMS: Option<&'static [ParamSpec]> = Some(config::PARAMS);

    fn create(ctx: &mut CreateContext<'_>) -> Result<Self, ControllerError> {
        let n = ctx.robot().n_joints();
        let cfg = Config::read(ctx.params(), n)?;
        ctx.params().finish()?;
        let (links, model) = requirements(ctx)?;
        let refs = References::find(ctx.reference_names());
        Ok(Self {
            model,
            core: Core::new(cfg, n, ctx.control_period_s(), links, refs),
        })
    }

    fn channels(&self) -> Vec<Channel> {
        CHANNELS
            .iter()
            .map(|(name, unit)| {
                let role = match *name {
                    "MezForc" => ChannelRole::AxisForce,
                    "Filter_Forc" => ChannelRole::FilteredForce,
                    "MezXVel" => ChannelRole::AxisVelocity,
                    "SHybrid" => ChannelRole::Regime,
                    _ => ChannelRole::None,
                };
                Channel::new(*name, *unit).with_role(role)
            })
            .collect()
    }

    fn velocity_windows(&self) -> Vec<f64> {
        self.core.velocity_windows()
    }

    fn routines(&self) -> Vec<String> {
        vec!["xfg".to_owned()]
    }

    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        self.core.step(&self.model, input, output)
    }

    fn reset(&mut self) -> Result<(), ControllerError> {
        self.core.reset();
        Ok(())
    }

    fn set_param(&mut self, name: &str, value: &ParamValue) -> Result<(), ControllerError> {
        self.core.set_param(name, value)
    }
}

export_controller!(ExplicitForce);

#[cfg(test)]
mod tests;
