use forcelab_sdk::{ParamValue, Params, RobotInfo};

use super::*;

const T: f64 = 0.018;

fn create(kind: CommandKind, values: Vec<(&str, ParamValue)>) -> Result<Jic, ControllerError> {
    let mut robot = RobotInfo::with_joints(&["beam_joint"]);
    robot.command_kind = kind;
    let mut params = Params::new("jic", values.into_iter().map(|(k, v)| (k.to_owned(), v)))
        .with_specs(config::PARAMS);
    Jic::create(&mut CreateContext::new(T, 0, &robot, &mut params, &[]))
}

fn step(jic: &mut Jic, tick: u64, q: f64, wrench: Option<&[f64; 6]>) -> (f64, [f64; 8]) {
    let (mut cmd, mut ch) = ([0.0], [0.0; 8]);
    let qs = [q];
    let input = StepInput::new(tick, tick as f64 * T, &qs, wrench, &[]);
    assert_eq!(
        jic.step(&input, &mut StepOutput::new(&mut cmd, &mut ch)),
        Ok(StepStatus::Ok)
    );
    (cmd[0], ch)
}

#[test]
fn free_regime_drives_towards_the_surface_and_contact_switches_regime() {
    for observer in ["full", "reduced", "differencing"] {
        let mut jic = create(
            CommandKind::JointRate,
            vec![("observer", ParamValue::Text(observer.into()))],
        )
        .unwrap();
        let (rate, ch) = step(&mut jic, 0, -std::f64::consts::FRAC_PI_2, None);
        assert!(rate > 0.0, "{observer}: rate {rate}");
        assert_eq!(ch[0], 0.0);
        assert!((ch[3] - 0.5).abs() < 1e-6, "φ at σ = 1e-11 is ½: {}", ch[3]);
        let w = [0.0, 5.0, 0.0, 0.0, 0.0, 0.0];
        let mut last = ch;
        for k in 1..20 {
            last = step(&mut jic, k, 0.0, Some(&w)).1;
        }
        assert_eq!(last[0], 1.0);
        assert!((last[1] - 5.0).abs() < 0.1, "filtered {}", last[1]);
    }
}

#[test]
fn observers_track_a_constant_velocity_swing() {
    // x_r(t) = −0.4 + 0.2 t m under the force u = b_r·0.2 that holds that speed in the model:
    // every observer's v̂ converges to 0.2 m/s and x̂ to the measured position.
    let rig = BeamRig::sheet(5.02659, 0.4);
    for kind in [
        config::ObserverKind::Full,
        config::ObserverKind::Reduced,
        config::ObserverKind::Differencing,
    ] {
        let mut obs = Observer::new(kind, &rig, (1e3, 1e-8), None, T).unwrap();
        let mut x = *obs.estimate(-0.4, 0.0, false);
        for k in 1..80 {
            x = *obs.estimate(-0.4 + 0.2 * k as f64 * T, rig.b_r * 0.2, false);
        }
        let y = -0.4 + 0.2 * 79.0 * T;
        assert!(
            (x[idx::VR] - 0.2).abs() < 2e-3,
            "{kind:?}: v̂ = {}",
            x[idx::VR]
        );
        assert!(
            (x[idx::XR] - y).abs() < 1e-3,
            "{kind:?}: x̂ = {} vs {y}",
            x[idx::XR]
        );
    }
}

#[test]
fn without_bias_the_free_law_holds_still_at_the_expected_surface() {
    let mut jic = create(
        CommandKind::JointRate,
        vec![("bias", ParamValue::Bool(false))],
    )
    .unwrap();
    let mut rate = 1.0;
    for k in 0..50 {
        rate = step(&mut jic, k, 0.0, None).0;
    }
    assert!(rate.abs() < 1e-9, "rate {rate}");
    let mut pushed = create(
        CommandKind::JointRate,
        vec![("free_push_n", ParamValue::Number(4.0))],
    )
    .unwrap();
    for k in 0..50 {
        rate = step(&mut pushed, k, 0.0, None).0;
    }
    assert!(rate > 0.0, "with a push the beam moves on: rate {rate}");
}

#[test]
fn rejects_torque_command_and_bad_parameters() {
    assert!(create(CommandKind::JointTorque, vec![]).is_err());
    for (name, value) in [
        ("lever_m", ParamValue::Number(0.0)),
        ("kp", ParamValue::Number(1.0)),
        ("law", ParamValue::Text("fuzzy".into())),
        ("observer", ParamValue::Text("kalman".into())),
        ("q_diag", ParamValue::Numbers(vec![1.0; 3])),
    ] {
        let e = create(CommandKind::JointRate, vec![(name, value)]).err();
        assert!(e.is_some(), "{name} accepted");
    }
}
