//! Unit tests of the four position laws on the fake six-joint model of `impedance`.

use forcelab_sdk::{ParamValue, Params, RobotInfo};
use nalgebra::Vector6;

use super::*;
use crate::fake::{gravity, Fake, JDQD};

const JOINTS: [&str; 6] = ["a", "b", "c", "d", "e", "f"];
const Q1: [f64; 6] = [0.01, 0.02, 0.0, 0.0, 0.01, 0.0];
const PERIOD_S: f64 = 0.5;

fn text(s: &str) -> ParamValue {
    ParamValue::Text(s.to_owned())
}

fn config(values: &[(&str, ParamValue)]) -> Result<Config, String> {
    let mut p = Params::new(
        "position_control",
        values.iter().map(|(k, v)| ((*k).to_owned(), v.clone())),
    )
    .with_specs(config::PARAMS);
    Config::read(&mut p, 6)
        .and_then(|c| p.finish().map(|()| c))
        .map_err(|e| e.to_string())
}

/// Two ticks: q at rest then at `Q1`, references `q_b` and `x_m` going 0 → 0.1; the second
/// tick's torques.
fn run(values: &[(&str, ParamValue)], singular: bool) -> Result<Vector6<f64>, String> {
    let cfg = config(values)?;
    let joints: Vec<String> = JOINTS.map(String::from).to_vec();
    let names: Vec<String> = ["q_b", "x_m"].map(String::from).to_vec();
    let mut core = Core::new(cfg, &joints, PERIOD_S, 0, &names);
    let fake = Fake::new(singular);
    let (mut tau, mut channels) = ([0.0; 6], [0.0; 10]);
    for (tick, (q, r)) in [([0.0; 6], [0.0, 0.0]), (Q1, [0.1, 0.1])]
        .iter()
        .enumerate()
    {
        let input = StepInput::new(tick as u64, tick as f64 * PERIOD_S, q, None, r);
        core.step(&fake, &input, &mut StepOutput::new(&mut tau, &mut channels))
            .map_err(|e| e.to_string())?;
    }
    Ok(Vector6::from(tau))
}

fn torques(values: &[(&str, ParamValue)]) -> Vector6<f64> {
    run(values, false).unwrap_or_else(|e| panic!("{e}"))
}

fn close(a: &Vector6<f64>, b: &Vector6<f64>) -> bool {
    (a - b).amax() < 1e-9 * (1.0 + b.amax())
}

fn q1() -> Vector6<f64> {
    Vector6::from_column_slice(&Q1)
}

/// θ̇ by eq. 27 with the warm-up window k = 1.
fn qd() -> Vector6<f64> {
    q1() / PERIOD_S
}

/// Joint errors at tick 1: `q_b` goes 0 → 0.1 (θ̇_c = 0.2, θ̈_c = 0.4), the others hold 0.
fn joint_errors() -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
    let qc = Vector6::new(0.0, 0.1, 0.0, 0.0, 0.0, 0.0);
    let qdc = qc / PERIOD_S;
    (qc - q1(), qdc - qd(), qdc / PERIOD_S)
}

/// Cartesian errors at tick 1: `x_m` goes 0 → 0.1 (ẋ_c = 0.2, ẍ_c = 0.4), y z held at 0.
fn cartesian_errors() -> (Vector6<f64>, Vector6<f64>, Vector6<f64>) {
    let a = Fake::new(false).a;
    let x = a * q1();
    let dx = Vector6::new(0.1 - x[0], -x[1], -x[2], 0.0, 0.0, 0.0);
    let xdc = Vector6::new(0.2, 0.0, 0.0, 0.0, 0.0, 0.0);
    (dx, xdc - a * qd(), xdc / PERIOD_S)
}

#[test]
fn joint_pid_is_eq_23_plus_gravity() {
    let (e, ed, _) = joint_errors();
    let tau = torques(&[
        ("kp_nm_rad", ParamValue::Number(100.0)),
        ("kv_nm_s_rad", ParamValue::Number(10.0)),
        ("ki_nm_rad_s", ParamValue::Number(4.0)),
        ("velocity_window", ParamValue::Number(1.0)),
    ]);
    // ∫e dt: tick 0 had e = 0, tick 1 adds e·T.
    let expected = 100.0 * e + 10.0 * ed + 4.0 * e * PERIOD_S + gravity();
    assert!(close(&tau, &expected), "{tau}");
}

#[test]
fn computed_torque_is_eq_24_in_eq_13() {
    let (e, ed, edd) = joint_errors();
    let values = [
        ("mode", text("computed_torque")),
        ("kp_1_s2", ParamValue::Number(100.0)),
        ("kv_1_s", ParamValue::Number(20.0)),
        ("velocity_window", ParamValue::Number(1.0)),
    ];
    let u = edd + 20.0 * ed + 100.0 * e;
    let tau = torques(&values);
    assert!(close(&tau, &(2.0 * u + 0.1 * qd() + gravity())), "{tau}");
}

#[test]
fn cartesian_pd_is_eq_25() {
    let (dx, dxd, _) = cartesian_errors();
    let tau = torques(&[
        ("mode", text("cartesian_pd")),
        ("kp_n_m", ParamValue::Numbers(vec![100.0, 200.0, 300.0])),
        ("kv_n_s_m", ParamValue::Number(10.0)),
        ("velocity_window", ParamValue::Number(1.0)),
    ]);
    let kp = Vector6::new(100.0, 200.0, 300.0, 300.0, 300.0, 300.0);
    let kv = Vector6::new(10.0, 10.0, 10.0, 5.0, 5.0, 5.0);
    let w = kv.component_mul(&dxd) + kp.component_mul(&dx);
    let expected = Fake::new(false).a.transpose() * w + gravity();
    assert!(close(&tau, &expected), "{tau}");
}

#[test]
fn resolved_acceleration_is_eq_26_with_the_artificial_force() {
    let (dx, dxd, xddc) = cartesian_errors();
    let tau = torques(&[
        ("mode", text("resolved_acceleration")),
        ("kp_1_s2", ParamValue::Number(100.0)),
        ("kv_1_s", ParamValue::Number(20.0)),
        (
            "artificial_force_n",
            ParamValue::Numbers(vec![0.0, 0.0, 3.0]),
        ),
        ("artificial_mass_kg", ParamValue::Number(2.0)),
        ("velocity_window", ParamValue::Number(1.0)),
    ]);
    let kv = Vector6::new(20.0, 20.0, 20.0, 40.0, 40.0, 40.0);
    let artificial = Vector6::new(0.0, 0.0, -1.5, 0.0, 0.0, 0.0);
    let w = xddc + artificial + kv.component_mul(&dxd) + 100.0 * dx;
    let a = Fake::new(false).a;
    let u = a.lu().solve(&(w - Vector6::from(JDQD))).unwrap_or_default();
    assert!(close(&tau, &(2.0 * u + 0.1 * qd() + gravity())), "{tau}");
}

#[test]
fn singular_jacobians_stop_resolved_acceleration_only() {
    let ra = [("mode", text("resolved_acceleration"))];
    let err = run(&ra, true).err().unwrap_or_default();
    assert!(err.contains("tool Jacobian is singular"), "{err}");
    assert!(run(&[("mode", text("cartesian_pd"))], true).is_ok());
}

#[test]
fn each_mode_reads_its_own_parameters_and_names_its_routines() {
    let err = |v: &[(&str, ParamValue)]| config(v).err().unwrap_or_default();
    let ki = ("ki_nm_rad_s", ParamValue::Number(1.0));
    let pd = ("mode", text("cartesian_pd"));
    // Declared, so accepted in every mode; cartesian_pd does not read it.
    let c = config(&[pd.clone(), ki.clone()]).map(|c| c.joint);
    assert_eq!(c, Ok(config::JointGains::default()));
    assert!(err(&[("kip_nm_rad_s", ParamValue::Number(1.0))]).starts_with("unknown parameter"));
    assert!(err(&[("mode", text("pid"))]).contains("unknown mode \"pid\""));
    let msg = err(&[("kp_nm_rad", ParamValue::Number(-1.0))]);
    assert!(
        msg.contains("`kp_nm_rad`: expected a value >= 0, found -1"),
        "{msg}"
    );
    let axes = [pd.clone(), ("kp_n_m", ParamValue::Numbers(vec![1.0; 6]))];
    assert!(err(&axes).contains("`kp_n_m`: expected a number or an array of 3 numbers"));
    let computed = ("mode", text("computed_torque"));
    let c = config(&[computed, ("kp_1_s2", ParamValue::Numbers(vec![2.0; 6]))]);
    assert_eq!(c.map(|c| c.joint.kp), Ok(vec![2.0; 6]));
    let routines = |v: &[(&str, ParamValue)]| config(v).map(|c| c.routines()).unwrap_or_default();
    assert_eq!(routines(&[ki]), ["pid", "gravcomp"]);
    assert_eq!(
        routines(&[("gravity_compensation", ParamValue::Bool(false))]),
        ["pd"]
    );
    assert_eq!(routines(&[]), ["pdg"]);
    assert_eq!(
        routines(&[("mode", text("computed_torque"))]),
        ["pd", "invdynamics"]
    );
    assert_eq!(routines(&[pd]), ["xg"]);
    assert_eq!(
        routines(&[("mode", text("resolved_acceleration"))]),
        ["xfct"]
    );
    let c = config(&[("mode", text("resolved_acceleration"))]);
    assert_eq!(c.map(|c| (c.feedforward, c.gravity)), Ok((1.0, true)));
}

#[test]
fn feedforward_can_be_switched_off() {
    let values = |ff: bool| {
        vec![
            ("mode", text("resolved_acceleration")),
            ("acceleration_feedforward", ParamValue::Bool(ff)),
            ("velocity_window", ParamValue::Number(1.0)),
        ]
    };
    let (with, without) = (torques(&values(true)), torques(&values(false)));
    let a = Fake::new(false).a;
    let (_, _, xddc) = cartesian_errors();
    let du = a.lu().solve(&xddc).unwrap_or_default();
    assert!(close(&(with - without), &(2.0 * du)), "{}", with - without);
}

#[test]
fn create_names_what_is_missing() {
    let mut p = Params::new("position_control", Vec::new()).with_specs(config::PARAMS);
    let robot = RobotInfo::with_joints(&JOINTS);
    let err = PositionControl::create(&mut CreateContext::new(0.01, 0, &robot, &mut p, &[]))
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("`robot.tool_link`"), "{err}");
}
