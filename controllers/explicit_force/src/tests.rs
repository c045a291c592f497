//! The controller driven through `StepInput`/`StepOutput` on a fake model: a 6-joint robot
//! whose tool position is q[0..3] and whose orientation is q[3..6] (rotation vector) after a
//! base rotation that points the tool's x axis down (−z world), with J = I and g = (0,0,3,0,0,0).

use forcelab_sdk::{ParamValue, Params, RobotInfo};
use nalgebra::{Rotation3, Vector3};

use super::*;
use crate::cartesian::Services;

const T: f64 = 0.01;

struct Fake;

impl Services for Fake {
    fn link_pose(&self, q: &[f64], _: usize) -> Result<[f64; 16], ControllerError> {
        let down = Rotation3::from_axis_angle(&Vector3::y_axis(), std::f64::consts::FRAC_PI_2);
        let r = Rotation3::from_scaled_axis(Vector3::new(q[3], q[4], q[5])) * down;
        let mut m = [0.0; 16];
        for c in 0..3 {
            for row in 0..3 {
                m[4 * c + row] = r[(row, c)];
            }
            m[12 + c] = q[c];
        }
        m[15] = 1.0;
        Ok(m)
    }
    fn jacobian(&self, _: &[f64], _: usize, out: &mut [f64]) -> Result<(), ControllerError> {
        out.fill(0.0);
        for j in 0..6 {
            out[7 * j] = 1.0;
        }
        Ok(())
    }
    fn gravity(&self, _: &[f64], out: &mut [f64]) -> Result<(), ControllerError> {
        out.copy_from_slice(&[0.0, 0.0, 3.0, 0.0, 0.0, 0.0]);
        Ok(())
    }
    fn jdot_qdot(&self, _: &[f64], _: &[f64], _: usize) -> Result<[f64; 6], ControllerError> {
        Ok([0.0; 6])
    }
    fn inverse_dynamics(
        &self,
        _: &[f64],
        _: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ControllerError> {
        out.copy_from_slice(qdd);
        Ok(())
    }
}

fn params(values: &[(&str, ParamValue)]) -> Params {
    Params::new(
        "explicit_force",
        values.iter().map(|(k, v)| ((*k).to_owned(), v.clone())),
    )
    .with_specs(crate::config::PARAMS)
}

fn core(values: &[(&str, ParamValue)], refs: &[&str]) -> Core {
    let mut base = vec![
        ("mode", ParamValue::Text("proportional".into())),
        ("kp_pos_n_m", ParamValue::Number(1000.0)),
        ("kd_pos_n_s_m", ParamValue::Number(100.0)),
        ("approach_velocity_m_s", ParamValue::Number(0.01)),
    ];
    base.retain(|(k, _)| values.iter().all(|(v, _)| v != k));
    base.extend(values.iter().cloned());
    let mut p = params(&base);
    let cfg = Config::read(&mut p, 6).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(p.finish(), Ok(()));
    let names: Vec<String> = refs.iter().map(|s| (*s).to_owned()).collect();
    let links = Links { tool: 0, sensor: 0 };
    Core::new(cfg, 6, T, links, References::find(&names))
}

const Q: [f64; 6] = [0.5, 0.0, 0.2, 0.0, 0.0, 0.0];

/// One tick: (torques, channels).
fn tick(
    c: &mut Core,
    k: u64,
    q: &[f64; 6],
    fx_n: Option<f64>,
    refs: &[f64],
    qd: Option<&[f64]>,
) -> ([f64; 6], [f64; 8]) {
    let wrench = fx_n.map(|f| [f, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let input =
        StepInput::new(k, k as f64 * T, q, wrench.as_ref(), refs).with_sensing(qd, 0.0, None);
    let (mut tau, mut ch) = ([0.0; 6], [0.0; 8]);
    let status = c.step(&Fake, &input, &mut StepOutput::new(&mut tau, &mut ch));
    assert_eq!(status, Ok(StepStatus::Ok));
    (tau, ch)
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9)
}

#[test]
fn position_mode_holds_the_pose_and_approaches_along_the_axis() {
    let mut c = core(&[], &[]);
    // Tick 0: on the setpoint, commanded velocity 0.01 m/s down: K_v Δẋ = −1 N along z.
    let (tau, ch) = tick(&mut c, 0, &Q, None, &[], None);
    assert!(
        close(&tau, &[0.0, 0.0, -1.0 + 3.0, 0.0, 0.0, 0.0]),
        "{tau:?}"
    );
    assert!(
        close(&ch, &[10.0, 0.0, 0.0, 0.0, 0.0, -0.2, 0.0, 1.0]),
        "{ch:?}"
    );
    // Tick 1: the setpoint is 0.1 mm lower: 1000·1e-4 more.
    let (tau, _) = tick(&mut c, 1, &Q, None, &[], None);
    assert!(
        close(&tau, &[0.0, 0.0, -1.1 + 3.0, 0.0, 0.0, 0.0]),
        "{tau:?}"
    );
}

#[test]
fn force_above_the_threshold_switches_to_eq_1() {
    let mut c = core(&[], &[]);
    // 5 N along the sensor's x = pushing down: f_m = 5 > 2 N.
    let (tau, ch) = tick(&mut c, 0, &Q, Some(5.0), &[], None);
    // f = 10 + 0.5·(10 − 5) = 12.5 N down.
    assert!(
        close(&tau, &[0.0, 0.0, -12.5 + 3.0, 0.0, 0.0, 0.0]),
        "{tau:?}"
    );
    assert!(
        close(&ch, &[10.0, 5.0, 5.0, 0.0, 0.0, -0.2, 1.0, 12.5]),
        "{ch:?}"
    );
    // The other directions stay position controlled: 1 cm off in x pulls back with 10 N.
    let q = [0.51, 0.0, 0.2, 0.0, 0.0, 0.0];
    let (tau, _) = tick(&mut c, 1, &q, Some(5.0), &[], Some(&[0.0; 6]));
    assert!(
        close(&tau, &[-10.0, 0.0, -12.5 + 3.0, 0.0, 0.0, 0.0]),
        "{tau:?}"
    );
}

#[test]
fn follows_the_force_reference_and_damps_with_the_host_velocity() {
    let mut c = core(&[("kv_n_s_m", ParamValue::Number(10.0))], &["x", "force_n"]);
    let qd = [0.0, 0.0, -0.1, 0.0, 0.0, 0.0]; // moving down at 0.1 m/s
    let (tau, ch) = tick(&mut c, 0, &Q, Some(5.0), &[0.0, 20.0], Some(&qd));
    // f = 20 + 0.5·(20 − 5) − 10·0.1 = 26.5 N.
    assert!((tau[2] - (-26.5 + 3.0)).abs() < 1e-9, "{tau:?}");
    assert!(close(&[ch[0], ch[4], ch[7]], &[20.0, 0.1, 26.5]), "{ch:?}");
}

#[test]
fn contact_loss_reverts_to_position_mode_where_the_tool_is() {
    let mut c = core(&[], &[]);
    tick(&mut c, 0, &Q, Some(5.0), &[], None);
    let q = [0.5, 0.0, 0.195, 0.0, 0.0, 0.0];
    let (tau, ch) = tick(&mut c, 1, &q, Some(0.0), &[], None);
    assert_eq!(ch[6], 0.0);
    // The setpoint restarts at the measured height: only the approach velocity term, plus the
    // damping of the 5 mm the tool moved in one tick (own eq. 27 estimate, warm-up k = 1).
    assert!(
        (tau[2] - (3.0 + 100.0 * (-0.01 + 0.5))).abs() < 1e-9,
        "{tau:?}"
    );
}

#[test]
fn unidirectional_stays_in_force_control_off_the_surface() {
    let mut c = core(&[("bidirectional", ParamValue::Bool(false))], &[]);
    tick(&mut c, 0, &Q, Some(5.0), &[], None);
    let (tau, ch) = tick(&mut c, 1, &Q, Some(0.0), &[], None);
    assert_eq!(ch[6], 1.0);
    assert!((tau[2] - (-15.0 + 3.0)).abs() < 1e-9, "{tau:?}"); // 10 + 0.5·10
}

#[test]
fn impact_mode_pushes_back_then_hands_over_to_integral_control() {
    let mut c = core(
        &[
            ("mode", ParamValue::Text("impact".into())),
            ("impact_gain", ParamValue::Number(-1.0)),
            ("impact_duration_s", ParamValue::Number(0.02)),
            ("blend_duration_s", ParamValue::Number(0.02)),
            ("kfi_1_s", ParamValue::Number(100.0)),
            ("feedforward", ParamValue::Bool(true)),
        ],
        &[],
    );
    // Impact phase (t = 0, 0.01 s): K_fp = −1 matches the measured force.
    let cmd: Vec<f64> = (0..6)
        .map(|k| tick(&mut c, k, &Q, Some(30.0), &[], None).1[7])
        .collect();
    assert!(close(&cmd[..2], &[30.0, 30.0]), "{cmd:?}");
    // t = 0.02: blend starts (λ = 0), ∫e = −0.2: 30 still. t = 0.03: λ = 0.5, ∫e = −0.4.
    assert!(
        close(&cmd[2..4], &[30.0, 0.5 * 30.0 + 0.5 * (10.0 - 40.0)]),
        "{cmd:?}"
    );
    // t = 0.04, 0.05: integral control with feedforward, ∫e = −0.6, −0.8.
    assert!(close(&cmd[4..], &[10.0 - 60.0, 10.0 - 80.0]), "{cmd:?}");
}

/// The tool of the fake turned so that its x axis points along world +y (q[3] = π/2 about x)
/// or world +x (q[4] = −π/2 about y).
const Q_Y: [f64; 6] = [0.5, 0.0, 0.2, std::f64::consts::FRAC_PI_2, 0.0, 0.0];
const Q_X: [f64; 6] = [0.5, 0.0, 0.2, 0.0, -std::f64::consts::FRAC_PI_2, 0.0];

fn tool_axis(values: &[(&str, ParamValue)]) -> Core {
    let mut all = vec![
        ("force_axis", ParamValue::Numbers(vec![1.0, 0.0, 0.0])),
        ("force_axis_frame", ParamValue::Text("tool".into())),
    ];
    all.extend(values.iter().cloned());
    core(&all, &[])
}

#[test]
fn tool_frame_axis_turns_with_the_tool_and_the_approach_follows_it() {
    let mut c = tool_axis(&[]);
    let still = Some(&[0.0; 6][..]);
    // Tool x along world +y: the approach pushes along +y (K_v·v = 1 N), then the setpoint
    // has moved 0.1 mm along +y (1000·1e-4 more).
    let (tau, ch) = tick(&mut c, 0, &Q_Y, None, &[], still);
    assert!(close(&tau[..3], &[0.0, 1.0, 3.0]), "{tau:?}");
    assert_eq!(ch[5], 0.0);
    let (tau, _) = tick(&mut c, 1, &Q_Y, None, &[], still);
    assert!(close(&tau[..3], &[0.0, 1.1, 3.0]), "{tau:?}");
    // Turned to world +x: the 0.2 mm already travelled along +y stays a position error, the
    // approach now runs along +x.
    let (tau, _) = tick(&mut c, 2, &Q_X, None, &[], still);
    assert!(close(&tau[..3], &[1.0, 0.2, 3.0]), "{tau:?}");
    let (tau, _) = tick(&mut c, 3, &Q_X, None, &[], still);
    assert!(close(&tau[..3], &[1.1, 0.2, 3.0]), "{tau:?}");
    // MezP: the distance travelled along the turning axis (3 mm along +x, not the 1 mm along y).
    let moved = [0.503, 0.001, 0.2, 0.0, -std::f64::consts::FRAC_PI_2, 0.0];
    let (_, ch) = tick(&mut c, 4, &moved, None, &[], still);
    assert!((ch[5] - 0.003).abs() < 1e-12, "{ch:?}");
}

#[test]
fn tool_frame_axis_measures_and_pushes_along_the_turned_axis() {
    let mut c = tool_axis(&[]);
    // 5 N along the sensor's x, which points along world +y: f_m = 5 > 2 N, eq. 1 gives
    // 10 + 0.5·(10 − 5) = 12.5 N along +y.
    let (tau, ch) = tick(&mut c, 0, &Q_Y, Some(5.0), &[], Some(&[0.0; 6]));
    assert!(close(&tau[..3], &[0.0, 12.5, 3.0]), "{tau:?}");
    assert!(close(&[ch[1], ch[6], ch[7]], &[5.0, 1.0, 12.5]), "{ch:?}");
    // The same tool pointing down gives the world-frame result of `[0, 0, −1]`.
    let mut c = tool_axis(&[]);
    let (tau, _) = tick(&mut c, 0, &Q, Some(5.0), &[], None);
    assert!(
        close(&tau, &[0.0, 0.0, -12.5 + 3.0, 0.0, 0.0, 0.0]),
        "{tau:?}"
    );
}

#[test]
fn create_names_what_is_missing() {
    let create = |robot: &RobotInfo, values: &[(&str, ParamValue)]| {
        let mut p = params(values);
        ExplicitForce::create(&mut CreateContext::new(T, 0, robot, &mut p, &[]))
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    let mut robot = RobotInfo::with_joints(&["a", "b"]);
    assert!(create(&robot, &[]).contains("robot.tool_link"));
    robot.tool_link = Some(0);
    assert!(create(&robot, &[]).contains("[robot.sensor]"));
    robot.sensor_link = Some(0);
    assert!(create(&robot, &[]).contains("model services"));
    let typo = create(&robot, &[("kfpp", ParamValue::Number(1.0))]);
    assert!(typo.starts_with("unknown parameter `kfpp` for controller explicit_force"));
    assert!(create(&robot, &[("mode", ParamValue::Text("pid".into()))]).contains("unknown mode"));
}

#[test]
fn reset_forgets_the_held_pose() {
    let mut c = core(&[], &[]);
    tick(&mut c, 0, &Q, Some(5.0), &[], None);
    c.reset();
    let q = [0.6, 0.0, 0.2, 0.0, 0.0, 0.0];
    let (tau, ch) = tick(&mut c, 0, &q, None, &[], None);
    assert_eq!(ch[6], 0.0);
    assert!(close(&tau, &[0.0, 0.0, 2.0, 0.0, 0.0, 0.0]), "{tau:?}");
}
