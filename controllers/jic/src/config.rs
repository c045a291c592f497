//! The `jic` plugin's scene parameters (`[controller.params]`), parsed and checked at create.

use forcelab_sdk::{ControllerError, Params};
use jic_core::rig::{Design, N_STATES};

/// Which law turns the estimate into the control force (README §9).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// The paper's route (seed A6–A15, README §5.1): the LQR of the φ-averaged system
    /// of the measured θ-group, φ = φ(α̂; σ); at the paper's σ a constant gain.
    Expected,
    /// The probability-weighted law (U) on the coupled solution (R) of the θ-group:
    /// u = −Σᵢ φᵢ (Kᵢ x̂ + kᵢ).
    Weighted,
    /// The known-regime law: the θ-group taken as the α-regime, gains of (R) for it alone.
    Regime,
}

/// Which state estimate feeds the law (README §11).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObserverKind {
    /// Full order, eqs. (7)–(8): the seven physical states with L_f / L_c switched by θ.
    Full,
    /// The experiment's reduced 4th-order observer (manipulator and sensor only).
    Reduced,
    /// No observer: positions from the resolver, velocities by one-tick differencing.
    Differencing,
}

/// Everything `create` needs, in SI units.
#[derive(Debug, Clone)]
pub struct Config {
    /// JLQ design (weights, σ, f_d, push).
    pub design: Design,
    /// Law family.
    pub law: Law,
    /// Observer family.
    pub observer: ObserverKind,
    /// Bias terms on (false: the ablation, no feed-forward kᵢ and no push).
    pub bias: bool,
    /// Time constant τ_f of the force filter T(s) = 1/(τ_f s + 1), s.
    pub filter_tau_s: f64,
    /// Regime threshold ν on the filtered force, N.
    pub threshold_n: f64,
    /// Where the controller expects the surface (beam angle), rad.
    pub expected_surface_rad: f64,
    /// Pivot to contact point L, m.
    pub lever_m: f64,
    /// Rate-servo torque per rate error K_t·N·η·K_p, N·m·s/rad.
    pub servo_gain_nm_s_rad: f64,
    /// Sign of the gauge's `wrench[1]` that reads a push on the block as positive.
    pub force_sign: f64,
    /// Rate command limit, rad/s.
    pub max_rate_rad_s: f64,
    /// Observer process noise on the velocity rows (W), (m/s²)²·s.
    pub observer_w: f64,
    /// Observer position-measurement noise (V), m²·s.
    pub observer_v: f64,
    /// The observer's initial beam angle x̂₀ (rad; Fig. 6 starts at −67° with the beam at
    /// −90°); `None`: the first measurement.
    pub initial_estimate_rad: Option<f64>,
}

fn choice<T: Copy>(name: &str, value: &str, options: &[(&str, T)]) -> Result<T, ControllerError> {
    options
        .iter()
        .find(|(n, _)| *n == value)
        .map(|(_, v)| *v)
        .ok_or_else(|| {
            let names: Vec<&str> = options.iter().map(|(n, _)| *n).collect();
            ControllerError::new(format!(
                "parameter `{name}` = \"{value}\": expected one of {}",
                names.join(", ")
            ))
        })
}

/// Default diag(Q) on [x_r, x_s, ẋ_r, ẋ_s, x_e, ẋ_e, z, ξ] in SI units (README §10).
pub const DEFAULT_Q: [f64; N_STATES] = [1.0, 1.0, 10.0, 1e-3, 1e-6, 1e-9, 1e-6, 1.0];

impl Config {
    /// Reads every parameter (see the crate docs for names and defaults); unknown names are
    /// an error.
    pub fn from_params(p: &mut Params) -> Result<Self, ControllerError> {
        let mut design = Design::seed();
        design.q_diag = DEFAULT_Q;
        if let Some(q) = p.numbers("q_diag")? {
            design.q_diag = q.try_into().map_err(|q: Vec<f64>| {
                ControllerError::new(format!(
                    "parameter `q_diag` needs {N_STATES} numbers, found {}",
                    q.len()
                ))
            })?;
        }
        design.r = p.positive_or("r", 1.0)?;
        design.sigma = p.positive_or("sigma", design.sigma)?;
        design.alpha_hat_rate = p.finite_or("alpha_hat_rate_n_s", design.alpha_hat_rate)?;
        design.f_d = p.finite_or("f_d_n", design.f_d)?;
        design.f_push = p.finite_or("free_push_n", 0.0)?;
        let law = choice(
            "law",
            &p.string_or("law", "expected")?,
            &[
                ("expected", Law::Expected),
                ("weighted", Law::Weighted),
                ("regime", Law::Regime),
            ],
        )?;
        let observer = choice(
            "observer",
            &p.string_or("observer", "full")?,
            &[
                ("full", ObserverKind::Full),
                ("reduced", ObserverKind::Reduced),
                ("differencing", ObserverKind::Differencing),
            ],
        )?;
        let bias = p.bool_or("bias", true)?;
        if !bias {
            design.f_push = 0.0;
        }
        let cfg = Self {
            design,
            law,
            observer,
            bias,
            filter_tau_s: p.positive_or("filter_tau_s", 0.02)?,
            threshold_n: p.finite_or("threshold_n", 0.1)?,
            expected_surface_rad: p.finite_or("expected_surface_rad", 0.0)?,
            lever_m: p.positive_or("lever_m", 0.40)?,
            servo_gain_nm_s_rad: p
                .positive_or("servo_gain_nm_per_rad_s", 0.06 * 30.0 * 0.75 * 3.7234)?,
            force_sign: p.finite_or("force_sign", 1.0)?,
            max_rate_rad_s: p.positive_or("max_rate_rad_s", 3.0)?,
            observer_w: p.positive_or("observer_w", 1e3)?,
            observer_v: p.positive_or("observer_v", 1e-8)?,
            initial_estimate_rad: p.number("initial_estimate_rad")?,
        };
        p.finish()?;
        Ok(cfg)
    }
}
