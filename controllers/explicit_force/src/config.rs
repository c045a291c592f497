//! The scene parameters of `explicit_force`, read and checked at create.

use forcelab_sdk::{ControllerError, ParamSpec, ParamValue, Params};
use nalgebra::Vector3;
use task_space::settings::VELOCITY_WINDOW;

use crate::law::{ForceGains, ImpactSchedule, Mode};

/// A number ≥ 0 with a default.
const fn non_negative(
    name: &'static std::ffi::CStr,
    unit: &'static std::ffi::CStr,
    default: f64,
    doc: &'static std::ffi::CStr,
) -> ParamSpec {
    ParamSpec::number(name, unit, default, doc).at_least(0.0)
}

/// The parameters `explicit_force` accepts (ABI 1.2 declarations).
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::text(
        c"mode",
        c"integral",
        c"proportional, integral, pi, pd, pd_filtered, lowpass2 or impact",
    ),
    ParamSpec::numbers(
        c"force_axis",
        c"",
        &[0.0, 0.0, -1.0],
        c"force direction, 3 numbers (normalised, non-zero), in force_axis_frame",
    ),
    ParamSpec::text(
        c"force_axis_frame",
        c"world",
        c"frame of force_axis: world, or tool (turns with robot.tool_link)",
    ),
    ParamSpec::number(
        c"force_n",
        c"N",
        10.0,
        c"reference force when the scene has no force_n reference channel",
    ),
    non_negative(c"kfp", c"", 0.5, c"K_fp, proportional force gain"),
    non_negative(c"kfi_1_s", c"1/s", 22.5, c"K_fi, integral force gain"),
    non_negative(c"kfd_s", c"s", 0.0, c"K_fd, derivative force gain"),
    non_negative(
        c"kv_n_s_m",
        c"N*s/m",
        0.0,
        c"K_v, active damping along the axis in force control",
    ),
    ParamSpec::optional_flag(
        c"feedforward",
        c"add f_c (default: true for proportional, pd, pd_filtered; false otherwise)",
    ),
    ParamSpec::number(
        c"filter_a_rad_s",
        c"rad/s",
        10.0,
        c"a of the filter a/(s+a)",
    )
    .above(0.0),
    ParamSpec::number(c"impact_gain", c"", -0.5, c"K_fp of the impact phase (< 0)").below(0.0),
    non_negative(
        c"impact_duration_s",
        c"s",
        0.15,
        c"negative-gain impact phase",
    ),
    non_negative(
        c"blend_duration_s",
        c"s",
        0.15,
        c"blend to integral control",
    ),
    non_negative(
        c"kp_pos_n_m",
        c"N/m",
        20000.0,
        c"eq. 25 stiffness, translation",
    ),
    non_negative(
        c"kd_pos_n_s_m",
        c"N*s/m",
        150.0,
        c"eq. 25 damping, translation",
    ),
    non_negative(
        c"kp_rot_nm_rad",
        c"N*m/rad",
        50.0,
        c"eq. 25 stiffness, rotation",
    ),
    non_negative(
        c"kd_rot_nm_s_rad",
        c"N*m*s/rad",
        0.3,
        c"eq. 25 damping, rotation",
    ),
    ParamSpec::number(
        c"approach_velocity_m_s",
        c"m/s",
        0.002,
        c"approach speed along the axis in position mode (may be 0 or negative)",
    ),
    ParamSpec::number(
        c"switch_on_n",
        c"N",
        2.0,
        c"enter force control above this force",
    ),
    ParamSpec::number(
        c"switch_off_n",
        c"N",
        1.0,
        c"leave force control below this force (<= switch_on_n)",
    ),
    ParamSpec::number(
        c"switch_rate_hz",
        c"Hz",
        150.0,
        c"rate of the hybrid switch",
    )
    .above(0.0),
    ParamSpec::flag(
        c"bidirectional",
        true,
        c"leave force control below switch_off_n",
    ),
    VELOCITY_WINDOW,
];

/// Gains of the first-order impedance (Cartesian PD, eq. 25) on the position-controlled
/// directions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionGains {
    /// Translational stiffness K_p, N/m.
    pub kp_n_m: f64,
    /// Translational damping K_v, N·s/m.
    pub kd_n_s_m: f64,
    /// Rotational stiffness, N·m/rad.
    pub kp_nm_rad: f64,
    /// Rotational damping, N·m·s/rad.
    pub kd_nm_s_rad: f64,
}

/// The hybrid switch settings (§6.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SwitchConfig {
    /// Threshold to enter force control, N (2).
    pub on_n: f64,
    /// Threshold to leave it, N (1); only when `bidirectional`.
    pub off_n: f64,
    /// Rate the switch is evaluated at, Hz (150).
    pub rate_hz: f64,
    /// Whether force control is left again below `off_n` (true).
    pub bidirectional: bool,
}

/// The frame `force_axis` is written in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AxisFrame {
    /// The world frame: a fixed axis (the default).
    World,
    /// The frame of `robot.tool_link`: the axis turns with the tool, measured at q every tick
    /// (the compliance frame of hybrid control riding on the tool; for a robot that cannot
    /// translate straight, such as a one-joint beam whose tip moves on an arc).
    Tool,
}

impl AxisFrame {
    /// The frame named by `force_axis_frame` (`"world"` or `"tool"`).
    fn parse(name: &str) -> Result<Self, ControllerError> {
        match name {
            "world" => Ok(Self::World),
            "tool" => Ok(Self::Tool),
            other => Err(ControllerError::new(format!(
                "parameter `force_axis_frame`: unknown frame `{other}`; expected world or tool"
            ))),
        }
    }
}

/// Everything `explicit_force` reads from `[controller.params]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// The force control strategy.
    pub mode: Mode,
    /// Unit force direction in `axis_frame` (pushing along it is positive).
    pub force_axis: Vector3<f64>,
    /// The frame of `force_axis`.
    pub axis_frame: AxisFrame,
    /// Reference force when the scene has no `force_n` reference channel, N.
    pub force_n: f64,
    /// Force gains and the impact schedule.
    pub gains: ForceGains,
    /// Whether the reference force is fed forward.
    pub feedforward: bool,
    /// Corner of the `a/(s+a)` filter, rad/s.
    pub filter_a_rad_s: f64,
    /// Cartesian PD gains of the position-controlled directions.
    pub position: PositionGains,
    /// Approach speed along the force axis in position mode, m/s.
    pub approach_velocity_m_s: f64,
    /// The hybrid switch.
    pub switch: SwitchConfig,
    /// n of eq. 27 per joint, for the plugin's own velocity estimate.
    pub velocity_window: Vec<usize>,
}

fn axis(p: &mut Params) -> Result<Vector3<f64>, ControllerError> {
    let v = p.get_numbers("force_axis")?;
    let bad = |why: &str| ControllerError::new(format!("parameter `force_axis`: {why}"));
    let [x, y, z] = v[..] else {
        return Err(bad(&format!("expected 3 numbers, found {}", v.len())));
    };
    let a = Vector3::new(x, y, z);
    let norm = a.norm();
    if norm.is_finite() && norm > 1e-9 {
        Ok(a / norm)
    } else {
        Err(bad("must be a finite, non-zero vector"))
    }
}

fn impact(p: &mut Params) -> Result<ImpactSchedule, ControllerError> {
    Ok(ImpactSchedule {
        gain: p.get_number("impact_gain")?,
        impact_duration_s: p.get_number("impact_duration_s")?,
        blend_duration_s: p.get_number("blend_duration_s")?,
    })
}

fn force_gains(p: &mut Params) -> Result<ForceGains, ControllerError> {
    Ok(ForceGains {
        kfp: p.get_number("kfp")?,
        kfi_1_s: p.get_number("kfi_1_s")?,
        kfd_s: p.get_number("kfd_s")?,
        kv_n_s_m: p.get_number("kv_n_s_m")?,
        impact: impact(p)?,
    })
}

fn position(p: &mut Params) -> Result<PositionGains, ControllerError> {
    Ok(PositionGains {
        kp_n_m: p.get_number("kp_pos_n_m")?,
        kd_n_s_m: p.get_number("kd_pos_n_s_m")?,
        kp_nm_rad: p.get_number("kp_rot_nm_rad")?,
        kd_nm_s_rad: p.get_number("kd_rot_nm_s_rad")?,
    })
}

fn switch(p: &mut Params) -> Result<SwitchConfig, ControllerError> {
    let on_n = p.get_number("switch_on_n")?;
    let off_n = p.get_number("switch_off_n")?;
    if off_n > on_n {
        return Err(ControllerError::new(format!(
            "parameters `switch_off_n` ({off_n}) must be <= `switch_on_n` ({on_n})"
        )));
    }
    Ok(SwitchConfig {
        on_n,
        off_n,
        rate_hz: p.get_number("switch_rate_hz")?,
        bidirectional: p.get_bool("bidirectional")?,
    })
}

impl Config {
    /// The field behind a parameter that may change during a run (the gains and the reference
    /// force, which the law reads every tick); `None` for one fixed at create (the mode, the
    /// axis, the filter, the switch, the windows: they shape what create built).
    fn tunable(&mut self, name: &str) -> Option<&mut f64> {
        let g = &mut self.gains;
        let p = &mut self.position;
        Some(match name {
            "kfp" => &mut g.kfp,
            "kfi_1_s" => &mut g.kfi_1_s,
            "kfd_s" => &mut g.kfd_s,
            "kv_n_s_m" => &mut g.kv_n_s_m,
            "impact_gain" => &mut g.impact.gain,
            "force_n" => &mut self.force_n,
            "kp_pos_n_m" => &mut p.kp_n_m,
            "kd_pos_n_s_m" => &mut p.kd_n_s_m,
            "kp_rot_nm_rad" => &mut p.kp_nm_rad,
            "kd_rot_nm_s_rad" => &mut p.kd_nm_s_rad,
            _ => return None,
        })
    }

    /// Sets parameter `name` to `value` during a run (ABI 1.3 `set_param`; the host has
    /// checked it against [`PARAMS`]); only the gains and `force_n` may change.
    pub fn set(&mut self, name: &str, value: &ParamValue) -> Result<(), ControllerError> {
        let Some(field) = self.tunable(name) else {
            return Err(ControllerError::new(format!(
                "parameter `{name}` is fixed at create; during a run only the gains \
                 (kfp, kfi_1_s, kfd_s, kv_n_s_m, impact_gain, kp_pos_n_m, kd_pos_n_s_m, \
                 kp_rot_nm_rad, kd_rot_nm_s_rad) and force_n may change"
            )));
        };
        match value {
            ParamValue::Number(v) => {
                *field = *v;
                Ok(())
            }
            other => Err(ControllerError::new(format!(
                "parameter `{name}`: expected a number, found {}",
                other.describe()
            ))),
        }
    }

    /// Reads every parameter (not calling [`Params::finish`]) for a robot of `n` joints.
    pub fn read(p: &mut Params, n: usize) -> Result<Self, ControllerError> {
        let mode = Mode::parse(&p.get_text("mode")?)?;
        let feedforward = p.get_optional_bool("feedforward")?;
        Ok(Self {
            mode,
            force_axis: axis(p)?,
            axis_frame: AxisFrame::parse(&p.get_text("force_axis_frame")?)?,
            force_n: p.get_number("force_n")?,
            gains: force_gains(p)?,
            feedforward: feedforward.unwrap_or(mode.default_feedforward()),
            filter_a_rad_s: p.get_number("filter_a_rad_s")?,
            position: position(p)?,
            approach_velocity_m_s: p.get_number("approach_velocity_m_s")?,
            switch: switch(p)?,
            velocity_window: task_space::settings::windows(p, n)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use forcelab_sdk::ParamValue;

    use super::*;

    fn read(values: Vec<(&str, ParamValue)>) -> Result<Config, String> {
        let mut p = Params::new(
            "explicit_force",
            values.into_iter().map(|(k, v)| (k.to_owned(), v)),
        )
        .with_specs(PARAMS);
        Config::read(&mut p, 7)
            .and_then(|c| p.finish().map(|()| c))
            .map_err(|e| e.to_string())
    }

    #[test]
    fn defaults_follow_the_paper() {
        let c = read(vec![]).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.mode, Mode::Integral);
        assert_eq!(c.force_axis, Vector3::new(0.0, 0.0, -1.0));
        assert_eq!(c.axis_frame, AxisFrame::World);
        assert_eq!(
            (c.switch.on_n, c.switch.off_n, c.switch.rate_hz),
            (2.0, 1.0, 150.0)
        );
        assert!(c.switch.bidirectional && !c.feedforward);
        // [5,5,5,3,3,3] extended with its last value to 7 joints.
        assert_eq!(c.velocity_window, vec![5, 5, 5, 3, 3, 3, 3]);
    }

    #[test]
    fn axis_is_normalised_and_windows_broadcast() {
        let c = read(vec![
            ("force_axis", ParamValue::Numbers(vec![0.0, 2.0, 0.0])),
            ("velocity_window", ParamValue::Number(3.0)),
            ("mode", ParamValue::Text("proportional".into())),
            ("force_axis_frame", ParamValue::Text("tool".into())),
        ])
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(c.force_axis, Vector3::new(0.0, 1.0, 0.0));
        assert_eq!(c.axis_frame, AxisFrame::Tool);
        assert_eq!(c.velocity_window, vec![3; 7]);
        assert!(c.feedforward);
    }

    #[test]
    fn rejects_bad_values_with_their_name() {
        let err = |k: &str, v| read(vec![(k, v)]).err().unwrap_or_default();
        assert!(err("force_axis", ParamValue::Numbers(vec![0.0; 3])).contains("non-zero"));
        assert!(err("force_axis", ParamValue::Numbers(vec![1.0])).contains("3 numbers"));
        assert!(err("force_axis_frame", ParamValue::Text("base".into())).contains("world or tool"));
        assert!(err("impact_gain", ParamValue::Number(0.5)).contains("expected a value < 0"));
        assert!(err("switch_off_n", ParamValue::Number(3.0)).contains("<= `switch_on_n`"));
        assert!(err("kfp", ParamValue::Number(-1.0)).contains("`kfp`: expected a value >= 0"));
        assert!(err("velocity_window", ParamValue::Numbers(vec![2.5])).contains("whole"));
        assert!(err("velocity_window", ParamValue::Text("x".into())).contains("or an array"));
        assert!(err("feedforward", ParamValue::Number(1.0)).contains("expected a boolean"));
        assert!(err("kfpp", ParamValue::Number(1.0)).starts_with("unknown parameter `kfpp`"));
    }
}
