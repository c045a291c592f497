//! The scene parameters of `explicit_force`, read and checked at create.

use forcelab_sdk::{ControllerError, Params};
use nalgebra::Vector3;

use crate::law::{ForceGains, ImpactSchedule, Mode};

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
    let v = p.numbers("force_axis")?.unwrap_or(vec![0.0, 0.0, -1.0]);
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
    let gain = p.finite_or("impact_gain", -0.5)?;
    if gain >= 0.0 {
        return Err(ControllerError::new(format!(
            "parameter `impact_gain`: the impact phase uses a negative proportional gain, found {gain}"
        )));
    }
    Ok(ImpactSchedule {
        gain,
        impact_duration_s: p.non_negative_or("impact_duration_s", 0.15)?,
        blend_duration_s: p.non_negative_or("blend_duration_s", 0.15)?,
    })
}

fn force_gains(p: &mut Params) -> Result<ForceGains, ControllerError> {
    Ok(ForceGains {
        kfp: p.non_negative_or("kfp", 0.5)?,
        kfi_1_s: p.non_negative_or("kfi_1_s", 22.5)?,
        kfd_s: p.non_negative_or("kfd_s", 0.0)?,
        kv_n_s_m: p.non_negative_or("kv_n_s_m", 0.0)?,
        impact: impact(p)?,
    })
}

fn position(p: &mut Params) -> Result<PositionGains, ControllerError> {
    Ok(PositionGains {
        kp_n_m: p.non_negative_or("kp_pos_n_m", 20000.0)?,
        kd_n_s_m: p.non_negative_or("kd_pos_n_s_m", 150.0)?,
        kp_nm_rad: p.non_negative_or("kp_rot_nm_rad", 50.0)?,
        kd_nm_s_rad: p.non_negative_or("kd_rot_nm_s_rad", 0.3)?,
    })
}

fn switch(p: &mut Params) -> Result<SwitchConfig, ControllerError> {
    let on_n = p.finite_or("switch_on_n", 2.0)?;
    let off_n = p.finite_or("switch_off_n", 1.0)?;
    if off_n > on_n {
        return Err(ControllerError::new(format!(
            "parameters `switch_off_n` ({off_n}) must be <= `switch_on_n` ({on_n})"
        )));
    }
    Ok(SwitchConfig {
        on_n,
        off_n,
        rate_hz: p.positive_or("switch_rate_hz", 150.0)?,
        bidirectional: p.bool_or("bidirectional", true)?,
    })
}

impl Config {
    /// Reads every parameter (not calling [`Params::finish`]) for a robot of `n` joints.
    pub fn read(p: &mut Params, n: usize) -> Result<Self, ControllerError> {
        let mode = Mode::parse(&p.string_or("mode", "integral")?)?;
        Ok(Self {
            mode,
            force_axis: axis(p)?,
            axis_frame: AxisFrame::parse(&p.string_or("force_axis_frame", "world")?)?,
            force_n: p.finite_or("force_n", 10.0)?,
            gains: force_gains(p)?,
            feedforward: p.bool_or("feedforward", mode.default_feedforward())?,
            filter_a_rad_s: p.positive_or("filter_a_rad_s", 10.0)?,
            position: position(p)?,
            approach_velocity_m_s: p.finite_or("approach_velocity_m_s", 0.002)?,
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
        );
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
        assert!(err("impact_gain", ParamValue::Number(0.5)).contains("negative"));
        assert!(err("switch_off_n", ParamValue::Number(3.0)).contains("<= `switch_on_n`"));
        assert!(
            err("kfp", ParamValue::Number(-1.0)).contains("`kfp`: expected a finite number >= 0")
        );
        assert!(err("velocity_window", ParamValue::Numbers(vec![2.5])).contains("whole"));
        assert!(err("velocity_window", ParamValue::Text("x".into())).contains("or an array"));
        assert!(err("kfpp", ParamValue::Number(1.0)).starts_with("unknown parameter `kfpp`"));
    }
}
