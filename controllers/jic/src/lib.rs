//! jic: the Jump Impact Controller of Chiu & Lee on the beam rig's rate servo. The derivation
//! and the plugin's choices are in `controllers/jic/README.md` (cited below as README §).
//!
//! At create it designs, from the rig's nominal model (`BeamRig::sheet`, SI units along the
//! tip arc, x = L·(q − `expected_surface_rad`), m_r from the host's joint inertia), the law of each measured θ-group
//! ([`law`]) and the observer ([`observer`]). Each tick (T = the scene's control period):
//!
//! 1. θ = T(s) f_m: the gauge force (`wrench[1]`·`force_sign`) through the first-order filter
//!    1/(τ_f s + 1), discretised exactly; the θ-group is `θ > ν` (regimes 3, 4 of the seed).
//! 2. x̂₁…x̂₇ from the measured beam angle and the last control force.
//! 3. ξ += T·(f − f_ref): f = θ and f_ref = f_d in the contact group, f = 0 and f_ref =
//!    f_push when free (the bias terms; `bias = false` removes f_push and the feed-forward k).
//! 4. u = −(K(φ) x̂ + k(φ)) with φ = φ(α̂; σ) (Fig. 2), and the rate command
//!    ω_c = u·L / (K_t·N·η·K_p): at standstill the servo turns it into the force u (Fig. 8).
//!
//! Channels: `regime` (θ-group: 0 free, 1 contact), `force_filtered` (θ, N), `u_force` (N),
//! `phi`, `alpha_hat` (N), `xi` (N·s), `x_hat` (m), `v_hat` (m/s).

#![forbid(unsafe_code)]

pub mod config;
pub mod law;
pub mod observer;

use forcelab_sdk::{
    export_controller, Channel, ChannelRole, CommandKind, Controller, ControllerError,
    CreateContext, ParamSpec, StepInput, StepOutput, StepStatus,
};
use jic_core::rig::{idx, BeamRig};

use crate::config::Config;
use crate::law::{JicLaw, State};
use crate::observer::{Observer, N_PHYS};

/// The JIC plugin state.
pub struct Jic {
    cfg: Config,
    law: JicLaw,
    observer: Observer,
    filter_pole: f64,
    period_s: f64,
    filtered_n: f64,
    xi: f64,
    last_u_n: f64,
}

/// The design model: `BeamRig::sheet` with, where the host offers model services, the
/// manipulator mass from the nominal model's joint inertia J at q = 0 (m_r = J/L² − m_s).
fn nominal_rig(ctx: &CreateContext<'_>, cfg: &Config) -> Result<BeamRig, ControllerError> {
    let rig = BeamRig::sheet(cfg.servo_gain_nm_s_rad, cfg.lever_m);
    let Some(model) = ctx.model() else {
        return Ok(rig);
    };
    let mut inertia = [0.0];
    model.mass_matrix(&[0.0], &mut inertia)?;
    rig.with_total_mass(inertia[0] / (cfg.lever_m * cfg.lever_m))
        .map_err(|e| ControllerError::new(format!("nominal model: {e}")))
}

impl Controller for Jic {
    const PARAMS: Option<&'static [ParamSpec]> = Some(config::PARAMS);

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
        let cfg = Config::from_params(ctx.params())?;
        let rig = nominal_rig(ctx, &cfg)?;
        let law = JicLaw::new(cfg.law, &rig, &cfg.design, cfg.bias)?;
        let initial_m = cfg
            .initial_estimate_rad
            .map(|q| cfg.lever_m * (q - cfg.expected_surface_rad));
        let noise = (cfg.observer_w, cfg.observer_v);
        let observer = Observer::new(cfg.observer, &rig, noise, initial_m, period_s)?;
        Ok(Self {
            filter_pole: (-period_s / cfg.filter_tau_s).exp(),
            cfg,
            law,
            observer,
            period_s,
            filtered_n: 0.0,
            xi: 0.0,
            last_u_n: 0.0,
        })
    }

    fn channels(&self) -> Vec<Channel> {
        [
            ("regime", ""),
            ("force_filtered", "N"),
            ("u_force", "N"),
            ("phi", ""),
            ("alpha_hat", "N"),
            ("xi", "N*s"),
            ("x_hat", "m"),
            ("v_hat", "m/s"),
        ]
        .into_iter()
        .map(|(n, u)| {
            let role = match n {
                "regime" => ChannelRole::Regime,
                "force_filtered" => ChannelRole::FilteredForce,
                _ => ChannelRole::None,
            };
            Channel::new(n, u).with_role(role)
        })
        .collect()
    }

    fn step(
        &mut self,
        input: &StepInput<'_>,
        output: &mut StepOutput<'_>,
    ) -> Result<StepStatus, ControllerError> {
        let cfg = &self.cfg;
        let measured = input.wrench().map_or(0.0, |w| cfg.force_sign * w[1]);
        self.filtered_n = measured + (self.filtered_n - measured) * self.filter_pole;
        let contact = self.filtered_n > cfg.threshold_n;
        let y_m = cfg.lever_m * (input.q()[0] - cfg.expected_surface_rad);
        let phys = *self.observer.estimate(y_m, self.last_u_n, contact);
        // eq. (4) read through the measured group: f = θ in contact, f = 0 when free (the
        // gauge's free-motion ringing is not a contact force)
        let (force, f_ref) = if contact {
            (self.filtered_n, cfg.design.f_d)
        } else {
            (0.0, cfg.design.f_push)
        };
        self.xi += (force - f_ref) * self.period_s;
        let mut x = State::zeros();
        x.fixed_rows_mut::<N_PHYS>(0).copy_from(&phys);
        x[idx::XI] = self.xi;
        let max_rate = cfg.max_rate_rad_s;
        let gain = cfg.servo_gain_nm_s_rad / cfg.lever_m;
        let u = self
            .law
            .force(&x, contact)
            .clamp(-max_rate * gain, max_rate * gain);
        self.last_u_n = u;
        output.commands()[0] = u / gain;
        let values = [
            f64::from(u8::from(contact)),
            self.filtered_n,
            u,
            self.law.phi(&x),
            self.law.alpha_hat(&x),
            self.xi,
            phys[idx::XR],
            phys[idx::VR],
        ];
        output.channels().copy_from_slice(&values);
        Ok(StepStatus::Ok)
    }

    fn reset(&mut self) -> Result<(), ControllerError> {
        self.filtered_n = 0.0;
        self.xi = 0.0;
        self.last_u_n = 0.0;
        self.observer.reset();
        Ok(())
    }
}

export_controller!(Jic);

#[cfg(test)]
mod tests;
