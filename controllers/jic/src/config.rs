//! The `jic` plugin's scene parameters (`[controller.params]`), parsed and checked at create.

use forcelab_sdk::{ControllerError, ParamSpec, Params};
use jic_core::rig::{Design, N_STATES, SEED_ALPHA_HAT_RATE_N_S, SEED_F_D_N, SEED_SIGMA};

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

/// A number > 0 with a default.
const fn positive(
    name: &'static std::ffi::CStr,
    unit: &'static std::ffi::CStr,
    default: f64,
    doc: &'static std::ffi::CStr,
) -> ParamSpec {
    ParamSpec::number(name, unit, default, doc).above(0.0)
}

/// The parameters `jic` accepts (ABI 1.2 declarations; README §10 explains each).
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::numbers(
        c"q_diag",
        c"SI",
        &DEFAULT_Q,
        c"diag(Q) on [x_r, x_s, xd_r, xd_s, x_e, xd_e, z, xi], 8 numbers",
    )
    .at_least(0.0),
    positive(c"r", c"1/N^2", 1.0, c"R of the JLQ cost"),
    positive(
        c"sigma",
        c"1/N",
        SEED_SIGMA,
        c"steepness sigma of phi (Fig. 2)",
    ),
    ParamSpec::number(
        c"alpha_hat_rate_n_s",
        c"N/s",
        SEED_ALPHA_HAT_RATE_N_S,
        c"the frozen alpha-hat rate of the transition rates",
    ),
    ParamSpec::number(c"f_d_n", c"N", SEED_F_D_N, c"desired contact force f_d"),
    ParamSpec::number(c"free_push_n", c"N", 0.0, c"explicit free-mode push f_push"),
    ParamSpec::text(
        c"law",
        c"expected",
        c"expected, weighted or regime (README section 9)",
    ),
    ParamSpec::text(
        c"observer",
        c"full",
        c"full, reduced or differencing (README section 11)",
    ),
    ParamSpec::flag(
        c"bias",
        true,
        c"bias terms (false: no feed-forward k and no push)",
    ),
    positive(
        c"filter_tau_s",
        c"s",
        0.02,
        c"time constant tau_f of the force filter",
    ),
    ParamSpec::number(
        c"threshold_n",
        c"N",
        0.1,
        c"regime threshold nu on the filtered force",
    ),
    ParamSpec::number(
        c"expected_surface_rad",
        c"rad",
        0.0,
        c"beam angle where the controller expects the surface",
    ),
    ParamSpec::number(
        c"initial_estimate_rad",
        c"rad",
        f64::NAN,
        c"the observer's initial beam angle (default: the first measurement)",
    ),
    positive(c"lever_m", c"m", 0.40, c"pivot to contact point L"),
    positive(
        c"servo_gain_nm_per_rad_s",
        c"N*m*s/rad",
        0.06 * 30.0 * 0.75 * 3.7234,
        c"rate-servo torque per rate error K_t*N*eta*K_p",
    ),
    ParamSpec::number(
        c"force_sign",
        c"",
        1.0,
        c"sign of the gauge's wrench[1] that reads a push on the block as positive",
    ),
    positive(c"max_rate_rad_s", c"rad/s", 3.0, c"rate command limit"),
    positive(
        c"observer_w",
        c"(m/s^2)^2*s",
        1e3,
        c"observer process noise on the velocity rows (W)",
    ),
    positive(
        c"observer_v",
        c"m^2*s",
        1e-8,
        c"observer position-measurement noise (V)",
    ),
];

impl Config {
    /// Reads every parameter (declared in [`PARAMS`]); unknown names are an error.
    pub fn from_params(p: &mut Params) -> Result<Self, ControllerError> {
        let mut design = Design::seed();
        design.q_diag = p.get_numbers("q_diag")?.try_into().map_err(|q: Vec<f64>| {
            ControllerError::new(format!(
                "parameter `q_diag` needs {N_STATES} numbers, found {}",
                q.len()
            ))
        })?;
        design.r = p.get_number("r")?;
        design.sigma = p.get_number("sigma")?;
        design.alpha_hat_rate = p.get_number("alpha_hat_rate_n_s")?;
        design.f_d = p.get_number("f_d_n")?;
        design.f_push = p.get_number("free_push_n")?;
        let law = choice(
            "law",
            &p.get_text("law")?,
            &[
                ("expected", Law::Expected),
                ("weighted", Law::Weighted),
                ("regime", Law::Regime),
            ],
        )?;
        let observer = choice(
            "observer",
            &p.get_text("observer")?,
            &[
                ("full", ObserverKind::Full),
                ("reduced", ObserverKind::Reduced),
                ("differencing", ObserverKind::Differencing),
            ],
        )?;
        let bias = p.get_bool("bias")?;
        if !bias {
            design.f_push = 0.0;
        }
        let cfg = Self {
            design,
            law,
            observer,
            bias,
            filter_tau_s: p.get_number("filter_tau_s")?,
            threshold_n: p.get_number("threshold_n")?,
            expected_surface_rad: p.get_number("expected_surface_rad")?,
            lever_m: p.get_number("lever_m")?,
            servo_gain_nm_s_rad: p.get_number("servo_gain_nm_per_rad_s")?,
            force_sign: p.get_number("force_sign")?,
            max_rate_rad_s: p.get_number("max_rate_rad_s")?,
            observer_w: p.get_number("observer_w")?,
            observer_v: p.get_number("observer_v")?,
            initial_estimate_rad: p.get_optional_number("initial_estimate_rad")?,
        };
        p.finish()?;
        Ok(cfg)
    }
}
