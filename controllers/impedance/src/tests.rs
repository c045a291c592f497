//! Unit tests of the impedance law on a fake six-joint model with a constant Jacobian.

use forcelab_sdk::{ParamValue, Params, RobotInfo};
use nalgebra::{Vector3, Vector6};

use super::*;
use crate::fake::{gravity, Fake, JDQD};

fn config(values: &[(&str, ParamValue)]) -> Result<Config, String> {
    let mut p = Params::new(
        "impedance",
        values.iter().map(|(k, v)| ((*k).to_owned(), v.clone())),
    )
    .with_specs(config::PARAMS);
    Config::read(&mut p, 6)
        .and_then(|c| p.finish().map(|()| c))
        .map_err(|e| e.to_string())
}

fn text(s: &str) -> ParamValue {
    ParamValue::Text(s.to_owned())
}

/// Runs two ticks (q at rest, then moved to `Q1` in 0.5 s, the tool pushed by `wrench`) with
/// the reference `x_m` going 0 → 0.1 m; returns the second tick's torques and channels.
fn run(values: &[(&str, ParamValue)], singular: bool) -> Result<([f64; 6], Vec<f64>), String> {
    let cfg = config(values)?;
    let links = Links {
        tool: 0,
        sensor: Some(1),
    };
    let names = vec!["x_m".to_owned()];
    let mut core = Core::new(cfg, 6, 0.5, links, &names);
    let fake = Fake::new(singular);
    let mut tau = [0.0; 6];
    let mut channels = vec![0.0; law::channels().len()];
    let wrench = [1.0, 0.0, -2.0, 0.0, 0.0, 0.0];
    for (tick, (q, x_m)) in [([0.0; 6], [0.0]), (Q1, [0.1])].iter().enumerate() {
        let input = StepInput::new(tick as u64, tick as f64 * 0.5, q, Some(&wrench), x_m);
        core.step(&fake, &input, &mut StepOutput::new(&mut tau, &mut channels))
            .map_err(|e| e.to_string())?;
    }
    Ok((tau, channels))
}

const Q1: [f64; 6] = [0.01, 0.02, 0.0, 0.0, 0.01, 0.0];

/// The expected second tick from the equations themselves: Δx, Δẋ (ẋ_c = 0.2 m/s in x from
/// the reference's difference), eq. 16, then eq. 20 or eq. 22.
fn expected(cfg: &Config, f_m: Vector6<f64>) -> Vector6<f64> {
    let fake = Fake::new(false);
    let q1 = Vector6::from_column_slice(&Q1);
    let qd = q1 / 0.5; // eq. 27 with the warm-up window k = 1
    let x = fake.a * q1;
    let dx = Vector6::new(0.1 - x[0], -x[1], -x[2], 0.0, 0.0, 0.0);
    let dxd = Vector6::new(0.2, 0.0, 0.0, 0.0, 0.0, 0.0) - fake.a * qd;
    let a = (cfg.c.component_mul(&dxd) + cfg.k.component_mul(&dx) - f_m).component_div(&cfg.m);
    match cfg.mode {
        config::Mode::Dynamics => {
            let u = fake
                .a
                .lu()
                .solve(&(a - Vector6::from(JDQD)))
                .unwrap_or_default();
            2.0 * u + 0.1 * qd + gravity() + fake.a.transpose() * f_m
        }
        config::Mode::SteadyState => {
            fake.a.transpose() * (cfg.lambda.component_mul(&a) + f_m) + gravity()
        }
    }
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() < 1e-9 * (1.0 + y.abs()))
}

fn gains(mode: &str, use_force: bool) -> Vec<(&'static str, ParamValue)> {
    vec![
        ("mode", text(mode)),
        ("m_kg", ParamValue::Numbers(vec![2.0, 1.0, 0.5])),
        ("k_n_m", ParamValue::Number(100.0)),
        ("c_n_s_m", ParamValue::Number(10.0)),
        ("use_force", ParamValue::Bool(use_force)),
        ("velocity_window", ParamValue::Number(1.0)),
    ]
}

#[test]
fn dynamics_mode_is_eq_20() {
    let values = gains("dynamics", true);
    let (tau, channels) = run(&values, false).unwrap_or_else(|e| panic!("{e}"));
    let cfg = config(&values).unwrap_or_else(|e| panic!("{e}"));
    let f_m = Vector6::new(1.0, 0.0, -2.0, 0.0, 0.0, 0.0);
    assert!(close(&tau, expected(&cfg, f_m).as_slice()), "{tau:?}");
    // MezForc is the push along −z; the tool channels come first.
    assert_eq!(channels.last().copied(), Some(2.0));
    assert_eq!(channels[3], 0.1);
}

#[test]
fn steady_state_mode_is_eq_22_with_diagonal_lambda() {
    let mut values = gains("steady_state", true);
    values.push(("lambda_kg", ParamValue::Numbers(vec![30.0, 20.0, 10.0])));
    let (tau, _) = run(&values, false).unwrap_or_else(|e| panic!("{e}"));
    let cfg = config(&values).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(cfg.lambda[0], 30.0);
    assert_eq!(cfg.lambda[3], cfg.m[3], "Λ defaults to M");
    let f_m = Vector6::new(1.0, 0.0, -2.0, 0.0, 0.0, 0.0);
    assert!(close(&tau, expected(&cfg, f_m).as_slice()), "{tau:?}");
}

#[test]
fn without_force_both_modes_reduce_to_position_control() {
    for mode in ["dynamics", "steady_state"] {
        let values = gains(mode, false);
        let (tau, channels) = run(&values, false).unwrap_or_else(|e| panic!("{e}"));
        let cfg = config(&values).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            close(&tau, expected(&cfg, Vector6::zeros()).as_slice()),
            "{mode}: {tau:?}"
        );
        assert_eq!(channels.last().copied(), Some(0.0), "{mode}: f_m = 0");
    }
}

#[test]
fn a_singular_jacobian_is_an_error_in_dynamics_mode_only() {
    let err = run(&gains("dynamics", true), true)
        .err()
        .unwrap_or_default();
    assert!(err.contains("tool Jacobian is singular"), "{err}");
    assert!(run(&gains("steady_state", true), true).is_ok());
}

#[test]
fn parameters_are_checked_per_mode() {
    let err = |v: &[(&str, ParamValue)]| config(v).err().unwrap_or_default();
    let lambda = ("lambda_kg", ParamValue::Number(10.0));
    let msg = err(std::slice::from_ref(&lambda));
    assert!(
        msg.contains("`lambda_kg`: only for mode = \"steady_state\""),
        "{msg}"
    );
    assert!(config(&[("mode", text("steady_state")), lambda]).is_ok());
    assert!(err(&[("mode", text("fast"))]).contains("unknown mode \"fast\""));
    let msg = err(&[("m_kg", ParamValue::Number(0.0))]);
    assert!(
        msg.contains("`m_kg`: expected a value > 0, found 0"),
        "{msg}"
    );
    let msg = err(&[("m_kgg", ParamValue::Number(1.0))]);
    assert!(msg.starts_with("unknown parameter `m_kgg`"), "{msg}");
    assert!(err(&[("k_n_m", ParamValue::Numbers(vec![1.0; 2]))]).contains("array of 3"));
    let c = config(&[]).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((c.mode, c.use_force), (config::Mode::Dynamics, true));
    assert_eq!(c.velocity_window, vec![5, 5, 5, 3, 3, 3]);
    assert_eq!(c.m.fixed_rows::<3>(0).into_owned(), Vector3::repeat(1.0));
}

#[test]
fn create_names_what_is_missing() {
    let create = |robot: &RobotInfo, values: Vec<(&str, ParamValue)>| {
        let mut p = Params::new(
            "impedance",
            values.into_iter().map(|(k, v)| (k.to_owned(), v)),
        )
        .with_specs(config::PARAMS);
        Impedance::create(&mut CreateContext::new(0.01, 0, robot, &mut p, &[]))
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default()
    };
    let mut robot = RobotInfo::with_joints(&["a", "b", "c", "d", "e", "f"]);
    assert!(create(&robot, vec![]).contains("`robot.tool_link`"));
    robot.tool_link = Some(0);
    assert!(create(&robot, vec![]).contains("use_force = true"));
    let no_force = vec![("use_force", ParamValue::Bool(false))];
    assert!(create(&robot, no_force).contains("model services"));
}

#[test]
fn reset_forgets_the_held_pose() {
    let cfg = config(&gains("steady_state", false)).unwrap_or_else(|e| panic!("{e}"));
    let links = Links {
        tool: 0,
        sensor: None,
    };
    let mut core = Core::new(cfg, 6, 0.5, links, &[]);
    let fake = Fake::new(false);
    let (mut tau, mut ch) = ([0.0; 6], vec![0.0; law::channels().len()]);
    let mut tick = |core: &mut Core, q: &[f64; 6]| {
        let input = StepInput::new(0, 0.0, q, None, &[]);
        let status = core.step(&fake, &input, &mut StepOutput::new(&mut tau, &mut ch));
        assert_eq!(status, Ok(StepStatus::Ok));
        tau
    };
    tick(&mut core, &[0.0; 6]);
    core.reset();
    // Held at the new start pose: only gravity remains.
    assert!(close(&tick(&mut core, &Q1), gravity().as_slice()));
}
