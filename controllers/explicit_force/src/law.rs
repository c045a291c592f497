//! The explicit force law along the force axis: one parametrised update for Volpe & Khosla
//! eq. 1–6 and the impact schedule of Fig. 15.
//!
//! Every mode is the same law with different gains and filtering,
//!
//! `f = w_ff·f_c' + K_fp·e + K_fi·∫e dt + K_fd·ė − K_v·ẋ_m`, with `e = f_c' − f_m'`,
//!
//! where `f_m'` is the measured force, low-pass filtered (`a/(s+a)`) in the modes that filter,
//! and `f_c'` the reference, filtered too in `lowpass2`. [`Mode::gains`] says which terms a mode
//! uses; [`ForceLaw`] holds the state (filters, integral, last error).

use forcelab_sdk::ControllerError;

use crate::filter::LowPass;

/// The explicit force control strategy (scene parameter `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Eq. 1: `f = f_c + K_fp(f_c − f_m) − K_v ẋ_m`.
    Proportional,
    /// Eq. 2: `f = K_fi ∫(f_c − f_m)dt − K_v ẋ_m`, plus `f_c` with feedforward (Fig. 13).
    Integral,
    /// Eq. 3: `f = K_fp(f_c − f_m) + K_fi ∫(f_c − f_m)dt − K_v ẋ_m`.
    Pi,
    /// Eq. 4: `f = f_c + K_fp(f_c − f_m) + K_fd d/dt(f_c − f_m) − K_v ẋ_m`, the derivative by
    /// differencing.
    Pd,
    /// Eq. 5: eq. 4 on the filtered force `a/(s+a)·F_m`.
    PdFiltered,
    /// Eq. 6: `F = K_fi·a/(s(s+a))·(F_c − F_m) − K_v s X_m`, i.e. integral control of the
    /// low-pass filtered error (the paper's `K_fp` of eq. 6 is `K_fi·a` here).
    Lowpass2,
    /// Fig. 15: negative-gain proportional control for `impact_duration_s` after the impact,
    /// a linear blend over `blend_duration_s`, then integral control (eq. 2).
    Impact,
}

impl Mode {
    /// The names accepted by the `mode` parameter, in the order of the paper.
    pub const NAMES: [&'static str; 7] = [
        "proportional",
        "integral",
        "pi",
        "pd",
        "pd_filtered",
        "lowpass2",
        "impact",
    ];

    /// The mode named `name` (one of [`Mode::NAMES`]).
    pub fn parse(name: &str) -> Result<Self, ControllerError> {
        Ok(match name {
            "proportional" => Self::Proportional,
            "integral" => Self::Integral,
            "pi" => Self::Pi,
            "pd" => Self::Pd,
            "pd_filtered" => Self::PdFiltered,
            "lowpass2" => Self::Lowpass2,
            "impact" => Self::Impact,
            other => {
                return Err(ControllerError::new(format!(
                    "parameter `mode`: unknown mode `{other}`; expected one of {}",
                    Self::NAMES.join(", ")
                )))
            }
        })
    }

    /// Whether the equation adds the reference force `f_c` by itself (eq. 1, 4, 5 do; eq. 2,
    /// 3, 6 do not): the default of the `feedforward` parameter.
    pub fn default_feedforward(self) -> bool {
        matches!(self, Self::Proportional | Self::Pd | Self::PdFiltered)
    }

    /// Which signals pass through the low-pass filter `a/(s+a)`.
    pub fn filtering(self) -> Filtering {
        match self {
            Self::PdFiltered => Filtering::Measured,
            Self::Lowpass2 => Filtering::Error,
            _ => Filtering::None,
        }
    }

    /// The gains of this mode `t_force_s` seconds after force control began.
    pub fn gains(self, k: &ForceGains, feedforward: bool, t_force_s: f64) -> Gains {
        let ff = if feedforward { 1.0 } else { 0.0 };
        let zero = Gains {
            feedforward: ff,
            ..Gains::default()
        };
        match self {
            Self::Proportional => Gains { kp: k.kfp, ..zero },
            Self::Integral | Self::Lowpass2 => Gains {
                ki: k.kfi_1_s,
                integrate: true,
                ..zero
            },
            Self::Pi => Gains {
                kp: k.kfp,
                ki: k.kfi_1_s,
                integrate: true,
                ..zero
            },
            Self::Pd | Self::PdFiltered => Gains {
                kp: k.kfp,
                kd: k.kfd_s,
                ..zero
            },
            Self::Impact => k.impact.gains(k, ff, t_force_s),
        }
    }
}

/// Which signals the mode filters with `a/(s+a)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Filtering {
    /// No filter: `Filter_Forc = MezForc`.
    None,
    /// The measured force (eq. 5).
    Measured,
    /// The error `F_c − F_m` (eq. 6), as the filtered reference minus the filtered force.
    Error,
}

/// The impact schedule of Fig. 15.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactSchedule {
    /// Proportional gain during the impact phase, < 0 (dimensionless).
    pub gain: f64,
    /// Length of the negative-gain phase after the impact, s (0.15).
    pub impact_duration_s: f64,
    /// Length of the linear blend to integral control, s (0.15).
    pub blend_duration_s: f64,
}

impl ImpactSchedule {
    /// Weight of integral control `t_s` after the impact: 0 during the impact phase, rising
    /// linearly to 1 over the blend, 1 afterwards.
    pub fn blend(&self, t_s: f64) -> f64 {
        let t = t_s - self.impact_duration_s;
        if t < 0.0 {
            0.0
        } else if self.blend_duration_s <= 0.0 || t >= self.blend_duration_s {
            1.0
        } else {
            t / self.blend_duration_s
        }
    }

    /// Gains blended between eq. 1 with `gain` (with `f_c`) and eq. 2 (`w_ff` ∈ {0, 1}):
    /// `(1 − λ)·f_impact + λ·f_integral` is the law with `K_fp = (1 − λ)·gain`,
    /// `K_fi = λ·K_fi` and `w_ff = (1 − λ) + λ·w_ff`. The integral starts with the blend.
    fn gains(&self, k: &ForceGains, ff: f64, t_s: f64) -> Gains {
        let lambda = self.blend(t_s);
        Gains {
            feedforward: (1.0 - lambda) + lambda * ff,
            kp: (1.0 - lambda) * self.gain,
            ki: lambda * k.kfi_1_s,
            kd: 0.0,
            integrate: t_s >= self.impact_duration_s,
        }
    }
}

/// The scene's force gains (dimensionless where the paper's are).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceGains {
    /// `K_fp`, proportional force gain (dimensionless).
    pub kfp: f64,
    /// `K_fi`, integral force gain, 1/s.
    pub kfi_1_s: f64,
    /// `K_fd`, derivative force gain, s.
    pub kfd_s: f64,
    /// `K_v`, active damping along the force axis, N·s/m.
    pub kv_n_s_m: f64,
    /// The impact schedule (mode `impact`).
    pub impact: ImpactSchedule,
}

/// The gains of the law at one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Gains {
    /// Weight of the reference force `f_c` in the command (0 or 1, between in a blend).
    pub feedforward: f64,
    /// `K_fp` (dimensionless).
    pub kp: f64,
    /// `K_fi`, 1/s.
    pub ki: f64,
    /// `K_fd`, s.
    pub kd: f64,
    /// Whether the integral `∫e dt` accumulates this tick.
    pub integrate: bool,
}

/// What the law measured at one tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// The reference as the law uses it, `f_c'` (filtered in `lowpass2`), N.
    pub reference_n: f64,
    /// The measured force as the law uses it, `f_m'` (`Filter_Forc`), N.
    pub filtered_n: f64,
    /// Its derivative by differencing, N/s (`Fdot`).
    pub fdot_n_s: f64,
    /// The error `e = f_c' − f_m'`, N.
    pub error_n: f64,
    /// `ė` by differencing, N/s.
    pub error_rate_n_s: f64,
}

/// State of the force law: filters, integral of the error, last samples.
#[derive(Debug, Clone)]
pub struct ForceLaw {
    period_s: f64,
    filtering: Filtering,
    measured_filter: LowPass,
    reference_filter: LowPass,
    integral_n_s: f64,
    last: Option<(f64, f64)>,
}

impl ForceLaw {
    /// A law with this filtering, filter corner `a_rad_s` and control period.
    pub fn new(filtering: Filtering, a_rad_s: f64, period_s: f64) -> Self {
        Self {
            period_s,
            filtering,
            measured_filter: LowPass::new(a_rad_s, period_s),
            reference_filter: LowPass::new(a_rad_s, period_s),
            integral_n_s: 0.0,
            last: None,
        }
    }

    /// Filters and differences the signals of this tick (every tick, in both hybrid modes).
    pub fn measure(&mut self, f_c: f64, f_m: f64) -> Measured {
        let (reference_n, filtered_n) = match self.filtering {
            Filtering::None => (f_c, f_m),
            Filtering::Measured => (f_c, self.measured_filter.update(f_m)),
            Filtering::Error => (
                self.reference_filter.update(f_c),
                self.measured_filter.update(f_m),
            ),
        };
        let error_n = reference_n - filtered_n;
        let (last_filtered, last_error) = self.last.unwrap_or((filtered_n, error_n));
        self.last = Some((filtered_n, error_n));
        Measured {
            reference_n,
            filtered_n,
            fdot_n_s: (filtered_n - last_filtered) / self.period_s,
            error_n,
            error_rate_n_s: (error_n - last_error) / self.period_s,
        }
    }

    /// The force command along the axis, N, from this tick's measurement, the raw reference
    /// `f_c` (feedforward), the Cartesian velocity along the axis `ẋ_m` (m/s) and `K_v`.
    ///
    /// The integral uses the rectangle rule `∫e += e·T` (exact for the error held over the
    /// period), updated before use so that the command reacts to this tick's error.
    pub fn command(&mut self, g: &Gains, m: &Measured, f_c: f64, xdot_m_s: f64, kv: f64) -> f64 {
        if g.integrate {
            self.integral_n_s += m.error_n * self.period_s;
        }
        let reference = match self.filtering {
            Filtering::Error => m.reference_n,
            _ => f_c,
        };
        g.feedforward * reference
            + g.kp * m.error_n
            + g.ki * self.integral_n_s
            + g.kd * m.error_rate_n_s
            - kv * xdot_m_s
    }

    /// A bumpless change of the integral gain from `old_ki` to `new_ki` (1/s): the integral is
    /// rescaled so that the integral term `K_fi·∫e dt` is the same at the change (from
    /// `old_ki = 0` it starts at zero, the term having been zero; to `new_ki = 0` it is kept
    /// for a later change back).
    pub fn change_integral_gain(&mut self, old_ki: f64, new_ki: f64) {
        if old_ki == 0.0 {
            self.integral_n_s = 0.0;
        } else if new_ki != 0.0 {
            self.integral_n_s *= old_ki / new_ki;
        }
    }

    /// Starts force control afresh: the integral back to zero (filters keep running).
    pub fn restart(&mut self) {
        self.integral_n_s = 0.0;
    }

    /// Back to the just-created state.
    pub fn reset(&mut self) {
        self.measured_filter.reset();
        self.reference_filter.reset();
        self.integral_n_s = 0.0;
        self.last = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: f64 = 0.01;

    fn gains() -> ForceGains {
        ForceGains {
            kfp: 0.5,
            kfi_1_s: 20.0,
            kfd_s: 0.01,
            kv_n_s_m: 10.0,
            impact: ImpactSchedule {
                gain: -0.5,
                impact_duration_s: 0.15,
                blend_duration_s: 0.15,
            },
        }
    }

    /// The command of `mode` after the measured forces `f_m` at a constant `f_c = 10 N` and
    /// `ẋ_m = 0.01 m/s`.
    fn run(mode: Mode, feedforward: bool, f_m: &[f64]) -> f64 {
        let k = gains();
        let mut law = ForceLaw::new(mode.filtering(), 10.0, T);
        let mut f = 0.0;
        for (i, &fm) in f_m.iter().enumerate() {
            let m = law.measure(10.0, fm);
            let g = mode.gains(&k, feedforward, i as f64 * T);
            f = law.command(&g, &m, 10.0, 0.01, k.kv_n_s_m);
        }
        f
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn eq_1_to_4_give_the_paper_outputs() {
        // Eq. 1: 10 + 0.5·(10 − 6) − 10·0.01.
        assert!(close(run(Mode::Proportional, true, &[6.0]), 12.0 - 0.1));
        // Eq. 2: ∫e over 3 ticks of 4 N = 0.12 N·s, times 20; with feedforward + 10.
        assert!(close(run(Mode::Integral, false, &[6.0; 3]), 2.4 - 0.1));
        assert!(close(run(Mode::Integral, true, &[6.0; 3]), 12.4 - 0.1));
        // Eq. 3: 0.5·4 + 20·0.12 − 0.1.
        assert!(close(run(Mode::Pi, false, &[6.0; 3]), 2.0 + 2.4 - 0.1));
        // Eq. 4: e goes 5 → 4 N in 0.01 s: ė = −100 N/s, K_fd ė = −1 N.
        assert!(close(
            run(Mode::Pd, true, &[5.0, 6.0]),
            10.0 + 2.0 - 1.0 - 0.1
        ));
    }

    #[test]
    fn eq_5_filters_the_force_and_eq_6_the_error() {
        // A steady force passes the filter unchanged (first sample initialises).
        assert!(close(run(Mode::PdFiltered, true, &[6.0; 5]), 12.0 - 0.1));
        let mut law = ForceLaw::new(Filtering::Measured, 10.0, T);
        law.measure(10.0, 0.0);
        let m = law.measure(10.0, 6.0);
        let alpha = (-10.0 * T).exp();
        assert!(close(m.filtered_n, (1.0 - alpha) * 6.0));
        assert!(close(m.fdot_n_s, (1.0 - alpha) * 6.0 / T));
        assert!(close(m.error_n, 10.0 - (1.0 - alpha) * 6.0));
        // Eq. 6 integrates the filtered error: with steady signals, the plain integral.
        assert!(close(run(Mode::Lowpass2, false, &[6.0; 3]), 2.4 - 0.1));
    }

    #[test]
    fn impact_schedule_goes_negative_gain_then_blend_then_integral() {
        let k = gains();
        let g = |t| Mode::Impact.gains(&k, true, t);
        let (early, mid, late) = (g(0.1), g(0.225), g(0.4));
        assert_eq!(
            early,
            Gains {
                feedforward: 1.0,
                kp: -0.5,
                ki: 0.0,
                kd: 0.0,
                integrate: false
            }
        );
        assert!(close(mid.kp, -0.25) && close(mid.ki, 10.0) && mid.integrate);
        assert!(close(late.kp, 0.0) && close(late.ki, 20.0) && close(late.feedforward, 1.0));
        // Without feedforward the reference fades out over the blend.
        assert!(close(Mode::Impact.gains(&k, false, 0.225).feedforward, 0.5));
        // During the impact the robot pushes back harder than f_c: f = 10 − 0.5·(10 − 30).
        assert!(close(run(Mode::Impact, true, &[30.0]), 20.0 - 0.1));
    }

    #[test]
    fn restart_clears_the_integral_only() {
        let k = gains();
        let mut law = ForceLaw::new(Filtering::None, 10.0, T);
        let g = Mode::Integral.gains(&k, false, 0.0);
        let m = law.measure(10.0, 0.0);
        assert!(close(law.command(&g, &m, 10.0, 0.0, 0.0), 20.0 * 0.1));
        law.restart();
        let m = law.measure(10.0, 10.0);
        assert!(close(law.command(&g, &m, 10.0, 0.0, 0.0), 0.0));
        assert!(close(m.fdot_n_s, 1000.0));
    }

    #[test]
    fn an_integral_gain_change_is_bumpless() {
        let mut k = gains();
        let mut law = ForceLaw::new(Filtering::None, 10.0, T);
        let g = Mode::Integral.gains(&k, false, 0.0);
        let m = law.measure(10.0, 0.0);
        let before = law.command(&g, &m, 10.0, 0.0, 0.0);
        // Doubling K_fi halves the integral: the next tick with zero error commands the same.
        law.change_integral_gain(k.kfi_1_s, 2.0 * k.kfi_1_s);
        k.kfi_1_s *= 2.0;
        let g = Mode::Integral.gains(&k, false, 0.0);
        let m = law.measure(10.0, 10.0);
        assert!(close(law.command(&g, &m, 10.0, 0.0, 0.0), before));
        // From zero the integral starts afresh.
        law.change_integral_gain(0.0, 5.0);
        let m = law.measure(10.0, 10.0);
        assert!(close(law.command(&g, &m, 10.0, 0.0, 0.0), 0.0));
    }

    #[test]
    fn unknown_mode_lists_the_known_ones() {
        let err = Mode::parse("pid").map_err(|e| e.to_string());
        assert_eq!(
            err,
            Err("parameter `mode`: unknown mode `pid`; expected one of proportional, integral, pi, pd, pd_filtered, lowpass2, impact".into())
        );
        for name in Mode::NAMES {
            assert!(Mode::parse(name).is_ok());
        }
    }
}
